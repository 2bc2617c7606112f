"""``freestyle.utils``: helpers for style modules, and the context functions.

``ContextFunctions`` is a module-like namespace, as in Blender: the current time stamp, the
canvas size and border, user maps (``load_map`` / ``read_map_pixel``) and the view map's
density images. The other helpers work on strokes and their vertices; where Blender's
helpers read positions through its iterators, these read the stroke's arrays, so they also
accept linework's strokes of free vertices.
"""

from __future__ import annotations

import itertools
import math
import types as _types
from collections import namedtuple
from functools import lru_cache
from math import pi

import numpy as np

from linework.errors import StyleError
from linework.freestyle import functions as _functions
from linework.freestyle.functions import _Geom, integrate
from linework.freestyle.types import (
    Interface0DIterator,
    Material,
    Operators,
    Stroke,
    StrokeShader,
    StrokeVertexIterator,
)
from linework.style.context import current_context
from linework.style.vector import Vector

# --- ContextFunctions ------------------------------------------------------------------------


def _get_time_stamp():
    """The current time stamp (increases with every chaining operation)."""
    return int(current_context().time_stamp)


def _get_canvas_width():
    """The canvas (image) width in pixels."""
    return int(current_context().viewmap.width)


def _get_canvas_height():
    """The canvas (image) height in pixels."""
    return int(current_context().viewmap.height)


def _get_border():
    """The border (xmin, ymin, xmax, ymax): the whole canvas (linework has no render border)."""
    vm = current_context().viewmap
    return (0, 0, int(vm.width), int(vm.height))


def _load_map(file_name, map_name, num_levels=4, sigma=1.0):
    """Load an image (made grey) as a pyramid of ``num_levels`` levels (0: down to 1x1),
    each blurred by ``sigma`` pixels before halving, to read it with ``read_map_pixel``."""
    _functions.load_map(file_name, map_name, num_levels, sigma)


def _read_map_pixel(map_name, level, x, y):
    """A pixel of a loaded map (origin bottom left; 0 outside the image)."""
    return float(_functions.read_map_pixels(str(map_name), level, x, y))


def _pixel_args(level, x, y):
    try:
        return _functions._check_level(level), int(x), int(y)
    except (TypeError, ValueError):
        raise StyleError(f"pixel coordinates must be integers, got ({x!r}, {y!r})") from None


def _read_complete_view_map_pixel(level, x, y):
    """A pixel of the complete view-map density at a pyramid level (x, y: level-0 pixels)."""
    level, x, y = _pixel_args(level, x, y)
    vm = current_context().viewmap
    return float(_functions.read_view_map_pixels(vm, level, np.array([x]), np.array([y]))[0])


def _read_directional_view_map_pixel(orientation, level, x, y):
    """A pixel of a directional view-map density (orientation 0..3: E, NE, N, NW)."""
    orientation = _functions._check_orientation(orientation)
    level, x, y = _pixel_args(level, x, y)
    vm = current_context().viewmap
    out = _functions.read_view_map_pixels(vm, level, np.array([x]), np.array([y]), orientation)
    return float(out[0])


def _get_selected_fedge():
    """The FEdge selected in Blender's viewport: linework has none, so None."""
    return None


ContextFunctions = _types.ModuleType(
    "freestyle.utils.ContextFunctions",
    "Functions about the running style module's context (Blender's ContextFunctions).",
)
for _name, _f in {
    "get_time_stamp": _get_time_stamp,
    "get_canvas_width": _get_canvas_width,
    "get_canvas_height": _get_canvas_height,
    "get_border": _get_border,
    "load_map": _load_map,
    "read_map_pixel": _read_map_pixel,
    "read_complete_view_map_pixel": _read_complete_view_map_pixel,
    "read_directional_view_map_pixel": _read_directional_view_map_pixel,
    "get_selected_fedge": _get_selected_fedge,
}.items():
    _f.__name__ = _name
    setattr(ContextFunctions, _name, _f)
del _name, _f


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


# --- small values and types --------------------------------------------------------------------


_BoundedTriple = namedtuple("BoundedProperty", ("min", "max", "delta"))


class BoundedProperty(_BoundedTriple):
    """A (min, max, delta) triple for mapping values into [0, 1]; without a ``delta``, the
    distance between the two bounds."""

    __slots__ = ()

    def __new__(cls, minimum, maximum, delta=None):
        span = maximum - minimum if maximum >= minimum else minimum - maximum
        return _BoundedTriple.__new__(cls, minimum, maximum, span if delta is None else delta)

    def interpolate(self, val):
        """Where ``val`` lies between min and max, in [0, 1] (1 at max)."""
        if self.delta == 0:
            return 1.0 if val >= self.max else 0.0
        return 1.0 - bound(0.0, (self.max - val) / self.delta, 1.0)


def rgb_to_bw(r, g, b):
    """Grey intensity of a colour (weights 0.35, 0.45, 0.2, as Blender's)."""
    return 0.35 * r + 0.45 * g + 0.2 * b


def bound(lower, x, higher):
    """``x`` clamped to [lower, higher]."""
    if x <= lower:
        return lower
    if x >= higher:
        return higher
    return x


class BoundingBox:
    """An axis-aligned box of two 2D (or 3D) Vectors.

    Parameters
    ----------
    minimum, maximum : Vector
    """

    __slots__ = ("minimum", "maximum", "size", "corners")

    def __init__(self, minimum, maximum):
        if len(minimum) != len(maximum):
            raise StyleError(f"BoundingBox needs two vectors of one size, got {minimum}, {maximum}")
        self.minimum = minimum
        self.maximum = maximum
        self.size = len(minimum)
        self.corners = (minimum, maximum)

    def __repr__(self):
        return f"BoundingBox({self.minimum!r}, {self.maximum!r})"

    @classmethod
    def from_sequence(cls, sequence):
        """The box of a sequence of 2D or 3D points (its x and y extent)."""
        p = np.array([[v[0], v[1]] for v in sequence], float).reshape(-1, 2)
        if len(p) == 0:
            raise StyleError("BoundingBox.from_sequence needs at least one point")
        return cls(Vector(p.min(axis=0)), Vector(p.max(axis=0)))

    def inside(self, other):
        """Whether this box lies inside ``other``."""
        if self.size != other.size:
            raise StyleError("BoundingBox.inside needs two boxes of the same size")
        return (
            self.minimum.x >= other.minimum.x
            and self.minimum.y >= other.minimum.y
            and self.maximum.x <= other.maximum.x
            and self.maximum.y <= other.maximum.y
        )


class StrokeCollector(StrokeShader):
    """A shader that keeps every stroke it shades in ``strokes``."""

    def __init__(self):
        self.strokes = []

    def shade(self, stroke):
        self.strokes.append(stroke)


# --- strokes ---------------------------------------------------------------------------------


def get_strokes():
    """Every stroke made so far by the running style module, as a tuple."""
    return tuple(Operators.get_stroke_from_index(i) for i in range(Operators.get_strokes_size()))


def _stroke_points(stroke):
    if isinstance(stroke, Stroke):
        return np.asarray(stroke.points, float).reshape(-1, 2)
    return np.array([[v.point.x, v.point.y] for v in stroke], float).reshape(-1, 2)


def is_poly_clockwise(stroke):
    """Whether the stroke's polygon (closed if its ends are apart) turns clockwise."""
    p = _stroke_points(stroke)
    if len(p) < 2:
        return False
    a, b = p[:-1], p[1:]
    area2 = float(np.sum((b[:, 0] - a[:, 0]) * (a[:, 1] + b[:, 1])))
    if np.linalg.norm(p[0] - p[-1]) > 1e-3:
        # the closing edge, from the last vertex back to the first
        area2 += (p[0, 0] - p[-1, 0]) * (p[-1, 1] + p[0, 1])
    return area2 > 0


def get_object_name(stroke):
    """The name of the object the stroke's first vertex lies on (None if unknown)."""
    if len(stroke) == 0:
        return None
    fedge = getattr(stroke[0], "fedge", None)
    if fedge is None:
        return None
    return fedge.viewedge.viewshape.name


def material_from_fedge(fe):
    """The material of an FEdge: a smooth one's own; for a sharp one, the one of its two
    faces with the higher line priority (the left one on a tie). None for no FEdge."""
    if fe is None:
        return None
    if fe.is_smooth:
        return fe.material
    right, left = fe.material_right, fe.material_left
    return right if right.priority > left.priority else left


def bounding_box(stroke):
    """(min, max) 2D corners of the stroke's vertices, as Vectors."""
    p = _stroke_points(stroke)
    if len(p) == 0:
        raise StyleError("bounding_box of an empty stroke")
    return Vector(p.min(axis=0)), Vector(p.max(axis=0))


def _normal_from_points(prev, nxt):
    d = np.asarray(nxt, float) - np.asarray(prev, float)
    n = np.array([-d[1], d[0]])
    length = math.hypot(n[0], n[1])
    return Vector(n / length) if length > 0 else Vector((0.0, 0.0))


def normal_at_I0D(it):  # noqa: N802 - Blender's name
    """The unit 2D normal at the point ``it`` points to, from the actual point positions
    (the left normal of next - previous; at an end, of the segment there). Unlike
    :class:`~linework.freestyle.functions.Normal2DF0D` it ignores the underlying FEdges,
    so it follows a stroke whose vertices were moved."""
    g = _Geom.of(it, "normal_at_I0D")
    k, n = it._k, g.n
    if it.is_end:
        raise StyleError("normal_at_I0D: the iterator is at its end")
    if n < 2:
        return Vector((0.0, 0.0))
    lo, hi = max(k - 1, 0), min(k + 1, n - 1)
    p = g.xy(np.array([lo, hi]))
    return _normal_from_points(p[0], p[1])


def angle_x_normal(it):
    """The unsigned angle (radians) between the point's normal and the X axis."""
    n = normal_at_I0D(it)
    return abs(math.atan2(n[1], n[0]))


def curvature_from_stroke_vertex(svert):
    """The radial curvature (Kr) of the surface under a stroke vertex, interpolated between
    its two SVertices; None where the view map has no curvature there."""

    def kr(sv):
        c = getattr(sv, "curvatures", None) if sv is not None else None
        return None if c is None else c[4]

    k1 = kr(getattr(svert, "first_svertex", None))
    k2 = kr(getattr(svert, "second_svertex", None))
    if k1 is None:
        return k2
    if k2 is None:
        return k1
    return k1 + svert.t2d * (k2 - k1)


@lru_cache(maxsize=32)
def phase_to_direction(length):
    """``length`` pairs (phase, Vector((cos 2 pi phase, sin 2 pi phase))), the phases evenly
    spread over [0, 1]."""
    length = int(length)
    out = []
    for i in range(length):
        phase = i / (length - 1) if length > 1 else 0.0
        out.append((phase, Vector((math.cos(2 * pi * phase), math.sin(2 * pi * phase)))))
    return out


def getSquareSegmentDistance(p, p1, p2):  # noqa: N802 - Blender's name
    """Squared distance from point ``p`` to the segment [p1, p2] (2D)."""
    px, py = float(p[0]), float(p[1])
    x, y = float(p1[0]), float(p1[1])
    dx, dy = float(p2[0]) - x, float(p2[1]) - y
    if dx or dy:
        t = ((px - x) * dx + (py - y) * dy) / (dx * dx + dy * dy)
        if t > 1:
            x, y = float(p2[0]), float(p2[1])
        elif t > 0:
            x, y = x + dx * t, y + dy * t
    dx, dy = px - x, py - y
    return dx * dx + dy * dy


def simplifyDouglasPeucker(points, tolerance):  # noqa: N802 - Blender's name
    """The points kept by Douglas-Peucker simplification (``tolerance``: a squared
    distance), in order, as a tuple; the two ends are always kept."""
    points = list(points)
    n = len(points)
    if n < 3:
        return tuple(points)
    keep = [False] * n
    keep[0] = keep[-1] = True
    stack = [(0, n - 1)]
    while stack:
        first, last = stack.pop()
        best, index = 0.0, None
        for i in range(first + 1, last):
            d = getSquareSegmentDistance(points[i], points[first], points[last])
            if d > best:
                best, index = d, i
        if index is not None and best > tolerance:
            keep[index] = True
            stack.append((first, index))
            stack.append((index, last))
    return tuple(p for p, k in zip(points, keep, strict=True) if k)


def simplify(points, tolerance):
    """Douglas-Peucker simplification keeping points farther than ``tolerance`` (pixels)."""
    return simplifyDouglasPeucker(points, tolerance * tolerance)


def get_test_stroke():
    """A small stroke of six free vertices, for trying shaders and helpers."""
    pts = np.array([[1.0, 5.0], [1.0, 2.0], [6.0, 2.0], [7.0, 2.0], [2.0, 6.0], [2.0, 8.0]])
    n = len(pts)
    stroke = Stroke._from_points(None, np.full(n, -1), np.full(n, -1), np.zeros(n), pts)
    stroke.update_length()
    return stroke


# --- chaining --------------------------------------------------------------------------------


def get_chain_length(ve, orientation):
    """The 2D length of a given ViewEdge, as Blender documents (and computes: its walk
    stops at once, back at the edge it starts from); ``orientation`` does not change it."""
    return float(ve.length_2d)


def find_matching_vertex(id, it):  # noqa: A002 - Blender's argument name
    """The first element of ``it`` whose ``id`` is ``id``, or None."""
    return next((ve for ve in it if ve.id == id), None)


# --- iterating -------------------------------------------------------------------------------

_PAIRWISE_TYPES = (Stroke, StrokeVertexIterator)


def _items(iterable):
    """The elements of a stroke, or of a point iterator from its position, as a list."""
    if isinstance(iterable, Stroke):
        return list(iterable)
    if isinstance(iterable, Interface0DIterator):
        n = len(iterable._seq) if iterable._seq is not None else 0
        return [iterable._seq.item(k) for k in range(max(iterable._k, 0), n)]
    return None


def pairwise(iterable, types=_PAIRWISE_TYPES):
    """Consecutive pairs (previous, current) of an iterable (a stroke: its vertices)."""
    items = _items(iterable)
    if items is not None:
        return zip(items[:-1], items[1:], strict=True)
    a, b = itertools.tee(iterable)
    next(b, None)
    return zip(a, b, strict=False)


def tripplewise(iterable):
    """Consecutive triples (previous, current, next) of an iterable."""
    items = _items(iterable)
    if items is not None:
        return zip(items[:-2], items[1:-1], items[2:], strict=True)
    a, b, c = itertools.tee(iterable, 3)
    next(b, None)
    next(c, None)
    next(c, None)
    return zip(a, b, c, strict=False)


def iter_t2d_along_stroke(stroke):
    """The progress (arc length over length, in [0, 1]) at each vertex of the stroke."""
    s = np.asarray(stroke.curvilinear_abscissa() if isinstance(stroke, Stroke) else [], float)
    if not isinstance(stroke, Stroke):
        p = _stroke_points(stroke)
        s = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1))] if len(p) else s
    total = s[-1] if len(s) else 0.0
    t = np.minimum(s / total, 1.0) if total > 0 else np.zeros(len(s))
    yield from t.tolist()


def _stroke_3d(stroke):
    """(vertices, 3D positions (n, 3), view map) of a stroke."""
    verts = list(stroke)
    if isinstance(stroke, Stroke):
        g = _Geom(stroke._vertex_sequence())
        return verts, g.p3(np.arange(len(stroke))), g.vm
    p = np.array([list(v.point_3d) for v in verts], float).reshape(-1, 3)
    return verts, p, None


def _ranged(verts, distance, range_min, range_max, normfac):
    for v, d in zip(verts, distance.tolist(), strict=True):
        if range_min < d < range_max:
            yield v, (d - range_min) / normfac
        else:
            yield v, (0.0 if d <= range_min else 1.0)


def iter_distance_from_camera(stroke, range_min, range_max, normfac):
    """(vertex, t) for each vertex: its distance to the camera mapped to [0, 1] between
    ``range_min`` and ``range_max`` (``(d - range_min) / normfac`` inside)."""
    verts, p, vm = _stroke_3d(stroke)
    if vm is None:
        vm = current_context().viewmap
    # the points are in camera coordinates: the eye is the origin, the view runs down -z
    if vm.camera.is_orthographic:
        distance = -p[:, 2] if len(p) else np.zeros(0)
    else:
        distance = np.linalg.norm(p, axis=1)
    yield from _ranged(verts, distance, range_min, range_max, normfac)


def iter_distance_from_object(stroke, location, range_min, range_max, normfac):
    """(vertex, t) for each vertex: its distance to ``location`` mapped to [0, 1] between
    ``range_min`` and ``range_max``."""
    verts, p, _ = _stroke_3d(stroke)
    distance = np.linalg.norm(p - np.asarray(list(location)[:3], float), axis=1)
    yield from _ranged(verts, distance, range_min, range_max, normfac)


_MATERIAL_VALUES = {
    "LINE": lambda m: rgb_to_bw(*list(m.line)[:3]),
    "DIFF": lambda m: rgb_to_bw(*list(m.diffuse)[:3]),
    "SPEC": lambda m: rgb_to_bw(*list(m.specular)[:3]),
    "LINE_R": lambda m: m.line[0],
    "LINE_G": lambda m: m.line[1],
    "LINE_B": lambda m: m.line[2],
    "LINE_A": lambda m: m.line[3],
    "DIFF_R": lambda m: m.diffuse[0],
    "DIFF_G": lambda m: m.diffuse[1],
    "DIFF_B": lambda m: m.diffuse[2],
    "ALPHA": lambda m: m.diffuse[3],
    "SPEC_R": lambda m: m.specular[0],
    "SPEC_G": lambda m: m.specular[1],
    "SPEC_B": lambda m: m.specular[2],
    "SPEC_HARDNESS": lambda m: m.shininess,
}


def iter_material_value(stroke, func, attribute):
    """(vertex, value) for each vertex: one attribute of the material ``func`` gives there
    (``"LINE"``, ``"DIFF"``, ``"SPEC"`` as grey; ``"LINE_R"`` … ``"SPEC_HARDNESS"``). A
    point without material reads the default one."""
    get = _MATERIAL_VALUES.get(attribute)
    if get is None:
        raise StyleError(
            f"unexpected material attribute {attribute!r} (one of {', '.join(_MATERIAL_VALUES)})"
        )
    it = Interface0DIterator(stroke)
    for k, vertex in enumerate(_items(stroke) or list(stroke)):
        it._k = k
        material = func(it)
        yield vertex, get(material if material is not None else Material())


def iter_distance_along_stroke(stroke):
    """The arc length from the first vertex at each vertex (positions read once, at the
    start, so that a shader may move the vertices meanwhile)."""
    p = _stroke_points(stroke)
    if len(p) == 0:
        return
    yield from np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1))].tolist()


# --- stroke geometry -----------------------------------------------------------------------


def stroke_curvature(it):
    """The 2D curvature 1/R at each point from ``it`` on, R the radius of the circle through
    the point and its two neighbours (0 at the ends and where two points coincide). The
    iterator is moved along, on the point whose curvature is given."""
    g = _Geom.of(it, "stroke_curvature")
    for k in range(max(it._k, 0), g.n):
        it._k = k
        if k == 0 or k == g.n - 1:
            yield 0.0
            continue
        a, b, c = g.xy(np.array([k - 1, k, k + 1]))
        ab, bc, ac = b - a, c - b, a - c
        la, lb, lc = np.hypot(*ab), np.hypot(*bc), np.hypot(*ac)
        den = la * lb * lc
        area = 0.5 * (ab[0] * ac[1] - ab[1] * ac[0])
        yield abs(4.0 * area / den) if den > 0 else 0.0
    it._k = g.n


def stroke_normal(stroke):
    """The unit 2D normal at each vertex of a stroke, from its current vertex positions
    (computed as the generator is read, so a shader moving vertices sees them)."""
    n = len(stroke)
    for k in range(n):
        if n < 2:
            yield Vector((0.0, 0.0))
            continue
        p = stroke.points if isinstance(stroke, Stroke) else _stroke_points(stroke)
        yield _normal_from_points(p[max(k - 1, 0)], p[min(k + 1, n - 1)])


__all__ = [
    "BoundedProperty", "BoundingBox", "ContextFunctions", "Interface0DIterator", "Operators",
    "Stroke", "StrokeCollector", "StrokeShader", "StrokeVertexIterator", "Vector",
    "angle_x_normal", "bound", "bounding_box", "curvature_from_stroke_vertex",
    "find_matching_vertex", "getCurrentScene", "getSquareSegmentDistance", "get_chain_length",
    "get_object_name", "get_strokes", "get_test_stroke", "integrate", "is_poly_clockwise",
    "iter_distance_along_stroke", "iter_distance_from_camera", "iter_distance_from_object",
    "iter_material_value", "iter_t2d_along_stroke", "material_from_fedge", "normal_at_I0D",
    "pairwise", "phase_to_direction", "pi", "rgb_to_bw", "simplify", "simplifyDouglasPeucker",
    "stroke_curvature", "stroke_normal", "tripplewise",
]  # fmt: skip
