"""Starter strokes, the PostScript-like context, documents and ``linework render DOC.json``."""

import json
import math
import struct

import numpy as np
import pytest

from linework.cli import main
from linework.errors import DocumentError
from linework.skeletal import apply_stroke, parse_path
from linework.skeletal.context import DrawingContext, page_to_png, page_to_svg
from linework.skeletal.document import (
    document_from_dict,
    document_shapes,
    is_document,
    load_document,
)
from linework.skeletal.starter import STARTER_NAMES, starter_definition

CURVE = "M10,200 C100,50 250,350 400,150"


def _area(poly):
    x, y = poly[:, 0], poly[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def _run(args, capsys):
    code = main(args)
    out = capsys.readouterr()
    return code, out.out, out.err


# -- the starter library ----------------------------------------------------------------------


def test_starter_library_has_the_promised_strokes():
    assert len(STARTER_NAMES) >= 12
    for name in ("round_brush", "flat_nib", "calligraphic_pen", "wood_cut", "water_ink",
                 "taper", "rope", "arrow", "fish", "leaf", "head", "plant"):
        assert name in STARTER_NAMES
    assert starter_definition("Round brush").name == "round_brush"
    assert starter_definition("plant").meta["branches"]  # where recursion will grow
    with pytest.raises(DocumentError, match="unknown starter stroke 'quill'"):
        starter_definition("quill")


@pytest.mark.parametrize("name", STARTER_NAMES)
def test_every_starter_applies_along_a_curve_within_its_reach(name):
    d = starter_definition(name)
    # the picture stays on the backbone's span, so the stroke starts and ends with its path
    xs = np.concatenate([sp.ctrl[..., 0].ravel() for it in d.items for sp in it.subpaths]
                        + [s.ctrl[..., 0].ravel() for s in d.substrokes])
    assert xs.min() >= -1e-9 and xs.max() <= d.length + 1e-9
    width = 40.0
    items = apply_stroke(d, CURVE, width=width, tolerance=0.1)
    pts = np.vstack([pl for it in items for pl in it.polylines if len(pl)])
    assert len(pts) > 20 and np.all(np.isfinite(pts))
    assert any(abs(_area(pl)) > 1.0 for it in items if it.fill for pl in it.polylines)
    # every point lies within the picture's reach of the path (no stray geometry)
    path = parse_path(CURVE)
    samples = path.position(np.linspace(0, path.length, 4001))
    from scipy.spatial import cKDTree

    dist = cKDTree(samples).query(pts)[0]  # recursive starters have many points
    reach = width * max(d.extent()) + 0.1 + path.length / 4000
    assert dist.max() <= reach
    # and the picture covers the path from end to end (but Fig 16's eye keeps its length
    # and stays centred on a long stroke: its anchoring is meant to do that)
    ends = path.position(np.array([0.0, path.length]))
    for e in ends if name != "eye" else ():
        assert np.min(np.linalg.norm(pts - e, axis=1)) <= width


# -- the drawing context -----------------------------------------------------------------------


def test_context_strokes_a_curve_and_fills_a_square():
    ctx = DrawingContext(300, 300)
    ctx.setstroke("rope")
    ctx.setstrokewidth(20)
    ctx.newpath()
    ctx.moveto(20, 150)
    ctx.curveto(100, 20, 200, 280, 280, 150)
    ctx.stroke()
    ctx.setrgbcolor(1, 0, 0)
    ctx.newpath()
    ctx.moveto(50, 50)
    ctx.lineto(80, 50)
    ctx.lineto(80, 80)
    ctx.lineto(50, 80)
    ctx.closepath()
    ctx.fill()
    page = ctx.showpage()
    assert len(page) == 3  # the rope's two items, then the square
    square = page[-1]
    assert square.fill == "#ff0000" and len(square.polylines) == 1
    assert len(square.polylines[0]) == 4
    assert abs(_area(square.polylines[0])) == pytest.approx(30.0 ** 2, abs=1e-9)
    # the current colour overrides the picture's colours, the definition stays as it was
    assert {it.fill for it in page[:2]} == {"#5a3b1e", "#c99a5b"}
    assert ctx.showpage() == []


def test_fill_of_a_circle_and_stroke_and_fill_consume_the_path():
    ctx = DrawingContext(200, 200)
    ctx.newpath()
    ctx.arc(100, 100, 50, 0, 360)
    ctx.closepath()
    ctx.gsave()
    ctx.fill()
    ctx.grestore()  # the path survives the fill inside gsave ... grestore
    ctx.setstroke("ribbon")
    ctx.setstrokewidth(10)
    ctx.stroke()
    with pytest.raises(DocumentError, match="current path is empty"):
        ctx.fill()
    page = ctx.showpage()
    circle = page[0].polylines[0]
    assert abs(_area(circle)) == pytest.approx(math.pi * 50**2, rel=2e-3)
    assert len(page) > 1  # the ribbon went round the circle


def test_context_errors():
    ctx = DrawingContext()
    with pytest.raises(DocumentError, match="no current point"):
        ctx.lineto(1, 2)
    ctx.moveto(0, 0)
    ctx.lineto(10, 0)
    with pytest.raises(DocumentError, match="setstroke first"):
        ctx.stroke()
    with pytest.raises(DocumentError, match="unknown joint"):
        ctx.setlinejoin("square")
    with pytest.raises(DocumentError, match="between -90 and 90"):
        ctx.setshear(90)
    with pytest.raises(DocumentError, match="grestore"):
        ctx.grestore()


def test_page_writers():
    ctx = DrawingContext(120, 80)
    ctx.setstroke("arrow")
    ctx.newpath()
    ctx.moveto(10, 40)
    ctx.lineto(110, 40)
    ctx.stroke()
    page = ctx.showpage()
    svg = page_to_svg(page, 120, 80)
    assert "<svg" in svg[:200] and 'fill="#202020"' in svg
    png = page_to_png(page, 120, 80, scale=2)
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    assert struct.unpack(">II", png[16:24]) == (240, 160)


# -- documents ----------------------------------------------------------------------------------


def _doc(**over):
    doc = {
        "width": 300,
        "height": 200,
        "definitions": {"rope": {"starter": "rope"}, "fish": {"starter": "fish"}},
        "strokes": [
            {"path": "M20,20 L280,20 L280,180 L20,180 Z", "fill": True,
             "color": [0.9, 0.95, 1.0]},
            {"definition": "rope", "path": "M20,100 C100,20 200,180 280,100", "width": 18},
            {"definition": "fish", "path": "M40,160 C120,130 200,190 260,150",
             "width": [[0, 30], [1, 40]], "shear": 10, "color": [0.1, 0.3, 0.8]},
        ],
    }
    doc.update(over)
    return doc


def _write(tmp_path, doc, name="doc.json"):
    p = tmp_path / name
    p.write_text(json.dumps(doc))
    return p


def test_document_shapes_and_definition_sources(tmp_path):
    starter_definition("arrow").save(tmp_path / "arrow.json")
    inline = starter_definition("taper").to_json()
    del inline["format"]
    doc = _doc(definitions={"rope": {"starter": "rope"}, "fish": {"starter": "fish"},
                            "arrow": {"file": "arrow.json"}, "taper": inline})
    doc["strokes"] += [{"definition": "arrow", "path": "M20,60 L150,60"},
                       {"definition": "taper", "path": "M160,60 L280,60", "reverse": True}]
    loaded = load_document(_write(tmp_path, doc))
    assert set(loaded.definitions) == {"rope", "fish", "arrow", "taper"}
    shapes = document_shapes(loaded)
    assert shapes[0].fill == "#e6f2ff"  # the fill comes first, under the strokes
    assert abs(_area(shapes[0].polylines[0])) == pytest.approx(260 * 160)
    assert any(s.fill == "#1a4dcc" for s in shapes)  # the fish took the stroke's colour


def test_is_document_tells_documents_from_scenes(tmp_path):
    assert is_document(_write(tmp_path, _doc()))
    assert not is_document(_write(tmp_path, {"objects": []}, "scene.json"))
    assert not is_document(tmp_path / "missing.json")
    assert not is_document(None)


@pytest.mark.parametrize("suffix", [".svg", ".png", ".pdf"])
def test_cli_renders_a_document(tmp_path, capsys, suffix):
    out = tmp_path / f"out{suffix}"
    code, text, err = _run(["render", str(_write(tmp_path, _doc())), "-o", str(out)], capsys)
    assert code == 0, err
    assert "3 strokes" in text
    data = out.read_bytes()
    if suffix == ".svg":
        assert b"<svg" in data[:200] and data.count(b"<path") >= 4
    elif suffix == ".png":
        assert data[:8] == b"\x89PNG\r\n\x1a\n"
        assert struct.unpack(">II", data[16:24]) == (300, 200)
    else:
        assert data.startswith(b"%PDF")


def _bad_strokes(stroke):
    return _doc(strokes=[stroke])


BAD = [
    (_bad_strokes({"definition": "brush", "path": "M0,0 L10,10"}),
     "strokes[0].definition: the document holds no definition 'brush'"),
    (_bad_strokes({"definition": "rope", "path": "M10,10 Lfoo"}),
     "strokes[0].path: malformed path data"),
    (_bad_strokes({"definition": "rope", "path": "L10,10 20,20"}),
     "strokes[0].path: malformed path data"),
    (_bad_strokes({"definition": "rope", "path": "M10,10 L10,10"}),
     "strokes[0].path: zero-length path"),
    (_bad_strokes({"definition": "rope", "path": "M10,10 L20,10", "colour": [1, 0, 0]}),
     "strokes[0]: unknown key 'colour'"),
    (_bad_strokes({"definition": "rope", "path": "M10,10 L20,10", "width": -3}),
     "strokes[0].width must be positive"),
    (_bad_strokes({"definition": "rope", "path": "M10,10 L20,10", "color": [1, 2, 0]}),
     "strokes[0].color must be [r, g, b]"),
    (_bad_strokes({"definition": "rope", "path": "M10,10 L20,10", "joint": "square"}),
     "strokes[0].joint must be mitre, bevel or round"),
    (_doc(layers=[]), "unknown key 'layers'"),
    (_doc(definitions={"rope": {"starter": "quill"}}),
     "definitions.rope: unknown starter stroke 'quill'"),
    (_doc(definitions={"rope": {"file": "nowhere.json"}}), "definitions.rope: "),
    (_doc(definitions={"rope": {"starter": "rope", "extra": 1}}),
     "definitions.rope: unknown key 'extra'"),
    (_doc(width=0), "width must be positive"),
]


@pytest.mark.parametrize(("doc", "message"), BAD)
def test_cli_bad_documents_give_one_line_and_no_file(tmp_path, capsys, doc, message):
    out = tmp_path / "out.svg"
    code, _, err = _run(["render", str(_write(tmp_path, doc)), "-o", str(out)], capsys)
    assert code == 2
    assert err.startswith("linework: error: ") and err.count("\n") == 1
    assert message in err
    assert "doc.json" in err  # the line names the file
    assert not out.exists()


def test_bad_output_format_for_a_document(tmp_path, capsys):
    out = tmp_path / "out.txt"
    code, _, err = _run(["render", str(_write(tmp_path, _doc())), "-o", str(out)], capsys)
    assert code == 2 and "unknown output format (expected .svg" in err
    assert not out.exists()


def test_document_from_dict_errors_name_the_place():
    with pytest.raises(DocumentError, match="missing key 'strokes'"):
        document_from_dict({"width": 1, "height": 1, "definitions": {}})
    with pytest.raises(DocumentError, match=r"strokes\[0\]: missing key 'path'"):
        document_from_dict(_doc(strokes=[{"definition": "rope"}]))
    with pytest.raises(DocumentError, match=r"strokes\[1\]\.width\[0\]"):
        document_from_dict(_doc(strokes=[{"definition": "rope", "path": "M0,0 L1,1"},
                                         {"definition": "rope", "path": "M0,0 L1,1",
                                          "width": [[2, 3]]}]))


def test_gallery_example_writes_both_figures(tmp_path):
    import importlib.util
    from pathlib import Path

    script = Path(__file__).resolve().parents[1] / "examples" / "skeletal_gallery.py"
    spec = importlib.util.spec_from_file_location("skeletal_gallery", script)
    gallery = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(gallery)
    gallery.main([str(tmp_path)])
    for name in ("fig4_assortment", "fig5_joints"):
        assert (tmp_path / f"{name}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert "<svg" in (tmp_path / f"{name}.svg").read_text()[:200]


def test_a_stroke_path_with_several_sub_paths_strokes_each_and_fills_all(tmp_path):
    doc = _doc(strokes=[
        {"path": "M0,0 L40,0 L40,40 L0,40 Z M10,10 L30,10 L30,30 L10,30 Z", "fill": True,
         "fill_rule": "evenodd"},
        {"definition": "rope", "path": "M10,100 L100,100 M10,150 L100,150", "width": 10},
    ])
    shapes = document_shapes(load_document(_write(tmp_path, doc)))
    frame = shapes[0]
    assert len(frame.polylines) == 2 and frame.fill_rule == "evenodd"
    assert sum(abs(_area(p)) for p in frame.polylines) == pytest.approx(1600 + 400)
    assert len(shapes) == 1 + 2 * 2  # the rope's two items along each of the two sub-paths
    with pytest.raises(DocumentError, match=r"strokes\[0\]\.path: zero-length path"):
        document_from_dict(_doc(strokes=[{"definition": "rope",
                                          "path": "M0,0 L10,0 M5,5 L5,5"}]))
