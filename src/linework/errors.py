"""One exception tree for every user-facing failure.

The command line turns a :class:`LineworkError` into one clear line and exit code 2; anything
else is a bug in linework and keeps its traceback.
"""


class LineworkError(Exception):
    """Base of every error caused by the user's input (files, options, style modules)."""


class SceneError(LineworkError):
    """A scene file, mesh file or camera that cannot be used."""


class ViewMapError(LineworkError):
    """The view map cannot be built from the given scene."""


class StyleError(LineworkError):
    """A style module failed; carries the module's file and line when known."""

    def __init__(self, message, filename=None, lineno=None):
        where = ""
        if filename is not None:
            where = f"{filename}:{lineno}: " if lineno is not None else f"{filename}: "
        super().__init__(where + message)
        self.filename = filename
        self.lineno = lineno


class DocumentError(LineworkError):
    """A skeletal-stroke document that cannot be used."""


class RenderError(LineworkError):
    """A drawing that cannot be rendered or written."""
