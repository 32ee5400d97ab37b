"""MoNACA: motion capture to anime-style limited animation.

The public Python face of the C++ core (``monaca._core``, private). The names in spec §6
are fixed: :func:`read_bvh`, :func:`write_bvh` and :class:`Motion` with ``joint_names``,
``parents``, ``fps``, ``num_frames`` and ``world_positions()``.

Conventions: Y up, lengths in the file's own units; every distance threshold in the
settings is relative to the character height H (:func:`character_height`). Rotations cross
the boundary as (F, J, 4) quaternions in scalar-last order (x, y, z, w), as in scipy.
"""

from __future__ import annotations

import os
from typing import Any, Mapping, Optional, Union

from .errors import (
    InputError,
    MissingPackageError,
    MonacaError,
    MonacaIOError,
    ParseError,
    RoleError,
    SettingsError,
)
from . import _core
from ._typing import ArrayLike
from ._core import Analysis, Motion, RoleMap, Skeleton
from .curves import Curve, dtw_distance
from . import analysis
from . import defects, extremes
from .pipeline import ConversionResult, Settings, convert, setting_infos
from .conversion import Conversion
from .schedule import Schedule, read_schedule, schedule_id, write_schedule
from .gltf import read_gltf, write_gltf
from .usd import write_usd
from .writers import write_result

__version__ = "0.1.0"

PathLike = Union[str, "os.PathLike[str]"]

_CONVENTIONS = ("auto", "replace", "add")


def read_bvh(path: PathLike, *, convention: str = "auto") -> Motion:
    """Reads a BVH file into a :class:`Motion`.

    Args:
        path: the file.
        convention: how position channels combine with a joint's OFFSET: ``"replace"``
            (the channel is the whole local translation, as Blender and MotionBuilder read
            it), ``"add"`` (OFFSET + channel, as the Character Creator exports need) or
            ``"auto"`` (the one that puts the lowest joint on the floor).

    Raises:
        ParseError: malformed text; the message and ``.line`` give the line.
        MonacaIOError: the file cannot be read.
        SettingsError: an unknown ``convention``.
    """
    return _core.read_bvh(os.fspath(path), convention)


def parse_bvh(text: str, source_name: str = "<string>", *, convention: str = "auto") -> Motion:
    """Parses BVH text; like :func:`read_bvh` for text already in memory."""
    return _core.parse_bvh(text, source_name, convention)


def write_bvh(motion: Motion, path: PathLike) -> None:
    """Writes ``motion`` as BVH, atomically (a temporary file beside ``path``, then a rename),
    so a failure never leaves a half-written file."""
    _core.write_bvh(motion, os.fspath(path))


def detect_roles(skeleton: Union[Motion, Skeleton], overrides: Optional[Mapping[str, str]] = None) -> RoleMap:
    """Finds the joint for every role (``head``, ``hips``, ``left_wrist`` …; see
    :func:`role_names`). ``overrides`` maps role names to joint names and wins over detection.

    Raises:
        RoleError: a role is missing; the message names it and lists the joints.
        SettingsError: an unknown role or joint name in ``overrides``.
    """
    sk = skeleton.skeleton if isinstance(skeleton, Motion) else skeleton
    return _core.detect_roles(sk, dict(overrides or {}))


def role_names() -> list[str]:
    """The role names, in the order the core uses."""
    return list(_core.role_names())


def character_height(positions: ArrayLike) -> float:
    """H: the 95th percentile over frames of the joints' vertical (Y) extent (spec §2)."""
    return float(_core.character_height(positions))


def synthetic_clip(**kwargs: Any) -> Motion:
    """The project's own default input: a generated 120 fps clip (see :mod:`monaca.synthetic`)."""
    from .synthetic import synthetic_clip as make

    return make(**kwargs)


__all__ = [
    "Motion",
    "Skeleton",
    "RoleMap",
    "read_bvh",
    "parse_bvh",
    "write_bvh",
    "detect_roles",
    "role_names",
    "character_height",
    "synthetic_clip",
    "convert",
    "Conversion",
    "Settings",
    "ConversionResult",
    "Analysis",
    "setting_infos",
    "Schedule",
    "read_schedule",
    "write_schedule",
    "schedule_id",
    "write_gltf",
    "read_gltf",
    "write_usd",
    "write_result",
    "Curve",
    "dtw_distance",
    "MonacaError",
    "ParseError",
    "SettingsError",
    "RoleError",
    "InputError",
    "MonacaIOError",
    "MissingPackageError",
]
