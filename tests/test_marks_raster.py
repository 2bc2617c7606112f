"""Raster marks: media, colour along the stroke, visibility, hairlines, textures, paper."""

import io

import numpy as np
import pytest
from PIL import Image

from linework.errors import RenderError
from linework.marks.raster import render_pixels, render_png
from linework.marks.textures import BUILTIN_TEXTURES, builtin_paper, builtin_texture
from marks_util import at, drawing, grey, stroke


def _overlap(medium, a=0.5, b=0.7):
    """Two crossing grey strokes: (a) horizontal first, (b) vertical on top."""
    return drawing(
        [
            stroke([[10, 30], [70, 30]], 10, (a, a, a), medium=medium),
            stroke([[40, 5], [40, 55]], 10, (b, b, b), medium=medium),
        ]
    )


@pytest.mark.parametrize("medium", ["opaque", "humid", "dry"])
def test_media_semantics(medium):
    px = render_pixels(_overlap(medium))
    first, top, both = at(px, 60, 20, 30), at(px, 60, 40, 50), at(px, 60, 40, 30)
    assert first == pytest.approx(0.5 * 255, abs=1) and top == pytest.approx(0.7 * 255, abs=1)
    if medium == "opaque":
        assert both == pytest.approx(top, abs=1)  # the top mark covers
    elif medium == "humid":
        assert both < min(first, top) - 20  # ink builds up: darker than either
        assert both == pytest.approx(255 * (1 - 0.5 - 0.3), abs=2)  # subtractive
    else:
        assert both == pytest.approx(min(first, top), abs=1)  # the darker of the two


def test_colour_and_alpha_are_interpolated_along_the_stroke():
    s = stroke([[10, 30], [40, 30], [70, 30]], 10, 0.0)
    s.color[:] = [[1, 0, 0], [0.5, 0, 0.5], [0, 0, 1]]
    px = render_pixels(drawing([s]))
    left, mid, right = px[30, 12, :3], px[30, 40, :3], px[30, 68, :3]
    assert left[0] > 240 and left[2] < 20 and right[2] > 240 and right[0] < 20
    assert 100 < mid[0] < 160 and 100 < mid[2] < 160
    s2 = stroke([[10, 30], [70, 30]], 10, 0.0, alpha=[1.0, 0.0])
    g = grey(render_pixels(drawing([s2])))[30]
    assert g[12] < 20 and g[68] > 235 and 100 < g[40] < 160


def test_invisible_vertices_split_the_stroke():
    s = stroke([[10, 30], [25, 30], [40, 30], [55, 30], [70, 30]], 6, visible=[1, 1, 0, 1, 1])
    g = grey(render_pixels(drawing([s])))[30]
    assert g[15] < 10 and g[65] < 10 and g[40] > 250


def test_hairlines_are_drawn_antialiased():
    g = grey(render_pixels(drawing([stroke([[10, 30.5], [70, 30.5]], 0.2)])))
    row = g[29:32, 40]
    assert row.min() < 255 - 0.15 * 255 and row.min() > 150  # faint, not missing, not solid
    assert g[:, 40].sum() == pytest.approx(255 * 60 - 0.2 * 255, abs=10)  # the ink of 0.2 px


def test_scale_makes_bigger_pictures():
    d = drawing([stroke([[10, 30], [70, 30]], 4)])
    px = render_pixels(d, scale=2.5)
    assert px.shape == (150, 200, 4)
    assert grey(px)[75, 100] < 10 and grey(px)[64, 100] > 250  # 10 px wide: rows 70-79


def test_png_bytes_decode_to_the_pixels():
    d = _overlap("humid")
    img = np.asarray(Image.open(io.BytesIO(render_png(d))).convert("RGB"))
    np.testing.assert_array_equal(img, render_pixels(d)[..., :3])


def _coverage_vs_dilation(pts, width, size=(200, 100), cap="round"):
    """Coverage of a rendered stroke, and each pixel centre's distance to the backbone."""
    w, h = size
    px = render_pixels(drawing([stroke(pts, width, cap=cap)], w, h))
    cover = 1 - grey(px) / 255
    yy, xx = np.mgrid[0:h, 0:w]
    q = np.column_stack([xx.ravel() + 0.5, h - (yy.ravel() + 0.5)])
    pts = np.asarray(pts, float)
    a0, ab = pts[:-1], np.diff(pts, axis=0)
    t = np.clip(np.einsum("mij,ij->mi", q[:, None] - a0, ab) / (ab**2).sum(1), 0, 1)
    dist = np.hypot(*(q[:, None] - (a0 + t[..., None] * ab)).transpose(2, 0, 1)).min(1)
    return cover, dist.reshape(h, w)


def _turn170():
    a = np.radians(170)
    return np.array([[10, 30], [150, 30], [150 + 140 * np.cos(a), 30 + 140 * np.sin(a)]])


def _tight_circle():
    a = np.linspace(0, 2 * np.pi * 0.9, 40)
    return np.column_stack([100 + 6 * np.cos(a), 50 + 6 * np.sin(a)])  # radius 6 < half width


def _zigzag():
    x = np.linspace(20, 180, 33)
    return np.column_stack([x, 50 + 12 * (np.arange(33) % 2)])  # 5 px steps, 67 degree turns


@pytest.mark.parametrize("shape", [_turn170, _tight_circle, _zigzag])
def test_thick_sharp_turns_draw_exactly_the_dilated_backbone(shape):
    """Nothing farther than the thickness from the backbone (no spikes), no holes (no loops)."""
    width = 30.0
    cover, dist = _coverage_vs_dilation(shape(), width)
    outside = dist > width / 2 + 0.75  # beyond half a pixel's diagonal
    assert cover[outside].max() < 0.01
    inside = dist < width / 2 - 0.75
    assert cover[inside].min() > 0.99  # and no holes or seams inside


def test_textures_are_generated_deterministically_and_used():
    for name in BUILTIN_TEXTURES:
        t = builtin_texture(name)
        assert t.dtype == np.float32 and 0 <= t.min() and t.max() <= 1 and t.mean() > 0.2
        assert builtin_texture(name) is t  # cached
    plain = render_pixels(drawing([stroke([[10, 30], [70, 30]], 12)]))
    tex = render_pixels(drawing([stroke([[10, 30], [70, 30]], 12, texture="charcoal")]))
    g = grey(tex)[25:35, 15:65]
    assert g.std() > 10 and g.mean() > grey(plain)[25:35, 15:65].mean()
    again = render_pixels(drawing([stroke([[10, 30], [70, 30]], 12, texture="charcoal")]))
    np.testing.assert_array_equal(tex, again)


def test_texture_from_an_image_file(tmp_path):
    img = np.full((16, 64), 255, np.uint8)
    img[:, ::8] = 0  # dark bars across the stroke: alpha 1 there
    Image.fromarray(img).save(tmp_path / "bars.png")
    px = render_pixels(
        drawing([stroke([[10, 30], [70, 30]], 16, texture=str(tmp_path / "bars.png"))])
    )
    row = grey(px)[30, 12:68]
    assert row.min() < 60 and row.max() > 200


def test_paper_is_multiplied_at_the_end_only():
    d = drawing([stroke([[10, 30], [70, 30]], 6, 0.5)])
    clean, papered = grey(render_pixels(d)), grey(render_pixels(d, paper="rough_paper"))
    assert clean[5, 5] == 255 and papered[:15].std() > 0.5 and papered.mean() < clean.mean()
    assert builtin_paper("paper").shape == (256, 256)


@pytest.mark.parametrize(
    "change, message",
    [
        ({"medium": "watercolour"}, "unknown medium"),
        ({"texture": "crayon"}, "unknown stroke texture"),
        ({"cap": "pointy"}, "unknown cap"),
    ],
)
def test_bad_strokes_raise_render_errors(change, message):
    s = stroke([[10, 30], [70, 30]], 6)
    for k, v in change.items():
        setattr(s, k, v)
    with pytest.raises(RenderError, match=message):
        render_png(drawing([s]))


def test_nan_and_unreadable_files_raise_render_errors(tmp_path):
    s = stroke([[10, 30], [70, 30]], 6)
    s.thickness[0, 0] = np.nan
    with pytest.raises(RenderError, match="non-finite thickness"):
        render_png(drawing([s]))
    bad = tmp_path / "brush.png"
    bad.write_text("not an image")
    with pytest.raises(RenderError, match="cannot read"):
        render_png(drawing([stroke([[10, 30], [70, 30]], 6, texture=str(bad))]))
    with pytest.raises(RenderError, match="unknown paper"):
        render_png(drawing([]), paper="papyrus")


def test_empty_drawing_is_white():
    px = render_pixels(drawing([]))
    assert px.shape == (60, 80, 4) and (px == 255).all()


def test_malformed_arrays_are_named():
    s = stroke([[10, 30], [70, 30]], 6)
    s.color = np.zeros((2, 4))
    with pytest.raises(RenderError, match="stroke 1: color has shape"):
        render_png(drawing([stroke([[1, 1], [2, 2]]), s]))
    s = stroke([[10, 30], [70, 30]], 6)
    s.visible = [True, False, True]
    with pytest.raises(RenderError, match="visible has shape"):
        render_png(drawing([s]))
    s = stroke([[10, 30], [70, 30]], 6, visible=[True, True])
    s.visible = [True, True]  # a list is fine
    assert render_pixels(drawing([s])).min() == 0


def test_right_thickness_is_drawn_right_of_travel():
    s = stroke([[10, 30], [70, 30]], 0.0)
    s.thickness[:] = [6.0, 0.0]  # right only: travelling +x (y up), that is below the line
    g = grey(render_pixels(drawing([s])))
    assert g[32, 40] < 10 and g[27, 40] > 250  # row 32 is y = 28 (below), row 27 is y = 33


@pytest.mark.parametrize("cap, drawn", [("round", True), ("square", True), ("butt", False)])
def test_zero_length_and_one_vertex_strokes_are_dots_or_nothing(cap, drawn):
    for pts in ([[40, 30]], [[40, 30], [40, 30]]):
        g = grey(render_pixels(drawing([stroke(pts, 10, cap=cap)])))
        assert (g[30, 40] < 10) == drawn
        assert g[30, 47] > 250 and g[30, 33] > 250  # no bigger than its width


def test_point_by_point_paths_give_the_same_picture(monkeypatch):
    from linework.marks import skia_paths

    d = drawing([stroke(_zigzag(), 9, (0.3, 0.3, 0.3), 0.7, cap="round", medium="humid"),
                 stroke(_tight_circle(), 4, visible=np.arange(40) % 9 != 4)], 200, 100)  # fmt: skip
    fast = render_pixels(d)
    monkeypatch.setattr(skia_paths, "_SERIALISED_OK", [False])
    np.testing.assert_array_equal(render_pixels(d), fast)
