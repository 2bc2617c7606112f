"""The command line: demo scene, outputs, and one clear line for every kind of bad input."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest
import trimesh

from linework.cli import main


def run(args, capsys):
    code = main(args)
    out = capsys.readouterr()
    return code, out.out, out.err


def write_scene(folder, mesh_name="m.obj", **changes):
    spec = {
        "objects": [{"mesh": mesh_name, "name": "thing"}],
        "camera": {"eye": [3.0, -4.0, 2.5], "target": [0, 0, 0], "up": [0, 0, 1], "fov": 40.0},
        "width": 320,
        "height": 240,
        "freestyle": {"smooth": False},
    }
    spec.update(changes)
    path = folder / "scene.json"
    path.write_text(json.dumps(spec))
    return str(path)


@pytest.fixture
def cube_obj(tmp_path):
    trimesh.creation.box().export(tmp_path / "m.obj")
    return tmp_path


def test_viewmap_of_demo_scene_prints_json_report(capsys):
    code, out, _ = run(["viewmap", "--json"], capsys)
    assert code == 0
    report = json.loads(out)
    assert report["viewedges"] > 0 and report["tvertices"] > 0
    assert set(report["timings"]) >= {"load", "prepare", "features", "viewmap"}


def test_viewmap_json_export_has_one_stroke_per_viewedge(tmp_path, capsys):
    out = tmp_path / "vm.json"
    code, text, _ = run(["viewmap", "-o", str(out), "--json"], capsys)
    assert code == 0
    data = json.loads(out.read_text())
    assert (data["width"], data["height"]) == (800, 600)
    strokes = data["layers"][0]["strokes"]
    assert len(strokes) == json.loads(text)["viewedges"]
    assert {"points", "qi", "nature", "shape"} <= set(strokes[0])


def test_maps_are_timed_when_asked(cube_obj, capsys):
    code, out, _ = run(["viewmap", write_scene(cube_obj), "--maps", "--json"], capsys)
    assert code == 0
    assert "maps" in json.loads(out)["timings"]


@pytest.mark.parametrize("suffix", [".svg", ".png", ".json"])
def test_render_writes_each_format(cube_obj, capsys, suffix):
    out = cube_obj / f"out{suffix}"
    code, _, _ = run(["render", write_scene(cube_obj), "-o", str(out)], capsys)
    assert code == 0 and out.stat().st_size > 100


def test_bare_mesh_gets_a_framing_camera(cube_obj, capsys):
    out = cube_obj / "vm.json"
    code, _, _ = run(["viewmap", str(cube_obj / "m.obj"), "-o", str(out)], capsys)
    assert code == 0
    pts = np.concatenate([s["points"] for s in json.loads(out.read_text())["layers"][0]["strokes"]])
    assert (
        pts[:, 0].min() > 0
        and pts[:, 0].max() < 800
        and pts[:, 1].min() > 0
        and pts[:, 1].max() < 600
    )


def test_overrides_replace_scene_values(cube_obj, capsys):
    out = cube_obj / "vm.json"
    code, _, _ = run(
        ["viewmap", write_scene(cube_obj), "--width", "100", "--height", "50", "-o", str(out)],
        capsys,
    )
    assert code == 0
    data = json.loads(out.read_text())
    assert (data["width"], data["height"]) == (100, 50)


def bad(capsys, args, pattern):
    code, out, err = run(args, capsys)
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert pattern in lines[0], lines[0]
    assert "Traceback" not in err


def test_missing_file(tmp_path, capsys):
    bad(capsys, ["viewmap", str(tmp_path / "nope.json")], "no such file")


def test_missing_mesh_file(tmp_path, capsys):
    bad(capsys, ["viewmap", write_scene(tmp_path, "absent.obj")], "no such file")


def test_corrupt_json(tmp_path, capsys):
    p = tmp_path / "s.json"
    p.write_text('{"objects": [')
    bad(capsys, ["viewmap", str(p)], "invalid JSON")


def test_unknown_key(cube_obj, capsys):
    bad(capsys, ["viewmap", write_scene(cube_obj, colour="red")], "unknown key 'colour'")


def test_unknown_freestyle_key(cube_obj, capsys):
    bad(
        capsys, ["viewmap", write_scene(cube_obj, freestyle={"smoth": True})], "unknown key 'smoth'"
    )


def test_truncated_obj(tmp_path, capsys):
    (tmp_path / "m.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2")
    bad(capsys, ["viewmap", write_scene(tmp_path)], "too few entries")


def test_garbage_obj(tmp_path, capsys):
    (tmp_path / "m.obj").write_bytes(bytes(range(256)) * 4)
    code, _, err = run(["viewmap", write_scene(tmp_path)], capsys)
    assert code == 2 and len(err.strip().splitlines()) == 1


def test_empty_mesh(tmp_path, capsys):
    (tmp_path / "m.obj").write_text("# nothing\n")
    bad(capsys, ["viewmap", write_scene(tmp_path)], "no faces")


def test_nan_vertices(tmp_path, capsys):
    (tmp_path / "m.obj").write_text("v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n")
    bad(capsys, ["viewmap", write_scene(tmp_path)], "not finite")


def test_eye_equal_to_target(cube_obj, capsys):
    cam = {"eye": [1, 1, 1], "target": [1, 1, 1]}
    bad(capsys, ["viewmap", write_scene(cube_obj, camera=cam)], "eye equals its target")


def test_camera_inside_the_mesh_gives_a_result(cube_obj, capsys):
    cam = {"eye": [0.1, -0.1, 0.05], "target": [0.3, 0.4, 0.0], "fov": 70.0}
    code, out, _ = run(["viewmap", write_scene(cube_obj, camera=cam), "--json"], capsys)
    assert code == 0
    assert json.loads(out)["viewedges"] > 0


def test_output_folder_missing_leaves_nothing(cube_obj, capsys):
    target = cube_obj / "no" / "such" / "out.svg"
    bad(capsys, ["viewmap", write_scene(cube_obj), "-o", str(target)], "does not exist")
    assert not (cube_obj / "no").exists()


def test_unknown_output_format(cube_obj, capsys):
    bad(
        capsys,
        ["viewmap", write_scene(cube_obj), "-o", str(cube_obj / "x.bmp")],
        "unknown output format",
    )


def test_failed_run_leaves_no_partial_output(tmp_path, capsys):
    (tmp_path / "m.obj").write_text("# nothing\n")
    out = tmp_path / "out.svg"
    bad(capsys, ["viewmap", write_scene(tmp_path), "-o", str(out)], "no faces")
    assert not out.exists()
    assert not [p for p in os.listdir(tmp_path) if p.startswith(".linework-")]


def test_console_script_exit_code(tmp_path):
    proc = subprocess.run(
        [sys.executable, "-m", "linework.cli", "viewmap", str(tmp_path / "missing.json")],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 2
    assert proc.stderr.strip().startswith("linework: error:")


def test_outputs_get_ordinary_file_permissions(cube_obj, capsys):
    out = cube_obj / "out.svg"
    code, _, _ = run(["render", write_scene(cube_obj), "-o", str(out)], capsys)
    umask = os.umask(0)
    os.umask(umask)
    assert code == 0 and (out.stat().st_mode & 0o777) == (0o666 & ~umask)
