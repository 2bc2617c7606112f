"""The Drawing and the mark backend: strokes become marks on a page."""

from linework.marks.drawing import Drawing, DrawingLayer, DrawingStroke

__all__ = ["Drawing", "DrawingLayer", "DrawingStroke"]
