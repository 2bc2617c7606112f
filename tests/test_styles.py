"""linework's own style modules (styles/figNN_*.py): each draws, Fig. 9's density omits
bars, the docstrings' render commands are the ones examples/render_figures.sh runs; and the
operator behaviours those modules rely on (splits of split chains, sequential split's first
piece, the FEdge of resampled stroke vertices)."""

import ast
import importlib.util
import re
import shlex
from pathlib import Path

import numpy as np
import pytest
import trimesh

from conftest import inline, make_scene
from linework.scene.load import load_scene
from linework.style.runner import run_style_modules
from linework.viewmap.build import build_viewmap

ROOT = Path(__file__).resolve().parents[1]
STYLES = sorted((ROOT / "styles").glob("fig*.py"))


@pytest.fixture(scope="module")
def example_scenes(tmp_path_factory):
    """The example scenes of examples/make_scenes.py, written once for this file."""
    spec = importlib.util.spec_from_file_location("make_scenes", ROOT / "examples/make_scenes.py")
    make_scenes = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(make_scenes)
    out = tmp_path_factory.mktemp("scenes")
    make_scenes.main(["make_scenes.py", str(out)])
    return out


@pytest.fixture(scope="module")
def viewmaps(example_scenes):
    """View maps the modules run on: the engine small, the bars at full size (Fig. 9's
    density is in pixels), a torus with suggestive contours (Fig. 14's module 5)."""
    return {
        "engine": build_viewmap(
            load_scene(example_scenes / "engine.json", {"width": 400, "height": 300})
        ),
        "bars": build_viewmap(load_scene(example_scenes / "bars.json")),
        "suggestive": build_viewmap(
            load_scene(
                example_scenes / "torus.json", {"width": 400, "height": 300, "suggestive": True}
            )
        ),
    }


def _scene_for(path):
    name = path.name
    if name.startswith("fig09"):
        return "bars"
    if name.startswith("fig14_5"):
        return "suggestive"
    return "engine"


def test_there_is_a_module_for_every_figure_of_the_issue():
    figures = {p.name[:5] for p in STYLES}
    want = {"fig01", "fig04", "fig07", "fig08", "fig09", "fig10", "fig11", "fig12", "fig13"}
    assert want | {"fig14"} <= figures
    assert len([p for p in STYLES if p.name.startswith("fig01")]) == 5
    assert len([p for p in STYLES if p.name.startswith("fig14")]) == 8


@pytest.mark.parametrize("path", STYLES, ids=[p.stem for p in STYLES])
def test_each_module_draws_strokes(path, viewmaps):
    layers, _ = run_style_modules(viewmaps[_scene_for(path)], [str(path)])
    assert len(layers) == 1
    strokes = layers[0].strokes
    assert len(strokes) >= 1, path.name
    for s in strokes:
        assert np.all(np.isfinite(s.points)) and np.all(np.isfinite(s.thickness_array))


def test_fig09_density_omits_about_half_the_bars(viewmaps):
    vm = viewmaps["bars"]
    torus, grid = (
        STYLES_BY_NAME["fig09_1_torus_behind"],
        STYLES_BY_NAME["fig09_2_grid_causal_density"],
    )
    layers, _ = run_style_modules(vm, [str(torus), str(grid)])
    drawn = len(layers[1].strokes)
    # 13 vertical and 9 horizontal bars, one chain each; about every other one is drawn
    assert 8 <= drawn <= 14
    # each drawn bar is one stroke: the strokes' bounding boxes are long and thin
    for s in layers[1].strokes:
        extent = np.ptp(s.points, axis=0)
        assert max(extent) > 8 * min(extent)


BARS_CHAINS = """
from freestyle.chainingiterators import pyFillOcclusionsRelativeChainingIterator
from freestyle.predicates import (AndUP1D, NotUP1D, ObjectNamesUP1D,
    QuantitativeInvisibilityUP1D, TrueUP1D, pyNatureUP1D)
from freestyle.types import Nature, Operators

outline = pyNatureUP1D(Nature.SILHOUETTE)
Operators.select(AndUP1D(AndUP1D(ObjectNamesUP1D(("grid",)), outline),
                         QuantitativeInvisibilityUP1D(0)))
Operators.bidirectional_chain(pyFillOcclusionsRelativeChainingIterator(0.3), NotUP1D(outline))
Operators.create(TrueUP1D(), [])
"""


def test_fig09_chaining_makes_one_chain_per_bar(viewmaps):
    """Fig. 9's chaining (without the density) gives each of the 22 bars one chain."""
    layers, _ = run_style_modules_from_source(viewmaps["bars"], BARS_CHAINS)
    assert len(layers[-1].strokes) == 22


def run_style_modules_from_source(vm, source, name="inline.py"):
    from linework.style.context import StyleContext
    from linework.style.runner import run_style_module

    ctx = StyleContext(vm)
    run_style_module(ctx, name, source)
    return ctx.layers, ctx


STYLES_BY_NAME = {p.stem: p for p in STYLES}


# --- the commands of the docstrings are the ones render_figures.sh runs -----------------------


def _docstring_commands(path):
    doc = ast.get_docstring(ast.parse(path.read_text()))
    text = doc.replace("\\\n", " ")
    return [" ".join(shlex.split(line)) for line in text.splitlines() if "linework render" in line]


def _script_commands():
    text = (ROOT / "examples/render_figures.sh").read_text().replace("\\\n", " ")
    out = []
    for line in text.splitlines():
        m = re.match(r"\s*render (\S+) (.*)$", line)
        if m:
            args = (
                m.group(2)
                .replace('"$SCENES', "/tmp/lw_scenes")
                .replace('"$REF', "/work/ref/scenes")
            )
            args = args.replace("$S/", "styles/").replace('"', "")
            out.append(
                " ".join(
                    ["linework", "render", *shlex.split(args), "-o", f"docs/figures/{m.group(1)}"]
                )
            )
    return out


def test_docstring_commands_are_the_script_commands():
    script = _script_commands()
    assert script, "no render lines found in examples/render_figures.sh"
    seen = set()
    for path in STYLES:
        commands = _docstring_commands(path)
        assert commands, f"{path.name}: no render command in its docstring"
        assert any(f"styles/{path.name}" in c for c in commands), f"{path.name} is not run"
        for c in commands:
            assert c in script, f"{path.name}: {c!r} is not in render_figures.sh"
            seen.add(c)
    assert seen == set(script)


# --- operator behaviours the modules rely on ---------------------------------------------------


@pytest.fixture(scope="module")
def box_vm():
    """A box in front of a larger one: straight chains with corners, hidden stretches."""
    front = trimesh.creation.box(extents=(1.0, 1.0, 1.0))
    front.apply_translation([0.0, -1.5, 0.0])
    back = trimesh.creation.box(extents=(3.0, 0.5, 2.0))
    scene = make_scene(
        [inline(front, "front"), inline(back, "back")], eye=(2.0, -7.0, 2.5), width=400, height=300
    )
    return build_viewmap(scene)


SPLIT_MODULE = """
from freestyle.chainingiterators import ChainSilhouetteIterator
from freestyle.functions import pyInverseCurvature2DAngleF0D
from freestyle.predicates import NotUP1D, QuantitativeInvisibilityUP1D, TrueUP1D, pyHigherLengthUP1D
from freestyle.types import Operators, UnaryPredicate0D

class Middle(UnaryPredicate0D):
    def __call__(self, inter):
        return 0.25 <= inter.u <= 0.75

v = QuantitativeInvisibilityUP1D(0)
Operators.select(v)
Operators.bidirectional_chain(ChainSilhouetteIterator(), NotUP1D(v))
SPLIT
Operators.create(TrueUP1D(), [])
"""
SPLIT = "Operators.recursive_split(pyInverseCurvature2DAngleF0D(), Middle(), STOP, 2)"


def test_recursive_split_of_split_chains_keeps_the_geometry(box_vm):
    """Pieces of pieces are resampled from points inside FEdges: they must stay on the line.

    The 1D predicate says when to stop (as in Blender): a chain of 30 px or less is kept, and
    a chain is cut only where neither half would be that short."""
    whole, _ = run_style_modules_from_source(box_vm, SPLIT_MODULE.replace("SPLIT", ""))
    stop = "NotUP1D(pyHigherLengthUP1D(30))"
    layers, _ = run_style_modules_from_source(
        box_vm, SPLIT_MODULE.replace("SPLIT", SPLIT.replace("STOP", stop))
    )
    chains = np.array([s.length_2d for s in whole[-1].strokes])
    lengths = np.array([s.length_2d for s in layers[-1].strokes])
    assert len(lengths) > len(chains) >= 4
    # every piece a cut made is longer than the limit; shorter ones are chains left whole
    short = np.sort(lengths[lengths <= 30.0])
    assert np.allclose(short, np.sort(chains[chains <= 30.0]))
    # the pieces partition the chains: their lengths add up to the chains' length
    assert lengths.sum() == pytest.approx(chains.sum(), rel=1e-6)
    # a stopping predicate that holds for every chain leaves them whole
    kept, _ = run_style_modules_from_source(
        box_vm, SPLIT_MODULE.replace("SPLIT", SPLIT.replace("STOP", "TrueUP1D()"))
    )
    assert sorted(s.length_2d for s in kept[-1].strokes) == pytest.approx(sorted(chains))


SEQUENTIAL_MODULE = """
from freestyle.chainingiterators import ChainSilhouetteIterator
from freestyle.predicates import FalseUP0D, NotUP1D, QuantitativeInvisibilityUP1D, TrueUP1D
from freestyle.types import Operators

v = QuantitativeInvisibilityUP1D(0)
Operators.select(v)
Operators.bidirectional_chain(ChainSilhouetteIterator(), NotUP1D(v))
SPLIT
Operators.create(TrueUP1D(), [])
"""


def test_sequential_split_always_starts_at_the_first_point(box_vm):
    """No point starts a piece and none stops one: each chain's first point still starts a
    piece, which runs to the chain's end (as Blender documents it)."""
    whole, _ = run_style_modules_from_source(box_vm, SEQUENTIAL_MODULE.replace("SPLIT", ""))
    split, _ = run_style_modules_from_source(
        box_vm,
        SEQUENTIAL_MODULE.replace(
            "SPLIT", "Operators.sequential_split(FalseUP0D(), FalseUP0D(), 2)"
        ),
    )
    a, b = whole[-1].strokes, split[-1].strokes
    assert len(a) == len(b) >= 1
    assert sorted(s.length_2d for s in a) == pytest.approx(sorted(s.length_2d for s in b))


RESAMPLE_MODULE = """
from freestyle.chainingiterators import ChainSilhouetteIterator
from freestyle.functions import QuantitativeInvisibilityF0D
from freestyle.predicates import NotUP1D, TrueUP1D, pyNatureUP1D
from freestyle.shaders import SamplingShader
from freestyle.types import Interface0DIterator, Nature, Operators, StrokeShader

class Check(StrokeShader):
    # for the vertices inside an FEdge (not at an SVertex, where two FEdges meet): alpha 1
    # when the vertex's QI is its FEdge's, 0 when not, 0.5 when it finds no FEdge
    def shade(self, stroke):
        f = QuantitativeInvisibilityF0D()
        it = Interface0DIterator(stroke.stroke_vertices_begin())
        for sv in stroke:
            fe = sv.fedge
            if not 0.0 < sv.t2d < 1.0:
                sv.attribute.alpha = 0.75
            elif fe is None:
                sv.attribute.alpha = 0.5
            else:
                sv.attribute.alpha = 1.0 if f(it) == fe.viewedge.qi else 0.0
            it.increment()

s = pyNatureUP1D(Nature.SILHOUETTE)
Operators.select(s)
# through hidden stretches: long FEdges whose visibility changes from one to the next
Operators.bidirectional_chain(ChainSilhouetteIterator(False), NotUP1D(s))
Operators.create(TrueUP1D(), [SamplingShader(2), Check()])
"""


def test_resampled_vertices_lie_on_the_fedge_of_their_segment(box_vm):
    """A vertex added inside a segment reports that segment's FEdge, and so its QI."""
    layers, _ = run_style_modules_from_source(box_vm, RESAMPLE_MODULE)
    alpha = np.concatenate([s.alpha_array for s in layers[-1].strokes])
    alpha = alpha[alpha != 0.75]
    assert len(alpha) > 100
    assert np.mean(alpha == 0.5) < 0.05  # nearly every vertex knows its FEdge
    assert not np.any(alpha == 0.0)
