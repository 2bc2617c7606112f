"""Light views over the view map for the style API: SVertex, FEdge, ViewVertex, ViewEdge …

Each view holds the :class:`~linework.viewmap.viewmap.ViewMap` and an index into its arrays;
nothing is copied. Two views of the same element compare equal. The classes carry Freestyle's
names because style modules use them; their members follow Blender 5.0's API.
"""

from __future__ import annotations

from functools import cached_property

import numpy as np

from linework.style.vector import Vector
from linework.viewmap import nature as N


class Id:
    """A pair of integers identifying an element, ordered lexicographically."""

    __slots__ = ("first", "second")

    def __init__(self, first=0, second=0):
        if isinstance(first, Id):
            first, second = first.first, first.second
        self.first = int(first)
        self.second = int(second)

    def _key(self):
        return (self.first, self.second)

    def __eq__(self, other):
        return isinstance(other, Id) and self._key() == other._key()

    def __ne__(self, other):
        return not self == other

    def __lt__(self, other):
        return self._key() < other._key()

    def __le__(self, other):
        return self._key() <= other._key()

    def __gt__(self, other):
        return self._key() > other._key()

    def __ge__(self, other):
        return self._key() >= other._key()

    def __hash__(self):
        return hash(self._key())

    def __repr__(self):
        return f"Id({self.first}, {self.second})"


class Nature(int):
    """Vertex and edge natures as an ``int`` with named bits (Freestyle's values)."""

    def __and__(self, other):
        return Nature(int(self) & int(other))

    __rand__ = __and__

    def __or__(self, other):
        return Nature(int(self) | int(other))

    __ror__ = __or__

    def __xor__(self, other):
        return Nature(int(self) ^ int(other))

    def __invert__(self):
        return Nature(~int(self) & 0xFFFF)

    def __repr__(self):
        names = N.nature_names(self)
        return "Nature(" + ("|".join(names) if names else str(int(self))) + ")"


for _name in ("POINT", "S_VERTEX", "VIEW_VERTEX", "NON_T_VERTEX", "T_VERTEX", "CUSP", "NO_FEATURE",
              "SILHOUETTE", "BORDER", "CREASE", "RIDGE", "VALLEY", "SUGGESTIVE_CONTOUR",
              "MATERIAL_BOUNDARY", "EDGE_MARK", "INTERSECTION"):  # fmt: skip
    setattr(Nature, _name, Nature(getattr(N, _name)))
del _name


class Material:
    """A surface material as Freestyle exposes it (colours are RGBA Vectors)."""

    def __init__(self, material=None):
        from linework.scene.scene import Material as SceneMaterial

        self._m = material if material is not None else SceneMaterial()

    diffuse = property(lambda self: Vector(self._m.diffuse))
    specular = property(lambda self: Vector(self._m.specular))
    ambient = property(lambda self: Vector(self._m.ambient))
    emission = property(lambda self: Vector(self._m.emission))
    line = property(lambda self: Vector(self._m.line))
    shininess = property(lambda self: float(self._m.shininess))
    priority = property(lambda self: int(self._m.priority))
    name = property(lambda self: self._m.name)

    def __eq__(self, other):
        return isinstance(other, Material) and self._m == other._m

    def __hash__(self):
        return hash(self._m)


# --- bases ---------------------------------------------------------------------------------


class Interface0D:
    """Base of every 0D element (a point of a line)."""

    @property
    def name(self):
        return type(self).__name__

    @property
    def point_2d(self):
        return Vector((self.projected_x, self.projected_y, self.projected_z))

    @property
    def projected_x(self):
        return float(self._p2()[0])

    @property
    def projected_y(self):
        return float(self._p2()[1])

    @property
    def projected_z(self):
        return float(self._p2()[2])

    @property
    def nature(self):
        return Nature(N.POINT)

    @property
    def id(self):
        raise NotImplementedError(f"{type(self).__name__} does not define id")

    @property
    def point_3d(self):
        raise NotImplementedError(f"{type(self).__name__} does not define point_3d")

    def get_fedge(self, inter):
        """The FEdge joining this point and ``inter`` (None when there is none)."""
        a, b = _svertices_of(self), _svertices_of(inter)
        vm = getattr(self, "_vm", None) or getattr(inter, "_vm", None)
        if vm is None:
            return None
        for sa in a:
            for sb in b:
                fe = graph(vm).fedge_between(sa, sb)
                if fe is not None:
                    return FEdge.make(vm, fe)
        return None


class Interface1D:
    """Base of every 1D element (a piece of line)."""

    @property
    def name(self):
        return type(self).__name__

    @property
    def time_stamp(self):
        return 0

    @property
    def id(self):
        raise NotImplementedError(f"{type(self).__name__} does not define id")

    @property
    def nature(self):
        raise NotImplementedError(f"{type(self).__name__} does not define nature")

    @property
    def length_2d(self):
        raise NotImplementedError(f"{type(self).__name__} does not define length_2d")

    def vertices_begin(self):
        from linework.style.iterators import Interface0DIterator

        return Interface0DIterator(self._vertex_sequence())

    def vertices_end(self):
        from linework.style.iterators import Interface0DIterator

        return Interface0DIterator(self._vertex_sequence(), at_end=True)

    def points_begin(self, t=0.0):
        from linework.style.iterators import Interface0DIterator

        return Interface0DIterator(self._point_sequence(t))

    def points_end(self, t=0.0):
        from linework.style.iterators import Interface0DIterator

        return Interface0DIterator(self._point_sequence(t), at_end=True)

    def __iter__(self):
        return iter(self._vertex_sequence().items())

    def _point_sequence(self, t):
        return self._vertex_sequence()


# --- per-view-map graph helpers -----------------------------------------------------------


class _Graph:
    """Lookups derived once per view map: SVertex incidence, SVertex → ViewVertex."""

    def __init__(self, vm):
        self.vm = vm
        n_sv = vm.n_svertices
        fv = vm.fe_vertices
        inc = fv.ravel()
        order = np.argsort(inc, kind="stable")
        self.inc_ptr = np.r_[0, np.cumsum(np.bincount(inc, minlength=n_sv))].astype(np.int64)
        self.inc_fe = (order // 2).astype(np.int64)
        self.vv_of_sv = np.full(n_sv, -1, np.int64)
        svs = vm.vv_svertices
        for col in (1, 0):  # the front SVertex wins
            ok = svs[:, col] >= 0
            self.vv_of_sv[svs[ok, col]] = np.nonzero(ok)[0]
        # position of each FEdge inside its ViewEdge
        self.fe_rank = np.empty(vm.n_fedges, np.int64)
        self.fe_rank[vm.ve_fedges] = np.arange(vm.n_fedges) - np.repeat(
            vm.ve_offsets[:-1], np.diff(vm.ve_offsets)
        )

    def fedges_of(self, sv):
        return self.inc_fe[self.inc_ptr[sv] : self.inc_ptr[sv + 1]]

    def fedge_between(self, a, b):
        fv = self.vm.fe_vertices
        for fe in self.fedges_of(a):
            if (fv[fe, 0] == a and fv[fe, 1] == b) or (fv[fe, 0] == b and fv[fe, 1] == a):
                return int(fe)
        return None


def graph(vm):
    g = vm.__dict__.get("_style_graph")
    if g is None:
        g = _Graph(vm)
        vm.__dict__["_style_graph"] = g
    return g


def _svertices_of(p):
    if isinstance(p, SVertex):
        return [p._i]
    if isinstance(p, ViewVertex):
        return [s for s in p._vm.vv_svertices[p._i].tolist() if s >= 0]
    a = getattr(p, "first_svertex", None)
    b = getattr(p, "second_svertex", None)
    return [s._i for s in (a, b) if s is not None]


def _shape_id(vm, shape_index):
    objects = vm.scene.objects
    return objects[shape_index].id if 0 <= shape_index < len(objects) else shape_index


# --- 0D ------------------------------------------------------------------------------------


class _ElementView:
    """An element of the view map as (view map, index): equal when both are equal.

    ``_family`` is the class whose instances compare with each other (a TVertex equals the
    ViewVertex of the same index); ``_tag`` keeps hashes of different families apart.
    """

    __slots__ = ()
    _family = None
    _tag = ""

    def __init__(self, vm=None, index=0):
        self._vm = vm
        self._i = int(index)

    def __eq__(self, other):
        return isinstance(other, self._family) and other._vm is self._vm and other._i == self._i

    def __hash__(self):
        return hash((id(self._vm), self._tag, self._i))

    def __repr__(self):
        return f"{type(self).__name__}({self._i})"


class SVertex(_ElementView, Interface0D):
    """A point of a feature line, in 3D and 2D."""

    __slots__ = ("_vm", "_i")

    _tag = "sv"

    def _p2(self):
        return self._vm.sv_point2d[self._i]

    def __eq__(self, other):
        return isinstance(other, SVertex) and other._vm is self._vm and other._i == self._i

    def __hash__(self):
        return hash((id(self._vm), self._i))

    def __repr__(self):
        return f"SVertex({self._i})"

    @property
    def id(self):
        return Id(_shape_id(self._vm, int(self._vm.sv_shape[self._i])), self._i)

    @property
    def point_3d(self):
        """The point in camera coordinates, as Freestyle gives it."""
        return Vector(self._vm.sv_point_camera[self._i])

    @property
    def point_world(self):
        """The point in world (scene) coordinates (linework's addition)."""
        return Vector(self._vm.sv_point3d[self._i])

    @property
    def nature(self):
        vv = graph(self._vm).vv_of_sv[self._i]
        extra = int(self._vm.vv_nature[vv]) if vv >= 0 else 0
        return Nature(N.S_VERTEX | extra)

    @property
    def normals(self):
        """Normals of the surfaces at this point (one per distinct adjacent face normal)."""
        vm = self._vm
        out, seen = [], set()
        for fe in graph(vm).fedges_of(self._i):
            for face in vm.fe_faces[fe]:
                if face >= 0 and not vm.fe_smooth[fe]:
                    n = tuple(np.round(vm.scene.mesh.face_normals[face], 12))
                    if n not in seen:
                        seen.add(n)
                        out.append(Vector(vm.scene.mesh.face_normals[face]))
        if not out:
            out.append(Vector(vm.sv_normal[self._i]))
        return out

    @property
    def normals_size(self):
        return len(self.normals)

    def add_normal(self, normal):
        raise AttributeError("the normals of a view-map SVertex are read-only")

    def add_fedge(self, fedge):
        raise AttributeError("the FEdges of a view-map SVertex are read-only")

    @property
    def viewvertex(self):
        vv = graph(self._vm).vv_of_sv[self._i]
        return ViewVertex.make(self._vm, vv) if vv >= 0 else None

    @property
    def curvatures(self):
        """(K1, e1, K2, e2, Kr, er, dKr) where the view map has curvature, else None.

        K1 ≥ K2 are the principal curvatures with directions e1, e2; Kr is the radial
        curvature, along er, the view direction projected into the tangent plane (DeCarlo
        et al.). dKr, its derivative along er, is not kept per SVertex and is reported as 0.
        """
        vm = self._vm
        k = getattr(vm, "sv_curvature", None)
        if k is None or not np.all(np.isfinite(k[self._i])):
            return None
        k1, k2 = (float(x) for x in k[self._i])
        e1, e2 = vm.sv_principal_directions[self._i]
        n = vm.sv_normal[self._i]
        w = vm.camera.view_vectors(vm.sv_point3d[self._i][None])[0]
        w = w - np.dot(w, n) * n
        length = float(np.linalg.norm(w))
        er = w / length if length > 0 else e1
        c = float(np.dot(er, e1))
        kr = k1 * c * c + k2 * (1.0 - c * c)
        return (k1, Vector(e1), k2, Vector(e2), kr, Vector(er), 0.0)

    @property
    def shape_index(self):
        return int(self._vm.sv_shape[self._i])


class ViewVertex(_ElementView, Interface0D):
    """A vertex of the view-map graph, where ViewEdges end."""

    __slots__ = ("_vm", "_i")

    _tag = "vv"

    @staticmethod
    def make(vm, index):
        if vm.vv_nature[index] & N.T_VERTEX:
            return TVertex(vm, index)
        return NonTVertex(vm, index)

    def _sv(self):
        return int(self._vm.vv_svertices[self._i, 0])

    def _p2(self):
        return self._vm.sv_point2d[self._sv()]

    @property
    def id(self):
        return Id(_shape_id(self._vm, int(self._vm.sv_shape[self._sv()])), self._sv())

    @property
    def point_3d(self):
        return Vector(self._vm.sv_point_camera[self._sv()])

    @property
    def nature(self):
        return Nature(int(self._vm.vv_nature[self._i]))

    def _around(self):
        return self._vm.edges_around(self._i)

    def edges_begin(self):
        from linework.style.iterators import orientedViewEdgeIterator

        return orientedViewEdgeIterator(self._vm, self._around())

    def edges_end(self):
        from linework.style.iterators import orientedViewEdgeIterator

        return orientedViewEdgeIterator(self._vm, self._around(), at_end=True)

    def edges_iterator(self, edge):
        from linework.style.iterators import orientedViewEdgeIterator

        around = self._around()
        start = next((k for k, (e, _, _) in enumerate(around) if e == edge._i), 0)
        return orientedViewEdgeIterator(self._vm, around, start=start)


class NonTVertex(ViewVertex):
    """Lines meeting at a point of the surface (or a cusp, or the start of a loop)."""

    @property
    def svertex(self):
        return SVertex(self._vm, self._sv())


class TVertex(ViewVertex):
    """Two lines crossing in the image, one in front of the other."""

    @property
    def front_svertex(self):
        return SVertex(self._vm, int(self._vm.vv_svertices[self._i, 0]))

    @property
    def back_svertex(self):
        return SVertex(self._vm, int(self._vm.vv_svertices[self._i, 1]))

    def get_svertex(self, fedge):
        """The SVertex of this TVertex that lies on ``fedge``."""
        fv = self._vm.fe_vertices[fedge._i]
        for s in self._vm.vv_svertices[self._i]:
            if s in fv:
                return SVertex(self._vm, int(s))
        return None

    def get_mate(self, viewedge):
        """The ViewEdge that continues ``viewedge``'s line through this vertex.

        An edge that meets the vertex on both lines (a piece of a line that crosses itself
        here) is taken on the front line, as Freestyle does.
        """
        around = self._around()
        mine = {s for e, _, s in around if e == viewedge._i}
        if not mine:
            return None
        front = int(self._vm.vv_svertices[self._i, 0])
        s0 = front if front in mine else next(iter(mine))
        for e, _, s in around:
            if s == s0 and e != viewedge._i:
                return ViewEdge(self._vm, e)
        return None


# --- 1D ------------------------------------------------------------------------------------


class _SVertexSequence:
    """SVertex ids of a line, materialised as views on demand."""

    def __init__(self, vm, ids):
        self.vm = vm
        self.ids = np.asarray(ids, np.int64)

    def __len__(self):
        return len(self.ids)

    def item(self, k):
        return SVertex(self.vm, int(self.ids[k]))

    def items(self):
        return [SVertex(self.vm, int(i)) for i in self.ids]

    @cached_property
    def abscissa(self):
        p = self.vm.sv_point2d[self.ids, :2]
        return np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1))]


class FEdge(_ElementView, Interface1D):
    """A segment of feature line between two SVertices."""

    __slots__ = ("_vm", "_i")

    _tag = "fe"

    @staticmethod
    def make(vm, index):
        return FEdgeSmooth(vm, index) if vm.fe_smooth[index] else FEdgeSharp(vm, index)

    def _vertex_sequence(self):
        return _SVertexSequence(self._vm, self._vm.fe_vertices[self._i])

    @property
    def id(self):
        return Id(
            _shape_id(self._vm, int(self._vm.sv_shape[self._vm.fe_vertices[self._i, 0]])), self._i
        )

    @property
    def nature(self):
        return Nature(int(self._vm.fe_nature[self._i]))

    @property
    def first_svertex(self):
        return SVertex(self._vm, int(self._vm.fe_vertices[self._i, 0]))

    @property
    def second_svertex(self):
        return SVertex(self._vm, int(self._vm.fe_vertices[self._i, 1]))

    def __getitem__(self, k):
        return (self.first_svertex, self.second_svertex)[k]

    @property
    def length_2d(self):
        p = self._vm.sv_point2d[self._vm.fe_vertices[self._i], :2]
        return float(np.linalg.norm(p[1] - p[0]))

    @property
    def is_smooth(self):
        return bool(self._vm.fe_smooth[self._i])

    @property
    def viewedge(self):
        return ViewEdge(self._vm, int(self._vm.fe_viewedge[self._i]))

    def _neighbour(self, step):
        vm = self._vm
        ve = int(vm.fe_viewedge[self._i])
        rank = int(graph(vm).fe_rank[self._i]) + step
        lo, hi = vm.ve_offsets[ve], vm.ve_offsets[ve + 1]
        if 0 <= rank < hi - lo:
            return FEdge.make(vm, int(vm.ve_fedges[lo + rank]))
        return None

    @property
    def next_fedge(self):
        return self._neighbour(1)

    @property
    def previous_fedge(self):
        return self._neighbour(-1)

    def _face(self, side):
        return int(self._vm.fe_faces[self._i, side])

    def _material_index(self, side):
        face = self._face(side)
        if face < 0:
            face = self._face(1 - side)
        return int(self._vm.scene.mesh.face_material[face]) if face >= 0 else 0

    def _material(self, side):
        return Material(self._vm.scene.materials[self._material_index(side)])

    def _normal(self, side):
        face = self._face(side)
        if face < 0:
            face = self._face(1 - side)
        return Vector(self._vm.scene.mesh.face_normals[face]) if face >= 0 else Vector((0, 0, 0))


class FEdgeSharp(FEdge):
    """An FEdge on a mesh edge, with a face on each side."""

    normal_left = property(lambda self: self._normal(0))
    normal_right = property(lambda self: self._normal(1))
    material_index_left = property(lambda self: self._material_index(0))
    material_index_right = property(lambda self: self._material_index(1))
    material_left = property(lambda self: self._material(0))
    material_right = property(lambda self: self._material(1))
    face_mark_left = property(lambda self: False)
    face_mark_right = property(lambda self: False)


class FEdgeSmooth(FEdge):
    """An FEdge interpolated inside one face."""

    normal = property(lambda self: self._normal(0))
    material_index = property(lambda self: self._material_index(0))
    material = property(lambda self: self._material(0))
    face_mark = property(lambda self: False)


class ViewEdge(_ElementView, Interface1D):
    """A run of FEdges of one nature and one visibility between two ViewVertices.

    Its ``id`` is Freestyle's (line, piece), which repeats where a line has cusps and
    crossings (:mod:`linework.viewmap.creation`).
    """

    __slots__ = ("_vm", "_i")

    _tag = "ve"

    def _fedges(self):
        vm = self._vm
        return vm.ve_fedges[vm.ve_offsets[self._i] : vm.ve_offsets[self._i + 1]]

    def _vertex_sequence(self):
        return _SVertexSequence(self._vm, self._vm.viewedge_svertices(self._i))

    @property
    def id(self):
        ids = getattr(self._vm, "ve_id", None)
        if ids is not None:
            return Id(int(ids[self._i, 0]), int(ids[self._i, 1]))
        return Id(_shape_id(self._vm, int(self._vm.ve_shape[self._i])), self._i)

    @property
    def nature(self):
        return Nature(int(self._vm.ve_nature[self._i]))

    @property
    def qi(self):
        return int(self._vm.ve_qi[self._i])

    @property
    def length_2d(self):
        return float(self._vm.viewedge_lengths2d[self._i])

    @property
    def time_stamp(self):
        return int(self._vm.ve_time_stamp[self._i])

    @property
    def chaining_time_stamp(self):
        return int(self._vm.ve_time_stamp[self._i])

    @chaining_time_stamp.setter
    def chaining_time_stamp(self, value):
        self._vm.ve_time_stamp[self._i] = int(value)

    @property
    def first_fedge(self):
        return FEdge.make(self._vm, int(self._fedges()[0]))

    @property
    def last_fedge(self):
        return FEdge.make(self._vm, int(self._fedges()[-1]))

    @property
    def first_viewvertex(self):
        return ViewVertex.make(self._vm, int(self._vm.ve_vertices[self._i, 0]))

    @property
    def last_viewvertex(self):
        return ViewVertex.make(self._vm, int(self._vm.ve_vertices[self._i, 1]))

    @property
    def is_closed(self):
        a, b = self._vm.ve_vertices[self._i]
        return bool(a == b)

    @property
    def viewshape(self):
        return ViewShape(self._vm, int(self._vm.ve_shape[self._i]))

    @property
    def occludee(self):
        s = int(self._vm.ve_occludee[self._i])
        return ViewShape(self._vm, s) if s >= 0 else None

    @property
    def occluders(self):
        return [ViewShape(self._vm, int(s)) for s in self._vm.occluders_of(self._i)]

    def update_fedges(self):
        """Freestyle re-links FEdges to their ViewEdge here; linework's links never go stale."""

    @property
    def shape_index(self):
        return int(self._vm.ve_shape[self._i])


class SShape:
    """The geometry of one object (Freestyle's SShape), as far as style modules see it."""

    def __init__(self, vm=None, index=0):
        self._vm = vm
        self._i = int(index)

    @property
    def id(self):
        return Id(_shape_id(self._vm, self._i), 0)

    @property
    def name(self):
        return self._vm.scene.objects[self._i].name

    def bbox(self):
        from linework.style.iterators import BBox

        o = self._vm.scene.objects[self._i]
        faces = self._vm.scene.mesh.faces[o.face_start : o.face_stop]
        v = self._vm.scene.mesh.vertices[np.unique(faces)]
        return BBox(Vector(v.min(0)), Vector(v.max(0)))

    compute_bbox = bbox

    @property
    def vertices(self):
        return [SVertex(self._vm, int(i)) for i in np.nonzero(self._vm.sv_shape == self._i)[0]]

    @property
    def edges(self):
        shape_of_fe = self._vm.sv_shape[self._vm.fe_vertices[:, 0]]
        return [FEdge.make(self._vm, int(i)) for i in np.nonzero(shape_of_fe == self._i)[0]]

    def add_edge(self, edge):
        raise AttributeError("view-map shapes are read-only")

    add_vertex = add_edge


class ViewShape(_ElementView):
    """The lines of one object."""

    __slots__ = ("_vm", "_i")

    _tag = "vs"

    def __repr__(self):
        return f"ViewShape({self.name!r})"

    @property
    def id(self):
        return Id(_shape_id(self._vm, self._i), 0)

    @property
    def name(self):
        return self._vm.scene.objects[self._i].name

    @property
    def library_path(self):
        return None

    @property
    def importance(self):
        return float(self._vm.scene.objects[self._i].importance)

    @property
    def sshape(self):
        return SShape(self._vm, self._i)

    @property
    def edges(self):
        return [ViewEdge(self._vm, int(i)) for i in np.nonzero(self._vm.ve_shape == self._i)[0]]

    @property
    def vertices(self):
        vv = np.unique(self._vm.ve_vertices[self._vm.ve_shape == self._i].ravel())
        return [ViewVertex.make(self._vm, int(i)) for i in vv]

    def add_edge(self, edge):
        raise AttributeError("view-map shapes are read-only")

    add_vertex = add_edge


for _cls in (SVertex, ViewVertex, FEdge, ViewEdge, ViewShape):
    _cls._family = _cls
del _cls
