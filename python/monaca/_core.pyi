"""
MoNACA C++ core (private; use the monaca package)
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import typing
__all__: list[str] = ['Analysis', 'Conversion', 'Curve2D', 'Curve3D', 'Defect', 'Extreme', 'FastMotionResult', 'InbetweenResult', 'InbetweenSettings', 'KeyposeCandidate', 'MORISHIMA_MAX_FRAMES', 'Motion', 'ROBERTS_MAX_FRAMES', 'RoleMap', 'Skeleton', 'StageTime', 'ViewAnalysis', 'adjacent_ratio', 'analyse_views', 'apply_fast_motion', 'camera_defaults', 'character_height', 'choose_inbetweens', 'contact_settings_defaults', 'contact_spans', 'convert', 'count_inbetweens', 'cut_settings_defaults', 'defect_settings_defaults', 'detect_defects', 'detect_roles', 'detect_tpose_frame', 'downsample_frames', 'dtw_distance', 'edit_drawings', 'extreme_settings_defaults', 'face_directions', 'face_directions_from_bone', 'fastest_frame', 'fit_camera', 'foot_contacts', 'format_bvh', 'format_gltf', 'gaussian_lowpass', 'imaginary_line', 'interval_speed', 'joint_displacements', 'joint_entropy', 'joint_weighting', 'joint_weights', 'key_out_frames', 'keypose_settings_defaults', 'limb_extremes', 'limb_names', 'measure_inbetweens', 'morishima_inbetweens', 'morishima_objective', 'morishima_pose_distance', 'name_tokens', 'normalize_schedule', 'normalize_settings', 'optimal_view', 'parse_bvh', 'partition_even', 'partition_tsume', 'peak_prominences', 'plan_cuts', 'plan_interval_twist', 'pose_edit_settings_defaults', 'project', 'read_bvh', 'read_gltf', 'read_schedule_text', 'rebuild_error', 'rebuild_trajectories', 'roberts_error_table', 'roberts_inbetweens', 'roberts_keyframes', 'roberts_segment_error', 'roberts_selection_error', 'role_names', 'root_apexes', 'schedule_id', 'segment_distances', 'select_keyposes', 'select_keyposes_from_speed', 'setting_infos', 'single_camera_plan', 'spacing_conditions', 'speed_distribution', 'torso_twist', 'two_bone_ik', 'validate_camera', 'validate_contact_settings', 'validate_cut_settings', 'validate_keypose_settings', 'validate_pose_edit_settings', 'validate_view_settings', 'view_score', 'view_settings_defaults', 'write_bvh', 'write_file_atomic', 'write_file_text_atomic', 'write_gltf']
class Skeleton:
    """
    Joint names, hierarchy (parent < child), rest offsets, channels.
    """
    def depth(self, joint: typing.SupportsInt | typing.SupportsIndex) -> int:
        ...
    def find(self, name: str) -> int:
        """
        Index of the joint with this name, or -1.
        """
    @property
    def channels(self) -> list[list[str]]:
        ...
    @property
    def joint_names(self) -> list[str]:
        ...
    @property
    def num_joints(self) -> int:
        ...
    @property
    def offsets(self) -> numpy.ndarray[tuple[int, typing.Literal[3]], numpy.dtype[numpy.float64]]:
        ...
    @property
    def parents(self) -> list[int]:
        ...
    @property
    def rotation_orders(self) -> list[str]:
        ...
class Motion:
    @staticmethod
    def from_arrays(joint_names: collections.abc.Sequence[str], parents: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], offsets: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], fps: typing.SupportsFloat | typing.SupportsIndex, rotations: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 4)"], translated_joints: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], translations: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 3)"], rotation_orders: collections.abc.Sequence[str] = [], convention: str = 'replace') -> Motion:
        ...
    def resample(self, fps: typing.SupportsFloat | typing.SupportsIndex) -> Motion:
        ...
    def select_frames(self, frames: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], fps: typing.SupportsFloat | typing.SupportsIndex) -> Motion:
        ...
    def world_positions(self) -> numpy.ndarray[tuple[int, int, typing.Literal[3]], numpy.dtype[numpy.float64]]:
        ...
    def world_rotations(self) -> numpy.ndarray[tuple[int, int, typing.Literal[4]], numpy.dtype[numpy.float64]]:
        ...
    @property
    def convention(self) -> str:
        ...
    @property
    def duration(self) -> float:
        ...
    @property
    def fps(self) -> float:
        ...
    @property
    def joint_names(self) -> list[str]:
        ...
    @property
    def num_frames(self) -> int:
        ...
    @property
    def num_joints(self) -> int:
        ...
    @property
    def parents(self) -> list[int]:
        ...
    @property
    def rotations(self) -> numpy.ndarray[tuple[int, int, typing.Literal[4]], numpy.dtype[numpy.float64]]:
        ...
    @property
    def skeleton(self) -> Skeleton:
        ...
    @property
    def translated_joints(self) -> list[int]:
        ...
    @property
    def translations(self) -> numpy.ndarray[tuple[int, int, typing.Literal[3]], numpy.dtype[numpy.float64]]:
        ...
class RoleMap:
    """
    Joint index per role, and the torso chain (hips ... head).
    """
    def __getitem__(self, arg0: str) -> int:
        ...
    def as_dict(self) -> dict[str, int]:
        ...
    @property
    def torso_chain(self) -> list[int]:
        ...
class Curve2D:
    """
    A curve through points at strictly increasing knots (frames).
    """
    def __init__(self, kind: str, knots: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(n,)"], points: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(points, 2)"]) -> None:
        ...
    def arc_length(self, a: typing.SupportsFloat | typing.SupportsIndex, b: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
    def curvature(self, t: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(n,)"]) -> numpy.ndarray[tuple[int], numpy.dtype[numpy.float64]]:
        ...
    def evaluate(self, t: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(n,)"], order: typing.SupportsInt | typing.SupportsIndex = 0) -> numpy.ndarray[tuple[int, typing.Literal[2]], numpy.dtype[numpy.float64]]:
        """
        (n,) frame times -> (n, D) values.
        """
    def segment_length(self, segment: typing.SupportsInt | typing.SupportsIndex) -> float:
        ...
    def segment_lengths(self) -> numpy.ndarray[tuple[int], numpy.dtype[numpy.float64]]:
        ...
    def speed(self, t: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(n,)"]) -> numpy.ndarray[tuple[int], numpy.dtype[numpy.float64]]:
        ...
    @property
    def kind(self) -> str:
        ...
    @property
    def knots(self) -> numpy.ndarray[tuple[int], numpy.dtype[numpy.float64]]:
        ...
    @property
    def num_segments(self) -> int:
        ...
    @property
    def points(self) -> numpy.ndarray[tuple[int, typing.Literal[2]], numpy.dtype[numpy.float64]]:
        ...
    @property
    def t_max(self) -> float:
        ...
    @property
    def t_min(self) -> float:
        ...
class Curve3D:
    """
    A curve through points at strictly increasing knots (frames).
    """
    def __init__(self, kind: str, knots: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(n,)"], points: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(points, 3)"]) -> None:
        ...
    def arc_length(self, a: typing.SupportsFloat | typing.SupportsIndex, b: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
    def curvature(self, t: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(n,)"]) -> numpy.ndarray[tuple[int], numpy.dtype[numpy.float64]]:
        ...
    def evaluate(self, t: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(n,)"], order: typing.SupportsInt | typing.SupportsIndex = 0) -> numpy.ndarray[tuple[int, typing.Literal[3]], numpy.dtype[numpy.float64]]:
        """
        (n,) frame times -> (n, D) values.
        """
    def segment_length(self, segment: typing.SupportsInt | typing.SupportsIndex) -> float:
        ...
    def segment_lengths(self) -> numpy.ndarray[tuple[int], numpy.dtype[numpy.float64]]:
        ...
    def speed(self, t: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(n,)"]) -> numpy.ndarray[tuple[int], numpy.dtype[numpy.float64]]:
        ...
    @property
    def kind(self) -> str:
        ...
    @property
    def knots(self) -> numpy.ndarray[tuple[int], numpy.dtype[numpy.float64]]:
        ...
    @property
    def num_segments(self) -> int:
        ...
    @property
    def points(self) -> numpy.ndarray[tuple[int, typing.Literal[3]], numpy.dtype[numpy.float64]]:
        ...
    @property
    def t_max(self) -> float:
        ...
    @property
    def t_min(self) -> float:
        ...
class InbetweenSettings:
    curve: str
    spacing: str
    def __init__(self) -> None:
        ...
    def validate(self) -> None:
        ...
    @property
    def count(self) -> int:
        ...
    @count.setter
    def count(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def dtw_threshold(self) -> float:
        ...
    @dtw_threshold.setter
    def dtw_threshold(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def dtw_window(self) -> int:
        ...
    @dtw_window.setter
    def dtw_window(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def even_tolerance(self) -> float:
        ...
    @even_tolerance.setter
    def even_tolerance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_adjacent_ratio(self) -> float:
        ...
    @max_adjacent_ratio.setter
    def max_adjacent_ratio(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def still_threshold(self) -> float:
        ...
    @still_threshold.setter
    def still_threshold(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class InbetweenResult:
    @property
    def adjacent_ratio(self) -> float:
        ...
    @property
    def band(self) -> int:
        ...
    @property
    def c1(self) -> bool:
        ...
    @property
    def c2(self) -> bool:
        ...
    @property
    def cap_hit(self) -> bool:
        ...
    @property
    def count(self) -> int:
        ...
    @property
    def distances(self) -> numpy.ndarray[tuple[int], numpy.dtype[numpy.float64]]:
        ...
    @property
    def dtw_error(self) -> float:
        ...
    @property
    def even_ok(self) -> bool:
        ...
    @property
    def even_spread(self) -> float:
        ...
    @property
    def fastest_frame(self) -> int:
        ...
    @property
    def fastest_segment(self) -> int:
        ...
    @property
    def frames(self) -> numpy.ndarray[tuple[int], numpy.dtype[numpy.int32]]:
        ...
    @property
    def grid(self) -> int:
        ...
    @property
    def inbetweens(self) -> numpy.ndarray[tuple[int], numpy.dtype[numpy.int32]]:
        ...
    @property
    def margin(self) -> float:
        ...
    @property
    def passes(self) -> int:
        ...
    @property
    def ratio_ok(self) -> bool:
        ...
    @property
    def relaxation(self) -> str:
        ...
    @property
    def requested(self) -> int:
        ...
    @property
    def spacing(self) -> str:
        ...
    @property
    def stepped_error(self) -> float:
        ...
    @property
    def still(self) -> bool:
        ...
class FastMotionResult:
    """
    One fast interval's drawings (fast_motion.hpp); frames are local to the interval.
    """
    def __repr__(self) -> str:
        ...
    @property
    def applied(self) -> bool:
        ...
    @property
    def conditions(self) -> bool:
        ...
    @property
    def count(self) -> int:
        ...
    @property
    def distances(self) -> numpy.ndarray[tuple[int], numpy.dtype[numpy.float64]]:
        """
        (drawings - 1,) D per segment of frames (Algorithm 1)
        """
    @property
    def frames(self) -> numpy.ndarray[tuple[int], numpy.dtype[numpy.int32]]:
        """
        (drawings,) local frames of the non-obake drawings, keys included
        """
    @property
    def margin(self) -> float:
        ...
    @property
    def obake(self) -> numpy.ndarray[tuple[int], numpy.dtype[numpy.int32]]:
        """
        (obake,) local frames of the ghost drawings, strictly inside the span
        """
    @property
    def omitted(self) -> tuple[int, int]:
        """
        (a, b): local frames of the omitted span's ends (both drawings)
        """
    @property
    def omitted_segment(self) -> int:
        ...
    @property
    def omitted_share(self) -> float:
        ...
    @property
    def passes(self) -> int:
        ...
    @property
    def relaxation(self) -> str:
        ...
    @property
    def requested(self) -> int:
        ...
class KeyposeCandidate:
    """
    A speed valley considered as a key pose (keyposes.hpp).
    """
    def __repr__(self) -> str:
        ...
    @property
    def frame(self) -> int:
        ...
    @property
    def rank(self) -> int:
        ...
    @property
    def relative_strength(self) -> float:
        ...
    @property
    def selected(self) -> bool:
        ...
    @property
    def strength(self) -> float:
        ...
class Defect:
    """
    A capture defect (defects.hpp): kind, frames (first, last), action, joint, size.
    """
    def __repr__(self) -> str:
        ...
    @property
    def action(self) -> str:
        ...
    @property
    def frames(self) -> tuple[int, int]:
        ...
    @property
    def joint(self) -> int:
        ...
    @property
    def kind(self) -> str:
        ...
    @property
    def size(self) -> float:
        ...
class Extreme:
    """
    A limb extreme or a root apex (extremes.hpp); `selected`: it became a key pose.
    """
    def __repr__(self) -> str:
        ...
    @property
    def apex(self) -> bool:
        ...
    @property
    def frame(self) -> int:
        ...
    @property
    def joint(self) -> int:
        ...
    @property
    def prominence(self) -> float:
        ...
    @property
    def selected(self) -> bool:
        ...
    @property
    def value(self) -> float:
        ...
class ViewAnalysis:
    """
    Per-frame pose triangles, face directions and candidate views (spec §3.2); arrays are copies.
    """
    @property
    def areas(self) -> numpy.ndarray[tuple[int], numpy.dtype[numpy.float64]]:
        ...
    @property
    def candidates(self) -> numpy.ndarray[tuple[int, typing.Literal[3]], numpy.dtype[numpy.float64]]:
        ...
    @property
    def face(self) -> numpy.ndarray[tuple[int, typing.Literal[3]], numpy.dtype[numpy.float64]]:
        ...
    @property
    def normals(self) -> numpy.ndarray[tuple[int, typing.Literal[3]], numpy.dtype[numpy.float64]]:
        ...
    @property
    def num_frames(self) -> int:
        ...
    @property
    def triangle_joints(self) -> numpy.ndarray[tuple[int, typing.Literal[3]], numpy.dtype[numpy.int32]]:
        ...
class StageTime:
    """
    One stage of a conversion and the wall time it took.
    """
    def __repr__(self) -> str:
        ...
    @property
    def seconds(self) -> float:
        ...
    @property
    def stage(self) -> str:
        ...
class Analysis:
    """
    The intermediate results of a conversion (ConversionResult.analysis): read-only.
    """
    @property
    def automatic_keyposes(self) -> numpy.ndarray[tuple[int], numpy.dtype[numpy.int32]]:
        """
        (n,) the automatically selected valleys
        """
    @property
    def candidates(self) -> list[KeyposeCandidate]:
        ...
    @property
    def contacts(self) -> list[list[tuple[int, int]]]:
        """
        per foot (left, right): the contact spans (first, last)
        """
    @property
    def defects(self) -> list[Defect]:
        ...
    @property
    def extremes(self) -> list[Extreme]:
        ...
    @property
    def fast(self) -> numpy.ndarray[tuple[int], numpy.dtype[numpy.bool_]]:
        """
        (intervals,) fast intervals
        """
    @property
    def fast_motion(self) -> list[FastMotionResult | None]:
        """
        per interval: the fast-motion result, None when the interval is not drawn as fast
        """
    @property
    def filtered_speed(self) -> numpy.ndarray[tuple[int], numpy.dtype[numpy.float64]]:
        """
        (frames,) the speed after the Gaussian filter
        """
    @property
    def first_usable_frame(self) -> int:
        ...
    @property
    def fixed_keyposes(self) -> numpy.ndarray[tuple[int], numpy.dtype[numpy.int32]]:
        """
        (n,) the fixed key poses (first and last frame, user's)
        """
    @property
    def height(self) -> float:
        """
        H, the character height (units)
        """
    @property
    def held(self) -> numpy.ndarray[tuple[int], numpy.dtype[numpy.bool_]]:
        """
        (intervals,) drawn as one held key (a seam between takes, a frozen span)
        """
    @property
    def holds(self) -> list[tuple[int, int]]:
        ...
    @property
    def inbetweens(self) -> list[InbetweenResult]:
        """
        per interval: the in-between result (MoNACA's measure of the chosen frames)
        """
    @property
    def interval_ends(self) -> numpy.ndarray[tuple[int, int, typing.Literal[2]], numpy.dtype[numpy.float64]]:
        """
        (intervals, joints, 2) row i: interval i's end key through interval i's own camera
        """
    @property
    def keyposes(self) -> numpy.ndarray[tuple[int], numpy.dtype[numpy.int32]]:
        """
        (keys,) the final key poses
        """
    @property
    def keyposes_kind(self) -> list[str]:
        """
        per key pose: valley, extreme, fixed or contact
        """
    @property
    def projected(self) -> numpy.ndarray[tuple[int, int, typing.Literal[2]], numpy.dtype[numpy.float64]]:
        """
        (frames, joints, 2) every frame through its cut's camera, in units of H
        """
    @property
    def roles(self) -> RoleMap:
        ...
    @property
    def speed(self) -> numpy.ndarray[tuple[int], numpy.dtype[numpy.float64]]:
        """
        (frames,) the 3D speed distribution, units per second
        """
    @property
    def spikes(self) -> list[tuple[int, int]]:
        ...
    @property
    def stage_seconds(self) -> dict[str, float]:
        """
        wall time per stage name, seconds
        """
    @property
    def stages(self) -> list[StageTime]:
        """
        the stages in the order they ran, with their wall time
        """
    @property
    def takes(self) -> list[tuple[int, int]]:
        ...
    @property
    def twists(self) -> numpy.ndarray[tuple[int, typing.Literal[2]], numpy.dtype[numpy.float64]]:
        """
        (drawings, 2) per drawing: the source frame's torso twist and the planned one, degrees
        """
    @property
    def unreachable(self) -> int:
        """
        limb solves whose target was out of reach
        """
    @property
    def weights(self) -> numpy.ndarray[tuple[int, int], numpy.dtype[numpy.float64]]:
        """
        (intervals, joints) Algorithm 1's joint weights W_j per interval
        """
    @property
    def world(self) -> numpy.ndarray[tuple[int, int, typing.Literal[3]], numpy.dtype[numpy.float64]]:
        """
        (frames, joints, 3) world positions of the working motion (spikes repaired)
        """
class Conversion:
    """
    The conversion as stage jobs: run a prefix of the stages, change a stage's input, resume (monaca::Conversion). Private: use monaca.Conversion.
    """
    @staticmethod
    def stage_names() -> list[str]:
        """
        The stage names in run order.
        """
    def __init__(self, motion: typing.Any, settings_json: str = '{}', source_path: str = '', threads: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
        ...
    def cut_plan(self) -> dict[str, typing.Any]:
        """
        The cuts and cameras on the source frames as _core.plan_cuts gives them (empty before "cuts").
        """
    def discard(self, stage: str) -> None:
        ...
    def has_run(self, stage: str) -> bool:
        ...
    def next_stage(self) -> str:
        ...
    def result(self) -> dict[str, typing.Any]:
        """
        The whole result (a copy), as _core.convert returns it.
        """
    def run(self) -> None:
        """
        Runs every stage not yet run (or whose settings changed).
        """
    def run_count(self, stage: str) -> int:
        ...
    def run_until(self, stage: str) -> None:
        """
        Runs the stages up to and including `stage`.
        """
    def set_camera(self, camera_json: str) -> None:
        """
        The camera's JSON object, or 'null' for the automatic views again.
        """
    def set_contact_spans(self, spans: typing.Annotated[collections.abc.Sequence[collections.abc.Sequence[tuple[typing.SupportsInt | typing.SupportsIndex, typing.SupportsInt | typing.SupportsIndex]]], "FixedSize(2)"] | None) -> None:
        """
        (left, right) lists of inclusive (first, last) working frames, or None.
        """
    def set_keyposes(self, frames: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex]) -> None:
        ...
    def set_settings(self, settings_json: str) -> None:
        ...
    def set_threads(self, threads: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def take_result(self) -> dict[str, typing.Any]:
        """
        The whole result, moved out: every stage runs again on the next run.
        """
    @property
    def analysis(self) -> Analysis:
        """
        The stages' results so far (later fields empty): refers into this conversion.
        """
    @property
    def schedule_json(self) -> str:
        """
        The schedule as far as the stages run so far fill it (its canonical text).
        """
    @property
    def settings_json(self) -> str:
        ...
    @property
    def threads(self) -> int:
        ...
def adjacent_ratio(distances: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]) -> float:
    ...
def analyse_views(positions: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 3)"], roles: RoleMap, face_directions: typing.Annotated[numpy.typing.ArrayLike | None, numpy.float64, "(frames, 3)"] = None) -> ViewAnalysis:
    ...
def apply_fast_motion(interval: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 2)"], count: typing.SupportsInt | typing.SupportsIndex, omission: typing.SupportsFloat | typing.SupportsIndex, obake: typing.SupportsInt | typing.SupportsIndex, settings: InbetweenSettings, weights: typing.Annotated[numpy.typing.ArrayLike | None, numpy.float64, "(joints,)"] = None, fastest: typing.SupportsInt | typing.SupportsIndex = -1) -> dict[str, typing.Any]:
    ...
def camera_defaults() -> dict[str, typing.Any]:
    ...
def character_height(positions: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 3)"]) -> float:
    ...
def choose_inbetweens(interval: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 2)"], max_count: typing.SupportsInt | typing.SupportsIndex, settings: InbetweenSettings, weights: typing.Annotated[numpy.typing.ArrayLike | None, numpy.float64, "(joints,)"] = None, fastest: typing.SupportsInt | typing.SupportsIndex = -1) -> InbetweenResult:
    ...
def contact_settings_defaults() -> dict[str, typing.Any]:
    ...
def contact_spans(in_contact: collections.abc.Sequence[bool], max_gap_frames: typing.SupportsInt | typing.SupportsIndex, min_frames: typing.SupportsInt | typing.SupportsIndex) -> list[tuple[int, int]]:
    ...
def convert(motion: typing.Any, settings_json: str = '{}', source_path: str = '', threads: typing.SupportsInt | typing.SupportsIndex = 0) -> dict[str, typing.Any]:
    ...
def count_inbetweens(interval: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 2)"], max_count: typing.SupportsInt | typing.SupportsIndex, settings: InbetweenSettings, weights: typing.Annotated[numpy.typing.ArrayLike | None, numpy.float64, "(joints,)"] = None, fastest: typing.SupportsInt | typing.SupportsIndex = -1) -> tuple[int, float, bool, bool]:
    ...
def cut_settings_defaults() -> dict[str, typing.Any]:
    ...
def defect_settings_defaults() -> dict[str, typing.Any]:
    ...
def detect_defects(motion: Motion, world: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 3)"], height: typing.SupportsFloat | typing.SupportsIndex, settings: dict[str, typing.Any] = {}, first_frame: typing.SupportsInt | typing.SupportsIndex = 0) -> dict[str, typing.Any]:
    ...
def detect_roles(skeleton: Skeleton, overrides: collections.abc.Mapping[str, str] = {}) -> RoleMap:
    ...
def detect_tpose_frame(speed: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames,)"], enabled: bool = True, ratio: typing.SupportsFloat | typing.SupportsIndex = 10.0) -> dict[str, typing.Any]:
    ...
def downsample_frames(first: typing.SupportsInt | typing.SupportsIndex, last: typing.SupportsInt | typing.SupportsIndex, count: typing.SupportsInt | typing.SupportsIndex) -> numpy.ndarray[tuple[int], numpy.dtype[numpy.int32]]:
    ...
def dtw_distance(a: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(n, dim)"], b: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(n, dim)"], window: typing.SupportsInt | typing.SupportsIndex = 0) -> float:
    """
    (n, dim) and (m, dim) float64 sequences -> DTW distance (dtaidistance's definition).
    """
def edit_drawings(motion: Motion, roles: RoleMap, drawings: collections.abc.Sequence[tuple[typing.SupportsInt | typing.SupportsIndex, typing.SupportsInt | typing.SupportsIndex, bool]], foot_contacts: list[list[tuple[int, int]]], settings: dict[str, typing.Any], per_interval: list[dict[str, typing.Any]], fps: typing.SupportsFloat | typing.SupportsIndex) -> dict[str, typing.Any]:
    ...
def extreme_settings_defaults() -> dict[str, typing.Any]:
    ...
def face_directions(positions: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 3)"], roles: RoleMap) -> numpy.ndarray[tuple[int, typing.Literal[3]], numpy.dtype[numpy.float64]]:
    ...
def face_directions_from_bone(world_rotations: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 4)"], joint: typing.SupportsInt | typing.SupportsIndex, axis: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(3,)"]) -> numpy.ndarray[tuple[int, typing.Literal[3]], numpy.dtype[numpy.float64]]:
    ...
def fastest_frame(interval: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 2)"]) -> int:
    ...
def fit_camera(positions: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 3)"], roles: RoleMap, view: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(3,)"], height: typing.SupportsFloat | typing.SupportsIndex, first: typing.SupportsInt | typing.SupportsIndex = 0, last: int | None = None, settings: dict[str, typing.Any] = {}) -> dict[str, typing.Any]:
    ...
def foot_contacts(positions: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 3)"], fps: typing.SupportsFloat | typing.SupportsIndex, height: typing.SupportsFloat | typing.SupportsIndex, feet: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], settings: dict[str, typing.Any] = {}, first_usable_frame: typing.SupportsInt | typing.SupportsIndex = 0) -> list[dict[str, typing.Any]]:
    ...
def format_bvh(motion: Motion) -> str:
    ...
def format_gltf(drawings: Motion, schedule_text: str, binary: bool = True, mesh: bool = True, scale: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> bytes:
    ...
def gaussian_lowpass(signal: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames,)"], sigma: typing.SupportsFloat | typing.SupportsIndex, fps: typing.SupportsFloat | typing.SupportsIndex, edge: str = 'reflect') -> numpy.ndarray[tuple[int], numpy.dtype[numpy.float64]]:
    ...
def imaginary_line(analysis: ViewAnalysis, speed: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames,)"]) -> dict[str, typing.Any]:
    ...
def interval_speed(interval: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 2)"]) -> list[float]:
    ...
def joint_displacements(positions: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 2 | 3)"]) -> numpy.ndarray[tuple[int, int], numpy.dtype[numpy.float64]]:
    """
    (F, J, 3|2) positions -> (F, J) displacements d_j(k).
    """
def joint_entropy(clip: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 2)"]) -> list[float]:
    ...
def joint_weighting(clip: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 2)"], keyframes: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex]) -> tuple[numpy.ndarray[tuple[int], numpy.dtype[numpy.float64]], numpy.ndarray[tuple[int], numpy.dtype[numpy.float64]]]:
    ...
def joint_weights(interval: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 2)"], entropy: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(joints,)"], mean_interval_path: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(joints,)"]) -> list[float]:
    ...
def key_out_frames(keys: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], komas: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], fps_in: typing.SupportsFloat | typing.SupportsIndex, fps_out: typing.SupportsFloat | typing.SupportsIndex) -> list[int]:
    ...
def keypose_settings_defaults() -> dict[str, typing.Any]:
    ...
def limb_extremes(world: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 3)"], fps: typing.SupportsFloat | typing.SupportsIndex, height: typing.SupportsFloat | typing.SupportsIndex, limbs: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], hips: typing.SupportsInt | typing.SupportsIndex, first: typing.SupportsInt | typing.SupportsIndex, last: typing.SupportsInt | typing.SupportsIndex, settings: dict[str, typing.Any] = {}) -> list[dict[str, typing.Any]]:
    ...
def limb_names() -> list[str]:
    ...
def measure_inbetweens(interval: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 2)"], frames: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], settings: InbetweenSettings, weights: typing.Annotated[numpy.typing.ArrayLike | None, numpy.float64, "(joints,)"] = None, fastest: typing.SupportsInt | typing.SupportsIndex = -1) -> InbetweenResult:
    ...
def morishima_inbetweens(poses: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, dim)"], first: typing.SupportsInt | typing.SupportsIndex, last: typing.SupportsInt | typing.SupportsIndex, count: typing.SupportsInt | typing.SupportsIndex) -> tuple[numpy.ndarray[tuple[int], numpy.dtype[numpy.int32]], float]:
    """
    -> (frames incl. both ends, sum of pose distances)
    """
def morishima_objective(poses: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, dim)"], frames: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex]) -> float:
    ...
def morishima_pose_distance(poses: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, dim)"], a: typing.SupportsInt | typing.SupportsIndex, b: typing.SupportsInt | typing.SupportsIndex) -> float:
    ...
def name_tokens(name: str) -> list[str]:
    ...
def normalize_schedule(text: str, source_name: str = '<string>') -> str:
    """
    Parses and validates schedule JSON; returns it in the canonical layout.
    """
def normalize_settings(settings_json: str) -> str:
    """
    Validates settings JSON; returns every setting with its value.
    """
def optimal_view(analysis: ViewAnalysis, speed: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames,)"], first: typing.SupportsInt | typing.SupportsIndex = 0, last: int | None = None) -> numpy.ndarray[tuple[typing.Literal[3]], numpy.dtype[numpy.float64]]:
    ...
def parse_bvh(text: str, source_name: str = '<string>', convention: str = 'auto') -> Motion:
    ...
def partition_even(interval: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 2)"], count: typing.SupportsInt | typing.SupportsIndex, settings: InbetweenSettings, weights: typing.Annotated[numpy.typing.ArrayLike | None, numpy.float64, "(joints,)"] = None, fastest: typing.SupportsInt | typing.SupportsIndex = -1) -> InbetweenResult:
    ...
def partition_tsume(interval: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 2)"], count: typing.SupportsInt | typing.SupportsIndex, settings: InbetweenSettings, weights: typing.Annotated[numpy.typing.ArrayLike | None, numpy.float64, "(joints,)"] = None, fastest: typing.SupportsInt | typing.SupportsIndex = -1) -> InbetweenResult:
    ...
def peak_prominences(x: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], peaks: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex]) -> list[float]:
    """
    Topographic prominences of peaks of x (as scipy.signal.peak_prominences).
    """
def plan_cuts(positions: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 3)"], roles: RoleMap, speed: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames,)"], keyposes: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], fps: typing.SupportsFloat | typing.SupportsIndex, height: typing.SupportsFloat | typing.SupportsIndex, cuts: dict[str, typing.Any] = {}, view: dict[str, typing.Any] = {}, face_directions: typing.Annotated[numpy.typing.ArrayLike | None, numpy.float64, "(frames, 3)"] = None) -> dict[str, typing.Any]:
    ...
def plan_interval_twist(twist: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], threshold_deg: typing.SupportsFloat | typing.SupportsIndex, max_deviation_deg: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> dict[str, typing.Any]:
    ...
def pose_edit_settings_defaults() -> dict[str, typing.Any]:
    ...
def project(positions: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 3)"], camera: dict[str, typing.Any], height: typing.SupportsFloat | typing.SupportsIndex) -> numpy.ndarray[tuple[int, int, typing.Literal[2]], numpy.dtype[numpy.float64]]:
    """
    (F, J, 3) world positions -> (F, J, 2) in units of H.
    """
def read_bvh(path: str, convention: str = 'auto') -> Motion:
    ...
def read_gltf(path: str, fps: typing.SupportsFloat | typing.SupportsIndex = 0.0, skin: typing.SupportsInt | typing.SupportsIndex = 0, animation: typing.SupportsInt | typing.SupportsIndex = 0) -> Motion:
    ...
def read_schedule_text(path: str) -> str:
    ...
def rebuild_error(interval: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 2)"], frames: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], curve: str, dtw_window: typing.SupportsInt | typing.SupportsIndex = 0) -> float:
    ...
def rebuild_trajectories(interval: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 2)"], frames: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], curve: str) -> numpy.ndarray[tuple[int, int, typing.Literal[2]], numpy.dtype[numpy.float64]]:
    ...
def roberts_error_table(points: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, dim)"], first: typing.SupportsInt | typing.SupportsIndex, last: typing.SupportsInt | typing.SupportsIndex, error: str = 'max', time_scale: typing.SupportsFloat | typing.SupportsIndex = 1.0, table: str = 'gram') -> numpy.ndarray[tuple[int, int], numpy.dtype[numpy.float64]]:
    ...
def roberts_inbetweens(points: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, dim)"], first: typing.SupportsInt | typing.SupportsIndex, last: typing.SupportsInt | typing.SupportsIndex, count: typing.SupportsInt | typing.SupportsIndex, error: str = 'max', time_scale: typing.SupportsFloat | typing.SupportsIndex = 1.0, table: str = 'gram') -> tuple[numpy.ndarray[tuple[int], numpy.dtype[numpy.int32]], float]:
    """
    -> (frames incl. both ends, selection error)
    """
def roberts_keyframes(points: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, dim)"], num_keyframes: typing.SupportsInt | typing.SupportsIndex, error: str = 'max', time_scale: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> tuple[numpy.ndarray[tuple[int], numpy.dtype[numpy.int32]], float]:
    """
    -> (frames incl. 0 and F - 1, selection error)
    """
def roberts_segment_error(points: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, dim)"], i: typing.SupportsInt | typing.SupportsIndex, j: typing.SupportsInt | typing.SupportsIndex, error: str = 'max', time_scale: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> float:
    ...
def roberts_selection_error(points: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, dim)"], frames: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], error: str = 'max', time_scale: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> float:
    ...
def role_names() -> list[str]:
    ...
def root_apexes(world: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 3)"], fps: typing.SupportsFloat | typing.SupportsIndex, height: typing.SupportsFloat | typing.SupportsIndex, hips: typing.SupportsInt | typing.SupportsIndex, first: typing.SupportsInt | typing.SupportsIndex, last: typing.SupportsInt | typing.SupportsIndex, contact_spans: collections.abc.Sequence[collections.abc.Sequence[tuple[typing.SupportsInt | typing.SupportsIndex, typing.SupportsInt | typing.SupportsIndex]]] = [], settings: dict[str, typing.Any] = {}) -> list[dict[str, typing.Any]]:
    ...
def schedule_id(schedule_text: str) -> str:
    ...
def segment_distances(interval: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 2)"], frames: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], curve: str, weights: typing.Annotated[numpy.typing.ArrayLike | None, numpy.float64, "(joints,)"] = None) -> list[float]:
    ...
def select_keyposes(positions: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 3)"], fps: typing.SupportsFloat | typing.SupportsIndex, settings: dict[str, typing.Any] = {}, fixed: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex] = []) -> dict[str, typing.Any]:
    ...
def select_keyposes_from_speed(speed: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames,)"], fps: typing.SupportsFloat | typing.SupportsIndex, settings: dict[str, typing.Any] = {}, fixed: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex] = []) -> dict[str, typing.Any]:
    ...
def setting_infos() -> list[dict[str, typing.Any]]:
    ...
def single_camera_plan(camera: dict[str, typing.Any], num_frames: typing.SupportsInt | typing.SupportsIndex, keyposes: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], fps: typing.SupportsFloat | typing.SupportsIndex) -> dict[str, typing.Any]:
    ...
def spacing_conditions(distances: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], segment: typing.SupportsInt | typing.SupportsIndex) -> tuple[bool, bool]:
    ...
def speed_distribution(positions: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 2 | 3)"], fps: typing.SupportsFloat | typing.SupportsIndex) -> numpy.ndarray[tuple[int], numpy.dtype[numpy.float64]]:
    """
    (F, J, 3|2) positions -> (F,) speed S(k).
    """
def torso_twist(positions: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 3)"], roles: RoleMap) -> numpy.typing.NDArray[numpy.float64]:
    ...
def two_bone_ik(root: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(3,)"], mid: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(3,)"], end: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(3,)"], target: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(3,)"], pole: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(3,)"]) -> dict[str, typing.Any]:
    ...
def validate_camera(camera: dict[str, typing.Any]) -> None:
    ...
def validate_contact_settings(settings: dict[str, typing.Any]) -> None:
    ...
def validate_cut_settings(settings: dict[str, typing.Any]) -> None:
    ...
def validate_keypose_settings(settings: dict[str, typing.Any]) -> None:
    ...
def validate_pose_edit_settings(settings: dict[str, typing.Any]) -> None:
    ...
def validate_view_settings(settings: dict[str, typing.Any]) -> None:
    ...
def view_score(analysis: ViewAnalysis, speed: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames,)"], view: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(3,)"], first: typing.SupportsInt | typing.SupportsIndex = 0, last: int | None = None) -> float:
    ...
def view_settings_defaults() -> dict[str, typing.Any]:
    ...
def write_bvh(motion: Motion, path: str) -> None:
    ...
def write_file_atomic(path: str, contents: str) -> None:
    ...
def write_file_text_atomic(path: str, text: str) -> None:
    ...
def write_gltf(drawings: Motion, schedule_text: str, path: str, mesh: bool = True, scale: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> None:
    ...
MORISHIMA_MAX_FRAMES: int = 8192
ROBERTS_MAX_FRAMES: int = 4096
