"""Pictures beyond flat fills: raster images and gradients deformed along a path (§4.1, §7)."""

import base64
import io
import json
import math

import numpy as np
import pytest
from PIL import Image

from linework.cli import main
from linework.errors import DocumentError
from linework.skeletal import Path, SkeletalMap, StrokeDefinition, apply_stroke, parse_path
from linework.skeletal.context import DrawingContext, page_to_pdf, page_to_png, page_to_svg
from linework.skeletal.gradient import Gradient
from linework.skeletal.picture_items import GradientItem, ImageItem, transformed
from linework.skeletal.picture_mesh import DeformedImage, DeformedShading, adaptive_grid
from linework.skeletal.picture_render import level_of_detail, mip_pyramid, vertex_levels

CURVE = "M20,150 C80,20 220,260 300,110"


def _png_bytes(rgba):
    buf = io.BytesIO()
    Image.fromarray(np.asarray(rgba, np.uint8)).save(buf, "PNG")
    return buf.getvalue()


def _decode(png):
    return np.asarray(Image.open(io.BytesIO(png))).astype(float)


def _smooth_image(w=96, h=32):
    """Low-frequency colours: bilinear reconstruction is accurate, so sampling tests are too."""
    y, x = np.mgrid[0:h, 0:w] + 0.5
    r = 128 + 100 * np.sin(2 * np.pi * x / w)
    g = 128 + 100 * np.cos(2 * np.pi * y / h)
    b = 40 + 170 * x / w
    return np.dstack([r, g, b, np.full_like(x, 255)]).astype(np.uint8)


def _bilinear(img, xy):
    """Bilinear samples of an (H, W, C) image at pixel-space points (pixel centres at +0.5)."""
    x, y = xy[:, 0] - 0.5, xy[:, 1] - 0.5
    x0, y0 = np.floor(x).astype(int), np.floor(y).astype(int)
    fx, fy = (x - x0)[:, None], (y - y0)[:, None]
    h, w = img.shape[:2]

    def px(i, j):
        return img[np.clip(j, 0, h - 1), np.clip(i, 0, w - 1)]

    return ((1 - fx) * (1 - fy) * px(x0, y0) + fx * (1 - fy) * px(x0 + 1, y0)
            + (1 - fx) * fy * px(x0, y0 + 1) + fx * fy * px(x0 + 1, y0 + 1))


def _interior_points(definition, n, margin, rng):
    """Random definition points at least ``margin`` inside the reference band."""
    L, T = definition.length, definition.thickness
    return np.column_stack([rng.uniform(margin, L - margin, n),
                            rng.uniform(-T / 2 + margin, T / 2 - margin, n)])


# -- raster images --------------------------------------------------------------------------------


def test_straight_path_of_reference_length_reproduces_the_image():
    rng = np.random.default_rng(5)
    img = rng.integers(0, 256, (24, 48, 4), dtype=np.uint8)
    img[..., 3] = 255
    d = StrokeDefinition.from_image(img)
    assert (d.length, d.thickness) == (48.0, 24.0)
    out = apply_stroke(d, Path.polyline([(10, 20), (58, 20)]), width=24.0)
    assert isinstance(out[0], DeformedImage)
    page = _decode(page_to_png(out, 70, 40))
    got = page[8:32, 10:58]
    diff = np.abs(got - img[..., :3])
    assert diff.max() <= 1.0  # noise, texel for pixel: nothing is resampled
    assert np.all(page[:8] == 255) and np.all(page[32:] == 255)  # nothing outside


def test_straight_scaled_path_matches_skia_drawing_the_image_undeformed():
    import skia

    img = _smooth_image(64, 16)
    d = StrokeDefinition.from_image(img)
    # twice the reference length and width: bilinear magnification, as drawImageRect's
    out = apply_stroke(d, Path.polyline([(4, 20), (132, 20)]), width=32.0)
    page = _decode(page_to_png(out, 140, 40))
    surface = skia.Surface(140, 40)
    canvas = surface.getCanvas()
    canvas.clear(skia.ColorWHITE)
    canvas.drawImageRect(skia.Image.fromarray(img, colorType=skia.ColorType.kRGBA_8888_ColorType),
                         skia.Rect.MakeLTRB(4, 4, 132, 36),
                         skia.SamplingOptions(skia.FilterMode.kLinear, skia.MipmapMode.kNone))
    ref = surface.makeImageSnapshot().toarray(
        colorType=skia.ColorType.kRGBA_8888_ColorType)[..., :3].astype(float)
    diff = np.abs(page - ref)
    mse = float(np.mean(diff[5:35, 5:131] ** 2))
    psnr = 10 * math.log10(255.0**2 / max(mse, 1e-12))
    assert diff[5:35, 5:131].max() <= 2.0 and psnr > 50


@pytest.mark.parametrize("reverse", [False, True])
def test_curved_path_keeps_image_colours_at_mapped_points(reverse):
    img = _smooth_image()
    d = StrokeDefinition.from_image(img)
    width = 40.0
    out = apply_stroke(d, CURVE, width=width, reverse=reverse, tolerance=0.05)
    page = _decode(page_to_png(out, 320, 260))
    smap = SkeletalMap(parse_path(CURVE), width=width, reverse=reverse, extent=d.extent())
    pts = _interior_points(d, 400, 3.0, np.random.default_rng(1))
    uv = d.uv(pts)
    xy = smap.map_uv(uv[:, 0], uv[:, 1])
    expected = _bilinear(img[..., :3].astype(float), d.items[0].texel(pts))
    got = _bilinear(page, xy)
    assert np.abs(got - expected).max() <= 3.0  # measured 0.8-0.9 of 255
    assert np.sqrt(np.mean((got - expected) ** 2)) <= 0.6  # measured 0.21


def test_mipmapping_reduces_aliasing_when_the_stroke_is_much_smaller():
    y, x = np.mgrid[0:256, 0:1024]
    g = (127.5 + 127.5 * np.sin(x * 2.1 + y * 0.3) * np.cos(y * 1.7)).astype(np.uint8)
    d = StrokeDefinition.from_image(np.dstack([g, 255 - g, g // 2 + 60]))
    out = apply_stroke(d, "M10,60 C40,10 80,110 110,60", width=25.0)  # ~10x smaller

    def render(scale, sampling):
        return _decode(page_to_png(out, 120, 120, scale=scale, image_sampling=sampling))

    # the reference: 8x supersampled, then box-filtered down to the page's pixels
    ref = render(8, "mipmap").reshape(120, 8, 120, 8, 3).mean(axis=(1, 3))
    rms = {s: float(np.sqrt(np.mean((render(1, s) - ref) ** 2)))
           for s in ("nearest", "linear", "mipmap")}
    assert rms["mipmap"] < 3.0
    assert rms["mipmap"] < 0.2 * rms["nearest"]
    assert rms["mipmap"] < 0.3 * rms["linear"]


def test_image_sampling_nearest_is_kept_per_item_and_in_json(tmp_path):
    d = StrokeDefinition.from_image(_smooth_image(8, 4), sampling="nearest")
    f = tmp_path / "pix.json"
    d.save(f)
    assert StrokeDefinition.load(f).items[0].sampling == "nearest"
    with pytest.raises(DocumentError, match="unknown image sampling"):
        StrokeDefinition.from_image(_smooth_image(8, 4), sampling="cubic")


def test_level_of_detail_and_pyramid_are_analytic():
    # a triangle showing 4x4 texels per device pixel: lambda = 2
    xy = np.array([[0.0, 0.0], [10.0, 0.0], [0.0, 10.0]])
    tri = np.array([[0, 1, 2]])
    assert level_of_detail(xy, 4 * xy, tri)[0] == pytest.approx(2.0, abs=1e-12)
    assert level_of_detail(xy, xy @ [[0.5, 0], [0, 3.0]], tri)[0] == pytest.approx(
        math.log2(3.0), abs=1e-12)  # the larger footprint counts
    # per-vertex weights of the levels around each vertex's lambda sum to 255 (one)
    rng = np.random.default_rng(9)
    xy = rng.uniform(0, 50, (40, 2))
    tri = np.array([rng.choice(40, 3, replace=False) for _ in range(60)])
    levels, weights = vertex_levels(xy, xy * rng.uniform(0.5, 20, (40, 1)), tri, 5)
    assert np.all(np.sum(weights, axis=0) == 255) and set(levels) <= set(range(5))
    tri = np.array([[0, 1, 2]])
    xy = np.array([[0.0, 0.0], [10.0, 0.0], [0.0, 10.0]])
    flat = np.zeros((1, 3, 2))  # a degenerate triangle: level 0
    assert level_of_detail(flat.reshape(3, 2), flat.reshape(3, 2), tri)[0] == 0.0
    px = np.zeros((5, 6, 4), np.uint8)
    px[..., 3] = 255
    px[::2, ::2, :3] = 200
    levels = mip_pyramid(px)
    assert [lv.shape[:2] for lv in levels] == [(5, 6), (3, 3), (2, 2), (1, 1)]
    assert levels[1][0, 0, 0] == 50  # one of four texels lit
    half = px.copy()
    half[..., 3] = 128
    assert mip_pyramid(half)[0][0, 0, 0] == round(200 * 128 / 255)  # premultiplied


@pytest.mark.parametrize("path,kw", [
    (CURVE, {}), ("M20,100 L120,40 L220,120 L300,60", {"joint": "round"}),
    (CURVE, {"shear": 0.3}),  # with shear every grid point is mapped (not separable)
], ids=["curve", "polyline", "shear"])
def test_mesh_stays_within_tolerance_of_the_map_inside_cells(path, kw):
    d = StrokeDefinition.from_image(_smooth_image())
    smap = SkeletalMap(parse_path(path), width=60.0, extent=d.extent(), **kw)
    tol = 0.1
    uv, xy, tri = adaptive_grid(smap, (0.0, 1.0, -0.5, 0.5), tol)
    # random barycentric points of every triangle: the mesh's point against the exact map's
    rng = np.random.default_rng(3)
    w = rng.dirichlet(np.ones(3), len(tri))
    mesh_xy = np.einsum("tk,tkd->td", w, xy[tri])
    mesh_uv = np.einsum("tk,tkd->td", w, uv[tri])
    exact = smap.map_uv(mesh_uv[:, 0], mesh_uv[:, 1])
    assert np.linalg.norm(mesh_xy - exact, axis=1).max() <= tol  # measured 0.02-0.04
    # the ribs turn along u: more columns than rows
    assert len(np.unique(uv[:, 0])) > len(np.unique(uv[:, 1]))


def test_polyline_path_and_twist_give_finite_meshes():
    d = StrokeDefinition.from_image(_smooth_image())
    for path, kw in [("M20,100 L120,40 L220,120 L300,60", {"joint": "round"}),
                     (CURVE, {"twist": [(0.0, 0.0), (1.0, math.pi)]})]:
        out = apply_stroke(d, path, width=40.0, **kw)
        m = out[0].mesh
        assert len(m.triangles) and np.all(np.isfinite(m.positions))
        assert np.all(np.isfinite(m.tex))


# -- SVG <image> ----------------------------------------------------------------------------------


def _svg_with_image(href, extra=""):
    return (f'<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink"'
            f' width="100" height="60"><image x="0" y="10" width="40" height="40" '
            f'xlink:href="{href}" {extra}/>'
            '<line id="backbone" x1="0" y1="30" x2="100" y2="30" data-thickness="40"/></svg>')


@pytest.mark.parametrize("par,corners", [
    ("", [(0, -10), (40, -10), (40, 10), (0, 10)]),  # xMidYMid meet: 40x20, centred
    ('preserveAspectRatio="none"', [(0, -20), (40, -20), (40, 20), (0, 20)]),
    ('preserveAspectRatio="xMinYMin slice"', [(0, -20), (40, -20), (40, 20), (0, 20)]),
])
def test_svg_image_is_placed_by_its_viewport(par, corners):
    uri = "data:image/png;base64," + base64.b64encode(_png_bytes(_smooth_image(20, 10))).decode()
    d = StrokeDefinition.from_svg(_svg_with_image(uri, par))
    (item,) = d.items
    assert isinstance(item, ImageItem) and item.fill is None
    assert np.allclose(item.subpaths[0].ctrl[:, 0], corners, atol=1e-9)
    if "slice" in par:  # scaled by 4 to cover 40x40, anchored top left: texel (5, 5) at (20, 0)
        assert np.allclose(item.placement @ [5, 5, 1], [20, 0, 1], atol=1e-9)


def test_svg_image_file_resolves_next_to_the_svg(tmp_path):
    (tmp_path / "tex").mkdir()
    (tmp_path / "tex" / "brush.png").write_bytes(_png_bytes(_smooth_image(20, 20)))
    f = tmp_path / "def.svg"
    f.write_text(_svg_with_image("tex/brush.png", 'style="image-rendering:pixelated"'))
    d = StrokeDefinition.from_svg(f)
    assert d.items[0].source == str((tmp_path / "tex" / "brush.png").resolve())
    assert d.items[0].sampling == "nearest"


# -- gradients ----------------------------------------------------------------------------------


GRADIENT_SVG = """<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink"
 width="200" height="60">
<defs>
 <linearGradient id="base" spreadMethod="reflect">
  <stop offset="0" stop-color="#ff0000"/><stop offset="0.5" stop-color="#ffff00"/>
  <stop offset="1" style="stop-color:#0000ff;stop-opacity:1"/></linearGradient>
 <linearGradient id="across" xlink:href="#base" x1="0" y1="0" x2="0" y2="1"/>
 <linearGradient id="stripes" xlink:href="#base" x1="0" y1="0" x2="0.25" y2="0"/>
 <radialGradient id="spot" cx="150" cy="30" r="14" fx="146" fy="26"
  gradientUnits="userSpaceOnUse">
  <stop offset="0" stop-color="white"/><stop offset="1" stop-color="#206020"/></radialGradient>
</defs>
<g transform="translate(0,10)">
 <rect x="0" y="0" width="200" height="20" fill="url(#stripes)"/>
 <rect x="0" y="20" width="200" height="20" fill="url(#across)"/>
</g>
<circle cx="150" cy="30" r="14" fill="url(#spot)"/>
<line id="backbone" x1="0" y1="30" x2="200" y2="30" data-thickness="40"/>
</svg>"""


def test_gradients_are_read_with_inheritance_units_and_transforms():
    d = StrokeDefinition.from_svg(GRADIENT_SVG)
    assert [type(it).__name__ for it in d.items] == ["GradientItem"] * 3
    stripes, across, spot = (it.gradient for it in d.items)
    assert len(stripes.offsets) == 3 and stripes.spread == "reflect"  # stops from #base
    # stripes: bounding-box units, 50 wide along x; reflect: red, yellow, blue, yellow, red
    red, yellow, blue = [1, 0, 0, 1], [1, 1, 0, 1], [0, 0, 1, 1]
    pts = np.array([[0, -10], [25, -10], [50, -10], [75, 0], [100, -20]], float)
    assert np.allclose(stripes.colour_at(pts), [red, yellow, blue, yellow, red], atol=1e-12)
    # across: y from the rect's top (definition y = 0) to its bottom (y = 20)
    assert np.allclose(across.colour_at(np.array([[7.0, 0.0], [9.0, 10.0], [3.0, 20.0]])),
                       [red, yellow, blue], atol=1e-12)
    # the radial's focal point is white, its circle dark green
    assert np.allclose(spot.colour_at(np.array([[146.0, -4.0]]))[0], [1, 1, 1, 1])
    ring = np.array([[150 + 14 * math.cos(a), 14 * math.sin(a)] for a in np.linspace(0, 6, 7)])
    assert np.allclose(spot.colour_at(ring), [0x20 / 255, 0x60 / 255, 0x20 / 255, 1], atol=1e-9)


def test_gradient_parameter_analytic():
    eye = np.eye(3)
    lin = Gradient("linear", [0, 1], [[0, 0, 0, 1], [1, 1, 1, 1]], (10, 0, 30, 0), eye, "repeat")
    assert np.allclose(lin.parameter(np.array([[10, 5], [20, -3], [45, 0]])), [0, 0.5, 1.75])
    assert np.allclose(lin.colour_at(np.array([[45.0, 0]]))[0, 0], 0.75)
    rad = Gradient("radial", [0, 1], [[0, 0, 0, 1], [1, 1, 1, 1]], (0, 0, 10, 0, 0, 0), eye)
    p = np.random.default_rng(0).normal(size=(50, 2)) * 6
    assert np.allclose(rad.parameter(p), np.hypot(p[:, 0], p[:, 1]) / 10, atol=1e-12)
    # a focal point outside the circle is pulled onto it (SVG 1.1): every point has a colour
    out = Gradient("radial", [0, 1], [[0, 0, 0, 1], [1, 1, 1, 1]], (0, 0, 10, 20, 0, 0), eye)
    assert np.all(np.isfinite(out.colour_at(p)))
    # a transformed field: the colour at m(p) is the old colour at p
    m = np.array([[0.0, -2.0, 5.0], [2.0, 0.0, 1.0], [0, 0, 1]])
    moved = lin.transformed(m)
    mp = p @ m[:2, :2].T + m[:2, 2]
    assert np.allclose(moved.colour_at(mp), lin.colour_at(p), atol=1e-12)


@pytest.mark.parametrize("path", [CURVE, "M20,120 L140,40 L300,140"], ids=["curve", "polyline"])
def test_gradation_lines_bend_with_the_flesh(path):
    d = StrokeDefinition.from_svg(GRADIENT_SVG)
    width = 50.0
    out = apply_stroke(d, path, width=width, joint="round", tolerance=0.05)
    assert all(isinstance(o, DeformedShading) for o in out)
    page = _decode(page_to_png(out, 320, 260, scale=2.0))
    smap = SkeletalMap(parse_path(path), width=width, joint="round", extent=d.extent())
    rng = np.random.default_rng(7)
    pts = _interior_points(d, 600, 3.0, rng)
    # points inside the spot are painted by it (drawn last), the others by the stripes/across
    in_spot = np.hypot(pts[:, 0] - 150, pts[:, 1]) < 12.0
    near_edge = (np.abs(np.hypot(pts[:, 0] - 150, pts[:, 1]) - 14) < 3) | (np.abs(pts[:, 1]) < 2)
    pts, in_spot = pts[~near_edge], in_spot[~near_edge]
    top = pts[:, 1] < 0
    expected = np.where(in_spot[:, None], d.items[2].gradient.colour_at(pts),
                        np.where(top[:, None], d.items[0].gradient.colour_at(pts),
                                 d.items[1].gradient.colour_at(pts)))[:, :3] * 255
    uv = d.uv(pts)
    xy = smap.map_uv(uv[:, 0], uv[:, 1])
    got = _bilinear(page, 2.0 * xy)
    err = np.abs(got - expected)
    assert err.max() <= 6.0  # measured 3.5 of 255, where the reflected stripes turn
    assert np.median(err) <= 0.5  # measured 0.11


def test_colour_override_paints_a_gradient_flat_and_leaves_images_alone():
    d = StrokeDefinition.from_svg(GRADIENT_SVG)
    out = apply_stroke(d, CURVE, width=30.0, fill="#123456")
    assert all(type(o).__name__ == "DeformedItem" and o.fill == "#123456" for o in out)
    img = StrokeDefinition.from_image(_smooth_image())
    assert isinstance(apply_stroke(img, CURVE, fill="#123456")[0], DeformedImage)


def test_transformed_items_move_outline_placement_and_field_together():
    img = StrokeDefinition.from_image(_smooth_image()).items[0]
    m = np.array([[2.0, 0, 5], [0, 1.0, -3], [0, 0, 1]])
    moved = transformed(img, m)
    assert np.allclose(moved.subpaths[0].ctrl, img.subpaths[0].ctrl @ m[:2, :2].T + m[:2, 2])
    p = np.array([[10.0, 3.0], [50.0, -7.0]])
    assert np.allclose(moved.texel(p @ m[:2, :2].T + m[:2, 2]), img.texel(p))
    g = StrokeDefinition.from_svg(GRADIENT_SVG).items[0]
    assert isinstance(transformed(g, m), GradientItem)
    with pytest.raises(DocumentError, match="affine"):
        transformed(img, np.array([[1, 0, 0], [0, 1, 0], [0.01, 0, 1]]))


# -- JSON ------------------------------------------------------------------------------------------


def test_json_stores_images_inline_or_by_reference(tmp_path):
    src = tmp_path / "img" / "brush.png"
    src.parent.mkdir()
    px = np.random.default_rng(2).integers(0, 256, (9, 13, 4), dtype=np.uint8)
    src.write_bytes(_png_bytes(px))
    d = StrokeDefinition.from_image(src, thickness=6.0)
    inline = tmp_path / "inline.json"
    d.save(inline)
    data = json.loads(inline.read_text())
    assert data["version"] == 2 and "png" in data["items"][0]
    ref = tmp_path / "defs" / "ref.json"
    ref.parent.mkdir()
    d.save(ref, images="reference")
    assert json.loads(ref.read_text())["items"][0]["file"] == "../img/brush.png"
    for f in (inline, ref):
        e = StrokeDefinition.load(f)
        assert np.array_equal(e.items[0].pixels, px)  # lossless, alpha included
        assert np.allclose(e.items[0].placement, d.items[0].placement, rtol=0, atol=0)
        assert e.thickness == 6.0


def test_json_round_trips_gradients_and_old_files_still_load(tmp_path):
    d = StrokeDefinition.from_svg(GRADIENT_SVG)
    f = tmp_path / "g.json"
    d.save(f)
    e = StrokeDefinition.load(f)
    assert e.to_json() == d.to_json()
    p = np.random.default_rng(4).uniform(-20, 200, (30, 2))
    for a, b in zip(d.items, e.items, strict=True):
        assert np.array_equal(a.gradient.colour_at(p), b.gradient.colour_at(p))
    # a version-1 file (flat fills only) loads as before, and flat definitions still write 1
    old = {"format": "linework.skeletal-definition", "version": 1, "name": "x", "length": 10,
           "thickness": 2, "items": [{"d": "M0,-1 L10,-1 L10,1 Z", "fill": "#ff0000"}]}
    flat = StrokeDefinition.from_json(old)
    assert flat.to_json()["version"] == 1 and flat.items[0].fill == "#ff0000"
    with pytest.raises(DocumentError, match="version 3 is not one this linework reads"):
        StrokeDefinition.from_json({**old, "version": 3})


# -- output formats and documents --------------------------------------------------------------


def test_svg_and_pdf_embed_the_mesh_as_a_clipped_raster():
    img = StrokeDefinition.from_image(_smooth_image())
    grad = StrokeDefinition.from_svg(GRADIENT_SVG)
    shapes = apply_stroke(img, CURVE, width=40.0) + apply_stroke(grad, CURVE, width=30.0)
    svg = page_to_svg(shapes, 320, 260)
    assert svg.count("<clipPath") == 4 and svg.count("<image") == 4
    assert 'xmlns:xlink="http://www.w3.org/1999/xlink"' in svg
    uri = svg.split('xlink:href="data:image/png;base64,')[1].split('"')[0]
    tile = np.asarray(Image.open(io.BytesIO(base64.b64decode(uri))))
    assert tile.shape[2] == 4 and tile.shape[1] > 2 * 280  # the image's detail: >= 2 px/unit
    pdf = page_to_pdf(shapes, 320, 260)
    assert pdf.count(b"/Subtype /Image") >= 4


def test_document_with_an_image_definition_renders_through_the_cli(tmp_path, capsys):
    (tmp_path / "brush.png").write_bytes(_png_bytes(_smooth_image()))
    d = StrokeDefinition.from_image(tmp_path / "brush.png")
    entry = d.to_json(tmp_path, images="reference")
    entry.pop("format")
    doc = {"width": 320, "height": 260, "definitions": {"b": entry},
           "strokes": [{"definition": "b", "path": CURVE, "width": 30,
                        "twist": [[0, 0], [1, 60]]}]}
    f = tmp_path / "doc.json"
    f.write_text(json.dumps(doc))
    out = tmp_path / "out.png"
    assert main(["render", str(f), "-o", str(out)]) == 0
    page = np.asarray(Image.open(out)).astype(float)
    assert (page.std(axis=2) > 20).sum() > 1000  # coloured pixels, not only black and white
    (tmp_path / "brush.png").unlink()
    code = main(["render", str(f), "-o", str(out)])
    err = capsys.readouterr().err.strip()
    assert code == 2 and "brush.png" in err and "\n" not in err


def test_drawing_context_strokes_images_and_varying_twist():
    ctx = DrawingContext(320, 260)
    ctx.setstroke(StrokeDefinition.from_image(_smooth_image()))
    ctx.setstrokewidth(30)
    ctx.settwist([(0.0, 0.0), (1.0, 180.0)])
    ctx.newpath()
    ctx.appendpath(CURVE)
    ctx.stroke()
    (item,) = ctx.showpage()
    assert isinstance(item, DeformedImage)
    page_to_png([item], 320, 260)  # the renderer caches a skia pyramid for its pixels
    ctx.gsave()  # refers to the definition, copies nothing of it
    ctx.grestore()
    import copy
    import pickle

    again = pickle.loads(pickle.dumps(copy.deepcopy(item.image)))
    assert np.array_equal(again.pixels, item.image.pixels)
    with pytest.raises(DocumentError, match="twist knots"):
        ctx.settwist([1, 2, 3])


def test_skeletal_marks_draw_gradients_and_images_as_meshes():
    from linework.marks.drawing import DrawingPicture
    from linework.marks.skeletal_marks import mark_fills
    from marks_util import stroke

    defn = StrokeDefinition.from_svg(GRADIENT_SVG)
    defn.items.append(StrokeDefinition.from_image(_smooth_image(), thickness=32).items[0])
    pts = np.column_stack([np.linspace(10, 200, 40), 50 + 20 * np.sin(np.linspace(0, 3, 40))])
    mark = {"type": "skeletal", "definition": defn, "colorize": "none"}
    parts = mark_fills(stroke(pts, 20.0, mark=mark))
    # the three gradient shapes with vertex colours, the image with its texels
    # (tests/test_skeletal_mark_pictures.py compares them with the document's rendering)
    assert [type(p) for p in parts] == [DrawingPicture] * 4
    assert [p.colors is not None for p in parts] == [True, True, True, False]


# -- bad input ------------------------------------------------------------------------------------


@pytest.mark.parametrize("href,match", [
    ("missing.png", "image 'missing.png': cannot read"),
    ("data:image/png;base64,@@@", "not valid base64"),
    ("data:image/png;base64," + base64.b64encode(b"not a png").decode(), "cannot read image"),
    ("http://example.com/a.png", "only files and data URIs"),
])
def test_unreadable_images_are_document_errors(href, match):
    with pytest.raises(DocumentError, match=match) as exc:
        StrokeDefinition.from_svg(_svg_with_image(href))
    assert "\n" not in str(exc.value)


def test_unreadable_image_files_are_document_errors(tmp_path):
    bad = tmp_path / "bad.png"
    bad.write_bytes(b"\x89PNG garbage")
    for f, match in ((tmp_path / "none.png", "cannot read"), (bad, "cannot read image")):
        with pytest.raises(DocumentError, match=match) as exc:
            StrokeDefinition.from_image(f)
        assert "\n" not in str(exc.value) and f.name in str(exc.value)
    with pytest.raises(DocumentError, match="backbone has no length"):
        StrokeDefinition.from_image(_smooth_image(), backbone=((1, 1), (1, 1)))
    with pytest.raises(DocumentError, match="'png' is not valid base64"):
        StrokeDefinition.from_json({"format": "linework.skeletal-definition", "length": 1,
                                    "thickness": 1, "items": [
                                        {"d": "M0,0 L1,0 L1,1 Z", "kind": "image",
                                         "placement": np.eye(3).tolist(), "png": "%%"}]})


@pytest.mark.parametrize("body,match", [
    ('<rect width="10" height="10" fill="url(#nope)"/>', "refers to gradient '#nope'"),
    ('<linearGradient id="a" href="#b"/><linearGradient id="b" href="#a"/>'
     '<rect width="10" height="10" fill="url(#a)"/>', "href cycle"),
    ('<linearGradient id="a" href="#gone"/><rect width="10" height="10" fill="url(#a)"/>',
     "inherits from '#gone'"),
    ('<linearGradient id="a"><stop offset="x" stop-color="red"/></linearGradient>'
     '<rect width="10" height="10" fill="url(#a)"/>', "stop offset 'x' is not a number"),
    ('<linearGradient id="a"><stop offset="0" stop-color="fuzzy"/></linearGradient>'
     '<rect width="10" height="10" fill="url(#a)"/>', "stop colour 'fuzzy'"),
    ('<linearGradient id="a" spreadMethod="wrap"><stop offset="0"/><stop offset="1"/>'
     '</linearGradient><rect width="10" height="10" fill="url(#a)"/>', "spreadMethod 'wrap'"),
])
def test_malformed_gradient_references_are_document_errors(body, match):
    svg = ('<svg xmlns="http://www.w3.org/2000/svg" width="20" height="20">' + body
           + '<line id="backbone" x1="0" y1="5" x2="10" y2="5" data-thickness="10"/></svg>')
    with pytest.raises(DocumentError, match=match) as exc:
        StrokeDefinition.from_svg(svg)
    assert "\n" not in str(exc.value)


def test_gradients_svg_paints_nothing_or_flat():
    def one(body):
        svg = ('<svg xmlns="http://www.w3.org/2000/svg" width="20" height="20">' + body
               + '<line id="backbone" x1="0" y1="5" x2="10" y2="5" data-thickness="10"/></svg>')
        return StrokeDefinition.from_svg(svg).items

    assert one('<linearGradient id="a"/><rect width="10" height="10" fill="url(#a)"/>') == []
    (flat,) = one('<linearGradient id="a"><stop offset="0" stop-color="#00ff00" '
                  'stop-opacity="0.5"/></linearGradient>'
                  '<rect width="10" height="10" fill="url(#a)"/>')
    assert type(flat).__name__ == "PictureItem" and flat.fill == "#00ff00"
    assert flat.opacity == pytest.approx(0.5)
    # a gradient stroke is outlined and painted with the gradient (a horizontal line would
    # have an empty bounding box: SVG then ignores the gradient)
    (g,) = one('<linearGradient id="a"><stop offset="0"/><stop offset="1" stop-color="red"/>'
               '</linearGradient><path d="M0,2 L10,8" fill="none" stroke="url(#a)" '
               'stroke-width="2"/>')
    assert isinstance(g, GradientItem)
