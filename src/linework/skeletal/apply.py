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
                 fold_step=0.0):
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

    Returns
    -------
    list of DeformedItem
        One per picture item; an image or a gradient fill gives a
        :class:`~linework.skeletal.picture_mesh.DeformedImage` or
        :class:`~linework.skeletal.picture_mesh.DeformedShading` (its outline and a mesh).
    """
    if isinstance(path, str):
        path = parse_path(path)
    if not tolerance > 0:
        raise DocumentError(f"tolerance must be positive, got {tolerance!r}")
    smap = SkeletalMap(path, width=definition.thickness if width is None else width,
                       shear=shear, twist=twist, reverse=reverse, joint=joint,
                       miter_limit=miter_limit, extent=definition.extent(),
                       fold_step=fold_step)
    scale = np.array([definition.length, definition.thickness])
    # all sub-paths of all items in one batch: one vectorised subdivision
    ctrls, lines, owners = [], [], []
    for item in definition.items:
        for sp in item.subpaths:
            owners.append(np.full(len(sp.ctrl), len(ctrls)))
            ctrls.append(sp.ctrl / scale)
            lines.append(sp.is_line)
    if not ctrls:
        return []
    ctrl = np.concatenate(ctrls)
    is_line = np.concatenate(lines)
    owner = np.concatenate(owners)
    seg, _t, pts, _end = deform_segments(smap, ctrl, is_line, tolerance=tolerance)
    sub = owner[seg]
    cuts = np.searchsorted(sub, np.arange(len(ctrls) + 1))
    out, k = [], 0
    for item in definition.items:
        polys, closed = [], []
        for sp in item.subpaths:
            pl = pts[cuts[k]:cuts[k + 1]]
            if not sp.closed:
                last = _end[np.flatnonzero(owner == k)[-1]]
                pl = np.vstack([pl, last])
            polys.append(pl)
            closed.append(sp.closed)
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
        out.append(done if more is None else more(smap, done, scale, tolerance, fill))
    return out


__all__ = ["DeformedItem", "Path", "SkeletalMap", "apply_stroke"]
