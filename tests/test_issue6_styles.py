"""The issue-6 skeletal style modules run on a small scene and draw skeletal marks."""

from pathlib import Path

import pytest
import trimesh

from conftest import inline, make_scene
from linework.marks.drawing import drawing_from_layers
from linework.marks.raster import render_png
from linework.style.runner import run_style_modules
from linework.viewmap.build import build_viewmap

STYLES = Path(__file__).resolve().parent.parent / "styles"
MODULES = sorted(STYLES.glob("issue6_*.py"))
WIDTH, HEIGHT = 240, 180


@pytest.fixture(scope="module")
def small_viewmap():
    box = trimesh.creation.box(extents=(1.6, 1.2, 0.6))
    ball = trimesh.creation.icosphere(subdivisions=3, radius=0.5)
    ball.apply_translation((0.2, -0.1, 0.8))
    scene = make_scene(
        [inline(box, "box"), inline(ball, "ball")],
        eye=(3.1, -4.3, 2.7),
        target=(0, 0, 0.2),
        width=WIDTH,
        height=HEIGHT,
    )
    return build_viewmap(scene)


def test_the_issue6_modules_exist():
    names = {p.name for p in MODULES}
    assert {
        "issue6_japanese_brush.py",
        "issue6_pencil_construction.py",
        "issue6_technical_hidden.py",
        "issue6_technical_silhouettes.py",
    } <= names


@pytest.mark.parametrize("module", MODULES, ids=lambda p: p.stem)
def test_module_draws_skeletal_strokes(small_viewmap, module):
    layers, _ = run_style_modules(small_viewmap, [str(module)])
    drawing = drawing_from_layers(WIDTH, HEIGHT, layers)
    strokes = [s for layer in drawing.layers for s in layer.strokes]
    assert strokes, f"{module.name} drew no strokes"
    for s in strokes:
        assert isinstance(s.mark, dict) and s.mark["type"] == "skeletal"


def test_technical_pair_renders_to_png(small_viewmap):
    paths = [str(STYLES / "issue6_technical_hidden.py"),
             str(STYLES / "issue6_technical_silhouettes.py")]  # fmt: skip
    layers, _ = run_style_modules(small_viewmap, paths)
    png = render_png(drawing_from_layers(WIDTH, HEIGHT, layers))
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 100
