"""Skeletal strokes (Hsu & Lee 1994): any vector picture deformed along a path.

``Path`` (lines, Béziers, arcs with exact arc-length lookups), ``StrokeDefinition`` (a picture
with a reference backbone and thickness), ``SkeletalMap`` (the deformation, §4.1) and
``apply_stroke`` (the deformed picture as polylines within a tolerance); anchoring
(``Anchoring``, ``AnchorPart``, ``Instance``), higher-order and recursive strokes
(``SubStroke``, ``Recursion``); a starter library of definitions (``starter_definition``), a
PostScript-like ``DrawingContext`` and JSON documents (``load_document``). See
docs/skeletal.md and docs/skeletal_documents.md.
"""

from linework.skeletal.anchoring import Anchoring, AnchorPart, Instance
from linework.skeletal.apply import DeformedItem, apply_stroke
from linework.skeletal.context import DrawingContext
from linework.skeletal.definition import PictureItem, StrokeDefinition, SubPath
from linework.skeletal.deform import SkeletalMap, deform_segments
from linework.skeletal.document import load_document
from linework.skeletal.path import Path, parse_path
from linework.skeletal.starter import STARTER_NAMES, starter_definition
from linework.skeletal.substroke import Recursion, SubStroke

__all__ = [
    "STARTER_NAMES",
    "AnchorPart",
    "Anchoring",
    "DeformedItem",
    "DrawingContext",
    "Instance",
    "Path",
    "PictureItem",
    "Recursion",
    "SkeletalMap",
    "StrokeDefinition",
    "SubPath",
    "SubStroke",
    "apply_stroke",
    "deform_segments",
    "load_document",
    "parse_path",
    "starter_definition",
]
