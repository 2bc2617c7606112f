"""Fig. 12, layer 2 of 2: the same silhouettes parameterized per ViewEdge.

Grabli et al. (2004), §6 and Fig. 12 (see ``fig12_1_whole_chain.py``). The same chains as
layer 1, but the wavy detail, the colour ramp (green to purple) and the swelling width
start again on every ViewEdge: each visible segment between two view vertices (where the
line passes behind the front ball or comes out) swells and changes colour on its own, and
its wave starts afresh. Drawn 14 pixels outside the silhouette so that both
parameterizations show side by side.

Render both layers in one picture (from the repository root)::

    linework render /work/ref/scenes/twoballs.json -s styles/fig12_1_whole_chain.py \
        -s styles/fig12_2_per_viewedge.py -o docs/figures/fig12_parameterizations.png
"""

import math

from freestyle.chainingiterators import ChainSilhouetteIterator
from freestyle.functions import QuantitativeInvisibilityF0D
from freestyle.predicates import NotUP1D, TrueUP1D, pyNatureUP1D
from freestyle.shaders import SamplingShader
from freestyle.types import Interface0DIterator, Nature, Operators, StrokeShader
from mathutils import Vector


class ParameterizedDetailShader(StrokeShader):
    """A wavy detail, a colour ramp and a swelling width, all along one parameterization.

    With ``per_viewedge`` the parameter runs from 0 to 1 along each ViewEdge the stroke
    crosses (it starts again at every view vertex); otherwise along the whole stroke. The
    wave moves each vertex along the stroke normal by ``amplitude`` sin(2 pi s /
    ``wavelength``), s the arc length within the parameterized piece; the width is
    ``thickness`` sin(pi u) ** 0.5 plus a hairline, the colour goes from ``color_a`` to
    ``color_b`` with u.

    Parameters
    ----------
    per_viewedge : bool
    amplitude, wavelength, thickness : float
        Pixels.
    color_a, color_b : tuple of 3 floats
    offset : float
        Pixels the whole stroke is moved along its normal (to draw it beside another).
    """

    def __init__(self, per_viewedge, amplitude, wavelength, thickness, color_a, color_b,
                 offset=0.0):  # fmt: skip
        StrokeShader.__init__(self)
        self._per_viewedge = per_viewedge
        self._amplitude = amplitude
        self._wavelength = wavelength
        self._thickness = thickness
        self._a, self._b = color_a, color_b
        self._offset = offset

    def _pieces(self, vertices):
        """Index of the piece each vertex belongs to: one per ViewEdge, or one in all."""
        if not self._per_viewedge:
            return [0] * len(vertices)
        out, last, piece = [], None, -1
        for sv in vertices:
            fe = sv.fedge
            ident = (fe.viewedge.id.first, fe.viewedge.id.second) if fe is not None else last
            if ident != last or piece < 0:
                piece += 1
                last = ident
            out.append(piece)
        return out

    def shade(self, stroke):
        vertices = list(stroke)
        n = len(vertices)
        if n < 3:
            return
        pts = [(sv.point[0], sv.point[1]) for sv in vertices]
        s = [sv.curvilinear_abscissa for sv in vertices]
        pieces = self._pieces(vertices)
        start, end = {}, {}
        for k, piece in enumerate(pieces):
            start.setdefault(piece, s[k])
            end[piece] = s[k]
        moved = []
        for k, sv in enumerate(vertices):
            a = pts[max(k - 1, 0)]
            b = pts[min(k + 1, n - 1)]
            dx, dy = b[0] - a[0], b[1] - a[1]
            norm = math.hypot(dx, dy) or 1.0
            nx, ny = -dy / norm, dx / norm
            piece = pieces[k]
            local = s[k] - start[piece]
            span = end[piece] - start[piece]
            u = local / span if span > 0 else 0.0
            shift = self._offset + self._amplitude * math.sin(
                2 * math.pi * local / self._wavelength
            )
            moved.append((pts[k][0] + shift * nx, pts[k][1] + shift * ny))
            w = 0.4 + self._thickness * max(math.sin(math.pi * u), 0.0) ** 0.5
            sv.attribute.thickness = (w / 2, w / 2)
            sv.attribute.color = tuple(
                x + u * (y - x) for x, y in zip(self._a, self._b, strict=True)
            )
        for sv, p in zip(vertices, moved, strict=True):
            sv.point = Vector(p)
        stroke.update_length()


class HideOccludedShader(StrokeShader):
    """Hides the vertices that something occludes (quantitative invisibility > 0)."""

    def __init__(self):
        StrokeShader.__init__(self)
        self._qi = QuantitativeInvisibilityF0D()

    def shade(self, stroke):
        it = Interface0DIterator(stroke.stroke_vertices_begin())
        for sv in stroke:
            if self._qi(it) > 0:
                sv.attribute.visible = False
            it.increment()


silhouette = pyNatureUP1D(Nature.SILHOUETTE)
Operators.select(silhouette)
# the chains go on through hidden stretches: they cover the whole silhouette line
Operators.bidirectional_chain(ChainSilhouetteIterator(False), NotUP1D(silhouette))
shaders = [
    SamplingShader(2),
    ParameterizedDetailShader(True, 2.0, 36.0, 4.0, (0.1, 0.6, 0.2), (0.6, 0.1, 0.7), offset=-14.0),
    HideOccludedShader(),
]
Operators.create(TrueUP1D(), shaders)
