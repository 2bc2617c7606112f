"""Ray casting against the scene's triangles with Embree (the ``embreex`` package).

One :class:`RayCaster` is built per mesh and cached on it, so that visibility and the item
buffer share a single BVH. Coordinates are shifted and scaled to the unit box before they go to
Embree's single-precision kernels, which keeps hits precise on large or far-off models.
"""

from __future__ import annotations

import numpy as np


class RayCaster:
    """First-hit and all-hits queries against a :class:`~linework.scene.mesh.Mesh`.

    Parameters
    ----------
    mesh : Mesh
    """

    def __init__(self, mesh):
        from embreex import rtcore_scene
        from embreex.mesh_construction import TriangleMesh

        lo, hi = mesh.bounds
        self.origin = lo.copy()
        extent = float(np.max(hi - lo)) if mesh.n_vertices else 1.0
        self.scale = 1.0 / extent if extent > 0 else 1.0
        self.n_faces = mesh.n_faces
        self._scene = rtcore_scene.EmbreeScene()
        verts = ((mesh.vertices - self.origin) * self.scale).astype(np.float32)
        if mesh.n_faces:
            TriangleMesh(scene=self._scene, vertices=verts, indices=mesh.faces.astype(np.int32))
            # Embree builds its BVH on the first query: do it now, so that the cost lands
            # in the preparation stage and not in the first visibility test
            self._scene.run(np.zeros((1, 3), np.float32), np.ones((1, 3), np.float32))

    @classmethod
    def for_mesh(cls, mesh):
        """The cached caster of ``mesh`` (built on first use)."""
        caster = mesh.__dict__.get("_ray_caster")
        if caster is None:
            caster = cls(mesh)
            mesh.__dict__["_ray_caster"] = caster
        return caster

    def first_hit(self, origins, directions, tmax=None):
        """Nearest hit along each ray.

        Parameters
        ----------
        origins : ndarray of shape (N, 3)
        directions : ndarray of shape (N, 3)
            Unit vectors.
        tmax : ndarray of shape (N,), optional
            Farthest distance to look (world units).

        Returns
        -------
        face : ndarray of shape (N,), int64
            Face hit, -1 for none.
        t : ndarray of shape (N,)
            World distance to the hit (inf for none).
        """
        n = len(origins)
        if n == 0 or self.n_faces == 0:
            return np.full(n, -1, np.int64), np.full(n, np.inf)
        o = ((np.asarray(origins, float) - self.origin) * self.scale).astype(np.float32)
        d = np.asarray(directions, np.float32)
        dists = None
        if tmax is not None:
            dists = (np.asarray(tmax, float) * self.scale).astype(np.float32)
        result = self._scene.run(o, d, dists=dists, output=1)
        face = result["primID"].astype(np.int64)
        t = result["tfar"].astype(np.float64) / self.scale
        t[face < 0] = np.inf
        return face, t

    def all_hits(self, origins, directions, tmax, max_hits=64):
        """Every hit along each ray up to ``tmax``, nearest first.

        Each round casts the still-open rays from just past their last hit.

        Parameters
        ----------
        origins, directions : ndarray of shape (N, 3)
        tmax : ndarray of shape (N,)
        max_hits : int
            Hits per ray at most (a guard against degenerate stacks of faces).

        Returns
        -------
        ray : ndarray of shape (H,), int64
            Ray index of each hit.
        face : ndarray of shape (H,), int64
        t : ndarray of shape (H,)
            World distance from the ray's origin.
        """
        origins = np.asarray(origins, float)
        directions = np.asarray(directions, float)
        tmax = np.asarray(tmax, float)
        n = len(origins)
        start = np.zeros(n)
        live = np.arange(n)
        rays, faces, ts = [], [], []
        # step past a hit by a small fraction of the scene size
        nudge = 1e-6 / self.scale
        for _ in range(max_hits):
            if len(live) == 0:
                break
            o = origins[live] + directions[live] * start[live, None]
            remaining = tmax[live] - start[live]
            face, t = self.first_hit(o, directions[live], np.maximum(remaining, 0.0))
            hit = (face >= 0) & (t < remaining)
            live = live[hit]
            t_abs = start[live] + t[hit]
            rays.append(live)
            faces.append(face[hit])
            ts.append(t_abs)
            start[live] = t_abs + nudge
        if not rays:
            return np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0)
        return np.concatenate(rays), np.concatenate(faces), np.concatenate(ts)
