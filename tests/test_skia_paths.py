"""Many polygons to skia paths through one serialised buffer, against point by point."""

import numpy as np
import pytest

from linework.marks import skia_paths
from linework.marks.skia_paths import paths_from_polygons


def _slow(points, sizes, groups, monkeypatch):
    with monkeypatch.context() as m:
        m.setattr(skia_paths, "_SERIALISED_OK", [False])
        return paths_from_polygons(points, sizes, groups)


@pytest.mark.parametrize("seed", range(5))
def test_serialised_paths_equal_paths_built_point_by_point(seed, monkeypatch):
    rng = np.random.default_rng(seed)
    sizes = rng.integers(0, 9, 40)  # polygons of 0, 1 and 2 points are left out
    groups = np.unique(np.r_[0, rng.integers(0, 40, 25), 40])
    groups = np.sort(np.r_[groups, groups[rng.integers(0, len(groups), 4)]])  # empty groups
    points = rng.uniform(-100, 100, (int(sizes.sum()), 2))
    fast = paths_from_polygons(points, sizes, groups)
    slow = _slow(points, sizes, groups, monkeypatch)
    assert len(fast) == len(slow) == len(groups) - 1
    for g, (a, b) in enumerate(zip(fast, slow, strict=True)):
        has = bool((sizes[groups[g] : groups[g + 1]] >= 3).any())
        assert (a is not None) == has and (b is not None) == has
        if has:
            assert bytes(a.serialize()) == bytes(b.serialize())
            assert a.countPoints() == int(sizes[groups[g] : groups[g + 1]][
                sizes[groups[g] : groups[g + 1]] >= 3].sum())  # fmt: skip


def test_no_polygons_give_no_paths():
    assert paths_from_polygons(np.zeros((0, 2)), np.zeros(0, int), np.array([0])) == []
    assert paths_from_polygons(np.zeros((0, 2)), np.zeros(0, int), np.array([0, 0])) == [None]


def test_a_square_reads_back_its_points():
    sq = np.array([[0, 0], [4, 0], [4, 4], [0, 4]], float)
    (path,) = paths_from_polygons(sq, np.array([4]), np.array([0, 1]))
    assert [tuple(path.getPoint(i)) for i in range(4)] == [tuple(p) for p in sq.tolist()]
    assert path.contains(2, 2) and not path.contains(5, 2)
