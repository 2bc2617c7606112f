"""Perspective and orthographic cameras, projecting to Freestyle's 2D coordinates.

Freestyle's 2D coordinates are pixels with the origin at the bottom left of the image and y up.
Freestyle works in camera coordinates (x right, y up, the camera looking down −z): its
``point_3d`` is a point in that frame and its projected z (``GetProjectedZF0D``) is the camera
z, the negated depth, as Blender's Freestyle reports them.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from linework.errors import SceneError


@dataclass(frozen=True)
class Camera:
    """A pin-hole or orthographic camera looking from ``eye`` at ``target``.

    Parameters
    ----------
    eye, target, up : sequence of 3 floats
    fov : float
        Vertical field of view in degrees (perspective).
    ortho_scale : float or None
        When set, an orthographic camera showing this many world units vertically.
    near, far : float
        Clipping distances along the view direction.
    width, height : int
        Image size in pixels.
    """

    eye: tuple = (0.0, 0.0, 5.0)
    target: tuple = (0.0, 0.0, 0.0)
    up: tuple = (0.0, 1.0, 0.0)
    fov: float = 40.0
    ortho_scale: float | None = None
    near: float = 0.01
    far: float = 1000.0
    width: int = 800
    height: int = 600
    _basis: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        eye = np.asarray(self.eye, float)
        target = np.asarray(self.target, float)
        up = np.asarray(self.up, float)
        for name, v in (("eye", eye), ("target", target), ("up", up)):
            if v.shape != (3,) or not np.all(np.isfinite(v)):
                raise SceneError(f"camera {name} must be three finite numbers, got {v.tolist()}")
        back = eye - target
        dist = np.linalg.norm(back)
        if dist == 0:
            raise SceneError("camera eye equals its target: no view direction")
        z = back / dist
        x = np.cross(up, z)
        if np.linalg.norm(x) < 1e-9 * max(np.linalg.norm(up), 1e-300):
            raise SceneError("camera up is parallel to the view direction")
        x /= np.linalg.norm(x)
        y = np.cross(z, x)
        if not (self.width >= 1 and self.height >= 1):
            raise SceneError(f"image size must be at least 1x1, got {self.width}x{self.height}")
        if self.ortho_scale is None:
            if not (0 < self.fov < 180):
                raise SceneError(f"camera fov must be between 0 and 180 degrees, got {self.fov}")
        elif not self.ortho_scale > 0:
            raise SceneError(f"camera ortho_scale must be positive, got {self.ortho_scale}")
        if not (0 < self.near < self.far):
            raise SceneError(f"camera needs 0 < near < far, got near={self.near} far={self.far}")
        object.__setattr__(self, "_basis", np.stack([x, y, z]))

    # --- frames -------------------------------------------------------------------------

    @property
    def is_orthographic(self) -> bool:
        return self.ortho_scale is not None

    @property
    def eye_array(self):
        return np.asarray(self.eye, float)

    @property
    def forward(self):
        """Unit view direction, shape (3,)."""
        return -self._basis[2]

    @property
    def focal_pixels(self) -> float:
        """Focal length in pixels (perspective)."""
        return (self.height / 2.0) / np.tan(np.radians(self.fov) / 2.0)

    @property
    def pixels_per_unit(self) -> float:
        """Pixels per world unit (orthographic)."""
        return self.height / self.ortho_scale

    def to_camera(self, points):
        """World to camera coordinates (x right, y up, looking down -z).

        Parameters
        ----------
        points : ndarray of shape (N, 3)

        Returns
        -------
        ndarray of shape (N, 3)
        """
        p = np.asarray(points, float).reshape(-1, 3) - self.eye_array
        return p @ self._basis.T

    def depth(self, points):
        """Distance in front of the camera along the view direction, shape (N,)."""
        return -self.to_camera(points)[:, 2]

    # --- projection ---------------------------------------------------------------------

    def project(self, points):
        """Project to Freestyle 2D coordinates and projected z.

        Points must lie in front of the near plane (clip first, see
        :func:`~linework.viewmap.build.clip_near`).

        Parameters
        ----------
        points : ndarray of shape (N, 3)

        Returns
        -------
        ndarray of shape (N, 3)
            x, y in pixels (origin bottom left, y up) and Freestyle's projected z: the camera
            z, negative in front of the camera (minus the depth).
        """
        c = self.to_camera(points)
        zc = c[:, 2]
        out = np.empty_like(c)
        if self.is_orthographic:
            s = self.pixels_per_unit
            out[:, 0] = self.width / 2.0 + s * c[:, 0]
            out[:, 1] = self.height / 2.0 + s * c[:, 1]
        else:
            depth = np.maximum(-zc, 1e-300)
            fp = self.focal_pixels
            out[:, 0] = self.width / 2.0 + fp * c[:, 0] / depth
            out[:, 1] = self.height / 2.0 + fp * c[:, 1] / depth
        out[:, 2] = zc
        return out

    def window_z(self, points):
        """OpenGL window-space depth in [0, 1] (0 at the near plane, 1 at the far one).

        Parameters
        ----------
        points : ndarray of shape (N, 3)

        Returns
        -------
        ndarray of shape (N,)
        """
        depth = self.depth(points)
        n, f = self.near, self.far
        if self.is_orthographic:
            z_ndc = (2.0 * depth - (f + n)) / (f - n)
        else:
            z_ndc = ((f + n) / (f - n)) - (2.0 * f * n) / ((f - n) * np.maximum(depth, 1e-300))
        return 0.5 * z_ndc + 0.5

    def view_vectors(self, points):
        """Unit vectors from each point towards the viewer, shape (N, 3).

        For an orthographic camera every vector is the reversed view direction.
        """
        p = np.asarray(points, float).reshape(-1, 3)
        if self.is_orthographic:
            return np.broadcast_to(-self.forward, p.shape).copy()
        d = self.eye_array - p
        length = np.linalg.norm(d, axis=1, keepdims=True)
        return np.divide(d, length, out=np.zeros_like(d), where=length > 0)

    def rays(self, xy):
        """Rays through image points, for ray casting.

        Parameters
        ----------
        xy : ndarray of shape (N, 2)
            Freestyle 2D coordinates.

        Returns
        -------
        origins, directions : ndarray of shape (N, 3)
            Origins on the eye (perspective) or the image plane through the eye
            (orthographic); unit directions.
        """
        xy = np.asarray(xy, float).reshape(-1, 2)
        bx, by, bz = self._basis
        dx = (xy[:, 0] - self.width / 2.0)[:, None]
        dy = (xy[:, 1] - self.height / 2.0)[:, None]
        if self.is_orthographic:
            s = 1.0 / self.pixels_per_unit
            origins = self.eye_array + dx * s * bx + dy * s * by
            directions = np.broadcast_to(-bz, origins.shape).copy()
        else:
            d = dx * bx + dy * by - self.focal_pixels * bz
            directions = d / np.linalg.norm(d, axis=1, keepdims=True)
            origins = np.broadcast_to(self.eye_array, directions.shape).copy()
        return origins, directions

    def pixel_footprint(self, points):
        """World size of one pixel at each point's depth, shape (N,)."""
        if self.is_orthographic:
            return np.full(len(np.asarray(points).reshape(-1, 3)), 1.0 / self.pixels_per_unit)
        return np.maximum(self.depth(points), 0.0) / self.focal_pixels


def framing_camera(bounds, width=800, height=600, fov=40.0):
    """A camera that frames a bounding box from a three-quarter view.

    Parameters
    ----------
    bounds : ndarray of shape (2, 3)
    width, height : int
    fov : float
        Vertical field of view in degrees.

    Returns
    -------
    Camera
    """
    lo, hi = np.asarray(bounds, float)
    centre = (lo + hi) / 2.0
    radius = max(float(np.linalg.norm(hi - lo)) / 2.0, 1e-6)
    direction = np.array([0.55, -0.7, 0.45])
    direction /= np.linalg.norm(direction)
    half = np.radians(min(fov, fov * width / height)) / 2.0
    dist = radius / np.sin(half) * 1.05
    eye = centre + direction * dist
    return Camera(
        eye=tuple(eye),
        target=tuple(centre),
        up=(0.0, 0.0, 1.0),
        fov=fov,
        near=max(dist - radius, dist * 1e-3) * 0.5,
        far=(dist + radius) * 2.0,
        width=width,
        height=height,
    )
