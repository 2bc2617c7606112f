"""The built-in demo scene: a torus in front of a box and a sphere, made by our own code.

Every mesh is generated with numpy here (no mesh library is imported for it). It exercises
smooth silhouettes with T-vertices and cusps (the torus seen obliquely),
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
    """An axis-aligned box: 8 vertices, 12 triangles wound counter-clockwise from outside."""
    half = np.asarray(size, float) / 2.0
    corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
    verts = corners * half + np.asarray(centre, float)
    # each face as a quad (a, b, c, d), counter-clockwise seen from outside
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    faces = [tri for a, b, c, d in quads for tri in ((a, b, c), (a, c, d))]
    return verts, np.array(faces)


def _sphere(centre, radius, n_lat=32, n_lon=64):
    """A UV sphere: poles, rings of vertices, triangles wound counter-clockwise from outside."""
    lat = np.linspace(0, np.pi, n_lat + 1)[1:-1]
    lon = np.linspace(0, 2 * np.pi, n_lon, endpoint=False)
    la, lo = np.meshgrid(lat, lon, indexing="ij")
    ring = np.stack([np.sin(la) * np.cos(lo), np.sin(la) * np.sin(lo), np.cos(la)], -1)
    verts = np.concatenate([[[0, 0, 1.0]], ring.reshape(-1, 3), [[0, 0, -1.0]]])
    top, bottom = 0, len(verts) - 1
    j = np.arange(n_lon)
    jn = (j + 1) % n_lon
    faces = [np.stack([np.full(n_lon, top), 1 + j, 1 + jn], 1)]
    for i in range(n_lat - 2):
        a, b = 1 + i * n_lon + j, 1 + i * n_lon + jn
        c, d = 1 + (i + 1) * n_lon + jn, 1 + (i + 1) * n_lon + j
        faces += [np.stack([a, d, c], 1), np.stack([a, c, b], 1)]
    last = 1 + (n_lat - 2) * n_lon
    faces.append(np.stack([last + j, np.full(n_lon, bottom), last + jn], 1))
    return verts * radius + np.asarray(centre, float), np.concatenate(faces)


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
