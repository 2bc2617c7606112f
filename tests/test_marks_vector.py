"""SVG and PDF: Inkscape layers, filled outlines, colour pieces, blend modes, plotter lines."""

import re
import xml.etree.ElementTree as ET

import numpy as np

from linework.marks.drawing import Drawing, DrawingLayer
from linework.marks.pdf import render_pdf
from linework.marks.svg import (
    _merge,
    centerline_travel,
    colour_pieces,
    drawing_to_svg,
    order_greedy,
    pen_travel,
)
from marks_util import drawing, stroke

NS = {"svg": "http://www.w3.org/2000/svg", "ink": "http://www.inkscape.org/namespaces/inkscape"}


def _two_layers():
    a = [
        stroke([[10, 10], [70, 50]], 4, medium="humid"),
        stroke([[10, 50], [70, 10]], 4, medium="dry"),
    ]
    b = [stroke([[5, 30], [75, 30]], 2, (1, 0, 0), 0.5)]
    return Drawing(80, 60, [DrawingLayer("ink & lines", a), DrawingLayer("red", b)])


def test_svg_layers_filled_outlines_and_blend_modes():
    text = drawing_to_svg(_two_layers())
    root = ET.fromstring(text.split("\n", 1)[1])
    layers = root.findall("svg:g", NS)
    assert [g.get(f"{{{NS['ink']}}}groupmode") for g in layers] == ["layer", "layer"]
    assert [g.get(f"{{{NS['ink']}}}label") for g in layers] == ["ink & lines", "red"]
    paths = root.findall(".//svg:path", NS)
    assert all(p.get("stroke") is None and p.get("fill").startswith("#") for p in paths)
    assert [p.get("style") for p in paths] == [
        "mix-blend-mode:multiply",
        "mix-blend-mode:darken",
        None,
    ]
    assert paths[2].get("fill") == "#ff0000" and paths[2].get("fill-opacity") == "0.500"
    # y is flipped: Freestyle's (10, 10) is near the bottom of the SVG
    ys = [float(v) for v in re.findall(r"[\d.]+,([\d.]+)", paths[0].get("d"))]
    assert max(ys) > 48


def test_svg_keeps_varying_thickness():
    s = stroke([[10, 30], [70, 30]], [2.0, 20.0])
    d = ET.fromstring(drawing_to_svg(drawing([s])).split("\n", 1)[1]).findall(".//svg:path", NS)[0]
    xy = np.array(re.findall(r"([\d.]+),([\d.]+)", d.get("d")), float)
    left_half = np.ptp(xy[xy[:, 0] < 20, 1])
    right_half = np.ptp(xy[xy[:, 0] > 60, 1])
    assert left_half < 5 < 15 < right_half


def test_svg_colour_varying_along_a_stroke_becomes_pieces():
    s = stroke([[10, 30], [30, 30], [50, 30], [70, 30]], 6)
    s.color[:] = [[0, 0, 0], [0, 0, 0], [1, 0, 0], [1, 0, 0]]
    pieces = colour_pieces(s)
    assert [(p[0], p[1]) for p in pieces] == [(0, 2), (1, 3), (2, 4)]
    text = drawing_to_svg(drawing([s]))
    assert text.count("<path") == 3 and "#000000" in text and "#ff0000" in text


def test_merge_joins_lines_whose_ends_meet():
    a = np.array([[0.0, 0], [1, 0]])
    b = np.array([[2.0, 0], [1, 0]])  # reversed, meets a's end
    c = np.array([[5.0, 5], [6, 6]])
    merged = _merge([a, b, c])
    assert len(merged) == 2
    np.testing.assert_allclose(merged[0], [[0, 0], [1, 0], [2, 0]])


def test_greedy_order_shortens_travel():
    rng = np.random.default_rng(3)
    lines = [rng.uniform(0, 1000, 2) + np.array([[0, 0], [5, 5]]) for _ in range(300)]
    ordered, _ = order_greedy(lines)
    assert len(ordered) == 300
    assert pen_travel(ordered) < 0.3 * pen_travel(lines)


def test_centerline_svg_and_travel():
    rng = np.random.default_rng(4)
    strokes = [stroke(rng.uniform(0, 200, (3, 2)), 1.5) for _ in range(40)]
    d = drawing(strokes, 200, 200)
    text = drawing_to_svg(d, centerlines=True)
    root = ET.fromstring(text.split("\n", 1)[1])
    pens = root.findall("svg:g/svg:g", NS)
    assert pens[0].get("stroke-width") == "1.50" and pens[0].get("fill") == "none"
    assert len(root.findall(".//svg:path", NS)) == 40
    before, after = centerline_travel(d)
    assert after < before


def test_pdf_has_the_media_blend_modes():
    data = render_pdf(_two_layers())
    assert data.startswith(b"%PDF") and data.rstrip().endswith(b"%%EOF")
    assert b"/BM /Multiply" in data and b"/BM /Darken" in data
    s = stroke([[10, 30], [70, 30]], 6, texture="pencil")
    s.color[0] = [1, 0, 0]
    assert render_pdf(drawing([s]), scale=2.0).startswith(b"%PDF")


def test_svg_refuses_nan():
    import pytest

    from linework.errors import RenderError

    s = stroke([[10, 30], [70, 30]], 6)
    s.points[1, 0] = np.nan
    with pytest.raises(RenderError, match="non-finite points"):
        drawing_to_svg(drawing([s]))
    s = stroke([[10, 30], [70, 30]], 6)
    s.color[1, 0] = np.nan
    with pytest.raises(RenderError, match="non-finite color"):
        drawing_to_svg(drawing([s]))


def test_svg_refuses_nan_in_a_skeletal_mark():
    """Skeletal strokes are checked together; a bad one is still named."""
    import pytest

    from linework.errors import RenderError

    for name, index in (("points", (1, 0)), ("thickness", (0, 1)), ("alpha", (1,))):
        strokes = [stroke([[10, 30], [70, 30]], 6) for _ in range(3)]
        for s in strokes:
            s.mark = {"type": "skeletal", "definition": "taper"}
        getattr(strokes[2], name)[index] = np.nan
        with pytest.raises(RenderError, match=f"stroke 2: non-finite {name}"):
            drawing_to_svg(drawing(strokes))


def test_pdf_draws_strokes_of_varying_colour():
    empty = len(render_pdf(drawing([])))
    s = stroke([[10, 30], [40, 35], [70, 30]], 10)
    s.color[1] = [1, 0, 0]
    assert len(render_pdf(drawing([s]))) > empty + 200


def test_random_strokes_render_everywhere_without_errors():
    from linework.marks.raster import render_pixels

    rng = np.random.default_rng(11)
    strokes = []
    for i in range(60):
        n = int(rng.integers(1, 12))
        pts = rng.uniform(0, 100, (n, 2))
        if i % 5 == 0:
            pts[1:] = pts[0]  # all one point
        s = stroke(pts, rng.uniform(0, 8, n), rng.uniform(0, 1, (n, 3)), rng.uniform(0, 1, n),
                   visible=rng.uniform(size=n) > 0.2, medium=["opaque", "humid", "dry"][i % 3],
                   cap=["butt", "round", "square"][i % 3 - 1],
                   texture=[None, "pencil", "dry-brush"][i % 3])  # fmt: skip
        if i % 7 == 0:
            s.thickness[:, 1] = 0  # one-sided
        strokes.append(s)
    d = drawing(strokes, 100, 100)
    px = render_pixels(d, scale=1.5)
    assert px.shape == (150, 150, 4) and px[..., :3].min() < 128
    assert drawing_to_svg(d).count("<path") > 20
    assert drawing_to_svg(d, centerlines=True).endswith("</svg>\n")
    assert render_pdf(d).startswith(b"%PDF")


def test_svg_paper_is_a_last_multiplied_layer():
    for centerlines in (False, True):
        text = drawing_to_svg(_two_layers(), centerlines=centerlines, paper="paper")
        root = ET.fromstring(text.split("\n", 1)[1])
        last = root.findall("svg:g", NS)[-1]
        assert last.get(f"{{{NS['ink']}}}label") == "paper"
        assert last.get("style") == "mix-blend-mode:multiply"
        assert "data:image/png;base64," in text


def test_drawing_json_round_trip():
    import json

    s = stroke([[10, 30], [70, 30]], 6, (0.2, 0.3, 0.4), 0.5, medium="dry", cap="round",
               texture="ink", visible=[True, False])  # fmt: skip
    d = drawing([s])
    back = Drawing.from_dict(json.loads(d.to_json()))
    assert back.to_dict() == d.to_dict()
    assert back.layers[0].strokes[0].cap == "round"


def test_a_drawing_shows_itself_in_notebooks():
    d = _two_layers()
    assert d._repr_svg_().startswith("<?xml") and "inkscape:groupmode" in d._repr_svg_()
    assert d._repr_png_().startswith(b"\x89PNG")
