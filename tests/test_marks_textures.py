"""Stroke textures in SVG and PDF: the texture as a soft mask over the vector stroke.

The SVG is checked by drawing it as a viewer would (the outline path in its colour, times the
embedded mask image) and comparing that with the raster renderer's picture of the same drawing.
"""

import base64
import io
import re
import shutil
import subprocess
import xml.etree.ElementTree as ET

import numpy as np
import pytest
import skia
from PIL import Image

from linework.errors import RenderError
from linework.marks import texture_masks
from linework.marks.pdf import render_pdf
from linework.marks.raster import render_pixels
from linework.marks.svg import drawing_to_svg
from linework.marks.texture_masks import encode_alpha_png, texture_mask
from marks_util import drawing, grey, stroke

NS = {"svg": "http://www.w3.org/2000/svg"}


def _curve(texture="charcoal", **kw):
    t = np.linspace(0, 1, 12)
    pts = np.column_stack([15 + 130 * t, 40 + 18 * np.sin(5 * t)])
    return stroke(pts, kw.pop("width", 18), kw.pop("color", (0.0, 0.0, 0.0)), texture=texture,
                  cap=kw.pop("cap", "round"), **kw)  # fmt: skip


def _root(text):
    return ET.fromstring(text.split("\n", 1)[1])


def _decode_mask(mask_el):
    img = mask_el.find("svg:image", NS)
    box = [float(img.get(k)) for k in ("x", "y", "width", "height")]
    la = np.asarray(Image.open(io.BytesIO(base64.b64decode(img.get("href").split(",", 1)[1]))))
    return la, box


def _as_a_viewer_draws_it(text, w, h):
    """Grey levels (0-255) of a one-stroke SVG drawn with skia: path, colour, times its mask."""
    root = _root(text)
    el = root.find(".//svg:path[@mask]", NS)
    ident = re.fullmatch(r"url\(#(.+)\)", el.get("mask")).group(1)
    la, (x, y, mw, mh) = _decode_mask(root.find(f".//svg:mask[@id='{ident}']", NS))
    path = skia.Path()
    for sub in el.get("d").split("M")[1:]:
        xy = np.array(re.findall(r"-?\d+(?:\.\d+)?", sub), float).reshape(-1, 2)
        path.addPoly([skia.Point(*p) for p in xy.tolist()], True)
    fill = el.get("fill")
    rgb = [int(fill[i : i + 2], 16) for i in (1, 3, 5)]
    a = np.ascontiguousarray(la[..., 1])
    rgba = np.stack([a, a, a, a], axis=-1)  # white, premultiplied
    mask = skia.Image.fromarray(rgba, skia.ColorType.kRGBA_8888_ColorType,
                                skia.AlphaType.kPremul_AlphaType)  # fmt: skip
    surface = skia.Surface(w, h)
    canvas = surface.getCanvas()
    canvas.clear(skia.ColorWHITE)
    canvas.saveLayer()
    canvas.drawPath(path, skia.Paint(AntiAlias=True, Color=skia.Color(*rgb)))
    canvas.drawImageRect(mask, skia.Rect.MakeXYWH(x, y, mw, mh),
                         skia.SamplingOptions(skia.FilterMode.kLinear),
                         skia.Paint(BlendMode=skia.BlendMode.kDstIn))  # fmt: skip
    canvas.restore()
    px = surface.makeImageSnapshot().toarray(colorType=skia.ColorType.kRGBA_8888_ColorType)
    return grey(px)


@pytest.mark.parametrize("texture", ["charcoal", "pencil", "dry_brush"])
def test_svg_texture_drawn_back_matches_the_raster_picture(texture):
    d = drawing([_curve(texture)], 160, 80)
    raster = grey(render_pixels(d))
    svg = _as_a_viewer_draws_it(drawing_to_svg(d), 160, 80)
    ink_r, ink_s = 255 - raster, 255 - svg
    assert ink_r.sum() > 255 * 500  # the stroke is there
    # the same amount of ink, at the same places: the texture's fine detail is sampled twice
    # in SVG (mask, then picture), so single pixels differ, but a shift of one pixel is worse
    assert ink_s.sum() == pytest.approx(ink_r.sum(), rel=0.03)
    err = np.abs(ink_s - ink_r).mean()
    assert err < 0.1 * ink_r[ink_r > 5].mean()
    for dy, dx in ((0, 1), (0, -1), (1, 0), (-1, 0)):
        assert np.abs(np.roll(ink_s, (dy, dx), axis=(0, 1)) - ink_r).mean() > 2 * err
    # and textured: far from the untextured stroke
    untextured = 255 - grey(render_pixels(drawing([_curve(None)], 160, 80)))
    assert np.abs(untextured - ink_s).mean() > 3 * err


def test_svg_mask_structure_and_alpha_statistics():
    plain = stroke([[10, 10], [150, 10]], 6, (0.2, 0.4, 0.6))
    d = drawing([plain, _curve("pencil", color=(0.1, 0.1, 0.2))], 160, 80)
    text = drawing_to_svg(d)
    root = _root(text)
    masks = root.findall(".//svg:mask", NS)
    assert len(masks) == 1 and masks[0].get("maskUnits") == "userSpaceOnUse"
    paths = root.findall("svg:g/svg:path", NS)
    assert [p.get("mask") for p in paths] == [None, f"url(#{masks[0].get('id')})"]
    # the untextured stroke is written exactly as without the textured one beside it
    alone = drawing_to_svg(drawing([plain], 160, 80))
    assert _root(alone).find("svg:g/svg:path", NS).attrib == paths[0].attrib
    la, (x, y, w, h) = _decode_mask(masks[0])
    assert la.shape[2] == 2 and (la[..., 0] == 255).all()  # white; alpha is the texture
    assert la.shape[:2] == (round(h), round(w))  # one pixel per drawing pixel by default
    sharp = _root(drawing_to_svg(d, texture_resolution=3.0)).find(".//svg:mask", NS)
    assert np.allclose(_decode_mask(sharp)[0].shape[:2], (3 * h, 3 * w), atol=1)
    # the mask's mean alpha inside the stroke is the raster picture's ink there
    raster_ink = 1 - grey(render_pixels(drawing([_curve("pencil")], 160, 80))) / 255
    inside = raster_ink > 0.02
    mask = texture_mask(_curve("pencil"), 80.0)
    a = mask.alpha.astype(float) / 255
    iy, ix = np.nonzero(inside)
    # mask pixel of each picture pixel's centre
    my = ((iy + 0.5 - mask.y) / mask.pixel).astype(int)
    mx = ((ix + 0.5 - mask.x) / mask.pixel).astype(int)
    sampled = a[my, mx]
    assert sampled.mean() == pytest.approx(raster_ink[inside].mean(), abs=0.05)
    assert np.corrcoef(sampled, raster_ink[inside])[0, 1] > 0.8


def test_svg_texture_on_a_stroke_of_varying_colour_masks_its_group():
    s = _curve("ink")
    s.color[:, 0] = np.linspace(0, 1, len(s.color))
    root = _root(drawing_to_svg(drawing([s], 160, 80)))
    group = root.find("svg:g/svg:g", NS)
    assert group.get("mask", "").startswith("url(#texture")
    assert len(group.findall("svg:path", NS)) > 2


def test_svg_textured_stroke_that_draws_nothing_has_no_mask():
    hidden = _curve("pencil", visible=np.zeros(12, bool))
    dot = stroke([[40, 40]], 10, texture="pencil", cap="butt")  # a butt dot draws nothing
    text = drawing_to_svg(drawing([hidden, dot], 160, 80))
    assert "<mask" not in text and "<path" not in text
    round_dot = stroke([[40, 40]], 10, texture="pencil", cap="round")
    assert drawing_to_svg(drawing([round_dot], 160, 80)).count("<mask") == 1


def test_vector_back_ends_refuse_unknown_and_unreadable_textures(tmp_path):
    bad = tmp_path / "bad.png"
    bad.write_bytes(b"not a png")
    for spec, message in (("crayon", "unknown stroke texture"), (str(bad), "cannot read")):
        d = drawing([_curve(spec)], 160, 80)
        with pytest.raises(RenderError, match=message):
            drawing_to_svg(d)
        with pytest.raises(RenderError, match=message):
            render_pdf(d)


def test_a_large_mask_is_made_at_a_lower_resolution(monkeypatch):
    s = _curve("pencil")
    full = texture_mask(s, 80.0)
    monkeypatch.setattr(texture_masks, "MAX_PIXELS", full.alpha.size // 16)
    small = texture_mask(s, 80.0)
    assert small.alpha.size <= 1.2 * full.alpha.size / 16  # (plus the padding)
    assert small.width == pytest.approx(full.width, abs=2 * small.pixel)
    assert small.alpha.mean() == pytest.approx(full.alpha.mean(), rel=0.1)


def test_encode_alpha_png_round_trips():
    a = np.random.default_rng(3).integers(0, 256, (17, 29)).astype(np.uint8)
    la = np.asarray(Image.open(io.BytesIO(encode_alpha_png(a))))
    assert la.shape == (17, 29, 2) and (la[..., 0] == 255).all()
    np.testing.assert_array_equal(la[..., 1], a)


def _pdf_objects(data):
    return {k: len(re.findall(k.encode(), data)) for k in ("/SMask", "/Subtype /Image")}


def test_pdf_texture_is_a_soft_mask_image():
    textured = render_pdf(drawing([_curve("charcoal", medium="humid")], 160, 80))
    plain = render_pdf(drawing([_curve(None, medium="humid")], 160, 80))
    assert textured != plain
    assert _pdf_objects(plain) == {"/SMask": 0, "/Subtype /Image": 0}
    objs = _pdf_objects(textured)
    assert objs["/SMask"] >= 1 and objs["/Subtype /Image"] >= 1
    assert b"/BM /Multiply" in textured  # the medium still blends the whole stroke


def _grey_of(path):
    im = Image.open(path).convert("RGBA")
    page = Image.new("RGBA", im.size, "white")
    page.alpha_composite(im)
    return grey(np.asarray(page.convert("RGB")))


@pytest.mark.skipif(shutil.which("pdftoppm") is None, reason="needs poppler's pdftoppm")
def test_pdf_rasterised_by_poppler_matches_the_raster_picture(tmp_path):
    d = drawing([_curve("charcoal", color=(0.1, 0.1, 0.3))], 160, 80)
    (tmp_path / "t.pdf").write_bytes(render_pdf(d, scale=2.0))
    subprocess.run(["pdftoppm", "-r", "72", "-png", "-singlefile", str(tmp_path / "t.pdf"),
                    str(tmp_path / "t")], check=True)  # fmt: skip
    pdf = _grey_of(tmp_path / "t.png")
    raster = grey(render_pixels(d, scale=2.0))
    assert pdf.shape == raster.shape
    assert (255 - pdf).sum() == pytest.approx((255 - raster).sum(), rel=0.04)
    assert np.abs(pdf - raster).mean() < 3.0


@pytest.mark.skipif(shutil.which("rsvg-convert") is None, reason="needs librsvg's rsvg-convert")
def test_svg_rasterised_by_librsvg_matches_the_raster_picture(tmp_path):
    d = drawing([_curve("charcoal", color=(0.1, 0.1, 0.3), medium="dry")], 160, 80)
    (tmp_path / "t.svg").write_text(drawing_to_svg(d))
    subprocess.run(["rsvg-convert", "-z", "2", str(tmp_path / "t.svg"), "-o",
                    str(tmp_path / "t.png")], check=True)  # fmt: skip
    svg = _grey_of(tmp_path / "t.png")
    raster = grey(render_pixels(d, scale=2.0))
    assert svg.shape == raster.shape
    assert (255 - svg).sum() == pytest.approx((255 - raster).sum(), rel=0.04)
    assert np.abs(svg - raster).mean() < 3.0


def test_no_light_notch_inside_a_textured_joint():
    # the ink texture is nearly solid inside: within 85 % of the half-width of the backbone,
    # every pixel of a black stroke is dark, at the joint too (where overlapping pieces of
    # the mesh once let the second segment's soft edge show through the first one's inside)
    pts = np.array([[10.0, 30.0], [40.0, 40.0], [70.0, 30.0]])
    px = grey(render_pixels(drawing([stroke(pts, 16, texture="ink", cap="round")]), 4.0))
    yy, xx = np.mgrid[0 : px.shape[0], 0 : px.shape[1]]
    q = np.column_stack([(xx.ravel() + 0.5) / 4, 60 - (yy.ravel() + 0.5) / 4])
    a, b = pts[:-1], pts[1:]
    t = np.clip(np.einsum("mij,ij->mi", q[:, None] - a, b - a) / ((b - a) ** 2).sum(1), 0, 1)
    dist = np.linalg.norm(q[:, None] - (a + t[..., None] * (b - a)), axis=2).min(axis=1)
    inside = dist.reshape(px.shape) < 0.85 * 8  # (the old mesh: ink 0 there; now 0.8)
    assert inside.sum() > 1000
    assert (255 - px[inside]).min() > 0.75 * 255
