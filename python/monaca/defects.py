"""Capture defects (spec §3.1, issue 16): spike frames, seams of spliced takes (with a
synthetic T-pose anywhere), frozen spans.

:func:`monaca.convert` runs the detection at the working rate, repairs the spikes before it
measures anything, converts each take as a clip of its own (a cut at every seam) and holds
one drawing over each frozen span; the schedule's ``defects`` and ``takes`` say what it
found (:class:`monaca.schedule.ScheduleDefect`). :func:`detect_defects` is the same
detection on its own, at the motion's own rate. The rules and the measurements behind the
defaults are in ``cpp/include/monaca/defects.hpp``; the work is in C++.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, List, Mapping, Optional, Tuple

import numpy as np

from ._typing import FloatArray
from . import _core
from ._core import Motion
from .errors import SettingsError

_DEFAULTS = _core.defect_settings_defaults()


@dataclass
class DefectSettings:
    """Settings of the detection (``defects.*`` in :class:`monaca.Settings`).

    Attributes:
        spikes: detect spike frames (repaired by interpolation in a conversion).
        seams: detect seams (the clip splits into takes there).
        frozen: detect frozen spans (one drawing held over each).
        jump_mads: a jump is a joint displacement this many robust deviations
            (1.4826 MAD) above the joint's median. Range [1, 1e6], default 10.
        jump_speed: … and faster than this, H per second. Range [0.1, 1e6], default 20.
        spike_max_duration: the longest spike, seconds. Range [0.005, 2], default 0.1.
        frozen_min_duration: the shortest frozen span, seconds. Range [0.01, 60], default 0.1.
        frozen_tolerance: frozen when no joint moves more than this, H per frame.
            Range [0, 0.01], default 1e-6.
    """

    spikes: bool = _DEFAULTS["spikes"]
    seams: bool = _DEFAULTS["seams"]
    frozen: bool = _DEFAULTS["frozen"]
    jump_mads: float = _DEFAULTS["jump_mads"]
    jump_speed: float = _DEFAULTS["jump_speed"]
    spike_max_duration: float = _DEFAULTS["spike_max_duration"]
    frozen_min_duration: float = _DEFAULTS["frozen_min_duration"]
    frozen_tolerance: float = _DEFAULTS["frozen_tolerance"]


@dataclass(frozen=True)
class Defect:
    """One defect: ``kind`` "spike" | "seam" | "tpose" | "frozen"; ``frames`` (first, last);
    ``action`` "repaired" | "split" | "excluded" | "held"; ``joint`` the joint that jumped
    farthest (-1 when none) and ``size`` that jump in H (a frozen span: its length in s)."""

    kind: str
    frames: Tuple[int, int]
    action: str
    joint: int = -1
    size: float = 0.0


@dataclass(frozen=True)
class DefectReport:
    """What :func:`detect_defects` found: the defects in frame order, the takes (inclusive
    frame ranges), the spike frames to repair, the frozen spans' holds (first frame, frame
    the motion resumes at) and the per-joint jump thresholds (units per frame)."""

    defects: List[Defect]
    takes: List[Tuple[int, int]]
    spikes: List[Tuple[int, int]]
    holds: List[Tuple[int, int]]
    jump_thresholds: FloatArray


def defect_from_dict(d: Mapping[str, Any]) -> Defect:
    return Defect(str(d["kind"]), (int(d["frames"][0]), int(d["frames"][1])), str(d["action"]),
                  int(d.get("joint", -1)), float(d.get("size", 0.0)))


def detect_defects(motion: Motion, settings: Optional[DefectSettings] = None, *, first_frame: int = 0,
                   **overrides: Any) -> DefectReport:
    """The defects of a :class:`monaca.Motion` at its own rate.

    ``first_frame``: frames before it are left out (1 for a synthetic T-pose frame 0, which
    the T-pose guard of :func:`monaca.analysis.detect_tpose_frame` finds). Keyword overrides
    set fields of ``settings`` (``jump_speed=30``).

    Raises:
        SettingsError: a setting outside its range (named, with the range).
    """
    if settings is None:
        settings = DefectSettings()
    names = {f.name for f in dataclasses.fields(DefectSettings)}
    for key in overrides:
        if key not in names:
            raise SettingsError(f"defects.{key}: is not a setting of defects "
                                f"(expected one of {', '.join(sorted(names))})", f"defects.{key}")
    settings = dataclasses.replace(settings, **overrides)
    world = motion.world_positions()
    height = float(_core.character_height(world))
    r = _core.detect_defects(motion, world, height, dataclasses.asdict(settings), int(first_frame))
    return DefectReport(
        defects=[defect_from_dict(d) for d in r["defects"]],
        takes=[tuple(t) for t in r["takes"]],
        spikes=[tuple(t) for t in r["spikes"]],
        holds=[tuple(t) for t in r["holds"]],
        jump_thresholds=np.asarray(r["jump_thresholds"], dtype=np.float64),
    )


__all__ = ["DefectSettings", "Defect", "DefectReport", "detect_defects"]
