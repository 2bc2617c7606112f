"""Skeletal marks: pattern-brush corner, start and end tiles; repeat with anchored and
higher-order definitions (issue 6)."""

import math

import numpy as np
import pytest

from linework.errors import RenderError, StyleError
from linework.freestyle.shaders import SkeletalStrokeShader
from linework.marks.pdf import render_pdf
from linework.marks.raster import render_pixels
from linework.marks.skeletal_marks import _prepare, mark_fills
from linework.marks.skeletal_pattern import (
    chord_turns,
    find_corners,
    pattern_spans,
    roll_start,
    special_intervals,
)
from linework.marks.svg import drawing_to_svg
from linework.skeletal.anchoring import Anchoring, AnchorPart
from linework.skeletal.definition import StrokeDefinition
from linework.skeletal.library import builtin
from linework.skeletal.substroke import SubStroke
from marks_util import drawing, stroke


def box_definition(name, colour, length=20.0, thickness=10.0):
    svg = (f'<svg xmlns="http://www.w3.org/2000/svg"><rect x="1" y="-4" width="{length - 2}" '
           f'height="8" fill="{colour}"/><line id="backbone" x1="0" y1="0" x2="{length}" '
           f'y2="0" data-thickness="{thickness}"/></svg>')
    return StrokeDefinition.from_svg(svg, name=name)


SIDE = box_definition("side", "#cc0000")
OUTER = box_definition("outer", "#00aa00", 10.0)
INNER = box_definition("inner", "#0000cc", 10.0)
START = box_definition("start", "#aaaa00", 6.0)
END = box_definition("end", "#00aaaa", 6.0)


def sampled(corners, step=5.0):
    """A polyline through ``corners``, sampled about every ``step`` (as view maps sample)."""
    out = []
    for a, b in zip(corners[:-1], corners[1:], strict=True):
        n = max(1, int(math.ceil(np.hypot(*(b - a)) / step)))
        out.append(np.linspace(a, b, n, endpoint=False))
    return np.vstack(out + [corners[-1:]])


# in y up: right, up (a left turn at (120, 20)), down-left (left), up-left (right), down
M_SHAPE = np.array([[20, 20], [120, 20], [120, 100], [70, 60], [20, 100], [20, 20]], float)


def pattern_mark(**kw):
    mark = {"type": "skeletal", "definition": SIDE, "fit": "repeat", "repeat": 20.0,
            "outer_corner": OUTER, "inner_corner": INNER, "colorize": "none"}
    mark.update(kw)
    return mark


def roles(s, tolerance=0.1):
    (w,) = _prepare([s], ["s"], tolerance)[1]
    return sorted(((t.role, float(t.s[0]), float(t.s[-1])) for t in w.placement.tiles),
                  key=lambda r: r[1]), w


def corner_turn(pts, s):
    return chord_turns(pts, s, 5.0, False)


# -- corners ----------------------------------------------------------------------------------


def test_chord_turns_analytic():
    pts = sampled(np.array([[0, 0], [50, 0], [50, 50]], float))
    s = np.r_[0, np.cumsum(np.hypot(*np.diff(pts, axis=0).T))]
    turn = chord_turns(pts, s, 5.0, False)
    k = int(np.argmax(np.abs(turn)))
    assert np.allclose(pts[k], [50, 0]) and turn[k] == pytest.approx(math.pi / 2, abs=1e-12)
    # on a circle of radius R the chords over +-rho turn by 2 asin(rho / 2R) ~ rho / R
    t = np.linspace(0, 2 * np.pi, 400)
    circle = np.column_stack([100 * np.cos(t), 100 * np.sin(t)])
    sc = np.r_[0, np.cumsum(np.hypot(*np.diff(circle, axis=0).T))]
    got = chord_turns(circle, sc, 10.0, True)
    np.testing.assert_allclose(got, 2 * np.arcsin(10.0 / 200.0), rtol=1e-2)


def test_find_corners_on_the_m():
    pts = sampled(M_SHAPE)
    s = np.r_[0, np.cumsum(np.hypot(*np.diff(pts, axis=0).T))]
    cs, ct = find_corners(pts[:-4], s[:-4], 5.0, math.radians(45), False)
    corner_s = [s[np.flatnonzero(np.all(pts == c, axis=1))[0]] for c in M_SHAPE[1:-1]]
    np.testing.assert_allclose(cs, corner_s)
    assert (np.sign(ct) == [1, 1, -1, 1]).all()
    # closed: the seam (20, 20) is a corner too, at s = 0
    cs, ct = find_corners(pts, s, 5.0, math.radians(45), True)
    np.testing.assert_allclose(cs, [0.0] + corner_s, atol=1e-12)
    assert ct[0] == pytest.approx(math.pi / 2)


@pytest.mark.parametrize("closed", [False, True])
def test_corner_tiles_at_every_sharp_corner(closed):
    pts = sampled(M_SHAPE) if closed else sampled(M_SHAPE)[:-4]
    got, _ = roles(stroke(pts, 10.0, mark=pattern_mark()))
    outer = [r for r in got if r[0] == "outer_corner"]
    inner = [r for r in got if r[0] == "inner_corner"]
    # open: (120,20), (120,100), (20,100) are left turns, (70,60) a right turn; closed adds
    # the seam (20,20), also a left turn
    assert (len(outer), len(inner)) == ((4, 1) if closed else (3, 1))
    # each corner tile is 10 long (L W / T = 10 * 10 / 10), centred on its corner
    assert all(b - a == pytest.approx(10.0, abs=1e-9) for _, a, b in outer + inner)
    fills = mark_fills(stroke(pts, 10.0, mark=pattern_mark()))
    by_colour = {tuple(np.round(f.rgb, 2)): len(f.polygons) for f in fills}
    assert by_colour[(0.0, 0.67, 0.0)] == len(outer) and by_colour[(0.0, 0.0, 0.8)] == 1
    # the tiles between corners abut: no overlap, nothing past the run
    spans = np.array([(a, b) for _, a, b in got])
    assert np.all(spans[1:, 0] >= spans[:-1, 1] - 1e-9)
    length = np.hypot(*np.diff(pts, axis=0).T).sum()
    assert spans[0, 0] >= -1e-9 and spans[-1, 1] <= length + 1e-9


def test_corner_tile_centres_sit_on_the_corners():
    pts = sampled(M_SHAPE)[:-4]
    s = np.r_[0, np.cumsum(np.hypot(*np.diff(pts, axis=0).T))]
    got, _ = roles(stroke(pts, 10.0, mark=pattern_mark()))
    centres = [0.5 * (a + b) for r, a, b in got if r.endswith("corner")]
    corners = [s[np.flatnonzero(np.all(pts == c, axis=1))[0]] for c in M_SHAPE[1:-1]]
    np.testing.assert_allclose(centres, corners, atol=1e-9)


def test_no_corner_tiles_on_smooth_strokes():
    t = np.linspace(0, 2 * np.pi, 200)
    circle = np.column_stack([60 + 40 * np.cos(t), 60 + 40 * np.sin(t)])
    wave = np.column_stack([np.linspace(0, 200, 150), 50 + 20 * np.sin(np.linspace(0, 9, 150))])
    for pts in (circle, wave):
        got, _ = roles(stroke(pts, 10.0, mark=pattern_mark()))
        assert [r for r, _, _ in got if r != "side"] == []


def test_the_threshold_decides():
    """A 30 degree bend is a corner at corner_angle 20, not at the default 45."""
    a = math.radians(30)
    pts = sampled(np.array([[0, 0], [60, 0], [60 + 60 * math.cos(a), 60 * math.sin(a)]]))
    assert [r for r, *_ in roles(stroke(pts, 10.0, mark=pattern_mark()))[0] if r != "side"] \
        == []
    got = roles(stroke(pts, 10.0, mark=pattern_mark(corner_angle=20)))[0]
    assert [r for r, *_ in got if r != "side"] == ["outer_corner"]
    # a right turn by the same angle is an inner corner
    flip = pts * [1, -1]
    got = roles(stroke(flip, 10.0, mark=pattern_mark(corner_angle=20)))[0]
    assert [r for r, *_ in got if r != "side"] == ["inner_corner"]


def test_a_rounded_corner_is_one_corner():
    """A 90 degree turn rounded off over a radius of 2 (finer than the tile) is one corner."""
    arc = np.column_stack([48 + 2 * np.sin(np.linspace(0, np.pi / 2, 9)),
                           2 - 2 * np.cos(np.linspace(0, np.pi / 2, 9))])
    pts = np.vstack([np.column_stack([np.linspace(0, 48, 13)[:-1], np.zeros(12)]), arc,
                     np.column_stack([np.full(12, 50.0), np.linspace(2, 50, 13)[1:]])])
    got = roles(stroke(pts, 10.0, mark=pattern_mark()))[0]
    assert [r for r, *_ in got if r != "side"] == ["outer_corner"]


def test_start_and_end_tiles_and_close_corners_shrink():
    pts = sampled(np.array([[0, 0], [100, 0], [100, 4], [200, 4]], float), 2.0)
    mark = pattern_mark(start_tile=START, end_tile=END, corner_angle=30)
    got = roles(stroke(pts, 10.0, mark=mark))[0]
    assert got[0][0] == "start_tile" and got[0][1:] == pytest.approx((0.0, 6.0))
    assert got[-1][0] == "end_tile" and got[-1][2] == pytest.approx(204.0)
    assert got[-1][2] - got[-1][1] == pytest.approx(6.0)
    corners = [r for r in got if r[0].endswith("corner")]
    # the two corners 4 apart would need 10: both shrink to 4 and meet
    assert [r[0] for r in corners] == ["outer_corner", "inner_corner"]
    assert corners[0][2] == pytest.approx(corners[1][1])
    assert [b - a for _, a, b in corners] == pytest.approx([4.0, 4.0])


def test_special_intervals_shrink_to_meet():
    lo, hi = special_intervals(50.0, False, np.array([0.0, 10.0, 14.0, 50.0]),
                               np.array([0.0, 5.0, 5.0, 3.0]), np.array([6.0, 5.0, 5.0, 0.0]))
    # start (6) vs corner (5) in 10: both by 10/11; corners 4 apart: both by 0.4
    np.testing.assert_allclose(lo, [0, 8, 12, 47])
    np.testing.assert_allclose(hi, [60 / 11, 12, 16, 50])


def test_pattern_spans_fill_the_sides():
    from linework.marks.skeletal_pattern import Pattern

    pat = Pattern({"outer_corner": OUTER}, math.radians(45))
    spans = pattern_spans(100.0, False, np.array([50.0]), np.array([1.0]), pat, 10.0, 20.0,
                          0.0, "stretch")
    assert [r for r, *_ in spans] == ["side", "side", "outer_corner", "side", "side"]
    np.testing.assert_allclose([a for _, a, _ in spans], [0, 20, 45, 55, 75])
    np.testing.assert_allclose([b for *_, b in spans], [20, 45, 55, 75, 100])


def test_roll_start_inserts_the_vertex():
    p = np.array([[0, 0], [10, 0], [10, 10], [0, 10], [0, 0]], float)
    s = np.r_[0, np.cumsum(np.hypot(*np.diff(p, axis=0).T))]
    q, (w,) = roll_start(15.0, p, s, [np.arange(5.0)])
    np.testing.assert_allclose(q, [[10, 5], [10, 10], [0, 10], [0, 0], [10, 0], [10, 5]])
    np.testing.assert_allclose(w, [1.5, 2, 3, 0, 1, 1.5])


def test_corner_tiles_draw_in_every_back_end():
    s = stroke(sampled(M_SHAPE), 10.0, mark=pattern_mark())
    dr = drawing([s], 140, 120)
    img = render_pixels(dr).astype(float)
    # the outer corner tile at (120, 20) is green
    y, x = 120 - 20, 120
    assert img[y, x, 1] > 120 and img[y, x, 0] < 80
    svg = drawing_to_svg(dr)
    assert svg.count('fill="#00aa00"') == 1 and svg.count('fill="#0000cc"') == 1
    assert render_pdf(dr).startswith(b"%PDF")


def test_the_chain_names_its_corner_tiles():
    chain = builtin("chain")
    assert chain.meta["pattern"]["outer_corner"] == "chain_corner"
    s = stroke(sampled(M_SHAPE), 10.0, mark={"type": "skeletal", "definition": "chain",
                                              "fit": "repeat", "repeat": 24.0})
    got = roles(s)[0]
    assert sum(r.endswith("corner") for r, *_ in got) == 5


def test_chain_pattern_survives_a_definition_file(tmp_path):
    f = tmp_path / "chain.json"
    builtin("chain").save(f)
    again = StrokeDefinition.load(f)
    assert again.meta["pattern"] == builtin("chain").meta["pattern"]


# -- bad input -------------------------------------------------------------------------------


def test_pattern_errors():
    s = stroke(sampled(M_SHAPE), 10.0, mark=pattern_mark(fit="stretch"))
    with pytest.raises(RenderError, match="need fit 'repeat'"):
        mark_fills(s, where="layer 'x', stroke 3")
    with pytest.raises(RenderError, match="corner_angle must be in"):
        mark_fills(stroke(sampled(M_SHAPE), 10.0, mark=pattern_mark(corner_angle=190)))
    with pytest.raises(RenderError, match="outer_corner: unknown stroke definition"):
        mark_fills(stroke(sampled(M_SHAPE), 10.0, mark=pattern_mark(outer_corner="nope")))
    with pytest.raises(StyleError, match="need fit 'repeat'"):
        SkeletalStrokeShader("rope", outer_corner="chain_corner")
    with pytest.raises(StyleError, match="unknown stroke definition"):
        SkeletalStrokeShader("rope", fit="repeat", start_tile="nope")
    with pytest.raises(StyleError, match="corner_angle must be"):
        SkeletalStrokeShader("chain", fit="repeat", corner_angle="x")


def test_shader_sets_the_pattern():
    from linework.style.curve import Stroke

    sh = SkeletalStrokeShader("rope", fit="repeat", repeat=9.0, outer_corner="chain_corner",
                              end_tile="arrow", corner_angle=60)
    st = Stroke._from_points(None, [-1] * 3, [-1] * 3, [0.0] * 3,
                             np.array([[0, 0], [5, 0], [9, 0]], float))
    sh.shade(st)
    assert st.mark["outer_corner"] == "chain_corner" and st.mark["end_tile"] == "arrow"
    assert st.mark["corner_angle"] == 60.0 and "inner_corner" not in st.mark


@pytest.mark.parametrize("pts", [np.zeros((0, 2)), np.array([[3.0, 3.0]]),
                                 np.array([[3.0, 3.0], [3.0, 3.0]]),
                                 np.array([[0, 0], [1e-7, 0], [1e-7, 1e-7]]),
                                 np.array([[0, 0], [3, 0], [3, 3]], float),
                                 np.array([[0, 0], [10, 0], [0, 0.01], [10, 0.02]], float)])
def test_degenerate_pattern_strokes(pts):
    mark = pattern_mark(start_tile=START, end_tile=END)
    s = stroke(pts, 10.0, mark=mark)
    dr = drawing([s], 40, 40)
    mark_fills(s)
    render_pixels(dr)
    drawing_to_svg(dr)


# -- repeat keeps anchoring and sub-strokes ----------------------------------------------------


def anchored_definition():
    """A band and a 10 x 10 square zeroth-order anchored at its centre (85, 0)."""
    svg = ('<svg xmlns="http://www.w3.org/2000/svg">'
           '<path d="M0,-2 L100,-2 L100,2 L0,2 Z"/>'
           '<path d="M80,-5 L90,-5 L90,5 L80,5 Z" fill="#ff0000"/>'
           '<line id="backbone" x1="0" y1="0" x2="100" y2="0" data-thickness="10"/></svg>')
    d = StrokeDefinition.from_svg(svg, name="anchored")
    d.anchoring = Anchoring([AnchorPart((85.0, 0.0), items=(1,))])
    return d


@pytest.mark.parametrize("remainder", ["stretch", "space"])
def test_repeat_keeps_the_anchored_part_square_in_each_tile(remainder):
    d = anchored_definition()
    pts = np.column_stack([np.linspace(0, 310, 32), np.full(32, 50.0)])
    mark = {"type": "skeletal", "definition": d, "fit": "repeat", "repeat": 70.0,
            "remainder": remainder, "colorize": "none"}
    for width in (8.0, 14.0):
        got, w = roles(stroke(pts, width, mark=mark))
        fills = mark_fills(stroke(pts, width, mark=mark))
        # tiles of one length share a layout (one fill); the stretched last tile has its own
        squares = sorted((p for f in fills if f.rgb[0] > 0.9 for p in f.polygons),
                         key=lambda p: p[:, 0].min())
        assert len(squares) == len(got) == 4
        for poly, (_, a, b) in zip(squares, got, strict=True):
            ext = np.ptp(poly, axis=0)
            assert ext[0] / ext[1] == pytest.approx(1.0, abs=1e-9)  # its aspect kept
            assert ext[1] == pytest.approx(width, rel=1e-9)  # scaled like the width
            # the anchor origin lands 85 % of the way along its tile
            assert poly[:, 0].mean() == pytest.approx(a + 0.85 * (b - a), abs=1e-9)
        # the band stretches with each tile, as without anchoring
        bands = sorted((p for f in fills if f.rgb[0] < 0.1 for p in f.polygons),
                       key=lambda p: p[:, 0].min())
        np.testing.assert_allclose([np.ptp(p[:, 0]) for p in bands], [b - a for _, a, b in got],
                                   rtol=1e-9)


def substroke_definition():
    """A bar with two sub-strokes (the built-in taper) along its top and bottom edges."""
    svg = ('<svg xmlns="http://www.w3.org/2000/svg">'
           '<path d="M20,-2 L80,-2 L80,2 L20,2 Z"/>'
           '<line id="backbone" x1="0" y1="0" x2="100" y2="0" data-thickness="20"/></svg>')
    d = StrokeDefinition.from_svg(svg, name="higher")
    d.substrokes = [SubStroke.from_d("taper", "M5,6 L95,6", 4.0, color="#0000ff"),
                    SubStroke.from_d("taper", "M5,-6 L95,-6", 4.0, color="#00ff00")]
    return d


@pytest.mark.parametrize("mode", ["deferred", "flattened"])
def test_repeat_draws_the_substrokes_in_each_tile(mode):
    d = substroke_definition()
    d.mode = mode
    t = np.linspace(0, 1, 60)
    pts = np.column_stack([10 + 280 * t, 60 + 20 * np.sin(3 * t)])
    mark = {"type": "skeletal", "definition": d, "fit": "repeat", "repeat": 60.0,
            "colorize": "none"}
    got, w = roles(stroke(pts, 20.0, mark=mark))
    fills = mark_fills(stroke(pts, 20.0, mark=mark))
    blue = [f for f in fills if f.rgb[2] > 0.9 and f.rgb[0] < 0.1]
    green = [f for f in fills if f.rgb[1] > 0.9 and f.rgb[0] < 0.1]
    n = len(got)
    for subs in (blue, green):
        polys = [p for f in subs for p in f.polygons]
        assert len(polys) == n  # one taper per tile
        # each one within its own tile: its points' nearest backbone arc length
        from linework.marks.skeletal_substrokes import nearest_along

        s = np.r_[0, np.cumsum(np.hypot(*np.diff(pts, axis=0).T))]
        spans = sorted((float(nearest_along(p, pts, s).min()),
                        float(nearest_along(p, pts, s).max())) for p in polys)
        for (lo, hi), (_, a, b) in zip(spans, got, strict=True):
            assert a - 0.5 <= lo and hi <= b + 0.5 and hi - lo > 0.8 * (b - a)


def test_substrokes_follow_the_side_they_are_on():
    """The deferred sub-strokes lie 6 / 10 of the half width off the backbone (+v left)."""
    d = substroke_definition()
    pts = np.column_stack([np.linspace(0, 240, 25), np.full(25, 50.0)])
    mark = {"type": "skeletal", "definition": d, "fit": "repeat", "repeat": 60.0,
            "colorize": "none"}
    fills = mark_fills(stroke(pts, 20.0, mark=mark))
    blue = np.vstack([p for f in fills if f.rgb[2] > 0.9 and f.rgb[0] < 0.1 for p in f.polygons])
    green = np.vstack([p for f in fills if f.rgb[1] > 0.9 and f.rgb[0] < 0.1
                       for p in f.polygons])
    assert blue[:, 1].mean() == pytest.approx(56.0, abs=0.05)
    assert green[:, 1].mean() == pytest.approx(44.0, abs=0.05)


def test_stretch_keeps_anchoring_too():
    d = anchored_definition()
    pts = np.column_stack([np.linspace(0, 300, 16), np.full(16, 50.0)])
    fills = mark_fills(stroke(pts, 10.0, mark={"type": "skeletal", "definition": d,
                                                "colorize": "none"}))
    (square,) = [f for f in fills if f.rgb[0] > 0.9]
    ext = np.ptp(square.polygons[0], axis=0)
    assert ext[0] == pytest.approx(ext[1], rel=1e-9) == 10.0


def test_recursive_and_second_order_starters_repeat():
    pts = np.column_stack([np.linspace(10, 200, 30), 50 + 10 * np.sin(np.linspace(0, 3, 30))])
    for name in ("cube", "sierpinski", "head"):
        mark = {"type": "skeletal", "definition": name, "fit": "repeat", "repeat": 45.0}
        fills = mark_fills(stroke(pts, 24.0, mark=mark))
        assert len(fills) > 4, name


def test_higher_order_definition_with_an_unknown_substroke_is_a_render_error():
    d = substroke_definition()
    d.substrokes[0] = SubStroke.from_d("no_such_thing", "M5,6 L95,6", 4.0)
    s = stroke(np.array([[0, 0], [100, 0]], float), 10.0,
               mark={"type": "skeletal", "definition": d, "fit": "repeat", "repeat": 50.0})
    with pytest.raises(RenderError, match="stroke 7: skeletal mark: .*no_such_thing"):
        mark_fills(s, where="stroke 7")


def test_the_example_figure_script_runs(tmp_path):
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "examples" / "skeletal_mark_parts.py"
    spec = importlib.util.spec_from_file_location("skeletal_mark_parts", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    mod.main([str(tmp_path)])
    assert (tmp_path / "marks_parts.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    svg = (tmp_path / "marks_parts.svg").read_text()
    assert svg.count("<image ") >= 4  # the brush images and the gradients' tiles
