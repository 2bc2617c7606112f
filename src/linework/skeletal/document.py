"""Skeletal-stroke documents: a library of named definitions and their applications (JSON).

::

    {"width": 400, "height": 300,
     "definitions": {"rope": {"starter": "rope"},
                     "mine": {"file": "mine.json"}},
     "strokes": [{"definition": "rope", "path": "M20,150 C120,20 280,280 380,150",
                  "width": 24, "shear": 0, "color": [0.4, 0.2, 0.1], "fill": false}]}

A document is known by its ``"definitions"`` key (a scene has ``"objects"``). Strokes record
only their path, their controls and the name of their definition (§5.5): an edited definition
changes every application of it at the next render. The format is described in
docs/skeletal_documents.md. Every mistake raises :class:`~linework.errors.DocumentError` with
one line that names the file and the key or index at fault.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path as FsPath

from linework.errors import DocumentError
from linework.skeletal.context import DrawingContext, _hex, page_drawing
from linework.skeletal.definition import FORMAT, StrokeDefinition
from linework.skeletal.path import _path_from_segments, _svg_segments

TOP_KEYS = {"width", "height", "background", "definitions", "strokes"}
STROKE_KEYS = {"definition", "path", "width", "shear", "twist", "color", "fill", "fill_rule",
               "joint", "miter_limit", "reverse"}
DEFINITION_KEYS = {"format", "version", "name", "length", "thickness", "items", "substrokes",
                   "mode", "anchoring", "recursion"}


@dataclass
class StrokeApplication:
    """One entry of ``"strokes"``, checked: the path parsed, angles still in degrees."""

    definition: str | None
    path: list  # of linework.skeletal.Path, one per sub-path
    width: object = None
    shear: object = 0.0
    twist: object = 0.0  # degrees, or [[u, degrees], ...]
    color: tuple | None = None
    fill: bool = False
    fill_rule: str = "nonzero"
    joint: str = "mitre"
    miter_limit: float = 4.0
    reverse: bool = False


@dataclass
class SkeletalDocument:
    """A loaded document: page size, definitions by name and the stroke applications."""

    width: float
    height: float
    definitions: dict
    strokes: list = field(default_factory=list)
    background: str | None = None
    source: str = "<document>"


def is_document(filename):
    """Whether ``filename`` is a JSON object with a ``"definitions"`` key (not a scene).

    Anything unreadable answers False, so the scene loader reports it in its own words.
    """
    if not filename or not str(filename).lower().endswith(".json"):
        return False
    try:
        data = json.loads(FsPath(filename).read_text())
    except (OSError, ValueError):
        return False
    return isinstance(data, dict) and "definitions" in data


def load_document(filename):
    """Read and check a document file.

    Parameters
    ----------
    filename : str or os.PathLike

    Returns
    -------
    SkeletalDocument

    Raises
    ------
    DocumentError
        Unreadable or not JSON, an unknown key, a stroke naming a definition the document
        does not hold, a malformed or zero-length path, a bad number or colour.
    """
    label = str(filename)
    try:
        data = json.loads(FsPath(filename).read_text())
    except OSError as exc:
        raise DocumentError(f"{label}: cannot read: {exc.strerror}") from None
    except json.JSONDecodeError as exc:
        raise DocumentError(f"{label}: not JSON: {exc.msg} at line {exc.lineno}") from None
    return document_from_dict(data, label, FsPath(filename).resolve().parent)


def document_from_dict(data, label="<document>", folder="."):
    """Check a document given as a dict; ``{"file": ...}`` definitions resolve in ``folder``."""
    if not isinstance(data, dict):
        raise DocumentError(f"{label}: a document must be a JSON object")
    _unknown(data, TOP_KEYS, label, "")
    for key in ("width", "height", "definitions", "strokes"):
        if key not in data:
            raise DocumentError(f"{label}: missing key {key!r}")
    width = _positive(data["width"], label, "width")
    height = _positive(data["height"], label, "height")
    background = data.get("background")
    if background is not None:
        background = _color_hex(background, label, "background")
    defs = data["definitions"]
    if not isinstance(defs, dict):
        raise DocumentError(f"{label}: 'definitions' must be an object of name: definition")
    definitions = {str(name): _definition(entry, label, f"definitions.{name}", FsPath(folder))
                   for name, entry in defs.items()}
    _check_references(definitions, label)
    strokes = data["strokes"]
    if not isinstance(strokes, list):
        raise DocumentError(f"{label}: 'strokes' must be a list")
    apps = [_stroke(s, label, f"strokes[{i}]", definitions) for i, s in enumerate(strokes)]
    return SkeletalDocument(width, height, definitions, apps, background, label)


# -- checks ---------------------------------------------------------------------------------


def _unknown(obj, allowed, label, where):
    extra = sorted(set(obj) - allowed)
    if extra:
        at = f"{where}: " if where else ""
        raise DocumentError(f"{label}: {at}unknown key {extra[0]!r} "
                            f"(expected {', '.join(sorted(allowed))})")


def _within(label, where, exc):
    """``exc`` re-raised with the document and the key in front (one line, no dangling colon:
    the path parser's message can end in an empty detail)."""
    return DocumentError(f"{label}: {where}: {str(exc).rstrip(': ')}")


def _number(value, label, where):
    if isinstance(value, bool) or not isinstance(value, int | float) \
            or not math.isfinite(value):
        raise DocumentError(f"{label}: {where} must be a finite number, got {value!r}")
    return float(value)


def _positive(value, label, where):
    v = _number(value, label, where)
    if not v > 0:
        raise DocumentError(f"{label}: {where} must be positive, got {value!r}")
    return v


def _color_hex(value, label, where):
    if (not isinstance(value, list) or len(value) != 3
            or not all(isinstance(c, int | float) and not isinstance(c, bool)
                       and 0 <= c <= 1 for c in value)):
        raise DocumentError(f"{label}: {where} must be [r, g, b] with components in [0, 1], "
                            f"got {value!r}")
    return _hex(value)


def _knots(value, label, where, check):
    """A number, or ``[[u, value], ...]`` with u in [0, 1]: the profile along the stroke."""
    if not isinstance(value, list):
        return check(value, label, where)
    if not value:
        raise DocumentError(f"{label}: {where} must be a number or a non-empty list of [u, value]")
    out = []
    for j, k in enumerate(value):
        if not isinstance(k, list) or len(k) != 2:
            raise DocumentError(f"{label}: {where}[{j}] must be a pair [u, value]")
        u = _number(k[0], label, f"{where}[{j}][0]")
        if not 0 <= u <= 1:
            raise DocumentError(f"{label}: {where}[{j}][0] must lie in [0, 1], got {k[0]!r}")
        out.append([u, check(k[1], label, f"{where}[{j}][1]")])
    return out


def _angle(value, label, where):
    v = _number(value, label, where)
    if not abs(v) < 90:
        raise DocumentError(f"{label}: {where} must lie strictly between -90 and 90 degrees")
    return v


def _definition(entry, label, where, folder):
    if not isinstance(entry, dict):
        raise DocumentError(f"{label}: {where} must be an object "
                            "({'starter': name}, {'file': path} or an inline definition)")
    if "starter" in entry:
        _unknown(entry, {"starter"}, label, where)
        from linework.skeletal.starter import starter_definition

        try:
            return starter_definition(entry["starter"])
        except DocumentError as exc:
            raise _within(label, where, exc) from None
    if "file" in entry:
        _unknown(entry, {"file"}, label, where)
        if not isinstance(entry["file"], str):
            raise DocumentError(f"{label}: {where}.file must be a file name")
        path = folder / entry["file"]  # relative names are relative to the document
        try:
            if path.suffix.lower() == ".svg":
                return StrokeDefinition.from_svg(path)
            return StrokeDefinition.load(path)
        except DocumentError as exc:
            raise _within(label, where, exc) from None
    _unknown(entry, DEFINITION_KEYS, label, where)
    try:
        # an inline definition is called by its key unless it names itself; an image stored
        # by reference is named relative to the document
        return StrokeDefinition.from_json(
            {"format": FORMAT, "name": where.split(".", 1)[1], **entry}, folder
        )
    except DocumentError as exc:
        raise _within(label, where, exc) from None
    except (TypeError, ValueError, AttributeError) as exc:  # a wrongly typed field inside
        raise DocumentError(f"{label}: {where}: not a valid definition ({exc})") from None


def _check_references(definitions, label):
    """Every sub-stroke (and terminal) names a definition the document holds or the built-in
    library has, and no definitions apply each other in a loop (recursion applies 'self')."""
    from linework.skeletal.compose import resolve_name
    from linework.skeletal.substroke import SELF

    def refs(defn):
        out = [(f"substrokes[{j}].definition", s.definition)
               for j, s in enumerate(defn.substrokes) if s.definition != SELF]
        term = defn.recursion.terminal if defn.recursion is not None else None
        if isinstance(term, str):
            out.append(("recursion.terminal", term))
        return out

    for name, defn in definitions.items():
        for key, ref in refs(defn):
            if ref in definitions:
                continue
            try:
                resolve_name(ref, None, "")
            except DocumentError:
                held = ", ".join(sorted(definitions)) or "none"
                raise DocumentError(f"{label}: definitions.{name}.{key}: the document holds "
                                    f"no definition {ref!r} (it holds {held}) and none is "
                                    "built in") from None
    # a loop through names: depth-first, colouring the names on the current walk
    state = {}

    def visit(name, trail):
        state[name] = 1
        for _key, ref in refs(definitions[name]):
            if ref not in definitions:
                continue
            if state.get(ref) == 1:
                chain = " -> ".join([*trail, ref])
                raise DocumentError(f"{label}: definitions.{ref}: definitions apply "
                                    f"each other in a loop ({chain}); a recursive stroke "
                                    "applies 'self'")
            if ref not in state:
                visit(ref, [*trail, ref])
        state[name] = 2

    for name in definitions:
        if name not in state:
            visit(name, [name])


def _stroke(s, label, where, definitions):
    if not isinstance(s, dict):
        raise DocumentError(f"{label}: {where} must be an object")
    _unknown(s, STROKE_KEYS, label, where)
    fill = s.get("fill", False)
    if not isinstance(fill, bool):
        raise DocumentError(f"{label}: {where}.fill must be true or false")
    name = s.get("definition")
    if name is None and not fill:
        raise DocumentError(f"{label}: {where}: a stroke needs a 'definition' (or fill: true)")
    if name is not None and name not in definitions:
        known = ", ".join(sorted(definitions)) or "none"
        raise DocumentError(f"{label}: {where}.definition: the document holds no definition "
                            f"{name!r} (it holds {known})")
    if "path" not in s:
        raise DocumentError(f"{label}: {where}: missing key 'path'")
    if not isinstance(s["path"], str):
        raise DocumentError(f"{label}: {where}.path must be SVG path data (a string)")
    try:
        path = parse_paths(s["path"])
    except DocumentError as exc:
        raise _within(label, f"{where}.path", exc) from None
    app = StrokeApplication(name, path)
    if s.get("width") is not None:
        app.width = _knots(s["width"], label, f"{where}.width", _positive)
    app.shear = _knots(s.get("shear", 0.0), label, f"{where}.shear", _angle)
    app.twist = _knots(s.get("twist", 0.0), label, f"{where}.twist", _number)
    if s.get("color") is not None:
        _color_hex(s["color"], label, f"{where}.color")  # checks it
        app.color = tuple(float(c) for c in s["color"])
    app.fill = fill
    app.fill_rule = s.get("fill_rule", "nonzero")
    if app.fill_rule not in ("nonzero", "evenodd"):
        raise DocumentError(f"{label}: {where}.fill_rule must be nonzero or evenodd")
    joint = s.get("joint", "mitre")
    app.joint = "mitre" if joint == "miter" else joint
    if app.joint not in ("mitre", "bevel", "round"):
        raise DocumentError(f"{label}: {where}.joint must be mitre, bevel or round, "
                            f"got {joint!r}")
    app.miter_limit = _number(s.get("miter_limit", 4.0), label, f"{where}.miter_limit")
    if app.miter_limit < 1:
        raise DocumentError(f"{label}: {where}.miter_limit must be at least 1")
    if not isinstance(s.get("reverse", False), bool):
        raise DocumentError(f"{label}: {where}.reverse must be true or false")
    app.reverse = s.get("reverse", False)
    return app


def parse_paths(d):
    """SVG path data → one :class:`Path` per sub-path (each ``M`` starts one, as PostScript's
    ``moveto``; the stroke is applied along each, and a fill encloses them all).

    Raises
    ------
    DocumentError
        Malformed data, or a sub-path of no length.
    """
    import svgelements as se

    groups = []
    for seg in _svg_segments(d):
        if isinstance(seg, se.Move):
            groups.append([])
        groups[-1].append(seg)
    return [_path_from_segments(g, d) for g in groups]


# -- rendering -------------------------------------------------------------------------------


def document_shapes(doc, tolerance=0.1):
    """The page of a document: its filled shapes in painting order (both writers use them).

    A stroke with ``fill`` has the area its path encloses filled first, under the stroke.
    """
    ctx = DrawingContext(doc.width, doc.height, doc.definitions)
    ctx.settolerance(tolerance)
    for i, app in enumerate(doc.strokes):
        try:
            _draw(ctx, app)
        except DocumentError as exc:
            raise DocumentError(f"{doc.source}: strokes[{i}]: {exc}") from None
    return ctx.showpage()


def _draw(ctx, app):
    ctx.gsave()
    if app.color is not None:
        ctx.setrgbcolor(*app.color)
    ctx.setlinejoin(app.joint, app.miter_limit)
    ctx.setreverse(app.reverse)
    ctx.setshear(app.shear)
    ctx.settwist(app.twist)
    if app.width is not None:
        ctx.setstrokewidth(app.width)
    if app.fill:
        for p in app.path:
            ctx.appendpath(p)
        ctx.fill(app.fill_rule)
    if app.definition is not None:
        ctx.setstroke(app.definition)
        for p in app.path:
            ctx.appendpath(p)
        ctx.stroke()
    ctx.grestore()


def document_drawing(doc, tolerance=0.1):
    """The :class:`~linework.marks.drawing.Drawing` of a document: its background, then its
    page of filled shapes in one layer ``"strokes"`` (see
    :func:`~linework.skeletal.context.page_drawing`)."""
    shapes = document_shapes(doc, tolerance)
    return page_drawing(shapes, doc.width, doc.height, doc.background, layer="strokes")


def render_document(doc, filename, scale=1.0, tolerance=0.1, paper=None, centerlines=False):
    """The text (SVG, JSON) or bytes (PNG, PDF) of a document in ``filename``'s format, through
    its Drawing and the marks back ends (``linework.marks.files.drawing_bytes``)."""
    from linework.marks.files import drawing_bytes

    return drawing_bytes(document_drawing(doc, tolerance), filename, scale, paper, centerlines)


def render_document_file(source, output, scale=1.0, paper=None, centerlines=False):
    """Load ``source``, render it and write ``output`` whole (the CLI's document path).

    Returns
    -------
    str
        The line the CLI prints.
    """
    from linework.atomic import write_atomic

    doc = load_document(source)
    write_atomic(output, render_document(doc, output, scale, paper=paper,
                                         centerlines=centerlines))  # fmt: skip
    return f"wrote {output} ({len(doc.strokes)} strokes, {len(doc.definitions)} definitions)"


__all__ = ["SkeletalDocument", "StrokeApplication", "document_drawing", "document_from_dict",
           "document_shapes", "is_document", "load_document", "render_document",
           "render_document_file"]
