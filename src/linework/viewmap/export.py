"""Writing a view map as JSON (one stroke per ViewEdge) or as an SVG picture."""

from __future__ import annotations

import numpy as np

from linework.viewmap import nature as N
from linework.viewmap.viewmap import ViewMap

# one colour per nature, first match wins (silhouettes above creases above the rest)
NATURE_COLOURS = [
    (N.SILHOUETTE, "#111111"),
    (N.BORDER, "#1f5fd6"),
    (N.CREASE, "#d62728"),
    (N.SUGGESTIVE_CONTOUR, "#2ca02c"),
    (N.RIDGE, "#9467bd"),
    (N.VALLEY, "#8c564b"),
    (N.MATERIAL_BOUNDARY, "#e377c2"),
    (N.EDGE_MARK, "#ff7f0e"),
    (N.INTERSECTION, "#17becf"),
]


def viewmap_to_dict(vm: ViewMap):
    """The view map as ``{"width", "height", "layers": [{"name": "viewmap", "strokes"}]}``.

    Each stroke is one ViewEdge: ``points`` (Freestyle 2D coordinates), ``qi``, ``nature``
    (names) and ``shape`` (object name).
    """
    names = [o.name for o in vm.scene.objects]
    p2 = np.round(vm.sv_point2d[:, :2], 4)
    off = vm.polyline_offsets
    sv = vm.polyline_svertices
    strokes = []
    qi = vm.ve_qi.tolist()
    shape = vm.ve_shape.tolist()
    nature = vm.ve_nature.tolist()
    for i in range(vm.n_viewedges):
        pts = p2[sv[off[i] : off[i + 1]]].tolist()
        strokes.append(
            {
                "points": pts,
                "qi": qi[i],
                "nature": N.nature_names(nature[i]),
                "shape": names[shape[i]] if 0 <= shape[i] < len(names) else None,
            }
        )
    return {
        "width": vm.width,
        "height": vm.height,
        "layers": [{"name": "viewmap", "strokes": strokes}],
    }


def viewmap_to_svg(vm: ViewMap, hidden=True):
    """An SVG picture of the view map: view edges coloured by nature, hidden ones dashed.

    Parameters
    ----------
    vm : ViewMap
    hidden : bool
        Draw ViewEdges with QI > 0 (dashed, lighter).

    Returns
    -------
    str
    """
    w, h = vm.width, vm.height
    p = vm.sv_point2d[:, :2]
    off = vm.polyline_offsets
    sv = vm.polyline_svertices
    paths = {}
    for i in range(vm.n_viewedges):
        qi = int(vm.ve_qi[i])
        if qi > 0 and not hidden:
            continue
        pts = p[sv[off[i] : off[i + 1]]]
        d = "M" + " L".join(f"{x:.2f},{h - y:.2f}" for x, y in pts)
        colour = next((c for bit, c in NATURE_COLOURS if vm.ve_nature[i] & bit), "#777777")
        paths.setdefault((qi > 0, colour), []).append(d)
    out = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}">',
        f'<rect width="{w}" height="{h}" fill="white"/>',
    ]
    for (is_hidden, colour), ds in sorted(paths.items()):
        style = (
            f'stroke="{colour}" stroke-opacity="0.45" stroke-width="0.8" stroke-dasharray="3 2"'
            if is_hidden
            else f'stroke="{colour}" stroke-width="1.2"'
        )
        out.append(
            f'<path fill="none" {style} stroke-linecap="round" stroke-linejoin="round" '
            f'd="{" ".join(ds)}"/>'
        )
    out.append("</svg>")
    return "\n".join(out) + "\n"


def viewmap_to_png(vm: ViewMap, hidden=False, scale=1.0):
    """A PNG picture (bytes) of the view map's visible edges, antialiased (skia).

    Parameters
    ----------
    vm : ViewMap
    hidden : bool
        Also draw hidden ViewEdges, dashed and lighter.
    scale : float
        Pixels per Freestyle pixel.
    """
    import skia

    w, h = max(1, round(vm.width * scale)), max(1, round(vm.height * scale))
    surface = skia.Surface(w, h)
    canvas = surface.getCanvas()
    canvas.clear(skia.ColorWHITE)
    p = vm.sv_point2d[:, :2]
    off = vm.polyline_offsets
    sv = vm.polyline_svertices
    for i in range(vm.n_viewedges):
        if vm.ve_qi[i] > 0 and not hidden:
            continue
        colour = next((c for bit, c in NATURE_COLOURS if vm.ve_nature[i] & bit), "#777777")
        rgb = int(colour[1:], 16)
        paint = skia.Paint(
            AntiAlias=True,
            Style=skia.Paint.kStroke_Style,
            StrokeWidth=1.2 * scale,
            StrokeCap=skia.Paint.kRound_Cap,
            StrokeJoin=skia.Paint.kRound_Join,
            Color=skia.Color(rgb >> 16, (rgb >> 8) & 255, rgb & 255, 110 if vm.ve_qi[i] else 255),
        )
        pts = p[sv[off[i] : off[i + 1]]]
        path = skia.Path()
        path.moveTo(pts[0, 0] * scale, (vm.height - pts[0, 1]) * scale)
        for x, y in pts[1:]:
            path.lineTo(x * scale, (vm.height - y) * scale)
        canvas.drawPath(path, paint)
    return bytes(surface.makeImageSnapshot().encodeToData())
