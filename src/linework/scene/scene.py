"""The Scene: merged geometry, per-object information, camera and line options."""

from __future__ import annotations

from dataclasses import dataclass, field, fields, replace

import numpy as np

from linework.scene.camera import Camera
from linework.scene.mesh import Mesh


@dataclass(frozen=True)
class LineOptions:
    """Which feature lines to find, with Blender's Freestyle defaults.

    Attributes
    ----------
    smooth : bool
        Smooth shading: silhouettes are interpolated zero crossings of n·v.
    crease_angle : float
        Degrees; an edge is a crease when its faces meet at an angle below this.
    suggestive, ridges, material_boundaries, intersections : bool
        Optional line kinds, off by default as in Blender.
    kr_epsilon : float
        Minimum directional derivative of radial curvature for suggestive contours.
    sphere_radius : float
        Radius, in units of the mean edge length, of the neighbourhood used to smooth
        curvatures (Blender's "sphere radius").
    culling : bool
        Drop feature lines wholly outside the image.
    """

    smooth: bool = False
    crease_angle: float = 134.43
    suggestive: bool = False
    ridges: bool = False
    material_boundaries: bool = False
    intersections: bool = False
    kr_epsilon: float = 0.0
    sphere_radius: float = 0.1
    culling: bool = False

    @classmethod
    def keys(cls):
        return [f.name for f in fields(cls)]

    def replace(self, **changes):
        return replace(self, **changes)


@dataclass(frozen=True)
class Material:
    """Surface material as Freestyle exposes it (RGBA colours in [0, 1])."""

    name: str = "default"
    diffuse: tuple = (0.8, 0.8, 0.8, 1.0)
    specular: tuple = (0.5, 0.5, 0.5, 1.0)
    ambient: tuple = (0.0, 0.0, 0.0, 1.0)
    emission: tuple = (0.0, 0.0, 0.0, 1.0)
    line: tuple = (0.0, 0.0, 0.0, 1.0)
    shininess: float = 50.0
    priority: int = 0


@dataclass(frozen=True)
class SceneObject:
    """One object of a scene: its name, id, importance and its faces in the merged mesh."""

    name: str
    id: int
    importance: float = 1.0
    face_start: int = 0
    face_stop: int = 0
    vertex_start: int = 0
    source: str = ""


@dataclass
class Scene:
    """Everything a view map needs.

    Attributes
    ----------
    mesh : Mesh
        All objects merged; ``mesh.face_object`` indexes ``objects``.
    objects : list of SceneObject
    materials : list of Material
        Indexed by ``mesh.face_material``.
    camera : Camera
    options : LineOptions
    edge_marks : ndarray of shape (K, 2)
        Marked edges as global vertex-index pairs.
    timings : dict
        Seconds spent loading, under ``"load"``.
    """

    mesh: Mesh
    objects: list
    materials: list
    camera: Camera
    options: LineOptions = field(default_factory=LineOptions)
    edge_marks: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), np.int64))
    timings: dict = field(default_factory=dict)
    source: str = ""

    @property
    def width(self) -> int:
        return self.camera.width

    @property
    def height(self) -> int:
        return self.camera.height

    def object_ids(self):
        """Scene id of every object, ndarray of shape (n_objects,)."""
        return np.array([o.id for o in self.objects], np.int64)

    def object_importance(self):
        """Importance of every object, ndarray of shape (n_objects,)."""
        return np.array([o.importance for o in self.objects], np.float64)
