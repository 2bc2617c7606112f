"""Skeletal documents and pages render through a Drawing (filled shapes) and the marks back ends.

tests/golden/skeletal_document.png was written by the page renderer that documents had before
they went through a Drawing (skeletal/context.py's own skia drawing), so the first test checks
that the picture did not change.
"""

import json
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from linework.cli import main
from linework.errors import RenderError
from linework.marks.drawing import Drawing, DrawingLabel, DrawingLayer, DrawingShape
from linework.marks.pdf import render_pdf
from linework.marks.raster import render_pixels, render_png
from linework.marks.svg import drawing_to_svg
from linework.skeletal.apply import DeformedItem
from linework.skeletal.context import page_drawing
from linework.skeletal.document import document_drawing, load_document, render_document
from marks_util import drawing, stroke

NS = {"svg": "http://www.w3.org/2000/svg"}
FRAME = "M0,0 L40,0 L40,40 L0,40 Z M10,10 L30,10 L30,30 L10,30 Z"


def _doc():
    return {
        "width": 300,
        "height": 200,
        "background": [1.0, 0.95, 0.85],
        "definitions": {"rope": {"starter": "rope"}, "fish": {"starter": "fish"}},
        "strokes": [
            {"path": "M20,20 L280,20 L280,180 L20,180 Z", "fill": True,
             "color": [0.9, 0.95, 1.0]},
            {"definition": "rope", "path": "M20,100 C100,20 200,180 280,100", "width": 18},
            {"definition": "fish", "path": "M40,160 C120,130 200,190 260,150",
             "width": [[0, 30], [1, 40]], "shear": 10, "color": [0.1, 0.3, 0.8]},
            {"path": FRAME, "fill": True, "fill_rule": "evenodd", "color": [0.8, 0.1, 0.1]},
        ],
    }  # fmt: skip


def _load(tmp_path, doc=None, name="doc.json"):
    path = tmp_path / name
    path.write_text(json.dumps(doc or _doc()))
    return load_document(path), path


def test_the_picture_is_the_one_the_old_page_renderer_drew(tmp_path, golden):
    doc, _ = _load(tmp_path)
    golden.check_png("skeletal_document.png", render_document(doc, "x.png", scale=2.0),
                     mean_tol=0.1, max_frac=0.0005)  # fmt: skip


def test_a_document_is_a_drawing_of_shapes_with_y_up(tmp_path):
    doc, _ = _load(tmp_path)
    d = document_drawing(doc)
    assert (d.width, d.height) == (300, 200) and isinstance(d.width, int)
    assert [layer.name for layer in d.layers] == ["background", "strokes"]
    assert d.n_strokes == 0 and d.n_shapes == len(d.layers[1].shapes) + 1
    back = d.layers[0].shapes[0]
    np.testing.assert_allclose(back.rgb, [1.0, 0.95, 0.85], atol=0.5 / 255)  # via #rrggbb
    frame = d.layers[1].shapes[-1]
    assert frame.fill_rule == "evenodd" and len(frame.polygons) == 2
    # the frame's outer square, page y 0..40 (top), is Drawing y 160..200
    outer = frame.polygons[0]
    assert outer[:, 0].min() == 0 and outer[:, 0].max() == 40
    assert outer[:, 1].min() == 160 and outer[:, 1].max() == 200
    assert all(s.medium == "opaque" for s in d.layers[1].shapes)


def test_png_svg_and_pdf_put_the_page_the_right_way_up(tmp_path):
    doc, _ = _load(tmp_path)
    px = render_pixels(document_drawing(doc))
    red = np.array([204, 26, 26])
    assert np.abs(px[5, 5, :3].astype(int) - red).max() <= 1  # top left: the frame
    assert np.abs(px[12, 12, :3].astype(int) - [255, 242, 217]).max() <= 1  # its hole
    assert np.abs(px[195, 5, :3].astype(int) - [255, 242, 217]).max() <= 1  # bottom left
    # SVG: the page's own coordinates (y down) come back
    root = ET.fromstring(render_document(doc, "x.svg").split("\n", 1)[1])
    layers = root.findall("svg:g", NS)
    assert [g.get("{http://www.inkscape.org/namespaces/inkscape}label") for g in layers] == \
        ["background", "strokes"]  # fmt: skip
    frame = layers[1].findall("svg:path", NS)[-1]
    assert frame.get("d").startswith("M0.00,0.00 40.00,0.00 40.00,40.00 0.00,40.00Z")
    assert frame.get("fill") == "#cc1a1a" and frame.get("fill-rule") == "evenodd"
    assert render_document(doc, "x.pdf").startswith(b"%PDF")


def test_the_drawing_json_renders_the_same_picture(tmp_path, capsys):
    doc, path = _load(tmp_path)
    out = tmp_path / "drawing.json"
    assert main(["render", str(path), "-o", str(out)]) == 0
    again = Drawing.from_dict(json.loads(out.read_text()))
    assert again.to_dict() == document_drawing(doc).to_dict()
    png = tmp_path / "again.png"
    assert main(["render", str(out), "-o", str(png), "--scale", "2"]) == 0
    assert "shapes in 2 layers" in capsys.readouterr().out
    direct = render_pixels(document_drawing(doc), 2.0).astype(int)
    from PIL import Image

    back = np.asarray(Image.open(png).convert("RGB"), int)
    diff = np.abs(back - direct[..., :3])  # the polygons are rounded to 1e-4 px in JSON
    assert diff.mean() < 0.01 and diff.max() <= 8


def test_a_broken_drawing_json_gives_one_line(tmp_path, capsys):
    path = tmp_path / "drawing.json"
    path.write_text(json.dumps({"width": 10, "height": 10, "layers": [{"shapes": [{}]}]}))
    out = tmp_path / "out.png"
    assert main(["render", str(path), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("linework: error: ") and err.count("\n") == 1
    assert "drawing.json: not a drawing: missing key 'polygons'" in err
    assert not out.exists()


def _line_page():
    square = np.array([[10.0, 10.0], [50.0, 10.0], [50.0, 50.0], [10.0, 50.0]])
    zig = np.array([[60.0, 50.0], [70.0, 10.0], [80.0, 50.0]])
    return [DeformedItem([square, zig], [True, False], fill=None, stroke="#0000ff",
                         fill_rule="nonzero", stroke_width=4.0, opacity=0.5)]  # fmt: skip


def test_cosmetic_lines_stay_lines_of_constant_width():
    d = page_drawing(_line_page(), 100, 60)
    line = d.layers[0].shapes[0]
    assert line.line_width == 4.0 and line.closed == [True, False] and line.alpha == 0.5
    svg = drawing_to_svg(d)
    path = ET.fromstring(svg.split("\n", 1)[1]).find(".//svg:path", NS)
    assert path.get("fill") == "none" and path.get("stroke") == "#0000ff"
    assert path.get("stroke-width") == "4" and path.get("stroke-opacity") == "0.500"
    assert path.get("d").count("Z") == 1  # the square closes, the zig-zag does not
    px = render_pixels(d, 2.0)[..., :3].astype(int)
    # on the square's left edge (x = 10): half-transparent blue; its inside stays white
    assert np.abs(px[60, 20] - [128, 128, 255]).max() <= 2
    assert (px[60, 60] == 255).all()
    # 4 px wide: covered 1.5 px from the centre line, not 2.5 px
    assert px[60, 23].min() < 200 and (px[60, 25] == 255).all()
    # the open zig-zag has no closing segment from (80, 50) back to (60, 50)
    assert (px[100, 140] == 255).all()


def test_shapes_have_media_and_are_checked():
    sq = np.array([[10.0, 10.0], [50.0, 10.0], [50.0, 50.0], [10.0, 50.0]])
    shapes = [DrawingShape([sq], np.array([1.0, 0.0, 0.0]), medium="humid"),
              DrawingShape([sq + 20], np.array([0.0, 0.0, 1.0]), medium="humid")]  # fmt: skip
    d = Drawing(80, 80, [DrawingLayer("inks", shapes=shapes)])
    px = render_pixels(d)[..., :3].astype(int)
    assert (px[80 - 40, 40] == [0, 0, 0]).all()  # red and blue ink overlap to black
    assert 'style="mix-blend-mode:multiply"' in drawing_to_svg(d)
    assert b"/BM /Multiply" in render_pdf(d)
    for bad, message in (({"medium": "oil"}, "unknown medium 'oil'"),
                         ({"fill_rule": "odd"}, "unknown fill rule 'odd'"),
                         ({"polygons": [np.full((3, 2), np.nan)]}, "polygon 0: non-finite points"),
                         ({"rgb": np.zeros(2)}, "color must be 3 finite numbers")):  # fmt: skip
        shape = DrawingShape(**{"polygons": [sq], "rgb": np.zeros(3), **bad})
        d = Drawing(80, 80, [DrawingLayer("inks", shapes=[shape])])
        for render in (render_png, drawing_to_svg, render_pdf):
            with pytest.raises(RenderError, match=rf"layer 'inks', shape 0: {message}"):
                render(d)


def test_shapes_come_under_strokes_and_labels_over_them_in_a_layer():
    sq = np.array([[0.0, 0.0], [80.0, 0.0], [80.0, 60.0], [0.0, 60.0]])
    d = drawing([stroke([[10, 30], [70, 30]], 10, (1, 0, 0))])
    d.layers[0].shapes.append(DrawingShape([sq], np.array([0.0, 0.0, 1.0])))
    d.layers[0].labels.append(DrawingLabel(5, 5, "a < b", 8))
    px = render_pixels(d)[..., :3].astype(int)
    assert (px[30, 40] == [255, 0, 0]).all() and (px[5, 40] == [0, 0, 255]).all()
    assert np.abs(px[50:56, 5:30] - [0, 0, 255]).max(axis=2).max() > 100  # text drawn there
    svg = drawing_to_svg(d)
    layer = ET.fromstring(svg.split("\n", 1)[1]).find("svg:g", NS)
    assert [c.tag.split("}")[1] for c in layer] == ["path", "path", "text"]
    assert layer.find("svg:text", NS).text == "a < b"
    back = Drawing.from_dict(json.loads(d.to_json()))
    assert back.to_dict() == d.to_dict() and back.layers[0].labels[0].text == "a < b"
    assert "shapes" not in drawing([stroke([[1, 1], [2, 2]])]).to_dict()["layers"][0]


def test_empty_page_and_empty_shapes_draw_nothing():
    d = page_drawing([DeformedItem([np.zeros((0, 2))], [True], fill="#000000", stroke=None,
                                   fill_rule="nonzero", stroke_width=0.0, opacity=1.0)],
                     40, 30)  # fmt: skip
    assert d.n_shapes == 0
    assert (render_pixels(d) == 255).all()
    assert "<path" not in drawing_to_svg(d)
    unpainted = DeformedItem([np.ones((3, 2))], [True], fill="none", stroke=None,
                             fill_rule="nonzero", stroke_width=0.0, opacity=1.0)
    assert page_drawing([unpainted], 40, 30).n_shapes == 0
    with pytest.raises(RenderError, match="unreadable colour 'none'"):
        page_drawing([], 40, 30, background="none")
