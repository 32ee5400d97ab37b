"""glTF and OpenUSD output read by Blender's own importers, and Blender's glTF export settings
that keep stepped keys (issue 18, "What must be shown").

* glTF: ``bpy.ops.import_scene.gltf`` (io_scene_gltf2, shipped with bpy) reads the .glb of
  every shared capture; the evaluated joint positions at the drawings' frames — and at every
  other output frame, since the STEP samplers arrive as CONSTANT keys — equal the converted
  BVH's, root-relative, within 1e-4·H (H = schedule.source.height).
* OpenUSD: ``bpy.ops.wm.usd_import`` reads the .usdc, in a subprocess (bpy_interchange.py:
  Blender's USD library and usd-core's pxr stay in separate processes); joint positions at
  the drawings' frames equal the BVH's within 1e-4·H. The importer keys LINEAR, so in between
  it blends; after the step docs/integrators.md gives (keys to Constant) every output frame
  matches too.
* glTF input: Blender's own glTF export of each capture reads back with monaca.read_gltf
  as the capture itself (Blender's bones carry rest orientations, which the reader folds).
* Export from Blender: File › Export › glTF 2.0 with *Sampling Animations* off
  (``export_force_sampling=False``) and *Cameras* on writes the CONSTANT keys the add-on
  makes as STEP samplers, one key per drawing, the camera one per cut; with the default
  (sampling on) it writes a key on every frame. FBX export bakes every frame, LINEAR.

The reference is the converted BVH read by bpy_bvh_oracle.numpy_fk, a float64 FK written
independently of monaca and of Blender.
"""

from __future__ import annotations

import json
import subprocess
import sys
from functools import lru_cache
from pathlib import Path

import numpy as np
import pygltflib
import pytest

import bpy_interchange
import monaca
from bpy_bvh_oracle import numpy_fk
from monaca import usd

pytestmark = pytest.mark.blender

TOL = 1e-4  # × H, from the issue
HERE = Path(__file__).resolve().parent


@lru_cache(maxsize=None)
def converted(path: str):
    return monaca.convert(monaca.read_bvh(path), source_path=path)


def reference(result, bvh: Path, frames) -> np.ndarray:
    """The converted BVH's joint positions at output frames, (len(frames), J, 3)."""
    monaca.write_bvh(result.motion, bvh)
    ref = numpy_fk(bvh, frames)
    return np.stack([ref[n] for n in result.drawings.joint_names], axis=1)


def root_relative(p: np.ndarray) -> np.ndarray:
    return p - p[:, :1]


@pytest.mark.mocap
def test_blender_gltf_import_matches_the_bvh(mocap_clip: Path, bpy_module, tmp_path: Path) -> None:
    result = converted(str(mocap_clip))
    s = result.schedule
    glb = tmp_path / "clip.glb"
    monaca.write_gltf(result, glb)
    arm = bpy_interchange.import_gltf(glb)
    curves = bpy_interchange.fcurves(arm)
    assert curves and {k.interpolation for fc in curves for k in fc.keyframe_points} == {"CONSTANT"}
    names = list(result.drawings.joint_names)
    H = s.source.height
    drawn = [d.out_frame for d in s.drawings]
    every = list(range(s.num_out_frames))
    for frames in (drawn, every):
        got = bpy_interchange.joint_heads(arm, frames, names)
        ref = reference(result, tmp_path / "clip.bvh", frames)
        err = np.abs(root_relative(got) - root_relative(ref)).max()
        assert err <= TOL * H, f"{len(frames)} frames: {err / H:.3g} H"
    # The cut camera came along: one camera, keyed once per cut.
    cams = [o for o in bpy_module.context.scene.objects if o.type == "CAMERA"]
    assert len(cams) == 1
    keys = {k.co[0] for fc in bpy_interchange.fcurves(cams[0]) for k in fc.keyframe_points}
    assert sorted(round(k) for k in keys) == [c.out_start for c in s.cuts]


@pytest.fixture(scope="module")
def usd_imports(mocap_clips, bpy_module, tmp_path_factory):
    """Every shared capture written as .usdc and imported by Blender in one subprocess."""
    work = tmp_path_factory.mktemp("usd")
    manifest, cases = [], {}
    for k, clip in enumerate(mocap_clips):
        result = converted(str(clip))
        path = work / f"clip{k}.usdc"
        monaca.write_usd(result, path)
        bones = [p.split("/")[-1] for p in usd.joint_paths(list(result.drawings.joint_names),
                                                         list(result.drawings.parents))]
        frames = [d.out_frame for d in result.schedule.drawings]
        every = list(range(result.schedule.num_out_frames))
        manifest.append({"usd": str(path), "bones": bones, "frames": frames, "hold_frames": every,
                         "out": str(work / f"clip{k}.npz")})
        cases[clip] = (result, frames, every, work / f"clip{k}.npz", work / f"clip{k}.bvh")
    (work / "manifest.json").write_text(json.dumps(manifest))
    proc = subprocess.run([sys.executable, str(HERE / "bpy_interchange.py"), "usd", str(work / "manifest.json")],
                          capture_output=True, text=True, timeout=1200)
    assert proc.returncode == 0, proc.stderr[-4000:]
    return cases


@pytest.mark.mocap
def test_blender_usd_import_matches_the_bvh(mocap_clip: Path, usd_imports) -> None:
    result, frames, every, npz, bvh = usd_imports[mocap_clip]
    out = np.load(npz)
    H = result.schedule.source.height
    assert out["fps"] == result.schedule.fps_out
    err = np.abs(root_relative(out["drawn"]) - root_relative(reference(result, bvh, frames))).max()
    assert err <= TOL * H, f"drawings' frames: {err / H:.3g} H"
    # Blender keys USD samples LINEAR; with the keys made Constant, every output frame holds.
    assert list(out["interpolations"]) == ["LINEAR"]
    err = np.abs(root_relative(out["held"]) - root_relative(reference(result, bvh, every))).max()
    assert err <= TOL * H, f"every output frame after Constant: {err / H:.3g} H"


def _summary(path: Path):
    """(node name, path) -> (interpolation, key count) of every channel of a glTF file."""
    g = pygltflib.GLTF2().load(str(path))
    out = {}
    for a in g.animations:
        for ch in a.channels:
            smp = a.samplers[ch.sampler]
            out[(g.nodes[ch.target.node].name, ch.target.path)] = (smp.interpolation, g.accessors[smp.input].count)
    return out


def test_blender_gltf_export_keeps_the_stepped_keys(bpy_module, tmp_path: Path) -> None:
    """An armature keyed as the add-on keys it — one CONSTANT key per drawing on the pose
    bones, a camera keyed CONSTANT once per cut (here: the import of our own .glb) — goes out
    through File › Export › glTF 2.0 with Sampling Animations off and Cameras on as STEP
    samplers with one key per drawing; the exporter's default samples every frame."""
    result = monaca.convert(monaca.synthetic_clip())
    s = result.schedule
    src = tmp_path / "in.glb"
    monaca.write_gltf(result, src)
    arm = bpy_interchange.import_gltf(src)
    scene = bpy_module.context.scene
    scene.frame_start, scene.frame_end = 0, s.num_out_frames - 1
    keys = [k for fc in bpy_interchange.fcurves(arm) for k in fc.keyframe_points]
    assert {k.interpolation for k in keys} == {"CONSTANT"}

    stepped = tmp_path / "stepped.glb"
    with bpy_interchange._quiet():
        bpy_module.ops.export_scene.gltf(filepath=str(stepped), export_format="GLB", export_force_sampling=False,
                                         export_cameras=True)
    got = _summary(stepped)
    bones = {k: v for k, v in got.items() if k[0] != "MoNACA_camera"}
    assert bones and all(v == ("STEP", len(s.drawings)) for v in bones.values()), bones
    assert got[("MoNACA_camera", "translation")] == ("STEP", len(s.cuts))
    assert got[("MoNACA_camera", "rotation")] == ("STEP", len(s.cuts))
    # Read back by Blender: the same poses at every output frame as the file we started from.
    names = list(result.drawings.joint_names)
    every = list(range(s.num_out_frames))
    before = bpy_interchange.joint_heads(bpy_interchange.import_gltf(src), every, names)
    after = bpy_interchange.joint_heads(bpy_interchange.import_gltf(stepped), every, names)
    assert np.abs(root_relative(after) - root_relative(before)).max() <= TOL * s.source.height

    # The default (sampling on) writes a key on every frame instead of one per drawing.
    arm = bpy_interchange.import_gltf(src)
    bpy_module.context.scene.frame_start, bpy_module.context.scene.frame_end = 0, s.num_out_frames - 1
    sampled = tmp_path / "sampled.glb"
    with bpy_interchange._quiet():
        bpy_module.ops.export_scene.gltf(filepath=str(sampled), export_format="GLB")
    counts = {v[1] for k, v in _summary(sampled).items() if k[0] != "MoNACA_camera"}
    assert max(counts) >= s.drawings[-1].out_frame > len(s.drawings)  # a key per frame of the action


def test_blender_fbx_export_bakes_every_frame(bpy_module, tmp_path: Path) -> None:
    """File › Export › FBX bakes the animation (bake_anim, on by default): read back, every
    F-curve has a LINEAR key on every frame (simplification off), not one per drawing."""
    result = monaca.convert(monaca.synthetic_clip())
    s = result.schedule
    src = tmp_path / "in.glb"
    monaca.write_gltf(result, src)
    arm = bpy_interchange.import_gltf(src)
    first, last = (int(v) for v in arm.animation_data.action.frame_range)
    fbx = tmp_path / "out.fbx"
    props = bpy_module.ops.export_scene.fbx.get_rna_type().properties
    assert props["bake_anim"].default is True
    with bpy_interchange._quiet():
        bpy_module.ops.export_scene.fbx(filepath=str(fbx), bake_anim_simplify_factor=0.0)
        bpy_interchange._fresh_scene()
        bpy_module.ops.import_scene.fbx(filepath=str(fbx))
    back = next(o for o in bpy_module.context.scene.objects if o.type == "ARMATURE")
    curves = bpy_interchange.fcurves(back)
    counts = {len(fc.keyframe_points) for fc in curves}
    assert counts == {last - first + 1} and last - first + 1 > len(s.drawings)
    assert {k.interpolation for fc in curves for k in fc.keyframe_points} == {"LINEAR"}


@pytest.mark.mocap
def test_read_gltf_of_blenders_export_matches_the_bvh(mocap_clip: Path, bpy_module, tmp_path: Path) -> None:
    """glTF input: a shared capture imported with Blender's BVH importer and exported with
    File › Export › glTF 2.0 (defaults: sampled, bones with Blender's rest orientations,
    Y up) reads back with monaca.read_gltf at the capture's rate, frame by frame equal to
    monaca.read_bvh of the capture, root-relative, within 1e-5·H (Blender's importer reads
    position channels as replacing the OFFSET, so the Character Creator roots differ by a
    constant: bpy_bvh_oracle.py)."""
    import bpy_bvh_oracle

    ref = monaca.read_bvh(str(mocap_clip))
    bpy_bvh_oracle.import_clip(mocap_clip)
    scene = bpy_module.context.scene
    scene.render.fps, scene.render.fps_base = int(round(ref.fps)), 1.0  # one BVH frame per scene frame
    out = tmp_path / "blender.glb"
    with bpy_interchange._quiet():
        bpy_module.ops.export_scene.gltf(filepath=str(out), export_format="GLB")
    got = monaca.read_gltf(out)
    assert got.fps == pytest.approx(ref.fps)
    names = list(ref.joint_names)
    assert sorted(got.joint_names) == sorted(names)
    idx = [list(got.joint_names).index(n) for n in names]
    assert got.num_frames == ref.num_frames
    P, R = got.world_positions()[:, idx], ref.world_positions()
    H = monaca.character_height(R)
    err = np.abs(root_relative(P) - root_relative(R)).max()
    assert err <= 1e-5 * H, f"{err / H:.3g} H"
    # And it converts like the BVH: the same key poses and as many drawings (an in-between
    # may move where the file's single precision tips a choice: one on 05_13).
    a = monaca.convert(got).schedule
    b = monaca.convert(ref).schedule
    assert a.keyposes == b.keyposes and len(a.drawings) == len(b.drawings)
