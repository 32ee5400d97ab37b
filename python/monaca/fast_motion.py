"""Fast motion in one key interval (spec §3.5 (a)–(c), paper §5.3): the omitted span, its
obake and the tame/tsume spacing around it, placed by the in-between solver under the fast
rule (the C++ header ``monaca/fast_motion.hpp`` states its conditions F1–F4). The pipeline
applies it to the intervals it detects as fast; this is the same call on one interval's 2D
trajectories, for tests and tools.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional, Tuple

import numpy as np

from ._typing import ArrayLike, FloatArray, IntArray
from . import _core
from .partition import InbetweenSettings, _positions, _settings, _weights

#: Settings of the fast-motion techniques (``fast.*``): a class of the core whose fields are
#: the settings table's rows, as ``monaca.KeyposeSettings``.
FastMotionSettings = _core.FastMotionSettings

@dataclass(frozen=True)
class FastMotionResult:
    """One fast interval's drawings.

    Attributes:
        frames: local frames of the non-obake drawings, keys included.
        distances: D per segment of ``frames`` (Algorithm 1).
        omitted: ``(a, b)``, the omitted span's ends (both drawings); omitted_segment: its index.
        obake: local frames of the ghost drawings, strictly inside the span.
        omitted_share: the span's D (Eq. (3)'s left side).
        count, requested, relaxation: in-betweens placed and asked (``"free_allocation"`` when
            the duration-proportional split was dropped).
        conditions: F1–F3 hold on ``distances``.
        applied: False when the rule cannot place the count (the pipeline then draws the
            interval as an ordinary one).
        passes: the solver's programme passes.
    """

    frames: IntArray
    distances: FloatArray
    omitted: Tuple[int, int]
    omitted_segment: int
    obake: IntArray
    omitted_share: float
    count: int
    requested: int
    relaxation: str
    conditions: bool
    applied: bool
    passes: int


def apply_fast_motion(interval: ArrayLike, count: int, *, omission: float = 0.5, obake: int = 1,
                      settings: Optional[InbetweenSettings] = None, weights: Optional[ArrayLike] = None,
                      fastest: Optional[int] = None) -> FastMotionResult:
    """The fast rule on one interval's ``(N + 1, J, 2)`` trajectories with ``count``
    in-betweens (obake on top): Eq. (3)'s ``omission`` share in [0, 1), ``obake`` per span in
    [0, 4]. Raises SettingsError for values outside their ranges (``fast.omission``, …)."""
    d = _core.apply_fast_motion(_positions(interval, "interval"), int(count), float(omission), int(obake),
                                _settings(settings), _weights(weights), -1 if fastest is None else int(fastest))
    return FastMotionResult(**{**d, "omitted": tuple(d["omitted"])})


__all__ = ["FastMotionSettings", "FastMotionResult", "apply_fast_motion"]
