"""A starter library of stroke definitions, drawn by our own code and usable by name.

Every picture is built here from numpy outlines and SVG path data, in definition coordinates:
the backbone runs from (0, 0) to (L, 0) and the reference band is ``|y| <= T/2``. No picture
reaches past the backbone's ends (``0 <= x <= L``), so a stroke starts and ends where its path
does. Pictures meant to be read upright (the fish, the head) put their top on the −y side:
in a document's y-down coordinates that side is visually above a path drawn left to right.

``starter_definition(name)`` builds a fresh :class:`StrokeDefinition`; ``STARTER_NAMES`` lists
the names. The head turns with second-order anchoring (Fig 7) instead of stretching. The plant
records, in ``meta["branches"]``, where
copies of itself would grow, for the recursive strokes of a later increment.
"""

from __future__ import annotations

import numpy as np

from linework.errors import DocumentError
from linework.skeletal.anchoring import Anchoring, AnchorPart, Instance, SubStrokeShape
from linework.skeletal.definition import PictureItem, StrokeDefinition, _subpaths_from_d
from linework.skeletal.substroke import SELF, Recursion, SubStroke

_N = 48  # outline samples along a profile: smooth at tolerance 0.1 on strokes a few 100 px long


# -- path-data helpers --------------------------------------------------------------------


def _num(x):
    return f"{float(x):.6g}"


def _poly_d(points, closed=True):
    """SVG path data of a polygon (or an open polyline)."""
    pts = np.asarray(points, dtype=np.float64)
    body = " L".join(f"{_num(x)},{_num(y)}" for x, y in pts)
    return f"M{body}" + (" Z" if closed else "")


def _band_d(x, left, right):
    """Closed outline between a left edge ``y = left(x)`` and a right edge ``y = -right(x)``."""
    top = np.column_stack([x, left])
    bottom = np.column_stack([x[::-1], -np.asarray(right)[::-1]])
    return _poly_d(np.vstack([top, bottom]))


def _ellipse_d(cx, cy, rx, ry=None):
    """A closed ellipse as two SVG arcs (turned into cubics by the path reader)."""
    ry = rx if ry is None else ry
    return (f"M{_num(cx + rx)},{_num(cy)} A{_num(rx)},{_num(ry)} 0 1,1 {_num(cx - rx)},"
            f"{_num(cy)} A{_num(rx)},{_num(ry)} 0 1,1 {_num(cx + rx)},{_num(cy)} Z")


def _lens_d(p0, p1, half_width, n=16):
    """A pointed lens (a leaf, a gouge) from ``p0`` to ``p1``, ``half_width`` at its middle."""
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    axis = p1 - p0
    normal = np.array([-axis[1], axis[0]]) / np.linalg.norm(axis)
    t = np.linspace(0.0, 1.0, n)
    h = half_width * np.sin(np.pi * t)
    up = p0 + t[:, None] * axis + h[:, None] * normal
    down = p0 + t[::-1, None] * axis - h[::-1, None] * normal
    return _poly_d(np.vstack([up, down[1:-1]]))


def _item(d, fill, rule="nonzero", opacity=1.0):
    # (opacity < 1: a tint over what lies below)
    return PictureItem(_subpaths_from_d(d), fill=fill, fill_rule=rule, opacity=opacity)


def _smooth_noise(rng, n, knots=9, amplitude=1.0):
    """Smooth random wobble on ``n`` samples: random knots, cosine-interpolated."""
    k = rng.uniform(-amplitude, amplitude, knots)
    x = np.linspace(0.0, knots - 1.0, n)
    i = np.minimum(x.astype(int), knots - 2)
    f = 0.5 - 0.5 * np.cos(np.pi * (x - i))
    return k[i] * (1 - f) + k[i + 1] * f


# -- the definitions ------------------------------------------------------------------------


def _round_brush():
    # a round brush lands as a blob and lifts off to a point
    L, T = 100.0, 20.0
    x = np.linspace(0.0, L, _N * 2)
    r = T / 2
    h = np.where(x < r, np.sqrt(np.clip(r * r - (r - x) ** 2, 0, None)),
                 r * np.clip(1 - (x - r) / (L - r), 0, None) ** 0.75)
    return StrokeDefinition([_item(_band_d(x, h, h), "#111111")], L, T, name="round_brush")


def _flat_nib():
    # a broad nib held at 45 degrees: constant width, ends cut on the slant of the nib
    L, T = 100.0, 20.0
    d = _poly_d([(0, -T / 2), (L - T / 2, -T / 2), (L, T / 2), (T / 2, T / 2)])
    return StrokeDefinition([_item(d, "#1b1b3a")], L, T, name="flat_nib")


def _calligraphic_pen():
    # thick and thin: the two edges swell at different places, as a pen held at an angle
    L, T = 100.0, 20.0
    x = np.linspace(0.0, L, _N * 2)
    u = x / L

    def bump(centre):
        w = np.where(u < centre, u / centre * 0.5, 0.5 + (u - centre) / (1 - centre) * 0.5)
        return np.sin(np.pi * w)

    left = T / 2 * (0.1 + 0.9 * bump(0.35) ** 0.8)
    right = T / 2 * (0.1 + 0.9 * bump(0.65) ** 1.2)
    left[0] = left[-1] = right[0] = right[-1] = 0.0
    return StrokeDefinition([_item(_band_d(x, left, right), "#000000")], L, T,
                            name="calligraphic_pen")


def _wood_cut():
    # a gouged black band: saw-toothed edges and white chips (holes, even-odd) along it
    L, T = 100.0, 20.0
    rng = np.random.default_rng(1994)
    teeth = 14
    x = np.linspace(0.0, L, teeth * 4 + 1)
    saw = np.abs(((x / L * teeth) % 1.0) - 0.5) * 2  # 1 at tooth tips, 0 in the notches
    left = T / 2 * (0.78 + 0.22 * saw)
    right = T / 2 * (0.78 + 0.22 * np.roll(saw, 2))
    parts = [_band_d(x, left, right)]
    for row in (-0.22, 0.0, 0.22):
        x0 = rng.uniform(3.0, 8.0)
        while x0 < L - 14:
            length = rng.uniform(6.0, 12.0)
            y = row * T + rng.uniform(-0.6, 0.6)
            parts.append(_lens_d((x0, y), (x0 + length, y + rng.uniform(-1, 1)),
                                 rng.uniform(0.5, 0.9), n=10))
            x0 += length + rng.uniform(4.0, 9.0)
    return StrokeDefinition([_item(" ".join(parts), "#000000", rule="evenodd")], L, T,
                            name="wood_cut")


def _water_ink():
    # wet ink: a ragged core, a pale bleed around it and blots where the brush paused
    L, T = 100.0, 20.0
    rng = np.random.default_rng(7)
    x = np.linspace(0.0, L, _N * 2)
    u = x / L
    env = np.sin(np.pi * np.clip(u, 0, 1)) ** 0.5
    left = T / 2 * env * (0.72 + 0.12 * _smooth_noise(rng, len(x), 11))
    right = T / 2 * env * (0.72 + 0.12 * _smooth_noise(rng, len(x), 11))
    bleed_l = np.minimum(left * 1.3 + 0.6 * env, T / 2)
    bleed_r = np.minimum(right * 1.3 + 0.6 * env, T / 2)
    blots = []
    for _ in range(7):
        bx = rng.uniform(0.12, 0.88) * L
        side = rng.choice([-1.0, 1.0])
        r = rng.uniform(0.08, 0.16) * T
        by = side * (T / 2 * 0.72 * np.sin(np.pi * bx / L) ** 0.5 - 0.3 * r)
        blots.append(_ellipse_d(bx, by, r, r * rng.uniform(0.7, 1.0)))
    items = [
        _item(_band_d(x, bleed_l, bleed_r), "#3a4a6a", opacity=0.3),
        _item(" ".join(blots), "#2a3450", opacity=0.55),
        _item(_band_d(x, left, right), "#141a2c", opacity=0.9),
    ]
    return StrokeDefinition(items, L, T, name="water_ink")


def _taper():
    # a round start that thins steadily to a point
    L, T = 100.0, 20.0
    x = np.linspace(0.0, L, _N * 2)
    r = T / 2
    h = np.where(x < r, np.sqrt(np.clip(r * r - (r - x) ** 2, 0, None)),
                 r * np.clip(1 - (x - r) / (L - r), 0, None) ** 0.9)
    return StrokeDefinition([_item(_band_d(x, h, h), "#202020")], L, T, name="taper")


def _rope():
    # a twisted rope: a dark core with light strands laid across it on the slant
    L, T = 100.0, 20.0
    core = _poly_d([(0, -T / 2), (L, -T / 2), (L, T / 2), (0, T / 2)])
    pitch = L / 10
    t = np.linspace(0.0, 1.0, 12)
    strands = []
    for k in range(-1, 11):
        x0 = k * pitch
        edge = x0 + t * pitch * 0.9 + 0.18 * pitch * np.sin(np.pi * t)
        y = -T / 2 + t * T
        a = np.column_stack([np.clip(edge, 0, L), y])
        b = np.column_stack([np.clip(edge + 0.72 * pitch, 0, L)[::-1], y[::-1]])
        poly = np.vstack([a, b])
        if np.ptp(poly[:, 0]) > 1e-9:  # a strand clipped away entirely leaves nothing
            strands.append(_poly_d(poly))
    items = [_item(core, "#5a3b1e"), _item(" ".join(strands), "#c99a5b")]
    return StrokeDefinition(items, L, T, name="rope")


def _arrow():
    L, T = 100.0, 20.0
    s, head = 0.18 * T, L - 1.4 * T
    d = _poly_d([(0, -s), (head, -s), (head, -T / 2), (L, 0), (head, T / 2), (head, s), (0, s)])
    return StrokeDefinition([_item(d, "#202020")], L, T, name="arrow")


def _fish():
    # Fig 8's fish: a body, a forked tail, a dorsal fin on top (−y), an eye near the nose
    L, T = 100.0, 40.0
    x = np.linspace(24.0, L, _N)
    w = (x - 24.0) / (L - 24.0)
    body = T / 2 * 0.72 * np.sin(np.pi * np.clip(0.08 + 0.92 * w, 0, 1)) ** 0.6
    body[-1] = 0.0
    tail = _poly_d([(26, -0.12 * T), (0, -0.48 * T), (7, 0), (0, 0.48 * T), (26, 0.12 * T)])
    fin = _poly_d([(42, -0.3 * T), (52, -0.5 * T), (66, -0.5 * T), (68, -0.3 * T)])
    gill = _lens_d((78, -0.22 * T), (78, 0.22 * T), 1.3, n=12)
    items = [
        _item(tail + " " + fin, "#c0501a"),
        _item(_band_d(x, body, body), "#e8832a"),
        _item(gill, "#a04010"),
        _item(_ellipse_d(88, -0.08 * T, 3.2), "#ffffff"),
        _item(_ellipse_d(88.8, -0.08 * T, 1.6), "#000000"),
    ]
    return StrokeDefinition(items, L, T, name="fish")


def _leaf():
    # a leaf on a short stalk, with a midrib and veins
    L, T = 100.0, 30.0
    stalk = 14.0
    x = np.linspace(stalk, L, _N)
    w = (x - stalk) / (L - stalk)
    h = T / 2 * np.sin(np.pi * w) ** 0.8 * (1.0 - 0.25 * w)
    blade = _band_d(x, h, h)
    stem = _poly_d([(0, -0.6), (stalk + 2, -0.8), (stalk + 2, 0.8), (0, 0.6)])
    rib = _lens_d((stalk, 0), (L - 4, 0), 0.9, n=24)
    veins = []
    for k, xv in enumerate(np.linspace(stalk + 10, L - 16, 6)):
        for side in (-1.0, 1.0):
            reach = 0.8 * np.interp(xv + 12, x, h)
            veins.append(_lens_d((xv, 0), (xv + 12, side * reach), 0.45, n=10))
        del k
    items = [_item(blade, "#3f8f3a"), _item(stem, "#2f6b2b"),
             _item(rib + " " + " ".join(veins), "#b5dc98")]
    return StrokeDefinition(items, L, T, name="leaf")


def _head_picture(box, yaw, rx):
    """The head's items in a box ``box`` long, turned by ``yaw`` radians towards +x.

    A feature at longitude φ on the head (0: the nose) sits at ``cx + rx sin(φ + yaw)`` and is
    foreshortened by ``cos(φ + yaw)``: the pseudo-3D model behind the three instances.
    """
    cx, ry = box / 2, 28.0
    s = min(np.sin(yaw) / np.sin(0.35), 1.5)  # how far the nose points the way it looks
    eyes, pupils = [], []
    for phi in (-0.35, 0.35):
        a = phi + yaw
        xe = cx + 0.9 * rx * np.sin(a)
        re = 3.6 * max(np.cos(a), 0.05) ** 0.7
        eyes.append(_ellipse_d(xe, -2, re, 2.6))
        pupils.append(_ellipse_d(xe + 1.2 * s * re / 3.6, -2, 1.5 * (re / 3.6) ** 0.5))
    xb = cx + 1.05 * rx * np.sin(yaw)
    nose = _poly_d([(xb, 2), (xb + 7 * s + 2.5 * (1 - s), 11), (xb - 2.5 * (1 - s), 12)])
    w = 13.0 * np.cos(yaw) ** 0.3
    xm = cx + 0.85 * rx * np.sin(yaw) - w / 2

    def hx(x):  # the hair cap, drawn for cx = 30 and rx = 26, follows the outline
        return _num(cx + (x - 30.0) * rx / 26.0)

    hair = (f"M{hx(4.5)},-6 C{hx(6)},-24 {hx(18)},-29.5 {hx(30)},-29.5 C{hx(44)},-29.5 "
            f"{hx(55)},-22 {hx(55.5)},-8 C{hx(48)},-16 {hx(36)},-19 {hx(24)},-18 "
            f"C{hx(14)},-17 {hx(8)},-12 {hx(4.5)},-6 Z")
    mouth = (f"M{_num(xm)},17 C{_num(xm + 4 * w / 13)},20.5 {_num(xm + 9 * w / 13)},20.5 "
             f"{_num(xm + w)},17.5 C{_num(xm + 9 * w / 13)},19 {_num(xm + 4 * w / 13)},19 "
             f"{_num(xm)},17 Z")
    shade = 0.05 + 4.95 * min(yaw / 0.35, 1.6)  # the far cheek's shading grows with the turn
    return [
        _item(_ellipse_d(cx, 0, rx, ry), "#f1c9a5"),
        _item(_lens_d((cx - 0.77 * rx, 6), (cx, 27.5), shade, n=20), "#d9a27c"),
        _item(hair, "#4a2e1a"),
        _item(" ".join(eyes), "#ffffff"),
        _item(" ".join(pupils), "#1a1a1a"),
        _item(nose, "#c98c66"),
        _item(mouth, "#a0463c"),
    ]


# the head's instances: (aspect factor, yaw, outline half-length): frontal when short, nearly
# in profile when long (a head is deeper than it is wide)
HEAD_VIEWS = ((1.0, 0.35, 26.0), (0.8, 0.0, 22.0), (1.3, 0.8, 35.0))


def _head():
    # a pseudo-3D head (Fig 7), top of the head −y: seen in three-quarter view at its
    # reference aspect; second-order anchoring from a frontal instance (aspect 0.8) and a
    # near-profile one (1.3) turns it as the stroke gets longer instead of stretching it
    L, T = 60.0, 60.0
    (_, yaw, rx), *others = HEAD_VIEWS
    items = _head_picture(L, yaw, rx)
    instances = [Instance(r, [it.subpaths for it in _head_picture(r * L, y, x)])
                 for r, y, x in others]
    return StrokeDefinition(items, L, T, name="head", anchoring=Anchoring([], instances))


def _plant():
    # a stem with alternate leaves and a flower; meta["branches"] marks where a recursive
    # version would put smaller copies of itself: (u0, v0, u1, v1), start and end of each
    L, T = 100.0, 60.0
    stem = _poly_d([(0, -1.2), (84, -0.6), (84, 0.6), (0, 1.2)])
    leaves, branches = [], []
    for k, (xb, size) in enumerate([(18, 1.0), (38, 0.85), (58, 0.7), (74, 0.5)]):
        side = 1.0 if k % 2 == 0 else -1.0
        tip = (xb + 16 * size, side * 27 * size)
        leaves.append(_lens_d((xb, 0), tip, 5.5 * size, n=18))
        branches.append((xb / L, 0.0, tip[0] / L, tip[1] / T))
    petals = " ".join(_ellipse_d(90 + 5.5 * np.cos(a), 5.5 * np.sin(a), 4.2)
                      for a in np.linspace(0, 2 * np.pi, 6, endpoint=False))
    items = [
        _item(stem, "#2f6b2b"),
        _item(" ".join(leaves), "#4f9c3f"),
        _item(petals, "#d9487a"),
        _item(_ellipse_d(90, 0, 3.2), "#f4d03f"),
    ]
    d = StrokeDefinition(items, L, T, name="plant")
    d.meta["branches"] = branches
    return d


def _sierpinski():
    # Fig 10a: a pure recursive stroke, three half-size copies of itself, a triangle at the
    # last level. The box is an equilateral triangle's: L = 100, T = 50√3; its base on +y
    L = 100.0
    T = 50.0 * float(np.sqrt(3.0))
    h = T / 4
    # full precision (repr), so that the levels are exact
    tri = f"M0,{T / 2!r} L{L!r},{T / 2!r} L{L / 2!r},{-T / 2!r} Z"
    triangle = StrokeDefinition([_item(tri, "#1b4f72")], L, T, name="sierpinski_triangle")
    subs = [SubStroke.from_d(SELF, f"M0,{h!r} L50,{h!r}", T / 2),
            SubStroke.from_d(SELF, f"M50,{h!r} L100,{h!r}", T / 2),
            SubStroke.from_d(SELF, f"M25,{-h!r} L75,{-h!r}", T / 2)]
    return StrokeDefinition([], L, T, name="sierpinski", substrokes=subs,
                            recursion=Recursion(max_depth=5, min_size=1.0, terminal=triangle))


def _flower():
    # a stalk and a bloom wider than the band; the bloom is anchored (zeroth order, to the
    # backbone's end) to keep its aspect ratio: it stays round at the tip of a stalk of any
    # length
    L, T = 60.0, 30.0
    stalk = _poly_d([(0, -1.2), (36, -0.9), (36, 0.9), (0, 1.2)])
    petals = " ".join(_ellipse_d(44 + 8 * np.cos(a), 8 * np.sin(a), 7.5)
                      for a in np.linspace(0, 2 * np.pi, 5, endpoint=False) + 0.3)
    items = [_item(stalk, "#2f6b2b"),
             PictureItem(_subpaths_from_d(petals), fill="#d9487a", id="bloom"),
             PictureItem(_subpaths_from_d(_ellipse_d(44, 0, 5)), fill="#f4d03f", id="bloom")]
    return StrokeDefinition(items, L, T, name="flower",
                            anchoring=Anchoring([AnchorPart((L, 0.0), items=("bloom",))]))


def _flowering_plant():
    # Fig 10b: a stem and a leaf (two polygons) and two copies of itself, the stem going on
    # (mirrored, so that branches and leaves alternate sides) and a side branch; five levels
    # deep, a flower at the last
    L, T = 100.0, 50.0
    stem = _poly_d([(0, -2.4), (42, -1.7), (42, 1.7), (0, 2.4)])
    leaf = _lens_d((14, 0), (32, 14), 4.0, n=18)
    a = np.radians(48)
    tip = (28 + 52 * float(np.cos(a)), -52 * float(np.sin(a)))
    subs = [SubStroke.from_d(SELF, "M40,0 C60,0 80,-1 100,3", 30.0, mirror=True),
            SubStroke.from_d(SELF, f"M28,0 L{tip[0]!r},{tip[1]!r}", 26.0)]
    return StrokeDefinition([_item(stem, "#2f6b2b"), _item(leaf, "#4f9c3f")], L, T,
                            name="flowering_plant", substrokes=subs,
                            recursion=Recursion(max_depth=5, min_size=1.0, terminal="flower"))


def _eye_picture(box, opening):
    """An eye 16 long centred in a box ``box`` long; ``opening`` is the lids' half gap."""
    cx = box / 2
    lid = _lens_d((cx - 8.6, 0), (cx + 8.6, 0), opening + 0.7, n=24)
    white = _lens_d((cx - 8, 0), (cx + 8, 0), opening, n=24)
    iris = _ellipse_d(cx, 0, 3.0, min(3.0, 0.95 * opening))
    pupil = _ellipse_d(cx, 0, 1.4, min(1.4, 0.5 * opening))
    return [_item(lid, "#3b2a20"), _item(white, "#ffffff"), _item(iris, "#3f7fbf"),
            _item(pupil, "#111111")]


# the eye's instances: (aspect factor, half gap between the lids); closed from 1.7 on
EYE_VIEWS = ((1.0, 4.2), (1.35, 2.0), (1.7, 0.15), (2.2, 0.15))


def _eye():
    # Fig 16's eye: open at its reference aspect, closing as its stroke gets longer (its
    # width fixed): piecewise (Catmull-Rom) anchoring from three instances. The eye keeps its
    # length and stays centred; only the lids move
    L, T = 20.0, 10.0
    (_, opening), *others = EYE_VIEWS
    instances = [Instance(r, [it.subpaths for it in _eye_picture(r * L, o)])
                 for r, o in others]
    return StrokeDefinition(_eye_picture(L, opening), L, T, name="eye",
                            anchoring=Anchoring([], instances, "catmull_rom"))


def _cubeface(right_eye=32.0):
    """Fig 16's face; ``right_eye`` is the right eye's path length, the blink control
    (32 open, 44 half closed, 54.4 closed: aspect 1, 1.35, 1.7 at the eyes' width 16)."""
    # two eyes that are anchored sub-strokes 'eye' (their aspect, and so their blink, does
    # not change as the face is foreshortened) and a mouth foreshortened with the face
    L, T = 100.0, 100.0
    mouth = "M28,24 C40,38 60,38 72,24 C60,32 40,32 28,24 Z"
    cheeks = _ellipse_d(20, 10, 7, 5) + " " + _ellipse_d(80, 10, 7, 5)
    half = right_eye / 2
    subs = [SubStroke.from_d("eye", "M14,-18 L46,-18", 16.0, id="left_eye"),
            SubStroke.from_d("eye", f"M{70 - half!r},-18 L{70 + half!r},-18", 16.0,
                             id="right_eye")]
    parts = [AnchorPart((30.0, -18.0), substrokes=("left_eye",)),
             AnchorPart((70.0, -18.0), substrokes=("right_eye",))]
    # a plate the colour of the cube's front face, so that the face is a tile on its own
    plate = ("M6,-50 L94,-50 C97.3,-50 100,-47.3 100,-44 L100,44 C100,47.3 97.3,50 94,50 "
             "L6,50 C2.7,50 0,47.3 0,44 L0,-44 C0,-47.3 2.7,-50 6,-50 Z")
    return StrokeDefinition([_item(plate, "#e8b86d"), _item(cheeks, "#e59a7a", opacity=0.6),
                             _item(mouth, "#8c2f2a")],
                            L, T, name="cubeface", substrokes=subs,
                            anchoring=Anchoring(parts))


def _cube_picture(box, front):
    """The cube's faces and its face sub-stroke in a box ``box`` long, the front face
    ``front`` wide: as the box gets longer the cube turns its side towards us."""
    top, bottom, rise = -28.0, 50.0, 22.0
    side = box - front
    a, b = (0.0, top), (front, top)
    c, d = (box, top - rise), (side, top - rise)
    items = [
        _item(_poly_d([a, b, c, d]), "#f4e3b5"),
        _item(_poly_d([a, b, (front, bottom), (0, bottom)]), "#e8b86d"),
        _item(_poly_d([b, c, (box, bottom - rise), (front, bottom)]), "#b7863f"),
    ]
    mid = 0.5 * (top + bottom)
    face = SubStroke.from_d("cubeface", f"M2,{mid!r} L{front - 2!r},{mid!r}",
                            bottom - top - 4, id="face")
    return items, [face]


# the cube's instances: (aspect factor, front face width)
CUBE_VIEWS = ((1.0, 78.0), (1.5, 66.0), (2.0, 50.0))


def _cube():
    # Fig 16: a pseudo-3D cube, second-order anchored from instances at aspect 1, 1.5 and 2
    # (it turns as its stroke gets longer), whose face is the sub-stroke 'cubeface'
    L, T = 100.0, 100.0
    (_, front), *others = CUBE_VIEWS
    items, subs = _cube_picture(L, front)
    instances = []
    for r, f in others:
        it, sb = _cube_picture(r * L, f)
        instances.append(Instance(r, [i.subpaths for i in it],
                                  [SubStrokeShape(s.ctrl, s.is_line, s.closed, s.width,
                                                  s.shear) for s in sb]))
    return StrokeDefinition(items, L, T, name="cube", substrokes=subs,
                            anchoring=Anchoring([], instances))


def _ribbon():
    # a test band: crossbars show the ribs, edge lines the band (the joint figures use it)
    L, T = 100.0, 20.0
    band = _poly_d([(0, -T / 2), (L, -T / 2), (L, T / 2), (0, T / 2)])
    edges = (_poly_d([(0, -T / 2), (L, -T / 2), (L, -0.4 * T), (0, -0.4 * T)]) + " "
             + _poly_d([(0, 0.4 * T), (L, 0.4 * T), (L, T / 2), (0, T / 2)]))
    bars = " ".join(_poly_d([(x, -T / 2), (x + 1.2, -T / 2), (x + 1.2, T / 2), (x, T / 2)])
                    for x in np.linspace(0, L - 1.2, 11))
    centre = _poly_d([(0, -0.4), (L, -0.4), (L, 0.4), (0, 0.4)])
    items = [_item(band, "#9fc5e8"), _item(edges + " " + bars, "#1c3d5a"),
             _item(centre, "#e06666")]
    return StrokeDefinition(items, L, T, name="ribbon")


_BUILDERS = {
    "round_brush": _round_brush,
    "flat_nib": _flat_nib,
    "calligraphic_pen": _calligraphic_pen,
    "wood_cut": _wood_cut,
    "water_ink": _water_ink,
    "taper": _taper,
    "rope": _rope,
    "arrow": _arrow,
    "fish": _fish,
    "leaf": _leaf,
    "head": _head,
    "plant": _plant,
    "ribbon": _ribbon,
    "sierpinski": _sierpinski,
    "flower": _flower,
    "flowering_plant": _flowering_plant,
    "eye": _eye,
    "cubeface": _cubeface,
    "cube": _cube,
}

STARTER_NAMES = tuple(_BUILDERS)


def starter_definition(name):
    """A fresh copy of the starter definition ``name``.

    Parameters
    ----------
    name : str
        One of :data:`STARTER_NAMES`; case, hyphens and spaces are forgiven
        (``"Round brush"`` is ``"round_brush"``).

    Returns
    -------
    StrokeDefinition

    Raises
    ------
    DocumentError
        For a name not in the library.
    """
    key = str(name).strip().lower().replace("-", "_").replace(" ", "_")
    if key not in _BUILDERS:
        raise DocumentError(
            f"unknown starter stroke {name!r} (expected one of {', '.join(STARTER_NAMES)})"
        )
    return _BUILDERS[key]()


__all__ = ["STARTER_NAMES", "starter_definition"]
