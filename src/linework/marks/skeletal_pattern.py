"""Pattern brushes: side tiles repeated between corner tiles, start and end tiles.

An illustrator's pattern brush has up to five tiles: the *side* tile repeated along the path,
an *outer corner* and an *inner corner* tile put at the path's corners, and a *start* and an
*end* tile at its ends. With ``fit="repeat"`` a skeletal mark's definition is the side tile;
the mark may name the others (definitions, by library name or file, like the mark's own):
``outer_corner``, ``inner_corner``, ``start_tile``, ``end_tile``, with ``corner_angle`` the
threshold in degrees (default :data:`CORNER_ANGLE`). A mark that names none takes those of its
side tile's definition, ``meta["pattern"]`` (the same keys; kept in its JSON file): the
built-in ``chain`` names its corner tiles so.

**Corners.** The turn at a vertex is measured between the chords from the point ``ρ`` back
along the run to the vertex and from the vertex to the point ``ρ`` on, ``ρ`` half the longest
corner tile (so a corner rounded off over less than a tile still counts, and a smooth bend
turns by only ``ρ / R`` over it, ``R`` its radius). A vertex whose turn exceeds
``corner_angle`` is a candidate; of consecutive candidates turning the same way the one that
turns most is the corner (the middle one of equals). The signed turn says which tile it gets:

* a *left* turn (counter-clockwise in Freestyle's y-up coordinates; the convex side of the
  corner on the right of travel, the mark's ``-v`` side) is an **outer** corner;
* a *right* turn is an **inner** corner.

So a tile's ``-v`` side (right of travel) is its outside: on a silhouette, which Freestyle
walks with the object on its left, outer corner tiles go round the object's convex corners
and inner ones into its concave ones, as a pattern brush on a shape drawn counter-clockwise.
A corner whose kind has no tile is not a corner: the side tiles run on through it, bent.

**Layout.** Every special tile keeps its aspect ratio: it is ``L W / T`` long (its
definition's length scaled like its width, ``W`` the run's mean width). A corner tile is
centred on its corner and bent round it by the skeletal map (round joints); the start tile
runs from the run's start, the end tile to its end (not on loops). Where two special tiles
would overlap (corners closer than their tiles, a corner near an end) both shrink by the same
factor until they meet. The side tiles fill each stretch between specials as ``fit="repeat"``
fills a run (``skeletal_fit.tiles``: repeat length, gap, remainder), flush with the special
tiles at both ends.

**Loops.** A closed run with corners is rolled so that it starts where its first corner's
tile ends (a vertex is inserted there): no tile then straddles the seam.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from linework.errors import LineworkError, RenderError

CORNER_ANGLE = 45.0  # degrees: the default threshold for a corner
ROLES = ("outer_corner", "inner_corner", "start_tile", "end_tile")


@dataclass
class Pattern:
    """The pattern tiles of a mark, checked.

    Attributes
    ----------
    tiles : dict of str to StrokeDefinition
        By role (:data:`ROLES`), only those given.
    angle : float
        The corner threshold, radians.
    """

    tiles: dict
    angle: float

    @property
    def corners(self):
        """Whether any corner tile is given."""
        return "outer_corner" in self.tiles or "inner_corner" in self.tiles


def check_pattern(mark, fit, where):
    """The mark's pattern tiles, checked; None when it names none.

    Raises
    ------
    RenderError
        Pattern tiles without ``fit="repeat"``, a tile definition that does not resolve, a
        corner angle that is not a number in (0, 180).
    """
    from linework.skeletal.library import resolve

    named = {role: mark[role] for role in ROLES if mark.get(role) is not None}
    angle = mark.get("corner_angle")
    if not named and fit == "repeat":
        # the side tile's own pattern (its definition's meta["pattern"], kept in its file)
        try:
            own = resolve(mark.get("definition")).meta.get("pattern") or {}
        except LineworkError:
            own = {}
        if isinstance(own, dict):
            named = {role: own[role] for role in ROLES if own.get(role) is not None}
            angle = own.get("corner_angle") if angle is None else angle
    if not named:
        if mark.get("corner_angle") is not None and fit == "repeat":
            raise RenderError(f"{where}: corner_angle needs an outer_corner or inner_corner "
                              "tile")  # fmt: skip
        return None
    if fit != "repeat":
        raise RenderError(f"{where}: pattern tiles ({', '.join(named)}) need fit 'repeat', "
                          f"not {fit!r}")  # fmt: skip
    tiles = {}
    for role, name in named.items():
        try:
            tiles[role] = resolve(name)
        except LineworkError as exc:
            raise RenderError(f"{where}: {role}: {exc}") from None
    angle = CORNER_ANGLE if angle is None else angle
    try:
        angle = float(angle)
    except (TypeError, ValueError):
        raise RenderError(f"{where}: corner_angle must be a number, got {angle!r}") from None
    if not 0.0 < angle < 180.0:
        raise RenderError(f"{where}: corner_angle must be in (0, 180) degrees, got {angle!r}")
    return Pattern(tiles, math.radians(angle))


def tile_length(definition, width):
    """How long a special tile of ``definition`` is at mean width ``width``: ``L W / T``."""
    return definition.length * width / definition.thickness


def chord_turns(points, s, radius, closed):
    """The signed turn at every vertex between the chords ``radius`` back and on.

    Parameters
    ----------
    points : ndarray of shape (M, 2)
        A polyline (a loop ends where it starts).
    s : ndarray of shape (M,)
        Arc length at its vertices.
    radius : float
    closed : bool

    Returns
    -------
    ndarray of shape (M,)
        Radians, positive to the left (counter-clockwise, y up); 0 at an open run's ends.
    """
    n = len(points)
    if n < 3 or not radius > 0:
        return np.zeros(n)
    length = float(s[-1])
    if closed:
        back = (s - radius) % length
        ahead = (s + radius) % length
    else:
        back, ahead = np.maximum(s - radius, 0.0), np.minimum(s + radius, length)
    px = np.interp(back, s, points[:, 0]), np.interp(back, s, points[:, 1])
    qx = np.interp(ahead, s, points[:, 0]), np.interp(ahead, s, points[:, 1])
    a = points - np.column_stack(px)
    b = np.column_stack(qx) - points
    turn = np.arctan2(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0], np.sum(a * b, axis=1))
    na, nb = np.hypot(a[:, 0], a[:, 1]), np.hypot(b[:, 0], b[:, 1])
    turn = np.where((na > 1e-12) & (nb > 1e-12), turn, 0.0)
    if not closed:
        turn[[0, -1]] = 0.0
    elif radius >= 0.5 * length:
        turn[:] = 0.0  # chords around the whole loop say nothing about one vertex
    return turn


def find_corners(points, s, radius, angle, closed):
    """The corners of a run: arc lengths and signed turns (see the module docstring).

    Parameters
    ----------
    points : ndarray of shape (M, 2)
    s : ndarray of shape (M,)
    radius : float
        Half the chord span the turn is measured over.
    angle : float
        Threshold, radians.
    closed : bool

    Returns
    -------
    s : ndarray of shape (C,)
        Increasing (a loop's seam vertex counted once, at 0).
    turn : ndarray of shape (C,)
    """
    turn = chord_turns(points, s, radius, closed)
    if closed:  # the seam vertex appears twice
        turn, pts_s = turn[:-1], s[:-1]
    else:
        pts_s = s
    sign = np.sign(turn) * (np.abs(turn) > angle)
    n = len(sign)
    if n == 0 or not sign.any():
        return np.zeros(0), np.zeros(0)
    # runs of consecutive candidates turning the same way (around the seam on a loop)
    change = np.r_[True, sign[1:] != sign[:-1]]
    run = np.cumsum(change) - 1
    if closed and sign[0] != 0 and sign[0] == sign[-1] and run[-1] > 0:
        run[run == run[-1]] = 0
    out_s, out_t = [], []
    for r in np.unique(run[sign != 0]):
        idx = np.flatnonzero(run == r)
        if closed and idx[0] == 0 and idx[-1] == n - 1 and len(idx) < n:
            # a run that wraps: put its indices in order along the loop
            cut = np.flatnonzero(np.diff(idx) > 1)
            if len(cut):
                idx = np.r_[idx[cut[0] + 1 :], idx[: cut[0] + 1]]
        mag = np.abs(turn[idx])
        best = idx[np.flatnonzero(mag >= mag.max() * (1 - 1e-12))]
        pick = best[len(best) // 2]
        out_s.append(float(pts_s[pick]))
        out_t.append(float(turn[pick]))
    order = np.argsort(out_s)
    return np.asarray(out_s)[order], np.asarray(out_t)[order]


def special_intervals(length, closed, anchors, left, right):
    """Special tiles shrunk so that none overlaps the next (see the module docstring).

    Parameters
    ----------
    length : float
    closed : bool
    anchors : ndarray of shape (N,)
        Increasing arc lengths: a corner, the start (0) or the end (``length``).
    left, right : ndarray of shape (N,)
        How far each tile wants to reach back and on from its anchor.

    Returns
    -------
    (ndarray of shape (N,), ndarray of shape (N,))
        Where each tile starts and ends.
    """
    anchors = np.asarray(anchors, float)
    left, right = np.asarray(left, float), np.asarray(right, float)
    n = len(anchors)
    f = np.ones(n)
    if n > 1 or (closed and n == 1):
        nxt = np.roll(np.arange(n), -1)
        gap = anchors[nxt] - anchors
        if closed:
            gap = np.where(nxt == 0, gap + length, gap)
        else:
            gap, nxt = gap[:-1], nxt[:-1]
        need = right[: len(gap)] + left[nxt]
        with np.errstate(divide="ignore", invalid="ignore"):
            shrink = np.where(need > gap, np.maximum(gap, 0.0) / need, 1.0)
        np.minimum.at(f, np.arange(len(gap)), shrink)
        np.minimum.at(f, nxt, shrink)
    if not closed:  # no tile past the run's ends
        with np.errstate(divide="ignore", invalid="ignore"):
            f = np.minimum(f, np.where(left > anchors, anchors / left, 1.0))
            f = np.minimum(f, np.where(right > length - anchors, (length - anchors) / right,
                                       1.0))  # fmt: skip
    return anchors - f * left, anchors + f * right


def pattern_spans(length, closed, corner_s, corner_turn, pattern, width, side, gap,
                  remainder):
    """The tiles of a pattern-brush run: ``(role, s0, s1)`` in order along it.

    Parameters
    ----------
    length : float
    closed : bool
        A loop, rolled already to start at the end of its first corner's tile when it has
        corners (:func:`roll_start`).
    corner_s, corner_turn : ndarray of shape (C,)
        The corners (:func:`find_corners`, on the rolled run).
    pattern : Pattern
    width : float
        The run's mean width (special tiles keep their aspect at it).
    side, gap : float
        The side tiles' repeat length and gap.
    remainder : {"stretch", "space"}

    Returns
    -------
    list of (str, float, float)
        Roles ``"side"``, ``"outer_corner"``, ``"inner_corner"``, ``"start_tile"``,
        ``"end_tile"``.
    """
    from linework.marks.skeletal_fit import tiles

    roles, anchors, left, right = [], [], [], []
    if not closed and "start_tile" in pattern.tiles:
        roles.append("start_tile")
        anchors.append(0.0)
        left.append(0.0)
        right.append(tile_length(pattern.tiles["start_tile"], width))
    for sc, tc in zip(corner_s, corner_turn, strict=True):
        role = "outer_corner" if tc > 0 else "inner_corner"
        if role not in pattern.tiles:
            continue
        half = 0.5 * tile_length(pattern.tiles[role], width)
        roles.append(role)
        anchors.append(float(sc))
        left.append(half)
        right.append(half)
    if not closed and "end_tile" in pattern.tiles:
        roles.append("end_tile")
        anchors.append(float(length))
        left.append(tile_length(pattern.tiles["end_tile"], width))
        right.append(0.0)
    order = np.argsort(anchors, kind="stable")
    roles = [roles[k] for k in order]
    lo, hi = special_intervals(length, closed, np.asarray(anchors)[order],
                               np.asarray(left)[order], np.asarray(right)[order])  # fmt: skip
    out = []
    cursor = 0.0
    for role, a, b in zip(roles, lo.tolist(), hi.tolist(), strict=True):
        if a > cursor + 1e-9:
            starts, sizes = tiles(a - cursor, side, gap, remainder)
            out += [("side", cursor + s0, cursor + s0 + sz)
                    for s0, sz in zip(starts.tolist(), sizes.tolist(), strict=True)]
        if b > a + 1e-9:
            out.append((role, a, b))
        cursor = max(cursor, b)
    if length > cursor + 1e-9:
        starts, sizes = tiles(length - cursor, side, gap, remainder)
        out += [("side", cursor + s0, cursor + s0 + sz)
                for s0, sz in zip(starts.tolist(), sizes.tolist(), strict=True)]
    return out


def first_corner_end(length, corner_s, corner_turn, pattern, width):
    """Where a loop should start: the end of its first corner tile's (shrunk) span, or None
    when the loop has no corner with a tile."""
    keep = [(sc, tc) for sc, tc in zip(corner_s, corner_turn, strict=True)
            if ("outer_corner" if tc > 0 else "inner_corner") in pattern.tiles]
    if not keep:
        return None
    a = np.array([k[0] for k in keep])
    half = np.array([0.5 * tile_length(pattern.tiles["outer_corner" if t > 0
                                                     else "inner_corner"], width)
                     for _, t in keep])  # fmt: skip
    _, hi = special_intervals(length, True, a, half, half)
    return float(hi[0] % length)


def roll_start(s_new, points, s, arrays):
    """A loop re-started at arc length ``s_new`` (a vertex inserted there).

    Parameters
    ----------
    s_new : float
        In ``[0, s[-1])``.
    points : ndarray of shape (M, 2)
        The loop, ``points[-1] == points[0]``.
    s : ndarray of shape (M,)
    arrays : list of ndarray of shape (M, ...)
        Per-vertex values (linear between vertices, interpolated at the new vertex; boolean
        arrays are True there).

    Returns
    -------
    (ndarray of shape (M', 2), list of ndarray)
        The loop from ``s_new`` round to ``s_new`` again, and the arrays along it.
    """
    n = len(points)
    k = int(np.clip(np.searchsorted(s, s_new, side="right") - 1, 0, n - 2))
    on_vertex = abs(s[k] - s_new) <= 1e-12 * max(s[-1], 1.0)
    f = 0.0 if on_vertex or s[k + 1] == s[k] else (s_new - s[k]) / (s[k + 1] - s[k])

    def at(a):
        a = np.asarray(a)
        if a.dtype == bool:
            return np.ones(a.shape[1:], bool)
        return a[k] + f * (a[k + 1] - a[k])

    def rolled(a, first):
        a = np.asarray(a)
        body = a[:-1]  # the seam vertex once
        tail, head = body[k + 1 :], body[: k + 1]
        if on_vertex:
            seq = [body[k:], body[:k]]
            return np.concatenate(seq + [body[k : k + 1]])
        return np.concatenate([first[None], tail, head, first[None]])

    new_pts = rolled(points, at(points))
    return new_pts, [rolled(a, at(a)) for a in arrays]


__all__ = ["CORNER_ANGLE", "Pattern", "ROLES", "check_pattern", "chord_turns", "find_corners",
           "first_corner_end", "pattern_spans", "roll_start", "special_intervals",
           "tile_length"]
