"""Feature segments: the common output of every feature-line extractor.

Each extractor (mesh-edge features, smooth silhouettes, suggestive contours, ridges and
valleys, surface intersections) returns a :class:`FeatureSegments`: one row per segment that
will become an FEdge. Each endpoint carries an integer *key*; endpoints with equal keys are the
same SVertex, which is how segments from different faces join into chains.

Key kinds (first column of a key):

``KEY_VERTEX``      ``(0, vertex, 0)`` — a mesh vertex.
``KEY_EDGE_POINT``  ``(1, 2 * edge + side, line_kind)`` — a point inside a mesh edge, found by
                    an interpolating extractor; ``side`` is 1 only when the edge's normals are
                    split and the point comes from its second face; ``line_kind`` is one of
                    the ``LINE_*`` constants so that different kinds of line never merge.
``KEY_INTERSECTION`` ``(2, edge, face)`` — where a mesh edge pierces another face.
``KEY_CLIP``        ``(3, row, end)`` — an endpoint made by clipping at the near plane.
``KEY_SPLIT``       ``(4, n, 0)`` — an endpoint made by splitting at a 2D crossing.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

KEY_VERTEX = 0
KEY_EDGE_POINT = 1
KEY_INTERSECTION = 2
KEY_CLIP = 3
KEY_SPLIT = 4

LINE_SILHOUETTE = 1
LINE_SUGGESTIVE = 2
LINE_RIDGE = 3
LINE_VALLEY = 4


@dataclass
class FeatureSegments:
    """A batch of feature segments.

    Attributes
    ----------
    points : ndarray of shape (n, 2, 3)
        World positions of the two endpoints.
    keys : ndarray of shape (n, 2, 3), int64
        Identity of each endpoint (see the module docstring).
    normals : ndarray of shape (n, 2, 3)
        Surface normal at each endpoint.
    nature : ndarray of shape (n,), int64
        Edge-nature bit mask.
    faces : ndarray of shape (n, 2), int64
        Faces on the left and right of the segment (-1 where none). A smooth segment lies
        inside ``faces[:, 0]``.
    smooth : ndarray of shape (n,), bool
        True for segments interpolated inside a face (Freestyle's FEdgeSmooth).
    """

    points: np.ndarray
    keys: np.ndarray
    normals: np.ndarray
    nature: np.ndarray
    faces: np.ndarray
    smooth: np.ndarray

    def __len__(self):
        return len(self.nature)

    @classmethod
    def empty(cls):
        return cls(
            np.zeros((0, 2, 3)),
            np.zeros((0, 2, 3), np.int64),
            np.zeros((0, 2, 3)),
            np.zeros(0, np.int64),
            np.zeros((0, 2), np.int64),
            np.zeros(0, bool),
        )

    @classmethod
    def concatenate(cls, parts):
        parts = [p for p in parts if len(p)]
        if not parts:
            return cls.empty()
        return cls(
            np.concatenate([p.points for p in parts]),
            np.concatenate([p.keys for p in parts]),
            np.concatenate([p.normals for p in parts]),
            np.concatenate([p.nature for p in parts]),
            np.concatenate([p.faces for p in parts]),
            np.concatenate([p.smooth for p in parts]),
        )

    def take(self, index):
        """The rows ``index`` (an int array or a boolean mask) as a new batch."""
        return FeatureSegments(
            self.points[index],
            self.keys[index],
            self.normals[index],
            self.nature[index],
            self.faces[index],
            self.smooth[index],
        )

    def reversed_where(self, mask):
        """Swap the endpoints (and left/right faces) of the rows in ``mask``, in place."""
        mask = np.asarray(mask, bool)
        for name in ("points", "keys", "normals"):
            a = getattr(self, name)
            a[mask] = a[mask][:, ::-1]
        self.faces[mask] = self.faces[mask][:, ::-1]
        return self


def edge_point_keys(edge, side, line_kind):
    """Keys for points inside mesh edges, ndarray of shape (n, 3)."""
    edge = np.asarray(edge, np.int64)
    side = np.broadcast_to(np.asarray(side, np.int64), edge.shape)
    out = np.empty((len(edge), 3), np.int64)
    out[:, 0] = KEY_EDGE_POINT
    out[:, 1] = 2 * edge + side
    out[:, 2] = line_kind
    return out


def vertex_keys(vertex):
    """Keys for mesh vertices, ndarray of shape (n, 3)."""
    vertex = np.asarray(vertex, np.int64)
    out = np.zeros((len(vertex), 3), np.int64)
    out[:, 1] = vertex
    return out
