"""Quality measures of a schedule that need no viewer (issue 7; spec §4).

Every measure works on any schedule — MoNACA's or a baseline's (``method="ds"``,
``"morishima"``, ``"roberts"``), or one edited by hand — against the source it was made
from, so the methods can be compared in one table. :func:`quality` takes a
:class:`monaca.ConversionResult`; the functions below it take plain arrays and are what it
calls.

Definitions (each a decision; the names are the fields of :class:`Quality`):

**Drawn frames of an interval.** For key interval i, ``[a, b]``: the two keys and the
source frames of every drawing the schedule shows for it (keys, in-betweens and obake),
sorted and unique. Local frame numbers are ``frame - a``.

**Reconstruction error against the source, DTW** (``dtw_step``, ``dtw_curve`` and their
per-interval tuples), in units of the character height H. The source is the interval's 2D
joint trajectories at the working rate, ``result.interval_projection(i)`` (every joint, seen
through the interval's cut camera, its end key included, already divided by H), ``N + 1``
frames of ``J`` joints.

* *stepped* (``dtw_step``): what a viewer of the stepped animation sees — the sequence of
  the interval's drawn poses, in order, each once (a hold repeats a pose; DTW's warping
  absorbs any hold length, so the measure is independent of the hold placement and the
  koma). ``e_i = DTW(source, drawn) / sqrt((N + 1) J)`` with :func:`monaca.dtw_distance`
  (square root of the least sum of squared frame distances), i.e. an RMS joint distance.
* *rebuilt* (``dtw_curve``): the curves of the interval's curve type (natural cubic,
  Catmull–Rom or linear, as the schedule records) through the drawn frames, sampled at every
  source frame — the measure MoNACA's automatic count stops on
  (:func:`monaca.partition.rebuild_error`, same normalization).
* *total*: the RMS over all intervals' frames, ``sqrt(Σ_i e_i² (N_i + 1) J / Σ_i (N_i + 1) J)``
  (one long DTW over the clip would cost O(F²) and let intervals borrow from each other).

Both are 0 when every source frame is drawn.

**Roberts chord error** (``roberts_error``): the objective Roberts et al.'s selection
minimizes (:func:`monaca.baselines.roberts_selection_error`, their released code's
``"max"`` error), evaluated on the schedule's drawn frames over the usable clip
(``first_frame .. F - 1``): a point per frame = (frame number at the working rate, then the
world xyz of every joint in the file's units), and the error is the largest distance of any
frame's point from the line through the points of the two drawn frames around it. Reported
divided by H. It is 0 when every frame is drawn (or the motion is linear in time between
drawings); the Roberts baseline is optimal for it per interval by construction.

**Spacing conditions C1/C2 rate** (``c1_rate``, ``c2_rate``, ``spacing_rate``): over the
intervals with at least one in-between that are not fast (the schedule's own fast
intervals, or those passed as ``fast_intervals``), the share whose D per segment satisfies
C1 (the segment containing the fastest step k_h has the largest D), C2 (D does not increase from
that segment toward either key), and both. D is MoNACA's curve-length distance (Algorithm 1,
:func:`monaca.partition.segment_distances`: the interval's curve type, the pipeline's joint
weights W_j) of the keys and in-betweens — obake are left out: they are the omission's
ghosts inside the maximum segment, not spacing. k_h is the pipeline's fastest frame of the
interval (the same for every method). Fast intervals are left out (C1/C2 None there): their
in-betweens decelerate into the omitted span and out of it by design (spec §3.5 (c), the
tame and tsume around a jump), so D grows from the omission toward a key on purpose, and a
rate counting them would measure the fast-motion technique as a failure of the spacing. A
baseline's schedule has no fast intervals: pass the MoNACA conversion's flags to rate it on
the same intervals. NaN when no interval is counted.

**Screen jumps** (``jump_rate``, ``jumps``): over the same intervals as the C1/C2 rate but
those with at least two in-betweens, the share whose drawings (keys and in-betweens) make a
jump: two consecutive screen displacements differ by more than 5×, where a displacement is
the mean 2D distance (``interval_projection``, units of H) the ten main joints of Figure 2
(:data:`monaca.plots.MAIN_ROLES`) move from one drawing to the next — what a viewer sees as
a hold followed by a pop (issue 15). It uses none of MoNACA's D (no curves, no per-joint
normalization, no weights), so it rates every method alike. ``jumps`` holds each interval's
largest ratio (``None`` where not rated).

**Fast spans and the share of drawings in them** (``fast_share``, ``fast_time_share``): a
source frame is fast when its 3D speed (``analysis.speed``, units per second) is at least
``fast.threshold`` × the clip's peak speed and at least ``fast.min_speed`` × H per second —
the rule by which the pipeline calls an interval fast, applied per frame, with the
schedule's own settings. ``fast_share`` = drawings (every role) whose source frame is fast /
all drawings; ``fast_time_share`` = fast frames / usable frames, what a method that draws
evenly in time would spend there. Anime-like timing spends less than ``fast_time_share``
(omission); a method that maximizes pose distance spends more.

**Counts** (``drawings``, ``inbetweens``, ``obake``, ``keys``): drawings in the schedule and
how many of each role.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

from ._typing import ArrayLike, BoolArray
from .baselines import roberts_selection_error
from .pipeline import interval_projection
from .curves import dtw_distance
from .partition import (
    fastest_frame,
    joint_weighting,
    joint_weights,
    rebuild_error,
    segment_distances,
    spacing_conditions,
)

if TYPE_CHECKING:
    from .pipeline import ConversionResult
    from .schedule import Schedule


@dataclass(frozen=True)
class Quality:
    """The quality measures of one schedule (see the module docstring for each definition).

    Attributes:
        method: the schedule's method.
        drawings, keys, inbetweens, obake: number of drawings, and of each role.
        dtw_step, dtw_curve: total reconstruction error (RMS DTW, units of H) of the drawn
            poses (stepped) and of the curves rebuilt through them.
        dtw_step_per_interval, dtw_curve_per_interval: the same per key interval.
        roberts_error: Roberts' chord error of the drawn frames, divided by H.
        c1_rate, c2_rate, spacing_rate: share of the intervals with in-betweens (fast ones
            left out) whose D satisfies C1, C2, and both (NaN when there is none).
        c1, c2: per interval (``None`` for an interval without in-betweens or left out as
            fast).
        jump_rate: share of the intervals with at least two in-betweens (fast ones left out)
            whose consecutive screen displacements differ by more than 5× somewhere;
            ``jumps``: each one's largest ratio (``None`` where not rated).
        spaced_intervals: the intervals with at least one in-between, fast ones left out (the
            rates' base).
        fast_share: share of the drawings whose source frame is in a fast span.
        fast_time_share: share of the usable source frames that are fast.
    """

    method: str
    drawings: int
    keys: int
    inbetweens: int
    obake: int
    dtw_step: float
    dtw_curve: float
    dtw_step_per_interval: Tuple[float, ...]
    dtw_curve_per_interval: Tuple[float, ...]
    roberts_error: float
    c1_rate: float
    c2_rate: float
    spacing_rate: float
    c1: Tuple[Optional[bool], ...]
    c2: Tuple[Optional[bool], ...]
    jump_rate: float
    jumps: Tuple[Optional[float], ...]
    spaced_intervals: int
    fast_share: float
    fast_time_share: float

    def as_row(self) -> Dict[str, Any]:
        """The scalar measures, for a table."""
        return {
            "drawings": self.drawings,
            "inbetweens": self.inbetweens,
            "obake": self.obake,
            "dtw_step": self.dtw_step,
            "dtw_curve": self.dtw_curve,
            "roberts_error": self.roberts_error,
            "c1_rate": self.c1_rate,
            "c2_rate": self.c2_rate,
            "spacing_rate": self.spacing_rate,
            "jump_rate": self.jump_rate,
            "fast_share": self.fast_share,
            "fast_time_share": self.fast_time_share,
        }


# --- the measures on plain arrays -----------------------------------------------------------


def _local(frames: Sequence[int], first: int, last: int) -> List[int]:
    """Sorted unique local frames of [first, last], both ends included."""
    s = {int(f) - first for f in frames if first <= int(f) <= last}
    s.update((0, last - first))
    return sorted(s)


def stepped_error(interval: ArrayLike, frames: Sequence[int]) -> float:
    """RMS DTW (units of ``interval``'s) between an interval's ``(N + 1, J, 2)`` source
    trajectories and the sequence of its drawn poses ``interval[frames]`` (local frames, both
    keys included, increasing): ``DTW / sqrt((N + 1) J)``."""
    iv = np.asarray(interval, dtype=np.float64)
    L = _local(frames, 0, len(iv) - 1)
    return dtw_distance(iv, iv[L]) / math.sqrt(iv.shape[0] * iv.shape[1])


def rebuilt_error(interval: ArrayLike, frames: Sequence[int], curve: str = "natural_cubic") -> float:
    """RMS DTW between the source trajectories and the ``curve`` through the drawn frames
    sampled at every frame (:func:`monaca.partition.rebuild_error`)."""
    iv = np.asarray(interval, dtype=np.float64)
    return rebuild_error(iv, _local(frames, 0, len(iv) - 1), curve)


def total_error(errors: Sequence[float], lengths: Sequence[int]) -> float:
    """RMS of per-interval RMS errors weighted by their frame counts (``N + 1`` each)."""
    e = np.asarray(errors, dtype=np.float64)
    n = np.asarray(lengths, dtype=np.float64)
    if e.size == 0 or n.sum() <= 0:
        return 0.0
    return float(math.sqrt(float((e * e * n).sum() / n.sum())))


def interval_spacing(interval: ArrayLike, frames: Sequence[int], fastest: int, curve: str = "natural_cubic",
                     weights: Optional[ArrayLike] = None) -> Tuple[bool, bool]:
    """(C1, C2) of the D per segment of ``frames`` (local, keys included) with the fastest
    step ``fastest`` (k_h in [1, N]: the step k_h − 1 → k_h lies in the segment with
    ``L[s] < k_h <= L[s + 1]``)."""
    iv = np.asarray(interval, dtype=np.float64)
    L = _local(frames, 0, len(iv) - 1)
    D = segment_distances(iv, L, curve, weights)
    seg = int(np.searchsorted(np.asarray(L), int(fastest), side="left")) - 1
    seg = min(max(seg, 0), len(L) - 2)
    return spacing_conditions(D, seg)


#: Consecutive screen displacements differing by more than this make a jump.
JUMP_RATIO = 5.0


def screen_jump(interval: ArrayLike, frames: Sequence[int], joints: Sequence[int]) -> float:
    """The largest ratio of two consecutive screen displacements of the drawn ``frames``
    (local, keys included) of an ``(N + 1, J, 2)`` interval: each displacement is the mean
    distance the ``joints`` move from one drawing to the next. 1 for fewer than three
    drawings; two still steps count as equal, a still step beside a moving one as +inf."""
    iv = np.asarray(interval, dtype=np.float64)
    L = _local(frames, 0, len(iv) - 1)
    pts = iv[L][:, list(joints)]
    s = np.linalg.norm(np.diff(pts, axis=0), axis=2).mean(axis=1)
    worst = 1.0
    for a, b in zip(s[:-1], s[1:]):
        lo, hi = min(a, b), max(a, b)
        if hi <= 1e-12:
            continue
        worst = max(worst, hi / lo if lo > 0 else math.inf)
    return float(worst)


def fast_frames(speed: ArrayLike, height: float, threshold: float, min_speed: float, first: int = 0) -> BoolArray:
    """Boolean per frame: ``speed >= threshold * peak`` and ``speed >= min_speed * height``,
    the peak taken over frames ``first..``; frames before ``first`` are never fast."""
    s = np.asarray(speed, dtype=np.float64)
    out = np.zeros(s.shape, dtype=bool)
    if s.size <= first:
        return out
    peak = float(s[first:].max())
    if not (peak > 0.0) or not (height > 0.0):
        return out
    out[first:] = (s[first:] >= threshold * peak) & (s[first:] / height >= min_speed)
    return out


def _rate(flags: Sequence[Optional[bool]]) -> float:
    vals = [bool(f) for f in flags if f is not None]
    return float(np.mean(vals)) if vals else float("nan")


# --- a whole schedule -------------------------------------------------------------------


def quality(result: ConversionResult, schedule: Optional[Schedule] = None, *, fast_threshold: Optional[float] = None,
            fast_min_speed: Optional[float] = None,
            fast_intervals: Optional[Sequence[bool]] = None) -> Quality:
    """All measures of a conversion's schedule (or of another ``schedule`` of the same source,
    e.g. one edited by hand, measured against ``result``'s analysis).

    Args:
        result: a :class:`monaca.ConversionResult` (its ``analysis``, ``working`` motion
            and, unless ``schedule`` is given, its ``schedule``).
        schedule: a :class:`monaca.Schedule` over the same source and key poses.
        fast_threshold, fast_min_speed: the fast-span rule; default: the schedule's own
            ``fast.threshold`` and ``fast.min_speed`` settings.
        fast_intervals: one flag per key interval, the intervals the spacing rates leave
            out; default: the schedule's own fast intervals (none for the baselines, which
            do not treat fast motion). Pass the MoNACA conversion's flags to rate every
            method on the same intervals.
    """
    sch = schedule if schedule is not None else result.schedule
    an = result.analysis
    H = float(an.height)
    projected = np.asarray(an.projected, dtype=np.float64)
    first = int(sch.source.first_frame)
    keys = [int(k) for k in sch.keyposes]
    ivs = sch.intervals
    K = len(ivs)

    per_interval: List[List[int]] = [[iv.start, iv.end] for iv in ivs]
    for d in sch.drawings:
        per_interval[d.interval].append(d.source_frame)
    spacing_frames = [[iv.start, iv.end, *iv.inbetweens] for iv in ivs]

    # Joint weights and k_h as the pipeline used them.
    if len(an.weights) == K:
        weights = list(an.weights)
    else:  # a schedule other than the conversion's own
        ent, mean = joint_weighting(projected[first:], [k - first for k in keys])
        weights = [joint_weights(interval_projection(an, i, iv.start, iv.end), ent, mean) for i, iv in enumerate(ivs)]
    ib = an.inbetweens
    left_out = [bool(iv.fast) for iv in ivs] if fast_intervals is None else [bool(f) for f in fast_intervals]
    if len(left_out) != K:
        raise ValueError(f"fast_intervals: {len(left_out)} flags for {K} key intervals")

    step, curve_err, lengths = [], [], []
    c1s: List[Optional[bool]] = []
    c2s: List[Optional[bool]] = []
    jumps: List[Optional[float]] = []
    J = projected.shape[1]
    roles = an.roles.as_dict()
    from .plots import MAIN_ROLES

    main = sorted({int(roles[r]) for r in MAIN_ROLES if r in roles}) or list(range(J))
    for i, iv in enumerate(ivs):
        src = interval_projection(an, i, iv.start, iv.end)
        local = _local(per_interval[i], iv.start, iv.end)
        step.append(stepped_error(src, local))
        curve_err.append(rebuild_error(src, local, iv.curve))
        lengths.append(src.shape[0] * J)
        if iv.inbetweens and not left_out[i]:
            kh = int(ib[i].fastest_frame) if i < len(ib) else fastest_frame(src)
            w = np.asarray(weights[i], dtype=np.float64)
            c1, c2 = interval_spacing(src, _local(spacing_frames[i], iv.start, iv.end), kh, iv.curve,
                                      w if w.size == J else None)
            c1s.append(c1)
            c2s.append(c2)
        else:
            c1s.append(None)
            c2s.append(None)
        rated = len(iv.inbetweens) >= 2 and not left_out[i]
        jumps.append(screen_jump(src, _local(spacing_frames[i], iv.start, iv.end), main) if rated else None)

    drawn = sorted({int(d.source_frame) for d in sch.drawings} | {keys[0], keys[-1]})
    world = np.asarray(result.working.world_positions(), dtype=np.float64)
    roberts = roberts_selection_error(world, drawn) / H if len(drawn) >= 2 else 0.0

    fs = sch.settings.get("fast", {}) if isinstance(sch.settings, dict) else {}
    thr = float(fast_threshold if fast_threshold is not None else fs.get("threshold", 0.75))
    vmin = float(fast_min_speed if fast_min_speed is not None else fs.get("min_speed", 1.5))
    fast = fast_frames(an.speed, H, thr, vmin, first)
    usable = max(1, len(fast) - first)
    n_draw = len(sch.drawings)
    in_fast = sum(1 for d in sch.drawings if 0 <= d.source_frame < len(fast) and fast[d.source_frame])

    drawing_roles = [d.role for d in sch.drawings]
    both = [None if a is None else (a and b) for a, b in zip(c1s, c2s)]
    return Quality(
        method=str(sch.method),
        drawings=n_draw,
        keys=drawing_roles.count("key"),
        inbetweens=drawing_roles.count("inbetween"),
        obake=drawing_roles.count("obake"),
        dtw_step=total_error(step, lengths),
        dtw_curve=total_error(curve_err, lengths),
        dtw_step_per_interval=tuple(float(e) for e in step),
        dtw_curve_per_interval=tuple(float(e) for e in curve_err),
        roberts_error=float(roberts),
        c1_rate=_rate(c1s),
        c2_rate=_rate(c2s),
        spacing_rate=_rate(both),
        c1=tuple(c1s),
        c2=tuple(c2s),
        jump_rate=_rate([None if j is None else j > JUMP_RATIO for j in jumps]),
        jumps=tuple(jumps),
        spaced_intervals=sum(1 for c in c1s if c is not None),
        fast_share=in_fast / n_draw if n_draw else 0.0,
        fast_time_share=float(fast[first:].sum()) / usable,
    )


__all__ = [
    "Quality",
    "quality",
    "stepped_error",
    "rebuilt_error",
    "total_error",
    "interval_spacing",
    "screen_jump",
    "JUMP_RATIO",
    "fast_frames",
]
