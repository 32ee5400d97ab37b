"""The whole conversion: :func:`convert` and :class:`Settings`.

Every setting has a dotted name (``"timing.koma"``), a default, an allowed range and a help
line, defined once in the C++ core (``setting_infos()``); this module, the command line and
the Blender add-on all read that table, and the core validates every value, so a name and
its range read the same everywhere.
"""

from __future__ import annotations

import copy
import json
from dataclasses import dataclass
from typing import Any, Dict, Iterator, List, Mapping, Optional

import numpy as np

from ._typing import FloatArray
from . import _core
from ._core import Analysis, Motion
from .errors import SettingsError
from .schedule import Schedule

#: Short names for the settings a user reaches for most (the spec's command-line names).
ALIASES: Dict[str, str] = {
    "koma": "timing.koma",
    "fps_out": "timing.fps_out",
    "hold": "timing.hold",
    "obake_hold": "timing.obake_hold",
    "keyposes": "keyposes.count",
    "filter_strength": "keyposes.filter_sigma",
    "inbetweens": "inbetweens.count",
    "curve": "inbetweens.curve",
    "spacing": "inbetweens.spacing",
    "dtw_threshold": "inbetweens.dtw_threshold",
    "cuts": "cuts.enabled",
    "fast": "fast.enabled",
    "fast_threshold": "fast.threshold",
    "omission": "fast.omission",
    "obake": "fast.obake",
    "twist_omission": "pose_edit.twist_omission",
    "method": "method",
}


def setting_infos() -> List[Dict[str, Any]]:
    """Every scalar setting: name, type, default, min, max, choices, help."""
    return list(_core.setting_infos())


class Settings:
    """All settings of a conversion, validated by the core on every change.

    ``Settings(koma=2, keyposes=6)`` takes short names (:data:`ALIASES`) or dotted names with
    ``__`` for the dot (``timing__koma=2``); ``s["timing.koma"] = 2`` sets one by name; lists
    and maps: ``fixed_keyposes``, ``keyposes_frames`` (working-rate frames), ``roles``
    (role -> joint name), ``intervals`` (per-interval overrides: dicts with ``interval`` and
    any of koma, count, hold, curve, spacing, fast, omission, twist_omission, hand_pinning,
    foot_pinning), ``camera`` (a dict: position, target, up, fov_deg, orthographic).
    """

    def __init__(self, data: Optional[Mapping[str, Any]] = None, **overrides: Any) -> None:
        self._data: Dict[str, Any] = json.loads(_core.normalize_settings(json.dumps(dict(data or {}))))
        for key, value in overrides.items():
            self[self._name(key)] = value

    @staticmethod
    def _name(key: str) -> str:
        if key in ALIASES:
            return ALIASES[key]
        if key in ("fixed_keyposes", "keyposes_frames", "roles", "intervals", "camera"):
            return key
        return key.replace("__", ".")

    def __getitem__(self, name: str) -> Any:
        name = self._name(name)
        if name == "fixed_keyposes":
            return list(self._data["keyposes"]["fixed"])
        if name == "keyposes_frames":
            return list(self._data["keyposes"]["frames"])
        if name in ("roles", "intervals", "camera"):
            return copy.deepcopy(self._data[name])
        group, _, key = name.partition(".")
        if not key:
            return self._data[group]
        if group not in self._data or key not in self._data[group]:
            raise SettingsError(f"{name}: unknown setting", name)
        return self._data[group][key]

    def __setitem__(self, name: str, value: Any) -> None:
        name = self._name(name)
        data = copy.deepcopy(self._data)
        if isinstance(value, np.generic):
            value = value.item()
        if isinstance(value, float) and not np.isfinite(value):
            raise SettingsError(f"{name}: {value} is not a finite number", name)
        if name == "fixed_keyposes":
            data["keyposes"]["fixed"] = [int(v) for v in value]
        elif name == "keyposes_frames":
            data["keyposes"]["frames"] = [int(v) for v in value]
        elif name in ("roles", "intervals", "camera"):
            data[name] = value
        else:
            group, _, key = name.partition(".")
            if not key:
                data[group] = value
            else:
                if group not in data or not isinstance(data[group], dict) or key not in data[group]:
                    raise SettingsError(f"{name}: unknown setting; see monaca.setting_infos()", name)
                data[group][key] = value
        self._data = json.loads(_core.normalize_settings(json.dumps(data)))

    def to_dict(self) -> Dict[str, Any]:
        return copy.deepcopy(self._data)

    def to_json(self) -> str:
        return json.dumps(self._data, sort_keys=False)

    def copy(self, **overrides: Any) -> "Settings":
        return Settings(self._data, **overrides)

    def __iter__(self) -> Iterator[str]:
        return (info["name"] for info in setting_infos())

    def __repr__(self) -> str:
        changed = {i["name"]: self[i["name"]] for i in setting_infos() if self[i["name"]] != i["default"]}
        return f"Settings({changed})"


@dataclass
class ConversionResult:
    """What :func:`convert` returns.

    Attributes:
        schedule: the drawings, holds, intervals and cuts (spec §6).
        motion: the converted motion at ``fps_out``: every output frame shows its drawing's
            (edited) pose, so holds repeat poses and any player shows the stepping.
        drawings: one frame per drawing, in schedule order (what hosts key).
        working: the source at the working rate (120 fps by default).
        analysis: the intermediate results (speed, candidates, contacts, projection …), a
            read-only :class:`monaca.Analysis` whose arrays view the core's own storage.
    """

    schedule: Schedule
    motion: Any
    drawings: Any
    working: Any
    analysis: Analysis

    def interval_projection(self, interval: int) -> FloatArray:
        """Key interval ``interval``'s 2D trajectories, ``(N + 1, J, 2)`` in units of H, as the
        in-between stage measured them: every frame through the interval's own camera. (In
        ``analysis.projected`` the end key is the next interval's start, seen through the
        next cut's camera when a cut falls there; ``analysis.interval_ends`` holds it.)"""
        iv = self.schedule.intervals[interval]
        return interval_projection(self.analysis, interval, iv.start, iv.end)


def interval_projection(analysis: Analysis, interval: int, start: int, end: int) -> FloatArray:
    """Key interval ``interval`` (source frames ``start..end``) of a conversion's ``analysis``
    as the in-between stage measured it: ``analysis.projected`` over the frames, its end
    key replaced by ``analysis.interval_ends[interval]`` (that frame through this
    interval's own camera)."""
    out = np.array(analysis.projected[start : end + 1], dtype=np.float64)
    ends = analysis.interval_ends
    if len(ends) == len(analysis.keyposes) - 1:
        out[-1] = ends[interval]
    return out


def convert(motion: Motion, settings: Optional[Settings] = None, *, source_path: str = "", threads: int = 0,
            **overrides: Any) -> ConversionResult:
    """Converts a motion into limited animation on the koma grid (every stage of the paper).

    Args:
        motion: a :class:`monaca.Motion` (from :func:`monaca.read_bvh` or a host adapter).
        settings: a :class:`Settings`; keyword ``overrides`` (``koma=2``, ``keyposes=6`` …)
            are applied on top.
        source_path: recorded in the schedule's ``source.path``.
        threads: threads for the stages whose items are independent (the key intervals'
            in-betweens above all; FK, pose triangles, projection, pose edits), in [0, 256];
            0 = one per CPU, 1 = the calling thread only. The result is the same for every value.

    Raises:
        SettingsError: a setting outside its range (named, with the range).
        RoleError: a joint role that cannot be found.
        InputError: a motion that cannot be converted (e.g. a single frame).
    """
    s = (settings or Settings()).copy(**overrides)
    return _result(_core.convert(motion, s.to_json(), str(source_path), int(threads)))


def _result(out: Mapping[str, Any]) -> ConversionResult:
    """The ConversionResult of the dict the core's convert (and Conversion.result) returns."""
    return ConversionResult(schedule=out["schedule"], motion=out["motion"], drawings=out["drawings"],
                            working=out["working"], analysis=out["analysis"])


__all__ = ["Settings", "ConversionResult", "convert", "interval_projection", "setting_infos", "ALIASES"]
