"""Picture items beyond flat fills: raster images and gradient fills (§4.1 end, §7).

Both are :class:`~linework.skeletal.definition.PictureItem` subclasses, so that code which
knows only flat shapes still finds an outline in ``subpaths`` and a colour (or None) in
``fill``:

* :class:`ImageItem` — a raster image placed in definition coordinates by a 3×3 matrix (texel
  ``(x, y)``, x right and y down over ``[0, W] × [0, H]``, to definition coordinates;
  perspective allowed). ``subpaths`` is the outline drawn: the image's rectangle, or the SVG
  viewport that a ``slice`` crops it to. ``fill`` is None.
* :class:`GradientItem` — a filled shape painted with a :class:`~linework.skeletal.gradient.
  Gradient`; ``fill`` is the gradient's mean colour, a flat stand-in.

On application (:func:`~linework.skeletal.apply.apply_stroke`) each returns, instead of a plain
:class:`~linework.skeletal.apply.DeformedItem`, a :class:`~linework.skeletal.picture_mesh.
DeformedImage` or :class:`~linework.skeletal.picture_mesh.DeformedShading`: the deformed outline
plus a triangle mesh mapped exactly at its vertices (see ``picture_mesh.py``), which the
page's Drawing carries as a :class:`~linework.marks.drawing.DrawingPicture`
(``picture_render.py``), drawn by the marks back ends (``linework.marks.picture_meshes``).

Images are decoded with Pillow (PNG, JPEG and what else it reads) into straight 8-bit RGBA.
In SVG an ``<image>`` is placed by its x, y, width, height, preserveAspectRatio and transforms;
its ``href`` is a file (relative to the SVG's folder) or a ``data:`` URI. In JSON an image is
stored inline (base64 PNG) or by reference (a file name relative to the JSON file).
"""

from __future__ import annotations

import base64
import binascii
import io
import math
import os
import urllib.parse
from dataclasses import dataclass, field
from pathlib import Path as FsPath

import numpy as np

from linework.errors import DocumentError
from linework.skeletal.definition import PictureItem, SubPath
from linework.skeletal.gradient import Gradient, gradient_for, gradients_from_svg, url_reference

SAMPLINGS = ("mipmap", "linear", "nearest")
_MAX_PIXELS = 64_000_000  # larger images are refused rather than decoded (memory)


def _apply_h(h, pts):
    pts = np.asarray(pts, float)
    q = pts @ h[:2, :2].T + h[:2, 2]
    w = pts @ h[2, :2] + h[2, 2]
    return q / w[..., None]


def polygon_subpath(points):
    """A closed sub-path of straight lines through ``points`` (shape (K, 2))."""
    p = np.asarray(points, float)
    q = np.roll(p, -1, axis=0)
    ctrl = np.stack([p, p + (q - p) / 3, p + 2 * (q - p) / 3, q], axis=1)
    return SubPath(ctrl, np.ones(len(p), bool), True)


@dataclass
class ImageItem(PictureItem):
    """A raster image in the picture.

    Attributes
    ----------
    pixels : ndarray of shape (H, W, 4), uint8
        Straight (not premultiplied) RGBA.
    placement : ndarray of shape (3, 3)
        Texel coordinates → definition coordinates (homogeneous).
    source : str or None
        The file the pixels were read from (for JSON by reference), if any.
    sampling : {"mipmap", "linear", "nearest"}
        How the renderer filters the image: trilinear over a mipmap pyramid (the default,
        no aliasing when shrunk), bilinear, or nearest texel (pixel art).
    """

    pixels: np.ndarray | None = None
    placement: np.ndarray | None = None
    source: str | None = None
    sampling: str = "mipmap"
    _levels: list | None = field(default=None, repr=False, compare=False)

    def __post_init__(self):
        self.fill = None
        px = np.asarray(self.pixels)
        if px.ndim != 3 or px.shape[2] != 4 or px.dtype != np.uint8 or 0 in px.shape[:2]:
            raise DocumentError("an image item needs (H, W, 4) uint8 RGBA pixels")
        self.placement = np.asarray(self.placement, float).reshape(3, 3)
        if self.sampling not in SAMPLINGS:
            raise DocumentError(f"unknown image sampling {self.sampling!r} "
                                f"(expected {', '.join(SAMPLINGS)})")
        if not self.subpaths:
            h, w = px.shape[:2]
            self.subpaths = [polygon_subpath(_apply_h(self.placement, [(0, 0), (w, 0), (w, h),
                                                                       (0, h)]))]

    def texel(self, xy):
        """Texel coordinates of definition points, shape (M, 2) -> (M, 2)."""
        return _apply_h(np.linalg.inv(self.placement), xy)

    def deform_picture(self, smap, base, scale, tolerance, fill_override=None):
        """The image along ``smap``: ``base`` (its deformed outline) with a mesh.

        The colour override does not apply to an image (its pixels are its colours).
        """
        from linework.skeletal.picture_mesh import DeformedImage, Mesh, adaptive_grid, uv_box

        ctrl = np.concatenate([sp.ctrl.reshape(-1, 2) for sp in self.subpaths]) / scale
        uv, xy, tri = adaptive_grid(smap, uv_box(smap, ctrl), tolerance)
        mesh = Mesh(xy, tri, tex=self.texel(uv * scale))
        return DeformedImage(**_fields(base), mesh=mesh, image=self)

    def levels(self):
        """The mipmap pyramid, premultiplied RGBA uint8, full size first (built once)."""
        if self._levels is None:
            from linework.skeletal.picture_render import mip_pyramid

            self._levels = mip_pyramid(self.pixels)
        return self._levels


@dataclass
class GradientItem(PictureItem):
    """A filled shape painted with a gradient (``fill`` is its flat stand-in colour)."""

    gradient: Gradient | None = None

    def __post_init__(self):
        if not isinstance(self.gradient, Gradient):
            raise DocumentError("a gradient item needs a Gradient")
        if self.fill is None or self.fill == "#000000":
            self.fill = self.gradient.mean_hex()

    def deform_picture(self, smap, base, scale, tolerance, fill_override=None,
                       colour_tolerance=2.0 / 255):
        """The shape along ``smap`` with its colour field as a mesh of vertex colours.

        A colour override (``fill_override``) paints the shape flat in that colour instead.
        """
        if fill_override is not None:
            return base
        from linework.skeletal.picture_mesh import DeformedShading, Mesh, adaptive_grid, uv_box

        ctrl = np.concatenate([sp.ctrl.reshape(-1, 2) for sp in self.subpaths]) / scale
        grad = self.gradient
        uv, xy, tri = adaptive_grid(smap, uv_box(smap, ctrl), tolerance,
                                    colour=lambda q: grad.colour_at(q * scale),
                                    colour_tolerance=colour_tolerance)
        mesh = Mesh(xy, tri, colors=grad.colour_at(uv * scale))
        return DeformedShading(**_fields(base), mesh=mesh)


def _fields(item):
    return {k: getattr(item, k) for k in ("polylines", "closed", "fill", "stroke", "fill_rule",
                                         "stroke_width", "opacity")}


def transformed(item, m):
    """A copy of a picture item moved by an affine map ``m`` (3×3) of definition coordinates.

    For code that rearranges pictures (tiling along a stroke, anchoring): path control points,
    an image's placement and a gradient's field all move together.
    """
    m = np.asarray(m, float)
    if not np.allclose(m[2], (0, 0, 1)):
        raise DocumentError("picture items move by affine maps only (Béziers stay Béziers)")
    subs = [SubPath(sp.ctrl @ m[:2, :2].T + m[:2, 2], sp.is_line.copy(), sp.closed)
            for sp in item.subpaths]
    common = dict(fill=item.fill, fill_rule=item.fill_rule, stroke=item.stroke,
                  stroke_width=item.stroke_width, cosmetic=item.cosmetic, opacity=item.opacity,
                  id=item.id)
    if isinstance(item, ImageItem):
        return ImageItem(subs, **common, pixels=item.pixels, placement=m @ item.placement,
                         source=item.source, sampling=item.sampling)
    if isinstance(item, GradientItem):
        return GradientItem(subs, **common, gradient=item.gradient.transformed(m))
    return PictureItem(subs, **common)


# -- reading images ------------------------------------------------------------------------------


def decode_image(data, label):
    """Straight RGBA uint8 pixels of an encoded image (PNG, JPEG, ...), shape (H, W, 4)."""
    from PIL import Image

    try:
        with Image.open(io.BytesIO(data)) as im:
            if im.width * im.height > _MAX_PIXELS:
                raise DocumentError(f"{label}: image of {im.width}x{im.height} pixels is too "
                                    "large")
            im.load()
            if im.mode.startswith("I"):  # 16- or 32-bit grey: keep the top 8 bits
                a = np.asarray(im, dtype=np.float64)
                top = 65535.0 if a.max() > 255 else 255.0
                grey = np.clip(np.rint(a * (255.0 / top)), 0, 255).astype(np.uint8)
                rgba = np.dstack([grey, grey, grey, np.full_like(grey, 255)])
            else:
                rgba = np.asarray(im.convert("RGBA"))
    except DocumentError:
        raise
    except (OSError, ValueError, SyntaxError, EOFError, Image.DecompressionBombError) as exc:
        first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise DocumentError(f"{label}: cannot read image: {first}") from None
    return np.ascontiguousarray(rgba, dtype=np.uint8)


def encode_png(rgba):
    """PNG bytes of straight RGBA uint8 pixels (lossless)."""
    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(rgba, dtype=np.uint8), "RGBA").save(buf, "PNG")
    return buf.getvalue()


def read_image_file(filename, label=None):
    """``(pixels, absolute file name)`` of an image file; DocumentError if unreadable."""
    label = label or str(filename)
    try:
        data = FsPath(filename).read_bytes()
    except OSError as exc:
        raise DocumentError(f"{label}: cannot read: {exc.strerror or exc}") from None
    return decode_image(data, label), str(FsPath(filename).resolve())


def read_href(href, folder, label):
    """Pixels and source file of an ``href``: a ``data:`` URI or a file relative to ``folder``.

    Returns
    -------
    (ndarray of shape (H, W, 4), str or None)
    """
    h = href.strip()
    if h.startswith("data:"):
        head, sep, body = h[5:].partition(",")
        if not sep:
            raise DocumentError(f"{label}: malformed data URI (no comma)")
        try:
            if head.endswith(";base64"):
                data = base64.b64decode("".join(body.split()), validate=True)
            else:
                data = urllib.parse.unquote_to_bytes(body)
        except (binascii.Error, ValueError):
            raise DocumentError(f"{label}: data URI is not valid base64") from None
        return decode_image(data, f"{label} (data URI)"), None
    scheme = urllib.parse.urlparse(h).scheme
    if scheme == "file":
        h = urllib.parse.unquote(urllib.parse.urlparse(h).path)
    elif len(scheme) > 1:  # one letter is a Windows drive
        raise DocumentError(f"{label}: image {href!r}: only files and data URIs are read")
    path = FsPath(folder) / h
    return read_image_file(path, f"{label}: image {href!r}")


# -- SVG ---------------------------------------------------------------------------------------


class SvgPictures:
    """What reading images and gradients from one SVG text needs, gathered once.

    Parameters
    ----------
    text : str
        The SVG text.
    label : str
        The file name (or ``<svg text>``) for messages; an image's relative ``href`` resolves
        in its folder (the working directory for text).
    hinv : ndarray of shape (3, 3)
        Picture coordinates → definition coordinates (the definition box's inverse).
    """

    def __init__(self, text, label, hinv):
        self.text = text
        self.label = label
        self.hinv = np.asarray(hinv, float)
        self.folder = (FsPath(label).resolve().parent if label != "<svg text>"
                       else FsPath.cwd())
        self._gradients = None
        self._plain = None

    def gradients(self):
        if self._gradients is None:
            self._gradients = gradients_from_svg(self.text)
        return self._gradients

    def plain(self, index):
        """Element ``index`` of ``doc.elements()`` parsed without reification: its own
        coordinates and its full transform (the reified one has the transform baked in)."""
        if self._plain is None:
            import svgelements as se

            doc = se.SVG.parse(io.StringIO(self.text), reify=False)
            self._plain = list(doc.elements())
            vb = doc.viewbox
            self.viewport = ((vb.width, vb.height) if vb is not None
                             else (doc.width or 100.0, doc.height or 100.0))
        return self._plain[index]

    def image_item(self, e, index):
        """The :class:`ImageItem` of an svgelements ``Image``."""
        own = e.values.get("attributes", {})
        name = e.id or f"image {index}"
        where = f"{self.label}: {name}"
        href = own.get("href") or own.get("{http://www.w3.org/1999/xlink}href")
        if not href:
            raise DocumentError(f"{where}: <image> has no href")
        pixels, source = read_href(href, self.folder, where)
        ih, iw = pixels.shape[:2]
        pe = self.plain(index)
        x = float(pe.x or 0.0) if "x" in own else 0.0
        y = float(pe.y or 0.0) if "y" in own else 0.0
        w = float(pe.width) if "width" in own and own["width"] != "auto" else float(iw)
        h = float(pe.height) if "height" in own and own["height"] != "auto" else float(ih)
        if not (w > 0 and h > 0):
            return []  # SVG: a zero-sized image is not drawn
        local, viewport = _fit(iw, ih, x, y, w, h, own.get("preserveAspectRatio", ""), where)
        from linework.skeletal.gradient import _matrix

        to_def = self.hinv @ _matrix(pe.transform)
        placement = to_def @ local
        if viewport is not None:  # slice: the image is cropped to its viewport
            subs = [polygon_subpath(_apply_h(to_def, viewport))]
        else:
            subs = [polygon_subpath(_apply_h(placement, [(0, 0), (iw, 0), (iw, ih),
                                                         (0, ih)]))]
        rendering = (e.values.get("image-rendering") or "").strip()
        sampling = "nearest" if rendering in ("pixelated", "optimizeSpeed", "crisp-edges") \
            else "mipmap"
        opacity = float(e.values.get("opacity", 1.0) or 1.0)
        return [ImageItem(subs, fill=None, opacity=opacity, pixels=pixels,
                          placement=placement, source=source, sampling=sampling)]

    def gradient_item(self, e, index, paint, subs, rule, opacity, which="fill"):
        """The item for a shape filled (``which="fill"``) or outlined (``"stroke"``, ``subs``
        then being the outline) with ``paint`` = ``url(#id)``.

        Returns
        -------
        list of PictureItem
            A :class:`GradientItem`; a flat item for a one-stop gradient; nothing when SVG
            paints nothing.
        """
        ref = url_reference(paint)
        kind = f"{which}-opacity"
        try:
            paint_opacity = float(e.values.get(kind, 1.0) or 1.0)
        except ValueError:
            raise DocumentError(f"{self.label}: {e.id or type(e).__name__}: {kind} is not a "
                                "number") from None
        where = f"{self.label}: element {e.id or type(e).__name__ + ' ' + str(index)}"
        pe = self.plain(index)
        g = gradient_for(self.gradients(), ref, pe, self.hinv, where, self.viewport,
                         paint_opacity)
        if g is None:
            return []
        if not isinstance(g, Gradient):  # one stop: a flat colour
            r, gg, b = (math.floor(255 * float(c) + 0.5) for c in g[:3])
            return [PictureItem(subs, fill=f"#{r:02x}{gg:02x}{b:02x}", fill_rule=rule,
                                opacity=opacity * float(g[3]))]
        return [GradientItem(subs, fill=None, fill_rule=rule, opacity=opacity, gradient=g)]


def _fit(iw, ih, x, y, w, h, par, where):
    """SVG's preserveAspectRatio: texel → local matrix, and the viewport corners when the
    image is cropped to it (``slice``), else None."""
    parts = par.split()
    if parts and parts[0] == "defer":
        parts = parts[1:]
    align = parts[0] if parts else "xMidYMid"
    mode = parts[1] if len(parts) > 1 else "meet"
    if align == "none":
        return np.array([[w / iw, 0, x], [0, h / ih, y], [0, 0, 1.0]]), None
    if len(align) != 8 or align[:4] not in ("xMin", "xMid", "xMax") \
            or align[4:] not in ("YMin", "YMid", "YMax") or mode not in ("meet", "slice"):
        raise DocumentError(f"{where}: bad preserveAspectRatio {par!r}")
    s = min(w / iw, h / ih) if mode == "meet" else max(w / iw, h / ih)
    fx = {"xMin": 0.0, "xMid": 0.5, "xMax": 1.0}[align[:4]]
    fy = {"YMin": 0.0, "YMid": 0.5, "YMax": 1.0}[align[4:]]
    tx = x + fx * (w - s * iw)
    ty = y + fy * (h - s * ih)
    local = np.array([[s, 0, tx], [0, s, ty], [0, 0, 1.0]])
    crop = None
    if mode == "slice":
        crop = np.array([(x, y), (x + w, y), (x + w, y + h), (x, y + h)], float)
    return local, crop


# -- building a definition from an image -----------------------------------------------------


def definition_from_image(cls, source, name=None, backbone=None, thickness=None, length=None,
                          sampling="mipmap"):
    """See :meth:`StrokeDefinition.from_image`."""
    if isinstance(source, np.ndarray):
        pixels, src, label = _as_rgba(source), None, "<image array>"
    else:
        pixels, src = read_image_file(source)
        label = str(source)
    ih, iw = pixels.shape[:2]
    if backbone is None:
        a, b = np.array([0.0, ih / 2]), np.array([float(iw), ih / 2])
    else:
        try:
            a, b = (np.asarray(p, float).reshape(2) for p in backbone)
        except (TypeError, ValueError):
            raise DocumentError(f"{label}: backbone must be two points ((x0, y0), (x1, y1)) "
                                "in pixels") from None
    ab = float(np.hypot(*(b - a)))
    if not ab > 0:
        raise DocumentError(f"{label}: the backbone has no length")
    e1 = (b - a) / ab
    e2 = np.array([-e1[1], e1[0]])
    h = np.array([[e1[0], e2[0], a[0]], [e1[1], e2[1], a[1]], [0, 0, 1.0]])
    ref_len = ab if length is None else float(length)
    ref_th = float(ih) if thickness is None else float(thickness)
    item = ImageItem([], fill=None, pixels=pixels, placement=np.linalg.inv(h), source=src,
                     sampling=sampling)
    if name is None:
        name = FsPath(label).stem if src is not None else "image"
    return cls([item], ref_len, ref_th, name=name)


def _as_rgba(a):
    a = np.asarray(a)
    if a.ndim == 2:
        a = a[..., None]
    if a.ndim != 3 or a.shape[2] not in (1, 3, 4) or 0 in a.shape[:2]:
        raise DocumentError("an image array must have shape (H, W), (H, W, 3) or (H, W, 4)")
    if a.dtype != np.uint8:
        if not np.issubdtype(a.dtype, np.floating):
            raise DocumentError("an image array must be uint8, or floats in [0, 1]")
        a = np.clip(np.rint(np.nan_to_num(a) * 255.0), 0, 255).astype(np.uint8)
    if a.shape[2] == 1:
        a = np.repeat(a, 3, axis=2)
    if a.shape[2] == 3:
        a = np.dstack([a, np.full(a.shape[:2], 255, np.uint8)])
    return np.ascontiguousarray(a)


# -- JSON ----------------------------------------------------------------------------------------


def item_json_extra(item, folder=None, images="inline"):
    """The keys a non-flat item adds to its JSON entry (none for a flat item).

    Parameters
    ----------
    folder : path, optional
        Where the JSON file is written: an image stored by reference is named relative to it.
    images : {"inline", "reference"}
        An image without a source file is stored inline either way.
    """
    if isinstance(item, ImageItem):
        out = {"kind": "image", "placement": [[float(x) for x in r] for r in item.placement],
               "sampling": item.sampling}
        if images == "reference" and item.source is not None:
            ref = item.source
            if folder is not None:
                ref = os.path.relpath(item.source, FsPath(folder).resolve())
            out["file"] = FsPath(ref).as_posix()
        else:
            out["png"] = base64.b64encode(encode_png(item.pixels)).decode("ascii")
        return out
    if isinstance(item, GradientItem):
        return {"gradient": item.gradient.to_json()}
    return {}


def item_from_json(entry, item, folder=None, where="item"):
    """Upgrade a flat item read from JSON to its kind (an image or a gradient fill), if any."""
    if entry.get("kind", "path") == "image":
        if "placement" not in entry:
            raise DocumentError(f"{where}: an image item has no 'placement'")
        if "png" in entry:
            try:
                data = base64.b64decode(entry["png"], validate=True)
            except (binascii.Error, ValueError, TypeError):
                raise DocumentError(f"{where}: 'png' is not valid base64") from None
            pixels, source = decode_image(data, f"{where}: png"), None
        elif "file" in entry:
            base = FsPath(folder) if folder is not None else FsPath.cwd()
            pixels, source = read_image_file(base / entry["file"],
                                             f"{where}: image {entry['file']!r}")
        else:
            raise DocumentError(f"{where}: an image item needs 'png' (inline) or 'file'")
        try:
            placement = np.asarray(entry["placement"], float).reshape(3, 3)
        except (TypeError, ValueError):
            raise DocumentError(f"{where}: 'placement' must be a 3x3 matrix") from None
        return ImageItem(item.subpaths, fill=None, opacity=item.opacity, id=item.id,
                         pixels=pixels,
                         placement=placement, source=source,
                         sampling=str(entry.get("sampling", "mipmap")))
    if entry.get("kind", "path") != "path":
        raise DocumentError(f"{where}: unknown item kind {entry['kind']!r} (expected path "
                            "or image)")
    if "gradient" in entry:
        g = Gradient.from_json(entry["gradient"], f"{where}: gradient")
        return GradientItem(item.subpaths, fill=item.fill, fill_rule=item.fill_rule,
                            opacity=item.opacity, id=item.id, gradient=g)
    return item


__all__ = ["SAMPLINGS", "GradientItem", "ImageItem", "SvgPictures", "decode_image",
           "definition_from_image", "encode_png", "item_from_json", "item_json_extra",
           "polygon_subpath", "read_href", "read_image_file", "transformed"]
