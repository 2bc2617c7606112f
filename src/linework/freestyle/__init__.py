"""Blender Freestyle's Python API, implemented by linework.

While linework runs a style module, ``import freestyle`` and ``from freestyle.types import …``
resolve to these modules, so that style modules written for Blender run unchanged. Nothing is
installed over any other package: the names are bound only for the duration of the run.
"""

from linework.freestyle import chainingiterators, functions, predicates, shaders, types, utils

__all__ = ["chainingiterators", "functions", "predicates", "shaders", "types", "utils"]
