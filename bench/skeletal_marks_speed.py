"""Skeletal marks: the mech scene with a skeletal mark on every stroke beside plain marks.

    python bench/skeletal_marks_speed.py [--scene /work/ref/scenes/mech.json] [--runs 5]
        [--definition taper] [--fit stretch] [--repeat 24] [--style STYLE.py]

The scene's view map is built and the style module (the default style unless ``--style``)
run once; the drawing is then rendered to PNG and to SVG with plain marks and again with
every stroke's ``mark`` set to the skeletal ``--definition`` (what ``SkeletalStrokeShader``
sets), plain and skeletal calls interleaved. Prints the medians of ``--runs`` of each, the
skeletal / plain ratio per format (issue 6's target: at most 3) and the median of that ratio
call by call ("paired").
"""

from __future__ import annotations

import argparse
import copy
import statistics
import time

from linework.marks.drawing import drawing_from_layers
from linework.marks.raster import render_png
from linework.marks.svg import drawing_to_svg
from linework.scene.load import load_scene
from linework.style.runner import run_style_modules
from linework.viewmap.build import build_viewmap


def median_times(fns, runs):
    """Median wall time of ``runs`` calls of each of ``fns``, interleaved (after a warm-up
    call of each), so that a machine's changing load falls on all of them alike; and the
    median of the second's time over the first's, call by call (the two calls of a round run
    back to back, under the same load: steadier on a busy machine)."""
    for fn in fns:
        fn()
    times = [[] for _ in fns]
    for _ in range(runs):
        for fn, out in zip(fns, times, strict=True):
            t0 = time.perf_counter()
            fn()
            out.append(time.perf_counter() - t0)
    paired = statistics.median(b / a for a, b in zip(times[0], times[1], strict=True))
    return [statistics.median(t) for t in times], paired


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scene", default="/work/ref/scenes/mech.json")
    p.add_argument("--style", default=None)
    p.add_argument("--runs", type=int, default=5)
    p.add_argument("--definition", default="taper")
    p.add_argument("--fit", default="stretch", choices=("stretch", "repeat"))
    p.add_argument("--repeat", type=float, default=24.0)
    args = p.parse_args(argv)

    from linework.cli import _default_style

    vm = build_viewmap(load_scene(args.scene))
    layers, _ = run_style_modules(vm, [args.style or _default_style()])
    plain = drawing_from_layers(vm.width, vm.height, layers)
    skeletal = copy.deepcopy(plain)
    mark = {"type": "skeletal", "definition": args.definition, "fit": args.fit,
            "colorize": "tints"}  # fmt: skip
    if args.fit == "repeat":
        mark["repeat"] = args.repeat
    for layer in skeletal.layers:
        for s in layer.strokes:
            s.mark = dict(mark)
    n_vertices = sum(len(s.points) for layer in plain.layers for s in layer.strokes)
    print(f"{args.scene}: {plain.n_strokes} strokes, {n_vertices} vertices, "
          f"{plain.width}x{plain.height}; mark {mark}")  # fmt: skip
    print(f"{'':10}{'plain':>10}{'skeletal':>10}{'ratio':>8}{'paired':>8}")
    for name, fn in (("PNG", render_png), ("SVG", drawing_to_svg)):
        (t_plain, t_skel), paired = median_times(
            [lambda fn=fn: fn(plain), lambda fn=fn: fn(skeletal)], args.runs)
        print(f"{name:10}{t_plain * 1e3:>8.1f}ms{t_skel * 1e3:>8.1f}ms{t_skel / t_plain:>7.2f}x"
              f"{paired:>7.2f}x")  # fmt: skip


if __name__ == "__main__":
    main()
