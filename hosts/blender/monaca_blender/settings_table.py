"""The settings the panel shows, by the core's dotted names (bpy-free).

The core keeps one table of every scalar setting (``cpp/src/settings.cpp``,
``setting_infos()``): dotted name, type, default, range, help. The add-on builds its
properties from that table when the installed ``monaca`` exposes it, so a name, default
and range read the same in Blender, on the command line and in the schedule file.
``FALLBACK`` is the same table written out (used when the package does not expose it, and
to lay out the panel before the package is found); tests compare the two.

Values travel to the core as the nested settings JSON of the schedule file
(``{"timing": {"koma": 3}, "keyposes": {"frames": [...]}, "camera": {...},
"roles": {...}, "intervals": [...]}``), see :func:`settings_json`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Dict, Iterable, Mapping, Optional, Sequence, Tuple


@dataclass(frozen=True)
class SettingInfo:
    name: str            # dotted: "timing.koma"
    type: str            # "float" | "int" | "bool" | "choice"
    default: Any
    min: float = 0.0
    max: float = 0.0
    choices: Tuple[str, ...] = ()
    help: str = ""

    @property
    def prop(self) -> str:
        """The Blender property identifier: dots become underscores (``timing_koma``)."""
        return prop_name(self.name)


def prop_name(dotted: str) -> str:
    return dotted.replace(".", "_")


def _f(name, default, lo, hi, help_):
    return SettingInfo(name, "float", float(default), float(lo), float(hi), (), help_)


def _i(name, default, lo, hi, help_):
    return SettingInfo(name, "int", int(default), float(lo), float(hi), (), help_)


def _b(name, default, help_):
    return SettingInfo(name, "bool", bool(default), 0.0, 1.0, (), help_)


def _c(name, default, choices, help_):
    return SettingInfo(name, "choice", str(default), 0.0, 0.0, tuple(choices), help_)


#: The core's table (cpp/src/settings.cpp) with the defaults of the core's structs.
FALLBACK: Tuple[SettingInfo, ...] = (
    _f("analysis.fps", 120, 10, 1000,
       "working frame rate of the analysis; clips are resampled to it (the paper: 120)"),
    _c("method", "monaca", ("monaca", "ds", "morishima", "roberts"),
       "in-between method: MoNACA or a baseline of the paper's §7"),
    _i("keyposes.count", -1, -1, 100000,
       "automatic key poses besides the first and last frame; -1 = from the valley depths"),
    _f("keyposes.filter_sigma", 0.05, 0, 2,
       "filter strength: sigma of the zero-phase Gaussian low-pass of the speed, seconds"),
    _f("keyposes.window", 1.0, 0.01, 10, "valley-depth window +-W, seconds"),
    _f("keyposes.min_separation", 0.25, 0, 10, "minimum time between two key poses, seconds"),
    _f("keyposes.depth_threshold", 0.03, 0, 1,
       "default count: candidates at least this deep, relative to the filtered speed's robust range"),
    _b("keyposes.tpose_guard", True, "detect and exclude a synthetic T-pose first frame"),
    _f("keyposes.tpose_ratio", 10, 2, 1e6,
       "T-pose guard: frame-1 speed spike relative to the clip's 95th percentile"),
    _b("keyposes.extremes", True,
       "limb extremes (hand or foot farthest from the hips) and jump apexes join the key poses"),
    _f("keyposes.extreme_prominence", 0.15, 0.01, 10,
       "limb extreme: prominence of the hand's or foot's distance from the hips, character heights"),
    _f("keyposes.extreme_separation", 0.3, 0, 10, "limb extremes of one limb at least this far apart, seconds"),
    _f("keyposes.apex_prominence", 0.03, 0.001, 10,
       "jump apex: prominence of the hips' height with both feet off the ground, character heights"),
    _b("keyposes.contact_keys", False, "foot landings (contact starts) join the key poses"),
    _b("defects.spikes", True, "detect glitch frames and repair them by interpolation"),
    _b("defects.seams", True,
       "detect seams of spliced takes (a jump, a synthetic T-pose) and convert each take on its own"),
    _b("defects.frozen", True, "detect frozen spans (a repeated pose) and hold one drawing over each"),
    _f("defects.jump_mads", 10, 1, 1e6,
       "a jump: a joint's displacement this many robust deviations (1.4826 MAD) above its median"),
    _f("defects.jump_speed", 20, 0.1, 1e6, "a jump: and faster than this, character heights per second"),
    _f("defects.spike_max_duration", 0.1, 0.005, 2, "longest spike (a jump out and back), seconds"),
    _f("defects.frozen_min_duration", 0.1, 0.01, 60, "shortest frozen span, seconds"),
    _f("defects.frozen_tolerance", 1e-6, 0, 0.01,
       "frozen: no joint moves more than this per working frame, character heights"),
    _f("contacts.speed_threshold", 0.2, 0, 10,
       "foot contact below this speed, character heights per second"),
    _f("contacts.height_tolerance", 0.1, 0, 1,
       "foot contact within this height above the foot's low level, character heights"),
    _f("contacts.min_duration", 0.1, 0, 10, "shortest contact span kept, seconds"),
    _f("view.fov_deg", 40, 1, 170, "camera angle of view across the shorter side, degrees"),
    _b("view.orthographic", False, "orthographic instead of perspective projection"),
    _f("view.margin", 0.1, 0, 10, "framing margin around the character, character heights"),
    _b("cuts.enabled", True, "plan cuts across viewpoints (Algorithm 3); off = one camera"),
    _f("cuts.min_angle_deg", 30, 0, 180, "adjacent cuts differ by at least this, degrees"),
    _f("cuts.min_duration", 1.0, 0, 3600, "shortest cut tau, seconds"),
    _c("inbetweens.curve", "catmull_rom", ("natural_cubic", "catmull_rom", "linear"),
       "trajectory curve through the chosen frames (paper §5.1)"),
    _c("inbetweens.spacing", "tsume", ("tsume", "even"),
       "tsume-wari (tight near the keys) or kin-tou-wari (even)"),
    _i("inbetweens.count", -1, -1, 100000,
       "in-betweens per key interval; -1 = automatic by the DTW threshold"),
    _f("inbetweens.dtw_threshold", 0.005, 1e-6, 1,
       "automatic count: add in-betweens until the DTW error is below this, character heights"),
    _f("inbetweens.max_adjacent_ratio", 3.0, 1, 1000,
       "Eq. (2) 'not extreme': largest ratio of adjacent segment distances"),
    _b("fast.enabled", True, "fast-motion techniques: omission, obake, tame/tsume (§5.3)"),
    _f("fast.threshold", 0.75, 0, 1, "fast interval: peak speed at least this share of the clip's 99th-percentile speed"),
    _f("fast.min_speed", 1.5, 0, 1000, "fast interval: peak speed at least this, heights per second"),
    _f("fast.omission", 0.5, 0, 0.999, "Eq. (3): the omitted segment's share of the distance exceeds this"),
    _i("fast.obake", 1, 0, 4, "obake (ghost) drawings per omitted span"),
    _f("timing.fps_out", 24, 1, 240, "output frame rate"),
    _i("timing.koma", 3, 1, 4, "frames per drawing (koma-uchi); 3 as in the paper"),
    _c("timing.hold", "start", ("start", "end", "split", "source_time"),
       "where spare slots of an interval go"),
    _i("timing.obake_hold", 0, 0, 4, "frames an obake is shown; 0 = one koma"),
    _i("timing.extreme_hold", 2, 1, 8, "koma slots an extreme key is held at least"),
    _b("pose_edit.twist_omission", True, "remove minute torso twists (§5.4)"),
    _f("pose_edit.twist_threshold_deg", 15, 0, 180, "phi: twist changes below this are minute, degrees"),
    _f("pose_edit.max_deviation_deg", 0, 0, 180,
       "largest twist change of an in-between from its own, degrees; 0 = phi, 180 = no bound"),
    _b("pose_edit.hand_pinning", True, "IK: wrists back to their original positions"),
    _b("pose_edit.foot_pinning", True, "IK: ankles back, feet in contact pinned"),
)

#: Fields of a per-interval override (``Settings.intervals[]``), besides ``interval``: the
#: dotted setting whose type, range and choices it takes.
OVERRIDE_FIELDS: Tuple[Tuple[str, str], ...] = (
    ("koma", "timing.koma"),
    ("count", "inbetweens.count"),
    ("hold", "timing.hold"),
    ("curve", "inbetweens.curve"),
    ("spacing", "inbetweens.spacing"),
    ("fast", "fast.enabled"),
    ("omission", "fast.omission"),
    ("twist_omission", "pose_edit.twist_omission"),
    ("hand_pinning", "pose_edit.hand_pinning"),
    ("foot_pinning", "pose_edit.foot_pinning"),
)


def _info_from_core(d: Any) -> SettingInfo:
    get = (lambda k, default=None: d.get(k, default)) if isinstance(d, Mapping) else (
        lambda k, default=None: getattr(d, k, default))
    kind = str(get("type"))
    default = get("default", get("default_value"))
    return SettingInfo(
        name=str(get("name")), type=kind,
        default={"float": float, "int": int, "bool": bool}.get(kind, str)(default),
        min=float(get("min", 0.0) or 0.0), max=float(get("max", 0.0) or 0.0),
        choices=tuple(get("choices", ()) or ()), help=str(get("help", "")))


def core_table(monaca_module=None) -> Tuple[Tuple[SettingInfo, ...], str]:
    """The settings table and where it came from (``"core"`` or ``"fallback"``).

    The package's own table is used when it exposes one (``monaca.setting_infos()`` or
    ``monaca._core.setting_infos()``, a list of mappings or objects with name, type,
    default, min, max, choices, help); names the fallback does not know are appended."""
    if monaca_module is not None:
        for owner in (monaca_module, getattr(monaca_module, "_core", None)):
            fn = getattr(owner, "setting_infos", None)
            if fn is None:
                continue
            try:
                infos = tuple(_info_from_core(d) for d in fn())
            except Exception:  # an incompatible table: keep the add-on usable
                break
            if infos:
                return infos, "core"
    return FALLBACK, "fallback"


def by_name(table: Iterable[SettingInfo]) -> Dict[str, SettingInfo]:
    return {s.name: s for s in table}


def settings_json(
    values: Mapping[str, Any],
    *,
    fixed_keyposes: Sequence[int] = (),
    keyposes_frames: Sequence[int] = (),
    camera: Optional[Mapping[str, Any]] = None,
    roles: Optional[Mapping[str, str]] = None,
    intervals: Sequence[Mapping[str, Any]] = (),
) -> Dict[str, Any]:
    """Flat ``{dotted name: value}`` plus the list-valued settings -> the core's nested
    settings JSON. Frames are at the working rate (``analysis.fps``)."""
    out: Dict[str, Any] = {}
    for name, value in values.items():
        if "." in name:
            group, key = name.split(".", 1)
            out.setdefault(group, {})[key] = value
        else:
            out[name] = value
    if fixed_keyposes:
        out.setdefault("keyposes", {})["fixed"] = [int(f) for f in fixed_keyposes]
    if keyposes_frames:
        out.setdefault("keyposes", {})["frames"] = [int(f) for f in keyposes_frames]
    if camera is not None:
        out["camera"] = dict(camera)
    if roles:
        out["roles"] = {str(k): str(v) for k, v in roles.items() if v}
    if intervals:
        out["intervals"] = [dict(o) for o in intervals]
    return out


def get_path(d: Mapping[str, Any], dotted: str, default=None):
    """``get_path(settings_json, "timing.koma")``."""
    cur: Any = d
    for part in dotted.split("."):
        if not isinstance(cur, Mapping) or part not in cur:
            return default
        cur = cur[part]
    return cur


__all__ = ["SettingInfo", "FALLBACK", "OVERRIDE_FIELDS", "core_table", "by_name",
           "settings_json", "get_path", "prop_name"]
