"""Fig 8 (the fish on a curve, on a polyline, as a ribbon) and pictures beyond flat fills.

Writes, in docs/skeletal/ (or OUTDIR):

* ``fig8_fish.png`` and ``fig8_fish.svg`` — the starter ``fish``: its definition (the picture
  with its L-shaped reference backbone and thickness, §5.2), then applied (a) along a curved
  path, (b) along a polyline path and (c) in the ribbon style: the twist turns from 0° to 180°
  along the path, so the flesh narrows and turns over as a ribbon does.
* ``pictures_raster_gradient.png`` — a raster brush image (drawn here with numpy and skia) bent
  along curves; gradient-filled definitions read from SVG (a tube shaded across, candy stripes
  of a repeating gradient along, beads with radial highlights) bent along curves, their
  gradation lines following the flesh; and one high-frequency image shrunk ten times,
  sampled nearest against mipmapped.

Run from anywhere: ``python examples/skeletal_pictures.py [OUTDIR]``.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from linework.skeletal import StrokeDefinition, apply_stroke
from linework.skeletal.apply import DeformedItem
from linework.skeletal.context import DrawingContext, write_page
from linework.skeletal.starter import starter_definition

ROOT = Path(__file__).resolve().parents[1]


def _line(points, colour, width=1.2, closed=False):
    """A thin constant-width line on the page (a cosmetic stroke item)."""
    return DeformedItem([np.asarray(points, float)], [closed], fill=None, stroke=colour,
                        fill_rule="nonzero", stroke_width=width, opacity=1.0)


def fig8(outdir):
    """The fish: its definition, and applied on a curve, on a polyline and as a ribbon."""
    w, h = 1200, 320
    fish = starter_definition("fish")
    ctx = DrawingContext(w, h)
    labels = []
    # the definition at 1.6 times its size, with the definition box and the L-shaped line
    ox, oy, k = 40.0, 150.0, 1.6
    length, thick = fish.length * k, fish.thickness * k
    ctx.setstroke(fish)
    ctx.setstrokewidth(thick)
    ctx.newpath()
    ctx.moveto(ox, oy)
    ctx.lineto(ox + length, oy)
    ctx.stroke()
    shapes = ctx.showpage()
    box = [(ox - 10, oy - thick / 2 - 16), (ox + length + 10, oy - thick / 2 - 16),
           (ox + length + 10, oy + thick / 2 + 16), (ox - 10, oy + thick / 2 + 16)]
    shapes.append(_line(box, "#9a9a9a", 1.0, closed=True))
    shapes.append(_line([(ox, oy), (ox + length, oy)], "#d62728", 1.6))  # reference backbone
    shapes.append(_line([(ox, oy - thick / 2), (ox, oy + thick / 2)], "#1f77b4", 1.6))
    labels.append((ox - 10, h - 40, "definition box: backbone (red)", 13))
    labels.append((ox - 10, h - 20, "and thickness (blue)", 13))
    panels = [
        ("(a) on a curved path", 270, {}, "curve", [(0, 210), (90, 50), (190, 260), (290, 110)]),
        ("(b) on a polyline path", 580, {"joint": "round"}, "poly",
         [(0, 190), (90, 90), (190, 220), (290, 110)]),
        ("(c) ribbon style: twist 0 to 180 deg", 890, {"twist": [(0, 0), (1, 180)]}, "curve",
         [(0, 170), (90, 50), (200, 270), (290, 130)]),
    ]
    for title, x0, opts, kind, pts in panels:
        p = [(x0 + x, y) for x, y in pts]
        ctx.setstroke(fish)
        ctx.setstrokewidth(56)
        ctx.setlinejoin(opts.get("joint", "mitre"))
        ctx.settwist(opts.get("twist", 0.0))
        ctx.newpath()
        ctx.moveto(*p[0])
        if kind == "curve":
            ctx.curveto(*p[1], *p[2], *p[3])
        else:
            for q in p[1:]:
                ctx.lineto(*q)
        ctx.stroke()
        shapes.extend(ctx.showpage())
        guide = _bezier(p) if kind == "curve" else np.asarray(p, float)
        shapes.append(_line(guide, "#b0b0b0", 0.8))  # the application path
        labels.append((x0, h - 20, title, 13))
    for suffix in (".png", ".svg"):
        write_page(shapes, outdir / f"fig8_fish{suffix}", w, h, labels=labels)


def _bezier(p, n=64):
    t = np.linspace(0.0, 1.0, n)[:, None]
    p0, p1, p2, p3 = (np.asarray(q, float) for q in p)
    return ((1 - t) ** 3 * p0 + 3 * (1 - t) ** 2 * t * p1 + 3 * (1 - t) * t * t * p2
            + t**3 * p3)


# -- pictures beyond flat fills ------------------------------------------------------------------


def brush_texture(width=600, height=120, seed=11):
    """A dry-brush image: bristle streaks along x, ragged ends, ink pooling at the start.

    Returns
    -------
    ndarray of shape (height, width, 4), uint8 (straight RGBA)
    """
    rng = np.random.default_rng(seed)
    y = np.linspace(-1.0, 1.0, height)[:, None]
    x = np.linspace(0.0, 1.0, width)[None, :]
    # bristles: many thin streaks, each with its own ink load and lift-off point; their ink
    # adds up as layers of wash do (1 - the product of what each lets through)
    n = 120
    centre = rng.uniform(-0.95, 0.95, n)
    load = rng.uniform(0.3, 0.9, n)
    lift = rng.uniform(0.5, 1.0, n)
    through = np.ones((height, width))
    for c, a, e in zip(centre, load, lift, strict=True):
        streak = np.exp(-(((y - c) / 0.05) ** 2))
        fade = np.clip((e - x) / 0.3, 0, 1) * np.clip(x / 0.03, 0, 1)
        wobble = 0.6 + 0.4 * np.sin(2 * np.pi * (x * rng.uniform(2, 6) + rng.uniform(0, 1)))
        through *= 1.0 - a * streak * fade * wobble
    ink = 1.0 - through
    edge = np.clip((1.0 - np.abs(y)) / 0.15, 0, 1)
    alpha = np.clip((ink + 0.4 * np.exp(-((x / 0.1) ** 2))) * edge, 0, 1)
    # colour: deep indigo where the ink is thick, a lighter violet wash where it is thin
    r = 30 + 120 * (1 - ink)
    g = 25 + 70 * (1 - ink)
    b = 80 + 90 * (1 - ink)
    return np.dstack([r, g, b, 255 * alpha]).clip(0, 255).astype(np.uint8)


def label_texture(width=512, height=96):
    """A ribbon with a grid and the word *linework*, drawn with skia: straight lines and
    letters make the texture mapping easy to judge."""
    import skia

    surface = skia.Surface(width, height)
    c = surface.getCanvas()
    c.clear(skia.Color(250, 236, 200))
    grid = skia.Paint(Color=skia.Color(200, 120, 60), StrokeWidth=1.5, AntiAlias=True)
    for gx in range(0, width + 1, 32):
        c.drawLine(gx, 0, gx, height, grid)
    for gy in range(0, height + 1, 24):
        c.drawLine(0, gy, width, gy, grid)
    face = skia.Typeface.MakeFromName("sans-serif", skia.FontStyle.Bold())
    font = skia.Font(face, 64)
    text = "linework"
    tw = font.measureText(text)
    c.drawString(text, (width - tw) / 2, height * 0.72, font,
                 skia.Paint(Color=skia.Color(40, 60, 140), AntiAlias=True))
    edge = skia.Paint(Color=skia.Color(120, 40, 20), StrokeWidth=6, Style=skia.Paint.kStroke_Style)
    c.drawRect(skia.Rect.MakeWH(width, height), edge)
    rgba = surface.makeImageSnapshot().toarray(colorType=skia.ColorType.kRGBA_8888_ColorType)
    return np.ascontiguousarray(rgba)


TUBE_SVG = """<svg xmlns="http://www.w3.org/2000/svg" width="200" height="40">
<defs>
 <linearGradient id="shade" x1="0" y1="0" x2="0" y2="1">
  <stop offset="0" stop-color="#1d3b5a"/><stop offset="0.3" stop-color="#8fc3ea"/>
  <stop offset="0.42" stop-color="#ffffff"/><stop offset="1" stop-color="#0c1b2b"/>
 </linearGradient>
</defs>
<rect x="0" y="0" width="200" height="40" rx="20" fill="url(#shade)"/>
<line id="backbone" x1="0" y1="20" x2="200" y2="20" data-thickness="40"/>
</svg>"""

CANDY_SVG = """<svg xmlns="http://www.w3.org/2000/svg" width="200" height="40">
<defs>
 <linearGradient id="stripes" x1="0" y1="0" x2="20" y2="10" gradientUnits="userSpaceOnUse"
  spreadMethod="reflect">
  <stop offset="0" stop-color="#c0182b"/><stop offset="0.45" stop-color="#c0182b"/>
  <stop offset="0.55" stop-color="#fff6ee"/><stop offset="1" stop-color="#fff6ee"/>
 </linearGradient>
 <linearGradient id="gloss" x1="0" y1="0" x2="0" y2="1">
  <stop offset="0" stop-color="#ffffff" stop-opacity="0"/>
  <stop offset="0.28" stop-color="#ffffff" stop-opacity="0.55"/>
  <stop offset="0.5" stop-color="#ffffff" stop-opacity="0"/>
  <stop offset="1" stop-color="#000000" stop-opacity="0.35"/>
 </linearGradient>
</defs>
<rect x="0" y="0" width="200" height="40" fill="url(#stripes)"/>
<rect x="0" y="0" width="200" height="40" fill="url(#gloss)"/>
<line id="backbone" x1="0" y1="20" x2="200" y2="20" data-thickness="40"/>
</svg>"""


def beads_svg(n=10):
    """``n`` beads along the backbone (one per 40 units: round at a width of 40 on a path
    ``n`` times that long), each lit by a radial gradient with an off-centre focus."""
    beads = []
    length = 40.0 * n
    for k in range(n):
        cx = 40.0 * (k + 0.5)
        beads.append(f'<circle cx="{cx:.3f}" cy="20" r="16" fill="url(#bead)"/>')
    return f"""<svg xmlns="http://www.w3.org/2000/svg" width="{length:g}" height="40">
<defs>
 <radialGradient id="bead" cx="0.5" cy="0.5" r="0.5" fx="0.35" fy="0.3">
  <stop offset="0" stop-color="#fffbe6"/><stop offset="0.35" stop-color="#e0a526"/>
  <stop offset="1" stop-color="#5a3505"/>
 </radialGradient>
</defs>
<rect x="0" y="19" width="{length:g}" height="2" fill="#5a3505"/>
{''.join(beads)}
<line id="backbone" x1="0" y1="20" x2="{length:g}" y2="20" data-thickness="40"/>
</svg>"""


def stripes_texture(width=1024, height=256):
    """Broad colour bands under fine stripes and checks: shrunk ten times, a filtered image
    keeps the bands and averages the fine pattern away; sampled nearest, it aliases."""
    y, x = np.mgrid[0:height, 0:width]
    fine = 90.0 * np.sin(x * 2.1 + y * 0.3) * np.cos(y * 1.7)
    band = np.sin(2 * np.pi * (x + 0.5 * y) / 256.0)
    r = 150 + 70 * band + fine
    g = 120 - 60 * band - fine
    b = 110 + 40 * np.cos(2 * np.pi * y / 256.0) + fine
    return np.dstack([r, g, b]).clip(0, 255).astype(np.uint8)


def pictures(outdir):
    """Raster and gradient pictures bent along curves; nearest against mipmapped sampling."""
    w, h = 960, 700
    shapes, labels = [], []

    def along(definition, d, width, **kw):
        shapes.extend(apply_stroke(definition, d, width=width, tolerance=0.1, **kw))

    brush = StrokeDefinition.from_image(brush_texture())
    along(brush, "M30,110 C130,10 260,190 440,60", 60)
    along(brush, "M40,190 C180,250 300,130 450,200", 40, reverse=True)
    labels.append((30, 250, "a raster brush image (600 x 120 px) along two curves", 13))
    ribbon = StrokeDefinition.from_image(label_texture())
    along(ribbon, "M500,150 C560,-10 760,260 930,80", 70)
    labels.append((500, 250, "a texture with a grid and letters: straight lines bend", 13))
    tube = StrokeDefinition.from_svg(TUBE_SVG)
    along(tube, "M30,360 C120,270 260,450 440,330", 50)
    candy = StrokeDefinition.from_svg(CANDY_SVG)
    along(candy, "M40,450 C140,520 300,380 450,470", 40, joint="round")
    labels.append((30, 510, "linear gradients: shading across, stripes along (reflect)", 13))
    along(StrokeDefinition.from_svg(beads_svg(11)), "M500,330 C600,250 700,470 930,360", 40)
    along(StrokeDefinition.from_svg(beads_svg(14)), "M500,460 L620,400 L760,480 L930,420",
          32, joint="round")
    labels.append((500, 510, "radial gradients (gradation points) on a curve and a polyline",
                   13))
    fine = stripes_texture()
    for x0, sampling, title in ((40, "nearest", "1024 x 256 image, 10x smaller: nearest"),
                                (520, "mipmap", "the same, mipmapped (trilinear)")):
        along(StrokeDefinition.from_image(fine, sampling=sampling),
              f"M{x0},610 C{x0 + 60},560 {x0 + 180},670 {x0 + 260},600", 26)
        labels.append((x0, 680, title, 13))
    write_page(shapes, outdir / "pictures_raster_gradient.png", w, h, labels=labels)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    outdir = Path(argv[0]) if argv else ROOT / "docs" / "skeletal"
    outdir.mkdir(parents=True, exist_ok=True)
    fig8(outdir)
    pictures(outdir)
    print(f"wrote {outdir}/fig8_fish.png, fig8_fish.svg and pictures_raster_gradient.png")


if __name__ == "__main__":
    main()
