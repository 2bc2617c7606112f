"""Reading anchored parts, example instances and sub-strokes from an SVG definition.

An illustrator marks them with attributes (``data-*`` attributes on a group reach every shape
inside it):

* ``data-anchor="x,y"``: the shape (or group) is a zeroth-order anchored part whose anchor
  origin is the point (x, y) in the SVG's own (root) coordinates, where the picture is drawn.
  Shapes with the same value form one part.
* ``data-aspect="1.5"``: the shape (or group) belongs to the example instance for that aspect
  factor, drawn with the same backbone origin and direction, its box ``1.5·L`` long. Each
  instance repeats the picture's shapes in the same order and structure, their points moved.
* ``data-substroke="name"``: a path that is not drawn but is an application of the
  definition ``name`` (``self`` for recursion) along it, with ``data-width`` (in the SVG's
  units), optional ``data-shear`` (degrees) and ``data-joint``.

Instances may also be separate SVG files, each with its own backbone and thickness: their
aspect factor is ``data-aspect`` on their backbone, or else ``(L_i / T_i) / (L / T)``.
"""

from __future__ import annotations

import math

import numpy as np

from linework.errors import DocumentError


def _float_attr(e, key, label, default=None):
    raw = e.values.get(key)
    if raw is None:
        if default is None:
            raise DocumentError(f"{label}: element {e.id or type(e).__name__} needs {key}")
        return default
    try:
        return float(raw)
    except ValueError:
        raise DocumentError(f"{label}: {key}={raw!r} is not a number") from None


def read_picture(shapes, hinv, scale, outline_strokes, label, pictures=None):
    """Items, sub-strokes, anchored parts and instances of the shapes of a definition.

    Parameters
    ----------
    shapes : list of (int, svgelements.Shape or svgelements.SVGImage)
        The picture's shapes and images (backbone and thickness elements left out), each with
        its index in ``doc.elements()``.
    hinv : ndarray of shape (3, 3)
        Picture coordinates -> definition coordinates.
    scale : float
        Picture units per definition unit.
    pictures : linework.skeletal.picture_items.SvgPictures, optional
        Reads images and gradient fills (without it, images are skipped and gradients are
        black).

    Returns
    -------
    items : list of PictureItem
    substrokes : list of SubStroke
    parts : list of AnchorPart
    instances : dict
        Aspect factor -> (list of PictureItem, list of SubStroke).
    """
    from linework.skeletal.anchoring import AnchorPart

    groups = {}
    for index, e in shapes:
        raw = e.values.get("data-aspect")
        key = None
        if raw is not None:
            try:
                key = float(raw)
            except ValueError:
                raise DocumentError(f"{label}: data-aspect={raw!r} is not a number") from None
        groups.setdefault(key, []).append((index, e))
    items, subs, anchors = _read(groups.pop(None, []), hinv, scale, outline_strokes, label,
                                 pictures)
    parts = []
    for (ox, oy), (item_ix, sub_ix) in anchors.items():
        origin = _apply_point(hinv, ox, oy)
        parts.append(AnchorPart(origin, tuple(item_ix), tuple(sub_ix)))
    instances = {}
    for aspect, group in groups.items():
        it, sb, _ = _read(group, hinv, scale, outline_strokes, f"{label} (data-aspect {aspect:g})",
                          pictures)
        instances[aspect] = (it, sb)
    return items, subs, parts, instances


def _apply_point(h, x, y):
    q = h @ np.array([x, y, 1.0])
    return (float(q[0] / q[2]), float(q[1] / q[2]))


def _read(shapes, hinv, scale, outline_strokes, label, pictures):
    import svgelements as se

    from linework.skeletal.definition import _apply_h, _items_from_shape, _subpaths_from_d
    from linework.skeletal.substroke import SubStroke

    items, subs, anchors = [], [], {}
    for index, e in shapes:
        anchor = e.values.get("data-anchor")
        key = None
        if anchor is not None:
            try:
                x, y = (float(v) for v in anchor.replace(",", " ").split())
            except ValueError:
                raise DocumentError(f"{label}: data-anchor={anchor!r} must be 'x,y'") from None
            key = (x, y)
        name = e.values.get("data-substroke")
        if name is not None:
            d = se.Path(e).d()
            sp = _subpaths_from_d(d)
            if len(sp) != 1:
                raise DocumentError(f"{label}: sub-stroke {e.id or name!r} must be one path")
            ctrl = _apply_h(hinv, sp[0].ctrl)
            width = _float_attr(e, "data-width", label) / scale
            shear = math.radians(_float_attr(e, "data-shear", label, 0.0))
            try:
                subs.append(SubStroke(name, ctrl, sp[0].is_line, sp[0].closed, width, shear,
                                      joint=e.values.get("data-joint", "mitre"), id=e.id))
            except DocumentError as exc:
                raise DocumentError(f"{label}: {exc}") from None
            if key is not None:
                anchors.setdefault(key, ([], []))[1].append(len(subs) - 1)
            continue
        if isinstance(e, se.SVGImage):
            new = pictures.image_item(e, index) if pictures is not None else []
        else:
            new = _items_from_shape(e, hinv, scale, outline_strokes, label, pictures, index)
        for it in new:
            it.id = e.id
        if key is not None:
            anchors.setdefault(key, ([], []))[0].extend(range(len(items), len(items) + len(new)))
        items.extend(new)
    return items, subs, anchors


def instance_from_definition(inst_def, length, thickness, aspect=None):
    """An :class:`~linework.skeletal.anchoring.Instance` from a definition read from its own
    file (its own backbone and thickness), scaled to ``thickness``."""
    from linework.skeletal.anchoring import Instance, SubStrokeShape
    from linework.skeletal.definition import SubPath

    k = thickness / inst_def.thickness
    if aspect is None:
        aspect = (inst_def.length / inst_def.thickness) / (length / thickness)
    items = [[SubPath(sp.ctrl * k, sp.is_line, sp.closed) for sp in it.subpaths]
             for it in inst_def.items]
    subs = [SubStrokeShape(s.ctrl * k, s.is_line, s.closed, s.width * k, s.shear)
            for s in inst_def.substrokes]
    return Instance(aspect, items, subs)


__all__ = ["instance_from_definition", "read_picture"]
