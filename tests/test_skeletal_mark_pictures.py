"""Skeletal marks: raster images and gradients in a mark, as documents draw them (issue 6)."""

import re

import numpy as np
import pytest

from linework.marks.drawing import DrawingPicture
from linework.marks.pdf import render_pdf
from linework.marks.raster import render_pixels
from linework.marks.skeletal_marks import mark_fills
from linework.marks.skeletal_pictures import tinted_pixels
from linework.marks.svg import drawing_to_svg
from linework.skeletal import Path, StrokeDefinition, apply_stroke
from linework.skeletal.context import page_drawing
from marks_util import drawing, stroke
from test_skeletal_pictures import GRADIENT_SVG, _smooth_image

W, H = 220, 80


def pictures_definition():
    """Three gradient shapes (stripes, across, a radial spot) and an image over the band."""
    d = StrokeDefinition.from_svg(GRADIENT_SVG)
    d.items.append(StrokeDefinition.from_image(_smooth_image(), thickness=32).items[0])
    return d


def straight(n=30, y=40.0):
    return np.column_stack([np.linspace(10, 210, n), np.full(n, y)])


def document_pixels(definition, pts, width):
    """The same definition applied along the same path by the document machinery, drawn."""
    items = apply_stroke(definition, Path.polyline(pts), width=width, joint="round")
    for it in items:  # Freestyle's y up to a page's y down (page_drawing flips it back)
        it.polylines = [np.column_stack([p[:, 0], H - p[:, 1]]) for p in it.polylines]
        if getattr(it, "mesh", None) is not None:
            it.mesh.positions = np.column_stack([it.mesh.positions[:, 0],
                                                 H - it.mesh.positions[:, 1]])
    return render_pixels(page_drawing(items, W, H)).astype(float)


def near_outlines(pictures, reach):
    """Pixels (H, W) whose centre is within ``reach`` of an outline edge of the pictures."""
    ys, xs = np.mgrid[0:H, 0:W]
    centre = np.column_stack([xs.ravel() + 0.5, H - (ys.ravel() + 0.5)])
    near = np.zeros(len(centre), bool)
    for pic in pictures:
        for poly in pic.outline:
            a, b = poly, np.roll(poly, -1, axis=0)
            d = b - a
            dd = np.maximum(np.sum(d * d, axis=1), 1e-12)
            rel = centre[:, None, :] - a[None]
            t = np.clip(np.sum(rel * d[None], axis=2) / dd, 0, 1)
            gap = np.hypot(*(rel - t[..., None] * d[None]).transpose(2, 0, 1))
            near |= gap.min(axis=1) <= reach
    return near.reshape(H, W)


def test_images_and_gradients_are_pictures_of_the_mark():
    mark = {"type": "skeletal", "definition": pictures_definition(), "colorize": "none"}
    parts = mark_fills(stroke(straight(), 30.0, mark=mark))
    assert len(parts) == 4 and all(isinstance(p, DrawingPicture) for p in parts)
    assert [p.image is not None for p in parts] == [False, False, False, True]
    image = parts[3]
    assert image.tex.shape == (len(image.positions), 2) and image.sampling == "mipmap"


def test_mark_on_a_straight_stroke_equals_the_document():
    """Images and gradients in a mark (colorize none) against the same definition applied by
    the document machinery on the same path: equal inside, the outlines' anti-aliased edges
    within the polygon tolerance (the two polygonise the circle's curves apart)."""
    d = pictures_definition()
    pts = straight()
    mark = {"type": "skeletal", "definition": d, "colorize": "none"}
    got = render_pixels(drawing([stroke(pts, 30.0, mark=mark)], W, H)).astype(float)
    want = document_pixels(d, pts, 30.0)
    diff = np.abs(got - want)[..., :3].max(axis=2)
    edges = near_outlines(mark_fills(stroke(pts, 30.0, mark=mark)), 1.5)
    assert diff[~edges].max() <= 3.0  # measured 1
    assert diff[edges].max() <= 0.15 * 255  # 0.1 px of a 250-level edge
    assert (got[..., :3] < 250).any(axis=2).sum() > 4000  # the band is drawn


def test_image_alone_equals_the_document_exactly():
    d = StrokeDefinition.from_image(_smooth_image(64, 16))
    pts = straight(12)
    mark = {"type": "skeletal", "definition": d, "colorize": "none"}
    got = render_pixels(drawing([stroke(pts, 24.0, mark=mark)], W, H)).astype(float)
    want = document_pixels(d, pts, 24.0)
    assert np.abs(got - want).max() <= 2.0
    assert np.abs(got - 255).max() > 100


def test_svg_and_pdf_carry_the_image_tiles():
    d = pictures_definition()
    mark = {"type": "skeletal", "definition": d, "colorize": "none"}
    dr = drawing([stroke(straight(), 30.0, mark=mark)], W, H)
    svg = drawing_to_svg(dr)
    assert svg.count("<image ") == 4 and svg.count("<clipPath ") == 4
    assert "xmlns:xlink" in svg
    assert len(set(re.findall(r'clipPath id="([^"]+)"', svg))) == 4
    pdf = render_pdf(dr)
    assert pdf.count(b"/Subtype /Image") >= 4


def test_repeated_image_tiles_each_map_the_whole_image():
    """fit repeat: one mesh for all tiles, cut per tile; each tile's texels span the image."""
    img = _smooth_image(40, 10)
    d = StrokeDefinition.from_image(img)
    pts = straight(40)
    mark = {"type": "skeletal", "definition": d, "fit": "repeat", "repeat": 40.0,
            "colorize": "none"}
    (pic,) = mark_fills(stroke(pts, 10.0, mark=mark))
    # 200 long: five tiles of 40; texel x runs 0..40 over each tile (margins at the ends)
    x = pic.positions[:, 0]
    tx = pic.tex[:, 0]
    for k in range(5):
        inside = (x > 10 + 40 * k + 1) & (x < 10 + 40 * (k + 1) - 1)
        np.testing.assert_allclose(tx[inside], x[inside] - 10 - 40 * k, atol=1e-6)
    got = render_pixels(drawing([stroke(pts, 10.0, mark=mark)], W, H)).astype(float)
    row = got[int(H - 40), :, 0]
    np.testing.assert_allclose(row[20:50], row[60:90], atol=2)  # tiles alike


def test_tints_on_images_follow_the_luminance():
    px = np.zeros((2, 3, 4), np.uint8)
    px[0, 0] = (0, 0, 0, 255)  # black -> the stroke colour
    px[0, 1] = (255, 255, 255, 255)  # white stays
    px[0, 2] = (128, 128, 128, 100)  # grey -> a tint, alpha kept
    px[1] = (255, 0, 0, 255)
    c = np.array([0.2, 0.4, 0.6])
    out = tinted_pixels(px, "tints", c)
    assert out[0, 0, :3].tolist() == [51, 102, 153]
    assert out[0, 1, :3].tolist() == [255, 255, 255]
    y = 128 / 255
    assert np.allclose(out[0, 2, :3], np.rint((c + y * (1 - c)) * 255), atol=1)
    assert out[0, 2, 3] == 100
    assert tinted_pixels(px, "tints", c) is out  # cached
    assert tinted_pixels(px, "none", c) is px


def test_gradient_takes_the_stroke_colour_along_the_mark():
    """A white-to-white gradient under tints is the stroke's colour where it lies along it."""
    svg = ('<svg xmlns="http://www.w3.org/2000/svg"><defs><linearGradient id="g">'
           '<stop offset="0" stop-color="#000"/><stop offset="1" stop-color="#000"/>'
           '</linearGradient></defs><rect x="0" y="-5" width="100" height="10" fill="url(#g)"/>'
           '<line id="backbone" x1="0" y1="0" x2="100" y2="0" data-thickness="10"/></svg>')
    d = StrokeDefinition.from_svg(svg)
    pts = straight(21)
    red = np.linspace(0, 1, len(pts))
    col = np.column_stack([red, np.zeros_like(red), 1 - red])
    s = stroke(pts, 10.0, mark={"type": "skeletal", "definition": d})
    s.color[:] = col
    (pic,) = mark_fills(s)
    expect = np.interp(pic.positions[:, 0], pts[:, 0], red)
    np.testing.assert_allclose(pic.colors[:, 0], expect, atol=1e-9)
    np.testing.assert_allclose(pic.colors[:, 2], 1 - expect, atol=1e-9)


def test_causal_density_counts_the_image():
    """A black image in a mark inks its band; an image item that is transparent, nothing."""
    from linework.style.curve import Stroke
    from linework.style.density import CausalDensity

    def density(alpha):
        px = np.zeros((8, 32, 4), np.uint8)
        px[..., 3] = alpha
        mark = {"type": "skeletal", "definition": StrokeDefinition.from_image(px),
                "colorize": "none"}
        pts = np.c_[np.linspace(10, 110, 30), np.full(30, 40.0)]
        s = Stroke._from_points(None, [-1] * 30, [-1] * 30, [0.0] * 30, pts)
        s.thickness_array[:] = 6.0
        s.mark = mark
        cd = CausalDensity(W, H)
        cd.add(s)
        return cd.density(60.0, 40.0, 1.0), cd.density(60.0, 50.0, 1.0)

    black, clear = density(255), density(0)
    assert black[0] > 0.95 and black[1] < 0.05
    assert clear[0] < 0.01


@pytest.mark.parametrize("pts", [np.zeros((0, 2)), np.array([[5.0, 5.0]]),
                                 np.array([[5.0, 5.0], [5.0, 5.0]]),
                                 np.array([[5.0, 5.0], [5.0, 5.0 + 1e-9]])])
def test_degenerate_strokes_with_pictures(pts):
    mark = {"type": "skeletal", "definition": pictures_definition(), "fit": "repeat",
            "repeat": 10.0}
    s = stroke(pts, 8.0, mark=mark)
    assert len(mark_fills(s)) <= 4
    dr = drawing([s], W, H)
    render_pixels(dr)
    drawing_to_svg(dr)
    render_pdf(dr)


def test_image_through_guides_keeps_head_and_tail():
    """Guides (0.2, 0.8) on a 100 x 10 image along a 300 px stroke 10 wide: the first and
    last 20 texel columns keep their size, the middle 60 stretch over 260 px."""
    px = np.zeros((10, 100, 4), np.uint8)
    px[..., 3] = 255
    d = StrokeDefinition.from_image(px)
    pts = np.column_stack([np.linspace(0, 300, 31), np.full(31, 40.0)])
    mark = {"type": "skeletal", "definition": d, "fit": "guides", "guides": [0.2, 0.8],
            "colorize": "none"}
    (pic,) = mark_fills(stroke(pts, 10.0, mark=mark))
    x, tx = pic.positions[:, 0], pic.tex[:, 0]
    want = np.interp(x, [0, 20, 280, 300], [0, 20, 80, 100], left=np.nan, right=np.nan)
    inside = (x >= 0) & (x <= 300)
    np.testing.assert_allclose(tx[inside], want[inside], atol=1e-6)
    # the guides are columns of the mesh (the texel map has a kink there)
    assert np.isclose(x, 20).any() and np.isclose(x, 280).any()
