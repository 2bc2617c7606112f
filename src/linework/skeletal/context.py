"""A PostScript-like drawing context for skeletal strokes (Hsu & Lee 1994, §6).

::

    ctx = DrawingContext(400, 300)
    ctx.setstroke("rope")                       # a starter name or a StrokeDefinition
    ctx.newpath(); ctx.moveto(20, 150); ctx.curveto(120, 20, 280, 280, 380, 150)
    ctx.setstrokewidth(24)
    ctx.stroke()                                # the rope, deformed along the path
    shapes = ctx.showpage()                     # the page's filled shapes
    write_page(shapes, "out.png", 400, 300)

As in PostScript, ``stroke`` and ``fill`` each consume the current path, and stroking and
filling are kept apart: ``fill`` fills the area the path itself encloses (§5.1), ``stroke``
applies the current definition along it. ``gsave``/``grestore`` keep a path for both.

Coordinates are those of the page: SVG's, y down. A page is a list of
:class:`~linework.skeletal.apply.DeformedItem` (filled polylines, and cosmetic centre lines
with a constant width; images and gradient fills are its subclasses with a triangle mesh,
``picture_mesh.py``). :func:`page_drawing` makes it a :class:`~linework.marks.drawing.Drawing`
(filled shapes and, for the meshes, :class:`~linework.marks.drawing.DrawingPicture` elements in
a layer, y flipped up), which the marks back ends render: :func:`page_bytes`
(and :func:`page_to_svg`, :func:`page_to_png`, :func:`page_to_pdf`) give a file's text or
bytes, and :func:`write_page` writes it whole or not at all.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field

import numpy as np

from linework.errors import DocumentError, RenderError
from linework.skeletal.apply import DeformedItem, apply_stroke
from linework.skeletal.definition import StrokeDefinition
from linework.skeletal.deform import JOINTS
from linework.skeletal.path import Path


def _hex(rgb):
    # half up, not Python's round-half-even: 0.3 -> 76.5 -> 77, as a colour picker shows it
    r, g, b = (math.floor(255 * min(max(float(c), 0.0), 1.0) + 0.5) for c in rgb)
    return f"#{r:02x}{g:02x}{b:02x}"


@dataclass
class _State:
    """The graphics state that ``gsave`` saves."""

    definition: StrokeDefinition | None = None
    width: object = None  # None: the definition's reference thickness
    shear: object = 0.0  # radians (setshear takes degrees, as PostScript's angles)
    twist: object = 0.0
    color: tuple | None = None  # None: the definition's own colours (fill: black)
    joint: str = "mitre"
    miter_limit: float = 4.0
    reverse: bool = False
    tolerance: float = 0.1
    subpaths: list = field(default_factory=list)  # [(pieces, closed)]
    current: list | None = None  # pieces of the open sub-path
    start: np.ndarray | None = None
    point: np.ndarray | None = None


class DrawingContext:
    """A page and a graphics state, with PostScript's path and painting operators.

    Parameters
    ----------
    width, height : float
        Page size in pixels.
    definitions : dict, optional
        Name → :class:`StrokeDefinition` looked up by :meth:`setstroke` before the starter
        library, and by the sub-strokes of higher-order definitions (kept, not copied: a
        definition replaced in it changes the next strokes that use it).
    """

    def __init__(self, width=400, height=300, definitions=None):
        self.width = float(width)
        self.height = float(height)
        self.definitions = definitions if definitions is not None else {}
        self._g = _State()
        self._stack = []
        self._page = []

    # -- graphics state ------------------------------------------------------------------

    def setstroke(self, name_or_definition):
        """Select the skeletal stroke that :meth:`stroke` applies (§6: ``/name setstroke``)."""
        if isinstance(name_or_definition, StrokeDefinition):
            self._g.definition = name_or_definition
            return
        name = str(name_or_definition)
        if name in self.definitions:
            self._g.definition = self.definitions[name]
            return
        from linework.skeletal.starter import starter_definition

        self._g.definition = starter_definition(name)

    def setstrokewidth(self, width):
        """Stroke width: a number, ``(u, w)`` knots along the stroke, or a callable of u."""
        if np.isscalar(width) and not (float(width) > 0 and math.isfinite(float(width))):
            raise DocumentError(f"stroke width must be a positive number, got {width!r}")
        self._g.width = width

    def setshear(self, degrees):
        """Shear angle in degrees (ribs lean from the normal); a number or ``(u, deg)`` knots."""
        if np.isscalar(degrees):
            if not abs(float(degrees)) < 90:
                raise DocumentError(f"shear must lie strictly between -90 and 90 degrees, "
                                    f"got {degrees!r}")
            self._g.shear = math.radians(float(degrees))
        else:
            k = np.asarray(degrees, dtype=np.float64)
            if k.ndim != 2 or k.shape[1] != 2 or not np.all(np.abs(k[:, 1]) < 90):
                raise DocumentError("shear knots must be (u, degrees) pairs within ±90")
            self._g.shear = np.column_stack([k[:, 0], np.radians(k[:, 1])]).tolist()

    def settwist(self, degrees):
        """Twist angle in degrees (the ribbon turns over: width times its cosine); a number
        or ``(u, degrees)`` knots along the stroke (Fig 8c: the flesh turning over)."""
        if np.isscalar(degrees):
            self._g.twist = math.radians(float(degrees))
            return
        k = np.asarray(degrees, dtype=np.float64)
        if k.ndim != 2 or k.shape[1] != 2 or not np.all(np.isfinite(k)):
            raise DocumentError("twist knots must be (u, degrees) pairs")
        self._g.twist = np.column_stack([k[:, 0], np.radians(k[:, 1])]).tolist()

    def setrgbcolor(self, r, g, b):
        """Colour of fills, and of strokes (overriding the picture's colours)."""
        for c in (r, g, b):
            if not 0.0 <= float(c) <= 1.0:
                raise DocumentError(f"colour components must lie in [0, 1], got {(r, g, b)}")
        self._g.color = (float(r), float(g), float(b))

    def setlinejoin(self, joint, miter_limit=None):
        """``"mitre"``, ``"bevel"`` or ``"round"`` (``"miter"`` is accepted too)."""
        joint = "mitre" if joint == "miter" else joint
        if joint not in JOINTS:
            raise DocumentError(f"unknown joint {joint!r} (expected mitre, bevel or round)")
        self._g.joint = joint
        if miter_limit is not None:
            self._g.miter_limit = float(miter_limit)

    def setreverse(self, reverse=True):
        """Apply strokes from the path's end to its start."""
        self._g.reverse = bool(reverse)

    def settolerance(self, tolerance):
        """Largest distance between the output polylines and the exact shapes (pixels)."""
        if not float(tolerance) > 0:
            raise DocumentError(f"tolerance must be positive, got {tolerance!r}")
        self._g.tolerance = float(tolerance)

    def gsave(self):
        """Push a copy of the graphics state (the current path included)."""
        # the definition is referred to, not copied (as PostScript's current font is): it may
        # hold large images
        g = self._g
        self._stack.append(copy.deepcopy(g, {id(g.definition): g.definition}))

    def grestore(self):
        """Pop the graphics state saved by the matching :meth:`gsave`."""
        if not self._stack:
            raise DocumentError("grestore without a matching gsave")
        self._g = self._stack.pop()

    # -- path construction -----------------------------------------------------------------

    def newpath(self):
        """Discard the current path."""
        self._g.subpaths, self._g.current = [], None
        self._g.start = self._g.point = None

    def moveto(self, x, y):
        """Start a new sub-path at (x, y)."""
        self._end_subpath(closed=False)
        self._g.start = self._g.point = np.array([float(x), float(y)])
        self._g.current = []

    def lineto(self, x, y):
        """A straight piece from the current point."""
        p = self._need_point("lineto")
        q = np.array([float(x), float(y)])
        self._g.current.append(("line", p, q))
        self._g.point = q

    def curveto(self, x1, y1, x2, y2, x3, y3):
        """A cubic Bézier piece from the current point."""
        p = self._need_point("curveto")
        c = [np.array([float(a), float(b)]) for a, b in ((x1, y1), (x2, y2), (x3, y3))]
        self._g.current.append(("cubic", p, *c))
        self._g.point = c[2]

    def arc(self, cx, cy, r, angle1, angle2):
        """A counter-clockwise (in the page's y-down view: increasing angle) circular arc, in
        degrees, joined to the current point by a line as PostScript's ``arc``."""
        a0, a1 = math.radians(angle1), math.radians(angle2)
        while a1 < a0:
            a1 += 2 * math.pi
        start = np.array([cx + r * math.cos(a0), cy + r * math.sin(a0)])
        if self._g.point is None:
            self.moveto(*start)
        elif not np.array_equal(self._g.point, start):
            self.lineto(*start)
        self._g.current.append(("arc", np.array([cx, cy], float), float(r), float(r), 0.0,
                                a0, a1 - a0))
        self._g.point = np.array([cx + r * math.cos(a1), cy + r * math.sin(a1)])

    def appendpath(self, path):
        """Add a :class:`Path` (or SVG path data for one sub-path) as a sub-path."""
        if isinstance(path, str):
            from linework.skeletal.path import parse_path

            path = parse_path(path)
        self._end_subpath(closed=False)
        self._g.subpaths.append((path, path.closed))
        self._g.point = self._g.start = None

    def closepath(self):
        """Close the current sub-path with a joint where it started."""
        if self._g.current is None:
            return
        self._end_subpath(closed=True)
        # PostScript: the current point is the closed sub-path's start, a new one begins there
        self._g.point = self._g.start

    def _need_point(self, op):
        if self._g.point is None:
            raise DocumentError(f"{op}: no current point (moveto first)")
        if self._g.current is None:  # drawing on after closepath starts a new sub-path there
            self._g.current = []
            self._g.start = self._g.point
        return self._g.point

    def _end_subpath(self, closed):
        cur = self._g.current
        if cur:
            if closed and not np.array_equal(self._g.point, self._g.start):
                cur.append(("line", self._g.point, self._g.start))
            self._g.subpaths.append((cur, closed))
        self._g.current = None

    def _take_path(self, op):
        """The current path's sub-paths as :class:`Path` objects; the path is consumed."""
        self._end_subpath(closed=False)
        subs = self._g.subpaths
        self.newpath()
        paths = []
        for pieces, closed in subs:
            paths.append(pieces if isinstance(pieces, Path)
                         else Path.from_pieces(pieces, closed=closed))
        if not paths:
            raise DocumentError(f"{op}: the current path is empty")
        return paths

    # -- painting ------------------------------------------------------------------------------

    def stroke(self):
        """Apply the current definition along each sub-path of the current path (§4.1).

        The deformed picture's filled shapes are added to the page; the current colour, if
        one was set, overrides the picture's colours (the definition is left untouched).
        Sub-strokes of a higher-order definition are looked up by name in
        ``self.definitions`` (then the built-in library) at each stroke.
        """
        g = self._g
        if g.definition is None:
            raise DocumentError("stroke: no skeletal stroke selected (setstroke first)")
        color = None if g.color is None else _hex(g.color)
        for path in self._take_path("stroke"):
            self._page.extend(apply_stroke(
                g.definition, path, width=g.width, shear=g.shear, twist=g.twist,
                reverse=g.reverse, joint=g.joint, miter_limit=g.miter_limit,
                tolerance=g.tolerance, fill=color, stroke=color,
                library=self.definitions))

    def fill(self, rule="nonzero"):
        """Fill the area the current path encloses, in the current colour (black by default).

        Open sub-paths are closed implicitly, as PostScript does; the skeletal stroke plays no
        part (§5.1: stroking and filling are kept apart).
        """
        if rule not in ("nonzero", "evenodd"):
            raise DocumentError(f"unknown fill rule {rule!r} (expected nonzero or evenodd)")
        paths = self._take_path("fill")
        polys = [flatten_path(p, self._g.tolerance) for p in paths]
        color = _hex(self._g.color or (0.0, 0.0, 0.0))
        self._page.append(DeformedItem(polys, [True] * len(polys), fill=color, stroke=None,
                                       fill_rule=rule, stroke_width=0.0, opacity=1.0))

    def eofill(self):
        """:meth:`fill` with the even-odd rule."""
        self.fill("evenodd")

    def showpage(self):
        """The page's shapes, in painting order; the page starts empty again."""
        page, self._page = self._page, []
        return page


def flatten_path(path, tolerance=0.1):
    """A polygon through a :class:`Path`, within ``tolerance`` of it.

    Lines keep their end points exactly (a square gives its four corners); curved pieces are
    sampled evenly in their parameter, densely enough that a chord's sagitta ``l^2 k / 8``
    stays within the tolerance at the piece's largest curvature.

    Returns
    -------
    ndarray of shape (N, 2)
        A closed path does not repeat its first point.
    """
    from linework.skeletal.path import LINE

    verts = path.vertices()
    out = []
    for k, kind in enumerate(path.kinds):
        out.append(verts[k:k + 1])
        if kind == LINE:
            continue
        s0, ln = path.piece_start[k], path.piece_length[k]
        kappa = float(np.max(np.abs(path.curvature(s0 + ln * np.linspace(0, 1, 65)))))
        # the parameter is not arc length: oversample twice to cover uneven speed
        n = max(8, 2 * math.ceil(ln / math.sqrt(8 * tolerance / max(kappa, 1e-12))))
        t = np.linspace(0.0, 1.0, n + 1)[1:-1]
        out.append(path.evaluate(np.full(len(t), k), t)[0])
    if not path.closed:
        out.append(verts[-1:])
    return np.vstack(out)


# -- page output ------------------------------------------------------------------------------


def _colour_rgb(colour):
    """An SVG colour (``#rrggbb`` or any SVG colour name) as floats in [0, 1].

    Raises
    ------
    RenderError
        ``"none"`` (svgelements, which reads the others, takes what it cannot read for black).
    """
    text = str(colour)
    if len(text) == 7 and text.startswith("#"):
        try:
            return np.array([int(text[i:i + 2], 16) for i in (1, 3, 5)], float) / 255.0
        except ValueError:
            pass
    from svgelements import Color

    c = Color(text)
    if c.value is None:
        raise RenderError(f"unreadable colour {colour!r}")
    return np.array([c.red, c.green, c.blue], float) / 255.0


def page_drawing(shapes, width, height, background=None, labels=(), layer="page",
                 image_sampling=None):
    """The :class:`~linework.marks.drawing.Drawing` of a page, for the marks back ends.

    Each shape becomes a :class:`~linework.marks.drawing.DrawingShape` (opaque medium) in one
    layer, in painting order, its y flipped from the page's y down to the Drawing's y up: a
    filled item a fill, a cosmetic stroke a line of its width, a deformed image or gradient
    fill a :class:`~linework.marks.drawing.DrawingPicture` (its mesh clipped by its outline);
    an item with none of these paints nothing. A background is a first layer,
    ``"background"``, holding one rectangle over the page.

    Parameters
    ----------
    shapes : list of DeformedItem
        Page coordinates (SVG's: y down).
    width, height : float
    background : str, optional
        ``#rrggbb`` (or an SVG colour name).
    labels : iterable of (x, y, text, size)
        Captions, their baseline at (x, y) in page coordinates, grey ``#333333``.
    layer : str
        The name of the layer holding the shapes.
    image_sampling : {"mipmap", "linear", "nearest"}, optional
        Overrides every image's own sampling (for comparisons).

    Returns
    -------
    Drawing
    """
    from linework.marks.drawing import Drawing, DrawingLabel, DrawingLayer, DrawingShape, _size
    from linework.skeletal.picture_render import drawing_picture, is_mesh_item

    def up(polyline):
        xy = np.array(polyline, dtype=float).reshape(-1, 2)
        xy[:, 1] = height - xy[:, 1]
        return xy

    out = Drawing(_size(width), _size(height))
    if background is not None:
        page = np.array([[0.0, 0.0], [width, 0.0], [width, height], [0.0, height]])
        out.layers.append(DrawingLayer("background", shapes=[
            DrawingShape([page], _colour_rgb(background))]))  # fmt: skip
    items = []
    for it in shapes:
        if is_mesh_item(it):  # an image or a gradient: its mesh inside its outline
            picture = drawing_picture(it, height, image_sampling)
            if picture is not None:
                items.append(picture)
            continue
        kept = [(up(pl), bool(c)) for pl, c in zip(it.polylines, it.closed, strict=True)
                if len(pl)]  # fmt: skip
        if not kept:
            continue
        polys = [xy for xy, _ in kept]
        if it.fill and it.fill != "none":  # (filled and stroked: drawn filled, as before)
            items.append(DrawingShape(polys, _colour_rgb(it.fill), float(it.opacity),
                                      it.fill_rule))  # fmt: skip
        elif it.stroke and it.stroke != "none" and it.stroke_width > 0:
            items.append(DrawingShape(polys, _colour_rgb(it.stroke), float(it.opacity),
                                      line_width=float(it.stroke_width),
                                      closed=[c for _, c in kept]))  # fmt: skip
    texts = [DrawingLabel(float(x), height - float(y), str(text), float(size), np.full(3, 0.2))
             for x, y, text, size in labels]  # fmt: skip
    out.layers.append(DrawingLayer(layer, shapes=items, labels=texts))
    return out


def page_to_svg(shapes, width, height, background=None, labels=()):
    """SVG text of a page: :func:`page_drawing` through the marks' SVG writer."""
    from linework.marks.svg import drawing_to_svg

    return drawing_to_svg(page_drawing(shapes, width, height, background, labels))


def page_to_png(shapes, width, height, scale=1.0, background=None, labels=(),
                image_sampling=None):
    """PNG bytes of a page: :func:`page_drawing` through the marks' raster renderer.

    ``image_sampling`` (``"mipmap"``, ``"linear"``, ``"nearest"``) overrides the images' own.
    """
    from linework.marks.raster import render_png

    return render_png(page_drawing(shapes, width, height, background, labels,
                                   image_sampling=image_sampling), scale)


def page_to_pdf(shapes, width, height, scale=1.0, background=None, labels=()):
    """PDF bytes of a page: :func:`page_drawing` through the marks' PDF writer."""
    from linework.marks.pdf import render_pdf

    return render_pdf(page_drawing(shapes, width, height, background, labels), scale)


def page_bytes(shapes, filename, width, height, scale=1.0, background=None, labels=()):
    """The text or bytes of ``filename``'s format (.svg, .png, .pdf or the Drawing's .json)."""
    from linework.marks.files import drawing_bytes

    return drawing_bytes(page_drawing(shapes, width, height, background, labels), filename,
                         scale)  # fmt: skip


def write_page(shapes, filename, width, height, scale=1.0, background=None, labels=()):
    """Write a page whole or not at all (:func:`linework.atomic.write_atomic`)."""
    from linework.atomic import write_atomic

    write_atomic(str(filename), page_bytes(shapes, filename, width, height, scale, background,
                                           labels))


__all__ = ["DrawingContext", "flatten_path", "page_bytes", "page_drawing", "page_to_pdf",
           "page_to_png", "page_to_svg", "write_page"]
