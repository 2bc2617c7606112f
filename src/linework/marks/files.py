"""A Drawing as a file's contents, by the file's suffix: the one way every command writes one.

``.svg`` (``svg.py``), ``.png`` (``raster.py``), ``.pdf`` (``pdf.py``) and ``.json`` (the
Drawing's own JSON, ``Drawing.to_json``). The scene renderer (``linework render SCENE``) and
skeletal-stroke documents and pages (``linework render DOC.json``, ``skeletal/context.py``)
both come here.
"""

from __future__ import annotations

import os

from linework.errors import RenderError

SUFFIXES = (".svg", ".png", ".pdf", ".json")


def drawing_bytes(drawing, filename, scale=1.0, paper=None, centerlines=False):
    """The text (SVG, JSON) or bytes (PNG, PDF) of a drawing in ``filename``'s format.

    Parameters
    ----------
    drawing : Drawing
    filename : str or os.PathLike
        Only its suffix is used (case does not matter).
    scale : float
        Output pixels (PNG) or points (PDF) per drawing pixel.
    paper : str, ndarray of shape (H, W) or None
        A paper texture over the finished drawing (SVG, PNG, PDF).
    centerlines : bool
        SVG: centre lines for pen plotters.

    Returns
    -------
    str or bytes

    Raises
    ------
    RenderError
        An unknown suffix, or anything the back end refuses.
    """
    suffix = os.path.splitext(str(filename))[1].lower()
    if suffix == ".json":
        return drawing.to_json()
    if suffix == ".svg":
        from linework.marks.svg import drawing_to_svg

        return drawing_to_svg(drawing, centerlines=centerlines, paper=paper)
    if suffix == ".pdf":
        from linework.marks.pdf import render_pdf

        return render_pdf(drawing, scale=scale, paper=paper)
    if suffix == ".png":
        from linework.marks.raster import render_png

        return render_png(drawing, scale=scale, paper=paper)
    raise RenderError(f"{filename}: unknown output format (expected {', '.join(SUFFIXES)})")


def is_drawing_file(filename):
    """Whether ``filename`` is a Drawing's JSON (``"layers"``, no ``"objects"`` or
    ``"definitions"``): what ``linework render ... -o drawing.json`` writes.

    Anything unreadable answers False, so the scene loader reports it in its own words.
    """
    import json
    from pathlib import Path

    if not filename or not str(filename).lower().endswith(".json"):
        return False
    try:
        data = json.loads(Path(filename).read_text())
    except (OSError, ValueError):
        return False
    return (isinstance(data, dict) and "layers" in data
            and not {"objects", "definitions"} & set(data))  # fmt: skip


def load_drawing(filename):
    """A Drawing from its JSON file.

    Raises
    ------
    DocumentError
        Unreadable, not JSON, or not a drawing (a missing key, a malformed array).
    """
    import json
    from pathlib import Path

    from linework.errors import DocumentError
    from linework.marks.drawing import Drawing

    try:
        data = json.loads(Path(filename).read_text())
    except OSError as exc:
        raise DocumentError(f"{filename}: cannot read: {exc.strerror}") from None
    except json.JSONDecodeError as exc:
        raise DocumentError(f"{filename}: not JSON: {exc.msg} at line {exc.lineno}") from None
    try:
        return Drawing.from_dict(data)
    except KeyError as exc:
        raise DocumentError(f"{filename}: not a drawing: missing key {exc}") from None
    except (TypeError, ValueError, AttributeError) as exc:
        raise DocumentError(f"{filename}: not a drawing: {exc}") from None


__all__ = ["SUFFIXES", "drawing_bytes", "is_drawing_file", "load_drawing"]
