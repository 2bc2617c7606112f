"""``freestyle.shaders``: stroke shaders (geometry, thickness, colour, marks)."""

from __future__ import annotations

import numpy as np

from linework.freestyle.types import StrokeShader


class SamplingShader(StrokeShader):
    """Resample the stroke every ``sampling`` pixels (original vertices are kept)."""

    def __init__(self, sampling=5.0):
        self._sampling = float(sampling)

    def shade(self, stroke):
        stroke.resample(self._sampling)
        stroke.update_length()


class ConstantThicknessShader(StrokeShader):
    """The same thickness everywhere, split evenly between the two sides."""

    def __init__(self, thickness):
        self._t = float(thickness)

    def shade(self, stroke):
        stroke.thickness_array[:] = self._t / 2.0


class ConstantColorShader(StrokeShader):
    """The same colour and alpha everywhere."""

    def __init__(self, red, green, blue, alpha=1.0):
        self._c = np.array([red, green, blue], float)
        self._a = float(alpha)

    def shade(self, stroke):
        stroke.color_array[:] = self._c
        stroke.alpha_array[:] = self._a


__all__ = ["ConstantColorShader", "ConstantThicknessShader", "SamplingShader", "StrokeShader"]
