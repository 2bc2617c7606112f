"""Deformed images and gradients (``picture_mesh.py``) as elements of a Drawing.

A page's :class:`~linework.skeletal.picture_mesh.DeformedImage` or
:class:`~linework.skeletal.picture_mesh.DeformedShading` becomes a
:class:`~linework.marks.drawing.DrawingPicture` (:func:`drawing_picture`): its outline, its
mesh (positions, triangles, texel coordinates or vertex colours) and the image's pixels, in
Freestyle coordinates. The marks back ends draw it (``linework.marks.picture_meshes``: skia's
``drawVertices`` with mipmapping in PNG, a raster tile clipped by the vector outline in SVG and
PDF); the mipmap and level-of-detail helpers are re-exported here for the skeletal code that
used them from this module.
"""

from __future__ import annotations

import numpy as np

from linework.marks.picture_meshes import level_of_detail, mip_pyramid, vertex_levels
from linework.skeletal.picture_mesh import DeformedImage, DeformedShading


def is_mesh_item(item):
    """Whether a page item is drawn as a mesh (an image or a gradient fill)."""
    return isinstance(item, DeformedImage | DeformedShading) and item.mesh is not None


def drawing_picture(item, height, sampling=None):
    """The :class:`~linework.marks.drawing.DrawingPicture` of a deformed image or gradient.

    Parameters
    ----------
    item : DeformedImage or DeformedShading
        Page coordinates (SVG's: y down).
    height : float or None
        The page height: y is flipped up; None keeps the coordinates as they are (items
        already in Freestyle coordinates, as the skeletal marks' are).
    sampling : {"mipmap", "linear", "nearest"}, optional
        Overrides an image's own sampling (for comparisons).

    Returns
    -------
    DrawingPicture or None
        None when the outline is empty.
    """
    from linework.marks.drawing import DrawingPicture

    def up(xy):
        out = np.array(xy, dtype=float).reshape(-1, 2)
        if height is not None:
            out[:, 1] = height - out[:, 1]
        return out

    outline = [up(pl) for pl in item.polylines if len(pl)]
    if not outline:
        return None
    mesh = item.mesh
    image = isinstance(item, DeformedImage)
    return DrawingPicture(
        outline=outline,
        positions=up(mesh.positions),
        triangles=np.asarray(mesh.triangles, np.int64).reshape(-1, 3),
        tex=np.asarray(mesh.tex, float) if image else None,
        colors=None if image else np.asarray(mesh.colors, float),
        image=item.image.pixels if image else None,  # shared, not copied: one pyramid for all
        sampling=(sampling or item.image.sampling) if image else "mipmap",
        alpha=float(item.opacity),
        fill_rule=item.fill_rule,
    )


__all__ = ["drawing_picture", "is_mesh_item", "level_of_detail", "mip_pyramid",
           "vertex_levels"]
