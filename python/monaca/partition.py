"""In-between selection inside a key interval (spec §3.4–3.5; paper §5.1–5.2, Algorithms 1
and 2, Eq. (2), Figure 2). All the work is done by the C++ core: ``distance.cpp``
(Algorithm 1), ``placement.cpp`` and ``partition.cpp`` (the solver), ``inbetween_count.cpp``
(the automatic count); their headers state the same readings.

Everything works on ONE key interval: an ``(N + 1, J, 2)`` array of the interval's projected
joint positions (frames 0..N, local numbers; frames 0 and N are the key poses), in units of
the character height H. Frame numbers in and out are local.

Readings of the paper (each a decision):

* **Speed and k_h.** The 2D speed at frame k is the distance moved from frame k − 1 (paper
  §4.1), weighted over joints by the per-frame sigmoid of spec §3.1 (unfiltered). k_h is the
  frame in [1, N] of maximum speed and names the *step* k_h − 1 → k_h, so "the segment
  containing k_h" is the one segment with ``L[s] < k_h <= L[s+1]``.
* **Algorithm 1.** Each joint's curve (``"natural_cubic"``, ``"catmull_rom"``, ``"linear"``,
  as :class:`monaca.Curve`, the same cubics) through the chosen frames gives segment lengths
  ℓ_j(s); R_j = ℓ_j / Σ ℓ_j; ``D = Σ_j W_j R_j / Σ_j W_j`` (sums to 1). A joint with
  ``W_j = 0`` or whose points at the chosen frames coincide is left out; if every joint is,
  D is uniform.
* **Joint weights** ``W_j = A_j ** (1 - H_j)``: H_j is the normalized Shannon entropy of the
  joint's per-frame 2D speeds over the whole clip, taken as a probability distribution over
  frames; A_j is the joint's raw 2D path in the interval over its mean per interval.
* **The solver (tsume-wari).** Among the placements whose D meets C1 (the segment
  containing k_h is the largest), C2 (D does not grow toward either key) and Eq. (2)'s
  "not extreme" bound (adjacent D within ``max_adjacent_ratio``), the one of least stepped
  reconstruction error (every frame shown by the nearer drawing of its segment). Solved by an
  exact dynamic programme over a surrogate of D additive over segments (the chord, or for the
  natural cubic the spline segment under a calibrating spline's curvature), checked on the
  exact D, recalibrated and given margins when the check fails; when no placement of n
  in-betweens passes, fewer are placed and ``relaxation`` says why. This replaces the greedy
  Algorithm 2 and its repair passes (spec §3.5 "Solver").
* **Even spacing (kin-tou-wari).** The same programme minimizing Σ D² (equal D);
  ``even_ok`` says whether ``max D <= (1 + even_tolerance) min D``.
* **Automatic count.** A still interval (every joint's path ≤ ``still_threshold``) gets 0;
  otherwise the smallest n whose :func:`rebuild_error` is at most ``dtw_threshold``, from one
  pass of the programme over every count (doubling, then bisection on n), capped by the
  caller's slots and by N − 1 (``cap_hit``). The error is the DTW distance between the
  original trajectories and the rebuilt curves sampled at every frame, divided by
  ``sqrt((N + 1) J)``: an RMS joint distance in units of H.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any, Iterable, Optional, Sequence, Tuple

import numpy as np

from ._typing import ArrayLike, FloatArray, IntArray
from . import _core

SPACINGS = ("tsume", "even")
#: Why a result has fewer in-betweens than asked (``InbetweenResult.relaxation``).
RELAXATIONS = ("none", "fewer", "budget", "free_allocation")


#: Settings of the in-between stage (``inbetweens.*``): a class of the core whose fields are
#: the settings table's rows, as ``monaca.KeyposeSettings``; the functions below validate it
#: (``SettingsError`` naming ``inbetweens.<field>`` and its range).
InbetweenSettings = _core.InbetweenSettings


@dataclass(frozen=True)
class InbetweenResult:
    """One interval's in-betweens.

    Attributes:
        frames: chosen local frames, keys included (``0 = L[0] < … < L[-1] = N``).
        inbetweens: ``frames[1:-1]``.
        distances: D per segment (sums to 1).
        fastest_frame: k_h in [1, N] (the step k_h − 1 → k_h).
        fastest_segment: index of the segment containing k_h.
        spacing: ``"tsume"`` or ``"even"``.
        still: the interval is still (D uniform, frames evenly spaced).
        count: n, the in-betweens placed; requested: the count asked (fixed, or the automatic
            count's choice); relaxation: why fewer (:data:`RELAXATIONS`).
        c1, c2: the spacing conditions on ``distances``.
        adjacent_ratio: the largest ratio of adjacent segments' D; ratio_ok: within
            ``max_adjacent_ratio``.
        stepped_error: RMS of the stepped reconstruction error the solver minimizes (units of H).
        even_spread: max D / min D − 1; even_ok: within ``even_tolerance``.
        passes, margin, grid, band: the solver's programme passes, the margin of the accepted
            one, and its resolution (candidates every ``grid`` frames, segments of at most
            ``band`` frames; 1 and N = exact over every placement).
        dtw_error: the RMS DTW error of ``frames`` (automatic count of :func:`choose_inbetweens`;
            NaN otherwise).
        cap_hit: the slots or N − 1 stopped the count before the threshold was reached (or a
            fixed count was above the slots).
    """

    frames: IntArray
    inbetweens: IntArray
    distances: FloatArray
    fastest_frame: int
    fastest_segment: int
    count: int
    requested: int
    relaxation: str
    spacing: str
    still: bool
    c1: bool
    c2: bool
    adjacent_ratio: float
    ratio_ok: bool
    stepped_error: float
    even_spread: float
    even_ok: bool
    passes: int
    margin: float
    grid: int
    band: int
    dtw_error: float
    cap_hit: bool

    @classmethod
    def _from_core(cls, r: _core.InbetweenResult) -> "InbetweenResult":
        return cls(**{name: getattr(r, name) for name in _RESULT_FIELDS})


# Field names once (dataclasses.fields costs microseconds a call, and the conversions run
# once per key interval).
_RESULT_FIELDS = tuple(f.name for f in fields(InbetweenResult))


def _positions(a: ArrayLike, what: str) -> FloatArray:
    arr = np.ascontiguousarray(a, dtype=np.float64)
    if arr.ndim != 3 or arr.shape[2] != 2:
        from .errors import SettingsError

        raise SettingsError(f"{what}: expected shape (frames, joints, 2), got {arr.shape}", what)
    return arr


def _weights(weights: Optional[ArrayLike]) -> Optional[FloatArray]:
    return None if weights is None else np.ascontiguousarray(weights, dtype=np.float64).reshape(-1)


def _settings(settings: Optional[InbetweenSettings], **overrides: Any) -> InbetweenSettings:
    s = settings if settings is not None else InbetweenSettings()
    if overrides:
        s = s.replace(**overrides)
    s.validate()
    return s


def joint_entropy(clip: ArrayLike) -> FloatArray:
    """H_j in [0, 1] of every joint over a whole clip's ``(F, J, 2)`` positions: the
    normalized Shannon entropy of its per-frame 2D speeds read as a distribution over frames
    (1 = moves at constant speed, low = moves in bursts; a joint that never moves gets 1)."""
    return np.asarray(_core.joint_entropy(_positions(clip, "clip")))


def joint_weighting(clip: ArrayLike, keyframes: Sequence[int]) -> Tuple[FloatArray, FloatArray]:
    """``(entropy, mean_interval_path)`` for a clip cut at ``keyframes`` (frames of ``clip``,
    strictly increasing): H_j and each joint's mean raw 2D path per key interval."""
    return _core.joint_weighting(_positions(clip, "clip"), [int(k) for k in keyframes])


def joint_weights(interval: ArrayLike, entropy: ArrayLike, mean_interval_path: ArrayLike) -> FloatArray:
    """``W_j = A_j ** (1 - H_j)`` for one interval, ``A_j`` = its path here over
    ``mean_interval_path[j]``; 0 for a joint that does not move in the interval."""
    return np.asarray(
        _core.joint_weights(
            _positions(interval, "interval"),
            np.asarray(entropy, dtype=np.float64),
            np.asarray(mean_interval_path, dtype=np.float64),
        )
    )


def interval_speed(interval: ArrayLike) -> FloatArray:
    """Per-frame weighted 2D speed (units of H per frame; sigmoid joint weighting of spec
    §3.1, unfiltered); frame 0 repeats frame 1."""
    return np.asarray(_core.interval_speed(_positions(interval, "interval")))


def fastest_frame(interval: ArrayLike) -> int:
    """k_h in [1, N]: the frame of maximum :func:`interval_speed` (first on ties)."""
    return int(_core.fastest_frame(_positions(interval, "interval")))


def segment_distances(interval: ArrayLike, frames: Sequence[int], curve: str = "natural_cubic", weights: Optional[ArrayLike] = None) -> FloatArray:
    """Algorithm 1: D per segment of the chosen ``frames`` (``0 … N``, strictly increasing)."""
    return np.asarray(
        _core.segment_distances(_positions(interval, "interval"), [int(f) for f in frames], curve, _weights(weights))
    )


def rebuild_trajectories(interval: ArrayLike, frames: Sequence[int], curve: str = "natural_cubic") -> FloatArray:
    """The curves through the chosen frames sampled at every frame: ``(N + 1, J, 2)``."""
    return _core.rebuild_trajectories(_positions(interval, "interval"), [int(f) for f in frames], curve)


def rebuild_error(interval: ArrayLike, frames: Sequence[int], curve: str = "natural_cubic", dtw_window: int = 0) -> float:
    """The automatic count's error: DTW(original, rebuilt) / sqrt((N + 1) J), units of H."""
    return float(
        _core.rebuild_error(_positions(interval, "interval"), [int(f) for f in frames], curve, int(dtw_window))
    )


def spacing_conditions(distances: Iterable[float], segment: int) -> Tuple[bool, bool]:
    """(C1, C2) of D per segment with the fastest step in ``segment``."""
    c1, c2 = _core.spacing_conditions([float(d) for d in distances], int(segment))
    return bool(c1), bool(c2)


def adjacent_ratio(distances: Iterable[float]) -> float:
    """Eq. (2)'s "not extreme" measure: the largest ratio of adjacent segments' D."""
    return float(_core.adjacent_ratio([float(d) for d in distances]))


def partition_tsume(interval: ArrayLike, count: int, settings: Optional[InbetweenSettings] = None, *,
                    weights: Optional[ArrayLike] = None, fastest: Optional[int] = None) -> InbetweenResult:
    """Tsume-wari with ``count`` in-betweens (see the module docstring).

    Raises:
        SettingsError: ``count`` outside [0, N − 1] (``inbetweens.count``), bad settings,
            wrong shapes or weights.
    """
    r = _core.partition_tsume(_positions(interval, "interval"), int(count), _settings(settings),
                              _weights(weights), -1 if fastest is None else int(fastest))
    return InbetweenResult._from_core(r)


def partition_even(interval: ArrayLike, count: int, settings: Optional[InbetweenSettings] = None, *,
                   weights: Optional[ArrayLike] = None, fastest: Optional[int] = None) -> InbetweenResult:
    """Even spacing (kin-tou-wari) with ``count`` in-betweens."""
    r = _core.partition_even(_positions(interval, "interval"), int(count), _settings(settings),
                             _weights(weights), -1 if fastest is None else int(fastest))
    return InbetweenResult._from_core(r)


def measure_inbetweens(interval: ArrayLike, frames: Sequence[int], settings: Optional[InbetweenSettings] = None, *,
                       weights: Optional[ArrayLike] = None, fastest: Optional[int] = None) -> InbetweenResult:
    """The result fields (D, C1/C2, adjacent ratio, stepped error) of a given placement
    ``frames`` (local, ``0 … N``, strictly increasing), e.g. a baseline's."""
    r = _core.measure_inbetweens(_positions(interval, "interval"), [int(f) for f in frames], _settings(settings),
                                 _weights(weights), -1 if fastest is None else int(fastest))
    return InbetweenResult._from_core(r)


def count_inbetweens(interval: ArrayLike, max_count: Optional[int] = None, settings: Optional[InbetweenSettings] = None, *,
                     weights: Optional[ArrayLike] = None, fastest: Optional[int] = None) -> Tuple[int, float, bool, bool]:
    """The count :func:`choose_inbetweens` would choose, without placing it:
    ``(count, dtw_error, cap_hit, still)``."""
    c, e, cap, still = _core.count_inbetweens(_positions(interval, "interval"),
                                              -1 if max_count is None else int(max_count), _settings(settings),
                                              _weights(weights), -1 if fastest is None else int(fastest))
    return int(c), float(e), bool(cap), bool(still)


def choose_inbetweens(interval: ArrayLike, max_count: Optional[int] = None, settings: Optional[InbetweenSettings] = None, *,
                      weights: Optional[ArrayLike] = None, fastest: Optional[int] = None) -> InbetweenResult:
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
    "RELAXATIONS",
    "joint_entropy",
    "joint_weighting",
    "joint_weights",
    "interval_speed",
    "fastest_frame",
    "segment_distances",
    "rebuild_trajectories",
    "rebuild_error",
    "spacing_conditions",
    "adjacent_ratio",
    "partition_tsume",
    "partition_even",
    "measure_inbetweens",
    "count_inbetweens",
    "choose_inbetweens",
]
