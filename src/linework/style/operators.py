"""The operators of §3.1 (select, chain, split, sort, create) over the current context.

``Operators`` exposes them with Blender's names and signatures as static methods; each works
on the context of the style module that runs (see :mod:`linework.style.context`).
"""

from __future__ import annotations

import bisect
import functools

import numpy as np

from linework.errors import StyleError
from linework.style.context import current_context
from linework.style.curve import Chain, Stroke, _PointSequence, _sample
from linework.style.elements import Id, ViewEdge
from linework.style.forms import batch_form

# recursive_split keeps pieces deeper than this as they are
MAX_SPLIT_DEPTH = 64


class DeleteStroke(Exception):  # noqa: N818 - a signal, not an error
    """Raised by a shader to drop the stroke it shades."""


def _name(obj):
    return getattr(obj, "name", None) or type(obj).__name__


def _call_predicate(pred, *args):
    result = pred(*args)
    if result is None:
        raise StyleError(f"{_name(pred)} returned None instead of True or False")
    return bool(result)


def select(pred):
    """Keep the elements of the active set that satisfy a unary 1D predicate."""
    ctx = current_context()
    with ctx.running(f"Operators.select({_name(pred)})"):
        fast = batch_form(pred, "_evaluate_viewedges", "__call__")
        if fast is None:
            fast = getattr(pred, "_select_viewedges", None)
        if ctx.active_kind == "viewedges" and fast is not None:
            idx = ctx.active_edge_indices()
            keep = np.asarray(fast(ctx, idx), bool).reshape(len(idx))
            ctx.set_active_edges(idx[keep])
        elif (keep := _chains_where(pred, ctx)) is not None:
            ctx.active = [e for e, k in zip(ctx.active, keep.tolist(), strict=True) if k]
        else:
            ctx.active = [e for e in ctx.active if _call_predicate(pred, e)]
        if ctx.active_kind == "viewedges":
            ctx.selected[:] = False
            ctx.selected[ctx.active_edge_indices()] = True


def _chains_where(pred, ctx):
    """Whether a built-in 1D predicate holds for each chain of the active set, all at once
    (bool array), or None: not chains, or a predicate without that form."""
    from linework.style.pieces import chain_pieces, predicate_1d_form

    if ctx.active_kind != "chains" or not ctx.active:
        return None
    holds = predicate_1d_form(pred)
    pieces = chain_pieces(ctx.active) if holds is not None else None
    return None if pieces is None else np.asarray(holds(pieces), bool)


def _chain_one(ctx, it, start, pred, forward_only):
    """One chain from ``start``: forwards, then (bidirectional) backwards."""
    chain = Chain(Id(start.id))
    steps = 0
    limit = ctx.max_chain_steps

    def walk(forward, push):
        nonlocal steps
        it._context = ctx
        it.begin = start
        it.current_edge = start
        it.orientation = True
        if forward:  # as in Blender: init once per chain; the forward walk holds the start edge
            it.init()
            push(start, True)
            ctx.visit(start._i)
        while True:
            # the backward walk decrements from the start edge, keeping the chain's orientation
            it.increment() if forward else it.decrement()
            edge = it.current_edge
            if edge is None or _call_predicate(pred, edge):
                return
            push(edge, it.orientation)
            ctx.visit(edge._i)
            steps += 1
            if steps > limit:
                raise _chain_too_long(it, limit)

    walk(True, chain.push_viewedge_back)
    if not forward_only:
        walk(False, chain.push_viewedge_front)
    return chain


def _chain(it, pred, forward_only, modifier=None):
    ctx = current_context()
    with ctx.running(
        f"Operators.{'chain' if forward_only else 'bidirectional_chain'}({_name(it)})"
    ):
        if ctx.active_kind != "viewedges":
            raise StyleError("chaining needs ViewEdges: chain once, before splitting or sorting")
        chains = _fast_chains(ctx, it, pred, forward_only) if modifier is None else None
        if chains is None:
            chains = []
            for edge in list(ctx.active):
                if ctx.visited(edge._i):
                    continue
                chain = _chain_one(ctx, it, edge, pred, forward_only)
                if modifier is not None:
                    modifier(chain)
                chains.append(chain)
        ctx.next_time_stamp()
        ctx.chains = chains
        ctx.active = list(chains)
        ctx.active_kind = "chains"


class _NeverTrue:
    name = "NotUP1D(TrueUP1D)"

    def __call__(self, inter):
        return False

    def _evaluate_viewedges(self, ctx, idx):
        return np.zeros(len(idx), bool)


def _fast_chains(ctx, it, pred, forward_only):
    """Chains by a built-in rule over arrays, or None when none applies.

    It applies to an unmodified built-in ChainSilhouetteIterator, ChainPredicateIterator
    with a unary predicate that has a vectorised form and ``TrueBP1D`` or ``SameShapeIdBP1D``
    (a subclass that overrides ``traverse`` or ``init`` gets the general path), or sketchy
    iterator (:mod:`linework.style.fastsketchy`), with a stopping predicate that has a
    vectorised form.
    """
    from linework.freestyle.predicates import SameShapeIdBP1D, TrueBP1D
    from linework.style import fastchain
    from linework.style.elements import _shape_id
    from linework.style.fastsketchy import chain_sketchy, sketchy_rule

    sketchy = sketchy_rule(it)
    rule = getattr(type(it), "_fast_rule", None)
    if sketchy is None and (
        rule is None or type(it).traverse is not rule[1] or type(it).init is not rule[2]
    ):
        return None
    fast_pred = batch_form(pred, "_evaluate_viewedges", "__call__")
    if fast_pred is None:
        return None
    vm = ctx.viewmap
    n = vm.n_viewedges
    if sketchy is not None:
        stop = np.asarray(fast_pred(ctx, np.arange(n)), bool)
        return chain_sketchy(ctx, it, sketchy, stop, not forward_only, ctx.max_chain_steps,
                             _name(it))  # fmt: skip
    selected = ctx.selected if it._restrict_to_selection else np.ones(n, bool)
    if rule[0] == "predicate":
        unary = batch_form(it._upred, "_evaluate_viewedges", "__call__")
        if unary is None or type(it._bpred) not in (TrueBP1D, SameShapeIdBP1D):
            return None
        group = None
        if type(it._bpred) is SameShapeIdBP1D:  # a ViewEdge's shapes: its own
            ids = [_shape_id(vm, s) for s in range(len(vm.scene.objects))]
            group = np.array([ids[s] if 0 <= s < len(ids) else s
                              for s in vm.ve_shape.tolist()], np.int64)  # fmt: skip
        candidate = selected & np.asarray(unary(ctx, np.arange(n)), bool).reshape(n)
    stop = np.asarray(fast_pred(ctx, np.arange(n)), bool)
    starts = ctx.active_edge_indices().tolist()
    if rule[0] == "silhouette":
        lists = fastchain.chain_silhouettes(
            vm, starts, selected, stop, vm.ve_time_stamp, ctx.time_stamp,
            bidirectional=not forward_only, restrict_to_unvisited=it._restrict_to_unvisited,
        )  # fmt: skip
    else:
        try:
            lists = fastchain.chain_by_predicate(
                vm, starts, candidate, stop, vm.ve_time_stamp, ctx.time_stamp,
                not forward_only, it._restrict_to_unvisited, ctx.max_chain_steps, group,
            )  # fmt: skip
        except fastchain.ChainTooLong:
            raise _chain_too_long(it, ctx.max_chain_steps) from None
    return Chain._many_from_edges(vm, lists)


def _chain_too_long(it, limit):
    return StyleError(
        f"chaining iterator {_name(it)} did not stop after {limit} steps "
        "(does it revisit edges forever?)"
    )


def chain(it, pred=None, modifier=None):
    """Chain forwards only, stopping where the unary 1D predicate ``pred`` holds."""
    _chain(it, pred if pred is not None else _NeverTrue(), True, modifier)


def bidirectional_chain(it, pred=None):
    """Chain in both directions from each selected edge (``pred`` stops it)."""
    _chain(it, pred if pred is not None else _NeverTrue(), False)


# --- splitting -----------------------------------------------------------------------------


def _points_of(chain, sampling):
    seq = chain._sequence()
    if sampling > 0 and len(seq) >= 2:
        a, b, t = _sample(chain._vm, seq.a, seq.b, seq.t, seq.abscissa, sampling)
        seq = _PointSequence(chain._vm, a, b, t)
    return seq


def _sub_chain(chain, seq, lo, hi):
    """The chain made of points lo..hi (inclusive) of ``seq``."""
    out = Chain._bare(chain._vm, Id(chain.id))
    out._nature = chain._nature
    out._edges = list(chain._edges)
    out._a = seq.a[lo : hi + 1].tolist()
    out._b = seq.b[lo : hi + 1].tolist()
    out._t = seq.t[lo : hi + 1].tolist()
    return out


def sequential_split(*args):
    """Split chains where a 0D predicate holds.

    Forms: ``sequential_split(pred, sampling=0.0)`` cuts at every point where ``pred``
    holds; ``sequential_split(starting_pred, stopping_pred, sampling=0.0)`` starts a piece
    where ``starting_pred`` holds and ends it where ``stopping_pred`` holds, both traversed in
    parallel so pieces may overlap.
    """

    ctx = current_context()
    preds = [a for a in args if not isinstance(a, (int, float))]
    numbers = [a for a in args if isinstance(a, (int, float)) and not isinstance(a, bool)]
    sampling = float(numbers[0]) if numbers else 0.0
    from linework.style.fastsplit import sequential_split_arrays

    with ctx.running(f"Operators.sequential_split({', '.join(_name(p) for p in preds)})"):
        chains = _active_chains(ctx)
        # built-in predicates of the point alone: every chain's points at once
        out = sequential_split_arrays(chains, preds, sampling)
        if out is not None:
            ctx.active = out
            ctx.chains = out
            return
        out = []
        for ch in chains:
            seq = _points_of(ch, sampling)
            n = len(seq)
            if n < 2:
                out.append(ch)
                continue

            if len(preds) == 1:
                inner = _points_where(preds[0], seq, 1, n - 1)
                cut = [0] + inner + [n - 1]
                for lo, hi in zip(cut[:-1], cut[1:], strict=True):
                    out.append(_sub_chain(ch, seq, lo, hi))
            else:
                start_pred, stop_pred = preds
                # as Blender documents it: the chain's first point always starts a piece;
                # as Freestyle walks, a piece holds at least the point after its start, so the
                # stopping predicate is first asked at the second point after it
                starts = [0] + _points_where(start_pred, seq, 1, n - 1)
                if batch_form(stop_pred, "_holds", "__call__") is not None:
                    stops = _points_where(stop_pred, seq, 2, n)
                    after = [bisect.bisect_right(stops, s + 1) for s in starts]
                    ends = [stops[j] if j < len(stops) else n - 1 for j in after]
                else:  # asked point by point from each start, as Freestyle does
                    ends = [_first_stop(stop_pred, seq, s) for s in starts]
                for s, e in zip(starts, ends, strict=True):
                    out.append(_sub_chain(ch, seq, s, e))
        ctx.active = out
        ctx.chains = out


def _first_stop(pred, seq, start):
    """The first point from the second after ``start`` where ``pred`` holds, else the last."""
    from linework.style.iterators import Interface0DIterator

    for k in range(start + 2, len(seq)):
        if _call_predicate(pred, Interface0DIterator(seq, position=k)):
            return k
    return len(seq) - 1


def _points_where(pred, seq, lo, hi):
    """The points ``lo <= k < hi`` of ``seq`` where the 0D predicate holds, in order.

    Built-in predicates with an array form (``_holds``) answer for all points at once.
    """
    from linework.freestyle.functions import _Geom
    from linework.style.iterators import Interface0DIterator

    if hi <= lo:
        return []
    holds = batch_form(pred, "_holds", "__call__")
    if holds is not None:
        k = np.arange(lo, hi, dtype=np.int64)
        return k[np.asarray(holds(_Geom(seq), k), bool)].tolist()
    return [k for k in range(lo, hi)
            if _call_predicate(pred, Interface0DIterator(seq, position=k))]  # fmt: skip


def _active_chains(ctx):
    if ctx.active_kind == "viewedges":
        # split and create may act on unchained ViewEdges: each is its own chain
        chains = []
        for e in ctx.active:
            c = Chain(Id(e.id))
            c.push_viewedge_back(e, True)
            chains.append(c)
        ctx.active_kind = "chains"
        return chains
    return list(ctx.active)


def recursive_split(func, *args):
    """Split chains recursively at the point where a 0D function is smallest.

    Forms: ``recursive_split(func, pred_1d, sampling=0.0)`` and
    ``recursive_split(func, pred_0d, pred_1d, sampling=0.0)``. ``pred_1d`` says when to stop:
    a chain for which it holds is kept whole. Otherwise the chain, sampled every ``sampling``
    pixels, is cut at the point (from its third to its last but one, and, with ``pred_0d``,
    where ``pred_0d`` holds) where ``func`` is smallest, the first of equal ones, unless
    ``pred_1d`` holds for one of the two halves; both halves are then split in turn. A half
    keeps the chain's own vertices up to the cut, and the cut point, as in Freestyle.
    """
    ctx = current_context()
    numbers = [a for a in args if isinstance(a, (int, float)) and not isinstance(a, bool)]
    preds = [a for a in args if not isinstance(a, (int, float))]
    sampling = float(numbers[0]) if numbers else 0.0
    pred0 = preds[0] if len(preds) == 2 else None
    pred1 = preds[-1]

    from linework.style.fastrecursive import recursive_split_arrays

    with ctx.running(f"Operators.recursive_split({_name(func)})"):
        chains = _active_chains(ctx)
        # built-in function and predicates: the split tree over all chains, level by level
        out = recursive_split_arrays(chains, func, pred0, pred1, sampling, MAX_SPLIT_DEPTH)
        if out is not None:
            ctx.active = out
            ctx.chains = out
            return
        out = []

        def split(ch, depth):
            # (the stopping predicate is known to fail for ``ch``)
            seq = _points_of(ch, sampling)
            whole = ch._sequence()
            if depth > MAX_SPLIT_DEPTH or len(whole) < 2 or (len(whole) == 2 and sampling <= 0.0):
                out.append(ch)
                return
            if whole.abscissa[-1] <= sampling:
                out.append(ch)
                return
            best_k = _arg_min_inside(func, pred0, seq)
            halves = None if best_k is None else _halves_at(ch, whole, seq, best_k)
            if halves is None:
                out.append(ch)
                return
            first, second = halves
            if _call_predicate(pred1, first) or _call_predicate(pred1, second):
                out.append(ch)  # one half would be short enough: keep the chain whole
                return
            split(first, depth + 1)
            split(second, depth + 1)

        # a built-in stopping predicate (of the chain alone) over all chains at once; the
        # function and 0D predicate, maybe the user's, are still called chain by chain in order
        stop = _stop_all(pred1, chains)
        for k, ch in enumerate(chains):
            if stop[k] if stop is not None else _call_predicate(pred1, ch):
                out.append(ch)
            else:
                split(ch, 0)
        ctx.active = out
        ctx.chains = out


def _stop_all(pred1, chains):
    """Whether a built-in 1D predicate holds for each of ``chains`` (list of bool), or None
    (a predicate without an array form, or chains that are not plain Chains of one view
    map)."""
    from linework.style.pieces import chain_pieces, predicate_1d_form

    holds = predicate_1d_form(pred1)
    pieces = chain_pieces(chains) if holds is not None else None
    return None if pieces is None else np.asarray(holds(pieces), bool).tolist()


def _halves_at(chain, whole, seq, k):
    """The two chains a chain is cut into at point ``k`` of its sampling ``seq``.

    The first keeps the chain's vertices (``whole``) before the cut and the cut point, the
    second the cut point and the vertices after it; None where no vertex follows the cut.
    """
    cut = seq.abscissa[k]
    # the first vertex at or beyond the cut (Freestyle compares abscissae, not positions)
    after = int(np.searchsorted(whole.abscissa, cut, side="left"))
    after = max(after, 1)
    if after >= len(whole):
        return None

    def part(lo, hi, cut_first):
        arrays = []
        for name in ("a", "b", "t"):
            own, at_cut = getattr(whole, name)[lo:hi], getattr(seq, name)[k : k + 1]
            arrays.append(np.r_[at_cut, own] if cut_first else np.r_[own, at_cut])
        points = _PointSequence(chain._vm, *arrays)
        return _sub_chain(chain, points, 0, len(points) - 1)

    return part(0, after, False), part(after, len(whole), True)


def _arg_min_inside(func, pred0, seq):
    """The point of ``seq`` from its third to its last but one where ``func`` is smallest (the
    first of equals), among those where ``pred0`` holds (all when None); None when there is
    none (Freestyle never cuts next to a chain's first point).

    Built-in functions and predicates are evaluated over all points at once.
    """
    from linework.freestyle.functions import _Geom, _is_vectorised
    from linework.style.iterators import Interface0DIterator

    k = np.arange(2, len(seq) - 1, dtype=np.int64)
    if len(k) == 0:
        return None
    holds = batch_form(pred0, "_holds", "__call__")
    if _is_vectorised(func) and (pred0 is None or holds is not None):
        g = _Geom(seq)
        keep = np.ones(len(k), bool) if pred0 is None else np.asarray(holds(g, k), bool)
        if not keep.any():
            return None
        values = np.asarray(func._values(g, k[keep]), float)
        return int(k[keep][np.argmin(values)])
    best, best_k = None, None
    for point in k.tolist():
        at = Interface0DIterator(seq, position=point)
        if pred0 is not None and not _call_predicate(pred0, at):
            continue
        value = float(func(Interface0DIterator(seq, position=point)))
        if best is None or value < best:
            best, best_k = value, point
    return best_k


def _sorts_by_value(pred):
    """Whether ``pred`` is a built-in "greater value first" predicate left as it is."""
    from linework.freestyle.predicates import _GreaterValueBP1D

    return (isinstance(pred, _GreaterValueBP1D)
            and type(pred).__call__ is _GreaterValueBP1D.__call__)


def sort(pred):
    """Sort the active set with a binary 1D predicate (``pred(a, b)``: a comes first)."""
    ctx = current_context()
    with ctx.running(f"Operators.sort({_name(pred)})"):

        if _sorts_by_value(pred):
            # one value per element instead of two predicate calls per comparison; a stable
            # descending sort orders ties as the comparison sort below does
            values = pred._values(ctx.active)
            order = sorted(range(len(values)), key=values.__getitem__, reverse=True)
            ctx.active = [ctx.active[k] for k in order]
        else:

            def cmp(a, b):
                if _call_predicate(pred, a, b):
                    return -1
                if _call_predicate(pred, b, a):
                    return 1
                return 0

            ctx.active = sorted(ctx.active, key=functools.cmp_to_key(cmp))
        if ctx.active_kind == "chains":
            ctx.chains = list(ctx.active)


def _stroke_from(inter):
    """A stroke with one vertex per point of a chain (or ViewEdge), duplicates skipped."""
    return _strokes_from([inter])[0]


def _strokes_from(inters, points=None):
    """Strokes for many chains at once: one vertex per point, consecutive duplicates
    (points closer than 1e-6 px) skipped, the last point always kept.

    ``points``: the chains' ``curve_points`` when they are made already (Chains only)."""
    from linework.style.pieces import curve_points

    curves = []
    for inter in inters:
        if isinstance(inter, ViewEdge):
            c = Chain(Id(inter.id))
            c.push_viewedge_back(inter, True)
            inter = c
        curves.append(inter)
    a, b, t, counts = curve_points(curves) if points is None else points
    out = []
    if counts.sum() == 0:
        for inter in curves:
            out.append(Stroke._from_points(inter._vm, [], [], [], np.zeros((0, 2)), inter.id,
                                           int(inter.nature)))  # fmt: skip
        return out
    vm = next(inter._vm for inter in curves if inter._vm is not None)
    pa = vm.sv_point2d[a, :2]
    pb = vm.sv_point2d[np.maximum(b, 0), :2]
    p = pa + t[:, None] * (pb - pa)
    ends = np.cumsum(counts)
    starts = ends - counts
    keep = np.ones(len(p), bool)
    if len(p) > 1:
        # of points at one place keep the last: its (a, b) names the FEdge that leads on,
        # the ones before it pair SVertices that merely meet there (as at a TVertex), and a
        # vertex labelled so would find no FEdge (no visibility, no nature) on its segment
        keep[:-1] = np.linalg.norm(np.diff(p, axis=0), axis=1) > 1e-6
    keep[ends[counts > 0] - 1] = True
    # a stroke of two or more points keeps at least its first and last
    csum = np.r_[0, np.cumsum(keep)]
    few = (counts >= 2) & (csum[ends] - csum[starts] < 2)
    keep[starts[few]] = True
    # the kept samples, and where each stroke's run of them starts and ends
    new_counts = np.add.reduceat(keep.astype(np.int64), starts) if len(starts) else counts
    new_counts = np.where(counts > 0, new_counts, 0)
    new_ends = np.cumsum(new_counts)
    new_starts = new_ends - new_counts
    return Stroke._many_from_points(
        vm, a[keep], b[keep], t[keep], p[keep], new_starts.tolist(), new_ends.tolist(),
        [inter.id for inter in curves], [int(inter.nature) for inter in curves],
    )  # fmt: skip


def create(pred, shaders):
    """Make a stroke of every element of the active set that satisfies ``pred``.

    The shaders run in order on each stroke; a shader may move vertices, change attributes
    or drop the stroke (``raise DeleteStroke``).
    """
    ctx = current_context()
    with ctx.running(f"Operators.create({_name(pred)})"):

        def shade(stroke):
            try:
                for shader in shaders:
                    with ctx.running(f"shader {_name(shader)}"):
                        shader.shade(stroke)
            except DeleteStroke:
                return
            if not getattr(stroke, "_deleted", False):
                ctx.strokes.append(stroke)
                ctx.stroke_made(stroke)

        if batch_form(pred, "_evaluate_viewedges", "__call__") is not None:
            # a predicate of the element alone: choose all first, make and shade the strokes
            # together, each shader over all of them (whole arrays where it can)
            chosen = [inter for inter in list(ctx.active) if _call_predicate(pred, inter)]
            alive = _strokes_from(chosen) if chosen else []
            for shader in shaders:
                with ctx.running(f"shader {_name(shader)}"):
                    many = batch_form(shader, "shade_many", "shade")
                    if many is not None:
                        many(alive)
                        continue
                    kept = []
                    for stroke in alive:
                        try:
                            shader.shade(stroke)
                        except DeleteStroke:
                            continue
                        if not getattr(stroke, "_deleted", False):
                            kept.append(stroke)
                    alive = kept
            for stroke in alive:
                ctx.strokes.append(stroke)
                ctx.stroke_made(stroke)
        else:
            # the predicate may read what is drawn so far (causal density): one at a time
            from linework.style.fastdensity import density_plan
            from linework.style.preshade import preshade, shades_alone

            elements = list(ctx.active)
            made = None
            # the built-in density predicate: what does not depend on the drawing (points,
            # pixels, weights) made for all chains at once, the coverage read chain by chain
            plan = density_plan(pred, elements, ctx)
            if plan is not None or _sample_for(pred, elements):
                # a built-in predicate, which leaves the chains as they are: their strokes
                # can be made all together (when the first is chosen)
                made = []
            # shaders that shade each stroke alone, after a built-in predicate: every stroke
            # shaded beforehand, all together (the chosen ones come out the same)
            ahead = made is not None and shades_alone(shaders)
            density = None
            try:
                for k, inter in enumerate(elements):
                    if plan.holds(k) if plan is not None else _call_predicate(pred, inter):
                        if made == []:
                            made = _strokes_from(elements, plan and plan.points)
                            if ahead:
                                preshade(ctx, shaders, made)
                                # (as they are added: the density outlines them together)
                                density = _expecting(ctx, made)
                        if ahead:
                            ctx.strokes.append(made[k])
                            ctx.stroke_made(made[k])
                        else:
                            shade(made[k] if made else _strokes_from([inter])[0])
            finally:
                if density is not None:
                    density.expect([])


def _expecting(ctx, strokes):
    """Tell the causal density (a built-in one) that ``strokes`` may be added as they are;
    it, or None."""
    from linework.style.density import CausalDensity

    density = getattr(ctx, "density", None)
    if type(density) is not CausalDensity:
        return None
    density.expect(strokes)
    return density


def _sample_for(pred, elements):
    """Sample at once the points of the chains that a built-in predicate is about to sample
    one by one (each chain keeps its samples, the same as it would make them alone); whether
    ``pred`` is such a built-in."""
    from linework.freestyle.functions import DensityF1D
    from linework.freestyle.predicates import pyDensityUP1D
    from linework.style.pieces import prime_point_sequences

    if type(pred) is pyDensityUP1D and type(pred._func) is DensityF1D:
        curves = [e for e in elements if isinstance(e, Chain)]
        prime_point_sequences(curves, pred._func._sampling)
        return True
    return False


def reset(delete_strokes=True):
    """Back to the whole view map as the active set (and no strokes, by default)."""
    ctx = current_context()
    vm = ctx.viewmap
    ctx.selected = np.ones(vm.n_viewedges, bool)
    ctx.set_active_edges(np.arange(vm.n_viewedges))
    ctx.chains = []
    vm.ve_time_stamp[:] = 0
    ctx.time_stamp = 1
    if delete_strokes:
        ctx.strokes = []


class Operators:
    """Freestyle's operators, as static methods over the running style module's context."""

    select = staticmethod(select)
    chain = staticmethod(chain)
    bidirectional_chain = staticmethod(bidirectional_chain)
    sequential_split = staticmethod(sequential_split)
    recursive_split = staticmethod(recursive_split)
    sort = staticmethod(sort)
    create = staticmethod(create)
    reset = staticmethod(reset)

    @staticmethod
    def get_viewedge_from_index(i):
        ctx = current_context()
        return ViewEdge(ctx.viewmap, int(i))

    @staticmethod
    def get_chain_from_index(i):
        return current_context().chains[int(i)]

    @staticmethod
    def get_stroke_from_index(i):
        return current_context().strokes[int(i)]

    @staticmethod
    def get_view_edges_size():
        return current_context().viewmap.n_viewedges

    @staticmethod
    def get_chains_size():
        return len(current_context().chains)

    @staticmethod
    def get_strokes_size():
        return len(current_context().strokes)
