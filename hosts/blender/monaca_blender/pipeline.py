"""The add-on's steps over the host-agnostic ``monaca`` package (bpy-free).

Every function takes the ``monaca`` module, a core :class:`monaca.Motion` and the nested
settings JSON of :mod:`.settings_table`, and returns plain values; the operators turn them
into Blender data. Nothing here imports bpy, so it can run (and be tested) anywhere.

Frames: key poses, contacts and cuts computed here count at the working rate
(``analysis.fps``, 120 by default), as in the schedule file; the bpy layer maps them to scene
frames.
"""

from __future__ import annotations

import copy
import importlib
import inspect
import os
import sys
from dataclasses import dataclass, field
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

from . import settings_table as st

class MonacaMissing(RuntimeError):
    """The ``monaca`` package cannot be imported, or lacks what a step needs."""


@dataclass
class PackageStatus:
    module: Any = None
    message: str = ""
    location: str = ""

    @property
    def ok(self) -> bool:
        return self.module is not None


def import_monaca(extra_paths: Sequence[str] = ()) -> PackageStatus:
    """Finds the ``monaca`` package: the one Blender installed from the extension's bundled
    wheel (or any already importable, e.g. in Blender's own Python), else one under the
    given folders (the add-on preference, then ``MONACA_PYTHONPATH``).

    Never raises: a failure is reported in the status' message (what was tried and why it
    failed), which the panel shows."""
    tried: List[str] = []
    try:
        mod = importlib.import_module("monaca")
        return PackageStatus(mod, f"monaca {getattr(mod, '__version__', '?')}",
                             os.path.dirname(getattr(mod, "__file__", "") or ""))
    except Exception as exc:  # ImportError, or a broken binary (numpy ABI, Python version)
        tried.append(f"import monaca: {type(exc).__name__}: {exc}")
    paths = [p for p in extra_paths if p]
    env = os.environ.get("MONACA_PYTHONPATH", "")
    paths += [p for p in env.split(os.pathsep) if p]
    for p in paths:
        if not os.path.isdir(p):
            tried.append(f"{p}: not a folder")
            continue
        if p not in sys.path:
            sys.path.append(p)
        for name in [n for n in sys.modules if n == "monaca" or n.startswith("monaca.")]:
            del sys.modules[name]  # a failed import may have left a half-initialized module
        try:
            mod = importlib.import_module("monaca")
            return PackageStatus(mod, f"monaca {getattr(mod, '__version__', '?')} from {p}",
                                 os.path.dirname(getattr(mod, "__file__", "") or ""))
        except Exception as exc:
            tried.append(f"{p}: {type(exc).__name__}: {exc}")
    py = ".".join(str(v) for v in sys.version_info[:2])
    return PackageStatus(None, (
        "MoNACA's core package 'monaca' was not found for Blender's Python " + py + ". "
        "Install the extension zip that bundles its wheel, or set the folder that holds "
        "an installed 'monaca' in the add-on preferences. Tried: " + " | ".join(tried)))


# ---------------------------------------------------------------------------------------
# Settings
# ---------------------------------------------------------------------------------------


def working_fps(settings_json: Mapping[str, Any]) -> float:
    return float(st.get_path(settings_json, "analysis.fps", 120.0))


def to_core_settings(monaca, settings_json: Mapping[str, Any]):
    """The nested settings JSON -> a ``monaca.Settings`` (the core validates it and names any
    bad field)."""
    return monaca.Settings(dict(settings_json))


def conversion(monaca, motion, settings_json: Mapping[str, Any],
               role_overrides: Optional[Mapping[str, str]] = None):
    """A ``monaca.Conversion`` of ``motion`` for these settings, not yet run: the steps run it
    only as far as they need (its stages: ``monaca.Conversion.stage_names()``)."""
    sj = dict(settings_json)
    if role_overrides:
        sj["roles"] = {**dict(sj.get("roles", {}) or {}), **{k: v for k, v in role_overrides.items() if v}}
    return monaca.Conversion(motion, to_core_settings(monaca, sj))


# ---------------------------------------------------------------------------------------
# Steps
# ---------------------------------------------------------------------------------------


def roles(monaca, motion, overrides: Mapping[str, str]) -> Dict[str, str]:
    """Role name -> joint name, detected as in the core with the user's overrides."""
    rm = monaca.detect_roles(motion, {k: v for k, v in overrides.items() if v})
    names = list(motion.joint_names)
    return {role: names[idx] for role, idx in rm.as_dict().items()
            if isinstance(idx, int) and 0 <= idx < len(names)}


@dataclass
class KeyposeStep:
    frames: List[int]               # working-rate frames, increasing
    speed: List[float]              # S per working frame
    filtered: List[float]
    fps: float
    notice: str = ""
    kinds: List[str] = field(default_factory=list)       # per key: valley, extreme, fixed, contact
    defects: List[Dict[str, Any]] = field(default_factory=list)  # kind, frames (working), action
    takes: List[Tuple[int, int]] = field(default_factory=list)


def keyposes(monaca, motion, settings_json: Mapping[str, Any],
             fixed: Sequence[int] = ()) -> KeyposeStep:
    """§3.1: key poses of the motion at the working rate (the user's ``fixed`` keys kept),
    as the conversion finds them: per take after the capture defects are repaired or split
    (issue 16), with the extremes among them (issue 20) and each key's kind. The conversion
    runs to its "keyposes" stage only."""
    sj = copy.deepcopy(dict(settings_json))
    kp = dict(sj.get("keyposes", {}) or {})
    kp["fixed"] = [int(f) for f in fixed]
    kp["frames"] = []  # the automatic key poses, whatever the user set before
    sj["keyposes"] = kp
    c = conversion(monaca, motion, sj)
    c.run_until("keyposes")
    a, s = c.analysis, c.schedule
    notice = "; ".join(n for n in s.notices if "T-pose" in n or "capture defects" in n)
    return KeyposeStep([int(f) for f in a.keyposes], [float(v) for v in a.speed],
                       [float(v) for v in a.filtered_speed], float(s.source.fps), notice,
                       [str(k) for k in a.keyposes_kind],
                       [{"kind": d.kind, "frames": tuple(d.frames), "action": d.action} for d in a.defects],
                       [tuple(t) for t in a.takes])


@dataclass
class ContactStep:
    feet: List[str]                              # joint names
    spans: List[List[Tuple[int, int]]]           # per foot, inclusive working frames
    fps: float


def contacts(monaca, motion, settings_json: Mapping[str, Any], role_overrides: Mapping[str, str]) -> ContactStep:
    """§3.1 / paper §6 (B): foot contact spans per ankle at the working rate, as the
    conversion detects them (the user's spans in the settings are left out: this is the
    detection they start from). The conversion runs to its "contacts" stage only."""
    c = conversion(monaca, motion, settings_json, role_overrides)
    c.set_contact_spans(None)
    c.run_until("contacts")
    a, s = c.analysis, c.schedule
    jn = list(motion.joint_names)
    feet = [jn[a.roles[role]] for role in ("left_ankle", "right_ankle")]
    return ContactStep(feet, [[(int(x), int(y)) for x, y in foot] for foot in a.contacts], float(s.source.fps))


@dataclass
class ViewStep:
    cuts: List[Tuple[int, int, Dict[str, Any]]]   # (first, last working frame, camera dict)
    triangles: List[Tuple[int, int, int]]         # per working frame: joint indices
    fps: float
    height: float                                 # H of the working motion


def viewpoint(monaca, motion, settings_json: Mapping[str, Any], role_overrides: Mapping[str, str],
              keyframes: Optional[Sequence[int]] = None) -> ViewStep:
    """§3.2–3.3: cameras and cuts for the key intervals (the settings' key poses, or
    ``keyframes`` when given), the user's camera or cut plan as given, the face direction
    from the settings' face bone (paper §6 (D)); and the per-frame pose triangles (shown as a
    mesh). The conversion runs to its "cuts" stage only."""
    from monaca import view  # noqa: PLC0415

    sj = copy.deepcopy(dict(settings_json))
    if keyframes is not None:
        sj["keyposes"] = {**dict(sj.get("keyposes", {}) or {}), "frames": [int(f) for f in keyframes]}
    c = conversion(monaca, motion, sj, role_overrides)
    c.run_until("cuts")
    a = c.analysis
    tris = [tuple(int(v) for v in t) for t in view.analyse_views(a.world, a.roles).triangle_joints]
    return ViewStep([(int(cut.frames[0]), int(cut.frames[1]), cut.camera.to_dict()) for cut in c.cut_plan.cuts],
                    tris, float(c.schedule.source.fps), float(a.height))


def convert_cached(monaca, cache: Dict[str, Tuple[str, Any]], slot: str, source_key: str, motion,
                   settings_json: Mapping[str, Any], source_path: str = ""):
    """The whole conversion, as :func:`convert`, through the ``monaca.Conversion`` kept in
    ``cache[slot]`` (issue 19: results cached per stage): for the same source (``source_key``
    names the motion and where it came from, not the settings) only the stages whose settings
    changed run again, e.g. a new pose-editing setting re-runs pose editing and the output,
    not the key poses, cameras or in-betweens. Another source starts a new conversion. The
    result is a copy, so the cached stages survive it.

    The conversion is taken out of the cache while it runs and put back only when its run
    succeeds: a run the user cancelled goes on in its worker thread, and a new run meanwhile
    starts a conversion of its own instead of sharing one with it; a failed run is not kept."""
    settings = to_core_settings(monaca, settings_json)
    hit = cache.pop(slot, None)
    if hit is not None and hit[0] == source_key:
        c = hit[1]
        c.set_settings(settings)
    else:
        c = monaca.Conversion(motion, settings, source_path=source_path)
    c.run()
    cache[slot] = (source_key, c)
    return c.result()


def convert(monaca, motion, settings_json: Mapping[str, Any], source_path: str = "", **extra):
    """The whole conversion (``monaca.convert``): a result with ``.schedule`` (a
    ``monaca.schedule.Schedule``) and ``.motion`` (at ``timing.fps_out``, one frame per output
    frame, the pose of the drawing shown). ``extra`` keywords (host data such as face
    directions) go to the package's ``convert``; one it does not name is an error, not
    dropped (a setting belongs in ``settings_json``, where the core names any it does not know)."""
    fn = getattr(monaca, "convert", None)
    if fn is None:
        raise MonacaMissing(
            f"the installed monaca {getattr(monaca, '__version__', '?')} has no convert(); "
            f"install a newer package")
    settings = to_core_settings(monaca, settings_json)
    kwargs = {k: v for k, v in extra.items() if v is not None}
    try:  # only parameters convert() names: its **overrides are settings, not host data
        params = inspect.signature(fn).parameters
    except (TypeError, ValueError):  # a function without a signature: it names its own errors
        params = None
    if params is not None:
        unknown = sorted(k for k in kwargs if k not in params or params[k].kind is params[k].VAR_KEYWORD)
        if unknown:
            raise MonacaMissing(
                f"the installed monaca {getattr(monaca, '__version__', '?')}'s convert() takes no "
                + ", ".join(repr(k) for k in unknown) + "; install the package this add-on was built with")
    return fn(motion, settings, source_path=source_path, **kwargs)


__all__ = ["MonacaMissing", "PackageStatus", "import_monaca", "working_fps",
           "to_core_settings", "conversion", "roles", "keyposes", "KeyposeStep",
           "contacts", "ContactStep", "viewpoint", "ViewStep", "convert_cached", "convert"]
