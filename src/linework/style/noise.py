"""Gradient (Perlin) noise in 1, 2 and 3 dimensions, and turbulence, as Freestyle's ``Noise``.

Seeded: the same seed gives the same values. Without a seed the generator of the running style
module's context is used, so a render's ``--seed`` decides every value.
"""

from __future__ import annotations

import numpy as np

from linework.style.vector import as_array


def _fade(t):
    return t * t * t * (t * (t * 6.0 - 15.0) + 10.0)


class Noise:
    """Smooth noise and turbulence.

    Parameters
    ----------
    seed : int
        Seed of the permutation and gradient tables; -1 draws it from the running style
        module's random generator (or 0 outside a style module).
    """

    def __init__(self, seed=-1):
        if seed is None or int(seed) < 0:
            from linework.style import context

            ctx = context._current
            seed = int(ctx.rng.integers(0, 2**31 - 1)) if ctx is not None else 0
        rng = np.random.default_rng(int(seed))
        self._perm = np.tile(rng.permutation(256), 2)
        self._g1 = rng.uniform(-1.0, 1.0, 256)
        g2 = rng.normal(size=(256, 2))
        self._g2 = g2 / np.linalg.norm(g2, axis=1, keepdims=True)
        g3 = rng.normal(size=(256, 3))
        self._g3 = g3 / np.linalg.norm(g3, axis=1, keepdims=True)
        self._rng = rng

    @property
    def name(self):
        return "Noise"

    def rand(self, x=0.0):
        """A uniform random value in [0, 1)."""
        return float(self._rng.random())

    # --- noise --------------------------------------------------------------------------

    def _noise1(self, x):
        x = np.asarray(x, float)
        i = np.floor(x).astype(np.int64)
        f = x - i
        i0, i1 = i & 255, (i + 1) & 255
        a = self._g1[self._perm[i0]] * f
        b = self._g1[self._perm[i1]] * (f - 1.0)
        return 2.0 * (a + _fade(f) * (b - a))

    def _noise2(self, p):
        p = np.asarray(p, float).reshape(-1, 2)
        i = np.floor(p).astype(np.int64)
        f = p - i
        out = np.zeros(len(p))
        u = _fade(f)
        corners = []
        for dx in (0, 1):
            for dy in (0, 1):
                h = self._perm[self._perm[(i[:, 0] + dx) & 255] + ((i[:, 1] + dy) & 255)]
                g = self._g2[h]
                d = f - np.array([dx, dy])
                corners.append(np.einsum("ij,ij->i", g, d))
        n00, n01, n10, n11 = corners
        nx0 = n00 + u[:, 0] * (n10 - n00)
        nx1 = n01 + u[:, 0] * (n11 - n01)
        out = nx0 + u[:, 1] * (nx1 - nx0)
        return 1.4 * out

    def _noise3(self, p):
        p = np.asarray(p, float).reshape(-1, 3)
        i = np.floor(p).astype(np.int64)
        f = p - i
        u = _fade(f)
        vals = {}
        for dx in (0, 1):
            for dy in (0, 1):
                for dz in (0, 1):
                    h = self._perm[
                        self._perm[self._perm[(i[:, 0] + dx) & 255] + ((i[:, 1] + dy) & 255)]
                        + ((i[:, 2] + dz) & 255)
                    ]
                    d = f - np.array([dx, dy, dz])
                    vals[dx, dy, dz] = np.einsum("ij,ij->i", self._g3[h], d)

        def lerp(a, b, t):
            return a + t * (b - a)

        x00 = lerp(vals[0, 0, 0], vals[1, 0, 0], u[:, 0])
        x01 = lerp(vals[0, 0, 1], vals[1, 0, 1], u[:, 0])
        x10 = lerp(vals[0, 1, 0], vals[1, 1, 0], u[:, 0])
        x11 = lerp(vals[0, 1, 1], vals[1, 1, 1], u[:, 0])
        y0 = lerp(x00, x10, u[:, 1])
        y1 = lerp(x01, x11, u[:, 1])
        return 1.2 * lerp(y0, y1, u[:, 2])

    def smoothNoise1(self, v):  # noqa: N802 - Freestyle's name
        """Smooth noise in [-1, 1] of a float."""
        return float(np.clip(self._noise1(float(v)), -1.0, 1.0))

    def smoothNoise2(self, v):  # noqa: N802
        """Smooth noise in [-1, 1] of a 2D point."""
        return float(np.clip(self._noise2(as_array(v)[:2])[0], -1.0, 1.0))

    def smoothNoise3(self, v):  # noqa: N802
        """Smooth noise in [-1, 1] of a 3D point."""
        return float(np.clip(self._noise3(as_array(v)[:3])[0], -1.0, 1.0))

    def _turbulence(self, noise, p, freq, amp, oct):  # noqa: A002 - Freestyle's name
        total = 0.0
        f, a = float(freq), float(amp)
        for _ in range(max(int(oct), 1)):
            total += a * abs(noise(p * f))
            f *= 2.0
            a *= 0.5
        return total

    def turbulence1(self, v, freq, amp, oct=4):  # noqa: A002
        """Sum of octaves of |noise| of a float."""
        return float(self._turbulence(lambda x: self._noise1(x), float(v), freq, amp, oct))

    def turbulence2(self, v, freq, amp, oct=4):  # noqa: A002
        """Sum of octaves of |noise| of a 2D point."""
        p = as_array(v)[:2]
        return float(self._turbulence(lambda x: self._noise2(x)[0], p, freq, amp, oct))

    def turbulence3(self, v, freq, amp, oct=4):  # noqa: A002
        """Sum of octaves of |noise| of a 3D point."""
        p = as_array(v)[:3]
        return float(self._turbulence(lambda x: self._noise3(x)[0], p, freq, amp, oct))

    def turbulence_smooth(self, v, oct=8):  # noqa: A002
        """Smooth turbulence (signed octaves) of a float."""
        total, f, a = 0.0, 1.0, 1.0
        for _ in range(max(int(oct), 1)):
            total += a * float(self._noise1(float(v) * f))
            f *= 2.0
            a *= 0.5
        return total

    # vectorised forms for array shaders
    def noise1_array(self, x):
        """Noise of an array of floats, ndarray of the same shape."""
        return np.clip(self._noise1(x), -1.0, 1.0)

    def noise2_array(self, p):
        """Noise of an (N, 2) array of points, ndarray of shape (N,)."""
        return np.clip(self._noise2(p), -1.0, 1.0)
