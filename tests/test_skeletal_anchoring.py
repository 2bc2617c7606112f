"""Anchoring (§4.1, §5.4): zeroth-order parts, n-th order and Catmull-Rom from instances."""

import json
import math

import numpy as np
import pytest

from linework.errors import DocumentError
from linework.skeletal import Path, StrokeDefinition, apply_stroke
from linework.skeletal.anchoring import (
    Anchoring,
    AnchorPart,
    Instance,
    SubStrokeShape,
    anchor_origins,
    catmull_rom,
    eval_polynomial,
    polynomial_coefficients,
    read_shear_width,
    shear_width_point,
)
from linework.skeletal.definition import PictureItem, SubPath, _subpaths_from_d
from linework.skeletal.starter import HEAD_VIEWS, starter_definition

L, T = 100.0, 20.0


def _item(d, **kw):
    return PictureItem(_subpaths_from_d(d), **kw)


def _anchored_square(part):
    band = _item("M0,-10 L100,-10 L100,10 L0,10 Z")
    square = _item("M80,-5 L90,-5 L90,5 L80,5 Z", id="sq")
    ring = _item("M20,0 C20,-5.5 30,-5.5 30,0 C30,5.5 20,5.5 20,0 Z", id="ring")
    return StrokeDefinition([band, square, ring], L, T, anchoring=Anchoring([part]))


def _straight(length):
    return Path.polyline([(0.0, 0.0), (length, 0.0)])


def _vertices(subpaths):
    return np.concatenate([sp.ctrl[:, 0] for sp in subpaths])


@pytest.mark.parametrize("factor", np.geomspace(0.25, 4.0, 7))
@pytest.mark.parametrize("width", [T, 1.7 * T])
def test_zeroth_order_part_keeps_its_aspect_ratio(factor, width):
    part = AnchorPart((100.0, 0.0), items=("sq",))
    d = _anchored_square(part)
    ell = factor * L * width / T  # path length at aspect factor ``factor``
    out = apply_stroke(d, _straight(ell), width=width)
    sq = out[1].polylines[0]
    size = np.ptp(sq, axis=0)
    k = width / T
    assert abs(size[0] / size[1] - 1.0) <= 1e-9
    assert np.allclose(size, 10 * k, rtol=0, atol=1e-9 * ell)
    # the part moved with its anchor origin: A_x at A_x ℓ/L, the part scaled by W/T about it
    assert abs(sq[:, 0].max() - (ell - 10 * k)) <= 1e-9 * ell
    # the unanchored band stretched to the whole path; the unanchored ring stretched too
    band = out[0].polylines[0]
    assert np.allclose(np.ptp(band, axis=0), [ell, width], rtol=0, atol=1e-9 * ell)
    ring = np.ptp(out[2].polylines[0], axis=0)
    assert abs(ring[0] / ring[1] - factor * 10 / 8.25) < 0.05 * factor


def test_parts_select_by_index_id_and_region_the_first_part_deciding():
    square_first = AnchorPart((0.0, 0.0), items=(1,))
    by_circle = AnchorPart((100.0, 0.0), region=("circle", 85.0, 0.0, 8.0))
    d = _anchored_square(square_first)
    d.anchoring.parts.append(by_circle)
    out = apply_stroke(d, _straight(300.0), width=T)
    # the square is the first part's: it stays 10 x 10 where A = 0 puts it (80..90)
    assert np.allclose(out[1].polylines[0][:, 0].min(), 80.0)
    box = AnchorPart((25.0, 0.0), region=("box", 15.0, -6.0, 35.0, 6.0))
    d = _anchored_square(box)
    ring = np.ptp(apply_stroke(d, _straight(400.0), width=T)[2].polylines[0], axis=0)
    assert abs(ring[0] / ring[1] - 10 / 8.25) < 1e-9


def _random_picture(rng):
    items = []
    for _ in range(3):
        pts = rng.uniform([5, -8], [95, 8], size=(5, 2))
        d = "M" + " L".join(f"{x!r},{y!r}" for x, y in pts.tolist()) + " Z"
        c = rng.uniform([5, -8], [95, 8], size=(4, 2)).tolist()
        d += (f" M{c[0][0]!r},{c[0][1]!r} C{c[1][0]!r},{c[1][1]!r} {c[2][0]!r},{c[2][1]!r} "
              f"{c[3][0]!r},{c[3][1]!r} Z")
        items.append(_item(d))
    return items


def _moved(items, aspect, rng):
    """An instance: every point stretched to ``aspect`` and moved a little at random."""
    out = []
    for it in items:
        subs = []
        for sp in it.subpaths:
            c = sp.ctrl.copy()
            c[..., 0] *= aspect
            # one offset per distinct point, so shared end points stay shared
            key = np.round(c.reshape(-1, 2), 9)
            _, inv = np.unique(key, axis=0, return_inverse=True)
            off = rng.uniform(-3, 3, size=(inv.max() + 1, 2))[inv.ravel()]
            subs.append(SubPath(c + off.reshape(c.shape), sp.is_line, sp.closed))
        out.append(subs)
    return out


def _output_contains(out_items, inst_items, scale, tol):
    worst = 0.0
    for got, want in zip(out_items, inst_items, strict=True):
        for pl, sp in zip(got.polylines, want, strict=True):
            v = _vertices([sp]) * scale
            dist = np.min(np.linalg.norm(pl[:, None, :] - v[None], axis=2), axis=0)
            worst = max(worst, float(dist.max()))
    return worst <= tol, worst


@pytest.mark.parametrize("interpolation", ["polynomial", "catmull_rom"])
def test_instances_are_reproduced_at_their_aspect_factors(interpolation):
    rng = np.random.default_rng(5)
    items = _random_picture(rng)
    aspects = [0.6, 1.5, 2.2]
    instances = [Instance(a, _moved(items, a, rng)) for a in aspects]
    d = StrokeDefinition(items, L, T, anchoring=Anchoring([], instances, interpolation))
    for inst in instances:
        for width in (T, 2.5 * T):
            k = width / T
            out = apply_stroke(d, _straight(inst.aspect * L * k), width=width)
            ok, worst = _output_contains(out, inst.items, k, 1e-9 * L * k * inst.aspect)
            assert ok, worst
    # and at r = 1 the picture itself
    ok, worst = _output_contains(apply_stroke(d, _straight(L), width=T),
                                 [it.subpaths for it in items], 1.0, 1e-9 * L)
    assert ok, worst


def test_anchor_origins_are_the_polynomial_coefficients():
    rng = np.random.default_rng(11)
    items = _random_picture(rng)
    base = np.concatenate([sp.ctrl.reshape(-1, 2) for it in items for sp in it.subpaths])
    a1 = rng.uniform(-20, 20, size=base.shape)
    a2 = rng.uniform(-5, 5, size=base.shape)

    def at(r):
        pts = base + a1 * (r - 1) + a2 * (r - 1) ** 2
        out, k = [], 0
        for it in items:
            subs = []
            for sp in it.subpaths:
                n = 4 * len(sp.ctrl)
                subs.append(SubPath(pts[k:k + n].reshape(-1, 4, 2), sp.is_line, sp.closed))
                k += n
            out.append(subs)
        return out

    anch = Anchoring([], [Instance(0.5, at(0.5)), Instance(1.8, at(1.8))])
    origins = anchor_origins(anch, [it.subpaths for it in items])
    assert origins.shape == (2, len(base), 2)
    assert np.max(np.abs(origins[0] - a1)) <= 1e-9
    assert np.max(np.abs(origins[1] - a2)) <= 1e-9


def test_polynomial_and_catmull_rom_primitives():
    rng = np.random.default_rng(2)
    aspects = np.array([0.5, 1.0, 1.7, 2.4, 3.0])
    pos = rng.normal(size=(5, 40, 2))
    coeffs = polynomial_coefficients(aspects, pos)
    for a, p in zip(aspects, pos, strict=True):
        assert np.max(np.abs(eval_polynomial(coeffs, a) - p)) <= 1e-12
        assert np.array_equal(catmull_rom(aspects, pos, a), p)  # exact at every instance
    # between instances Catmull-Rom is a cubic Hermite piece, not the quartic
    mid = catmull_rom(aspects, pos, 2.0)
    assert np.max(np.abs(mid - eval_polynomial(coeffs, 2.0))) > 1e-3
    # outside: straight on along the end tangent
    tan = (pos[-1] - pos[-2]) / (aspects[-1] - aspects[-2])
    assert np.allclose(catmull_rom(aspects, pos, 4.0), pos[-1] + tan, rtol=0, atol=1e-12)
    tan0 = (pos[1] - pos[0]) / (aspects[1] - aspects[0])
    assert np.allclose(catmull_rom(aspects, pos, 0.25), pos[0] - 0.25 * tan0, atol=1e-12)


@pytest.mark.parametrize("interpolation", ["polynomial", "catmull_rom"])
@pytest.mark.parametrize("outside", ["stretch", "extend"])
def test_outside_the_range_stretching_points_go_on_stretching(interpolation, outside):
    rng = np.random.default_rng(3)
    items = _random_picture(rng)
    # instances that only stretch: outside their range the points go on stretching, with
    # either rule (a polynomial through a stretch is the stretch)
    inst = [Instance(a, [[SubPath(sp.ctrl * [a, 1.0], sp.is_line, sp.closed)
                          for sp in it.subpaths] for it in items]) for a in (1.5, 2.0)]
    d = StrokeDefinition(items, L, T,
                         anchoring=Anchoring([], inst, interpolation, outside))
    plain = StrokeDefinition(items, L, T)
    for f in (0.3, 3.5):
        a = apply_stroke(d, _straight(f * L), width=T)
        b = apply_stroke(plain, _straight(f * L), width=T)
        for x, y in zip(a, b, strict=True):
            for p, q in zip(x.polylines, y.polylines, strict=True):
                assert p.shape == q.shape and np.max(np.abs(p - q)) <= 1e-9 * f * L


def test_outside_the_range_stretch_keeps_the_end_instance_stretched():
    rng = np.random.default_rng(4)
    items = _random_picture(rng)
    inst = [Instance(a, _moved(items, a, rng)) for a in (0.8, 1.6)]
    d = StrokeDefinition(items, L, T, anchoring=Anchoring([], inst))
    for f, end in ((5.0, inst[1]), (0.4, inst[0])):
        out = apply_stroke(d, _straight(f * L), width=T)
        want = [[SubPath(sp.ctrl * [f / end.aspect, 1.0], sp.is_line, sp.closed)
                 for sp in subs] for subs in end.items]
        ok, worst = _output_contains(out, want, 1.0, 1e-9 * f * L)
        assert ok, worst
    # extended, the quadratic runs away from the picture
    far = StrokeDefinition(items, L, T, anchoring=Anchoring([], inst, outside="extend"))
    out = apply_stroke(far, _straight(8.0 * L), width=T)
    ys = np.concatenate([pl[:, 1] for it in out for pl in it.polylines])
    assert np.ptp(ys) > 2 * T


def test_shear_width_point_records_width_and_shear():
    ctrl = np.array([[[0, 0], [10, 5], [20, 5], [30, 0]]], float)
    for w, phi in ((7.0, 0.0), (3.0, math.radians(40)), (12.0, math.radians(-70))):
        q = shear_width_point(ctrl, w, phi)
        ww, pp = read_shear_width(ctrl, q)
        assert abs(ww - w) <= 1e-12 and abs(pp - phi) <= 1e-12
    # an anchored sub-stroke's width and shear follow its instances exactly
    line = np.array([[[10, 0], [20, 0], [30, 0], [40, 0]]], float)
    is_line = np.array([True])
    shape = SubStrokeShape(line, is_line, False, 6.0, 0.0)
    inst = [SubStrokeShape(line * [1.5, 1] + [5, 0], is_line, False, 9.0, math.radians(20)),
            SubStrokeShape(line * [2.0, 1] + [8, 2], is_line, False, 4.0, math.radians(-30))]
    anch = Anchoring([], [Instance(1.5, [], [inst[0]]), Instance(2.0, [], [inst[1]])])
    from linework.skeletal.anchoring import layout

    for r, want in ((1.0, shape), (1.5, inst[0]), (2.0, inst[1])):
        got = layout(anch, [], [shape], r).substrokes[0]
        assert abs(got.width - want.width) <= 1e-9
        assert abs(got.shear - want.shear) <= 1e-9
        assert np.max(np.abs(got.ctrl - want.ctrl)) <= 1e-9
    # past the last instance (stretched) it keeps that instance's width and shear
    got = layout(anch, [], [shape], 3.0).substrokes[0]
    assert abs(got.width - 4.0) <= 1e-9 and abs(got.shear - math.radians(-30)) <= 1e-9
    assert np.allclose(got.ctrl, inst[1].ctrl * [1.5, 1], atol=1e-9)
    # no anchoring reaches it: it keeps its width and shear while its path stretches
    got = layout(Anchoring(), [], [shape], 3.0).substrokes[0]
    assert got.width == 6.0 and got.shear == 0.0 and got.ctrl[0, 3, 0] == 120.0


def test_json_round_trip_keeps_anchoring(tmp_path):
    rng = np.random.default_rng(9)
    items = _random_picture(rng)
    items[0].id = "eye"
    parts = [AnchorPart((100.0, 0.0), items=("eye",)),
             AnchorPart((0.0, 0.0), region=("circle", 10.0, 0.0, 5.0)),
             AnchorPart((50.0, 1.0), items=(2,), region=("box", 40, -3, 60, 3))]
    inst = [Instance(a, _moved(items, a, rng)) for a in (0.7, 1.6)]
    d = StrokeDefinition(items, L, T, name="anch",
                         anchoring=Anchoring(parts, inst, "catmull_rom", "extend"))
    f = tmp_path / "anch.json"
    d.save(f)
    data = json.loads(f.read_text())
    assert data["version"] == 2 and data["anchoring"]["interpolation"] == "catmull_rom"
    assert data["anchoring"]["outside"] == "extend"
    e = StrokeDefinition.load(f)
    assert e.to_json() == d.to_json()
    for r in (0.5, 1.2, 2.0):
        a = apply_stroke(d, _straight(r * L), width=T)
        b = apply_stroke(e, _straight(r * L), width=T)
        for x, y in zip(a, b, strict=True):
            for p, q in zip(x.polylines, y.polylines, strict=True):
                assert np.max(np.abs(p - q)) <= 1e-9


def test_old_files_load_and_plain_definitions_stay_version_1():
    v1 = {"format": "linework.skeletal-definition", "version": 1, "name": "old",
          "length": 10, "thickness": 2, "items": [{"d": "M0,-1 L10,-1 L10,1 L0,1 Z"}]}
    d = StrokeDefinition.from_json(v1)
    assert d.is_plain and d.to_json()["version"] == 1
    with pytest.raises(DocumentError, match="version 3 is not one this linework reads"):
        StrokeDefinition.from_json({**v1, "version": 3})


ANCHOR_SVG = """<svg xmlns="http://www.w3.org/2000/svg">
<g transform="translate(10,50)">
  <path id="backbone" d="M0,0 L100,0" data-thickness="20"/>
  <path id="body" d="M0,-10 L100,-10 L100,10 L0,10 Z" fill="#888888"/>
  <g data-anchor="110,50">
    <path id="head" d="M80,-6 L100,0 L80,6 Z" fill="#000000"/>
  </g>
  <path id="dot" d="M40,-2 L44,-2 L44,2 L40,2 Z" fill="#ff0000"/>
  <g data-aspect="2">
    <path d="M0,-10 L200,-10 L200,10 L0,10 Z" fill="#888888"/>
    <path d="M180,-6 L200,0 L180,6 Z" fill="#000000"/>
    <path d="M100,-4 L104,-4 L104,0 L100,0 Z" fill="#ff0000"/>
  </g>
</g></svg>"""


def test_svg_marks_anchored_parts_and_instances():
    d = StrokeDefinition.from_svg(ANCHOR_SVG)
    assert [it.id for it in d.items] == ["body", "head", "dot"]
    part, = d.anchoring.parts
    assert part.origin == pytest.approx((100.0, 0.0)) and part.items == (1,)
    inst, = d.anchoring.instances
    assert inst.aspect == 2.0
    out = apply_stroke(d, _straight(200.0), width=T)
    head = out[1].polylines[0]
    assert np.allclose(np.ptp(head, axis=0), [20, 12], atol=1e-9)  # the arrowhead: not stretched
    dot = out[2].polylines[0]
    assert np.allclose(dot.min(axis=0), [100, -4], atol=1e-9)  # the instance's dot
    # the instance as a file of its own: its backbone gives its aspect factor
    inst_svg = """<svg xmlns="http://www.w3.org/2000/svg">
      <path id="backbone" d="M0,0 L400,0" data-thickness="40"/>
      <path d="M0,-20 L400,-20 L400,20 L0,20 Z" fill="#888888"/>
      <path d="M360,-12 L400,0 L360,12 Z" fill="#000000"/>
      <path d="M200,-8 L208,-8 L208,0 L200,0 Z" fill="#ff0000"/></svg>"""
    plain = ANCHOR_SVG.split('<g data-aspect="2">')[0] + "</g></svg>"
    e = StrokeDefinition.from_svg(plain, instances=[inst_svg])
    assert e.anchoring.instances[0].aspect == pytest.approx(2.0)
    out = apply_stroke(e, _straight(200.0), width=T)
    assert np.allclose(out[2].polylines[0].min(axis=0), [100, -4], atol=1e-9)


def test_head_turns_with_second_order_anchoring():
    head = starter_definition("head")
    assert head.anchoring.order == 2 and head.anchoring.interpolation == "polynomial"
    plain = StrokeDefinition(head.items, head.length, head.thickness)
    eyes = 3  # the eye whites

    def eye_ratio(d, r):
        out = apply_stroke(d, _straight(r * head.length), width=head.thickness)
        pl = out[eyes].polylines[1]  # the near eye
        w, h = np.ptp(pl, axis=0)
        return w / h

    base = eye_ratio(head, 1.0)
    for r, _yaw, _rx in HEAD_VIEWS[1:]:
        # stretched, the eye would be r times as wide; anchored, it is the instance's eye
        assert abs(eye_ratio(plain, r) / base - r) < 0.02
        assert eye_ratio(head, r) / base < 1.0 if r > 1 else eye_ratio(head, r) / base > 1.0


@pytest.mark.parametrize("build,match", [
    (lambda items: Anchoring([], [Instance(1.5, [[]])]), "instances\\[0\\] \\(aspect 1.5\\)"),
    (lambda items: Anchoring([], [Instance(1.0, [])]), "distinct aspects, none of them 1"),
    (lambda items: Anchoring([AnchorPart((0, 0), items=("nope",))]), "no item has the id"),
    (lambda items: Anchoring([AnchorPart((0, 0), items=(7,))]), "there is no item 7"),
    (lambda items: Anchoring([], [], "spline"), "unknown anchoring interpolation"),
    (lambda items: Anchoring([], [], outside="clamp"), "outside must be stretch or extend"),
    (lambda items: Anchoring([AnchorPart((0, 0), region=("ring", 1, 2, 3))]),
     "circle or a box"),
])
def test_bad_anchoring_is_one_line(build, match):
    items = [_item("M0,-10 L100,-10 L100,10 L0,10 Z")]
    with pytest.raises(DocumentError, match=match) as exc:
        d = StrokeDefinition(items, L, T, anchoring=build(items))
        apply_stroke(d, _straight(150.0), width=T)
    assert "\n" not in str(exc.value)
