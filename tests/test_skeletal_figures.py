"""The figure script for anchoring, higher-order and recursive strokes, and the example
document, run end to end."""

import importlib.util
import struct
from pathlib import Path

import numpy as np

from linework.cli import main as cli_main
from linework.skeletal import apply_stroke
from linework.skeletal.starter import CUBE_VIEWS, _cubeface, starter_definition

ROOT = Path(__file__).resolve().parents[1]


def _script():
    spec = importlib.util.spec_from_file_location("skeletal_figures",
                                                  ROOT / "examples" / "skeletal_figures.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_figure_script_writes_every_figure(tmp_path):
    figs = _script()
    figs.main([str(tmp_path), "--only", "fig6,fig7,fig9,fig16"])
    figs.fig10(tmp_path, measured_points=300)
    for name in ("fig6_anchoring", "fig7_head", "fig9_deferred_flattened", "fig10_recursive",
                 "fig16_cube"):
        png = (tmp_path / f"{name}.png").read_bytes()
        assert png[:8] == b"\x89PNG\r\n\x1a\n" and struct.unpack(">II", png[16:24])[0] > 500
        assert "<svg" in (tmp_path / f"{name}.svg").read_text()[:200]  # after the XML declaration


def test_the_example_document_renders(tmp_path, capsys):
    out = tmp_path / "ho.svg"
    assert cli_main(["render", str(ROOT / "examples" / "skeletal_higher_order.json"), "-o",
                     str(out)]) == 0
    assert "4 strokes" in capsys.readouterr().out
    assert out.read_text().count("<path") > 100


def test_cube_length_and_eye_length_are_independent_controls():
    """Fig 16: the right eye's shape depends on its own length only, not on the cube's."""
    lib = {"eye": starter_definition("eye")}

    def right_eye(cube_aspect, eye_length):
        lib["cubeface"] = _cubeface(eye_length)
        out = apply_stroke(starter_definition("cube"), f"M0,0 L{cube_aspect * 100},0",
                           width=100.0, library=lib)
        # cube: 3 faces; cubeface: plate, cheeks, mouth; each eye: 4 items (white 2nd)
        white = out[-3].polylines[0]
        w, h = np.ptp(white, axis=0)
        return h / w

    for eye_length, lo, hi in ((32.0, 0.35, 0.7), (54.4, 0.0, 0.06)):
        ratios = [right_eye(r, eye_length) for r, _f in CUBE_VIEWS]
        assert all(lo <= x <= hi for x in ratios), ratios
        assert np.ptp(ratios) < 0.02  # the same eye at every angle of the cube
