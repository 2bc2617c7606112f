"""A small vector type with the parts of Blender's ``mathutils.Vector`` that style modules use.

Points, directions and colours that the Freestyle API hands to style modules are
:class:`Vector` objects: indexable, iterable, with ``x``/``y``/``z`` accessors, arithmetic,
``length``, ``dot``, ``cross``, ``normalized`` and ``angle``. While a style module runs,
``import mathutils`` resolves to a module holding this class when the real one is absent.
"""

from __future__ import annotations

import math

import numpy as np


class Vector:
    """A 2D, 3D or 4D vector of floats.

    Parameters
    ----------
    values : sequence of float
    """

    __slots__ = ("_v",)

    def __init__(self, values=(0.0, 0.0, 0.0)):
        self._v = np.array(values, dtype=np.float64).ravel()

    @classmethod
    def _wrap(cls, array):
        out = cls.__new__(cls)
        out._v = array
        return out

    # --- sequence ------------------------------------------------------------------------

    def __len__(self):
        return len(self._v)

    def __getitem__(self, i):
        item = self._v[i]
        return Vector._wrap(item.copy()) if isinstance(i, slice) else float(item)

    def __setitem__(self, i, value):
        self._v[i] = value

    def __iter__(self):
        return iter(self._v.tolist())

    def __array__(self, dtype=None, copy=None):
        return self._v.astype(dtype) if dtype is not None else self._v.copy()

    def to_tuple(self, precision=None):
        values = self._v.tolist()
        return (
            tuple(round(v, precision) for v in values) if precision is not None else tuple(values)
        )

    def copy(self):
        return Vector._wrap(self._v.copy())

    __copy__ = copy

    def __repr__(self):
        return "Vector((" + ", ".join(f"{v:.4f}" for v in self._v) + "))"

    # --- components ----------------------------------------------------------------------

    def _get(i):  # noqa: N805 - a property factory, not a method
        def getter(self):
            return float(self._v[i])

        def setter(self, value):
            self._v[i] = value

        return property(getter, setter)

    x = _get(0)
    y = _get(1)
    z = _get(2)
    w = _get(3)
    del _get

    @property
    def xy(self):
        return Vector._wrap(self._v[:2].copy())

    @property
    def xyz(self):
        return Vector._wrap(self._v[:3].copy())

    # --- arithmetic ----------------------------------------------------------------------

    @staticmethod
    def _other(other):
        return other._v if isinstance(other, Vector) else np.asarray(other, dtype=np.float64)

    def __add__(self, other):
        return Vector._wrap(self._v + self._other(other))

    __radd__ = __add__

    def __sub__(self, other):
        return Vector._wrap(self._v - self._other(other))

    def __rsub__(self, other):
        return Vector._wrap(self._other(other) - self._v)

    def __mul__(self, other):
        if isinstance(other, Vector):  # mathutils: Vector * Vector is the element-wise product
            return Vector._wrap(self._v * other._v)
        return Vector._wrap(self._v * float(other))

    __rmul__ = __mul__

    def __matmul__(self, other):
        return float(np.dot(self._v, self._other(other)))

    def __truediv__(self, other):
        return Vector._wrap(self._v / float(other))

    def __neg__(self):
        return Vector._wrap(-self._v)

    def __pos__(self):
        return self.copy()

    def __iadd__(self, other):
        self._v = self._v + self._other(other)
        return self

    def __isub__(self, other):
        self._v = self._v - self._other(other)
        return self

    def __imul__(self, other):
        self._v = self._v * (other._v if isinstance(other, Vector) else float(other))
        return self

    def __itruediv__(self, other):
        self._v = self._v / float(other)
        return self

    def __eq__(self, other):
        try:
            o = self._other(other)
        except (TypeError, ValueError):
            return NotImplemented
        return o.shape == self._v.shape and bool(np.all(self._v == o))

    def __hash__(self):
        return hash(tuple(self._v.tolist()))

    # --- geometry ------------------------------------------------------------------------

    @property
    def length(self):
        return float(math.sqrt(float(np.dot(self._v, self._v))))

    @length.setter
    def length(self, value):
        n = self.length
        if n > 0:
            self._v = self._v * (float(value) / n)

    @property
    def length_squared(self):
        return float(np.dot(self._v, self._v))

    def dot(self, other):
        return float(np.dot(self._v, self._other(other)))

    def cross(self, other):
        o = self._other(other)
        if len(self._v) == 2:
            return float(self._v[0] * o[1] - self._v[1] * o[0])
        return Vector._wrap(np.cross(self._v, o))

    def normalized(self):
        n = self.length
        return Vector._wrap(self._v / n if n > 0 else self._v.copy())

    def normalize(self):
        n = self.length
        if n > 0:
            self._v = self._v / n

    def angle(self, other, fallback=None):
        o = self._other(other)
        na, nb = self.length, float(np.linalg.norm(o))
        if na == 0 or nb == 0:
            if fallback is not None:
                return fallback
            raise ValueError("Vector.angle(other): zero length vectors have no valid angle")
        c = float(np.dot(self._v, o)) / (na * nb)
        return math.acos(max(-1.0, min(1.0, c)))

    def angle_signed(self, other, fallback=None):
        o = self._other(other)
        if self.length == 0 or float(np.linalg.norm(o)) == 0:
            if fallback is not None:
                return fallback
            raise ValueError("Vector.angle_signed(other): zero length vectors have no valid angle")
        return (
            math.atan2(self._v[0] * o[1] - self._v[1] * o[0], self._v[0] * o[0] + self._v[1] * o[1])
            * -1.0
        )

    def lerp(self, other, factor):
        o = self._other(other)
        return Vector._wrap(self._v + (o - self._v) * float(factor))

    def orthogonal(self):
        if len(self._v) == 2:
            return Vector((-self._v[1], self._v[0]))
        a = np.array([1.0, 0.0, 0.0]) if abs(self._v[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
        return Vector._wrap(np.cross(self._v, a))

    def to_2d(self):
        return Vector._wrap(self._v[:2].copy())

    def to_3d(self):
        out = np.zeros(3)
        out[: min(3, len(self._v))] = self._v[:3]
        return Vector._wrap(out)

    def zero(self):
        self._v = np.zeros_like(self._v)


def as_array(value, n=None):
    """A :class:`Vector`, tuple or array as a float ndarray (of length ``n`` if given)."""
    a = value._v if isinstance(value, Vector) else np.asarray(value, dtype=np.float64).ravel()
    if n is not None and len(a) != n:
        raise ValueError(f"expected {n} components, got {len(a)}")
    return a


# --- the rest of mathutils.Vector's surface ------------------------------------------------


def _swizzle(names):
    index = ["xyzw".index(c) for c in names]

    def getter(self):
        if max(index) >= len(self._v):
            raise AttributeError(f"Vector of length {len(self._v)} has no component '{names}'")
        return Vector._wrap(self._v[index].copy())

    def setter(self, value):
        if len(set(index)) != len(index):
            raise AttributeError(f"cannot assign to the repeating swizzle '{names}'")
        self._v[index] = as_array(value, len(index))

    return property(getter, setter)


def _install_swizzles():
    import itertools

    for n in (2, 3, 4):
        for combo in itertools.product("xyzw", repeat=n):
            name = "".join(combo)
            if name not in Vector.__dict__:
                setattr(Vector, name, _swizzle(name))


def _fill(cls, size, fill=0.0):
    return cls(np.full(int(size), float(fill)))


def _linspace(cls, start, stop, size):
    return cls(np.linspace(float(start), float(stop), int(size)))


def _range(cls, start, stop=None, step=1):
    if stop is None:
        start, stop = 0, start
    return cls(np.arange(start, stop, step, dtype=float))


def _repeat(cls, vector, size):
    return cls(np.resize(as_array(vector), int(size)))


def _resized(self, size):
    out = np.zeros(int(size))
    k = min(int(size), len(self._v))
    out[:k] = self._v[:k]
    return Vector._wrap(out)


def _resize(self, size):
    self._v = _resized(self, size)._v


def _project(self, other):
    o = as_array(other)
    den = float(np.dot(o, o))
    return Vector._wrap(o * (float(np.dot(self._v, o)) / den if den > 0 else 0.0))


def _reflect(self, mirror):
    n = as_array(mirror)
    n = n / np.linalg.norm(n) if np.linalg.norm(n) > 0 else n
    return Vector._wrap(self._v - 2.0 * float(np.dot(self._v, n)) * n)


def _slerp(self, other, factor, fallback=None):
    a, b = self.normalized()._v, Vector(as_array(other)).normalized()._v
    la, lb = self.length, float(np.linalg.norm(as_array(other)))
    omega = math.acos(max(-1.0, min(1.0, float(np.dot(a, b)))))
    if la == 0 or lb == 0 or math.sin(omega) < 1e-12:
        if fallback is not None:
            return fallback
        raise ValueError("Vector.slerp(): zero length or opposite vectors have no valid path")
    t = float(factor)
    direction = (math.sin((1 - t) * omega) * a + math.sin(t * omega) * b) / math.sin(omega)
    return Vector._wrap(direction * ((1 - t) * la + t * lb))


def _rotate(self, other):
    """Rotate by a 2x2 / 3x3 matrix (nested sequences or an array)."""
    m = np.asarray(other, float)
    self._v = m @ self._v


def _rotation_difference(self, other):
    raise NotImplementedError("quaternions are not available in linework's Vector")


def _to_track_quat(self, track="Z", up="Y"):
    raise NotImplementedError("quaternions are not available in linework's Vector")


for _name, _fn in {
    "resized": _resized,
    "resize": _resize,
    "resize_2d": lambda self: _resize(self, 2),
    "resize_3d": lambda self: _resize(self, 3),
    "resize_4d": lambda self: _resize(self, 4),
    "to_4d": lambda self: _resized(self, 4),
    "project": _project,
    "reflect": _reflect,
    "slerp": _slerp,
    "rotate": _rotate,
    "rotation_difference": _rotation_difference,
    "to_track_quat": _to_track_quat,
    "negate": lambda self: setattr(self, "_v", -self._v),
    "freeze": lambda self: self,
}.items():
    setattr(Vector, _name, _fn)
Vector.Fill = classmethod(_fill)
Vector.Linspace = classmethod(_linspace)
Vector.Range = classmethod(_range)
Vector.Repeat = classmethod(_repeat)
Vector.magnitude = Vector.length
Vector.is_frozen = property(lambda self: False)
Vector.is_valid = property(lambda self: True)
Vector.is_wrapped = property(lambda self: False)
Vector.owner = property(lambda self: None)
_install_swizzles()
del _name, _fn
