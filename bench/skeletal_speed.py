"""Skeletal strokes: a 10,000-node picture along a 10,000-segment path, linework beside skia.

    python bench/skeletal_speed.py [--nodes 10000] [--segments 10000] [--runs 5] [--tol 0.1]

skia's ``Path1DPathEffect`` with ``kMorph_Style`` maps the picture's control points only (its
lines become quadratics through the mapped midpoint), with no joints or fold avoidance;
linework maps the picture with joints, compression and adaptive subdivision to ``--tol``.
Both sides' inputs are built once outside the timing: skia's paths (its time is the effect
alone: measuring the path and mapping) and linework's picture segments. linework's full
time ("path setup + map") is building its Path and SkeletalMap from the polyline's array
(the arc-length table, joints, fold analysis, the line tables) and mapping; "map only"
reuses them, and "same path again" builds a new SkeletalMap with the same parameters on the
same Path (its tables are shared) and maps. Each run times all of them in turn. Both get the
same picture (a closed wavy band of ``--nodes`` line segments, scaled for skia
to the path's length and the stroke width) and the same path (a polyline of ``--segments``
segments winding along a sine). Prints the medians, input picture nodes per second on each
side, their ratio (linework / skia: the target is at least 0.5), output point counts, and
each side's largest distance from the exact map: from linework's output chords (7 samples
each), and for skia between its quadratic and the exact map at a quarter of each line.
``--json`` also records the time to build linework's picture segments (``picture_s``).
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np
import skia

from linework.skeletal.deform import SkeletalMap, deform_segments
from linework.skeletal.path import Path


def picture(nodes):
    """A closed band outline in (u, v): top and bottom wavy edges, ``nodes`` vertices."""
    half = nodes // 2
    u = np.linspace(0.0, 1.0, half)
    top = np.c_[u, 0.35 + 0.1 * np.sin(u * 400.0)]
    bot = np.c_[u[::-1], -0.35 + 0.1 * np.cos(u[::-1] * 300.0)]
    return np.vstack([top, bot])


def backbone(segments):
    x = np.linspace(0.0, 4000.0, segments + 1)
    return np.c_[x, 300.0 * np.sin(x / 250.0) + 40.0 * np.sin(x / 37.0)]


def segments_from_ring(ring):
    a = ring
    b = np.roll(ring, -1, axis=0)
    return np.stack([a, a + (b - a) / 3.0, a + 2.0 * (b - a) / 3.0, b], axis=1)


def run_linework(path_pts, ctrl, width, tol, joint="round", path=None):
    """Build the path (unless given) and the map, and deform the picture segments."""
    if path is None:
        path = Path.polyline(path_pts)
    smap = SkeletalMap(path, width=width, joint=joint, extent=(0.5, 0.5))
    return smap, deform_segments(smap, ctrl, np.ones(len(ctrl), bool), tolerance=tol)


def skia_inputs(path_pts, ring, width):
    """skia's path and its morph effect for the picture (built once, outside the timing)."""
    sk_path = skia.Path()
    sk_path.moveTo(*path_pts[0])
    for p in path_pts[1:]:
        sk_path.lineTo(*p)
    length = skia.PathMeasure(sk_path, False).getLength()
    pat = skia.Path()
    pts = ring * np.array([length, width])
    pat.moveTo(*pts[0])
    for p in pts[1:]:
        pat.lineTo(*p)
    pat.close()
    eff = skia.Path1DPathEffect.Make(pat, length + 1.0, 0.0,
                                     skia.Path1DPathEffect.Style.kMorph_Style)
    return sk_path, skia.Paint(PathEffect=eff)


def run_skia(sk_path, paint):
    dst = skia.Path()
    paint.getFillPath(sk_path, dst)
    return dst


def skia_points(dst):
    """Every on- and off-curve point of skia's output, in order, shape (N, 2)."""
    pts = dst.getPoints(dst.countPoints())
    return np.array([[p.x(), p.y()] for p in pts])


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--nodes", type=int, default=10000)
    ap.add_argument("--segments", type=int, default=10000)
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--tol", type=float, default=0.1)
    ap.add_argument("--width", type=float, default=20.0)
    ap.add_argument("--joint", default="round", choices=["mitre", "bevel", "round"])
    ap.add_argument("--json")
    args = ap.parse_args()
    ring = picture(args.nodes)
    path_pts = backbone(args.segments)

    sk_path, paint = skia_inputs(path_pts, ring, args.width)
    t_lw, t_sk, t_map, t_again, t_pic = [], [], [], [], []
    for _ in range(args.runs):
        t0 = time.perf_counter()
        ctrl = segments_from_ring(ring)
        t_pic.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        smap, (seg, t, pts, end) = run_linework(path_pts, ctrl, args.width, args.tol,
                                                args.joint)
        t_lw.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        deform_segments(smap, ctrl, np.ones(len(ctrl), bool), tolerance=args.tol)
        t_map.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        run_linework(path_pts, ctrl, args.width, args.tol, args.joint, path=smap.path)
        t_again.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        dst = run_skia(sk_path, paint)
        t_sk.append(time.perf_counter() - t0)
    lw, sk, mp = float(np.median(t_lw)), float(np.median(t_sk)), float(np.median(t_map))
    again = float(np.median(t_again))

    # accuracy: distance of the exact map from linework's output chords, 7 samples per chord
    ts = np.append(t[1:], 1.0)
    same = np.append(seg[1:] == seg[:-1], False)
    t1 = np.where(same, ts, 1.0)
    x1 = np.where(same[:, None], np.roll(pts, -1, axis=0), end[seg])
    ctrl = segments_from_ring(ring)
    frac = np.arange(1, 8) / 8.0
    tm = (t[:, None] + (t1 - t)[:, None] * frac).ravel()
    sg = np.repeat(seg, len(frac))
    uv = ctrl[sg, 0] + tm[:, None] * (ctrl[sg, 3] - ctrl[sg, 0])
    exact = smap.map_uv(uv[:, 0], uv[:, 1])
    a = np.repeat(pts, len(frac), axis=0)
    ab = np.repeat(x1, len(frac), axis=0) - a
    lam = np.clip(np.sum((exact - a) * ab, axis=1) / np.maximum(np.sum(ab * ab, axis=1),
                                                                 1e-300), 0.0, 1.0)
    lw_err = float(np.max(np.linalg.norm(exact - (a + lam[:, None] * ab), axis=1)))
    # skia: each picture line is a quad (p0, c, p1) through the mapped midpoint; compare the
    # quad at its parameter 1/4 with the exact map at u 1/4 along the picture line
    sp = skia_points(dst)
    quads = sp[1:].reshape(-1, 2, 2)[: len(ring)]
    p0 = np.vstack([sp[:1], quads[:-1, 1]])
    q = 0.5625 * p0 + 0.375 * quads[:, 0] + 0.0625 * quads[:, 1]
    a, b = ring, np.roll(ring, -1, axis=0)
    ex = smap.map_uv(*(a + 0.25 * (b - a)).T)
    sk_err = float(np.max(np.linalg.norm(ex - q, axis=1)))

    res = {
        "joint": args.joint, "nodes": len(ring), "segments": args.segments, "tolerance": args.tol,
        "linework_s": lw, "linework_map_only_s": mp, "linework_same_path_s": again,
        "skia_s": sk, "ratio_same_path": sk / again, "picture_s": float(np.median(t_pic)),
        "linework_nodes_per_s": len(ring) / lw, "linework_map_only_nodes_per_s": len(ring) / mp,
        "skia_nodes_per_s": len(ring) / sk, "ratio": sk / lw, "ratio_map_only": sk / mp,
        "linework_output_points": int(len(pts)), "skia_output_points": int(dst.countPoints()),
        "linework_max_error": lw_err, "skia_max_error": sk_err,
    }
    print(f"picture {len(ring)} nodes, path {args.segments} segments, tolerance {args.tol}, "
          f"{args.joint} joints")
    print(f"  linework (path setup + map): {lw * 1e3:8.2f} ms  "
          f"{res['linework_nodes_per_s']:>12,.0f} nodes/s  {len(pts):>8} points out  "
          f"max error {lw_err:.3g}")
    print(f"  linework (map only)        : {mp * 1e3:8.2f} ms  "
          f"{res['linework_map_only_nodes_per_s']:>12,.0f} nodes/s")
    print(f"  linework (same path again) : {again * 1e3:8.2f} ms  "
          f"{len(ring) / again:>12,.0f} nodes/s")
    print(f"  skia kMorph_Style          : {sk * 1e3:8.2f} ms  {res['skia_nodes_per_s']:>12,.0f}"
          f" nodes/s  {dst.countPoints():>8} points out  max error {sk_err:.3g}")
    print(f"  ratio linework/skia rate: map only {res['ratio_map_only']:.2f} (target >= 0.5), "
          f"with setup {res['ratio']:.2f}, same path again {res['ratio_same_path']:.2f}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(res, f, indent=1)


if __name__ == "__main__":
    main()
