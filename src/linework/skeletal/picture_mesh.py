"""Triangle meshes of deformed pictures: raster images and colour gradients along a path.

A raster image or a gradient's colour field cannot be deformed vertex by vertex as a path
can: every point of its area moves. It is drawn instead as a mesh of triangles whose vertices
are mapped exactly by the :class:`~linework.skeletal.deform.SkeletalMap` and whose interiors
the renderer fills by interpolation (texture coordinates for an image, colours for a
gradient), clipped by the deformed outline. :func:`adaptive_grid` builds that mesh:

* a tensor grid over a rectangle of parametric ``(u, v)`` coordinates;
* columns at the map's :meth:`~linework.skeletal.deform.SkeletalMap.breaks` (joints, piece
  boundaries, every π/8 of turning), a row at ``v = 0`` (the two sides have their own lateral
  factors), and no column wider than a quarter of the picture's reach along the path;
* then columns and rows halved until every cell is within ``tolerance`` of the exact map: the
  mapped mid and quarter points of the cell edges, and the cell centre, must lie within a
  third of the tolerance of the piecewise-linear mesh (as ``deform_segments`` tests chords),
  and, for a colour field, the colours there within ``colour_tolerance`` of the interpolated
  ones (a gradient's stops and a radial gradient's centre are kinks of the field).

Without shear the map is linear along each rib on either side of the backbone, so an image
usually needs only the rows at its edges and at ``v = 0``: the mesh is a strip of quads
between ribs, as fine along ``u`` as the path's bends need.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from linework.skeletal.apply import DeformedItem

_MAX_ROUNDS = 24


@dataclass
class Mesh:
    """A triangle mesh on the page.

    Attributes
    ----------
    positions : ndarray of shape (N, 2)
        Page coordinates of the vertices.
    triangles : ndarray of shape (T, 3), int
    tex : ndarray of shape (N, 2) or None
        Texture coordinates, in texels of the full-size image (x right, y down).
    colors : ndarray of shape (N, 4) or None
        Straight RGBA in [0, 1].
    """

    positions: np.ndarray
    triangles: np.ndarray
    tex: np.ndarray | None = None
    colors: np.ndarray | None = None


@dataclass
class DeformedImage(DeformedItem):
    """A raster image of the picture after deformation.

    ``polylines`` (with ``fill_rule``) are the deformed outline the mesh is clipped by; ``fill``
    and ``stroke`` are None, so code that only draws flat shapes skips it. ``image`` is the
    definition's :class:`~linework.skeletal.picture_items.ImageItem` (its pixels, its mipmap
    pyramid, its sampling).
    """

    mesh: Mesh | None = None
    image: object = None


@dataclass
class DeformedShading(DeformedItem):
    """A gradient-filled shape after deformation: the deformed outline (``polylines``) and a
    mesh of per-vertex colours inside it. ``fill`` is a flat stand-in colour, which code that
    only draws flat shapes uses instead of the mesh."""

    mesh: Mesh | None = None


def _reach(smap):
    """Largest width after twist, and the picture's largest reach across, in page units."""
    uu = np.linspace(0.0, 1.0, 257)
    w = float(np.max(np.abs(smap._width(uu) * np.cos(smap._twist(uu)))))
    return w, w * max(smap._ext)


def uv_box(smap, ctrl_uv, margin=1.0):
    """The rectangle of ``(u, v)`` that a mesh over picture points ``ctrl_uv`` must cover.

    Parameters
    ----------
    ctrl_uv : ndarray of shape (..., 2)
        The outline's points in parametric coordinates.
    margin : float
        Page units to reach past them, so that an anti-aliased clip along the deformed outline
        has the mesh under all the pixels it partly covers.

    Returns
    -------
    (u0, u1, v0, v1)
    """
    p = np.asarray(ctrl_uv, float).reshape(-1, 2)
    width, _ = _reach(smap)
    mu = margin / smap.length
    mv = margin / width if width > 0 else 0.0
    return (float(p[:, 0].min()) - mu, float(p[:, 0].max()) + mu,
            float(p[:, 1].min()) - mv, float(p[:, 1].max()) + mv)


def _direct(smap):
    """``grid(us, vs)``: the map on a tensor grid, point by point, shape (nu, nv, 2)."""

    def grid(ua, va):
        uu, vv = np.meshgrid(ua, va, indexing="ij")
        return smap.map_uv(uu.ravel(), vv.ravel()).reshape(len(ua), len(va), 2)

    return grid


def _separable(smap):
    """``grid(us, vs)`` from three evaluations per ``u``, or None where that does not hold.

    Without shear a point's arc length depends on ``u`` alone, and the map is
    ``P(s) + d · m_side(s) · r(s)`` with ``d = v · W(u) cos ψ(u)``: linear in ``v`` on each side
    of the backbone. So ``X(u, v) = P + v⁺ (X(u, 1) − P) + v⁻ (X(u, −1) − P)`` with
    ``P = X(u, 0)``, and the costly part of the map (locating arc lengths on curved pieces)
    runs once per column instead of once per grid point. Checked against the map itself on a
    few points before it is trusted.
    """
    if getattr(smap._shear, "constant", None) != 0.0:
        return None

    # columns already mapped (refinement revisits them every round): sorted u, and for
    # each the backbone point and the offsets to v = +1 and v = -1
    cache = {"u": np.zeros(0), "val": np.zeros((0, 3, 2))}

    def columns(ua):
        uq = np.unique(ua)
        known = cache["u"]
        at = np.clip(np.searchsorted(known, uq), 0, max(len(known) - 1, 0))
        new = uq if len(known) == 0 else uq[known[at] != uq]
        if len(new):
            n = len(new)
            x = smap.map_uv(np.tile(new, 3), np.repeat([0.0, 1.0, -1.0], n)).reshape(3, n, 2)
            val = np.stack([x[0], x[1] - x[0], x[2] - x[0]], axis=1)
            u_all = np.concatenate([known, new])
            order = np.argsort(u_all, kind="stable")
            cache["u"] = u_all[order]
            cache["val"] = np.concatenate([cache["val"], val])[order]
        return cache["val"][np.searchsorted(cache["u"], ua)]

    def grid(ua, va):
        col = columns(np.asarray(ua, float))
        p, left, right = col[:, 0], col[:, 1], col[:, 2]
        vp = np.maximum(va, 0.0)[None, :, None]
        vn = np.maximum(-np.asarray(va, float), 0.0)[None, :, None]
        return p[:, None] + vp * left[:, None] + vn * right[:, None]

    rng = np.random.default_rng(0)
    u = np.sort(rng.uniform(-0.05, 1.05, 7))
    v = np.array([-0.9, -0.3, 0.0, 0.2, 0.7])
    got = grid(u, v)
    want = _direct(smap)(u, v)
    scale = max(1.0, float(np.abs(want).max()))
    return grid if np.abs(got - want).max() <= 1e-9 * scale else None


def adaptive_grid(smap, box, tolerance=0.1, colour=None, colour_tolerance=2.0 / 255,
                  colour_floor=0.5, max_vertices=1_000_000, columns=None, initial_step=None):
    """A triangle mesh over a ``(u, v)`` rectangle, mapped, within ``tolerance`` of the map.

    Parameters
    ----------
    smap : SkeletalMap
    box : (u0, u1, v0, v1)
    tolerance : float
        Largest distance, in page units, between the piecewise-linear mesh and the exact map.
    colour : callable, optional
        ``(M, 2) uv -> (M, 4)`` colours: refine also until linear interpolation of the
        vertex colours stays within ``colour_tolerance`` of the field.
    colour_tolerance : float
        Per channel, in [0, 1] units.
    colour_floor : float
        Cell edges shorter than this on the page (page units) are not split for colour.
    max_vertices : int
        Refinement stops before the grid would exceed this (a safeguard for extreme input).
    columns : ndarray of shape (C,), optional
        ``u`` values the grid must have columns at (where what the mesh carries changes: the
        ends of a mark's tiles, its guides), besides those it chooses.
    initial_step : float, optional
        Page units between the first columns (default: a quarter of the picture's reach,
        what a general path needs to catch kinks the refinement could step over). On a
        polyline every kink of the map is at a break; the skeletal marks, whose pictures are
        thin and long, start coarser and let the refinement add what the map needs.

    Returns
    -------
    uv : ndarray of shape (N, 2)
    xy : ndarray of shape (N, 2)
        The mapped vertices.
    triangles : ndarray of shape (T, 3), int32
        Two per grid cell.

    Notes
    -----
    An interval is not split for the geometry once its image is shorter than half the
    tolerance, nor for the colours once it is shorter than ``colour_floor``: a discontinuous
    colour field (hard stops, a repeating gradient) then ends in a ramp about that narrow, and a
    kink of the field (a stop) is smoothed over no more than that.
    """
    u0, u1, v0, v1 = (float(b) for b in box)
    _, reach = _reach(smap)
    span = (u1 - u0) * smap.length
    step = 0.25 * reach if initial_step is None else float(initial_step)
    n0 = int(np.clip(math.ceil(span / max(step, 1e-300)), 1, 4096))
    brk = smap.breaks()
    extra = np.zeros(0) if columns is None else np.asarray(columns, float).ravel()
    us = np.unique(np.concatenate([np.linspace(u0, u1, n0 + 1), brk[(brk > u0) & (brk < u1)],
                                   extra[(extra > u0) & (extra < u1)]]))
    vs = np.unique(np.array([v0, v1] + ([0.0] if v0 < 0.0 < v1 else [])))
    tol = tolerance / 3.0

    grid = _separable(smap) or _direct(smap)

    def colours(ua, va):
        uu, vv = np.meshgrid(ua, va, indexing="ij")
        uv = np.column_stack([uu.ravel(), vv.ravel()])
        return colour(uv).reshape(len(ua), len(va), -1)

    for _round in range(_MAX_ROUNDS):
        x = grid(us, vs)
        du, dv = np.diff(us), np.diff(vs)
        um, vm = us[:-1] + 0.5 * du, vs[:-1] + 0.5 * dv
        len_u = np.linalg.norm(x[1:] - x[:-1], axis=2)  # (nu-1, nv)
        len_v = np.linalg.norm(x[:, 1:] - x[:, :-1], axis=2)  # (nu, nv-1)
        # badness of the cell edges, in tolerances (> 1 fails); along u on every row, where
        # the quarter points catch a kink the midpoint straddles
        score_u = np.zeros((len(du), len(vs)))
        for frac in (0.25, 0.5, 0.75):
            lin = (1.0 - frac) * x[:-1] + frac * x[1:]
            score_u = np.maximum(score_u, np.linalg.norm(grid(us[:-1] + frac * du, vs) - lin,
                                                         axis=2) / tol)
        score_v = np.linalg.norm(grid(us, vm) - 0.5 * (x[:, :-1] + x[:, 1:]), axis=2) / tol
        # cell centres against the diagonal both triangles share
        bad = np.linalg.norm(grid(um, vm) - 0.5 * (x[:-1, :-1] + x[1:, 1:]), axis=2) > tol
        if colour is not None:
            # colour errors count only on edges longer than the colour floor: a stop's kink
            # or a jump then ends in a ramp that narrow instead of an endless refinement
            c = colours(us, vs)
            cu = np.abs(colours(um, vs) - 0.5 * (c[:-1] + c[1:])).max(axis=2)
            cv = np.abs(colours(us, vm) - 0.5 * (c[:, :-1] + c[:, 1:])).max(axis=2)
            score_u = np.maximum(score_u, np.where(len_u > colour_floor, cu, 0.0)
                                 / colour_tolerance)
            score_v = np.maximum(score_v, np.where(len_v > colour_floor, cv, 0.0)
                                 / colour_tolerance)
            cc = np.abs(colours(um, vm) - 0.5 * (c[:-1, :-1] + c[1:, 1:])).max(axis=2)
            big = (np.maximum(len_u[:, :-1], len_u[:, 1:]) > colour_floor) | (
                np.maximum(len_v[:-1], len_v[1:]) > colour_floor)
            bad |= big & (cc > colour_tolerance)
        col_bad = np.any(score_u > 1.0, axis=1)
        row_bad = np.any(score_v > 1.0, axis=0)
        # a failing centre splits the direction whose edges are worse (a colour kink across
        # the cell); where both are fine (the quad is twisted: ribs turning) the longer side
        cell_u = np.maximum(score_u[:, :-1], score_u[:, 1:])
        cell_v = np.maximum(score_v[:-1], score_v[1:])
        longer_u = 0.5 * (len_u[:, :-1] + len_u[:, 1:]) >= 0.5 * (len_v[:-1] + len_v[1:])
        along_u = np.where(np.maximum(cell_u, cell_v) > 1.0, cell_u >= cell_v, longer_u)
        col_bad |= np.any(bad & along_u, axis=1)
        row_bad |= np.any(bad & ~along_u, axis=0)
        # an interval already shorter on the page than half the tolerance is not split
        col_bad &= len_u.max(axis=1) > 0.5 * tolerance
        row_bad &= len_v.max(axis=0) > 0.5 * tolerance
        if not (np.any(col_bad) or np.any(row_bad)):
            break
        nu = len(us) + int(col_bad.sum())
        nv = len(vs) + int(row_bad.sum())
        if nu * nv > max_vertices:
            break
        us = np.sort(np.concatenate([us, us[:-1][col_bad] + 0.5 * du[col_bad]]))
        vs = np.sort(np.concatenate([vs, vs[:-1][row_bad] + 0.5 * dv[row_bad]]))
    else:
        x = grid(us, vs)
    nu, nv = len(us), len(vs)
    uu, vv = np.meshgrid(us, vs, indexing="ij")
    i, j = np.meshgrid(np.arange(nu - 1), np.arange(nv - 1), indexing="ij")
    a = (i * nv + j).ravel()
    b = a + nv
    tri = np.concatenate([np.column_stack([a, b, b + 1]), np.column_stack([a, b + 1, a + 1])])
    return (np.column_stack([uu.ravel(), vv.ravel()]), x.reshape(-1, 2),
            tri.astype(np.int32))


__all__ = ["DeformedImage", "DeformedShading", "Mesh", "adaptive_grid", "uv_box"]
