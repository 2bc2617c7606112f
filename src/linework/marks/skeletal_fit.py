"""Fitting a skeletal-mark definition along a run: stretch, guides, repeated tiles.

A definition's picture is kept once per definition (and pair of guides) as flat arrays in
parametric coordinates, ``u`` along (0 to 1) and ``v`` across in reference thicknesses
(:class:`Template`). Fitting it to a run of length ``ℓ`` maps ``u`` to the run's arc length
``s`` by an affine map per part, which is exact for the Béziers:

``stretch``
    ``s = u ℓ``: the whole picture over the whole run, however short or long.
``guides``
    Two guides ``0 <= g0 < g1 <= 1`` cut the picture into a head (``u < g0``), a middle and a
    tail (``u > g1``), the picture's curves split exactly at the guides. The head and tail
    keep their shape: each is ``g L W / T`` long (its share ``g`` of the definition's length
    ``L``, scaled like its width, ``W`` the run's mean width over the reference thickness
    ``T``), and only the middle stretches to fill the rest. A run shorter than head and tail
    together gets no middle, and head and tail scaled down together by the same factor, so
    they meet and never overlap or turn over.
``repeat``
    Tiles ``P`` long (``repeat``, in drawing pixels) with ``gap`` pixels between them, each a
    whole copy of the picture stretched to its tile. ``n = max(1, floor((ℓ + gap) / (P +
    gap)))`` tiles fit. What is left over, ``r = ℓ - n P - (n - 1) gap``, is taken by
    ``remainder``: ``"stretch"`` lengthens the last tile to ``P + r``; ``"space"`` keeps every
    tile ``P`` long and spreads ``r`` evenly over the gaps, so that the first tile starts at
    the run's start and the last ends at its end (one tile alone is centred). A run shorter
    than one tile gets one tile as long as the run.
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass

import numpy as np

from linework.errors import RenderError

FITS = ("stretch", "repeat", "guides")
REMAINDERS = ("stretch", "space")
_CACHE = OrderedDict()
_CACHE_SIZE = 64


@dataclass
class Template:
    """A definition's picture as flat arrays in parametric coordinates.

    Attributes
    ----------
    ctrl : ndarray of shape (K, 4, 2)
        Segments as cubic Béziers in ``(u, v)``.
    is_line : ndarray of shape (K,), bool
    sub : ndarray of shape (K,), int
        Sub-path of each segment (non-decreasing).
    zone : ndarray of shape (K,), int
        0 head, 1 middle, 2 tail (with guides; all 1 otherwise).
    sub_item : ndarray of shape (S,), int
        Picture item of each sub-path.
    sub_closed : ndarray of shape (S,), bool
        Whether a sub-path closes: a filled one always does (a fill closes its outline).
    definition : StrokeDefinition
    guides : (float, float) or None
    extent : (float, float)
        The picture's extent left and right (``StrokeDefinition.extent``).
    item_subs : list of ndarray
        The sub-paths of each picture item.
    """

    ctrl: np.ndarray
    is_line: np.ndarray
    sub: np.ndarray
    zone: np.ndarray
    sub_item: np.ndarray
    sub_closed: np.ndarray
    definition: object
    guides: tuple | None = None
    extent: tuple = (0.5, 0.5)
    item_subs: list = None


def _split_cubic(c, ts):
    """A cubic (4, 2) split at increasing parameters ``ts`` in (0, 1): list of cubics."""
    out = []
    prev = 0.0
    rest = c
    for t in ts:
        f = (t - prev) / (1.0 - prev)  # the parameter on what is left of the curve
        p01 = rest[0] + f * (rest[1] - rest[0])
        p12 = rest[1] + f * (rest[2] - rest[1])
        p23 = rest[2] + f * (rest[3] - rest[2])
        a = p01 + f * (p12 - p01)
        b = p12 + f * (p23 - p12)
        m = a + f * (b - a)
        out.append(np.array([rest[0], p01, a, m]))
        rest = np.array([m, b, p23, rest[3]])
        prev = t
    out.append(rest)
    return out


def _crossings(c, is_line, g):
    """Parameters in (0, 1) where a segment's ``u`` equals ``g``, sorted."""
    x = c[:, 0]
    if is_line:
        d = x[3] - x[0]
        if d == 0:
            return []
        t = (g - x[0]) / d
        return [t] if 1e-12 < t < 1 - 1e-12 else []
    # u(t) - g as a cubic polynomial in t (power basis)
    coef = [-x[0] + 3 * x[1] - 3 * x[2] + x[3], 3 * x[0] - 6 * x[1] + 3 * x[2],
            -3 * x[0] + 3 * x[1], x[0] - g]  # fmt: skip
    roots = np.roots(coef) if any(abs(k) > 0 for k in coef[:3]) else []
    return sorted(float(r.real) for r in roots
                  if abs(r.imag) < 1e-9 and 1e-12 < r.real < 1 - 1e-12)  # fmt: skip


def template(definition, guides=None):
    """The definition's picture as a :class:`Template` (cached per definition and guides).

    Parameters
    ----------
    definition : StrokeDefinition
    guides : (float, float), optional
        Split the picture's segments where ``u`` crosses them.
    """
    key = (id(definition), guides)
    hit = _CACHE.get(key)
    if hit is not None and hit.definition is definition:
        _CACHE.move_to_end(key)
        return hit
    scale = np.array([definition.length, definition.thickness])
    ctrl, lines, sub, sub_item, sub_closed = [], [], [], [], []
    for k, item in enumerate(definition.items):
        filled = bool(item.fill) and not (item.cosmetic and item.stroke)
        for sp in item.subpaths:
            c = np.asarray(sp.ctrl, float) / scale
            lin = np.asarray(sp.is_line, bool)
            if guides is not None:
                cs, ls = [], []
                for seg, ln in zip(c, lin, strict=True):
                    ts = sorted(t for g in guides for t in _crossings(seg, ln, g))
                    pieces = _split_cubic(seg, ts) if ts else [seg]
                    cs.extend(pieces)
                    ls.extend([ln] * len(pieces))
                c, lin = np.array(cs).reshape(-1, 4, 2), np.array(ls, bool)
            ctrl.append(c)
            lines.append(lin)
            sub.append(np.full(len(c), len(sub_item)))
            sub_item.append(k)
            sub_closed.append(bool(sp.closed) or filled)
    if ctrl:
        ctrl, lines, sub = np.concatenate(ctrl), np.concatenate(lines), np.concatenate(sub)
    else:
        ctrl, lines, sub = np.zeros((0, 4, 2)), np.zeros(0, bool), np.zeros(0, np.int64)
    zone = np.ones(len(ctrl), np.int64)
    if guides is not None and len(ctrl):
        x = ctrl[..., 0]
        mid = 0.125 * (x[:, 0] + x[:, 3]) + 0.375 * (x[:, 1] + x[:, 2])  # u at t = 1/2
        zone = np.where(mid < guides[0], 0, np.where(mid > guides[1], 2, 1))
    sub_item = np.array(sub_item, np.int64)
    out = Template(ctrl, lines, sub.astype(np.int64), zone, sub_item,
                   np.array(sub_closed, bool), definition, guides, definition.extent(),
                   [np.flatnonzero(sub_item == k) for k in range(len(definition.items))])
    _CACHE[key] = out
    if len(_CACHE) > _CACHE_SIZE:
        _CACHE.popitem(last=False)
    return out


def tiles(length, tile, gap=0.0, remainder="stretch"):
    """Where the tiles of ``fit="repeat"`` go along a run (see the module docstring).

    Parameters
    ----------
    length : float
        The run's length.
    tile, gap : float
        Tile length (positive) and gap between tiles (not negative).
    remainder : {"stretch", "space"}

    Returns
    -------
    starts, sizes : ndarray of shape (n,)
        Arc length where each tile starts, and its length.
    """
    if length <= tile:
        return np.zeros(1), np.array([float(length)])
    n = max(1, int(np.floor((length + gap) / (tile + gap) * (1 + 1e-12))))
    sizes = np.full(n, float(tile))
    if remainder == "space":
        if n == 1:
            return np.array([0.5 * (length - tile)]), sizes
        return np.arange(n) * ((length - tile) / (n - 1)), sizes
    starts = np.arange(n) * float(tile + gap)
    sizes[-1] = length - starts[-1]
    return starts, sizes


def guide_lengths(definition, guides, length, width):
    """Head and tail lengths of ``fit="guides"`` along a run (see the module docstring).

    Parameters
    ----------
    definition : StrokeDefinition
    guides : (float, float)
    length : float
        The run's length.
    width : float
        Its mean width.

    Returns
    -------
    (float, float)
    """
    g0, g1 = guides
    per_u = definition.length * width / definition.thickness
    head, tail = g0 * per_u, (1.0 - g1) * per_u
    if head + tail > length:
        f = length / (head + tail)
        head, tail = head * f, tail * f
    return head, tail


def place(tpl, fit, length, width, repeat=None, gap=0.0, remainder="stretch"):
    """The template's segments fitted along one run, ``u`` replaced by arc length.

    Parameters
    ----------
    tpl : Template
    fit : {"stretch", "repeat", "guides"}
    length : float
        The run's length.
    width : float
        The run's mean width (for the guides' head and tail).
    repeat, gap, remainder
        The tiles of ``fit="repeat"``.

    Returns
    -------
    ctrl : ndarray of shape (K', 4, 2)
        In ``(s, v)``.
    is_line : ndarray of shape (K',), bool
    sub : ndarray of shape (K',), int
        Sub-paths numbered from 0 for this run (tile after tile).
    copies : int
        How many times the template's sub-paths repeat (tiles).
    """
    ctrl = tpl.ctrl.copy()
    if fit == "repeat":
        starts, sizes = tiles(length, repeat, gap, remainder)
        n = len(starts)
        ctrl = np.tile(ctrl, (n, 1, 1))
        k = len(tpl.ctrl)
        ctrl[..., 0] = np.repeat(starts, k)[:, None] + ctrl[..., 0] * np.repeat(sizes, k)[:, None]
        nsub = len(tpl.sub_item)
        sub = (np.arange(n)[:, None] * nsub + tpl.sub[None, :]).reshape(-1)
        return ctrl, np.tile(tpl.is_line, n), sub, n
    if fit == "guides":
        g0, g1 = tpl.guides
        head, tail = guide_lengths(tpl.definition, tpl.guides, length, width)
        middle = length - head - tail
        x = ctrl[..., 0]
        zone = tpl.zone[:, None]
        with np.errstate(divide="ignore", invalid="ignore"):
            s_head = np.where(g0 > 0, x / g0 * head, 0.0)
            s_mid = head + np.where(g1 > g0, (x - g0) / (g1 - g0), 0.0) * middle
            s_tail = length - tail + np.where(g1 < 1, (x - g1) / (1.0 - g1), 0.0) * tail
        ctrl[..., 0] = np.where(zone == 0, s_head, np.where(zone == 2, s_tail, s_mid))
        return ctrl, tpl.is_line, tpl.sub, 1
    ctrl[..., 0] *= length
    return ctrl, tpl.is_line, tpl.sub, 1


def check_fit(mark, definition, where):
    """The fit settings of a mark, checked: ``(fit, repeat, gap, remainder, guides)``.

    Raises
    ------
    RenderError
        An unknown fit or remainder, a repeat length that is not positive, a negative gap,
        or guides that are not ``0 <= g0 < g1 <= 1``.
    """
    fit = mark.get("fit", "stretch")
    if fit not in FITS:
        raise RenderError(f"{where}: unknown skeletal fit {fit!r} (expected {', '.join(FITS)})")
    repeat, gap, remainder, guides = None, 0.0, "stretch", None
    if fit == "repeat":
        repeat = _number(mark.get("repeat", definition.length), "repeat length", where)
        if not repeat > 0:
            raise RenderError(f"{where}: repeat length must be positive, got {repeat!r}")
        gap = _number(mark.get("gap", 0.0), "gap", where)
        if gap < 0:
            raise RenderError(f"{where}: gap must not be negative, got {gap!r}")
        remainder = mark.get("remainder", "stretch")
        if remainder not in REMAINDERS:
            raise RenderError(f"{where}: unknown remainder {remainder!r} "
                              f"(expected {', '.join(REMAINDERS)})")  # fmt: skip
    if fit == "guides":
        guides = mark.get("guides", definition.meta.get("guides"))
        if guides is None:
            raise RenderError(f"{where}: fit 'guides' needs guides (on the shader, or in the "
                              f"definition {definition.name!r})")  # fmt: skip
        guides = check_guides(guides, where)
    return fit, repeat, gap, remainder, guides


def check_guides(guides, where):
    """``(g0, g1)`` as floats with ``0 <= g0 < g1 <= 1``, or a :class:`RenderError`."""
    try:
        g0, g1 = (float(g) for g in guides)
    except (TypeError, ValueError):
        raise RenderError(f"{where}: guides must be two numbers, got {guides!r}") from None
    if not (0.0 <= g0 < g1 <= 1.0):
        raise RenderError(f"{where}: guides must satisfy 0 <= g0 < g1 <= 1, got {guides!r}")
    return g0, g1


def _number(value, name, where):
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise RenderError(f"{where}: {name} must be a number, got {value!r}") from None
    if not np.isfinite(x):
        raise RenderError(f"{where}: {name} must be finite, got {value!r}")
    return x


__all__ = ["FITS", "REMAINDERS", "Template", "check_fit", "check_guides", "guide_lengths",
           "place", "template", "tiles"]  # fmt: skip
