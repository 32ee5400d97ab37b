"""The sidebar panel (3D View > Sidebar > MoNACA), step by step as the paper's Figure 3:
(A) character, (B) foot contacts, (C) key poses, (D) camera, (E) in-betweens, Apply."""

import bpy
from bpy.types import Panel, UIList

from . import markers
from . import properties as props_mod
from . import settings_table as st


def _setting(layout, props, dotted: str, **kw):
    prop = st.prop_name(dotted)
    if hasattr(props, prop):
        layout.prop(props, prop, **kw)


class MONACA_UL_frames(UIList):
    def draw_item(self, context, layout, _data, item, _icon, _active_data, _active_propname, index):
        props = context.scene.monaca
        wfps = getattr(props, "analysis_fps", 120.0)
        k = props.keyposes_fps or wfps
        src_fps = props.source_fps or context.scene.render.fps
        start = 0
        if props.source_action is not None:
            start = int(props.source_action.frame_range[0])
        scene_frame = start + item.frame * src_fps / k
        layout.label(text=markers.key_marker_name(index, item.kind or None))
        layout.label(text=f"frame {scene_frame:.0f}  (working {item.frame})")


class MONACA_UL_contacts(UIList):
    def draw_item(self, _context, layout, _data, item, _icon, _active_data, _active_propname, _index):
        row = layout.row(align=True)
        row.label(text=item.foot)
        row.prop(item, "first", text="")
        row.prop(item, "last", text="")


class MONACA_UL_overrides(UIList):
    def draw_item(self, context, layout, _data, item, _icon, _active_data, _active_propname, _index):
        props = context.scene.monaca
        wfps = getattr(props, "analysis_fps", 120.0)
        k = props.keyposes_fps or wfps
        keys = sorted({int(round(f.frame * wfps / k)) for f in props.keyposes})
        used = [f for f, _ in st.OVERRIDE_FIELDS if getattr(item, f"use_{f}", False)]
        if item.start in keys[:-1]:
            where = f"From K{keys.index(item.start) + 1}"
        else:
            where = "No key here any more"
            layout.alert = True
        layout.label(text=f"{where} (working {item.start}): {', '.join(used) or '(nothing yet)'}")


class _MonacaPanel:
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "MoNACA"


class _StepPanel(_MonacaPanel):
    """A step's sub-panel: shown once the package is found (the main panel explains why
    not otherwise)."""

    @classmethod
    def poll(cls, _context):
        from . import package_status  # noqa: PLC0415

        return package_status().ok


class MONACA_PT_main(_MonacaPanel, Panel):
    bl_label = "MoNACA"
    bl_idname = "MONACA_PT_main"

    def draw(self, context):
        from . import package_status  # noqa: PLC0415

        layout = self.layout
        status = package_status()
        if not status.ok:
            box = layout.box()
            box.alert = True
            box.label(text="MoNACA core not found", icon="ERROR")
            col = box.column(align=True)
            for line in _wrap(status.message, 48)[:10]:
                col.label(text=line)
            box.label(text="See Preferences > Add-ons > MoNACA.")
            return
        layout.label(text=status.message, icon="CHECKMARK")
        props = context.scene.monaca
        warning = rate_check(context)
        if warning:
            box = layout.box()
            box.alert = True
            box.label(text="Source rate?", icon="ERROR")
            col = box.column(align=True)
            for line in _wrap(warning, 48)[:6]:
                col.label(text=line)
        row = layout.row(align=True)
        row.scale_y = 1.4
        row.operator("monaca.convert", icon="PLAY")
        if props.last_summary:
            for line in _wrap(props.last_summary, 48)[:3]:
                layout.label(text=line)


class MONACA_PT_character(_StepPanel, Panel):
    bl_label = "(A) Character"
    bl_parent_id = "MONACA_PT_main"

    def draw(self, context):
        layout = self.layout
        props = context.scene.monaca
        layout.prop(props, "character")
        obj = props.character
        col = layout.column()
        col.prop(props, "pose_source")
        if props.pose_source == "EVALUATED":
            col.prop(props, "evaluated_fast")
        col.prop(props, "source_action")
        col.prop(props, "source_fps")
        rec = props.source_action.get("monaca_source_fps") if props.source_action else None
        if not props.source_fps and rec:
            col.label(text=f"Recorded rate: {float(rec):g} fps", icon="INFO")
        _setting(col, props, "analysis.fps")
        _setting(col, props, "method")
        row = layout.row()
        row.operator("monaca.detect_roles", icon="BONE_DATA")
        if len(props.roles) and obj is not None and obj.type == "ARMATURE":
            box = layout.box()
            for r in props.roles:
                box.prop_search(r, "bone", obj.data, "bones", text=r.role)


class MONACA_PT_contacts(_StepPanel, Panel):
    bl_label = "(B) Foot Contacts"
    bl_parent_id = "MONACA_PT_main"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        layout = self.layout
        props = context.scene.monaca
        for name in ("contacts.speed_threshold", "contacts.height_tolerance", "contacts.min_duration"):
            _setting(layout, props, name)
        layout.operator("monaca.detect_contacts", icon="SNAP_FACE")
        layout.template_list("MONACA_UL_contacts", "", props, "contacts", props, "contacts_index", rows=3)


class MONACA_PT_keyposes(_StepPanel, Panel):
    bl_label = "(C) Key Poses"
    bl_parent_id = "MONACA_PT_main"

    def draw(self, context):
        layout = self.layout
        props = context.scene.monaca
        for name in ("keyposes.filter_sigma", "keyposes.count", "keyposes.depth_threshold",
                     "keyposes.min_separation", "keyposes.tpose_guard", "keyposes.extremes"):
            _setting(layout, props, name)
        layout.operator("monaca.extract_keyposes", icon="KEYFRAME_HLT")
        layout.operator("monaca.detect_defects", icon="ERROR")
        row = layout.row()
        row.template_list("MONACA_UL_frames", "", props, "keyposes", props, "keyposes_index", rows=4)
        col = row.column(align=True)
        col.operator("monaca.keypose_add", icon="ADD", text="")
        col.operator("monaca.keypose_remove", icon="REMOVE", text="")
        op = layout.operator("monaca.select_helper", text="Speed Graph (Graph Editor)", icon="GRAPH")
        op.name = "MoNACA Speed"


class MONACA_PT_camera(_StepPanel, Panel):
    bl_label = "(D) Camera"
    bl_parent_id = "MONACA_PT_main"

    def draw(self, context):
        layout = self.layout
        props = context.scene.monaca
        layout.prop(props, "camera_mode", expand=True)
        if props.camera_mode == "USER":
            layout.prop(props, "camera")
        elif props.camera_mode == "MARKERS":
            bound = sum(1 for m in context.scene.timeline_markers if m.camera is not None)
            layout.label(text=f"{bound} marker(s) bound to cameras: one cut each, from the nearest key pose",
                         icon="MARKER_HLT")
        obj = props.character
        if obj is not None and obj.type == "ARMATURE":
            row = layout.row(align=True)
            row.prop_search(props, "face_bone", obj.data, "bones")
            row.prop(props, "face_axis", text="")
        if props.camera_mode == "AUTO":
            for name in ("cuts.enabled", "cuts.min_angle_deg", "cuts.min_duration",
                         "view.fov_deg", "view.orthographic", "view.margin"):
                _setting(layout, props, name)
        layout.prop(props, "show_triangle")
        layout.prop(props, "set_active_camera")
        layout.operator("monaca.select_viewpoint", icon="VIEW_CAMERA")


class MONACA_PT_inbetweens(_StepPanel, Panel):
    bl_label = "(E) In-betweens"
    bl_parent_id = "MONACA_PT_main"

    def draw(self, context):
        layout = self.layout
        props = context.scene.monaca
        col = layout.column()
        for name in ("inbetweens.count", "inbetweens.dtw_threshold", "timing.koma", "timing.hold",
                     "inbetweens.spacing", "inbetweens.curve", "timing.fps_out"):
            _setting(col, props, name)
        box = layout.box()
        box.label(text="Fast motion")
        for name in ("fast.enabled", "fast.threshold", "fast.omission", "fast.obake",
                     "timing.obake_hold"):
            _setting(box, props, name)
        box = layout.box()
        box.label(text="Pose editing")
        for name in ("pose_edit.twist_omission", "pose_edit.twist_threshold_deg",
                     "pose_edit.max_deviation_deg", "pose_edit.hand_pinning",
                     "pose_edit.foot_pinning"):
            _setting(box, props, name)
        layout.operator("monaca.extract_inbetweens", icon="IPO_CONSTANT")
        layout.label(text="Per-interval overrides (interval at the current frame):")
        row = layout.row()
        row.template_list("MONACA_UL_overrides", "", props, "overrides", props, "overrides_index", rows=3)
        col = row.column(align=True)
        col.operator("monaca.override_add", icon="ADD", text="")
        col.operator("monaca.override_remove", icon="REMOVE", text="")
        if 0 <= props.overrides_index < len(props.overrides):
            o = props.overrides[props.overrides_index]
            box = layout.box()
            box.prop(o, "start")
            for fname, _ in st.OVERRIDE_FIELDS:
                if not hasattr(o, fname):
                    continue
                r = box.row(align=True)
                r.prop(o, f"use_{fname}", text="")
                sub = r.row()
                sub.active = getattr(o, f"use_{fname}")
                sub.prop(o, fname)


#: Settings drawn in the step panels above; every other setting of the core's table (a
#: new one included) is drawn in "More Settings".
SHOWN = {
    "analysis.fps", "method",
    "contacts.speed_threshold", "contacts.height_tolerance", "contacts.min_duration",
    "keyposes.filter_sigma", "keyposes.count", "keyposes.depth_threshold",
    "keyposes.min_separation", "keyposes.tpose_guard", "keyposes.extremes",
    "cuts.enabled", "cuts.min_angle_deg", "cuts.min_duration", "view.fov_deg",
    "view.orthographic", "view.margin",
    "inbetweens.count", "inbetweens.dtw_threshold", "timing.koma", "timing.hold",
    "inbetweens.spacing", "inbetweens.curve", "timing.fps_out",
    "fast.enabled", "fast.threshold", "fast.omission", "fast.obake", "timing.obake_hold",
    "pose_edit.twist_omission", "pose_edit.twist_threshold_deg", "pose_edit.max_deviation_deg",
    "pose_edit.hand_pinning", "pose_edit.foot_pinning",
}


class MONACA_PT_more(_StepPanel, Panel):
    bl_label = "More Settings"
    bl_parent_id = "MONACA_PT_main"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        props = context.scene.monaca
        col = self.layout.column()
        for info in props_mod.TABLE:
            if info.name not in SHOWN:
                _setting(col, props, info.name)


class MONACA_PT_apply(_StepPanel, Panel):
    bl_label = "Apply"
    bl_parent_id = "MONACA_PT_main"

    def draw(self, context):
        layout = self.layout
        props = context.scene.monaca
        layout.prop(props, "fit_scene")
        layout.prop(props, "output_nla")
        layout.prop(props, "cut_cameras")
        layout.operator("monaca.apply", icon="CHECKMARK")


_RATE_CACHE: dict = {}


def rate_check(context) -> str:
    """The rate warning for the panel: the last read's, or (cached per character, action and
    rate) a read of the action when the rate would be the scene's and nothing was read yet."""
    props = context.scene.monaca
    if props.rate_warning:
        return props.rate_warning
    obj = props.character
    if props.source_fps > 0 or obj is None or obj.type != "ARMATURE":
        return ""
    ad = obj.animation_data
    action = ad.action if ad is not None else None
    if action is None or action.get("monaca_output") or action.get("monaca_source_fps"):
        return ""
    fps = props.assumed_fps or context.scene.render.fps / context.scene.render.fps_base
    key = (obj.name, action.name, float(fps), tuple(action.frame_range))
    if key not in _RATE_CACHE:
        _RATE_CACHE.clear()
        try:
            import monaca  # noqa: PLC0415

            from . import io_blender, rigs  # noqa: PLC0415

            motion, _rest, _pose = io_blender.armature_motion(monaca, obj, action, fps)
            _RATE_CACHE[key] = rigs.rate_warning(motion.world_positions(), fps)
        except Exception:  # a rig the reader cannot map: the operators will say so
            _RATE_CACHE[key] = ""
    return _RATE_CACHE[key]


def _wrap(text: str, width: int):
    import textwrap  # noqa: PLC0415

    return textwrap.wrap(text, width) or [""]


CLASSES = (
    MONACA_UL_frames,
    MONACA_UL_contacts,
    MONACA_UL_overrides,
    MONACA_PT_main,
    MONACA_PT_character,
    MONACA_PT_contacts,
    MONACA_PT_keyposes,
    MONACA_PT_camera,
    MONACA_PT_inbetweens,
    MONACA_PT_more,
    MONACA_PT_apply,
)


def register():
    for cls in CLASSES:
        bpy.utils.register_class(cls)


def unregister():
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)
