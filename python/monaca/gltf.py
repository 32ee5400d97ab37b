"""glTF 2.0 output (spec §6 "Output formats"), written by the C++ core (``monaca/gltf.hpp``).

An adapter over the neutral result, like the BVH writer: it takes a conversion's
``schedule`` and ``drawings`` (one frame per drawing, the edited poses) and derives nothing
else. The asset holds a skin over the skeleton (rest pose = the OFFSETs, rest rotations the
identity), a stick-figure mesh (optional), one animation whose samplers are all ``STEP``
with one key per drawing at ``out_frame / fps_out``, a camera node keyed once per cut, and
``extras.monaca``: every key's drawing role (``key``, ``inbetween``, ``obake``), source
frame, hold, interval and cut, and the schedule's id (the SHA-256 of the schedule file, so
``sha256sum walk.json`` matches it). glTF's axes are the core's (Y up).
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING, Union

from . import _core

if TYPE_CHECKING:
    from .pipeline import ConversionResult

PathLike = Union[str, "os.PathLike[str]"]


def format_gltf(result: ConversionResult, *, binary: bool = True, mesh: bool = True, scale: float = 1.0) -> bytes:
    """The glTF asset of a conversion as bytes: GLB (``binary=True``) or glTF JSON text with
    its buffer embedded as a data URI.

    Args:
        result: a :class:`monaca.ConversionResult` (anything with ``schedule`` and
            ``drawings``).
        mesh: include the stick-figure mesh skinned to the joints.
        scale: metres per unit of the motion (glTF's unit is the metre); 1 keeps the motion's
            numbers as they are, 0.01 turns centimetres into metres.

    Raises:
        InputError: a schedule whose drawings do not match ``result.drawings``.
        SettingsError: ``scale`` outside (0, 1e6].
    """
    return _core.format_gltf(result.drawings, result.schedule.to_json(), bool(binary), bool(mesh), float(scale))


def write_gltf(result: ConversionResult, path: PathLike, *, mesh: bool = True, scale: float = 1.0) -> None:
    """Writes the glTF asset of a conversion atomically (temporary file, then rename). The
    extension chooses the container: ``.glb`` binary, ``.gltf`` JSON; any other is a
    SettingsError. See :func:`format_gltf` for the arguments."""
    _core.write_gltf(result.drawings, result.schedule.to_json(), os.fspath(path), bool(mesh), float(scale))


def read_gltf(path: PathLike, *, fps: float = 0.0, skin: int = 0, animation: int = 0) -> _core.Motion:
    """Reads a skinned animation from a .glb or .gltf file into a :class:`monaca.Motion`
    (any of the outputs then: ``monaca convert clip.glb -o clip.usdc``).

    The skin's joints are the skeleton (named after their nodes), the animation is sampled at
    ``fps`` (0: the file's own — MoNACA's fps_out, else the densest key spacing) from its
    first key to its last, LINEAR, STEP and CUBICSPLINE as glTF defines them. Rest
    orientations are folded into the rotations (the core's rest pose is BVH-like: OFFSETs,
    identity rotations); the file's axes (Y up) and units are kept.

    Raises:
        ParseError: not a glTF 2.0 file, or a reference out of range (the message names it).
        InputError: no skin or animation, a scaled joint, a sparse accessor.
        MonacaIOError: the file (or a buffer beside a .gltf) cannot be read.
        SettingsError: ``fps`` outside [0, 1000].
    """
    return _core.read_gltf(os.fspath(path), float(fps), int(skin), int(animation))


__all__ = ["format_gltf", "write_gltf", "read_gltf"]
