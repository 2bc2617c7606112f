"""The built-in demo scene: a torus in front of a box and a sphere, made by our own code.

It exercises smooth silhouettes with T-vertices and cusps (the torus seen obliquely),
creases (the box, kept sharp although the scene is smooth-shaded), and occlusion between
objects (QI > 0, occluders).
"""

from __future__ import annotations

import numpy as np


def _torus(major=1.0, minor=0.35, n_major=96, n_minor=48):
    u = np.linspace(0, 2 * np.pi, n_major, endpoint=False)
    v = np.linspace(0, 2 * np.pi, n_minor, endpoint=False)
    uu, vv = np.meshgrid(u, v, indexing="ij")
    r = major + minor * np.cos(vv)
    verts = np.stack([r * np.cos(uu), r * np.sin(uu), minor * np.sin(vv)], axis=-1).reshape(-1, 3)
    i, j = np.meshgrid(np.arange(n_major), np.arange(n_minor), indexing="ij")
    a = i * n_minor + j
    b = ((i + 1) % n_major) * n_minor + j
    c = ((i + 1) % n_major) * n_minor + (j + 1) % n_minor
    d = i * n_minor + (j + 1) % n_minor
    faces = np.concatenate(
        [np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)]
    )
    return verts, faces


def _box(centre, size):
    import trimesh

    box = trimesh.creation.box(extents=size)
    return np.asarray(box.vertices) + np.asarray(centre), np.asarray(box.faces)


def _sphere(centre, radius):
    import trimesh

    s = trimesh.creation.icosphere(subdivisions=4, radius=radius)
    return np.asarray(s.vertices) + np.asarray(centre), np.asarray(s.faces)


def demo_scene_spec():
    """The demo scene as a scene dictionary with inline meshes."""
    objects = []
    for name, (v, f) in (
        ("torus", _torus()),
        ("box", _box((0.3, 1.9, -0.1), (1.6, 1.0, 1.2))),
        ("sphere", _sphere((-1.6, 1.2, 0.2), 0.6)),
    ):
        objects.append({"name": name, "mesh": {"vertices": v.tolist(), "faces": f.tolist()}})
    return {
        "objects": objects,
        "camera": {
            "eye": [2.2, -3.8, 2.6],
            "target": [0.0, 0.4, 0.0],
            "up": [0, 0, 1],
            "fov": 40.0,
        },
        "width": 800,
        "height": 600,
        "freestyle": {"smooth": True, "crease_angle": 134.43, "sphere_radius": 1.0},
    }
