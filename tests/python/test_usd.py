"""OpenUSD output (issue 18), read back by Pixar's own library (usd-core's ``pxr``).

For every shared capture, in .usda and .usdc:

* the stage's metadata: time codes per second = frames per second = fps_out, the output
  frame range, Y up, and ``customLayerData.monaca``: interpolation "held" and the schedule id
  (the SHA-256 of the schedule file);
* the Skeleton's joints (one per BVH joint, original names kept) and rest transforms (the
  OFFSETs, identity rotations; bind transforms the world rest pose);
* the SkelAnimation: one time sample per drawing, on the drawing's out_frame, holding its
  pose; the roles and drawing fields as time-sampled custom attributes;
* with the stage's interpolation held, UsdSkel's own forward kinematics at *every* output
  frame equals the converted BVH's joint positions within 1e-4·H (and under the default
  linear interpolation it does not: the hold is the reader's setting, see monaca/usd.py);
* one camera per cut, visible exactly over the cut's output frames, at the cut camera with
  its field of view.

Blender's USD importer reads the same files in tests/blender/test_interchange.py.
"""

from __future__ import annotations

import hashlib
import subprocess
import sys
from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest
from pxr import Gf, Sdf, Usd, UsdGeom, UsdSkel

import monaca
from monaca import usd

TOL = 1e-4  # × H, from the issue


@lru_cache(maxsize=None)
def converted(path: str):
    return monaca.convert(monaca.read_bvh(path), source_path=path)


def skel_positions(stage, time: float) -> np.ndarray:
    """Joint positions by UsdSkel's own FK (skeleton space; the skeleton and its root carry
    no transform), (J, 3)."""
    cache = UsdSkel.Cache()
    root = UsdSkel.Root(stage.GetPrimAtPath("/MoNACA/Character"))
    cache.Populate(root, Usd.PrimDefaultPredicate)
    query = cache.GetSkelQuery(UsdSkel.Skeleton(stage.GetPrimAtPath("/MoNACA/Character/Skeleton")))
    m = np.array(query.ComputeJointSkelTransforms(Usd.TimeCode(time)))
    return m[:, 3, :3]  # row-vector matrices: the translation is the last row


@pytest.mark.mocap
@pytest.mark.parametrize("ext", [".usda", ".usdc"])
def test_pxr_reads_held_samples_per_drawing_skeleton_and_cut_cameras(mocap_clip: Path, ext: str,
                                                                      tmp_path: Path) -> None:
    result = converted(str(mocap_clip))
    s, drawings = result.schedule, result.drawings
    out = tmp_path / f"clip{ext}"
    monaca.write_usd(result, out)
    monaca.write_schedule(s, tmp_path / "clip.json")
    stage = Usd.Stage.Open(str(out))
    assert stage is not None

    layer = stage.GetRootLayer()
    assert layer.GetFileFormat().formatId == ext[1:]
    assert stage.GetTimeCodesPerSecond() == s.fps_out == stage.GetFramesPerSecond()
    assert (stage.GetStartTimeCode(), stage.GetEndTimeCode()) == (0, s.num_out_frames - 1)
    assert UsdGeom.GetStageUpAxis(stage) == UsdGeom.Tokens.y
    data = layer.customLayerData["monaca"]
    assert data["interpolation"] == "held"
    assert data["scheduleId"] == hashlib.sha256((tmp_path / "clip.json").read_bytes()).hexdigest()
    assert stage.GetDefaultPrim().GetPath() == Sdf.Path("/MoNACA")

    # The skeleton: joints and rest transforms.
    names = list(drawings.joint_names)
    skel = UsdSkel.Skeleton(stage.GetPrimAtPath("/MoNACA/Character/Skeleton"))
    assert UsdSkel.Root(stage.GetPrimAtPath("/MoNACA/Character"))
    joints = list(skel.GetJointsAttr().Get())
    assert len(joints) == len(names)
    assert list(skel.GetPrim().GetAttribute("monaca:jointNames").Get()) == names
    topology = UsdSkel.Topology(joints)
    assert list(topology.GetParentIndices()) == list(drawings.parents)
    rest = np.array(skel.GetRestTransformsAttr().Get())
    offsets = np.asarray(drawings.skeleton.offsets)
    np.testing.assert_allclose(rest[:, 3, :3], offsets, atol=1e-9)
    np.testing.assert_allclose(rest[:, :3, :3], np.broadcast_to(np.eye(3), rest[:, :3, :3].shape), atol=0)
    world_rest = np.zeros_like(offsets)
    for j, p in enumerate(drawings.parents):
        world_rest[j] = offsets[j] + (world_rest[p] if p >= 0 else 0.0)
    np.testing.assert_allclose(np.array(skel.GetBindTransformsAttr().Get())[:, 3, :3], world_rest, atol=1e-9)

    # The animation: one time sample per drawing on its out_frame, the drawing's pose.
    anim = UsdSkel.Animation(stage.GetPrimAtPath("/MoNACA/Character/Animation"))
    assert UsdSkel.BindingAPI(skel.GetPrim()).GetAnimationSourceRel().GetTargets() == [anim.GetPath()]
    frames = [d.out_frame for d in s.drawings]
    assert anim.GetRotationsAttr().GetTimeSamples() == frames
    assert anim.GetTranslationsAttr().GetTimeSamples() == frames
    rotations = np.asarray(drawings.rotations)
    for k in (0, len(frames) // 2, len(frames) - 1):
        q = anim.GetRotationsAttr().Get(frames[k])
        got = np.array([[r.GetImaginary()[0], r.GetImaginary()[1], r.GetImaginary()[2], r.GetReal()] for r in q])
        np.testing.assert_allclose(got, rotations[k], atol=1e-7)
    prim = anim.GetPrim()
    assert prim.GetAttribute("monaca:role").GetTimeSamples() == frames
    assert [prim.GetAttribute("monaca:role").Get(f) for f in frames] == [d.role for d in s.drawings]
    assert [prim.GetAttribute("monaca:sourceFrame").Get(f) for f in frames] == [d.source_frame for d in s.drawings]
    assert [prim.GetAttribute("monaca:hold").Get(f) for f in frames] == [d.hold for d in s.drawings]
    assert prim.GetAttribute("monaca:scheduleId").Get() == data["scheduleId"]

    # Held: UsdSkel's FK at every output frame is the converted BVH's pose (the BVH repeats
    # each drawing over its hold).
    bvh = tmp_path / "clip.bvh"
    monaca.write_bvh(result.motion, bvh)
    ref = monaca.read_bvh(bvh).world_positions()
    H = s.source.height
    stage.SetInterpolationType(Usd.InterpolationTypeHeld)
    assert ref.shape[0] == s.num_out_frames
    worst = max(np.abs(skel_positions(stage, f) - ref[f]).max() for f in range(s.num_out_frames))
    assert worst <= TOL * H, f"held: {worst / H:.3g} H"
    # Under linear interpolation the frames inside holds blend two drawings.
    stage.SetInterpolationType(Usd.InterpolationTypeLinear)
    inside = [d.out_frame + d.hold - 1 for d in s.drawings[:-1] if d.hold > 1]
    blended = max(np.abs(skel_positions(stage, f) - ref[f]).max() for f in inside)
    assert blended > 10 * TOL * H
    stage.SetInterpolationType(Usd.InterpolationTypeHeld)

    # One camera per cut, visible over its output frames alone.
    cams = [UsdGeom.Camera(stage.GetPrimAtPath(f"/MoNACA/Cameras/cut_{k:03d}")) for k in range(len(s.cuts))]
    assert all(cams) and not stage.GetPrimAtPath(f"/MoNACA/Cameras/cut_{len(s.cuts):03d}")
    for f in range(0, s.num_out_frames, max(1, s.num_out_frames // 200)):
        visible = [k for k, c in enumerate(cams) if c.ComputeVisibility(Usd.TimeCode(f)) == UsdGeom.Tokens.inherited]
        want = [k for k, c in enumerate(s.cuts) if c.out_start <= f < c.out_end]
        assert visible == want, f
    for k, (cam, cut) in enumerate(zip(cams, s.cuts)):
        g = cam.GetCamera(Usd.TimeCode(cut.out_start))
        m = np.array(g.transform)
        np.testing.assert_allclose(m[3, :3], cut.camera.position, atol=1e-9 * H)
        look = -m[2, :3]
        want = np.subtract(cut.camera.target, cut.camera.position)
        assert np.dot(look, want / np.linalg.norm(want)) > 1 - 1e-9
        assert g.GetFieldOfView(Gf.Camera.FOVVertical) == pytest.approx(cut.camera.fov_deg)
        assert cam.GetPrim().GetAttribute("monaca:outStart").Get() == cut.out_start


def test_joint_paths_are_valid_and_unique() -> None:
    paths = usd.joint_paths(["mixamorig:Hips", "Left Arm", "Left_Arm", "2nd"], [-1, 0, 0, 1])
    assert paths == ["mixamorig_Hips", "mixamorig_Hips/Left_Arm", "mixamorig_Hips/Left_Arm_1",
                     "mixamorig_Hips/Left_Arm/_nd"]
    assert all(Sdf.Path.IsValidPathString(p) for p in paths)


def test_write_is_atomic_and_errors_are_clear(tmp_path: Path) -> None:
    result = monaca.convert(monaca.synthetic_clip())
    out = tmp_path / "a.usdc"
    out.write_text("old")
    monaca.write_usd(result, out)
    assert Usd.Stage.Open(str(out)).GetPrimAtPath("/MoNACA/Character/Animation")
    with pytest.raises(monaca.MonacaIOError, match="cannot write"):
        monaca.write_usd(result, tmp_path / "missing" / "b.usda")
    with pytest.raises(monaca.SettingsError, match=r"\.usda"):
        monaca.write_usd(result, tmp_path / "c.usd")
    with pytest.raises(monaca.SettingsError, match="usd.scale"):
        monaca.write_usd(result, tmp_path / "d.usda", scale=0)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.usdc"]  # nothing half-written


def test_a_missing_usd_core_names_the_fix(tmp_path: Path, monkeypatch) -> None:
    """Without pxr, `monaca convert -o x.usdc` fails before converting, naming the install
    command, and leaves no file; the API raises MissingPackageError."""
    code = ("import sys; sys.modules['pxr'] = None; from monaca.cli import main; "
            f"sys.argv = ['monaca', 'convert', '-o', {str(tmp_path / 'x.usdc')!r}]; main()")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 2, proc.stderr
    assert "pip install 'monaca[usd]'" in proc.stderr and "Traceback" not in proc.stderr
    assert list(tmp_path.iterdir()) == []
    result = monaca.convert(monaca.synthetic_clip())
    monkeypatch.setitem(sys.modules, "pxr", None)  # `from pxr import …` now raises ImportError
    with pytest.raises(monaca.MissingPackageError, match=r"pip install 'monaca\[usd\]'"):
        monaca.write_usd(result, tmp_path / "x.usda")
    assert list(tmp_path.iterdir()) == []


def test_orthographic_cameras(tmp_path: Path) -> None:
    """view.orthographic: each cut camera is orthographic, its shorter (vertical) aperture
    the cut's ortho_scale (apertures of orthographic USD cameras are tenths of a unit)."""
    result = monaca.convert(monaca.synthetic_clip(), view__orthographic=True)
    out = tmp_path / "o.usda"
    monaca.write_usd(result, out)
    stage = Usd.Stage.Open(str(out))
    for k, cut in enumerate(result.schedule.cuts):
        g = UsdGeom.Camera(stage.GetPrimAtPath(f"/MoNACA/Cameras/cut_{k:03d}")).GetCamera(Usd.TimeCode(cut.out_start))
        assert g.projection == Gf.Camera.Orthographic
        assert g.verticalAperture / 10 == pytest.approx(cut.camera.ortho_scale)
        assert g.horizontalAperture > g.verticalAperture
