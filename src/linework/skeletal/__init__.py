"""Skeletal strokes (Hsu & Lee 1994): any vector picture deformed along a path.

``Path`` (lines, Béziers, arcs with exact arc-length lookups), ``StrokeDefinition`` (a picture
with a reference backbone and thickness), ``SkeletalMap`` (the deformation, §4.1) and
``apply_stroke`` (the deformed picture as polylines within a tolerance). See docs/skeletal.md.
"""

from linework.skeletal.apply import DeformedItem, apply_stroke
from linework.skeletal.definition import PictureItem, StrokeDefinition, SubPath
from linework.skeletal.deform import SkeletalMap, deform_segments
from linework.skeletal.path import Path, parse_path

__all__ = [
    "DeformedItem",
    "Path",
    "PictureItem",
    "SkeletalMap",
    "StrokeDefinition",
    "SubPath",
    "apply_stroke",
    "deform_segments",
    "parse_path",
]
