"""Skeletal marks: the fits (stretch, guides, repeat) and the colour along the mark."""

import re

import numpy as np
import pytest

from linework.errors import RenderError, StyleError
from linework.freestyle.shaders import SkeletalStrokeShader
from linework.marks.raster import render_pixels
from linework.marks.skeletal_colour import colorize, hsv_to_rgb, key_colour, rgb_to_hsv
from linework.marks.skeletal_fit import guide_lengths, tiles
from linework.marks.skeletal_marks import mark_fills, vector_pieces
from linework.marks.svg import _hex, drawing_to_svg
from linework.skeletal.definition import StrokeDefinition
from linework.skeletal.library import builtin
from marks_util import drawing, stroke

ARROW = {"type": "skeletal", "definition": "arrow", "fit": "guides"}


def straight(length, n=20, y=20.0):
    return np.column_stack([np.linspace(0.0, length, n), np.full(n, y)])


def markers():
    """A 100 x 10 definition whose outline has vertices at u = 0, 0.25, 0.75 and 1 (guides
    at 0.25 and 0.75), each at its own height, so that their places can be read back."""
    d = ("M0,-5 L25,-4 L75,-3 L100,-2 L100,2 L75,3 L25,4 L0,5 Z")
    svg = (f'<svg xmlns="http://www.w3.org/2000/svg"><path d="{d}"/>'
           '<line id="backbone" x1="0" y1="0" x2="100" y2="0" data-thickness="10"/></svg>')
    out = StrokeDefinition.from_svg(svg, name="markers")
    out.meta["guides"] = (0.25, 0.75)
    return out


def place_of(fill, level):
    """x of the outline's vertices at |y| = level (the markers' heights, scaled)."""
    p = np.vstack(fill.polygons)
    return np.sort(np.unique(np.round(p[np.isclose(np.abs(p[:, 1] - 20.0), level), 0], 9)))


# -- guides ------------------------------------------------------------------------------------


@pytest.mark.parametrize("length", [40.0, 75.0, 160.0, 555.0])
def test_guides_keep_the_arrowhead(length):
    """The head (u > 0.74) is 0.26 L W / T long whatever the stroke's length."""
    (fill,) = mark_fills(stroke(straight(length), width=8, mark=dict(ARROW)))
    p = np.vstack(fill.polygons)
    barbs = p[np.abs(p[:, 1] - 20.0) > 1.6 + 1e-6]  # wider than the shaft: the head
    head = p[:, 0].max() - barbs[:, 0].min()
    assert head == pytest.approx(0.26 * 100 * 8 / 10, rel=1e-9)
    assert p[:, 0].max() == pytest.approx(length, rel=1e-12)
    assert np.abs(p[:, 1] - 20.0).max() == pytest.approx(0.6 * 8, rel=1e-9)  # head 6/5 wide


@pytest.mark.parametrize("length", [60.0, 100.0, 300.0])
def test_guides_stretch_only_the_middle(length):
    d = markers()
    s = stroke(straight(length), width=10, mark={"type": "skeletal", "definition": d,
                                                 "fit": "guides"})  # fmt: skip
    (fill,) = mark_fills(s)
    # W = T: the head and tail keep their 25 units; the middle takes the rest
    np.testing.assert_allclose(place_of(fill, 4.0), [25.0], rtol=1e-9)
    np.testing.assert_allclose(place_of(fill, 3.0), [length - 25.0], rtol=1e-9)
    np.testing.assert_allclose(place_of(fill, 5.0), [0.0], atol=1e-9)
    np.testing.assert_allclose(place_of(fill, 2.0), [length], rtol=1e-12)


@pytest.mark.parametrize("length", [10.0, 30.0, 49.0])
def test_guides_on_a_short_stroke_scale_both_ends_together(length):
    """Shorter than head + tail (50): both scaled by length / 50, no middle, never inverted."""
    d = markers()
    s = stroke(straight(length), width=10, mark={"type": "skeletal", "definition": d,
                                                 "fit": "guides"})  # fmt: skip
    (fill,) = mark_fills(s)
    f = length / 50.0
    np.testing.assert_allclose(place_of(fill, 4.0), [25.0 * f], rtol=1e-9)
    np.testing.assert_allclose(place_of(fill, 3.0), [length - 25.0 * f], rtol=1e-9)
    p = np.vstack(fill.polygons)
    assert p[:, 0].min() >= -1e-9 and p[:, 0].max() <= length + 1e-9
    # the outline's order along the stroke is the picture's: 0 <= head <= tail <= length
    assert place_of(fill, 4.0)[0] <= place_of(fill, 3.0)[0] + 1e-9


def test_guides_split_the_picture_curves_exactly():
    """The taper's curves cross the guides: the head part is the same shape on every stroke."""
    mark = {"type": "skeletal", "definition": "taper", "fit": "guides", "guides": [0.2, 0.8]}
    heads = []
    for length in (80.0, 240.0):
        (fill,) = mark_fills(stroke(straight(length, n=2), width=10, mark=dict(mark)))
        p = np.vstack(fill.polygons)
        heads.append(p[p[:, 0] <= 20.0 + 1e-9])
    a, b = (h[np.lexsort((h[:, 1], h[:, 0]))] for h in heads)
    # both flatten the same cubic pieces: the same points, to rounding
    assert len(a) == len(b)
    np.testing.assert_allclose(a, b, atol=1e-9)
    assert heads[0][:, 0].max() == pytest.approx(20.0)


def test_guide_lengths_use_the_mean_width():
    d = builtin("arrow")
    head, tail = guide_lengths(d, (0.0, 0.74), 500.0, 5.0)
    assert head == 0.0 and tail == pytest.approx(0.26 * 100 * 5 / 10)
    assert guide_lengths(d, (0.5, 0.75), 10.0, 10.0) == pytest.approx((20 / 3, 10 / 3))


# -- repeat ----------------------------------------------------------------------------------


def test_tiles_stretch_and_space():
    starts, sizes = tiles(125.0, 30.0, 10.0, "stretch")  # 3 tiles; 15 px left to the last
    np.testing.assert_allclose(starts, [0, 40, 80])
    np.testing.assert_allclose(sizes, [30, 30, 45])
    starts, sizes = tiles(125.0, 30.0, 10.0, "space")  # gaps of (125 - 90) / 2 = 17.5
    np.testing.assert_allclose(starts, [0, 47.5, 95])
    np.testing.assert_allclose(sizes, [30, 30, 30])
    assert tiles(50.0, 30.0, 10.0, "space") == (pytest.approx([10.0]), pytest.approx([30.0]))
    np.testing.assert_allclose(tiles(20.0, 30.0, 0.0, "space"), [[0.0], [20.0]])
    np.testing.assert_allclose(tiles(90.0, 30.0)[0], [0, 30, 60])  # exactly three


@pytest.mark.parametrize("remainder, spans", [
    ("stretch", [(0, 30), (40, 70), (80, 125)]),
    ("space", [(0, 30), (47.5, 77.5), (95, 125)]),
])  # fmt: skip
def test_repeat_tiles_land_at_their_arc_lengths(remainder, spans):
    pts = straight(125.0, n=7)
    mark = {"type": "skeletal", "definition": "rectangle", "fit": "repeat", "repeat": 30.0,
            "gap": 10.0, "remainder": remainder}  # fmt: skip
    (fill,) = mark_fills(stroke(pts, width=6, mark=mark))
    got = sorted((p[:, 0].min(), p[:, 0].max()) for p in fill.polygons)
    np.testing.assert_allclose(got, spans, atol=1e-9)


def test_repeat_along_a_bend_puts_tiles_at_arc_lengths():
    """Tile ends lie on the ribs at their arc lengths: on a circle, at their angles."""
    t = np.linspace(0, np.pi, 200)
    pts = np.column_stack([60 + 40 * np.cos(t), 10 + 40 * np.sin(t)])
    length = float(np.sum(np.hypot(*np.diff(pts, axis=0).T)))
    mark = {"type": "skeletal", "definition": "rectangle", "fit": "repeat",
            "repeat": length / 4, "gap": 0.0}  # fmt: skip
    (fill,) = mark_fills(stroke(pts, width=4, mark=mark))
    assert len(fill.polygons) == 4
    for k, poly in enumerate(fill.polygons):  # the stroke runs from angle 0 to pi
        mid = np.pi * (k + 0.5) / 4
        ang = mid + np.angle(np.exp(1j * (np.arctan2(poly[:, 1] - 10, poly[:, 0] - 60) - mid)))
        # the ends of the stroke are its first and last segments' normals (a tilt of half a
        # segment's turn: 2 px / 40 px / 2 radians at most 2 px out); the tile ends between
        # are ribs at the tiles' arc lengths
        assert ang.min() == pytest.approx(np.pi * k / 4, abs=1e-3 if k else 3e-3)
        assert ang.max() == pytest.approx(np.pi * (k + 1) / 4, abs=1e-3 if k < 3 else 3e-3)


def test_bad_fits_are_errors():
    with pytest.raises(StyleError, match="unknown remainder"):
        SkeletalStrokeShader("taper", fit="repeat", remainder="squeeze")
    with pytest.raises(StyleError, match="gap must not be negative"):
        SkeletalStrokeShader("taper", fit="repeat", gap=-1)
    with pytest.raises(StyleError, match="needs guides"):
        SkeletalStrokeShader("taper", fit="guides")
    with pytest.raises(StyleError, match="0 <= g0 < g1 <= 1"):
        SkeletalStrokeShader("taper", fit="guides", guides=(0.7, 0.2))
    shader = SkeletalStrokeShader("arrow", fit="guides")  # the arrow's own guides
    assert shader._mark == {"type": "skeletal", "definition": "arrow", "fit": "guides",
                            "colorize": "tints"}  # fmt: skip
    s = stroke(straight(50), mark={"type": "skeletal", "definition": "taper", "fit": "guides"})
    with pytest.raises(RenderError, match="stroke: fit 'guides' needs guides"):
        mark_fills(s)


def test_guides_survive_a_definition_file(tmp_path):
    path = tmp_path / "markers.json"
    markers().save(path)
    again = StrokeDefinition.load(path)
    assert tuple(again.meta["guides"]) == (0.25, 0.75)
    s = stroke(straight(300), width=10, mark={"type": "skeletal", "definition": str(path),
                                               "fit": "guides"})  # fmt: skip
    np.testing.assert_allclose(place_of(mark_fills(s)[0], 4.0), [25.0], rtol=1e-9)


# -- colourisation -----------------------------------------------------------------------------

RED, BLUE = np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0])


def test_tints():
    c = np.array([[0.2, 0.4, 0.6]])
    np.testing.assert_allclose(colorize([0, 0, 0], c, "tints"), c)
    np.testing.assert_allclose(colorize([1, 1, 1], c, "tints"), [[1, 1, 1]])
    np.testing.assert_allclose(colorize([0.5, 0.5, 0.5], c, "tints"), [[0.6, 0.7, 0.8]])


def test_tints_and_shades():
    c = np.array([[0.2, 0.4, 0.6]])
    np.testing.assert_allclose(colorize([0, 0, 0], c, "tints_and_shades"), [[0, 0, 0]])
    np.testing.assert_allclose(colorize([1, 1, 1], c, "tints_and_shades"), [[1, 1, 1]])
    np.testing.assert_allclose(colorize([0.5, 0.5, 0.5], c, "tints_and_shades"), c)
    np.testing.assert_allclose(colorize([0.25] * 3, c, "tints_and_shades"), 0.5 * c)
    np.testing.assert_allclose(colorize([0.75] * 3, c, "tints_and_shades"), [[0.6, 0.7, 0.8]])


def test_hue_shift():
    blue = BLUE[None]
    np.testing.assert_allclose(colorize(RED, blue, "hue_shift", key=RED), blue)  # key -> c
    # orange (hue 30°) turns with the key by 240°: hue 270°, as saturated and bright
    np.testing.assert_allclose(colorize([1, 0.5, 0], blue, "hue_shift", key=RED),
                               [[0.5, 0, 1]], atol=1e-12)  # fmt: skip
    # greys stay
    for g in ([0, 0, 0], [1, 1, 1], [0.3, 0.3, 0.3]):
        np.testing.assert_allclose(colorize(g, blue, "hue_shift", key=RED), [g])
    # half as saturated as the key: half the change of saturation and value
    dark = np.array([[0.0, 0.0, 0.5]])
    np.testing.assert_allclose(colorize(RED, dark, "hue_shift", key=RED), dark, atol=1e-12)
    np.testing.assert_allclose(colorize([1, 0.5, 0.5], dark, "hue_shift", key=RED),
                               hsv_to_rgb([[2 / 3, 0.5, 0.75]]), atol=1e-12)  # fmt: skip
    np.testing.assert_allclose(hsv_to_rgb([[2 / 3, 0.5, 0.75]]), [[0.375, 0.375, 0.75]])
    # a grey key has no hue: the picture keeps its colours
    np.testing.assert_allclose(colorize([1, 0.5, 0], blue, "hue_shift", key=[0.5] * 3),
                               [[1, 0.5, 0]])  # fmt: skip


def test_hsv_round_trip():
    rng = np.random.default_rng(3)
    rgb = rng.random((200, 3))
    np.testing.assert_allclose(hsv_to_rgb(rgb_to_hsv(rgb)), rgb, atol=1e-12)


def two_colour_definition():
    """A red band (the larger area: the key colour) with an orange stripe on it."""
    svg = ('<svg xmlns="http://www.w3.org/2000/svg">'
           '<path d="M0,-5 L100,-5 L100,5 L0,5 Z" fill="#ff0000"/>'
           '<path d="M0,-1 L100,-1 L100,1 L0,1 Z" fill="#ff8000"/>'
           '<line id="backbone" x1="0" y1="0" x2="100" y2="0" data-thickness="10"/></svg>')
    return StrokeDefinition.from_svg(svg, name="stripe")


def test_colour_modes_through_the_marks():
    d = two_colour_definition()
    np.testing.assert_allclose(key_colour(d), RED)
    pts = straight(100.0, n=2)
    base = {"type": "skeletal", "definition": d, "fit": "stretch"}
    band, stripe = mark_fills(stroke(pts, color=BLUE, mark=dict(base, colorize="hue_shift")))
    np.testing.assert_allclose(band.rgb, BLUE, atol=1e-12)
    np.testing.assert_allclose(stripe.rgb, hsv_to_rgb([[240 / 360 + 30.12 / 360, 1, 1]])[0],
                               atol=2e-3)  # fmt: skip
    band, stripe = mark_fills(stroke(pts, color=BLUE, mark=dict(base, colorize="none")))
    np.testing.assert_allclose(stripe.rgb, [1, 128 / 255, 0])
    # a key colour on the mark wins: orange -> blue, red turns by as much
    band, stripe = mark_fills(stroke(pts, color=BLUE, mark=dict(base, colorize="hue_shift",
                                                                 key_color="#ff8000")))
    np.testing.assert_allclose(stripe.rgb, BLUE, atol=1e-12)
    assert rgb_to_hsv(band.rgb)[0] == pytest.approx((240 - 30.12) / 360, abs=2e-3)
    with pytest.raises(StyleError, match="unknown colorize"):
        SkeletalStrokeShader("taper", colorize="sepia")
    assert SkeletalStrokeShader("taper", colorize="hue_shift", key_color=(1, 0, 0))._mark[
        "key_color"] == [1.0, 0.0, 0.0]


# -- colour along the mark -------------------------------------------------------------------


def gradient_stroke(mark, n=11, length=200.0):
    pts = straight(length, n=n, y=30.0)
    t = np.linspace(0, 1, n)[:, None]
    colour = (1 - t) * RED + t * BLUE
    return stroke(pts, width=12, color=colour, alpha=np.linspace(1.0, 0.5, n), mark=mark)


def test_colour_and_alpha_follow_the_mark():
    rect = {"type": "skeletal", "definition": "rectangle", "fit": "stretch"}
    (fill,) = mark_fills(gradient_stroke(rect))
    np.testing.assert_allclose(fill.shade.s, np.linspace(0, 200, 11), atol=1e-9)
    np.testing.assert_allclose(fill.shade.alpha, np.linspace(1.0, 0.5, 11))
    pieces, group_alpha = vector_pieces(fill)
    assert len(pieces) == 10 and group_alpha == 1.0  # one piece per segment, alphas apart
    for k, f in enumerate(pieces):
        t = (k + 0.5) / 10
        np.testing.assert_allclose(f.rgb, (1 - t) * RED + t * BLUE, atol=1e-12)
        assert f.alpha == pytest.approx(1.0 - 0.5 * t)
        x = np.vstack(f.polygons)[:, 0]
        # each piece over its segment; with alphas apart they abut (no ink laid twice)
        assert x.min() == pytest.approx(20.0 * k, abs=1e-9)
        assert x.max() == pytest.approx(20.0 * (k + 1), abs=1e-9)
    # one alpha all along: opaque pieces, each half a pixel under the next, faded together
    s = gradient_stroke(rect)
    s.alpha[:] = 0.6
    pieces, group_alpha = vector_pieces(mark_fills(s)[0])
    assert group_alpha == pytest.approx(0.6) and all(f.alpha == 1.0 for f in pieces)
    assert np.vstack(pieces[3].polygons)[:, 0].max() == pytest.approx(80.5)


def test_colour_pieces_are_cut_along_the_ribs_of_a_curve():
    t = np.linspace(0, np.pi, 60)
    pts = np.column_stack([100 + 50 * np.cos(t), 10 + 50 * np.sin(t)])
    colour = np.where(np.arange(60)[:, None] < 30, RED, BLUE)
    s = stroke(pts, width=8, color=colour, mark={"type": "skeletal", "definition": "rectangle"})
    (fill,) = mark_fills(s)
    (red, purple, blue), _ = vector_pieces(fill)  # the segment from vertex 29 to 30 between
    np.testing.assert_allclose(purple.rgb, 0.5 * (RED + BLUE))
    # the cuts are the ribs at vertices 29 and 30: along the normals, at those angles
    for piece, lo, hi in ((red, 0, 29), (purple, 29, 30), (blue, 30, 59)):
        mid = np.pi * (lo + hi) / 118
        poly = piece.polygons[0]
        ang = mid + np.angle(np.exp(1j * (np.arctan2(poly[:, 1] - 10, poly[:, 0] - 100) - mid)))
        # (the stroke's ends are its end segments' normals: a tilt of 0.03 radians)
        assert ang.min() == pytest.approx(np.pi * lo / 59, abs=1e-3 if lo else 3e-3)
        hi_ang = np.pi * hi / 59 + (0.5 / 50 if hi < 59 else 0)  # half a pixel under the next
        assert ang.max() == pytest.approx(hi_ang, abs=1e-3 if hi < 59 else 3e-3)


def test_gradient_mark_in_png_matches_the_strip():
    """A rectangle mark with varying colour looks like the strip renderer's gradient."""
    rect = {"type": "skeletal", "definition": "rectangle", "fit": "stretch"}
    plain = gradient_stroke(None, n=41)
    plain.mark = None
    skel = gradient_stroke(rect, n=41)
    a = render_pixels(drawing([plain], 220, 60))[..., :3].astype(float)
    b = render_pixels(drawing([skel], 220, 60))[..., :3].astype(float)
    row = 60 - 30  # the stroke's centre line
    inner = slice(10, 190)
    # pieces are flat per segment (5 px): within half a segment's change of the gradient
    step = 255 / 40
    assert np.abs(a[row, inner] - b[row, inner]).max() <= 0.5 * step + 2
    # no seam between the pieces: the centre line is inked evenly (no light pixel lines)
    red = b[row, inner, 0]
    assert np.all(np.abs(np.diff(red)) <= step + 2)


def test_gradient_mark_in_svg_is_a_group_of_pieces():
    svg = drawing_to_svg(drawing([gradient_stroke({"type": "skeletal",
                                                   "definition": "taper"})], 220, 60))
    colours = re.findall(r'<path d="M[^"]+" fill="(#[0-9a-f]{6})"', svg)
    assert len(colours) == 10
    assert colours[0] == _hex(0.95 * RED + 0.05 * BLUE)
    assert colours[-1] == _hex(0.05 * RED + 0.95 * BLUE)
    assert "<g>" in svg and 'fill-opacity="0.975"' in svg
