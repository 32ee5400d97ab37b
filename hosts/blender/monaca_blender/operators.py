"""Operators: the paper's steps (A)-(E), the one-shot conversion and the BVH import.

Every operator is undoable (``{'REGISTER', 'UNDO'}``), has a ``poll()`` that says with
``poll_message_set`` what is missing, and turns every failure into a Blender report
(``self.report({'ERROR'}, ...)``) at its boundary: a bad setting, a rig the mapping cannot
represent, a missing package, or anything unexpected. A source rate that looks wrong stops
a step before it writes anything, with a warning. Apply and Convert run modal when invoked
from the UI (progress in the status bar, Esc cancels; nothing is written until the last
step). The heavy work is in :mod:`.pipeline` (the monaca package), :mod:`.rigs` and
:mod:`.mapping` (bpy-free) and :mod:`.io_blender` (bpy reads/writes); the operators pass
plain values between them, as glTF-Blender-IO's do.
"""

# No "from __future__ import annotations": Blender reads operator annotations as properties.
import hashlib
import json
import threading
import traceback
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Sequence, Tuple

import bpy
import numpy as np
from bpy.props import BoolProperty, FloatProperty, StringProperty

from . import io_blender, mapping, markers, pipeline, rigs
from . import properties as props_mod
from . import settings_table as st

#: The last computed result per scene: (key, result). Kept in memory only (a reloaded file
#: recomputes on Apply); the schedule itself is also stored in ``scene.monaca.schedule_json``.
_RESULTS: Dict[str, Tuple[str, Any]] = {}
#: Per scene: the source key and the monaca.Conversion whose stages the next conversion of the
#: same source reuses (pipeline.convert_cached).
_CONVERSIONS: Dict[str, Tuple[str, Any]] = {}


def package():
    """The monaca module, or raise MonacaMissing with the message the panel shows."""
    from . import package_status  # noqa: PLC0415

    status = package_status()
    if not status.ok:
        raise pipeline.MonacaMissing(status.message)
    return status.module


# ---------------------------------------------------------------------------------------
# The source: character, action, motion
# ---------------------------------------------------------------------------------------


class RateWarning(mapping.MappingError):
    """The source rate looks wrong (a warning report; nothing was written)."""


@dataclass
class Source:
    obj: Any
    action: Any                     # the source action (None: an evaluated rig without one)
    slot: str
    fps: float
    frame_start: int
    rest: mapping.RestSkeleton      # the bones read (all, or the evaluated subset)
    pose: io_blender.SourcePose
    motion: Any
    rate_origin: str = "scene"      # "typed" | "recorded" | "scene"
    notes: List[str] = field(default_factory=list)

    @property
    def name(self) -> str:
        """What the output is named after: the source action, else the character."""
        return self.action.name if self.action is not None else self.obj.name

    def working_to_scene(self, frames, working_fps: float) -> np.ndarray:
        return self.frame_start + np.asarray(frames, dtype=np.float64) * (self.fps / working_fps)

    def scene_to_working(self, frame: float, working_fps: float) -> int:
        return int(round((frame - self.frame_start) * working_fps / self.fps))


def armature_of(context):
    """The character without changing anything: the chosen one, else the active armature."""
    props = context.scene.monaca
    obj = props.character
    if obj is None:
        act = context.active_object
        if act is not None and act.type == "ARMATURE":
            obj = act
    return obj


def character(context):
    props = context.scene.monaca
    obj = armature_of(context)
    if obj is None:
        raise mapping.MappingError("choose the character (an armature with an action) in (A)")
    if props.character != obj:
        props.character = obj
    return obj


def resolve_action(props, obj, *, required: bool = True):
    """The source action: the character's current action unless that is MoNACA's own output
    (then the remembered source). Never an output action. An evaluated read may have none
    (a rig moved by constraints only): then None unless ``required``."""
    ad = obj.animation_data
    cur = ad.action if ad is not None else None
    if cur is not None and not cur.get(io_blender.PROP_OUTPUT):
        if props.source_action != cur:
            props.source_action = cur
        props.source_slot = io_blender.slot_identifier_of(obj)
        return cur
    src = props.source_action
    if src is None and cur is not None:
        src = bpy.data.actions.get(cur.get(io_blender.PROP_SOURCE, ""))
    if src is not None and src.get(io_blender.PROP_OUTPUT):
        src = None
    if src is None and required:
        raise mapping.MappingError(f"{obj.name!r} has no action to convert (assign the mocap "
                                   f"action to it, e.g. by importing a BVH file)")
    return src


def scene_fps(scene) -> float:
    return scene.render.fps / scene.render.fps_base


def source_rate(props, action, scene) -> Tuple[float, str]:
    """(rate, where it came from): the rate typed in (A), else the one recorded on the action
    by ``monaca.import_bvh`` (``monaca_source_fps``), else the scene's (remembered the first
    time, since Apply may set the scene to the output rate)."""
    if props.source_fps > 0:
        return float(props.source_fps), "typed"
    if action is not None:
        rec = action.get(io_blender.PROP_SOURCE_FPS)
        try:
            if rec is not None and float(rec) > 0:
                return float(rec), "recorded"
        except (TypeError, ValueError):
            pass
    if props.assumed_fps <= 0:
        props.assumed_fps = scene_fps(scene)
    return float(props.assumed_fps), "scene"


def state_key(props, obj, action) -> str:
    return "\x1f".join([obj.name, action.name if action is not None else "",
                         props.pose_source, str(bool(props.evaluated_fast))])


def check_state(context, obj, action) -> bool:
    """Resets the workflow state (roles, contacts, key poses, overrides, the last schedule)
    when the character, its source action or the pose source changed since it was made.
    Returns True when it reset."""
    props = context.scene.monaca
    key = state_key(props, obj, action)
    if props.state_key == key:
        return False
    was = props.state_key
    props.state_key = key
    if not was:  # the first read since the character was chosen: the user's input is for it
        return False
    same_source = was.split("\x1f")[:2] == key.split("\x1f")[:2]
    props_mod.reset_state(props, keep_rate=same_source)
    _RESULTS.pop(context.scene.name, None)
    _CONVERSIONS.pop(context.scene.name, None)
    return True


def needed_bones(obj, props) -> List[str]:
    """The bones the roles need (fast path of an evaluated read): the rig's role bones as
    :func:`rigs.rig_roles` names them, with the user's choices in (A)."""
    names = [b.name for b in obj.data.bones]
    parents = [names.index(b.parent.name) if b.parent else -1 for b in obj.data.bones]
    order = mapping.depth_first_order(names, [b.parent.name if b.parent else None
                                              for b in obj.data.bones])
    names_o = [names[i] for i in order]
    pos = {n: i for i, n in enumerate(names_o)}
    parents_o = [pos[names[parents[i]]] if parents[i] >= 0 else -1 for i in order]
    deform = [obj.data.bones[n].use_deform for n in names_o]
    found = rigs.rig_roles(names_o, parents_o, deform)
    found.update(props_mod.role_overrides(props))
    return sorted({b for b in found.values() if b in pos})


def rig_role_overrides(src: "Source") -> Dict[str, str]:
    """Roles the add-on names for production rigs (Rigify, Mixamo, rigs with controls),
    under the user's own choices in (A)."""
    names = list(src.rest.names)
    bones = src.obj.data.bones
    deform = [bones[n].use_deform for n in names]
    out: Dict[str, str] = {}
    found = rigs.rig_roles(names, src.rest.parents, deform)
    generic = not any(n.startswith(p) for n in names for p in rigs.RIGIFY_PREFIXES) and not any(
        rigs._MIXAMO_NS.match(n) for n in names)
    if not generic or (any(deform) and not all(deform)) or any(rigs.is_control(n) for n in names):
        out.update(found)
    return out


def role_overrides(context, src: Optional["Source"]) -> Dict[str, str]:
    props = context.scene.monaca
    out = rig_role_overrides(src) if src is not None else {}
    out.update(props_mod.role_overrides(props))
    return out


def begin_source(context):
    """The character, its source action and rate, the state checked: what a read needs
    before it samples anything. Returns (obj, action, fps, origin, notes)."""
    props = context.scene.monaca
    obj = character(context)
    context.view_layer.update()  # matrix_world after a script moved the object
    evaluated = props.pose_source == "EVALUATED"
    action = resolve_action(props, obj, required=not evaluated)
    notes = []
    if check_state(context, obj, action):
        notes.append("new character or action: roles, contacts, key poses and overrides reset")
    fps, origin = source_rate(props, action, context.scene)
    return obj, action, fps, origin, notes


def frame_range_of(context, obj, action) -> Tuple[int, int]:
    """The frames an evaluated read samples: remembered with the state (Apply may change the
    scene's range), first from the source action's range, else the scene's."""
    props = context.scene.monaca
    if props.source_range_set:
        return int(props.source_frame_start), int(props.source_frame_end)
    if action is not None:
        a, b = io_blender.action_frames(action)
    else:
        a, b = context.scene.frame_start, context.scene.frame_end
    props.source_frame_start, props.source_frame_end = int(a), int(b)
    props.source_range_set = True
    return int(a), int(b)


def evaluated_reader(context, obj, action) -> io_blender.EvaluatedReader:
    props = context.scene.monaca
    needed = needed_bones(obj, props) if props.evaluated_fast else []
    return io_blender.EvaluatedReader(context, obj, frame_range_of(context, obj, action), needed,
                                      source_action=action)


def finish_source(context, monaca, obj, action, fps, origin, notes, *, pose=None,
                  evaluated=None, check_rate: bool = True) -> Source:
    props = context.scene.monaca
    if evaluated is not None:
        motion, pose = io_blender.evaluated_motion(monaca, evaluated, fps)
        rest = evaluated.rest
    else:
        motion, rest, pose = io_blender.armature_motion(monaca, obj, action, fps, props.source_slot)
    src = Source(obj, action, props.source_slot, fps, int(pose.frames[0]), rest, pose, motion,
                 origin, list(notes))
    warning = ""
    if origin == "scene":
        warning = rigs.rate_warning(np.asarray(motion.world_positions()), fps)
    props.rate_warning = warning
    if warning and check_rate:
        raise RateWarning(warning)
    return src


def read_source(context, monaca, *, check_rate: bool = True) -> Source:
    """The source as a core motion: the action's own channels (pose source ACTION) or the
    depsgraph's evaluated pose frame by frame (EVALUATED). Raises RateWarning when the rate
    is the scene's and the motion looks like another (``check_rate``)."""
    props = context.scene.monaca
    obj, action, fps, origin, notes = begin_source(context)
    if props.pose_source == "EVALUATED":
        reader = evaluated_reader(context, obj, action)
        try:
            reader.step()
        finally:
            ev = reader.finish()
        return finish_source(context, monaca, obj, action, fps, origin, notes, evaluated=ev,
                             check_rate=check_rate)
    return finish_source(context, monaca, obj, action, fps, origin, notes, check_rate=check_rate)


def current_keys(props) -> List[int]:
    """The key poses of (C) at the working rate."""
    wfps = float(props_mod.setting_values(props).get("analysis.fps", 120.0))
    k = props.keyposes_fps or wfps
    return sorted({int(round(f.frame * wfps / k)) for f in props.keyposes})


def interval_overrides(props, keys: List[int]) -> List[Dict[str, Any]]:
    """The overrides of (E), stored by their interval's start key, as the core's
    ``intervals`` for the key poses ``keys``; an override whose start is no longer a key
    pose does not apply (the panel marks it)."""
    out, _stale = rigs.overrides_by_start(props_mod.override_values(props), keys)
    return out


def settings_json(context, src: Optional[Source], *, automatic_keys: bool = False) -> Dict[str, Any]:
    """Everything the panel holds, as the core's nested settings JSON. The key pose list of
    (C) is passed as the complete set of key poses, except with ``automatic_keys`` (the
    one-shot Convert) when nobody edited it by hand: then the core picks them afresh from
    the current key pose settings."""
    props = context.scene.monaca
    values = props_mod.setting_values(props)
    wfps = float(values.get("analysis.fps", 120.0))
    frames: List[int] = []
    if len(props.keyposes) and not (automatic_keys and not props.keyposes_edited
                                    and not len(props.overrides)):
        k = props.keyposes_fps or wfps
        frames = sorted({int(round(f.frame * wfps / k)) for f in props.keyposes})
    camera = None
    if props.camera_mode == "USER":
        cam = props.camera or context.scene.camera
        if cam is None:
            raise mapping.MappingError("(D) 'Use My Camera' needs a camera object")
        camera = user_camera(context.scene, cam, src)
    sj = st.settings_json(values, keyposes_frames=frames, camera=camera,
                          roles=role_overrides(context, src),
                          intervals=interval_overrides(props, frames or current_keys(props)))
    if props.camera_mode == "MARKERS" and src is not None:
        sj.setdefault("cuts", {})["plan"] = marker_cut_plan(context.scene, src, wfps)
    if src is not None and props.face_bone:
        # (D) the face bone: the core turns its axis into per-frame face directions.
        if props.face_bone not in src.rest.names:
            raise mapping.MappingError(f"face bone {props.face_bone!r} is not a bone of {src.obj.name!r}")
        j = src.rest.names.index(props.face_bone)
        axis = mapping.bone_axis_in_core(src.rest, j, props.face_axis)
        sj["face"] = {"joint": props.face_bone, "axis": [float(v) for v in axis]}
    if src is not None and len(props.contacts):
        # (B) the contact spans as the user left them replace the core's detection.
        names = pipeline.roles(package(), src.motion, role_overrides(context, src))
        feet = [names.get("left_ankle"), names.get("right_ankle")]
        spans: List[List[List[int]]] = [[], []]
        for c in props.contacts:
            if c.foot in feet:
                spans[feet.index(c.foot)].append([int(c.first), int(c.last)])
        sj.setdefault("contacts", {})["spans"] = spans
    return sj


#: The marker names of the last cut plan built from camera markers, so that a core error
#: about ``cuts.plan[i]`` names the marker (error_text).
_PLAN_MARKERS: List[str] = []


def marker_cut_plan(scene, src: Source, wfps: float) -> List[Dict[str, Any]]:
    """(D) "My Camera Markers": the user's markers bound to cameras (not the add-on's own
    cut-camera markers) as the core's ``cuts.plan``, each camera as ``user_camera`` reads it."""
    made = set(scene.get(io_blender.PROP_MARKERS, []))
    marks = [(m.frame, m.name, m.camera) for m in scene.timeline_markers
             if m.camera is not None and f"{m.name}@{m.frame}" not in made]
    if not marks:
        raise mapping.MappingError("(D) 'My Camera Markers' needs markers bound to cameras (select a "
                                   "camera, then Marker > Bind Camera to Markers)")
    last = int((src.motion.num_frames - 1) * wfps / src.fps)
    plan, notes = markers.camera_marker_plan(marks, lambda f: src.scene_to_working(f, wfps), last)
    if not plan:
        raise mapping.MappingError("(D) every camera marker is at or after the end of the source")
    src.notes += [n for n in notes if n not in src.notes]
    _PLAN_MARKERS[:] = [name for _f, name, _c in plan]
    return [{"first_frame": int(f), "camera": user_camera(scene, cam, src)} for f, _name, cam in plan]


def user_camera(scene, cam, src: Optional[Source]) -> Dict[str, Any]:
    mw = np.array([list(r) for r in cam.matrix_world])
    d = cam.data
    res = (scene.render.resolution_x, scene.render.resolution_y)
    fov = mapping.fov_shorter_side(d.lens, (d.sensor_width, d.sensor_height), d.sensor_fit, res)
    dist = 1.0
    if src is not None:
        dist = max(1e-3, float(np.linalg.norm(np.array(src.obj.matrix_world.translation) - mw[:3, 3])))
    out = mapping.core_camera_from_blender(mw, fov, dist)
    out["orthographic"] = d.type == "ORTHO"
    out["ortho_scale"] = float(d.ortho_scale)
    return out


def source_key(src: Source) -> str:
    """Names the source motion and where it came from (not the settings): the cached
    conversion's stages are reused while it stays the same."""
    h = hashlib.sha1()
    h.update(f"{src.obj.name}|{src.name}|{src.fps}|{src.frame_start}".encode())
    h.update(np.ascontiguousarray(src.motion.rotations).tobytes())
    h.update(np.ascontiguousarray(src.motion.translations).tobytes())
    return h.hexdigest()


def result_key(src: Source, sj) -> str:
    h = hashlib.sha1()
    h.update(json.dumps(sj, sort_keys=True, default=str).encode())
    h.update(source_key(src).encode())
    return h.hexdigest()


def convert_result(monaca, scene: str, src: Source, sj):
    """The conversion of ``src`` with ``sj`` through the scene's cached monaca.Conversion:
    only the stages whose settings changed since its last run on this source run again.
    Reads no bpy data (the modal operator calls it on its worker thread)."""
    return pipeline.convert_cached(monaca, _CONVERSIONS, scene, source_key(src), src.motion, sj,
                                   source_path=src.name)


# ---------------------------------------------------------------------------------------
# Operator plumbing
# ---------------------------------------------------------------------------------------


class Progress:
    """window_manager.progress_begin/update/end around a block (a no-op headless)."""

    def __init__(self, context, steps: int):
        self.wm = context.window_manager
        self.steps = steps

    def __enter__(self):
        self.wm.progress_begin(0, self.steps)
        return self

    def step(self, i: int):
        self.wm.progress_update(i)

    def __exit__(self, *exc):
        self.wm.progress_end()
        return False


def error_text(exc: BaseException) -> str:
    """A one-line message for a report: MoNACA's own errors as they are (they already name
    the setting, file or bone), anything else with its type."""
    try:
        import monaca  # noqa: PLC0415

        base = (monaca.MonacaError,)
    except Exception:
        base = ()
    if isinstance(exc, base + (mapping.MappingError, pipeline.MonacaMissing)):
        return markers.name_plan_entries(str(exc), _PLAN_MARKERS)
    return f"{type(exc).__name__}: {exc}"


def _missing_inputs(cls, context, needs: str) -> str:
    """Why an operator cannot run now ("" when it can): ``needs`` is a set of letters,
    ``p`` the core package, ``c`` a character, ``a`` its source (an action, or any armature
    for an evaluated read), ``k`` two key poses, ``s`` key poses to remove, ``o`` a selected
    override."""
    from . import package_status  # noqa: PLC0415

    scene = getattr(context, "scene", None)
    props = getattr(scene, "monaca", None) if scene is not None else None
    if props is None:
        return "no scene"
    if "p" in needs and not package_status().ok:
        return "MoNACA's core package 'monaca' was not found (see the MoNACA panel)"
    if "c" in needs or "a" in needs:
        obj = armature_of(context)
        if obj is None or obj.type != "ARMATURE":
            return "choose the character (an armature with an action) in (A)"
        if "a" in needs and props.pose_source == "ACTION":
            ad = obj.animation_data
            has = (ad is not None and ad.action is not None) or props.source_action is not None
            if not has:
                return f"{obj.name!r} has no action (import a capture or assign one)"
    if "k" in needs and len(props.keyposes) < 2:
        return "extract key poses first (C): intervals lie between them"
    if "s" in needs and not len(props.keyposes):
        return "there are no key poses to remove"
    if "o" in needs and not 0 <= props.overrides_index < len(props.overrides):
        return "select an override in the list"
    return ""


class _MonacaOperator:
    bl_options = {"REGISTER", "UNDO"}
    needs = "pca"

    @classmethod
    def poll(cls, context):
        why = _missing_inputs(cls, context, cls.needs)
        if why:
            cls.poll_message_set(why)
            return False
        return True

    def execute(self, context):
        try:
            summary = self.run(context)
        except RateWarning as exc:  # nothing written: the rate first
            self.report({"WARNING"}, str(exc))
            return {"CANCELLED"}
        except Exception as exc:  # the boundary: a report, never a traceback in the UI
            self.report({"ERROR"}, error_text(exc))
            if bpy.app.debug:  # `blender --debug`: keep the traceback for developers
                traceback.print_exc()
            return {"CANCELLED"}
        if summary:
            context.scene.monaca.last_summary = summary
            self.report({"INFO"}, summary)
        return {"FINISHED"}

    def run(self, context) -> str:  # pragma: no cover - overridden
        raise NotImplementedError


# ---------------------------------------------------------------------------------------
# (A) roles
# ---------------------------------------------------------------------------------------


class MONACA_OT_detect_roles(_MonacaOperator, bpy.types.Operator):
    """Detect the joint roles (head, hips, shoulders, ...) from the bone names; edit them
    in the list afterwards"""

    bl_idname = "monaca.detect_roles"
    bl_label = "Detect Roles"

    def run(self, context):
        monaca = package()
        src = read_source(context, monaca, check_rate=False)
        props = context.scene.monaca
        found = pipeline.roles(monaca, src.motion, role_overrides(context, src))
        props.roles.clear()
        for role in monaca.role_names():
            r = props.roles.add()
            r.role = role
            r.bone = found.get(role, "")
        return f"{len(found)} roles on {src.obj.name}"


# ---------------------------------------------------------------------------------------
# (B) foot contacts
# ---------------------------------------------------------------------------------------


class MONACA_OT_detect_contacts(_MonacaOperator, bpy.types.Operator):
    """Detect foot contacts from the feet's speed and height (paper §6 (B)); the spans are
    editable in the list"""

    bl_idname = "monaca.detect_contacts"
    bl_label = "Detect Foot Contacts"

    def run(self, context):
        monaca = package()
        src = read_source(context, monaca)
        sj = settings_json(context, src)
        step = pipeline.contacts(monaca, src.motion, sj, role_overrides(context, src))
        props = context.scene.monaca
        props.contacts.clear()
        n = 0
        for foot, spans in zip(step.feet, step.spans):
            for a, b in spans:
                c = props.contacts.add()
                c.foot, c.first, c.last = foot, int(a), int(b)
                n += 1
        return f"{n} contact spans on {', '.join(step.feet)}"


# ---------------------------------------------------------------------------------------
# (C) key poses
# ---------------------------------------------------------------------------------------


def keypose_markers(context, src: Source, frames: List[int], wfps: float, kinds: Optional[List[str]] = None,
                    defects: Sequence = ()) -> None:
    """Key pose markers ``K1``, ``K3·x`` … (the kind after the dot, :mod:`.markers`) and a
    marker per capture defect; nothing in the source action changes."""
    scene = context.scene
    io_blender.clear_markers(scene)
    sf = src.working_to_scene(frames, wfps)
    items = markers.key_markers(sf, kinds)
    items += markers.defect_markers(defects, lambda fs: src.working_to_scene(fs, wfps))
    io_blender.add_markers(scene, items)


def store_keyposes(props, frames, wfps: float, *, edited: bool = False, kinds: Optional[Sequence[str]] = None) -> None:
    props.keyposes_edited = edited
    props.keyposes.clear()
    ks = list(kinds) if kinds is not None and len(kinds) == len(frames) else [""] * len(frames)
    for f, k in zip(frames, ks):
        item = props.keyposes.add()
        item.frame = int(f)
        item.kind = str(k)
    props.keyposes_fps = wfps


def stored_kinds(props) -> Dict[int, str]:
    """Working frame -> kind of the stored key poses (empty kinds left out)."""
    return {int(f.frame): f.kind for f in props.keyposes if f.kind}


class MONACA_OT_extract_keyposes(_MonacaOperator, bpy.types.Operator):
    """Extract key poses from the speed distribution (paper §4.1) and the limbs' extremes:
    filter strength and count from the panel; markers on the timeline (with each key's kind
    and the capture defects), the speed in the Graph Editor with the extremes marked"""

    bl_idname = "monaca.extract_keyposes"
    bl_label = "Extract Key Poses"

    def run(self, context):
        monaca = package()
        with Progress(context, 3) as progress:
            src = read_source(context, monaca)
            progress.step(1)
            sj = settings_json(context, src)
            step = pipeline.keyposes(monaca, src.motion, sj)
            progress.step(2)
            props = context.scene.monaca
            store_keyposes(props, step.frames, step.fps, kinds=step.kinds)
            keypose_markers(context, src, step.frames, step.fps, step.kinds or None, step.defects)
            n = len(step.speed)
            io_blender.write_speed_graph(context.scene, src.working_to_scene(np.arange(n), step.fps),
                                         np.asarray(step.speed), np.asarray(step.filtered),
                                         extremes=markers.extreme_points(step.frames, step.kinds, n))
            progress.step(3)
        notice = f"; {step.notice}" if step.notice else ""
        extremes = sum(k == "extreme" for k in step.kinds)
        ex = f" ({extremes} extremes)" if extremes else ""
        return f"{len(step.frames)} key poses{ex}{notice}"


class MONACA_OT_detect_defects(_MonacaOperator, bpy.types.Operator):
    """Detect capture defects (glitch frames, seams of spliced takes, synthetic T-pose frames,
    frozen spans) as the conversion does, and mark them on the timeline; the source action
    is not changed (the conversion repairs or splits on its own copy)"""

    bl_idname = "monaca.detect_defects"
    bl_label = "Detect Capture Defects"

    def run(self, context):
        monaca = package()
        src = read_source(context, monaca)
        sj = settings_json(context, src)
        step = pipeline.keyposes(monaca, src.motion, sj)
        keypose_markers(context, src, step.frames, step.fps, step.kinds or None, step.defects)
        if not step.defects:
            return "no capture defects found"
        kinds = sorted({d["kind"] for d in step.defects})
        return (f"{len(step.defects)} capture defect(s) marked ({', '.join(kinds)}); "
                f"{len(step.takes)} take(s)")


def current_working_frame(context, src: Source, wfps: float) -> int:
    """The working-rate source frame shown at the current frame: on the source timeline, or
    through the last schedule when the character shows MoNACA's output."""
    scene = context.scene
    props = scene.monaca
    ad = src.obj.animation_data
    cur = ad.action if ad is not None else None
    if cur is not None and cur.get(io_blender.PROP_OUTPUT) and props.schedule_json:
        try:
            sched = json.loads(props.schedule_json)
            out = (scene.frame_current - src.frame_start)
            best = None
            for d in sched["drawings"]:
                if d["out_frame"] <= out:
                    best = d
            if best is not None:
                return int(round(best["source_frame"] * wfps / float(sched["source"]["fps"])))
        except (KeyError, ValueError, TypeError):
            pass
    return src.scene_to_working(scene.frame_current, wfps)


class MONACA_OT_keypose_add(_MonacaOperator, bpy.types.Operator):
    """Add a key pose at the current frame"""

    bl_idname = "monaca.keypose_add"
    bl_label = "Add Key Pose"

    def run(self, context):
        monaca = package()
        src = read_source(context, monaca, check_rate=False)
        props = context.scene.monaca
        wfps = float(props_mod.setting_values(props).get("analysis.fps", 120.0))
        frames = current_keys(props)
        w = current_working_frame(context, src, wfps)
        last = int(round((src.motion.num_frames - 1) * wfps / src.fps))
        if not 0 <= w <= last:
            raise mapping.MappingError(f"frame {context.scene.frame_current} is outside the "
                                       f"source action")
        kinds = stored_kinds(props)
        kinds[w] = "fixed"  # a key the user set
        frames = sorted(set(frames) | {w, 0, last})
        ks = [kinds.get(f, "fixed") for f in frames]
        store_keyposes(props, frames, wfps, edited=True, kinds=ks)
        keypose_markers(context, src, frames, wfps, ks)
        return f"key pose at working frame {w}; {len(frames)} key poses"


class MONACA_OT_keypose_remove(_MonacaOperator, bpy.types.Operator):
    """Remove the key pose nearest the current frame (or the one selected in the list)"""

    bl_idname = "monaca.keypose_remove"
    bl_label = "Remove Key Pose"
    needs = "pcas"

    use_selected: BoolProperty(name="Selected", default=False,
                               description="remove the key selected in the list")

    def run(self, context):
        monaca = package()
        src = read_source(context, monaca, check_rate=False)
        props = context.scene.monaca
        if not len(props.keyposes):
            raise mapping.MappingError("there are no key poses to remove")
        wfps = float(props_mod.setting_values(props).get("analysis.fps", 120.0))
        k = props.keyposes_fps or wfps
        frames = [int(round(f.frame * wfps / k)) for f in props.keyposes]
        if self.use_selected and 0 <= props.keyposes_index < len(frames):
            i = props.keyposes_index
        else:
            w = current_working_frame(context, src, wfps)
            i = int(np.argmin([abs(f - w) for f in frames]))
        kinds = [f.kind for f in props.keyposes]
        removed = frames.pop(i)
        kinds.pop(i)
        ks = kinds if all(kinds) else None
        store_keyposes(props, frames, wfps, edited=True, kinds=ks)
        keypose_markers(context, src, frames, wfps, ks)
        return f"removed the key pose at working frame {removed}"


# ---------------------------------------------------------------------------------------
# (D) viewpoint
# ---------------------------------------------------------------------------------------


class MONACA_OT_select_viewpoint(_MonacaOperator, bpy.types.Operator):
    """Choose the viewpoint from the key intervals and pose triangles (paper §4.2, §5.5):
    MoNACA's camera is animated with a key per cut on the source timeline"""

    bl_idname = "monaca.select_viewpoint"
    bl_label = "Select Viewpoint"

    def run(self, context):
        monaca = package()
        scene = context.scene
        props = scene.monaca
        with Progress(context, 4) as progress:
            src = read_source(context, monaca)
            sj = settings_json(context, src)
            progress.step(1)
            wfps = pipeline.working_fps(sj)
            # The key poses of (C) as the settings hold them, else the automatic ones; the face
            # bone of (D) is a setting too.
            step = pipeline.viewpoint(monaca, src.motion, sj, role_overrides(context, src))
            progress.step(2)
            H = step.height
            if props.camera_mode == "AUTO":
                cuts = [(float(src.working_to_scene([a], wfps)[0]), cam) for a, _b, cam in step.cuts]
                cam, n = io_blender.write_camera(scene, cuts, H)
                if props.set_active_camera:
                    scene.camera = cam
            progress.step(3)
            if props.show_triangle:
                io_blender.write_pose_triangle(scene, src.obj, src.rest.names, step.triangles,
                                               src.frame_start, src.fps / wfps)
                from . import handlers  # noqa: PLC0415

                handlers.update_triangles(scene)
            progress.step(4)
        return f"{len(step.cuts)} cut(s)"


# ---------------------------------------------------------------------------------------
# (E) in-betweens, overrides
# ---------------------------------------------------------------------------------------


def remember(context, src: Source, result) -> None:
    """Caches ``result`` under the key of the current settings (call again after the
    settings were set from the result itself, e.g. its key poses stored in (C): converting
    with exactly those keys gives this result)."""
    _RESULTS[context.scene.name] = (result_key(src, settings_json(context, src)), result)


class MONACA_OT_override_add(_MonacaOperator, bpy.types.Operator):
    """Add a per-interval override for the key interval at the current frame"""

    bl_idname = "monaca.override_add"
    bl_label = "Override Interval"
    needs = "pcak"

    def run(self, context):
        monaca = package()
        src = read_source(context, monaca, check_rate=False)
        props = context.scene.monaca
        wfps = float(props_mod.setting_values(props).get("analysis.fps", 120.0))
        frames = current_keys(props)
        if len(frames) < 2:
            raise mapping.MappingError("extract key poses first (C): intervals lie between them")
        w = current_working_frame(context, src, wfps)
        i = int(np.clip(np.searchsorted(frames, w, side="right") - 1, 0, len(frames) - 2))
        for n, o in enumerate(props.overrides):
            if o.start == frames[i]:
                props.overrides_index = n
                return f"the interval from working frame {frames[i]} already has an override"
        o = props.overrides.add()
        o.start = frames[i]
        props.overrides_index = len(props.overrides) - 1
        return f"override for the interval from key {i + 1} (working frames {frames[i]}-{frames[i + 1]})"


class MONACA_OT_override_remove(_MonacaOperator, bpy.types.Operator):
    """Remove the selected per-interval override"""

    bl_idname = "monaca.override_remove"
    bl_label = "Remove Override"
    needs = "o"

    def run(self, context):
        props = context.scene.monaca
        i = props.overrides_index
        if not 0 <= i < len(props.overrides):
            raise mapping.MappingError("select an override in the list")
        props.overrides.remove(i)
        props.overrides_index = max(0, i - 1)
        return "override removed"


# ---------------------------------------------------------------------------------------
# Apply, convert
# ---------------------------------------------------------------------------------------


class Rollback:
    """Removes what a failed write made (actions, objects, cameras, collections, markers)
    and gives the character back its action: a failure leaves nothing half-written."""

    def __init__(self, context, obj):
        self.scene = context.scene
        self.obj = obj
        self.before = {k: set(getattr(bpy.data, k).keys())
                       for k in ("actions", "objects", "cameras", "collections")}
        ad = obj.animation_data
        self.action = ad.action if ad is not None else None
        self.markers = {(m.name, m.frame) for m in self.scene.timeline_markers}
        self.made_markers = list(self.scene.get(io_blender.PROP_MARKERS, []))
        self.tracks = {t.name for t in ad.nla_tracks} if ad is not None else set()

    def undo(self) -> None:
        ad = self.obj.animation_data
        if ad is not None:
            for t in list(ad.nla_tracks):
                if t.name not in self.tracks:
                    ad.nla_tracks.remove(t)
            ad.action = self.action
        for kind in ("objects", "collections", "cameras", "actions"):
            coll = getattr(bpy.data, kind)
            for name in set(coll.keys()) - self.before[kind]:
                item = coll.get(name)
                if item is not None:
                    coll.remove(item)
        for m in list(self.scene.timeline_markers):
            if (m.name, m.frame) not in self.markers:
                self.scene.timeline_markers.remove(m)
        self.scene[io_blender.PROP_MARKERS] = self.made_markers


def apply_result(context, monaca, src: Source, result) -> io_blender.WriteReport:
    """Writes a result as a new version (every earlier one kept); all or nothing."""
    scene = context.scene
    props = scene.monaca
    rollback = Rollback(context, src.obj)
    saved = (scene.render.fps, scene.render.fps_base, scene.frame_start, scene.frame_end,
             scene.camera)
    try:
        return _apply_result(context, monaca, src, result)
    except Exception:
        rollback.undo()
        (scene.render.fps, scene.render.fps_base, scene.frame_start, scene.frame_end,
         scene.camera) = saved
        raise


def _apply_result(context, monaca, src: Source, result) -> io_blender.WriteReport:
    scene = context.scene
    props = scene.monaca
    sched = result.schedule
    fps_out = float(sched.fps_out)
    if props.fit_scene:
        fps_int = max(1, int(round(fps_out)))
        scene.render.fps = fps_int
        scene.render.fps_base = fps_int / fps_out
        scene.frame_start = src.frame_start
        scene.frame_end = src.frame_start + max(0, sched.num_out_frames - 1)
    timing = io_blender.OutputTiming(src.frame_start, scene_fps(scene), fps_out)
    report = io_blender.write_pose_action(src.obj, src.rest, src.pose, result, timing,
                                          _NamedSource(src.name), nla=props.output_nla)
    io_blender.clear_markers(scene)
    report.markers = io_blender.add_markers(scene, io_blender.schedule_markers(sched, timing))
    if props.camera_mode in ("AUTO", "MARKERS") and len(sched.cuts):
        # The user's camera markers are on the source timeline: the output gets MoNACA's
        # animated camera cut to the same cameras on the output frames.
        H = float(sched.source.height) or float(monaca.character_height(src.motion.world_positions()))
        cuts = [(float(timing.scene_frames([c.out_start])[0]), c.camera) for c in sched.cuts]
        report.camera, report.cuts = io_blender.write_camera(scene, cuts, H, nla=props.output_nla)
        if props.set_active_camera:
            scene.camera = report.camera
        if props.cut_cameras:
            cams = io_blender.write_cut_cameras(scene, cuts, H, report.action.name)
            report.notes.append(f"{len(cams)} cut camera(s) bound to markers C1…")
    elif props.camera_mode == "USER" and props.set_active_camera and props.camera is not None:
        scene.camera = props.camera
    io_blender.retime_pose_triangle(sched, timing)
    if src.pose.evaluated is not None:
        held = io_blender.constrained_bones(src.obj, src.rest.names)
        if held:
            report.notes.append(
                f"{len(held)} of the {src.rest.num_bones} keyed bones have constraints that "
                f"override their keys (e.g. {held[0]}): mute them, or bake the rig, to see "
                f"the drawings")
    return report


@dataclass
class _NamedSource:
    """What write_pose_action names the version after (the source action or the rig)."""

    name: str


def summary_of(schedule) -> str:
    roles = [d.role for d in schedule.drawings]
    return (f"{len(roles)} drawings ({roles.count('key')} key, {roles.count('inbetween')} "
            f"in-between, {roles.count('obake')} obake), {len(schedule.cuts)} cut(s), "
            f"{schedule.num_out_frames} frames at {schedule.fps_out:g} fps")


class ConversionTask:
    """The steps of a conversion as a generator, so that an operator can run them at once
    (execute) or one by one from a timer (modal, Esc cancels): read the source (an evaluated
    read frame by frame), convert in a worker thread (the core releases the GIL), then write
    it all in the last step. Closing the generator before that leaves nothing written (the
    scene frame is restored, a result computed in the meantime is dropped)."""

    def __init__(self, context, *, write: bool, automatic_keys: bool, frames_per_step: int = 8):
        self.context = context
        self.write = write
        self.automatic_keys = automatic_keys
        self.frames_per_step = frames_per_step
        self.fraction = 0.0
        self.label = ""
        self.summary = ""
        self.notes: List[str] = []
        self.written = None

    def steps(self):
        context = self.context
        monaca = package()
        props = context.scene.monaca
        self.label = "reading the source"
        obj, action, fps, origin, notes = begin_source(context)
        ev = None
        if props.pose_source == "EVALUATED":
            reader = evaluated_reader(context, obj, action)
            try:
                while not reader.step(self.frames_per_step):
                    self.fraction = 0.5 * reader.fraction
                    yield self.fraction
            finally:
                ev = reader.finish()
        src = finish_source(context, monaca, obj, action, fps, origin, notes, evaluated=ev)
        self.fraction = 0.5
        yield self.fraction
        self.label = "converting"
        sj = settings_json(context, src, automatic_keys=self.automatic_keys)
        self.notes += src.notes  # the source's, and those of reading the settings (camera markers)
        key = result_key(src, sj)
        hit = _RESULTS.get(context.scene.name)
        if hit is not None and hit[0] == key:
            result = hit[1]
        else:
            box: Dict[str, Any] = {}
            scene = context.scene.name

            def work():
                try:
                    box["result"] = convert_result(monaca, scene, src, sj)
                except BaseException as exc:  # handed to the main thread
                    box["error"] = exc

            worker = threading.Thread(target=work, name="monaca-convert", daemon=True)
            worker.start()
            while worker.is_alive():
                worker.join(0.05)
                yield self.fraction
            if "error" in box:
                raise box["error"]
            result = box["result"]
            _RESULTS[context.scene.name] = (key, result)
            try:
                props.schedule_json = result.schedule.to_json()
            except Exception:
                props.schedule_json = ""
        self.fraction = 0.9
        yield self.fraction
        sched = result.schedule
        edited = props.keyposes_edited
        store_keyposes(props, list(sched.keyposes), float(sched.source.fps), edited=edited)
        remember(context, src, result)
        self.result = result
        if self.write:
            self.label = "writing"
            rep = apply_result(context, monaca, src, result)
            self.written = rep
            self.notes += rep.notes
            self.summary = f"{rep.action.name}: {summary_of(sched)}"
        else:
            self.summary = summary_of(sched)
            mark_inbetweens(context, src, sched)
        if self.notes:
            self.summary += " (" + "; ".join(self.notes) + ")"
        self.fraction = 1.0

    def run(self) -> str:
        for _ in self.steps():
            pass
        return self.summary


def mark_inbetweens(context, src: Source, sched) -> None:
    io_blender.clear_markers(context.scene)
    letters = {"key": "K", "inbetween": "i", "obake": "obake"}
    kinds = list(getattr(sched, "keyposes_kind", ()) or ())
    index = {int(f): i for i, f in enumerate(sched.keyposes)}
    items = []
    for d in sched.drawings:
        sf = src.working_to_scene([d.source_frame], float(sched.source.fps))[0]
        if d.role == "key" and d.source_frame in index:
            i = index[d.source_frame]
            name = markers.key_marker_name(i, kinds[i] if len(kinds) == len(index) else None)
        else:
            name = letters.get(d.role, "i")
        items.append((name, int(round(sf))))
    fps = float(sched.source.fps)
    items += markers.defect_markers(getattr(sched, "defects", ()) or (),
                                    lambda fs: src.working_to_scene(fs, fps))
    io_blender.add_markers(context.scene, sorted(set(items), key=lambda t: t[1]))


class _TaskOperator(_MonacaOperator):
    """Runs a :class:`ConversionTask`: at once from scripts (execute), modal from the UI
    (invoke): progress in the status bar and the header, Esc cancels, nothing half-written."""

    write = True
    automatic_keys = False

    def make_task(self, context) -> ConversionTask:
        return ConversionTask(context, write=self.write, automatic_keys=self.automatic_keys)

    def run(self, context):
        return self.make_task(context).run()

    def invoke(self, context, _event):
        if context.window is None:
            return self.execute(context)
        self._task = self.make_task(context)
        self._steps = self._task.steps()
        wm = context.window_manager
        self._timer = wm.event_timer_add(0.01, window=context.window)
        wm.progress_begin(0, 100)
        wm.modal_handler_add(self)
        return {"RUNNING_MODAL"}

    def _end(self, context):
        wm = context.window_manager
        wm.event_timer_remove(self._timer)
        wm.progress_end()
        try:
            context.workspace.status_text_set(None)
        except Exception:
            pass

    def modal(self, context, event):
        if event.type == "ESC":
            self._steps.close()  # the generator's finally blocks restore the frame
            self._end(context)
            self.report({"WARNING"}, "MoNACA: cancelled, nothing written")
            return {"CANCELLED"}
        if event.type != "TIMER":
            return {"RUNNING_MODAL"}
        try:
            next(self._steps)
        except StopIteration:
            self._end(context)
            summary = self._task.summary
            context.scene.monaca.last_summary = summary
            self.report({"INFO"}, summary)
            return {"FINISHED"}
        except RateWarning as exc:
            self._end(context)
            self.report({"WARNING"}, str(exc))
            return {"CANCELLED"}
        except Exception as exc:
            self._end(context)
            self.report({"ERROR"}, error_text(exc))
            if bpy.app.debug:
                traceback.print_exc()
            return {"CANCELLED"}
        context.window_manager.progress_update(int(100 * self._task.fraction))
        try:
            context.workspace.status_text_set(
                f"MoNACA: {self._task.label} {100 * self._task.fraction:.0f}%  (Esc cancels)")
        except Exception:
            pass
        return {"RUNNING_MODAL"}


class MONACA_OT_extract_inbetweens(_TaskOperator, bpy.types.Operator):
    """Choose the in-betweens and the timing (paper §5): the chosen source poses are marked
    on the timeline; Apply writes them as a new action"""

    bl_idname = "monaca.extract_inbetweens"
    bl_label = "Extract In-betweens"
    write = False


class MONACA_OT_apply(_TaskOperator, bpy.types.Operator):
    """Write the result as a new version: a new action on the character (keys on the
    drawings, constant interpolation), markers for key poses and obake, the animated camera.
    The source action and earlier versions are kept"""

    bl_idname = "monaca.apply"
    bl_label = "Apply"


class MONACA_OT_convert(_TaskOperator, bpy.types.Operator):
    """Convert in one step with the current settings: key poses (unless set in (C)),
    viewpoint and cuts, in-betweens, timing, and Apply (a new version; earlier ones kept)"""

    bl_idname = "monaca.convert"
    bl_label = "Convert"
    automatic_keys = True


class MONACA_OT_select_helper(bpy.types.Operator):
    """Select a MoNACA helper object (the speed graph or the pose triangle) to see it in the
    Graph Editor / viewport"""

    bl_idname = "monaca.select_helper"
    bl_label = "Select Helper"
    bl_options = {"REGISTER", "UNDO"}

    name: StringProperty()

    @classmethod
    def poll(cls, context):
        if getattr(context, "view_layer", None) is None:
            cls.poll_message_set("no view layer")
            return False
        return True

    def execute(self, context):
        obj = bpy.data.objects.get(self.name)
        if obj is None:
            self.report({"ERROR"}, f"{self.name!r} does not exist yet (run the step first)")
            return {"CANCELLED"}
        for o in context.view_layer.objects:
            o.select_set(False)
        if context.view_layer.objects.get(obj.name) is not None:
            obj.select_set(True)
            context.view_layer.objects.active = obj
        return {"FINISHED"}


# ---------------------------------------------------------------------------------------
# Import
# ---------------------------------------------------------------------------------------


def read_bvh_rate(path: str) -> Optional[float]:
    """The file's rate from its ``Frame Time:`` line (read up to the MOTION header)."""
    head = []
    with open(path, "r", encoding="utf-8", errors="replace") as fh:
        for line in fh:
            head.append(line)
            if "Frame Time" in line or len(head) > 20000:
                break
    return rigs.bvh_frame_rate("".join(head))


class MONACA_OT_import_bvh(bpy.types.Operator):
    """Import a BVH motion capture with Blender's importer, record the file's rate on the
    action (monaca_source_fps, which MoNACA reads as the source rate) and frame the scene on
    the capture; the new armature becomes MoNACA's character"""

    bl_idname = "monaca.import_bvh"
    bl_label = "Import Motion Capture for MoNACA"
    bl_options = {"REGISTER", "UNDO"}

    filepath: StringProperty(subtype="FILE_PATH")
    filter_glob: StringProperty(default="*.bvh", options={"HIDDEN"})
    global_scale: FloatProperty(name="Scale", default=1.0, min=1e-4, max=1e4,
                                description="scale of the imported armature")
    set_scene_rate: BoolProperty(
        name="Scene Rate From File", default=False,
        description="also set the scene's frame rate to the file's (the recorded rate is "
                    "what MoNACA reads either way)")

    @classmethod
    def poll(cls, context):
        if getattr(context, "scene", None) is None or not hasattr(bpy.ops.import_anim, "bvh"):
            cls.poll_message_set("Blender's BVH importer (io_anim_bvh) is not enabled")
            return False
        return True

    def invoke(self, context, _event):
        context.window_manager.fileselect_add(self)
        return {"RUNNING_MODAL"}

    def execute(self, context):
        import os  # noqa: PLC0415

        path = bpy.path.abspath(self.filepath)
        if not path or not os.path.isfile(path):
            self.report({"ERROR"}, f"no BVH file at {self.filepath!r}")
            return {"CANCELLED"}
        try:
            rate = read_bvh_rate(path)
        except OSError as exc:
            self.report({"ERROR"}, f"{path}: {exc}")
            return {"CANCELLED"}
        if rate is None:
            self.report({"ERROR"}, f"{path}: no valid 'Frame Time:' line (is it a BVH file?)")
            return {"CANCELLED"}
        scene = context.scene
        before = set(bpy.data.objects.keys())
        try:
            r = bpy.ops.import_anim.bvh(
                filepath=path, target="ARMATURE", global_scale=self.global_scale,
                frame_start=1, use_fps_scale=False, update_scene_fps=self.set_scene_rate,
                update_scene_duration=False, use_cyclic=False, rotate_mode="NATIVE",
                axis_forward="-Z", axis_up="Y")
        except RuntimeError as exc:  # the importer's own error, as its report
            self.report({"ERROR"}, str(exc).strip().splitlines()[-1] if str(exc).strip() else "import failed")
            return {"CANCELLED"}
        if "FINISHED" not in r:
            self.report({"ERROR"}, f"Blender's BVH importer did not import {path}")
            return {"CANCELLED"}
        new = [bpy.data.objects[n] for n in set(bpy.data.objects.keys()) - before]
        arms = [o for o in new if o.type == "ARMATURE"]
        if not arms or arms[0].animation_data is None or arms[0].animation_data.action is None:
            self.report({"ERROR"}, f"{path}: the import made no animated armature")
            return {"CANCELLED"}
        arm = arms[0]
        action = arm.animation_data.action
        action[io_blender.PROP_SOURCE_FPS] = float(rate)
        a, b = io_blender.action_frames(action)
        scene.frame_start, scene.frame_end = a, b
        scene.frame_set(a)
        props = scene.monaca
        props.character = arm  # resets the workflow state for the new character
        frames = b - a + 1
        self.report({"INFO"}, f"{arm.name}: {frames} frames at {rate:g} fps "
                              f"({frames / rate:.2f} s), rate recorded on {action.name!r}")
        return {"FINISHED"}


def _menu_import(self, _context):
    self.layout.operator(MONACA_OT_import_bvh.bl_idname, text="Motion Capture for MoNACA (.bvh)")


CLASSES = (
    MONACA_OT_detect_defects,
    MONACA_OT_detect_roles,
    MONACA_OT_detect_contacts,
    MONACA_OT_extract_keyposes,
    MONACA_OT_keypose_add,
    MONACA_OT_keypose_remove,
    MONACA_OT_select_viewpoint,
    MONACA_OT_extract_inbetweens,
    MONACA_OT_override_add,
    MONACA_OT_override_remove,
    MONACA_OT_apply,
    MONACA_OT_convert,
    MONACA_OT_select_helper,
    MONACA_OT_import_bvh,
)


def register():
    for cls in CLASSES:
        bpy.utils.register_class(cls)
    bpy.types.TOPBAR_MT_file_import.append(_menu_import)


def unregister():
    bpy.types.TOPBAR_MT_file_import.remove(_menu_import)
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)
    _RESULTS.clear()
    _CONVERSIONS.clear()
