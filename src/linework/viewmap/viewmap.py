"""The view map: the planar graph of feature lines with topology and visibility.

Everything is stored as numpy arrays (struct of arrays, ragged lists as offsets); the style
API builds light views (``ViewEdge``, ``SVertex`` …) over them.

Vocabulary (Freestyle's): an **SVertex** is a point of a feature line; an **FEdge** joins two
SVertices; a **ViewEdge** is a run of FEdges of one nature and one visibility between two
**ViewVertices**, which are either **TVertices** (two lines crossing in the image, one in front
of the other: a front and a back SVertex) or **NonTVertices** (lines meeting at a point of the
surface, cusps, every mesh vertex along a sharp line, and the two ends of a closed smooth line,
at one point). Topology, order and Ids are Freestyle's (:mod:`linework.viewmap.creation`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from linework.viewmap import nature as N


@dataclass(eq=False)
class ViewMap:
    """Arrays of the view map.

    SVertices (S of them)

    sv_point3d : ndarray of shape (S, 3)
    sv_point2d : ndarray of shape (S, 3)
        Freestyle 2D coordinates and projected z (the camera z, minus the depth).
    sv_normal : ndarray of shape (S, 3)
    sv_shape : ndarray of shape (S,)
        Object index (into ``scene.objects``).

    FEdges (M)

    fe_vertices : ndarray of shape (M, 2)
        SVertex ids, oriented along their ViewEdge.
    fe_nature : ndarray of shape (M,)
    fe_faces : ndarray of shape (M, 2)
        Mesh faces on the left and right (-1 where none); a smooth FEdge lies in the first.
    fe_smooth : ndarray of shape (M,), bool
    fe_qi : ndarray of shape (M,)
    fe_viewedge : ndarray of shape (M,)

    ViewEdges (n)

    ve_offsets : ndarray of shape (n + 1,)
        ``ve_fedges[ve_offsets[i]:ve_offsets[i + 1]]`` are ViewEdge i's FEdges, in order.
    ve_fedges : ndarray of shape (M,)
    ve_nature, ve_qi, ve_shape : ndarray of shape (n,)
    ve_vertices : ndarray of shape (n, 2)
        ViewVertex at the start (A) and the end (B).
    ve_occluder_offsets : ndarray of shape (n + 1,)
    ve_occluders : ndarray
        Object indices of the shapes in front of each ViewEdge.
    ve_occludee : ndarray of shape (n,)
        Object index of the shape seen behind it (-1: background or not a silhouette).
    ve_depth_discontinuity : ndarray of shape (n,), bool
        Silhouettes and borders: what lies behind is far off (or is the background).
    ve_time_stamp : ndarray of shape (n,)
        Chaining time stamps (0 = never chained).
    ve_id : ndarray of shape (n, 2)
        Freestyle's Ids (line, piece): not unique where a line has cusps and crossings
        (:mod:`linework.viewmap.creation`); None: (object, index).

    ViewVertices (V)

    vv_nature : ndarray of shape (V,)
        ``NON_T_VERTEX`` or ``T_VERTEX``, with ``CUSP`` where it is one.
    vv_svertices : ndarray of shape (V, 2)
        (front, back) SVertices of a TVertex; (SVertex, -1) otherwise.
    vv_edge_offsets : ndarray of shape (V + 1,)
    vv_edges : ndarray
        ViewEdges around each vertex, counter-clockwise by their 2D direction there.
    vv_edge_incoming : ndarray, bool
        Whether that ViewEdge ends (True) or starts (False) at the vertex.
    vv_edge_svertex : ndarray
        The SVertex through which that ViewEdge touches the vertex (for a TVertex: front or
        back), so the *mate* of an edge is the other edge with the same SVertex.

    Curvature at SVertices (when the view map computed it: suggestive contours or ridges)

    sv_curvature : ndarray of shape (S, 2)
        Principal curvatures (k1 ≥ k2); NaN where unknown.
    sv_principal_directions : ndarray of shape (S, 2, 3)
        Their unit directions.

    Per FEdge, for silhouettes and borders (what lies behind them)

    fe_occludee : ndarray of shape (M,)
        Object index of the surface seen just behind the FEdge's midpoint (-1: background or
        not a silhouette or border).
    fe_occludee_distance : ndarray of shape (M,)
        World distance from the midpoint to that surface (inf: background or not computed).
    """

    scene: object
    sv_point3d: np.ndarray
    sv_point2d: np.ndarray
    sv_normal: np.ndarray
    sv_shape: np.ndarray
    fe_vertices: np.ndarray
    fe_nature: np.ndarray
    fe_faces: np.ndarray
    fe_smooth: np.ndarray
    fe_qi: np.ndarray
    fe_viewedge: np.ndarray
    ve_offsets: np.ndarray
    ve_fedges: np.ndarray
    ve_nature: np.ndarray
    ve_qi: np.ndarray
    ve_shape: np.ndarray
    ve_vertices: np.ndarray
    ve_occluder_offsets: np.ndarray
    ve_occluders: np.ndarray
    ve_occludee: np.ndarray
    ve_depth_discontinuity: np.ndarray
    ve_time_stamp: np.ndarray
    vv_nature: np.ndarray
    vv_svertices: np.ndarray
    vv_edge_offsets: np.ndarray
    vv_edges: np.ndarray
    vv_edge_incoming: np.ndarray
    vv_edge_svertex: np.ndarray
    ve_id: np.ndarray = None
    fe_occludee: np.ndarray = None
    fe_occludee_distance: np.ndarray = None
    sv_curvature: np.ndarray = None
    sv_principal_directions: np.ndarray = None
    timings: dict = field(default_factory=dict)

    # --- sizes --------------------------------------------------------------------------

    @property
    def camera(self):
        return self.scene.camera

    @property
    def width(self) -> int:
        return self.scene.camera.width

    @property
    def height(self) -> int:
        return self.scene.camera.height

    @property
    def n_svertices(self) -> int:
        return len(self.sv_point3d)

    @property
    def n_fedges(self) -> int:
        return len(self.fe_nature)

    @property
    def n_viewedges(self) -> int:
        return len(self.ve_nature)

    @property
    def n_viewvertices(self) -> int:
        return len(self.vv_nature)

    @cached_property
    def sv_point_camera(self):
        """SVertices in camera coordinates (Freestyle's ``point_3d``), shape (S, 3)."""
        return self.scene.camera.to_camera(self.sv_point3d)

    # --- ViewEdge geometry -----------------------------------------------------------------

    def viewedge_svertices(self, i):
        """SVertex ids along ViewEdge ``i``, ndarray of shape (k + 1,) for k FEdges."""
        off = self.polyline_offsets
        return self.polyline_svertices[off[i] : off[i + 1]]

    @cached_property
    def polyline_offsets(self):
        """Offsets into :attr:`polyline_svertices`, shape (n + 1,): ViewEdge i has
        ``ve_offsets[i+1] - ve_offsets[i] + 1`` points."""
        counts = np.diff(self.ve_offsets) + 1
        return np.r_[0, np.cumsum(counts)].astype(np.int64)

    @cached_property
    def polyline_svertices(self):
        """SVertex ids of every ViewEdge's polyline, concatenated, shape (M + n,)."""
        n = self.n_viewedges
        if n == 0:
            return np.zeros(0, np.int64)
        first = self.fe_vertices[self.ve_fedges[self.ve_offsets[:-1]], 0]
        ends = self.fe_vertices[self.ve_fedges, 1]
        out = np.empty(len(ends) + n, np.int64)
        starts = self.polyline_offsets[:-1]
        mask = np.ones(len(out), bool)
        mask[starts] = False
        out[starts] = first
        out[mask] = ends
        out.flags.writeable = False  # handed out in slices (viewedge_svertices)
        return out

    def viewedge_points2d(self, i):
        """2D polyline of ViewEdge ``i``, ndarray of shape (k + 1, 2)."""
        return self.sv_point2d[self.viewedge_svertices(i), :2]

    @cached_property
    def viewedge_lengths2d(self):
        """2D length of every ViewEdge, ndarray of shape (n,) (cached)."""
        return self.viewedge_length2d()

    def viewedge_length2d(self):
        """2D length of every ViewEdge, ndarray of shape (n,)."""
        p = self.sv_point2d[:, :2]
        d = np.linalg.norm(p[self.fe_vertices[:, 1]] - p[self.fe_vertices[:, 0]], axis=1)
        return np.bincount(self.fe_viewedge, weights=d, minlength=self.n_viewedges)

    def occluders_of(self, i):
        """Object indices in front of ViewEdge ``i``, ndarray."""
        return self.ve_occluders[self.ve_occluder_offsets[i] : self.ve_occluder_offsets[i + 1]]

    @cached_property
    def ve_id_keys(self):
        """The ViewEdges' Ids as ``(first, second)`` tuples (None without ``ve_id``): chaining
        iterators compare them at every step."""
        if self.ve_id is None:
            return None
        return [tuple(row) for row in self.ve_id.tolist()]

    def edges_around(self, v):
        """(viewedge, incoming, svertex) triples around ViewVertex ``v``, CCW (a new list)."""
        return list(self._edges_around_table[v])

    @cached_property
    def _edges_around_table(self):
        """:meth:`edges_around` of every ViewVertex as Python tuples: chaining asks for the
        same vertices over and over, one at a time."""
        triples = list(zip(self.vv_edges.tolist(), self.vv_edge_incoming.tolist(),
                           self.vv_edge_svertex.tolist(), strict=True))  # fmt: skip
        off = self.vv_edge_offsets.tolist()
        return [tuple(triples[off[v] : off[v + 1]]) for v in range(len(off) - 1)]

    # --- auxiliary maps -----------------------------------------------------------------

    @cached_property
    def maps(self):
        """Depth and item buffers, local depth statistics and density pyramids (lazy)."""
        from linework.viewmap.maps import AuxiliaryMaps

        polylines = (self.sv_point2d[self.polyline_svertices, :2], self.polyline_offsets)
        return AuxiliaryMaps(self.scene.mesh, self.scene.camera, polylines=polylines)

    # --- summaries ----------------------------------------------------------------------

    def counts(self):
        """Counts for reports: elements, vertices by kind, natures and the QI histogram."""
        vv = self.vv_nature
        natures = {}
        for name, bit in N.EDGE_NATURES.items():
            k = int(np.count_nonzero(self.ve_nature & bit))
            if k:
                natures[name] = k
        qi_values, qi_counts = np.unique(self.ve_qi, return_counts=True)
        return {
            "svertices": self.n_svertices,
            "fedges": self.n_fedges,
            "viewedges": self.n_viewedges,
            "viewvertices": self.n_viewvertices,
            "tvertices": int(np.count_nonzero(vv & N.T_VERTEX)),
            "nontvertices": int(np.count_nonzero(vv & N.NON_T_VERTEX)),
            "cusps": int(np.count_nonzero(vv & N.CUSP)),
            "natures": natures,
            "qi_histogram": {
                str(int(q)): int(c) for q, c in zip(qi_values, qi_counts, strict=True)
            },
        }
