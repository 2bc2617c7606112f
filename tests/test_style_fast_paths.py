"""Fast paths of built-in operators, predicates and shaders against the slow general path.

A style module written with user-defined classes (which linework cannot look inside) takes the
general, one-element-at-a-time path; the same module with the built-ins takes the vectorised
one. Both must draw the same strokes.
"""

import numpy as np
import pytest
import trimesh

from conftest import inline, make_scene
from linework.style.runner import run_style_modules
from linework.viewmap.build import build_viewmap


@pytest.fixture(scope="module")
def torus_vm():
    t = trimesh.creation.torus(1.0, 0.35, major_sections=64, minor_sections=32)
    return build_viewmap(make_scene([inline(t, "torus")], eye=(2.5, -3.5, 3.0), smooth=True))


def run(vm, source, tmp_path, name):
    path = tmp_path / f"{name}.py"
    path.write_text(source)
    layers, _ = run_style_modules(vm, [str(path)])
    return [s for layer in layers for s in layer.strokes]


def same_strokes(a, b):
    assert len(a) == len(b) > 0
    for s, t in zip(a, b, strict=True):
        assert np.array_equal(s.points, t.points)
        assert np.array_equal(s.visible_array, t.visible_array)
        assert np.array_equal(s.color_array, t.color_array)


HEAD = """
import math
from freestyle.chainingiterators import ChainSilhouetteIterator
from freestyle.functions import Curvature2DAngleF0D, GetZF1D, MaterialF0D
from freestyle.predicates import (NotUP1D, QuantitativeInvisibilityUP1D, TrueUP1D,
                                  pyHigherLengthUP1D, pyParameterUP0D, pyZBP1D)
from freestyle.shaders import pyHLRShader, pyMaterialColorShader, SamplingShader
from freestyle.types import (BinaryPredicate1D, Operators, UnaryFunction0DDouble,
                             UnaryPredicate0D)

class UserAngle(UnaryFunction0DDouble):
    def __init__(self):
        UnaryFunction0DDouble.__init__(self)
        self.f = Curvature2DAngleF0D()
    def __call__(self, it):
        return math.pi - self.f(it)

class UserParameter(UnaryPredicate0D):
    def __init__(self, lo, hi):
        UnaryPredicate0D.__init__(self)
        self.p = pyParameterUP0D(lo, hi)
    def __call__(self, it):
        return self.p(it)

class UserZ(BinaryPredicate1D):
    def __init__(self):
        BinaryPredicate1D.__init__(self)
        self.f = GetZF1D()
    def __call__(self, a, b):
        return self.f(a) > self.f(b)
"""

SPLIT = HEAD + """
Operators.select(QuantitativeInvisibilityUP1D(0))
Operators.bidirectional_chain(ChainSilhouetteIterator(), NotUP1D(QuantitativeInvisibilityUP1D(0)))
Operators.recursive_split(@FUNC@, @PRED@, pyHigherLengthUP1D(40), 2)
Operators.sort(@SORT@)
Operators.create(TrueUP1D(), [SamplingShader(3)])
"""


def test_recursive_split_and_sort_fast_paths_equal_the_general_path(torus_vm, tmp_path):
    from linework.freestyle.functions import Curvature2DAngleF0D, pyInverseCurvature2DAngleF0D

    assert pyInverseCurvature2DAngleF0D is not None and Curvature2DAngleF0D is not None
    fast = run(torus_vm, SPLIT.replace("@FUNC@", "pyInverseCurvature2DAngleF0D()")
               .replace("@PRED@", "pyParameterUP0D(0.2, 0.8)").replace("@SORT@", "pyZBP1D()")
               .replace("Curvature2DAngleF0D, ", "Curvature2DAngleF0D, "
                        "pyInverseCurvature2DAngleF0D, "), tmp_path, "fast")  # fmt: skip
    slow = run(torus_vm, SPLIT.replace("@FUNC@", "UserAngle()")
               .replace("@PRED@", "UserParameter(0.2, 0.8)").replace("@SORT@", "UserZ()"),
               tmp_path, "slow")  # fmt: skip
    assert len(fast) > 6  # the torus's lines were split
    same_strokes(fast, slow)


SHADE = HEAD + """
import numpy as np
from freestyle.types import StrokeShader, Nature
from freestyle.types import Interface0DIterator

class UserMaterial(StrokeShader):
    def shade(self, stroke):
        f = MaterialF0D()
        it = Interface0DIterator(stroke)
        rgb = np.array([np.asarray(f(it).diffuse)[:3] for _ in it])
        stroke.color_array[:] = pyMaterialColorShader(50)._adjust(rgb)

class UserHLR(StrokeShader):
    def shade(self, stroke):
        if len(stroke) < 4:
            return
        vs = list(stroke)
        visible = None
        for k in range(len(vs) - 1):
            if visible is None or int(vs[k].nature) & int(Nature.VIEW_VERTEX):
                fe = vs[k].get_fedge(vs[k + 1])
                if fe is not None:
                    visible = fe.viewedge.qi == 0
            if visible is not None:
                stroke.visible_array[k] = visible

Operators.select(TrueUP1D())
Operators.bidirectional_chain(ChainSilhouetteIterator(False))
Operators.create(TrueUP1D(), [SamplingShader(4), @MATERIAL@, @HLR@])
"""


def test_material_and_hlr_shaders_equal_their_vertex_by_vertex_versions(torus_vm, tmp_path):
    fast = run(torus_vm, SHADE.replace("@MATERIAL@", "pyMaterialColorShader(50)")
               .replace("@HLR@", "pyHLRShader()"), tmp_path, "fast")  # fmt: skip
    slow = run(torus_vm, SHADE.replace("@MATERIAL@", "UserMaterial()")
               .replace("@HLR@", "UserHLR()"), tmp_path, "slow")  # fmt: skip
    assert any(not s.visible_array.all() for s in fast)  # hidden parts were found
    same_strokes(fast, slow)
