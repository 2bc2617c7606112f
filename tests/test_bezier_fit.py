"""Cubic Bézier fitting and polygon corners of many polylines at once against one at a time."""

import numpy as np
import pytest

from linework.freestyle import shaders as S
from linework.freestyle.bezier_fit import bernstein, fit_many
from linework.style.curve import Stroke

# --- the reference: Schneider's recursion, one piece at a time ------------------------------


def _unit(v):
    n = np.linalg.norm(v)
    return v / n if n > 0 else np.zeros_like(v)


def _curve(ctrl, u):
    return np.stack(bernstein(u), axis=1) @ ctrl


def _heuristic(p0, p3, t1, t2):
    third = np.linalg.norm(p3 - p0) / 3.0
    return np.array([p0, p0 + t1 * third, p3 + t2 * third, p3])


def _least_squares(d, u, t1, t2):
    p0, p3 = d[0], d[-1]
    b0, b1, b2, b3 = bernstein(u)
    a1, a2 = b1[:, None] * t1, b2[:, None] * t2
    c = np.array([[(a1 * a1).sum(), (a1 * a2).sum()], [(a1 * a2).sum(), (a2 * a2).sum()]])
    rest = d - (np.outer(b0 + b1, p0) + np.outer(b2 + b3, p3))
    x = np.array([(a1 * rest).sum(), (a2 * rest).sum()])
    det = np.linalg.det(c)
    if abs(det) > 1e-12 * max(c[0, 0] * c[1, 1], 1e-300):
        alpha = np.linalg.solve(c, x)
        if (alpha >= 1e-6 * np.linalg.norm(p3 - p0)).all():
            return np.array([p0, p0 + t1 * alpha[0], p3 + t2 * alpha[1], p3])
    return _heuristic(p0, p3, t1, t2)


def _newton(d, ctrl, u):
    q = _curve(ctrl, u) - d
    mu = 1.0 - u
    q1 = 3.0 * (np.stack([mu * mu, 2 * mu * u, u * u], axis=1) @ np.diff(ctrl, axis=0))
    dd = ctrl[2] - 2 * ctrl[1] + ctrl[0], ctrl[3] - 2 * ctrl[2] + ctrl[1]
    q2 = 6.0 * (mu[:, None] * dd[0] + u[:, None] * dd[1])
    num, den = (q * q1).sum(1), (q1 * q1).sum(1) + (q * q2).sum(1)
    step = np.divide(num, den, out=np.zeros_like(num), where=np.abs(den) > 1e-12)
    return np.clip(u - step, 0.0, 1.0)


def reference_fit(d, error):
    def fit(lo, hi, t1, t2):
        part = d[lo : hi + 1]
        if hi - lo == 1:
            return [_heuristic(part[0], part[1], t1, t2)]
        s = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(part, axis=0), axis=1))]
        u = s / s[-1]
        ctrl = _least_squares(part, u, t1, t2)
        err = ((_curve(ctrl, u) - part) ** 2).sum(1)
        worst = 1 + int(np.argmax(err[1:-1]))
        if error <= err[worst] < 4.0 * error:
            for _ in range(4):
                u = _newton(part, ctrl, u)
                ctrl = _least_squares(part, u, t1, t2)
                err = ((_curve(ctrl, u) - part) ** 2).sum(1)
                worst = 1 + int(np.argmax(err[1:-1]))
                if err[worst] < error:
                    break
        if err[worst] < error:
            return [ctrl]
        split = lo + worst
        centre = _unit(d[split - 1] - d[split + 1])
        if not centre.any():
            centre = _unit(d[split - 1] - d[split])
        return fit(lo, split, t1, centre) + fit(split, hi, -centre, t2)

    return np.array(fit(0, len(d) - 1, _unit(d[1] - d[0]), _unit(d[-2] - d[-1])))


def polylines(seed, count):
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(count):
        n = int(rng.integers(2, 60))
        turn = np.cumsum(rng.normal(0.0, rng.uniform(0.05, 0.8), n))
        step = rng.uniform(0.5, 6.0, n)
        out.append(np.cumsum(np.c_[np.cos(turn) * step, np.sin(turn) * step], axis=0))
    return out


def free_stroke(points, thickness):
    n = len(points)
    s = Stroke._from_points(None, np.full(n, -1), np.full(n, -1), np.zeros(n), points)
    s.thickness_array[:] = thickness
    return s


# --- tests -------------------------------------------------------------------------------------


@pytest.mark.parametrize("error", [0.25, 4.0, 40.0])
def test_fitting_many_at_once_equals_one_piece_at_a_time(error):
    lines = polylines(7, 40)
    offsets = np.r_[0, np.cumsum([len(p) for p in lines])]
    ctrl, counts = fit_many(np.concatenate(lines), offsets, error)
    assert counts.sum() == len(ctrl) and (counts >= 1).all()
    done = np.r_[0, np.cumsum(counts)]
    for i, line in enumerate(lines):
        expect = reference_fit(line, error)
        assert np.allclose(ctrl[done[i] : done[i + 1]], expect, atol=1e-9, rtol=0)
    assert counts.max() > 1  # some lines were cut, so the recursion was exercised


def test_pieces_join_and_stay_within_the_error_of_every_point():
    error = 1.0
    for line in polylines(11, 25):
        ctrl, counts = fit_many(line, [0, len(line)], error)
        assert np.allclose(ctrl[0, 0], line[0]) and np.allclose(ctrl[-1, 3], line[-1])
        assert np.allclose(ctrl[1:, 0], ctrl[:-1, 3])  # C0: each piece starts where one ends
        dense = np.concatenate([_curve(c, np.linspace(0, 1, 400)) for c in ctrl])
        gap = np.sqrt(((line[:, None] - dense[None]) ** 2).sum(-1)).min(axis=1)
        assert gap.max() < np.sqrt(error) + 1e-6


def test_a_straight_run_and_a_two_point_line_are_one_straight_piece():
    x = np.linspace(0.0, 30.0, 7)
    line = np.c_[x, 2.0 * x]
    two = np.array([[0.0, 0.0], [3.0, 4.0]])
    ctrl, counts = fit_many(np.concatenate([line, two]), [0, 7, 9], 4.0)
    assert counts.tolist() == [1, 1]
    for c in ctrl:
        d = c - c[0]
        assert np.allclose(d[:, 0] * (c[3] - c[0])[1] - d[:, 1] * (c[3] - c[0])[0], 0.0)
    # the inner points a third of the chord (5 / 3) along the end tangents
    assert np.allclose(ctrl[1], [[0, 0], [1, 4 / 3], [2, 8 / 3], [3, 4]])


def test_bezier_shader_on_many_strokes_equals_one_at_a_time():
    lines = polylines(3, 12) + [np.array([[0.0, 0.0], [1.0, 1.0]]), np.zeros((5, 2))]
    rng = np.random.default_rng(5)
    widths = [rng.uniform(1.0, 5.0, (len(p), 2)) for p in lines]
    many = [free_stroke(p, w) for p, w in zip(lines, widths, strict=True)]
    alone = [free_stroke(p, w) for p, w in zip(lines, widths, strict=True)]
    S.BezierCurveShader(2.0).shade_many(many)
    for s in alone:
        S.BezierCurveShader(2.0).shade(s)
    for a, b, p in zip(many, alone, lines, strict=True):
        # (arc lengths are running sums over all the strokes: equal to rounding)
        assert len(a) == len(b)
        assert np.allclose(a.points, b.points, atol=1e-9, rtol=0)
        assert np.allclose(a.thickness_array, b.thickness_array, atol=1e-9, rtol=0)
        if len(p) < 4 or not np.abs(np.diff(p, axis=0)).any():
            assert np.array_equal(a.points, p)  # too short, or one point: left alone
        else:
            assert (len(a) - 1) % 12 == 0


def reference_corners(p, tolerance):
    """Freestyle's polygon corners of one polyline, one piece at a time."""
    corners, stack = {0, len(p) - 1}, [(0, len(p) - 1)]
    while stack:
        i, j = stack.pop()
        if j - i < 2:
            continue
        ab = p[j] - p[i]
        den = float(ab @ ab)
        q = p[i:j] - p[i]
        t = np.clip(q @ ab / den, 0.0, 1.0) if den > 0 else np.zeros(len(q))
        if np.linalg.norm(q - t[:, None] * ab, axis=1).max() > tolerance:
            m = i + (j - i) // 2
            corners.add(m)
            stack += [(i, m), (m, j)]
    return sorted(corners)


@pytest.mark.parametrize("tolerance", [0.5, 3.0, 20.0])
def test_polygon_corners_of_many_lines_equal_one_line_at_a_time(tolerance):
    lines = polylines(9, 30) + [np.zeros((4, 2)), np.array([[0.0, 0.0], [5.0, 0.0]])]
    offsets = np.r_[0, np.cumsum([len(p) for p in lines])]
    corner = S._polygon_corners_many(np.concatenate(lines), offsets, tolerance)
    for k, line in enumerate(lines):
        assert np.flatnonzero(corner[offsets[k] : offsets[k + 1]]).tolist() == \
            reference_corners(line, tolerance)  # fmt: skip
    assert corner.sum() > 2 * len(lines)  # lines were cut


def test_polygonalization_of_many_strokes_equals_one_at_a_time():
    lines = polylines(2, 15) + [np.zeros((3, 2))]
    widths = [np.ones((len(p), 2)) for p in lines]
    many = [free_stroke(p, w) for p, w in zip(lines, widths, strict=True)]
    alone = [free_stroke(p, w) for p, w in zip(lines, widths, strict=True)]
    S.PolygonalizationShader(2.0).shade_many(many)
    for s in alone:
        S.PolygonalizationShader(2.0).shade(s)
    for a, b in zip(many, alone, strict=True):
        assert np.array_equal(a.points, b.points)
