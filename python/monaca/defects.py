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

from dataclasses import dataclass
from typing import Any, List, Mapping, Optional, Tuple

import numpy as np

from ._typing import FloatArray
from . import _core
from ._core import Motion

#: Settings of the detection (``defects.*`` in :class:`monaca.Settings`): a class of the
#: core whose fields are the settings table's rows, as ``monaca.KeyposeSettings``.
DefectSettings = _core.DefectSettings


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
    settings = (settings if settings is not None else DefectSettings()).replace(**overrides)
    world = motion.world_positions()
    height = float(_core.character_height(world))
    r = _core.detect_defects(motion, world, height, settings, int(first_frame))
    return DefectReport(
        defects=[defect_from_dict(d) for d in r["defects"]],
        takes=[tuple(t) for t in r["takes"]],
        spikes=[tuple(t) for t in r["spikes"]],
        holds=[tuple(t) for t in r["holds"]],
        jump_thresholds=np.asarray(r["jump_thresholds"], dtype=np.float64),
    )


__all__ = ["DefectSettings", "Defect", "DefectReport", "detect_defects"]
