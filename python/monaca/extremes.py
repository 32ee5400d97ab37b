"""Extremes as key poses (spec §3.1, issue 20): limb extremes — a hand's or a foot's
farthest reach from the hips (a kick or a punch at full extension) — and root apexes (the top
of a jump, with both feet off the ground).

:func:`monaca.convert` adds them to the speed-valley key poses (``keyposes.extremes``, on by
default), merged under ``keyposes.min_separation`` with the extreme kept; the schedule's
``keyposes_kind`` says which keys they are. These functions are the detectors on their own;
the rules and the measurements behind the defaults are in
``cpp/include/monaca/extremes.hpp``; the work is in C++.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Iterable, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from ._typing import ArrayLike, FloatArray
from . import _core

#: Settings of the extremes (``keyposes.extremes``, ``keyposes.extreme_prominence`` …): a
#: class of the core whose fields are the settings table's rows, as
#: ``monaca.KeyposeSettings``; ``ExtremeSettings.setting_name("prominence")`` gives the
#: setting's name in the table.
ExtremeSettings = _core.ExtremeSettings


@dataclass(frozen=True)
class Extreme:
    """One extreme: its frame, the hand/foot joint (the hips for an apex), whether it is a
    root apex, its prominence and value (distance from the hips or hips height) in H, and
    whether a conversion made it a key pose."""

    frame: int
    joint: int
    apex: bool
    prominence: float
    value: float
    selected: bool = False


def extreme_from_dict(d: Mapping[str, Any]) -> Extreme:
    return Extreme(int(d["frame"]), int(d["joint"]), bool(d["apex"]), float(d["prominence"]),
                   float(d["value"]), bool(d.get("selected", False)))


def _settings(settings: Optional[ExtremeSettings], overrides: Mapping[str, Any]) -> ExtremeSettings:
    return (settings if settings is not None else ExtremeSettings()).replace(**overrides)


def limb_extremes(world: ArrayLike, fps: float, height: float, limbs: Sequence[int], hips: int,
                  frames: Optional[Tuple[int, int]] = None, settings: Optional[ExtremeSettings] = None,
                  **overrides: Any) -> List[Extreme]:
    """Limb extremes of world positions ``(F, J, 3)``: peaks of each limb joint's distance
    from ``hips`` with prominence ``>= prominence * height``, ``separation`` apart per limb,
    within ``frames`` (inclusive; default the whole clip). Sorted by frame."""
    world = np.ascontiguousarray(world, dtype=np.float64)
    first, last = frames if frames is not None else (0, world.shape[0] - 1)
    out = _core.limb_extremes(world, float(fps), float(height), [int(j) for j in limbs], int(hips),
                              int(first), int(last), _settings(settings, overrides))
    return [extreme_from_dict(d) for d in out]


def root_apexes(world: ArrayLike, fps: float, height: float, hips: int, frames: Optional[Tuple[int, int]] = None,
                contacts: Iterable[Iterable[Tuple[int, int]]] = (), settings: Optional[ExtremeSettings] = None,
                **overrides: Any) -> List[Extreme]:
    """Root apexes: peaks of the hips' height with prominence ``>= apex_prominence * height``
    at frames in none of the ``contacts`` spans (one list of ``(first, last)`` per foot)."""
    world = np.ascontiguousarray(world, dtype=np.float64)
    first, last = frames if frames is not None else (0, world.shape[0] - 1)
    spans = [[(int(a), int(b)) for a, b in foot] for foot in contacts]
    out = _core.root_apexes(world, float(fps), float(height), int(hips), int(first), int(last), spans,
                            _settings(settings, overrides))
    return [extreme_from_dict(d) for d in out]


def peak_prominences(x: ArrayLike, peaks: Sequence[int]) -> FloatArray:
    """Topographic prominences of local maxima ``peaks`` of ``x`` without a window, as
    ``scipy.signal.peak_prominences(x, peaks)``."""
    return np.asarray(_core.peak_prominences([float(v) for v in np.asarray(x, dtype=np.float64)],
                                             [int(p) for p in peaks]), dtype=np.float64)


__all__ = ["ExtremeSettings", "Extreme", "limb_extremes", "root_apexes", "peak_prominences"]
