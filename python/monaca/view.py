"""Optimal viewpoint, cameras, 2D projection and cuts (spec §3.2, §3.3; paper §4.2, §5.5).

Pose triangle
    Per frame, the largest-area triangle among the 10 joints head, elbows, wrists, knees,
    ankles and hips (all 120 triangles), with its unit normal turned toward the face
    direction (n · f >= 0).
Face direction
    By default the horizontal normal of the shoulder line, ``(L - R) x Y`` (the hip line
    when the shoulders are stacked vertically). The sign comes from the rig's left/right
    labels: a character facing +Z has its left at +X, and ``(+X) x (+Y) = +Z``. A host can
    pass its own per-frame directions instead, e.g. :func:`face_directions_from_bone` for a
    face bone and its axis (paper §6 (D)).
Eq. (1)
    ``V(i, j) = argmax_v sum_k a_k |n_k . v| S_3D(k)`` over the candidates of frames i..j,
    each the horizontal projection of n_k (the face direction when n_k is within 10° of
    vertical). Evaluated exactly for every candidate in O(L log L) (:func:`optimal_view`).
Camera
    On the circle at the root's (hips') height around the character, looking at it
    horizontally, at the smallest radius whose field of view holds the bounding box of the
    frames it shows (:func:`fit_camera`). A caller's camera is used as is.
2D coordinates
    :func:`project` gives ``(F, J, 2)`` in units of the character height H: perspective
    scales each point onto the plane through the target, orthographic keeps its size, so
    both agree on that plane and thresholds stay scale-free.
Cuts
    Algorithm 3 (:func:`plan_cuts`): one view per key interval, kept on one side of the
    imaginary line (mirrored across it otherwise), adjacent views < 30° apart merged, cuts
    shorter than τ merged with their shorter neighbour, until both rules hold.

All computation is in the C++ core (``cpp/src/view.cpp``, ``cuts.cpp``); this module
converts arguments and results. The settings classes are the core's (fields from the
settings table); :class:`Camera` takes its defaults from the C++ struct. Directions are
``(3,)`` arrays, Y up.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any, Dict, Iterable, List, Mapping, Optional, Tuple, Union

import numpy as np

from ._typing import ArrayLike, FloatArray, with_overrides
from . import _core
from ._core import Motion, RoleMap
from .errors import SettingsError

_CAMERA_DEFAULTS = _core.camera_defaults()

#: Per-frame pose triangles, face directions and candidate views, from :func:`analyse_views`.
#: Read-only array properties (copies): ``triangle_joints (F, 3)``, ``areas (F,)``,
#: ``normals (F, 3)``, ``face (F, 3)``, ``candidates (F, 3)``; and ``num_frames``.
ViewAnalysis = _core.ViewAnalysis


#: Settings of the automatic camera (``view.*``): a class of the core whose fields are the
#: settings table's rows, as ``monaca.KeyposeSettings``.
ViewSettings = _core.ViewSettings
#: Settings of the cut planner (``cuts.*``), as :data:`ViewSettings`.
CutSettings = _core.CutSettings


def _vec3(v: ArrayLike) -> FloatArray:
    a = np.asarray(v, dtype=np.float64).reshape(-1)
    if a.size != 3:
        raise SettingsError(f"expected 3 numbers (x, y, z), got {a.size}", "camera")
    return a.copy()


@dataclass
class Camera:
    """A camera. World units, Y up; ``project`` depends only on position, target, up and
    ``orthographic`` (fov and ortho_scale frame the image).

    Attributes:
        position, target, up: ``(3,)`` arrays.
        fov_deg: full angle of view across the frame's shorter side (perspective).
        orthographic: orthographic projection.
        ortho_scale: orthographic only: world extent across the frame's shorter side.
    """

    position: FloatArray = field(default_factory=lambda: _vec3(_CAMERA_DEFAULTS["position"]))
    target: FloatArray = field(default_factory=lambda: _vec3(_CAMERA_DEFAULTS["target"]))
    up: FloatArray = field(default_factory=lambda: _vec3(_CAMERA_DEFAULTS["up"]))
    fov_deg: float = _CAMERA_DEFAULTS["fov_deg"]
    orthographic: bool = _CAMERA_DEFAULTS["orthographic"]
    ortho_scale: float = _CAMERA_DEFAULTS["ortho_scale"]

    def __post_init__(self) -> None:
        self.position = _vec3(self.position)
        self.target = _vec3(self.target)
        self.up = _vec3(self.up)

    def to_dict(self) -> Dict[str, Any]:
        """Plain JSON-ready values (lists of floats), as in the schedule file's ``camera``."""
        return {
            "position": [float(x) for x in self.position],
            "target": [float(x) for x in self.target],
            "up": [float(x) for x in self.up],
            "fov_deg": float(self.fov_deg),
            "orthographic": bool(self.orthographic),
            "ortho_scale": float(self.ortho_scale),
        }

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> "Camera":
        """The inverse of :meth:`to_dict`; missing optional keys take the defaults.

        Raises:
            SettingsError: an unknown key (``"camera.<key>"``).
        """
        names = {f.name for f in dataclasses.fields(cls)}
        for key in d:
            if key not in names:
                raise SettingsError(f"camera.{key}: is not a field of camera", f"camera.{key}")
        return cls(**dict(d))

    def validate(self) -> None:
        """Raises SettingsError (``"camera.target"`` …) for a camera that cannot project:
        position == target, up parallel to the view axis, fov outside [1, 170], a
        non-positive ortho_scale, a non-finite value."""
        _core.validate_camera(self.to_dict())

    def forward(self) -> FloatArray:
        """Unit viewing axis ``target - position``."""
        d = self.target - self.position
        return d / np.linalg.norm(d)


@dataclass(frozen=True)
class ImaginaryLine:
    """The character's dominant line of sight (paper §5.5): the vertical plane through the
    root along ``direction`` (the normalized mean face direction). Cameras stay on the
    ``camera_side`` (a unit horizontal normal of the plane)."""

    direction: FloatArray
    camera_side: FloatArray


@dataclass(frozen=True)
class PlannedCut:
    """One cut as planned on the source frames: a run of key intervals shown by one camera
    (the schedule's ``Cut`` is the same cut on the output frames).

    Attributes:
        frames: inclusive ``(first, last)`` source frames shown; the cuts tile the clip.
        intervals: inclusive ``(first, last)`` indices of the key intervals covered.
        view: unit horizontal direction from the character toward the camera.
        camera: the cut's camera.
        duration: seconds on screen (frames shown / fps).
    """

    frames: Tuple[int, int]
    intervals: Tuple[int, int]
    view: FloatArray
    camera: Camera
    duration: float


@dataclass(frozen=True)
class CutPlan:
    """Result of :func:`plan_cuts`: the cuts in order, the imaginary line, the settings."""

    cuts: List[PlannedCut]
    line: ImaginaryLine
    cut_settings: CutSettings
    view_settings: ViewSettings

    def cut_of_frame(self, frame: int) -> int:
        """Index of the cut that shows source ``frame``."""
        for i, c in enumerate(self.cuts):
            if c.frames[0] <= frame <= c.frames[1]:
                return i
        raise SettingsError(f"frame: {frame} is outside the clip's frames "
                            f"[0, {self.cuts[-1].frames[1]}]", "frame")


# --- helpers ----------------------------------------------------------------------------


def _positions(motion_or_positions: Union[Motion, ArrayLike]) -> FloatArray:
    """World positions ``(F, J, 3)`` of a Motion, or the given array as float64."""
    if isinstance(motion_or_positions, _core.Motion):
        return motion_or_positions.world_positions()
    return np.ascontiguousarray(motion_or_positions, dtype=np.float64)


def _speed(speed: ArrayLike) -> FloatArray:
    return np.ascontiguousarray(speed, dtype=np.float64).reshape(-1)


def _camera_dict(camera: Union[Camera, Mapping[str, Any]]) -> Dict[str, Any]:
    if isinstance(camera, Camera):
        return camera.to_dict()
    return Camera.from_dict(camera).to_dict()


def _camera(d: Mapping[str, Any]) -> Camera:
    return Camera(**dict(d))


def _face(face_directions: Optional[ArrayLike]) -> Optional[FloatArray]:
    if face_directions is None:
        return None
    return np.ascontiguousarray(face_directions, dtype=np.float64)


# --- API --------------------------------------------------------------------------------


def face_directions(motion_or_positions: Union[Motion, ArrayLike], roles: RoleMap) -> FloatArray:
    """The default face direction per frame, ``(F, 3)`` unit horizontal vectors:
    ``normalize(horizontal((L - R) x Y))`` of the shoulders, the thighs when the shoulders
    are stacked vertically, the nearest frame's when both are.

    Raises:
        InputError: no frame has a usable line, or a non-finite position.
        RoleError: a role index outside the positions.
    """
    return _core.face_directions(_positions(motion_or_positions), roles)


def face_directions_from_bone(world_rotations: ArrayLike, joint: int, axis: ArrayLike = (0.0, 0.0, 1.0)) -> FloatArray:
    """Face direction from a host face bone (paper §6 (D)): ``world_rotations[f, joint]``
    applied to the bone's local ``axis``, projected to the horizontal plane, ``(F, 3)``.
    ``world_rotations`` is ``(F, J, 4)`` scalar-last quaternions ``(x, y, z, w)``. Frames
    where the axis points within about 6° of vertical take the nearest frame's direction.

    Raises:
        SettingsError: ``joint`` outside the array or a zero ``axis``.
        InputError: no frame gives a horizontal direction.
    """
    return _core.face_directions_from_bone(
        np.ascontiguousarray(world_rotations, dtype=np.float64), int(joint),
        np.asarray(axis, dtype=np.float64))


def analyse_views(motion_or_positions: Union[Motion, ArrayLike], roles: RoleMap, face_directions: Optional[ArrayLike] = None) -> ViewAnalysis:
    """Pose triangles, face directions and candidate views of every frame (linear in
    frames). ``face_directions``: ``(F, 3)`` per-frame directions given by the caller (used
    as is to orient the triangles), or None for :func:`face_directions`.

    Raises:
        InputError: no frames, non-finite positions, face directions of the wrong length.
        RoleError: a role index outside the positions.
    """
    return _core.analyse_views(_positions(motion_or_positions), roles, _face(face_directions))


def optimal_view(analysis: ViewAnalysis, speed: ArrayLike, first: int = 0,
                 last: Optional[int] = None) -> FloatArray:
    """Eq. (1) over source frames ``first..last`` (inclusive; default the whole clip): the
    candidate view maximizing ``sum_k a_k |n_k . v| S_3D(k)``, a unit horizontal ``(3,)``.
    ``speed`` is S_3D per frame, ``(F,)``.

    Raises:
        InputError: a speed of the wrong length, negative or not finite.
        SettingsError: a range outside the clip.
    """
    return _core.optimal_view(analysis, _speed(speed), int(first),
                              None if last is None else int(last))


def view_score(analysis: ViewAnalysis, speed: ArrayLike, view: ArrayLike, first: int = 0,
               last: Optional[int] = None) -> float:
    """The sum of Eq. (1) for one direction ``view`` over ``first..last``: the speed-weighted
    projected area of the pose triangles seen along ``view``."""
    return float(_core.view_score(analysis, _speed(speed), np.asarray(view, dtype=np.float64),
                                  int(first), None if last is None else int(last)))


def fit_camera(motion_or_positions: Union[Motion, ArrayLike], roles: RoleMap, view: ArrayLike, height: float, *, first: int = 0,
               last: Optional[int] = None, settings: Optional[ViewSettings] = None,
               **overrides: Any) -> Camera:
    """A camera looking from horizontal direction ``view`` at the character over frames
    ``first..last``: at the mean hips height, aimed at the bounding box's centre, at the
    smallest radius whose field of view holds the box padded by ``margin * height``.
    Keyword overrides set :class:`ViewSettings` fields (``fov_deg=30``).

    Raises:
        SettingsError: bad settings, a near-vertical ``view``, a non-positive ``height``, a
            range outside the clip.
    """
    s = with_overrides(settings, ViewSettings, overrides)
    d = _core.fit_camera(_positions(motion_or_positions), roles,
                         np.asarray(view, dtype=np.float64), float(height), int(first),
                         None if last is None else int(last), s)
    return _camera(d)


def project(motion_or_positions: Union[Motion, ArrayLike], camera: Union[Camera, Mapping[str, Any]], height: float) -> FloatArray:
    """Projects world positions ``(F, J, 3)`` through ``camera`` (used as is) to
    ``(F, J, 2)`` in units of ``height`` (H): x to the camera's right, y up the image.

    Raises:
        InputError: a point behind a perspective camera or not finite (naming frame, joint).
        SettingsError: a broken camera or a non-positive ``height``.
    """
    return _core.project(_positions(motion_or_positions), _camera_dict(camera), float(height))


def imaginary_line(analysis: ViewAnalysis, speed: ArrayLike) -> ImaginaryLine:
    """The imaginary line of a clip and the side its cameras stay on (voted by the
    per-frame optimal views, weighted as in Eq. (1))."""
    d = _core.imaginary_line(analysis, _speed(speed))
    return ImaginaryLine(direction=d["direction"], camera_side=d["camera_side"])


def _plan(d: Dict[str, Any], cuts: CutSettings, view: ViewSettings) -> CutPlan:
    return CutPlan(
        cuts=[PlannedCut(frames=tuple(c["frames"]), intervals=tuple(c["intervals"]),
                         view=c["view"], camera=_camera(c["camera"]),
                         duration=float(c["duration"]))
              for c in d["cuts"]],
        line=ImaginaryLine(direction=d["line"]["direction"],
                           camera_side=d["line"]["camera_side"]),
        cut_settings=cuts,
        view_settings=view,
    )


def plan_cuts(
    motion_or_positions: Union[Motion, ArrayLike],
    roles: RoleMap,
    speed: ArrayLike,
    keyposes: Iterable[int],
    fps: Optional[float] = None,
    height: Optional[float] = None,
    *,
    cuts: Optional[CutSettings] = None,
    view: Optional[ViewSettings] = None,
    face_directions: Optional[ArrayLike] = None,
    camera: Union[Camera, Mapping[str, Any], None] = None,
) -> CutPlan:
    """Cuts and cameras for a clip (Algorithm 3, paper §5.5).

    Args:
        motion_or_positions: a Motion or world positions ``(F, J, 3)``.
        roles: the clip's :class:`monaca.RoleMap`.
        speed: S_3D per frame ``(F,)``, e.g. ``monaca.analysis.speed_distribution``.
        keyposes: key pose frames, strictly increasing; 0 and F - 1 are added if missing.
        fps: the frame rate (default: the Motion's).
        height: the character height H (default: :func:`monaca.character_height`).
        cuts, view: settings (defaults: :class:`CutSettings`, :class:`ViewSettings`).
        face_directions: ``(F, 3)`` caller-given face directions, or None for the default.
        camera: a caller's camera: one cut over the whole clip with this camera, as is.

    Raises:
        SettingsError: a setting out of range, non-increasing or out-of-range keys, bad fps
            or height.
        InputError: a speed of the wrong length or with negative values.
    """
    positions = _positions(motion_or_positions)
    if fps is None:
        if not isinstance(motion_or_positions, _core.Motion):
            raise TypeError("fps is required when positions are given as an array")
        fps = motion_or_positions.fps
    cs = with_overrides(cuts, CutSettings, {})
    vs = with_overrides(view, ViewSettings, {})
    keys = [int(k) for k in keyposes]
    if camera is not None:
        d = _core.single_camera_plan(_camera_dict(camera), int(positions.shape[0]), keys,
                                     float(fps))
        return _plan(d, cs, vs)
    if height is None:
        height = float(_core.character_height(positions))
    d = _core.plan_cuts(positions, roles, _speed(speed), keys, float(fps), float(height),
                        cs, vs, _face(face_directions))
    return _plan(d, cs, vs)


__all__ = [
    "ViewAnalysis",
    "ViewSettings",
    "CutSettings",
    "Camera",
    "ImaginaryLine",
    "PlannedCut",
    "CutPlan",
    "face_directions",
    "face_directions_from_bone",
    "analyse_views",
    "optimal_view",
    "view_score",
    "fit_camera",
    "project",
    "imaginary_line",
    "plan_cuts",
]
