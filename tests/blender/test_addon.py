"""The Blender add-on in real Blender (the bpy module, headless): issue 8, "What must be shown".

The add-on package is registered straight from hosts/blender (tests/blender/conftest.py,
fixture `addon`); test_addon_install.py installs the built extension zip through Blender's
own extension system instead. Each clip of ../shared/mocap is imported with Blender's BVH
importer at its defaults (tests/blender/bpy_bvh_oracle.py), converted with the
``monaca.convert`` operator, and checked:

* the armature gets a NEW action whose keys sit on exactly the schedule's drawing frames,
  every key CONSTANT; the source action's F-Curve data is bit-for-bit unchanged;
* Blender's evaluated bone heads at every output frame equal the core's converted motion
  (same axis mapping: core (x, y, z) = Blender (X, Z, -Y)) within 1e-4·H;
* reading: the motion the add-on reads from the imported armature equals monaca's own BVH
  reader (position channels replacing OFFSET, as Blender reads them) within 1e-5·H;
* the camera holds one pose per cut (CONSTANT keys), that cut's camera;
* timeline markers for key poses and obake; obake drawings flagged by a keyed property.

The conversion is the package's real ``monaca.convert``; the assertions compare Blender with
the result object the operator used.

Undo: operators called from Python push no undo step unless called with ``undo=True``
(``bpy.ops.monaca.convert('EXEC_DEFAULT', True)``), which makes Blender push the step the
UI pushes after an UNDO operator; ``bpy.ops.ed.undo`` then needs a window/screen/area in
the context (``temp_override``), as it has in the UI. (Calling an operator with
``undo=True`` *inside* such an override crashes bpy 5.0.1 headless, even for
``object.select_all``; outside it, it works.)
"""

from __future__ import annotations

import contextlib
import hashlib
from pathlib import Path

import numpy as np
import pytest

import bpy_bvh_oracle as oracle_mod
from bpy_bvh_oracle import character_height

pytestmark = pytest.mark.blender

A = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])  # core = A @ Blender
POS_TOL = 1e-4   # × H, Blender vs the converted motion (issue 8)
READ_TOL = 1e-5  # × H, the motion read from the armature vs monaca's BVH reader (as issue 2)


# ---------------------------------------------------------------------------------------
# Helpers
# ---------------------------------------------------------------------------------------


def heads(bpy, arm) -> np.ndarray:
    """World heads of every pose bone (J, 3) at the current frame, in Blender axes."""
    mw = np.array([list(r) for r in arm.matrix_world])
    h = np.array([tuple(pb.head) for pb in arm.pose.bones])
    return h @ mw[:3, :3].T + mw[:3, 3]


def fcurves_of(bpy, id_block, action):
    from monaca_blender import io_blender

    return io_blender.action_fcurves_for_read(id_block, action)


def action_fingerprint(bpy, id_block, action, slot_identifier: str = "") -> dict:
    """Everything an F-Curve holds, per (data_path, index)."""
    from monaca_blender import io_blender

    out = {}
    for fc in io_blender.action_fcurves_for_read(id_block, action, slot_identifier):
        n = len(fc.keyframe_points)
        arrays = {}
        for prop, width in (("co", 2), ("handle_left", 2), ("handle_right", 2),
                            ("interpolation", 1), ("easing", 1), ("type", 1)):
            buf = np.empty(n * width, dtype=np.float32 if width == 2 else np.int32)
            fc.keyframe_points.foreach_get(prop, buf)
            arrays[prop] = buf.tobytes()
        out[(fc.data_path, fc.array_index)] = (arrays, fc.extrapolation, len(fc.modifiers),
                                               fc.mute, fc.group.name if fc.group else "")
    return out


def last_result(addon, bpy):
    from monaca_blender import operators

    return operators._RESULTS[bpy.context.scene.name][1]


def prepare(bpy, path: Path, fps: float):
    arm = oracle_mod.import_clip(path)
    scene = bpy.context.scene
    scene.monaca.character = arm
    scene.monaca.source_fps = fps
    return arm


def run(bpy, op: str, **kw):
    return getattr(bpy.ops.monaca, op)(**kw)


@contextlib.contextmanager
def ui_context(bpy):
    win = bpy.context.window_manager.windows[0]
    with bpy.context.temp_override(window=win, screen=win.screen, area=win.screen.areas[0]):
        yield


# ---------------------------------------------------------------------------------------
# Registration
# ---------------------------------------------------------------------------------------

IDNAMES = ("extract_keyposes", "select_viewpoint", "extract_inbetweens", "apply", "convert")


def test_register_unregister_twice(addon_module, bpy_module):
    """enable / disable / re-enable, twice, in one session: every class, the Scene property
    and the frame handler come and go, nothing is left behind."""
    bpy = bpy_module
    bpy.ops.wm.read_factory_settings(use_empty=True)
    from monaca_blender import handlers

    for _ in range(2):
        addon_module.register()
        for name in IDNAMES:
            getattr(bpy.ops.monaca, name).get_rna_type()  # raises if not registered
        assert hasattr(bpy.types.Scene, "monaca")
        assert hasattr(bpy.types, "MONACA_PT_main")
        assert bpy.app.handlers.frame_change_post.count(handlers.on_frame_change) == 1
        addon_module.unregister()
        assert not hasattr(bpy.types.Scene, "monaca")
        assert not hasattr(bpy.types, "MONACA_PT_main")
        for name in IDNAMES:
            with pytest.raises((KeyError, RuntimeError, AttributeError)):
                getattr(bpy.ops.monaca, name).get_rna_type()
        assert handlers.on_frame_change not in bpy.app.handlers.frame_change_post


def test_operators_are_undoable_and_named(addon):
    from monaca_blender import operators

    ids = {cls.bl_idname for cls in operators.CLASSES}
    assert {f"monaca.{n}" for n in IDNAMES} <= ids
    for cls in operators.CLASSES:
        assert {"REGISTER", "UNDO"} <= set(cls.bl_options), cls.bl_idname


def test_settings_properties_follow_the_core_table(addon, bpy_module):
    """Each setting of the core's table is a property with its default and range."""
    bpy = bpy_module
    from monaca_blender import properties

    import monaca

    # Generated from the installed package's own table: every setting of it, none else.
    assert properties.TABLE_ORIGIN == "core"
    assert [i.name for i in properties.TABLE] == [i["name"] for i in monaca.setting_infos()]
    rna = bpy.types.Scene.bl_rna.properties["monaca"].fixed_type
    for info in properties.TABLE:
        p = rna.properties[info.prop]
        if info.type in ("float", "int"):
            assert p.default == pytest.approx(info.default), info.name
            assert (p.hard_min, p.hard_max) == pytest.approx((info.min, info.max)), info.name
        elif info.type == "bool":
            assert p.default == info.default, info.name
        else:
            assert p.default == info.default and {i.identifier for i in p.enum_items} == set(info.choices)


# ---------------------------------------------------------------------------------------
# Converting every shared clip
# ---------------------------------------------------------------------------------------


@pytest.mark.mocap
def test_convert_clip(mocap_clip: Path, addon, bpy_module):
    import monaca
    from monaca_blender import io_blender

    bpy = bpy_module
    ref = monaca.read_bvh(str(mocap_clip), convention="replace")
    arm = prepare(bpy, mocap_clip, ref.fps)
    scene = bpy.context.scene
    source = arm.animation_data.action
    source_name = source.name
    slot_id = io_blender.slot_identifier_of(arm)
    before = action_fingerprint(bpy, arm, source)
    assert before, "the BVH importer made no F-Curves"

    assert run(bpy, "convert") == {"FINISHED"}
    result = last_result(addon, bpy)
    sched, motion = result.schedule, result.motion

    # --- reading: the add-on's motion is the clip as monaca reads it -------------------
    from monaca_blender import operators

    src = operators.read_source(bpy.context, monaca)
    P_ref = np.asarray(ref.world_positions())
    H_ref = character_height(P_ref)
    P_read = np.asarray(src.motion.world_positions())
    assert list(src.motion.joint_names) == list(ref.joint_names)
    err = np.abs(P_read - P_ref).max()
    assert err <= READ_TOL * H_ref, f"read motion differs from monaca's BVH reader by {err / H_ref:.3g}·H"

    # --- the source action is untouched, and a new action is assigned -----------------
    out = arm.animation_data.action
    assert out is not None and out != source and out.get(io_blender.PROP_OUTPUT)
    assert bpy.data.actions.get(source_name) == source
    assert source.users >= 1  # kept alive by scene.monaca.source_action, not orphaned
    assert action_fingerprint(bpy, arm, source, slot_id) == before
    if io_blender.is_slotted():
        assert len(out.slots) == 1 and out.slots[0].target_id_type == "OBJECT"
        assert arm.animation_data.action_slot == out.slots[0]
    if bpy.app.version >= (5, 0, 0):
        assert not hasattr(out, "fcurves")  # 5.0: channelbags only

    # --- keys on exactly the drawings' frames, CONSTANT -------------------------------
    start = src.frame_start
    assert scene.render.fps / scene.render.fps_base == pytest.approx(sched.fps_out)
    expect = np.array([start + d.out_frame for d in sched.drawings], dtype=float)
    constant = bpy.types.Keyframe.bl_rna.properties["interpolation"].enum_items["CONSTANT"].value
    curves = fcurves_of(bpy, arm, out)
    assert curves
    paths = {(fc.data_path, fc.array_index) for fc in curves}
    for pb in arm.pose.bones:
        prop = {"QUATERNION": "rotation_quaternion", "AXIS_ANGLE": "rotation_axis_angle"}.get(
            pb.rotation_mode, "rotation_euler")
        assert (pb.path_from_id(prop), 0) in paths, pb.name
    for fc in curves:
        n = len(fc.keyframe_points)
        co = np.empty(2 * n, dtype=np.float32)
        fc.keyframe_points.foreach_get("co", co)
        interp = np.empty(n, dtype=np.int32)
        fc.keyframe_points.foreach_get("interpolation", interp)
        assert np.all(interp == constant), fc.data_path
        if fc.data_path.endswith(".scale"):
            assert n == 1
            continue
        np.testing.assert_array_equal(co[0::2], expect.astype(np.float32), err_msg=fc.data_path)

    # --- every output frame: Blender's bone heads = the converted motion --------------
    P_out = np.asarray(motion.world_positions())
    names = [pb.name for pb in arm.pose.bones]
    cols = [list(motion.joint_names).index(n) for n in names]
    H = character_height(P_out)
    B = np.empty((sched.num_out_frames, len(names), 3))
    obake = np.empty(len(sched.drawings))
    draw_at = {d.out_frame: i for i, d in enumerate(sched.drawings)}
    for k in range(sched.num_out_frames):
        scene.frame_set(start + k)
        B[k] = heads(bpy, arm)
        if k in draw_at:
            obake[draw_at[k]] = arm[io_blender.PROP_OBAKE]
    err = np.abs(B @ A.T - P_out[:, cols]).max(axis=(0, 2))
    worst = int(np.argmax(err))
    assert err.max() <= POS_TOL * H, (
        f"{mocap_clip.name}: Blender's heads differ from the converted motion by "
        f"{err.max() / H:.3g}·H (bone {names[worst]})")

    # --- obake flagged, markers ---------------------------------------------------------
    np.testing.assert_array_equal(obake, [1.0 if d.role == "obake" else 0.0 for d in sched.drawings])
    markers = {(m.name, m.frame) for m in scene.timeline_markers}
    from monaca_blender import markers as mk

    keys = [d for d in sched.drawings if d.role == "key"]
    index = {f: i for i, f in enumerate(sched.keyposes)}
    assert {(mk.key_marker_name(index[d.source_frame], sched.keyposes_kind[index[d.source_frame]]),
             start + d.out_frame) for d in keys} <= markers
    assert {("obake", start + d.out_frame) for d in sched.drawings if d.role == "obake"} <= markers

    # --- the camera: one CONSTANT key per cut, that cut's camera at every frame ---------
    cam = scene.camera
    assert cam is not None and cam.get("monaca_camera")
    cam_curves = fcurves_of(bpy, cam, cam.animation_data.action)
    assert {fc.data_path for fc in cam_curves} == {"location", "rotation_quaternion"}
    for fc in cam_curves:
        assert len(fc.keyframe_points) == len(sched.cuts)
        assert all(kp.interpolation == "CONSTANT" for kp in fc.keyframe_points)
        assert [kp.co[0] for kp in fc.keyframe_points] == [start + c.out_start for c in sched.cuts]
    for c in sched.cuts:
        for k in sorted({c.out_start, (c.out_start + c.out_end - 1) // 2, c.out_end - 1}):
            scene.frame_set(start + k)
            mw = np.array([list(r) for r in cam.matrix_world])
            pos = A.T @ np.asarray(c.camera.position)
            tgt = A.T @ np.asarray(c.camera.target)
            np.testing.assert_allclose(mw[:3, 3], pos, atol=1e-5 * max(H, np.abs(pos).max()))
            fwd = (tgt - pos) / np.linalg.norm(tgt - pos)
            np.testing.assert_allclose(-mw[:3, 2] / np.linalg.norm(mw[:3, 2]), fwd, atol=1e-5)
            frame = cam.data.view_frame(scene=scene)
            half = min(abs(frame[0][0]), abs(frame[0][1]))
            fov = np.degrees(2 * np.arctan(half / abs(frame[0][2])))
            assert fov == pytest.approx(c.camera.fov_deg, abs=1e-3)


# ---------------------------------------------------------------------------------------
# The steps one by one, on one clip
# ---------------------------------------------------------------------------------------


@pytest.fixture
def synthetic_bvh(tmp_path_factory):
    """A short clip of monaca's synthetic generator written as BVH (no shared data needed)."""
    import monaca

    path = tmp_path_factory.mktemp("clip") / "synthetic.bvh"
    if not path.exists():
        monaca.write_bvh(monaca.synthetic_clip(seconds=3.0), str(path))
    return path


def test_steps(addon, bpy_module, synthetic_bvh):
    import monaca
    from monaca import analysis
    from monaca_blender import io_blender, operators

    bpy = bpy_module
    arm = prepare(bpy, synthetic_bvh, 120.0)
    scene = bpy.context.scene
    props = scene.monaca

    assert run(bpy, "detect_roles") == {"FINISHED"}
    assert {r.role for r in props.roles} == set(monaca.role_names())
    assert all(r.bone in arm.data.bones for r in props.roles)

    assert run(bpy, "detect_contacts") == {"FINISHED"}
    assert len(props.contacts) > 0 and all(c.first <= c.last for c in props.contacts)

    # (C) key poses as the conversion picks them (valleys and extremes), markers on the
    # source timeline with each key's kind (K3·x for an extreme)
    assert run(bpy, "extract_keyposes") == {"FINISHED"}
    src = operators.read_source(bpy.context, monaca)
    sched = monaca.convert(src.motion).schedule  # source is at the working rate
    expect, kinds = list(sched.keyposes), list(sched.keyposes_kind)
    assert "extreme" in kinds  # the synthetic clip's throw
    assert [k.frame for k in props.keyposes] == [int(f) for f in expect]
    assert [k.kind for k in props.keyposes] == kinds
    markers = sorted((m.frame, m.name) for m in scene.timeline_markers)
    suffix = {"valley": "", "extreme": "\u00b7x", "fixed": "\u00b7f", "contact": "\u00b7c"}
    assert markers == [(src.frame_start + int(f), f"K{i + 1}{suffix[k]}") for i, (f, k) in enumerate(zip(expect, kinds))]
    # the valleys among them are the speed distribution's (paper §4.1)
    valleys = set(int(f) for f in analysis.select_keyposes(src.motion).keyposes)
    assert {f for f, k in zip(expect, kinds) if k == "valley"} <= valleys
    speed = bpy.data.objects[io_blender.SPEED_NAME]
    curves = fcurves_of(bpy, speed, speed.animation_data.action)
    assert {fc.data_path for fc in curves} == {'["speed"]', '["speed_filtered"]'}
    # the speed graph marks the extremes (Blender's EXTREME keyframe type)
    for fc in curves:
        marked = [i for i, kp in enumerate(fc.keyframe_points) if kp.type == "EXTREME"]
        assert marked == [f for f, k in zip(expect, kinds) if k == "extreme"]

    # add / remove a key pose at the current frame
    n = len(props.keyposes)
    frame = src.frame_start + (int(expect[0]) + int(expect[1])) // 2
    scene.frame_set(frame)
    assert run(bpy, "keypose_add") == {"FINISHED"}
    assert len(props.keyposes) == n + 1 and (frame - src.frame_start) in [k.frame for k in props.keyposes]
    assert [k.kind for k in props.keyposes if k.frame == frame - src.frame_start] == ["fixed"]
    assert run(bpy, "keypose_remove") == {"FINISHED"}
    assert [k.frame for k in props.keyposes] == [int(f) for f in expect]
    assert [k.kind for k in props.keyposes] == kinds

    # (D) viewpoint: MoNACA's camera with a key per cut, the pose triangle on the bones
    assert run(bpy, "select_viewpoint") == {"FINISHED"}
    cam = bpy.data.objects[io_blender.CAMERA_NAME]
    loc = [fc for fc in fcurves_of(bpy, cam, cam.animation_data.action) if fc.data_path == "location"]
    assert len(loc) == 3 and len(loc[0].keyframe_points) >= 1
    tri = bpy.data.objects[io_blender.TRIANGLE_NAME]
    frame = src.frame_start + 100
    scene.frame_set(frame)
    t = list(tri["monaca_triangles"])[3 * 100:3 * 100 + 3]
    h = heads(bpy, arm)
    names = list(tri["monaca_bones"])
    bone_index = [p.name for p in arm.pose.bones]
    got = np.array([tuple(tri.matrix_world @ v.co) for v in tri.data.vertices])
    want = np.array([h[bone_index.index(names[i])] for i in t])
    np.testing.assert_allclose(got, want, atol=1e-4)

    # (E) overrides chosen on the timeline
    scene.frame_set(src.frame_start + int(expect[1]) + 1)
    assert run(bpy, "override_add") == {"FINISHED"}
    # stored by the interval's start key (issue 17), handed to the core by index
    assert len(props.overrides) == 1 and props.overrides[0].start == int(expect[1])
    props.overrides[0].use_koma = True
    props.overrides[0].koma = 2
    sj = operators.settings_json(bpy.context, src)
    assert sj["intervals"] == [{"interval": 1, "koma": 2}]
    assert sj["keyposes"]["frames"] == [int(f) for f in expect]
    # a key added before it: the override stays on its interval (now the third)
    scene.frame_set(src.frame_start + (int(expect[0]) + int(expect[1])) // 2)
    assert run(bpy, "keypose_add") == {"FINISHED"}
    sj = operators.settings_json(bpy.context, src)
    assert sj["keyposes"]["frames"][2] == int(expect[1])
    assert sj["intervals"] == [{"interval": 2, "koma": 2}]
    # its start key removed: the override no longer applies to any interval
    scene.frame_set(src.frame_start + int(expect[1]))
    assert run(bpy, "keypose_remove") == {"FINISHED"}
    assert "intervals" not in operators.settings_json(bpy.context, src)
    operators.store_keyposes(props, [int(f) for f in expect], 120.0)
    assert run(bpy, "override_remove") == {"FINISHED"}
    assert len(props.overrides) == 0

    assert run(bpy, "extract_inbetweens") == {"FINISHED"}
    result = last_result(addon, bpy)
    assert arm.animation_data.action.get(io_blender.PROP_OUTPUT) is None  # not applied yet
    assert run(bpy, "apply") == {"FINISHED"}
    assert last_result(addon, bpy) is result  # Apply reused the computed result
    out = arm.animation_data.action
    assert out.get(io_blender.PROP_OUTPUT)
    # converting again makes a new version, still from the source action; the first is kept
    assert run(bpy, "convert") == {"FINISHED"}
    assert sorted(a.name for a in bpy.data.actions if a.get(io_blender.PROP_OUTPUT) and
                  a.get(io_blender.PROP_SOURCE) == props.source_action.name) == [
        "synthetic.monaca", "synthetic.monaca.001"]
    assert props.source_action.name == "synthetic"


@pytest.fixture
def glitched_bvh(tmp_path_factory):
    """The synthetic clip with its root moved by 2 H on frame 150 (a capture glitch)."""
    import monaca

    path = tmp_path_factory.mktemp("glitch") / "glitched.bvh"
    m = monaca.synthetic_clip(seconds=3.0)
    H = monaca.convert(m).schedule.source.height
    tr = m.translations.copy()
    tr[150, 0, 0] += 2 * H
    monaca.write_bvh(monaca.Motion.from_arrays(m.joint_names, m.parents, m.skeleton.offsets, m.fps, m.rotations,
                                               m.translated_joints, tr, m.skeleton.rotation_orders, m.convention),
                     str(path))
    return path


def test_detect_defects_marks_the_timeline_only(addon, bpy_module, glitched_bvh):
    """(C) Detect Capture Defects marks the glitch frame as the conversion finds it; the
    source action is left as it was (issue 16)."""
    import monaca
    from monaca_blender import operators

    bpy = bpy_module
    arm = prepare(bpy, glitched_bvh, 120.0)
    scene = bpy.context.scene
    action = arm.animation_data.action
    before = action_fingerprint(bpy, arm, action)
    assert run(bpy, "detect_defects") == {"FINISHED"}
    src = operators.read_source(bpy.context, monaca)
    spikes = [d for d in monaca.convert(src.motion).schedule.defects if d.kind == "spike"]
    assert [d.frames for d in spikes] == [(150, 150)]
    markers = {(m.name, m.frame) for m in scene.timeline_markers}
    assert ("spike: repaired", src.frame_start + 150) in markers
    assert arm.animation_data.action == action
    assert action_fingerprint(bpy, arm, action) == before


def test_convert_picks_keys_afresh_unless_edited(addon, bpy_module, synthetic_bvh):
    """Convert follows the current key pose settings; keys added or removed by hand in (C)
    are kept (and the pose triangle follows the output after Apply)."""
    from monaca_blender import io_blender

    bpy = bpy_module
    prepare(bpy, synthetic_bvh, 120.0)
    scene = bpy.context.scene
    props = scene.monaca
    assert run(bpy, "select_viewpoint") == {"FINISHED"}
    assert run(bpy, "convert") == {"FINISHED"}
    n_auto = len(last_result(addon, bpy).schedule.keyposes)
    props.keyposes_count = 1
    assert run(bpy, "convert") == {"FINISHED"}
    keys = list(last_result(addon, bpy).schedule.keyposes)
    kinds = list(last_result(addon, bpy).schedule.keyposes_kind)
    # first, last and the one strongest valley, and the extremes
    assert len(keys) - kinds.count("extreme") == 3 and len(keys) < n_auto
    assert [k.frame for k in props.keyposes] == keys and not props.keyposes_edited
    # a key added by hand (on the output timeline: the drawing shown at the current frame)
    sched = last_result(addon, bpy).schedule
    d = [d for d in sched.drawings if d.role != "key"][len(sched.drawings) // 3]
    scene.frame_set(scene.frame_start + d.out_frame)
    assert run(bpy, "keypose_add") == {"FINISHED"}
    assert props.keyposes_edited and d.source_frame in [k.frame for k in props.keyposes]
    assert run(bpy, "convert") == {"FINISHED"}
    sched = last_result(addon, bpy).schedule
    assert d.source_frame in sched.keyposes and len(sched.keyposes) == len(keys) + 1
    # the triangle shows, on an output frame, the triangle of the drawing shown there
    tri = bpy.data.objects[io_blender.TRIANGLE_NAME]
    src_tris = list(tri["monaca_source_triangles"])
    arm = props.character
    names = list(tri["monaca_bones"])
    for d in sched.drawings[::7]:
        scene.frame_set(scene.frame_start + d.out_frame)
        h = dict(zip([p.name for p in arm.pose.bones], heads(bpy, arm)))
        want = np.array([h[names[i]] for i in src_tris[3 * d.source_frame:3 * d.source_frame + 3]])
        got = np.array([tuple(tri.matrix_world @ v.co) for v in tri.data.vertices])
        np.testing.assert_allclose(got, want, atol=1e-4)


def test_slotted_fallbacks_without_anim_utils_helpers(addon, bpy_module, synthetic_bvh, monkeypatch):
    """Blender 4.4 has slotted actions but not every bpy_extras.anim_utils helper 5.0 has
    (action_ensure_channelbag_for_slot came later): with the helpers removed, the add-on's
    own layer/strip/channelbag path writes and reads the same keys."""
    bpy = bpy_module
    from monaca_blender import io_blender

    if not io_blender.is_slotted():
        pytest.skip("legacy actions (Blender < 4.4): no channelbags")
    from bpy_extras import anim_utils

    arm = prepare(bpy, synthetic_bvh, 120.0)  # (Blender's own importer needs the helpers)
    for name in ("action_ensure_channelbag_for_slot", "action_get_channelbag_for_slot",
                 "action_get_first_suitable_slot"):
        monkeypatch.delattr(anim_utils, name, raising=False)
    assert run(bpy, "convert") == {"FINISHED"}
    sched = last_result(addon, bpy).schedule
    out = arm.animation_data.action
    curves = io_blender.action_fcurves_for_read(arm, out)
    assert curves and len(out.layers) == 1 and len(out.layers[0].strips) == 1
    start = bpy.context.scene.frame_start
    for fc in curves:
        assert [kp.co[0] for kp in fc.keyframe_points] == [start + d.out_frame for d in sched.drawings]


def test_user_camera(addon, bpy_module, synthetic_bvh):
    """(D) 'Use My Camera': the core gets that camera (in core axes) as its one cut, and the
    user's camera object is not animated."""
    bpy = bpy_module
    from mathutils import Vector

    prepare(bpy, synthetic_bvh, 120.0)
    scene = bpy.context.scene
    cam = bpy.data.objects.new("MyCam", bpy.data.cameras.new("MyCam"))
    scene.collection.objects.link(cam)
    cam.location = (0.5, -6.0, 1.2)
    direction = Vector((0.0, 0.0, 1.0)) - cam.location
    cam.rotation_euler = direction.to_track_quat("-Z", "Y").to_euler()
    bpy.context.view_layer.update()
    scene.monaca.camera_mode = "USER"
    scene.monaca.camera = cam
    assert run(bpy, "convert") == {"FINISHED"}
    sched = last_result(addon, bpy).schedule
    assert len(sched.cuts) == 1
    c = sched.cuts[0].camera
    np.testing.assert_allclose(c.position, A @ np.array(cam.location), atol=1e-6)
    fwd = -np.array(cam.matrix_world.to_3x3().col[2])
    d = np.asarray(c.target) - np.asarray(c.position)
    np.testing.assert_allclose(d / np.linalg.norm(d), A @ fwd, atol=1e-6)
    assert scene.camera == cam and cam.animation_data is None
    assert bpy.data.objects.get("MoNACA Camera") is None


def test_camera_markers_are_the_cut_plan(addon, bpy_module, synthetic_bvh):
    """(D) 'My Camera Markers': the cameras bound to the user's markers are the cuts (core
    cuts.plan), each from the key pose nearest its marker, used as is; the user's markers and
    cameras are left as they were, and two markers nearest one key pose are a report naming
    the marker."""
    bpy = bpy_module
    bpy.ops.wm.read_factory_settings(use_empty=True)
    arm = prepare(bpy, synthetic_bvh, 120.0)
    scene = bpy.context.scene
    start = int(arm.animation_data.action.frame_range[0])  # the source's frame of working frame 0 (120 fps both)
    assert run(bpy, "convert") == {"FINISHED"}  # the automatic cuts, for the key poses
    keys = list(last_result(addon, bpy).schedule.keyposes)
    k3 = start + keys[2]

    def camera(name, location):
        cam = bpy.data.objects.new(name, bpy.data.cameras.new(name))
        scene.collection.objects.link(cam)
        cam.location = location
        direction = Vector((0.0, 0.0, 1.0)) - cam.location
        cam.rotation_euler = direction.to_track_quat("-Z", "Y").to_euler()
        return cam

    from mathutils import Vector

    wide, close = camera("Wide", (0.5, -6.0, 1.2)), camera("Close", (3.0, -2.0, 1.0))
    bpy.context.view_layer.update()
    m1 = scene.timeline_markers.new("Wide", frame=start)
    m1.camera = wide
    m2 = scene.timeline_markers.new("Close", frame=k3 + 2)
    m2.camera = close
    scene.timeline_markers.new("a note", frame=k3 + 5)  # no camera: not a cut
    late = scene.timeline_markers.new("Late", frame=start + 100000)  # after the source: left out, said
    late.camera = close
    user_markers = sorted((m.name, m.frame, m.camera.name if m.camera else "") for m in scene.timeline_markers
                          if m.name in ("Wide", "Close", "a note"))
    scene.monaca.camera_mode = "MARKERS"
    assert run(bpy, "convert") == {"FINISHED"}
    assert "camera marker 'Late' is at or after the source's end: left out" in scene.monaca.last_summary
    scene.timeline_markers.remove(late)
    sched = last_result(addon, bpy).schedule
    assert list(sched.keyposes) == keys
    assert len(sched.cuts) == 2
    np.testing.assert_allclose(sched.cuts[0].camera.position, A @ np.array(wide.location), atol=1e-6)
    np.testing.assert_allclose(sched.cuts[1].camera.position, A @ np.array(close.location), atol=1e-6)
    assert all(d.cut == (1 if d.interval >= 2 else 0) for d in sched.drawings)  # from K3, the nearest key
    assert sorted((m.name, m.frame, m.camera.name if m.camera else "") for m in scene.timeline_markers
                  if m.name in ("Wide", "Close", "a note")) == user_markers
    assert wide.animation_data is None and close.animation_data is None
    out_cam = bpy.data.objects.get("MoNACA Camera")
    assert out_cam is not None and out_cam.animation_data is not None  # the output's camera, cut on its frames

    m3 = scene.timeline_markers.new("Insert", frame=k3 + 1)
    m3.camera = wide
    _report_error(bpy, "convert", "camera marker 'Close' (cuts.plan[2])")
    scene.timeline_markers.remove(m3)
    for m in [m for m in scene.timeline_markers if m.camera is not None]:
        m.camera = None
    _report_error(bpy, "convert", "needs markers bound to cameras")


# ---------------------------------------------------------------------------------------
# Undo
# ---------------------------------------------------------------------------------------


def scene_state(bpy) -> dict:
    scene = bpy.context.scene
    p = scene.monaca
    acts = {}
    for a in bpy.data.actions:
        h = hashlib.sha1()
        for layer in getattr(a, "layers", []):
            for strip in layer.strips:
                for cb in strip.channelbags:
                    for fc in cb.fcurves:
                        co = np.empty(2 * len(fc.keyframe_points), dtype=np.float32)
                        fc.keyframe_points.foreach_get("co", co)
                        h.update(fc.data_path.encode() + bytes([fc.array_index]) + co.tobytes())
        acts[a.name] = h.hexdigest()
    return {
        "objects": sorted((o.name, o.type) for o in bpy.data.objects),
        "actions": acts,
        "armature_action": {o.name: (o.animation_data.action.name if o.animation_data and
                                     o.animation_data.action else None) for o in bpy.data.objects},
        "markers": sorted((m.name, m.frame) for m in scene.timeline_markers),
        "scene": (scene.render.fps, scene.render.fps_base, scene.frame_start, scene.frame_end,
                  scene.camera.name if scene.camera else None),
        "props": (p.character.name if p.character else None,
                  p.source_action.name if p.source_action else None, p.source_fps,
                  [k.frame for k in p.keyposes], [(r.role, r.bone) for r in p.roles],
                  [(c.foot, c.first, c.last) for c in p.contacts], len(p.overrides),
                  p.schedule_json, p.last_summary),
    }


UNDO_STEPS = ("detect_roles", "detect_contacts", "extract_keyposes", "keypose_add",
              "select_viewpoint", "extract_inbetweens", "apply", "convert")


@pytest.mark.parametrize("op", UNDO_STEPS)
def test_undo_restores_the_scene(op, addon, bpy_module, synthetic_bvh):
    """Each operator pushes its own undo step (called as the UI calls it) and one undo
    brings back the scene exactly as it was before: objects, actions and their keys, the
    armature's action, markers, scene rate/range/camera and the add-on's own state."""
    bpy = bpy_module
    prepare(bpy, synthetic_bvh, 120.0)
    scene = bpy.context.scene
    if op == "keypose_add":
        assert run(bpy, "extract_keyposes") == {"FINISHED"}
        scene.frame_set(scene.frame_current + 37)
    if op == "apply":
        assert run(bpy, "extract_inbetweens") == {"FINISHED"}
    with ui_context(bpy):
        bpy.ops.ed.undo_push(message="setup")
    bpy.context.scene.timeline_markers.new("sentinel", frame=2)
    with ui_context(bpy):
        bpy.ops.ed.undo_push(message="before")
    before = scene_state(bpy)
    assert getattr(bpy.ops.monaca, op)("EXEC_DEFAULT", True) == {"FINISHED"}
    after = scene_state(bpy)
    assert after != before, f"{op} changed nothing"
    with ui_context(bpy):
        assert bpy.ops.ed.undo() == {"FINISHED"}
    restored = scene_state(bpy)
    # the sentinel proves the undo went back to "before" (the operator's own step), not
    # further back to "setup"
    assert ("sentinel", 2) in restored["markers"]
    assert restored == before


# ---------------------------------------------------------------------------------------
# Errors are reports
# ---------------------------------------------------------------------------------------


def _report_error(bpy, op: str, match: str):
    with pytest.raises(RuntimeError) as info:
        run(bpy, op)
    text = str(info.value)
    assert "Traceback" not in text
    assert match in text, text


def test_errors_are_reports(addon, bpy_module, synthetic_bvh, monkeypatch):
    import monaca_blender
    from monaca_blender import io_blender, pipeline

    bpy = bpy_module
    bpy.ops.wm.read_factory_settings(use_empty=True)
    _report_error(bpy, "convert", "choose the character")

    arm = prepare(bpy, synthetic_bvh, 120.0)
    source = arm.animation_data.action
    props = bpy.context.scene.monaca

    # a bone override the core rejects: its message, as a report
    r = props.roles.add()
    r.role, r.bone = "head", "NoSuchBone"
    _report_error(bpy, "convert", "NoSuchBone")
    props.roles.clear()

    # anything unexpected inside the computation: a report naming it, nothing written
    def boom(*_a, **_k):
        raise ZeroDivisionError("simulated failure")

    monkeypatch.setattr(pipeline, "convert_cached", boom)
    _report_error(bpy, "convert", "ZeroDivisionError: simulated failure")
    assert arm.animation_data.action == source
    assert not [a for a in bpy.data.actions if a.get(io_blender.PROP_OUTPUT)]
    monkeypatch.undo()

    # a rig the mapping cannot represent
    arm.scale = (1.0, 2.0, 1.0)
    bpy.context.view_layer.update()
    _report_error(bpy, "convert", "not uniform")
    arm.scale = (1.0, 1.0, 1.0)
    bpy.context.view_layer.update()

    # the package missing: the panel's message, as a report
    missing = pipeline.PackageStatus(None, "MoNACA's core package 'monaca' was not found (test)")
    monkeypatch.setattr(monaca_blender, "_STATUS", missing)
    _report_error(bpy, "convert", "was not found")
    monkeypatch.undo()


def test_missing_package_is_explained(addon_module):
    """import_monaca never raises; it says what it tried."""
    from monaca_blender import pipeline

    status = pipeline.import_monaca(["/nonexistent/folder"])
    assert status.ok  # the environment's monaca is found first
    import sys

    saved = sys.modules.get("monaca")
    sys.modules["monaca"] = None  # makes `import monaca` fail
    try:
        status = pipeline.import_monaca(["/nonexistent/folder"])
    finally:
        sys.modules["monaca"] = saved
    assert not status.ok
    assert "not found" in status.message and "/nonexistent/folder" in status.message


# ---------------------------------------------------------------------------------------
# The panel (drawn into a recording layout: a headless Blender has no sidebar to draw in)
# ---------------------------------------------------------------------------------------


class RecordingLayout:
    """Stands in for ``UILayout``: records what is drawn and checks that every property,
    search collection, operator and list the panel names exists."""

    def __init__(self, bpy, log):
        object.__setattr__(self, "_bpy", bpy)
        object.__setattr__(self, "log", log)

    def __setattr__(self, name, value):  # alert, active, scale_y, enabled ...
        self.log.append(("set", name, value))

    def _child(self, *_a, **_k):
        return RecordingLayout(self._bpy, self.log)

    row = column = box = split = _child

    def label(self, text="", icon="NONE", **_k):
        self.log.append(("label", text, icon))

    def prop(self, data, name, **_k):
        assert name in data.bl_rna.properties, f"{type(data).__name__} has no property {name!r}"
        self.log.append(("prop", name))

    def prop_search(self, data, name, search_data, search_name, **_k):
        assert name in data.bl_rna.properties, name
        assert search_name in search_data.bl_rna.properties, search_name
        self.log.append(("prop_search", name))

    def operator(self, idname, **_k):
        module, op = idname.split(".")
        getattr(getattr(self._bpy.ops, module), op).get_rna_type()  # raises if unknown
        self.log.append(("operator", idname))

        class Props:  # operator properties set by the panel
            pass

        return Props()

    def template_list(self, listtype, _list_id, data, prop, active_data, active_prop, **_k):
        cls = getattr(self._bpy.types, listtype)
        assert prop in data.bl_rna.properties and active_prop in active_data.bl_rna.properties
        for i, item in enumerate(getattr(data, prop)):
            cls.draw_item(cls, self._bpy.context, RecordingLayout(self._bpy, self.log), data,
                          item, 0, active_data, active_prop, i)
        self.log.append(("list", listtype))


def _draw_all(bpy, log):
    from types import SimpleNamespace

    from monaca_blender import panels

    for cls in panels.CLASSES:
        if issubclass(cls, bpy.types.Panel):
            cls.draw(SimpleNamespace(layout=RecordingLayout(bpy, log)), bpy.context)


def test_panel_draws(addon, bpy_module, synthetic_bvh, monkeypatch):
    import monaca_blender
    from monaca_blender import pipeline, properties

    bpy = bpy_module
    prepare(bpy, synthetic_bvh, 120.0)
    assert run(bpy, "detect_roles") == {"FINISHED"}
    assert run(bpy, "detect_contacts") == {"FINISHED"}
    assert run(bpy, "convert") == {"FINISHED"}
    bpy.context.scene.frame_set(bpy.context.scene.frame_start + 30)
    assert run(bpy, "override_add") == {"FINISHED"}
    log = []
    _draw_all(bpy, log)
    drawn = {e[1] for e in log if e[0] in ("prop", "prop_search")}
    ops = {e[1] for e in log if e[0] == "operator"}
    assert {f"monaca.{n}" for n in IDNAMES} <= ops
    assert {"monaca.keypose_add", "monaca.keypose_remove", "monaca.override_add",
            "monaca.detect_contacts"} <= ops
    # every setting of the core's table is somewhere in the panel
    assert {info.prop for info in properties.TABLE} <= drawn
    assert {"character", "camera_mode", "face_bone", "show_triangle"} <= drawn
    assert {e[1] for e in log if e[0] == "list"} == {"MONACA_UL_frames", "MONACA_UL_contacts",
                                                      "MONACA_UL_overrides"}

    # the package missing: the panel says so, clearly
    missing = pipeline.PackageStatus(None, "MoNACA's core package 'monaca' was not found (test)")
    monkeypatch.setattr(monaca_blender, "_STATUS", missing)
    log = []
    _draw_all(bpy, log)
    assert ("label", "MoNACA core not found", "ERROR") in log
    assert ("set", "alert", True) in log


# ---------------------------------------------------------------------------------------
# A hand-made rig: bone rolls, mixed rotation modes, sparse Bezier keys, a rotated and
# scaled object (as FBX imports come in)
# ---------------------------------------------------------------------------------------

RIG = {  # name: (parent, head, tail) in armature space, Z up, a figure ~1.8 units tall
    "Hips": (None, (0, 0, 1.0), (0, 0, 1.1)),
    "Spine": ("Hips", (0, 0, 1.1), (0, 0.02, 1.4)),
    "Neck": ("Spine", (0, 0.02, 1.4), (0, 0, 1.55)),
    "Head": ("Neck", (0, 0, 1.55), (0, 0, 1.8)),
    "LeftArm": ("Spine", (0.2, 0, 1.4), (0.45, 0, 1.4)),
    "LeftForeArm": ("LeftArm", (0.45, 0, 1.4), (0.7, -0.02, 1.4)),
    "LeftHand": ("LeftForeArm", (0.7, -0.02, 1.4), (0.8, -0.02, 1.4)),
    "RightArm": ("Spine", (-0.2, 0, 1.4), (-0.45, 0, 1.4)),
    "RightForeArm": ("RightArm", (-0.45, 0, 1.4), (-0.7, -0.02, 1.4)),
    "RightHand": ("RightForeArm", (-0.7, -0.02, 1.4), (-0.8, -0.02, 1.4)),
    "LeftUpLeg": ("Hips", (0.1, 0, 1.0), (0.1, 0.01, 0.55)),
    "LeftLeg": ("LeftUpLeg", (0.1, 0.01, 0.55), (0.1, -0.02, 0.1)),
    "LeftFoot": ("LeftLeg", (0.1, -0.02, 0.1), (0.1, -0.15, 0.0)),
    "RightUpLeg": ("Hips", (-0.1, 0, 1.0), (-0.1, 0.01, 0.55)),
    "RightLeg": ("RightUpLeg", (-0.1, 0.01, 0.55), (-0.1, -0.02, 0.1)),
    "RightFoot": ("RightLeg", (-0.1, -0.02, 0.1), (-0.1, -0.15, 0.0)),
}


def make_rig(bpy, frames=121):
    rng = np.random.default_rng(8)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    data = bpy.data.armatures.new("Rig")
    arm = bpy.data.objects.new("Rig", data)
    bpy.context.scene.collection.objects.link(arm)
    bpy.context.view_layer.objects.active = arm
    bpy.ops.object.mode_set(mode="EDIT")
    for name, (parent, head, tail) in RIG.items():
        eb = data.edit_bones.new(name)
        eb.head, eb.tail = head, tail
        eb.roll = float(rng.uniform(-np.pi, np.pi))  # arbitrary rolls, as FBX/glTF rigs have
        if parent:
            eb.parent = data.edit_bones[parent]
    bpy.ops.object.mode_set(mode="OBJECT")
    arm.rotation_euler = (np.pi / 2, 0.0, 0.3)      # a Y-up file's object rotation
    arm.scale = (0.01, 0.01, 0.01)                   # and its centimetre scale
    arm.location = (0.3, -0.2, 0.0)
    modes = ["QUATERNION", "YXZ", "AXIS_ANGLE", "ZXY", "XYZ", "QUATERNION", "XZY", "ZYX"]
    action = bpy.data.actions.new("HandKeyed")
    arm.animation_data_create().action = action
    t = np.linspace(0, 2 * np.pi, frames)
    for i, pb in enumerate(arm.pose.bones):
        pb.rotation_mode = modes[i % len(modes)]
        amp = rng.uniform(0.2, 0.8, size=3)
        ph = rng.uniform(0, np.pi, size=3)
        for f in range(1, frames + 1, 10):  # sparse keys, Bezier in between
            k = f - 1
            e = amp * np.sin(t[k] + ph)
            from mathutils import Euler

            q = Euler(e, "XYZ").to_quaternion()
            if pb.rotation_mode == "QUATERNION":
                pb.rotation_quaternion = q
                pb.keyframe_insert("rotation_quaternion", frame=f)
            elif pb.rotation_mode == "AXIS_ANGLE":
                axis, angle = q.to_axis_angle()
                pb.rotation_axis_angle = (angle, *axis)
                pb.keyframe_insert("rotation_axis_angle", frame=f)
            else:
                pb.rotation_euler = q.to_euler(pb.rotation_mode)
                pb.keyframe_insert("rotation_euler", frame=f)
            if pb.name == "Hips":
                pb.location = (0.1 * np.sin(t[k]), 0.3 * np.sin(2 * t[k]), 0.5 * k / frames)
                pb.keyframe_insert("location", frame=f)
    return arm


def test_hand_made_rig(addon, bpy_module):
    """Any armature: what the add-on reads equals what Blender shows (evaluated bone heads
    on the source action, every frame), and the written action shows the converted motion;
    each bone keeps its own rotation mode."""
    bpy = bpy_module
    from monaca_blender import io_blender, operators

    import monaca

    arm = make_rig(bpy)
    scene = bpy.context.scene
    scene.monaca.character = arm
    scene.monaca.source_fps = 30.0
    modes = {pb.name: pb.rotation_mode for pb in arm.pose.bones}
    src = operators.read_source(bpy.context, monaca)
    P = np.asarray(src.motion.world_positions())
    names = [pb.name for pb in arm.pose.bones]
    cols = [list(src.motion.joint_names).index(n) for n in names]
    H = character_height(P)
    B = []
    for k in range(src.motion.num_frames):
        scene.frame_set(src.frame_start + k)
        B.append(heads(bpy, arm))
    err = np.abs(np.array(B) @ A.T - P[:, cols]).max()
    assert err <= READ_TOL * H, f"read motion vs Blender: {err / H:.3g}·H"

    assert run(bpy, "convert") == {"FINISHED"}
    res = last_result(addon, bpy)
    Po = np.asarray(res.motion.world_positions())
    Bo = []
    for k in range(res.schedule.num_out_frames):
        scene.frame_set(scene.frame_start + k)
        Bo.append(heads(bpy, arm))
    err = np.abs(np.array(Bo) @ A.T - Po[:, cols]).max()
    assert err <= POS_TOL * character_height(Po), f"written action vs converted motion: {err / H:.3g}·H"
    out = arm.animation_data.action
    paths = {fc.data_path for fc in io_blender.action_fcurves_for_read(arm, out)}
    for name, mode in modes.items():
        prop = {"QUATERNION": "rotation_quaternion", "AXIS_ANGLE": "rotation_axis_angle"}.get(
            mode, "rotation_euler")
        assert f'pose.bones["{name}"].{prop}' in paths
        assert arm.pose.bones[name].rotation_mode == mode


def test_convert_names_what_the_package_does_not_take(addon_module):
    """pipeline.convert drops nothing: a keyword the package's convert() does not name is an
    error naming it, and a setting the core does not know is its SettingsError naming it."""
    import monaca
    from monaca_blender import pipeline

    m = monaca.synthetic_clip(seconds=1.0)
    with pytest.raises(pipeline.MonacaMissing, match="'face_directions'"):
        pipeline.convert(monaca, m, {}, face_directions=[[0.0, 0.0, 1.0]])
    with pytest.raises(monaca.SettingsError, match=r"timing\.komma"):
        pipeline.convert(monaca, m, {"timing": {"komma": 2}})
