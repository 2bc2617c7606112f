"""The skeletal-stroke deformation map (Hsu & Lee 1994, §4.1) and adaptive output.

A picture point with parametric coordinates ``(u, v)`` (``u`` along the reference backbone,
``v`` across it in units of the reference thickness) goes to

    X(u, v) = P(s) + g · r(s),      s = u·L,   d = v·W(s),   g = m_side(s) · d

where ``P`` is the path at arc length ``s``, ``r = N + τ T`` is the *rib* direction (the normal
``N`` tilted along the tangent ``T`` by ``τ``, so that ``r·N = 1`` and ``g`` is the distance
from the path's tangent line), and ``m_side`` is a positive lateral factor, one per side.

* On smooth stretches ``τ = 0``: ribs are normals and, on a circle of radius ``R``, a point at
  offset ``d < R`` lies at ``R − d`` from the centre.
* At a corner (a joint) the ribs on either side tilt linearly in arc length until they are the
  joint's angle bisector (``r = N_a − tan(θ/2) T_a = N_b + tan(θ/2) T_b``, the mitre vector).
  On a polyline segment ``r`` is then the linear blend of the bisectors at its two joints, so
  every rib passes through the intersection of those bisectors: the macroscopic centre of
  curvature (MCC) of the paper.
* The Jacobian of the map is ``det = m W (1 − g κ_eff)`` with the *effective curvature*
  ``κ_eff = κ (1 + τ²) − dτ/ds`` (``1/h`` on a polyline segment whose MCC is at normal
  distance ``h``). The material on the concave side is compressed, uniformly across the rib
  (non-localised), by ``c = min(1, 1 / (κ_eff D))`` where ``D`` is the picture's extent on that
  side: then ``g κ_eff ≤ 1`` everywhere, the Jacobian is never negative, and the ribs converge
  on the (macroscopic) centre of curvature instead of crossing. At worst the picture's edge
  reaches that centre, where the Jacobian is zero.
* Bevel and round joints shrink the convex side near the joint (the factor ``q``) so that the
  picture's outer edge follows the bevel chord or the round arc; any positive factor keeps the
  Jacobian positive there. A mitre longer than the mitre limit falls back to a bevel.
* ``m = c·q`` is made continuous across every joint by scaling each piece's factor with a
  geometric blend of its end corrections (each ≤ 1), so the two joint zones share the bisector
  rib exactly and never open a gap; scaling down never breaks the bound above.
* Ribs from distant parts of the path (a hairpin narrower than the width) are stopped half way
  to each other, and any two that still cross are shortened to their crossing point, after
  Asente (2010); see :meth:`SkeletalMap._nonlocal_caps`. These factors are ≤ 1 as well.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from linework.errors import DocumentError
from linework.skeletal.deform_lines import deform_lines, line_tables
from linework.skeletal.path import Path
from linework.skeletal.polyline_tables import (
    far_from_itself,
    finish_tables,
    outline_lines,
    polyline_end_factors,
    polyline_geometry,
)

JOINTS = ("mitre", "bevel", "round")
_MAX_TURN = math.pi - 1e-6  # a full reversal has no bisector; stop just short of it
_MAX_DENSE = 200_000  # most ribs sampled for the crossing resolution
_MAX_PAIRS = 4_000_000  # most rib pairs tested at once; beyond, sampling is coarsened
_MAX_CACHED = 8  # maps' tables kept per path (see SkeletalMap._cache_key)


def _profile(value, name):
    """A constant, knots ``[(u, value), ...]`` or a callable of ``u`` → vectorised callable."""
    if callable(value):
        return value
    if np.isscalar(value):
        v = float(value)
        if not math.isfinite(v):
            raise DocumentError(f"{name} must be finite, got {value!r}")
        f = lambda u: np.full(np.shape(u), v)  # noqa: E731
        f.constant = v
        return f
    knots = np.asarray(value, dtype=np.float64)
    if knots.ndim != 2 or knots.shape[1] != 2 or len(knots) == 0:
        raise DocumentError(f"{name} must be a number, a callable or a list of (u, value) knots")
    order = np.argsort(knots[:, 0], kind="stable")
    ku, kv = knots[order, 0], knots[order, 1]
    return lambda u: np.interp(u, ku, kv)


class _Joints:
    """The path's joints (piece boundaries, and the closing one of a closed path).

    Joint ``i`` lies between piece ``i`` (before it, tangent ``T_a``) and piece
    ``(i + 1) % P`` (after it, ``T_b``). Per-joint quantities are columns of shape (J,);
    the (J, 2) vectors that the general map reads (``point``, ``na``, ``nb``, ``mitre``) are
    built from them on first use.

    Attributes
    ----------
    tau0, tau1 : ndarray of shape (P,)
        Rib tilt at each piece's start and end.
    start_joint, end_joint : ndarray of shape (P,), int
        Joint index at each piece's start and end, -1 for a cap or a smooth joint.
    s : ndarray of shape (J,)
        Arc length of each joint.
    turn : ndarray of shape (J,)
        Signed turning angle (clipped short of a full reversal).
    half : ndarray of shape (J,)
        ``tan(turn / 2)``: the mitre vector is ``N_a − half T_a = N_b + half T_b``.
    cross, dot : ndarray of shape (J,)
        ``T_a × T_b`` and ``T_a · T_b``.
    tax, tay, tbx, tby : ndarray of shape (J,)
        The unit tangents before and after.
    kind : ndarray of shape (J,), int
        0 mitre, 1 bevel, 2 round (after the mitre limit).
    smooth : ndarray of shape (J,), bool
        Joints without a turn (no joint zone: ``start_joint``, ``end_joint`` are -1 there).
    """

    def __init__(self, path, tau0, tau1, s, turn, half, cross, dot, ta, tb, kind, smooth,
                 any_smooth):
        # the vertices and closedness, not the path: the path keeps its maps' tables, which
        # keep these joints (a cycle would leave them all to the garbage collector)
        self._verts = path._verts if path._verts is not None else path.vertices()
        self._closed = path.closed
        self.tau0, self.tau1 = tau0, tau1
        self.s, self.half, self.cross, self.dot = s, half, cross, dot
        if turn is not None:
            self.__dict__["turn"] = turn
        (self.tax, self.tay), (self.tbx, self.tby) = ta, tb
        self.kind, self.smooth, self.any_smooth = kind, smooth, any_smooth

    @cached_property
    def end_joint(self):
        """(P,) joint index at each piece's end, -1 for a cap or a smooth joint."""
        n = len(self.tau0)
        end_joint = np.arange(n)  # piece i ends at joint i
        if not self._closed:
            end_joint[-1] = -1
        if self.any_smooth:
            end_joint[np.flatnonzero(self.smooth)] = -1
        return end_joint

    @cached_property
    def start_joint(self):
        """(P,) joint index at each piece's start, -1 for a cap or a smooth joint."""
        n = len(self.tau0)
        start_joint = np.arange(-1, n - 1)  # piece i + 1 starts at joint i
        if self._closed:
            start_joint[0] = n - 1
        if self.any_smooth:
            start_joint[(np.flatnonzero(self.smooth) + 1) % n] = -1
        return start_joint

    def turns_right(self):
        """(J,) bool: the joints that turn clockwise (``turn < 0``; convex on the left)."""
        if "turn" in self.__dict__:
            return self.turn < 0
        return self.cross < 0  # every turn below 90°: its sign is the cross product's

    @cached_property
    def turn(self):
        """(J,) signed turning angle, clipped short of a full reversal."""
        turn = np.arctan2(self.cross, self.dot)
        np.minimum(turn, _MAX_TURN, out=turn)
        np.maximum(turn, -_MAX_TURN, out=turn)
        return turn

    @staticmethod
    def _pairs(x, y):
        out = np.empty((len(x), 2))
        out[:, 0], out[:, 1] = x, y
        return out

    @cached_property
    def point(self):
        """(J, 2) joint positions."""
        verts = self._verts
        if self._closed:  # the closing joint is at the start
            return np.vstack([verts[1:-1], verts[:1]])
        return verts[1:-1]

    @cached_property
    def na(self):
        """(J, 2) normal before the joint."""
        return self._pairs(-self.tay, self.tax)

    @cached_property
    def nb(self):
        """(J, 2) normal after the joint."""
        return self._pairs(-self.tby, self.tbx)

    @cached_property
    def mitre(self):
        """(J, 2) mitre vector (the bisector rib, its normal component 1)."""
        return self._pairs(-self.tay - self.half * self.tax, self.tax - self.half * self.tay)


def _joints(path, joint, miter_limit):
    """The joints of ``path`` (:class:`_Joints`), vectorised over them."""
    n = len(path.kinds)
    if path.all_lines:
        # a line's tangent is its chord's direction at both ends
        tx, ty = path.tangent_columns()
        tsx, tsy, tex, tey = tx, ty, tx, ty
    else:
        ts, te = path.end_tangents()
        tsx, tsy, tex, tey = ts[:, 0], ts[:, 1], te[:, 0], te[:, 1]
    # joint i: from piece i (its end tangent) to piece i + 1 (its start tangent), and for a
    # closed path from the last piece to the first
    if path.closed:
        ta = (tex, tey)
        tb = (np.roll(tsx, -1), np.roll(tsy, -1))
    else:
        ta = (tex[:-1], tey[:-1])
        tb = (tsx[1:], tsy[1:])
    (tax, tay), (tbx, tby) = ta, tb
    nj = len(tax)
    cross = tax * tby - tay * tbx
    dot = tax * tbx + tay * tby
    if nj and float(dot.min()) > 0.0:
        # no turn of 90° or more: tan(θ/2) = sin θ / (1 + cos θ), and no arctangent (the
        # angle itself is built on first use)
        turn = None
        half = cross / (1.0 + dot)
        smooth = np.abs(half) < 5e-13  # |θ| < 1e-12
    else:
        turn = np.arctan2(cross, dot)
        np.minimum(turn, _MAX_TURN, out=turn)
        np.maximum(turn, -_MAX_TURN, out=turn)
        half = np.tan(0.5 * turn)
        smooth = np.abs(turn) < 1e-12
    any_smooth = bool(np.any(smooth))
    tilt = np.where(smooth, 0.0, half) if any_smooth else half
    # piece i ends at joint i, piece i + 1 starts at it; a closed path's last joint starts
    # its first piece
    tau0 = np.empty(n)
    tau1 = np.empty(n)
    np.negative(tilt, out=tau1[:nj])
    tau1[nj:] = 0.0
    tau0[1:] = tilt[: n - 1]
    tau0[0] = tilt[-1] if path.closed else 0.0
    if any_smooth:
        tau1[np.flatnonzero(smooth)] = 0.0  # not −0
    kind = np.full(nj, JOINTS.index(joint))
    if joint == "mitre":
        # SVG's rule: the mitre length over the width is 1 / cos(θ/2) = |mitre vector|
        mx = -tay - half * tax
        my = tax - half * tay
        too_long = np.sqrt(mx * mx + my * my) > miter_limit * (1.0 + 1e-12)
        kind[too_long] = 1
    # the closing joint of a closed path sits at its start
    s = np.roll(path.piece_start, -1) if path.closed else path.piece_start[1:]
    return _Joints(path, tau0, tau1, s, turn, half, cross, dot, ta, tb, kind, smooth,
                   any_smooth)


@dataclass
class SkeletalMap:
    """The deformation of parametric picture coordinates along a path.

    Parameters
    ----------
    path : Path
        The application path.
    width : float, list of (u, w) knots, or callable
        Stroke width ``W`` as a function of ``u`` (position along the stroke, 0 at its start).
    shear : float, knots or callable
        Shear angle in radians: ribs lean by this angle from the normal, the picture's
        ``x`` shifting by ``d·tan(shear)`` along the path.
    twist : float, knots or callable
        Twist angle in radians: the width is scaled by ``cos(twist)`` (a ribbon turning over).
    reverse : bool
        Apply the stroke from the path's end to its start (its left then lies on the path's
        right).
    joint : {"mitre", "bevel", "round"}
    miter_limit : float
        Largest mitre length over width (SVG's ``stroke-miterlimit``); longer mitres bevel.
    extent : (float, float)
        How far the picture reaches across, left and right, in units of the reference
        thickness (at least 1/2: the reference band). Compression on the concave side is sized
        so that the outermost picture point never passes the centre of curvature.
    nonlocal_folds : bool
        Also stop each rib half way to another part of the path it would reach (a hairpin
        whose legs are closer than the width), so that ribs from distant parts do not cross.
    fold_step : float
        Smallest spacing of the dense ribs that look for crossings (path units; 0: D/64
        only). Marks on thin strokes set it to their output tolerance: sampling finer than
        the drawing can show only costs time.
    """

    path: Path
    width: object = 1.0
    shear: object = 0.0
    twist: object = 0.0
    reverse: bool = False
    joint: str = "mitre"
    miter_limit: float = 4.0
    extent: tuple = (0.5, 0.5)
    nonlocal_folds: bool = True
    fold_step: float = 0.0
    _j: _Joints = field(init=False, repr=False)

    def __post_init__(self):
        if not isinstance(self.path, Path):
            raise DocumentError("a skeletal stroke needs a Path to follow")
        if self.joint not in JOINTS:
            raise DocumentError(f"unknown joint {self.joint!r}; use one of {', '.join(JOINTS)}")
        if not self.miter_limit >= 1.0:
            raise DocumentError(f"miter_limit must be at least 1, got {self.miter_limit!r}")
        self._width = _profile(self.width, "width")
        self._shear = _profile(self.shear, "shear")
        self._twist = _profile(self.twist, "twist")
        self._const = None
        if all(hasattr(f, "constant") for f in (self._width, self._shear, self._twist)):
            self._const = (self._width.constant * math.cos(self._twist.constant),
                           math.tan(self._shear.constant))
        self._ext = (max(0.5, float(self.extent[0])), max(0.5, float(self.extent[1])))
        self.length = self.path.length
        # the tables depend on the path and the parameters only: an application along a
        # path that already has a map with the same parameters shares its tables
        cache = getattr(self.path, "_map_cache", None)
        key = None if cache is None else self._cache_key()
        if key is not None and key in cache:
            self._shared = cache[key]
            (self._j, self._geo, self._f, self._cap,
             self._fast) = (self._shared[n] for n in ("j", "geo", "f", "cap", "fast"))
            return
        self._shared = {"lines": None, "breaks": None}
        self._j = _joints(self.path, self.joint, float(self.miter_limit))
        self._geo = polyline_geometry(self)
        self._end_factors()
        self._fast = None
        self._cap = None
        if self.nonlocal_folds:
            self._cap = self._nonlocal_caps()
        self._fast = None if self._geo is None else finish_tables(self._geo, self._f)
        if key is not None:
            self._shared.update(j=self._j, geo=self._geo, f=self._f, cap=self._cap,
                                fast=self._fast)
            if len(cache) >= _MAX_CACHED:
                cache.pop(next(iter(cache)))
            cache[key] = self._shared

    def _cache_key(self):
        """Hashable parameters of the map's tables, ``None`` where a profile is a callable."""
        prof = []
        for value in (self.width, self.shear, self.twist):
            if callable(value):
                return None
            if np.isscalar(value):
                prof.append(float(value))
            else:
                prof.append(tuple(map(tuple, np.asarray(value, dtype=np.float64).tolist())))
        return (*prof, self.reverse, self.joint, float(self.miter_limit), self._ext,
                self.nonlocal_folds, float(self.fold_step))

    # -- the pre-map: picture (u, v) -> arc length and lateral offset ---------------------------

    def _pre(self, u, v):
        """Arc length ``s`` on the path, offset ``d`` (left positive) and the signed width."""
        u = np.asarray(u, dtype=np.float64)
        v = np.asarray(v, dtype=np.float64)
        if self._const is not None:
            # constant profiles: scalars, no per-point trigonometry
            wc, tan_shear = self._const
            w = np.broadcast_to(wc, u.shape)
            d = v * wc
            s = u * self.length
            if tan_shear != 0.0:
                s = s + d * tan_shear
        else:
            w = self._width(u) * np.cos(self._twist(u))
            d = v * w
            s = u * self.length + d * np.tan(self._shear(u))
        if self.reverse:
            s = self.length - s
            d = -d
        return s, d, w

    def _uw(self, s):
        """Width after twist (signed) at path arc length ``s``."""
        u = s / self.length
        if self.reverse:
            u = 1.0 - u
        return self._width(u) * np.cos(self._twist(u))

    def _extents(self, w):
        """Picture extent on the path's geometric left and right, in length units."""
        el, er = self._ext
        if self.reverse:
            el, er = er, el
        aw = np.abs(w)
        flip = w < 0
        return aw * np.where(flip, er, el), aw * np.where(flip, el, er)

    def _extents_of(self, w):
        """:meth:`_extents` for one width ``w`` (a float): ``(left, right)`` floats."""
        el, er = self._ext
        if self.reverse:
            el, er = er, el
        if w < 0:
            el, er = er, el
        return abs(w) * el, abs(w) * er

    # -- frames and lateral factors ----------------------------------------------------------

    def _frame(self, s):
        """Frame at arc length ``s``, extended straight beyond the path's ends."""
        path = self.path
        sc = np.clip(s, 0.0, path.length)
        p, t, n, k, piece = path.frame(sc)
        out = s != sc
        if np.any(out):
            # beyond the ends the path goes on along its end tangents
            p[out] = p[out] + (s[out] - sc[out])[:, None] * t[out]
            k[out] = 0.0
        sigma = (sc - path.piece_start[piece]) / path.piece_length[piece]
        sigma = np.clip(sigma, 0.0, 1.0)
        return p, t, n, k, piece, sigma, out

    def _raw_factors(self, piece, sigma, p, t, n, k, s, out, need=None):
        """Raw lateral factors ``(m_left, m_right)`` and the rib tilt, before joint matching.

        ``need`` (+1 left, -1 right per query) skips the other side's joint outlines: that
        side's factor is then not to be used.
        """
        j = self._j
        plen = self.path.piece_length[piece]
        dtau = (j.tau1[piece] - j.tau0[piece]) / plen
        tau = j.tau0[piece] + sigma * (j.tau1[piece] - j.tau0[piece])
        if np.any(out):
            tau = np.where(out, 0.0, tau)
            dtau = np.where(out, 0.0, dtau)
        keff = k * (1.0 + tau * tau) - dtau
        w = self._uw(np.clip(s, 0.0, self.length))
        dl, dr = self._extents(w)
        with np.errstate(divide="ignore", invalid="ignore"):
            cl = np.where(keff * dl > 1.0, 1.0 / (keff * dl), 1.0)
            cr = np.where(-keff * dr > 1.0, -1.0 / (keff * dr), 1.0)
        r = n + tau[:, None] * t
        ql = np.ones_like(cl)
        qr = np.ones_like(cr)
        if np.any(j.kind > 0):
            for jid in (j.start_joint[piece], j.end_joint[piece]):
                self._outline(jid, p, r, dl, dr, ql, qr, need)
        return cl * ql, cr * qr, r, keff

    def _outline(self, jid, p, r, dl, dr, ql, qr, need=None):
        """Shrink the convex side near bevel and round joints (in place on ``ql``, ``qr``)."""
        j = self._j
        ok = jid >= 0
        ok[ok] = j.kind[jid[ok]] > 0
        if need is not None:
            # the convex side of a left turn is the right
            ok[ok] = need[ok] == -np.sign(j.turn[jid[ok]])
        sel = np.flatnonzero(ok)
        if len(sel) == 0:
            return
        jj = jid[sel]
        side = -np.sign(j.turn[jj])
        dd = np.where(side > 0, dl[sel], dr[sel])
        jp = j.point[jj]
        ray = side[:, None] * r[sel]  # one unit of normal distance towards the convex side
        # only rays whose full-width point falls in the joint's wedge are cut by the outline:
        # past the incoming normal's foot (tip·T_a > 0) and before the outgoing one's
        # (tip·T_b < 0); tangents from normals, T = (N_y, -N_x)
        tip = p[sel] + dd[:, None] * ray - jp
        na, nb = j.na[jj], j.nb[jj]
        wedge = ((tip[:, 0] * nb[:, 1] - tip[:, 1] * nb[:, 0]) < 0) & (
            (tip[:, 0] * na[:, 1] - tip[:, 1] * na[:, 0]) > 0)
        if not np.any(wedge):
            return
        sel, jj, side, dd, jp, ray = (x[wedge] for x in (sel, jj, side, dd, jp, ray))
        dj = dd  # the outline's radius (round) or foot distance (bevel): the extent there
        rel = p[sel] - jp
        a = np.sum(ray * ray, axis=1)
        b = 2.0 * np.sum(rel * ray, axis=1)
        lam = np.full(len(sel), np.inf)
        rnd = j.kind[jj] == 2
        if np.any(rnd):
            c = np.sum(rel * rel, axis=1) - dj * dj
            disc = b * b - 4.0 * a * c
            okr = rnd & (disc >= 0)
            lam[okr] = (-b[okr] + np.sqrt(disc[okr])) / (2.0 * a[okr])
        bev = ~rnd
        if np.any(bev):
            # the chord between the two feet J + side·D·N_a and J + side·D·N_b
            bis = j.mitre[jj]
            bhat = bis / np.linalg.norm(bis, axis=1)[:, None]
            foot = jp + (side * dj)[:, None] * j.na[jj]
            num = np.sum((foot - p[sel]) * bhat, axis=1) * side
            den = np.sum(r[sel] * bhat, axis=1)
            okb = bev & (den > 0)
            lam[okb] = num[okb] / den[okb]
        with np.errstate(divide="ignore", invalid="ignore"):
            q = np.where(np.isfinite(lam) & (lam > 0), lam / dd, 1.0)
        q = np.clip(q, 1e-300, 1.0)
        left = side > 0
        ql[sel[left]] = np.minimum(ql[sel[left]], q[left])
        qr[sel[~left]] = np.minimum(qr[sel[~left]], q[~left])

    def _end_factors(self):
        """Per-piece corrections so that the lateral factors agree across every joint."""
        if self._geo is not None:
            self._f = polyline_end_factors(self, self._geo)
            return
        path = self.path
        n = len(path.kinds)
        idx = np.arange(n)
        ends = []
        ts, te = path.end_tangents()
        for sig in (0.0, 1.0):
            sg = np.full(n, sig)
            pp, d1, d2 = path.evaluate(idx, sg)
            t = ts if sig == 0.0 else te
            nn = np.stack([-t[:, 1], t[:, 0]], axis=1)
            sp = np.linalg.norm(d1, axis=1)
            with np.errstate(divide="ignore", invalid="ignore"):
                k = (d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]) / sp**3
            k = np.where(np.isfinite(k), k, 0.0)
            s = path.piece_start + sig * path.piece_length
            ml, mr, _, _ = self._raw_factors(idx, sg, pp, t, nn, k, s, np.zeros(n, bool))
            ends.append((ml, mr))
        (l0, r0), (l1, r1) = ends
        self._f = {}
        for name, a0, a1 in (("l", l0, l1), ("r", r0, r1)):
            f0 = np.ones(n)
            f1 = np.ones(n)
            # every joint (smooth ones too) takes the smaller factor of its two sides
            prev = np.arange(n - 1)
            nxt = np.arange(1, n)
            if path.closed:
                prev = np.append(prev, n - 1)
                nxt = np.append(nxt, 0)
            shared = np.minimum(a1[prev], a0[nxt])
            f1[prev] = shared / a1[prev]
            f0[nxt] = shared / a0[nxt]
            self._f[name] = (np.minimum(f0, 1.0), np.minimum(f1, 1.0))

    def factors(self, s, need=None):
        """Lateral factors, rib directions and effective curvature at arc lengths ``s``.

        Returns
        -------
        p : ndarray of shape (M, 2)
        r : ndarray of shape (M, 2)
            Rib direction with unit normal component.
        m_left, m_right : ndarray of shape (M,)
        keff : ndarray of shape (M,)
        """
        s = np.asarray(s, dtype=np.float64)
        p, t, n, k, piece, sigma, out = self._frame(s)
        ml, mr, r, keff = self._raw_factors(piece, sigma, p, t, n, k, s, out, need)
        fl0, fl1 = self._f["l"]
        fr0, fr1 = self._f["r"]
        ml = ml * fl0[piece] ** (1.0 - sigma) * fl1[piece] ** sigma
        mr = mr * fr0[piece] ** (1.0 - sigma) * fr1[piece] ** sigma
        if self._cap is not None:
            cs, cl, cr = self._cap
            # a factor <= 1: exactly 1 (no change at all) away from the adjusted ribs
            ml = ml * np.interp(s, cs, cl)
            mr = mr * np.interp(s, cs, cr)
        return p, r, ml, mr, keff

    def _nonlocal_caps(self):
        """Lateral scale factors (≤ 1), tabulated in ``s``, for folds the local rule misses.

        Two stages, both on sampled ribs, each rib split into its left and right half:

        1. *Other parts of the path.* Each half-rib is cast as a ray twice as far as the
           locally compressed picture reaches; where it meets a part of the path that is
           farther along the path than a half circle to it, the half is capped at half that
           distance (the two parts then meet on the line between them).
        2. *Crossing regions* (Asente's observation: ribs may cross ribs that are not their
           neighbours). Where stage 1 capped something or the bend is tight for the width
           (``|κ_eff| D > 1/2``), ribs are resampled densely and any two half-ribs that still
           cross are shortened to their crossing point until none do. Ribs outside these
           regions are left exactly as they were.

        The factors are interpolated linearly in ``s``: continuous, and never above 1, so the
        local bound holds and the Jacobian stays non-negative (it does not depend on how the
        lateral factor varies along the path).

        Returns
        -------
        (s, left, right) of ndarrays of shape (K,), or None when nothing needs adjusting.
        """
        from scipy.spatial import cKDTree

        path = self.path
        if self._geo is not None and far_from_itself(self, self._geo):
            return None
        sub_s = path._sub_cum
        curved = path.kinds[path._sub_piece] != 0
        inner = sub_s[:-1, None] + np.diff(sub_s)[:, None] * np.array([0.25, 0.5, 0.75])
        fine = np.unique(np.concatenate([sub_s, inner[curved].ravel()]))
        bp = path.position(fine)
        dmax = float(np.max(np.abs(self._uw(fine)))) * max(self._ext)
        if not dmax > 0:
            return None
        n_extra = int(min(path.length / (dmax / 4.0), 20000))
        rib_s = np.unique(np.concatenate([fine, np.linspace(0, path.length, n_extra + 2)]))
        seg_a, seg_b = bp[:-1], bp[1:]
        seg_sa, seg_sb = fine[:-1], fine[1:]
        half = 0.5 * float(np.max(np.linalg.norm(seg_b - seg_a, axis=1)))
        seg_tree = cKDTree(0.5 * (seg_a + seg_b))

        def reach_of(ss):
            p, r, ml, mr, keff = self.factors(ss)  # self._cap is None while we build it
            dl, dr = self._extents(self._uw(ss))
            return p, r, ml * dl, mr * dr, keff, dl, dr

        p, r, reach_l, reach_r, keff, dl, dr = reach_of(rib_s)
        rnorm = np.linalg.norm(r, axis=1)
        ratio_l = np.ones(len(rib_s))
        ratio_r = np.ones(len(rib_s))
        # stage 1: rays against the path elsewhere
        maxd = 2.0 * float(max(reach_l.max(), reach_r.max()) * rnorm.max()) + half
        # first a coarse look, with chunks of the path dmax/2 long: two points a chunk
        # apart are within dmax/4 of the chunk centres, so a far hit implies a chunk pair
        # with ds > max(2 dmax, 2 dist - 1.5 dmax); nearer ones are tight bends, which
        # stage 2 takes (they have |κ_eff| D > 1/2)
        step = 0.5 * dmax
        cs = np.linspace(0.0, path.length, int(math.ceil(path.length / step)) + 1)
        cp = path.position(cs)
        cpairs = cKDTree(cp).query_pairs(maxd + step, output_type="ndarray")
        far = False
        far_s = np.zeros(0)
        if len(cpairs):
            dist = np.linalg.norm(cp[cpairs[:, 0]] - cp[cpairs[:, 1]], axis=1)
            dsc = np.abs(cs[cpairs[:, 0]] - cs[cpairs[:, 1]])
            if path.closed:
                dsc = np.minimum(dsc, path.length - dsc)
            farpair = dsc > np.maximum(2.0 * dmax, 2.0 * dist - 3.0 * step)
            far = bool(np.any(farpair))
            far_s = cs[np.unique(cpairs[farpair].ravel())]
        pairs = ()
        if far:
            rib_tree = cKDTree(p)
            count = rib_tree.count_neighbors(seg_tree, maxd)
            if count > _MAX_PAIRS:
                # a path heaped on itself: test a sparser set of ribs against a coarser
                # polyline rather than run out of memory (the caps get coarser too)
                stride = int(math.ceil(math.sqrt(count / _MAX_PAIRS)))
                keep = np.unique(np.r_[np.arange(0, len(rib_s), stride), len(rib_s) - 1])
                rib_s, p, r, reach_l, reach_r = (x[keep] for x in
                                                 (rib_s, p, r, reach_l, reach_r))
                keff, dl, dr, rnorm = keff[keep], dl[keep], dr[keep], rnorm[keep]
                ratio_l, ratio_r = ratio_l[keep], ratio_r[keep]
                vk = np.unique(np.r_[np.arange(0, len(fine), stride), len(fine) - 1])
                seg_a, seg_b = bp[vk][:-1], bp[vk][1:]
                seg_sa, seg_sb = fine[vk][:-1], fine[vk][1:]
                seg_tree = cKDTree(0.5 * (seg_a + seg_b))
                half = 0.5 * float(np.max(np.linalg.norm(seg_b - seg_a, axis=1)))
                maxd = 2.0 * float(max(reach_l.max(), reach_r.max()) * rnorm.max()) + half
                rib_tree = cKDTree(p)
            pairs = rib_tree.sparse_distance_matrix(seg_tree, maxd, output_type="ndarray")
        if len(pairs):
            ri = pairs["i"].astype(np.int64)
            si = pairs["j"].astype(np.int64)
            e = seg_b[si] - seg_a[si]
            wv = seg_a[si] - p[ri]
            for side, reach, ratio in ((1.0, reach_l, ratio_l), (-1.0, reach_r, ratio_r)):
                q = side * r[ri]
                den = q[:, 0] * e[:, 1] - q[:, 1] * e[:, 0]
                with np.errstate(divide="ignore", invalid="ignore"):
                    lam = (wv[:, 0] * e[:, 1] - wv[:, 1] * e[:, 0]) / den
                    mu = (wv[:, 0] * q[:, 1] - wv[:, 1] * q[:, 0]) / den
                hit = (np.abs(den) > 0) & (lam > 1e-9 * dmax) & (lam <= 2.0 * reach[ri])
                hit &= (mu >= 0) & (mu <= 1)
                ds = np.abs(seg_sa[si] + mu * (seg_sb[si] - seg_sa[si]) - rib_s[ri])
                if path.closed:
                    ds = np.minimum(ds, path.length - ds)
                hit &= ds > 2.0 * lam * rnorm[ri]
                if np.any(hit):
                    cap = reach.copy()
                    np.minimum.at(cap, ri[hit], 0.5 * lam[hit])
                    ratio[:] = np.where(reach > 0, cap / np.where(reach > 0, reach, 1.0), 1.0)
        # stage 2: crossing regions
        suspect = (ratio_l < 1.0) | (ratio_r < 1.0)
        suspect |= (keff * dl > 0.5) | (-keff * dr > 0.5)
        if len(far_s):
            # parts of the path near other parts: their ribs may cross without any ray
            # meeting the path (a path ending beside its start)
            k = np.clip(np.searchsorted(far_s, rib_s), 1, max(len(far_s) - 1, 1))
            near = np.minimum(np.abs(rib_s - far_s[k - 1]), np.abs(rib_s - far_s[
                np.minimum(k, len(far_s) - 1)]))
            suspect |= near <= step
        if np.any(suspect):
            # grow each suspect run by 2 D along the path, then sample it densely
            cs = rib_s[suspect]
            lo = np.maximum(cs - 2.0 * dmax, 0.0)
            hi = np.minimum(cs + 2.0 * dmax, path.length)
            order = np.argsort(lo)
            lo, hi = lo[order], np.maximum.accumulate(hi[order])
            start = np.concatenate([[True], lo[1:] > hi[:-1]])
            run_lo = lo[start]
            run_hi = np.append(hi[np.flatnonzero(start)[1:] - 1], hi[-1])
            # dense sampling, coarsened where the ribs overlap so much that the pairs to
            # test would exceed a fixed budget (a path winding over itself many times)
            total = float(np.sum(run_hi - run_lo))
            step = max(dmax / 64.0, total / _MAX_DENSE, min(self.fold_step, dmax / 4.0))
            cur = None
            while step <= dmax:
                dense = np.concatenate([np.linspace(a, b, max(int((b - a) / step), 1) + 1)
                                        for a, b in zip(run_lo, run_hi, strict=True)])
                dp, dr_, drl, drr, _, _, _ = reach_of(dense)
                full = np.concatenate([drl, drr])
                start2 = np.vstack([dp, dp])
                dir2 = np.vstack([dr_, -dr_])
                radius = float(np.max(full * np.linalg.norm(dir2, axis=1)))
                mids = cKDTree(start2 + 0.5 * full[:, None] * dir2)
                if mids.count_neighbors(mids, radius) <= 2 * _MAX_PAIRS:
                    cur = full * np.concatenate([np.interp(dense, rib_s, ratio_l),
                                                 np.interp(dense, rib_s, ratio_r)])
                    cur = _resolve_crossings(start2, dir2, cur, np.tile(np.arange(len(dense)),
                                                                         2))
                    break
                step *= 2.0
        if np.any(suspect) and cur is not None:
            with np.errstate(divide="ignore", invalid="ignore"):
                dratio = np.clip(np.where(full > 0, cur / full, 1.0), 0.0, 1.0)
            # replace the coarse samples inside the runs by the dense ones
            kc = np.searchsorted(run_lo, rib_s, side="right") - 1
            out = ~((kc >= 0) & (rib_s <= run_hi[np.clip(kc, 0, None)]))
            rib_s = np.concatenate([rib_s[out], dense])
            ratio_l = np.concatenate([ratio_l[out], dratio[: len(dense)]])
            ratio_r = np.concatenate([ratio_r[out], dratio[len(dense):]])
            order = np.argsort(rib_s, kind="stable")
            rib_s, ratio_l, ratio_r = rib_s[order], ratio_l[order], ratio_r[order]
        if np.all(ratio_l == 1.0) and np.all(ratio_r == 1.0):
            return None
        # no cliffs: a factor may not climb faster than one picture reach per reach of path
        # (a shortened rib pulls its neighbours down gently; shortening never makes a crossing)
        slope = 1.0 / dmax
        for ratio in (ratio_l, ratio_r):
            fwd = np.minimum.accumulate(ratio - slope * rib_s) + slope * rib_s
            bwd = (np.minimum.accumulate((ratio + slope * rib_s)[::-1]) - slope * rib_s[::-1])[
                ::-1]
            np.minimum(ratio, np.minimum(fwd, bwd), out=ratio)
        return rib_s, ratio_l, ratio_r

    # -- the map -------------------------------------------------------------------------------

    def _outline_lines(self, row, xi, tau):
        """:func:`~linework.skeletal.polyline_tables.outline_lines` on this map's tables."""
        return outline_lines(self._geo, row, xi, tau)

    def _line_tables(self):
        """Tables of the closed-form subdivision of picture lines (built on first use)."""
        if self._shared["lines"] is None:
            self._shared["lines"] = line_tables(self)
        return self._shared["lines"]

    def _map_lines(self, s, d, k=None):
        """:meth:`map_uv` after the pre-map, for polylines of constant width.

        ``k`` (the segment of each query, as the path's knot index finds it) may be given
        by callers that know it already. Returns an ndarray of shape (M, 2).
        """
        x, y = self._map_lines_xy(s, d, k)
        out = np.empty((len(x), 2))
        out[:, 0] = x
        out[:, 1] = y
        return out

    def _map_lines_xy(self, s, d, k=None):
        """:meth:`_map_lines` as two coordinate arrays of shape (M,)."""
        px, py, rx, ry, k, sigma, tau, ext = self._line_frame(s, k)
        g = d * self._line_factor(k, sigma, tau, ext, d > 0, s)
        rx *= g
        ry *= g
        return px + rx, py + ry

    def _line_frame(self, s, k=None):
        """Point ``p`` and rib ``r`` on a polyline at arc lengths ``s`` (straight beyond the
        ends), with the segment ``k``, its parameter ``σ`` and the tilt ``τ``, all of shape
        (M,), and the distance ``ext`` beyond the path's ends (``None`` when every ``s`` is
        on the path)."""
        f = self._fast
        path = self.path
        inside = len(s) == 0 or (float(s.min()) >= 0.0 and float(s.max()) <= path.length)
        sc = s if inside else np.clip(s, 0.0, path.length)
        if k is None:
            k = path.knot_index().counts(sc)[0] - 1
            np.clip(k, 0, len(path.kinds) - 1, out=k)
        sigma = (sc - f["ps"].take(k)) * f["inv"].take(k)
        np.clip(sigma, 0.0, 1.0, out=sigma)
        tx, ty = f["tx"].take(k), f["ty"].take(k)
        px = f["ax"].take(k) + sigma * f["ex"].take(k)
        py = f["ay"].take(k) + sigma * f["ey"].take(k)
        tau = f["tau0"].take(k) + sigma * f["dtau"].take(k)
        ext = None
        if not inside:
            ext = s - sc
            px += ext * tx
            py += ext * ty
            tau[ext != 0] = 0.0
        # r = N + τT with N = (−T_y, T_x)
        rx = tau * tx
        rx -= ty
        ry = tau * ty
        ry += tx
        return px, py, rx, ry, k, sigma, tau, ext

    def _line_factor(self, k, sigma, tau, ext, left, s):
        """The lateral factor ``m`` on the ``left`` (bool, shape (M,)) or right side."""
        f = self._fast
        ks = 2 * k + left
        # 1 everywhere where nothing is compressed and the joints need no correction
        m = np.ones(len(ks)) if f["unit"] else f["m0"].take(ks)
        if f["any_beta"]:
            beta = f["beta"].take(ks)
            nz = np.flatnonzero(beta)
            if len(nz):
                m[nz] *= np.exp(beta[nz] * sigma[nz])
        if f["outline"]:
            # within reach of the start joint's wedge, and of the end joint's (σ ≥ 1 − w1)
            s0 = np.flatnonzero(sigma <= f["w0"].take(ks))
            s1 = np.flatnonzero(sigma >= f["w1_from"].take(ks))
            if len(s0) or len(s1):
                # both joints at once (a point near both takes both factors)
                sub = np.concatenate([s0, s1])
                end = np.repeat(np.array([0, 1]), [len(s0), len(s1)])
                ksub = k[sub]
                # distance from the joint along T (beyond a closed path's ends too)
                xi = (sigma[sub] - end) * f["ell"].take(ksub)
                if ext is not None:
                    xi += ext[sub]
                q = self._outline_lines(2 * ksub + end, xi, tau[sub])
                m[s0] *= q[: len(s0)]
                m[s1] *= q[len(s0):]
        if self._cap is not None:
            cs, cl, cr = self._cap
            m *= np.where(left, np.interp(s, cs, cl), np.interp(s, cs, cr))
        return m

    def map_uv(self, u, v):
        """Map parametric picture coordinates to the plane.

        Parameters
        ----------
        u, v : ndarray of shape (M,)
            ``u`` along the reference backbone (0 to 1), ``v`` across it in reference
            thicknesses (the reference band is ``[-1/2, 1/2]``, positive to the left).

        Returns
        -------
        ndarray of shape (M, 2)
        """
        u = np.atleast_1d(np.asarray(u, dtype=np.float64))
        v = np.atleast_1d(np.asarray(v, dtype=np.float64))
        s, d, _ = self._pre(u, v)
        if self._fast is not None:
            return self._map_lines(s, d)
        p, r, ml, mr, _ = self.factors(s, need=np.where(d > 0, 1.0, -1.0))
        g = d * np.where(d > 0, ml, mr)
        return p + g[:, None] * r

    def ribs(self, u):
        """The rib segments through stroke positions ``u`` across the picture's extent.

        Returns
        -------
        ndarray of shape (M, 2, 2)
            ``[:, 0]`` the right end, ``[:, 1]`` the left end.
        """
        u = np.atleast_1d(np.asarray(u, dtype=np.float64))
        el, er = self._ext
        return np.stack([self.map_uv(u, np.full_like(u, -er)),
                         self.map_uv(u, np.full_like(u, el))], axis=1)

    def breaks(self):
        """Stroke positions ``u`` where output must have a vertex or may bend sharply, sorted.

        The path's joints and other piece boundaries (kinks of the map), and points every
        π/8 of turning along curved pieces: around a tight bend the convex side sweeps fast,
        and an interval that turns far could fool a midpoint test. Where the non-local
        adjustment is active, its samples (kinks of the piecewise linear factors) too.
        """
        if self._shared["breaks"] is None:
            path = self.path
            s = [self._j.s, path.piece_start[1:]]
            curved = np.flatnonzero(path.kinds[path._sub_piece] != 0)
            if len(curved):
                # tangent angle at the arc-length table's knots (fine near tight bends)
                knots = np.unique(np.concatenate([path._sub_cum[curved],
                                                  path._sub_cum[curved + 1]]))
                tan = path.frame(knots)[1]
                ang = np.unwrap(np.arctan2(tan[:, 1], tan[:, 0]))
                turn = np.concatenate([[0.0], np.cumsum(np.abs(np.diff(ang)))])
                step = math.pi / 8
                idx = np.searchsorted(turn, np.arange(step, turn[-1], step))
                s.append(knots[np.clip(idx, 0, len(knots) - 1)])
            if self._cap is not None:
                # the adjusted factors are piecewise linear between their samples: every
                # sample where they differ from 1 (and its neighbours) is a kink
                cs, cl, cr = self._cap
                act = (cl < 1.0) | (cr < 1.0)
                act[1:] |= act[:-1].copy()
                act[:-1] |= act[1:].copy()
                s.append(cs[act])
            self._shared["breaks"] = np.unique(np.concatenate(s))
        s = self._shared["breaks"]
        u = s / self.length
        if self.reverse:
            u = 1.0 - u
        return np.sort(u)


def _resolve_crossings(start, direc, reach, rib, rounds=30, margin=1e-3):
    """Shorten half-ribs that cross (not at their ends) to the crossing point, until none do.

    Parameters
    ----------
    start : ndarray of shape (M, 2)
    direc : ndarray of shape (M, 2)
        Direction per unit of ``reach``.
    reach : ndarray of shape (M,)
    rib : ndarray of shape (M,), int
        Which rib each half belongs to (the two halves of one rib never count as crossing).

    Returns
    -------
    ndarray of shape (M,)
        The shortened reaches (never longer than given).
    """
    from scipy.spatial import cKDTree

    cur = reach.copy()
    dn = np.linalg.norm(direc, axis=1)
    for _round in range(rounds):
        end = start + cur[:, None] * direc
        length = cur * dn
        if not np.any(length > 0):
            break
        tree = cKDTree(0.5 * (start + end))
        pairs = tree.query_pairs(float(length.max()) + 1e-12, output_type="ndarray")
        if len(pairs) == 0:
            break
        i, j = pairs[:, 0], pairs[:, 1]
        keep = rib[i] != rib[j]
        i, j = i[keep], j[keep]
        di = direc[i] * cur[i][:, None]
        dj = direc[j] * cur[j][:, None]
        den = di[:, 0] * dj[:, 1] - di[:, 1] * dj[:, 0]
        wv = start[j] - start[i]
        with np.errstate(divide="ignore", invalid="ignore"):
            ti = (wv[:, 0] * dj[:, 1] - wv[:, 1] * dj[:, 0]) / den
            tj = (wv[:, 0] * di[:, 1] - wv[:, 1] * di[:, 0]) / den
        eps = 1e-9
        hit = (np.abs(den) > 0) & (ti > eps) & (ti < 1 - eps) & (tj > eps) & (tj < 1 - eps)
        if not np.any(hit):
            break
        # stop a hair short of the crossing: the ribs between samples are interpolated and
        # must not poke through either
        np.minimum.at(cur, i[hit], (1.0 - margin) * ti[hit] * cur[i[hit]])
        np.minimum.at(cur, j[hit], (1.0 - margin) * tj[hit] * cur[j[hit]])
    return cur


def _cubic(c, t):
    """Points on cubics ``c`` of shape (M, 4, 2) at ``t`` of shape (M,)."""
    tt = t[:, None]
    mt = 1.0 - tt
    return (mt**3 * c[:, 0] + 3 * mt * mt * tt * c[:, 1] + 3 * mt * tt * tt * c[:, 2]
            + tt**3 * c[:, 3])


def _seg_distance(p, a, b):
    """Distance from points ``p`` to segments ``a``–``b``, all of shape (M, 2)."""
    ab = b - a
    den = np.sum(ab * ab, axis=1)
    t = np.divide(np.sum((p - a) * ab, axis=1), den, out=np.zeros(len(p)), where=den > 0)
    t = np.clip(t, 0.0, 1.0)
    return np.linalg.norm(p - (a + t[:, None] * ab), axis=1)


def deform_segments(smap, ctrl, is_line, tolerance=0.1, max_depth=24):
    """Deform picture segments and subdivide them until each stays within ``tolerance``.

    Lines along a polyline of constant width and shear are settled in closed form
    (:mod:`linework.skeletal.deform_lines`); everything else, and lines the closed form
    cannot settle, by midpoint tests (:func:`_deform_adaptive`).

    Parameters
    ----------
    smap : SkeletalMap
    ctrl : ndarray of shape (K, 4, 2)
        Picture segments as cubic Béziers in parametric ``(u, v)`` coordinates (lines have
        their inner control points at thirds, so they are linear in ``t``).
    is_line : ndarray of shape (K,), bool
        Segments that are straight lines (split exactly where they cross a joint).
    tolerance : float
        Largest distance, in output units, between the output chords and the exact map.

    Returns
    -------
    seg : ndarray of shape (M,), int
        Picture segment of each output vertex; each segment's run starts at its ``t = 0``.
    t : ndarray of shape (M,)
        Parameter on that segment.
    points : ndarray of shape (M, 2)
        The mapped vertices (each segment's end point excluded: it is the next one's start).
    end : ndarray of shape (K, 2)
        The mapped end point of each segment.
    """
    ctrl = np.asarray(ctrl, dtype=np.float64).reshape(-1, 4, 2)
    k = len(ctrl)
    line_seg = np.asarray(is_line, bool).reshape(-1)
    if (k == 0 or smap._fast is None or not hasattr(smap._shear, "constant")
            or not np.any(line_seg)):
        return _deform_adaptive(smap, ctrl, line_seg, tolerance, max_depth)
    # lines on a polyline of constant width and shear: closed-form chord errors
    if np.all(line_seg):
        return deform_lines(smap, ctrl, tolerance, max_depth, _deform_adaptive)
    lines = np.flatnonzero(line_seg)
    curves = np.flatnonzero(~line_seg)
    ls, lt, lx, le = deform_lines(smap, ctrl[lines], tolerance, max_depth, _deform_adaptive)
    cs, ct, cx, ce = _deform_adaptive(smap, ctrl[curves], line_seg[curves], tolerance,
                                      max_depth)
    seg = np.concatenate([lines[ls], curves[cs]])
    # both parts are ordered by (segment, t) and hold different segments: a stable sort by
    # segment merges them
    order = np.argsort(seg, kind="stable")
    end = np.empty((k, 2))
    end[lines] = le
    end[curves] = ce
    return (seg[order], np.concatenate([lt, ct])[order], np.concatenate([lx, cx])[order],
            end)


def _deform_adaptive(smap, ctrl, is_line, tolerance, max_depth):
    """:func:`deform_segments` by midpoint tests: any path, any picture segment."""
    ctrl = np.asarray(ctrl, dtype=np.float64).reshape(-1, 4, 2)
    k = len(ctrl)
    if k == 0:
        z = np.zeros(0)
        return z.astype(int), z, np.zeros((0, 2)), np.zeros((0, 2))

    line_seg = np.asarray(is_line, bool)
    curved_path = not smap.path.all_lines
    all_lines = bool(np.all(line_seg))

    def emap(seg, t):
        if all_lines:  # lines are linear in t: skip the cubic
            c = ctrl[seg]
            uv = c[:, 0] + t[:, None] * (c[:, 3] - c[:, 0])
        else:
            uv = _cubic(ctrl[seg], t)
        return smap.map_uv(uv[:, 0], uv[:, 1])

    # initial breakpoints: segment ends, plus exact crossings of joints for lines
    seg0 = [np.arange(k)]
    t0 = [np.zeros(k)]
    brk = smap.breaks()
    lines = np.flatnonzero(is_line)
    if len(brk) and len(lines):
        a = ctrl[lines, 0]
        b = ctrl[lines, 3]
        ua = smap._pre(a[:, 0], a[:, 1])[0] / smap.length
        ub = smap._pre(b[:, 0], b[:, 1])[0] / smap.length
        if smap.reverse:
            ua, ub = 1.0 - ua, 1.0 - ub
        lo, hi = np.minimum(ua, ub), np.maximum(ua, ub)
        i0 = np.searchsorted(brk, lo, side="right")
        i1 = np.searchsorted(brk, hi, side="left")
        cnt = np.maximum(i1 - i0, 0)
        if cnt.sum():
            rep = np.repeat(np.arange(len(lines)), cnt)
            off = np.arange(cnt.sum()) - np.repeat(np.cumsum(cnt) - cnt, cnt)
            ub_ = brk[i0[rep] + off]
            tt = (ub_ - ua[rep]) / (ub[rep] - ua[rep])
            ok = (tt > 1e-12) & (tt < 1 - 1e-12)
            seg0.append(lines[rep][ok])
            t0.append(tt[ok])
    # no interval longer than a quarter of the picture's reach along the path: joint
    # outlines and compression limits make kinks at that scale, which a midpoint test
    # alone could step over
    uu = np.linspace(0.0, 1.0, 257)
    reach = float(np.max(np.abs(smap._width(uu) * np.cos(smap._twist(uu))))) * max(smap._ext)
    span_u = np.ptp(ctrl[:, :, 0], axis=1) + np.ptp(ctrl[:, :, 1], axis=1) * reach * float(
        np.max(np.abs(np.tan(smap._shear(uu))))) / smap.length
    nsplit = np.ceil(span_u * smap.length / max(0.25 * reach, 1e-300)).astype(np.int64) - 1
    nsplit = np.clip(nsplit, 0, 4096)
    if nsplit.sum():
        rep = np.repeat(np.arange(k), nsplit)
        off = np.arange(nsplit.sum()) - np.repeat(np.cumsum(nsplit) - nsplit, nsplit) + 1
        seg0.append(rep)
        t0.append(off / (nsplit[rep] + 1.0))
    # the two sides have their own lateral factors: a kink where a segment crosses v = 0
    if len(lines):
        va, vb = ctrl[lines, 0, 1], ctrl[lines, 3, 1]
        cross = (va * vb < 0)
        tv = va[cross] / (va[cross] - vb[cross])
        seg0.append(lines[cross])
        t0.append(tv)
    curves = np.flatnonzero(~np.asarray(is_line, bool))
    if len(brk) and len(curves):
        cu = ctrl[curves, :, 0]
        if smap.reverse:
            cu = 1.0 - cu
        nb = (np.searchsorted(brk, cu.max(axis=1), side="right")
              - np.searchsorted(brk, cu.min(axis=1), side="left"))
        # and a few more where the control polygon straddles the backbone
        straddle = (ctrl[curves, :, 1].min(axis=1) < 0) & (ctrl[curves, :, 1].max(axis=1) > 0)
        ncs = np.clip(2 * nb + 3 * straddle, 0, 4096)
        if ncs.sum():
            rep = np.repeat(np.arange(len(curves)), ncs)
            off = np.arange(ncs.sum()) - np.repeat(np.cumsum(ncs) - ncs, ncs) + 1
            seg0.append(curves[rep])
            t0.append(off / (ncs[rep] + 1.0))
    seg = np.concatenate(seg0)
    ts = np.concatenate(t0)
    order = np.lexsort((ts, seg))
    seg, ts = seg[order], ts[order]
    # knots from different sources may coincide: keep one (no zero-length chords)
    dup = np.zeros(len(seg), bool)
    dup[1:] = (seg[1:] == seg[:-1]) & (ts[1:] == ts[:-1])
    if np.any(dup):
        seg, ts = seg[~dup], ts[~dup]
    # each interval runs from (seg, ts[i]) to the next knot of the same segment, or t = 1
    nxt_t = np.ones_like(ts)
    same = seg[1:] == seg[:-1]
    nxt_t[:-1][same] = ts[1:][same]
    # evaluate all knots and segment ends at once
    all_seg = np.concatenate([seg, np.arange(k)])
    all_t = np.concatenate([ts, np.ones(k)])
    xy = emap(all_seg, all_t)
    x0 = xy[: len(seg)]
    end = xy[len(seg):]
    x1 = np.empty_like(x0)
    x1[:-1][same] = x0[1:][same]
    last = np.ones(len(seg), bool)
    last[:-1] = ~same
    x1[last] = end[seg[last]]

    done_seg, done_t, done_x = [], [], []
    a_seg, a_t0, a_t1, a_x0, a_x1 = seg, ts, nxt_t, x0, x1
    for _depth in range(max_depth):
        tm = 0.5 * (a_t0 + a_t1)
        xm = emap(a_seg, tm)
        err = _seg_distance(xm, a_x0, a_x1)
        # a third of the tolerance at the midpoint: where the map has a kink inside the
        # interval (a compression or joint-outline limit switching on) the worst deviation of
        # a V is at most twice the midpoint's, and a curved V a little more; on smooth
        # stretches it is the midpoint's
        # and the two half-chords must not turn back on each other (a loop or a swing round
        # a bend whose midpoint happens to lie near the chord)
        h0 = xm - a_x0
        h1 = a_x1 - xm
        turn_ok = np.sum(h0 * h1, axis=1) >= 0.7 * np.linalg.norm(h0, axis=1) * np.linalg.norm(
            h1, axis=1)
        short = np.linalg.norm(a_x1 - a_x0, axis=1) <= 0.5 * tolerance
        ok = (err <= tolerance / 3.0) & (turn_ok | short)
        # picture curves, and any picture on a curved path, are not split exactly at all the
        # map's kinks (a compression limit switching on along a curve, say): near one the
        # image may bend or overshoot unseen by the midpoint, so look at the quarters too
        cur = ok if curved_path else ok & ~line_seg[a_seg]
        if np.any(cur):
            ci = np.flatnonzero(cur)
            tq = np.concatenate([0.75 * a_t0[ci] + 0.25 * a_t1[ci],
                                 0.25 * a_t0[ci] + 0.75 * a_t1[ci]])
            xq = emap(np.concatenate([a_seg[ci], a_seg[ci]]), tq)
            x0c = np.concatenate([a_x0[ci], a_x0[ci]])
            x1c = np.concatenate([a_x1[ci], a_x1[ci]])
            eq = _seg_distance(xq, x0c, x1c).reshape(2, -1).max(axis=0)
            ok[ci] = eq <= tolerance / 3.0
        done_seg.append(a_seg[ok])
        done_t.append(a_t0[ok])
        done_x.append(a_x0[ok])
        bad = ~ok
        if not np.any(bad):
            break
        a_seg = np.concatenate([a_seg[bad], a_seg[bad]])
        a_t0, a_t1 = (np.concatenate([a_t0[bad], tm[bad]]),
                      np.concatenate([tm[bad], a_t1[bad]]))
        a_x0, a_x1 = (np.concatenate([a_x0[bad], xm[bad]]),
                      np.concatenate([xm[bad], a_x1[bad]]))
    else:
        done_seg.append(a_seg)
        done_t.append(a_t0)
        done_x.append(a_x0)
    seg = np.concatenate(done_seg)
    t = np.concatenate(done_t)
    x = np.concatenate(done_x)
    order = np.lexsort((t, seg))
    return seg[order], t[order], x[order], end
