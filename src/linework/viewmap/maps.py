"""Auxiliary maps: depth buffer, item buffer, local depth statistics and view-map density.

Grabli et al. (2004, §2.6 and §4) give style modules image-space information besides the view
map: an item buffer (object identity at any point), the local average depth and depth variance,
and multiresolution *view density* maps made by rasterising the whole view map, counting the
lines at each pixel and building image pyramids. Freestyle also keeps four orientation-specific
density maps (its "steerable view map").

Conventions
-----------
Every image here is an ndarray indexed ``[y, x]`` with **row 0 at the bottom** of the picture,
matching Freestyle's 2D coordinates (origin bottom left, y up): pixel ``(i, j)`` covers
``[i, i + 1) x [j, j + 1)`` and is stored at ``image[j, i]``; its centre is
``(i + 0.5, j + 0.5)``. Flip with ``image[::-1]`` to get a top-down raster for display.

Point queries take Freestyle 2D coordinates ``x, y`` (scalars or arrays that broadcast) and
return arrays of their broadcast shape. Bilinear queries interpolate between pixel centres;
nearest queries read the pixel that contains the point. Points outside the image clamp to the
border pixels.

Everything is computed on first use, not at construction, and the seconds spent are recorded
in the ``timings`` dict of the object that computed it.
"""

from __future__ import annotations

import time
from functools import cached_property

import numpy as np
from scipy.ndimage import gaussian_filter

from linework.errors import ViewMapError

#: Orientations of the four directional density maps, radians (0, 45, 90, 135 degrees).
ORIENTATIONS = np.radians([0.0, 45.0, 90.0, 135.0])

# Length of the segment pieces that rasterisation drops into pixels (pixels); half a pixel
# keeps every pixel a line crosses from being skipped while staying cheap.
_SAMPLE_STEP = 0.5

# Below this filtered background-excluding weight a point has no foreground around it.
_MIN_WEIGHT = 1e-9


# --- buffers ---------------------------------------------------------------------------------


def pixel_centres(width, height):
    """Freestyle 2D coordinates of every pixel centre, bottom row first.

    Parameters
    ----------
    width, height : int

    Returns
    -------
    ndarray of shape (height * width, 2)
        Row ``j * width + i`` is ``(i + 0.5, j + 0.5)``.
    """
    jj, ii = np.mgrid[0:height, 0:width]
    return np.stack([ii.ravel() + 0.5, jj.ravel() + 0.5], axis=1).astype(np.float64)


def render_buffers(mesh, camera):
    """Ray-cast the depth, item and face buffers, one primary ray through each pixel centre.

    Rays start on the near plane and stop at the far plane, so geometry outside the clipping
    range is background, as in a z-buffer.

    Parameters
    ----------
    mesh : Mesh
    camera : Camera

    Returns
    -------
    depth : ndarray of shape (H, W), float64
        View depth (``camera.depth``) of the first hit; inf on the background.
    item : ndarray of shape (H, W), int32
        ``mesh.face_object`` of the hit face; -1 on the background.
    face : ndarray of shape (H, W), int64
        Index of the hit face; -1 on the background.
    """
    from linework.viewmap.raycast import RayCaster

    w, h = int(camera.width), int(camera.height)
    origins, directions = camera.rays(pixel_centres(w, h))
    # distance along each ray per unit of view depth (1 for orthographic rays)
    cos = directions @ np.asarray(camera.forward, float)
    origins = origins + directions * (camera.near / cos)[:, None]
    tmax = (camera.far - camera.near) / cos
    face, t = RayCaster.for_mesh(mesh).first_hit(origins, directions, tmax)
    hit = face >= 0
    depth = np.full(len(face), np.inf)
    if np.any(hit):
        points = origins[hit] + directions[hit] * t[hit, None]
        depth[hit] = camera.depth(points)
    item = np.full(len(face), -1, np.int32)
    item[hit] = mesh.face_object[face[hit]]
    return depth.reshape(h, w), item.reshape(h, w), face.reshape(h, w)


# --- image lookups ---------------------------------------------------------------------------


def _query_points(x, y):
    """Broadcast query coordinates to flat float arrays; returns (x, y, shape)."""
    x, y = np.broadcast_arrays(np.asarray(x, np.float64), np.asarray(y, np.float64))
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
        raise ViewMapError("map query coordinates must be finite")
    return x.ravel(), y.ravel(), x.shape


def _bilinear(image, u, v):
    """Bilinear interpolation of ``image[v, u]`` at continuous indices (clamped to the image).

    Parameters
    ----------
    image : ndarray of shape (h, w)
    u, v : ndarray of shape (N,)
        Column and row positions; integer values are pixel centres.

    Returns
    -------
    ndarray of shape (N,)
    """
    h, w = image.shape
    u = np.clip(u, 0.0, w - 1.0)
    v = np.clip(v, 0.0, h - 1.0)
    i0 = np.minimum(np.floor(u).astype(np.int64), max(w - 2, 0))
    j0 = np.minimum(np.floor(v).astype(np.int64), max(h - 2, 0))
    i1 = np.minimum(i0 + 1, w - 1)
    j1 = np.minimum(j0 + 1, h - 1)
    fu = u - i0
    fv = v - j0
    bottom = image[j0, i0] * (1.0 - fu) + image[j0, i1] * fu
    top = image[j1, i0] * (1.0 - fu) + image[j1, i1] * fu
    return bottom * (1.0 - fv) + top * fv


def _nearest_index(x, y, width, height):
    """Column and row of the pixel containing each point, clamped to the image."""
    i = np.clip(np.floor(x), 0, width - 1).astype(np.int64)
    j = np.clip(np.floor(y), 0, height - 1).astype(np.int64)
    return i, j


def _check_level(level, n_levels):
    if not (isinstance(level, int | np.integer) and 0 <= level < n_levels):
        raise ViewMapError(f"pyramid level must be an integer in [0, {n_levels - 1}], got {level}")
    return int(level)


# --- density ---------------------------------------------------------------------------------


def steerable_weights(angle):
    """Weights of a 2D direction in the four orientation maps (0, 45, 90, 135 degrees).

    A direction at angle ``delta`` (modulo 180 degrees) from orientation ``k`` gets the raw
    weight ``max(cos(2 * delta), 0) = max(2 cos^2(delta) - 1, 0)``, the cos^2 response with its
    isotropic part removed, as in Freestyle's steerable view map; only the one or two
    orientations within 45 degrees of the direction respond. The weights are then normalised
    to sum to 1, so the four maps always add up to the complete density map.

    Parameters
    ----------
    angle : float or ndarray of shape (N,)
        Direction angle in radians from the +x axis (y up); sign and half turns are ignored.

    Returns
    -------
    ndarray of shape (4,) or (N, 4)
    """
    a = np.asarray(angle, np.float64)
    raw = np.maximum(np.cos(2.0 * (a[..., None] - ORIENTATIONS)), 0.0)
    # cos(2 delta) of the two bracketing orientations sums to at least 1, so no zero division
    return raw / raw.sum(axis=-1, keepdims=True)


def _gaussian_pyramid(image, n_levels, sigma):
    """Levels 0..n_levels-1: level 0 is ``image``; each next level is blurred then halved.

    Level ``k`` pixel ``(i, j)`` is the sample at level-0 pixel ``(2^k i, 2^k j)``, so level
    ``k`` has shape ``(ceil(h / 2^k), ceil(w / 2^k))``. Borders reflect, which keeps the mass
    of lines near the image edge inside the image.
    """
    levels = [image]
    for _ in range(1, n_levels):
        prev = levels[-1]
        blurred = gaussian_filter(prev, sigma, mode="reflect") if sigma > 0 else prev
        levels.append(np.ascontiguousarray(blurred[::2, ::2]))
    return levels


class DensityPyramid:
    """View-map density (length of view edges per pixel) and its Gaussian pyramids.

    The polylines are cut into pieces of at most half a pixel; each piece adds its length to
    the pixel containing its midpoint, so a line crossing a pixel adds about 1 to it and the
    level-0 image sums to the length of line inside the picture. Levels above 0 are local
    averages of that count (line length per pixel area). Four more pyramids split each piece
    among the orientations 0, 45, 90 and 135 degrees with :func:`steerable_weights`; they add
    up to the complete map.

    Nothing is rasterised until the first query.

    Parameters
    ----------
    points : ndarray of shape (P, 2)
        Polyline vertices in Freestyle 2D coordinates.
    offsets : ndarray of shape (n + 1,), int
        Polyline ``k`` is ``points[offsets[k]:offsets[k + 1]]``; ``offsets[0] == 0`` and
        ``offsets[-1] == P``.
    width, height : int
        Image size in pixels.
    mask : ndarray of shape (n,), bool, optional
        Polylines to rasterise (all when absent), e.g. only the visible ones.
    levels : int, optional
        Highest pyramid level L (levels 0..L); by default the level where the image is 1x1.
    sigma : float
        Standard deviation, in pixels of the finer level, of the blur before each halving.
    timings : dict, optional
        Where to record seconds spent (a new dict when absent).
    """

    def __init__(
        self, points, offsets, width, height, mask=None, levels=None, sigma=1.0, timings=None
    ):
        self.width, self.height = int(width), int(height)
        if self.width < 1 or self.height < 1:
            raise ViewMapError(f"density map size must be at least 1x1, got {width}x{height}")
        points = np.asarray(points, np.float64)
        if points.size == 0:
            points = points.reshape(0, 2)
        offsets = np.asarray(offsets)
        if offsets.size == 0:
            offsets = np.zeros(1, np.int64)
        if points.ndim != 2 or points.shape[1] != 2:
            raise ViewMapError(f"polyline points must have shape (P, 2), got {points.shape}")
        if not np.all(np.isfinite(points)):
            raise ViewMapError("polyline points must be finite")
        if (
            offsets.ndim != 1
            or not np.issubdtype(offsets.dtype, np.integer)
            or offsets[0] != 0
            or offsets[-1] != len(points)
            or np.any(np.diff(offsets) < 0)
        ):
            raise ViewMapError(
                "polyline offsets must be non-decreasing integers from 0 to the number of points"
            )
        n_lines = len(offsets) - 1
        if mask is not None:
            mask = np.asarray(mask, bool)
            if mask.shape != (n_lines,):
                raise ViewMapError(f"polyline mask must have shape ({n_lines},), got {mask.shape}")
        if levels is None:
            levels = int(np.ceil(np.log2(max(self.width, self.height))))
        if not (isinstance(levels, int | np.integer) and levels >= 0):
            raise ViewMapError(f"pyramid levels must be a non-negative integer, got {levels}")
        if not (np.isfinite(sigma) and sigma >= 0):
            raise ViewMapError(f"pyramid sigma must be a non-negative number, got {sigma}")
        self.points = points
        self.offsets = offsets.astype(np.int64)
        self.mask = mask
        self.levels = int(levels)
        self.sigma = float(sigma)
        self.timings = {} if timings is None else timings

    @property
    def n_levels(self) -> int:
        """Number of pyramid levels, L + 1."""
        return self.levels + 1

    @cached_property
    def _samples(self):
        """Pixel index (row-major, bottom row first), length and angle of each line piece."""
        start = time.perf_counter()
        p, off = self.points, self.offsets
        line = np.repeat(np.arange(len(off) - 1), np.diff(off))
        # a segment joins point s to s + 1 when both belong to the same polyline
        s = np.flatnonzero(line[:-1] == line[1:]) if len(line) > 1 else np.zeros(0, np.int64)
        if self.mask is not None:
            s = s[self.mask[line[s]]]
        a, b = p[s], p[s + 1]
        d = b - a
        length = np.hypot(d[:, 0], d[:, 1])
        keep = length > 0
        a, d, length = a[keep], d[keep], length[keep]
        n = np.ceil(length / _SAMPLE_STEP).astype(np.int64)
        seg = np.repeat(np.arange(len(n)), n)
        # index of each piece within its segment: 0..n-1
        k = np.arange(len(seg)) - np.repeat(np.cumsum(n) - n, n)
        t = (k + 0.5) / n[seg]
        xy = a[seg] + d[seg] * t[:, None]
        weight = (length / n)[seg]
        angle = np.arctan2(d[:, 1], d[:, 0])[seg]
        inside = (
            (xy[:, 0] >= 0) & (xy[:, 0] < self.width) & (xy[:, 1] >= 0) & (xy[:, 1] < self.height)
        )
        xy, weight, angle = xy[inside], weight[inside], angle[inside]
        pixel = np.floor(xy[:, 1]).astype(np.int64) * self.width + np.floor(xy[:, 0]).astype(
            np.int64
        )
        self.timings["density_rasterise"] = time.perf_counter() - start
        return pixel, weight, angle

    def _count_image(self, weights):
        pixel = self._samples[0]
        counts = np.bincount(pixel, weights=weights, minlength=self.width * self.height)
        return counts.reshape(self.height, self.width)

    @cached_property
    def images(self):
        """Complete density pyramid, list of L + 1 ndarrays of shape (ceil(H/2^k), ceil(W/2^k))."""
        _, weight, _ = self._samples
        start = time.perf_counter()
        out = _gaussian_pyramid(self._count_image(weight), self.n_levels, self.sigma)
        self.timings["density_pyramid"] = time.perf_counter() - start
        return out

    @cached_property
    def directional_images(self):
        """Orientation pyramids: four lists (0, 45, 90, 135 degrees) like :attr:`images`."""
        _, weight, angle = self._samples
        start = time.perf_counter()
        w = steerable_weights(angle) * weight[:, None]
        out = [
            _gaussian_pyramid(self._count_image(w[:, o]), self.n_levels, self.sigma)
            for o in range(len(ORIENTATIONS))
        ]
        self.timings["directional_density_pyramids"] = time.perf_counter() - start
        return out

    def build(self):
        """Compute every pyramid now (they are otherwise built on first query)."""
        _ = self.images, self.directional_images
        return self

    @staticmethod
    def _read(image, x, y, level):
        """Bilinear read at level ``level`` of Freestyle 2D points given in level-0 pixels."""
        x, y, shape = _query_points(x, y)
        scale = 2.0**-level
        # level-k pixel i is the level-0 pixel 2^k i, whose centre is at x = 2^k i + 0.5
        return _bilinear(image, (x - 0.5) * scale, (y - 0.5) * scale).reshape(shape)

    def density(self, x, y, level=0):
        """Complete view-map density at points, read at a pyramid level.

        Parameters
        ----------
        x, y : float or ndarray
            Freestyle 2D coordinates in level-0 pixels.
        level : int

        Returns
        -------
        ndarray of the broadcast shape of ``x`` and ``y``
        """
        level = _check_level(level, self.n_levels)
        return self._read(self.images[level], x, y, level)

    def directional_density(self, x, y, orientation_index, level=0):
        """Density of view edges near one orientation (0: 0, 1: 45, 2: 90, 3: 135 degrees).

        Parameters
        ----------
        x, y : float or ndarray
            Freestyle 2D coordinates in level-0 pixels.
        orientation_index : int
        level : int

        Returns
        -------
        ndarray of the broadcast shape of ``x`` and ``y``
        """
        if not (isinstance(orientation_index, int | np.integer) and 0 <= orientation_index < 4):
            raise ViewMapError(f"orientation index must be 0, 1, 2 or 3, got {orientation_index}")
        level = _check_level(level, self.n_levels)
        return self._read(self.directional_images[int(orientation_index)][level], x, y, level)


def density_from_viewmap_polylines(
    points, offsets, width, height, levels=None, sigma=1.0, mask=None, timings=None
):
    """The :class:`DensityPyramid` of ragged 2D polylines (built lazily, on first query).

    Parameters
    ----------
    points : ndarray of shape (P, 2)
    offsets : ndarray of shape (n + 1,), int
    width, height : int
    levels : int, optional
    sigma : float
    mask : ndarray of shape (n,), bool, optional
    timings : dict, optional

    Returns
    -------
    DensityPyramid
    """
    return DensityPyramid(
        points, offsets, width, height, mask=mask, levels=levels, sigma=sigma, timings=timings
    )


# --- all maps of a view ----------------------------------------------------------------------


class AuxiliaryMaps:
    """Depth and item buffers, local depth statistics and view density of one view.

    Parameters
    ----------
    mesh : Mesh
    camera : Camera
    polylines : tuple of (points (P, 2), offsets (n + 1,)) or (points, offsets, mask), optional
        The view map's edges as 2D polylines, for the density maps; may also be given later
        with :meth:`set_view_map_polylines`.
    density_levels : int, optional
        Highest density pyramid level (see :class:`DensityPyramid`).
    density_sigma : float
        Blur of the density pyramids, pixels.

    Attributes
    ----------
    timings : dict
        Seconds spent building each map: ``"depth_item_buffer"``, ``"depth_statistics[s]"`` for
        each Gaussian scale ``s``, ``"density_rasterise"``, ``"density_pyramid"``,
        ``"directional_density_pyramids"``.
    """

    def __init__(self, mesh, camera, polylines=None, density_levels=None, density_sigma=1.0):
        self.mesh = mesh
        self.camera = camera
        self.width, self.height = int(camera.width), int(camera.height)
        self.timings = {}
        self._depth_stats = {}
        self._density_levels = density_levels
        self._density_sigma = density_sigma
        self._polylines = None
        if polylines is not None:
            self.set_view_map_polylines(*polylines)

    # --- buffers -------------------------------------------------------------------------

    @cached_property
    def _buffers(self):
        start = time.perf_counter()
        out = render_buffers(self.mesh, self.camera)
        self.timings["depth_item_buffer"] = time.perf_counter() - start
        return out

    @cached_property
    def depth(self):
        """View depth buffer, ndarray of shape (H, W), row 0 at the bottom; inf = background."""
        return self._buffers[0]

    @cached_property
    def item(self):
        """Object index buffer, ndarray of shape (H, W), int32; -1 = background."""
        return self._buffers[1]

    @cached_property
    def face(self):
        """Face index buffer, ndarray of shape (H, W), int64; -1 = background."""
        return self._buffers[2]

    def depth_at(self, x, y):
        """View depth of the pixel containing each point (inf on the background)."""
        x, y, shape = _query_points(x, y)
        i, j = _nearest_index(x, y, self.width, self.height)
        return self.depth[j, i].reshape(shape)

    def item_at(self, x, y):
        """Object index of the pixel containing each point (-1 on the background)."""
        x, y, shape = _query_points(x, y)
        i, j = _nearest_index(x, y, self.width, self.height)
        return self.item[j, i].reshape(shape)

    # --- local depth statistics ----------------------------------------------------------

    def _statistics_images(self, scale):
        """Gaussian-filtered weight, depth and squared depth (background weight 0) at a scale.

        Depths are taken relative to the mean foreground depth so that E[d^2] - E[d]^2 does
        not cancel catastrophically far from the camera.
        """
        if not (np.isfinite(scale) and scale >= 0):
            raise ViewMapError(f"depth statistics scale must be a non-negative number, got {scale}")
        scale = float(scale)
        cached = self._depth_stats.get(scale)
        if cached is not None:
            return cached
        depth = self.depth
        start = time.perf_counter()
        mask = np.isfinite(depth)
        ref = float(depth[mask].mean()) if np.any(mask) else 0.0
        d = np.where(mask, depth - ref, 0.0)
        # constant mode: outside the image there is no foreground, like the background
        filt = [
            gaussian_filter(img, scale, mode="constant", cval=0.0)
            for img in (mask.astype(np.float64), d, d * d)
        ]
        cached = (ref, *filt)
        self._depth_stats[scale] = cached
        self.timings[f"depth_statistics[{scale:g}]"] = time.perf_counter() - start
        return cached

    def _moments(self, x, y, scale):
        ref, m, s1, s2 = self._statistics_images(scale)
        x, y, shape = _query_points(x, y)
        u, v = x - 0.5, y - 0.5
        weight = _bilinear(m, u, v)
        first = _bilinear(s1, u, v)
        second = _bilinear(s2, u, v)
        ok = weight > _MIN_WEIGHT
        mean = np.divide(first, weight, out=np.zeros_like(first), where=ok)
        sq = np.divide(second, weight, out=np.zeros_like(second), where=ok)
        return ref, mean, sq, ok, shape

    def average_depth(self, x, y, scale):
        """Local mean view depth in a Gaussian window, background excluded.

        Parameters
        ----------
        x, y : float or ndarray
            Freestyle 2D coordinates.
        scale : float
            Standard deviation of the window, pixels.

        Returns
        -------
        ndarray of the broadcast shape of ``x`` and ``y``
            inf where the window holds no foreground.
        """
        ref, mean, _, ok, shape = self._moments(x, y, scale)
        return np.where(ok, mean + ref, np.inf).reshape(shape)

    def depth_variance(self, x, y, scale):
        """Local variance of view depth in a Gaussian window, background excluded.

        Parameters
        ----------
        x, y : float or ndarray
            Freestyle 2D coordinates.
        scale : float
            Standard deviation of the window, pixels.

        Returns
        -------
        ndarray of the broadcast shape of ``x`` and ``y``
            E[d^2] - E[d]^2 clipped at 0; 0 where the window holds no foreground.
        """
        _, mean, sq, ok, shape = self._moments(x, y, scale)
        return np.where(ok, np.maximum(sq - mean * mean, 0.0), 0.0).reshape(shape)

    # --- density -------------------------------------------------------------------------

    def set_view_map_polylines(self, points, offsets, mask=None):
        """Give the view map's edges as 2D polylines; resets the density maps.

        Parameters
        ----------
        points : ndarray of shape (P, 2)
        offsets : ndarray of shape (n + 1,), int
        mask : ndarray of shape (n,), bool, optional
        """
        self._polylines = (points, offsets, mask)
        self.__dict__.pop("density_pyramid", None)

    @cached_property
    def density_pyramid(self):
        """The view map's :class:`DensityPyramid` (needs :meth:`set_view_map_polylines`)."""
        if self._polylines is None:
            raise ViewMapError("view density needs the view map's polylines; none were given")
        points, offsets, mask = self._polylines
        return DensityPyramid(
            points,
            offsets,
            self.width,
            self.height,
            mask=mask,
            levels=self._density_levels,
            sigma=self._density_sigma,
            timings=self.timings,
        )

    def density(self, x, y, level=0):
        """Complete view-map density at points (see :meth:`DensityPyramid.density`)."""
        return self.density_pyramid.density(x, y, level)

    def directional_density(self, x, y, orientation_index, level=0):
        """Directional view-map density (see :meth:`DensityPyramid.directional_density`)."""
        return self.density_pyramid.directional_density(x, y, orientation_index, level)

    def build_all(self):
        """Build every map now (the depth and item buffers and the density pyramids), so
        that their cost can be timed apart from the view map's."""
        _ = self._buffers
        self.density_pyramid.build()
        return self
