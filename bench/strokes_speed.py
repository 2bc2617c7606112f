"""Strokes generation speed: Blender's own style modules on one scene, linework beside Blender.

    python bench/strokes_speed.py --scenes SCENES_DIR [--scene blob7] [--runs 3]
                                  [--modules qi0 cartoon ...] [--blender BPY_PYTHON] [--json OUT]

For each module, linework's time is the median of ``--runs`` runs of all of it (select,
chain, split, sort, create with the shaders) on a view map built once; its first run is
printed too (the view map's lookup tables that style modules share are made on first use,
and the modules before it in the list may have made them). Blender's is the "Strokes
generation" stage its Freestyle prints, from one run through the reference recorder. Prints
both, their ratio (Blender / linework: above 1 means linework is faster) and the geometric
mean of the ratios (target ≥ 1).
"""

from __future__ import annotations

import argparse
import json
import math
import tempfile
import time
from pathlib import Path

from common import blender_python, blender_style, median, run_blender

from linework.errors import LineworkError
from linework.scene.load import load_scene
from linework.style.runner import run_style_modules
from linework.viewmap.build import build_viewmap


def main():
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--scenes", required=True, type=Path)
    ap.add_argument("--scene", default="blob7")
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--modules", nargs="*")
    ap.add_argument("--blender", help="python of a virtual environment with bpy")
    ap.add_argument("--json", type=Path)
    args = ap.parse_args()

    bpy = blender_python(args.blender)
    if bpy is None:
        raise SystemExit("Blender's bpy is needed for the side-by-side run (--blender)")
    styles_dir = blender_style(bpy, "qi0.py").parent
    names = args.modules or sorted(p.stem for p in styles_dir.glob("*.py"))
    scene_path = args.scenes / f"{args.scene}.json"
    vm = build_viewmap(load_scene(str(scene_path)))
    rows = {}
    print(f"{'module':38} {'linework s':>10} {'first s':>10} {'Blender s':>10} {'ratio':>7}")
    for name in names:
        style = styles_dir / f"{name}.py"
        times, error = [], None
        for _ in range(args.runs):
            t0 = time.perf_counter()
            try:
                run_style_modules(vm, [str(style)])
            except LineworkError as exc:
                error = str(exc).splitlines()[0]
                break
            times.append(time.perf_counter() - t0)
        with tempfile.TemporaryDirectory() as tmp:
            try:
                bl = run_blender(bpy, scene_path, style, Path(tmp) / "out.json")
            except Exception as exc:  # Blender's failure is reported, not hidden
                bl = {"error": str(exc)}
        ours = median(times) if times else None
        theirs = bl.get("strokes_generation")
        ratio = theirs / ours if ours and theirs else None
        first = times[0] if times else None
        rows[name] = {"linework": ours, "first": first, "blender": theirs, "ratio": ratio,
                      "error": error}  # fmt: skip
        fmt = lambda v, w: f"{v:{w}.4f}" if v is not None else f"{'-':>{w}}"  # noqa: E731
        print(f"{name:38} {fmt(ours, 10)} {fmt(first, 10)} {fmt(theirs, 10)} {fmt(ratio, 7)} "
              f"{error or ''}")
    ratios = [r["ratio"] for r in rows.values() if r["ratio"]]
    if ratios:
        gm = math.exp(sum(math.log(r) for r in ratios) / len(ratios))
        print(f"geometric mean of Blender/linework over {len(ratios)} modules: {gm:.2f}")
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
