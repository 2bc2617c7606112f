"""The view map's topology and order as Freestyle builds them, on small analytic cases.

Style modules see the view map's topology (where ViewVertices are), the order of its
ViewEdges (which edge starts each chain), the order of the edges around a vertex (which
candidate a chaining iterator meets last) and the ViewEdges' Ids (which Blender's Python
iterators compare). Each case here has an answer worked out by hand from Freestyle's rules.
"""

import numpy as np
import pytest
import trimesh

from conftest import inline, make_scene
from linework.freestyle import chainingiterators as ci
from linework.freestyle.predicates import (
    NotUP1D,
    QuantitativeInvisibilityUP1D,
    TrueUP0D,
    pyBackTVertexUP0D,
    pyVertexNatureUP0D,
)
from linework.freestyle.types import UnaryPredicate0D
from linework.style.context import StyleContext, using_context
from linework.style.elements import Nature
from linework.style.operators import Operators
from linework.viewmap import nature as N
from linework.viewmap.build import _cusps, _majority_visibility, build_viewmap
from linework.viewmap.creation import first_corner, freestyle_order


def chain_qi0(vm, iterator, split=None):
    """Select QI 0, chain both ways (stopping at hidden edges), optionally split; the chains."""
    ctx = StyleContext(vm)
    with using_context(ctx):
        visible = QuantitativeInvisibilityUP1D(0)
        Operators.select(visible)
        Operators.bidirectional_chain(iterator, NotUP1D(visible))
        if split is not None:
            Operators.sequential_split(*split)
    return ctx.chains


# --- smooth lines ------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def smooth_ball():
    ball = trimesh.creation.icosphere(subdivisions=3, radius=1.0)
    return build_viewmap(make_scene([inline(ball, "ball")], eye=(0, -6, 1), smooth=True))


def test_a_closed_smooth_silhouette_opens_where_its_first_face_is(smooth_ball):
    vm = smooth_ball
    # one line, from a ViewVertex to another one at the same point (Freestyle's walk over the
    # faces starts at the first face the line crosses and stops when it comes back there)
    assert vm.n_viewedges == 1
    a, b = vm.ve_vertices[0]
    assert a != b
    assert np.diff(vm.vv_edge_offsets)[[a, b]].tolist() == [1, 1]
    pa = vm.sv_point2d[vm.vv_svertices[a, 0], :2]
    pb = vm.sv_point2d[vm.vv_svertices[b, 0], :2]
    assert np.allclose(pa, pb)
    faces = vm.fe_faces[vm.ve_fedges, 0]
    assert faces[0] == faces.min()
    assert faces[-1] != faces[0]  # the line enters its first face at its start


def test_a_sketchy_chain_turns_back_at_both_ends_of_an_opened_loop(smooth_ball):
    # the edge is chained 3 times: forwards, back from its last vertex, forwards again
    chains = chain_qi0(smooth_ball, ci.pySketchyChainingIterator(3))
    assert [c._edges for c in chains] == [[(0, True), (0, False), (0, True)]]
    assert len(chain_qi0(smooth_ball, ci.ChainSilhouetteIterator())) == 1


class _Camera:
    """Views every point from +z (the view vector of each point points at the viewer)."""

    def view_vectors(self, points):
        return np.tile([0.0, 0.0, 1.0], (len(points), 1))


def test_cusps_need_the_cosine_to_pass_a_tenth_the_other_way():
    # a straight line along x, FEdge i from point i to i + 1, whose normal at its end sets
    # the cosine between (AB × n) and the direction from the eye to cos[i]
    cos = np.array([0.5, 0.05, -0.05, 0.05, -0.05, -0.5, -0.05, 0.05, 0.5])
    m = len(cos)
    points = np.stack([np.arange(m + 1.0), np.zeros(m + 1), np.zeros(m + 1)], axis=1)
    # AB = x: (AB × n) · (0, 0, -1) = -n_y, so n_y = -cos
    normals = np.stack([np.zeros(m), -cos, np.sqrt(1 - cos**2)], axis=1)
    normals = np.r_[normals[:1], normals]  # the first FEdge sums both ends' normals
    fe_v = np.stack([np.arange(m), np.arange(1, m + 1)], axis=1)
    smooth = np.ones(m, bool)
    nature = np.full(m, N.SILHOUETTE)
    cusp = _cusps(_Camera(), points, normals, fe_v, smooth, nature)
    # the state (+) flips where the cosine passes -0.1 (FEdge 5) and back past 0.1 (FEdge 8);
    # the crossings of zero between do not count; the cusp is the FEdge's start
    assert np.nonzero(cusp)[0].tolist() == [5, 8]
    # a line whose cosine stays on one side has none
    calm = np.stack([np.zeros(m + 1), np.full(m + 1, -0.5), np.full(m + 1, np.sqrt(0.75))], 1)
    assert not _cusps(_Camera(), points, calm, fe_v, smooth, nature).any()


# --- sharp lines -------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def square():
    """A unit square (two triangles) seen from straight above: its border, four mesh edges."""
    quad = trimesh.Trimesh([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], [[0, 1, 2], [0, 2, 3]],
                           process=False)  # fmt: skip
    scene = make_scene([inline(quad, "square")], eye=(0.5, 0.5, 3), target=(0.5, 0.5, 0),
                       up=(0, 1, 0))  # fmt: skip
    return build_viewmap(scene)


def test_a_sharp_line_has_a_viewvertex_at_every_mesh_vertex(square):
    vm = square
    assert vm.n_viewedges == 4
    assert np.all(np.diff(vm.ve_offsets) == 1)
    assert np.all(np.diff(vm.vv_edge_offsets) == 2)
    assert np.all(vm.vv_nature & N.NON_T_VERTEX)
    # chaining goes round them: one chain of the four edges
    chains = chain_qi0(vm, ci.ChainSilhouetteIterator())
    assert len(chains) == 1 and len(chains[0]._edges) == 4


def test_sequential_split_starts_a_piece_at_every_mesh_vertex(square):
    # a piece starts at the chain's first point and at every NonTVertex after it, and runs to
    # the chain's end (no back TVertex stops it): 4 pieces of 4, 3, 2 and 1 sides
    split = (pyVertexNatureUP0D(Nature.NON_T_VERTEX), pyBackTVertexUP0D(), 0)
    pieces = chain_qi0(square, ci.ChainSilhouetteIterator(), split)
    lengths = np.sort([p.length_2d for p in pieces])
    assert len(lengths) == 4
    assert lengths / lengths[0] == pytest.approx([1, 2, 3, 4], rel=1e-6)


class _Always(UnaryPredicate0D):
    """A user's predicate (no array form): the operator asks it point by point."""

    def __call__(self, inter):
        return True


@pytest.mark.parametrize("stop", [TrueUP0D(), _Always()], ids=["built-in", "user"])
def test_a_piece_runs_at_least_two_points_before_it_may_stop(square, stop):
    # Freestyle puts the point after a piece's start in it unasked, then asks the stopping
    # predicate from the next one: stopping everywhere gives pieces of two sides (one at the
    # end), one from every NonTVertex
    split = (pyVertexNatureUP0D(Nature.NON_T_VERTEX), stop, 0)
    pieces = chain_qi0(square, ci.ChainSilhouetteIterator(), split)
    lengths = np.array([p.length_2d for p in pieces])
    assert lengths / lengths.min() == pytest.approx([2, 2, 2, 1], rel=1e-6)


def test_first_corner_of_mesh_edges():
    faces = np.array([[0, 1, 2], [2, 1, 3]])
    # edge (1, 2) is corner 1 of face 0 and corner 0 of face 1; (1, 3) is corner 1 of face 1
    edge_faces = np.array([[0, 1], [1, -1], [0, -1]])
    u, w = np.array([2, 3, 0]), np.array([1, 1, 1])
    assert first_corner(faces, edge_faces, u, w).tolist() == [1, 4, 0]


# --- order, Ids, adjacency -------------------------------------------------------------------


def test_freestyle_order_and_ids_of_a_line_with_a_cusp_and_crossings():
    # one line along x through SVertices 0..4, cut before crossings into FEdges P0..P3; a
    # cusp at SVertex 2; crossings cut P0 at 0.5 (SVertex 5) and P2 at 0.3 and 0.7 (6, 7)
    x = np.array([0, 1, 2, 3, 4, 0.5, 2.3, 2.7])
    point2d = np.stack([x, np.zeros(8)], axis=1)
    parent_v = np.array([[0, 1], [1, 2], [2, 3], [3, 4]])
    fe_v = np.array([[0, 5], [5, 1], [1, 2], [2, 6], [6, 7], [7, 3], [3, 4]])
    fe_parent = np.array([0, 0, 1, 2, 2, 2, 3])
    sv_cut = np.array([-1, -1, -1, -1, -1, 0, 2, 2])
    sv_cut_t = np.array([0, 0, 0, 0, 0, 0.5, 0.3, 0.7])
    cusp = np.zeros(8, bool)
    cusp[2] = True
    # ViewEdges: 0→5, 5→2, 2→6, 6→7, 7→4 (given out of order)
    chains = [np.array(c) for c in ([4], [0], [5, 6], [1, 2], [3])]
    order, ids = freestyle_order(chains, fe_v, np.zeros(7, bool), fe_parent, parent_v, sv_cut,
                                 sv_cut_t, cusp, np.zeros((4, 1), np.int64), point2d)  # fmt: skip
    # pass 1 makes the line (1, 0); pass 2 the piece after the cusp, (1, 1); pass 3 cuts P0
    # first (its right end is leftmost): the piece from 5 numbers on from (1, 0), another
    # (1, 1); then P2, farthest crossing first: from 7, (1, 2), then from 6, (1, 3)
    by_start = {0: 1, 5: 3, 2: 4, 6: 0, 7: 2}  # the chains' indices by start SVertex
    assert order.tolist() == [by_start[s] for s in (0, 2, 5, 7, 6)]
    assert ids[[by_start[s] for s in (0, 5, 2, 7, 6)]].tolist() == [
        [1, 0], [1, 1], [1, 1], [1, 2], [1, 3],
    ]  # fmt: skip


@pytest.fixture(scope="module")
def balls():
    front = trimesh.creation.icosphere(subdivisions=3, radius=1.0)
    back = trimesh.creation.icosphere(subdivisions=3, radius=1.5)
    back.apply_translation([1.2, 0, -4.0])
    scene = make_scene([inline(front, "front"), inline(back, "back")], eye=(0, 0, 8),
                       up=(0, 1, 0), smooth=True, width=400, height=300)  # fmt: skip
    return build_viewmap(scene)


def test_edges_around_a_vertex_follow_the_direction_of_their_fedges(balls):
    vm = balls
    assert (vm.vv_nature & N.T_VERTEX).any()
    p2 = vm.sv_point2d[:, :2]
    for v in range(vm.n_viewvertices):
        angles = []
        for e, incoming, _ in vm.edges_around(v):
            fes = vm.ve_fedges[vm.ve_offsets[e] : vm.ve_offsets[e + 1]]
            a, b = vm.fe_vertices[fes[-1] if incoming else fes[0]]
            d = p2[b] - p2[a]  # along the ViewEdge: an incoming edge points at the vertex
            angle = np.arctan2(d[1], d[0])
            angles.append(angle + 2 * np.pi if angle <= 0 else angle)
        assert np.all(np.diff(angles) >= -1e-6), v


def test_ids_name_lines_and_pieces(balls):
    vm = balls
    ids = vm.ve_id
    # one line per ball silhouette (each opened once); the first ViewEdge of each is piece 0
    heads = ids[:, 1] == 0
    assert heads.sum() == 2
    assert heads[:2].all()  # lines first, in the order they were made
    assert len({tuple(r) for r in ids}) <= vm.n_viewedges


def test_sketchy_chaining_takes_an_edge_with_the_current_ones_id_for_it(square):
    vm = build_viewmap(square.scene)
    ctx_chains = chain_qi0(vm, ci.pySketchyChainingIterator(1))
    assert len(ctx_chains) == 1 and len(ctx_chains[0]._edges) == 4  # round the square once
    # give the edge after the first one the first one's Id: the chain takes it for the edge
    # it is on, finds no other way on and turns back, as Blender's iterator does
    start = ctx_chains[0]._edges[0][0]
    after = ctx_chains[0]._edges[1][0]
    vm = build_viewmap(square.scene)  # (the Ids are read once per view map)
    vm.ve_id[after] = vm.ve_id[start]
    chains = chain_qi0(vm, ci.pySketchyChainingIterator(2))
    first = chains[0]._edges
    assert first[0] == (start, True) and after not in [e for e, _ in first[:2]]
    assert first[1][0] == start  # turned back along itself


# --- visibility --------------------------------------------------------------------------------


def test_majority_visibility_takes_an_upper_median_of_the_fedges_looked_at():
    # ViewEdges of 3, 2, 3 and 1 FEdges
    offsets = np.array([0, 3, 5, 8, 9])
    fedges = np.arange(9)
    qi = np.array([2, 0, 0, 1, 2, 0, 1, 2, 4])
    occludee = np.array([5, -1, 5, -1, 3, 7, 7, -1, 2])
    ve_qi, ve_occludee = _majority_visibility(fedges, offsets, qi, occludee)
    # [2, 0, 0]: 0 comes up twice (the half of 3) at the third: QI 0
    # [1, 2]: half of 2 is 1: the first FEdge decides, QI 1
    # [0, 1, 2]: no QI twice, all seen; the smallest with 2 at or below it is 1
    # [4]: 4
    assert ve_qi.tolist() == [0, 1, 1, 4]
    # occludees: 2 of 3 have one (the first's: 5); 0 of the 1 looked at; 2 of 3 (7); 1 of 1
    assert ve_occludee.tolist() == [5, -1, 7, 2]
