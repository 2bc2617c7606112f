"""Quantitative invisibility of FEdges by ray casting (Embree).

For each FEdge a ray goes from the eye (or, in orthographic views, from the image plane)
towards its midpoint; every surface crossed before the midpoint adds one to its quantitative
invisibility (QI). Hits on the FEdge's own faces, and on faces that touch them, are ignored by
id: silhouette rays graze those faces, and an epsilon alone would miscount them. A second ray
continues past the midpoint to find the occludee, the shape seen behind a silhouette.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from linework.viewmap.raycast import RayCaster


@dataclass
class Visibility:
    """Per-FEdge visibility.

    Attributes
    ----------
    qi : ndarray of shape (M,), int32
    occluder_offsets : ndarray of shape (M + 1,)
        Ragged offsets into ``occluder_faces``.
    occluder_faces : ndarray of shape (K,), int64
        Faces in front of each FEdge, nearest first.
    occludee_face : ndarray of shape (M,), int64
        First face behind the midpoint (-1: background or not computed).
    occludee_distance : ndarray of shape (M,)
        Distance from the midpoint to that face (inf when none).
    """

    qi: np.ndarray
    occluder_offsets: np.ndarray
    occluder_faces: np.ndarray
    occludee_face: np.ndarray
    occludee_distance: np.ndarray


def _touching(mesh, own_faces, hit_faces):
    """Does each hit face share a vertex with one of the FEdge's own faces?

    Parameters
    ----------
    own_faces : ndarray of shape (H, 2), -1 where absent
    hit_faces : ndarray of shape (H,)

    Returns
    -------
    ndarray of shape (H,), bool
    """
    hv = mesh.faces[hit_faces]  # (H, 3)
    out = np.zeros(len(hit_faces), bool)
    for k in range(own_faces.shape[1]):
        f = own_faces[:, k]
        has = f >= 0
        ov = mesh.faces[np.maximum(f, 0)]  # (H, 3)
        same = (hv[:, :, None] == ov[:, None, :]).any(axis=(1, 2))
        out |= has & same
    return out


def fedge_visibility(mesh, camera, midpoints, own_faces, occludee_mask=None, smooth=None):
    """Quantitative invisibility, occluders and occludees of FEdges.

    Parameters
    ----------
    mesh : Mesh
    camera : Camera
    midpoints : ndarray of shape (M, 3)
        A point of each FEdge (its 3D midpoint).
    own_faces : ndarray of shape (M, 2)
        Faces of each FEdge (-1 where absent); hits on them and on faces touching them are
        ignored.
    occludee_mask : ndarray of shape (M,), bool, optional
        FEdges for which to find the occludee (silhouettes and borders).
    smooth : ndarray of shape (M,), bool, optional
        Smooth FEdges (interpolated inside a face). Their rays graze the polygonal surface,
        which near a smooth silhouette may lie a little in front of the interpolated line:
        for them, hits on faces touching their own face are ignored too. Sharp FEdges ignore
        their own faces only, so that a long sliver of a CAD mesh that shares a vertex with
        an edge still hides it.

    Returns
    -------
    Visibility
    """
    m = len(midpoints)
    caster = RayCaster.for_mesh(mesh)
    midpoints = np.asarray(midpoints, float).reshape(-1, 3)
    own_faces = np.asarray(own_faces, np.int64).reshape(-1, 2)
    if camera.is_orthographic:
        # parallel rays from the plane through the eye
        direction = np.broadcast_to(camera.forward, midpoints.shape).copy()
        dist = (midpoints - camera.eye_array) @ camera.forward
        origins = midpoints - direction * dist[:, None]
    else:
        origins = np.broadcast_to(camera.eye_array, midpoints.shape).copy()
        delta = midpoints - origins
        dist = np.linalg.norm(delta, axis=1)
        direction = delta / np.maximum(dist, 1e-300)[:, None]
    # hits within this distance of the midpoint are the FEdge's own surface
    slack = np.maximum(dist * 1e-6, 1e-9)
    ray, face, t = caster.all_hits(origins, direction, dist - slack)
    if len(ray):
        own = (face == own_faces[ray, 0]) | (face == own_faces[ray, 1])
        if smooth is not None and np.any(smooth):
            sm = np.asarray(smooth)[ray]
            own[sm] |= _touching(mesh, own_faces[ray[sm]], face[sm])
        counted = ~own
    else:
        counted = np.zeros(0, bool)
    ray, face, t = ray[counted], face[counted], t[counted]
    qi = np.bincount(ray, minlength=m).astype(np.int32)[:m]
    order = np.lexsort((t, ray))
    occluder_faces = face[order]
    occluder_offsets = np.r_[0, np.cumsum(qi)].astype(np.int64)

    occludee_face = np.full(m, -1, np.int64)
    occludee_distance = np.full(m, np.inf)
    if occludee_mask is not None and np.any(occludee_mask):
        idx = np.nonzero(occludee_mask)[0]
        start = midpoints[idx] + direction[idx] * slack[idx, None]
        remaining = np.full(len(idx), np.inf)
        live = np.arange(len(idx))
        offset = np.zeros(len(idx))
        for _ in range(16):  # skip the FEdge's own neighbourhood, a few faces at most
            if len(live) == 0:
                break
            f, tt = caster.first_hit(start[live], direction[idx[live]])
            own = np.zeros(len(live), bool)
            hit = f >= 0
            if hit.any():
                # behind the line its own faces are not an occludee; behind a smooth line,
                # whose ray grazes the polygons, neither are the faces around its face (as
                # in Freestyle, which looks past a sharp line's own faces only)
                own_hit = own_faces[idx[live[hit]]]
                near = (f[hit] == own_hit[:, 0]) | (f[hit] == own_hit[:, 1])
                if smooth is None:
                    near |= _touching(mesh, own_hit, f[hit])
                else:
                    sm = np.asarray(smooth)[idx[live[hit]]]
                    near[sm] |= _touching(mesh, own_hit[sm], f[hit][sm])
                own[hit] = near
            done = ~own
            occludee_face[idx[live[done]]] = f[done]
            remaining[live[done]] = np.where(f[done] >= 0, offset[live[done]] + tt[done], np.inf)
            step = tt[own] + slack[idx[live[own]]]
            offset[live[own]] += step
            start[live[own]] += direction[idx[live[own]]] * step[:, None]
            live = live[own]
        occludee_distance[idx] = remaining
    return Visibility(qi, occluder_offsets, occluder_faces, occludee_face, occludee_distance)
