"""The output formats (spec §6): the writer for a path, chosen by its extension.

Every writer is an adapter over the same neutral result (``ConversionResult``: the schedule
and its drawings' poses, cameras and cuts): BVH (every output frame, holds repeated), glTF
2.0 (STEP keys, one per drawing; :mod:`monaca.gltf`, written by the C++ core) and OpenUSD
(held samples, UsdSkel; :mod:`monaca.usd`, through usd-core). Every write is atomic.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING, Dict, Union

from .errors import SettingsError

if TYPE_CHECKING:
    from .pipeline import ConversionResult

PathLike = Union[str, "os.PathLike[str]"]

#: Format name -> its extension. The name is what ``monaca batch --format`` takes.
FORMATS: Dict[str, str] = {
    "bvh": ".bvh",
    "glb": ".glb",
    "gltf": ".gltf",
    "usda": ".usda",
    "usdc": ".usdc",
}

_LISTED = ", ".join(FORMATS.values())


def format_of(path: PathLike) -> str:
    """The format a path's extension names (any case). Raises SettingsError ("output")
    listing the formats for any other extension."""
    ext = Path(path).suffix.lower()
    for name, e in FORMATS.items():
        if e == ext:
            return name
    what = f"extension {Path(path).suffix!r}" if ext else "no extension"
    raise SettingsError(f"output: {path}: {what} is not an output format; use one of {_LISTED}", "output")


def check_format(name: str) -> str:
    """A format name as ``--format`` takes it; SettingsError listing them otherwise."""
    key = str(name).lower().lstrip(".")
    if key not in FORMATS:
        raise SettingsError(f"format: {name!r} is not an output format; use one of {', '.join(FORMATS)}", "format")
    return key


def require(fmt: str) -> None:
    """Raises MissingPackageError now, before a long conversion, when the writer of ``fmt``
    needs an optional package that is not installed."""
    if check_format(fmt) in ("usda", "usdc"):
        from .usd import _pxr

        _pxr()


def write_result(result: ConversionResult, path: PathLike) -> str:
    """Writes a conversion's result in the format of ``path``'s extension, atomically.
    Returns the format written.

    Raises:
        SettingsError: an extension that is none of :data:`FORMATS` (the message lists them).
        MissingPackageError: OpenUSD without usd-core (``pip install 'monaca[usd]'``).
        MonacaIOError: the file cannot be written.
    """
    fmt = format_of(path)
    if fmt == "bvh":
        from . import write_bvh

        write_bvh(result.motion, path)
    elif fmt in ("glb", "gltf"):
        from .gltf import write_gltf

        write_gltf(result, path)
    else:
        from .usd import write_usd

        write_usd(result, path)
    return fmt


__all__ = ["FORMATS", "format_of", "check_format", "require", "write_result"]
