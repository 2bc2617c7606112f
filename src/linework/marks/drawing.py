"""The Drawing: the one currency between stroke makers and the mark backend.

Layers of strokes; each stroke is a backbone of N points with per-vertex thickness (right,
left), colour, alpha and visibility, a medium, an optional texture and an optional mark. A
layer may also hold filled shapes (:class:`DrawingShape`: what skeletal-stroke documents and
the PostScript-like context draw) and deformed pictures (:class:`DrawingPicture`: raster images
and gradient fills of skeletal strokes, triangle meshes clipped by an outline), painted in
their order before its strokes, and text labels (:class:`DrawingLabel`), painted after them.
Coordinates are Freestyle's: pixels, origin bottom left, y up.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field

import numpy as np

from linework.errors import StyleError

MEDIA = {0: "opaque", 1: "humid", 2: "dry"}


@dataclass
class DrawingStroke:
    """One stroke.

    Attributes
    ----------
    points : ndarray of shape (N, 2)
        Freestyle 2D coordinates (pixels, origin bottom left, y up).
    thickness : ndarray of shape (N, 2)
        Right and left half-widths... as Freestyle's (right, left) thickness.
    color : ndarray of shape (N, 3)
    alpha : ndarray of shape (N,)
    visible : ndarray of shape (N,), bool
    medium : str
        ``"opaque"``, ``"humid"`` or ``"dry"``.
    texture : str or None
        A built-in stroke texture name (``linework.marks.textures``) or an image file.
    mark : dict or None
    cap : str
        ``"butt"``, ``"round"`` or ``"square"``: how the outline closes at the ends.
    """

    points: np.ndarray
    thickness: np.ndarray
    color: np.ndarray
    alpha: np.ndarray
    visible: np.ndarray
    medium: str = "opaque"
    texture: str | None = None
    mark: dict | None = None
    cap: str = "butt"

    def to_dict(self, digits=4):
        return {
            "points": np.round(self.points, digits).tolist(),
            "thickness": np.round(self.thickness, digits).tolist(),
            "color": np.round(self.color, digits).tolist(),
            "alpha": np.round(self.alpha, digits).tolist(),
            "visible": self.visible.astype(bool).tolist(),
            "medium": self.medium,
            "texture": self.texture,
            "mark": self.mark,
            "cap": self.cap,
        }

    @classmethod
    def from_dict(cls, d):
        """The inverse of :meth:`to_dict`."""
        n = len(d["points"])
        return cls(
            points=np.asarray(d["points"], float).reshape(n, 2),
            thickness=np.asarray(d["thickness"], float).reshape(n, 2),
            color=np.asarray(d["color"], float).reshape(n, 3),
            alpha=np.asarray(d["alpha"], float).reshape(n),
            visible=np.asarray(d["visible"], bool).reshape(n),
            medium=d.get("medium", "opaque"),
            texture=d.get("texture"),
            mark=d.get("mark"),
            cap=d.get("cap", "butt"),
        )


@dataclass
class DrawingShape:
    """A filled shape, or a line of constant (cosmetic) width, drawn with a medium.

    The attributes ``polygons``, ``rgb``, ``alpha`` and ``fill_rule`` are those of a skeletal
    mark's :class:`~linework.marks.skeletal_marks.MarkFill`: the back ends draw both with the
    same code (``raster.draw_fills``, ``svg._fills_svg``).

    Attributes
    ----------
    polygons : list of ndarray of shape (K, 2)
        Freestyle coordinates (pixels, y up). A fill closes each one (its first point not
        repeated); all of them together make one shape (holes by the fill rule).
    rgb : ndarray of shape (3,)
        The colour, in [0, 1].
    alpha : float
        Opacity, in [0, 1].
    fill_rule : str
        ``"nonzero"`` or ``"evenodd"``.
    line_width : float
        0: a fill. Positive: a line of this width along each polyline instead (a cosmetic
        stroke of a picture, whose width does not follow the deformation): butt ends, mitre
        joins (limit 4), as SVG's and skia's defaults.
    closed : list of bool or None
        For a line, whether each polyline closes (None: all of them do).
    medium : str
        ``"opaque"``, ``"humid"`` or ``"dry"``, as for strokes.
    """

    polygons: list
    rgb: np.ndarray
    alpha: float = 1.0
    fill_rule: str = "nonzero"
    line_width: float = 0.0
    closed: list | None = None
    medium: str = "opaque"

    def to_dict(self, digits=4):
        out = {
            "polygons": [np.round(np.asarray(p, float), digits).tolist() for p in self.polygons],
            "color": np.round(np.asarray(self.rgb, float), digits).tolist(),
            "alpha": round(float(self.alpha), digits),
            "fill_rule": self.fill_rule,
            "medium": self.medium,
        }
        if self.line_width > 0:
            out["line_width"] = round(float(self.line_width), digits)
            if self.closed is not None:
                out["closed"] = [bool(c) for c in self.closed]
        return out

    @classmethod
    def from_dict(cls, d):
        """The inverse of :meth:`to_dict`."""
        closed = d.get("closed")
        return cls(
            polygons=[np.asarray(p, float).reshape(-1, 2) for p in d["polygons"]],
            rgb=np.asarray(d["color"], float).reshape(3),
            alpha=float(d.get("alpha", 1.0)),
            fill_rule=d.get("fill_rule", "nonzero"),
            line_width=float(d.get("line_width", 0.0)),
            closed=None if closed is None else [bool(c) for c in closed],
            medium=d.get("medium", "opaque"),
        )


@dataclass
class DrawingPicture:
    """A raster image or a colour gradient deformed along a stroke: a triangle mesh whose
    inside is interpolated (texel coordinates into ``image``, or vertex colours), clipped by a
    vector outline. Drawn by ``linework.marks.picture_meshes``.

    Attributes
    ----------
    outline : list of ndarray of shape (K, 2)
        Closed polygons, Freestyle coordinates (pixels, y up); together one shape (holes by
        ``fill_rule``). The mesh is drawn inside it only.
    positions : ndarray of shape (N, 2)
        The mesh's vertices, Freestyle coordinates.
    triangles : ndarray of shape (T, 3), int
        Indices into ``positions``.
    tex : ndarray of shape (N, 2) or None
        An image's texel coordinates at each vertex (x right, y down over ``[0, W] × [0, H]``
        of the full-size image).
    colors : ndarray of shape (N, 4) or None
        A gradient's straight RGBA at each vertex, in [0, 1] (when there is no image).
    image : ndarray of shape (H, W, 4), uint8, or None
        Straight RGBA pixels; shared by the pictures of one definition (not copied).
    sampling : str
        ``"mipmap"`` (trilinear), ``"linear"`` or ``"nearest"``: how the image is filtered.
    alpha : float
        Opacity of the whole picture, in [0, 1].
    fill_rule : str
        ``"nonzero"`` or ``"evenodd"``, of the outline.
    medium : str
        ``"opaque"``, ``"humid"`` or ``"dry"``, as for strokes.
    """

    outline: list
    positions: np.ndarray
    triangles: np.ndarray
    tex: np.ndarray | None = None
    colors: np.ndarray | None = None
    image: np.ndarray | None = None
    sampling: str = "mipmap"
    alpha: float = 1.0
    fill_rule: str = "nonzero"
    medium: str = "opaque"

    def to_dict(self, digits=4):
        """A JSON-ready dict (``"kind": "picture"``); the image is inline, base64 PNG."""
        import base64

        from linework.marks.picture_meshes import encode_rgba_png

        out = {
            "kind": "picture",
            "outline": [np.round(np.asarray(p, float), digits).tolist() for p in self.outline],
            "positions": np.round(np.asarray(self.positions, float), digits).tolist(),
            "triangles": np.asarray(self.triangles, np.int64).tolist(),
            "alpha": round(float(self.alpha), digits),
            "fill_rule": self.fill_rule,
            "medium": self.medium,
        }
        if self.image is not None:
            out["tex"] = np.round(np.asarray(self.tex, float), digits).tolist()
            out["image"] = base64.b64encode(encode_rgba_png(self.image)).decode("ascii")
            out["sampling"] = self.sampling
        else:
            out["colors"] = np.round(np.asarray(self.colors, float), digits).tolist()
        return out

    @classmethod
    def from_dict(cls, d, where="picture"):
        """The inverse of :meth:`to_dict`.

        Raises
        ------
        RenderError
            An image that is not base64 PNG.
        """
        import base64
        import binascii

        from linework.errors import RenderError
        from linework.marks.picture_meshes import decode_rgba_png

        image = tex = colors = None
        if d.get("image") is not None:
            try:
                raw = base64.b64decode(d["image"], validate=True)
            except (binascii.Error, ValueError, TypeError):
                raise RenderError(f"{where}: 'image' is not base64") from None
            image = decode_rgba_png(raw, where)
            tex = np.asarray(d["tex"], float).reshape(-1, 2)
        else:
            colors = np.asarray(d["colors"], float).reshape(-1, 4)
        return cls(
            outline=[np.asarray(p, float).reshape(-1, 2) for p in d["outline"]],
            positions=np.asarray(d["positions"], float).reshape(-1, 2),
            triangles=np.asarray(d["triangles"], np.int64).reshape(-1, 3),
            tex=tex,
            colors=colors,
            image=image,
            sampling=d.get("sampling", "mipmap"),
            alpha=float(d.get("alpha", 1.0)),
            fill_rule=d.get("fill_rule", "nonzero"),
            medium=d.get("medium", "opaque"),
        )


def shape_from_dict(d, where="shape"):
    """A layer's shape from its dict: a :class:`DrawingPicture` for ``"kind": "picture"``,
    else a :class:`DrawingShape`."""
    if d.get("kind") == "picture":
        return DrawingPicture.from_dict(d, where)
    return DrawingShape.from_dict(d)


@dataclass
class DrawingLabel:
    """A line of text (sans-serif), its baseline starting at ``(x, y)`` (Freestyle, y up)."""

    x: float
    y: float
    text: str
    size: float = 12.0
    rgb: np.ndarray = field(default_factory=lambda: np.full(3, 0.2))

    def to_dict(self, digits=4):
        return {"x": round(float(self.x), digits), "y": round(float(self.y), digits),
                "text": str(self.text), "size": round(float(self.size), digits),
                "color": np.round(np.asarray(self.rgb, float), digits).tolist()}  # fmt: skip

    @classmethod
    def from_dict(cls, d):
        """The inverse of :meth:`to_dict`."""
        return cls(float(d["x"]), float(d["y"]), str(d["text"]), float(d.get("size", 12.0)),
                   np.asarray(d.get("color", [0.2, 0.2, 0.2]), float).reshape(3))  # fmt: skip


@dataclass
class DrawingLayer:
    """A named layer (an Inkscape layer in SVG): its shapes, then its strokes, then labels.

    ``shapes`` holds :class:`DrawingShape` and :class:`DrawingPicture` elements, painted in
    their order."""

    name: str
    strokes: list = field(default_factory=list)
    shapes: list = field(default_factory=list)
    labels: list = field(default_factory=list)

    def to_dict(self):
        out = {"name": self.name, "strokes": [s.to_dict() for s in self.strokes]}
        if self.shapes:
            out["shapes"] = [s.to_dict() for s in self.shapes]
        if self.labels:
            out["labels"] = [t.to_dict() for t in self.labels]
        return out

    @classmethod
    def from_dict(cls, d):
        """The inverse of :meth:`to_dict`."""
        return cls(
            d.get("name", "layer"),
            [DrawingStroke.from_dict(s) for s in d.get("strokes", [])],
            [shape_from_dict(s, f"layer {d.get('name', 'layer')!r}, shape {i}")
             for i, s in enumerate(d.get("shapes", []))],
            [DrawingLabel.from_dict(t) for t in d.get("labels", [])],
        )


def _size(value):
    """A page dimension: an int when it is whole (as drawings from scenes have), else a float."""
    v = float(value)
    return int(v) if v.is_integer() else v


@dataclass
class Drawing:
    """Layers of marks on a page of ``width`` by ``height`` pixels (white, unless a layer
    covers it)."""

    width: float
    height: float
    layers: list = field(default_factory=list)

    @property
    def n_strokes(self):
        return sum(len(layer.strokes) for layer in self.layers)

    @property
    def n_shapes(self):
        return sum(len(layer.shapes) for layer in self.layers)

    def to_dict(self):
        return {
            "width": self.width,
            "height": self.height,
            "layers": [layer.to_dict() for layer in self.layers],
        }

    def to_json(self):
        return json.dumps(self.to_dict())

    @classmethod
    def from_dict(cls, d):
        """The inverse of :meth:`to_dict`."""
        out = cls(_size(d["width"]), _size(d["height"]))
        out.layers = [DrawingLayer.from_dict(layer) for layer in d.get("layers", [])]
        return out

    def _repr_svg_(self):
        """SVG for notebooks (Jupyter shows a Drawing as its picture)."""
        from linework.marks.svg import drawing_to_svg

        return drawing_to_svg(self)

    def _repr_png_(self):
        """PNG bytes for notebooks."""
        from linework.marks.raster import render_png

        return render_png(self)


def stroke_to_drawing(stroke, layer_name="layer"):
    """Freeze a style :class:`~linework.style.curve.Stroke` into a :class:`DrawingStroke`.

    Raises
    ------
    StyleError
        When a shader left non-finite positions, thickness, colour or alpha.
    """
    arr = stroke._arr
    for name in ("point", "thickness", "color", "alpha"):
        if not np.all(np.isfinite(arr[name])):
            raise StyleError(
                f"a shader left a stroke with non-finite {name} values (NaN or infinity)",
                layer_name,
            )
    texture = getattr(stroke, "texture", None)
    medium = _medium_name(stroke.medium_type, layer_name)
    return DrawingStroke(
        points=arr["point"].copy(),
        thickness=arr["thickness"].copy(),
        color=np.clip(arr["color"], 0.0, 1.0),
        alpha=np.clip(arr["alpha"], 0.0, 1.0),
        visible=arr["visible"].copy(),
        medium=medium,
        texture=texture,
        mark=getattr(stroke, "mark", None),
        cap=getattr(stroke, "cap", "butt"),
    )


def strokes_to_drawings(strokes, layer_name="layer"):
    """:func:`stroke_to_drawing` of many strokes at once: their arrays concatenated, checked,
    clipped and copied together (each drawing stroke's arrays are views of those copies).

    Parameters
    ----------
    strokes : list of Stroke
    layer_name : str

    Returns
    -------
    list of DrawingStroke or None
        None for a stroke that :func:`stroke_to_drawing` would reject (non-finite values, an
        unknown medium) or whose arrays are not the usual ones: left to it, to say what is
        wrong when that stroke is frozen (if ever).
    """
    out = [None] * len(strokes)
    names = ("point", "thickness", "color", "alpha", "visible")
    usual = set(names)
    ok = [k for k, st in enumerate(strokes) if st._arr.keys() == usual
          and len(st._arr["point"])]  # fmt: skip
    if not ok:
        return out
    arrays = {name: np.concatenate([strokes[k]._arr[name] for k in ok]) for name in names}
    counts = np.array([len(strokes[k]._arr["point"]) for k in ok], np.int64)
    ends = np.cumsum(counts)
    starts = ends - counts
    finite = np.ones(len(ok), bool)
    for name in names[:4]:
        good = np.isfinite(arrays[name]).reshape(len(arrays[name]), -1).all(axis=1)
        finite &= np.logical_and.reduceat(good, starts)
    arrays["color"] = np.clip(arrays["color"], 0.0, 1.0)
    arrays["alpha"] = np.clip(arrays["alpha"], 0.0, 1.0)
    for k, fine, lo, hi in zip(ok, finite.tolist(), starts.tolist(), ends.tolist(),
                               strict=True):  # fmt: skip
        st = strokes[k]
        medium = st.medium_type
        if not fine or not (isinstance(medium, int | np.integer) and int(medium) in MEDIA):
            continue
        out[k] = DrawingStroke(
            points=arrays["point"][lo:hi],
            thickness=arrays["thickness"][lo:hi],
            color=arrays["color"][lo:hi],
            alpha=arrays["alpha"][lo:hi],
            visible=arrays["visible"][lo:hi],
            medium=MEDIA[int(medium)],
            texture=getattr(st, "texture", None),
            mark=getattr(st, "mark", None),
            cap=getattr(st, "cap", "butt"),
        )
    return out


def _medium_name(medium_type, layer_name):
    """``"opaque"``, ``"humid"`` or ``"dry"`` from a ``MediumType`` (an int) or a name.

    Raises
    ------
    StyleError
        For anything else: a shader set a medium that does not exist.
    """
    if isinstance(medium_type, str) and medium_type.lower() in MEDIA.values():
        return medium_type.lower()
    if isinstance(medium_type, int | np.integer) and int(medium_type) in MEDIA:
        return MEDIA[int(medium_type)]
    raise StyleError(
        f"unknown medium {medium_type!r} (expected Stroke.OPAQUE_MEDIUM, HUMID_MEDIUM or "
        "DRY_MEDIUM)",
        layer_name,
    )


def drawing_from_layers(width, height, layers):
    """A :class:`Drawing` from the style runner's layers."""
    out = Drawing(width, height)
    for layer in layers:
        out.layers.append(
            DrawingLayer(layer.name, [stroke_to_drawing(s, layer.name) for s in layer.strokes])
        )
    return out
