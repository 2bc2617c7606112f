"""The polyline map's setup against stored results: the same maps, to 1e-12 of the path size.

``tests/data/skeletal_setup_reference.npz`` holds what the map made of each case below before
its setup was restructured for speed (computed with commit 18c4375): ``map_uv`` at random
picture points (beyond the path's ends too), ``breaks``, and the output of
``deform_segments`` on random picture lines (the vertex count of every line, 300 of the
vertices). The cases are polylines of every joint, open and closed, reversed, sheared,
twisted, wide and narrow, with sharp turns (bevel fallbacks, lines that go to the general
subdivision), segments shorter than a joint's wedge, hairpins and a spiral where the
non-local fold caps act. Regenerate the file (only to record a deliberate change of the
map) with ``PYTHONPATH=src python tests/test_skeletal_setup.py --write``.

The search for path chunks near each other but far apart along the path, which decides
whether the fold analysis runs, is checked against a test of every pair.
"""

import sys
from pathlib import Path as FsPath

import numpy as np
import pytest

from linework.skeletal.deform import SkeletalMap, _deform_adaptive, deform_segments
from linework.skeletal.deform_lines import deform_lines
from linework.skeletal.path import Path
from linework.skeletal.polyline_tables import _near_blocks, any_far_chunks

REFERENCE = FsPath(__file__).resolve().parent / "data" / "skeletal_setup_reference.npz"
_TOL = 1e-12  # relative to the path's size


def _wavy(n, seed):
    """The benchmark's backbone, smaller: a polyline winding along a sine."""
    x = np.linspace(0.0, 40.0 * n / 100.0, n + 1)
    rng = np.random.default_rng(seed)
    return np.c_[x, 3.0 * np.sin(x / 2.5) + 0.4 * np.sin(x / 0.37)] + rng.normal(0, 0.01,
                                                                                 (n + 1, 2))


def _walk(rng, n, max_turn, step=(0.5, 3.0)):
    heading = np.cumsum(rng.uniform(-max_turn, max_turn, n))
    ds = rng.uniform(*step, n)[:, None] * np.c_[np.cos(heading), np.sin(heading)]
    return np.vstack([[0.0, 0.0], np.cumsum(ds, axis=0)])


def _loop(rng, n, radius):
    ang = (np.arange(n) + rng.uniform(-0.3, 0.3, n)) * (2 * np.pi / n)
    r = radius * rng.uniform(0.97, 1.03, n)
    return np.c_[r * np.cos(ang), r * np.sin(ang)]


def _cases():
    """``(name, points, closed, map keywords)`` of every case, deterministic."""
    rng = np.random.default_rng(20240611)
    cases = []
    for joint in ("mitre", "bevel", "round"):
        cases.append((f"wavy-{joint}", _wavy(200, 1), False, {"width": 0.6, "joint": joint}))
        cases.append((f"walk-{joint}", _walk(rng, 80, 0.3), False,
                      {"width": 2.5, "joint": joint, "extent": (0.7, 0.5)}))
        cases.append((f"loop-{joint}", _loop(rng, 60, 15.0), True,
                      {"width": 3.0, "joint": joint}))
        cases.append((f"sharp-{joint}", _walk(rng, 40, 2.6), False,
                      {"width": 1.5, "joint": joint, "miter_limit": 2.0}))
        cases.append((f"short-{joint}", _walk(rng, 60, 0.8, step=(0.05, 2.0)), False,
                      {"width": 1.2, "joint": joint}))
        cases.append((f"hairpin-{joint}",
                      np.array([(0, 0), (10, 0), (10.5, 0.3), (10.6, 1.4), (10, 2.0), (0, 2.5),
                                (-0.4, 4.0)], float), False, {"width": 3.0, "joint": joint}))
    cases.append(("reverse-round", _walk(rng, 50, 0.4), False,
                  {"width": 2.0, "joint": "round", "reverse": True, "extent": (0.5, 0.9)}))
    cases.append(("shear-bevel", _walk(rng, 50, 0.4), False,
                  {"width": 2.0, "joint": "bevel", "shear": 0.3}))
    cases.append(("twist-mitre", _walk(rng, 50, 0.4), False,
                  {"width": 2.0, "joint": "mitre", "twist": 0.5}))
    cases.append(("negative-width", _walk(rng, 50, 0.4), False,
                  {"width": -2.0, "joint": "round", "extent": (0.8, 0.5)}))
    cases.append(("closed-sharp-round", _loop(rng, 7, 4.0), True,
                  {"width": 2.5, "joint": "round"}))
    cases.append(("no-folds-round", _walk(rng, 40, 1.5), False,
                  {"width": 3.0, "joint": "round", "nonlocal_folds": False}))
    cases.append(("two-points", np.array([(0.0, 0.0), (3.0, 1.0)]), False,
                  {"width": 1.0, "joint": "round"}))
    cases.append(("straight-runs", np.array([(0, 0), (1, 0), (2, 0), (3, 0), (3, 1), (3, 2),
                                             (4, 3)], float), False,
                  {"width": 0.8, "joint": "bevel"}))
    # gentle turns near each other: no bend is tight, the fold analysis runs all the same
    ang = np.linspace(0.0, np.radians(345.0), 121)
    cases.append(("near-loop-round", 20.0 * np.c_[np.cos(ang), np.sin(ang)], False,
                  {"width": 6.0, "joint": "round"}))
    ang = np.linspace(0.0, np.radians(470.0), 161)
    rad = np.linspace(20.0, 14.0, 161)
    cases.append(("spiral-bevel", np.c_[rad * np.cos(ang), rad * np.sin(ang)], False,
                  {"width": 6.0, "joint": "bevel"}))
    return cases


def _pictures(seed, closed):
    """Random picture points and lines for one case."""
    rng = np.random.default_rng(seed)
    lo, hi = ([0.01, -0.9], [0.99, 0.9]) if closed else ([-0.05, -0.9], [1.05, 0.9])
    uv = rng.uniform(lo, hi, (300, 2))
    a = rng.uniform(lo, hi, (60, 2))
    b = np.clip(a + rng.normal(0, 0.05, (60, 2)) * rng.choice([0.1, 1.0, 6.0], (60, 1)),
                lo, hi)
    b[:-1:3] = a[1::3]  # chains sharing their nodes
    b[5:10, 0] = a[5:10, 0]  # along a rib
    b[10:15, 1] = a[10:15, 1] = 0.0  # along the backbone
    ctrl = np.stack([a, a + (b - a) / 3.0, a + 2.0 * (b - a) / 3.0, b], axis=1)
    return uv, ctrl


def _sample(n):
    """The output vertices kept in the reference file: 300 spread over all ``n``."""
    return np.unique(np.linspace(0, n - 1, 300).astype(np.int64)) if n else np.zeros(0, int)


def _results(index, case):
    """The map, its picture lines and tolerance, and what is compared for one case."""
    name, pts, closed, kw = case
    path = Path.polyline(pts, closed=closed)
    smap = SkeletalMap(path, **kw)
    uv, ctrl = _pictures(1000 + index, closed)
    tol = 0.05 * abs(kw["width"])
    seg, t, x, end = deform_segments(smap, ctrl, np.ones(len(ctrl), bool), tolerance=tol)
    keep = _sample(len(seg))
    return smap, ctrl, tol, {
        "map": smap.map_uv(uv[:, 0], uv[:, 1]), "breaks": smap.breaks(),
        "counts": np.bincount(seg, minlength=len(ctrl)), "t": t[keep], "x": x[keep],
        "end": end, "capped": np.array(smap._cap is not None)}


def _write():
    """Store the results, and what each case exercises (from the map that made them)."""
    out = {}
    for i, case in enumerate(_cases()):
        smap, ctrl, tol, res = _results(i, case)
        out.update({f"{case[0]}/{k}": v for k, v in res.items()})
        taken = []

        def adaptive(smap_, sub, *args, taken=taken):
            taken.append(len(sub))
            return _deform_adaptive(smap_, sub, *args)

        deform_lines(smap, ctrl, tol, 24, adaptive)
        j = smap._j
        out[f"{case[0]}/fallback_lines"] = np.array(sum(taken))
        # segments with a joint whose wedge can reach across the whole segment
        out[f"{case[0]}/wedge_across"] = np.array(int(np.sum(
            (smap._fast["reach"] >= 1.0) & ((j.start_joint >= 0) | (j.end_joint >= 0)))))
    np.savez_compressed(REFERENCE, **out)


@pytest.fixture(scope="module")
def reference():
    with np.load(REFERENCE) as ref:
        return {k: ref[k] for k in ref.files}


@pytest.mark.parametrize("index", range(len(_cases())), ids=[c[0] for c in _cases()])
def test_polyline_maps_match_the_stored_results(index, reference):
    case = _cases()[index]
    name = case[0]
    smap, _, _, res = _results(index, case)
    scale = max(float(np.max(np.abs(smap.path.vertices()))), smap.path.length)
    atol = _TOL * scale
    ref = {k: reference[f"{name}/{k}"] for k in res}
    np.testing.assert_allclose(res["map"], ref["map"], rtol=0, atol=atol)
    np.testing.assert_allclose(res["breaks"], ref["breaks"], rtol=0, atol=_TOL)
    assert bool(res["capped"]) == bool(ref["capped"])
    # the subdivision makes as many vertices on every line (no knot added or lost)...
    assert np.array_equal(res["counts"], ref["counts"])
    # ...and the same ones
    np.testing.assert_allclose(res["t"], ref["t"], rtol=0, atol=_TOL)
    np.testing.assert_allclose(res["x"], ref["x"], rtol=0, atol=atol)
    np.testing.assert_allclose(res["end"], ref["end"], rtol=0, atol=atol)


def test_the_cases_cover_what_they_claim(reference):
    # recorded with the map that made the reference: caps act on every hairpin and
    # nowhere on the gentle paths; some joint outlines reach across a whole segment, with
    # and without caps; some lines go to the general subdivision without caps
    for joint in ("mitre", "bevel", "round"):
        assert bool(reference[f"hairpin-{joint}/capped"])
        assert int(reference[f"hairpin-{joint}/fallback_lines"]) > 0
        assert not bool(reference[f"wavy-{joint}/capped"])
        assert not bool(reference[f"walk-{joint}/capped"])
    assert int(reference["short-bevel/wedge_across"]) > 0
    assert not bool(reference["short-bevel/capped"])
    assert int(reference["no-folds-round/fallback_lines"]) > 0
    assert int(reference["straight-runs/fallback_lines"]) > 0
    assert bool(reference["spiral-bevel/capped"])  # found without a tight bend


if __name__ == "__main__" and "--write" in sys.argv:
    _write()


def _brute_far(px, py, cs, closed, reach, dmax, step):
    """Every pair of chunks, as the fold analysis tests them."""
    i, k = np.triu_indices(len(cs), 1)
    dsc = cs[k] - cs[i]
    if closed:
        dsc = np.minimum(dsc, cs[-1] - dsc)
    dist = np.hypot(px[k] - px[i], py[k] - py[i])
    return bool(np.any((dist <= reach) & (dsc > 2 * dmax) & (dsc > 2 * dist - 3 * step)))


def test_far_chunks_match_every_pair():
    # the blocked search finds a pair near in space and far along the path exactly when
    # one exists: walks, circles and spirals (open and closed), hairpins, waves
    rng = np.random.default_rng(5)
    found = 0
    for trial in range(600):
        kind = trial % 4
        m = int(rng.integers(2, 160))
        dmax = rng.uniform(0.5, 3.0)
        step = 0.5 * dmax
        cs = np.linspace(0, m * step * rng.uniform(0.9, 1.0), m + 1)
        if kind == 0:
            head = np.cumsum(rng.normal(0, rng.uniform(0.05, 1.0), m + 1))
        elif kind == 1:
            head = cs / rng.uniform(0.5, 20.0)
        elif kind == 2:
            head = np.where(cs > cs[-1] / 2, np.pi, 0.0) + rng.normal(0, 0.01, m + 1)
        else:
            head = np.sin(cs / rng.uniform(1, 10)) * rng.uniform(0.5, 3)
        h = cs[1] - cs[0]
        px = np.concatenate([[0], np.cumsum(h * np.cos(head[:-1]))])
        py = np.concatenate([[0], np.cumsum(h * np.sin(head[:-1]))])
        closed = kind == 1 and bool(rng.integers(0, 2))
        if closed:
            px[-1], py[-1] = px[0], py[0]
        reach = rng.uniform(1.5, 3.5) * dmax
        want = _brute_far(px, py, cs, closed, reach, dmax, step)
        found += want
        for block in (2, 6, 9):
            assert any_far_chunks(px, py, cs, closed, reach, dmax, step, block) == want, trial
    assert 100 < found < 500  # both answers are exercised


def test_near_blocks_match_all_pairs():
    # the neighbour search among blocks finds every pair of non-neighbours whose circles
    # come within reach
    rng = np.random.default_rng(8)
    for closed in (False, True):
        cx, cy = np.cumsum(rng.normal(0, 1, (2, 300)), axis=1)
        rad = rng.uniform(0.1, 1.0, 300)
        a, b = np.triu_indices(300, 2)
        if closed:
            a, b = a[300 - (b - a) >= 2], b[300 - (b - a) >= 2]
        near = np.hypot(cx[b] - cx[a], cy[b] - cy[a]) <= 1.5 + rad[a] + rad[b]
        found = _near_blocks(cx, cy, rad, 1.5, closed)
        assert np.sum(near) > 20
        assert sorted(zip(*found, strict=True)) == sorted(zip(a[near], b[near], strict=True))
