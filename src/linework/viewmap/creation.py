"""The order in which Freestyle makes ViewEdges, and the Ids it gives them.

Style modules see this order: ``Operators`` visit the selected ViewEdges in it, so it decides
which edge starts each chain, and chaining iterators match edges by Id. Freestyle builds its
view map in three passes, and each appends to the list of ViewEdges:

1. **Lines.** Per object, first the smooth lines (silhouettes inside faces, suggestive
   contours …), in the order of the first face each one crosses, then the sharp ones, one
   per mesh edge, in the order mesh edges first appear in the faces. Line ``k`` is ViewEdge
   ``(k, 0)``; lines are counted from 1 over the scene, and after each object the count
   skips one.
2. **Cusps.** Each smooth silhouette is cut at its cusps, in order along it; the piece after
   the c-th cusp of line ``k`` is ``(k, c)``.
3. **Crossings.** A sweep line from left to right finds where lines cross in the image; an
   FEdge is cut at its crossings once the sweep has passed it (in the order of the right end
   of the FEdges), farthest crossing first, and every cut appends the piece beyond it. The
   pieces cut out of one piece of pass 2, ``(k, c)``, are numbered on from it, one counter
   for all of them: ``(k, c + 1)``, ``(k, c + 2)`` … in the order they were cut.

So Ids repeat where a line has cusps and crossings: the first crossing after the cusp piece
``(k, 0)`` makes another ``(k, 1)``. Freestyle's chaining iterators compare ViewEdges by Id,
and such twins make them turn back; keeping the Ids keeps that behaviour.
"""

from __future__ import annotations

import numpy as np

# where a ViewEdge starts, along its line
_LINE_START, _AFTER_CUSP, _AFTER_CROSSING = 0, 1, 2


def first_corner(faces, edge_faces, u, w):
    """Where each mesh edge first comes up going round the faces: ``3 * face + corner``.

    Freestyle lists a mesh's edges as its faces bring them, corner ``k`` of a face giving the
    edge to corner ``k + 1``; the sharp lines are made in that order.

    Parameters
    ----------
    faces : ndarray of shape (F, 3)
    edge_faces : ndarray of shape (E, 2)
        The faces on each side of each edge (-1 where none).
    u, w : ndarray of shape (E,)
        The edges' vertices.

    Returns
    -------
    ndarray of shape (E,), int64
        The smallest ``3 * face + corner`` of each edge (``3 F`` for an edge in no face).
    """
    faces = np.asarray(faces, np.int64).reshape(-1, 3)
    edge_faces = np.asarray(edge_faces, np.int64).reshape(-1, 2)
    f = np.maximum(edge_faces, 0)
    corners = faces[f]  # (E, 2, 3)
    following = np.roll(corners, -1, axis=2)
    u, w = np.asarray(u)[:, None, None], np.asarray(w)[:, None, None]
    match = ((corners == u) & (following == w)) | ((corners == w) & (following == u))
    found = match.any(axis=2) & (edge_faces >= 0)
    where = np.where(found, 3 * edge_faces + np.argmax(match, axis=2), 3 * len(faces))
    return where.min(axis=1)


def freestyle_order(chains, fe_v, fe_reversed, fe_parent, parent_v, sv_cut, sv_cut_t, cusp,
                    line_key, point2d):  # fmt: skip
    """Freestyle's order of the ViewEdges and their Ids.

    Parameters
    ----------
    chains : list of ndarray
        Each ViewEdge's FEdges in order along it.
    fe_v : ndarray of shape (M, 2)
        SVertices of each FEdge, oriented along its ViewEdge.
    fe_reversed : ndarray of shape (M,), bool
        FEdges walked against the FEdge they were cut from.
    fe_parent : ndarray of shape (M,)
        The FEdge (before cutting at crossings) each FEdge is a piece of.
    parent_v : ndarray of shape (P, 2)
        SVertices of the FEdges before cutting.
    sv_cut : ndarray of shape (S,)
        For an SVertex made by cutting at a crossing, the FEdge it cut (else -1).
    sv_cut_t : ndarray of shape (S,)
        Where along that FEdge (0 at its first SVertex, 1 at its second).
    cusp : ndarray of shape (S,), bool
    line_key : ndarray of shape (P, k)
        Sort key of the line an FEdge before cutting belongs to (columns from the most
        significant, the first the object's index); lines are ordered by the smallest key of
        their FEdges.
    point2d : ndarray of shape (S, 2)
        Image positions, for the sweep.

    Returns
    -------
    order : ndarray of shape (n,), int64
        ViewEdge indices (into ``chains``) in Freestyle's order.
    ids : ndarray of shape (n, 2), int64
        The Id of each ViewEdge of ``chains`` (not reordered).
    """
    n = len(chains)
    ids = np.zeros((n, 2), np.int64)
    if n == 0:
        return np.zeros(0, np.int64), ids
    first_fe = np.array([c[0] for c in chains], np.int64)
    last_fe = np.array([c[-1] for c in chains], np.int64)
    sv_a, sv_b = fe_v[first_fe, 0], fe_v[last_fe, 1]
    cut_start = sv_cut[sv_a] >= 0
    inner = cut_start | cusp[sv_a]
    # the ViewEdge before each one on its line: the one that ends where it starts
    ends_at = np.full(len(sv_cut), -1, np.int64)
    ends_at[sv_b] = np.arange(n)
    pred = np.where(inner, ends_at[sv_a], -1)
    pred[pred == np.arange(n)] = -1
    succ = np.full(n, -1, np.int64)
    has = pred >= 0
    succ[pred[has]] = np.nonzero(has)[0]

    # lines: walk from each line start; what is left is a ring of cuts, opened at its least
    line_of = np.full(n, -1, np.int64)
    position = np.zeros(n, np.int64)
    lines = []
    succ_list = succ.tolist()
    for start in np.nonzero(~has)[0].tolist() + list(range(n)):
        if line_of[start] >= 0:
            continue
        members, e = [], start
        while e >= 0 and line_of[e] < 0:
            line_of[e] = len(lines)
            position[e] = len(members)
            members.append(e)
            e = succ_list[e]
        lines.append(members)
    n_lines = len(lines)

    # line order: the smallest key of their FEdges (pass 1)
    parent_of_ve = np.concatenate([fe_parent[c] for c in chains])
    line_of_fe = np.repeat(line_of, [len(c) for c in chains])  # in the order of chains
    key = np.asarray(line_key)
    key = key.reshape(len(key), -1)
    cols = [key[parent_of_ve, j] for j in range(key.shape[1])]
    by = np.lexsort((*reversed(cols), line_of_fe))
    first_of_line = np.r_[True, line_of_fe[by][1:] != line_of_fe[by][:-1]]
    line_first_key = [col[by][first_of_line] for col in cols]  # one per line, by line index
    line_rank = np.empty(n_lines, np.int64)
    line_rank[np.lexsort((np.arange(n_lines), *reversed(line_first_key)))] = np.arange(n_lines)

    # pass 2: pieces after cusps, numbered along their line
    kind = np.where(~has, _LINE_START, np.where(cut_start, _AFTER_CROSSING, _AFTER_CUSP))
    cusp_piece = np.zeros(n, np.int64)  # the c of the pass-2 piece each ViewEdge lies in
    kind_list = kind.tolist()
    for members in lines:
        c = 0
        for e in members:
            if kind_list[e] == _AFTER_CUSP:
                c += 1
            cusp_piece[e] = c

    # pass 3: the order of the cuts. An FEdge is cut once the sweep passes its right end
    # (ties: the FEdge made first, along its line), its farthest crossing first
    sweep = np.empty(len(point2d), np.int64)
    sweep[np.lexsort((point2d[:, 1], point2d[:, 0]))] = np.arange(len(point2d))
    lengths = [len(c) for c in chains]
    within = np.concatenate([np.arange(k) for k in lengths])
    fe_rank = np.empty(len(within), np.int64)
    fe_rank[np.lexsort((within, np.repeat(position, lengths), line_rank[line_of_fe]))] = np.arange(
        len(within)
    )
    made = np.full(len(parent_v), np.iinfo(np.int64).max)
    np.minimum.at(made, parent_of_ve, fe_rank)
    cuts = np.nonzero(kind == _AFTER_CROSSING)[0]
    cut_fe = sv_cut[sv_a[cuts]]
    right_end = np.maximum(sweep[parent_v[cut_fe, 0]], sweep[parent_v[cut_fe, 1]])
    along = np.where(fe_reversed[first_fe[cuts]], 1.0 - sv_cut_t[sv_a[cuts]],
                     sv_cut_t[sv_a[cuts]])  # fmt: skip
    cut_order = cuts[np.lexsort((-along, made[cut_fe], right_end))]

    # Ids: (line, cusp piece), then one counter per cusp piece for the pieces cut from it.
    # Lines are counted from 1 over the whole scene, and each object uses up one number more
    ids[:, 0] = line_rank[line_of] + 1 + line_first_key[0][line_of]
    ids[:, 1] = cusp_piece
    counter = {}
    for e in cut_order.tolist():
        k = (int(line_of[e]), int(cusp_piece[e]))
        counter[k] = counter.get(k, 0) + 1
        ids[e, 1] = cusp_piece[e] + counter[k]

    heads = np.nonzero(kind == _LINE_START)[0]
    heads = heads[np.argsort(line_rank[line_of[heads]], kind="stable")]
    after_cusps = np.nonzero(kind == _AFTER_CUSP)[0]
    after_cusps = after_cusps[np.lexsort((position[after_cusps], line_rank[line_of[after_cusps]]))]
    order = np.concatenate([heads, after_cusps, cut_order]).astype(np.int64)
    return order, ids
