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
(``vector-effect="non-scaling-stroke"`` or ``data-cosmetic="true"``). Raster images
(``<image>``, :meth:`StrokeDefinition.from_image`) and gradient fills (``url(#id)``) become the
item kinds of ``picture_items.py``.
"""

from __future__ import annotations

import io
import json
import math
from dataclasses import dataclass, field
from pathlib import Path as FsPath

import numpy as np

from linework.errors import DocumentError
from linework.skeletal.anchoring import (
    Anchoring,
    SubStrokeShape,
    anchoring_from_json,
    anchoring_to_json,
    layout,
)
from linework.skeletal.path import parse_subpaths
from linework.skeletal.substroke import SELF, Recursion, SubStroke

FORMAT = "linework.skeletal-definition"
VERSION = 2  # 2: item ids, sub-strokes, mode, anchoring, recursion, images, gradients
MODES = ("deferred", "flattened")
# what a definition file keeps of ``meta``: the marks' guides (``[g0, g1]``, the parts of the
# picture before g0 and after g1 keep their shape), key colour (for hue shift) and pattern
# tiles (``{"outer_corner": name, "inner_corner": ..., "start_tile": ..., "end_tile": ...,
# "corner_angle": degrees}``: marks/skeletal_pattern.py)
_JSON_META = ("guides", "key_color", "pattern")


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
    id: str | None = None  # a name that anchoring parts can select the item by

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
    meta : dict
        Free annotations (not saved).
    substrokes : list of SubStroke
        Applications of other definitions (by name; ``"self"`` for a recursive stroke),
        painted over the picture items in order: a higher-order stroke (§5.3).
    anchoring : Anchoring, optional
        Parts that keep their aspect ratio, and example instances (§4.1, §5.4).
    mode : {"deferred", "flattened"}
        How sub-strokes are drawn: along the main stroke's deformed sub-paths (the default)
        or applied first in definition coordinates (see :mod:`compose`).
    recursion : Recursion, optional
        Depth cap, minimum size, terminal stroke and rendering of a recursive stroke.
    """

    items: list
    length: float
    thickness: float
    name: str = "stroke"
    meta: dict = field(default_factory=dict)
    substrokes: list = field(default_factory=list)
    anchoring: Anchoring | None = None
    mode: str = "deferred"
    recursion: Recursion | None = None

    def __post_init__(self):
        if not (self.length > 0 and math.isfinite(self.length)):
            raise DocumentError(f"definition {self.name!r}: backbone length must be positive")
        if not (self.thickness > 0 and math.isfinite(self.thickness)):
            raise DocumentError(f"definition {self.name!r}: thickness must be positive")
        if self.mode not in MODES:
            raise DocumentError(f"definition {self.name!r}: mode must be deferred or "
                                f"flattened, got {self.mode!r}")

    def check_recursion(self):
        """Raise unless a recursive definition has a depth cap or a minimum size (checked on
        loading JSON and each time the stroke is drawn).

        Raises
        ------
        DocumentError
        """
        if not self.is_recursive:
            return
        if self.recursion is None or not self.recursion.capped:
            raise DocumentError(
                f"definition {self.name!r}: a recursive stroke needs a depth cap or a "
                "minimum size (recursion max_depth or min_size)")
        if self.mode == "flattened":
            raise DocumentError(f"definition {self.name!r}: a recursive stroke cannot be "
                                "flattened (its own picture is not known before it is "
                                "applied); use mode deferred")

    @property
    def is_recursive(self):
        """Whether a sub-stroke applies ``self``."""
        return any(s.definition == SELF for s in self.substrokes)

    @property
    def is_plain(self):
        """A picture and nothing more: no sub-strokes and no anchoring."""
        return not self.substrokes and not self.anchoring

    def item_ids(self):
        return [it.id for it in self.items]

    def substroke_ids(self):
        return [s.id for s in self.substrokes]

    def layout(self, aspect):
        """The picture and sub-strokes laid out at aspect factor ``aspect`` (anchoring).

        Returns
        -------
        linework.skeletal.anchoring.Layout
        """
        shapes = [SubStrokeShape(s.ctrl, s.is_line, s.closed, s.width, s.shear)
                  for s in self.substrokes]
        return layout(self.anchoring, [it.subpaths for it in self.items], shapes, aspect,
                      self.item_ids(), self.substroke_ids(),
                      where=f"definition {self.name!r}: anchoring")

    # -- parametric coordinates -----------------------------------------------------------

    def uv(self, xy):
        """Parametric coordinates of definition points, shape (..., 2) -> (..., 2)."""
        xy = np.asarray(xy, dtype=np.float64)
        return xy / np.array([self.length, self.thickness])

    def extent(self):
        """How far the picture reaches left and right of the backbone, in thicknesses."""
        ys = [sp.ctrl[..., 1].ravel() for it in self.items for sp in it.subpaths]
        # a sub-stroke reaches about half its width either side of its path
        for s in self.substrokes:
            y = s.ctrl[..., 1].ravel()
            ys += [y + 0.5 * s.width, y - 0.5 * s.width]
        if not ys:
            return 0.5, 0.5
        y = np.concatenate(ys) / self.thickness
        return max(0.5, float(y.max())), max(0.5, float(-y.min()))

    # -- building -----------------------------------------------------------------------------

    @classmethod
    def from_svg(cls, source, name=None, backbone="backbone", box=None, length=None,
                 thickness=None, outline_strokes=True, instances=(), interpolation=None):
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
        instances : sequence of str or os.PathLike
            Example instances for anchoring in SVG files (or text) of their own, each with a
            backbone and thickness (see :mod:`linework.skeletal.svg_parts`); instances may
            also be groups with ``data-aspect`` in this file.
        interpolation : {"polynomial", "catmull_rom"}, optional
            How instances are interpolated (default: ``data-interpolation`` on the backbone,
            else polynomial).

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
        elements = list(doc.elements())
        shapes = [e for e in elements if isinstance(e, se.Shape)]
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
        from linework.skeletal.anchoring import Anchoring, Instance, SubStrokeShape
        from linework.skeletal.picture_items import SvgPictures
        from linework.skeletal.svg_parts import instance_from_definition, read_picture

        pictures = SvgPictures(text, label, hinv)  # images and gradients (picture_items.py)
        # shapes and images in document order (the index names an image's gradient scope)
        picture = [(i, e) for i, e in enumerate(elements)
                   if isinstance(e, se.SVGImage)
                   or (isinstance(e, se.Shape) and e is not bb and e is not th_el)]
        items, substrokes, parts, groups = read_picture(picture, hinv, scale, outline_strokes,
                                                        label, pictures)
        found = []
        for aspect, (inst_items, inst_subs) in sorted(groups.items()):
            found.append(Instance(aspect, [it.subpaths for it in inst_items],
                                  [SubStrokeShape(s.ctrl, s.is_line, s.closed, s.width,
                                                  s.shear) for s in inst_subs]))
        for src in instances:
            inst = cls.from_svg(src, backbone=backbone, outline_strokes=outline_strokes)
            found.append(instance_from_definition(inst, ref_len, ref_th,
                                                  inst.meta.get("aspect")))
        if interpolation is None and bb is not None:
            interpolation = bb.values.get("data-interpolation")
        anchoring = None
        if parts or found:
            try:
                anchoring = Anchoring(parts, found, (interpolation or "polynomial")
                                      .replace("-", "_"))
            except DocumentError as exc:
                raise DocumentError(f"{label}: {exc}") from None
        out = cls(items, ref_len, ref_th, name=name, substrokes=substrokes,
                  anchoring=anchoring)
        if bb is not None and bb.values.get("data-aspect") is not None:
            try:
                out.meta["aspect"] = float(bb.values["data-aspect"])
            except ValueError:
                raise DocumentError(f"{label}: the backbone's data-aspect is not a "
                                    "number") from None
        return out

    @classmethod
    def from_image(cls, source, name=None, backbone=None, thickness=None, length=None,
                   sampling="mipmap"):
        """A definition whose picture is one raster image (PNG, JPEG, ...).

        Parameters
        ----------
        source : str, os.PathLike or ndarray of shape (H, W[, C])
            An image file, or pixels (uint8, or floats in [0, 1]).
        backbone : ((x0, y0), (x1, y1)), optional
            The reference backbone in pixels (x right, y down); by default the image's
            horizontal centre line, from its left edge to its right edge.
        thickness : float, optional
            The reference thickness in pixels; by default the image's height, so that the
            image fills the reference band.
        length : float, optional
            Overrides the backbone's length.
        sampling : {"mipmap", "linear", "nearest"}

        Raises
        ------
        DocumentError
            An unreadable image file, a backbone of no length.
        """
        from linework.skeletal.picture_items import definition_from_image

        return definition_from_image(cls, source, name=name, backbone=backbone,
                                     thickness=thickness, length=length, sampling=sampling)

    # -- JSON ------------------------------------------------------------------------------------

    def to_json(self, folder=None, images="inline"):
        """A JSON-ready dict; the picture is stored inline as path data.

        Images (``picture_items.ImageItem``) are stored inline as base64 PNG, or with
        ``images="reference"`` by their file's name relative to ``folder`` (where the JSON
        goes). A plain definition of flat fills is written as version 1 (what older linework
        reads); sub-strokes, anchoring, item ids, a flattened mode, recursion, images or
        gradient fills make it version 2.
        """
        from linework.skeletal.picture_items import item_json_extra

        items = []
        pictures = False
        for it in self.items:
            entry = {
                "d": it.d(),
                "fill": it.fill,
                "fill_rule": it.fill_rule,
                "stroke": it.stroke,
                "stroke_width": it.stroke_width,
                "cosmetic": it.cosmetic,
                "opacity": it.opacity,
            }
            if it.id is not None:
                entry["id"] = it.id
            extra = item_json_extra(it, folder, images)
            pictures = pictures or bool(extra)
            items.append(entry | extra)
        out = {
            "format": FORMAT,
            "version": 1,
            "name": self.name,
            "length": self.length,
            "thickness": self.thickness,
            "items": items,
            **({"meta": {k: v for k, v in self.meta.items() if k in _JSON_META}}
               if any(k in self.meta for k in _JSON_META) else {}),
        }
        if self.substrokes:
            out["substrokes"] = [s.to_json() for s in self.substrokes]
        if self.mode != "deferred":
            out["mode"] = self.mode
        if self.anchoring:
            out["anchoring"] = anchoring_to_json(self.anchoring)
        if self.recursion is not None:
            out["recursion"] = self.recursion.to_json()
        if len(out) > 6 or pictures or any(it.id is not None for it in self.items):
            out["version"] = VERSION
        return out

    def save(self, filename, images="inline"):
        """Write the definition as JSON (images inline, or by reference: see :meth:`to_json`)."""
        from linework.atomic import write_atomic

        folder = FsPath(filename).resolve().parent
        write_atomic(str(filename), json.dumps(self.to_json(folder, images), indent=1))

    @classmethod
    def from_json(cls, data, folder=None):
        """Inverse of :meth:`to_json`; image files named by reference resolve in ``folder``."""
        from linework.skeletal.picture_items import item_from_json

        if not isinstance(data, dict) or data.get("format") != FORMAT:
            raise DocumentError(f"not a skeletal stroke definition (format must be {FORMAT!r})")
        version = data.get("version", 1)
        if isinstance(version, bool) or version not in range(1, VERSION + 1):
            raise DocumentError(f"definition format version {version!r} is not one this "
                                f"linework reads (1 to {VERSION})")
        for key in ("length", "thickness", "items"):
            if key not in data:
                raise DocumentError(f"definition has no {key!r}")
        items = []
        for i, it in enumerate(data["items"]):
            if "d" not in it:
                raise DocumentError(f"definition item {i} has no path data 'd'")
            items.append(item_from_json(it, PictureItem(
                subpaths=_subpaths_from_d(it["d"]),
                fill=it.get("fill", "#000000"),  # absent: black, as an SVG shape; null: none
                fill_rule=it.get("fill_rule", "nonzero"),
                stroke=it.get("stroke"),
                stroke_width=float(it.get("stroke_width", 0.0)),
                cosmetic=bool(it.get("cosmetic", False)),
                opacity=float(it.get("opacity", 1.0)),
                id=None if it.get("id") is None else str(it["id"]),
            ), folder, f"definition item {i}"))
        subs = data.get("substrokes", [])
        if not isinstance(subs, list):
            raise DocumentError("definition 'substrokes' must be a list")
        substrokes = [SubStroke.from_json(sd, f"substrokes[{k}]") for k, sd in enumerate(subs)]
        anchoring = None
        if data.get("anchoring") is not None:
            anchoring = anchoring_from_json(data["anchoring"])
        recursion = None
        if data.get("recursion") is not None:
            recursion = Recursion.from_json(data["recursion"])
        meta = data.get("meta", {})
        if not isinstance(meta, dict):
            raise DocumentError("definition 'meta' must be an object")
        out = cls(items, float(data["length"]), float(data["thickness"]),
                  name=str(data.get("name", "stroke")), substrokes=substrokes,
                  anchoring=anchoring, mode=data.get("mode", "deferred"), recursion=recursion,
                  meta={k: v for k, v in meta.items() if k in _JSON_META})
        out.check_recursion()  # bad input is caught on loading, not at the first render
        return out

    @classmethod
    def load(cls, filename):
        """Read a definition written by :meth:`save`."""
        try:
            data = json.loads(FsPath(filename).read_text())
        except OSError as exc:
            raise DocumentError(f"{filename}: cannot read: {exc.strerror}") from None
        except json.JSONDecodeError as exc:
            raise DocumentError(f"{filename}: not JSON: {exc.msg} at line {exc.lineno}") from None
        return cls.from_json(data, FsPath(filename).resolve().parent)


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


def _items_from_shape(e, hinv, scale, outline_strokes, label, pictures=None, index=None):
    import svgelements as se

    from linework.skeletal.gradient import url_reference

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
    # a paint url(#id) is a gradient (svgelements reads it as black): picture_items.py
    fill_ref = pictures is not None and url_reference(e.values.get("fill")) is not None
    stroke_ref = pictures is not None and url_reference(e.values.get("stroke")) is not None
    stroke = stroke or ("#000000" if stroke_ref else None)
    sw = float(e.stroke_width or 0.0) if stroke else 0.0
    opacity = float(e.values.get("opacity", 1.0) or 1.0)
    cosmetic = (e.values.get("vector-effect") == "non-scaling-stroke"
                or str(e.values.get("data-cosmetic", "")).lower() == "true")
    rule = e.values.get("fill-rule", "nonzero") or "nonzero"
    out = []
    if fill_ref:
        out.extend(pictures.gradient_item(e, index, e.values["fill"], subs, rule, opacity))
    elif fill is not None:
        out.append(PictureItem(subs, fill=fill, fill_rule=rule, opacity=opacity))
    if stroke is not None and sw > 0:
        if cosmetic or not outline_strokes:
            if stroke_ref:  # a constant-width line has no gradient: its mean colour
                flat = pictures.gradient_item(e, index, e.values["stroke"], subs, "nonzero",
                                              opacity, which="stroke")
                stroke = flat[0].fill if flat else None
            if stroke is not None:
                out.append(PictureItem(subs, fill=None, stroke=stroke, stroke_width=sw,
                                       cosmetic=True, opacity=opacity))
        else:
            join = e.values.get("stroke-linejoin", "miter")
            cap = e.values.get("stroke-linecap", "butt")
            limit = float(e.values.get("stroke-miterlimit", 4.0) or 4.0)
            outline = outline_stroke(subs, sw / scale, join, cap, limit)
            if stroke_ref:
                out.extend(pictures.gradient_item(e, index, e.values["stroke"], outline,
                                                  "nonzero", opacity, which="stroke"))
            else:
                out.append(PictureItem(outline, fill=stroke, fill_rule="nonzero",
                                       opacity=opacity))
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
