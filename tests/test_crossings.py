import numpy as np
import pytest

from linework.viewmap.crossings import segment_crossings


def brute_force(p0, p1):
    found = set()
    for i in range(len(p0)):
        for j in range(i + 1, len(p0)):
            r, s = p1[i] - p0[i], p1[j] - p0[j]
            den = r[0] * s[1] - r[1] * s[0]
            if den == 0:
                continue
            q = p0[j] - p0[i]
            t = (q[0] * s[1] - q[1] * s[0]) / den
            u = (q[0] * r[1] - q[1] * r[0]) / den
            if 0 < t < 1 and 0 < u < 1:
                found.add((i, j))
    return found


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_grid_finds_exactly_the_brute_force_crossings(seed):
    rng = np.random.default_rng(seed)
    p0 = rng.uniform(0, 100, (300, 2))
    # mostly short segments and a few long ones, as in a view map
    length = np.where(rng.random(300) < 0.9, rng.uniform(0.5, 6, 300), rng.uniform(20, 90, 300))
    angle = rng.uniform(0, 2 * np.pi, 300)
    p1 = p0 + length[:, None] * np.c_[np.cos(angle), np.sin(angle)]
    i, j, ti, tj = segment_crossings(p0, p1)
    assert set(zip(i.tolist(), j.tolist(), strict=True)) == brute_force(p0, p1)
    # the parameters locate the same point on both segments
    a = p0[i] + ti[:, None] * (p1[i] - p0[i])
    b = p0[j] + tj[:, None] * (p1[j] - p0[j])
    assert np.allclose(a, b)


def test_shared_endpoints_are_excluded():
    p0 = np.array([[0.0, 0.0], [0.0, 0.0]])
    p1 = np.array([[1.0, 1.0], [1.0, -1.0]])
    assert len(segment_crossings(p0, p1, exclude=np.array([[0, 1], [0, 2]]))[0]) == 0


def test_a_plain_cross():
    i, j, ti, tj = segment_crossings(np.array([[0.0, 0], [0, 2]]), np.array([[2.0, 2], [2, 0]]))
    assert (i.tolist(), j.tolist()) == ([0], [1])
    assert ti[0] == pytest.approx(0.5) and tj[0] == pytest.approx(0.5)


@pytest.mark.parametrize(
    "p0,p1",
    [
        (np.zeros((0, 2)), np.zeros((0, 2))),
        (np.zeros((1, 2)), np.ones((1, 2))),
        (np.zeros((3, 2)), np.zeros((3, 2))),  # zero-length segments
        (np.array([[0.0, 0], [0, 1]]), np.array([[1.0, 0], [1, 1]])),  # parallel
        (np.array([[0.0, 0], [0.5, 0]]), np.array([[1.0, 0], [2, 0]])),  # collinear overlap
    ],
)
def test_degenerate_input_gives_no_crossing(p0, p1):
    assert len(segment_crossings(p0, p1)[0]) == 0
