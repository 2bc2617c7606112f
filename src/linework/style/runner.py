"""Running style modules: each one, in order, makes one layer of the drawing.

While a module runs, ``freestyle`` and its submodules resolve to :mod:`linework.freestyle`
(and ``mathutils`` to a small stand-in when the real one is absent); the previous bindings are
restored afterwards. An exception in a module becomes a :class:`~linework.errors.StyleError`
naming the module's file and line and the operator or shader that was running.
"""

from __future__ import annotations

import importlib.util
import os
import sys
import time
import traceback
import types

from linework.errors import LineworkError, StyleError
from linework.style.context import StyleContext, using_context

FREESTYLE_MODULES = ("types", "predicates", "functions", "chainingiterators", "shaders", "utils")


def _api_modules():
    import linework.freestyle as fs
    from linework.freestyle import chainingiterators, functions, predicates, shaders, utils
    from linework.freestyle import types as fs_types

    mods = {
        "freestyle": fs,
        "freestyle.types": fs_types,
        "freestyle.predicates": predicates,
        "freestyle.functions": functions,
        "freestyle.chainingiterators": chainingiterators,
        "freestyle.shaders": shaders,
        "freestyle.utils": utils,
    }
    if "mathutils" not in sys.modules and importlib.util.find_spec("mathutils") is None:
        from linework.style.vector import Vector

        shim = types.ModuleType("mathutils")
        shim.Vector = Vector
        shim.__doc__ = "linework's stand-in for Blender's mathutils (Vector only)."
        mods["mathutils"] = shim
    return mods


class _Bindings:
    """Bind module names in ``sys.modules`` for a while, then put back what was there."""

    def __init__(self, mods):
        self.mods = mods
        self.saved = {}

    def __enter__(self):
        for name, mod in self.mods.items():
            self.saved[name] = sys.modules.get(name)
            sys.modules[name] = mod
        return self

    def __exit__(self, *exc):
        for name, old in self.saved.items():
            if old is None:
                sys.modules.pop(name, None)
            else:
                sys.modules[name] = old
        return False


def _module_line(exc, path):
    """The line of ``path`` that the traceback of ``exc`` passed through last."""
    line = None
    for frame in traceback.extract_tb(exc.__traceback__):
        if os.path.abspath(frame.filename) == os.path.abspath(path):
            line = frame.lineno
    return line


def run_style_module(ctx, path, source=None):
    """Run one style module in ``ctx`` as a new layer.

    Parameters
    ----------
    ctx : StyleContext
    path : str
        The module's file (read unless ``source`` is given).
    source : str, optional
    """
    if source is None:
        try:
            with open(path, encoding="utf-8") as f:
                source = f.read()
        except FileNotFoundError:
            raise StyleError("no such style module", path) from None
        except (OSError, UnicodeDecodeError) as exc:
            raise StyleError(f"cannot read style module: {exc}", path) from None
    try:
        code = compile(source, path, "exec")
    except SyntaxError as exc:
        raise StyleError(f"syntax error: {exc.msg}", path, exc.lineno) from None
    ctx.begin_layer(os.path.splitext(os.path.basename(path))[0])
    namespace = {"__name__": "__main__", "__file__": path, "__builtins__": __builtins__}
    try:
        with _Bindings(_api_modules()), using_context(ctx):
            exec(code, namespace)
    except StyleError as exc:
        if exc.filename is None:
            raise StyleError(
                _with_operation(str(exc), ctx), path, _module_line(exc, path)
            ) from None
        raise
    except LineworkError:
        raise
    except Exception as exc:  # a user's module may raise anything: report where, not swallow
        message = _with_operation(f"{type(exc).__name__}: {exc}", ctx)
        raise StyleError(message, path, _module_line(exc, path)) from None
    ctx.end_layer()


def _with_operation(message, ctx):
    """Prefix ``message`` with the operators and shaders it happened in, outermost first."""
    where = list(reversed(ctx.failed_in))
    ctx.failed_in.clear()
    return f"in {', '.join(where)}: {message}" if where else message


def run_style_modules(viewmap, paths, seed=0, density=None):
    """Run style modules in order over a view map.

    Parameters
    ----------
    viewmap : ViewMap
    paths : list of str
    seed : int
    density : object, optional
        Causal density provider (see :class:`~linework.style.context.StyleContext`).

    Returns
    -------
    layers : list of Layer
    seconds : float
        Time spent running the modules.
    """
    t0 = time.perf_counter()
    ctx = StyleContext(viewmap, seed=seed, density=density)
    for path in paths:
        run_style_module(ctx, path)
    return ctx.layers, time.perf_counter() - t0
