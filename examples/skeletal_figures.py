"""Anchoring, higher-order and recursive skeletal strokes: Figs 6, 7, 9, 10 and 16 of Hsu & Lee.

Writes, in docs/skeletal/ (or OUTDIR), an SVG and a PNG of each:

* fig6_anchoring: zeroth-order anchoring. A face whose pupils and the right halves of its
  eyes are anchored to the end of the stroke and the rest to its start (the eyes bulge as the
  stroke gets longer), and an arrow whose head and feathers keep their shape, against the
  same arrow unanchored.
* fig7_head: the starter head (second-order anchoring) at several path lengths: it turns
  instead of stretching; the same picture without anchoring below.
* fig9_deferred_flattened: a square and eight brush strokes as one definition, applied along
  a curve deferred (the default) and flattened.
* fig10_recursive: the Sierpinski triangle (self x 3) and the flowering plant (self x 2 and
  two polygons, five levels, an anchored flower at the last), escape-time and measured.
* fig16_cube: the cube (second-order anchoring from instances at 1, 1.5 and 2) whose face is
  the sub-stroke 'cubeface', whose eyes are anchored sub-strokes 'eye': cube length and eye
  length are two independent controls.

Run from anywhere: ``python examples/skeletal_figures.py [OUTDIR] [--only fig6,fig7,...]``.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

from linework.skeletal import (
    Anchoring,
    AnchorPart,
    PictureItem,
    Recursion,
    StrokeDefinition,
)
from linework.skeletal.context import DrawingContext, write_page
from linework.skeletal.definition import _subpaths_from_d
from linework.skeletal.starter import CUBE_VIEWS, EYE_VIEWS, HEAD_VIEWS, _cubeface
from linework.skeletal.starter import starter_definition as starter
from linework.skeletal.substroke import SubStroke

ROOT = Path(__file__).resolve().parents[1]


def _item(d, fill, **kw):
    return PictureItem(_subpaths_from_d(d), fill=fill, **kw)


def _ellipse(cx, cy, rx, ry=None):
    ry = rx if ry is None else ry
    return (f"M{cx + rx},{cy} A{rx},{ry} 0 1,1 {cx - rx},{cy} "
            f"A{rx},{ry} 0 1,1 {cx + rx},{cy} Z")


def _line(ctx, x0, y0, x1, y1):
    ctx.newpath()
    ctx.moveto(x0, y0)
    ctx.lineto(x1, y1)
    ctx.stroke()


def _dot(ctx, x, y, r=3.0, rgb=(0.85, 0.1, 0.1)):
    ctx.gsave()
    ctx.setrgbcolor(*rgb)
    ctx.newpath()
    ctx.arc(x, y, r, 0, 360)
    ctx.closepath()
    ctx.fill()
    ctx.grestore()


def _write(shapes, outdir, name, w, h, labels):
    for suffix in (".png", ".svg"):
        write_page(shapes, outdir / f"{name}{suffix}", w, h, labels=labels)


# -- Fig 6 ------------------------------------------------------------------------------------


def bulging_face():
    """Fig 6's face: pupils and right halves of the eyes anchored to the end (A1), the rest
    of the face to the start (A2)."""
    L, T = 60.0, 60.0
    eyes = [(34.0, -11.0), (34.0, 11.0)]  # the face looks along the stroke (+x)
    items = [
        _item(_ellipse(30, 0, 28, 27), "#f1c9a5"),
        _item(" ".join(_ellipse(x, y, 7.3, 8.8) for x, y in eyes), "#4a2e1a"),
        _item(" ".join(_ellipse(x, y, 6.5, 8) for x, y in eyes), "#ffffff"),
        _item(" ".join(_ellipse(x + 3.2, y, 2.6) for x, y in eyes), "#1a1a1a"),
        _item("M49,-4 C53,-1.5 53,1.5 49,4 C50.8,1.5 50.8,-1.5 49,-4 Z", "#a0463c"),
    ]
    # the Anchor Tool's circles: one region round each eye's right half and pupil; the
    # first part that holds a point decides, so everything else falls to A2
    parts = [AnchorPart((L, 0.0), region=("box", x, y - 10, x + 8, y + 10)) for x, y in eyes]
    parts.append(AnchorPart((0.0, 0.0), items=(0, 1, 2, 3, 4)))
    return StrokeDefinition(items, L, T, name="bulging_face", anchoring=Anchoring(parts))


def arrow(anchored=True):
    """An arrow whose head keeps its shape at the end and whose feathers keep theirs at the
    start (zeroth order, one anchor origin at each end, parts selected by regions)."""
    L, T = 100.0, 24.0
    shaft = "M10,-1.6 L78,-1.6 L78,1.6 L10,1.6 Z"
    head = "M76,-9 L100,0 L76,9 L80,0 Z"
    feathers = "M0,-9 L14,-9 L22,-1.6 L8,-1.6 Z M0,9 L14,9 L22,1.6 L8,1.6 Z"
    items = [_item(shaft, "#5a3b1e"), _item(head, "#333333"), _item(feathers, "#c0392b")]
    # regions, as the Anchor Tool circles them: the shaft's ends go with the head and with
    # the feathers, its middle stretches
    anch = Anchoring([AnchorPart((L, 0.0), region=("box", 74, -T, L, T)),
                      AnchorPart((0.0, 0.0), region=("box", 0, -T, 23, T))]) if anchored \
        else None
    return StrokeDefinition(items, L, T, name="arrow", anchoring=anch)


def fig6(outdir):
    w, h = 1100, 480
    ctx = DrawingContext(w, h)
    labels = [(20, 28, "zeroth-order anchoring: the aspect ratio of a part is kept, it moves "
               "with its anchor origin", 15)]
    face = bulging_face()
    y, width = 120.0, 90.0
    x = 20.0
    for k, f in enumerate((1.0, 1.4, 1.9, 2.6)):
        length = f * face.length * width / face.thickness
        ctx.setstroke(face)
        ctx.setstrokewidth(width)
        _line(ctx, x, y, x + length, y)
        if k == 0:  # the definition: the anchor origins A1 (end) and A2 (start)
            _dot(ctx, x + length, y)
            _dot(ctx, x, y, rgb=(0.1, 0.4, 0.85))
            labels += [(x + length - 8, y - 52, "A1", 13), (x - 4, y - 52, "A2", 13)]
        labels.append((x, y + 62, "definition" if k == 0 else f"length x{f:g}", 13))
        x += length + 30
    for row, (anchored, caption) in enumerate(((True, "anchored head and feathers"),
                                               (False, "unanchored"))):
        a = arrow(anchored)
        y = 270.0 + 110 * row
        x = 20.0
        for f in (0.6, 1.0, 2.0, 3.4):
            length = f * 120
            ctx.setstroke(a)
            ctx.setstrokewidth(36)
            _line(ctx, x, y, x + length, y)
            x += length + 30
        labels.append((20, y + 40, caption, 13))
    _write(ctx.showpage(), outdir, "fig6_anchoring", w, h, labels)


# -- Fig 7 ------------------------------------------------------------------------------------


def fig7(outdir):
    w, h = 1100, 330
    head = starter("head")
    plain = StrokeDefinition(head.items, head.length, head.thickness, name="head, plain")
    ctx = DrawingContext(w, h)
    labels = [(20, 24, "second-order anchoring: instances (*) at aspect 0.8 (frontal) and 1.3 "
               "(profile); the head turns instead of stretching", 15)]
    width = 110.0
    for row, (d, caption) in enumerate(((head, "anchored"), (plain, "no anchoring"))):
        y = 100 + 150 * row
        x = 20.0
        for r in (0.8, 0.9, 1.0, 1.1, 1.2, 1.3):
            length = r * width
            ctx.setstroke(d)
            ctx.setstrokewidth(width)
            _line(ctx, x, y, x + length, y)
            if row == 0:
                mark = " *" if r in {v[0] for v in HEAD_VIEWS} else ""
                labels.append((x + 10, y + 70, f"r = {r:g}{mark}", 12))
            x += length + 40
        labels.append((w - 130, y + 8, caption, 13))
    _write(ctx.showpage(), outdir, "fig7_head", w, h, labels)


# -- Fig 9 ------------------------------------------------------------------------------------


def brush_square(mode="deferred"):
    """Fig 9's definition: a square and eight applications of a brush."""
    square = _item("M35,-14 L65,-14 L65,14 L35,14 Z", "#3d6fb0")
    paths = [("M8,-21 L92,-21", 6), ("M92,21 L8,21", 6), ("M5,-17 L5,17", 6),
             ("M95,17 L95,-17", 6), ("M16,-17 L31,-3", 5), ("M16,17 L31,3", 5),
             ("M84,-17 L69,-3", 5), ("M84,17 L69,3", 5)]
    subs = [SubStroke.from_d("round_brush", d, wd) for d, wd in paths]
    return StrokeDefinition([square], 100.0, 50.0, name="brush_square", substrokes=subs,
                            mode=mode)


def fig9(outdir):
    w, h = 1250, 380
    ctx = DrawingContext(w, h)
    labels = [(20, 24, "higher-order stroke: a square and 8 brush strokes", 15)]
    ctx.setstroke(brush_square())
    ctx.setstrokewidth(100)
    _line(ctx, 30, 200, 230, 200)
    labels.append((60, 340, "stroke definition", 14))
    for k, (mode, caption) in enumerate((("deferred", "deferred application (default)"),
                                         ("flattened", "flattened definition"))):
        ox = 300 + 480 * k
        ctx.setstroke(brush_square(mode))
        ctx.setstrokewidth(100)
        ctx.newpath()
        ctx.moveto(ox, 290)
        ctx.curveto(ox + 50, 50, ox + 350, 50, ox + 400, 290)
        ctx.stroke()
        labels.append((ox + 100, 350, caption, 14))
    _write(ctx.showpage(), outdir, "fig9_deferred_flattened", w, h, labels)


# -- Fig 10 -----------------------------------------------------------------------------------


def _self_boxes(d):
    """The definition drawn one level deep, its ``self`` applications as light boxes."""
    box = StrokeDefinition(
        [_item("M0,-5 L100,-5 L100,5 L0,5 Z", "#d6e4f0"),
         _item("M0,-5 L100,-5 L100,-4.4 L0,-4.4 Z M0,4.4 L100,4.4 L100,5 L0,5 Z "
               "M0,-5 L0.6,-5 L0.6,5 L0,5 Z M99.4,-5 L100,-5 L100,5 L99.4,5 Z",
               "#5b7b99"),
         _item("M70,-3 L100,0 L70,3 Z", "#5b7b99")], 100.0, 10.0, name="self")
    return StrokeDefinition(d.items, d.length, d.thickness, name=d.name,
                            substrokes=d.substrokes, recursion=Recursion(max_depth=1,
                                                                         terminal=box))


def fig10(outdir, measured_points=5000):
    w, h = 1150, 740
    ctx = DrawingContext(w, h)
    labels = [(20, 24, "recursive strokes: (a) self x 3, a Sierpinski triangle; (b) self x 2 "
               "and two polygons, 5 levels, an anchored flower at the last", 15)]
    side = 150.0
    height = side * math.sqrt(3) / 2
    # (a) the definition, escape time along a line and along an arch, measured along it
    tri = starter("sierpinski")
    ctx.setstroke(_self_boxes(tri))
    ctx.setstrokewidth(height)
    _line(ctx, 30, 160, 30 + side, 160)
    labels.append((60, 260, "(a) definition", 13))
    tri.recursion.max_depth = 6
    ctx.setstroke(tri)
    _line(ctx, 230, 160, 230 + side, 160)
    labels.append((240, 260, "escape time, 6 levels", 13))
    for k, rendering in enumerate(("escape", "measured")):
        d = starter("sierpinski")
        d.recursion = Recursion(max_depth=5, rendering=rendering, points=measured_points,
                                dot=1.0, terminal=d.recursion.terminal)
        ox = 450 + 260 * k
        ctx.setstroke(d)
        ctx.setstrokewidth(100)
        ctx.newpath()
        ctx.moveto(ox, 240)
        ctx.curveto(ox + 40, 70, ox + 180, 70, ox + 220, 240)
        ctx.stroke()
        labels.append((ox + 10, 262, "measured (random iteration)" if k else
                       "escape time, deformed", 13))
    # (b) the plant: its definition, two applications, measured
    plant = starter("flowering_plant")
    ctx.setstroke(_self_boxes(plant))
    ctx.setstrokewidth(100)
    _line(ctx, 30, 520, 230, 520)
    labels.append((60, 620, "(b) definition", 13))
    ctx.setstroke(plant)
    ctx.setstrokewidth(110)
    for x0, bend in ((390, 0.0), (620, 50.0)):
        ctx.newpath()
        ctx.moveto(x0, 715)
        ctx.curveto(x0, 620, x0 + bend, 520, x0 + 1.4 * bend, 380)
        ctx.stroke()
    labels.append((420, 735, "escape time, 5 levels, flowers at the last", 13))
    m = starter("flowering_plant")
    m.recursion = Recursion(max_depth=5, rendering="measured", points=measured_points,
                            dot=1.0, terminal="flower")
    ctx.setstroke(m)
    ctx.setstrokewidth(110)
    _line(ctx, 930, 715, 930, 390)
    labels.append((900, 735, "measured", 13))
    _write(ctx.showpage(), outdir, "fig10_recursive", w, h, labels)


# -- Fig 16 -----------------------------------------------------------------------------------


def fig16(outdir):
    w, h = 1200, 780
    lib = {"eye": starter("eye"), "cubeface": _cubeface(), "cube": starter("cube")}
    ctx = DrawingContext(w, h, lib)
    labels = [(20, 24, "two independent controls: the cube's length turns it (2nd-order "
               "anchoring, instances at 1, 1.5, 2); the right eye's length closes it", 15)]
    size = 90.0
    # (a) the cube's three instances; (c) the eye along strokes of growing length
    x = 20.0
    for r, _front in CUBE_VIEWS:
        ctx.setstroke("cube")
        ctx.setstrokewidth(size)
        _line(ctx, x, 110, x + r * size, 110)
        labels.append((x, 175, f"cube: {r:g}", 13))
        x += r * size + 30
    labels.append((20, 195, "(a) instances of 'cube'", 13))
    ctx.setstroke("cubeface")
    ctx.setstrokewidth(size)
    _line(ctx, 560, 110, 560 + size, 110)
    labels.append((560, 195, "(b) 'cubeface'", 13))
    x = 720.0
    for r in (1.0, 1.2, 1.35, 1.5, 1.7):
        ctx.setstroke("eye")
        ctx.setstrokewidth(30)
        _line(ctx, x, 110, x + r * 60, 110)
        mark = "*" if r in {v[0] for v in EYE_VIEWS} else ""
        labels.append((x + 10, 150, f"{r:g}{mark}", 12))
        x += r * 60 + 18
    labels.append((720, 195, "(c) 'eye' at growing lengths (* instances)", 13))
    # (d) the cube at five lengths (columns) with the right eye open, closing, closed (rows):
    # the edited 'cubeface' changes every 'cube' drawn after it
    for row, (eye_len, caption) in enumerate(((32.0, "open"), (44.0, "closing"),
                                              (54.4, "closed"))):
        lib["cubeface"] = _cubeface(eye_len)
        y = 310 + 165 * row
        x = 20.0
        for r in (1.0, 1.25, 1.5, 1.75, 2.0, 2.3):
            ctx.setstroke("cube")
            ctx.setstrokewidth(size)
            _line(ctx, x, y, x + r * size, y)
            x += r * size + 28
        labels.append((20, y - 62, f"right eye {caption} (its path {eye_len:g} long)", 13))
    labels.append((20, h - 12, "(d) 'cube' at lengths 1, 1.25, 1.5, 1.75, 2 and 2.3 (past its "
                   "instances: the last one stretched)", 13))
    _write(ctx.showpage(), outdir, "fig16_cube", w, h, labels)


FIGURES = {"fig6": fig6, "fig7": fig7, "fig9": fig9, "fig10": fig10, "fig16": fig16}


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    only = list(FIGURES)
    if "--only" in argv:
        k = argv.index("--only")
        only = argv[k + 1].split(",")
        del argv[k:k + 2]
    outdir = Path(argv[0]) if argv else ROOT / "docs" / "skeletal"
    outdir.mkdir(parents=True, exist_ok=True)
    for name in only:
        FIGURES[name](outdir)
    print(f"wrote {', '.join(only)} to {outdir}")


if __name__ == "__main__":
    np.seterr(all="raise")  # a figure script should not hide a bad number either
    main()
