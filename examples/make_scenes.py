"""Write the example scenes that linework's own style modules (``styles/``) are shown on.

    python examples/make_scenes.py OUT_DIR

- ``bars``: a grid of thin bars in front of a torus (the paper's Fig. 9: a dense grid that
  density control simplifies).
- ``engine``: an engine-like assembly of a block, cylinders, a pulley and pipes (Fig. 1).
- ``torus``: a torus seen obliquely (smooth silhouettes, T-vertices, cusps).

Meshes are generated with trimesh (no files are downloaded) and written as OBJ beside the
scene files.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import trimesh


def _write(out, name, objects, camera, smooth=True, **freestyle):
    spec = {
        "objects": objects,
        "camera": camera,
        "width": 800,
        "height": 600,
        "freestyle": {"smooth": smooth, "crease_angle": 134.43, "sphere_radius": 1.0, **freestyle},
    }
    (out / f"{name}.json").write_text(json.dumps(spec, indent=1))


def _save(out, mesh, name):
    path = Path("models") / f"{name}.obj"
    mesh.export(out / path, include_normals=False, include_texture=False)
    return str(path)


def bars(out):
    torus = trimesh.creation.torus(1.0, 0.4, major_sections=96, minor_sections=48)
    objects = [{"mesh": _save(out, torus, "bars_torus"), "name": "torus"}]
    parts = []
    for x in np.linspace(-1.8, 1.8, 13):
        bar = trimesh.creation.box(extents=(0.05, 0.05, 3.2))
        bar.apply_translation([x, -1.6, 0.0])
        parts.append(bar)
    for z in np.linspace(-1.2, 1.2, 9):
        bar = trimesh.creation.box(extents=(4.0, 0.05, 0.05))
        bar.apply_translation([0.0, -1.7, z])
        parts.append(bar)
    grid = trimesh.util.concatenate(parts)
    objects.append({"mesh": _save(out, grid, "bars_grid"), "name": "grid", "importance": 0.5})
    camera = {"eye": [0.4, -7.5, 1.2], "target": [0, 0, 0], "up": [0, 0, 1], "fov": 40.0}
    _write(out, "bars", objects, camera)


def engine(out):
    block = trimesh.creation.box(extents=(2.4, 1.4, 1.2))
    cylinders = []
    for x in (-0.8, 0.0, 0.8):
        c = trimesh.creation.cylinder(radius=0.3, height=0.7, sections=48)
        c.apply_translation([x, 0.0, 0.95])
        cylinders.append(c)
    head = trimesh.util.concatenate(cylinders)
    pulley = trimesh.creation.cylinder(radius=0.45, height=0.25, sections=64)
    pulley.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [1, 0, 0]))
    pulley.apply_translation([1.45, -0.2, 0.0])
    pipe = trimesh.creation.annulus(r_min=0.08, r_max=0.14, height=2.6, sections=32)
    pipe.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [0, 1, 0]))
    pipe.apply_translation([0.0, -0.85, 0.45])
    objects = [
        {"mesh": _save(out, block, "engine_block"), "name": "block"},
        {"mesh": _save(out, head, "engine_head"), "name": "cylinders"},
        {"mesh": _save(out, pulley, "engine_pulley"), "name": "pulley"},
        {"mesh": _save(out, pipe, "engine_pipe"), "name": "pipe"},
    ]
    camera = {"eye": [3.6, -4.4, 3.0], "target": [0.2, 0, 0.3], "up": [0, 0, 1], "fov": 38.0}
    _write(out, "engine", objects, camera)


def torus(out):
    t = trimesh.creation.torus(1.0, 0.35, major_sections=96, minor_sections=48)
    camera = {"eye": [2.5, -3.5, 3.0], "target": [0, 0, 0], "up": [0, 0, 1], "fov": 40.0}
    _write(out, "torus", [{"mesh": _save(out, t, "torus"), "name": "torus"}], camera)


def main(argv):
    out = Path(argv[1] if len(argv) > 1 else "scenes")
    (out / "models").mkdir(parents=True, exist_ok=True)
    bars(out)
    engine(out)
    torus(out)
    print(f"wrote scenes to {out}")


if __name__ == "__main__":
    main(sys.argv)
