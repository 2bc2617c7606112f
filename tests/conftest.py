"""Shared helpers: scenes built in memory from trimesh primitives."""

import numpy as np
import pytest
import trimesh

from linework.scene.load import scene_from_spec


def inline(mesh, name, **extra):
    """An object entry with an inline mesh."""
    return {
        "name": name,
        "mesh": {
            "vertices": np.asarray(mesh.vertices).tolist(),
            "faces": np.asarray(mesh.faces).tolist(),
        },
        **extra,
    }


def make_scene(
    objects,
    eye,
    target=(0, 0, 0),
    up=(0, 0, 1),
    fov=40.0,
    width=800,
    height=600,
    ortho_scale=None,
    **freestyle,
):
    camera = {"eye": list(eye), "target": list(target), "up": list(up), "fov": fov}
    if ortho_scale is not None:
        camera["ortho_scale"] = ortho_scale
    spec = {
        "objects": objects,
        "camera": camera,
        "width": width,
        "height": height,
        "freestyle": freestyle,
    }
    return scene_from_spec(spec, source="test")


@pytest.fixture
def sphere():
    return trimesh.creation.icosphere(subdivisions=5, radius=1.0)


# --- golden files ------------------------------------------------------------------------------

GOLDEN_DIR = __import__("pathlib").Path(__file__).parent / "golden"


def pytest_addoption(parser):
    parser.addoption(
        "--update-goldens",
        action="store_true",
        default=False,
        help="rewrite the golden files under tests/golden/ instead of comparing with them",
    )


class Golden:
    """Compare outputs with the files under tests/golden/ (rewritten only by --update-goldens)."""

    def __init__(self, update):
        self.update = update

    def _path(self, name):
        return GOLDEN_DIR / name

    def check_text(self, name, text, canonical=lambda t: t):
        path = self._path(name)
        if self.update:
            GOLDEN_DIR.mkdir(exist_ok=True)
            path.write_text(text, encoding="utf-8")
            return
        assert path.exists(), f"missing golden {path} (run pytest --update-goldens)"
        assert canonical(text) == canonical(path.read_text(encoding="utf-8")), name

    def check_png(self, name, png_bytes, mean_tol=0.5, max_frac=0.002):
        """PNG within a tolerance: mean |diff| (0-255) and the share of pixels off by > 32."""
        import io

        from PIL import Image

        path = self._path(name)
        if self.update:
            GOLDEN_DIR.mkdir(exist_ok=True)
            path.write_bytes(png_bytes)
            return
        assert path.exists(), f"missing golden {path} (run pytest --update-goldens)"
        got = np.asarray(Image.open(io.BytesIO(png_bytes)).convert("RGB"), np.int16)
        want = np.asarray(Image.open(path).convert("RGB"), np.int16)
        assert got.shape == want.shape, name
        diff = np.abs(got - want)
        assert diff.mean() <= mean_tol, f"{name}: mean difference {diff.mean():.3f}"
        assert (diff.max(axis=2) > 32).mean() <= max_frac, f"{name}: too many pixels differ"


@pytest.fixture
def golden(request):
    return Golden(request.config.getoption("--update-goldens"))
