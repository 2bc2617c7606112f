"""Paths: parsing, exact arc length, frames."""

import math

import numpy as np
import pytest

from linework.errors import DocumentError
from linework.skeletal.path import Path, parse_path

_X, _W = np.polynomial.legendre.leggauss(20)


def _reference_length(path, piece, t_end, n=20000):
    """Composite 20-point Gauss–Legendre on n uniform intervals: an independent integral."""
    e = np.linspace(0.0, t_end, n + 1)
    a, b = e[:-1, None], e[1:, None]
    tt = (a + b) / 2 + (b - a) / 2 * _X
    d1 = path.evaluate(np.full(tt.size, piece), tt.ravel())[1]
    sp = np.linalg.norm(d1, axis=1).reshape(tt.shape)
    return float(np.sum(sp @ _W * (b[:, 0] - a[:, 0]) / 2))


def test_arc_length_exact_on_uneven_cubic():
    # handles almost on the end points: the speed runs from ~0.003 to ~150
    c = Path.from_pieces([("cubic", (0, 0), (0.001, 0), (100, 50), (100, 50.0001))])
    ref = _reference_length(c, 0, 1.0)
    assert abs(c.length - ref) <= 1e-9 * ref
    s = np.linspace(0, c.length, 41)
    piece, t = c.locate(s)
    got = np.array([_reference_length(c, 0, ti, n=4000) for ti in t])
    assert np.max(np.abs(got - s)) <= 1e-9 * c.length


def test_arc_length_exact_on_ellipse_arc():
    p = parse_path("M 30 30 A 10 5 30 0 1 50 30")
    ref = _reference_length(p, 0, 1.0)
    assert abs(p.length - ref) <= 1e-9 * ref
    # the parsed arc passes through its end points
    assert np.allclose(p.vertices(), [[30, 30], [50, 30]], atol=1e-12)


def test_lookups_are_logarithmic_table_binary_search():
    pts = np.c_[np.arange(10001.0), np.sin(np.arange(10001.0))]
    p = Path.polyline(pts)
    s = np.random.default_rng(1).uniform(0, p.length, 1000)
    piece, t = p.locate(s)
    q = p.position(s)
    # the arc length of the located point, from the cumulative table, is s
    seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    cum = np.concatenate([[0], np.cumsum(seg)])
    assert np.allclose(cum[piece] + t * seg[piece], s, atol=1e-9)
    assert np.allclose(q, pts[piece] + t[:, None] * (pts[piece + 1] - pts[piece]), atol=1e-9)


def test_circle_frame_and_curvature():
    r = 3.0
    p = Path.arc((1.0, 2.0), r, 0.25, 2.0)
    assert abs(p.length - 2.0 * r) < 1e-12
    s = np.linspace(0, p.length, 9)
    pos, tan, nor, k, _ = p.frame(s)
    ang = 0.25 + s / r
    assert np.allclose(pos, np.c_[1 + r * np.cos(ang), 2 + r * np.sin(ang)], atol=1e-12)
    assert np.allclose(tan, np.c_[-np.sin(ang), np.cos(ang)], atol=1e-12)
    assert np.allclose(nor, np.c_[-np.cos(ang), -np.sin(ang)], atol=1e-12)
    assert np.allclose(k, 1 / r, atol=1e-12)


def test_parse_all_kinds():
    p = parse_path("M0,0 L10,0 Q20,0 20,10 C20,20 30,20 30,30 A10,5 30 0 1 50,30 Z")
    assert list(p.kinds) == [0, 1, 1, 2, 0]
    assert p.closed
    v = p.vertices()
    assert np.allclose(v[[0, 1, 2, 3, 4, 5]], [[0, 0], [10, 0], [20, 10], [30, 30], [50, 30],
                                               [0, 0]], atol=1e-9)


def test_quadratic_is_exactly_a_cubic():
    p = parse_path("M0,0 Q10,20 20,0")
    t = np.linspace(0, 1, 7)
    q = p.evaluate(np.zeros(7, int), t)[0]
    ref = np.c_[20 * t, 2 * t * (1 - t) * 20]
    assert np.allclose(q, ref, atol=1e-12)


@pytest.mark.parametrize("d", ["M0,0 L0,0", "M5,5 Z", "M1,1"])
def test_zero_length_path_is_a_document_error(d):
    with pytest.raises(DocumentError, match="zero-length"):
        parse_path(d)


@pytest.mark.parametrize("d", ["", "L 1 2 3", "M0,0 L10,0 M 5 5 L 6 6"])
def test_malformed_path_is_a_document_error(d):
    with pytest.raises(DocumentError) as exc:
        parse_path(d)
    assert "\n" not in str(exc.value)


def test_transformed_similarity_keeps_length():
    p = parse_path("M0,0 C10,0 20,10 20,20 A 5 5 0 0 1 30 20")
    a = math.radians(30)
    m = 2.5 * np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0]])
    m[:, 2] = [3, -4]
    q = p.transformed(m)
    assert abs(q.length - 2.5 * p.length) < 1e-9 * q.length
    s = np.linspace(0, p.length, 13)
    assert np.allclose(q.position(2.5 * s), p.position(s) @ m[:, :2].T + m[:, 2], atol=1e-9)
