"""The Drawing: the one currency between stroke makers and the mark backend.

Layers of strokes; each stroke is a backbone of N points with per-vertex thickness (right,
left), colour, alpha and visibility, a medium, an optional texture and an optional mark.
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
class DrawingLayer:
    name: str
    strokes: list = field(default_factory=list)


@dataclass
class Drawing:
    width: int
    height: int
    layers: list = field(default_factory=list)

    @property
    def n_strokes(self):
        return sum(len(layer.strokes) for layer in self.layers)

    def to_dict(self):
        return {
            "width": self.width,
            "height": self.height,
            "layers": [
                {"name": layer.name, "strokes": [s.to_dict() for s in layer.strokes]}
                for layer in self.layers
            ],
        }

    def to_json(self):
        return json.dumps(self.to_dict())

    @classmethod
    def from_dict(cls, d):
        """The inverse of :meth:`to_dict`."""
        out = cls(int(d["width"]), int(d["height"]))
        for layer in d.get("layers", []):
            strokes = [DrawingStroke.from_dict(s) for s in layer.get("strokes", [])]
            out.layers.append(DrawingLayer(layer.get("name", "layer"), strokes))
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
