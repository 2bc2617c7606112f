"""Writing output files whole or not at all."""

from __future__ import annotations

import os
import tempfile

from linework.errors import RenderError


def check_output_path(path):
    """Fail early, with a clear message, when ``path`` cannot be written.

    Raises
    ------
    RenderError
    """
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise RenderError(f"{path}: the folder {folder} does not exist")
    if os.path.isdir(path):
        raise RenderError(f"{path}: is a folder")


def write_atomic(path, data):
    """Write ``data`` (str or bytes) to ``path`` through a temporary file and a rename.

    A reader never sees a half-written file, and a failure leaves no file behind.
    """
    check_output_path(path)
    folder = os.path.dirname(os.path.abspath(path))
    mode = "w" if isinstance(data, str) else "wb"
    fd, tmp = tempfile.mkstemp(prefix=".linework-", suffix=".tmp", dir=folder)
    try:
        with os.fdopen(fd, mode, **({"encoding": "utf-8"} if mode == "w" else {})) as f:
            f.write(data)
        # mkstemp makes the file private; give it the permissions a plain open() would
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
