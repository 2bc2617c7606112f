"""linework: programmable line drawing from 3D models, and skeletal strokes.

The pipeline is ``Scene -> ViewMap -> (style modules) -> Drawing -> SVG/PNG/PDF/JSON``.
"""

from linework.errors import (
    DocumentError,
    LineworkError,
    RenderError,
    SceneError,
    StyleError,
    ViewMapError,
)

__version__ = "0.1.0"

__all__ = [
    "DocumentError",
    "LineworkError",
    "RenderError",
    "SceneError",
    "StyleError",
    "ViewMapError",
    "__version__",
]
