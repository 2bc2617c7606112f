"""The starter skeletal strokes along curves (Fig 4) and the three joints (Fig 5).

Writes docs/skeletal/fig4_assortment.png and docs/skeletal/fig5_joints.png (and an SVG of
each beside it), drawing with the PostScript-like context of ``linework.skeletal.context``.
Run from anywhere: ``python examples/skeletal_gallery.py [OUTDIR]``.
"""

from __future__ import annotations

import sys
from pathlib import Path

from linework.skeletal.context import DrawingContext, write_page

ROOT = Path(__file__).resolve().parents[1]

# per starter stroke shown: width, and the curve in a 240 x 200 cell (start, two controls, end);
# the recursive and higher-order starters have figures of their own (skeletal_figures.py)
CELL = (240, 200)
CURVES = {
    "round_brush": (22, [(25, 150), (70, 40), (160, 170), (215, 60)]),
    "flat_nib": (20, [(25, 60), (90, 180), (150, 20), (215, 140)]),
    "calligraphic_pen": (30, [(25, 140), (60, 30), (180, 30), (215, 150)]),
    "wood_cut": (26, [(25, 100), (80, 20), (160, 180), (215, 100)]),
    "water_ink": (34, [(25, 160), (60, 60), (170, 40), (215, 120)]),
    "taper": (24, [(25, 60), (110, 60), (120, 170), (215, 160)]),
    "rope": (22, [(25, 150), (60, 30), (180, 180), (215, 50)]),
    "arrow": (26, [(25, 160), (40, 60), (170, 40), (215, 110)]),
    "fish": (56, [(25, 130), (90, 70), (150, 160), (215, 100)]),
    "leaf": (44, [(30, 160), (70, 90), (150, 50), (210, 60)]),
    "head": (90, [(60, 110), (100, 95), (140, 95), (180, 110)]),
    "plant": (120, [(30, 170), (80, 150), (150, 110), (215, 40)]),
    "ribbon": (26, [(25, 100), (60, 20), (180, 180), (215, 100)]),
}


def fig4(outdir):
    """Every starter stroke along its own curve, a grid of 5 by 3 cells."""
    cols = 5
    rows = -(-len(CURVES) // cols)
    w, h = CELL[0] * cols, CELL[1] * rows
    ctx = DrawingContext(w, h)
    labels = []
    for k, name in enumerate(CURVES):
        ox, oy = CELL[0] * (k % cols), CELL[1] * (k // cols)
        width, pts = CURVES[name]
        (x0, y0), (x1, y1), (x2, y2), (x3, y3) = [(ox + x, oy + y) for x, y in pts]
        ctx.setstroke(name)
        ctx.setstrokewidth(width)
        ctx.newpath()
        ctx.moveto(x0, y0)
        ctx.curveto(x1, y1, x2, y2, x3, y3)
        ctx.stroke()
        labels.append((ox + 10, oy + CELL[1] - 8, name.replace("_", " "), 13))
    shapes = ctx.showpage()
    for suffix in (".png", ".svg"):
        write_page(shapes, outdir / f"fig4_assortment{suffix}", w, h, labels=labels)


def fig5(outdir):
    """The ribbon on one zig-zag, with mitre, bevel and round joints (and a brush on top)."""
    w, h = 930, 330
    ctx = DrawingContext(w, h)
    labels = []
    zig = [(0, 80), (60, 20), (120, 80), (170, 10), (230, 90), (270, 40)]
    for k, joint in enumerate(("mitre", "bevel", "round")):
        ox = 30 + 300 * k
        ctx.setlinejoin(joint, miter_limit=4)
        for dy, name, width in ((20, "ribbon", 28), (170, "calligraphic_pen", 30)):
            ctx.setstroke(name)
            ctx.setstrokewidth(width)
            ctx.newpath()
            ctx.moveto(ox + zig[0][0], dy + zig[0][1])
            for x, y in zig[1:]:
                ctx.lineto(ox + x, dy + y)
            ctx.stroke()
        labels.append((ox, h - 12, joint, 15))
    shapes = ctx.showpage()
    for suffix in (".png", ".svg"):
        write_page(shapes, outdir / f"fig5_joints{suffix}", w, h, labels=labels)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    outdir = Path(argv[0]) if argv else ROOT / "docs" / "skeletal"
    outdir.mkdir(parents=True, exist_ok=True)
    fig4(outdir)
    fig5(outdir)
    print(f"wrote {outdir}/fig4_assortment.png and {outdir}/fig5_joints.png")


if __name__ == "__main__":
    main()
