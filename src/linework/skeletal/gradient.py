"""Colour gradients of a stroke definition's picture: gradation lines and points (§7).

A :class:`Gradient` is a colour field over *definition coordinates* (the backbone from (0, 0)
to (L, 0)). It is evaluated, as SVG defines it, in its own *gradient coordinates*: a linear
gradient's parameter is the projection onto the vector (x1, y1) → (x2, y2), so its isolines,
the gradation lines, are the lines perpendicular to it; a radial gradient's is the smallest
circle of the family between the focal circle (fx, fy, fr) and the end circle (cx, cy, r)
through the point, so its isolines are circles about the gradation point. ``to_gradient``
(3×3, homogeneous) takes definition coordinates to gradient coordinates: the inverse of the
SVG chain gradientTransform → bounding-box units → the element's transforms → the definition
box's inverse. Because the field lives in definition coordinates, and the picture's points are
carried there by the skeletal map, the gradation lines bend with the flesh.

:func:`gradients_from_svg` reads every ``linearGradient`` and ``radialGradient`` of an SVG
text (with ``href`` inheritance of attributes and stops); :func:`gradient_for` turns one into
a :class:`Gradient` for the element that references it.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass

import numpy as np

from linework.errors import DocumentError

KINDS = ("linear", "radial")
SPREADS = ("pad", "reflect", "repeat")
_SVG = "{http://www.w3.org/2000/svg}"
_XLINK = "{http://www.w3.org/1999/xlink}href"
_GEOMETRY = ("x1", "y1", "x2", "y2", "cx", "cy", "r", "fx", "fy", "fr",
             "gradientUnits", "gradientTransform", "spreadMethod")


@dataclass
class Gradient:
    """A linear or radial colour gradient over definition coordinates.

    Attributes
    ----------
    kind : {"linear", "radial"}
    offsets : ndarray of shape (K,)
        Stop offsets, non-decreasing, in [0, 1].
    colors : ndarray of shape (K, 4)
        Stop colours, straight (not premultiplied) RGBA in [0, 1].
    coords : tuple of float
        ``(x1, y1, x2, y2)`` (linear) or ``(cx, cy, r, fx, fy, fr)`` (radial), in gradient
        coordinates.
    to_gradient : ndarray of shape (3, 3)
        Definition coordinates → gradient coordinates (homogeneous).
    spread : {"pad", "reflect", "repeat"}
    """

    kind: str
    offsets: np.ndarray
    colors: np.ndarray
    coords: tuple
    to_gradient: np.ndarray
    spread: str = "pad"

    def __post_init__(self):
        if self.kind not in KINDS:
            raise DocumentError(f"unknown gradient kind {self.kind!r} (expected linear or radial)")
        if self.spread not in SPREADS:
            raise DocumentError(f"unknown gradient spread {self.spread!r} "
                                f"(expected {', '.join(SPREADS)})")
        self.offsets = np.maximum.accumulate(np.clip(np.asarray(self.offsets, float), 0, 1))
        self.colors = np.clip(np.asarray(self.colors, float).reshape(-1, 4), 0, 1)
        if len(self.offsets) == 0 or len(self.offsets) != len(self.colors):
            raise DocumentError("a gradient needs as many stop colours as offsets (at least one)")
        self.coords = tuple(float(c) for c in self.coords)
        if len(self.coords) != (4 if self.kind == "linear" else 6):
            raise DocumentError(f"a {self.kind} gradient has "
                                f"{4 if self.kind == 'linear' else 6} coordinates")
        self.to_gradient = np.asarray(self.to_gradient, float).reshape(3, 3)
        if self.kind == "radial":
            cx, cy, r, fx, fy, fr = self.coords
            # SVG 1.1: a focal point outside the end circle is moved onto it; just inside, so
            # that every point of the plane has a colour
            dist = math.hypot(fx - cx, fy - cy)
            if r > 0 and dist > 0.999 * r:
                k = 0.999 * r / dist
                self.coords = (cx, cy, r, cx + k * (fx - cx), cy + k * (fy - cy), min(fr, r))

    # -- evaluation ------------------------------------------------------------------------------

    def parameter(self, xy):
        """The gradient parameter t at definition points, before the spread method.

        Parameters
        ----------
        xy : ndarray of shape (M, 2)

        Returns
        -------
        ndarray of shape (M,)
            NaN where a radial gradient has no circle through the point (transparent).
        """
        xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
        h = self.to_gradient
        w = xy @ h[2, :2] + h[2, 2]
        with np.errstate(divide="ignore", invalid="ignore"):
            g = (xy @ h[:2, :2].T + h[:2, 2]) / w[:, None]
        if self.kind == "linear":
            x1, y1, x2, y2 = self.coords
            d = np.array([x2 - x1, y2 - y1])
            dd = float(d @ d)
            if dd == 0.0:  # SVG: the area is painted with the last stop
                return np.ones(len(xy))
            return ((g - (x1, y1)) @ d) / dd
        cx, cy, r, fx, fy, fr = self.coords
        # the largest t with |p - F - t (C - F)| = fr + t (r - fr) >= 0 (two-point conical)
        cd = np.array([cx - fx, cy - fy])
        dr = r - fr
        pd = g - (fx, fy)
        a = float(cd @ cd) - dr * dr
        b = pd @ cd + fr * dr
        c = np.sum(pd * pd, axis=1) - fr * fr
        with np.errstate(divide="ignore", invalid="ignore"):
            if abs(a) < 1e-12 * max(float(cd @ cd), dr * dr, 1e-300):
                roots = [np.where(b != 0, c / (2.0 * b), np.nan)]
            else:
                disc = np.sqrt(b * b - a * c)  # NaN where there is no circle
                roots = [(b + disc) / a, (b - disc) / a]
            best = np.full(len(xy), -np.inf)
            for t in roots:
                ok = np.isfinite(t) & (fr + t * dr >= 0)
                best = np.where(ok, np.maximum(best, np.where(ok, t, -np.inf)), best)
        return np.where(np.isfinite(best), best, np.nan)

    def colour_at(self, xy):
        """Straight RGBA colours at definition points, shape (M, 2) -> (M, 4)."""
        t = self.parameter(xy)
        if self.spread == "repeat":
            t = t - np.floor(t)
        elif self.spread == "reflect":
            t = np.abs(t - 2.0 * np.floor(0.5 * t + 0.5))  # distance to the nearest even
        t = np.clip(t, 0.0, 1.0)
        out = np.zeros((len(t), 4))
        ok = np.isfinite(t)
        for ch in range(4):
            out[ok, ch] = np.interp(t[ok], self.offsets, self.colors[:, ch])
        return out

    def mean_hex(self):
        """A flat stand-in colour (the stops' colour averaged over t in [0, 1]), ``#rrggbb``."""
        t = np.linspace(0.0, 1.0, 65)
        rgb = np.array([np.interp(t, self.offsets, self.colors[:, ch]) for ch in range(3)])
        r, g, b = (math.floor(255 * float(c) + 0.5) for c in rgb.mean(axis=1))
        return f"#{r:02x}{g:02x}{b:02x}"

    def transformed(self, m):
        """The same field carried along by an affine or projective map ``m`` (3×3) of
        definition coordinates (the field at ``m(p)`` is the old field at ``p``)."""
        return Gradient(self.kind, self.offsets, self.colors, self.coords,
                        self.to_gradient @ np.linalg.inv(np.asarray(m, float)), self.spread)

    # -- JSON ---------------------------------------------------------------------------------

    def to_json(self):
        return {
            "type": self.kind,
            "offsets": [float(o) for o in self.offsets],
            "colors": [[float(c) for c in col] for col in self.colors],
            "coords": list(self.coords),
            "to_gradient": [[float(x) for x in row] for row in self.to_gradient],
            "spread": self.spread,
        }

    @classmethod
    def from_json(cls, data, where="gradient"):
        if not isinstance(data, dict):
            raise DocumentError(f"{where} must be an object")
        try:
            return cls(str(data["type"]), data["offsets"], data["colors"], data["coords"],
                       data["to_gradient"], str(data.get("spread", "pad")))
        except KeyError as exc:
            raise DocumentError(f"{where} has no {exc.args[0]!r}") from None
        except (TypeError, ValueError) as exc:
            raise DocumentError(f"{where}: not a valid gradient ({exc})") from None
        except DocumentError as exc:
            raise DocumentError(f"{where}: {exc}") from None


# -- SVG ----------------------------------------------------------------------------------------


def gradients_from_svg(text):
    """Every gradient element of an SVG text by id, with ``href`` inheritance resolved lazily.

    Returns
    -------
    dict of str to xml.etree.ElementTree.Element
    """
    try:
        root = ET.fromstring(text)
    except ET.ParseError:
        return {}  # svgelements has already judged the text; a gradient lookup then fails
    out = {}
    for el in root.iter():
        if el.tag in (_SVG + "linearGradient", _SVG + "radialGradient",
                      "linearGradient", "radialGradient") and el.get("id"):
            out[el.get("id")] = el
    return out


def url_reference(value):
    """The id in a paint value ``url(#id)`` (optionally followed by a fallback), else None."""
    if not isinstance(value, str):
        return None
    v = value.strip()
    if not v.startswith("url("):
        return None
    end = v.find(")")
    ref = v[4:end if end > 0 else len(v)].strip().strip("'\"")
    return ref[1:] if ref.startswith("#") else ref


def _chain(gradients, ref, where):
    """The gradient element ``ref`` and those it inherits from (``href``), nearest first."""
    chain, seen = [], set()
    while ref is not None:
        if ref in seen:
            raise DocumentError(f"{where}: gradient {ref!r} inherits from itself (href cycle)")
        seen.add(ref)
        el = gradients.get(ref)
        if el is None:
            if not chain:
                raise DocumentError(f"{where}: refers to gradient '#{ref}', which the SVG "
                                    "does not define")
            raise DocumentError(f"{where}: gradient {chain[-1].get('id')!r} inherits from "
                                f"'#{ref}', which the SVG does not define")
        chain.append(el)
        href = el.get("href") or el.get(_XLINK)
        ref = href[1:] if href and href.startswith("#") else None
    return chain


def _style(el):
    """An element's presentation attributes with its ``style`` declarations over them."""
    attrs = dict(el.attrib)
    for decl in (el.get("style") or "").split(";"):
        if ":" in decl:
            k, v = decl.split(":", 1)
            attrs[k.strip()] = v.strip()
    return attrs


def _number(text, where, what, percent_scale=None):
    """A number, or a percentage (of ``percent_scale``, or as a fraction when None)."""
    s = str(text).strip()
    try:
        if s.endswith("%"):
            v = float(s[:-1]) / 100.0
            return v if percent_scale is None else v * percent_scale
        return float(s)
    except ValueError:
        raise DocumentError(f"{where}: gradient {what} {text!r} is not a number") from None


def _stops(chain, where):
    for el in chain:
        stops = [s for s in el if s.tag in (_SVG + "stop", "stop")]
        if not stops:
            continue
        offsets, colors = [], []
        for s in stops:
            a = _style(s)
            offsets.append(_number(a.get("offset", "0"), where, "stop offset"))
            colour = a.get("stop-color", "black").strip()
            rgba = _colour(colour)
            if rgba is None:
                raise DocumentError(f"{where}: gradient stop colour {colour!r} is not a colour")
            rgba[3] *= float(np.clip(_number(a.get("stop-opacity", "1"), where,
                                             "stop-opacity"), 0, 1))
            colors.append(rgba)
        return np.array(offsets), np.array(colors)
    return np.zeros(0), np.zeros((0, 4))


def _colour(text):
    """Straight RGBA of a CSS colour, or None for something that is not one.

    svgelements reads any unknown word as black; a word it reads as opaque black is taken
    only when it is black (or a hex, rgb() or hsl() form of it).
    """
    import svgelements as se

    t = text.strip()
    if t in ("none", "transparent"):
        return [0.0, 0.0, 0.0, 0.0]
    if t == "currentColor":
        t = "black"
    hexa = se.REGEX_COLOR_HEX.match(t)
    if hexa and len(hexa.group(1)) not in (3, 4, 6, 8):
        return None
    c = se.Color(t)
    if c.value is None:
        return None
    if c.value == 0xFF and not (hexa or t.replace(" ", "").lower() == "black"
                                or t.lower().startswith(("rgb", "hsl"))):
        return None
    return [c.red / 255, c.green / 255, c.blue / 255, c.alpha / 255]


def _matrix(m):
    """An svgelements Matrix as a 3×3 array (x' = a x + c y + e, y' = b x + d y + f)."""
    return np.array([[m.a, m.c, m.e], [m.b, m.d, m.f], [0.0, 0.0, 1.0]])


def gradient_for(gradients, ref, element, picture_to_definition, where, viewport=(100, 100),
                 opacity=1.0):
    """The :class:`Gradient` that paints ``element`` with gradient ``ref``.

    Parameters
    ----------
    gradients : dict
        From :func:`gradients_from_svg`.
    ref : str
        The gradient's id.
    element : svgelements.Shape
        The shape, parsed *without* reification, so that its own coordinates (for
        ``objectBoundingBox``) and its full transform are known.
    picture_to_definition : ndarray of shape (3, 3)
        The definition box's inverse.
    viewport : (float, float)
        For percentages in ``userSpaceOnUse`` coordinates.
    opacity : float
        ``fill-opacity`` or ``stroke-opacity``, multiplied into the stops' alpha.

    Returns
    -------
    Gradient, or str, or None
        A gradient; a flat colour ``#rrggbb`` for a gradient of one stop (with the opacity
        in ``Gradient``-free form: the caller's item opacity); None when SVG paints nothing
        (no stops, or an empty bounding box with ``objectBoundingBox`` units).

    Raises
    ------
    DocumentError
        A reference to a gradient the SVG does not define, an href cycle, a bad number or
        colour.
    """
    import svgelements as se

    chain = _chain(gradients, ref, where)
    attrs = {}
    for el in reversed(chain):  # the nearest gradient's attributes win
        attrs.update({k: v for k, v in _style(el).items() if k in _GEOMETRY})
    kind = "linear" if chain[0].tag.endswith("linearGradient") else "radial"
    offsets, colors = _stops(chain, where)
    if len(offsets) == 0:
        return None
    colors[:, 3] *= float(np.clip(opacity, 0, 1))
    units = attrs.get("gradientUnits", "objectBoundingBox")
    if units not in ("objectBoundingBox", "userSpaceOnUse"):
        raise DocumentError(f"{where}: unknown gradientUnits {units!r}")
    bbox_units = units == "objectBoundingBox"
    vw, vh = viewport
    diag = math.hypot(vw, vh) / math.sqrt(2.0)

    def num(key, default, scale):
        return _number(attrs.get(key, default), where, key, None if bbox_units else scale)

    if kind == "linear":
        coords = (num("x1", "0%", vw), num("y1", "0%", vh), num("x2", "100%", vw),
                  num("y2", "0%", vh))
    else:
        cx, cy, r = num("cx", "50%", vw), num("cy", "50%", vh), num("r", "50%", diag)
        fx = num("fx", attrs["fx"], vw) if "fx" in attrs else cx
        fy = num("fy", attrs["fy"], vh) if "fy" in attrs else cy
        coords = (cx, cy, r, fx, fy, num("fr", "0%", diag))
        if r <= 0:  # SVG: a zero radius paints the last stop's colour
            offsets, colors = offsets[-1:], colors[-1:]
    spread = attrs.get("spreadMethod", "pad")
    if spread not in SPREADS:
        raise DocumentError(f"{where}: unknown spreadMethod {spread!r}")
    if len(offsets) == 1:
        return colors[0]
    chain_m = np.eye(3)
    if attrs.get("gradientTransform"):
        try:
            chain_m = _matrix(se.Matrix(attrs["gradientTransform"]))
        except (ValueError, IndexError):
            raise DocumentError(f"{where}: bad gradientTransform "
                                f"{attrs['gradientTransform']!r}") from None
    if bbox_units:
        x0, y0, x1, y1 = element.bbox(transformed=False) or (0, 0, 0, 0)
        if not (x1 - x0 > 0 and y1 - y0 > 0):
            return None
        chain_m = np.array([[x1 - x0, 0, x0], [0, y1 - y0, y0], [0, 0, 1.0]]) @ chain_m
    to_def = np.asarray(picture_to_definition, float) @ _matrix(element.transform) @ chain_m
    try:
        to_gradient = np.linalg.inv(to_def)
    except np.linalg.LinAlgError:
        return None  # a degenerate transform: the element covers no area
    return Gradient(kind, offsets, colors, coords, to_gradient, spread)


__all__ = ["Gradient", "gradient_for", "gradients_from_svg", "url_reference"]
