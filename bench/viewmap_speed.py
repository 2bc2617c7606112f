"""View-map speed and memory on the blob scenes, beside Blender's Freestyle.

    python bench/viewmap_speed.py --scenes SCENES_DIR [--runs 5] [--blender BPY_PYTHON]

SCENES_DIR holds the public scenes (``shared/reference/make_scenes.py SCENES_DIR``). Each
linework run is a fresh process (medians of ``--runs``); Blender, where ``bpy`` is installed,
runs its own ``qi0.py`` once per scene through the reference recorder, and its stage timings
are read from its log. Prints a table of medians and the ratios the targets are set on:

- ``features + viewmap`` against Blender's Feature lines + ViewMap building (target ≥ 3×),
- ``prepare + features + viewmap`` against Mesh cleaning + WEdge building + Feature lines +
  ViewMap building (target ≥ 2×),
- growth from blob7 to blob8 (target ≤ 4.5, the face-count ratio being 4),
- peak memory on blob8 (target ≤ half of Blender's).
"""

from __future__ import annotations

import argparse
import json
import tempfile
from pathlib import Path

from common import blender_python, blender_style, median, run_blender, run_linework_child


def main():
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--scenes", required=True, type=Path)
    ap.add_argument("--names", nargs="*", default=["blob5", "blob6", "blob7", "blob8"])
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--blender", help="python of a virtual environment with bpy")
    ap.add_argument("--json", type=Path, help="also write the results here")
    args = ap.parse_args()

    bpy = blender_python(args.blender)
    results = {}
    for name in args.names:
        scene = args.scenes / f"{name}.json"
        runs = [run_linework_child(scene) for _ in range(args.runs)]
        lw = {k: median([r[k] for r in runs]) for k in runs[0]}
        lw["fv"] = median([r["features"] + r["viewmap"] for r in runs])
        lw["pfv"] = median([r["prepare"] + r["features"] + r["viewmap"] for r in runs])
        row = {"linework": lw}
        if bpy:
            with tempfile.TemporaryDirectory() as tmp:
                bl = run_blender(bpy, scene, blender_style(bpy, "qi0.py"), Path(tmp) / "out.json")
            bl["fv"] = bl["feature_lines"] + bl["viewmap_building"]
            bl["pfv"] = bl["mesh_cleaning"] + bl["wedge_building"] + bl["fv"]
            row["blender"] = bl
            row["ratio_fv"] = bl["fv"] / lw["fv"]
            row["ratio_pfv"] = bl["pfv"] / lw["pfv"]
            row["memory_ratio"] = (
                lw["peak_rss_mb"] / bl["peak_rss_mb"] if "peak_rss_mb" in bl else None
            )
        results[name] = row

    cols = ["load", "prep", "feat", "vmap", "f+v", "p+f+v"]
    head = f"{'scene':8} " + " ".join(f"{c:>6}" for c in cols) + f" {'RSS MB':>7}"
    if bpy:
        head += " | " + " ".join(f"{c:>6}" for c in ["B f+v", "B 4st"]) + f" {'B RSS':>7}"
        head += " | " + " ".join(f"{c:>6}" for c in ["x f+v", "x pfv"]) + f" {'mem':>5}"
    print(head)
    for name, row in results.items():
        lw = row["linework"]
        line = (
            f"{name:8} {lw['load']:6.3f} {lw['prepare']:6.3f} {lw['features']:6.3f} "
            f"{lw['viewmap']:6.3f} {lw['fv']:6.3f} {lw['pfv']:6.3f} {lw['peak_rss_mb']:7.0f}"
        )
        if "blender" in row:
            bl = row["blender"]
            mem = row["memory_ratio"]
            bl_rss = bl.get("peak_rss_mb", float("nan"))
            mem = mem if mem else float("nan")
            line += f" | {bl['fv']:6.3f} {bl['pfv']:6.3f} {bl_rss:7.0f}"
            line += f" | {row['ratio_fv']:6.2f} {row['ratio_pfv']:6.2f} {mem:5.2f}"
        print(line)
    if "blob7" in results and "blob8" in results:
        a, b = results["blob7"]["linework"], results["blob8"]["linework"]
        growth_fv, growth_pfv = b["fv"] / a["fv"], b["pfv"] / a["pfv"]
        print(f"growth blob8/blob7: f+v {growth_fv:.2f}, p+f+v {growth_pfv:.2f} (faces 4.00)")
    if args.json:
        args.json.write_text(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()
