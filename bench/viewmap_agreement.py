"""Agreement of linework's view map with Blender's Freestyle and with the ray-cast truth.

    python bench/viewmap_agreement.py --scenes SCENES_DIR [--tol 2]

For each public scene, the QI-0 ViewEdges of linework's view map are scored (F at 2 px,
``shared/reference/compare_strokes.py``) against the strokes Blender's ``qi0.py`` drew on the
same scene (stored in ``shared/reference/blender/``), and both linework's and Blender's lines
against the ground truth of ``shared/reference/truth.py``. Targets: F ≥ 0.97 against Blender on
torus, mech, nut, twoballs, bunny and blob6_smooth; against the truth, no worse than Blender
less 0.01 anywhere, and F ≥ 0.95 on mech_smooth.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import sys
import tempfile
from pathlib import Path

from common import REFERENCE

from linework.scene.load import load_scene
from linework.viewmap.build import build_viewmap
from linework.viewmap.export import viewmap_to_dict

SCENES = ["torus", "mech", "nut", "twoballs", "bunny", "blob6_smooth", "mech_smooth"]


def truth_f(truth, scene, strokes, qi0):
    argv = ["truth.py", str(scene), str(strokes)] + (["--qi0"] if qi0 else [])
    old, sys.argv = sys.argv, argv
    buf = io.StringIO()
    try:
        with contextlib.redirect_stdout(buf):
            truth.main()
    finally:
        sys.argv = old
    return json.loads(buf.getvalue())["f"]


def main():
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--scenes", required=True, type=Path)
    ap.add_argument("--names", nargs="*", default=SCENES)
    ap.add_argument("--tol", type=float, default=2.0)
    args = ap.parse_args()
    sys.path.insert(0, str(REFERENCE))
    import compare_strokes
    import truth

    head = f"{'scene':14} {'F vs Blender':>12} {'P':>6} {'R':>6}"
    print(head + f" | {'truth: linework':>15} {'Blender':>8}")
    with tempfile.TemporaryDirectory() as tmp:
        for name in args.names:
            scene = args.scenes / f"{name}.json"
            ref = REFERENCE / "blender" / f"{name}__qi0.json.gz"
            ours = Path(tmp) / f"{name}.json"
            ours.write_text(json.dumps(viewmap_to_dict(build_viewmap(load_scene(str(scene))))))
            c = compare_strokes.compare(str(ref), str(ours), args.tol, qi0=True)
            t_lw = truth_f(truth, scene, ours, qi0=True)
            t_bl = truth_f(truth, scene, ref, qi0=False)
            print(
                f"{name:14} {c['f']:12.4f} {c['precision']:6.3f} {c['recall']:6.3f} | "
                f"{t_lw:15.4f} {t_bl:8.4f}"
            )


if __name__ == "__main__":
    main()
