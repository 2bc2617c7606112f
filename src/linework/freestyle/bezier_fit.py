"""Cubic Bézier fitting of many polylines at once (Schneider, Graphics Gems 1990).

``BezierCurveShader`` replaces a stroke's backbone by cubic pieces fitted as Freestyle fits
them: a piece through the end points with given end tangents, its two free lengths from least
squares on chord-length parameters; a few Newton steps on the parameters when it nearly
fits; otherwise the points are cut at the worst one, the tangent there the direction between
its neighbours, and both sides fitted again. The error bound is on squared distances.

Every polyline's pending pieces are fitted in the same round, their points concatenated, so
the cost per piece is a share of a few numpy passes (a style module fits hundreds of strokes).
"""

from __future__ import annotations

import numpy as np

NEWTON_STEPS = 4


def bernstein(u):
    """The cubic Bernstein polynomials at ``u`` (shape (m,)): four arrays of shape (m,)."""
    mu = 1.0 - u
    return mu**3, 3.0 * mu * mu * u, 3.0 * mu * u * u, u**3


def bezier_points(ctrl, u):
    """Points of cubic pieces, ``ctrl`` of shape (m, 4, 2) (one piece per point) at ``u``
    (shape (m,)): shape (m, 2)."""
    b0, b1, b2, b3 = bernstein(u)
    return (
        b0[:, None] * ctrl[:, 0] + b1[:, None] * ctrl[:, 1]
        + b2[:, None] * ctrl[:, 2] + b3[:, None] * ctrl[:, 3]
    )  # fmt: skip


def _unit(v):
    norm = np.sqrt((v * v).sum(axis=-1, keepdims=True))
    return np.divide(v, norm, out=np.zeros_like(v), where=norm > 0)


def _heuristic(p0, p3, t1, t2):
    """Pieces (k, 4, 2) with inner control points a third of the chord along the tangents."""
    third = np.sqrt(((p3 - p0) ** 2).sum(axis=1, keepdims=True)) / 3.0
    return np.stack([p0, p0 + t1 * third, p3 + t2 * third, p3], axis=1)


class _Round:
    """The points of a set of pieces, concatenated: piece ``j`` owns points
    ``lo[j] .. hi[j]`` of the polylines' array."""

    def __init__(self, d, lo, hi):
        counts = hi - lo + 1
        self.starts = np.r_[0, np.cumsum(counts)[:-1]]
        self.ends = self.starts + counts - 1  # each piece's last point in the round
        self.piece = np.repeat(np.arange(len(lo)), counts)
        within = np.arange(int(counts.sum())) - np.repeat(self.starts, counts)
        self.index = lo[self.piece] + within
        self.points = d[self.index]
        self.counts = counts

    def sums(self, values):
        """Per-piece sums of per-point values (shape (m,)), shape (pieces,)."""
        return np.add.reduceat(values, self.starts)

    def chord_params(self):
        """Chord-length parameters in [0, 1] along each piece, shape (m,)."""
        step = np.zeros(len(self.points))
        step[1:] = np.sqrt(((self.points[1:] - self.points[:-1]) ** 2).sum(axis=1))
        step[self.starts] = 0.0
        s = np.cumsum(step)
        s -= np.repeat(s[self.starts], self.counts)
        total = s[self.ends][self.piece]
        by_index = (np.arange(len(s)) - self.starts[self.piece]) / (self.counts - 1)[self.piece]
        return np.divide(s, total, out=by_index, where=total > 0)

    def least_squares(self, u, t1, t2):
        """The pieces through their end points with end tangents ``t1``, ``t2`` (pieces, 2)
        nearest to their points at parameters ``u``, shape (pieces, 4, 2)."""
        k = self.piece
        p0, p3 = self.points[self.starts], self.points[self.ends]
        b0, b1, b2, b3 = bernstein(u)
        a1, a2 = b1[:, None] * t1[k], b2[:, None] * t2[k]
        c00 = self.sums((a1 * a1).sum(axis=1))
        c01 = self.sums((a1 * a2).sum(axis=1))
        c11 = self.sums((a2 * a2).sum(axis=1))
        rest = self.points - ((b0 + b1)[:, None] * p0[k] + (b2 + b3)[:, None] * p3[k])
        x0 = self.sums((a1 * rest).sum(axis=1))
        x1 = self.sums((a2 * rest).sum(axis=1))
        det = c00 * c11 - c01 * c01
        length = np.sqrt(((p3 - p0) ** 2).sum(axis=1))
        solvable = np.abs(det) > 1e-12 * np.maximum(c00 * c11, 1e-300)
        safe = np.where(solvable, det, 1.0)
        alpha1 = (x0 * c11 - x1 * c01) / safe
        alpha2 = (c00 * x1 - c01 * x0) / safe
        ok = solvable & (alpha1 >= 1e-6 * length) & (alpha2 >= 1e-6 * length)
        out = _heuristic(p0, p3, t1, t2)
        out[ok, 1] = p0[ok] + t1[ok] * alpha1[ok, None]
        out[ok, 2] = p3[ok] + t2[ok] * alpha2[ok, None]
        return out

    def errors(self, ctrl, u):
        """Squared distance of each point to its piece at its parameter, shape (m,)."""
        return ((bezier_points(ctrl[self.piece], u) - self.points) ** 2).sum(axis=1)

    def worst(self, err):
        """Per piece, the inner point farthest from the curve (the first of equals): its
        place in the piece (from 1) and its error, shapes (pieces,)."""
        inner = err.copy()
        inner[self.starts] = -np.inf
        inner[self.ends] = -np.inf
        top = np.maximum.reduceat(inner, self.starts)
        at = np.flatnonzero(inner == top[self.piece])
        _, first = np.unique(self.piece[at], return_index=True)
        place = at[first] - self.starts
        return place, top

    def newton(self, ctrl, u):
        """One Newton-Raphson step of every parameter towards its point's closest one."""
        c = ctrl[self.piece]
        q = bezier_points(c, u) - self.points
        mu = 1.0 - u
        d = np.diff(c, axis=1)  # (m, 3, 2)
        q1 = 3.0 * ((mu * mu)[:, None] * d[:, 0] + (2.0 * mu * u)[:, None] * d[:, 1]
                    + (u * u)[:, None] * d[:, 2])  # fmt: skip
        dd0 = c[:, 2] - 2 * c[:, 1] + c[:, 0]
        dd1 = c[:, 3] - 2 * c[:, 2] + c[:, 1]
        q2 = 6.0 * (mu[:, None] * dd0 + u[:, None] * dd1)
        num = (q * q1).sum(axis=1)
        den = (q1 * q1).sum(axis=1) + (q * q2).sum(axis=1)
        step = np.divide(num, den, out=np.zeros_like(num), where=np.abs(den) > 1e-12)
        return np.clip(u - step, 0.0, 1.0)


def fit_many(points, offsets, error):
    """Cubic pieces fitting each polyline within squared distance ``error``.

    Parameters
    ----------
    points : ndarray of shape (N, 2)
        The polylines' points, concatenated; consecutive points of a polyline distinct.
    offsets : ndarray of shape (S + 1,), int
        Polyline ``i`` is ``points[offsets[i]:offsets[i + 1]]``, of at least 2 points.
    error : float
        Bound on the squared distance of the points to the curve (> 0).

    Returns
    -------
    ctrl : ndarray of shape (P, 4, 2)
        Every piece's control points, polyline by polyline, in order along each.
    counts : ndarray of shape (S,), int
        How many pieces each polyline has.
    """
    d = np.asarray(points, float)
    offsets = np.asarray(offsets, np.int64)
    first, last = offsets[:-1], offsets[1:] - 1
    # tangents into the polyline at its ends (its neighbour points are distinct from them)
    t_first = -_unit(d[first] - d[first + 1])
    t_last = -_unit(d[last] - d[last - 1])
    owner = np.arange(len(first))
    lo, hi, t1, t2 = first, last, t_first, t_last
    done_owner, done_lo, done_ctrl = [], [], []

    def finish(mask, ctrl):
        done_owner.append(owner[mask])
        done_lo.append(lo[mask])
        done_ctrl.append(ctrl)

    while len(lo):
        two = hi - lo == 1
        if two.any():
            finish(two, _heuristic(d[lo[two]], d[hi[two]], t1[two], t2[two]))
            lo, hi, t1, t2, owner = lo[~two], hi[~two], t1[~two], t2[~two], owner[~two]
            if not len(lo):
                break
        r = _Round(d, lo, hi)
        u = r.chord_params()
        ctrl = r.least_squares(u, t1, t2)
        place, top = r.worst(r.errors(ctrl, u))
        # nearly fitting: better parameters may be enough
        trying = (top >= error) & (top < 4.0 * error)
        for _ in range(NEWTON_STEPS):
            if not trying.any():
                break
            moving = trying[r.piece]
            u = np.where(moving, r.newton(ctrl, u), u)
            refit = r.least_squares(u, t1, t2)
            ctrl[trying] = refit[trying]
            p_new, top_new = r.worst(r.errors(ctrl, u))
            place = np.where(trying, p_new, place)
            top = np.where(trying, top_new, top)
            trying &= top >= error
        fits = top < error
        finish(fits, ctrl[fits])
        cut = ~fits
        lo, hi, t1, t2, owner = lo[cut], hi[cut], t1[cut], t2[cut], owner[cut]
        split = lo + place[cut]
        centre = _unit(d[split - 1] - d[split + 1])
        flat = ~centre.any(axis=1)
        centre[flat] = _unit(d[split[flat] - 1] - d[split[flat]])
        lo, hi = np.r_[lo, split], np.r_[split, hi]
        t1, t2 = np.r_[t1, -centre], np.r_[centre, t2]
        owner = np.r_[owner, owner]
    if not done_owner:
        return np.zeros((0, 4, 2)), np.zeros(len(first), np.int64)
    piece_owner = np.concatenate(done_owner)
    order = np.lexsort((np.concatenate(done_lo), piece_owner))
    ctrl = np.concatenate(done_ctrl)[order]
    return ctrl, np.bincount(piece_owner, minlength=len(first))
