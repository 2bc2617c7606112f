"""A whole render, end to end: linework's command line beside Blender's Freestyle render.

    python bench/render_end_to_end.py --scenes SCENES_DIR [--scene blob7] [--runs 3]
                                      [--blender BPY_PYTHON]

linework: ``linework render SCENE.json -s qi0.py -o out.png`` in a fresh process, Blender's
own ``qi0.py`` taken from its place in the ``bpy`` package, timed from the process start to
the PNG on disk. Blender: the reference recorder (``shared/reference/blender_freestyle.py``),
which loads the scene, builds the view map, makes the strokes and renders them with Cycles,
timed the same way. The runs alternate (linework, Blender, linework, …) so that the machine's
load falls on both alike. Prints the medians and their ratio (target: linework at least 5×
faster).
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from common import REFERENCE, blender_python, blender_style, median


def timed(cmd):
    """Wall seconds of one command, which must succeed."""
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, capture_output=True)
    return time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--scenes", required=True, type=Path)
    ap.add_argument("--scene", default="blob7")
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--blender", help="python of a virtual environment with bpy")
    args = ap.parse_args()

    bpy = blender_python(args.blender)
    if bpy is None:
        raise SystemExit("Blender's bpy is needed for the side-by-side run (--blender)")
    style = blender_style(bpy, "qi0.py")
    scene = args.scenes / f"{args.scene}.json"
    linework = shutil.which("linework") or str(Path(sys.executable).with_name("linework"))
    ours, theirs = [], []
    with tempfile.TemporaryDirectory() as tmp:
        out_png, out_json = Path(tmp) / "out.png", Path(tmp) / "blender.json"
        for _ in range(args.runs):
            ours.append(timed([linework, "render", str(scene), "-s", str(style),
                               "-o", str(out_png)]))  # fmt: skip
            theirs.append(timed([bpy, str(REFERENCE / "blender_freestyle.py"), str(scene),
                                 str(style), str(out_json)]))  # fmt: skip
    a, b = median(ours), median(theirs)
    print(f"{args.scene}: linework render {a:.2f} s (runs {', '.join(f'{x:.2f}' for x in ours)})")
    print(f"{args.scene}: Blender render  {b:.2f} s (runs {', '.join(f'{x:.2f}' for x in theirs)})")
    print(f"ratio Blender / linework: {b / a:.2f} (target >= 5)")


if __name__ == "__main__":
    main()
