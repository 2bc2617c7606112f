"""Fig. 9, layer 2 of 2: the grid simplified by causal density, one stroke per bar.

Grabli et al. (2004), §4 and Fig. 9: "for the grid a chain is created for each bar by
connecting all viewedges including short occluded ones. These chains are sorted by length
and subjected to the causal density operator [...] This allows us to keep only a single
stroke for each bar and to remove exactly half of the bars."

Each bar's outline (its visible silhouette) is chained across the short stretches that the
bars in front hide (``pyFillOcclusionsRelativeChainingIterator``): one chain per bar, 22 in
all. They are sorted longest first (``pyLengthBP1D``) and made one at a time; a bar is drawn
only while the density of the bars already drawn stays low around it.

The density is the Gaussian-weighted length of drawn strokes near the bar, as causal
density is (§4), but counted only for the strokes parallel to the bar
(``ParallelDensityLowerThanUP1D``, defined here: each drawn sample weighs by the squared
cosine of the angle between its direction and the bar's). An isotropic density such as
``DensityLowerThanUP1D`` cannot pick alternate bars of a square grid: the bars crossing a
bar are as close to it as its parallel neighbours, so once half the horizontal bars are
drawn every vertical bar already lies in a dense region (with ``DensityLowerThanUP1D(0.01,
30)`` here: 5 of the 9 horizontal bars and none of the 13 vertical ones). Weighting by
direction, about every other bar in each direction is kept. ``DensityLowerThanUP1D`` still
guards the bars against what earlier layers drew: a bar already half covered is left out.

Render (from the repository root, after ``python examples/make_scenes.py /tmp/lw_scenes``)::

    linework render /tmp/lw_scenes/bars.json -s styles/fig09_1_torus_behind.py \
        -s styles/fig09_2_grid_causal_density.py -o docs/figures/fig09_bars.png
"""

import numpy as np
from freestyle.chainingiterators import pyFillOcclusionsRelativeChainingIterator
from freestyle.functions import QuantitativeInvisibilityF0D
from freestyle.predicates import (
    AndUP1D,
    DensityLowerThanUP1D,
    NotUP1D,
    ObjectNamesUP1D,
    QuantitativeInvisibilityUP1D,
    pyLengthBP1D,
    pyNatureUP1D,
)
from freestyle.shaders import ConstantColorShader, ConstantThicknessShader, SamplingShader
from freestyle.types import (
    Interface0DIterator,
    Nature,
    Operators,
    StrokeShader,
    UnaryPredicate1D,
)


class ParallelDensityLowerThanUP1D(UnaryPredicate1D):
    """Causal density of the strokes parallel to the element is below ``threshold``.

    The predicate keeps the samples of every element it accepted (the strokes this module
    draws, made one at a time). At a point p of direction d the density is the sum over
    drawn samples q (direction e, length w) of w (d . e)^2 G(p - q), G the 2D Gaussian of
    standard deviation ``sigma`` (a drawn line parallel to the element at distance r gives
    exp(-r^2 / (2 sigma^2)) / (sqrt(2 pi) sigma)); the mean over the element's points is
    compared with ``threshold``.

    Parameters
    ----------
    threshold : float
        Per pixel.
    sigma : float
        Pixels.
    sampling : float
        Pixels between the element's points.
    """

    def __init__(self, threshold, sigma, sampling=6.0):
        UnaryPredicate1D.__init__(self)
        self._threshold = float(threshold)
        self._sigma = float(sigma)
        self._sampling = float(sampling)
        self.drawn = np.zeros((0, 5))  # x, y, unit direction, length of the drawn samples

    def _samples(self, inter):
        """(m, 5): points every ``sampling`` pixels, their unit tangents and lengths."""
        p = np.array([(v.point_2d[0], v.point_2d[1]) for v in inter.points_begin(self._sampling)])
        if len(p) < 2:
            return np.zeros((0, 5))
        d = np.gradient(p, axis=0)  # central differences: the tangent at each point
        n = np.hypot(d[:, 0], d[:, 1])
        ok = n > 0
        d = d[ok] / n[ok, None]
        return np.column_stack([p[ok], d, n[ok]])

    def __call__(self, inter):
        mine = self._samples(inter)
        if not len(mine):
            return False
        if len(self.drawn):
            q = self.drawn
            r2 = (mine[:, None, 0] - q[None, :, 0]) ** 2 + (mine[:, None, 1] - q[None, :, 1]) ** 2
            cos = mine[:, None, 2] * q[None, :, 2] + mine[:, None, 3] * q[None, :, 3]
            g = np.exp(-r2 / (2.0 * self._sigma**2)) / (2.0 * np.pi * self._sigma**2)
            density = float(np.mean((q[None, :, 4] * cos * cos * g).sum(axis=1)))
            if density >= self._threshold:
                return False
        self.drawn = np.vstack([self.drawn, mine])
        return True


class HideBehindDrawnShader(StrokeShader):
    """Hides the occluded vertices that a drawn stroke crossing this one covers.

    A bar passes behind other bars, some of which the density left out: where the bar in
    front is not drawn, the bar behind shows. A vertex is hidden when something occludes
    it (quantitative invisibility > 0) and a drawn sample that crosses the stroke (at more
    than 60 degrees) lies within ``radius`` pixels.

    Parameters
    ----------
    density : ParallelDensityLowerThanUP1D
        Whose drawn samples count.
    radius : float
        Pixels.
    """

    def __init__(self, density, radius):
        StrokeShader.__init__(self)
        self._density = density
        self._radius = float(radius)
        self._qi = QuantitativeInvisibilityF0D()

    def shade(self, stroke):
        q = self._density.drawn
        it = Interface0DIterator(stroke.stroke_vertices_begin())
        vertices = list(stroke)
        for k, sv in enumerate(vertices):
            if self._qi(it) > 0:
                a = vertices[max(k - 1, 0)].point
                b = vertices[min(k + 1, len(vertices) - 1)].point
                d = np.array([b[0] - a[0], b[1] - a[1]])
                n = np.hypot(d[0], d[1])
                near = np.hypot(q[:, 0] - sv.point[0], q[:, 1] - sv.point[1]) < self._radius
                if n > 0 and near.any():
                    cos = np.abs(q[near, 2] * d[0] + q[near, 3] * d[1]) / n
                    if (cos < 0.5).any():
                        sv.attribute.visible = False
            it.increment()


grid = ObjectNamesUP1D(("grid",))
outline = pyNatureUP1D(Nature.SILHOUETTE)
Operators.select(AndUP1D(AndUP1D(grid, outline), QuantitativeInvisibilityUP1D(0)))
# a bar's outline goes behind the bars in front of it: chain across those short gaps
Operators.bidirectional_chain(pyFillOcclusionsRelativeChainingIterator(0.3), NotUP1D(outline))
Operators.sort(pyLengthBP1D())
parallel = ParallelDensityLowerThanUP1D(0.002, 30.0)
shaders = [
    SamplingShader(2),
    ConstantThicknessShader(2.0),
    ConstantColorShader(0.0, 0.0, 0.0, 1.0),
    HideBehindDrawnShader(parallel, 5.0),
]
Operators.create(AndUP1D(DensityLowerThanUP1D(0.5, 2.0), parallel), shaders)
