"""Chaining along silhouettes over whole arrays: the built-in ChainSilhouetteIterator's rule
without a Python object per step.

The rule (the same as :class:`~linework.freestyle.chainingiterators.ChainSilhouetteIterator`):
through a TVertex, continue with the edge that carries on the same line (the mate); at any
other vertex, continue with the only other edge that shares the current edge's first nature
(silhouette, border, crease, material boundary, edge mark, suggestive contour, valley, ridge
in that order), and stop where there is none or more than one. Candidates are restricted to the
selection and to edges not yet chained in this operation, exactly as the object version does;
the static part of that test (selection, natures, T-vertex mates) is computed for every edge
end at once, the visited test while walking.
"""

from __future__ import annotations

import numpy as np

from linework.viewmap import nature as N

# the natures in the precedence order of the silhouette iterators (chainingiterators.NATURES)
NATURE_ORDER = (
    N.SILHOUETTE,
    N.BORDER,
    N.CREASE,
    N.MATERIAL_BOUNDARY,
    N.EDGE_MARK,
    N.SUGGESTIVE_CONTOUR,
    N.VALLEY,
    N.RIDGE,
)


def _first_nature(nature):
    """The first nature bit of NATURE_ORDER each edge has (0 for none), shape (n,)."""
    out = np.zeros(len(nature), np.int64)
    for bit in reversed(NATURE_ORDER):
        out = np.where(nature & bit, bit, out)
    return out


def silhouette_candidates(vm, selected):
    """Candidate next edges for every edge end.

    Parameters
    ----------
    vm : ViewMap
    selected : ndarray of shape (n,), bool
        Edges that may be chained (all True when not restricted to the selection).

    Returns
    -------
    offsets : ndarray of shape (2 n + 1,)
        Candidates of key ``2 e + end`` (end 1: leaving e through its last vertex, 0: through
        its first) are ``cand_edge[offsets[k]:offsets[k + 1]]``.
    cand_edge, cand_orientation : ndarray
        The candidate edge and whether it is walked along its own direction.
    is_t : ndarray of shape (2 n,), bool
        Whether that end is a TVertex (take the mate, no counting).
    """
    key, cand_edge, cand_orientation, is_t = _rule_candidates(vm)
    pick = np.asarray(selected, bool)[cand_edge]
    offsets = np.r_[0, np.cumsum(np.bincount(key[pick], minlength=len(is_t)))].astype(np.int64)
    return offsets, cand_edge[pick], cand_orientation[pick], is_t


def _rule_candidates(vm):
    """Every edge end's candidates by the rule alone (before the selection), in key order:
    (key, edge, orientation) per candidate and each key's TVertex flag; made once per view
    map, since every chaining operation of every style module asks for it."""
    cached = vm.__dict__.get("_silhouette_rule_candidates")
    if cached is not None:
        return cached
    n = vm.n_viewedges
    counts = np.diff(vm.vv_edge_offsets)
    inc_v = np.repeat(np.arange(len(counts)), counts)
    edge = vm.vv_edges
    incoming = vm.vv_edge_incoming
    sv = vm.vv_edge_svertex
    # every ordered pair (i, j) of incidences at one vertex
    size = counts[inc_v]
    start = vm.vv_edge_offsets[inc_v]
    i = np.repeat(np.arange(len(edge)), size)
    j = np.repeat(start, size) + (np.arange(size.sum()) - np.repeat(np.cumsum(size) - size, size))
    keep = (i != j) & (edge[i] != edge[j])
    i, j = i[keep], j[keep]
    t_vertex = (vm.vv_nature[inc_v] & N.T_VERTEX) != 0
    first = _first_nature(vm.ve_nature)
    mate = sv[i] == sv[j]
    same_nature = (vm.ve_nature[edge[j]] & first[edge[i]]) != 0
    ok = np.where(t_vertex[i], mate, same_nature & (first[edge[i]] != 0))
    i, j = i[ok], j[ok]
    key = 2 * edge[i] + incoming[i].astype(np.int64)
    order = np.argsort(key, kind="stable")
    is_t = np.zeros(2 * n, bool)
    is_t[2 * edge + incoming.astype(np.int64)] = t_vertex
    out = (key[order], edge[j][order], ~incoming[j][order], is_t)
    for a in out:
        a.flags.writeable = False
    vm.__dict__["_silhouette_rule_candidates"] = out
    return out


def chain_silhouettes(vm, start_edges, selected, stop, visited, time_stamp, bidirectional,
                      restrict_to_unvisited=True):  # fmt: skip
    """Chain ViewEdges by the silhouette rule.

    Parameters
    ----------
    vm : ViewMap
    start_edges : sequence of int
        The active ViewEdges, in order: each unvisited one starts a chain.
    selected : ndarray of shape (n,), bool
    stop : ndarray of shape (n,), bool
        Edges at which chaining stops (the stopping predicate, evaluated once per edge).
    visited : ndarray of shape (n,), int
        Chaining time stamps, updated in place.
    time_stamp : int
    bidirectional : bool
    restrict_to_unvisited : bool

    Returns
    -------
    list of (int, list of (int, bool), int)
        Each chain's start edge, its ViewEdges with their orientations, in order, and how
        many of them come before the start edge (the backward walk's).
    """
    off, ce, co, t = _candidate_lists(vm, selected)
    stop_l = stop.tolist()
    ts = int(time_stamp)
    # the edges taken (at this time stamp): a set while chaining, written back at the end
    before = set(np.flatnonzero(visited >= ts).tolist())
    taken = set(before)
    limit = 10 * max(len(stop_l), 1) + 1000

    def step(cur, orient):
        k = 2 * cur + orient
        lo, hi = off[k], off[k + 1]
        if lo == hi:
            return None
        if not restrict_to_unvisited:
            return (ce[lo], co[lo]) if t[k] or hi - lo == 1 else None
        if t[k]:  # a TVertex: the mate, if it is still free
            for m in range(lo, hi):
                if ce[m] not in taken:
                    return ce[m], co[m]
            return None
        if hi - lo == 1:  # elsewhere: the only free candidate
            return None if ce[lo] in taken else (ce[lo], co[lo])
        found = -1
        for m in range(lo, hi):
            if ce[m] not in taken:
                if found >= 0:
                    return None
                found = m
        return None if found < 0 else (ce[found], co[found])

    def walk(start, orient, steps):
        """The edges a walk from ``start`` takes (leaving by its last vertex when ``orient``),
        oriented along the walk, and the steps taken so far."""
        out, cur = [], start
        while True:
            nxt = step(cur, orient)
            if nxt is None or stop_l[nxt[0]]:
                return out, steps
            out.append(nxt)
            cur, orient = nxt
            taken.add(cur)
            steps += 1
            if steps > limit:
                return out, steps

    # walked backwards, each edge is pushed to the front against the walk's orientation
    chains = _chains(start_edges, taken, walk, bidirectional, flip_back=True)
    chained = taken - before
    if chained:
        visited[np.fromiter(chained, np.int64, len(chained))] = ts
    return chains


def _chains(start_edges, taken, walk, bidirectional, flip_back):
    """A chain from each start edge not yet taken: ``walk(start, forward, steps)`` gives the
    edges after it, then (bidirectional) the edges before it, nearest first; ``flip_back``
    turns the backward walk's orientations round. Starts and walked edges join ``taken``.

    Returns
    -------
    list of (int, list of (int, bool), int)
        Each chain's start edge, its edges in order, and how many come before the start.
    """
    chains = []
    for e in start_edges:
        if e in taken:
            continue
        taken.add(e)
        forward, steps = walk(e, True, 0)
        backward = walk(e, False, steps)[0] if bidirectional else []
        if flip_back:
            backward = [(x, not o) for x, o in backward]
        backward.reverse()
        chains.append((e, backward + [(e, True)] + forward, len(backward)))
    return chains


def _candidate_lists(vm, selected):
    """:func:`silhouette_candidates` as Python lists (offsets, edges, orientations, TVertex
    flags), for walking one step at a time; the last selection's are kept, since style
    modules select the same edges (QI 0, say) again and again."""
    key = np.packbits(np.asarray(selected, bool)).tobytes()
    cached = vm.__dict__.get("_silhouette_lists")
    if cached is not None and cached[0] == key:
        return cached[1]
    offsets, cand_edge, cand_orient, is_t = silhouette_candidates(vm, selected)
    lists = (offsets.tolist(), cand_edge.tolist(), cand_orient.tolist(), is_t.tolist())
    vm.__dict__["_silhouette_lists"] = (key, lists)
    return lists


class ChainTooLong(Exception):
    """A walk took more steps than its limit (the caller names the iterator)."""


def chain_by_predicate(vm, start_edges, candidate, stop, visited, time_stamp, bidirectional,
                       restrict_to_unvisited, limit, group=None):  # fmt: skip
    """Chain ViewEdges by ChainPredicateIterator's rule with a binary predicate that always
    holds, or that holds between edges of one group (``SameShapeIdBP1D``: of one shape): at
    each ViewVertex, the first edge around it (counter-clockwise, as an AdjacencyIterator
    offers them) that may be chained and satisfies the predicates.

    Parameters
    ----------
    vm : ViewMap
    start_edges : sequence of int
        The active ViewEdges, in order: each unvisited one starts a chain.
    candidate : ndarray of shape (n,), bool
        Edges that may come next: in the selection (where chaining is restricted to it) and
        satisfying the unary predicate.
    stop : ndarray of shape (n,), bool
        The stopping predicate, per edge.
    visited : ndarray of shape (n,), int
        Chaining time stamps, updated in place.
    time_stamp : int
    bidirectional, restrict_to_unvisited : bool
    limit : int
        Steps allowed for one chain (both walks together).
    group : ndarray of shape (n,), int, optional
        The next edge must be of the current edge's group.

    Returns
    -------
    list of (int, list of (int, bool), int)
        Each chain's start edge, its ViewEdges with their orientations, in order, and how
        many of them come before the start edge (the backward walk's).

    Raises
    ------
    ChainTooLong
        A chain took more than ``limit`` steps.
    """
    off = vm.vv_edge_offsets.tolist()
    around = vm.vv_edges.tolist()
    first_v = vm.ve_vertices[:, 0].tolist()
    last_v = vm.ve_vertices[:, 1].tolist()
    ok = candidate.tolist()
    stop_l = stop.tolist()
    ts = int(time_stamp)
    before = set(np.flatnonzero(visited >= ts).tolist())
    taken = set(before)  # the edges taken at this time stamp

    groups = group.tolist() if group is not None else None

    def step(vertex, cur):
        for m in range(off[vertex], off[vertex + 1]):
            e = around[m]
            if ok[e] and not (restrict_to_unvisited and e in taken):
                if groups is None or groups[e] == groups[cur]:
                    return e
        return -1

    def walk(start, incrementing, steps):
        """The edges a walk from ``start`` takes, and the steps taken so far: incrementing,
        it leaves an edge by its last vertex along the orientation, decrementing by its
        first."""
        leave, enter = (last_v, first_v) if incrementing else (first_v, last_v)
        out, cur, orient = [], start, True
        while True:
            vertex = leave[cur] if orient else enter[cur]
            nxt = step(vertex, cur)
            if nxt < 0 or stop_l[nxt]:
                return out, steps
            orient = enter[nxt] == vertex
            out.append((nxt, orient))
            taken.add(nxt)
            cur = nxt
            steps += 1
            if steps > limit:
                raise ChainTooLong

    chains = _chains(start_edges, taken, walk, bidirectional, flip_back=False)
    chained = taken - before
    if chained:
        visited[np.fromiter(chained, np.int64, len(chained))] = ts
    return chains
