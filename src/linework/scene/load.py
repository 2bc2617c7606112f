"""Reading scene files (JSON, as the Blender reference recorder reads them) and mesh files.

A scene file::

    {"objects": [{"mesh": "models/torus.obj", "name": "torus", "id": 3,
                  "transform": [[...4x4, row-major...]], "importance": 1.0,
                  "edge_marks": [[i, j], ...]}],
     "camera": {"eye": [..], "target": [..], "up": [..], "fov": 40.0,
                "ortho_scale": null, "near": 0.01, "far": 1000.0},
     "width": 800, "height": 600,
     "freestyle": {"smooth": true, "crease_angle": 134.43, ...}}

Mesh paths are relative to the scene file. A bare mesh file is a scene of one object with a
camera that frames it from a three-quarter view.
"""

from __future__ import annotations

import json
import math
import os
import re
import time
import warnings

import numpy as np

from linework.errors import SceneError
from linework.scene.camera import Camera, framing_camera
from linework.scene.mesh import Mesh
from linework.scene.scene import LineOptions, Material, Scene, SceneObject

MESH_SUFFIXES = (".obj", ".ply", ".stl", ".off", ".gltf", ".glb")
SCENE_KEYS = {"objects", "camera", "width", "height", "freestyle"}
OBJECT_KEYS = {"mesh", "name", "id", "transform", "importance", "edge_marks"}
CAMERA_KEYS = {"eye", "target", "up", "fov", "ortho_scale", "near", "far"}
CAMERA_OVERRIDES = {"eye", "target", "up", "fov", "ortho_scale"}


def load_scene(path=None, overrides=None):
    """Load a scene file, a bare mesh file, or (``path=None``) the built-in demo scene.

    Parameters
    ----------
    path : str or None
    overrides : dict, optional
        Command-line values that replace the file's: camera keys (``eye``, ``target``,
        ``up``, ``fov``, ``ortho_scale``), ``width``, ``height`` and any
        :class:`LineOptions` field. ``None`` values are ignored.

    Returns
    -------
    Scene
    """
    overrides = {k: v for k, v in (overrides or {}).items() if v is not None}
    start = time.perf_counter()
    if path is None:
        from linework.scene.demo import demo_scene_spec

        spec, base = demo_scene_spec(), None
        source = "<demo>"
    elif str(path).lower().endswith(".json"):
        spec, base = _read_json(path), os.path.dirname(os.path.abspath(path))
        source = str(path)
    elif str(path).lower().endswith(MESH_SUFFIXES):
        spec = {"objects": [{"mesh": os.path.abspath(path), "name": _stem(path)}]}
        base, source = None, str(path)
    else:
        raise SceneError(f"{path}: not a scene (.json) or mesh file ({', '.join(MESH_SUFFIXES)})")
    scene = scene_from_spec(spec, base, overrides, source=source)
    scene.timings["load"] = time.perf_counter() - start
    return scene


def _stem(path):
    return os.path.splitext(os.path.basename(str(path)))[0]


def _read_json(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except FileNotFoundError:
        raise SceneError(f"{path}: no such file") from None
    except IsADirectoryError:
        raise SceneError(f"{path}: is a folder, not a scene file") from None
    except json.JSONDecodeError as exc:
        raise SceneError(f"{path}: line {exc.lineno}: invalid JSON: {exc.msg}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise SceneError(f"{path}: cannot read: {exc}") from None


def _check_keys(where, got, allowed):
    unknown = sorted(set(got) - allowed)
    if unknown:
        raise SceneError(
            f"{where}: unknown key {unknown[0]!r} (expected one of {', '.join(sorted(allowed))})"
        )


def _number(where, value, kind=float):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise SceneError(f"{where}: expected a number, got {value!r}")
    if not math.isfinite(value):
        raise SceneError(f"{where}: expected a finite number, got {value!r}")
    if kind is int:
        if int(value) != value:
            raise SceneError(f"{where}: expected an integer, got {value!r}")
        return int(value)
    return float(value)


def _vector(where, value, n=3):
    if not isinstance(value, (list, tuple)) or len(value) != n:
        raise SceneError(f"{where}: expected a list of {n} numbers, got {value!r}")
    return tuple(_number(f"{where}[{i}]", v) for i, v in enumerate(value))


def scene_from_spec(spec, base=None, overrides=None, source=""):
    """Build a :class:`Scene` from a parsed scene dictionary.

    Parameters
    ----------
    spec : dict
    base : str or None
        Folder that relative mesh paths are resolved against.
    overrides : dict, optional
        As for :func:`load_scene`.
    source : str
        Name used in error messages.
    """
    overrides = dict(overrides or {})
    where = source or "scene"
    if not isinstance(spec, dict):
        raise SceneError(f"{where}: a scene file must hold a JSON object")
    _check_keys(where, spec, SCENE_KEYS)
    objects_spec = spec.get("objects")
    if not isinstance(objects_spec, list) or not objects_spec:
        raise SceneError(f"{where}: 'objects' must be a non-empty list")

    options = _options(where, spec.get("freestyle", {}), overrides)

    vertices, faces, face_obj, face_mat = [], [], [], []
    objects, materials, marks = [], [], []
    material_index = {}
    n_vertices = n_faces = 0
    used_ids = set()
    for i, ospec in enumerate(objects_spec):
        owhere = f"{where}: objects[{i}]"
        if not isinstance(ospec, dict):
            raise SceneError(f"{owhere}: expected an object")
        _check_keys(owhere, ospec, OBJECT_KEYS)
        if "mesh" not in ospec:
            raise SceneError(f"{owhere}: missing key 'mesh'")
        mesh_path = ospec["mesh"]
        if isinstance(mesh_path, dict):
            v, f, fm_names, mats = _inline_mesh(owhere, mesh_path)
        else:
            if not isinstance(mesh_path, str):
                raise SceneError(f"{owhere}.mesh: expected a file path")
            full = mesh_path if base is None else os.path.join(base, mesh_path)
            v, f, fm_names, mats = read_mesh_file(full)
        name = ospec.get("name", _stem(mesh_path) if isinstance(mesh_path, str) else f"object{i}")
        if not isinstance(name, str):
            raise SceneError(f"{owhere}.name: expected a string")
        oid = _number(f"{owhere}.id", ospec["id"], int) if "id" in ospec else i
        if oid in used_ids:
            raise SceneError(f"{owhere}.id: id {oid} is used by another object")
        used_ids.add(oid)
        importance = _number(f"{owhere}.importance", ospec.get("importance", 1.0))
        if "transform" in ospec:
            v = _apply_transform(f"{owhere}.transform", ospec["transform"], v)
        for m in mats:
            if m.name not in material_index:
                material_index[m.name] = len(materials)
                materials.append(m)
        local = np.array([material_index[mats[k].name] for k in range(len(mats))], np.int32)
        face_mat.append(local[fm_names] if len(local) else np.zeros(len(f), np.int32))
        if "edge_marks" in ospec:
            marks.append(
                _edge_marks(f"{owhere}.edge_marks", ospec["edge_marks"], len(v)) + n_vertices
            )
        objects.append(
            SceneObject(
                name=name,
                id=oid,
                importance=importance,
                face_start=n_faces,
                face_stop=n_faces + len(f),
                vertex_start=n_vertices,
                source=str(mesh_path) if isinstance(mesh_path, str) else "<inline>",
            )
        )
        vertices.append(v)
        faces.append(f + n_vertices)
        face_obj.append(np.full(len(f), i, np.int32))
        n_vertices += len(v)
        n_faces += len(f)
    if not materials:
        materials.append(Material())

    mesh = Mesh(
        np.concatenate(vertices),
        np.concatenate(faces),
        np.concatenate(face_obj),
        np.concatenate(face_mat),
    )
    camera = _camera(where, spec, overrides, mesh)
    edge_marks = np.concatenate(marks) if marks else np.zeros((0, 2), np.int64)
    return Scene(mesh, objects, materials, camera, options, edge_marks, source=source)


def _options(where, fs, overrides):
    if not isinstance(fs, dict):
        raise SceneError(f"{where}: 'freestyle' must be an object")
    keys = set(LineOptions.keys())
    _check_keys(f"{where}: freestyle", fs, keys)
    values = {}
    defaults = LineOptions()
    for key in keys:
        value = overrides.get(key, fs.get(key))
        if value is None:
            continue
        default = getattr(defaults, key)
        if isinstance(default, bool):
            if not isinstance(value, bool):
                raise SceneError(f"{where}: freestyle.{key}: expected true or false, got {value!r}")
        else:
            value = _number(f"{where}: freestyle.{key}", value)
        values[key] = value
    if not 0 <= values.get("crease_angle", 134.43) <= 180:
        raise SceneError(f"{where}: freestyle.crease_angle must be between 0 and 180 degrees")
    if values.get("sphere_radius", 1.0) < 0:
        raise SceneError(f"{where}: freestyle.sphere_radius must not be negative")
    return LineOptions(**values)


def _camera(where, spec, overrides, mesh):
    cam = spec.get("camera")
    width = overrides.get("width", spec.get("width", 800))
    height = overrides.get("height", spec.get("height", 600))
    width = _number(f"{where}: width", width, int)
    height = _number(f"{where}: height", height, int)
    if width < 1 or height < 1 or width > 65536 or height > 65536:
        raise SceneError(f"{where}: image size {width}x{height} is out of range (1 to 65536)")
    if cam is None:
        framed = framing_camera(mesh.bounds, width, height, overrides.get("fov", 40.0))
        cam = {
            "eye": list(framed.eye),
            "target": list(framed.target),
            "up": list(framed.up),
            "fov": framed.fov,
            "near": framed.near,
            "far": framed.far,
        }
    if not isinstance(cam, dict):
        raise SceneError(f"{where}: 'camera' must be an object")
    _check_keys(f"{where}: camera", cam, CAMERA_KEYS)
    cam = dict(cam)
    for key in CAMERA_OVERRIDES:
        if key in overrides:
            cam[key] = list(overrides[key]) if key in ("eye", "target", "up") else overrides[key]
    if "fov" in overrides and "ortho_scale" not in overrides:
        cam.pop("ortho_scale", None)
    for key in ("eye", "target"):
        if key not in cam:
            raise SceneError(f"{where}: camera: missing key {key!r}")
    ortho = cam.get("ortho_scale")
    return Camera(
        eye=_vector(f"{where}: camera.eye", cam["eye"]),
        target=_vector(f"{where}: camera.target", cam["target"]),
        up=_vector(f"{where}: camera.up", cam.get("up", [0, 0, 1])),
        fov=_number(f"{where}: camera.fov", cam.get("fov", 40.0)),
        ortho_scale=None if ortho is None else _number(f"{where}: camera.ortho_scale", ortho),
        near=_number(f"{where}: camera.near", cam.get("near", 0.01)),
        far=_number(f"{where}: camera.far", cam.get("far", 1000.0)),
        width=width,
        height=height,
    )


def _apply_transform(where, value, vertices):
    try:
        m = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise SceneError(f"{where}: expected a 4x4 matrix of numbers") from None
    if m.shape != (4, 4) or not np.all(np.isfinite(m)):
        raise SceneError(f"{where}: expected a 4x4 matrix of finite numbers")
    h = vertices @ m[:3, :3].T + m[:3, 3]
    w = vertices @ m[3, :3] + m[3, 3]
    if np.any(np.abs(w) < 1e-12):
        raise SceneError(f"{where}: the matrix sends some vertices to infinity")
    return h / w[:, None]


def _edge_marks(where, value, n_vertices):
    try:
        marks = np.asarray(value, dtype=np.int64).reshape(-1, 2)
    except (TypeError, ValueError):
        raise SceneError(f"{where}: expected a list of [i, j] vertex-index pairs") from None
    if len(marks) and (marks.min() < 0 or marks.max() >= n_vertices):
        raise SceneError(f"{where}: vertex index out of range (the mesh has {n_vertices})")
    return marks


def _inline_mesh(where, spec):
    """A mesh given in the scene itself: {"vertices": [...], "faces": [...]}."""
    try:
        v = np.asarray(spec["vertices"], float).reshape(-1, 3)
        f = np.asarray(spec["faces"], np.int64).reshape(-1, 3)
    except (KeyError, TypeError, ValueError):
        raise SceneError(f"{where}.mesh: an inline mesh needs 'vertices' and 'faces'") from None
    _validate(where, v, f)
    return v, f, np.zeros(len(f), np.int64), [Material()]


_OBJ_BAD_FACE = re.compile(rb"^f(?:[ \t]+[^ \t\r\n]+){0,2}[ \t]*\r?$", re.M)
_OBJ_BAD_VERTEX = re.compile(rb"^v(?:[ \t]+[^ \t\r\n]+){0,2}[ \t]*\r?$", re.M)


def _check_obj_text(path):
    """Catch what trimesh silently skips: faces or vertices with too few entries."""
    with open(path, "rb") as f:
        data = f.read()
    for pattern, what in ((_OBJ_BAD_FACE, "face"), (_OBJ_BAD_VERTEX, "vertex")):
        m = pattern.search(data)
        if m:
            line = data.count(b"\n", 0, m.start()) + 1
            raise SceneError(f"{path}: line {line}: {what} with too few entries (truncated file?)")


def _read_plain_obj(path):
    """Vertices and triangles of an OBJ that holds nothing else, read with numpy at once.

    Mesh exporters often write all ``v x y z`` lines, then all ``f i j k`` lines (with
    comments, object, group and smoothing lines); such a file is parsed here, a few times
    faster than a general reader. Anything else (texture coordinates, normals, materials,
    polygons, negative indices, interleaved blocks) returns None, for trimesh to read.

    Returns
    -------
    tuple of (ndarray of shape (V, 3), ndarray of shape (F, 3)) or None
    """
    with open(path, "rb") as fh:
        data = fh.read()
    if b"#" in data:
        data = _OBJ_COMMENT.sub(b"", data)
    data = _OBJ_NAMES.sub(b"", data)
    if _OBJ_OTHER.search(data):
        return None  # vt, vn, usemtl, polygons with slashes ...: the general reader copes
    n_v = data.count(b"v ")
    n_f = data.count(b"f ")
    split = data.find(b"f ")
    if n_f == 0 or split < 0 or data.find(b"v ", split) >= 0:
        return None
    if b"/" in data[split:]:
        return None
    with warnings.catch_warnings():
        # a value that is not a number stops the parse early (numpy warns); the counts
        # below then disagree and the general reader takes the file over
        warnings.simplefilter("ignore", DeprecationWarning)
        v = np.fromstring(data[:split].replace(b"v ", b" ").decode("ascii", "replace"), sep=" ")
        f = np.fromstring(
            data[split:].replace(b"f ", b" ").decode("ascii", "replace"), dtype=np.int64, sep=" "
        )
    if len(v) != 3 * n_v or len(f) != 3 * n_f or f.min() < 1:
        return None  # polygons, extra values or relative indices
    return v.reshape(-1, 3), f.reshape(-1, 3) - 1


_OBJ_COMMENT = re.compile(rb"#[^\n]*")
_OBJ_NAMES = re.compile(rb"^[ \t]*[ogs](?:[ \t][^\n]*)?$", re.M)
_OBJ_OTHER = re.compile(rb"^[ \t]*(?!v |f )[^\s]", re.M)


def read_mesh_file(path):
    """Read a mesh file through trimesh.

    Returns
    -------
    vertices : ndarray of shape (V, 3)
    faces : ndarray of shape (F, 3)
    face_material : ndarray of shape (F,)
        Index into ``materials``.
    materials : list of Material
    """
    if not os.path.exists(path):
        raise SceneError(f"{path}: no such file")
    if os.path.isdir(path):
        raise SceneError(f"{path}: is a folder, not a mesh file")
    if not str(path).lower().endswith(MESH_SUFFIXES):
        raise SceneError(f"{path}: unknown mesh format (expected {', '.join(MESH_SUFFIXES)})")
    if str(path).lower().endswith(".obj"):
        _check_obj_text(path)
        plain = _read_plain_obj(path)
        if plain is not None:
            v, f = plain
            _validate(path, v, f)
            v, f = weld(v, f)
            return v, f, np.zeros(len(f), np.int64), [Material()]
    import trimesh  # only here: importing it costs most of a second

    try:
        loaded = trimesh.load(path, process=False, force="scene")
    except Exception as exc:  # trimesh raises many types for corrupt files
        raise SceneError(f"{path}: cannot read mesh: {exc or type(exc).__name__}") from None
    vertices, faces, face_mat, materials = [], [], [], []
    offset = 0
    names = {}
    for node in loaded.graph.nodes_geometry:
        matrix, geom_name = loaded.graph[node]
        geom = loaded.geometry[geom_name]
        if not isinstance(geom, trimesh.Trimesh) or len(geom.faces) == 0:
            continue
        v = np.asarray(geom.vertices, float)
        if not np.allclose(matrix, np.eye(4)):
            v = v @ matrix[:3, :3].T + matrix[:3, 3]
        mat = _material_of(geom, geom_name)
        if mat.name not in names:
            names[mat.name] = len(materials)
            materials.append(mat)
        vertices.append(v)
        faces.append(np.asarray(geom.faces, np.int64) + offset)
        face_mat.append(np.full(len(geom.faces), names[mat.name], np.int64))
        offset += len(v)
    if not faces:
        raise SceneError(f"{path}: the mesh has no faces")
    v = np.concatenate(vertices)
    f = np.concatenate(faces)
    fm = np.concatenate(face_mat)
    _validate(path, v, f)
    v, f = weld(v, f)
    return v, f, fm, materials


def weld(vertices, faces):
    """Merge vertices at exactly the same position.

    STL files are triangle soups, and trimesh splits other files by material and at texture
    seams: without welding, every such seam would become a border line.

    Parameters
    ----------
    vertices : ndarray of shape (V, 3)
    faces : ndarray of shape (F, 3)

    Returns
    -------
    vertices : ndarray of shape (U, 3)
    faces : ndarray of shape (F, 3)
    """
    v = np.ascontiguousarray(vertices, dtype=np.float64)
    v = v + 0.0  # -0.0 and 0.0 are one position
    rows = v.view(np.dtype((np.void, 24))).ravel()
    _, first, inverse = np.unique(rows, return_index=True, return_inverse=True)
    if len(first) == len(v):
        return vertices, faces
    # keep the first occurrence order so that vertex indices stay as close to the file's
    order = np.argsort(first)
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    return v[first[order]], rank[inverse.ravel()][faces]


def _material_of(geom, fallback_name):
    visual = getattr(geom, "visual", None)
    material = getattr(visual, "material", None)
    if material is None:
        return Material()
    name = getattr(material, "name", None) or fallback_name
    diffuse = getattr(material, "diffuse", None)
    if diffuse is None:
        diffuse = getattr(material, "baseColorFactor", None)
    if diffuse is None:
        return Material(name=str(name))
    rgba = np.asarray(diffuse, float).ravel()
    if rgba.max() > 1.0:
        rgba = rgba / 255.0
    if len(rgba) == 3:
        rgba = np.append(rgba, 1.0)
    return Material(name=str(name), diffuse=tuple(float(c) for c in rgba[:4]))


def _validate(where, v, f):
    if len(f) == 0:
        raise SceneError(f"{where}: the mesh has no faces")
    bad = ~np.isfinite(v).all(axis=1)
    if bad.any():
        first = int(np.argmax(bad))
        raise SceneError(f"{where}: {int(bad.sum())} vertices are not finite (first: {first})")
    if f.min() < 0 or f.max() >= len(v):
        raise SceneError(f"{where}: a face refers to a vertex that does not exist")
