"""Blender's 38 style modules run by linework, scored against Blender's own strokes.

    python bench/blender_modules.py [--scenes DIR] [--modules NAME ...] [--json OUT]

Each module of the ``bpy`` package's ``styles`` folder runs in-process on the public scenes
``twoballs`` and ``mech`` (``suggestive.py`` on ``twoballs_suggestive`` and
``mech_suggestive``, which have suggestive contours on); one view map is built per scene.
Each drawing is compared with Blender 5.0.1's recorded strokes
(``shared/reference/blender/SCENE__MODULE.json.gz``) by ``shared/reference/compare_strokes.py``:
F at 2 px, precision, recall, stroke counts and lengths, thickness and colour differences.

The summary scores what can be scored: the median F of the deterministic modules; for the
random ones (sketchy chaining, noise, random perturbations: their strokes cannot coincide)
the ratios of stroke count and total length; for the ones that read density maps (which
Blender does not compute on these scenes) the stroke counts on each side. A module that
fails is recorded with its error line and scored F = 0.
"""

from __future__ import annotations

import argparse
import json
import re
import signal
import sys
import tempfile
import time
from pathlib import Path

from common import REFERENCE, blender_python, blender_style, median

from linework.marks.drawing import drawing_from_layers
from linework.scene.load import load_scene
from linework.style.runner import run_style_modules
from linework.viewmap.build import build_viewmap

SCENES = ["twoballs", "mech"]
# suggestive.py draws suggestive contours: it runs on the variants that compute them
SUGGESTIVE_SCENES = {"twoballs": "twoballs_suggestive", "mech": "mech_suggestive"}

# Modules whose strokes depend on random numbers or noise, read off each module's code:
# sketchy chaining (edges chained several times, turning back at line ends), SpatialNoiseShader
# (random displacement), pyPerlinNoise1DShader and the blueprint shaders (random centres,
# radii and corners).
RANDOM = {
    "blueprint_circles": "pyBluePrintCirclesShader (random) + pyPerlinNoise1DShader",
    "blueprint_ellipses": "pyBluePrintEllipsesShader (random) + pyPerlinNoise1DShader",
    "blueprint_squares": "pyBluePrintSquaresShader (random) + pyPerlinNoise1DShader",
    "external_contour_sketchy": "pySketchyChainingIterator + SpatialNoiseShader",
    "qi0_not_external_contour": "SpatialNoiseShader",
    "sequentialsplit_sketchy": "SpatialNoiseShader",
    "sketchy_multiple_parameterization": "pySketchyChainSilhouetteIterator + SpatialNoiseShader",
    "sketchy_topology_broken": "pySketchyChainingIterator + SpatialNoiseShader",
    "sketchy_topology_preserved": "pySketchyChainSilhouetteIterator + SpatialNoiseShader",
}
# Modules that read view-map or causal density (pyDensityUP1D, DensityF1D,
# pyHighViewMapDensityUP1D, pyHighDensityAnisotropyUP1D)
DENSITY = {
    "apriori_density",
    "apriori_and_causal_density",
    "long_anisotropically_dense",
    "uniformpruning_zsort",
    "japanese_bigbrush",
}


def kind_of(module):
    if module in RANDOM:
        return "random"
    if module in DENSITY:
        return "density"
    return "deterministic"


class ModuleTimeout(Exception):
    pass


def _on_alarm(signum, frame):
    raise ModuleTimeout("timed out")


def error_line(exc):
    """The first line of an exception's message, with its type when that is not a StyleError."""
    text = str(exc).strip().splitlines()
    # an ImportError's message ends with the module's file: the module's name says enough
    first = re.sub(r" \(/[^()]*\.py\)$", "", text[0]) if text else ""
    name = type(exc).__name__
    return first if name == "StyleError" else f"{name}: {first}"


def run_one(vm, style, ref, tol, seed, timeout, compare):
    """Run one module on a built view map and score it; a result row (dict)."""
    row = {"ran": "yes", "error": None}
    t0 = time.perf_counter()
    old = signal.signal(signal.SIGALRM, _on_alarm)
    signal.alarm(int(timeout))
    try:
        layers, _ = run_style_modules(vm, [str(style)], seed=seed)
        drawing = drawing_from_layers(vm.width, vm.height, layers)
        text = drawing.to_json()
    except Exception as exc:  # a module may fail anyhow: record it and go on
        row["ran"] = "no"
        row["error"] = error_line(exc).replace(f"{style.parent}/", "")
        text = None
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)
    row["time_s"] = time.perf_counter() - t0
    if text is None:
        row.update(f=0.0, precision=0.0, recall=0.0)
        return row
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
        f.write(text)
        ours = Path(f.name)
    try:
        row.update(compare(str(ref), str(ours), tol))
    finally:
        ours.unlink(missing_ok=True)
    return row


def fmt(v, spec):
    return "-" if v is None else format(v, spec)


def print_table(rows):
    head = (
        f"{'scene':20} {'module':34} {'ran':4} {'F':>6} {'P':>6} {'R':>6} "
        f"{'strokes':>9} {'length':>13} {'thkMAD':>6} {'colMAD':>6} {'time':>6}"
    )
    print(head)
    print("-" * len(head))
    for r in rows:
        strokes = f"{r.get('cand_strokes', '-')}/{r.get('ref_strokes', '-')}"
        if "cand_length" in r:
            length = f"{r['cand_length']:.0f}/{r['ref_length']:.0f}"
        else:
            length = "-"
        print(
            f"{r['scene']:20} {r['module']:34} {r['ran']:4} {r['f']:6.3f} "
            f"{r['precision']:6.3f} {r['recall']:6.3f} {strokes:>9} {length:>13} "
            f"{fmt(r.get('thickness_mad'), '6.2f'):>6} {fmt(r.get('color_mad'), '6.3f'):>6} "
            f"{r['time_s']:6.1f}"
        )
    failed = [r for r in rows if r["error"]]
    if failed:
        print("\nerrors:")
        for r in failed:
            print(f"  {r['scene']}/{r['module']}: {r['error']}")


def ratio(a, b):
    return None if not b else a / b


def summary(rows):
    """The summary the benchmark reports, as a dict (also printed)."""
    out = {}
    det = [r for r in rows if r["kind"] == "deterministic"]
    ran = [r for r in det if r["error"] is None]
    out["deterministic"] = {
        "modules": sorted({r["module"] for r in det}),
        "median_f": median([r["f"] for r in det]) if det else None,
        "median_f_of_those_that_ran": median([r["f"] for r in ran]) if ran else None,
        "ran": f"{len(ran)}/{len(det)}",
        "per_scene": {
            s: median([r["f"] for r in det if r["scene"] == s])
            for s in sorted({r["scene"] for r in det})
        },
    }
    out["random"] = [
        {
            "scene": r["scene"],
            "module": r["module"],
            "why": RANDOM[r["module"]],
            "ran": r["ran"],
            "strokes_ratio": ratio(r.get("cand_strokes", 0), r.get("ref_strokes", 0)),
            "length_ratio": ratio(r.get("cand_length", 0.0), r.get("ref_length", 0.0)),
        }
        for r in rows
        if r["kind"] == "random"
    ]
    out["density"] = [
        {
            "scene": r["scene"],
            "module": r["module"],
            "ran": r["ran"],
            "strokes_ours": r.get("cand_strokes"),
            "strokes_blender": r.get("ref_strokes"),
        }
        for r in rows
        if r["kind"] == "density"
    ]
    d = out["deterministic"]
    print(
        f"\ndeterministic modules ({len(d['modules'])}, ran {d['ran']}): median F at 2 px "
        f"{fmt(d['median_f'], '.3f')} (failures as 0), "
        f"{fmt(d['median_f_of_those_that_ran'], '.3f')} over those that ran; per scene: "
        + ", ".join(f"{s} {fmt(v, '.3f')}" for s, v in d["per_scene"].items())
    )
    print("random modules: stroke count and total length, ours / Blender's")
    for r in out["random"]:
        print(
            f"  {r['scene']:20} {r['module']:34} strokes {fmt(r['strokes_ratio'], '5.2f')}  "
            f"length {fmt(r['length_ratio'], '5.2f')}  ({r['why']})"
        )
    print("density modules: strokes, ours / Blender's")
    for r in out["density"]:
        print(
            f"  {r['scene']:20} {r['module']:34} {fmt(r['strokes_ours'], 'd')} / "
            f"{fmt(r['strokes_blender'], 'd')}"
        )
    return out


def main():
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--scenes", type=Path, default=Path("/work/ref/scenes"))
    ap.add_argument("--modules", nargs="*", help="module names (default: all 38)")
    ap.add_argument("--names", nargs="*", default=SCENES, help="scenes (default: %(default)s)")
    ap.add_argument("--json", type=Path, help="write the rows and the summary here")
    ap.add_argument("--tol", type=float, default=2.0)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--timeout", type=float, default=300.0, help="seconds per module run")
    ap.add_argument("--bpy-python", help="Python of the environment with bpy (finds styles)")
    args = ap.parse_args()

    bpy = blender_python(args.bpy_python)
    if bpy is None:
        sys.exit("no Python with bpy found: pass --bpy-python or set LINEWORK_BPY_PYTHON")
    styles_dir = blender_style(bpy, "qi0.py").parent
    styles = {p.stem: p for p in sorted(styles_dir.glob("*.py"))}
    wanted = [m.removesuffix(".py") for m in args.modules] if args.modules else list(styles)
    unknown = [m for m in wanted if m not in styles]
    if unknown:
        sys.exit(f"unknown modules: {', '.join(unknown)} (in {styles_dir})")

    sys.path.insert(0, str(REFERENCE))
    from compare_strokes import compare

    # which scene each module runs on
    jobs = {}
    for base in args.names:
        for m in wanted:
            scene = SUGGESTIVE_SCENES.get(base, base) if m == "suggestive" else base
            jobs.setdefault(scene, []).append(m)

    rows = []
    for scene, modules in jobs.items():
        t0 = time.perf_counter()
        vm = build_viewmap(load_scene(str(args.scenes / f"{scene}.json")))
        print(f"# {scene}: view map in {time.perf_counter() - t0:.1f} s", file=sys.stderr)
        for m in modules:
            ref = REFERENCE / "blender" / f"{scene}__{m}.json.gz"
            row = {"scene": scene, "module": m, "kind": kind_of(m)}
            if not ref.exists():
                row.update(ran="no", error=f"no reference {ref.name}", f=0.0, precision=0.0)
                row.update(recall=0.0, time_s=0.0)
            else:
                row.update(run_one(vm, styles[m], ref, args.tol, args.seed, args.timeout, compare))
            print(f"#   {m}: {row['ran']} F={row['f']:.3f} {row['time_s']:.1f} s", file=sys.stderr)
            rows.append(row)

    print_table(rows)
    out = summary(rows)
    if args.json:
        args.json.write_text(json.dumps({"rows": rows, "summary": out}, indent=1))


if __name__ == "__main__":
    main()
