"""
MoNACA C++ core (private; use the monaca package)
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import typing
__all__: list[str] = ['Analysis', 'ContactSettings', 'Conversion', 'Curve2D', 'Curve3D', 'Cut', 'CutCamera', 'CutSettings', 'Defect', 'DefectSettings', 'Drawing', 'Extreme', 'ExtremeSettings', 'FastMotionResult', 'FastMotionSettings', 'InbetweenResult', 'InbetweenSettings', 'Interval', 'KeyposeCandidate', 'KeyposeSettings', 'MORISHIMA_MAX_FRAMES', 'Motion', 'PoseEditSettings', 'ROBERTS_MAX_FRAMES', 'RoleMap', 'Schedule', 'ScheduleDefect', 'Skeleton', 'Source', 'StageTime', 'TimingSettings', 'ViewAnalysis', 'ViewSettings', 'adjacent_ratio', 'analyse_views', 'apply_fast_motion', 'camera_defaults', 'character_height', 'choose_inbetweens', 'contact_spans', 'convert', 'count_inbetweens', 'detect_defects', 'detect_roles', 'detect_tpose_frame', 'downsample_frames', 'dtw_distance', 'edit_drawings', 'face_directions', 'face_directions_from_bone', 'fastest_frame', 'fit_camera', 'foot_contacts', 'format_bvh', 'format_gltf', 'gaussian_lowpass', 'imaginary_line', 'interval_speed', 'joint_displacements', 'joint_entropy', 'joint_weighting', 'joint_weights', 'key_out_frames', 'limb_extremes', 'limb_names', 'measure_inbetweens', 'morishima_inbetweens', 'morishima_objective', 'morishima_pose_distance', 'name_tokens', 'normalize_schedule', 'normalize_settings', 'optimal_view', 'parse_bvh', 'partition_even', 'partition_tsume', 'peak_prominences', 'plan_cuts', 'plan_interval_twist', 'project', 'read_bvh', 'read_gltf', 'read_schedule', 'rebuild_error', 'rebuild_trajectories', 'roberts_error_table', 'roberts_inbetweens', 'roberts_keyframes', 'roberts_segment_error', 'roberts_selection_error', 'role_names', 'root_apexes', 'schedule_id', 'segment_distances', 'select_keyposes', 'select_keyposes_from_speed', 'setting_infos', 'single_camera_plan', 'spacing_conditions', 'speed_distribution', 'torso_twist', 'two_bone_ik', 'validate_camera', 'view_score', 'write_bvh', 'write_file_atomic', 'write_file_text_atomic', 'write_gltf']
class KeyposeSettings:
    """
    Settings of key pose selection (keyposes.*, paper §4.1); times in seconds.
    """
    __hash__: typing.ClassVar[None] = None
    @staticmethod
    def field_names() -> list[str]:
        """
        The fields' names, in the settings table's order.
        """
    @staticmethod
    def setting_name(field: str) -> str:
        """
        The setting's name in the table, monaca.Settings and the JSON ("keyposes.window").
        """
    def __copy__(self) -> KeyposeSettings:
        ...
    def __deepcopy__(self, memo: dict[str, typing.Any]) -> KeyposeSettings:
        ...
    def __eq__(self, other: typing.Any) -> bool:
        """
        Equal when every field is.
        """
    def __getstate__(self) -> dict[str, typing.Any]:
        ...
    def __init__(self, *, count: int = -1, filter_sigma: float = 0.05, filter_edge: str = 'reflect', window: float = 1.0, min_separation: float = 0.25, depth_threshold: float = 0.03, tpose_guard: bool = True, tpose_ratio: float = 10.0) -> None:
        """
        Every field by keyword; the others keep their defaults. A name that is no field, or a value of the wrong type, raises SettingsError naming it; ranges are checked by validate().
        """
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: dict[str, typing.Any]) -> None:
        ...
    def replace(self, *, count: int = ..., filter_sigma: float = ..., filter_edge: str = ..., window: float = ..., min_separation: float = ..., depth_threshold: float = ..., tpose_guard: bool = ..., tpose_ratio: float = ...) -> KeyposeSettings:
        """
        A copy with the given fields changed (as dataclasses.replace); the fields not given keep this instance's values.
        """
    def to_dict(self) -> dict[str, typing.Any]:
        """
        The fields by name (choices as their names).
        """
    def validate(self) -> None:
        """
        Raises SettingsError naming the first setting outside its range, and the range.
        """
    @property
    def count(self) -> int:
        """
        automatic key poses besides the first and last frame; -1 = from the valley depths. Range [-1, 1e+06]. (paper §4.1)
        """
    @count.setter
    def count(self, arg1: typing.Any) -> None:
        ...
    @property
    def depth_threshold(self) -> float:
        """
        default count: candidates at least this deep, relative to the filtered speed's robust range. Range [0, 1]. (spec §3.1)
        """
    @depth_threshold.setter
    def depth_threshold(self, arg1: typing.Any) -> None:
        ...
    @property
    def filter_edge(self) -> str:
        """
        how the speed's low-pass extends the clip past its ends (scipy.ndimage's modes). (spec §3.1) One of 'reflect', 'nearest'.
        """
    @filter_edge.setter
    def filter_edge(self, arg1: typing.Any) -> None:
        ...
    @property
    def filter_sigma(self) -> float:
        """
        filter strength: sigma of the zero-phase Gaussian low-pass of the speed, seconds. Range [0, 2] s. (paper §4.1)
        """
    @filter_sigma.setter
    def filter_sigma(self, arg1: typing.Any) -> None:
        ...
    @property
    def min_separation(self) -> float:
        """
        minimum time between two key poses, seconds. Range [0, 10] s. (spec §3.1)
        """
    @min_separation.setter
    def min_separation(self, arg1: typing.Any) -> None:
        ...
    @property
    def tpose_guard(self) -> bool:
        """
        detect and exclude a synthetic T-pose first frame. (spec §3.1)
        """
    @tpose_guard.setter
    def tpose_guard(self, arg1: typing.Any) -> None:
        ...
    @property
    def tpose_ratio(self) -> float:
        """
        T-pose guard: frame-1 speed spike relative to the clip's 95th percentile. Range [2, 1e+06]. (spec §3.1)
        """
    @tpose_ratio.setter
    def tpose_ratio(self, arg1: typing.Any) -> None:
        ...
    @property
    def window(self) -> float:
        """
        valley-depth window +-W, seconds. Range [0.01, 10] s. (paper §4.1)
        """
    @window.setter
    def window(self, arg1: typing.Any) -> None:
        ...
class ExtremeSettings:
    """
    Settings of the extremes (keyposes.extremes, keyposes.extreme_prominence, …); prominences in character heights H, times in seconds.
    """
    __hash__: typing.ClassVar[None] = None
    @staticmethod
    def field_names() -> list[str]:
        """
        The fields' names, in the settings table's order.
        """
    @staticmethod
    def setting_name(field: str) -> str:
        """
        The setting's name in the table, monaca.Settings and the JSON ("keyposes.window").
        """
    def __copy__(self) -> ExtremeSettings:
        ...
    def __deepcopy__(self, memo: dict[str, typing.Any]) -> ExtremeSettings:
        ...
    def __eq__(self, other: typing.Any) -> bool:
        """
        Equal when every field is.
        """
    def __getstate__(self) -> dict[str, typing.Any]:
        ...
    def __init__(self, *, enabled: bool = True, prominence: float = 0.15, separation: float = 0.3, apex_prominence: float = 0.03, contact_keys: bool = False) -> None:
        """
        Every field by keyword; the others keep their defaults. A name that is no field, or a value of the wrong type, raises SettingsError naming it; ranges are checked by validate().
        """
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: dict[str, typing.Any]) -> None:
        ...
    def replace(self, *, enabled: bool = ..., prominence: float = ..., separation: float = ..., apex_prominence: float = ..., contact_keys: bool = ...) -> ExtremeSettings:
        """
        A copy with the given fields changed (as dataclasses.replace); the fields not given keep this instance's values.
        """
    def to_dict(self) -> dict[str, typing.Any]:
        """
        The fields by name (choices as their names).
        """
    def validate(self) -> None:
        """
        Raises SettingsError naming the first setting outside its range, and the range.
        """
    @property
    def apex_prominence(self) -> float:
        """
        jump apex: prominence of the hips' height with both feet off the ground, character heights. Range [0.001, 10] H. (issue 20)
        """
    @apex_prominence.setter
    def apex_prominence(self, arg1: typing.Any) -> None:
        ...
    @property
    def contact_keys(self) -> bool:
        """
        foot landings (contact starts) join the key poses. (issue 20)
        """
    @contact_keys.setter
    def contact_keys(self, arg1: typing.Any) -> None:
        ...
    @property
    def enabled(self) -> bool:
        """
        limb extremes (hand or foot farthest from the hips) and jump apexes join the key poses. (issue 20)
        """
    @enabled.setter
    def enabled(self, arg1: typing.Any) -> None:
        ...
    @property
    def prominence(self) -> float:
        """
        limb extreme: prominence of the hand's or foot's distance from the hips, character heights. Range [0.01, 10] H. (issue 20)
        """
    @prominence.setter
    def prominence(self, arg1: typing.Any) -> None:
        ...
    @property
    def separation(self) -> float:
        """
        limb extremes of one limb at least this far apart, seconds. Range [0, 10] s. (issue 20)
        """
    @separation.setter
    def separation(self, arg1: typing.Any) -> None:
        ...
class DefectSettings:
    """
    Settings of the capture-defect detection (defects.*).
    """
    __hash__: typing.ClassVar[None] = None
    @staticmethod
    def field_names() -> list[str]:
        """
        The fields' names, in the settings table's order.
        """
    @staticmethod
    def setting_name(field: str) -> str:
        """
        The setting's name in the table, monaca.Settings and the JSON ("keyposes.window").
        """
    def __copy__(self) -> DefectSettings:
        ...
    def __deepcopy__(self, memo: dict[str, typing.Any]) -> DefectSettings:
        ...
    def __eq__(self, other: typing.Any) -> bool:
        """
        Equal when every field is.
        """
    def __getstate__(self) -> dict[str, typing.Any]:
        ...
    def __init__(self, *, spikes: bool = True, seams: bool = True, frozen: bool = True, jump_mads: float = 10.0, jump_speed: float = 20.0, spike_max_duration: float = 0.1, frozen_min_duration: float = 0.1, frozen_tolerance: float = 1e-06) -> None:
        """
        Every field by keyword; the others keep their defaults. A name that is no field, or a value of the wrong type, raises SettingsError naming it; ranges are checked by validate().
        """
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: dict[str, typing.Any]) -> None:
        ...
    def replace(self, *, spikes: bool = ..., seams: bool = ..., frozen: bool = ..., jump_mads: float = ..., jump_speed: float = ..., spike_max_duration: float = ..., frozen_min_duration: float = ..., frozen_tolerance: float = ...) -> DefectSettings:
        """
        A copy with the given fields changed (as dataclasses.replace); the fields not given keep this instance's values.
        """
    def to_dict(self) -> dict[str, typing.Any]:
        """
        The fields by name (choices as their names).
        """
    def validate(self) -> None:
        """
        Raises SettingsError naming the first setting outside its range, and the range.
        """
    @property
    def frozen(self) -> bool:
        """
        detect frozen spans (a repeated pose) and hold one drawing over each. (issue 16)
        """
    @frozen.setter
    def frozen(self, arg1: typing.Any) -> None:
        ...
    @property
    def frozen_min_duration(self) -> float:
        """
        shortest frozen span, seconds. Range [0.01, 60] s. (issue 16)
        """
    @frozen_min_duration.setter
    def frozen_min_duration(self, arg1: typing.Any) -> None:
        ...
    @property
    def frozen_tolerance(self) -> float:
        """
        frozen: no joint moves more than this per working frame, character heights. Range [0, 0.01] H. (issue 16)
        """
    @frozen_tolerance.setter
    def frozen_tolerance(self, arg1: typing.Any) -> None:
        ...
    @property
    def jump_mads(self) -> float:
        """
        a jump: a joint's displacement this many robust deviations (1.4826 MAD) above its median. Range [1, 1e+06]. (issue 16)
        """
    @jump_mads.setter
    def jump_mads(self, arg1: typing.Any) -> None:
        ...
    @property
    def jump_speed(self) -> float:
        """
        a jump: and faster than this, character heights per second. Range [0.1, 1e+06] H/s. (issue 16)
        """
    @jump_speed.setter
    def jump_speed(self, arg1: typing.Any) -> None:
        ...
    @property
    def seams(self) -> bool:
        """
        detect seams of spliced takes (a jump, a synthetic T-pose) and convert each take on its own. (issue 16)
        """
    @seams.setter
    def seams(self, arg1: typing.Any) -> None:
        ...
    @property
    def spike_max_duration(self) -> float:
        """
        longest spike (a jump out and back), seconds. Range [0.005, 2] s. (issue 16)
        """
    @spike_max_duration.setter
    def spike_max_duration(self, arg1: typing.Any) -> None:
        ...
    @property
    def spikes(self) -> bool:
        """
        detect glitch frames and repair them by interpolation. (issue 16)
        """
    @spikes.setter
    def spikes(self, arg1: typing.Any) -> None:
        ...
class ContactSettings:
    """
    Settings of foot contact detection (contacts.*); distances in character heights H, times in seconds.
    """
    __hash__: typing.ClassVar[None] = None
    @staticmethod
    def field_names() -> list[str]:
        """
        The fields' names, in the settings table's order.
        """
    @staticmethod
    def setting_name(field: str) -> str:
        """
        The setting's name in the table, monaca.Settings and the JSON ("keyposes.window").
        """
    def __copy__(self) -> ContactSettings:
        ...
    def __deepcopy__(self, memo: dict[str, typing.Any]) -> ContactSettings:
        ...
    def __eq__(self, other: typing.Any) -> bool:
        """
        Equal when every field is.
        """
    def __getstate__(self) -> dict[str, typing.Any]:
        ...
    def __init__(self, *, speed_threshold: float = 0.2, height_tolerance: float = 0.1, low_percentile: float = 5.0, filter_sigma: float = 0.02, max_gap: float = 0.05, min_duration: float = 0.1) -> None:
        """
        Every field by keyword; the others keep their defaults. A name that is no field, or a value of the wrong type, raises SettingsError naming it; ranges are checked by validate().
        """
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: dict[str, typing.Any]) -> None:
        ...
    def replace(self, *, speed_threshold: float = ..., height_tolerance: float = ..., low_percentile: float = ..., filter_sigma: float = ..., max_gap: float = ..., min_duration: float = ...) -> ContactSettings:
        """
        A copy with the given fields changed (as dataclasses.replace); the fields not given keep this instance's values.
        """
    def to_dict(self) -> dict[str, typing.Any]:
        """
        The fields by name (choices as their names).
        """
    def validate(self) -> None:
        """
        Raises SettingsError naming the first setting outside its range, and the range.
        """
    @property
    def filter_sigma(self) -> float:
        """
        sigma of the low-pass of the foot speed before the threshold, seconds; 0 = none. Range [0, 1] s. (paper §6 (B))
        """
    @filter_sigma.setter
    def filter_sigma(self, arg1: typing.Any) -> None:
        ...
    @property
    def height_tolerance(self) -> float:
        """
        foot contact within this height above the foot's low level, character heights. Range [0, 1] H. (paper §6 (B))
        """
    @height_tolerance.setter
    def height_tolerance(self, arg1: typing.Any) -> None:
        ...
    @property
    def low_percentile(self) -> float:
        """
        the foot's low level: this percentile of its height over the usable frames. Range [0, 50] %. (paper §6 (B))
        """
    @low_percentile.setter
    def low_percentile(self, arg1: typing.Any) -> None:
        ...
    @property
    def max_gap(self) -> float:
        """
        gaps of at most this between two contact spans are filled, seconds. Range [0, 10] s. (paper §6 (B))
        """
    @max_gap.setter
    def max_gap(self, arg1: typing.Any) -> None:
        ...
    @property
    def min_duration(self) -> float:
        """
        shortest contact span kept, seconds. Range [0, 10] s. (paper §6 (B))
        """
    @min_duration.setter
    def min_duration(self, arg1: typing.Any) -> None:
        ...
    @property
    def speed_threshold(self) -> float:
        """
        foot contact below this speed, character heights per second. Range [0, 10] H/s. (paper §6 (B))
        """
    @speed_threshold.setter
    def speed_threshold(self, arg1: typing.Any) -> None:
        ...
class ViewSettings:
    """
    Settings of the automatic camera (view.*).
    """
    __hash__: typing.ClassVar[None] = None
    @staticmethod
    def field_names() -> list[str]:
        """
        The fields' names, in the settings table's order.
        """
    @staticmethod
    def setting_name(field: str) -> str:
        """
        The setting's name in the table, monaca.Settings and the JSON ("keyposes.window").
        """
    def __copy__(self) -> ViewSettings:
        ...
    def __deepcopy__(self, memo: dict[str, typing.Any]) -> ViewSettings:
        ...
    def __eq__(self, other: typing.Any) -> bool:
        """
        Equal when every field is.
        """
    def __getstate__(self) -> dict[str, typing.Any]:
        ...
    def __init__(self, *, fov_deg: float = 40.0, orthographic: bool = False, margin: float = 0.1) -> None:
        """
        Every field by keyword; the others keep their defaults. A name that is no field, or a value of the wrong type, raises SettingsError naming it; ranges are checked by validate().
        """
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: dict[str, typing.Any]) -> None:
        ...
    def replace(self, *, fov_deg: float = ..., orthographic: bool = ..., margin: float = ...) -> ViewSettings:
        """
        A copy with the given fields changed (as dataclasses.replace); the fields not given keep this instance's values.
        """
    def to_dict(self) -> dict[str, typing.Any]:
        """
        The fields by name (choices as their names).
        """
    def validate(self) -> None:
        """
        Raises SettingsError naming the first setting outside its range, and the range.
        """
    @property
    def fov_deg(self) -> float:
        """
        camera angle of view across the shorter side, degrees. Range [1, 170] deg. (paper §4.2)
        """
    @fov_deg.setter
    def fov_deg(self, arg1: typing.Any) -> None:
        ...
    @property
    def margin(self) -> float:
        """
        framing margin around the character, character heights. Range [0, 10] H. (paper §4.2)
        """
    @margin.setter
    def margin(self, arg1: typing.Any) -> None:
        ...
    @property
    def orthographic(self) -> bool:
        """
        orthographic instead of perspective projection. (paper §4.2)
        """
    @orthographic.setter
    def orthographic(self, arg1: typing.Any) -> None:
        ...
class CutSettings:
    """
    Settings of the cut planner (cuts.*).
    """
    __hash__: typing.ClassVar[None] = None
    @staticmethod
    def field_names() -> list[str]:
        """
        The fields' names, in the settings table's order.
        """
    @staticmethod
    def setting_name(field: str) -> str:
        """
        The setting's name in the table, monaca.Settings and the JSON ("keyposes.window").
        """
    def __copy__(self) -> CutSettings:
        ...
    def __deepcopy__(self, memo: dict[str, typing.Any]) -> CutSettings:
        ...
    def __eq__(self, other: typing.Any) -> bool:
        """
        Equal when every field is.
        """
    def __getstate__(self) -> dict[str, typing.Any]:
        ...
    def __init__(self, *, enabled: bool = True, min_angle_deg: float = 30.0, min_duration: float = 1.0) -> None:
        """
        Every field by keyword; the others keep their defaults. A name that is no field, or a value of the wrong type, raises SettingsError naming it; ranges are checked by validate().
        """
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: dict[str, typing.Any]) -> None:
        ...
    def replace(self, *, enabled: bool = ..., min_angle_deg: float = ..., min_duration: float = ...) -> CutSettings:
        """
        A copy with the given fields changed (as dataclasses.replace); the fields not given keep this instance's values.
        """
    def to_dict(self) -> dict[str, typing.Any]:
        """
        The fields by name (choices as their names).
        """
    def validate(self) -> None:
        """
        Raises SettingsError naming the first setting outside its range, and the range.
        """
    @property
    def enabled(self) -> bool:
        """
        plan cuts across viewpoints (Algorithm 3); off = one camera. (paper §5.5)
        """
    @enabled.setter
    def enabled(self, arg1: typing.Any) -> None:
        ...
    @property
    def min_angle_deg(self) -> float:
        """
        adjacent cuts differ by at least this, degrees. Range [0, 180] deg. (paper §5.5)
        """
    @min_angle_deg.setter
    def min_angle_deg(self, arg1: typing.Any) -> None:
        ...
    @property
    def min_duration(self) -> float:
        """
        shortest cut tau, seconds. Range [0, 3600] s. (paper §5.5)
        """
    @min_duration.setter
    def min_duration(self, arg1: typing.Any) -> None:
        ...
class InbetweenSettings:
    """
    Settings of the in-between stage (inbetweens.*, paper §5.1-5.3).
    """
    __hash__: typing.ClassVar[None] = None
    @staticmethod
    def field_names() -> list[str]:
        """
        The fields' names, in the settings table's order.
        """
    @staticmethod
    def setting_name(field: str) -> str:
        """
        The setting's name in the table, monaca.Settings and the JSON ("keyposes.window").
        """
    def __copy__(self) -> InbetweenSettings:
        ...
    def __deepcopy__(self, memo: dict[str, typing.Any]) -> InbetweenSettings:
        ...
    def __eq__(self, other: typing.Any) -> bool:
        """
        Equal when every field is.
        """
    def __getstate__(self) -> dict[str, typing.Any]:
        ...
    def __init__(self, *, curve: str = 'catmull_rom', spacing: str = 'tsume', count: int = -1, dtw_threshold: float = 0.005, dtw_window: int = 0, max_adjacent_ratio: float = 3.0, still_threshold: float = 0.001, even_tolerance: float = 0.1) -> None:
        """
        Every field by keyword; the others keep their defaults. A name that is no field, or a value of the wrong type, raises SettingsError naming it; ranges are checked by validate().
        """
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: dict[str, typing.Any]) -> None:
        ...
    def replace(self, *, curve: str = ..., spacing: str = ..., count: int = ..., dtw_threshold: float = ..., dtw_window: int = ..., max_adjacent_ratio: float = ..., still_threshold: float = ..., even_tolerance: float = ...) -> InbetweenSettings:
        """
        A copy with the given fields changed (as dataclasses.replace); the fields not given keep this instance's values.
        """
    def to_dict(self) -> dict[str, typing.Any]:
        """
        The fields by name (choices as their names).
        """
    def validate(self) -> None:
        """
        Raises SettingsError naming the first setting outside its range, and the range.
        """
    @property
    def count(self) -> int:
        """
        in-betweens per key interval; -1 = automatic by the DTW threshold. Range [-1, 100000]. (spec §3.5)
        """
    @count.setter
    def count(self, arg1: typing.Any) -> None:
        ...
    @property
    def curve(self) -> str:
        """
        trajectory curve through the chosen frames (paper §5.1). (paper §5.1) One of 'natural_cubic', 'catmull_rom', 'linear'.
        """
    @curve.setter
    def curve(self, arg1: typing.Any) -> None:
        ...
    @property
    def dtw_threshold(self) -> float:
        """
        automatic count: add in-betweens until the DTW error is below this, character heights. Range [1e-06, 1] H. (spec §3.5)
        """
    @dtw_threshold.setter
    def dtw_threshold(self, arg1: typing.Any) -> None:
        ...
    @property
    def dtw_window(self) -> int:
        """
        automatic count: Sakoe-Chiba band of the DTW, frames; 0 = exact. Range [0, 100000] frames. (spec §3.5)
        """
    @dtw_window.setter
    def dtw_window(self, arg1: typing.Any) -> None:
        ...
    @property
    def even_tolerance(self) -> float:
        """
        even spacing: segments count as equal when max D <= (1 + this) min D. Range [0.001, 1]. (spec §3.5)
        """
    @even_tolerance.setter
    def even_tolerance(self, arg1: typing.Any) -> None:
        ...
    @property
    def max_adjacent_ratio(self) -> float:
        """
        Eq. (2) 'not extreme': largest ratio of adjacent segment distances. Range [1, 1000]. (paper §5.2 Eq. (2))
        """
    @max_adjacent_ratio.setter
    def max_adjacent_ratio(self, arg1: typing.Any) -> None:
        ...
    @property
    def spacing(self) -> str:
        """
        tsume-wari (tight near the keys) or kin-tou-wari (even). (paper §5.2) One of 'tsume', 'even'.
        """
    @spacing.setter
    def spacing(self, arg1: typing.Any) -> None:
        ...
    @property
    def still_threshold(self) -> float:
        """
        an interval whose every joint's 2D path is at most this is still (no in-between), character heights. Range [0, 1] H. (spec §3.5)
        """
    @still_threshold.setter
    def still_threshold(self, arg1: typing.Any) -> None:
        ...
class FastMotionSettings:
    """
    Settings of the fast-motion techniques (fast.*, paper §5.3).
    """
    __hash__: typing.ClassVar[None] = None
    @staticmethod
    def field_names() -> list[str]:
        """
        The fields' names, in the settings table's order.
        """
    @staticmethod
    def setting_name(field: str) -> str:
        """
        The setting's name in the table, monaca.Settings and the JSON ("keyposes.window").
        """
    def __copy__(self) -> FastMotionSettings:
        ...
    def __deepcopy__(self, memo: dict[str, typing.Any]) -> FastMotionSettings:
        ...
    def __eq__(self, other: typing.Any) -> bool:
        """
        Equal when every field is.
        """
    def __getstate__(self) -> dict[str, typing.Any]:
        ...
    def __init__(self, *, enabled: bool = True, threshold: float = 0.75, min_speed: float = 1.5, omission: float = 0.5, obake: int = 1) -> None:
        """
        Every field by keyword; the others keep their defaults. A name that is no field, or a value of the wrong type, raises SettingsError naming it; ranges are checked by validate().
        """
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: dict[str, typing.Any]) -> None:
        ...
    def replace(self, *, enabled: bool = ..., threshold: float = ..., min_speed: float = ..., omission: float = ..., obake: int = ...) -> FastMotionSettings:
        """
        A copy with the given fields changed (as dataclasses.replace); the fields not given keep this instance's values.
        """
    def to_dict(self) -> dict[str, typing.Any]:
        """
        The fields by name (choices as their names).
        """
    def validate(self) -> None:
        """
        Raises SettingsError naming the first setting outside its range, and the range.
        """
    @property
    def enabled(self) -> bool:
        """
        fast-motion techniques: omission, obake, tame/tsume (§5.3). (paper §5.3)
        """
    @enabled.setter
    def enabled(self, arg1: typing.Any) -> None:
        ...
    @property
    def min_speed(self) -> float:
        """
        fast interval: peak speed at least this, heights per second. Range [0, 1000] H/s. (paper §5.3)
        """
    @min_speed.setter
    def min_speed(self, arg1: typing.Any) -> None:
        ...
    @property
    def obake(self) -> int:
        """
        obake (ghost) drawings per omitted span. Range [0, 4] drawings. (paper §5.3)
        """
    @obake.setter
    def obake(self, arg1: typing.Any) -> None:
        ...
    @property
    def omission(self) -> float:
        """
        Eq. (3): the omitted segment's share of the distance exceeds this. Range [0, 0.999]. (paper §5.3 Eq. (3))
        """
    @omission.setter
    def omission(self, arg1: typing.Any) -> None:
        ...
    @property
    def threshold(self) -> float:
        """
        fast interval: peak speed at least this share of the clip's 99th-percentile speed. Range [0, 1]. (paper §5.3)
        """
    @threshold.setter
    def threshold(self, arg1: typing.Any) -> None:
        ...
class TimingSettings:
    """
    Settings of the koma timing (timing.*, spec §3.7): the output rate, the koma per drawing and the holds.
    """
    __hash__: typing.ClassVar[None] = None
    @staticmethod
    def field_names() -> list[str]:
        """
        The fields' names, in the settings table's order.
        """
    @staticmethod
    def setting_name(field: str) -> str:
        """
        The setting's name in the table, monaca.Settings and the JSON ("keyposes.window").
        """
    def __copy__(self) -> TimingSettings:
        ...
    def __deepcopy__(self, memo: dict[str, typing.Any]) -> TimingSettings:
        ...
    def __eq__(self, other: typing.Any) -> bool:
        """
        Equal when every field is.
        """
    def __getstate__(self) -> dict[str, typing.Any]:
        ...
    def __init__(self, *, fps_out: float = 24.0, koma: int = 3, hold: str = 'start', obake_hold: int = 0, extreme_hold: int = 2) -> None:
        """
        Every field by keyword; the others keep their defaults. A name that is no field, or a value of the wrong type, raises SettingsError naming it; ranges are checked by validate().
        """
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: dict[str, typing.Any]) -> None:
        ...
    def replace(self, *, fps_out: float = ..., koma: int = ..., hold: str = ..., obake_hold: int = ..., extreme_hold: int = ...) -> TimingSettings:
        """
        A copy with the given fields changed (as dataclasses.replace); the fields not given keep this instance's values.
        """
    def to_dict(self) -> dict[str, typing.Any]:
        """
        The fields by name (choices as their names).
        """
    def validate(self) -> None:
        """
        Raises SettingsError naming the first setting outside its range, and the range.
        """
    @property
    def extreme_hold(self) -> int:
        """
        koma slots an extreme key is held at least. Range [1, 8] koma. (issue 20)
        """
    @extreme_hold.setter
    def extreme_hold(self, arg1: typing.Any) -> None:
        ...
    @property
    def fps_out(self) -> float:
        """
        output frame rate. Range [1, 240] fps. (paper §3)
        """
    @fps_out.setter
    def fps_out(self, arg1: typing.Any) -> None:
        ...
    @property
    def hold(self) -> str:
        """
        where spare slots of an interval go. (spec §3.7) One of 'start', 'end', 'split', 'source_time'.
        """
    @hold.setter
    def hold(self, arg1: typing.Any) -> None:
        ...
    @property
    def koma(self) -> int:
        """
        frames per drawing (koma-uchi); 3 as in the paper. Range [1, 4] frames. (paper §3)
        """
    @koma.setter
    def koma(self, arg1: typing.Any) -> None:
        ...
    @property
    def obake_hold(self) -> int:
        """
        frames an obake is shown; 0 = one koma. Range [0, 4] frames. (spec §3.7)
        """
    @obake_hold.setter
    def obake_hold(self, arg1: typing.Any) -> None:
        ...
class PoseEditSettings:
    """
    Settings of pose editing (pose_edit.*, paper §5.4), each switchable per interval with monaca.pose_edit.PoseEditOverride.
    """
    __hash__: typing.ClassVar[None] = None
    @staticmethod
    def field_names() -> list[str]:
        """
        The fields' names, in the settings table's order.
        """
    @staticmethod
    def setting_name(field: str) -> str:
        """
        The setting's name in the table, monaca.Settings and the JSON ("keyposes.window").
        """
    def __copy__(self) -> PoseEditSettings:
        ...
    def __deepcopy__(self, memo: dict[str, typing.Any]) -> PoseEditSettings:
        ...
    def __eq__(self, other: typing.Any) -> bool:
        """
        Equal when every field is.
        """
    def __getstate__(self) -> dict[str, typing.Any]:
        ...
    def __init__(self, *, twist_omission: bool = True, twist_threshold_deg: float = 15.0, max_deviation_deg: float = 0.0, hand_pinning: bool = True, foot_pinning: bool = True) -> None:
        """
        Every field by keyword; the others keep their defaults. A name that is no field, or a value of the wrong type, raises SettingsError naming it; ranges are checked by validate().
        """
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: dict[str, typing.Any]) -> None:
        ...
    def replace(self, *, twist_omission: bool = ..., twist_threshold_deg: float = ..., max_deviation_deg: float = ..., hand_pinning: bool = ..., foot_pinning: bool = ...) -> PoseEditSettings:
        """
        A copy with the given fields changed (as dataclasses.replace); the fields not given keep this instance's values.
        """
    def to_dict(self) -> dict[str, typing.Any]:
        """
        The fields by name (choices as their names).
        """
    def validate(self) -> None:
        """
        Raises SettingsError naming the first setting outside its range, and the range.
        """
    @property
    def foot_pinning(self) -> bool:
        """
        IK: ankles back, feet in contact pinned. (paper §5.4)
        """
    @foot_pinning.setter
    def foot_pinning(self, arg1: typing.Any) -> None:
        ...
    @property
    def hand_pinning(self) -> bool:
        """
        IK: wrists back to their original positions. (paper §5.4)
        """
    @hand_pinning.setter
    def hand_pinning(self, arg1: typing.Any) -> None:
        ...
    @property
    def max_deviation_deg(self) -> float:
        """
        largest twist change of an in-between from its own, degrees; 0 = phi, 180 = no bound. Range [0, 180] deg. (paper §5.4)
        """
    @max_deviation_deg.setter
    def max_deviation_deg(self, arg1: typing.Any) -> None:
        ...
    @property
    def twist_omission(self) -> bool:
        """
        remove minute torso twists (§5.4). (paper §5.4)
        """
    @twist_omission.setter
    def twist_omission(self, arg1: typing.Any) -> None:
        ...
    @property
    def twist_threshold_deg(self) -> float:
        """
        phi: twist changes below this are minute, degrees. Range [0, 180] deg. (paper §5.4)
        """
    @twist_threshold_deg.setter
    def twist_threshold_deg(self, arg1: typing.Any) -> None:
        ...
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
class Drawing:
    """
    One drawing on the output timeline: shown on out_frame .. out_end - 1.
    """
    def __eq__(self, other: typing.Any) -> bool:
        """
        Equal when every field is.
        """
    def __hash__(self) -> int:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def cut(self) -> int:
        """
        its cut
        """
    @property
    def hold(self) -> int:
        """
        output frames it is shown
        """
    @property
    def interval(self) -> int:
        """
        its key interval (a key: the interval it starts)
        """
    @property
    def out_end(self) -> int:
        """
        one past the last output frame showing it
        """
    @property
    def out_frame(self) -> int:
        """
        first output frame showing it
        """
    @property
    def role(self) -> str:
        """
        "key", "inbetween" or "obake"
        """
    @property
    def source_frame(self) -> int:
        """
        the source pose, working-rate frame
        """
class Interval:
    """
    One key interval [start, end] (source frames of two keys).
    """
    def __eq__(self, other: typing.Any) -> bool:
        """
        Equal when every field is.
        """
    def __hash__(self) -> int:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def count_capped(self) -> bool:
        """
        the automatic count was stopped by the koma slots
        """
    @property
    def curve(self) -> str:
        ...
    @property
    def end(self) -> int:
        ...
    @property
    def fast(self) -> bool:
        ...
    @property
    def hold(self) -> str:
        ...
    @property
    def inbetweens(self) -> tuple[int, ...]:
        """
        source frames, increasing, inside (start, end)
        """
    @property
    def koma(self) -> int:
        ...
    @property
    def obake(self) -> tuple[int, ...]:
        """
        source frames of the ghost drawings, inside the omitted span
        """
    @property
    def omitted(self) -> tuple[int, int] | None:
        """
        the omitted span (first, last) of a fast interval, or None
        """
    @property
    def relaxation(self) -> str:
        """
        why fewer were placed: "none", "fewer", "budget" or "free_allocation"
        """
    @property
    def requested(self) -> int:
        """
        in-betweens asked for (fixed, or the automatic count's)
        """
    @property
    def spacing(self) -> str:
        """
        "tsume" | "even" (or a baseline's name)
        """
    @property
    def start(self) -> int:
        ...
class CutCamera:
    """
    A cut's camera (world units, Y up), as the schedule file holds it.
    """
    def __eq__(self, other: typing.Any) -> bool:
        """
        Equal when every field is.
        """
    def __hash__(self) -> int:
        ...
    def __repr__(self) -> str:
        ...
    def to_dict(self) -> dict[str, typing.Any]:
        """
        As the schedule file's "camera" (lists of floats): what monaca.view.project takes.
        """
    @property
    def fov_deg(self) -> float:
        ...
    @property
    def ortho_scale(self) -> float:
        ...
    @property
    def orthographic(self) -> bool:
        ...
    @property
    def position(self) -> tuple[float, float, float]:
        ...
    @property
    def target(self) -> tuple[float, float, float]:
        ...
    @property
    def up(self) -> tuple[float, float, float]:
        ...
class Cut:
    """
    A cut on the output frames [out_start, out_end) and its camera.
    """
    def __eq__(self, other: typing.Any) -> bool:
        """
        Equal when every field is.
        """
    def __hash__(self) -> int:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def camera(self) -> CutCamera:
        ...
    @property
    def out_end(self) -> int:
        ...
    @property
    def out_start(self) -> int:
        ...
class Source:
    """
    The source the schedule was made from.
    """
    def __eq__(self, other: typing.Any) -> bool:
        """
        Equal when every field is.
        """
    def __hash__(self) -> int:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def file_fps(self) -> float:
        ...
    @property
    def file_frames(self) -> int:
        ...
    @property
    def first_frame(self) -> int:
        """
        1 when a synthetic T-pose frame 0 was excluded
        """
    @property
    def fps(self) -> float:
        """
        the working rate every source frame counts at
        """
    @property
    def height(self) -> float:
        """
        the character height H
        """
    @property
    def num_frames(self) -> int:
        """
        at the working rate
        """
    @property
    def path(self) -> str:
        ...
class ScheduleDefect:
    """
    A capture defect the conversion found (spec §6 defects): kind "spike", "seam", "tpose" or "frozen"; frames (first, last) at the working rate; action "repaired", "split", "excluded" or "held".
    """
    def __eq__(self, other: typing.Any) -> bool:
        """
        Equal when every field is.
        """
    def __hash__(self) -> int:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def action(self) -> str:
        ...
    @property
    def frames(self) -> tuple[int, int]:
        ...
    @property
    def kind(self) -> str:
        ...
class Schedule:
    """
    Which source pose is drawn at which output frame, for how long (spec §6): the schedule file field for field. Frames in keyposes and intervals count at source.fps (the working rate), out_frame at fps_out.
    """
    __hash__: typing.ClassVar[None] = None
    @staticmethod
    def from_json(text: str, source_name: str = '<string>') -> Schedule:
        """
        Parses and validates schedule JSON (ParseError naming the field and line).
        """
    def __eq__(self, other: typing.Any) -> bool:
        """
        Equal when the files' texts are.
        """
    def __getstate__(self) -> str:
        ...
    def __setstate__(self, arg0: str) -> None:
        ...
    def drawing_at(self, out_frame: int) -> Drawing:
        """
        The drawing shown at an output frame (IndexError outside the output).
        """
    def source_frames(self) -> list[int]:
        """
        The source frame shown at every output frame.
        """
    def to_dict(self) -> dict[str, typing.Any]:
        """
        The schedule file's JSON as plain Python values.
        """
    def to_json(self) -> str:
        """
        The schedule file's text, in the core's canonical layout (validated).
        """
    @property
    def cuts(self) -> tuple[Cut, ...]:
        ...
    @property
    def defects(self) -> tuple[ScheduleDefect, ...]:
        ...
    @property
    def drawings(self) -> tuple[Drawing, ...]:
        ...
    @property
    def fps_out(self) -> float:
        ...
    @property
    def intervals(self) -> tuple[Interval, ...]:
        ...
    @property
    def keyposes(self) -> tuple[int, ...]:
        ...
    @property
    def keyposes_kind(self) -> tuple[str, ...]:
        """
        per key pose: "valley", "extreme", "fixed" or "contact" (empty in older files)
        """
    @property
    def method(self) -> str:
        ...
    @property
    def notices(self) -> tuple[str, ...]:
        ...
    @property
    def num_out_frames(self) -> int:
        """
        output length in frames: the end of the last drawing
        """
    @property
    def settings(self) -> dict[str, typing.Any]:
        """
        every setting the conversion used (a dict: edits are written by to_json)
        """
    @property
    def source(self) -> Source:
        ...
    @property
    def takes(self) -> tuple[tuple[int, int], ...]:
        """
        the takes the clip was converted as, (first, last)
        """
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
    def set_cut_plan(self, plan_json: str) -> None:
        """
        The plan's JSON list of {"first_frame", "camera"}; '[]' for the automatic cuts again.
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
    def schedule(self) -> typing.Any:
        """
        The schedule as far as the stages run so far fill it (a copy).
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
def contact_spans(in_contact: collections.abc.Sequence[bool], max_gap_frames: typing.SupportsInt | typing.SupportsIndex, min_frames: typing.SupportsInt | typing.SupportsIndex) -> list[tuple[int, int]]:
    ...
def convert(motion: typing.Any, settings_json: str = '{}', source_path: str = '', threads: typing.SupportsInt | typing.SupportsIndex = 0) -> dict[str, typing.Any]:
    ...
def count_inbetweens(interval: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 2)"], max_count: typing.SupportsInt | typing.SupportsIndex, settings: InbetweenSettings, weights: typing.Annotated[numpy.typing.ArrayLike | None, numpy.float64, "(joints,)"] = None, fastest: typing.SupportsInt | typing.SupportsIndex = -1) -> tuple[int, float, bool, bool]:
    ...
def detect_defects(motion: Motion, world: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 3)"], height: typing.SupportsFloat | typing.SupportsIndex, settings: DefectSettings = ..., first_frame: typing.SupportsInt | typing.SupportsIndex = 0) -> dict[str, typing.Any]:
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
def edit_drawings(motion: Motion, roles: RoleMap, drawings: collections.abc.Sequence[tuple[typing.SupportsInt | typing.SupportsIndex, typing.SupportsInt | typing.SupportsIndex, bool]], foot_contacts: list[list[tuple[int, int]]], settings: PoseEditSettings, per_interval: list[dict[str, typing.Any]], fps: typing.SupportsFloat | typing.SupportsIndex) -> dict[str, typing.Any]:
    ...
def face_directions(positions: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 3)"], roles: RoleMap) -> numpy.ndarray[tuple[int, typing.Literal[3]], numpy.dtype[numpy.float64]]:
    ...
def face_directions_from_bone(world_rotations: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 4)"], joint: typing.SupportsInt | typing.SupportsIndex, axis: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(3,)"]) -> numpy.ndarray[tuple[int, typing.Literal[3]], numpy.dtype[numpy.float64]]:
    ...
def fastest_frame(interval: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 2)"]) -> int:
    ...
def fit_camera(positions: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 3)"], roles: RoleMap, view: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(3,)"], height: typing.SupportsFloat | typing.SupportsIndex, first: typing.SupportsInt | typing.SupportsIndex = 0, last: int | None = None, settings: ViewSettings = ...) -> dict[str, typing.Any]:
    ...
def foot_contacts(positions: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 3)"], fps: typing.SupportsFloat | typing.SupportsIndex, height: typing.SupportsFloat | typing.SupportsIndex, feet: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], settings: ContactSettings = ..., first_usable_frame: typing.SupportsInt | typing.SupportsIndex = 0) -> list[dict[str, typing.Any]]:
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
def limb_extremes(world: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 3)"], fps: typing.SupportsFloat | typing.SupportsIndex, height: typing.SupportsFloat | typing.SupportsIndex, limbs: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], hips: typing.SupportsInt | typing.SupportsIndex, first: typing.SupportsInt | typing.SupportsIndex, last: typing.SupportsInt | typing.SupportsIndex, settings: ExtremeSettings = ...) -> list[dict[str, typing.Any]]:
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
def plan_cuts(positions: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 3)"], roles: RoleMap, speed: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames,)"], keyposes: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], fps: typing.SupportsFloat | typing.SupportsIndex, height: typing.SupportsFloat | typing.SupportsIndex, cuts: CutSettings = ..., view: ViewSettings = ..., face_directions: typing.Annotated[numpy.typing.ArrayLike | None, numpy.float64, "(frames, 3)"] = None) -> dict[str, typing.Any]:
    ...
def plan_interval_twist(twist: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], threshold_deg: typing.SupportsFloat | typing.SupportsIndex, max_deviation_deg: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> dict[str, typing.Any]:
    ...
def project(positions: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 3)"], camera: dict[str, typing.Any], height: typing.SupportsFloat | typing.SupportsIndex) -> numpy.ndarray[tuple[int, int, typing.Literal[2]], numpy.dtype[numpy.float64]]:
    """
    (F, J, 3) world positions -> (F, J, 2) in units of H.
    """
def read_bvh(path: str, convention: str = 'auto') -> Motion:
    ...
def read_gltf(path: str, fps: typing.SupportsFloat | typing.SupportsIndex = 0.0, skin: typing.SupportsInt | typing.SupportsIndex = 0, animation: typing.SupportsInt | typing.SupportsIndex = 0) -> Motion:
    ...
def read_schedule(path: str) -> Schedule:
    """
    Reads and validates a schedule file.
    """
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
def root_apexes(world: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 3)"], fps: typing.SupportsFloat | typing.SupportsIndex, height: typing.SupportsFloat | typing.SupportsIndex, hips: typing.SupportsInt | typing.SupportsIndex, first: typing.SupportsInt | typing.SupportsIndex, last: typing.SupportsInt | typing.SupportsIndex, contact_spans: collections.abc.Sequence[collections.abc.Sequence[tuple[typing.SupportsInt | typing.SupportsIndex, typing.SupportsInt | typing.SupportsIndex]]] = [], settings: ExtremeSettings = ...) -> list[dict[str, typing.Any]]:
    ...
def schedule_id(schedule_text: str) -> str:
    ...
def segment_distances(interval: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 2)"], frames: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], curve: str, weights: typing.Annotated[numpy.typing.ArrayLike | None, numpy.float64, "(joints,)"] = None) -> list[float]:
    ...
def select_keyposes(positions: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames, joints, 3)"], fps: typing.SupportsFloat | typing.SupportsIndex, settings: KeyposeSettings = ..., fixed: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex] = []) -> dict[str, typing.Any]:
    ...
def select_keyposes_from_speed(speed: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames,)"], fps: typing.SupportsFloat | typing.SupportsIndex, settings: KeyposeSettings = ..., fixed: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex] = []) -> dict[str, typing.Any]:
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
def view_score(analysis: ViewAnalysis, speed: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(frames,)"], view: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "(3,)"], first: typing.SupportsInt | typing.SupportsIndex = 0, last: int | None = None) -> float:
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
