"""Higher-order strokes (§5.3): deferred application, flattened definition, the library."""

import json

import numpy as np
import pytest

from linework.cli import main as cli_main
from linework.errors import DocumentError
from linework.skeletal import Path, SkeletalMap, StrokeDefinition, apply_stroke, parse_path
from linework.skeletal.anchoring import Anchoring, AnchorPart
from linework.skeletal.context import DrawingContext
from linework.skeletal.definition import PictureItem, _subpaths_from_d
from linework.skeletal.document import document_from_dict, document_shapes
from linework.skeletal.substroke import SubStroke

L, T = 100.0, 40.0


def _item(d, **kw):
    return PictureItem(_subpaths_from_d(d), **kw)


def _brush():
    # a lens: pointed ends, curved edges (cubics), so a deformation shows
    d = "M0,0 C30,-6 70,-6 100,0 C70,6 30,6 0,0 Z"
    return StrokeDefinition([_item(d, fill="#222222")], 100.0, 8.0, name="brush")


def _square_with_brushes(mode="deferred"):
    """Fig 9's definition: a square and brush strokes around it."""
    square = _item("M30,-10 L70,-10 L70,10 L30,10 Z", fill="#3366aa")
    subs = [
        SubStroke.from_d("brush", "M5,-15 C30,-19 70,-19 95,-15", 6.0),
        SubStroke.from_d("brush", "M5,15 C30,19 70,19 95,15", 6.0, reverse=True),
        SubStroke.from_d("brush", "M10,-8 L25,8", 4.0, shear=0.3),
        SubStroke.from_d("brush", "M75,8 L90,-8", 4.0, joint="round"),
    ]
    return StrokeDefinition([square], L, T, name="fig9", substrokes=subs, mode=mode)


def _ring(pl, closed):
    return np.vstack([pl, pl[:1]]) if closed else pl


def _hausdorff(p, q, step=0.01):
    """Symmetric distance between two polylines (densified: exact to ``step``/2)."""
    from scipy.spatial import cKDTree

    dp, dq = _densify(p, step), _densify(q, step)
    d1 = cKDTree(dq).query(dp)[0].max()
    d2 = cKDTree(dp).query(dq)[0].max()
    return max(d1, d2) + 0.5 * step


def _densify(pl, step):
    out = [pl[:1]]
    for a, b in zip(pl[:-1], pl[1:], strict=True):
        n = max(1, int(np.ceil(np.linalg.norm(b - a) / step)))
        t = np.linspace(0, 1, n + 1)[1:, None]
        out.append(a + t * (b - a))
    return np.vstack(out)


CURVE = "M20,300 C120,60 320,60 420,300"


def test_flattened_equals_the_explicit_composition_of_maps():
    lib = {"brush": _brush()}
    d = _square_with_brushes("flattened")
    width, tol = 70.0, 0.05
    path = parse_path(CURVE)
    got = apply_stroke(d, path, width=width, tolerance=tol, library=lib)
    # explicit: each sub-stroke applied in definition coordinates, its output then mapped
    # point by point through the main map (densely, so the reference is the exact image)
    smap = SkeletalMap(path, width=width, extent=d.extent())
    worst = 0.0
    k = 1
    for sub in d.substrokes:
        sub_path = Path.from_pieces([("line", c[0], c[3]) if line else ("cubic", *c)
                                     for c, line in zip(sub.ctrl, sub.is_line, strict=True)])
        ref = apply_stroke(lib["brush"], sub_path, width=sub.width, shear=sub.shear,
                           reverse=sub.reverse, joint=sub.joint, tolerance=1e-4)
        for it in ref:
            for pl, closed in zip(it.polylines, it.closed, strict=True):
                dense = _densify(_ring(pl, closed), 0.02)
                mapped = smap.map_uv(dense[:, 0] / L, dense[:, 1] / T)
                mine = got[k].polylines[0]
                worst = max(worst, _hausdorff(_ring(mine, True), mapped))
            k += 1
    assert k == len(got)
    print(f"flattened vs explicit composition: {worst:.4g} (tolerance {tol})")
    assert worst <= tol, worst


def test_deferred_equals_flattened_on_the_reference_path_and_differs_where_it_bends():
    lib = {"brush": _brush()}
    tol = 0.05

    def run(mode, path, width):
        return apply_stroke(_square_with_brushes(mode), path, width=width, tolerance=tol,
                            library=lib)

    straight = Path.polyline([(0.0, 0.0), (L, 0.0)])
    a, b = run("deferred", straight, T), run("flattened", straight, T)
    assert len(a) == len(b) == 5
    for x, y in zip(a[1:], b[1:], strict=True):
        h = _hausdorff(_ring(x.polylines[0], True), _ring(y.polylines[0], True))
        assert h <= 2 * tol
    bent = parse_path(CURVE)
    a, b = run("deferred", bent, 70.0), run("flattened", bent, 70.0)
    gaps = [_hausdorff(_ring(x.polylines[0], True), _ring(y.polylines[0], True))
            for x, y in zip(a[1:], b[1:], strict=True)]
    assert max(gaps) > 20 * tol  # deferred brushes keep their own shape on the bend
    # the square (a plain item) is the same either way
    assert _hausdorff(_ring(a[0].polylines[0], True), _ring(b[0].polylines[0], True)) <= tol


def test_deferred_widths_scale_with_the_main_stroke_width():
    band = StrokeDefinition([_item("M0,-5 L100,-5 L100,5 L0,5 Z")], 100.0, 10.0, name="band")
    main = StrokeDefinition([], L, T, substrokes=[SubStroke.from_d("band", "M0,0 L100,0", 4.0)])
    out = apply_stroke(main, Path.polyline([(0, 0), (300, 0)]), width=[[0, 20.0], [1, 60.0]],
                       library={"band": band})
    pl = out[0].polylines[0]
    for x in (30.0, 150.0, 270.0):
        near = pl[np.abs(pl[:, 0] - x) < 1.5]
        w_main = 20.0 + 40.0 * x / 300.0
        assert np.ptp(near[:, 1]) == pytest.approx(4.0 * w_main / T, abs=0.15)


def test_an_anchored_sub_stroke_keeps_its_aspect_whatever_the_main_length():
    """Two independent controls: the main stroke's length does not change the sub-stroke's
    aspect factor when the sub-stroke is anchored (Fig 16's eyes)."""
    eye = StrokeDefinition([_item("M0,0 C5,-4 15,-4 20,0 C15,4 5,4 0,0 Z")], 20.0, 10.0,
                           name="eye")
    face = StrokeDefinition(
        [_item("M0,-20 L100,-20 L100,20 L0,20 Z", fill="#eeeeee")], L, T, name="face",
        substrokes=[SubStroke.from_d("eye", "M60,-5 L80,-5", 10.0, id="e")],
        anchoring=Anchoring([AnchorPart((70.0, -5.0), substrokes=("e",))]))
    shapes = []
    for length in (50.0, 100.0, 300.0):
        out = apply_stroke(face, Path.polyline([(0, 0), (length, 0)]), width=T,
                           library={"eye": eye})
        e = out[1].polylines[0]
        shapes.append(np.ptp(e, axis=0))
        # the eye is centred where its anchor origin goes: 70/100 of the way along
        assert e[:, 0].mean() == pytest.approx(0.7 * length, abs=0.5)
    assert np.allclose(shapes, shapes[0], atol=1e-9)


def test_an_edited_definition_changes_every_application_at_the_next_render():
    lib = {"brush": _brush(), "fig9": _square_with_brushes()}
    ctx = DrawingContext(500, 400, lib)

    def render():
        ctx.setstroke("fig9")
        for y in (100, 250):
            ctx.newpath()
            ctx.moveto(20, y)
            ctx.curveto(150, y - 80, 300, y + 80, 450, y)
            ctx.stroke()
        return ctx.showpage()

    first = render()
    lib["brush"] = StrokeDefinition([_item("M0,-4 L100,-4 L100,4 L0,4 Z", fill="#aa0000")],
                                    100.0, 8.0, name="brush")
    second = render()
    assert len(first) == len(second) == 10
    for k in (0, 5):  # the squares did not change
        assert np.array_equal(first[k].polylines[0], second[k].polylines[0])
    for k in (1, 2, 3, 4, 6, 7, 8, 9):  # every brush of both strokes did
        assert second[k].fill == "#aa0000" and first[k].fill == "#222222"
    # editing in place works as well: the library holds the definition, not a copy
    lib["brush"].items[0].fill = "#00aa00"
    assert all(render()[k].fill == "#00aa00" for k in (1, 6))


def _doc(definitions, strokes):
    return {"width": 500, "height": 400, "definitions": definitions, "strokes": strokes}


def _higher_order_doc(mode="deferred", sub_name="brush"):
    return _doc(
        {"brush": {"length": 100, "thickness": 8,
                   "items": [{"d": "M0,0 C30,-6 70,-6 100,0 C70,6 30,6 0,0 Z",
                              "fill": "#222222"}]},
         "fig9": {"length": 100, "thickness": 40, "mode": mode,
                  "items": [{"d": "M30,-10 L70,-10 L70,10 L30,10 Z", "fill": "#3366aa"}],
                  "substrokes": [{"definition": sub_name, "d": "M5,-15 L95,-15", "width": 6},
                                 {"definition": sub_name, "d": "M5,15 L95,15", "width": 6,
                                  "shear": 20, "joint": "round"}]}},
        [{"definition": "fig9", "path": CURVE, "width": 70}])


@pytest.mark.parametrize("mode", ["deferred", "flattened"])
def test_documents_define_higher_order_definitions(tmp_path, capsys, mode):
    doc = _higher_order_doc(mode)
    shapes = document_shapes(document_from_dict(doc))
    assert len(shapes) == 3 and shapes[0].fill == "#3366aa"
    f = tmp_path / "doc.json"
    f.write_text(json.dumps(doc))
    out = tmp_path / "out.svg"
    assert cli_main(["render", str(f), "-o", str(out)]) == 0
    assert out.read_text().count("<path") == 3
    # a saved higher-order definition round-trips
    loaded = document_from_dict(doc).definitions["fig9"]
    again = StrokeDefinition.from_json(json.loads(json.dumps(loaded.to_json())))
    assert again.to_json() == loaded.to_json() and again.to_json()["version"] == 2


@pytest.mark.parametrize(("doc", "message"), [
    (_higher_order_doc(sub_name="quill"),
     "definitions.fig9.substrokes[0].definition: the document holds no definition 'quill'"),
    (_doc({"a": {"length": 10, "thickness": 2, "items": [],
                 "substrokes": [{"definition": "b", "d": "M0,0 L10,0", "width": 1}]},
           "b": {"length": 10, "thickness": 2, "items": [],
                 "substrokes": [{"definition": "a", "d": "M0,0 L10,0", "width": 1}]}},
          [{"definition": "a", "path": "M0,0 L100,0"}]),
     "definitions apply each other in a loop (a -> b -> a)"),
    (_doc({"a": {"length": 10, "thickness": 2, "items": [],
                 "substrokes": [{"definition": "rope", "d": "M0,0 L10,0"}]}},
          [{"definition": "a", "path": "M0,0 L100,0"}]),
     "substrokes[0]: missing key 'width'"),
    (_doc({"a": {"length": 10, "thickness": 2, "items": [], "mode": "folded"}},
          [{"definition": "a", "path": "M0,0 L100,0"}]),
     "mode must be deferred or flattened"),
])
def test_bad_higher_order_documents_are_one_line_and_exit_2(tmp_path, capsys, doc, message):
    f = tmp_path / "doc.json"
    f.write_text(json.dumps(doc))
    out = tmp_path / "out.svg"
    code = cli_main(["render", str(f), "-o", str(out)])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and message in err and "doc.json" in err
    assert not out.exists()


def test_sub_stroke_names_resolve_in_the_library_then_built_in():
    main = StrokeDefinition([], L, T, substrokes=[SubStroke.from_d("leaf", "M0,0 L100,0", 10)])
    out = apply_stroke(main, "M0,0 L200,0", width=T)
    assert len(out) == 3  # the starter leaf's three items
    gone = StrokeDefinition([], L, T, substrokes=[SubStroke.from_d("quill", "M0,0 L9,0", 1)])
    with pytest.raises(DocumentError, match="no definition 'quill' in the library") as exc:
        apply_stroke(gone, "M0,0 L200,0", library={"x": main})
    assert "\n" not in str(exc.value)
    a = StrokeDefinition([], L, T, name="a",
                         substrokes=[SubStroke.from_d("b", "M0,0 L100,0", 10)])
    b = StrokeDefinition([], L, T, name="b",
                         substrokes=[SubStroke.from_d("a", "M0,0 L100,0", 10)])
    with pytest.raises(DocumentError, match="in a loop"):
        apply_stroke(a, "M0,0 L200,0", library={"a": a, "b": b})


def test_svg_sub_strokes():
    svg = """<svg xmlns="http://www.w3.org/2000/svg">
      <path id="backbone" d="M0,0 L100,0" data-thickness="40"/>
      <path d="M30,-10 L70,-10 L70,10 L30,10 Z" fill="#3366aa"/>
      <path id="top" d="M5,-15 L95,-15" data-substroke="brush" data-width="6"
            data-shear="10" fill="none"/></svg>"""
    d = StrokeDefinition.from_svg(svg)
    sub, = d.substrokes
    assert sub.definition == "brush" and sub.width == 6.0 and sub.id == "top"
    assert sub.shear == pytest.approx(np.radians(10))
    assert len(apply_stroke(d, CURVE, width=70, library={"brush": _brush()})) == 2
