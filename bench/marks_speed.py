"""Mark back-end speed: 10,000 random strokes of 50 vertices, one colour each, at 2000x2000.

Times (medians of ``--runs``) drawing the strokes (outlines with round joins, filled
antialiased with skia), writing PNG (a fast zlib level), writing SVG (filled outlines), and a
plain skia baseline drawing the same polylines as constant-width stroked paths (skia's own
stroker, no media, no per-vertex thickness). Targets (issue 4): draw < 1 s, PNG < 1.5 s, SVG
< 1 s.

The cost of stroke textures: ``--textured N`` strokes of the same kind (1,000 by default; 0
skips it) drawn, written to SVG and to PDF, once plain and once with the pencil texture; the
difference per stroke is what a texture costs (raster: a mesh per stroke; SVG and PDF: a mask
image per stroke, PNG-compressed).

Optionally (``--travel DRAWING.json``, a Drawing written by ``linework render -o x.json``) it
reports the pen-up travel of ``--svg-centerlines`` before and after merging and ordering.

    python bench/marks_speed.py [--runs 5] [--strokes 10000] [--textured 1000]
                                [--travel drawing.json]
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import numpy as np
import skia

from linework.marks.drawing import Drawing, DrawingLayer, DrawingStroke
from linework.marks.pdf import render_pdf
from linework.marks.raster import draw_drawing, render_png
from linework.marks.svg import centerline_travel, drawing_to_svg


def random_drawing(n_strokes=10_000, n_vertices=50, size=2000, seed=0):
    """Smooth random walks of ``n_vertices`` vertices, widths 0.5-4 px, one colour each."""
    rng = np.random.default_rng(seed)
    strokes = []
    for _ in range(n_strokes):
        heading = rng.uniform(0, 2 * np.pi) + np.cumsum(rng.normal(0, 0.25, n_vertices))
        step = rng.uniform(2, 8)
        pts = np.cumsum(np.column_stack([np.cos(heading), np.sin(heading)]) * step, axis=0)
        pts += rng.uniform(0, size, 2)
        half = rng.uniform(0.25, 2.0)
        colour = rng.uniform(0, 1, 3)
        strokes.append(
            DrawingStroke(
                pts,
                np.full((n_vertices, 2), half),
                np.tile(colour, (n_vertices, 1)),
                np.ones(n_vertices),
                np.ones(n_vertices, bool),
            )
        )
    return Drawing(size, size, [DrawingLayer("random", strokes)])


def draw(drawing):
    surface = skia.Surface(drawing.width, drawing.height)
    canvas = surface.getCanvas()
    canvas.clear(skia.ColorBLACK)
    draw_drawing(canvas, drawing, 1.0, inverted=True)
    surface.makeImageSnapshot()  # make sure the raster work is done
    return surface


def baseline(drawing):
    """Plain skia: each polyline stroked at its constant width, source-over, antialiased."""
    h = drawing.height
    surface = skia.Surface(drawing.width, h)
    canvas = surface.getCanvas()
    canvas.clear(skia.ColorWHITE)
    paint = skia.Paint(AntiAlias=True, Style=skia.Paint.kStroke_Style)
    paint.setStrokeJoin(skia.Paint.kRound_Join)
    for s in drawing.layers[0].strokes:
        path = skia.Path()
        path.addPoly([skia.Point(x, h - y) for x, y in s.points.tolist()], False)
        r, g, b = s.color[0].tolist()
        paint.setColor4f(skia.Color4f(r, g, b, 1.0))
        paint.setStrokeWidth(float(s.thickness[0].sum()))
        canvas.drawPath(path, paint)
    surface.makeImageSnapshot()
    return surface


def median_time(fn, runs):
    """Medians of wall time and of this process's CPU time (the CPU time is what the step
    costs when other processes share the cores; everything here runs on one thread)."""
    wall, cpu = [], []
    for _ in range(runs):
        t0, c0 = time.perf_counter(), time.process_time()
        fn()
        wall.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    return statistics.median(wall), statistics.median(cpu)


def texture_costs(n, runs, texture="pencil"):
    """Print the time and output size of ``n`` strokes, plain and textured, per format."""
    plain = random_drawing(n, seed=1)
    textured = random_drawing(n, seed=1)
    for s in textured.layers[0].strokes:
        s.texture = texture
    steps = (
        ("draw", lambda d: draw(d), None),
        ("SVG", lambda d: drawing_to_svg(d), len),
        ("PDF", lambda d: render_pdf(d), len),
    )
    print(f"\n{n} strokes x 50 vertices, plain and with the {texture} texture, medians of {runs}")
    print(f"{'step':<6} {'plain s':>8} {'textured s':>11} {'ms / stroke':>12} {'plain MB':>9} "
          f"{'textured MB':>12}")  # fmt: skip
    for name, fn, size in steps:
        cpu = {"plain": [], "textured": []}
        for _ in range(runs):  # interleaved: both see the same load on the shared cores
            for key, d in (("plain", plain), ("textured", textured)):
                cpu[key].append(median_time(lambda d=d, fn=fn: fn(d), 1)[1])
        cpu_p, cpu_t = statistics.median(cpu["plain"]), statistics.median(cpu["textured"])
        mb = (f"{size(fn(plain)) / 1e6:>9.2f} {size(fn(textured)) / 1e6:>12.2f}" if size
              else f"{'-':>9} {'-':>12}")  # fmt: skip
        print(f"{name:<6} {cpu_p:>8.3f} {cpu_t:>11.3f} {(cpu_t - cpu_p) / n * 1e3:>12.2f} {mb}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--strokes", type=int, default=10_000)
    ap.add_argument("--textured", type=int, default=1000, help="strokes for the texture costs")
    ap.add_argument("--travel", help="a Drawing .json: report the plotter pen travel")
    args = ap.parse_args(argv)

    d = random_drawing(args.strokes)
    rows = [
        ("draw (linework)", median_time(lambda: draw(d), args.runs), 1.0),
        ("PNG (draw + encode, level 1)", median_time(lambda: render_png(d), args.runs), 1.5),
        ("SVG (filled outlines)", median_time(lambda: drawing_to_svg(d), args.runs), 1.0),
        ("baseline: skia stroked polylines", median_time(lambda: baseline(d), args.runs), None),
    ]
    base_wall, base_cpu = rows[-1][1]
    print(f"{args.strokes} strokes x 50 vertices at 2000x2000, medians of {args.runs}")
    print(f"{'step':<34} {'wall s':>7} {'cpu s':>7} {'target s':>9} {'cpu / baseline':>15}")
    for name, (wall, cpu), target in rows:
        tgt = f"{target:.1f}" if target else "-"
        print(f"{name:<34} {wall:>7.3f} {cpu:>7.3f} {tgt:>9} {cpu / base_cpu:>15.2f}")
    del base_wall

    if args.textured:
        texture_costs(args.textured, args.runs)

    if args.travel:
        with open(args.travel, encoding="utf-8") as f:
            real = Drawing.from_dict(json.load(f))
        before, after = centerline_travel(real)
        print(
            f"pen-up travel of {args.travel} ({real.n_strokes} strokes): {before:.0f} px in "
            f"drawing order, {after:.0f} px merged and ordered ({after / max(before, 1e-9):.1%})"
        )


if __name__ == "__main__":
    main()
