"""The exception hierarchy of MoNACA (spec §5).

Every error the library raises on bad input is a :class:`MonacaError`; the message names
the file and line, the field, or the parameter and its allowed range. The C++ core's errors
are mapped onto these classes in one place (``bindings/errors.cpp``).
"""

from __future__ import annotations


class MonacaError(Exception):
    """Base class of every MoNACA error."""


class ParseError(MonacaError, ValueError):
    """Malformed input text (BVH, schedule JSON).

    Attributes:
        file: the file (or ``"<string>"``) that was being read.
        line: the 1-based line of the problem.
    """

    def __init__(self, message: str, file: str = "", line: int = 0) -> None:
        super().__init__(message)
        self.file = file
        self.line = line


class SettingsError(MonacaError, ValueError):
    """A setting or argument outside its allowed range.

    Attributes:
        parameter: the dotted name of the setting (e.g. ``"timing.koma"``).
    """

    def __init__(self, message: str, parameter: str = "") -> None:
        super().__init__(message)
        self.parameter = parameter


class RoleError(MonacaError, ValueError):
    """A joint role (head, hips, left_wrist, ...) could not be found or is ambiguous."""


class InputError(MonacaError, ValueError):
    """Motion or skeleton data that cannot be processed (NaN in a frame, bad sizes)."""


class MonacaIOError(MonacaError, OSError):
    """A file could not be opened, read or written."""


class MissingPackageError(MonacaError, ImportError):
    """An optional package that a requested feature needs is not installed; the message names
    the package and the command that installs it (e.g. ``pip install 'monaca[usd]'``)."""


__all__ = ["MonacaError", "ParseError", "SettingsError", "RoleError", "InputError", "MonacaIOError",
           "MissingPackageError"]
