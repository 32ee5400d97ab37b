"""The add-on on today's Blender and production rigs (issue 17, "What must be shown"), in real
Blender (the bpy module, headless; run under bpy 4.2.0, 5.0.1 and 5.3.1 by scripts/test.sh).

* ``monaca.import_bvh`` records the file's rate: with no rate typed the conversion lasts as
  long as the capture (within one output frame); a clip imported with Blender's plain
  importer into a 24 fps scene gets the rate warning (panel and report) and nothing written.
* A constraint rig (a second armature following the capture through Copy Rotation / Copy
  Location, no keys of its own) converts with ``pose_source = EVALUATED`` to the same
  drawings and poses as the capture itself (1e-4 H); its written keys show those poses once
  the constraints are muted; an Inherit Rotation off bone the conversion does not read does
  not matter.
* A Rigify rig generated from the human metarig (Rigify ships with Blender), driven the same
  way, converts with its roles found on deform bones (DEF-), also on the fast path.
* Apply twice: both versions exist, the first unchanged (also with a NLA track per version);
  per-cut cameras are bound to markers.
* A change of character clears the stale key poses; an operator's poll() refuses with a
  message; a modal conversion cancelled half-way leaves nothing written.
"""

from __future__ import annotations

import contextlib
import warnings
from pathlib import Path

import numpy as np
import pytest

import bpy_bvh_oracle as oracle_mod
from bpy_bvh_oracle import character_height

pytestmark = [pytest.mark.blender, pytest.mark.mocap]

A = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])  # core = A @ Blender
POS_TOL = 1e-4


@pytest.fixture(scope="module")
def clip(mocap_dir) -> Path:
    return mocap_dir / "cmu" / "cgspeed_mb" / "06_14.bvh"  # 480 frames at 120 fps, 31 bones


@contextlib.contextmanager
def quiet():
    with warnings.catch_warnings():
        # io_anim_bvh's read_bvh() never closes its file (Blender's, not ours)
        warnings.simplefilter("ignore", ResourceWarning)
        yield


def import_capture(bpy, path):
    with quiet():
        assert bpy.ops.monaca.import_bvh(filepath=str(path)) == {"FINISHED"}
    return bpy.context.scene.monaca.character


def last_result(bpy):
    from monaca_blender import operators

    return operators._RESULTS[bpy.context.scene.name][1]


def heads(arm) -> np.ndarray:
    mw = np.array([list(r) for r in arm.matrix_world])
    h = np.array([tuple(pb.head) for pb in arm.pose.bones])
    return h @ mw[:3, :3].T + mw[:3, 3]


def follower(bpy, capture, name="Follower"):
    """A second armature with the capture's bones and no keys, each bone following the
    capture's through Copy Rotation and Copy Location (world space)."""
    data = capture.data.copy()
    rig = bpy.data.objects.new(name, data)
    bpy.context.scene.collection.objects.link(rig)
    rig.matrix_world = capture.matrix_world.copy()
    bpy.context.view_layer.update()  # builds the pose
    for pb in rig.pose.bones:
        c = pb.constraints.new("COPY_ROTATION")
        c.target, c.subtarget = capture, pb.name
        c = pb.constraints.new("COPY_LOCATION")
        c.target, c.subtarget = capture, pb.name
    bpy.context.view_layer.update()
    return rig


def drawings(sched):
    return [(d.source_frame, d.out_frame, d.hold, d.role, d.cut) for d in sched.drawings]


def positions_by_name(motion) -> dict:
    P = np.asarray(motion.world_positions())
    return {n: P[:, i] for i, n in enumerate(motion.joint_names)}


# ---------------------------------------------------------------------------------------
# The source rate
# ---------------------------------------------------------------------------------------


def test_import_records_the_rate_and_converts_to_the_capture_duration(addon, bpy_module, clip):
    import monaca

    bpy = bpy_module
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    assert scene.render.fps == 24
    arm = import_capture(bpy, clip)
    action = arm.animation_data.action
    ref = monaca.read_bvh(str(clip))
    assert action["monaca_source_fps"] == ref.fps == 120.0
    assert (scene.frame_start, scene.frame_end) == (1, ref.num_frames)  # the scene framed
    assert scene.monaca.source_fps == 0.0 and scene.render.fps == 24  # nothing typed
    assert bpy.ops.monaca.convert() == {"FINISHED"}
    sched = last_result(bpy).schedule
    assert sched.source.file_fps == 120.0
    end = (ref.num_frames - 1) / ref.fps * sched.fps_out
    assert abs(sched.drawings[-1].out_frame - end) <= 1.0
    assert arm.animation_data.action.name == f"{action.name}.monaca"


def test_plain_import_at_the_wrong_rate_warns_before_writing(addon, bpy_module, clip):
    from types import SimpleNamespace

    import test_addon

    bpy = bpy_module
    arm = oracle_mod.import_clip(clip)  # Blender's own importer, scene left at 24 fps
    scene = bpy.context.scene
    scene.monaca.character = arm
    source = arm.animation_data.action
    actions = set(bpy.data.actions.keys())
    # the panel says it before anything is run
    log = []
    from monaca_blender import panels

    panels.MONACA_PT_main.draw(SimpleNamespace(layout=test_addon.RecordingLayout(bpy, log)),
                               bpy.context)
    assert ("label", "Source rate?", "ERROR") in log
    text = " ".join(e[1] for e in log if e[0] == "label")
    assert "24 fps" in text
    for op in ("convert", "apply", "extract_keyposes"):
        assert getattr(bpy.ops.monaca, op)() == {"CANCELLED"}, op
    assert "Source Rate" in scene.monaca.rate_warning and "120 fps" in scene.monaca.rate_warning
    assert set(bpy.data.actions.keys()) == actions and arm.animation_data.action == source
    assert not list(scene.timeline_markers) and bpy.data.objects.get("MoNACA Camera") is None
    # typing a rate (even the scene's own) is a decision: the conversion runs
    scene.monaca.source_fps = 120.0
    assert bpy.ops.monaca.convert() == {"FINISHED"}
    assert scene.monaca.rate_warning == ""


# ---------------------------------------------------------------------------------------
# Evaluated rigs
# ---------------------------------------------------------------------------------------


def test_constraint_rig_converts_like_the_capture(addon, bpy_module, clip):
    bpy = bpy_module
    from monaca_blender import io_blender

    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    capture = import_capture(bpy, clip)
    props = scene.monaca
    props.fit_scene = False
    source = capture.animation_data.action
    assert bpy.ops.monaca.convert() == {"FINISHED"}
    ref = last_result(bpy)
    capture.animation_data.action = source  # the rig follows the capture, not its output

    rig = follower(bpy, capture)
    props.character = rig
    assert props.keyposes_fps == 0.0 and not len(props.keyposes)  # state of the capture gone
    props.pose_source = "EVALUATED"
    props.source_fps = 120.0  # a rig without an action has no recorded rate
    frame = scene.frame_current
    assert bpy.ops.monaca.convert() == {"FINISHED"}
    assert scene.frame_current == frame
    res = last_result(bpy)
    assert drawings(res.schedule) == drawings(ref.schedule)
    assert list(res.schedule.keyposes) == list(ref.schedule.keyposes)
    pa, pb = positions_by_name(ref.motion), positions_by_name(res.motion)
    H = character_height(np.asarray(ref.motion.world_positions()))
    err = max(np.abs(pa[n] - pb[n]).max() for n in pa)
    assert err <= POS_TOL * H, f"{err / H:.3g} H"

    # the written keys are visual keys: with the constraints muted they show the drawings
    out = rig.animation_data.action
    assert out.get(io_blender.PROP_OUTPUT) and out.name == "Follower.monaca"
    for p in rig.pose.bones:
        for c in p.constraints:
            c.mute = True
    names = [p.name for p in rig.pose.bones]
    cols = [list(res.motion.joint_names).index(n) for n in names]
    Po = np.asarray(res.motion.world_positions())[:, cols]
    rows = list(range(len(names)))
    worst = 0.0
    for d in res.schedule.drawings[::3]:
        scene.frame_set(scene.frame_start + d.out_frame)
        worst = max(worst, float(np.abs(heads(rig)[rows] @ A.T - Po[d.out_frame]).max()))
    assert worst <= POS_TOL * H, f"{worst / H:.3g} H"

    # a bone the conversion does not read (not deform) may have any setting ...
    for p in rig.pose.bones:
        for c in p.constraints:
            c.mute = False
    leaf = next(b for b in rig.data.bones if not b.children and b.parent is not None)
    leaf.use_deform = False
    leaf.use_inherit_rotation = False
    assert bpy.ops.monaca.convert() == {"FINISHED"}
    assert leaf.name not in list(last_result(bpy).motion.joint_names)
    # ... the same setting on a bone that IS read is an error naming it
    rig.data.bones[names[3]].use_inherit_rotation = False
    with pytest.raises(RuntimeError, match=f"{names[3]}.*Inherit Rotation off"):
        bpy.ops.monaca.convert()


def test_rigify_rig_roles_on_deform_bones(addon, bpy_module, clip):
    import addon_utils

    bpy = bpy_module
    from monaca_blender import operators, pipeline

    bpy.ops.wm.read_factory_settings(use_empty=True)
    with quiet():
        addon_utils.enable("rigify", default_set=True)
    try:
        scene = bpy.context.scene
        capture = import_capture(bpy, clip)
        bpy.ops.object.armature_human_metarig_add()
        metarig = bpy.context.active_object
        bpy.ops.pose.rigify_generate()
        rig = next(o for o in scene.objects if o.type == "ARMATURE" and o not in (capture, metarig)
                   and "DEF-spine" in o.data.bones)
        pairs = {"DEF-spine": "Hips", "DEF-spine.006": "Head", "DEF-upper_arm.L": "LeftArm",
                 "DEF-forearm.L": "LeftForeArm", "DEF-hand.L": "LeftHand",
                 "DEF-upper_arm.R": "RightArm", "DEF-forearm.R": "RightForeArm",
                 "DEF-hand.R": "RightHand", "DEF-thigh.L": "LeftUpLeg", "DEF-shin.L": "LeftLeg",
                 "DEF-foot.L": "LeftFoot", "DEF-thigh.R": "RightUpLeg", "DEF-shin.R": "RightLeg",
                 "DEF-foot.R": "RightFoot"}
        for bone, target in pairs.items():  # driven the same way: the deform bones follow
            pb = rig.pose.bones[bone]
            c = pb.constraints.new("COPY_ROTATION")
            c.target, c.subtarget = capture, target
            c = pb.constraints.new("COPY_LOCATION")
            c.target, c.subtarget = capture, target
        props = scene.monaca
        props.character = rig
        props.pose_source = "EVALUATED"
        props.source_fps = 120.0
        for fast in (False, True):
            props.evaluated_fast = fast
            assert bpy.ops.monaca.convert() == {"FINISHED"}, fast
            src = operators.read_source(bpy.context, operators.package())
            assert all(n.startswith("DEF-") for n in src.rest.names)
            roles = pipeline.roles(operators.package(), src.motion,
                                   operators.role_overrides(bpy.context, src))
            assert roles == pairs_roles(pairs), roles
            P = positions_by_name(src.motion)
            assert P["DEF-hand.L"].shape[0] == 480 and np.isfinite(P["DEF-hand.L"]).all()
            if fast:
                assert len(src.rest.names) < n_all
            else:
                n_all = len(src.rest.names)
                assert n_all == sum(b.use_deform for b in rig.data.bones)
    finally:
        with quiet():
            addon_utils.disable("rigify", default_set=True)


def pairs_roles(pairs):
    by_target = {"Hips": "hips", "Head": "head", "LeftArm": "left_shoulder",
                 "LeftForeArm": "left_elbow", "LeftHand": "left_wrist",
                 "RightArm": "right_shoulder", "RightForeArm": "right_elbow",
                 "RightHand": "right_wrist", "LeftUpLeg": "left_thigh", "LeftLeg": "left_knee",
                 "LeftFoot": "left_ankle", "RightUpLeg": "right_thigh", "RightLeg": "right_knee",
                 "RightFoot": "right_ankle"}
    return {by_target[t]: b for b, t in pairs.items()}


# ---------------------------------------------------------------------------------------
# Non-destructive output
# ---------------------------------------------------------------------------------------


def test_apply_twice_keeps_both_versions(addon, bpy_module, clip):
    import test_addon
    from monaca_blender import io_blender

    bpy = bpy_module
    bpy.ops.wm.read_factory_settings(use_empty=True)
    arm = import_capture(bpy, clip)
    scene = bpy.context.scene
    props = scene.monaca
    source = arm.animation_data.action
    src_print = test_addon.action_fingerprint(bpy, arm, source)
    props.cut_cameras = True
    assert bpy.ops.monaca.convert() == {"FINISHED"}
    first = arm.animation_data.action
    first_print = test_addon.action_fingerprint(bpy, arm, first)
    cam = bpy.data.objects["MoNACA Camera"]
    cam_first = cam.animation_data.action
    cam_print = test_addon.action_fingerprint(bpy, cam, cam_first)
    n_cuts = len(last_result(bpy).schedule.cuts)
    bound = [m for m in scene.timeline_markers if m.camera is not None]
    assert len(bound) == n_cuts and all(m.name.startswith("C") for m in bound)
    assert {m.camera.name for m in bound} <= set(bpy.data.collections["MoNACA Cuts"].all_objects.keys())
    # hand edits of the first version, then a second Apply with other settings
    props.timing_koma = 2
    props.output_nla = True
    assert bpy.ops.monaca.apply() == {"FINISHED"}
    second = bpy.data.actions[f"{source.name}.monaca.001"]
    assert first.name == f"{source.name}.monaca" and first.use_fake_user
    assert test_addon.action_fingerprint(bpy, arm, first) == first_print
    assert test_addon.action_fingerprint(bpy, arm, source) == src_print
    assert test_addon.action_fingerprint(bpy, cam, cam_first) == cam_print
    assert second.get(io_blender.PROP_OUTPUT) and second != first
    tracks = [t for t in arm.animation_data.nla_tracks if t.name.startswith("MoNACA ")]
    assert [t.name for t in tracks] == ["MoNACA " + second.name] and tracks[0].strips[0].action == second
    assert arm.animation_data.action is None
    ctracks = [t for t in cam.animation_data.nla_tracks if t.name.startswith("MoNACA ")]
    assert len(ctracks) == 1 and ctracks[0].strips[0].action != cam_first
    # the NLA version plays: the armature shows the second version's first drawing
    sched = last_result(bpy).schedule
    assert sched.drawings[1].out_frame % 2 == 0
    # a third Apply: a new track, the earlier one muted, never removed
    assert bpy.ops.monaca.apply() == {"FINISHED"}
    tracks = [t for t in arm.animation_data.nla_tracks if t.name.startswith("MoNACA ")]
    assert [t.mute for t in tracks] == [True, False]
    assert bpy.data.actions.get(f"{source.name}.monaca.002") is not None


# ---------------------------------------------------------------------------------------
# State, poll, modal
# ---------------------------------------------------------------------------------------


def test_change_of_character_clears_stale_state(addon, bpy_module, clip):
    bpy = bpy_module
    bpy.ops.wm.read_factory_settings(use_empty=True)
    a = import_capture(bpy, clip)
    props = bpy.context.scene.monaca
    assert bpy.ops.monaca.extract_keyposes() == {"FINISHED"}
    assert bpy.ops.monaca.detect_roles() == {"FINISHED"}
    assert len(props.keyposes) > 2 and len(props.roles)
    bpy.context.scene.frame_set(60)
    assert bpy.ops.monaca.override_add() == {"FINISHED"}
    b = import_capture(bpy, clip)  # a second character
    assert props.character == b != a
    assert not len(props.keyposes) and not len(props.roles) and not len(props.overrides)
    assert props.schedule_json == ""
    # the same character with another take: re-validated on the next read
    assert bpy.ops.monaca.extract_keyposes() == {"FINISHED"}
    take = b.animation_data.action.copy()
    take["monaca_source_fps"] = 120.0
    b.animation_data.action = take
    assert bpy.ops.monaca.detect_roles() == {"FINISHED"}
    assert not len(props.keyposes) and props.source_action == take


def test_poll_refuses_with_a_message(addon, bpy_module, clip):
    bpy = bpy_module
    bpy.ops.wm.read_factory_settings(use_empty=True)
    for op, words in (("convert", "choose the character"), ("apply", "choose the character"),
                      ("extract_keyposes", "choose the character")):
        assert not getattr(bpy.ops.monaca, op).poll()
        with pytest.raises(RuntimeError, match=words):
            getattr(bpy.ops.monaca, op)()
    import_capture(bpy, clip)
    assert bpy.ops.monaca.convert.poll()
    for op, words in (("keypose_remove", "no key poses to remove"),
                      ("override_add", "extract key poses first"),
                      ("override_remove", "select an override")):
        assert not getattr(bpy.ops.monaca, op).poll()
        with pytest.raises(RuntimeError, match=words):
            getattr(bpy.ops.monaca, op)()
    from monaca_blender import operators

    for cls in operators.CLASSES:  # every operator has its own poll
        assert "poll" in vars(cls) or any("poll" in vars(b) for b in cls.__mro__[1:-3]), cls


def test_cancelled_conversion_leaves_nothing_written(addon, bpy_module, clip):
    bpy = bpy_module
    from monaca_blender import operators

    bpy.ops.wm.read_factory_settings(use_empty=True)
    capture = import_capture(bpy, clip)
    rig = follower(bpy, capture)
    scene = bpy.context.scene
    props = scene.monaca
    props.character = rig
    props.pose_source = "EVALUATED"
    props.source_fps = 120.0
    before = (set(bpy.data.actions.keys()), set(bpy.data.objects.keys()),
              [(m.name, m.frame) for m in scene.timeline_markers], scene.frame_current)
    task = operators.ConversionTask(bpy.context, write=True, automatic_keys=True,
                                    frames_per_step=40)
    steps = task.steps()
    fractions = [next(steps) for _ in range(4)]
    assert 0 < fractions[-1] < 0.5 and fractions == sorted(fractions)  # reading, in progress
    steps.close()  # Esc
    after = (set(bpy.data.actions.keys()), set(bpy.data.objects.keys()),
             [(m.name, m.frame) for m in scene.timeline_markers], scene.frame_current)
    assert after == before and task.written is None
    assert rig.animation_data is None or rig.animation_data.action is None
    # run to the end: written
    task = operators.ConversionTask(bpy.context, write=True, automatic_keys=True)
    assert "Follower.monaca" in task.run()
