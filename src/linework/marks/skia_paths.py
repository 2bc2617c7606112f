"""Many polygons to many skia Paths at once.

Building a ``skia.Path`` point by point from Python costs microseconds a point; a drawing of
10,000 strokes has a million outline points. skia reads a path from its in-memory format
(``Path.readFromMemory``) at C speed, so every path of a drawing is written with numpy into one
buffer in that format, back to back, and each Path reads its slice of it (a memoryview: no
copy).

The format (skia's, version 5, as ``Path.serialize`` writes it): a header of four int32
(version | fill type, point count, conic count, verb count), the float32 points, the uint8
verbs and zero padding to a multiple of four bytes. It is skia's private format: it is checked
once against skia's own output (:func:`serialised_paths_work`), and if another skia writes it
differently the paths are built the slow way, point by point.
"""

from __future__ import annotations

import numpy as np

_MOVE, _LINE, _CLOSE = 0, 1, 5
_HEADER_BYTES = 16
_SERIALISED_OK = []


def serialised_paths_work():
    """Whether this skia reads paths written in the format above (checked once, cached)."""
    if not _SERIALISED_OK:
        import skia

        ref = skia.Path()
        ref.moveTo(1, 2)
        ref.lineTo(3, 4)
        ref.lineTo(5, 7)
        ref.close()
        tri = np.array([[1, 2], [3, 4], [5, 7]], np.float32)
        buffer, starts = _serialise(tri, np.array([3]), np.array([0, 1]))
        _SERIALISED_OK.append(bytes(ref.serialize()) == buffer[starts[0] : starts[1]].tobytes())
    return _SERIALISED_OK[0]


def paths_from_polygons(points, sizes, groups):
    """One skia Path (filled non-zero) per group of closed polygons.

    Parameters
    ----------
    points : ndarray of shape (M, 2)
        The polygons' points, one polygon after the other, in skia's coordinates.
    sizes : ndarray of shape (P,), int
        Points per polygon (``sum(sizes) == M``); a polygon of fewer than 3 points is left out.
    groups : ndarray of shape (G + 1,), int
        Path ``g`` is made of polygons ``groups[g]:groups[g + 1]``.

    Returns
    -------
    list of skia.Path or None
        One per group; None where a group has no polygon of 3 points or more.
    """
    pts = np.asarray(points, np.float32).reshape(-1, 2)
    sizes = np.asarray(sizes, np.int64)
    groups = np.asarray(groups, np.int64)
    keep = sizes >= 3
    if not keep.all():  # drop the short polygons' points, so that the rest stay contiguous
        pts = pts[np.repeat(keep, sizes)]
        groups = np.r_[0, np.cumsum(keep)][groups]
        sizes = sizes[keep]
    if serialised_paths_work():
        return _read_paths(pts, sizes, groups)
    return [_slow_path(pts, sizes, groups, g) for g in range(len(groups) - 1)]


def _serialise(pts, sizes, groups):
    """Every group's path in skia's format in one uint8 buffer.

    Returns
    -------
    buffer : ndarray of shape (B,), uint8
    starts : ndarray of shape (G + 1,), int
        Path ``g`` is ``buffer[starts[g]:starts[g + 1]]``.
    """
    poly_start = np.r_[0, np.cumsum(sizes)]
    npts = poly_start[groups[1:]] - poly_start[groups[:-1]]  # points per path
    nverbs = npts + (groups[1:] - groups[:-1])  # a move, lines, and a close per polygon
    length = _HEADER_BYTES + 8 * npts + nverbs + (-nverbs) % 4
    starts = np.r_[0, np.cumsum(length)]
    buffer = np.zeros(int(starts[-1]), np.uint8)
    words = buffer.view(np.int32)
    head = starts[:-1] // 4
    words[head] = 5  # version 5, winding fill
    words[head + 1] = npts
    words[head + 3] = nverbs
    # each path's points and verbs are contiguous in the input and in the buffer: one shift
    # per path moves them
    floats = buffer.view(np.float32)
    pt_shift = np.repeat(head + 4 - 2 * poly_start[groups[:-1]], npts)
    at = pt_shift + 2 * np.arange(len(pts))
    floats[at] = pts[:, 0]
    floats[at + 1] = pts[:, 1]
    verbs = np.full(int(nverbs.sum()), _LINE, np.uint8)
    verb_start = np.r_[0, np.cumsum(sizes + 1)]
    verbs[verb_start[:-1]] = _MOVE
    verbs[verb_start[1:] - 1] = _CLOSE
    first_verb = verb_start[groups[:-1]]
    v_shift = np.repeat(starts[:-1] + _HEADER_BYTES + 8 * npts - first_verb, nverbs)
    buffer[v_shift + np.arange(len(verbs))] = verbs
    return buffer, starts


# up to this many paths are written one by one (a few numpy calls each), more all together
_FEW = 4


def _serialise_few(pts, sizes, groups):
    """:func:`_serialise` for a few paths: the same bytes, each path's written on its own.

    (The one-buffer form costs some twenty numpy calls whatever the size; the causal density
    draws the strokes of a drawing in progress one or two at a time.)
    """
    poly_start = np.zeros(len(sizes) + 1, np.int64)
    np.cumsum(sizes, out=poly_start[1:])
    parts, starts = [], [0]
    at = poly_start.tolist()
    for g0, g1 in zip(groups[:-1].tolist(), groups[1:].tolist(), strict=True):
        npts = at[g1] - at[g0]
        verbs = b"".join(b"\x00" + b"\x01" * (n - 1) + b"\x05" for n in sizes[g0:g1].tolist())
        pad = b"\x00" * (-len(verbs) % 4)
        head = np.array([5, npts, 0, len(verbs)], np.int32).tobytes()  # version 5, winding
        parts.append(head + pts[at[g0] : at[g1]].tobytes() + verbs + pad)
        starts.append(starts[-1] + len(parts[-1]))
    return np.frombuffer(b"".join(parts), np.uint8), np.array(starts, np.int64)


def _read_paths(pts, sizes, groups):
    import skia

    few = len(groups) <= _FEW + 1
    buffer, starts = (_serialise_few if few else _serialise)(pts, sizes, groups)
    view = memoryview(buffer)
    nonempty = (groups[1:] > groups[:-1]).tolist()
    paths = []
    for lo, hi, ok in zip(starts[:-1].tolist(), starts[1:].tolist(), nonempty, strict=True):
        if not ok:
            paths.append(None)
            continue
        path = skia.Path()
        if not path.readFromMemory(view[lo:hi]):  # pragma: no cover - checked at first use
            raise RuntimeError("skia did not read a serialised path")
        paths.append(path)
    return paths


def _slow_path(pts, sizes, groups, g):
    """Group ``g``'s path built point by point (when the serialised format does not match)."""
    import skia

    lo, hi = int(groups[g]), int(groups[g + 1])
    if hi == lo:
        return None
    path = skia.Path()
    start = int(sizes[:lo].sum())
    for n in sizes[lo:hi].tolist():
        path.addPoly([skia.Point(x, y) for x, y in pts[start : start + n].tolist()], True)
        start += n
    return path
