"""Many skeletal-mark backbones as one path, so that one skeletal map serves them all.

Building a :class:`~linework.skeletal.deform.SkeletalMap` costs a few milliseconds of fixed
numpy overhead whatever the path's size, and a drawing has hundreds of strokes. So the marks
put the backbones of many visible runs end to end, joined by *connectors* (polylines that
carry no picture), build one map over the chain without non-local fold avoidance, and map
every run's picture through it at the run's arc lengths on the chain.

Why the map on a run is then the map of the run alone. The map at arc length ``s`` depends on
the piece holding ``s``: its end tangents, the rib tilt at its two ends (set by the turns at
its joints), its compression (from that tilt and the width) and the joint factors, each the
smaller of the raw factors of the two pieces meeting there. A connector therefore

* leaves a run's end along the run's last tangent, exactly: the turn there is zero, which the
  map treats as no joint, as at a free end (and likewise arrives along the first tangent);
* turns by at most ``MAX_TURN`` at its own corners, with pieces at least
  ``CONNECTOR_REACH`` picture reaches long: its compression is then 1 and its round-joint
  outlines stay off its ends, so its raw factor where it meets a run is 1, the largest
  possible, and the joint factor there is the run's own.

A closed run (a loop) is entered through two extra pieces before its seam (copies of its last
two) and left through two after it (copies of its first two): its seam is then a joint with
the loop's own turn and factors on both sides, as in a closed path.

Fold avoidance of distant parts (``SkeletalMap(nonlocal_folds=True)``) would see the other
runs and the connectors; runs that need it get their own map instead
(``skeletal_folds.needs_fold_avoidance`` decides).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from linework.marks.vec2 import hypot

MAX_TURN = math.radians(150.0)
CONNECTOR_REACH = 10.0  # connector pieces are at least this many picture reaches long


@dataclass
class Run:
    """One visible run of a stroke with a skeletal mark, ready to be mapped.

    Attributes
    ----------
    points : ndarray of shape (M, 2)
        The mark's backbone (shifted between right and left, repeated points dropped); a
        closed run has ``points[-1] == points[0]`` exactly.
    width : ndarray of shape (M,)
        The mark's width at the vertices.
    closed : bool
    s : ndarray of shape (M,), optional
        Arc length at the vertices, if known (see :attr:`arclength`).
    """

    points: np.ndarray
    width: np.ndarray
    closed: bool = False
    s: np.ndarray | None = field(default=None, repr=False)

    @property
    def arclength(self):
        """Arc length at the vertices, shape (M,): ``s`` where given (many runs' at once),
        else computed once (do not move the points)."""
        if self.s is None:
            d = np.diff(self.points, axis=0)
            self.s = np.zeros(len(self.points))
            np.cumsum(hypot(d[:, 0], d[:, 1]), out=self.s[1:])
        return self.s


@dataclass
class Chain:
    """Runs end to end on one polyline.

    Attributes
    ----------
    points : ndarray of shape (V, 2)
        The chain's vertices.
    knots : ndarray of shape (V, 2)
        ``(s, width)`` at the vertices that carry a width (the runs' own), ``s`` in arc
        length along the chain.
    start : ndarray of shape (R,)
        Arc length on the chain where each run starts (its seam for a loop).
    length : ndarray of shape (R,)
        Each run's own length.
    closed : bool
        The chain is one closed run and nothing else (then the chain is that loop itself).
    """

    points: np.ndarray
    knots: np.ndarray
    start: np.ndarray
    length: np.ndarray
    closed: bool = False


def _unit(v):
    return v / hypot(v[..., 0], v[..., 1])[..., None]


def _turn(a, b):
    """Unsigned turning angle from direction ``a`` to direction ``b``."""
    a0, a1, b0, b1 = float(a[0]), float(a[1]), float(b[0]), float(b[1])
    return abs(math.atan2(a0 * b1 - a1 * b0, a0 * b0 + a1 * b1))


def connector(end, leave, start, arrive, piece):
    """Corner points of a connector from ``end`` (left along ``leave``) to ``start``.

    Parameters
    ----------
    end, start : ndarray of shape (2,)
    leave, arrive : ndarray of shape (2,)
        Unit tangents: the connector's first piece points along ``leave``, its last along
        ``arrive``.
    piece : float
        Shortest piece.

    Returns
    -------
    ndarray of shape (K, 2) or None
        The corners strictly between ``end`` and ``start`` (at least the two on the
        tangents); None when no route of the allowed shape was found.
    """
    # plain floats: a handful of 2-d points, where numpy's per-call cost would dominate
    ex, ey, sx, sy = float(end[0]), float(end[1]), float(start[0]), float(start[1])
    ax, ay, bx, by = float(leave[0]), float(leave[1]), float(arrive[0]), float(arrive[1])
    p1 = (ex + piece * ax, ey + piece * ay)
    q1 = (sx - piece * bx, sy - piece * by)
    options = [[]]
    for far in (1.0, 2.0, 4.0):  # side steps of one, two, four pieces
        st = far * piece
        side_a = [(p1[0] - sa * st * ay, p1[1] + sa * st * ax) for sa in (1.0, -1.0)]
        side_b = [(q1[0] + sb * st * by, q1[1] - sb * st * bx) for sb in (1.0, -1.0)]
        options += [[w] for w in side_a] + [[w] for w in side_b]
        options += [[w1, w2] for w1 in side_a for w2 in side_b]
    for mid in options:
        pts = [(ex, ey), p1, *mid, q1, (sx, sy)]
        dirs = []
        for (x0, y0), (x1, y1) in zip(pts[:-1], pts[1:], strict=True):
            ln = math.hypot(x1 - x0, y1 - y0)
            if ln < piece * (1 - 1e-9):
                break
            dirs.append(((x1 - x0) / ln, (y1 - y0) / ln))
        else:
            if all(_turn(u, v) <= MAX_TURN for u, v in zip(dirs[:-1], dirs[1:], strict=True)):
                return np.array(pts[1:-1])
    return None


def _routes_ok(px, py, piece):
    """Whether routes have all pieces at least ``piece`` long and all turns within
    ``MAX_TURN`` (what :func:`connector` asks of each of its options).

    Parameters
    ----------
    px, py : ndarray of shape (K, ..., J)
        Route points by component, point-major (reductions over the points then run over
        whole arrays), for each of ``J`` junctions.
    piece : ndarray of shape (J,)

    Returns
    -------
    ndarray of shape (..., J), bool
    """
    dx, dy = px[1:] - px[:-1], py[1:] - py[:-1]
    ln = hypot(dx, dy)
    long_enough = np.all(ln >= piece * (1 - 1e-9), axis=0)
    with np.errstate(divide="ignore", invalid="ignore"):
        ux, uy = dx / ln, dy / ln
    turn = np.abs(np.arctan2(ux[:-1] * uy[1:] - uy[:-1] * ux[1:],
                             ux[:-1] * ux[1:] + uy[:-1] * uy[1:]))
    return long_enough & np.all(turn <= MAX_TURN, axis=0)


def _detours(end, leave, start, arrive, piece):
    """:func:`connector` for many junctions at once: the same options in the same order, the
    first that works taken, all tried together.

    Parameters
    ----------
    end, leave, start, arrive : ndarray of shape (J, 2)
    piece : ndarray of shape (J,)

    Returns
    -------
    list of (ndarray of shape (K, 2) or None)
    """
    nj = len(end)
    if nj == 0:
        return []
    p1 = end + piece[:, None] * leave
    q1 = start - piece[:, None] * arrive
    ax, ay, bx, by = leave[:, 0], leave[:, 1], arrive[:, 0], arrive[:, 1]
    # the side steps (side step, sign, junction): off the leaving tangent at p1 and off the
    # arriving one at q1, as connector computes them
    k = np.array([1.0, -1.0])[None, :, None] * (np.array([1.0, 2.0, 4.0])[:, None, None]
                                                 * piece)  # fmt: skip
    wa = (p1[:, 0] - k * ay, p1[:, 1] + k * ax)
    wb = (q1[:, 0] + k * by, q1[:, 1] - k * bx)

    def route(shape, *mid):
        """Routes end, p1, *mid, q1, start of the given shape (..., J), by component,
        point-major: two arrays of shape (K, ..., J)."""
        return tuple(np.stack([np.broadcast_to(x, shape) for x in
                               (end[:, c], p1[:, c], *(m[c] for m in mid), q1[:, c],
                                start[:, c])]) for c in (0, 1))  # fmt: skip

    # per side step, in connector's order: one step off either tangent (four: a+, a-, b+, b-),
    # then one off each (four: a+b+, a+b-, a-b+, a-b-)
    shape = (3, 4, nj)
    one = route(shape, tuple(np.concatenate([wa[c], wb[c]], axis=1) for c in (0, 1)))
    two = route(shape, tuple(np.repeat(wa[c], 2, axis=1) for c in (0, 1)),
                tuple(np.tile(wb[c], (1, 2, 1)) for c in (0, 1)))  # fmt: skip
    direct = route((nj,))
    good = np.concatenate([_routes_ok(*direct, piece)[None],
                           np.concatenate([_routes_ok(*one, piece), _routes_ok(*two, piece)],
                                          axis=1).reshape(24, nj)])  # fmt: skip
    first = np.argmax(good, axis=0)
    out = []
    for j in range(nj):
        o = int(first[j])
        if not good[o, j]:
            out.append(None)
        elif o == 0:
            out.append(np.array([p1[j], q1[j]]))
        else:
            far, pos = divmod(o - 1, 8)
            px, py = one if pos < 4 else two
            at = (slice(1, -1), far, pos % 4, j)
            out.append(np.column_stack([px[at], py[at]]))
    return out


def _routes(verts, reach):
    """The corners of the connector from each run to the next (None where no route of the
    allowed shape was found): the direct route where it turns little enough and is long
    enough, else :func:`connector`'s other options (all junctions at once)."""
    if len(verts) < 2:
        return []
    end = np.array([v[-1] for v, _ in verts[:-1]])
    before = np.array([v[-2] for v, _ in verts[:-1]])
    start = np.array([v[0] for v, _ in verts[1:]])
    after = np.array([v[1] for v, _ in verts[1:]])
    leave, arrive = _unit(end - before), _unit(after - start)
    piece = CONNECTOR_REACH * np.maximum(reach[:-1], reach[1:]) + 1.0
    p1 = end + piece[:, None] * leave
    q1 = start - piece[:, None] * arrive
    d = q1 - p1
    dist = hypot(d[:, 0], d[:, 1])
    with np.errstate(divide="ignore", invalid="ignore"):
        u = d / dist[:, None]

    def turn(x, y):
        return np.abs(np.arctan2(x[:, 0] * y[:, 1] - x[:, 1] * y[:, 0],
                                 x[:, 0] * y[:, 0] + x[:, 1] * y[:, 1]))

    ok = (dist >= piece * (1 - 1e-9)) & (turn(leave, u) <= MAX_TURN) & (turn(u, arrive)
                                                                      <= MAX_TURN)
    out = [np.array([p1[k], q1[k]]) if ok[k] else None for k in range(len(ok))]
    other = np.flatnonzero(~ok)
    for k, glue in zip(other, _detours(end[other], leave[other], start[other], arrive[other],
                                       piece[other]), strict=True):  # fmt: skip
        out[k] = glue
    return out


def _run_vertices(run):
    """The run's vertices on the chain, and how many lead in before its start."""
    p = run.points
    if not run.closed:
        return p, 0
    # two pieces before the seam and two after it: the seam's joint sees the loop's turns
    return np.vstack([p[-3:-1], p, p[1:3]]), 2


def _run_widths(run):
    if not run.closed:
        return run.width
    return np.concatenate([run.width[-3:-1], run.width, run.width[1:3]])


def chain_runs(runs, reach):
    """Put runs end to end with connectors, in order, starting new chains where needed.

    Parameters
    ----------
    runs : list of Run
    reach : ndarray of shape (R,)
        How far each run's picture reaches from its backbone at most (width times extent).

    Returns
    -------
    list of (Chain, list of int)
        The chains and, for each, the indices of its runs.
    """
    chains = []
    parts, widths, members, first, last = [], [], [], [], []
    count = 0  # vertices in the chain so far

    def flush():
        pts = np.concatenate(parts)
        w = np.concatenate(widths)
        s = np.zeros(len(pts))
        d = pts[1:] - pts[:-1]
        np.cumsum(hypot(d[:, 0], d[:, 1]), out=s[1:])
        has = ~np.isnan(w)
        chains.append((Chain(pts, np.column_stack([s[has], w[has]]), s[first], s[last] - s[first]),
                       list(members)))

    verts_all = [_run_vertices(run) for run in runs]
    # a junction's connector depends on its two runs alone: all found at once
    routes = _routes(verts_all, np.asarray(reach, float))
    for k, run in enumerate(runs):
        verts, lead = verts_all[k]
        if k:
            glue = routes[k - 1]
            if glue is None:
                flush()
                parts, widths, members, first, last = [], [], [], [], []
                count = 0
            else:
                parts.append(glue)
                widths.append(np.full(len(glue), np.nan))  # no width of its own: interpolated
                count += len(glue)
        first.append(count + lead)
        last.append(count + lead + len(run.points) - 1)
        parts.append(verts)
        widths.append(np.asarray(_run_widths(run), float))
        members.append(k)
        count += len(verts)
    if members:
        flush()
    return chains


def single_chain(run):
    """A chain holding one run as it is (a loop stays a closed path)."""
    s = run.arclength
    return Chain(run.points, np.column_stack([s, run.width]), np.zeros(1), s[-1:].copy(),
                 closed=run.closed)


__all__ = ["CONNECTOR_REACH", "MAX_TURN", "Chain", "Run", "chain_runs", "connector",
           "single_chain"]  # fmt: skip
