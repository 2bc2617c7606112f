"""Skeletal marks on line-drawing strokes: pattern brushes, pictures, anchored and
higher-order tiles (issue 6).

Writes ``marks_parts.png`` and ``marks_parts.svg`` into docs/skeletal/ (or OUTDIR): strokes of
a Drawing (as a style module's ``SkeletalStrokeShader`` makes them) drawn by the marks back
ends:

(a) the built-in ``chain`` as a pattern brush (``fit="repeat"``): its side tile repeated, its
    corner tile ``chain_corner`` (named in its ``meta["pattern"]``) at every corner sharper
    than 40°, on an open polyline and on a closed one (the loop starts at a corner tile's end);
(b) outer corners (left turns, green rings) and inner corners (right turns, blue squares),
    a start tile and an end tile (an arrow), the side tiles (the built-in ``rope``) between;
(c) a raster brush image (drawn here with numpy) and gradient fills (a tube shaded across,
    beads with radial highlights) bent along strokes; the image is tinted by each stroke's
    colour (``colorize="tints"``), the gradients keep their own colours (``"none"``);
(d) ``fit="repeat"`` with anchored and higher-order definitions: every tile a whole
    application (the starter ``flower``'s bloom keeps its round shape in tiles of every
    length; the starter ``cube`` turns with each tile's aspect and draws its face sub-stroke).

Run from anywhere: ``python examples/skeletal_mark_parts.py [OUTDIR]``.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from linework.marks.drawing import Drawing, DrawingLabel, DrawingLayer, DrawingStroke
from linework.marks.files import drawing_bytes
from linework.skeletal import StrokeDefinition

ROOT = Path(__file__).resolve().parents[1]
W, H = 960, 700


def stroke(points, width, mark, colour=(0.15, 0.15, 0.2)):
    """A stroke of constant width along ``points`` (Freestyle coordinates, y up)."""
    pts = np.asarray(points, float)
    n = len(pts)
    col = np.broadcast_to(np.asarray(colour, float), (n, 3)).copy()
    return DrawingStroke(pts, np.full((n, 2), 0.5 * width), col, np.ones(n), np.ones(n, bool),
                         mark=mark)


def sampled(corners, step=3.0):
    """A polyline through ``corners`` sampled about every ``step`` (as a view map's strokes)."""
    out = []
    for a, b in zip(corners[:-1], corners[1:], strict=True):
        n = max(1, int(np.ceil(np.hypot(*(b - a)) / step)))
        out.append(np.linspace(a, b, n, endpoint=False))
    return np.vstack(out + [corners[-1:]])


def svg_definition(body, length, thickness, name):
    svg = (f'<svg xmlns="http://www.w3.org/2000/svg">{body}<line id="backbone" x1="0" y1="0" '
           f'x2="{length}" y2="0" data-thickness="{thickness}"/></svg>')
    return StrokeDefinition.from_svg(svg, name=name)


def pattern_tiles():
    """The tiles of panel (b): a green ring (outer corners), a blue square (inner corners), a
    knot (start) and an arrowhead (end)."""
    ring = svg_definition('<circle cx="5" cy="0" r="4.2" fill="none" stroke="#2a9d3a" '
                          'stroke-width="1.8"/>', 10, 10, "ring")
    square = svg_definition('<rect x="1.2" y="-3.8" width="7.6" height="7.6" fill="#2b59c3"/>',
                            10, 10, "square")
    knot = svg_definition('<circle cx="5" cy="0" r="5" fill="#8a1c1c"/>', 10, 10, "knot")
    head = svg_definition('<path d="M0,-2.5 L4,-2.5 L4,-6 L16,0 L4,6 L4,2.5 L0,2.5 Z" '
                          'fill="#8a1c1c"/>', 16, 10, "head")
    return ring, square, knot, head


def brush_image(w=240, h=48, seed=3):
    """An RGBA brush stroke: streaks of bristles along, ragged edges, fading at both ends."""
    rng = np.random.default_rng(seed)
    y, x = np.mgrid[0:h, 0:w] + 0.5
    u, v = x / w, (y - h / 2) / (h / 2)
    edge = 0.92 + 0.08 * np.sin(2 * np.pi * (3 * u + rng.uniform()))
    body = np.clip((edge - np.abs(v)) * 8, 0, 1) * np.clip(u * 12, 0, 1) * np.clip(
        (1 - u) * 5, 0, 1)
    bristles = 0.55 + 0.45 * np.interp(y[:, 0], np.linspace(0, h, 25), rng.uniform(0, 1, 25))
    grain = 0.85 + 0.15 * rng.uniform(0, 1, (h, w))
    ink = np.clip(bristles[:, None] * grain, 0, 1)
    rgba = np.zeros((h, w, 4))
    rgba[..., :3] = (1 - ink)[..., None] * 0.35  # dark: tints make it the stroke's colour
    rgba[..., 3] = body * np.clip(ink * 1.3, 0, 1)
    return np.round(rgba * 255).astype(np.uint8)


GRADIENTS = """<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink">
<defs>
 <linearGradient id="tube" x1="0" y1="0" x2="0" y2="1">
  <stop offset="0" stop-color="#1b3a6b"/><stop offset="0.35" stop-color="#9ec9ff"/>
  <stop offset="1" stop-color="#0d1f3c"/></linearGradient>
 <radialGradient id="bead" cx="0.5" cy="0.5" r="0.5" fx="0.35" fy="0.3">
  <stop offset="0" stop-color="#fff6d5"/><stop offset="1" stop-color="#b5521b"/></radialGradient>
</defs>
<rect x="0" y="-4" width="100" height="8" fill="url(#tube)"/>
<circle cx="20" cy="0" r="9" fill="url(#bead)"/><circle cx="50" cy="0" r="9" fill="url(#bead)"/>
<circle cx="80" cy="0" r="9" fill="url(#bead)"/>
<line id="backbone" x1="0" y1="0" x2="100" y2="0" data-thickness="20"/>
</svg>"""


def drawing():
    strokes, labels = [], []

    def label(x, y, text):
        labels.append(DrawingLabel(x, y, text, 14.0))

    # (a) the chain pattern brush
    label(20, H - 24, "(a) the chain as a pattern brush: side tiles between corner rings "
                      "(corner_angle 40°)")
    zig = np.array([[40, 560], [200, 620], [250, 520], [420, 600], [470, 560]], float)
    chain = {"type": "skeletal", "definition": "chain", "fit": "repeat", "repeat": 26.0,
             "remainder": "space", "corner_angle": 40.0}
    strokes.append(stroke(sampled(zig), 11.0, chain))
    box = np.array([[560, 540], [900, 540], [900, 640], [760, 600], [560, 640], [560, 540]],
                   float)
    strokes.append(stroke(sampled(box), 11.0, dict(chain), (0.35, 0.2, 0.1)))
    # (b) outer and inner corners, start and end tiles
    ring, square, knot, head = pattern_tiles()
    label(20, 480, "(b) outer corners (left turns: rings), inner corners (right turns: "
                   "squares), a start tile (knot) and an end tile (arrowhead)")
    path = np.array([[40, 380], [180, 380], [180, 450], [300, 450], [300, 380], [420, 420],
                     [540, 360], [660, 430], [800, 430], [900, 380]], float)
    strokes.append(stroke(sampled(path), 14.0, {
        "type": "skeletal", "definition": "rope", "fit": "repeat", "repeat": 14.0,
        "outer_corner": ring, "inner_corner": square, "start_tile": knot, "end_tile": head,
        "colorize": "none"}))
    # (c) images and gradients
    label(20, 320, "(c) a raster brush image tinted by two strokes' colours; gradient fills "
                   "(a tube, radial beads)")
    t = np.linspace(0, 1, 120)
    image = StrokeDefinition.from_image(brush_image(), name="brush_image")
    for dy, colour in ((0.0, (0.15, 0.25, 0.75)), (-50.0, (0.75, 0.12, 0.1))):
        wave = np.column_stack([40 + 420 * t, 270 + dy + 22 * np.sin(2 * np.pi * 1.2 * t)])
        strokes.append(stroke(wave, 30.0, {"type": "skeletal", "definition": image,
                                           "colorize": "tints"}, colour))
    arc = np.column_stack([520 + 400 * t, 220 + 70 * np.sin(np.pi * t)])
    tube = StrokeDefinition.from_svg(GRADIENTS, name="tube")
    strokes.append(stroke(arc, 26.0, {"type": "skeletal", "definition": tube,
                                      "colorize": "none"}))
    # (d) anchored and higher-order tiles
    label(20, 160, "(d) repeat keeps anchoring and sub-strokes: flowers (anchored bloom), "
                   "cubes (second-order anchoring, a face sub-stroke)")
    bend = np.column_stack([40 + 420 * t, 70 + 25 * np.sin(np.pi * t)])
    strokes.append(stroke(bend, 26.0, {"type": "skeletal", "definition": "flower",
                                       "fit": "repeat", "repeat": 58.0, "colorize": "none"}))
    line = np.column_stack([520 + 400 * t, 60 + 40 * t])
    strokes.append(stroke(line, 34.0, {"type": "skeletal", "definition": "cube",
                                       "fit": "repeat", "repeat": 62.0, "colorize": "none"}))
    return Drawing(W, H, [DrawingLayer("marks", strokes), DrawingLayer("labels", [],
                                                                        labels=labels)])


def main(argv=None):
    args = sys.argv[1:] if argv is None else argv
    outdir = Path(args[0]) if args else ROOT / "docs" / "skeletal"
    outdir.mkdir(parents=True, exist_ok=True)
    d = drawing()
    for suffix in (".png", ".svg"):
        out = outdir / f"marks_parts{suffix}"
        got = drawing_bytes(d, out.name)
        out.write_bytes(got.encode("utf-8") if isinstance(got, str) else got)
        print(f"wrote {out}")


if __name__ == "__main__":
    main()
