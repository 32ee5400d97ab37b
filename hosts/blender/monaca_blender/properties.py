"""The add-on's data: ``Scene.monaca`` (a :class:`MonacaSettings`).

The conversion settings are generated from the core's settings table
(:mod:`.settings_table`): one Blender property per dotted name (``timing.koma`` ->
``scene.monaca.timing_koma``) with the core's default, range and help, so the panel, the
command line and the schedule file agree. The rest is the workflow state of paper §6:
the character and its source action (A), roles, foot contacts (B), key poses (C), camera
choices (D), per-interval overrides (E) and the last computed schedule.

Frames stored here (key poses, contacts) count at the working rate ``analysis.fps``, as
the schedule file does; the panel shows them as scene frames.
"""

# No "from __future__ import annotations": Blender reads the class annotations as
# property definitions, not strings.
from typing import Any, Dict, List

import bpy
from bpy.props import (BoolProperty, CollectionProperty, EnumProperty, FloatProperty,
                       IntProperty, PointerProperty, StringProperty)
from bpy.types import PropertyGroup

from . import settings_table as st

#: Nicer labels than the dotted names, in the paper's words.
LABELS = {
    "analysis.fps": "Working Rate",
    "method": "Method",
    "keyposes.count": "Key Poses",
    "keyposes.filter_sigma": "Filter Strength",
    "keyposes.window": "Window",
    "keyposes.min_separation": "Min Separation",
    "keyposes.depth_threshold": "Depth Threshold",
    "keyposes.tpose_guard": "T-pose Guard",
    "keyposes.tpose_ratio": "T-pose Ratio",
    "contacts.speed_threshold": "Speed Threshold",
    "contacts.height_tolerance": "Height Tolerance",
    "contacts.min_duration": "Min Duration",
    "view.fov_deg": "Field of View",
    "view.orthographic": "Orthographic",
    "view.margin": "Margin",
    "cuts.enabled": "Cuts",
    "cuts.min_angle_deg": "Min Angle",
    "cuts.min_duration": "Min Cut Length",
    "inbetweens.curve": "Curve",
    "inbetweens.spacing": "Spacing",
    "inbetweens.count": "In-betweens",
    "inbetweens.dtw_threshold": "DTW Threshold",
    "inbetweens.max_adjacent_ratio": "Max Adjacent Ratio",
    "fast.enabled": "Fast Motion",
    "fast.threshold": "Fast Threshold",
    "fast.min_speed": "Fast Min Speed",
    "fast.omission": "Omission",
    "fast.obake": "Obake",
    "timing.fps_out": "Output Rate",
    "timing.koma": "Koma",
    "timing.hold": "Hold",
    "timing.obake_hold": "Obake Hold",
    "pose_edit.twist_omission": "Twist Omission",
    "pose_edit.twist_threshold_deg": "Twist Threshold",
    "pose_edit.max_deviation_deg": "Max Twist Deviation",
    "pose_edit.hand_pinning": "Pin Hands",
    "pose_edit.foot_pinning": "Pin Feet",
}

CHOICE_LABELS = {
    "natural_cubic": "Natural Cubic", "catmull_rom": "Catmull-Rom", "linear": "Linear",
    "tsume": "Tsume-wari", "even": "Kin-tou-wari (even)",
    "start": "Start Key", "end": "End Key", "split": "Split", "source_time": "Source Time",
    "monaca": "MoNACA", "ds": "Downsampling", "morishima": "Morishima 2007",
    "roberts": "Roberts 2018",
}

#: The table the properties were generated from at register time, and its origin
#: (settings_table.core_table: "core", "generated" or "none").
TABLE: tuple = ()
TABLE_ORIGIN = "none"


def label(dotted: str) -> str:
    return LABELS.get(dotted, dotted.split(".")[-1].replace("_", " ").title())


def make_property(info: st.SettingInfo, name: str = ""):
    """A bpy property for one setting of the core's table."""
    name = name or label(info.name)
    unit = f", {info.unit}" if info.unit else ""
    desc = f"{info.help} ({info.name}{unit}; {info.section})" if info.section else f"{info.help} ({info.name}{unit})"
    if info.type == "float":
        return FloatProperty(name=name, description=desc, default=float(info.default),
                             min=info.min, max=info.max, precision=3)
    if info.type == "int":
        return IntProperty(name=name, description=desc, default=int(info.default),
                           min=int(info.min), max=int(info.max))
    if info.type == "bool":
        return BoolProperty(name=name, description=desc, default=bool(info.default))
    items = [(c, CHOICE_LABELS.get(c, c.replace("_", " ").title()), "") for c in info.choices]
    return EnumProperty(name=name, description=desc, items=items, default=str(info.default))


def _poll_armature(_self, obj) -> bool:
    return obj.type == "ARMATURE"


def _poll_camera(_self, obj) -> bool:
    return obj.type == "CAMERA"


class MonacaRole(PropertyGroup):
    role: StringProperty(name="Role")
    bone: StringProperty(name="Bone", description="the bone playing this role (empty = detect)")


class MonacaFrame(PropertyGroup):
    frame: IntProperty(name="Frame", description="working-rate frame (analysis.fps)", min=0)
    kind: StringProperty(name="Kind", description="where the key pose comes from: valley, extreme, "
                                                  "fixed or contact (empty: not known)")


class MonacaContact(PropertyGroup):
    foot: StringProperty(name="Foot")
    first: IntProperty(name="First", min=0, description="first working-rate frame in contact")
    last: IntProperty(name="Last", min=0, description="last working-rate frame in contact")


class MonacaOverride(PropertyGroup):
    """One key interval's own choices (``Settings.intervals[]``); fields are generated. The
    interval is kept by its start key (a working-rate frame), not its index, so adding or
    removing a key elsewhere leaves the override on its interval."""

    start: IntProperty(name="Start Key", min=0,
                       description="working-rate frame of the key pose the interval starts at")


def _character_changed(self, context) -> None:
    """A new character: nothing of the previous one's state may reach the core."""
    reset_state(self, keep_rate=False)
    self.source_action = None
    self.source_slot = ""
    self.state_key = ""
    try:
        from . import operators  # noqa: PLC0415

        operators._RESULTS.pop(context.scene.name, None)
        operators._CONVERSIONS.pop(context.scene.name, None)
    except Exception:
        pass


class MonacaSettings(PropertyGroup):
    """``Scene.monaca``; the setting properties are generated in :func:`register`."""

    # (A) the character
    character: PointerProperty(name="Character", type=bpy.types.Object, poll=_poll_armature,
                               update=_character_changed,
                               description="the armature whose action is converted")
    pose_source: EnumProperty(
        name="Pose Source", default="ACTION",
        items=[("ACTION", "Action", "the action's own F-Curves (a capture, a hand-keyed take)"),
               ("EVALUATED", "Evaluated Rig",
                "the evaluated pose frame by frame: constraints, IK, drivers, the NLA and the "
                "object's motion count (production rigs); reads the deform bones")])
    evaluated_fast: BoolProperty(
        name="Only Role Bones", default=False,
        description="evaluated read: only the bones the roles need (the role bones and the "
                    "chains between them), fewer bones to bake and convert")
    assumed_fps: FloatProperty(name="Assumed Rate", default=0.0, options={"HIDDEN"},
                               description="the scene rate when the source was first read")
    rate_warning: StringProperty(name="Rate Warning", options={"HIDDEN"})
    state_key: StringProperty(name="State Of", options={"HIDDEN"},
                              description="character, action and pose source the state is for")
    source_frame_start: IntProperty(options={"HIDDEN"})
    source_frame_end: IntProperty(options={"HIDDEN"})
    source_range_set: BoolProperty(options={"HIDDEN"})
    source_action: PointerProperty(name="Source Action", type=bpy.types.Action,
                                   description="the action read (never changed); set from the "
                                               "character's action the first time")
    source_slot: StringProperty(name="Source Slot", description="slot identifier (4.4+)")
    source_fps: FloatProperty(
        name="Source Rate", default=0.0, min=0.0, max=1000.0,
        description="frames per second of the source action; 0 = the scene's rate when the "
                    "action is first read (a BVH imported without scene rate: set the file's)")
    roles: CollectionProperty(type=MonacaRole)
    # (B) foot contacts
    contacts: CollectionProperty(type=MonacaContact)
    contacts_index: IntProperty()
    # (C) key poses
    keyposes: CollectionProperty(type=MonacaFrame)
    keyposes_index: IntProperty()
    keyposes_fps: FloatProperty(name="Key Pose Rate", default=0.0,
                                description="working rate the key pose frames count at")
    keyposes_edited: BoolProperty(
        name="Edited", default=False,
        description="the key poses were added or removed by hand: Convert keeps them "
                    "(otherwise it picks them afresh from the settings)")
    # (D) camera
    camera_mode: EnumProperty(
        name="Camera", default="AUTO",
        items=[("AUTO", "MoNACA Places It", "optimal viewpoint and cuts (paper §4.2, §5.5)"),
               ("USER", "Use My Camera", "the chosen camera, as is (one cut)"),
               ("MARKERS", "My Camera Markers",
                "the cameras bound to the scene's markers (Marker > Bind Camera to Markers), as "
                "is: one cut per marker, from the key pose nearest it")])
    camera: PointerProperty(name="Camera Object", type=bpy.types.Object, poll=_poll_camera)
    face_bone: StringProperty(name="Face Bone",
                              description="a bone giving the face direction (empty = the "
                                          "shoulder line's normal)")
    face_axis: EnumProperty(
        name="Face Axis", default="NEG_Z",
        items=[(a, a.replace("NEG_", "-").replace("POS_", "+"), f"the bone's local {a} axis")
               for a in ("POS_X", "NEG_X", "POS_Y", "NEG_Y", "POS_Z", "NEG_Z")])
    show_triangle: BoolProperty(name="Pose Triangle", default=True,
                                description="show the pose triangle of each frame as a mesh")
    # (E) per-interval overrides
    overrides: CollectionProperty(type=MonacaOverride)
    overrides_index: IntProperty()
    # Apply
    fit_scene: BoolProperty(
        name="Fit Scene", default=True,
        description="set the scene's frame rate to the output rate and its range to the result")
    set_active_camera: BoolProperty(name="Make Camera Active", default=True)
    output_nla: BoolProperty(
        name="NLA Track per Version", default=False,
        description="put each Apply's action (and camera action) on a NLA track of its own; "
                    "earlier versions' tracks are muted, never removed")
    cut_cameras: BoolProperty(
        name="Camera per Cut", default=False,
        description="also make one still camera per cut and bind it to a marker at the cut "
                    "(Blender's marker camera switching), besides the animated camera")
    schedule_json: StringProperty(name="Schedule", description="the last computed schedule (JSON)")
    last_summary: StringProperty(name="Summary")


CLASSES = (MonacaRole, MonacaFrame, MonacaContact, MonacaOverride, MonacaSettings)


def _generate(monaca_module) -> None:
    global TABLE, TABLE_ORIGIN
    TABLE, TABLE_ORIGIN = st.core_table(monaca_module)
    table = st.by_name(TABLE)
    ann = MonacaSettings.__annotations__
    for info in TABLE:
        ann[info.prop] = make_property(info)
    oann = MonacaOverride.__annotations__
    for fname, dotted in st.OVERRIDE_FIELDS:
        info = table.get(dotted)
        if info is None:
            continue
        oann[f"use_{fname}"] = BoolProperty(name=f"Override {label(dotted)}", default=False)
        oann[fname] = make_property(info, label(dotted))


def register(monaca_module=None) -> None:
    _generate(monaca_module)
    for cls in CLASSES:
        bpy.utils.register_class(cls)
    bpy.types.Scene.monaca = PointerProperty(type=MonacaSettings)


def unregister() -> None:
    if hasattr(bpy.types.Scene, "monaca"):
        del bpy.types.Scene.monaca
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)


# ---------------------------------------------------------------------------------------
# Properties -> plain values for the pipeline
# ---------------------------------------------------------------------------------------


def setting_values(props) -> Dict[str, Any]:
    """``{dotted name: value}`` of every generated setting."""
    return {info.name: getattr(props, info.prop) for info in TABLE if hasattr(props, info.prop)}


def role_overrides(props) -> Dict[str, str]:
    return {r.role: r.bone for r in props.roles if r.bone}


def reset_state(props, *, keep_rate: bool = True) -> None:
    """Forgets what was made for another character or action: roles, contacts, key poses,
    overrides, the last schedule and (unless ``keep_rate``: the same source read another
    way) the source rate and the remembered frame range."""
    props.roles.clear()
    props.contacts.clear()
    props.keyposes.clear()
    props.keyposes_edited = False
    props.keyposes_fps = 0.0
    props.overrides.clear()
    props.overrides_index = 0
    props.schedule_json = ""
    props.last_summary = ""
    props.rate_warning = ""
    if not keep_rate:  # another source: its own rate and frame range
        props.source_fps = 0.0
        props.assumed_fps = 0.0
        props.source_range_set = False


def override_values(props) -> List[Dict[str, Any]]:
    """The overrides as ``{"start": key frame, <field>: value …}`` (the ticked fields)."""
    out = []
    for o in props.overrides:
        d: Dict[str, Any] = {"start": int(o.start)}
        for fname, _ in st.OVERRIDE_FIELDS:
            if getattr(o, f"use_{fname}", False):
                d[fname] = getattr(o, fname)
        out.append(d)
    return out


__all__ = ["MonacaSettings", "register", "unregister", "setting_values", "role_overrides",
           "override_values", "reset_state", "TABLE", "label"]
