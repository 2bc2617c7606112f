"""Stroke outlines: no spikes or loops, caps, dots, visible runs, batches."""

import numpy as np
import pytest

from linework.marks.outline import (
    outlines,
    stroke_mesh,
    stroke_outline,
    visible_runs,
)


def _dist_to_polyline(q, pts):
    """Distance from points q (M, 2) to the polyline pts (N, 2)."""
    a, b = pts[:-1], pts[1:]
    ab = b - a
    t = np.clip(
        np.einsum("mij,ij->mi", q[:, None] - a[None], ab) / np.maximum((ab**2).sum(1), 1e-12),
        0,
        1,
    )
    proj = a[None] + t[..., None] * ab[None]
    return np.hypot(*(q[:, None] - proj).transpose(2, 0, 1)).min(axis=1)


def test_visible_runs():
    assert visible_runs([True, True, False, True, False, True, True]) == [(0, 2), (3, 4), (5, 7)]
    assert visible_runs([]) == [] and visible_runs([False]) == []


@pytest.mark.parametrize("turn", [1, 10, 90, 170, 179.9, -170])
@pytest.mark.parametrize("width", [0.5, 4.0, 40.0])
def test_outline_stays_within_the_thickness(turn, width):
    a = np.radians(turn)
    pts = np.array([[0, 0], [30, 0], [30 + 30 * np.cos(a), 30 * np.sin(a)]])
    poly = stroke_outline(pts, np.full((3, 2), width / 2), "round", tolerance=0.01)
    d = _dist_to_polyline(poly, pts)
    assert d.max() <= width / 2 + 1e-6


def test_caps_extend_as_asked():
    pts = np.array([[0.0, 0.0], [10.0, 0.0]])
    th = np.full((2, 2), 2.0)
    butt = stroke_outline(pts, th, "butt")
    rnd = stroke_outline(pts, th, "round", tolerance=0.01)
    sq = stroke_outline(pts, th, "square")
    assert butt[:, 0].min() == 0 and butt[:, 0].max() == 10
    assert rnd[:, 0].min() == pytest.approx(-2, abs=0.02) and rnd[:, 0].max() == pytest.approx(
        12, abs=0.02
    )
    assert sq[:, 0].min() == pytest.approx(-2) and sq[:, 0].max() == pytest.approx(12)


def test_right_is_right_of_travel_in_y_up_coordinates():
    pts = np.array([[0.0, 0.0], [10.0, 0.0]])  # travelling +x: the right side is -y
    poly = stroke_outline(pts, np.array([[3.0, 1.0], [3.0, 1.0]]), "butt")
    assert poly[:, 1].min() == pytest.approx(-3) and poly[:, 1].max() == pytest.approx(1)


@pytest.mark.parametrize("cap", ["butt", "round", "square"])
def test_dots_and_degenerate_strokes_never_crash(cap):
    for pts in ([[5.0, 5.0]], [[5.0, 5.0], [5.0, 5.0]], [[5.0, 5.0]] * 4):
        poly = stroke_outline(pts, np.full((len(pts), 2), 2.0), cap)
        if cap == "butt":
            assert len(poly) == 0
        else:
            assert len(poly) >= 4 and np.abs(poly - 5).max() <= 2 * np.sqrt(2) + 1e-9
        stroke_mesh(np.array(pts), np.full((len(pts), 2), 2.0), cap)
    assert len(stroke_outline(np.zeros((0, 2)), np.zeros((0, 2)))) == 0


def test_batch_equals_one_by_one():
    rng = np.random.default_rng(1)
    strokes = [np.cumsum(rng.normal(size=(n, 2)) * 5, axis=0) for n in (2, 7, 1, 30)]
    ths = [rng.uniform(0, 3, size=(len(p), 2)) for p in strokes]
    offs = np.r_[0, np.cumsum([len(p) for p in strokes])]
    poly, poff = outlines(np.concatenate(strokes), np.concatenate(ths), offs, "round")
    for i, (p, t) in enumerate(zip(strokes, ths, strict=True)):
        np.testing.assert_allclose(poly[poff[i] : poff[i + 1]], stroke_outline(p, t, "round"))


def test_big_batches_outlined_in_chunks_equal_one_pass(monkeypatch):
    from linework.marks import outline

    rng = np.random.default_rng(4)
    sizes = rng.integers(1, 12, 60)
    pts = np.cumsum(rng.normal(size=(int(sizes.sum()), 2)) * 4, axis=0)
    pts[5] = pts[4]  # a repeated vertex
    th = rng.uniform(0, 3, size=(len(pts), 2))
    offs = np.r_[0, np.cumsum(sizes)]
    caps = rng.choice(["butt", "round", "square"], len(sizes))
    whole = outlines(pts, th, offs, caps, end_cap="round")
    monkeypatch.setattr(outline, "_CHUNK", 17)  # chunks of a few strokes each
    chunked = outlines(pts, th, offs, caps, end_cap="round")
    np.testing.assert_array_equal(chunked[1], whole[1])
    np.testing.assert_array_equal(chunked[0], whole[0])


def test_unknown_cap_is_refused():
    with pytest.raises(ValueError):
        stroke_outline([[0, 0], [1, 1]], np.ones((2, 2)), "pointy")


def test_mesh_covers_the_stroke_with_uv():
    pts = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0]])
    pos, uv, src, tri = stroke_mesh(pts, np.full((3, 2), 2.0), "round", inflate=1.0)
    assert tri.max() < len(pos) and len(src) == len(pos)
    assert uv[:, 0].min() >= -3.01 and uv[:, 0].max() <= 23.01  # arc length 20, caps +-3
    assert set(np.unique(src)) == {0, 1, 2}


@pytest.mark.parametrize("turn", [10.0, 35.0, -60.0])
def test_mesh_of_gentle_joints_tiles_the_stroke_without_overlap(turn):
    # a polyline turning by `turn` degrees at each of its 5 joints, thick but with long
    # segments: every joint is gentle, so the triangles tile the stroke, overlapping nowhere.
    # Their areas then add up to the stroke's: the band 2 h L, plus at each joint the round
    # join outside (theta h^2 / 2) less the overlap of the two bands inside (h^2 tan(theta / 2))
    theta = np.radians(abs(turn))
    heading = np.radians(turn) * np.arange(6)
    steps = 40 * np.column_stack([np.cos(heading), np.sin(heading)])
    pts = np.vstack([[0.0, 0.0], np.cumsum(steps, axis=0)])
    h = 6.0
    pos, uv, _, tri = stroke_mesh(pts, np.full((len(pts), 2), h), "butt", tolerance=1e-4)
    t = pos[tri]
    areas = 0.5 * np.abs((t[:, 1, 0] - t[:, 0, 0]) * (t[:, 2, 1] - t[:, 0, 1])
                         - (t[:, 2, 0] - t[:, 0, 0]) * (t[:, 1, 1] - t[:, 0, 1]))
    want = 2 * h * 40 * 6 + 5 * h**2 * (theta / 2 - np.tan(theta / 2))
    assert areas.sum() == pytest.approx(want, rel=1e-5)
    # v runs from 0 on the right rim to 1 on the left rim
    assert uv[:, 1].min() == pytest.approx(0.0) and uv[:, 1].max() == pytest.approx(1.0)
