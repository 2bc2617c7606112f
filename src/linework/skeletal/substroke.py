"""Sub-stroke applications inside a definition, and how a recursive stroke stops (§5.3).

A higher-order definition holds, besides its picture items, applications of other
definitions: a definition *name* (looked up in a library when the stroke is drawn, so an
edited definition changes every application of it at the next render), a path in definition
coordinates, a width, a shear, a joint. The special name ``self`` is the definition that holds
the sub-stroke: a recursive stroke. How such a stroke is drawn is :mod:`compose`'s job; this
module only holds the data and its JSON.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from linework.errors import DocumentError

SELF = "self"
JOINTS = ("mitre", "bevel", "round")
RENDERINGS = ("escape", "measured")
DEFAULT_TERMINAL = "rectangle"


@dataclass
class SubStroke:
    """One application of a definition inside another definition.

    Parameters
    ----------
    definition : str
        The applied definition's name, or ``"self"``.
    ctrl : ndarray of shape (K, 4, 2)
        Its path in definition coordinates, as cubics (lines with inner points at thirds).
    is_line : ndarray of shape (K,), bool
    closed : bool
    width : float
        In definition units (the main stroke's width scales it, see :mod:`compose`).
    shear : float
        Radians.
    joint : {"mitre", "bevel", "round"}
    miter_limit : float
    reverse : bool
    mirror : bool
        Apply the definition mirrored across its backbone (left and right swapped): how
        a recursive plant puts its branches on alternate sides.
    color : str, optional
        ``#rrggbb`` that overrides the sub-stroke picture's colours.
    id : str, optional
        A name for anchoring parts to select it by.
    """

    definition: str
    ctrl: np.ndarray
    is_line: np.ndarray
    closed: bool = False
    width: float = 1.0
    shear: float = 0.0
    joint: str = "mitre"
    miter_limit: float = 4.0
    reverse: bool = False
    mirror: bool = False
    color: str | None = None
    id: str | None = None

    def __post_init__(self):
        if not isinstance(self.definition, str) or not self.definition:
            raise DocumentError("a sub-stroke needs the name of a definition")
        self.ctrl = np.asarray(self.ctrl, float).reshape(-1, 4, 2)
        self.is_line = np.asarray(self.is_line, bool).reshape(-1)
        if len(self.ctrl) == 0 or len(self.is_line) != len(self.ctrl):
            raise DocumentError(f"sub-stroke {self.definition!r}: its path has no segments")
        if not np.all(np.isfinite(self.ctrl)):
            raise DocumentError(f"sub-stroke {self.definition!r}: its path is not finite")
        if np.all(self.ctrl == self.ctrl[0, 0]):
            raise DocumentError(f"sub-stroke {self.definition!r}: zero-length path")
        w = float(self.width)
        if not (w > 0 and math.isfinite(w)):
            raise DocumentError(f"sub-stroke {self.definition!r}: width must be positive, "
                                f"got {self.width!r}")
        self.width = w
        if not abs(float(self.shear)) < math.pi / 2:
            raise DocumentError(f"sub-stroke {self.definition!r}: shear must lie strictly "
                                "between -90 and 90 degrees")
        self.shear = float(self.shear)
        self.joint = "mitre" if self.joint == "miter" else self.joint
        if self.joint not in JOINTS:
            raise DocumentError(f"sub-stroke {self.definition!r}: joint must be mitre, bevel "
                                f"or round, got {self.joint!r}")

    @property
    def sign(self):
        """−1 for a mirrored sub-stroke (its width is applied negated), else 1."""
        return -1.0 if self.mirror else 1.0

    @classmethod
    def from_d(cls, definition, d, width, **kw):
        """A sub-stroke along SVG path data ``d`` (one sub-path; arcs become cubics)."""
        from linework.skeletal.definition import _subpaths_from_d

        subs = _subpaths_from_d(d)
        if len(subs) != 1:
            raise DocumentError(f"sub-stroke {definition!r}: its path must be one sub-path, "
                                f"got {len(subs)}")
        sp = subs[0]
        return cls(definition, sp.ctrl, sp.is_line, sp.closed, width, **kw)

    def d(self):
        """SVG path data of the path, lossless."""
        from linework.skeletal.definition import SubPath

        return SubPath(self.ctrl, self.is_line, self.closed).d()

    def to_json(self):
        out = {"definition": self.definition, "d": self.d(), "width": self.width,
               "shear": math.degrees(self.shear)}
        if self.joint != "mitre":
            out["joint"] = self.joint
        if self.miter_limit != 4.0:
            out["miter_limit"] = self.miter_limit
        if self.reverse:
            out["reverse"] = True
        if self.mirror:
            out["mirror"] = True
        if self.color is not None:
            out["color"] = self.color
        if self.id is not None:
            out["id"] = self.id
        return out

    @classmethod
    def from_json(cls, data, where="substrokes[0]"):
        keys = {"definition", "d", "width", "shear", "joint", "miter_limit", "reverse",
                "mirror", "color", "id"}
        if not isinstance(data, dict):
            raise DocumentError(f"{where} must be an object")
        extra = sorted(set(data) - keys)
        if extra:
            raise DocumentError(f"{where}: unknown key {extra[0]!r} "
                                f"(expected {', '.join(sorted(keys))})")
        for key in ("definition", "d", "width"):
            if key not in data:
                raise DocumentError(f"{where}: missing key {key!r}")
        shear = data.get("shear", 0.0)
        if isinstance(shear, bool) or not isinstance(shear, int | float):
            raise DocumentError(f"{where}.shear must be a number of degrees")
        width = data["width"]
        if isinstance(width, bool) or not isinstance(width, int | float):
            raise DocumentError(f"{where}.width must be a number")
        if not isinstance(data["d"], str):
            raise DocumentError(f"{where}.d must be SVG path data (a string)")
        try:
            return cls.from_d(str(data["definition"]), data["d"], float(width),
                              shear=math.radians(float(shear)),
                              joint=data.get("joint", "mitre"),
                              miter_limit=float(data.get("miter_limit", 4.0)),
                              reverse=bool(data.get("reverse", False)),
                              mirror=bool(data.get("mirror", False)),
                              color=data.get("color"), id=data.get("id"))
        except DocumentError as exc:
            raise DocumentError(f"{where}: {str(exc).rstrip(': ')}") from None


@dataclass
class Recursion:
    """How a recursive stroke (one with ``self`` sub-strokes) is drawn and stopped.

    Parameters
    ----------
    max_depth : int, optional
        Levels of the definition drawn (the top application is level 1); at the last level
        every ``self`` application is drawn as the terminal stroke instead.
    min_size : float, optional
        A ``self`` application smaller than this (the larger of its path length and its
        width, in output units) is drawn as the terminal stroke.
    terminal : str or StrokeDefinition, optional
        The stroke drawn at the last level (default: the rectangle).
    rendering : {"escape", "measured"}
        Escape-time rendering (clean strokes) or measured rendering (random iteration: a
        quick approximate picture made of dots).
    points, seed, dot : int, int, float
        Measured rendering: how many dots, the random seed, the dot size (output units).
    """

    max_depth: int | None = None
    min_size: float | None = None
    terminal: object = None
    rendering: str = "escape"
    points: int = 20000
    seed: int = 0
    dot: float = 1.0

    def __post_init__(self):
        if self.max_depth is not None:
            if isinstance(self.max_depth, bool) or int(self.max_depth) != self.max_depth \
                    or self.max_depth < 1:
                raise DocumentError(f"recursion max_depth must be a whole number of levels, "
                                    f"at least 1, got {self.max_depth!r}")
            self.max_depth = int(self.max_depth)
        if self.min_size is not None:
            m = float(self.min_size)
            if not (m > 0 and math.isfinite(m)):
                raise DocumentError(f"recursion min_size must be positive, got "
                                    f"{self.min_size!r}")
            self.min_size = m
        if self.rendering not in RENDERINGS:
            raise DocumentError(f"recursion rendering must be escape or measured, got "
                                f"{self.rendering!r}")
        if int(self.points) < 1:
            raise DocumentError("recursion points must be at least 1")
        self.points = int(self.points)
        if not float(self.dot) > 0:
            raise DocumentError("recursion dot must be positive")

    @property
    def capped(self):
        """Whether anything stops the recursion (a depth cap or a minimum size)."""
        return self.max_depth is not None or self.min_size is not None

    def to_json(self):
        from linework.skeletal.definition import StrokeDefinition

        out = {}
        if self.max_depth is not None:
            out["max_depth"] = self.max_depth
        if self.min_size is not None:
            out["min_size"] = self.min_size
        if isinstance(self.terminal, StrokeDefinition):
            out["terminal"] = self.terminal.to_json()
        elif self.terminal is not None:
            out["terminal"] = str(self.terminal)
        if self.rendering != "escape":
            out["rendering"] = self.rendering
            out["points"] = self.points
            out["seed"] = self.seed
            out["dot"] = self.dot
        return out

    @classmethod
    def from_json(cls, data, where="recursion"):
        from linework.skeletal.definition import FORMAT, StrokeDefinition

        keys = {"max_depth", "min_size", "terminal", "rendering", "points", "seed", "dot"}
        if not isinstance(data, dict):
            raise DocumentError(f"{where} must be an object")
        extra = sorted(set(data) - keys)
        if extra:
            raise DocumentError(f"{where}: unknown key {extra[0]!r} "
                                f"(expected {', '.join(sorted(keys))})")
        terminal = data.get("terminal")
        if isinstance(terminal, dict):
            try:
                terminal = StrokeDefinition.from_json({"format": FORMAT, **terminal})
            except DocumentError as exc:
                raise DocumentError(f"{where}.terminal: {exc}") from None
        elif terminal is not None and not isinstance(terminal, str):
            raise DocumentError(f"{where}.terminal must be a definition name or a definition")
        for key in ("max_depth", "min_size", "points", "seed", "dot"):
            v = data.get(key)
            if v is not None and (isinstance(v, bool) or not isinstance(v, int | float)):
                raise DocumentError(f"{where}.{key} must be a number, got {v!r}")
        try:
            return cls(max_depth=data.get("max_depth"), min_size=data.get("min_size"),
                       terminal=terminal, rendering=data.get("rendering", "escape"),
                       points=data.get("points", 20000), seed=int(data.get("seed", 0)),
                       dot=float(data.get("dot", 1.0)))
        except DocumentError as exc:
            raise DocumentError(f"{where}: {exc}") from None


__all__ = ["DEFAULT_TERMINAL", "RENDERINGS", "SELF", "Recursion", "SubStroke"]
