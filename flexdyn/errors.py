"""Exceptions raised by flexdyn.

The command line maps `SceneError` to exit code 2 and `SolverError` to exit
code 3; any other `FlexdynError` is a bug.
"""


class FlexdynError(Exception):
    """Base class of all errors raised by flexdyn."""


class SceneError(FlexdynError):
    """Invalid scene input: a missing or malformed file, or a bad value.

    Parameters
    ----------
    message : str
        What is wrong, and what was expected.
    source : str, optional
        Scene file (or ``"<dict>"``) the input came from.
    key : str, optional
        Dotted parameter key, e.g. ``"material.density"``.

    Notes
    -----
    ``str(error)`` is ``"<source>: <key>: <message>"``; parts that are None
    are left out.
    """

    def __init__(self, message, *, source=None, key=None):
        self.message = message
        self.source = source
        self.key = key
        super().__init__(": ".join(str(part) for part in (source, key, message) if part is not None))


class SolverError(FlexdynError):
    """Numerical failure, e.g. Newton iterations that do not converge."""
