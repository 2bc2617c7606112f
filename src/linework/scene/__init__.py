"""Scenes: meshes, cameras, scene files."""

from linework.scene.camera import Camera, framing_camera
from linework.scene.load import load_scene, read_mesh_file, scene_from_spec
from linework.scene.mesh import Mesh
from linework.scene.scene import LineOptions, Material, Scene, SceneObject

__all__ = [
    "Camera",
    "LineOptions",
    "Material",
    "Mesh",
    "Scene",
    "SceneObject",
    "framing_camera",
    "load_scene",
    "read_mesh_file",
    "scene_from_spec",
]
