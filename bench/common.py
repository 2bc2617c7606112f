"""Helpers shared by the benchmarks: locating the reference material, timing, medians."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SHARED = Path(os.environ.get("LINEWORK_SHARED", ROOT.parent / "shared"))
REFERENCE = SHARED / "reference"

BLENDER_STAGES = {
    "Mesh cleaning": "mesh_cleaning",
    "WEdge building": "wedge_building",
    "Feature lines": "feature_lines",
    "ViewMap building": "viewmap_building",
    "Strokes generation": "strokes_generation",
    "Stroke rendering": "stroke_rendering",
}

# a child process builds one view map and reports its stage timings and peak memory
CHILD = r"""
import json, resource, sys, time
from linework.scene.load import load_scene
from linework.viewmap.build import build_viewmap
t0 = time.perf_counter()
vm = build_viewmap(load_scene(sys.argv[1]))
out = dict(vm.timings)
out["total"] = time.perf_counter() - t0
out["peak_rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
out["fedges"] = vm.n_fedges
out["viewedges"] = vm.n_viewedges
print("LW_CHILD " + json.dumps(out))
"""


def run_linework_child(scene):
    """Build the view map of ``scene`` in a fresh process; its timings and peak RSS."""
    proc = subprocess.run(
        [sys.executable, "-c", CHILD, str(scene)], capture_output=True, text=True, check=True
    )
    line = next(x for x in proc.stdout.splitlines() if x.startswith("LW_CHILD "))
    return json.loads(line[len("LW_CHILD ") :])


def blender_python(explicit=None):
    """The Python of a virtual environment with ``bpy`` installed, or None."""
    candidates = [explicit, os.environ.get("LINEWORK_BPY_PYTHON"), "/work/ref/bpy-env/bin/python"]
    for c in candidates:
        if c and Path(c).exists():
            return c
    return None


def blender_style(bpy_python, name):
    """Path of one of Blender's own style modules inside the bpy package."""
    site = Path(bpy_python).parents[1] / "lib"
    hits = sorted(site.glob(f"python3*/site-packages/bpy/*/scripts/freestyle/styles/{name}"))
    if not hits:
        raise FileNotFoundError(f"{name} not found under {site}")
    return hits[0]


def run_blender(bpy_python, scene, style, out_json):
    """Run Blender's Freestyle through the reference recorder; its stage timings and RSS."""
    cmd = [
        bpy_python,
        str(REFERENCE / "blender_freestyle.py"),
        str(scene),
        str(style),
        str(out_json),
    ]
    time_bin = "/usr/bin/time"
    prefix = [time_bin, "-v"] if Path(time_bin).exists() else []
    proc = subprocess.run(prefix + cmd, capture_output=True, text=True, check=True)
    stages = {}
    for line in proc.stdout.splitlines():
        m = re.match(r"\s*([A-Za-z ]+?)\s*:\s*([0-9.]+)\s*$", line)
        if m and m.group(1) in BLENDER_STAGES:
            stages[BLENDER_STAGES[m.group(1)]] = float(m.group(2))
    m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", proc.stderr)
    if m:
        stages["peak_rss_mb"] = int(m.group(1)) / 1024.0
    return stages


def median(values):
    v = sorted(values)
    n = len(v)
    return v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2])
