"""`linework render` through the mark back end: formats, options, and bad input."""

import os

import pytest

from linework.cli import main

STYLE = """
from freestyle.chainingiterators import ChainSilhouetteIterator
from freestyle.predicates import NotUP1D, QuantitativeInvisibilityUP1D, TrueUP1D
from freestyle.shaders import BlenderTextureShader, ConstantThicknessShader
from freestyle.types import Operators

Operators.select(QuantitativeInvisibilityUP1D(0))
Operators.bidirectional_chain(ChainSilhouetteIterator(), NotUP1D(QuantitativeInvisibilityUP1D(0)))
Operators.create(TrueUP1D(), [ConstantThicknessShader(3.0), BlenderTextureShader({texture!r})])
"""


def _style(tmp_path, texture):
    path = tmp_path / "style.py"
    path.write_text(STYLE.format(texture=texture))
    return str(path)


def _run(args, capsys):
    code = main(args)
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.mark.parametrize("suffix", [".png", ".svg", ".pdf"])
def test_render_formats_with_options(tmp_path, capsys, suffix):
    out = tmp_path / f"out{suffix}"
    args = ["render", "--width", "200", "--height", "150", "-o", str(out), "--scale", "2"]
    if suffix == ".svg":
        args.append("--svg-centerlines")
    else:
        args += ["--paper", "paper"]
    code, text, _ = _run(args, capsys)
    assert code == 0 and out.stat().st_size > 100 and "wrote" in text
    if suffix == ".png":
        from PIL import Image

        with Image.open(out) as im:
            assert im.size == (400, 300)


def test_textured_style_renders(tmp_path, capsys):
    out = tmp_path / "out.png"
    code, _, err = _run(["render", "--width", "160", "--height", "120", "-s",
                         _style(tmp_path, "pencil"), "-o", str(out)], capsys)  # fmt: skip
    assert code == 0, err


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--paper", "papyrus"], "unknown paper"),
        (["--paper", "/nonexistent/paper.png"], "cannot read"),
        (["--scale", "0"], "--scale must be a positive number"),
        (["--scale", "nan"], "--scale must be a positive number"),
    ],
)
def test_bad_options_give_one_line_and_no_file(tmp_path, capsys, extra, message):
    out = tmp_path / "out.png"
    code, _, err = _run(["render", "--width", "160", "--height", "120", "-o", str(out), *extra],
                        capsys)  # fmt: skip
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1
    assert not out.exists() and os.listdir(tmp_path) == []


@pytest.mark.parametrize("texture", ["crayon", "BROKEN_FILE"])
def test_bad_textures_give_one_line_and_no_file(tmp_path, capsys, texture):
    if texture == "BROKEN_FILE":
        bad = tmp_path / "brush.png"
        bad.write_text("not an image")
        texture = str(bad)
    style = _style(tmp_path, texture)
    out = tmp_path / "out.png"
    code, _, err = _run(["render", "--width", "160", "--height", "120", "-s", style,
                         "-o", str(out)], capsys)  # fmt: skip
    assert code == 2 and len(err.strip().splitlines()) == 1, err
    assert ("unknown stroke texture" in err) or ("cannot read" in err)
    assert not out.exists()
    assert not [f for f in os.listdir(tmp_path) if f.startswith(".linework-")]


def test_missing_output_folder(tmp_path, capsys):
    code, _, err = _run(["render", "-o", str(tmp_path / "no" / "out.pdf")], capsys)
    assert code == 2 and "does not exist" in err


MEDIUM_STYLE = """
from freestyle.predicates import QuantitativeInvisibilityUP1D, TrueUP1D
from freestyle.shaders import ConstantThicknessShader
from freestyle.types import Operators, StrokeShader


class Watercolour(StrokeShader):
    def shade(self, stroke):
        stroke.medium_type = {medium!r}


Operators.select(QuantitativeInvisibilityUP1D(0))
Operators.create(TrueUP1D(), [ConstantThicknessShader(3.0), Watercolour()])
"""


@pytest.mark.parametrize("medium, ok", [(7, False), ("watercolour", False), ("humid", True)])
def test_unknown_medium_from_a_style_module(tmp_path, capsys, medium, ok):
    style = tmp_path / "medium.py"
    style.write_text(MEDIUM_STYLE.format(medium=medium))
    out = tmp_path / "out.svg"
    code, _, err = _run(["render", "--width", "160", "--height", "120", "-s", str(style),
                         "-o", str(out)], capsys)  # fmt: skip
    if ok:
        assert code == 0 and "mix-blend-mode:multiply" in out.read_text()
    else:
        assert code == 2 and "unknown medium" in err and len(err.strip().splitlines()) == 1
        assert not out.exists()
