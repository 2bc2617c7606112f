"""A triangle mesh as a struct of arrays, with cached topology.

Every object of a scene is merged into one :class:`Mesh`; ``face_object`` tells which object
each face belongs to. Derived data (normals, edges, adjacency) is computed once, on first use,
and cached on the instance: meshes are treated as immutable once built.
"""

from __future__ import annotations

from functools import cached_property

import numpy as np

from linework.geometry.arrays import scatter_add


class Mesh:
    """Triangle soup with per-face object and material indices.

    Parameters
    ----------
    vertices : ndarray of shape (V, 3)
        World-space positions.
    faces : ndarray of shape (F, 3)
        Vertex indices, counter-clockwise seen from outside.
    face_object : ndarray of shape (F,), optional
        Object index of each face (0 if absent).
    face_material : ndarray of shape (F,), optional
        Scene-wide material index of each face (0 if absent).
    """

    def __init__(self, vertices, faces, face_object=None, face_material=None):
        self.vertices = np.ascontiguousarray(vertices, dtype=np.float64).reshape(-1, 3)
        self.faces = np.ascontiguousarray(faces, dtype=np.int64).reshape(-1, 3)
        n = len(self.faces)
        self.face_object = (
            np.zeros(n, np.int32) if face_object is None else np.asarray(face_object, np.int32)
        )
        self.face_material = (
            np.zeros(n, np.int32) if face_material is None else np.asarray(face_material, np.int32)
        )

    @property
    def n_vertices(self) -> int:
        return len(self.vertices)

    @property
    def n_faces(self) -> int:
        return len(self.faces)

    # --- per face -----------------------------------------------------------------------

    @cached_property
    def face_cross(self):
        """Unnormalised face normals (twice the area), ndarray of shape (F, 3)."""
        v0 = self.vertices[self.faces[:, 0]]
        e1 = self.vertices[self.faces[:, 1]] - v0
        e2 = self.vertices[self.faces[:, 2]]
        e2 -= v0
        return np.cross(e1, e2)

    @cached_property
    def face_areas(self):
        """ndarray of shape (F,)."""
        return 0.5 * np.linalg.norm(self.face_cross, axis=1)

    @cached_property
    def face_normals(self):
        """Unit face normals, ndarray of shape (F, 3); zero for degenerate faces."""
        c = self.face_cross
        length = np.linalg.norm(c, axis=1)
        out = np.zeros_like(c)
        ok = length > 0
        out[ok] = c[ok] / length[ok, None]
        return out

    @cached_property
    def face_centroids(self):
        """ndarray of shape (F, 3)."""
        return self.vertices[self.faces].mean(axis=1)

    # --- edges --------------------------------------------------------------------------

    @cached_property
    def _edge_topology(self):
        # face edge k runs from corner k to corner k+1; indices fit 32 bits, and every
        # temporary array counts (a fresh large array costs its page faults)
        small = np.int32 if self.n_vertices < 2**31 else np.int64
        a = self.faces.astype(small)
        b = a[:, [1, 2, 0]]
        lo = np.minimum(a, b).ravel()
        hi = np.maximum(a, b).ravel()
        del a, b
        key = lo.astype(np.int64)
        key *= np.int64(max(self.n_vertices, 1))
        key += hi
        # one sort gives the unique edges, each face edge's index and the faces of each edge;
        # packing the face-edge index into the low bits lets a plain sort stand for argsort
        n_keys = len(key)
        idx_bits = max(int(n_keys).bit_length(), 1)
        key_bits = int(max(int(key.max()) if n_keys else 0, 1)).bit_length()
        if key_bits + idx_bits <= 62:
            key <<= idx_bits
            key |= np.arange(n_keys, dtype=np.int64)
            key.sort()
            order = np.bitwise_and(key, (1 << idx_bits) - 1).astype(np.int64)
            key >>= idx_bits
            sorted_key = key
        else:
            order = np.argsort(key)
            sorted_key = key[order]
        is_first = np.empty(n_keys, bool)
        if n_keys:
            is_first[0] = True
            np.not_equal(sorted_key[1:], sorted_key[:-1], out=is_first[1:])
        del sorted_key, key
        starts = np.flatnonzero(is_first)
        counts = np.diff(np.append(starts, n_keys))
        edge_of_sorted = np.cumsum(is_first, dtype=np.int64)
        edge_of_sorted -= 1
        face_edges = np.empty(n_keys, np.int64)
        face_edges[order] = edge_of_sorted
        del edge_of_sorted, is_first
        face_edges = face_edges.reshape(-1, 3)
        first = order[starts]
        edges = np.stack([lo[first], hi[first]], axis=1).reshape(-1, 2).astype(np.int64)
        edge_faces = np.full((len(starts), 2), -1, np.int64)
        edge_faces[:, 0] = first // 3
        two = counts >= 2
        edge_faces[two, 1] = order[starts[two] + 1] // 3
        return edges, face_edges, edge_faces, counts

    @property
    def edges(self):
        """Unique undirected edges, ndarray of shape (E, 2), lower vertex index first."""
        return self._edge_topology[0]

    @property
    def face_edges(self):
        """Edge index of each face's edge k (corner k to k+1), ndarray of shape (F, 3)."""
        return self._edge_topology[1]

    @property
    def edge_faces(self):
        """Two faces of each edge, ndarray of shape (E, 2); -1 where absent.

        Non-manifold edges (more than two faces) keep two of them.
        """
        return self._edge_topology[2]

    @property
    def edge_face_count(self):
        """Number of faces on each edge, ndarray of shape (E,)."""
        return self._edge_topology[3]

    @cached_property
    def edge_cos_dihedral(self):
        """Cosine of the angle between the two face normals of each edge, shape (E,).

        1 on flat edges, -1 on a knife edge; 1 on border edges (they have one face).
        """
        ef = self.edge_faces
        n = self.face_normals
        inner = ef[:, 1] >= 0
        if inner.all():  # a closed mesh: no masked copies of the big index arrays
            return np.einsum("ij,ij->i", n[ef[:, 0]], n[ef[:, 1]])
        out = np.ones(len(ef))
        out[inner] = np.einsum("ij,ij->i", n[ef[inner, 0]], n[ef[inner, 1]])
        return out

    def crease_mask(self, crease_angle):
        """Edges whose faces meet at an angle below ``crease_angle`` degrees (Blender's rule).

        Parameters
        ----------
        crease_angle : float
            In degrees; 180 is flat. An edge is a crease when the angle between its faces
            (180° minus the angle between their normals) is below it.

        Returns
        -------
        ndarray of shape (E,), bool
        """
        threshold = np.cos(np.radians(180.0 - crease_angle))
        inner = self.edge_face_count == 2
        return inner & (self.edge_cos_dihedral < threshold)

    # --- normals ------------------------------------------------------------------------

    def corner_normals(self, split_edges=None):
        """Vertex normals per face corner, averaged within smoothing groups.

        The faces around a vertex are grouped through the edges that are not split (as
        Blender's smoothing by angle does); each group averages its faces' normals, weighted by
        the corner angle.

        Parameters
        ----------
        split_edges : ndarray of shape (E,), bool, optional
            Edges across which normals are not shared (creases). Border and non-manifold
            edges always split.

        Returns
        -------
        ndarray of shape (F, 3, 3)
            Unit normal of corner k of face f at ``[f, k]``.
        """
        from scipy.sparse import coo_matrix
        from scipy.sparse.csgraph import connected_components

        nf = self.n_faces
        split = self.edge_face_count != 2
        if split_edges is not None:
            split = split | np.asarray(split_edges, bool)
        weighted = self.face_normals[:, None, :] * self.corner_angles[:, :, None]
        if not split.any():
            acc = scatter_add(self.faces.ravel(), weighted.reshape(-1, 3), self.n_vertices)
            out = acc[self.faces]
        else:
            # link corners of the two faces of every shared edge at both its vertices
            keep = ~split
            e_idx = np.nonzero(keep)[0]
            f0, f1 = self.edge_faces[e_idx, 0], self.edge_faces[e_idx, 1]
            rows, cols = [], []
            for end in (0, 1):
                v = self.edges[e_idx, end]
                c0 = f0 * 3 + np.argmax(self.faces[f0] == v[:, None], axis=1)
                c1 = f1 * 3 + np.argmax(self.faces[f1] == v[:, None], axis=1)
                rows.append(c0)
                cols.append(c1)
            rows = np.concatenate(rows)
            cols = np.concatenate(cols)
            graph = coo_matrix((np.ones(len(rows), np.int8), (rows, cols)), shape=(3 * nf, 3 * nf))
            _, group = connected_components(graph, directed=False)
            acc = scatter_add(group, weighted.reshape(-1, 3), int(group.max()) + 1)
            out = acc[group].reshape(nf, 3, 3)
        length = np.linalg.norm(out, axis=2, keepdims=True)
        fallback = np.broadcast_to(self.face_normals[:, None, :], out.shape)
        return np.where(length > 1e-300, out / np.maximum(length, 1e-300), fallback)

    @cached_property
    def corner_angles(self):
        """Interior angle at each face corner, ndarray of shape (F, 3), radians."""
        v = self.vertices[self.faces]
        # unit edge vectors: edge k runs from corner k to corner k + 1
        e = np.roll(v, -1, axis=1) - v
        length = np.linalg.norm(e, axis=2, keepdims=True)
        e = np.divide(e, length, out=np.zeros_like(e), where=length > 0)
        # the angle at corner k lies between edge k and the reversed edge k - 1
        cos = -np.einsum("fki,fki->fk", e, np.roll(e, 1, axis=1))
        return np.arccos(np.clip(cos, -1.0, 1.0))

    @cached_property
    def vertex_normals(self):
        """Angle-weighted vertex normals ignoring creases, ndarray of shape (V, 3)."""
        weighted = self.face_normals[:, None, :] * self.corner_angles[:, :, None]
        acc = scatter_add(self.faces.ravel(), weighted.reshape(-1, 3), self.n_vertices)
        length = np.linalg.norm(acc, axis=1, keepdims=True)
        return np.divide(acc, length, out=np.zeros_like(acc), where=length > 0)

    @cached_property
    def mean_edge_length(self) -> float:
        if len(self.edges) == 0:
            return 0.0
        d = self.vertices[self.edges[:, 1]] - self.vertices[self.edges[:, 0]]
        return float(np.linalg.norm(d, axis=1).mean())

    @cached_property
    def bounds(self):
        """ndarray of shape (2, 3): minimum and maximum corner."""
        if self.n_vertices == 0:
            return np.zeros((2, 3))
        return np.stack([self.vertices.min(0), self.vertices.max(0)])
