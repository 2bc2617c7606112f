"""Fig. 10, layer 2 of 2: feature-preserving smoothing by anisotropic diffusion.

Grabli et al. (2004), §6 and Fig. 10: a user-defined shader "performs feature-preserving
smoothing using anisotropic diffusion inspired by mesh smoothing techniques [Desbrun et al.].
It uses curvature flow and moves vertices in the direction normal to the stroke at a rate
proportional to local curvature. An edge-stopping function prevents smoothing at sharp
curvature points."

``AnisotropicDiffusionShader``, written here (not Blender's ``pyDiffusion2Shader``), does so
on the same rippled contour as layer 1: at each of ``iterations`` steps every inner vertex
moves along its 2D normal by ``rate`` times the normal part of its discrete Laplacian (the
curvature flow: proportional to the curvature times the squared spacing), weighted by the
edge-stopping function exp(-a^2 / (2 sigma^2)) of the turning angle a at the vertex. The
ripple's gentle bends flatten out; the nut's corners, where the stroke turns sharply, stay.

Render (from the repository root)::

    linework render /work/ref/scenes/nut.json -s styles/fig10_1_contour_rippled.py \
        -s styles/fig10_2_anisotropic_diffusion.py -o docs/figures/fig10_diffusion.png
"""

import numpy as np
from freestyle.chainingiterators import ChainPredicateIterator
from freestyle.predicates import (
    AndUP1D,
    ExternalContourUP1D,
    NotUP1D,
    QuantitativeInvisibilityUP1D,
    TrueBP1D,
    TrueUP1D,
)
from freestyle.shaders import ConstantColorShader, ConstantThicknessShader, SamplingShader
from freestyle.types import Operators, StrokeShader
from mathutils import Vector


class WavyOffsetShader(StrokeShader):
    """Displaces each vertex along the stroke normal by a fixed sum of two sines of its
    curvilinear abscissa: a repeatable ripple (the same in every module that uses it).

    Parameters
    ----------
    amplitude : float
        Pixels.
    """

    def __init__(self, amplitude):
        StrokeShader.__init__(self)
        self._amplitude = float(amplitude)

    def shade(self, stroke):
        p = np.array([(sv.point[0], sv.point[1]) for sv in stroke])
        if len(p) < 3:
            return
        s = np.array([sv.curvilinear_abscissa for sv in stroke])
        t = np.gradient(p, axis=0)
        t /= np.maximum(np.hypot(t[:, 0], t[:, 1]), 1e-12)[:, None]
        normal = np.column_stack([-t[:, 1], t[:, 0]])
        ripple = np.sin(2 * np.pi * s / 80.0) + 0.5 * np.sin(2 * np.pi * s / 55.0 + 1.3)
        q = p + (self._amplitude * ripple)[:, None] * normal
        for sv, (x, y) in zip(stroke, q, strict=True):
            sv.point = Vector((x, y))
        stroke.update_length()


class AnisotropicDiffusionShader(StrokeShader):
    """Curvature flow along the 2D normal, stopped at sharp turns.

    Parameters
    ----------
    rate : float
        Diffusion rate in (0, 1]: the share of the normal Laplacian moved per step.
    sigma : float
        Edge-stopping scale, radians of turning angle.
    iterations : int
    """

    def __init__(self, rate, sigma, iterations):
        StrokeShader.__init__(self)
        self._rate = float(rate)
        self._sigma = float(sigma)
        self._iterations = int(iterations)

    def shade(self, stroke):
        vertices = list(stroke)
        p = np.array([(sv.point[0], sv.point[1]) for sv in vertices])
        if len(p) < 3:
            return
        closed = np.hypot(*(p[0] - p[-1])) < 1e-6
        for _ in range(self._iterations):
            if closed:  # a loop has no ends: its first and last vertices move together
                prev, nxt = np.roll(p, 1, axis=0), np.roll(p, -1, axis=0)
                prev[0] = p[-2]
                nxt[-1] = p[1]
            else:
                prev, nxt = p[:-2], p[2:]
            mid = p if closed else p[1:-1]
            chord = nxt - prev
            length = np.maximum(np.hypot(chord[:, 0], chord[:, 1]), 1e-12)
            normal = np.column_stack([-chord[:, 1], chord[:, 0]]) / length[:, None]
            laplacian = 0.5 * (prev + nxt) - mid
            flow = (laplacian * normal).sum(axis=1)  # curvature x spacing^2 / 2
            a = nxt - mid
            b = mid - prev
            cross = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
            angle = np.abs(np.arctan2(cross, (a * b).sum(axis=1)))  # turning angle
            stop = np.exp(-(angle**2) / (2.0 * self._sigma**2))
            step = (self._rate * flow * stop)[:, None] * normal
            if closed:
                p = p + step
            else:
                p[1:-1] += step
        for sv, (x, y) in zip(vertices, p, strict=True):
            sv.point = Vector((x, y))
        stroke.update_length()


contour = AndUP1D(QuantitativeInvisibilityUP1D(0), ExternalContourUP1D())
Operators.select(contour)
Operators.bidirectional_chain(ChainPredicateIterator(contour, TrueBP1D()), NotUP1D(contour))
shaders = [
    SamplingShader(2),
    WavyOffsetShader(3.0),
    AnisotropicDiffusionShader(0.8, 0.12, 300),
    ConstantThicknessShader(2.0),
    ConstantColorShader(0.0, 0.0, 0.0, 1.0),
]
Operators.create(TrueUP1D(), shaders)
