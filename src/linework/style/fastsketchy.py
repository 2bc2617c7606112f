"""Sketchy chaining over index lists: the rules of Blender's two sketchy chaining iterators
without a Python object per step.

``pySketchyChainSilhouetteIterator`` and ``pySketchyChainingIterator``
(:mod:`linework.freestyle.chainingiterators`) chain every ViewEdge up to ``nRounds`` times,
turning back where a line ends. Which edge they propose at a ViewVertex depends only on the
current edge, the vertex and the selection (visits do not restrict them), so the proposal is
worked out once per (edge, vertex) and operation; only the round counts and the visits are
followed step by step, in the order the general walk of :func:`linework.style.operators._chain`
takes them. The chains' SVertices are then joined for all chains at once, keeping the SVertex
the general path keeps where two runs meet at one point (pushed at the back, the earlier run's
last; pushed at the front, the chain's first).
"""

from __future__ import annotations

import numpy as np

from linework.errors import StyleError
from linework.style.curve import Chain
from linework.style.elements import Id, TVertex, ViewEdge, ViewVertex
from linework.style.fastchain import NATURE_ORDER
from linework.viewmap import nature as N

# what the general walk calls on the iterator: a subclass that changes any of them takes it
WALK_METHODS = ("traverse", "init", "_take", "_chained", "_start_chain", "increment",
                "decrement", "_step", "next_vertex")  # fmt: skip
SILHOUETTE_METHODS = (*WALK_METHODS, "make_sketchy")

_STOP = -1  # the proposal "end the chain here", counted as no round


def sketchy_rule(it):
    """``"silhouette"`` or ``"any"`` for an unmodified built-in sketchy chaining iterator
    (pySketchyChainSilhouetteIterator, pySketchyChainingIterator), else None."""
    from linework.freestyle.chainingiterators import (
        pySketchyChainingIterator,
        pySketchyChainSilhouetteIterator,
    )

    for base, rule, names in ((pySketchyChainSilhouetteIterator, "silhouette",
                               SILHOUETTE_METHODS),
                              (pySketchyChainingIterator, "any", WALK_METHODS)):  # fmt: skip
        if not isinstance(it, base):
            continue
        cls = type(it)
        if any(getattr(cls, name) is not getattr(base, name) for name in names):
            return None
        if any(name in it.__dict__ for name in names) or it._restrict_to_unvisited:
            return None
        return rule
    return None


def _tables(vm):
    """Per-view-map Python lists the walk reads at every step (made once per view map)."""
    cache = vm.__dict__.get("_sketchy_tables")
    if cache is None:
        keys = vm.ve_id_keys
        if keys is None:
            keys = [(-1, i) for i in range(vm.n_viewedges)]
        cache = {
            "first_vertex": vm.ve_vertices[:, 0].tolist(),
            "last_vertex": vm.ve_vertices[:, 1].tolist(),
            "nature": [int(n) for n in vm.ve_nature.tolist()],
            "key": keys,
            "is_t": ((vm.vv_nature & N.T_VERTEX) != 0).tolist(),
            "around": vm._edges_around_table,
        }
        vm.__dict__["_sketchy_tables"] = cache
    return cache


def _first_nature(nature):
    """(index, bit, mask of the natures before it) of the first nature of NATURE_ORDER that
    ``nature`` has; (-1, 0, 0) for none."""
    mask = 0
    for i, bit in enumerate(NATURE_ORDER):
        if nature & bit:
            return i, bit, mask
        mask |= bit
    return -1, 0, 0


def _silhouette_proposer(vm, tab, selected):
    """The edge pySketchyChainSilhouetteIterator chains after ``cur`` at vertex ``v`` (before
    its round count is checked): the natural continuation, else ``cur`` itself (turning
    back)."""
    around, key, nature, is_t = tab["around"], tab["key"], tab["nature"], tab["is_t"]
    first = {}

    def propose(cur, v):
        ck = key[cur]
        if is_t[v]:
            # the mate's Id, then the first candidate with that Id, as find_matching_vertex
            mate = TVertex(vm, v).get_mate(ViewEdge(vm, cur))
            if mate is None:
                return cur
            mk = key[mate._i]
            for e, _, _ in around[v]:
                if (selected is None or selected[e]) and key[e] == mk:
                    return e
            return cur
        nat = nature[cur]
        found = first.get(nat)
        if found is None:
            found = first[nat] = _first_nature(nat)
        _, bit, before = found
        if not bit:
            return cur
        winner = -1
        for e, _, _ in around[v]:
            if selected is not None and not selected[e]:
                continue
            if key[e] == ck:  # an edge with the current edge's Id counts as it
                continue
            ne = nature[e]
            if not ne & bit:
                continue
            if ne != bit and ne & before:  # a line of higher priority takes the vertex
                break
            if winner >= 0:
                return cur  # ambiguous
            winner = e
        return cur if winner < 0 else winner

    return propose


def _any_proposer(vm, tab, selected):
    """The edge pySketchyChainingIterator chains after ``cur`` at ``v``: the last candidate
    without the current edge's Id, else ``cur`` (turning back); _STOP where no candidate has
    that Id (the chain left the selection)."""
    around, key = tab["around"], tab["key"]

    def propose(cur, v):
        ck = key[cur]
        here = False
        winner = -1
        for e, _, _ in around[v]:
            if selected is not None and not selected[e]:
                continue
            if key[e] == ck:
                here = True
            else:
                winner = e
        if not here:
            return _STOP
        return cur if winner < 0 else winner

    return propose


_UNKNOWN = -2  # not in the table: asked of the proposer above


def _id_codes(vm):
    """One integer per ViewEdge, equal where the Ids are (the index without Ids)."""
    codes = vm.__dict__.get("_sketchy_id_codes")
    if codes is None:
        if getattr(vm, "ve_id", None) is None:
            codes = np.arange(vm.n_viewedges, dtype=np.int64)
        else:
            codes = np.unique(vm.ve_id, axis=0, return_inverse=True)[1].reshape(-1)
        vm.__dict__["_sketchy_id_codes"] = codes
    return codes


def proposal_table(vm, rule, selected, domain):
    """The proposers' answers for every end of the ViewEdges in ``domain``, at once.

    Parameters
    ----------
    vm : ViewMap
    rule : {"silhouette", "any"}
    selected : ndarray of shape (n,), bool or None
        The edges a chain may take (None: all).
    domain : ndarray of shape (n,), bool
        The edges a chain may be on.

    Returns
    -------
    list of int, length 2 n
        At ``2 e + end`` (end 1: leaving ``e`` through its last ViewVertex) the edge
        proposed, ``_STOP``, or ``_UNKNOWN`` (outside ``domain``, or an edge that meets a
        TVertex twice: left to the proposer).
    """
    n = vm.n_viewedges
    table = np.full(2 * n, _UNKNOWN, np.int64)
    counts = np.diff(vm.vv_edge_offsets)
    vertex_of = np.repeat(np.arange(len(counts)), counts)
    edge = vm.vv_edges
    mine = np.flatnonzero(domain[edge])  # incidences of the edges a chain may be on
    if len(mine) == 0:
        return table.tolist()
    # every incidence j around the vertex of each incidence i, in order round the vertex
    size = counts[vertex_of[mine]]
    i = np.repeat(mine, size)
    group = np.cumsum(size) - size  # where each i's pairs start
    j = np.repeat(vm.vv_edge_offsets[vertex_of[mine]], size) + (np.arange(size.sum())
                                                                - np.repeat(group, size))
    cur, other = edge[i], edge[j]
    code = _id_codes(vm)
    sel = np.ones(len(j), bool) if selected is None else selected[other]
    same_id = code[other] == code[cur]
    big = np.iinfo(np.int64).max
    cur_i = edge[mine]
    if rule == "any":
        here = np.logical_or.reduceat(sel & same_id, group)
        last = np.maximum.reduceat(np.where(sel & ~same_id, j, -1), group)
        out = np.where(last >= 0, edge[np.maximum(last, 0)], cur_i)
        out = np.where(here, out, _STOP)
    else:
        nature = vm.ve_nature.astype(np.int64)
        bits = np.array(NATURE_ORDER, np.int64)
        has = (nature[:, None] & bits[None, :]) != 0
        first = np.where(has.any(axis=1), has.argmax(axis=1), -1)
        bit = np.where(first >= 0, bits[np.maximum(first, 0)], 0)
        before = np.r_[0, np.cumsum(bits)[:-1]][np.maximum(first, 0)]
        nj, bi = nature[other], bit[cur]
        # non-T vertex: the one candidate of the current edge's first nature before any that
        # also has a nature of higher priority
        q = sel & ~same_id & ((nj & bi) != 0)
        breaker = q & (nj != bi) & ((nj & before[cur]) != 0)
        first_break = np.minimum.reduceat(np.where(breaker, j, big), group)
        cand = q & ~breaker & (j < np.repeat(first_break, size))
        n_cand = np.add.reduceat(cand.astype(np.int64), group)
        winner = np.maximum.reduceat(np.where(cand, j, -1), group)
        natural = np.where((bit[cur_i] != 0) & (n_cand == 1), edge[np.maximum(winner, 0)],
                           cur_i)  # fmt: skip
        # TVertex: the first edge on the current edge's SVertex there (the mate), then the
        # first candidate with the mate's Id
        sv = vm.vv_edge_svertex
        on_mate = (sv[j] == sv[i]) & (other != cur)
        mate_at = np.minimum.reduceat(np.where(on_mate, j, big), group)
        has_mate = mate_at < big
        mate_code = np.where(has_mate, code[edge[np.where(has_mate, mate_at, 0)]], -1)
        match = sel & (code[other] == np.repeat(mate_code, size))
        match_at = np.minimum.reduceat(np.where(match, j, big), group)
        crossing = np.where(match_at < big, edge[np.where(match_at < big, match_at, 0)], cur_i)
        twice = np.add.reduceat((other == cur).astype(np.int64), group) > 1
        is_t = (vm.vv_nature[vertex_of[mine]] & N.T_VERTEX) != 0
        out = np.where(is_t, np.where(twice, _UNKNOWN, crossing), natural)
    table[2 * cur_i + vm.vv_edge_incoming[mine].astype(np.int64)] = out
    return table.tolist()


def chain_sketchy(ctx, it, rule, stop, bidirectional, limit, name):
    """Chain the active ViewEdges with a built-in sketchy iterator's rule.

    Parameters
    ----------
    ctx : StyleContext
    it : ChainingIterator
        The iterator (its round counts are kept in it, as the general walk keeps them).
    rule : {"silhouette", "any"}
    stop : ndarray of shape (n,), bool
        The stopping predicate on every ViewEdge.
    bidirectional : bool
    limit : int
        Steps per chain after which chaining fails (as the general walk's).
    name : str
        The iterator's name for that error.

    Returns
    -------
    list of Chain
    """
    vm = ctx.viewmap
    tab = _tables(vm)
    first_vertex, last_vertex = tab["first_vertex"], tab["last_vertex"]
    selected = ctx.selected.tolist() if it._restrict_to_selection else None
    make = _silhouette_proposer if rule == "silhouette" else _any_proposer
    propose = make(vm, tab, selected)
    # the edges a chain may be on: the candidates and the starts
    domain = ctx.selected.copy() if it._restrict_to_selection else np.ones(vm.n_viewedges, bool)
    domain[ctx.active_edge_indices()] = True
    table = proposal_table(vm, rule, ctx.selected if it._restrict_to_selection else None,
                           domain)  # fmt: skip
    proposals = {}
    n_vv = max(vm.n_viewvertices, 1)
    stop_l = np.asarray(stop, bool).tolist()
    ts = ctx.time_stamp
    visited = (vm.ve_time_stamp >= ts).tolist()
    newly = []
    counts = it._counts
    rounds = it._nRounds
    walks = []  # (start, forward edges, backward edges) with orientations
    state = None  # the iterator's state after the last walk
    for start in ctx.active_edge_indices().tolist():
        if visited[start]:
            continue
        counts[start] = 1  # init(): the start is chained once
        visited[start] = True
        newly.append(start)
        steps = 0
        sides = []
        for incrementing in (True, False) if bidirectional else (True,):
            edges = [(start, True)] if incrementing else []
            cur, orient = start, True
            while True:
                if orient == incrementing:
                    v = last_vertex[cur]
                    nxt = table[2 * cur + 1]
                else:
                    v = first_vertex[cur]
                    nxt = table[2 * cur]
                if nxt == _UNKNOWN:
                    k = cur * n_vv + v
                    nxt = proposals.get(k)
                    if nxt is None:
                        nxt = proposals[k] = propose(cur, v)
                if nxt != _STOP:  # _take: at most ``rounds`` times, counted while visited
                    n = counts.get(nxt, 0) if visited[nxt] else 0
                    if n >= rounds:
                        nxt = _STOP
                    else:
                        counts[nxt] = n + 1
                if nxt == _STOP:
                    state = (start, None, orient, incrementing, v)
                    break
                # the next edge walked away from v (incrementing) or towards it
                orient = (first_vertex[nxt] if incrementing else last_vertex[nxt]) == v
                cur = nxt
                if stop_l[cur]:
                    state = (start, cur, orient, incrementing, v)
                    break
                edges.append((cur, orient))
                if not visited[cur]:
                    visited[cur] = True
                    newly.append(cur)
                steps += 1
                if steps > limit:
                    raise StyleError(
                        f"chaining iterator {name} did not stop after {limit} steps "
                        "(does it revisit edges forever?)"
                    )
            sides.append(edges)
        walks.append((start, sides[0], sides[1] if bidirectional else []))
    if newly:
        vm.ve_time_stamp[np.asarray(newly, np.int64)] = ts
    if state is not None:
        _leave_iterator(it, ctx, vm, state)
    return chains_from_walks(vm, walks)


def _leave_iterator(it, ctx, vm, state):
    """Put the iterator where the general walk leaves it after the last chain."""
    start, edge, orient, incrementing, v = state
    it._context = ctx
    it._begin = ViewEdge(vm, start)
    it._edge = None if edge is None else ViewEdge(vm, edge)
    it._orientation = bool(orient)
    it._incrementing = incrementing
    it._vertex = ViewVertex.make(vm, v)


def chains_from_walks(vm, walks):
    """Chains from walks, as pushing their edges one by one would make them.

    Parameters
    ----------
    vm : ViewMap
    walks : list of (int, list of (int, bool), list of (int, bool))
        Each chain's start edge, the edges pushed at its back (the start first) and those
        pushed at its front, in push order, with their orientations.

    Returns
    -------
    list of Chain
    """
    if not walks:
        return []
    # every chain's runs in their final order: the front pushes reversed, then the back ones
    runs, n_front, n_runs = [], [], []
    for _, back, front in walks:
        runs.extend(reversed(front))
        runs.extend(back)
        n_front.append(len(front))
        n_runs.append(len(front) + len(back))
    run_edge = np.fromiter((e for e, _ in runs), np.int64, len(runs))
    run_along = np.fromiter((o for _, o in runs), bool, len(runs))
    off = vm.polyline_offsets
    poly = vm.polyline_svertices
    lo, hi = off[run_edge], off[run_edge + 1]
    size = hi - lo
    run_end = np.cumsum(size)
    run_start = run_end - size
    # SVertices of each run along the chain: its polyline forwards or backwards
    inner = np.arange(int(run_end[-1])) - np.repeat(run_start, size)
    along = np.repeat(run_along, size)
    svs = poly[np.where(along, np.repeat(lo, size) + inner, np.repeat(hi - 1, size) - inner)]
    # where consecutive runs of a chain meet at one point (the same SVertex, or a TVertex's
    # front and back pair), one of the two goes: a run pushed at the back loses its first,
    # one pushed at the front its last
    n_runs = np.asarray(n_runs, np.int64)
    chain_of_run = np.repeat(np.arange(len(walks)), n_runs)
    first_run = np.cumsum(n_runs) - n_runs
    place = np.arange(len(runs)) - first_run[chain_of_run]  # the run's place in its chain
    joint = np.flatnonzero(chain_of_run[1:] == chain_of_run[:-1])  # runs j, j + 1 meet
    left, right = svs[run_end[joint] - 1], svs[run_start[joint + 1]]
    p2 = vm.sv_point2d[:, :2]
    same = (left == right) | np.all(p2[left] == p2[right], axis=1)
    front_side = place[joint + 1] <= np.asarray(n_front, np.int64)[chain_of_run[joint]]
    keep = np.ones(len(svs), bool)
    joint, front_side = joint[same], front_side[same]
    keep[run_end[joint[front_side]] - 1] = False
    keep[run_start[joint[~front_side] + 1]] = False
    chain_end = np.cumsum(np.add.reduceat(keep.astype(np.int64), run_start[first_run]))
    kept = svs[keep].tolist()
    nature_of_run = vm.ve_nature[run_edge].astype(np.int64)
    natures = np.bitwise_or.reduceat(nature_of_run, first_run).tolist()
    out = []
    lo_sv = 0
    pos = 0
    for k, (start, _, _) in enumerate(walks):
        c = Chain(Id(ViewEdge(vm, start).id))
        c._vm = vm
        m = int(n_runs[k])
        c._edges = runs[pos : pos + m]  # (int, bool) pairs, as pushing makes them
        pos += m
        hi_sv = int(chain_end[k])
        c._svs = kept[lo_sv:hi_sv]
        lo_sv = hi_sv
        c._nature = int(natures[k])
        out.append(c)
    return out
