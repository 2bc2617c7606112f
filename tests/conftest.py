"""Shared helpers: scenes built in memory from trimesh primitives."""

import numpy as np
import pytest
import trimesh

from linework.scene.load import scene_from_spec


def inline(mesh, name, **extra):
    """An object entry with an inline mesh."""
    return {
        "name": name,
        "mesh": {
            "vertices": np.asarray(mesh.vertices).tolist(),
            "faces": np.asarray(mesh.faces).tolist(),
        },
        **extra,
    }


def make_scene(
    objects,
    eye,
    target=(0, 0, 0),
    up=(0, 0, 1),
    fov=40.0,
    width=800,
    height=600,
    ortho_scale=None,
    **freestyle,
):
    camera = {"eye": list(eye), "target": list(target), "up": list(up), "fov": fov}
    if ortho_scale is not None:
        camera["ortho_scale"] = ortho_scale
    spec = {
        "objects": objects,
        "camera": camera,
        "width": width,
        "height": height,
        "freestyle": freestyle,
    }
    return scene_from_spec(spec, source="test")


@pytest.fixture
def sphere():
    return trimesh.creation.icosphere(subdivisions=5, radius=1.0)
