"""Recursive strokes (§5.3): escape-time to a depth or a size, terminal strokes, measured
rendering, depth caps, and the bad input of a recursion that nothing stops."""

import json
import math

import numpy as np
import pytest

from linework.cli import main as cli_main
from linework.errors import DocumentError
from linework.skeletal import Path, StrokeDefinition, apply_stroke, compose
from linework.skeletal.definition import PictureItem, _subpaths_from_d
from linework.skeletal.recursion import measured_points
from linework.skeletal.starter import starter_definition
from linework.skeletal.substroke import Recursion, SubStroke

L = 100.0
T = 50.0 * math.sqrt(3.0)


def _straight(length, y=0.0):
    return Path.polyline([(0.0, y), (length, y)])


def _sierpinski(**rec):
    d = starter_definition("sierpinski")
    d.recursion = Recursion(terminal=d.recursion.terminal, **rec)
    return d


def _level_triangles(n):
    """Apexes (top vertices) of the 3^n triangles of the Sierpinski triangle's level n."""
    apex = np.array([[L / 2, -T / 2]])
    size = 1.0
    for _ in range(n):
        size /= 2
        # the three half-size copies: bottom-left, bottom-right, top (a copy's apex moves)
        apex = np.concatenate([apex * 0.5 + [0, T / 4], apex * 0.5 + [50, T / 4],
                               apex * 0.5 + [25, -T / 4]])
    return apex, size


@pytest.mark.parametrize("depth", [1, 2, 4])
def test_escape_time_to_a_depth_draws_the_level_triangles_exactly(depth):
    out = apply_stroke(_sierpinski(max_depth=depth), _straight(L), width=T)
    assert len(out) == 3 ** depth  # one terminal triangle per self at the last level
    apex, size = _level_triangles(depth)
    tops = np.array([it.polylines[0][np.argmin(it.polylines[0][:, 1])] for it in out])
    # every terminal is one of the analytic triangles, apex and size
    d = np.linalg.norm(tops[:, None] - apex[None], axis=2).min(axis=1)
    assert d.max() <= 1e-9
    sizes = np.array([np.ptp(it.polylines[0], axis=0) for it in out])
    assert np.allclose(sizes, [L * size, T * size], rtol=0, atol=1e-9)


@pytest.mark.parametrize("scale", [1.0, 2.0])
def test_escape_time_to_a_minimum_size(scale):
    # self sizes are 50, 25, 12.5 ... (x scale): below 13 x scale the terminal is drawn
    out = apply_stroke(_sierpinski(min_size=13.0 * scale), _straight(L * scale),
                       width=T * scale)
    assert len(out) == 27
    sizes = np.array([np.ptp(it.polylines[0], axis=0)[0] for it in out])
    assert np.allclose(sizes, 12.5 * scale, atol=1e-9)


def test_any_definition_is_the_terminal_stroke():
    d = _sierpinski(max_depth=2)
    d.recursion.terminal = "fish"
    out = apply_stroke(d, _straight(L), width=T)
    assert len(out) == 9 * 5 and sum(it.fill == "#e8832a" for it in out) == 9
    d.recursion.terminal = None  # the default: the rectangle (the band itself)
    out = apply_stroke(d, _straight(L), width=T)
    boxes = np.array([np.ptp(it.polylines[0], axis=0) for it in out])
    assert np.allclose(boxes, [25.0, T / 4], atol=1e-9)


def _non_contractive(**rec):
    """A definition that applies itself along its own backbone at its own width."""
    dot = PictureItem(_subpaths_from_d("M45,-5 L55,-5 L55,5 L45,5 Z"), fill="#ff0000")
    return StrokeDefinition([dot], 100.0, 20.0, name="echo",
                            substrokes=[SubStroke.from_d("self", "M0,0 L100,0", 20.0)],
                            recursion=Recursion(**rec))


def test_a_non_contractive_definition_is_stopped_by_the_depth_cap():
    out = apply_stroke(_non_contractive(max_depth=7), _straight(300.0), width=60.0)
    reds = [it for it in out if it.fill == "#ff0000"]
    assert len(reds) == 7 and len(out) == 8  # seven levels and the rectangle at the last
    for it in reds:  # the same square at every level: nothing shrinks
        assert np.allclose(np.ptp(it.polylines[0], axis=0), [30.0, 30.0], atol=1e-9)
    # with a minimum size only, the hard level cap stops it
    out = apply_stroke(_non_contractive(min_size=1.0), _straight(300.0), width=60.0)
    assert sum(it.fill == "#ff0000" for it in out) == compose.MAX_LEVELS


def test_a_recursion_that_grows_without_end_runs_out_of_its_budget(monkeypatch):
    monkeypatch.setattr(compose, "MAX_APPLICATIONS", 300)
    d = _non_contractive(min_size=1.0)
    d.substrokes.append(SubStroke.from_d("self", "M0,0 L100,0", 20.0))
    with pytest.raises(DocumentError, match="more than 300 sub-stroke applications") as exc:
        apply_stroke(d, _straight(300.0), width=60.0)
    assert "\n" not in str(exc.value)


def test_a_recursion_with_neither_a_depth_cap_nor_a_minimum_size_is_bad_input():
    d = _non_contractive()
    with pytest.raises(DocumentError, match="needs a depth cap or a minimum size") as exc:
        apply_stroke(d, _straight(300.0), width=60.0)
    assert "\n" not in str(exc.value)
    data = d.to_json()
    with pytest.raises(DocumentError, match="needs a depth cap or a minimum size"):
        StrokeDefinition.from_json(data)
    d.recursion = None
    with pytest.raises(DocumentError, match="needs a depth cap or a minimum size"):
        apply_stroke(d, _straight(300.0), width=60.0)
    with pytest.raises(DocumentError, match="cannot be flattened"):
        StrokeDefinition([], 1.0, 1.0, mode="flattened", recursion=Recursion(max_depth=2),
                         substrokes=[SubStroke.from_d("self", "M0,0 L1,0", 1.0)]
                         ).check_recursion()


def _doc(recursion):
    rec_def = {"length": 100, "thickness": 20,
               "items": [{"d": "M0,-2 L60,-2 L60,2 L0,2 Z", "fill": "#2f6b2b"}],
               "substrokes": [{"definition": "self", "d": "M60,0 L100,0", "width": 8},
                              {"definition": "self", "d": "M30,0 L60,-20", "width": 7,
                               "mirror": True}]}
    if recursion is not None:
        rec_def["recursion"] = recursion
    return {"width": 400, "height": 300, "definitions": {"twig": rec_def},
            "strokes": [{"definition": "twig", "path": "M20,250 C100,200 250,150 380,60",
                         "width": 60}]}


def test_cli_renders_recursive_documents_and_rejects_uncapped_ones(tmp_path, capsys):
    f = tmp_path / "doc.json"
    out = tmp_path / "out.svg"
    f.write_text(json.dumps(_doc({"max_depth": 4, "terminal": "leaf"})))
    assert cli_main(["render", str(f), "-o", str(out)]) == 0
    assert out.read_text().count("<path") == 1 + 2 + 4 + 8 + 16 * 3  # stems, then leaves
    out.unlink()
    f.write_text(json.dumps(_doc({"terminal": "leaf"})))
    assert cli_main(["render", str(f), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "doc.json" in err and "definitions.twig" in err
    assert "needs a depth cap or a minimum size" in err and not out.exists()
    for bad, message in (({"max_depth": 0}, "max_depth must be a whole number"),
                         ({"max_depth": 2, "rendering": "fast"}, "escape or measured"),
                         ({"min_size": -1}, "min_size must be positive"),
                         ({"max_depth": 2, "depth": 3}, "unknown key 'depth'")):
        f.write_text(json.dumps(_doc(bad)))
        assert cli_main(["render", str(f), "-o", str(out)]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and message in err


def _in_level(points, n, eps=1e-6):
    """Which points lie in one of the level-n triangles (apex, base below it on +y)."""
    apex, size = _level_triangles(n)
    h, half = T * size, L * size / 2
    rel = points[:, None, :] - apex[None]
    y = rel[..., 1]
    inside = (y >= -eps) & (y <= h + eps) & (np.abs(rel[..., 0]) <= half * y / h + eps)
    return inside.any(axis=1)


def test_measured_rendering_puts_every_point_on_the_attractor():
    d = _sierpinski(max_depth=6, rendering="measured", points=6000, seed=3)
    pts, owner = measured_points(d, _straight(L), width=T)
    assert pts.shape == (6000, 2) and np.all(owner == -1)
    assert np.all(_in_level(pts, 5))
    # it fills the attractor: every level-3 triangle gets points
    apex, size = _level_triangles(3)
    hit = np.zeros(len(apex), bool)
    for k in range(len(apex)):
        hit[k] = np.any(np.linalg.norm(pts - (apex[k] + [0, T * size / 2]), axis=1)
                        < T * size / 2)
    assert hit.all()
    # the seed fixes the picture
    again, _ = measured_points(d, _straight(L), width=T)
    assert np.array_equal(pts, again)
    d.recursion.seed = 4
    other, _ = measured_points(d, _straight(L), width=T)
    assert not np.array_equal(pts, other)
    items = apply_stroke(d, _straight(L), width=T)
    assert len(items) == 1 and len(items[0].polylines) == 6000
    assert items[0].fill == "#1b4f72"  # the terminal's colour


def test_measured_rendering_of_a_plant_uses_its_pictures_colours():
    p = starter_definition("flowering_plant")
    p.recursion = Recursion(max_depth=5, rendering="measured", points=3000, seed=1,
                            terminal="flower")  # the limit points take its first colour
    items = apply_stroke(p, "M100,400 L100,100", width=150)
    assert {it.fill for it in items} == {"#2f6b2b", "#4f9c3f"}
    assert sum(len(it.polylines) for it in items) == 3000


def test_the_flowering_plant_recurs_five_levels_with_anchored_flowers():
    p = starter_definition("flowering_plant")
    for length in (300.0, 500.0):
        out = apply_stroke(p, _straight(length), width=150.0)
        stems = [it for it in out if it.fill == "#2f6b2b" and len(it.polylines) == 1]
        blooms = [it for it in out if it.fill == "#d9487a"]
        assert len(blooms) == 2 ** 5
        assert len(stems) >= 31
        # the flowers stay round whatever the stroke's length (anchored, zeroth order)
        for b in blooms:
            w, h = np.ptp(np.vstack(b.polylines), axis=0)
            assert 0.7 < w / h < 1.4


def test_a_mirrored_sub_stroke_is_the_mirror_image():
    fish = starter_definition("fish")

    def one(mirror):
        d = StrokeDefinition([], 100.0, 40.0, substrokes=[
            SubStroke.from_d("fish", "M0,0 L100,0", 40.0, mirror=mirror)])
        return apply_stroke(d, _straight(100.0), width=40.0, library={"fish": fish})

    a, b = one(False), one(True)
    for x, y in zip(a, b, strict=True):
        for p, q in zip(x.polylines, y.polylines, strict=True):
            qa = q * [1, -1]
            d = np.linalg.norm(p[:, None] - qa[None], axis=2).min(axis=1)
            assert d.max() <= 0.2


def test_recursive_definitions_round_trip_as_json():
    for name in ("sierpinski", "flowering_plant"):
        d = starter_definition(name)
        data = json.loads(json.dumps(d.to_json()))
        e = StrokeDefinition.from_json(data)
        assert e.to_json() == d.to_json()
        d.recursion.max_depth = e.recursion.max_depth = 3
        a = apply_stroke(d, _straight(200.0), width=90.0)
        b = apply_stroke(e, _straight(200.0), width=90.0)
        assert len(a) == len(b)
        assert all(np.allclose(x.polylines[0], y.polylines[0], atol=1e-9)
                   for x, y in zip(a, b, strict=True))
