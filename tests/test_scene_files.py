"""Mesh formats, materials, transforms, ids and importance from scene files."""

import json

import numpy as np
import pytest
import trimesh

from linework.errors import SceneError
from linework.scene.load import load_scene, read_mesh_file


@pytest.mark.parametrize("suffix", [".obj", ".ply", ".stl", ".off", ".glb", ".gltf"])
def test_every_mesh_format_loads_the_same_box(tmp_path, suffix):
    box = trimesh.creation.box(extents=(1.0, 2.0, 3.0))
    path = tmp_path / f"box{suffix}"
    exported = box.export(file_type=suffix[1:])
    if isinstance(exported, dict):  # glTF: the JSON and its buffers
        for name, data in exported.items():
            (tmp_path / ("box.gltf" if name == "model.gltf" else name)).write_bytes(data)
    else:
        path.write_bytes(exported if isinstance(exported, bytes) else exported.encode())
    v, f, fm, mats = read_mesh_file(str(path))
    assert len(f) == 12
    assert np.allclose(v.min(0), [-0.5, -1, -1.5]) and np.allclose(v.max(0), [0.5, 1, 1.5])
    # welded: a closed box has every edge shared by two faces
    from linework.scene.mesh import Mesh

    assert np.all(Mesh(v, f).edge_face_count == 2)


def test_obj_materials_become_per_face_indices(tmp_path):
    (tmp_path / "two.mtl").write_text("newmtl red\nKd 1 0 0\nnewmtl blue\nKd 0 0 1\n")
    (tmp_path / "two.obj").write_text(
        "mtllib two.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\n"
        "usemtl red\nf 1 2 3\nf 1 3 4\nusemtl blue\nf 2 5 3\n"
    )
    scene = load_scene(str(tmp_path / "two.obj"))
    names = [scene.materials[i].name for i in scene.mesh.face_material]
    assert sorted(names) == ["blue", "red", "red"]
    red = next(m for m in scene.materials if m.name == "red")
    assert red.diffuse[:3] == pytest.approx((1.0, 0.0, 0.0))
    # the two materials share an edge: welded, so a material boundary can be found there
    from linework.viewmap.features import material_boundary_mask

    assert material_boundary_mask(scene.mesh).sum() == 1


def write(tmp_path, spec):
    p = tmp_path / "scene.json"
    p.write_text(json.dumps(spec))
    return str(p)


def test_objects_ids_importance_and_transform(tmp_path):
    trimesh.creation.box().export(tmp_path / "box.obj")
    move = np.eye(4)
    move[:3, 3] = [3.0, 0.0, 0.0]
    spec = {
        "objects": [
            {"mesh": "box.obj", "name": "a", "id": 7, "importance": 0.25},
            {"mesh": "box.obj", "name": "b", "transform": move.tolist()},
        ],
        "camera": {"eye": [1.5, -8, 3], "target": [1.5, 0, 0]},
    }
    scene = load_scene(write(tmp_path, spec))
    assert [o.name for o in scene.objects] == ["a", "b"]
    assert [o.id for o in scene.objects] == [7, 1]
    assert scene.object_importance().tolist() == [0.25, 1.0]
    second = scene.mesh.face_object == 1
    assert np.allclose(scene.mesh.vertices[scene.mesh.faces[second]].mean(axis=(0, 1)), [3, 0, 0])


def test_duplicate_ids_are_an_error(tmp_path):
    trimesh.creation.box().export(tmp_path / "box.obj")
    spec = {
        "objects": [{"mesh": "box.obj", "id": 1}, {"mesh": "box.obj", "id": 1}],
        "camera": {"eye": [1.5, -8, 3], "target": [0, 0, 0]},
    }
    with pytest.raises(SceneError, match="id 1 is used"):
        load_scene(write(tmp_path, spec))


@pytest.mark.parametrize(
    "change,message",
    [
        ({"width": "wide"}, "expected a number"),
        ({"width": 0}, "out of range"),
        ({"camera": {"eye": [0, 0], "target": [0, 0, 0]}}, "list of 3 numbers"),
        ({"camera": {"eye": [0, -5, 0], "target": [0, 0, 0], "fov": 190}}, "fov"),
        ({"freestyle": {"smooth": "yes"}}, "true or false"),
        ({"freestyle": {"crease_angle": 400}}, "between 0 and 180"),
        ({"objects": []}, "non-empty list"),
    ],
)
def test_bad_values_name_the_key(tmp_path, change, message):
    trimesh.creation.box().export(tmp_path / "box.obj")
    spec = {"objects": [{"mesh": "box.obj"}], "camera": {"eye": [0, -5, 0], "target": [0, 0, 0]}}
    spec.update(change)
    with pytest.raises(SceneError, match=message):
        load_scene(write(tmp_path, spec))


def test_bad_transform_and_edge_marks(tmp_path):
    trimesh.creation.box().export(tmp_path / "box.obj")
    base = {"camera": {"eye": [0, -5, 0], "target": [0, 0, 0]}}
    with pytest.raises(SceneError, match="4x4"):
        load_scene(
            write(tmp_path, {**base, "objects": [{"mesh": "box.obj", "transform": [[1, 0]]}]})
        )
    with pytest.raises(SceneError, match="out of range"):
        load_scene(
            write(tmp_path, {**base, "objects": [{"mesh": "box.obj", "edge_marks": [[0, 99]]}]})
        )


def test_plain_obj_fast_reader_matches_trimesh(tmp_path):
    from linework.scene.load import _read_plain_obj

    mesh = trimesh.creation.icosphere(subdivisions=3)
    path = tmp_path / "ball.obj"
    mesh.export(path)  # trimesh writes a comment line, then v and f lines
    v, f = _read_plain_obj(str(path))
    ref = trimesh.load(path, process=False, force="mesh")
    assert np.allclose(v, ref.vertices) and np.array_equal(f, ref.faces)
    # anything beyond plain triangles goes to the general reader
    (tmp_path / "quad.obj").write_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n")
    assert _read_plain_obj(str(tmp_path / "quad.obj")) is None
    (tmp_path / "uv.obj").write_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nf 1/1 2/1 3/1\n")
    assert _read_plain_obj(str(tmp_path / "uv.obj")) is None
    v, f, _, _ = read_mesh_file(str(tmp_path / "quad.obj"))
    assert len(f) == 2
