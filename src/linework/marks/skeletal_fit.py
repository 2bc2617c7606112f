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
    than one tile gets one tile as long as the run. Pattern tiles (corners, start, end:
    ``skeletal_pattern.py``) take their own spans and the side tiles fill the rest.

Every tile is a whole application of its definition (:class:`Tile`): an anchored definition
is laid out for the tile's aspect factor (``skeletal/anchoring.py``) before it is flattened
into a :class:`Template`, whose sub-stroke paths come along for ``skeletal_substrokes.py``; a
``mode="flattened"`` definition has its sub-strokes applied first (``compose.flatten``).
:func:`placement` puts all of a run's tiles into one batch of segments, the tiles of one
template in one array operation.
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass, field

import numpy as np

from linework.errors import RenderError

FITS = ("stretch", "repeat", "guides")
REMAINDERS = ("stretch", "space")
_CACHE = OrderedDict()
_CACHE_SIZE = 64
FLATTEN_SHARE = 2.5e-4  # of the thickness: flattened sub-strokes, in definition units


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
        The piece of ``knots`` each segment lies in: with guides 0 head, 1 middle, 2 tail;
        0 otherwise.
    sub_item : ndarray of shape (S,), int
        Picture item of each sub-path.
    sub_closed : ndarray of shape (S,), bool
        Whether a sub-path closes: a filled one always does (a fill closes its outline).
    definition : StrokeDefinition
    guides : (float, float) or None
    extent : (float, float)
        The picture's extent left and right, sub-strokes included, in thicknesses.
    item_subs : list of ndarray
        The sub-paths of each picture item.
    main : StrokeDefinition
        What is drawn: ``definition``, or its flattened copy (``mode="flattened"``); its
        ``items`` are the items above, its ``substrokes`` those of ``shapes``.
    shapes : list of SubStrokeShape
        The sub-strokes' paths laid out, in ``(u, v)`` (widths in definition units).
    knots : tuple of float
        ``u`` where the fit's affine pieces meet: ``(0, g0, g1, 1)`` with guides, else
        ``(0, 1)``.
    aspect : float or None
        The aspect factor the picture was laid out for (anchoring), None if not anchored.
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
    main: object = None
    shapes: list = field(default_factory=list)
    knots: tuple = (0.0, 1.0)
    aspect: float | None = None


@dataclass
class Tile:
    """One application of a template along a run: ``u = knots[z]`` lands at ``s[z]``.

    Attributes
    ----------
    tpl : Template
    s : ndarray of shape (len(tpl.knots),) or (n, len(tpl.knots))
        Arc length along the run where each of the template's knots lands (non-decreasing);
        2-d for ``n`` tiles of one template at once (:meth:`rows` gives them one by one).
    role : str
        ``"side"`` (the mark's own definition) or a pattern tile's role (``"outer_corner"``,
        ``"inner_corner"``, ``"start"``, ``"end"``).
    """

    tpl: Template
    s: np.ndarray
    role: str = "side"

    def rows(self):
        """The tiles one by one (a 1-d ``s`` each)."""
        if np.ndim(self.s) == 1:
            return [self]
        return [Tile(self.tpl, row, self.role) for row in self.s]

    def to_s(self, u, zone):
        """Arc length of template parameters ``u`` in pieces ``zone`` (arrays alike; one
        tile: a 1-d ``s``)."""
        k = np.asarray(self.tpl.knots, float)
        z = np.asarray(zone, np.int64)
        du = k[z + 1] - k[z]
        with np.errstate(divide="ignore", invalid="ignore"):
            slope = np.where(du > 0, (self.s[z + 1] - self.s[z]) / du, 0.0)
        return self.s[z] + (u - k[z]) * slope


@dataclass
class Placement:
    """The tiles of one run as one batch of picture segments in ``(s, v)``.

    Attributes
    ----------
    ctrl : ndarray of shape (K, 4, 2)
    is_line : ndarray of shape (K,), bool
    sub : ndarray of shape (K,), int
        Sub-paths numbered from 0 for this run, tile after tile.
    sub_closed : ndarray of shape (S,), bool
    given : list of Tile
        The tiles as given (some may hold many rows).
    groups : list of (Template, list of ndarray)
        Each template used (in order of first use) and, per picture item of it, the run's
        sub-paths of that item over all the tiles that use it, tile after tile: one fill per
        item and template.
    """

    ctrl: np.ndarray
    is_line: np.ndarray
    sub: np.ndarray
    sub_closed: np.ndarray
    given: list
    groups: list

    @property
    def tiles(self):
        """Every tile on its own (1-d ``s``), template by template in the order of
        ``groups``, each template's in the order of its sub-paths."""
        got = self.__dict__.get("_tiles")
        if got is None:
            by_tpl = {}
            for t in self.given:
                by_tpl.setdefault(id(t.tpl), []).extend(t.rows())
            got = self.__dict__["_tiles"] = [t for ts in by_tpl.values() for t in ts]
        return got

    @property
    def extent(self):
        """The largest extent left and right over the tiles' templates."""
        if not self.given:
            return (0.5, 0.5)
        e = np.array([t.tpl.extent for t in self.given])
        return (float(e[:, 0].max()), float(e[:, 1].max()))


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


def _split_at_guides(c, lin, guides):
    """Segments ``c`` (K, 4, 2) in ``(u, v)`` split exactly where ``u`` crosses the guides."""
    cs, ls = [], []
    for seg, ln in zip(c, lin, strict=True):
        ts = sorted(t for g in guides for t in _crossings(seg, ln, g))
        pieces = _split_cubic(seg, ts) if ts else [seg]
        cs.extend(pieces)
        ls.extend([ln] * len(pieces))
    return np.array(cs).reshape(-1, 4, 2), np.array(ls, bool)


def _zones(ctrl, knots):
    """The piece of ``knots`` holding each segment's midpoint (``u`` at t = 1/2)."""
    if len(knots) == 2 or len(ctrl) == 0:
        return np.zeros(len(ctrl), np.int64)
    x = ctrl[..., 0]
    mid = 0.125 * (x[:, 0] + x[:, 3]) + 0.375 * (x[:, 1] + x[:, 2])
    return np.where(mid < knots[1], 0, np.where(mid > knots[2], 2, 1)).astype(np.int64)


_DRAWN = {}


def drawn_form(definition):
    """What a mark draws of ``definition``: itself, or for ``mode="flattened"`` its
    sub-strokes applied first (``compose.flatten``, within ``FLATTEN_SHARE`` of its
    thickness), and how many leading items the anchoring instances describe (None: all).

    Raises
    ------
    DocumentError
        A sub-stroke naming a definition the library does not hold, a recursive stroke.
    """
    if definition.mode != "flattened" or not definition.substrokes:
        return definition, None
    got = _DRAWN.get(id(definition))
    if got is None or got[0] is not definition:
        from linework.skeletal.compose import flatten

        main, covered = flatten(definition, None, FLATTEN_SHARE * definition.thickness)
        got = _DRAWN[id(definition)] = (definition, main, covered)
        if len(_DRAWN) > _CACHE_SIZE:
            _DRAWN.clear()
            _DRAWN[id(definition)] = got
    return got[1], got[2]


def template(definition, guides=None, aspect=None):
    """The definition's picture as a :class:`Template` (cached per definition, guides and, for
    an anchored one, aspect factor).

    Parameters
    ----------
    definition : StrokeDefinition
    guides : (float, float), optional
        Split the picture's segments (and sub-stroke paths) where ``u`` crosses them.
    aspect : float, optional
        The aspect factor of the application (``skeletal/anchoring.py``): an anchored
        definition is laid out for it, as a document would lay it out for its path. Ignored
        by definitions without anchoring; an anchored one without it keeps its own shape.

    Raises
    ------
    DocumentError
        Anchoring that does not fit the picture, sub-strokes that cannot be flattened.
    """
    from linework.skeletal.anchoring import SubStrokeShape, layout
    from linework.skeletal.compose import _extent

    main, covered = drawn_form(definition)
    r = float(aspect) if (main.anchoring and aspect is not None) else None
    key = (id(definition), guides, r)
    hit = _CACHE.get(key)
    if hit is not None and hit.definition is definition:
        _CACHE.move_to_end(key)
        return hit
    shapes = [SubStrokeShape(sb.ctrl, sb.is_line, sb.closed, sb.width, sb.shear)
              for sb in main.substrokes]
    if r is not None:
        lay = layout(main.anchoring, [it.subpaths for it in main.items], shapes, r,
                     main.item_ids(), main.substroke_ids(), covered_items=covered,
                     where=f"definition {main.name!r}: anchoring")
        item_paths, shapes = lay.items, lay.substrokes
        scale = np.array([r * main.length, main.thickness])
    else:
        item_paths = [[(sp.ctrl, sp.is_line, sp.closed) for sp in it.subpaths]
                      for it in main.items]
        scale = np.array([main.length, main.thickness])
    knots = (0.0, guides[0], guides[1], 1.0) if guides is not None else (0.0, 1.0)
    ctrl, lines, sub, sub_item, sub_closed, uv_paths = [], [], [], [], [], []
    for k, (item, paths) in enumerate(zip(main.items, item_paths, strict=True)):
        filled = bool(item.fill) and not (item.cosmetic and item.stroke)
        laid = []
        for c_def, lin_def, closed in paths:
            c = np.asarray(c_def, float) / scale
            lin = np.asarray(lin_def, bool)
            laid.append((c, lin, closed))
            if guides is not None:
                c, lin = _split_at_guides(c, lin, guides)
            ctrl.append(c)
            lines.append(lin)
            sub.append(np.full(len(c), len(sub_item)))
            sub_item.append(k)
            sub_closed.append(bool(closed) or filled)
        uv_paths.append(laid)
    if ctrl:
        ctrl, lines, sub = np.concatenate(ctrl), np.concatenate(lines), np.concatenate(sub)
    else:
        ctrl, lines, sub = np.zeros((0, 4, 2)), np.zeros(0, bool), np.zeros(0, np.int64)
    shapes_uv = []
    for sh in shapes:
        c, lin = np.asarray(sh.ctrl, float) / scale, np.asarray(sh.is_line, bool)
        if guides is not None:
            c, lin = _split_at_guides(c, lin, guides)
        shapes_uv.append(SubStrokeShape(c, lin, sh.closed, sh.width, sh.shear))
    sub_item = np.array(sub_item, np.int64)
    out = Template(ctrl, lines, sub.astype(np.int64), _zones(ctrl, knots), sub_item,
                   np.array(sub_closed, bool), definition, guides,
                   _extent(uv_paths, shapes, main.thickness),
                   [np.flatnonzero(sub_item == k) for k in range(len(main.items))], main,
                   shapes_uv, knots, r)  # fmt: skip
    _CACHE[key] = out
    if len(_CACHE) > _CACHE_SIZE:
        _CACHE.popitem(last=False)
    return out


def shape_zones(tpl, shape):
    """The piece of ``tpl.knots`` each segment of a laid-out sub-stroke path lies in."""
    return _zones(shape.ctrl, tpl.knots)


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


def aspect_factor(definition, span, width):
    """The aspect factor ``(span / W) / (L / T)`` of an application ``span`` long, ``width``
    wide on average (``skeletal/anchoring.py``)."""
    return (span / width) / (definition.length / definition.thickness)


def span_tile(definition, s0, s1, width, role="side"):
    """A :class:`Tile` of the whole definition stretched over ``[s0, s1]`` of a run, laid
    out for that span's aspect factor at mean ``width``."""
    aspect = aspect_factor(definition, s1 - s0, width) if s1 > s0 and width > 0 else None
    return Tile(template(definition, aspect=aspect), np.array([s0, s1], float), role)


def guide_tile(definition, guides, length, width):
    """The :class:`Tile` of ``fit="guides"`` over a run ``length`` long (mean ``width``)."""
    head, tail = guide_lengths(definition, guides, length, width)
    return Tile(template(definition, guides), np.array([0.0, head, length - tail, length]))


def _repeat(a, n):
    """``np.tile(a, n)`` of a 1-d array, without its Python overhead; ``a`` itself for 1."""
    return a if n == 1 else np.broadcast_to(a, (n, len(a))).reshape(-1)


def placement(tiles):
    """The tiles' segments fitted along their run, ``u`` replaced by arc length.

    Tiles of one template are placed together (vectorised over them); templates follow
    each other in the order of their first tile.

    Parameters
    ----------
    tiles : list of Tile

    Returns
    -------
    Placement
    """
    if len(tiles) == 1 and np.size(tiles[0].s) == 2:
        # one tile, one piece (stretch): the common case, in a few array operations
        t = tiles[0]
        tpl = t.tpl
        s0, s1 = np.ravel(t.s).tolist()
        c = tpl.ctrl.copy()
        c[..., 0] = s0 + c[..., 0] * (s1 - s0)
        return Placement(c, tpl.is_line, tpl.sub, tpl.sub_closed, [t],
                         [(tpl, tpl.item_subs)])  # fmt: skip
    by_tpl = {}
    for i, t in enumerate(tiles):
        by_tpl.setdefault(id(t.tpl), []).append(i)
    ctrls, lines, subs, closed, groups = [], [], [], [], []
    base = 0
    for ids in by_tpl.values():
        tpl = tiles[ids[0]].tpl
        s_at = (np.atleast_2d(tiles[ids[0]].s) if len(ids) == 1
                else np.concatenate([np.atleast_2d(tiles[i].s) for i in ids]))  # (n, Z + 1)
        n, nsub = len(s_at), len(tpl.sub_closed)
        c = np.empty((n, *tpl.ctrl.shape))
        c[...] = tpl.ctrl
        if len(tpl.knots) == 2:  # one piece: u in [0, 1] onto each tile's [s0, s1]
            c[..., 0] = s_at[:, :1, None] + tpl.ctrl[None, :, :, 0] * (s_at[:, 1:] - s_at[:, :1])[
                :, :, None]  # fmt: skip
        else:
            knots = np.asarray(tpl.knots, float)
            z = tpl.zone
            du = knots[z + 1] - knots[z]
            safe = np.where(du > 0, du, 1.0)
            slope = np.where(du > 0, (s_at[:, z + 1] - s_at[:, z]) / safe, 0.0)  # (n, K)
            c[..., 0] = s_at[:, z][:, :, None] + (tpl.ctrl[None, :, :, 0]
                                                  - knots[z][None, :, None]) * slope[:, :, None]
        first = base + np.arange(n) * nsub
        ctrls.append(c.reshape(-1, 4, 2))
        lines.append(_repeat(tpl.is_line, n))
        subs.append((first[:, None] + tpl.sub[None, :]).reshape(-1))
        closed.append(_repeat(tpl.sub_closed, n))
        groups.append((tpl, [(first[:, None] + mine[None, :]).reshape(-1)
                             for mine in tpl.item_subs]))
        base += n * nsub
    if not ctrls:
        return Placement(np.zeros((0, 4, 2)), np.zeros(0, bool), np.zeros(0, np.int64),
                         np.zeros(0, bool), [], [])  # fmt: skip
    if len(ctrls) == 1:
        return Placement(ctrls[0], lines[0], subs[0], closed[0], list(tiles), groups)
    return Placement(np.concatenate(ctrls), np.concatenate(lines), np.concatenate(subs),
                     np.concatenate(closed), list(tiles), groups)  # fmt: skip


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


__all__ = ["FITS", "REMAINDERS", "Placement", "Template", "Tile", "aspect_factor", "check_fit",
           "check_guides", "drawn_form", "guide_lengths", "guide_tile", "placement",
           "shape_zones", "span_tile", "template", "tiles"]  # fmt: skip
