"""Speed distribution, key poses and foot contacts (spec §3.1; paper §4.1, §6 (B)(C)).

The speed of a motion is a weighted mean joint speed S(k) in units per second: per frame,
each joint's displacement is weighted by a sigmoid of its standardized value over the
joints of that frame, so a frame where one limb moves still registers. Key poses
("genga") are the first and last frames and the strongest local minima of the low-passed
S, where a minimum's strength is the depth (prominence) of its valley within a time window.
Foot contacts are spans where an ankle is slow and near its lowest height.

All computation is in the C++ core (``cpp/src/speed.cpp``, ``keyposes.cpp``,
``contacts.cpp``); this module converts arguments and results. The settings classes are
the core's, their fields the settings table's rows, so the two cannot drift apart.

Selection is stable by construction: candidates are ranked once and accepted greedily, so
asking for N + 1 key poses adds one to the N and moves none of them (``Candidates.rank``
gives the order: the selection for N is ``rank < N``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Dict, Iterable, List, Optional, Sequence, Tuple, Union

import numpy as np

from ._typing import ArrayLike, BoolArray, FloatArray, IntArray, with_overrides
from . import _core
from ._core import Motion

#: Settings of key pose selection (``keyposes.*``; times in seconds): a class of the core
#: whose fields are the settings table's rows (``monaca.setting_infos()``), each with its
#: help, range and default; keyword construction, ``validate()``, ``replace(**changes)``,
#: ``to_dict()``.
KeyposeSettings = _core.KeyposeSettings
#: Settings of foot contact detection (``contacts.*``; distances in character heights H,
#: times in seconds), as :data:`KeyposeSettings`.
ContactSettings = _core.ContactSettings


@dataclass(frozen=True)
class TposeCheck:
    """What the synthetic T-pose guard measured.

    Attributes:
        first_usable_frame: 1 when frame 0 is a synthetic T-pose (excluded), else 0.
        spike: S(1).
        reference: the 95th percentile of S over frames 2..F-1.
        rest_max: the maximum of S over frames 2..F-1.
        rest_p99: the 99th percentile of S over frames 2..F-1 (the guard's second test:
            the spike must exceed twice it).
        ratio: spike / reference (inf when the reference is 0).
    """

    first_usable_frame: int
    spike: float
    reference: float
    rest_max: float
    ratio: float
    rest_p99: float = 0.0

    @property
    def fired(self) -> bool:
        return self.first_usable_frame > 0

    def notice(self) -> str:
        """A one-line message for the user, empty when the guard did not fire."""
        if not self.fired:
            return ""
        return (
            f"frame 0 excluded: a synthetic T-pose (speed spike at frame 1 is "
            f"{self.ratio:.0f}x the clip's 95th percentile)"
        )


@dataclass(frozen=True)
class Candidates:
    """Key pose candidates (local minima of the filtered speed), in frame order; parallel
    arrays. ``rank`` is the greedy acceptance order (-1: never accepted, a stronger key is
    too close); the selection for N automatic keys is ``0 <= rank < N``."""

    frame: IntArray
    strength: FloatArray
    relative_strength: FloatArray
    rank: IntArray
    selected: BoolArray

    def __len__(self) -> int:
        return int(self.frame.size)


@dataclass(frozen=True)
class KeyposeResult:
    """Result of :func:`select_keyposes`.

    Attributes:
        keyposes: every key pose, strictly increasing (first usable frame, last frame,
            fixed and automatic keys).
        automatic: the automatic keys in acceptance order (strongest first).
        fixed: the fixed keys as used (sorted, unique).
        candidates: every candidate with its strength and rank.
        speed: S(k) per frame (frames before the first usable one hold its value).
        filtered_speed: the low-passed S, filtered over the usable frames only.
        speed_range: the robust range of the filtered speed (reference of relative
            strength): max - min of the low-passed S clipped at its 99th percentile.
        first_usable_frame: 1 when frame 0 was excluded as a synthetic T-pose.
        tpose: the guard's measurement.
        automatic_count: the number of automatic keys returned.
        window_frames, min_separation_frames: the window and separation in frames.
        settings: the settings used.
    """

    keyposes: IntArray
    automatic: IntArray
    fixed: IntArray
    candidates: Candidates
    speed: FloatArray
    filtered_speed: FloatArray
    speed_range: float
    first_usable_frame: int
    tpose: TposeCheck
    automatic_count: int
    window_frames: int
    min_separation_frames: int
    settings: KeyposeSettings


@dataclass(frozen=True)
class FootContacts:
    """Contacts of one foot: ``spans`` are inclusive ``(first, last)`` frame ranges,
    increasing and disjoint (a plain list, so it can be edited before IK pinning);
    ``ground_level`` is the foot's low height (Y, in units); ``speed`` its filtered speed
    per frame in H per second."""

    joint: int
    spans: List[Tuple[int, int]]
    ground_level: float
    speed: FloatArray

    def in_contact(self, num_frames: int) -> BoolArray:
        """Per-frame boolean flags, ``(num_frames,)``."""
        flags = np.zeros(num_frames, dtype=bool)
        for first, last in self.spans:
            flags[first : last + 1] = True
        return flags


def _positions_and_fps(motion_or_positions: Union[Motion, ArrayLike],
                       fps: Optional[float]) -> Tuple[FloatArray, float]:
    """Accepts a Motion (world positions and fps taken from it) or an (F, J, k) array."""
    if isinstance(motion_or_positions, _core.Motion):
        motion = motion_or_positions
        return motion.world_positions(), float(motion.fps if fps is None else fps)
    if fps is None:
        raise TypeError("fps is required when positions are given as an array")
    return np.ascontiguousarray(motion_or_positions, dtype=np.float64), float(fps)


def joint_displacements(positions: ArrayLike) -> FloatArray:
    """d_j(k) = |x_j(k) - x_j(k-1)|, d_j(0) := d_j(1): ``(F, J, 3|2)`` -> ``(F, J)``."""
    return _core.joint_displacements(np.ascontiguousarray(positions, dtype=np.float64))


def speed_distribution(motion_or_positions: Union[Motion, ArrayLike], fps: Optional[float] = None) -> FloatArray:
    """S(k) of spec §3.1 in units per second, ``(F,)``, from a Motion or from world
    ``(F, J, 3)`` (or projected ``(F, J, 2)``) positions sampled at ``fps``."""
    positions, fps = _positions_and_fps(motion_or_positions, fps)
    return _core.speed_distribution(positions, fps)


def gaussian_lowpass(signal: ArrayLike, sigma: float, fps: float, edge: str = "reflect") -> FloatArray:
    """Zero-phase Gaussian low-pass, σ in seconds, kernel truncated at 4σ; equals
    ``scipy.ndimage.gaussian_filter1d(signal, sigma * fps, mode=edge, truncate=4.0)``."""
    return _core.gaussian_lowpass(np.ascontiguousarray(signal, dtype=np.float64).reshape(-1),
                                  float(sigma), float(fps), edge)


def detect_tpose_frame(speed: ArrayLike, *, enabled: bool = True,
                       ratio: float = KeyposeSettings().tpose_ratio) -> TposeCheck:
    """The synthetic T-pose guard on a speed distribution S (see :class:`TposeCheck`)."""
    d = _core.detect_tpose_frame(np.ascontiguousarray(speed, dtype=np.float64).reshape(-1),
                                 bool(enabled), float(ratio))
    return TposeCheck(**d)


def _keypose_result(d: Dict[str, Any], settings: KeyposeSettings) -> KeyposeResult:
    c = d["candidates"]
    return KeyposeResult(
        keyposes=d["keyposes"],
        automatic=d["automatic"],
        fixed=d["fixed"],
        candidates=Candidates(
            frame=c["frame"],
            strength=c["strength"],
            relative_strength=c["relative_strength"],
            rank=c["rank"],
            selected=c["selected"].astype(bool),
        ),
        speed=d["speed"],
        filtered_speed=d["filtered_speed"],
        speed_range=float(d["speed_range"]),
        first_usable_frame=int(d["first_usable_frame"]),
        tpose=TposeCheck(**d["tpose"]),
        automatic_count=int(d["automatic_count"]),
        window_frames=int(d["window_frames"]),
        min_separation_frames=int(d["min_separation_frames"]),
        settings=settings,
    )


def select_keyposes(
    motion_or_positions: Union[Motion, ArrayLike],
    fps: Optional[float] = None,
    settings: Optional[KeyposeSettings] = None,
    *,
    fixed: Iterable[int] = (),
    **overrides: Any,
) -> KeyposeResult:
    """Key poses of a clip (spec §3.1) from a Motion or world positions ``(F, J, 3)``.

    ``settings`` (or keyword overrides of its fields, e.g. ``count=5``) control the
    selection; ``fixed`` are user key poses, always kept, near which candidates lose
    priority (their windows stop before a fixed key).

    Raises:
        SettingsError: a setting out of range, an unknown setting, a fixed key outside the
            usable frames.
        InputError: non-finite positions or a bad fps.
    """
    s = with_overrides(settings, KeyposeSettings, overrides)
    positions, fps = _positions_and_fps(motion_or_positions, fps)
    d = _core.select_keyposes(positions, fps, s, [int(f) for f in fixed])
    return _keypose_result(d, s)


def select_keyposes_from_speed(
    speed: ArrayLike,
    fps: float,
    settings: Optional[KeyposeSettings] = None,
    *,
    fixed: Iterable[int] = (),
    **overrides: Any,
) -> KeyposeResult:
    """As :func:`select_keyposes`, from a precomputed speed distribution ``(F,)``."""
    s = with_overrides(settings, KeyposeSettings, overrides)
    d = _core.select_keyposes_from_speed(
        np.ascontiguousarray(speed, dtype=np.float64).reshape(-1), float(fps),
        s, [int(f) for f in fixed])
    return _keypose_result(d, s)


def foot_contacts(
    motion_or_positions: Union[Motion, ArrayLike],
    fps: Optional[float] = None,
    feet: Optional[Sequence[int]] = None,
    *,
    height: Optional[float] = None,
    settings: Optional[ContactSettings] = None,
    first_usable_frame: int = 0,
    **overrides: Any,
) -> List[FootContacts]:
    """Foot contact spans per foot (spec §3.1, paper §6 (B)).

    Args:
        motion_or_positions: a Motion or world positions ``(F, J, 3)``, Y up.
        fps: the frame rate (taken from a Motion when omitted).
        feet: the foot (ankle) joint indices; for a Motion, default the detected
            ``left_ankle`` and ``right_ankle`` roles.
        height: the character height H; default :func:`monaca.character_height`.
        settings: a :class:`ContactSettings`, or keyword overrides of its fields.
        first_usable_frame: frames before it (a synthetic T-pose) are never in contact.

    Raises:
        SettingsError: a setting out of range, a foot index outside the skeleton.
        RoleError: ``feet`` omitted and the ankles cannot be detected.
        InputError: non-finite positions or a bad fps.
    """
    s = with_overrides(settings, ContactSettings, overrides)
    if feet is None:
        if not isinstance(motion_or_positions, _core.Motion):
            raise TypeError("feet is required when positions are given as an array")
        roles = _core.detect_roles(motion_or_positions.skeleton, {})
        feet = [roles["left_ankle"], roles["right_ankle"]]
    positions, fps = _positions_and_fps(motion_or_positions, fps)
    if height is None:
        height = float(_core.character_height(positions))
    out = _core.foot_contacts(positions, fps, float(height), [int(j) for j in feet],
                              s, int(first_usable_frame))
    return [FootContacts(joint=d["joint"], spans=[tuple(x) for x in d["spans"]],
                         ground_level=float(d["ground_level"]), speed=d["speed"])
            for d in out]


def contact_spans(in_contact: Sequence[bool], max_gap_frames: int,
                  min_frames: int) -> List[Tuple[int, int]]:
    """Per-frame contact flags -> inclusive spans: gaps of at most ``max_gap_frames`` are
    filled, then spans shorter than ``min_frames`` dropped (for hosts editing flags)."""
    return [(int(x[0]), int(x[1])) for x in _core.contact_spans([bool(b) for b in in_contact],
                                                  int(max_gap_frames), int(min_frames))]


__all__ = [
    "KeyposeSettings",
    "ContactSettings",
    "TposeCheck",
    "Candidates",
    "KeyposeResult",
    "FootContacts",
    "joint_displacements",
    "speed_distribution",
    "gaussian_lowpass",
    "detect_tpose_frame",
    "select_keyposes",
    "select_keyposes_from_speed",
    "foot_contacts",
    "contact_spans",
]
