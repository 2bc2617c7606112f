"""Higher-order and recursive strokes (Hsu & Lee 1994, §5.3), and anchored application.

A definition may hold sub-stroke applications besides its picture items
(:class:`~linework.skeletal.substroke.SubStroke`). Drawing it along a path:

1. The aspect factor ``r = (ℓ / W̄) / (L / T)`` is found (``W̄`` the mean width) and the
   picture and the sub-strokes' paths and shear-width points are laid out for it
   (:mod:`anchoring`); the picture items are deformed by the main map.
2. *Deferred application* (the default): every sub-stroke path, laid out, is mapped through
   the main stroke's map (the deformed application path, a polyline within half the
   tolerance), and the sub-stroke's definition is applied along it. Its width is the
   sub-stroke's width scaled in proportion to the main stroke's width where each point of the
   path lands, ``w · W(u) / T``; its shear and joint are its own. The sub-stroke's own
   anchoring then sees the aspect factor of the deformed path.
3. *Flattened definition* (``mode="flattened"``): the sub-strokes are applied first, in
   definition coordinates at their own widths, and their output becomes ordinary picture
   items that deform with the main stroke (:func:`flatten`). Anchoring parts that select a
   sub-stroke select its flattened items; instances describe only the original items (the
   flattened ones stretch), which is the paper's point: flattening loses the sub-strokes'
   anchoring.

Sub-strokes name their definitions; the names are looked up in the library given to
:func:`~linework.skeletal.apply.apply_stroke` (a dict), then in the built-in library, each
time a stroke is drawn: an edited definition changes every application of it.

A sub-stroke applying ``self`` makes a recursive stroke. Escape-time rendering recurs until
the depth cap (``recursion.max_depth`` levels, the top application being level 1) or until a
``self`` application is smaller than ``recursion.min_size`` (the larger of its path length
and its width), and draws the terminal stroke there instead. A recursion with neither is bad
input; one whose maps do not contract is stopped by its depth cap. Measured rendering (random
iteration) is :mod:`linework.skeletal.recursion`'s.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from linework.errors import DocumentError
from linework.skeletal.anchoring import (
    Anchoring,
    AnchorPart,
    Instance,
    SubStrokeShape,
    _indices,
    aspect_factor,
    layout,
    mean_width,
)
from linework.skeletal.apply import apply_stroke, deform_items
from linework.skeletal.deform import SkeletalMap, deform_segments
from linework.skeletal.path import Path
from linework.skeletal.substroke import DEFAULT_TERMINAL, SELF

MAX_LEVELS = 64  # a recursion stopped by size alone still ends here
MAX_APPLICATIONS = 20_000  # sub-stroke applications in one top-level stroke (a few ms each)


@dataclass
class _Walk:
    """What one top-level application has done so far (shared by all its levels)."""

    library: dict | None
    applications: int = 0
    stack: list = field(default_factory=list)  # definitions being drawn, by name


def resolve_name(name, library, where):
    """The definition called ``name``: ``library`` first, then the built-in library.

    Raises
    ------
    DocumentError
        Neither holds it.
    """
    if library is not None and name in library:
        return library[name]
    from linework.skeletal.library import resolve

    try:
        return resolve(name)
    except DocumentError:
        held = ", ".join(sorted(library)) if library else "none"
        raise DocumentError(f"{where}: no definition {name!r} in the library (it holds "
                            f"{held}) nor built in") from None


def width_at(width, u, default):
    """Stroke width at stroke positions ``u`` (a number, knots or a callable of u)."""
    u = np.asarray(u, float)
    if width is None:
        return np.full(u.shape, float(default))
    if callable(width):
        return np.asarray(width(u), float)
    if np.isscalar(width):
        return np.full(u.shape, float(width))
    k = np.asarray(width, float)
    order = np.argsort(k[:, 0], kind="stable")
    return np.interp(u, k[order, 0], k[order, 1])


def apply_composite(definition, path, *, width=None, shear=0.0, twist=0.0, reverse=False,
                    joint="mitre", miter_limit=4.0, tolerance=0.1, fill=None, stroke=None,
                    fold_step=0.0, library=None, _walk=None, _level=1):
    """:func:`~linework.skeletal.apply.apply_stroke` for anchored and higher-order strokes.

    Parameters are those of ``apply_stroke``; ``_walk`` and ``_level`` carry the recursion.

    Returns
    -------
    list of DeformedItem
    """
    walk = _walk if _walk is not None else _Walk(library)
    definition.check_recursion()
    rec = definition.recursion
    if (_level == 1 and definition.is_recursive and rec is not None
            and rec.rendering == "measured"):
        from linework.skeletal.recursion import measured_items

        return measured_items(definition, path, width=width, shear=shear, twist=twist,
                              reverse=reverse, joint=joint, miter_limit=miter_limit,
                              fill=fill, library=walk.library)
    main = definition
    covered = None
    item_tol = tolerance
    if definition.mode == "flattened" and definition.substrokes:
        # the flattened picture within a quarter of the tolerance once the main map has
        # scaled it (by W/T across, ℓ/L along, up to twice that on the outside of a bend),
        # the main map within the rest: together within the tolerance of the composition
        grow = 2.0 * max(mean_width(width, definition.thickness) / definition.thickness,
                         path.length / definition.length)
        main, covered = flatten(definition, walk.library, 0.25 * tolerance / grow)
        item_tol = 0.75 * tolerance
    wdef = main.thickness if width is None else width
    r = aspect_factor(main.length, main.thickness, path.length,
                      mean_width(width, main.thickness))
    shapes_in = [_shape(s) for s in main.substrokes]
    lay = layout(main.anchoring, [it.subpaths for it in main.items], shapes_in, r,
                 main.item_ids(), main.substroke_ids(), covered_items=covered,
                 where=f"definition {main.name!r}: anchoring")
    scale = np.array([r * main.length, main.thickness])
    subpaths = [[(c / scale, line, closed) for c, line, closed in item] for item in lay.items]
    smap = SkeletalMap(path, width=wdef, shear=shear, twist=twist, reverse=reverse,
                       joint=joint, miter_limit=miter_limit,
                       extent=_extent(subpaths, lay.substrokes, main.thickness),
                       fold_step=fold_step)
    # images and gradients are placed by the definition's own box (not by the layout's)
    out = deform_items(smap, main.items, subpaths, item_tol, fill, stroke,
                       np.array([main.length, main.thickness]))
    shapes_uv = [SubStrokeShape(s.ctrl / scale, s.is_line, s.closed, s.width, s.shear)
                 for s in lay.substrokes]
    out.extend(apply_substrokes(definition, main, shapes_uv, smap,
                                lambda u: width_at(width, u, main.thickness), tolerance,
                                fill=fill, stroke=stroke, fold_step=fold_step, walk=walk,
                                level=_level))
    return out


def apply_substrokes(definition, main, shapes_uv, smap, width_of, tolerance, *, fill=None,
                     stroke=None, fold_step=0.0, walk=None, level=1, library=None):
    """Deferred application of a laid-out definition's sub-strokes along a main map.

    Each sub-stroke path (laid out, in the main map's parametric coordinates) is mapped
    through ``smap`` into a polyline within half the tolerance, and the sub-stroke's
    definition is applied along it at its width scaled with the main stroke's, ``w W(u) / T``.
    The skeletal marks use it too (``marks/skeletal_substrokes.py``), with their own map.

    Parameters
    ----------
    definition : StrokeDefinition
        The definition being drawn (what ``self`` applies).
    main : StrokeDefinition
        Its drawn form (``definition`` itself, or its flattened copy): sub-strokes, thickness.
    shapes_uv : list of SubStrokeShape
        ``main.substrokes`` laid out, their control points in ``smap``'s ``(u, v)``; widths
        in definition units.
    smap : SkeletalMap
    width_of : callable
        ``u -> W(u)``: the main stroke's width at ``smap``'s parameters ``u``.
    tolerance : float
    fill, stroke : str, optional
        Colour overrides.
    fold_step : float
    walk : _Walk, optional
        The top-level application's bookkeeping (a new one from ``library`` if None).
    level : int
        The recursion level of ``definition``'s application (1 at the top).
    library : dict, optional

    Returns
    -------
    list of DeformedItem
    """
    walk = walk if walk is not None else _Walk(library)
    out = []
    for j, (sub, shape) in enumerate(zip(main.substrokes, shapes_uv, strict=True)):
        where = f"definition {main.name!r}: substrokes[{j}] ({sub.definition!r})"
        mapped = _mapped_path(smap, shape, tolerance)
        if mapped is None:
            continue  # the main map squeezed it to nothing
        sub_path, u_main, along = mapped
        # a mirrored sub-stroke is applied at a negated width (its left becomes its right),
        # and so is every sub-stroke of a mirrored stroke: mirror images compose
        signed = sub.sign * shape.width * np.asarray(width_of(u_main), float) / main.thickness
        w = np.abs(signed)
        # width knots in the sub-stroke's own u, which runs backwards on a reversed one
        u_sub = 1.0 - along if sub.reverse else along
        knots = float(signed[0]) if np.ptp(signed) == 0 else np.column_stack([u_sub, signed])
        target, sub_level, named = _target(definition, sub, walk, level, sub_path, w, where)
        walk.applications += 1
        if walk.applications > MAX_APPLICATIONS:
            raise DocumentError(f"definition {definition.name!r}: more than "
                                f"{MAX_APPLICATIONS} sub-stroke applications; give the "
                                "recursion a smaller max_depth or a larger min_size")
        colour = fill if fill is not None else sub.color
        scolour = stroke if stroke is not None else sub.color
        # fold avoidance need not test ribs closer than the output can show (sub-strokes
        # are small: at D/64 a deep level would test thousands of ribs per stroke)
        kwargs = dict(width=knots, shear=shape.shear, reverse=sub.reverse, joint=sub.joint,
                      miter_limit=sub.miter_limit, tolerance=tolerance, fill=colour,
                      stroke=scolour, fold_step=max(fold_step, tolerance))
        if target.is_plain:
            out.extend(apply_stroke(target, sub_path, **kwargs))
            continue
        if named:
            if any(d is target for d in walk.stack):
                chain = " -> ".join(d.name for d in walk.stack) + f" -> {target.name}"
                raise DocumentError(f"{where}: definitions apply each other in a loop "
                                    f"({chain}); a recursive stroke applies 'self'")
            walk.stack.append(target)
        try:
            out.extend(apply_composite(target, sub_path, library=walk.library, _walk=walk,
                                       _level=sub_level, **kwargs))
        finally:
            if named:
                walk.stack.pop()
    return out


def _shape(sub):
    return SubStrokeShape(sub.ctrl, sub.is_line, sub.closed, sub.width, sub.shear)


def _target(definition, sub, walk, level, sub_path, widths, where):
    """The definition a sub-stroke draws, the recursion level it is drawn at (a named or a
    terminal definition starts its own recursion at level 1) and whether it is named."""
    if sub.definition != SELF:
        return resolve_name(sub.definition, walk.library, where), 1, True
    rec = definition.recursion
    size = max(sub_path.length, float(np.mean(widths)))
    last = rec.max_depth is not None and level >= rec.max_depth
    small = rec.min_size is not None and size < rec.min_size
    if last or small or level >= MAX_LEVELS:
        term = rec.terminal if rec.terminal is not None else DEFAULT_TERMINAL
        if isinstance(term, str):
            term = resolve_name(term, walk.library, f"{where}: terminal")
        return term, 1, False
    return definition, level + 1, False


def _mapped_path(smap, shape, tolerance):
    """A sub-stroke's laid-out path (control points in the map's ``(u, v)``) through the main
    map, as a polyline :class:`Path`.

    Returns
    -------
    (Path, ndarray of shape (M,), ndarray of shape (M,)) or None
        The deformed path, the main stroke's u at its vertices, and the vertices' position
        along the deformed path (0 to 1, by length).
    """
    ctrl_uv = shape.ctrl
    seg, t, pts, end = deform_segments(smap, ctrl_uv, shape.is_line, tolerance=0.5 * tolerance)
    c = ctrl_uv[seg]
    tt = t[:, None]
    mt = 1.0 - tt
    uv = (mt**3 * c[:, 0] + 3 * mt * mt * tt * c[:, 1] + 3 * mt * tt * tt * c[:, 2]
          + tt**3 * c[:, 3])
    # the vertices in order along the path, its end (or, closed, its start again) last
    if shape.closed:
        loop = np.vstack([pts, pts[:1]])
        u_loop = np.append(uv[:, 0], uv[0, 0])
    else:
        loop = np.vstack([pts, end[-1]])
        u_loop = np.append(uv[:, 0], ctrl_uv[-1, 3, 0])
    step = np.hypot(*np.diff(loop, axis=0).T)
    # steps far below the tolerance are rounding (a map squeezing a part to a point): a
    # path with them has no tangent there
    keep = np.r_[True, step > 1e-6 * tolerance]
    loop, u_loop = loop[keep], u_loop[keep]
    step = np.hypot(*np.diff(loop, axis=0).T)
    cum = np.r_[0.0, np.cumsum(step)]
    if len(loop) < 2 or not cum[-1] > 0:
        return None
    # as few vertices as a quarter of the tolerance allows: every vertex of a path is a
    # joint that every picture edge of the sub-stroke must have a vertex at, and the
    # sub-stroke's own sub-strokes would inherit them all, level after level
    kept = simplify_polyline(loop, 0.25 * tolerance)
    loop, u_loop = loop[kept], u_loop[kept]
    cum = np.r_[0.0, np.cumsum(np.hypot(*np.diff(loop, axis=0).T))]
    frac = cum / cum[-1]
    if shape.closed and len(loop) > 3:
        return Path.polyline(loop[:-1], closed=True), u_loop[:-1], frac[:-1]
    return Path.polyline(loop), u_loop, frac


def simplify_polyline(points, tolerance):
    """Douglas–Peucker: the vertices to keep so that the polyline moves at most ``tolerance``.

    All open intervals are split at once on each round (vectorised over the vertices).

    Parameters
    ----------
    points : ndarray of shape (N, 2)
    tolerance : float

    Returns
    -------
    ndarray of shape (N,), bool
        The first and last vertices are always kept.
    """
    n = len(points)
    keep = np.zeros(n, bool)
    keep[[0, -1]] = True
    lo = np.array([0])
    hi = np.array([n - 1])
    while len(lo):
        inner = hi - lo - 1
        ok = inner > 0
        lo, hi, inner = lo[ok], hi[ok], inner[ok]
        if not len(lo):
            break
        owner = np.repeat(np.arange(len(lo)), inner)
        first = np.cumsum(inner) - inner
        idx = lo[owner] + 1 + np.arange(int(inner.sum())) - first[owner]
        a, b, p = points[lo[owner]], points[hi[owner]], points[idx]
        ab = b - a
        den = np.sum(ab * ab, axis=1)
        t = np.divide(np.sum((p - a) * ab, axis=1), den, out=np.zeros(len(p)), where=den > 0)
        dist = np.hypot(*(p - (a + np.clip(t, 0.0, 1.0)[:, None] * ab)).T)
        worst = np.maximum.reduceat(dist, first)
        split = worst > tolerance
        if not np.any(split):
            break
        # the farthest vertex of each interval to split (the first of equals)
        at = dist == worst[owner]
        at &= split[owner]
        pick_owner, pick_first = np.unique(owner[at], return_index=True)
        mid = idx[np.flatnonzero(at)[pick_first]]
        keep[mid] = True
        lo, hi = (np.concatenate([lo[pick_owner], mid]),
                  np.concatenate([mid, hi[pick_owner]]))
    return keep


def _extent(subpaths, shapes, thickness):
    """How far the laid-out picture and its sub-strokes reach across, in thicknesses."""
    ys = [c[..., 1].ravel() for item in subpaths for c, _l, _c in item]
    for s in shapes:
        y = s.ctrl[..., 1].ravel() / thickness
        half = 0.5 * s.width / thickness
        ys += [y + half, y - half]
    if not ys:
        return 0.5, 0.5
    y = np.concatenate(ys)
    return max(0.5, float(y.max())), max(0.5, float(-y.min()))


def flatten(definition, library=None, tolerance=0.01):
    """A higher-order definition's sub-strokes applied in definition coordinates.

    Parameters
    ----------
    definition : StrokeDefinition
    library : dict, optional
    tolerance : float
        In definition units.

    Returns
    -------
    (StrokeDefinition, int)
        An ordinary definition (its picture items, then every sub-stroke's output as items),
        and how many of its leading items are the original ones (those that anchoring
        instances describe).

    Raises
    ------
    DocumentError
        A recursive definition (``self`` cannot be flattened).
    """
    from linework.skeletal.definition import PictureItem, StrokeDefinition, SubPath

    if definition.is_recursive:
        raise DocumentError(f"definition {definition.name!r}: a recursive stroke cannot be "
                            "flattened; use mode deferred")
    items = list(definition.items)
    owner_of = {}  # sub-stroke index -> indices of its flattened items
    for j, sub in enumerate(definition.substrokes):
        where = f"definition {definition.name!r}: substrokes[{j}] ({sub.definition!r})"
        target = resolve_name(sub.definition, library, where)
        path = Path.from_pieces(
            [("line", c[0], c[3]) if line else ("cubic", *c)
             for c, line in zip(sub.ctrl, sub.is_line, strict=True)], closed=sub.closed)
        got = apply_stroke(target, path, width=sub.sign * sub.width, shear=sub.shear,
                           reverse=sub.reverse,
                           joint=sub.joint, miter_limit=sub.miter_limit, tolerance=tolerance,
                           fill=sub.color, stroke=sub.color, library=library)
        owner_of[j] = []
        for it in got:
            subs = [_polyline_subpath(pl, c, SubPath) for pl, c in
                    zip(it.polylines, it.closed, strict=True) if len(pl) >= 2]
            if not subs:
                continue
            owner_of[j].append(len(items))
            items.append(PictureItem(subs, fill=it.fill, fill_rule=it.fill_rule,
                                     stroke=it.stroke, stroke_width=it.stroke_width,
                                     cosmetic=it.stroke_width > 0, opacity=it.opacity,
                                     id=sub.id))
    anchoring = None
    if definition.anchoring:
        ids = definition.substroke_ids()
        parts = []
        for part in definition.anchoring.parts:
            picked = list(part.items)
            for ref in part.substrokes:
                for k in _indices(ref, ids, "sub-stroke",
                                  f"definition {definition.name!r}: anchoring"):
                    picked += owner_of.get(k, [])
            parts.append(AnchorPart(part.origin, tuple(picked), (), part.region))
        instances = [Instance(i.aspect, i.items, []) for i in definition.anchoring.instances]
        anchoring = Anchoring(parts, instances, definition.anchoring.interpolation)
    flat = StrokeDefinition(items, definition.length, definition.thickness,
                            name=definition.name, anchoring=anchoring)
    return flat, len(definition.items)


def _polyline_subpath(pl, closed, subpath_cls):
    pts = np.vstack([pl, pl[:1]]) if closed else pl
    a, b = pts[:-1], pts[1:]
    ctrl = np.stack([a, a + (b - a) / 3.0, a + 2.0 * (b - a) / 3.0, b], axis=1)
    return subpath_cls(ctrl, np.ones(len(a), bool), bool(closed))


def aspect_of(definition, path_length, width=None):
    """The aspect factor of ``definition`` applied along a path ``path_length`` long."""
    return aspect_factor(definition.length, definition.thickness, path_length,
                         mean_width(width, definition.thickness))


__all__ = ["MAX_APPLICATIONS", "MAX_LEVELS", "apply_composite", "apply_substrokes", "aspect_of",
           "flatten", "resolve_name", "simplify_polyline", "width_at"]
