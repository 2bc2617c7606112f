"""Anchoring (Hsu & Lee 1994, §4.1, §5.4): parts of a picture that do not stretch.

A definition has length L and thickness T; an application along a path of length ℓ at width W
has the *aspect factor* ``r = (ℓ / W) / (L / T)``. Before the map the picture is laid out in a
box ``r·L`` long and ``T`` thick, and the map then scales that box by ``W / T`` in both
directions (``u = x' / (r L)``, ``v = y' / T``). How each point is laid out is its
*trajectory* in r:

* unanchored points stretch: ``(x, y) -> (r x, y)``;
* zeroth-order anchoring: the points of a part keep their aspect ratio and move with the
  part's anchor origin A: ``(x, y) -> (r A_x + (x − A_x), y)``. After the uniform ``W / T``
  scaling such a part has the same shape on any path length;
* n-th order anchoring from example instances: the user gives the picture (same structure,
  points moved) as it should look at aspect factors ``r_1 … r_n``. Every point's position is
  the degree-n polynomial in ``(r − 1)`` through the original (at r = 1) and the n instances;
  its coefficients (the *anchor origins*) are found by solving one small Vandermonde system,
  for all points at once;
* piecewise continuous anchoring: Catmull-Rom interpolation in r through the instances (the
  original at r = 1 included), the tangent at an instance being the slope between its two
  neighbours (one-sided at the ends).

Outside the range of the instances (the original included) ``outside`` decides:

* ``"stretch"`` (the default): the nearest end instance's layout is stretched along to the
  box, ``(x, y) -> (x r / r_end, y)``: the picture keeps the look of its most extreme
  instance and fills the path like an unanchored one, however far r goes (its sub-strokes
  keep that instance's width and shear, as unanchored ones do);
* ``"extend"``: the interpolant goes on: the polynomial itself (the paper's model; it grows
  like ``(r − 1)^n``, so features fly apart far out), or Catmull-Rom's end tangent (linear:
  points that stretch or follow a zeroth-order anchor in the end instances keep doing
  exactly that).

A sub-stroke's width w and shear φ are recorded as one more point, the *shear-width point*
``Q = E + w (cos φ t + sin φ n)`` (E the end of the sub-stroke's path, t its end tangent, n
that turned +90°): the line from E to Q has the width as its length and the shear as its
angle to the end tangent (§5.4). Q is anchored like any other point; after the layout the
width and shear are read back from E, t and Q. A sub-stroke that no anchoring reaches keeps
its width and shear.

Where a point is in a zeroth-order part and the definition also has instances, the part wins.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from linework.errors import DocumentError

INTERPOLATIONS = ("polynomial", "catmull_rom")
OUTSIDE = ("stretch", "extend")
_MAX_SHEAR = math.radians(89.0)  # a decoded shear stays short of the tangent


@dataclass
class AnchorPart:
    """A zeroth-order anchored part of a definition's picture.

    Parameters
    ----------
    origin : (float, float)
        The anchor origin A in definition coordinates (only ``A_x`` moves points).
    items : tuple of int or str
        Picture items in the part, by index or by ``PictureItem.id``.
    substrokes : tuple of int or str
        Sub-strokes in the part (their path and their shear-width point), by index or id.
    region : tuple, optional
        ``("circle", cx, cy, radius)`` or ``("box", x0, y0, x1, y1)``: every vertex and
        control point inside it (the paper's Anchor Tool circling part of the flesh).
    """

    origin: tuple
    items: tuple = ()
    substrokes: tuple = ()
    region: tuple | None = None

    def __post_init__(self):
        o = tuple(float(c) for c in self.origin)
        if len(o) != 2 or not all(math.isfinite(c) for c in o):
            raise DocumentError(f"anchor origin must be two finite numbers, got {self.origin!r}")
        self.origin = o
        self.items = tuple(self.items)
        self.substrokes = tuple(self.substrokes)
        if self.region is not None:
            self.region = _check_region(self.region)

    def to_json(self):
        out = {"origin": list(self.origin)}
        if self.items:
            out["items"] = list(self.items)
        if self.substrokes:
            out["substrokes"] = list(self.substrokes)
        if self.region is not None:
            out["region"] = {self.region[0]: list(self.region[1:])}
        return out

    @classmethod
    def from_json(cls, data, where="anchoring.parts[0]"):
        if not isinstance(data, dict) or "origin" not in data:
            raise DocumentError(f"{where} must be an object with an 'origin' [x, y]")
        extra = sorted(set(data) - {"origin", "items", "substrokes", "region"})
        if extra:
            raise DocumentError(f"{where}: unknown key {extra[0]!r} "
                                "(expected items, origin, region, substrokes)")
        region = data.get("region")
        if region is not None:
            if not isinstance(region, dict) or len(region) != 1:
                raise DocumentError(f"{where}.region must be {{'circle': [cx, cy, r]}} or "
                                    "{'box': [x0, y0, x1, y1]}")
            (kind, vals), = region.items()
            if not isinstance(vals, list):
                raise DocumentError(f"{where}.region.{kind} must be a list of numbers")
            region = (kind, *vals)
        try:
            return cls(tuple(data["origin"]), tuple(data.get("items", ())),
                       tuple(data.get("substrokes", ())), region)
        except (TypeError, ValueError) as exc:
            raise DocumentError(f"{where}: {exc}") from None
        except DocumentError as exc:
            raise DocumentError(f"{where}: {exc}") from None


def _check_region(region):
    kind = region[0]
    vals = tuple(region[1:])
    need = {"circle": 3, "box": 4}
    if kind not in need:
        raise DocumentError(f"anchor region must be a circle or a box, got {kind!r}")
    if len(vals) != need[kind] or not all(isinstance(v, int | float)
                                          and not isinstance(v, bool)
                                          and math.isfinite(v) for v in vals):
        raise DocumentError(f"anchor region {kind} needs {need[kind]} finite numbers")
    vals = tuple(float(v) for v in vals)
    if kind == "circle" and not vals[2] > 0:
        raise DocumentError("anchor region circle needs a positive radius")
    if kind == "box":
        x0, y0, x1, y1 = vals
        vals = (min(x0, x1), min(y0, y1), max(x0, x1), max(y0, y1))
    return (kind, *vals)


@dataclass
class SubStrokeShape:
    """The geometry of a sub-stroke application that anchoring moves.

    Attributes
    ----------
    ctrl : ndarray of shape (K, 4, 2)
        The application path's segments as cubics (lines with inner points at thirds).
    is_line : ndarray of shape (K,), bool
    closed : bool
    width : float
        In definition units.
    shear : float
        Radians.
    """

    ctrl: np.ndarray
    is_line: np.ndarray
    closed: bool
    width: float
    shear: float


@dataclass
class Instance:
    """The picture as it should look at aspect factor ``aspect`` (same structure, moved).

    Parameters
    ----------
    aspect : float
        The aspect factor r of this instance (positive, not 1: r = 1 is the picture itself).
    items : list of list of SubPath
        Per picture item, its sub-paths, laid out in the box ``aspect·L`` long.
    substrokes : list of SubStrokeShape
        Per sub-stroke, its path, width and shear there.
    """

    aspect: float
    items: list
    substrokes: list = field(default_factory=list)

    def __post_init__(self):
        a = float(self.aspect)
        if not (a > 0 and math.isfinite(a)):
            raise DocumentError(f"an anchoring instance needs a positive aspect, got "
                                f"{self.aspect!r}")
        self.aspect = a


@dataclass
class Anchoring:
    """How a definition's points move with the aspect factor.

    Parameters
    ----------
    parts : list of AnchorPart
        Zeroth-order anchored parts (the first part that holds a point decides).
    instances : list of Instance
        Example instances for n-th order (``interpolation="polynomial"``: degree n for n
        instances) or piecewise continuous (``"catmull_rom"``) anchoring.
    interpolation : {"polynomial", "catmull_rom"}
    outside : {"stretch", "extend"}
        Beyond the instances' range of aspect factors: stretch the nearest end instance, or
        extend the interpolant (see the module docstring).
    """

    parts: list = field(default_factory=list)
    instances: list = field(default_factory=list)
    interpolation: str = "polynomial"
    outside: str = "stretch"

    def __post_init__(self):
        if self.interpolation not in INTERPOLATIONS:
            raise DocumentError(f"unknown anchoring interpolation {self.interpolation!r} "
                                f"(expected {' or '.join(INTERPOLATIONS)})")
        if self.outside not in OUTSIDE:
            raise DocumentError(f"anchoring outside must be stretch or extend, got "
                                f"{self.outside!r}")
        aspects = [1.0] + [i.aspect for i in self.instances]
        if len(set(aspects)) != len(aspects):
            raise DocumentError("anchoring instances need distinct aspects, none of them 1 "
                                f"(got {', '.join(f'{a:g}' for a in aspects[1:])})")

    @property
    def order(self):
        """Degree of the instance polynomial (0 with no instances)."""
        return len(self.instances)

    def __bool__(self):
        return bool(self.parts or self.instances)


# -- geometry of a definition as one point array ----------------------------------------------


def shear_width_point(ctrl, width, shear):
    """The shear-width point Q of a sub-stroke path (§5.4).

    Parameters
    ----------
    ctrl : ndarray of shape (K, 4, 2)
    width : float
    shear : float
        Radians.

    Returns
    -------
    ndarray of shape (2,)
    """
    end, t = _end_frame(ctrl)
    n = np.array([-t[1], t[0]])
    return end + width * (math.cos(shear) * t + math.sin(shear) * n)


def read_shear_width(ctrl, q):
    """Width and shear (radians) that the shear-width point ``q`` records for ``ctrl``."""
    end, t = _end_frame(ctrl)
    rel = np.asarray(q, float) - end
    width = float(np.hypot(rel[0], rel[1]))
    shear = math.atan2(t[0] * rel[1] - t[1] * rel[0], t[0] * rel[0] + t[1] * rel[1])
    return width, float(np.clip(shear, -_MAX_SHEAR, _MAX_SHEAR))


def _end_frame(ctrl):
    c = ctrl[-1]
    end = c[3]
    # the end tangent of a cubic is c3 − c2; fall back on earlier control points if they meet
    for k in (2, 1, 0):
        d = end - c[k]
        n = float(np.hypot(d[0], d[1]))
        if n > 0:
            return end, d / n
    return end, np.array([1.0, 0.0])


@dataclass
class _Points:
    """Every vertex and control point of a picture and its sub-strokes, in one array."""

    xy: np.ndarray  # (N, 2)
    item: np.ndarray  # (N,) item index, -1 for sub-stroke points
    sub: np.ndarray  # (N,) sub-stroke index, -1 for item points
    sw: np.ndarray  # (N,) bool: a shear-width point
    item_sizes: list  # per item, per sub-path: number of segments
    sub_sizes: list  # per sub-stroke: number of segments


def gather(items, substrokes):
    """Flatten item sub-paths and sub-stroke shapes into one point array.

    Parameters
    ----------
    items : list of list of SubPath
    substrokes : list of SubStrokeShape

    Returns
    -------
    _Points
        Item control points first (4 per segment), then the sub-strokes' control points,
        then one shear-width point per sub-stroke.
    """
    chunks, item_ix, sub_ix = [], [], []
    item_sizes = []
    for i, subpaths in enumerate(items):
        sizes = []
        for sp in subpaths:
            c = np.asarray(sp.ctrl, float).reshape(-1, 2)
            chunks.append(c)
            item_ix.append(np.full(len(c), i))
            sub_ix.append(np.full(len(c), -1))
            sizes.append(len(sp.ctrl))
        item_sizes.append(sizes)
    sub_sizes = []
    for j, s in enumerate(substrokes):
        c = np.asarray(s.ctrl, float).reshape(-1, 2)
        chunks.append(c)
        item_ix.append(np.full(len(c), -1))
        sub_ix.append(np.full(len(c), j))
        sub_sizes.append(len(s.ctrl))
    sw = [shear_width_point(s.ctrl, s.width, s.shear) for s in substrokes]
    n_sw = len(sw)
    if n_sw:
        chunks.append(np.array(sw))
        item_ix.append(np.full(n_sw, -1))
        sub_ix.append(np.arange(n_sw))
    xy = np.concatenate(chunks) if chunks else np.zeros((0, 2))
    item = np.concatenate(item_ix) if chunks else np.zeros(0, int)
    sub = np.concatenate(sub_ix) if chunks else np.zeros(0, int)
    is_sw = np.zeros(len(xy), bool)
    if n_sw:
        is_sw[-n_sw:] = True
    return _Points(xy, item, sub, is_sw, item_sizes, sub_sizes)


def _same_structure(base, inst, where):
    if len(inst.item_sizes) != len(base.item_sizes):
        raise DocumentError(f"{where}: it has {len(inst.item_sizes)} picture items, the "
                            f"picture {len(base.item_sizes)} (an instance moves the picture's "
                            "points, it keeps its structure)")
    for k, (a, b) in enumerate(zip(base.item_sizes, inst.item_sizes, strict=True)):
        if a != b:
            raise DocumentError(f"{where}: item {k} has sub-paths of {b} segments, the picture "
                                f"{a} (outlined strokes change with the shape: anchor fills "
                                "or cosmetic strokes)")
    if inst.sub_sizes != base.sub_sizes:
        raise DocumentError(f"{where}: its sub-strokes have {inst.sub_sizes} segments, the "
                            f"picture's {base.sub_sizes}")


# -- trajectories -----------------------------------------------------------------------------


def polynomial_coefficients(aspects, positions):
    """Coefficients of the degree-n polynomials in ``(r − 1)`` through given positions.

    Parameters
    ----------
    aspects : ndarray of shape (n + 1,)
        Distinct aspect factors (the original's 1 among them).
    positions : ndarray of shape (n + 1, N, 2)
        Every point's position at each aspect factor.

    Returns
    -------
    ndarray of shape (n + 1, N, 2)
        ``c[k]`` multiplies ``(r − 1)^k``; ``c[1:]`` are the anchor origins.
    """
    a = np.asarray(aspects, float) - 1.0
    vander = a[:, None] ** np.arange(len(a))[None, :]
    q = np.asarray(positions, float)
    flat = np.linalg.solve(vander, q.reshape(len(a), -1))  # all points, both coordinates
    return flat.reshape(q.shape)


def eval_polynomial(coeffs, r):
    """Positions at aspect factor ``r`` (Horner), coefficients of shape (n + 1, N, 2)."""
    x = float(r) - 1.0
    out = coeffs[-1].copy()
    for c in coeffs[-2::-1]:
        out = out * x + c
    return out


def catmull_rom(aspects, positions, r):
    """Piecewise cubic (Catmull-Rom in r) through positions at sorted aspect factors.

    Parameters
    ----------
    aspects : ndarray of shape (m,)
        Strictly increasing.
    positions : ndarray of shape (m, N, 2)
    r : float

    Returns
    -------
    ndarray of shape (N, 2)
        Exactly ``positions[k]`` at ``r = aspects[k]``; linear along the end tangent
        outside ``[aspects[0], aspects[-1]]``.
    """
    rk = np.asarray(aspects, float)
    p = np.asarray(positions, float)
    m = len(rk)
    if m == 1:
        return p[0].copy()
    tan = np.empty_like(p)
    tan[0] = (p[1] - p[0]) / (rk[1] - rk[0])
    tan[-1] = (p[-1] - p[-2]) / (rk[-1] - rk[-2])
    if m > 2:
        tan[1:-1] = (p[2:] - p[:-2]) / (rk[2:] - rk[:-2])[:, None, None]
    r = float(r)
    if r <= rk[0]:
        return p[0] + (r - rk[0]) * tan[0]
    if r >= rk[-1]:
        return p[-1] + (r - rk[-1]) * tan[-1]
    i = int(np.searchsorted(rk, r, side="right")) - 1
    h = rk[i + 1] - rk[i]
    t = (r - rk[i]) / h
    h00 = 2 * t**3 - 3 * t**2 + 1
    h10 = t**3 - 2 * t**2 + t
    h01 = -2 * t**3 + 3 * t**2
    h11 = t**3 - t**2
    return h00 * p[i] + h10 * h * tan[i] + h01 * p[i + 1] + h11 * h * tan[i + 1]


def _selected(part, pts, item_ids, sub_ids, where):
    """Points of the picture that ``part`` holds, shape (N,) bool."""
    sel = np.zeros(len(pts.xy), bool)
    for ref in part.items:
        sel |= np.isin(pts.item, _indices(ref, item_ids, "item", where))
    for ref in part.substrokes:
        sel |= np.isin(pts.sub, _indices(ref, sub_ids, "sub-stroke", where))
    if part.region is not None:
        kind, *v = part.region
        x, y = pts.xy[:, 0], pts.xy[:, 1]
        if kind == "circle":
            inside = (x - v[0]) ** 2 + (y - v[1]) ** 2 <= v[2] ** 2
        else:
            inside = (x >= v[0]) & (x <= v[2]) & (y >= v[1]) & (y <= v[3])
        # a sub-stroke is one thing: its shear-width point follows its path's end
        sel |= inside & ~pts.sw
        for j in np.unique(pts.sub[inside & (pts.sub >= 0) & ~pts.sw]):
            end = np.flatnonzero((pts.sub == j) & ~pts.sw)[-1]
            if inside[end]:
                sel |= pts.sw & (pts.sub == j)
    return sel


def _indices(ref, ids, what, where):
    """The indices ``ref`` names: itself (an index) or every one with that id."""
    if isinstance(ref, bool):
        raise DocumentError(f"{where}: {what} {ref!r} is neither an index nor an id")
    if isinstance(ref, int):
        if not 0 <= ref < len(ids):
            raise DocumentError(f"{where}: there is no {what} {ref} (the definition has "
                                f"{len(ids)})")
        return [ref]
    found = [k for k, i in enumerate(ids) if i == ref]
    if not found:
        raise DocumentError(f"{where}: no {what} has the id {ref!r}")
    return found


@dataclass
class Layout:
    """A definition's geometry laid out in the box ``aspect·L`` long.

    Attributes
    ----------
    aspect : float
    items : list of list of (ctrl, is_line, closed)
        Per picture item, per sub-path: ctrl of shape (K, 4, 2).
    substrokes : list of SubStrokeShape
    """

    aspect: float
    items: list
    substrokes: list


def layout(anchoring, items, substrokes, r, item_ids=(), sub_ids=(), covered_items=None,
           where="anchoring"):
    """Lay a picture out at aspect factor ``r`` (see the module docstring).

    Parameters
    ----------
    anchoring : Anchoring or None
    items : list of list of SubPath
        The picture items' sub-paths in definition coordinates.
    substrokes : list of SubStrokeShape
    r : float
        Aspect factor.
    item_ids, sub_ids : sequence of str or None
        Ids for selection by name.
    covered_items : int, optional
        How many leading items the instances describe (the rest stretch); all by default.

    Returns
    -------
    Layout
    """
    r = float(r)
    pts = gather(items, substrokes)
    xy = pts.xy
    out = np.column_stack([r * xy[:, 0], xy[:, 1]])  # unanchored points stretch
    anchored = np.zeros(len(xy), bool)
    if anchoring is not None and anchoring.instances:
        n_cov = len(items) if covered_items is None else int(covered_items)
        cov = (pts.item < n_cov) | (pts.sub >= 0)
        base = gather(items[:n_cov], substrokes)
        positions = [base.xy]
        for k, inst in enumerate(anchoring.instances):
            ip = gather(inst.items, inst.substrokes)
            _same_structure(base, ip, f"{where}.instances[{k}] (aspect {inst.aspect:g})")
            positions.append(ip.xy)
        aspects = np.array([1.0] + [i.aspect for i in anchoring.instances])
        pos = np.stack(positions)
        r_at = r
        if anchoring.outside == "stretch":
            r_at = float(np.clip(r, aspects.min(), aspects.max()))
        if anchoring.interpolation == "polynomial":
            moved = eval_polynomial(polynomial_coefficients(aspects, pos), r_at)
        else:
            order = np.argsort(aspects)
            moved = catmull_rom(aspects[order], pos[order], r_at)
        if r_at != r:
            # the end instance, stretched along to the box; its sub-strokes keep their width
            # and shear there (their shear-width points keep their place from the path end)
            q = np.flatnonzero(base.sw)
            ends = np.array([np.flatnonzero((base.sub == j) & ~base.sw)[-1]
                             for j in base.sub[q]], dtype=int)
            rel = moved[q] - moved[ends]
            moved[:, 0] *= r / r_at
            moved[q] = moved[ends] + rel
        out[cov] = moved
        anchored |= cov
    if anchoring is not None and anchoring.parts:
        taken = np.zeros(len(xy), bool)
        for k, part in enumerate(anchoring.parts):
            sel = _selected(part, pts, list(item_ids), list(sub_ids), f"{where}.parts[{k}]")
            sel &= ~taken
            ax = part.origin[0]
            out[sel, 0] = xy[sel, 0] + (r - 1.0) * ax
            out[sel, 1] = xy[sel, 1]
            taken |= sel
        anchored |= taken
    return _scatter(out, anchored, pts, items, substrokes, r)


def _scatter(out, anchored, pts, items, substrokes, r):
    """The laid-out point array back into items and sub-stroke shapes."""
    k = 0
    laid_items = []
    for subpaths in items:
        laid = []
        for sp in subpaths:
            n = 4 * len(sp.ctrl)
            c = out[k:k + n].reshape(-1, 4, 2)
            laid.append((_thirds(c, sp.is_line), sp.is_line, sp.closed))
            k += n
        laid_items.append(laid)
    laid_subs = []
    shapes = []
    for s in substrokes:
        n = 4 * len(s.ctrl)
        shapes.append(_thirds(out[k:k + n].reshape(-1, 4, 2), s.is_line))
        k += n
    for j, (s, c) in enumerate(zip(substrokes, shapes, strict=True)):
        q_index = k + j
        if anchored[q_index]:
            width, shear = read_shear_width(c, out[q_index])
        else:
            width, shear = s.width, s.shear
        laid_subs.append(SubStrokeShape(c, s.is_line, s.closed, width, shear))
    return Layout(r, laid_items, laid_subs)


def _thirds(ctrl, is_line):
    """Lines keep their inner control points at thirds of their (moved) ends."""
    c = ctrl.copy()
    if np.any(is_line):
        a, b = c[is_line, 0], c[is_line, 3]
        c[is_line, 1] = a + (b - a) / 3.0
        c[is_line, 2] = a + 2.0 * (b - a) / 3.0
    return c


def anchor_origins(anchoring, items, substrokes=()):
    """The anchor origins the system computes from the instances (§5.4).

    Returns
    -------
    ndarray of shape (n, N, 2)
        ``[k − 1]`` multiplies ``(r − 1)^k`` for k = 1 … n, per point in :func:`gather`'s
        order; empty for no instances.
    """
    base = gather(items, list(substrokes))
    if anchoring is None or not anchoring.instances:
        return np.zeros((0, len(base.xy), 2))
    pos = [base.xy] + [gather(i.items, i.substrokes).xy for i in anchoring.instances]
    aspects = [1.0] + [i.aspect for i in anchoring.instances]
    return polynomial_coefficients(aspects, np.stack(pos))[1:]


# -- the aspect factor ------------------------------------------------------------------------


def mean_width(width, default):
    """Mean stroke width over the stroke (a number, ``(u, w)`` knots or a callable of u)."""
    if width is None:
        return float(default)
    if callable(width):
        u = np.linspace(0.0, 1.0, 257)
        return float(np.mean(np.abs(np.asarray(width(u), float))))
    if np.isscalar(width):
        return abs(float(width))
    k = np.asarray(width, float)
    order = np.argsort(k[:, 0], kind="stable")
    u = np.linspace(0.0, 1.0, 257)
    return float(np.mean(np.abs(np.interp(u, k[order, 0], k[order, 1]))))


def aspect_factor(length, thickness, path_length, width):
    """``r = (ℓ / W) / (L / T)`` for a path ``path_length`` long at mean width ``width``."""
    if not width > 0:
        raise DocumentError(f"anchoring needs a positive stroke width, got {width!r}")
    return (float(path_length) / float(width)) / (float(length) / float(thickness))


# -- JSON -------------------------------------------------------------------------------------


def anchoring_to_json(anchoring):
    """A JSON-ready dict of an :class:`Anchoring` (instances as path data, lossless)."""
    from linework.skeletal.definition import SubPath

    out = {}
    if anchoring.interpolation != "polynomial":
        out["interpolation"] = anchoring.interpolation
    if anchoring.outside != "stretch":
        out["outside"] = anchoring.outside
    if anchoring.parts:
        out["parts"] = [p.to_json() for p in anchoring.parts]
    if anchoring.instances:
        out["instances"] = [
            {"aspect": inst.aspect,
             "items": [" ".join(sp.d() for sp in subs) for subs in inst.items],
             **({"substrokes": [{"d": SubPath(s.ctrl, s.is_line, s.closed).d(),
                                 "width": s.width, "shear": math.degrees(s.shear)}
                                for s in inst.substrokes]} if inst.substrokes else {})}
            for inst in anchoring.instances
        ]
    return out


def anchoring_from_json(data, where="anchoring"):
    """Inverse of :func:`anchoring_to_json`; every mistake names its place."""
    from linework.skeletal.definition import _subpaths_from_d

    if not isinstance(data, dict):
        raise DocumentError(f"{where} must be an object")
    extra = sorted(set(data) - {"interpolation", "outside", "parts", "instances"})
    if extra:
        raise DocumentError(f"{where}: unknown key {extra[0]!r} "
                            "(expected instances, interpolation, outside, parts)")
    parts_data = data.get("parts", [])
    inst_data = data.get("instances", [])
    if not isinstance(parts_data, list) or not isinstance(inst_data, list):
        raise DocumentError(f"{where}: parts and instances must be lists")
    parts = [AnchorPart.from_json(p, f"{where}.parts[{k}]") for k, p in enumerate(parts_data)]
    instances = []
    for k, inst in enumerate(inst_data):
        at = f"{where}.instances[{k}]"
        if not isinstance(inst, dict) or "aspect" not in inst:
            raise DocumentError(f"{at} must be an object with an 'aspect'")
        extra = sorted(set(inst) - {"aspect", "items", "substrokes"})
        if extra:
            raise DocumentError(f"{at}: unknown key {extra[0]!r} "
                                "(expected aspect, items, substrokes)")
        aspect = inst["aspect"]
        if isinstance(aspect, bool) or not isinstance(aspect, int | float):
            raise DocumentError(f"{at}.aspect must be a number")
        items = []
        for j, d in enumerate(inst.get("items", [])):
            if not isinstance(d, str):
                raise DocumentError(f"{at}.items[{j}] must be SVG path data")
            try:
                items.append(_subpaths_from_d(d))
            except DocumentError as exc:
                raise DocumentError(f"{at}.items[{j}]: {str(exc).rstrip(': ')}") from None
        subs = []
        for j, s in enumerate(inst.get("substrokes", [])):
            if not isinstance(s, dict) or "d" not in s or "width" not in s:
                raise DocumentError(f"{at}.substrokes[{j}] needs 'd' and 'width'")
            try:
                sp = _subpaths_from_d(s["d"])
            except DocumentError as exc:
                raise DocumentError(f"{at}.substrokes[{j}]: {str(exc).rstrip(': ')}") from None
            if len(sp) != 1:
                raise DocumentError(f"{at}.substrokes[{j}].d must be one sub-path")
            subs.append(SubStrokeShape(sp[0].ctrl, sp[0].is_line, sp[0].closed,
                                       float(s["width"]),
                                       math.radians(float(s.get("shear", 0.0)))))
        try:
            instances.append(Instance(float(aspect), items, subs))
        except DocumentError as exc:
            raise DocumentError(f"{at}: {exc}") from None
    try:
        return Anchoring(parts, instances, data.get("interpolation", "polynomial"),
                         data.get("outside", "stretch"))
    except DocumentError as exc:
        raise DocumentError(f"{where}: {exc}") from None


__all__ = ["INTERPOLATIONS", "OUTSIDE", "AnchorPart", "Anchoring", "Instance", "Layout",
           "SubStrokeShape", "anchor_origins", "anchoring_from_json", "anchoring_to_json",
           "aspect_factor", "catmull_rom", "eval_polynomial", "gather", "layout", "mean_width",
           "polynomial_coefficients", "read_shear_width", "shear_width_point"]
