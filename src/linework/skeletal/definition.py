"""Stroke definitions: a picture with a reference backbone and a reference thickness (§5.2).

The picture is stored in *definition coordinates*: the reference backbone runs from (0, 0) to
(L, 0) and the reference thickness T is measured across it. A point (x, y) there has the
parametric coordinates ``u = x / L`` (along) and ``v = y / T`` (across, the reference band being
``v`` in [−1/2, 1/2], positive to the left, i.e. on the side the backbone's direction turned
+90° points to, the same handedness as the path's normal).

From SVG: every shape is read with svgelements, its transforms flattened into its coordinates.
The backbone is the element with id ``backbone`` (its first and last points); the thickness is
its ``data-thickness`` attribute or the length of an element with id ``thickness``. The
backbone's placement is the definition box's transform (rotation, translation and uniform
scale); an explicit ``box`` matrix (3×3, perspective allowed) may be given instead, and its
inverse is applied to every vertex and control point before the parametric coordinates are
recorded, as the paper does. The picture's own strokes are outlined into filled paths (their
width then deforms with the flesh) unless the shape is marked cosmetic
(``vector-effect="non-scaling-stroke"`` or ``data-cosmetic="true"``).
"""

from __future__ import annotations

import io
import json
import math
from dataclasses import dataclass, field
from pathlib import Path as FsPath

import numpy as np

from linework.errors import DocumentError
from linework.skeletal.path import parse_subpaths

FORMAT = "linework.skeletal-definition"
# what a definition file keeps of ``meta``: the marks' guides (``[g0, g1]``, the parts of the
# picture before g0 and after g1 keep their shape) and key colour (for hue shift)
_JSON_META = ("guides", "key_color")


@dataclass
class SubPath:
    """One sub-path of a picture item in definition coordinates.

    Attributes
    ----------
    ctrl : ndarray of shape (K, 4, 2)
        Segments as cubic Béziers (lines with their inner control points at thirds).
    is_line : ndarray of shape (K,), bool
    closed : bool
    """

    ctrl: np.ndarray
    is_line: np.ndarray
    closed: bool

    def d(self):
        """SVG path data, lossless (``repr`` floats)."""
        if len(self.ctrl) == 0:
            return ""
        out = [f"M{_f(self.ctrl[0, 0, 0])},{_f(self.ctrl[0, 0, 1])}"]
        for c, line in zip(self.ctrl, self.is_line, strict=True):
            if line:
                out.append(f"L{_f(c[3, 0])},{_f(c[3, 1])}")
            else:
                out.append("C" + " ".join(f"{_f(p[0])},{_f(p[1])}" for p in c[1:]))
        if self.closed:
            out.append("Z")
        return " ".join(out)


def _f(x):
    return repr(float(x))


@dataclass
class PictureItem:
    """A filled shape (outlined strokes included) or a cosmetic stroke of the picture."""

    subpaths: list
    fill: str | None = "#000000"
    fill_rule: str = "nonzero"
    stroke: str | None = None
    stroke_width: float = 0.0
    cosmetic: bool = False
    opacity: float = 1.0

    def d(self):
        return " ".join(sp.d() for sp in self.subpaths)


@dataclass
class StrokeDefinition:
    """A picture with a reference backbone of length ``length`` and thickness ``thickness``.

    Parameters
    ----------
    items : list of PictureItem
        In definition coordinates (backbone from (0, 0) to (length, 0)).
    length : float
        Reference backbone length L.
    thickness : float
        Reference thickness T.
    name : str
    """

    items: list
    length: float
    thickness: float
    name: str = "stroke"
    meta: dict = field(default_factory=dict)

    def __post_init__(self):
        if not (self.length > 0 and math.isfinite(self.length)):
            raise DocumentError(f"definition {self.name!r}: backbone length must be positive")
        if not (self.thickness > 0 and math.isfinite(self.thickness)):
            raise DocumentError(f"definition {self.name!r}: thickness must be positive")

    # -- parametric coordinates -----------------------------------------------------------

    def uv(self, xy):
        """Parametric coordinates of definition points, shape (..., 2) -> (..., 2)."""
        xy = np.asarray(xy, dtype=np.float64)
        return xy / np.array([self.length, self.thickness])

    def extent(self):
        """How far the picture reaches left and right of the backbone, in thicknesses."""
        ys = [sp.ctrl[..., 1].ravel() for it in self.items for sp in it.subpaths]
        if not ys:
            return 0.5, 0.5
        y = np.concatenate(ys) / self.thickness
        return max(0.5, float(y.max())), max(0.5, float(-y.min()))

    # -- building -----------------------------------------------------------------------------

    @classmethod
    def from_svg(cls, source, name=None, backbone="backbone", box=None, length=None,
                 thickness=None, outline_strokes=True):
        """Read a definition from SVG text or a file.

        Parameters
        ----------
        source : str or os.PathLike
            SVG text, or the path of an SVG file.
        backbone : str
            Id of the backbone element (ignored when ``box`` is given).
        box : array_like of shape (3, 3), optional
            Definition-box transform (definition coordinates -> picture coordinates,
            homogeneous, perspective allowed). Needs ``length`` and ``thickness``.
        length, thickness : float, optional
            Override the backbone length and reference thickness.

        Raises
        ------
        DocumentError
            Malformed SVG, no backbone, no thickness.
        """
        import svgelements as se

        text, label = _read_source(source)
        try:
            doc = se.SVG.parse(io.StringIO(text), reify=True)
        except Exception as exc:  # svgelements/ElementTree raise many types on bad XML
            first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
            raise DocumentError(f"{label}: malformed SVG: {first}") from None
        name = name or (FsPath(label).stem if label != "<svg text>" else "stroke")
        shapes = [e for e in doc.elements() if isinstance(e, se.Shape)]
        bb = None if box is not None else next((e for e in shapes if e.id == backbone), None)
        th_el = next((e for e in shapes if e.id == "thickness"), None)
        if box is None and bb is None:
            raise DocumentError(
                f"{label}: stroke definition has no backbone "
                f"(no element with id {backbone!r} and no box transform)"
            )
        if box is not None:
            h = np.asarray(box, dtype=np.float64)
            if h.shape != (3, 3):
                raise DocumentError(f"{label}: the box transform must be a 3x3 matrix")
            if length is None or thickness is None:
                raise DocumentError(f"{label}: a box transform needs length and thickness")
            try:
                hinv = np.linalg.inv(h)
            except np.linalg.LinAlgError:
                raise DocumentError(f"{label}: the box transform is singular") from None
            scale = math.sqrt(abs(np.linalg.det(h[:2, :2]))) or 1.0
            ref_len = float(length)
            ref_th = float(thickness)
        else:
            pts = _points(bb)
            if len(pts) < 2 or np.allclose(pts[0], pts[-1], rtol=0, atol=0):
                raise DocumentError(f"{label}: the backbone element has no length")
            a, b = pts[0], pts[-1]
            ref_len = float(np.linalg.norm(b - a)) if length is None else float(length)
            e1 = (b - a) / np.linalg.norm(b - a)
            e2 = np.array([-e1[1], e1[0]])
            # definition coords -> picture coords: x e1 + y e2 + a; inverse is its transpose
            h = np.array([[e1[0], e2[0], a[0]], [e1[1], e2[1], a[1]], [0, 0, 1.0]])
            hinv = np.linalg.inv(h)
            scale = 1.0
            if thickness is not None:
                ref_th = float(thickness)
            elif bb.values.get("data-thickness") is not None:
                try:
                    t_local = float(bb.values.get("data-thickness"))
                except ValueError:
                    raise DocumentError(f"{label}: data-thickness is not a number") from None
                # in the backbone's own units: scale by how much its transforms stretched it
                ref_th = t_local * _local_scale(bb, float(np.linalg.norm(b - a)))
            elif th_el is not None:
                tp = _points(th_el)
                ref_th = float(np.linalg.norm(tp[-1] - tp[0]))
            else:
                raise DocumentError(
                    f"{label}: stroke definition has no reference thickness "
                    "(data-thickness on the backbone or an element with id 'thickness')"
                )
        items = []
        for e in shapes:
            if e is bb or e is th_el:
                continue
            items.extend(_items_from_shape(e, hinv, scale, outline_strokes, label))
        return cls(items, ref_len, ref_th, name=name)

    # -- JSON ------------------------------------------------------------------------------------

    def to_json(self):
        """A JSON-ready dict; the picture is stored inline as path data."""
        return {
            "format": FORMAT,
            "version": 1,
            "name": self.name,
            "length": self.length,
            "thickness": self.thickness,
            "items": [
                {
                    "d": it.d(),
                    "fill": it.fill,
                    "fill_rule": it.fill_rule,
                    "stroke": it.stroke,
                    "stroke_width": it.stroke_width,
                    "cosmetic": it.cosmetic,
                    "opacity": it.opacity,
                }
                for it in self.items
            ],
            **({"meta": {k: v for k, v in self.meta.items() if k in _JSON_META}}
               if any(k in self.meta for k in _JSON_META) else {}),
        }

    def save(self, filename):
        """Write the definition as JSON."""
        from linework.atomic import write_atomic

        write_atomic(str(filename), json.dumps(self.to_json(), indent=1))

    @classmethod
    def from_json(cls, data):
        """Inverse of :meth:`to_json`."""
        if not isinstance(data, dict) or data.get("format") != FORMAT:
            raise DocumentError(f"not a skeletal stroke definition (format must be {FORMAT!r})")
        for key in ("length", "thickness", "items"):
            if key not in data:
                raise DocumentError(f"definition has no {key!r}")
        items = []
        for i, it in enumerate(data["items"]):
            if "d" not in it:
                raise DocumentError(f"definition item {i} has no path data 'd'")
            items.append(PictureItem(
                subpaths=_subpaths_from_d(it["d"]),
                fill=it.get("fill"),
                fill_rule=it.get("fill_rule", "nonzero"),
                stroke=it.get("stroke"),
                stroke_width=float(it.get("stroke_width", 0.0)),
                cosmetic=bool(it.get("cosmetic", False)),
                opacity=float(it.get("opacity", 1.0)),
            ))
        meta = data.get("meta", {})
        if not isinstance(meta, dict):
            raise DocumentError("definition 'meta' must be an object")
        return cls(items, float(data["length"]), float(data["thickness"]),
                   name=str(data.get("name", "stroke")),
                   meta={k: v for k, v in meta.items() if k in _JSON_META})

    @classmethod
    def load(cls, filename):
        """Read a definition written by :meth:`save`."""
        try:
            data = json.loads(FsPath(filename).read_text())
        except OSError as exc:
            raise DocumentError(f"{filename}: cannot read: {exc.strerror}") from None
        except json.JSONDecodeError as exc:
            raise DocumentError(f"{filename}: not JSON: {exc.msg} at line {exc.lineno}") from None
        return cls.from_json(data)


def _read_source(source):
    if isinstance(source, str) and source.lstrip().startswith("<"):
        return source, "<svg text>"
    try:
        return FsPath(source).read_text(), str(source)
    except OSError as exc:
        raise DocumentError(f"{source}: cannot read: {exc.strerror}") from None


def _local_scale(shape, placed_length):
    """How much the transforms above ``shape`` scaled it (its length there over here)."""
    import svgelements as se

    v = shape.values
    try:
        if v.get("d"):
            pts = [q for q in (seg.end for seg in se.Path(v["d"])) if q is not None]
            local = math.dist(pts[0], pts[-1])
        elif "x2" in v or "y2" in v:
            local = math.dist((float(v.get("x1", 0)), float(v.get("y1", 0))),
                              (float(v.get("x2", 0)), float(v.get("y2", 0))))
        else:
            return 1.0
    except (ValueError, IndexError):
        return 1.0
    return placed_length / local if local > 0 else 1.0


def _points(shape):
    import svgelements as se

    p = se.Path(shape)
    pts = [np.array([float(q[0]), float(q[1])]) for q in (seg.end for seg in p) if q is not None]
    return np.array(pts) if pts else np.zeros((0, 2))


def _subpaths_from_d(d):
    out = []
    for segs, closed in parse_subpaths(d):
        ctrl = np.empty((len(segs), 4, 2))
        is_line = np.zeros(len(segs), bool)
        for i, sg in enumerate(segs):
            if sg[0] == "line":
                p0, p1 = sg[1], sg[2]
                ctrl[i] = [p0, p0 + (p1 - p0) / 3, p0 + 2 * (p1 - p0) / 3, p1]
                is_line[i] = True
            else:
                ctrl[i] = sg[1:5]
        if len(segs):
            out.append(SubPath(ctrl, is_line, closed))
    return out


def _apply_h(hinv, pts):
    """Apply a homogeneous 3×3 matrix to points of shape (..., 2)."""
    q = pts @ hinv[:2, :2].T + hinv[:2, 2]
    w = pts @ hinv[2, :2] + hinv[2, 2]
    return q / w[..., None]


def _color(c):
    if c is None or c.value is None:
        return None
    return c.hex[:7] if len(c.hex) > 7 else c.hex


def _items_from_shape(e, hinv, scale, outline_strokes, label):
    import svgelements as se

    try:
        d = se.Path(e).d()
    except Exception as exc:  # a shape svgelements cannot turn into path data
        raise DocumentError(f"{label}: element {e.id or type(e).__name__}: {exc}") from None
    if not d.strip():
        return []
    subs = _subpaths_from_d(d)
    for sp in subs:
        sp.ctrl = _apply_h(hinv, sp.ctrl)
    fill = _color(e.fill)
    stroke = _color(e.stroke)
    sw = float(e.stroke_width or 0.0) if stroke else 0.0
    opacity = float(e.values.get("opacity", 1.0) or 1.0)
    cosmetic = (e.values.get("vector-effect") == "non-scaling-stroke"
                or str(e.values.get("data-cosmetic", "")).lower() == "true")
    rule = e.values.get("fill-rule", "nonzero") or "nonzero"
    out = []
    if fill is not None:
        out.append(PictureItem(subs, fill=fill, fill_rule=rule, opacity=opacity))
    if stroke is not None and sw > 0:
        if cosmetic or not outline_strokes:
            out.append(PictureItem(subs, fill=None, stroke=stroke, stroke_width=sw,
                                   cosmetic=True, opacity=opacity))
        else:
            join = e.values.get("stroke-linejoin", "miter")
            cap = e.values.get("stroke-linecap", "butt")
            limit = float(e.values.get("stroke-miterlimit", 4.0) or 4.0)
            outline = outline_stroke(subs, sw / scale, join, cap, limit)
            out.append(PictureItem(outline, fill=stroke, fill_rule="nonzero", opacity=opacity))
    return out


def outline_stroke(subpaths, width, join="miter", cap="butt", miter_limit=4.0):
    """Outline stroked sub-paths into filled sub-paths (skia's stroker).

    Parameters
    ----------
    subpaths : list of SubPath
    width : float
    join : {"miter", "round", "bevel"}
    cap : {"butt", "round", "square"}

    Returns
    -------
    list of SubPath
        Filled with the nonzero rule.
    """
    import skia

    src = skia.Path()
    for sp in subpaths:
        c = sp.ctrl
        src.moveTo(*c[0, 0])
        for seg, line in zip(c, sp.is_line, strict=True):
            if line:
                src.lineTo(*seg[3])
            else:
                src.cubicTo(*seg[1], *seg[2], *seg[3])
        if sp.closed:
            src.close()
    paint = skia.Paint(Style=skia.Paint.kStroke_Style, StrokeWidth=float(width))
    paint.setStrokeJoin({"round": skia.Paint.kRound_Join, "bevel": skia.Paint.kBevel_Join}
                        .get(join, skia.Paint.kMiter_Join))
    paint.setStrokeCap({"round": skia.Paint.kRound_Cap, "square": skia.Paint.kSquare_Cap}
                       .get(cap, skia.Paint.kButt_Cap))
    paint.setStrokeMiter(float(miter_limit))
    dst = skia.Path()
    paint.getFillPath(src, dst)
    return skia_to_subpaths(dst)


def skia_to_subpaths(path):
    """Convert a ``skia.Path`` into sub-paths (conics become quadratics, then cubics)."""
    import skia

    out, segs, closed = [], [], False
    it = skia.Path.Iter(path, False)
    cur = None

    def flush():
        if segs:
            out.append(_mk(segs, closed))

    while True:
        verb, pts = it.next()
        if verb == skia.Path.kDone_Verb:
            break
        p = [np.array([q.x(), q.y()], dtype=np.float64) for q in pts]
        if verb == skia.Path.kMove_Verb:
            flush()
            segs, closed, cur = [], False, p[0]
        elif verb == skia.Path.kLine_Verb:
            segs.append(("line", p[0], p[1]))
            cur = p[1]
        elif verb == skia.Path.kQuad_Verb:
            q0, q1, q2 = p
            segs.append(("cubic", q0, q0 + 2 / 3 * (q1 - q0), q2 + 2 / 3 * (q1 - q2), q2))
            cur = q2
        elif verb == skia.Path.kConic_Verb:
            quads = skia.Path.ConvertConicToQuads(pts[0], pts[1], pts[2], it.conicWeight(), 3)
            qs = [np.array([q.x(), q.y()]) for q in quads]
            for i in range(0, len(qs) - 2, 2):
                q0, q1, q2 = qs[i], qs[i + 1], qs[i + 2]
                segs.append(("cubic", q0, q0 + 2 / 3 * (q1 - q0), q2 + 2 / 3 * (q1 - q2), q2))
            cur = qs[-1]
        elif verb == skia.Path.kCubic_Verb:
            segs.append(("cubic", *p))
            cur = p[3]
        elif verb == skia.Path.kClose_Verb:
            if segs and not np.array_equal(cur, segs[0][1]):
                segs.append(("line", cur, segs[0][1]))
            closed = True
    flush()
    return out


def _mk(segs, closed):
    ctrl = np.empty((len(segs), 4, 2))
    is_line = np.zeros(len(segs), bool)
    for i, sg in enumerate(segs):
        if sg[0] == "line":
            p0, p1 = sg[1], sg[2]
            ctrl[i] = [p0, p0 + (p1 - p0) / 3, p0 + 2 * (p1 - p0) / 3, p1]
            is_line[i] = True
        else:
            ctrl[i] = sg[1:5]
    return SubPath(ctrl, is_line, closed)
