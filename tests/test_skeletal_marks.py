"""Skeletal strokes as marks: the identity check, width following thickness, errors, outputs."""

import re

import numpy as np
import pytest
from scipy import ndimage

from linework.cli import main
from linework.errors import RenderError, StyleError
from linework.freestyle.shaders import SkeletalStrokeShader
from linework.marks.drawing import DrawingStroke
from linework.marks.pdf import render_pdf
from linework.marks.raster import render_pixels, render_png
from linework.marks.skeletal_marks import mark_fills, run_backbone
from linework.marks.svg import _hex, drawing_to_svg
from linework.skeletal.library import NAMES, builtin, resolve
from marks_util import drawing, stroke

SCALE = 4  # output pixels per drawing pixel for the coverage measurements
RECT = {"type": "skeletal", "definition": "rectangle", "fit": "stretch", "colorize": "tints"}


def coverage(strokes, width, height):
    """Ink coverage (0-1) of a drawing rendered at SCALE."""
    px = render_pixels(drawing(strokes, width, height), scale=SCALE)
    return 1.0 - px[..., :3].astype(float).mean(axis=-1) / 255.0


def compare(a, b):
    """IoU of two coverages and the largest distance between their edges, in drawing px."""
    ma, mb = a > 0.5, b > 0.5
    iou = (ma & mb).sum() / (ma | mb).sum()

    def edge(m):
        return m & ~ndimage.binary_erosion(m)

    ea, eb = edge(ma), edge(mb)
    da = ndimage.distance_transform_edt(~eb)[ea].max()
    db = ndimage.distance_transform_edt(~ea)[eb].max()
    return iou, max(da, db) / SCALE


def curved():
    t = np.linspace(0, 1.5 * np.pi, 120)
    return np.column_stack([20 + 25 * t, 45 + 25 * np.sin(t)])


def zigzag():
    return np.array([[15, 20], [60, 70], [100, 25], [150, 75], [190, 60]], float)


# -- (a) the rectangle definition is the plain strip with butt caps --------------------------


@pytest.mark.parametrize(
    "points, width",
    [(curved(), 8.0), (curved(), np.linspace(4.0, 12.0, 120)), (zigzag(), 12.0)],
    ids=["smooth", "smooth-varying", "polyline-round-joints"],
)
def test_rectangle_is_the_strip(points, width):
    plain = coverage([stroke(points, width=width, cap="butt")], 210, 100)
    skel = coverage([stroke(points, width=width, cap="butt", mark=dict(RECT))], 210, 100)
    iou, dist = compare(plain, skel)
    assert iou > 0.98, iou
    assert dist <= 1.0, dist
    # and the ink matches as a whole (the antialiased areas), to 1%
    assert abs(skel.sum() - plain.sum()) < 0.01 * plain.sum()


def test_asymmetric_thickness_shifts_the_mark_like_the_strip():
    pts = curved()
    th = np.column_stack([np.full(len(pts), 2.0), np.full(len(pts), 7.0)])  # right, left
    plain = DrawingStroke(pts, th, np.zeros((len(pts), 3)), np.ones(len(pts)),
                          np.ones(len(pts), bool))  # fmt: skip
    skel = DrawingStroke(pts, th, np.zeros((len(pts), 3)), np.ones(len(pts)),
                         np.ones(len(pts), bool), mark=dict(RECT))  # fmt: skip
    iou, dist = compare(coverage([plain], 210, 100), coverage([skel], 210, 100))
    assert iou > 0.98 and dist <= 1.0, (iou, dist)


# -- (b) the width follows the thickness -----------------------------------------------------


def test_width_follows_thickness_within_two_percent():
    n = 50
    x = np.linspace(20, 280, n)
    pts = np.column_stack([x, np.full(n, 50.0)])
    w = np.linspace(6.0, 30.0, n)
    for name in ("rectangle",):
        mark = dict(RECT, definition=name)
        cov = coverage([stroke(pts, width=w, mark=mark)], 300, 100)
        for xq in (40.0, 100.0, 150.0, 200.0, 260.0):
            col = int(round(xq * SCALE))
            measured = cov[:, col].sum() / SCALE
            # the pixel column's centre, in drawing units, gives the expected width there
            expected = np.interp((col + 0.5) / SCALE, x, w)
            assert abs(measured - expected) <= 0.02 * expected, (xq, measured, expected)


def test_taper_width_scales_with_thickness():
    """The lens's widest point (the middle) is the stroke's width there."""
    n = 40
    pts = np.column_stack([np.linspace(20, 180, n), np.full(n, 50.0)])
    for w in (8.0, 20.0):
        mark = dict(RECT, definition="taper")
        cov = coverage([stroke(pts, width=w, mark=mark)], 200, 100)
        measured = cov[:, 100 * SCALE].sum() / SCALE
        assert abs(measured - w) <= 0.02 * w, (w, measured)


def test_run_backbone_centres_between_right_and_left():
    pts = np.array([[0.0, 0.0], [10.0, 0.0], [20.0, 0.0]])
    th = np.array([[1.0, 3.0], [1.0, 3.0], [2.0, 2.0]])
    back, width = run_backbone(pts, th)
    np.testing.assert_allclose(width, [4.0, 4.0, 4.0])
    np.testing.assert_allclose(back[:, 1], [1.0, 1.0, 0.0])  # left (+y) is the thicker side


# -- fits and colours ------------------------------------------------------------------------


def test_repeat_tiles_and_stretches_the_last():
    pts = np.column_stack([np.linspace(0, 100, 30), np.full(30, 20.0)])
    s = stroke(pts, width=10, mark={"type": "skeletal", "definition": "taper", "fit": "repeat",
                                    "repeat": 30.0})  # fmt: skip
    (fill,) = mark_fills(s)
    assert len(fill.polygons) == 3  # 30 + 30 + 40 (the last one stretched)
    spans = sorted((p[:, 0].min(), p[:, 0].max()) for p in fill.polygons)
    np.testing.assert_allclose(spans, [(0, 30), (30, 60), (60, 100)], atol=1e-6)
    short = stroke(pts[:3], width=10, mark=dict(s.mark))  # shorter than one tile: one copy
    assert len(mark_fills(short)[0].polygons) == 1


def test_colorize_tints_and_none():
    pts = np.array([[10.0, 10.0], [90.0, 10.0]])
    red = (1.0, 0.0, 0.0)
    (tint,) = mark_fills(stroke(pts, color=red, alpha=0.5, mark=dict(RECT)))
    np.testing.assert_allclose(tint.rgb, red)  # black picture -> the stroke's colour
    assert tint.alpha == pytest.approx(0.5)
    (own,) = mark_fills(stroke(pts, color=red, mark=dict(RECT, colorize="none")))
    np.testing.assert_allclose(own.rgb, 0.0)


def test_library_builds_every_definition():
    for name in NAMES:
        d = builtin(name)
        assert d.items and d.length > 0 and d.thickness > 0
        pts = np.column_stack([np.linspace(0, 120, 20), 10 * np.sin(np.linspace(0, 3, 20))])
        fills = mark_fills(stroke(pts + 50, width=8, mark=dict(RECT, definition=name)))
        assert fills and all(len(p) >= 3 for f in fills for p in f.polygons)


def test_definition_file(tmp_path):
    path = tmp_path / "arrow.json"
    builtin("arrow").save(path)
    assert resolve(str(path)).length == builtin("arrow").length
    shader = SkeletalStrokeShader(str(path), fit="repeat", repeat=20)
    assert shader._mark == {"type": "skeletal", "definition": str(path), "fit": "repeat",
                            "colorize": "tints", "repeat": 20.0}  # fmt: skip


# -- (c) bad input ---------------------------------------------------------------------------


def test_bad_definitions_raise_style_error(tmp_path):
    with pytest.raises(StyleError, match="unknown stroke definition 'nope'"):
        SkeletalStrokeShader("nope")
    broken = tmp_path / "broken.json"
    broken.write_text('{"format": "something else"}')
    with pytest.raises(StyleError, match="broken.json: not a skeletal stroke definition"):
        SkeletalStrokeShader(str(broken))
    garbage = tmp_path / "garbage.json"
    garbage.write_text("{not json")
    with pytest.raises(StyleError, match="garbage.json: not JSON"):
        SkeletalStrokeShader(str(garbage))
    with pytest.raises(StyleError, match="missing.json: cannot read"):
        SkeletalStrokeShader(str(tmp_path / "missing.json"))
    with pytest.raises(StyleError, match="unknown fit"):
        SkeletalStrokeShader("taper", fit="squash")
    with pytest.raises(StyleError, match="unknown colorize"):
        SkeletalStrokeShader("taper", colorize="plaid")
    with pytest.raises(StyleError, match="repeat must be a positive"):
        SkeletalStrokeShader("taper", fit="repeat", repeat=-3)


def test_bad_mark_in_a_drawing_is_a_render_error():
    s = stroke([[0, 0], [50, 0]], mark={"type": "skeletal", "definition": "nope"})
    with pytest.raises(RenderError, match="stroke 0: unknown stroke definition"):
        render_png(drawing([s]))
    with pytest.raises(RenderError, match="stroke 0: unknown stroke definition"):
        drawing_to_svg(drawing([s]))


@pytest.mark.parametrize("definition", ["nope", "BROKEN"])
def test_cli_one_error_line_with_the_style_line(tmp_path, capsys, definition):
    broken = tmp_path / "broken.json"
    broken.write_text("[1, 2]")
    if definition == "BROKEN":
        definition = str(broken)
    style = tmp_path / "bad_style.py"
    style.write_text(
        "from freestyle.shaders import SkeletalStrokeShader\n"
        "\n"
        f"shader = SkeletalStrokeShader({definition!r})\n"
    )
    code = main(["render", "-s", str(style), "-o", str(tmp_path / "out.png")])
    err = capsys.readouterr().err
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert f"{style}:3" in lines[0], lines[0]
    assert "SkeletalStrokeShader" in lines[0] and "Traceback" not in err


# -- (d) every target ------------------------------------------------------------------------


def test_svg_png_pdf_of_a_skeletal_drawing():
    marks = [dict(RECT, definition=name) for name in ("taper", "arrow", "brush")]
    strokes = [stroke(curved() + [0, 20 * i - 20], width=8, color=(0.2, 0.3, 0.6), mark=m)
               for i, m in enumerate(marks)]  # fmt: skip
    strokes.append(stroke(zigzag(), width=2))  # a plain stroke beside them
    d = drawing(strokes, 210, 120)
    svg = drawing_to_svg(d)
    paths = re.findall(r'<path d="(M[^"]+)" fill="(#[0-9a-f]{6})"', svg)
    assert len(paths) == 4
    # the deformed pictures: many points each, in the stroke's colour (as a plain stroke's)
    assert all(colour == _hex((0.2, 0.3, 0.6)) for _, colour in paths[:3])
    assert all(d.count(",") > 30 for d, _ in paths[:3])
    png = render_png(d)
    assert png.startswith(b"\x89PNG")
    px = render_pixels(d)
    assert (px[..., :3] < 128).any()
    assert render_pdf(d).startswith(b"%PDF")


def test_skeletal_mark_survives_the_json_drawing():
    from linework.marks.drawing import Drawing

    d = drawing([stroke(curved(), width=6, mark=dict(RECT, definition="brush"))], 210, 100)
    back = Drawing.from_dict(d.to_dict())
    assert back.layers[0].strokes[0].mark == d.layers[0].strokes[0].mark
    # the JSON keeps coordinates to 1e-4, which may change the backbone's simplification (a
    # choice of vertices within tolerance / 4 = 0.025 px): edges move by at most twice that,
    # 0.05 px, which antialiasing shows as at most 0.05 * 255 levels at a few edge pixels
    diff = np.abs(render_pixels(back).astype(int) - render_pixels(d).astype(int))
    assert diff.max() <= 13 and (diff > 0).sum() < 100


def test_style_module_sets_the_mark(tmp_path):
    style = tmp_path / "skel.py"
    style.write_text(
        "from freestyle.predicates import QuantitativeInvisibilityUP1D, TrueUP1D\n"
        "from freestyle.chainingiterators import ChainSilhouetteIterator\n"
        "from freestyle.shaders import ConstantThicknessShader, SkeletalStrokeShader\n"
        "from freestyle.types import Operators\n"
        "Operators.select(QuantitativeInvisibilityUP1D(0))\n"
        "Operators.bidirectional_chain(ChainSilhouetteIterator())\n"
        "Operators.create(TrueUP1D(), [ConstantThicknessShader(5),\n"
        "                              SkeletalStrokeShader('brush')])\n"
    )
    out = tmp_path / "out.svg"
    assert main(["render", "-s", str(style), "-o", str(out)]) == 0
    assert out.read_text().count("<path") >= 1


def test_closed_stroke_is_a_closed_path():
    """A stroke ending where it starts is drawn as a ring with a joint at its seam."""
    t = np.linspace(0, 2 * np.pi, 73)
    pts = np.column_stack([50 + 30 * np.cos(t), 50 + 30 * np.sin(t)])
    pts[-1] = pts[0]
    # the strip with round caps has no notch at its seam: the reference ring
    plain = coverage([stroke(pts, width=8, cap="round")], 100, 100)
    skel = coverage([stroke(pts, width=8, mark=dict(RECT))], 100, 100)
    iou, dist = compare(plain, skel)
    assert iou > 0.98 and dist <= 1.0, (iou, dist)
    # the ring's polygon is one closed outline round the whole circle, seam included
    (fill,) = mark_fills(stroke(pts, width=8, mark=dict(RECT)))
    ring = np.vstack(fill.polygons)
    r = np.hypot(ring[:, 0] - 50, ring[:, 1] - 50)
    assert r.min() > 25.9 and r.max() < 34.1


def test_causal_density_counts_skeletal_marks_as_drawn():
    from linework.style.curve import Stroke
    from linework.style.density import CausalDensity

    def density(mark):
        pts = np.c_[np.linspace(10, 110, 30), np.full(30, 45.0)]
        s = Stroke._from_points(None, [-1] * 30, [-1] * 30, [0.0] * 30, pts)
        s.thickness_array[:] = 3.0
        s.mark = mark
        d = CausalDensity(120, 90)
        d.add(s)
        return d.density(60.0, 45.0, 1.0), d.density(60.0, 52.0, 1.0)

    plain = density(None)
    rect = density({"type": "skeletal", "definition": "rectangle", "fit": "stretch",
                    "colorize": "tints"})  # fmt: skip
    arrow = density({"type": "skeletal", "definition": "taper", "fit": "repeat",
                     "colorize": "tints", "repeat": 5.0})  # fmt: skip
    assert rect[0] == pytest.approx(plain[0], abs=0.05)  # a rectangle mark inks as a strip
    assert arrow[0] < rect[0]  # a repeated taper leaves gaps: less ink counted
    assert rect[1] < 0.05  # nothing beyond the mark's width
