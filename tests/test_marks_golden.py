"""Golden files for the mark back end (tests/golden/; rewritten only by --update-goldens).

SVG text is compared canonicalised (numbers to 0.1 px, blank space normalised, embedded images
left out); PNGs within a tolerance (see conftest.Golden.check_png).
"""

import re

import numpy as np
import pytest

from linework.marks.raster import render_png
from linework.marks.svg import drawing_to_svg
from marks_util import drawing, stroke


def canonical_svg(text):
    # embedded images (texture masks) are compared by test_marks_textures.py, not byte for byte
    text = re.sub(r"base64,[A-Za-z0-9+/=]+", "base64,...", text)
    text = re.sub(r"-?\d+\.\d+", lambda m: f"{float(m.group()):.1f}", text)
    text = text.replace("-0.0", "0.0")
    return "\n".join(line.strip() for line in text.strip().splitlines() if line.strip())


def _media(medium):
    return drawing(
        [
            stroke([[10, 15], [90, 45]], 12, (0.2, 0.4, 0.8), 0.8, medium=medium, cap="round"),
            stroke([[10, 45], [90, 15]], 12, (0.9, 0.5, 0.1), 0.8, medium=medium, cap="round"),
            stroke([[50, 5], [50, 55]], 8, (0.5, 0.5, 0.5), 1.0, medium=medium),
        ],
        100,
        60,
    )


def _caps(cap):
    return drawing([stroke([[25, 30], [60, 40], [75, 20]], 16, (0.1, 0.1, 0.1), cap=cap)], 100, 60)


def _turn170():
    a = np.radians(170)
    pts = [[10, 20], [70, 20], [70 + 60 * np.cos(a), 20 + 60 * np.sin(a)]]
    return drawing([stroke(pts, 16, (0, 0, 0))], 100, 60)


def _texture():
    return drawing([stroke([[10, 30], [50, 38], [90, 30]], 14, (0.1, 0.1, 0.2), texture="pencil",
                           cap="round")], 100, 60)  # fmt: skip


def _zero_length():
    return drawing(
        [
            stroke([[30, 30], [30, 30]], 10, cap="round"),
            stroke([[70, 30], [70, 30], [70, 30]], 10, cap="butt"),  # nothing
        ],
        100,
        60,
    )


def _one_vertex():
    return drawing(
        [
            stroke([[30, 30]], 12, (0.8, 0.1, 0.1), cap="round"),
            stroke([[70, 30]], 12, (0.1, 0.1, 0.8), cap="square"),
        ],  # fmt: skip
        100,
        60,
    )


def _gradient():
    s = stroke([[10, 20], [35, 45], [65, 15], [90, 40]], [2.0, 14.0, 6.0, 10.0], cap="round")
    s.color[:] = [[1, 0, 0], [1, 0.8, 0], [0, 0.6, 0.2], [0, 0.2, 1]]
    s.alpha[:] = [1.0, 0.8, 1.0, 0.6]
    return drawing([s], 100, 60)


CASES = {
    "medium_opaque": lambda: _media("opaque"),
    "medium_humid": lambda: _media("humid"),
    "medium_dry": lambda: _media("dry"),
    "cap_butt": lambda: _caps("butt"),
    "cap_round": lambda: _caps("round"),
    "cap_square": lambda: _caps("square"),
    "turn170": _turn170,
    "texture_pencil": _texture,
    "zero_length": _zero_length,
    "one_vertex": _one_vertex,
    "gradient": _gradient,
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_golden_png(name, golden):
    golden.check_png(f"{name}.png", render_png(CASES[name](), scale=2.0))


@pytest.mark.parametrize("name", sorted(CASES))
def test_golden_svg(name, golden):
    golden.check_text(f"{name}.svg", drawing_to_svg(CASES[name]()), canonical_svg)


def test_missing_golden_fails(golden, tmp_path, monkeypatch):
    import conftest

    if golden.update:
        pytest.skip("updating")
    monkeypatch.setattr(conftest, "GOLDEN_DIR", tmp_path)
    with pytest.raises(AssertionError, match="missing golden"):
        golden.check_text("nothing.svg", "<svg/>")
