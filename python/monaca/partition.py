"""In-between selection inside a key interval (spec §3.4–3.5; paper §5.1–5.2, Algorithms 1
and 2, Eq. (2), Figure 2). All the work is done by the C++ core (``cpp/src/partition.cpp``).

Everything works on ONE key interval: an ``(N + 1, J, 2)`` array of the interval's projected
joint positions (frames 0..N, local numbers; frames 0 and N are the key poses), in units of
the character height H. Frame numbers in and out are local.

Readings of the paper (each a decision; the C++ header ``monaca/partition.hpp`` says the
same):

* **Speed and k_h.** The 2D speed at frame k is the distance moved from frame k − 1 (paper
  §4.1), weighted over joints by the per-frame sigmoid of spec §3.1 (unfiltered). k_h is the
  frame in [1, N] of maximum speed and names the *step* k_h − 1 → k_h, so "the segment
  containing k_h" is the one segment with ``L[s] < k_h <= L[s+1]`` — never ambiguous, even
  when k_h is itself a chosen frame. Callers with a low-passed speed pass ``fastest``.
* **Algorithm 1.** Each joint's curve (``"natural_cubic"``, ``"catmull_rom"``, ``"linear"``,
  as :class:`monaca.Curve`) through the chosen frames gives segment lengths ℓ_j(s);
  R_j = ℓ_j / Σ ℓ_j; ``D = Σ_j W_j R_j / Σ_j W_j`` (sums to 1). Lengths by Gauss–Legendre
  panels bisected until two levels agree to 1e-10 (agrees with
  :meth:`monaca.Curve.segment_length` to ~1e-9). A joint with ``W_j = 0`` or whose points at the chosen frames coincide is
  left out; if every joint is, D is uniform.
* **Joint weights** ``W_j = A_j ** (1 - H_j)``: H_j is the normalized Shannon entropy of the
  joint's per-frame 2D speeds over the whole clip, taken as a probability distribution over
  frames (``p_k = d_k / Σ d``, ``H = -Σ p ln p / ln(F - 1)``; no histogram); A_j is the
  joint's raw 2D path in the interval over its mean per interval. See :func:`joint_weighting`.
* **Algorithm 2 (tsume).** n = 1: the candidate at k_h moves into the longer segment ("in the
  direction that swaps their order", §5.2) to where its share of the two new distances
  crosses the inverse ratio 1/d_p : 1/d_q, found by bisection (the share grows with the
  candidate's frame), and the frame of the two around the crossing that is closer to it is
  chosen. n >= 2 starts from the result for n − 1 (final pass included): a candidate at k_h
  (nearest free frame below, then above, if taken); the shorter half becomes the maximum
  segment (the inverse ratio swaps the order, as for n = 1), sliding the candidate one frame
  if needed so that it contains step k_h; its ends are pushed outward while it is not the
  largest ("secure"); it is widened one frame at a time, the end with the smaller curvature
  first, while the error of its share to the inverse ratio falls (the move that does not
  reduce it is undone, unlike the pseudo-code's loop); then every other point, from the
  maximum outward alternating sides, goes to the Eq. (2) argmax of weighted linear distances
  to its neighbours among the frames scoring above its own that keep the spacing "not
  extreme" (local C2 and adjacent ratios ≤ ``max_adjacent_ratio``); when none does, it stays,
  or walks one frame at a time to where the local order breaks less.
* **Final pass (guarantee).** V = the total C2 violation (C2 implies C1). The searches
  compare an estimate of D (single precision, fixed panels; within about 1e-5 in the
  median), every
  reported D and the verdict are the true D. Phase 1 is a descent: for each violated pair, push their shared boundary toward the key,
  or shift the whole block of chosen frames between the pair and the maximum segment by one
  frame (one frame passes between the maximum and the pair: the moves "shifting several
  boundaries at once"); when none lowers V, every chosen frame's ±1 push and the block
  shifts to the maximum or to a key are tried; the best move is taken. If V stays above 0, a
  dynamic program places the frames so that an additive surrogate of D (per-step weighted
  raw path) is exactly unimodal at k_h's segment — preferring segments of ≥ 3 frames and a
  5% margin — the descent runs from there, and the surrogate is rescaled to the true D per
  segment for up to 6 rounds; then a chord surrogate the same way (2b), a program over
  each knot's ±2 frames on measured single-knot moves (2c), and an exact program on a
  four-knot model of D (segment s from knots s − 1 … s + 2 with the per-joint totals
  frozen; ±2 then ±3 frames, rebuilt around each placement found) from the best placement
  and from those 2a and 2b built (2d); where that fails, 2d's walk again with windows of
  ±4 … ±6 frames and, for the natural spline, far knots that follow their neighbours (2e).
  Every descent takes at most N·(n + 1) moves and phases 2d and 2e have fixed budgets of
  model evaluations. ``infeasible``: ``"none"`` (C1 and C2 hold), ``"no_freedom"`` (n = N −
  1: every frame is chosen, D is the motion's) or ``"not_found"`` (search exhausted; on the
  shared clips never, in 1753 cases per curve: the mocap test asserts it).
* **Even spacing (kin-tou-wari).** Equal quantiles of the raw-path surrogate, corrected five
  times by the true D, then polished by one-frame moves (single boundaries, then blocks);
  ``even_ok`` says whether ``max D <= (1 + even_tolerance) min D`` and ``even_resolution``
  (ρ) how far whole frames allow it: ``max/min <= (1 + ρ)/(1 − ρ)`` is all they guarantee.
* **Automatic count.** A still interval (every joint's path ≤ ``still_threshold``) gets 0;
  otherwise n = 1, 2, … until :func:`rebuild_error` ≤ ``dtw_threshold``, capped by the
  caller's slots and by N − 1 (``cap_hit``). The error is the DTW distance between the
  original trajectories and the rebuilt curves sampled at every frame, divided by
  ``sqrt((N + 1) J)``: an RMS joint distance in units of H.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import List, Optional, Sequence, Tuple

import numpy as np

from . import _core

SPACINGS = ("tsume", "even")
INFEASIBILITY = ("none", "no_freedom", "not_found")


@dataclass
class InbetweenSettings:
    """Settings of the in-between stage; validated by the core (``SettingsError`` naming
    ``inbetweens.<field>`` and its range).

    Attributes:
        curve: ``"natural_cubic"`` (default), ``"catmull_rom"`` or ``"linear"``.
        spacing: ``"tsume"`` (default) or ``"even"``.
        count: in-betweens per interval, −1 = automatic by DTW. Range [−1, 100000]; a fixed
            count above N − 1 is an error.
        dtw_threshold: automatic count stops when the RMS DTW error (units of H) is at most
            this. Range [1e-6, 1], default 0.005.
        dtw_window: Sakoe–Chiba band of the DTW in frames, 0 = exact. Range [0, 100000].
        max_adjacent_ratio: Eq. (2)'s "not extreme" bound on the ratio of adjacent segments'
            D. Range [1, 1000], default 3.
        still_threshold: an interval whose every joint's 2D path is at most this (units of
            H) is still. Range [0, 1], default 1e-3.
        even_tolerance: even spacing counts as equal when max D <= (1 + tol) min D. Range
            [0.001, 1], default 0.1.
    """

    curve: str = "natural_cubic"
    spacing: str = "tsume"
    count: int = -1
    dtw_threshold: float = 0.005
    dtw_window: int = 0
    max_adjacent_ratio: float = 3.0
    still_threshold: float = 1e-3
    even_tolerance: float = 0.1

    def to_core(self) -> "_core.InbetweenSettings":
        core = _core.InbetweenSettings()
        for name in _SETTINGS_FIELDS:
            setattr(core, name, getattr(self, name))
        core.validate()
        return core

    def validate(self) -> None:
        """Raises SettingsError naming the first field outside its range."""
        self.to_core()


@dataclass(frozen=True)
class InbetweenResult:
    """One interval's in-betweens.

    Attributes:
        frames: chosen local frames, keys included (``0 = L[0] < … < L[-1] = N``).
        inbetweens: ``frames[1:-1]``.
        distances: D per segment (sums to 1).
        fastest_frame: k_h in [1, N] (the step k_h − 1 → k_h).
        fastest_segment: index of the segment containing k_h.
        count: n.
        spacing: ``"tsume"`` or ``"even"``.
        still: the interval is still (D uniform, frames evenly spaced).
        c1, c2: the spacing conditions on ``distances``.
        infeasible: ``"none"``, ``"no_freedom"`` (n = N − 1) or ``"not_found"`` (tsume only).
        final_moves: accepted moves of the final pass (0 when Algorithm 2 already met C1/C2).
        final_shift: Σ |frame moved| between Algorithm 2's output and the final one.
        fallback: the final pass needed its constructive dynamic program.
        even_spread: max D / min D − 1 (even mode).
        even_ok: ``even_spread <= even_tolerance`` (even mode).
        even_resolution: ρ, the largest change of a segment's D when one chosen frame moves
            one frame, relative to the mean D; whole frames guarantee no better than
            ``max/min <= (1 + ρ)/(1 − ρ)``, so 10% is reachable only where ρ is small.
        dtw_error: the RMS DTW error of ``frames`` (automatic count of :func:`choose_inbetweens`;
            NaN otherwise).
        cap_hit: the slots or N − 1 stopped the count before the threshold was reached (or a
            fixed count was above the slots).
    """

    frames: np.ndarray
    inbetweens: np.ndarray
    distances: np.ndarray
    fastest_frame: int
    fastest_segment: int
    count: int
    spacing: str
    still: bool
    c1: bool
    c2: bool
    infeasible: str
    final_moves: int
    final_shift: int
    fallback: bool
    even_spread: float
    even_ok: bool
    even_resolution: float
    dtw_error: float
    cap_hit: bool

    @classmethod
    def _from_core(cls, r) -> "InbetweenResult":
        return cls(**{name: getattr(r, name) for name in _RESULT_FIELDS})


# Field names once (dataclasses.fields costs microseconds a call, and the conversions run
# once per key interval).
_SETTINGS_FIELDS = tuple(f.name for f in fields(InbetweenSettings))
_RESULT_FIELDS = tuple(f.name for f in fields(InbetweenResult))


def _positions(a, what: str) -> np.ndarray:
    arr = np.ascontiguousarray(a, dtype=np.float64)
    if arr.ndim != 3 or arr.shape[2] != 2:
        from .errors import SettingsError

        raise SettingsError(f"{what}: expected shape (frames, joints, 2), got {arr.shape}", what)
    return arr


def _weights(weights) -> Optional[np.ndarray]:
    return None if weights is None else np.ascontiguousarray(weights, dtype=np.float64).reshape(-1)


def _settings(settings: Optional[InbetweenSettings], **overrides) -> "_core.InbetweenSettings":
    s = settings if settings is not None else InbetweenSettings()
    if overrides:
        s = InbetweenSettings(**{**{f.name: getattr(s, f.name) for f in fields(s)}, **overrides})
    return s.to_core()


def joint_entropy(clip) -> np.ndarray:
    """H_j in [0, 1] of every joint over a whole clip's ``(F, J, 2)`` positions: the
    normalized Shannon entropy of its per-frame 2D speeds read as a distribution over frames
    (1 = moves at constant speed, low = moves in bursts; a joint that never moves gets 1)."""
    return np.asarray(_core.joint_entropy(_positions(clip, "clip")))


def joint_weighting(clip, keyframes: Sequence[int]) -> Tuple[np.ndarray, np.ndarray]:
    """``(entropy, mean_interval_path)`` for a clip cut at ``keyframes`` (frames of ``clip``,
    strictly increasing): H_j and each joint's mean raw 2D path per key interval."""
    return _core.joint_weighting(_positions(clip, "clip"), [int(k) for k in keyframes])


def joint_weights(interval, entropy, mean_interval_path) -> np.ndarray:
    """``W_j = A_j ** (1 - H_j)`` for one interval, ``A_j`` = its path here over
    ``mean_interval_path[j]``; 0 for a joint that does not move in the interval."""
    return np.asarray(
        _core.joint_weights(
            _positions(interval, "interval"),
            np.asarray(entropy, dtype=np.float64),
            np.asarray(mean_interval_path, dtype=np.float64),
        )
    )


def interval_speed(interval) -> np.ndarray:
    """Per-frame weighted 2D speed (units of H per frame; sigmoid joint weighting of spec
    §3.1, unfiltered); frame 0 repeats frame 1."""
    return np.asarray(_core.interval_speed(_positions(interval, "interval")))


def fastest_frame(interval) -> int:
    """k_h in [1, N]: the frame of maximum :func:`interval_speed` (first on ties)."""
    return int(_core.fastest_frame(_positions(interval, "interval")))


def segment_distances(interval, frames: Sequence[int], curve: str = "natural_cubic", weights=None) -> np.ndarray:
    """Algorithm 1: D per segment of the chosen ``frames`` (``0 … N``, strictly increasing)."""
    return np.asarray(
        _core.segment_distances(_positions(interval, "interval"), [int(f) for f in frames], curve, _weights(weights))
    )


def rebuild_trajectories(interval, frames: Sequence[int], curve: str = "natural_cubic") -> np.ndarray:
    """The curves through the chosen frames sampled at every frame: ``(N + 1, J, 2)``."""
    return _core.rebuild_trajectories(_positions(interval, "interval"), [int(f) for f in frames], curve)


def rebuild_error(interval, frames: Sequence[int], curve: str = "natural_cubic", dtw_window: int = 0) -> float:
    """The automatic count's error: DTW(original, rebuilt) / sqrt((N + 1) J), units of H."""
    return float(
        _core.rebuild_error(_positions(interval, "interval"), [int(f) for f in frames], curve, int(dtw_window))
    )


def spacing_conditions(distances, segment: int) -> Tuple[bool, bool]:
    """(C1, C2) of D per segment with the fastest step in ``segment``."""
    c1, c2 = _core.spacing_conditions([float(d) for d in distances], int(segment))
    return bool(c1), bool(c2)


def partition_tsume(interval, count: int, settings: Optional[InbetweenSettings] = None, *,
                    weights=None, fastest: Optional[int] = None) -> InbetweenResult:
    """Algorithm 2 (tsume-wari) with ``count`` in-betweens, then the final pass.

    Raises:
        SettingsError: ``count`` outside [0, N − 1] (``inbetweens.count``), bad settings,
            wrong shapes or weights.
    """
    r = _core.partition_tsume(_positions(interval, "interval"), int(count), _settings(settings),
                              _weights(weights), -1 if fastest is None else int(fastest))
    return InbetweenResult._from_core(r)


def partition_tsume_sequence(interval, max_count: int, settings: Optional[InbetweenSettings] = None, *,
                             weights=None, fastest: Optional[int] = None) -> List[InbetweenResult]:
    """Results for n = 1..``max_count`` (element i has n = i + 1), computed in one recursion:
    PARTITION(n) builds on the result for n − 1."""
    rs = _core.partition_tsume_sequence(_positions(interval, "interval"), int(max_count), _settings(settings),
                                        _weights(weights), -1 if fastest is None else int(fastest))
    return [InbetweenResult._from_core(r) for r in rs]


def partition_even(interval, count: int, settings: Optional[InbetweenSettings] = None, *,
                   weights=None, fastest: Optional[int] = None) -> InbetweenResult:
    """Even spacing (kin-tou-wari) with ``count`` in-betweens."""
    r = _core.partition_even(_positions(interval, "interval"), int(count), _settings(settings),
                             _weights(weights), -1 if fastest is None else int(fastest))
    return InbetweenResult._from_core(r)


def choose_inbetweens(interval, max_count: Optional[int] = None, settings: Optional[InbetweenSettings] = None, *,
                      weights=None, fastest: Optional[int] = None) -> InbetweenResult:
    """The in-betweens of one interval as ``settings`` ask: a fixed ``count`` or the
    automatic count (see the module docstring). ``max_count`` is the number of koma slots
    the interval has for in-betweens (``None`` = no limit beyond N − 1)."""
    r = _core.choose_inbetweens(_positions(interval, "interval"), -1 if max_count is None else int(max_count),
                                _settings(settings), _weights(weights), -1 if fastest is None else int(fastest))
    return InbetweenResult._from_core(r)


__all__ = [
    "InbetweenSettings",
    "InbetweenResult",
    "SPACINGS",
    "INFEASIBILITY",
    "joint_entropy",
    "joint_weighting",
    "joint_weights",
    "interval_speed",
    "fastest_frame",
    "segment_distances",
    "rebuild_trajectories",
    "rebuild_error",
    "spacing_conditions",
    "partition_tsume",
    "partition_tsume_sequence",
    "partition_even",
    "choose_inbetweens",
]
