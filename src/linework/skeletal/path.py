"""Paths made of lines, cubic Béziers and elliptical arcs, with exact arc-length lookups.

A :class:`Path` is one connected sub-path (an SVG ``d`` string with a single ``M``). Pieces are
stored as arrays of one kind each: lines and cubics as control points, arcs by centre, radii,
rotation and angular range. Quadratic Béziers are raised to cubics, which is exact.

Arc length is tabulated once: each curved piece is split adaptively into sub-intervals of its
parameter on which 16-point Gauss–Legendre quadrature is exact to rounding (the halves agree
with the whole), and a cumulative table over all sub-intervals of all pieces is kept. A lookup
``s -> (piece, t)`` finds the sub-interval in that table (:class:`SortedKnots`: a bucket of
power-of-two width and at most 4 comparisons, constant time, or a binary search where the
knots are too uneven for buckets) followed by a safeguarded Newton iteration inside one
sub-interval. Lines are inverted in closed form. Everything is vectorised over arrays of
``s``.
"""

from __future__ import annotations

import math

import numpy as np

from linework.errors import DocumentError

LINE, CUBIC, ARC = 0, 1, 2

_GL_X, _GL_W = np.polynomial.legendre.leggauss(16)
_GL_X = 0.5 * (_GL_X + 1.0)  # nodes on [0, 1]
_GL_W = 0.5 * _GL_W


def _error(message):
    return DocumentError(message)


def _cross(a, b):
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def _arc_from_endpoints(p0, p1, rx, ry, phi, large, sweep):
    """SVG endpoint parametrisation to centre parametrisation (SVG 1.1, appendix F.6.5).

    Returns ``(centre, rx, ry, theta0, dtheta)`` or ``None`` for a degenerate arc (a line).
    """
    rx, ry = abs(rx), abs(ry)
    if rx == 0.0 or ry == 0.0 or np.allclose(p0, p1, rtol=0.0, atol=0.0):
        return None
    c, s = math.cos(phi), math.sin(phi)
    dx, dy = (p0[0] - p1[0]) / 2.0, (p0[1] - p1[1]) / 2.0
    x1 = c * dx + s * dy
    y1 = -s * dx + c * dy
    lam = (x1 / rx) ** 2 + (y1 / ry) ** 2
    if lam > 1.0:  # radii too small: scale them up, as SVG says
        k = math.sqrt(lam)
        rx, ry = rx * k, ry * k
    num = rx * rx * ry * ry - rx * rx * y1 * y1 - ry * ry * x1 * x1
    den = rx * rx * y1 * y1 + ry * ry * x1 * x1
    coef = math.sqrt(max(num, 0.0) / den)
    if large == sweep:
        coef = -coef
    cx1 = coef * rx * y1 / ry
    cy1 = -coef * ry * x1 / rx
    cx = c * cx1 - s * cy1 + (p0[0] + p1[0]) / 2.0
    cy = s * cx1 + c * cy1 + (p0[1] + p1[1]) / 2.0
    th0 = math.atan2((y1 - cy1) / ry, (x1 - cx1) / rx)
    th1 = math.atan2((-y1 - cy1) / ry, (-x1 - cx1) / rx)
    dth = th1 - th0
    if sweep and dth < 0:
        dth += 2 * math.pi
    elif not sweep and dth > 0:
        dth -= 2 * math.pi
    return np.array([cx, cy]), rx, ry, th0, dth


class SortedKnots:
    """Counts of sorted knots at or below a query value, in constant time per query.

    ``np.searchsorted`` costs about 90 ns per unsorted query on this machine, far more than
    the arithmetic around it. Knots starting at 0 are bucketed instead: buckets of a
    power-of-two width ``h`` make ``floor(s / h)`` exact, each bucket stores how many knots lie
    before it, and the few knots inside a bucket (at most 4) are compared directly. Knot sets
    too uneven for that keep the binary search.

    Parameters
    ----------
    knots : ndarray of shape (N,)
        Sorted ascending, finite, ``knots[0] == 0`` for the buckets to be used.
    min_gap : float, optional
        The smallest positive gap between consecutive knots, where the caller knows it
        (and that gaps are never negative): it saves a pass over the knots. Only the
        bucket width depends on it, not the counts.
    """

    _MAX_PER_BUCKET = 4

    def __init__(self, knots, min_gap=None):
        self.knots = np.asarray(knots, dtype=np.float64)
        self._first = None
        kn = self.knots
        n = len(kn)
        if n < 2 or kn[0] != 0.0 or not kn[-1] > 0.0:
            return
        if not (min_gap is not None and min_gap > 0.0 and math.isfinite(kn[-1])):
            if not np.all(np.isfinite(kn)):
                return
            gaps = np.diff(kn)
            min_gap = float(gaps[gaps > 0].min())
        span = float(kn[-1])
        # no bucket narrower than the closest knots need, nor more than 4 per knot
        h = 2.0 ** math.floor(math.log2(max(min_gap, span / (4.0 * n))))
        nb = int(span / h) + 1  # exact: h is a power of two
        # knots per bucket, and before each bucket: a knot lies before bucket b's start
        # b h exactly when floor(knot / h) < b (dividing by a power of two is exact)
        per = np.bincount((kn * (1.0 / h)).astype(np.intp), minlength=nb)
        self._per = int(per.max())
        if self._per > self._MAX_PER_BUCKET:
            return
        first = np.empty(nb, np.intp)
        first[0] = 0
        np.cumsum(per[:-1], out=first[1:])
        self._first = first
        self._inv_h = 1.0 / h
        self._span = span
        self._nb = nb
        self._pad = np.append(kn, np.full(self._per, np.inf))

    def counts(self, s):
        """Numbers of knots ``<= s`` and ``< s``.

        Parameters
        ----------
        s : ndarray of shape (M,)

        Returns
        -------
        le, lt : ndarray of shape (M,), int
        """
        s = np.asarray(s, dtype=np.float64)
        if self._first is None:
            return (np.searchsorted(self.knots, s, side="right"),
                    np.searchsorted(self.knots, s, side="left"))
        b = (np.clip(s, 0.0, self._span) * self._inv_h).astype(np.intp)
        np.minimum(b, self._nb - 1, out=b)
        f = self._first.take(b)
        le = f.copy()
        lt = f.copy()
        for i in range(self._per):
            kn = self._pad.take(f + i if i else f)
            le += kn <= s
            lt += kn < s
        return le, lt


class Path:
    """One connected path of lines, cubic Béziers and elliptical arcs.

    Parameters
    ----------
    kinds : ndarray of shape (P,), int
        ``LINE``, ``CUBIC`` or ``ARC`` per piece.
    ctrl : ndarray of shape (P, 4, 2)
        Control points for cubics; lines use rows 0 and 3.
    arcs : ndarray of shape (P, 6)
        ``cx, cy, rx, ry, phi, 0`` for arcs (unused elsewhere); the angular range is in
        ``theta``.
    theta : ndarray of shape (P, 2)
        ``theta0, dtheta`` of arcs.
    closed : bool
        Whether the path ends where it starts with a joint there (``Z``).

    Use :func:`parse_path`, :meth:`polyline`, :meth:`arc` or :meth:`from_pieces`.
    """

    def __init__(self, kinds, ctrl, arcs, theta, closed=False):
        self.kinds = np.asarray(kinds, dtype=np.int64)
        self._ctrl = np.asarray(ctrl, dtype=np.float64).reshape(-1, 4, 2)
        self._arcs = np.asarray(arcs, dtype=np.float64).reshape(-1, 6)
        self._theta = np.asarray(theta, dtype=np.float64).reshape(-1, 2)
        self.closed = bool(closed)
        if len(self.kinds) == 0:
            raise _error("path has no segments")
        self.all_lines = bool(np.all(self.kinds == LINE))
        self._verts = None
        self._vert_cols = None
        self._chords = None
        self._start()
        self._build_table()

    def _start(self):
        """The lazily built lookups, empty."""
        self._knot_index = None
        self._end_tan = None
        self._tan_cols = None
        self._sub = None  # the arc-length table's sub-intervals: piece, t0, t1
        self._map_cache = {}  # SkeletalMap tables along this path, by their parameters

    @property
    def ctrl(self):
        """Control points, shape (P, 4, 2); a polyline's lines have theirs at thirds.

        A path made by :meth:`polyline` builds them on first use only: the maps along it
        read its vertices and chords instead.
        """
        if self._ctrl is None:
            pts = self._verts
            ctrl = np.empty((len(pts) - 1, 4, 2))
            d = pts[1:] - pts[:-1]
            ctrl[:, 0], ctrl[:, 3] = pts[:-1], pts[1:]
            ctrl[:, 1] = pts[:-1] + d / 3.0
            ctrl[:, 2] = pts[:-1] + 2.0 * d / 3.0
            self._ctrl = ctrl
        return self._ctrl

    @property
    def arcs(self):
        """``cx, cy, rx, ry, phi, 0`` per piece, shape (P, 6) (zeros but for arcs)."""
        if self._arcs is None:
            self._arcs = np.zeros((len(self.kinds), 6))
        return self._arcs

    @property
    def theta(self):
        """``theta0, dtheta`` per piece, shape (P, 2) (zeros but for arcs)."""
        if self._theta is None:
            self._theta = np.zeros((len(self.kinds), 2))
        return self._theta

    def chords(self):
        """Each piece's chord from its start to its end point, as columns of shape (P,)."""
        if self._chords is None:
            c = self.ctrl
            self._chords = (c[:, 3, 0] - c[:, 0, 0], c[:, 3, 1] - c[:, 0, 1])
        return self._chords

    # -- construction --------------------------------------------------------------------------

    @classmethod
    def from_pieces(cls, pieces, closed=False):
        """Build from a list of ``("line", p0, p1)``, ``("cubic", p0, p1, p2, p3)``,
        ``("quad", p0, p1, p2)`` or ``("arc", centre, rx, ry, phi, theta0, dtheta)``.

        Zero-length pieces are dropped; a path with no length left raises ``DocumentError``.
        """
        kinds, ctrl, arcs, theta = [], [], [], []
        for piece in pieces:
            kind = piece[0]
            c = np.zeros((4, 2))
            a = np.zeros(6)
            th = np.zeros(2)
            if kind == "line":
                p0, p1 = np.asarray(piece[1], float), np.asarray(piece[2], float)
                if np.array_equal(p0, p1):
                    continue
                c[0], c[3] = p0, p1
                c[1], c[2] = p0 + (p1 - p0) / 3.0, p0 + 2.0 * (p1 - p0) / 3.0
                k = LINE
            elif kind in ("quad", "cubic"):
                if kind == "quad":
                    q0, q1, q2 = (np.asarray(p, float) for p in piece[1:4])
                    pts = [q0, q0 + 2.0 / 3.0 * (q1 - q0), q2 + 2.0 / 3.0 * (q1 - q2), q2]
                else:
                    pts = [np.asarray(p, float) for p in piece[1:5]]
                c[:] = pts
                if np.all(c == c[0]):
                    continue
                k = CUBIC
            elif kind == "arc":
                centre, rx, ry, phi, th0, dth = piece[1:7]
                if rx <= 0 or ry <= 0 or dth == 0:
                    continue
                a[:] = [centre[0], centre[1], rx, ry, phi, 0.0]
                th[:] = [th0, dth]
                k = ARC
            else:
                raise ValueError(f"unknown piece kind {kind!r}")
            kinds.append(k)
            ctrl.append(c)
            arcs.append(a)
            theta.append(th)
        if not kinds:
            raise _error("zero-length path: it has no segment of positive length")
        return cls(kinds, np.array(ctrl), np.array(arcs), np.array(theta), closed)

    @classmethod
    def polyline(cls, points, closed=False):
        """A polyline through ``points`` of shape (N, 2); repeated points are dropped.

        Built from the vertices directly: the chords and the arc-length table in a few
        passes over the points, the control points only when asked for (:attr:`ctrl`).
        """
        pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        if closed and len(pts) > 1 and not np.array_equal(pts[0], pts[-1]):
            pts = np.vstack([pts, pts[:1]])
        if len(pts) < 2:
            raise _error("zero-length path: a polyline needs at least two distinct points")
        vx, vy = pts[:, 0].copy(), pts[:, 1].copy()
        dx, dy = vx[1:] - vx[:-1], vy[1:] - vy[:-1]
        moves = (dx != 0.0) | (dy != 0.0)
        if not np.all(moves):
            keep = np.concatenate([[True], moves])
            pts, vx, vy = pts[keep], vx[keep], vy[keep]
            if len(pts) < 2:
                raise _error("zero-length path: all its points coincide")
            dx, dy = dx[moves], dy[moves]
        n = len(pts) - 1
        path = cls.__new__(cls)
        path.kinds = np.zeros(n, dtype=np.int64)  # LINE
        path._ctrl = None
        path._arcs = path._theta = None  # no arcs: zeros, built when asked for
        path.closed = bool(closed)
        path.all_lines = True
        path._verts = np.ascontiguousarray(pts)
        path._vert_cols = (vx, vy)
        path._chords = (dx, dy)
        path._start()
        path._build_table()
        return path

    @classmethod
    def arc(cls, centre, radius, theta0, dtheta):
        """A circular arc (counter-clockwise for ``dtheta > 0`` in a y-up frame)."""
        return cls.from_pieces([("arc", centre, radius, radius, 0.0, theta0, dtheta)])

    # -- evaluation ----------------------------------------------------------------------------

    def evaluate(self, piece, t):
        """Position and first two derivatives with respect to the piece parameter.

        Parameters
        ----------
        piece : ndarray of shape (M,), int
        t : ndarray of shape (M,)

        Returns
        -------
        p, d1, d2 : ndarray of shape (M, 2) each
        """
        piece = np.asarray(piece)
        t = np.asarray(t, dtype=np.float64)
        if self.all_lines:
            c = self.ctrl[piece]
            d1 = c[:, 3] - c[:, 0]
            return c[:, 0] + t[:, None] * d1, d1, np.zeros_like(d1)
        p = np.empty(t.shape + (2,))
        d1 = np.empty_like(p)
        d2 = np.empty_like(p)
        kinds = self.kinds[piece]
        m = kinds != ARC  # lines are stored as cubics with evenly spaced control points
        if np.any(m):
            c = self.ctrl[piece[m]]
            tt = t[m][:, None]
            mt = 1.0 - tt
            p[m] = (
                mt**3 * c[:, 0] + 3 * mt * mt * tt * c[:, 1] + 3 * mt * tt * tt * c[:, 2]
                + tt**3 * c[:, 3]
            )
            d1[m] = 3 * (
                mt * mt * (c[:, 1] - c[:, 0]) + 2 * mt * tt * (c[:, 2] - c[:, 1])
                + tt * tt * (c[:, 3] - c[:, 2])
            )
            d2[m] = 6 * (mt * (c[:, 2] - 2 * c[:, 1] + c[:, 0]) + tt * (c[:, 3] - 2 * c[:, 2]
                                                                        + c[:, 1]))
        a = ~m
        if np.any(a):
            arc = self.arcs[piece[a]]
            th = self.theta[piece[a]]
            ang = th[:, 0] + t[a] * th[:, 1]
            dth = th[:, 1][:, None]
            cphi, sphi = np.cos(arc[:, 4]), np.sin(arc[:, 4])
            ex = arc[:, 2] * np.cos(ang)
            ey = arc[:, 3] * np.sin(ang)
            dx = -arc[:, 2] * np.sin(ang)
            dy = arc[:, 3] * np.cos(ang)

            def rot(x, y):
                return np.stack([cphi * x - sphi * y, sphi * x + cphi * y], axis=-1)

            p[a] = arc[:, :2] + rot(ex, ey)
            d1[a] = dth * rot(dx, dy)
            d2[a] = -dth * dth * rot(ex, ey)
        return p, d1, d2

    def _speed(self, piece, t):
        return np.linalg.norm(self.evaluate(piece, t)[1], axis=-1)

    def _gl(self, piece, t0, t1):
        """16-point Gauss–Legendre length of ``piece`` over [t0, t1], vectorised."""
        n = len(piece)
        tt = t0[:, None] + (t1 - t0)[:, None] * _GL_X[None, :]
        sp = self._speed(np.repeat(piece, 16), tt.ravel()).reshape(n, 16)
        return (sp @ _GL_W) * (t1 - t0)

    # -- the arc-length table -----------------------------------------------------------------

    def _build_table(self):
        npieces = len(self.kinds)
        if self.all_lines:
            # one sub-interval per line: the table is the cumulative chord lengths
            dx, dy = self.chords()
            ln = np.sqrt(dx * dx + dy * dy)
            self._sub_cum = np.empty(npieces + 1)
            self._sub_cum[0] = 0.0
            np.cumsum(ln, out=self._sub_cum[1:])
            self.length = float(self._sub_cum[-1])
            if not self.length > 0.0:
                raise _error("zero-length path: its total length is 0")
            self.piece_length = ln
            self.piece_start = self._sub_cum[:-1]
            return
        c = self.ctrl
        line_len = np.linalg.norm(c[:, 3] - c[:, 0], axis=1)
        scale = max(float(np.max(np.abs(c))), float(np.max(np.abs(self.arcs[:, :4]))), 1.0)
        # seed every curved piece with 8 sub-intervals, then halve where halves disagree
        curved = np.flatnonzero(self.kinds != LINE)
        sub_piece = [np.flatnonzero(self.kinds == LINE)]
        sub_t0 = [np.zeros(len(sub_piece[0]))]
        sub_t1 = [np.ones(len(sub_piece[0]))]
        sub_len = [line_len[sub_piece[0]]]
        if len(curved):
            k = 8
            pc = np.repeat(curved, k)
            t0 = np.tile(np.arange(k) / k, len(curved))
            t1 = t0 + 1.0 / k
            whole = self._gl(pc, t0, t1)
            for _depth in range(40):
                tm = 0.5 * (t0 + t1)
                left = self._gl(pc, t0, tm)
                right = self._gl(pc, tm, t1)
                ok = np.abs(left + right - whole) <= 1e-14 * scale + 1e-13 * whole
                ok |= (t1 - t0) < 1e-12
                sub_piece.append(pc[ok])
                sub_t0.append(t0[ok])
                sub_t1.append(t1[ok])
                sub_len.append((left + right)[ok])
                bad = ~ok
                if not np.any(bad):
                    break
                pc = np.concatenate([pc[bad], pc[bad]])
                t0, t1, whole = (
                    np.concatenate([t0[bad], tm[bad]]),
                    np.concatenate([tm[bad], t1[bad]]),
                    np.concatenate([left[bad], right[bad]]),
                )
        piece = np.concatenate(sub_piece)
        t0 = np.concatenate(sub_t0)
        t1 = np.concatenate(sub_t1)
        ln = np.concatenate(sub_len)
        order = np.lexsort((t0, piece))
        self._sub = (piece[order], t0[order], t1[order])
        ln = ln[order]
        self._sub_cum = np.concatenate([[0.0], np.cumsum(ln)])
        self.length = float(self._sub_cum[-1])
        if not self.length > 0.0:
            raise _error("zero-length path: its total length is 0")
        self.piece_length = np.bincount(self._sub_piece, weights=ln, minlength=npieces)
        first = np.searchsorted(self._sub_piece, np.arange(npieces))
        self.piece_start = self._sub_cum[first]  # (P,) arc length where each piece starts

    def _subintervals(self):
        """The arc-length table's sub-intervals: piece, ``t0``, ``t1``, shapes (S,) each.

        A path of lines has one per line, built on first use (the maps along polylines
        never read them).
        """
        if self._sub is None:
            n = len(self.kinds)
            self._sub = (np.arange(n), np.zeros(n), np.ones(n))
        return self._sub

    _sub_piece = property(lambda self: self._subintervals()[0])
    _sub_t0 = property(lambda self: self._subintervals()[1])
    _sub_t1 = property(lambda self: self._subintervals()[2])

    # -- lookups -------------------------------------------------------------------------------

    def knot_index(self):
        """The arc-length table's knots (``_sub_cum``; piece boundaries for polylines)."""
        if self._knot_index is None:
            # a polyline's knots are the cumulative chord lengths, all positive: the
            # shortest chord sets the buckets
            gap = float(self.piece_length.min()) if self._verts is not None else None
            self._knot_index = SortedKnots(self._sub_cum, gap)
        return self._knot_index

    def locate(self, s):
        """Piece index and parameter at arc length ``s`` (clamped to [0, length]).

        Parameters
        ----------
        s : ndarray of shape (M,)

        Returns
        -------
        piece : ndarray of shape (M,), int
        t : ndarray of shape (M,)
        """
        s = np.clip(np.asarray(s, dtype=np.float64), 0.0, self.length)
        k = self.knot_index().counts(s)[0] - 1
        k = np.clip(k, 0, len(self._sub_piece) - 1)
        piece = self._sub_piece[k]
        t0, t1 = self._sub_t0[k], self._sub_t1[k]
        c0 = self._sub_cum[k]
        span = self._sub_cum[k + 1] - c0
        frac = np.divide(s - c0, span, out=np.zeros_like(s), where=span > 0)
        t = t0 + frac * (t1 - t0)  # exact for lines and circular arcs
        if self.all_lines:
            return piece, t
        curved = (self.kinds[piece] != LINE) & (span > 0)
        if np.any(curved):
            t[curved] = self._newton(piece[curved], t0[curved], t1[curved], c0[curved],
                                     s[curved], t[curved])
        return piece, t

    def _newton(self, piece, lo, hi, c0, s, t):
        """Solve ``c0 + length(lo, t) = s`` inside [lo, hi]: Newton, bisection when it strays."""
        tol = 1e-13 * max(self.length, 1.0)
        lo, hi = lo.copy(), hi.copy()
        base = lo.copy()
        active = np.arange(len(t))
        for _ in range(60):
            idx = active
            f = c0[idx] + self._gl(piece[idx], base[idx], t[idx]) - s[idx]
            sp = self._speed(piece[idx], t[idx])
            done = np.abs(f) <= tol
            # keep the bracket and step
            pos = f > 0
            hi[idx[pos]] = t[idx[pos]]
            lo[idx[~pos]] = t[idx[~pos]]
            step = np.divide(f, sp, out=np.full_like(f, np.inf), where=sp > 0)
            tn = t[idx] - step
            out = ~((tn > lo[idx]) & (tn < hi[idx]))
            tn[out] = 0.5 * (lo[idx[out]] + hi[idx[out]])
            t[idx[~done]] = tn[~done]
            done |= (hi[idx] - lo[idx]) < 1e-15
            active = idx[~done]
            if len(active) == 0:
                break
        return t

    def frame(self, s):
        """Position, unit tangent, unit normal (tangent turned +90°) and signed curvature.

        Parameters
        ----------
        s : ndarray of shape (M,)
            Arc lengths in [0, length]; outside values are clamped.

        Returns
        -------
        p, tangent, normal : ndarray of shape (M, 2) each
        curvature : ndarray of shape (M,)
            Positive where the path turns towards its normal (counter-clockwise in y-up).
        piece : ndarray of shape (M,), int
        """
        piece, t = self.locate(s)
        p, d1, d2 = self.evaluate(piece, t)
        sp = np.linalg.norm(d1, axis=1)
        tiny = sp <= 1e-12 * max(self.length, 1.0)
        if np.any(tiny):
            # a cubic whose handle sits on its end point: the tangent is the second
            # derivative's direction, pointing away from the end it leaves
            sign = np.where(t[tiny] < 0.5, 1.0, -1.0)[:, None]
            d1 = d1.copy()
            d1[tiny] = d2[tiny] * sign
            sp = np.linalg.norm(d1, axis=1)
        tangent = d1 / np.where(sp > 0, sp, 1.0)[:, None]
        normal = np.stack([-tangent[:, 1], tangent[:, 0]], axis=1)
        with np.errstate(divide="ignore", invalid="ignore"):
            curv = _cross(d1, d2) / sp**3
        curv = np.where(np.isfinite(curv), curv, 0.0)
        return p, tangent, normal, curv, piece

    def position(self, s):
        """Points at arc lengths ``s``, shape (M, 2)."""
        return self.frame(np.atleast_1d(s))[0]

    def tangent(self, s):
        """Unit tangents at arc lengths ``s``, shape (M, 2)."""
        return self.frame(np.atleast_1d(s))[1]

    def normal(self, s):
        """Unit normals (tangent turned +90°) at arc lengths ``s``, shape (M, 2)."""
        return self.frame(np.atleast_1d(s))[2]

    def curvature(self, s):
        """Signed curvature at arc lengths ``s``, shape (M,)."""
        return self.frame(np.atleast_1d(s))[3]

    def vertex_columns(self):
        """Start point of every piece and the path's end point, columns of shape (P + 1,)."""
        if self._vert_cols is None:
            v = self.vertices()
            self._vert_cols = (v[:, 0].copy(), v[:, 1].copy())
        return self._vert_cols

    def tangent_columns(self):
        """A polyline's unit tangents (its chords' directions), columns of shape (P,)."""
        if self._tan_cols is None:
            dx, dy = self.chords()
            self._tan_cols = (dx / self.piece_length, dy / self.piece_length)
        return self._tan_cols

    def end_tangents(self):
        """Unit tangents at the start and end of every piece, shapes (P, 2) and (P, 2)."""
        if self._end_tan is None:
            self._end_tan = self._end_tangents()
        ts, te = self._end_tan
        return ts.copy(), te.copy()

    def _end_tangents(self):
        n = len(self.kinds)
        if self.all_lines:
            # a line's derivative is its chord at both ends
            t = np.empty((n, 2))
            t[:, 0], t[:, 1] = self.tangent_columns()
            return t, t
        idx = np.arange(n)
        # evaluate by piece directly (a lookup at a shared s would pick the neighbour)
        out = []
        for t in (np.zeros(n), np.ones(n)):
            _, d1, d2 = self.evaluate(idx, t)
            sp = np.linalg.norm(d1, axis=1)
            tiny = sp <= 1e-12 * max(self.length, 1.0)
            if np.any(tiny):
                sign = 1.0 if t[0] == 0.0 else -1.0
                d1 = d1.copy()
                d1[tiny] = d2[tiny] * sign
                still = np.linalg.norm(d1, axis=1) == 0
                if np.any(still):  # fully degenerate end: use the chord
                    ctr = self.ctrl[idx[still]]
                    d1[still] = ctr[:, 3] - ctr[:, 0]
            out.append(d1 / np.linalg.norm(d1, axis=1)[:, None])
        return out[0], out[1]

    def vertices(self):
        """Start point of every piece and the path's end point, shape (P + 1, 2)."""
        n = len(self.kinds)
        if self._verts is not None:
            return self._verts.copy()
        if self.all_lines:
            c = self.ctrl
            return np.vstack([c[:, 0], c[-1, 0] + (c[-1, 3] - c[-1, 0])])
        p0 = self.evaluate(np.arange(n), np.zeros(n))[0]
        p1 = self.evaluate(np.array([n - 1]), np.ones(1))[0]
        return np.vstack([p0, p1])

    def transformed(self, matrix):
        """This path under a 2×3 affine ``matrix`` (rows ``[a c e]``, ``[b d f]``).

        Arcs stay exact only under similarities; a general affine map raises ``ValueError``
        when the path holds arcs.
        """
        m = np.asarray(matrix, dtype=np.float64)
        lin, off = m[:, :2], m[:, 2]
        ctrl = self.ctrl @ lin.T + off
        arcs = self.arcs.copy()
        theta = self.theta.copy()
        if np.any(self.kinds == ARC):
            det = np.linalg.det(lin)
            k = math.sqrt(abs(det))
            if not np.allclose(lin.T @ lin, k * k * np.eye(2), atol=1e-12 * k * k):
                raise ValueError("arcs stay exact only under similarity transforms")
            rot = math.atan2(lin[1, 0], lin[0, 0])
            a = self.kinds == ARC
            arcs[a, :2] = arcs[a, :2] @ lin.T + off
            arcs[a, 2:4] *= k
            if det < 0:  # a reflection reverses the angle parameter
                arcs[a, 4] = rot - arcs[a, 4]
                theta[a] = -theta[a]
            else:
                arcs[a, 4] += rot
        return Path(self.kinds, ctrl, arcs, theta, self.closed)


def parse_path(d):
    """Parse an SVG path ``d`` string into a :class:`Path` (one sub-path).

    Parameters
    ----------
    d : str

    Returns
    -------
    Path

    Raises
    ------
    DocumentError
        The string is not path data, holds more than one sub-path, or has no length.
    """
    return _path_from_segments(_svg_segments(d), d)


def parse_subpaths(d):
    """Parse an SVG path ``d`` string into its sub-paths as ``(kind, points)`` segment lists.

    Each sub-path is a list of segments ``("line", p0, p1)``, ``("cubic", p0..p3)`` and a
    closed flag; arcs are turned into cubics here (pictures only need that accuracy).

    Returns
    -------
    list of (list of tuple, bool)
    """
    import svgelements as se

    segs = _svg_segments(d)
    out, cur, closed = [], [], False
    for seg in segs:
        if isinstance(seg, se.Move):
            if cur:
                out.append((cur, closed))
            cur, closed = [], False
        elif isinstance(seg, se.Close):
            if seg.start is not None and seg.end is not None and seg.start != seg.end:
                cur.append(("line", _xy(seg.start), _xy(seg.end)))
            closed = True
        elif isinstance(seg, se.Line):
            cur.append(("line", _xy(seg.start), _xy(seg.end)))
        elif isinstance(seg, se.QuadraticBezier):
            q0, q1, q2 = _xy(seg.start), _xy(seg.control), _xy(seg.end)
            cur.append(("cubic", q0, q0 + 2 / 3 * (q1 - q0), q2 + 2 / 3 * (q1 - q2), q2))
        elif isinstance(seg, se.CubicBezier):
            cur.append(("cubic", _xy(seg.start), _xy(seg.control1), _xy(seg.control2),
                        _xy(seg.end)))
        elif isinstance(seg, se.Arc):
            # one cubic per 30° of sweep, counted so that a half turn is always 6 (its sweep
            # comes out a little above or below π when its end points are rounded): anchoring
            # instances need the same structure
            # for circles of any size
            parts = max(1, math.ceil(abs(seg.sweep) / (math.tau / 12) - 0.05))
            for cub in seg.as_cubic_curves(arc_required=parts):
                cur.append(("cubic", _xy(cub.start), _xy(cub.control1), _xy(cub.control2),
                            _xy(cub.end)))
    if cur:
        out.append((cur, closed))
    return out


def _xy(p):
    return np.array([float(p[0]), float(p[1])])


def _svg_segments(d):
    import svgelements as se

    if not isinstance(d, str) or not d.strip():
        raise _error("malformed path data: empty 'd' string")
    try:
        segs = list(se.Path(d))
    except Exception as exc:  # svgelements raises bare ValueError/IndexError on bad data
        raise _error(f"malformed path data {d[:40]!r}: {exc}") from None
    if not segs or not isinstance(segs[0], se.Move):
        raise _error(f"malformed path data {d[:40]!r}: it must start with a moveto")
    return segs


def _path_from_segments(segs, d):
    import svgelements as se

    pieces, closed, moves = [], False, 0
    for seg in segs:
        if isinstance(seg, se.Move):
            moves += 1
            if moves > 1:
                raise _error(f"path data {d[:40]!r} holds several sub-paths; give one")
        elif isinstance(seg, se.Close):
            if seg.start != seg.end:
                pieces.append(("line", _xy(seg.start), _xy(seg.end)))
            closed = True
        elif isinstance(seg, se.Line):
            pieces.append(("line", _xy(seg.start), _xy(seg.end)))
        elif isinstance(seg, se.QuadraticBezier):
            pieces.append(("quad", _xy(seg.start), _xy(seg.control), _xy(seg.end)))
        elif isinstance(seg, se.CubicBezier):
            pieces.append(("cubic", _xy(seg.start), _xy(seg.control1), _xy(seg.control2),
                           _xy(seg.end)))
        elif isinstance(seg, se.Arc):
            p0, p1 = _xy(seg.start), _xy(seg.end)
            phi = float(seg.get_rotation().as_radians)
            large = abs(seg.sweep) > math.pi
            sweep = seg.sweep > 0
            arc = _arc_from_endpoints(p0, p1, float(seg.rx), float(seg.ry), phi, large, sweep)
            if arc is None:
                pieces.append(("line", p0, p1))
            else:
                centre, rx, ry, th0, dth = arc
                pieces.append(("arc", centre, rx, ry, phi, th0, dth))
    if not pieces:
        raise _error(f"zero-length path: {d[:40]!r} has no drawing segment")
    return Path.from_pieces(pieces, closed=closed)
