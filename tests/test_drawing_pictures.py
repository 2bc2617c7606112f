"""Deformed images and gradients as Drawing elements (DrawingPicture): built by page_drawing,
serialised in a Drawing's JSON, drawn by the marks back ends."""

import io
import json

import numpy as np
import pytest
from PIL import Image

from linework.errors import RenderError
from linework.marks.drawing import Drawing, DrawingLayer, DrawingPicture, DrawingShape
from linework.marks.files import drawing_bytes, load_drawing
from linework.marks.pdf import render_pdf
from linework.marks.raster import render_pixels
from linework.marks.svg import drawing_to_svg
from linework.skeletal import StrokeDefinition, apply_stroke
from linework.skeletal.context import page_drawing, page_to_png

CURVE = "M20,150 C80,20 220,260 300,110"
GRADIENT_SVG = """<svg xmlns="http://www.w3.org/2000/svg" width="100" height="40">
<defs><linearGradient id="g" x1="0" y1="0" x2="1" y2="0">
<stop offset="0" stop-color="#ff0000"/><stop offset="1" stop-color="#0000ff"/>
</linearGradient></defs>
<path id="backbone" d="M0,20 L100,20" data-thickness="40"/>
<rect x="0" y="0" width="100" height="40" fill="url(#g)"/>
</svg>"""


def _image(w=64, h=16):
    y, x = np.mgrid[0:h, 0:w] + 0.5
    return np.dstack([200 * x / w + 20, 100 + 80 * np.sin(y), 255 - 200 * x / w,
                      np.full_like(x, 255)]).astype(np.uint8)


def _page():
    img = StrokeDefinition.from_image(_image())
    grad = StrokeDefinition.from_svg(GRADIENT_SVG)
    return apply_stroke(img, CURVE, width=40.0) + apply_stroke(grad, "M20,40 L300,40",
                                                               width=30.0)


def _square_picture(colors=None, image=None, alpha=1.0, medium="opaque"):
    """A 20x20 square at (10..30, 10..30), two triangles."""
    pos = np.array([[10.0, 10.0], [30.0, 10.0], [30.0, 30.0], [10.0, 30.0]])
    tri = np.array([[0, 1, 2], [0, 2, 3]])
    tex = None
    if image is not None:
        h, w = image.shape[:2]
        tex = np.array([[0.0, h], [w, h], [w, 0.0], [0.0, 0.0]])  # y up: image row 0 on top
    return DrawingPicture([pos.copy()], pos, tri, tex=tex, colors=colors, image=image,
                          alpha=alpha, medium=medium)


def test_page_drawing_makes_pictures_in_painting_order_and_shares_the_image():
    page = _page()
    d = page_drawing(page, 320, 260)
    (layer,) = d.layers
    kinds = [type(s).__name__ for s in layer.shapes]
    assert kinds == ["DrawingPicture", "DrawingPicture"]
    img, grad = layer.shapes
    assert img.image is page[0].image.pixels  # shared with the definition, not copied
    assert grad.image is None and grad.colors.shape == (len(grad.positions), 4)
    # y flipped up: the page's mesh point (x, y) is (x, 260 - y) in the Drawing
    assert np.allclose(img.positions[:, 1], 260 - page[0].mesh.positions[:, 1])
    assert d.n_shapes == 2


def test_a_flat_colour_mesh_renders_its_colour_in_png_svg_and_pdf():
    red = np.tile([[1.0, 0.0, 0.0, 1.0]], (4, 1))
    d = Drawing(40, 40, [DrawingLayer("p", shapes=[_square_picture(colors=red)])])
    px = render_pixels(d).astype(int)
    # Freestyle y up: the square spans rows 40-30 .. 40-10 from the top
    assert np.abs(px[20, 20, :3] - [255, 0, 0]).max() <= 1
    assert np.abs(px[3, 3, :3] - [255, 255, 255]).max() == 0  # outside: white page
    svg = drawing_to_svg(d)
    assert svg.count("<clipPath") == 1 and 'xmlns:xlink="http://www.w3.org/1999/xlink"' in svg
    assert render_pdf(d).count(b"/Subtype /Image") >= 1


def test_opacity_and_humid_medium_blend_with_what_is_under_the_picture():
    grey = np.tile([[0.5, 0.5, 0.5, 1.0]], (4, 1))
    blue = DrawingShape([np.array([[0.0, 0.0], [40.0, 0.0], [40.0, 40.0], [0.0, 40.0]])],
                        np.array([0.0, 0.0, 1.0]))
    half = Drawing(40, 40, [DrawingLayer("p", shapes=[_square_picture(colors=grey, alpha=0.5)])])
    assert np.abs(render_pixels(half)[20, 20, :3].astype(int) - 191).max() <= 2  # 255 - 64
    ink = Drawing(40, 40, [DrawingLayer("p", shapes=[blue, _square_picture(colors=grey,
                                                                           medium="humid")])])
    # humid multiplies: blue (0, 0, 1) times grey 0.5 is (0, 0, 0.5)
    assert np.abs(render_pixels(ink)[20, 20, :3].astype(int) - [0, 0, 128]).max() <= 2


def test_an_image_picture_keeps_its_orientation():
    img = np.zeros((2, 2, 4), np.uint8)
    img[..., 3] = 255
    img[0, :, 0] = 255  # top row red, bottom row green
    img[1, :, 1] = 255
    pic = _square_picture(image=img)
    pic.sampling = "nearest"
    px = render_pixels(Drawing(40, 40, [DrawingLayer("p", shapes=[pic])])).astype(int)
    assert px[14, 20, 0] > 250 and px[14, 20, 1] < 5  # upper half (rows 10..20): red
    assert px[26, 20, 1] > 250 and px[26, 20, 0] < 5


def test_drawing_json_round_trip_keeps_pictures_and_renders_the_same(tmp_path):
    page = _page()
    d = page_drawing(page, 320, 260)
    f = tmp_path / "page.json"
    f.write_text(drawing_bytes(d, str(f)))
    data = json.loads(f.read_text())
    shapes = data["layers"][0]["shapes"]
    assert [s["kind"] for s in shapes] == ["picture", "picture"]
    assert "image" in shapes[0] and "colors" in shapes[1] and "image" not in shapes[1]
    again = load_drawing(str(f))
    a, b = again.layers[0].shapes
    assert np.array_equal(a.image, d.layers[0].shapes[0].image)
    assert np.array_equal(a.triangles, d.layers[0].shapes[0].triangles)
    assert b.colors is not None and b.image is None
    direct = render_pixels(d).astype(int)
    loaded = render_pixels(again).astype(int)
    # positions and texel coordinates are rounded to 1e-4 in JSON
    assert np.abs(direct - loaded).max() <= 2
    assert np.array_equal(np.asarray(Image.open(io.BytesIO(page_to_png(page, 320, 260)))),
                          direct[..., :3])


def test_malformed_pictures_are_refused_with_one_line():
    red = np.tile([[1.0, 0.0, 0.0, 1.0]], (4, 1))
    bad = _square_picture(colors=red)
    bad.triangles = np.array([[0, 1, 7]])
    with pytest.raises(RenderError, match=r"layer 'p', shape 0: triangles must be"):
        render_pixels(Drawing(40, 40, [DrawingLayer("p", shapes=[bad])]))
    no_colour = _square_picture()
    with pytest.raises(RenderError, match="colors must be finite, of shape"):
        drawing_to_svg(Drawing(40, 40, [DrawingLayer("p", shapes=[no_colour])]))
    odd = _square_picture(image=np.zeros((2, 2, 4), np.uint8))
    odd.sampling = "cubic"
    with pytest.raises(RenderError, match="unknown sampling 'cubic'"):
        render_pdf(Drawing(40, 40, [DrawingLayer("p", shapes=[odd])]))
    entry = _square_picture(image=np.zeros((2, 2, 4), np.uint8)).to_dict()
    entry["image"] = "not base64!"
    with pytest.raises(RenderError, match="'image' is not base64"):
        Drawing.from_dict({"width": 40, "height": 40,
                           "layers": [{"name": "p", "shapes": [entry]}]})


def test_an_empty_mesh_draws_nothing():
    empty = DrawingPicture([np.zeros((0, 2))], np.zeros((0, 2)), np.zeros((0, 3), np.int64),
                           colors=np.zeros((0, 4)))
    d = Drawing(20, 20, [DrawingLayer("p", shapes=[empty])])
    assert (render_pixels(d)[..., :3] == 255).all()
    assert "<clipPath" not in drawing_to_svg(d)


def _data_uri(rgba):
    import base64

    buf = io.BytesIO()
    Image.fromarray(rgba).save(buf, "PNG")
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode()


def test_anchoring_and_pictures_in_one_definition_save_load_and_render(tmp_path):
    svg = f"""<svg xmlns="http://www.w3.org/2000/svg"
 xmlns:xlink="http://www.w3.org/1999/xlink">
<defs><linearGradient id="g"><stop offset="0" stop-color="#ff0000"/>
<stop offset="1" stop-color="#0000ff"/></linearGradient></defs>
<g transform="translate(10,50)">
  <path id="backbone" d="M0,0 L100,0" data-thickness="20"/>
  <path id="body" d="M0,-10 L80,-10 L80,10 L0,10 Z" fill="url(#g)"/>
  <g data-anchor="110,50">
    <path id="head" d="M80,-6 L100,0 L80,6 Z" fill="#000000"/>
  </g>
  <image id="pic" x="20" y="-4" width="16" height="8" xlink:href="{_data_uri(_image(16, 8))}"/>
</g></svg>"""
    d = StrokeDefinition.from_svg(svg)
    kinds = [type(it).__name__ for it in d.items]
    assert kinds == ["GradientItem", "PictureItem", "ImageItem"]
    assert [it.id for it in d.items] == ["body", "head", "pic"]
    assert d.anchoring.parts[0].items == (1,)
    data = d.to_json()
    assert data["version"] == 2 and "anchoring" in data
    f = tmp_path / "def.json"
    d.save(f)
    again = StrokeDefinition.load(f)
    assert [type(it).__name__ for it in again.items] == kinds
    assert [it.id for it in again.items] == ["body", "head", "pic"]
    assert again.to_json() == data
    page = apply_stroke(again, "M10,50 L310,50", width=20.0)
    assert [type(it).__name__ for it in page] == ["DeformedShading", "DeformedItem",
                                                  "DeformedImage"]
    head = page[1].polylines[0]
    assert np.allclose(np.ptp(head, axis=0), [20, 12], atol=1e-6)  # anchored: not stretched
    px = np.asarray(Image.open(io.BytesIO(page_to_png(page, 320, 100)))).astype(int)
    assert px[50, 20, 0] > 200 and px[50, 20, 2] < 60  # the gradient's red start
    assert px[50, 200, 2] > px[50, 200, 0]  # towards blue along the stretched body
