"""``freestyle.utils``: helpers for style modules, and the context functions."""

from __future__ import annotations

import types as _types

from linework.freestyle.functions import integrate
from linework.style.context import current_context


def _time_stamp():
    return current_context().time_stamp


def _canvas_width():
    return current_context().viewmap.width


def _canvas_height():
    return current_context().viewmap.height


def _border():
    vm = current_context().viewmap
    return (0, 0, vm.width, vm.height)


ContextFunctions = _types.SimpleNamespace(
    get_time_stamp=_time_stamp,
    get_canvas_width=_canvas_width,
    get_canvas_height=_canvas_height,
    get_border=_border,
)


class _Scene:
    """What style modules read of Blender's scene: the render size and frame."""

    def __init__(self, vm):
        self.render = _types.SimpleNamespace(
            resolution_x=vm.width, resolution_y=vm.height, resolution_percentage=100
        )
        self.frame_current = 1
        self.camera = None


def getCurrentScene():  # noqa: N802 - Blender's name
    """The scene being drawn (its render size; linework has no Blender scene)."""
    return _Scene(current_context().viewmap)


__all__ = ["ContextFunctions", "getCurrentScene", "integrate"]
