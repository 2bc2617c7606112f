"""Applying a stroke definition along a path: the picture, deformed, as vector polylines."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from linework.errors import DocumentError
from linework.skeletal.deform import SkeletalMap, deform_segments
from linework.skeletal.path import Path, parse_path


@dataclass
class DeformedItem:
    """One picture item after deformation.

    Attributes
    ----------
    polylines : list of ndarray of shape (N, 2)
        One per sub-path; a closed sub-path does not repeat its first point.
    closed : list of bool
    fill, stroke : str or None
    fill_rule : str
    stroke_width : float
        For cosmetic strokes (drawn at constant width); 0 otherwise.
    opacity : float
    """

    polylines: list
    closed: list
    fill: str | None
    stroke: str | None
    fill_rule: str
    stroke_width: float
    opacity: float

    def d(self, digits=4):
        """SVG path data of the polylines."""
        out = []
        for pl, c in zip(self.polylines, self.closed, strict=True):
            if len(pl) == 0:
                continue
            body = " ".join(f"{x:.{digits}f},{y:.{digits}f}" for x, y in pl)
            out.append(f"M{body}" + (" Z" if c else ""))
        return " ".join(out)


def apply_stroke(definition, path, width=None, shear=0.0, twist=0.0, reverse=False,
                 joint="mitre", miter_limit=4.0, tolerance=0.1, fill=None, stroke=None,
                 fold_step=0.0, library=None):
    """Redraw ``definition``'s picture along ``path`` (§4.1).

    Parameters
    ----------
    definition : StrokeDefinition
    path : Path or str
        The application path, or SVG path data for one.
    width : float, knots or callable, optional
        Stroke width (defaults to the reference thickness).
    shear, twist : float, knots or callable
        Angles in radians (see :class:`SkeletalMap`).
    reverse : bool
    joint : {"mitre", "bevel", "round"}
    miter_limit : float
    tolerance : float
        Largest distance between the output polylines and the exact deformation.
    fill, stroke : str, optional
        Colour overrides (the definition is left untouched).
    fold_step : float
        Smallest spacing of the ribs that fold avoidance tests densely (see
        :class:`SkeletalMap`).
    library : dict, optional
        Name → definition, where the sub-strokes of a higher-order definition are looked up
        (then the built-in library) each time the stroke is drawn.

    Returns
    -------
    list of DeformedItem
        The picture items, then the sub-strokes' items, in painting order; an image or a
        gradient fill gives a :class:`~linework.skeletal.picture_mesh.DeformedImage` or
        :class:`~linework.skeletal.picture_mesh.DeformedShading` (its outline and a mesh).

    Notes
    -----
    A definition with anchoring or sub-strokes is laid out for the application's aspect
    factor first, and its sub-strokes are drawn as :mod:`linework.skeletal.compose`
    describes; a plain definition is mapped directly.
    """
    if isinstance(path, str):
        path = parse_path(path)
    if not tolerance > 0:
        raise DocumentError(f"tolerance must be positive, got {tolerance!r}")
    if not definition.is_plain:
        from linework.skeletal.compose import apply_composite

        return apply_composite(definition, path, width=width, shear=shear, twist=twist,
                               reverse=reverse, joint=joint, miter_limit=miter_limit,
                               tolerance=tolerance, fill=fill, stroke=stroke,
                               fold_step=fold_step, library=library)
    smap = SkeletalMap(path, width=definition.thickness if width is None else width,
                       shear=shear, twist=twist, reverse=reverse, joint=joint,
                       miter_limit=miter_limit, extent=definition.extent(),
                       fold_step=fold_step)
    scale = np.array([definition.length, definition.thickness])
    subpaths = [[(sp.ctrl / scale, sp.is_line, sp.closed) for sp in item.subpaths]
                for item in definition.items]
    return deform_items(smap, definition.items, subpaths, tolerance, fill, stroke, scale)


def deform_items(smap, items, subpaths, tolerance, fill=None, stroke=None, picture_scale=None):
    """Deform picture items given in parametric coordinates.

    Parameters
    ----------
    smap : SkeletalMap
    items : list of PictureItem
        Their colours, fill rules and cosmetic widths.
    subpaths : list of list of (ndarray of shape (K, 4, 2), ndarray of shape (K,), bool)
        Per item, per sub-path: control points in ``(u, v)``, line flags, closed flag.
    tolerance : float
    fill, stroke : str, optional
        Colour overrides.
    picture_scale : ndarray of shape (2,), optional
        The definition's (length, thickness): definition coordinates per ``(u, v)``, where
        images and gradient fills are placed. Without it they are drawn as their flat
        stand-ins (a gradient's mean colour; an image not at all).

    Returns
    -------
    list of DeformedItem
    """
    # all sub-paths of all items in one batch: one vectorised subdivision
    ctrls, lines, owners = [], [], []
    for item_subs in subpaths:
        for ctrl_uv, is_line, _closed in item_subs:
            owners.append(np.full(len(ctrl_uv), len(ctrls)))
            ctrls.append(ctrl_uv)
            lines.append(is_line)
    if not ctrls:
        return []
    ctrl = np.concatenate(ctrls)
    is_line = np.concatenate(lines)
    owner = np.concatenate(owners)
    seg, _t, pts, _end = deform_segments(smap, ctrl, is_line, tolerance=tolerance)
    sub = owner[seg]
    cuts = np.searchsorted(sub, np.arange(len(ctrls) + 1))
    out, k = [], 0
    for item, item_subs in zip(items, subpaths, strict=True):
        polys, closed = [], []
        for _ctrl, _line, is_closed in item_subs:
            pl = pts[cuts[k]:cuts[k + 1]]
            if not is_closed:
                last = _end[np.flatnonzero(owner == k)[-1]]
                pl = np.vstack([pl, last])
            polys.append(pl)
            closed.append(is_closed)
            k += 1
        done = DeformedItem(polys, closed,
                            fill=fill if (fill is not None and item.fill) else item.fill,
                            stroke=stroke if (stroke is not None and item.stroke)
                            else item.stroke,
                            fill_rule=item.fill_rule,
                            stroke_width=item.stroke_width if item.cosmetic else 0.0,
                            opacity=item.opacity)
        # images and gradient fills (picture_items.py) add a mesh inside the deformed outline
        more = getattr(item, "deform_picture", None)
        if more is None or picture_scale is None:
            out.append(done)
        else:
            out.append(more(smap, done, picture_scale, tolerance, fill))
    return out


__all__ = ["DeformedItem", "Path", "SkeletalMap", "apply_stroke", "deform_items"]
