"""Pose editing of the drawings: minute torso rotation omission and IK pinning (spec §3.6;
paper §5.4 and §6).

The paper, §5.4: when an animator draws many in-betweens between two key poses, not all are
re-drawn in 3D ("dessin-wari"); flat in-betweens ("tap-wari", "sen-wari") give anime its
planar look. MoNACA therefore removes minute rotations of the torso between in-betweens,
minute meaning below φ = 15°. If every step between neighbouring drawings (keys included)
and the change between the two keys are below φ, the interval has no torso rotation and all
of it is removed. Otherwise a dynamic programme keeps the fewest drawings at which the torso
turns, each turn at least φ, preferring the combination whose smallest turn is largest; the
other drawings copy the torso angle of the drawing before or after, whichever is closer to
their own. Only minute rotation is removed: no in-between may end up further than a bound
(``max_deviation_deg``, φ by default) from its own twist. Turning the torso moves the root bone and so the hands and feet; IK puts them
back where they were. §6: feet in contact are held by IK at the mean foot position of the
contact.

Decisions (full text in ``cpp/include/monaca/pose_edit.hpp``):

- Torso twist = heading about +Y of (L − R) × up, where L − R is the sum of the unit
  shoulder line (upper-arm joints) and unit hip line (thighs). Differences are wrapped to
  (−180°, 180°], so a full turn counts as none.
- Minute interval: the in-betweens copy the start or the end key (one switch, at the place
  nearest the original twists).
- The programme: best[c][i] = max over admissible p < i of min(best[c−1][p], |t_i − t_p|),
  tried for c = 1, 2, … edges until best[c][end] ≥ φ; O(n³) worst case for n drawings. A
  gap (p, i) is admissible when its drawings can copy t_p then t_i (one switch) each within
  the deviation bound B of its own twist. Why the bound: read literally, "fewest changes"
  turns a steady 90° turn into one 90° jump (every in-between copies a key) and turns the
  in-betweens of a spin by up to ±81°, out of the IK's reach; the paper removes only minute
  rotation, so each drawing stays within B (= φ) of its own twist — a steady turn becomes a
  staircase. When no plan has every change ≥ φ and every deviation ≤ B, the bound-free plan
  (the behaviour before the bound) is used and the interval reported as forced;
  ``max_deviation_deg=180`` reproduces that plan everywhere.
- Application: a yaw of the hips about the vertical through them (lean and bend kept), then
  two-bone IK on both arms and legs back to the original wrist/ankle positions (or the
  contact mean), with the original elbow/knee pushed out along its bend as the pole; the
  wrists and ankles keep their original world rotation.

All computation is in the C++ core (``cpp/src/pose_edit.cpp``, ``ik.cpp``); this module
converts arguments and results. :data:`PoseEditSettings` is the core's class.
"""

from __future__ import annotations

import dataclasses
import os
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union, cast

import numpy as np

from ._typing import ArrayLike, BoolArray, FloatArray, with_overrides
from . import _core
from ._core import Motion
from .errors import SettingsError

if TYPE_CHECKING:
    from .analysis import FootContacts


#: Limb order of the per-limb arrays of :class:`PoseEditResult`.
LIMBS: Tuple[str, ...] = tuple(_core.limb_names())


#: Settings of pose editing (``pose_edit.*``), each switchable per interval with
#: :class:`PoseEditOverride`: a class of the core whose fields are the settings table's
#: rows, as ``monaca.KeyposeSettings``.
PoseEditSettings = _core.PoseEditSettings


@dataclass
class PoseEditOverride:
    """Settings of one interval that replace the global ones; ``None`` keeps the global."""

    interval: int
    twist_threshold_deg: Optional[float] = None
    max_deviation_deg: Optional[float] = None
    twist_omission: Optional[bool] = None
    hand_pinning: Optional[bool] = None
    foot_pinning: Optional[bool] = None


@dataclass(frozen=True)
class Drawing:
    """One drawing in output order: the source frame it shows, its key interval (a key: the
    interval it starts) and whether it is a key pose."""

    source_frame: int
    interval: int
    key: bool = False


@dataclass(frozen=True)
class TwistPlan:
    """The twist of each drawing of one interval after omission.

    ``kind`` is ``"minute"`` (all in-between twist removed), ``"changes"`` (the programme
    found changes each ≥ φ with every in-between within the deviation bound), ``"forced"``
    (no such plan: the bound-free plan, best effort) or ``"off"`` (omission switched off for
    the interval);
    ``changing`` are the indices (within the interval) keeping their own twist;
    ``below_threshold`` says a non-zero change below φ remains; ``deviation_bound`` is the
    bound B used, ``largest_deviation`` the largest |new − own twist| and
    ``above_deviation_bound`` says it exceeds B."""

    kind: str
    twist: FloatArray
    changing: List[int]
    smallest_change: float
    changes: int
    below_threshold: bool
    deviation_bound: float
    largest_deviation: float
    above_deviation_bound: bool


@dataclass(frozen=True)
class IntervalEdit:
    """One key interval: drawings ``first_drawing..last_drawing`` (both keys), the effective
    settings, the plan, and whether the drawings force the plan to break a guarantee
    (``forced``: a change below φ, or an in-between beyond the deviation bound)."""

    interval: int
    first_drawing: int
    last_drawing: int
    settings: PoseEditSettings
    plan: TwistPlan
    forced: bool


@dataclass(frozen=True)
class PoseEditResult:
    """Result of :func:`edit_drawings`.

    ``motion`` has one frame per drawing. Per drawing (N): ``twist_original``, ``twist``
    (planned) and ``yaw_correction`` in degrees. Per drawing and limb (N, 4), limbs in
    :data:`LIMBS` order: ``pinned`` (IK ran), ``contact`` (pinned to a contact mean),
    ``reached``, ``pole_fallback``, ``target`` (N, 4, 3) and ``error`` (|end − target| in
    the edited pose, units). ``forced_intervals`` index ``intervals``; ``unreachable``
    counts IK solves whose target was out of reach.
    """

    motion: _core.Motion
    twist_original: FloatArray
    twist: FloatArray
    yaw_correction: FloatArray
    pinned: BoolArray
    contact: BoolArray
    reached: BoolArray
    pole_fallback: BoolArray
    target: FloatArray
    error: FloatArray
    intervals: List[IntervalEdit]
    forced_intervals: List[int]
    unreachable: int


@dataclass(frozen=True)
class TwoBoneIkResult:
    """Result of :func:`two_bone_ik`: new ``mid`` and ``end`` positions; world delta
    rotations ``upper_delta`` (about the root) and ``lower_delta`` (about the new mid, after
    the upper one) as (x, y, z, w) quaternions; ``reached``; ``pole_fallback``;
    ``reach_error`` = |end − target|."""

    mid: FloatArray
    end: FloatArray
    upper_delta: FloatArray
    lower_delta: FloatArray
    reached: bool
    pole_fallback: bool
    reach_error: float


def _plan(d: Dict[str, Any]) -> TwistPlan:
    return TwistPlan(kind=d["kind"], twist=d["twist"], changing=list(d["changing"]),
                     smallest_change=float(d["smallest_change"]), changes=int(d["changes"]),
                     below_threshold=bool(d["below_threshold"]),
                     deviation_bound=float(d["deviation_bound"]),
                     largest_deviation=float(d["largest_deviation"]),
                     above_deviation_bound=bool(d["above_deviation_bound"]))


def torso_twist(motion_or_positions: Union[Motion, ArrayLike], roles: Optional[_core.RoleMap] = None) -> FloatArray:
    """Torso twist per frame in degrees, unwrapped along the frames, ``(F,)``.

    The heading about +Y of the horizontal normal of the shoulder and hip lines (see the
    module docstring); 0 facing +Z, 90 facing +X. From a Motion (roles detected when
    omitted) or world positions ``(F, J, 3)`` with ``roles``.
    """
    if isinstance(motion_or_positions, _core.Motion):
        motion = motion_or_positions
        if roles is None:
            roles = _core.detect_roles(motion.skeleton, {})
        positions = motion.world_positions()
    else:
        if roles is None:
            raise TypeError("roles is required when positions are given as an array")
        positions = np.ascontiguousarray(motion_or_positions, dtype=np.float64)
    return _core.torso_twist(positions, roles)


def plan_interval_twist(twist_deg: Sequence[float], threshold_deg: float = 15.0,
                        max_deviation_deg: float = 0.0) -> TwistPlan:
    """The minute-rotation rule and dynamic programme of paper §5.4 on one interval:
    ``twist_deg`` = twist of the start key, the in-betweens, the end key, in order;
    ``max_deviation_deg`` = the deviation bound B (0: B = φ; 180: no bound)."""
    return _plan(_core.plan_interval_twist([float(t) for t in twist_deg], float(threshold_deg),
                                           float(max_deviation_deg)))


def two_bone_ik(root: ArrayLike, mid: ArrayLike, end: ArrayLike, target: ArrayLike, pole: ArrayLike) -> TwoBoneIkResult:
    """Analytic two-bone IK on world positions (3-vectors): bone lengths kept exactly, the
    mid joint in the root–target–pole plane on the pole's side; an unreachable target
    straightens (or folds) the chain toward it with ``reached = False``."""
    def vec(v: ArrayLike) -> FloatArray:
        return np.ascontiguousarray(v, dtype=np.float64).reshape(3)

    d = _core.two_bone_ik(vec(root), vec(mid), vec(end), vec(target), vec(pole))
    return TwoBoneIkResult(mid=d["mid"], end=d["end"], upper_delta=d["upper_delta"],
                           lower_delta=d["lower_delta"], reached=bool(d["reached"]),
                           pole_fallback=bool(d["pole_fallback"]),
                           reach_error=float(d["reach_error"]))


#: A drawing to edit: a schedule Drawing, its dict, or (source_frame, interval, key).
DrawingLike = Union[Drawing, Mapping[str, Any], Tuple[int, int, bool]]


def _drawing_tuple(d: DrawingLike) -> Tuple[int, int, bool]:
    if isinstance(d, Drawing):
        return (int(d.source_frame), int(d.interval), bool(d.key))
    if isinstance(d, dict):
        return (int(d["source_frame"]), int(d["interval"]), bool(d.get("key", False)
                                                                   or d.get("role") == "key"))
    source_frame, interval, key = d
    return (int(source_frame), int(interval), bool(key))


def _spans(foot: Union[FootContacts, Sequence[Sequence[int]]], k: int) -> List[Tuple[int, int]]:
    # monaca.analysis.FootContacts or a plain list
    spans = cast("Sequence[Sequence[int]]", getattr(foot, "spans", foot))
    out = []
    for i, span in enumerate(spans):
        try:
            a, b = span
            out.append((int(a), int(b)))
        except (TypeError, ValueError):
            raise SettingsError(f"foot_contacts[{k}][{i}]: expected a (first, last) pair of "
                                f"frame numbers, got {span!r}", f"foot_contacts[{k}][{i}]") from None
    return out


def edit_drawings(
    motion: _core.Motion,
    drawings: Iterable[DrawingLike],
    *,
    roles: Optional[_core.RoleMap] = None,
    foot_contacts: Optional[Sequence[Any]] = None,
    settings: Optional[PoseEditSettings] = None,
    per_interval: Iterable[PoseEditOverride] = (),
    fps: float = 1.0,
    **overrides: Any,
) -> PoseEditResult:
    """Edits the drawings of a schedule (spec §3.6): minute torso twist omission per
    interval, then IK pinning of wrists and ankles.

    Args:
        motion: the source motion (working rate).
        drawings: in output order; each a :class:`Drawing`, a ``(source_frame, interval,
            key)`` tuple or a schedule-file drawing dict (``role == "key"`` marks keys). The
            first and last must be keys; a key starts an interval that runs to the next key.
        roles: the role map (detected when omitted).
        foot_contacts: ``(left, right)`` contact spans in source frames, each a list of
            inclusive ``(first, last)`` pairs or a :class:`monaca.analysis.FootContacts`.
            Default: none.
        settings: a :class:`PoseEditSettings`, or keyword overrides of its fields.
        per_interval: :class:`PoseEditOverride` per interval.
        fps: frame rate of the returned motion (one frame per drawing).

    Raises:
        SettingsError: a setting or override out of range or unknown (``pose_edit.*``).
        InputError: drawings not as described, a frame or span outside the motion.
        RoleError: roles missing or limbs that are not chains.
    """
    s = with_overrides(settings, PoseEditSettings, overrides)
    if roles is None:
        roles = _core.detect_roles(motion.skeleton, {})
    contacts = [[], []] if foot_contacts is None else [_spans(f, k) for k, f in enumerate(foot_contacts)]
    if len(contacts) != 2:
        raise SettingsError("foot_contacts: expected (left, right)", "foot_contacts")
    per = [dataclasses.asdict(o) for o in per_interval]
    d = _core.edit_drawings(motion, roles, [_drawing_tuple(x) for x in drawings], contacts,
                            s, per, float(fps))
    intervals = [
        IntervalEdit(interval=int(i["interval"]), first_drawing=int(i["first_drawing"]),
                     last_drawing=int(i["last_drawing"]),
                     settings=i["settings"], plan=_plan(i["plan"]),
                     forced=bool(i["forced"]))
        for i in d["intervals"]
    ]
    return PoseEditResult(
        motion=d["motion"], twist_original=d["twist_original"], twist=d["twist"],
        yaw_correction=d["yaw_correction"], pinned=d["pinned"], contact=d["contact"],
        reached=d["reached"], pole_fallback=d["pole_fallback"], target=d["target"],
        error=d["error"], intervals=intervals, forced_intervals=list(d["forced_intervals"]),
        unreachable=int(d["unreachable"]))


_VIEWS = {"front": (0, 1), "side": (2, 1), "top": (0, 2)}


def plot_before_after(
    original: ArrayLike,
    edited: ArrayLike,
    parents: Sequence[int],
    path: Union[str, "os.PathLike[str]"],
    *,
    view: str = "front",
    title: str = "",
    labels: Optional[Sequence[str]] = None,
    spacing: Optional[float] = None,
) -> None:
    """Draws drawings side by side, original (grey) and edited (colour) overlaid, and writes
    a PNG — to see what the pose edit did to one interval.

    Args:
        original, edited: world positions ``(N, J, 3)`` of the N drawings (e.g.
            ``motion.world_positions()[frames]`` and ``result.motion.world_positions()``).
        parents: the skeleton's parent indices (bones are drawn joint → parent).
        path: the PNG file.
        view: orthographic camera: ``"front"`` (XY plane), ``"side"`` (ZY) or ``"top"`` (XZ).
        title: figure title.
        labels: one caption per drawing (e.g. ``"key 120"``, ``"Δ −8.2°"``).
        spacing: horizontal offset between drawings in units; default 0.8 × the widest
            drawing.
    """
    if view not in _VIEWS:
        raise SettingsError(f"view: expected one of {', '.join(_VIEWS)}, got {view!r}", "view")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    a = np.asarray(original, dtype=np.float64)
    b = np.asarray(edited, dtype=np.float64)
    if a.shape != b.shape or a.ndim != 3 or a.shape[2] != 3:
        raise SettingsError("original/edited: expected two arrays of the same shape (N, J, 3)",
                            "original")
    h, v = _VIEWS[view]
    n = a.shape[0]
    # Centre each drawing on its original root so that the drawings sit side by side.
    centre = a[:, :1, :].copy()
    centre[..., v] = 0.0
    width = float(np.ptp(np.concatenate([a[..., h], b[..., h]], axis=1), axis=1).max())
    step = spacing if spacing is not None else max(width, 1e-9) * 1.1
    fig, ax = plt.subplots(figsize=(max(4.0, 1.6 * n), 4.5), dpi=100)
    for i in range(n):
        for pos, colour, lw in ((a[i] - centre[i], "0.6", 3.0), (b[i] - centre[i], "tab:red", 1.4)):
            x = pos[:, h] + i * step
            y = pos[:, v]
            for j, p in enumerate(parents):
                if p >= 0:
                    ax.plot([x[j], x[p]], [y[j], y[p]], color=colour, lw=lw, solid_capstyle="round")
        if labels is not None:
            ax.text(i * step, float(min(a[i, :, v].min(), b[i, :, v].min())), labels[i],
                    ha="center", va="top", fontsize=8)
    ax.plot([], [], color="0.6", lw=3.0, label="original")
    ax.plot([], [], color="tab:red", lw=1.4, label="edited")
    ax.legend(loc="upper right", fontsize=8)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title(title or f"pose edit, {view} view", fontsize=10)
    fig.tight_layout()
    tmp = os.fspath(path) + ".tmp.png"
    fig.savefig(tmp)
    plt.close(fig)
    os.replace(tmp, os.fspath(path))  # never a half-written file (spec §5)


__all__ = [
    "LIMBS",
    "PoseEditSettings",
    "PoseEditOverride",
    "Drawing",
    "TwistPlan",
    "IntervalEdit",
    "PoseEditResult",
    "TwoBoneIkResult",
    "torso_twist",
    "plan_interval_twist",
    "two_bone_ik",
    "edit_drawings",
    "plot_before_after",
]
