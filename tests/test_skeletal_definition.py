"""Stroke definitions: SVG reading, parametric coordinates, JSON, bad input, application."""

import json
import math

import numpy as np
import pytest

from linework.errors import DocumentError
from linework.skeletal import Path, StrokeDefinition, apply_stroke

SVG = """<svg xmlns="http://www.w3.org/2000/svg" width="200" height="100">
<g transform="translate(10,50)">
  <path id="backbone" d="M0,0 L100,0" data-thickness="20" fill="none"/>
  <path d="M0,-10 L100,-10 L100,10 L0,10 Z" fill="#ff0000"/>
  <path d="M10,0 C30,-8 60,8 90,0" fill="none" stroke="#000000" stroke-width="2"/>
  <circle cx="50" cy="0" r="5" fill="none" stroke="#0000ff"
          vector-effect="non-scaling-stroke"/>
</g></svg>"""


def test_from_svg_reads_backbone_thickness_fills_and_strokes():
    d = StrokeDefinition.from_svg(SVG)
    assert d.length == 100.0 and d.thickness == 20.0
    kinds = [(it.fill, it.stroke, it.cosmetic) for it in d.items]
    assert kinds == [("#ff0000", None, False), ("#000000", None, False),
                     (None, "#0000ff", True)]
    # the rectangle, moved by the inverse of the backbone's placement, is the band
    rect = d.items[0].subpaths[0].ctrl
    corners = rect[:, 0]
    assert np.allclose(corners, [[0, -10], [100, -10], [100, 10], [0, 10]], atol=1e-12)
    uv = d.uv(corners)
    assert np.allclose(uv, [[0, -0.5], [1, -0.5], [1, 0.5], [0, 0.5]], atol=1e-15)
    # the stroked curve became a filled outline about 2 wide
    outline = d.items[1].subpaths
    ys = np.concatenate([sp.ctrl[:, 0, 1] for sp in outline])
    assert ys.max() - ys.min() > 2.0


def test_rotated_backbone_is_aligned_by_the_inverse_box_transform():
    svg = """<svg xmlns="http://www.w3.org/2000/svg">
    <g transform="translate(5,7) rotate(30) scale(2)">
      <path id="backbone" d="M0,0 L50,0" data-thickness="10"/>
      <path d="M0,-5 L50,-5 L50,5 L0,5 Z" fill="#000"/>
    </g></svg>"""
    d = StrokeDefinition.from_svg(svg)
    assert abs(d.length - 100.0) < 1e-9 and abs(d.thickness - 20.0) < 1e-9
    c = d.items[0].subpaths[0].ctrl[:, 0]
    assert np.allclose(c, [[0, -10], [100, -10], [100, 10], [0, 10]], atol=1e-9)


def test_perspective_box_transform():
    h = np.array([[2.0, 0.0, 1.0], [0.0, 2.0, 3.0], [0.001, 0.0, 1.0]])
    pts = np.array([[0.0, -5.0], [40.0, -5.0], [40.0, 5.0], [0.0, 5.0]])
    hp = np.c_[pts, np.ones(4)] @ h.T
    img = hp[:, :2] / hp[:, 2:]
    d_str = "M" + " L".join(f"{float(x)!r},{float(y)!r}" for x, y in img) + " Z"
    svg = f'<svg xmlns="http://www.w3.org/2000/svg"><path d="{d_str}" fill="#000"/></svg>'
    d = StrokeDefinition.from_svg(svg, box=h, length=40.0, thickness=10.0)
    assert np.allclose(d.items[0].subpaths[0].ctrl[:, 0], pts, atol=1e-9)


def test_json_round_trip(tmp_path):
    d = StrokeDefinition.from_svg(SVG, name="band")
    f = tmp_path / "band.json"
    d.save(f)
    e = StrokeDefinition.load(f)
    assert e.to_json() == d.to_json()
    assert json.loads(f.read_text())["format"] == "linework.skeletal-definition"
    for a, b in zip(d.items, e.items, strict=True):
        for sa, sb in zip(a.subpaths, b.subpaths, strict=True):
            # on-curve points exactly; a line's inner control points are re-derived
            assert np.array_equal(sa.ctrl[:, [0, 3]], sb.ctrl[:, [0, 3]])
            assert np.allclose(sa.ctrl, sb.ctrl, rtol=0, atol=1e-12)


def test_straight_application_reproduces_the_picture():
    d = StrokeDefinition.from_svg(SVG)
    out = apply_stroke(d, Path.polyline([(0, 0), (100, 0)]), width=20.0)
    for item, src in zip(out, d.items, strict=True):
        for pl, sp in zip(item.polylines, src.subpaths, strict=True):
            # every picture vertex appears in the output, unmoved
            ends = sp.ctrl[:, 0]
            dist = np.min(np.linalg.norm(pl[:, None, :] - ends[None], axis=2), axis=0)
            assert np.max(dist) <= 1e-12


def test_application_along_curve_and_overrides():
    d = StrokeDefinition.from_svg(SVG)
    out = apply_stroke(d, "M0,0 C50,0 100,50 100,100", width=10.0, fill="#00ff00",
                       joint="round")
    assert out[0].fill == "#00ff00" and out[2].stroke == "#0000ff"
    assert out[2].stroke_width > 0  # cosmetic strokes keep their width
    assert d.items[0].fill == "#ff0000"  # the definition is untouched
    assert all(len(pl) > 4 for pl in out[0].polylines)
    assert out[0].d().startswith("M")


def test_closed_picture_keeps_orientation_on_a_tight_turn():
    d = StrokeDefinition.from_svg(SVG)
    th = math.radians(170)
    path = Path.polyline([(0, 0), (50, 0), (50 + 50 * math.cos(th), 50 * math.sin(th))])
    out = apply_stroke(d, path, width=100.0, joint="bevel")
    pl = out[0].polylines[0]
    x, y = pl[:, 0], pl[:, 1]
    area = 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)
    src = d.items[0].subpaths[0].ctrl[:, 0]
    sx, sy = src[:, 0], src[:, 1]
    sarea = 0.5 * np.sum(sx * np.roll(sy, -1) - np.roll(sx, -1) * sy)
    assert np.sign(area) == np.sign(sarea)


@pytest.mark.parametrize("text,match", [
    ("<svg><path d='M0,0 L1,1'", "malformed SVG"),
    ("<svg xmlns='http://www.w3.org/2000/svg'><path d='M0,0 L10,0' fill='#000'/></svg>",
     "no backbone"),
    ("<svg xmlns='http://www.w3.org/2000/svg'><path id='backbone' d='M0,0 L10,0'/></svg>",
     "no reference thickness"),
    ("<svg xmlns='http://www.w3.org/2000/svg'><path id='backbone' d='M3,3 L3,3' "
     "data-thickness='2'/></svg>", "no length"),
])
def test_bad_definitions_are_document_errors(text, match):
    with pytest.raises(DocumentError, match=match) as exc:
        StrokeDefinition.from_svg(text)
    assert "\n" not in str(exc.value)


def test_zero_length_application_path():
    d = StrokeDefinition.from_svg(SVG)
    with pytest.raises(DocumentError, match="zero-length"):
        apply_stroke(d, "M5,5 L5,5")
    with pytest.raises(DocumentError, match="zero-length"):
        apply_stroke(d, Path.polyline([(1, 1), (1, 1)]))


def test_bad_json():
    with pytest.raises(DocumentError, match="not a skeletal stroke definition"):
        StrokeDefinition.from_json({"format": "other"})
    with pytest.raises(DocumentError, match="no 'items'"):
        StrokeDefinition.from_json({"format": "linework.skeletal-definition", "length": 1,
                                    "thickness": 1})
