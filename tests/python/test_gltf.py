"""glTF 2.0 output (issue 18), read back by independent readers.

* pygltflib (a test dependency, its own reader of GLB and glTF JSON) finds one animation
  whose samplers are all STEP, the joints keyed once per drawing at out_frame / fps_out,
  the rotations and translations equal to the conversion's drawings, the skin's joints the
  skeleton's, and the cut camera: one node keyed at each cut's first output frame, at the
  cut camera's position, looking at its target; roles and the schedule id in ``extras``.
* The asset passes gltf_structure.check, the structural rules of the glTF 2.0 specification
  (the Khronos validator cannot be installed here: see that module's docstring), and the
  check finds the faults it is written for in broken copies.
* Every shared capture, both containers.

Blender's own importer reads the same files in tests/blender/test_interchange.py.
"""

from __future__ import annotations

import hashlib
import json
from functools import lru_cache
from pathlib import Path

import numpy as np
import pygltflib
import pytest

import gltf_structure
import monaca


@lru_cache(maxsize=None)
def converted(path: str):
    return monaca.convert(monaca.read_bvh(path), source_path=path)


def accessor(g: pygltflib.GLTF2, index: int) -> np.ndarray:
    """An accessor's data through pygltflib's own buffer handling (GLB chunk or data URI)."""
    a = g.accessors[index]
    view = g.bufferViews[a.bufferView]
    data = g.get_data_from_buffer_uri(g.buffers[0].uri) if g.buffers[0].uri else g.binary_blob()
    width = {"SCALAR": 1, "VEC3": 3, "VEC4": 4, "MAT4": 16}[a.type]
    dtype = {pygltflib.FLOAT: np.float32, pygltflib.UNSIGNED_SHORT: np.uint16}[a.componentType]
    start = (view.byteOffset or 0) + (a.byteOffset or 0)
    return np.frombuffer(data, dtype=dtype, count=a.count * width, offset=start).reshape(a.count, width)


def rotate(q_xyzw: np.ndarray, v: np.ndarray) -> np.ndarray:
    x, y, z, w = q_xyzw
    u = np.array([x, y, z])
    return v + 2.0 * np.cross(u, np.cross(u, v) + w * v)


@pytest.mark.mocap
@pytest.mark.parametrize("ext", [".glb", ".gltf"])
def test_pygltflib_reads_stepped_keys_per_drawing_and_the_cut_camera(mocap_clip: Path, ext: str,
                                                                     tmp_path: Path) -> None:
    result = converted(str(mocap_clip))
    s, drawings = result.schedule, result.drawings
    out = tmp_path / f"clip{ext}"
    monaca.write_gltf(result, out)
    g = pygltflib.GLTF2().load(str(out))

    assert g.asset.version == "2.0"
    assert len(g.animations) == 1
    anim = g.animations[0]
    assert anim.samplers and all(smp.interpolation == "STEP" for smp in anim.samplers)

    names = list(drawings.joint_names)
    skin = g.skins[0]
    assert [g.nodes[n].name for n in skin.joints] == names
    node_joint = {n: j for j, n in enumerate(skin.joints)}
    times_expected = np.array([d.out_frame for d in s.drawings]) / s.fps_out
    rotations = np.asarray(drawings.rotations)  # (D, J, 4) x, y, z, w
    translated = list(drawings.translated_joints)
    translations = np.asarray(drawings.translations)
    camera_nodes = [i for i, n in enumerate(g.nodes) if n.camera is not None]
    assert len(camera_nodes) == 1 and len(g.cameras) == 1
    keyed = {"rotation": set(), "translation": set()}
    for ch in anim.channels:
        smp = anim.samplers[ch.sampler]
        t = accessor(g, smp.input)[:, 0].astype(np.float64)
        values = accessor(g, smp.output).astype(np.float64)
        if ch.target.node in camera_nodes:
            continue
        j = node_joint[ch.target.node]
        keyed[ch.target.path].add(j)
        # One key per drawing, at out_frame / fps_out (as a float, at or just before it).
        assert len(t) == len(s.drawings)
        np.testing.assert_allclose(t, times_expected, rtol=0, atol=1e-6 * max(1.0, times_expected[-1]))
        assert (t <= times_expected).all()
        if ch.target.path == "rotation":
            q = rotations[:, j]
            sign = np.sign(np.sum(q * values, axis=1))[:, None]  # q and -q are one rotation
            np.testing.assert_allclose(values * sign, q, atol=2e-7)
        else:
            np.testing.assert_allclose(values, translations[:, translated.index(j)], rtol=2e-7, atol=1e-6)
    assert keyed["translation"] == set(translated)
    moving = {j for j in range(len(names)) if not np.all(rotations[:, j] == [0.0, 0.0, 0.0, 1.0])}
    assert keyed["rotation"] == moving and moving

    # The camera node: keyed at every cut's first frame, at the cut camera, looking at its target.
    cam_channels = {ch.target.path: anim.samplers[ch.sampler] for ch in anim.channels
                    if ch.target.node == camera_nodes[0]}
    assert set(cam_channels) == {"translation", "rotation"}
    starts = np.array([c.out_start for c in s.cuts]) / s.fps_out
    pos = accessor(g, cam_channels["translation"].output).astype(float)
    rot = accessor(g, cam_channels["rotation"].output).astype(float)
    for path in ("translation", "rotation"):
        np.testing.assert_allclose(accessor(g, cam_channels[path].input)[:, 0], starts, atol=1e-6 * max(1.0, starts[-1]))
    for k, c in enumerate(s.cuts):
        np.testing.assert_allclose(pos[k], c.camera.position, rtol=1e-6, atol=1e-5 * s.source.height)
        look = rotate(rot[k], np.array([0.0, 0.0, -1.0]))
        want = np.subtract(c.camera.target, c.camera.position)
        assert np.dot(look, want / np.linalg.norm(want)) > 1 - 1e-6
        assert rotate(rot[k], np.array([0.0, 1.0, 0.0]))[1] > 0  # upright
    assert g.cameras[0].type == "perspective"
    assert g.cameras[0].perspective.yfov == pytest.approx(np.radians(s.cuts[0].camera.fov_deg))
    cuts = g.nodes[camera_nodes[0]].extras["monaca"]["cuts"]
    assert [(c["out_start"], c["out_end"]) for c in cuts] == [(c.out_start, c.out_end) for c in s.cuts]

    # Roles and the schedule id: the id is the SHA-256 of the schedule file as written.
    extras = anim.extras["monaca"]
    assert extras["drawings"]["role"] == [d.role for d in s.drawings]
    assert extras["drawings"]["source_frame"] == [d.source_frame for d in s.drawings]
    assert extras["drawings"]["hold"] == [d.hold for d in s.drawings]
    assert extras["out_frames"] == s.num_out_frames
    monaca.write_schedule(s, tmp_path / "clip.json")
    assert extras["schedule_id"] == hashlib.sha256((tmp_path / "clip.json").read_bytes()).hexdigest()
    assert g.scenes[0].extras["monaca"]["schedule_id"] == extras["schedule_id"]

    assert gltf_structure.check(out) == []


def test_synthetic_clip_has_every_role_and_a_mesh(tmp_path: Path) -> None:
    """The built-in clip has keys, in-betweens and obake: all three reach the extras, and
    the stick-figure mesh is skinned (JOINTS_0 inside the skin, weights 1)."""
    result = monaca.convert(monaca.synthetic_clip())
    out = tmp_path / "s.glb"
    monaca.write_gltf(result, out)
    g = pygltflib.GLTF2().load(str(out))
    roles = g.animations[0].extras["monaca"]["drawings"]["role"]
    assert {"key", "inbetween", "obake"} <= set(roles)
    prim = g.meshes[0].primitives[0]
    joints = accessor(g, prim.attributes.JOINTS_0)
    weights = accessor(g, prim.attributes.WEIGHTS_0)
    assert joints.max() < len(g.skins[0].joints) and np.all(weights[:, 0] == 1.0)
    mesh_node = next(n for n in g.nodes if n.mesh is not None)
    assert mesh_node.skin == 0
    assert gltf_structure.check(out) == []
    # Without the mesh: no mesh, the skin and the animation as before.
    bare = tmp_path / "bare.glb"
    bare.write_bytes(monaca.gltf.format_gltf(result, mesh=False))
    h = pygltflib.GLTF2().load(str(bare))
    assert not h.meshes and len(h.skins) == 1 and len(h.animations[0].channels) == len(g.animations[0].channels)
    assert gltf_structure.check(bare) == []


def test_the_structural_check_finds_broken_assets(tmp_path: Path) -> None:
    """gltf_structure.check is not vacuous: each fault put into a valid .gltf is reported."""
    result = monaca.convert(monaca.synthetic_clip())
    good = tmp_path / "good.gltf"
    monaca.write_gltf(result, good)
    doc = json.loads(good.read_text())
    assert gltf_structure.check(good) == []

    def broken(change) -> list:
        d = json.loads(json.dumps(doc))
        change(d)
        p = tmp_path / "bad.gltf"
        p.write_text(json.dumps(d))
        return gltf_structure.check(p)

    def swap_times(d):  # a sampler whose input is its own VEC4 output
        smp = d["animations"][0]["samplers"][0]
        smp["input"] = smp["output"]

    faults = {
        "UNRESOLVED_REFERENCE": lambda d: d["skins"][0]["joints"].append(len(d["nodes"])),
        "ANIMATION_SAMPLER_INTERPOLATION": lambda d: d["animations"][0]["samplers"][0].update(interpolation="HOLD"),
        "ANIMATION_SAMPLER_INPUT_ACCESSOR": swap_times,
        "ANIMATION_DUPLICATE_TARGETS": lambda d: d["animations"][0]["channels"].append(d["animations"][0]["channels"][0]),
        "NODE_PARENT_OVERRIDE": lambda d: d["nodes"][0]["children"].append(d["nodes"][0]["children"][0] + 1),
        "ACCESSOR_MAX_MISMATCH": lambda d: d["accessors"][d["animations"][0]["samplers"][0]["input"]].update(max=[1e6]),
        "SKIN_IBM_NOT_REST_INVERSE": lambda d: d["nodes"][1].update(translation=[1e3, 0, 0]),
        "CAMERA_PERSPECTIVE": lambda d: d["cameras"][0]["perspective"].update(znear=0),
        "ASSET_VERSION": lambda d: d["asset"].update(version="1.0"),
        "BUFFER_VIEW_TOO_LONG": lambda d: d["bufferViews"][-1].update(byteLength=d["bufferViews"][-1]["byteLength"] + 64),
        "NODE_SKINNED_MESH_LOCAL_TRANSFORMS": lambda d: next(n for n in d["nodes"] if "skin" in n).update(scale=[2, 2, 2]),
    }
    for code, change in faults.items():
        found = broken(change)
        assert any(f.startswith(code) for f in found), (code, found)


def test_orthographic_cameras_and_scale(tmp_path: Path) -> None:
    """view.orthographic: the glTF camera is orthographic, its magnifications half the cut's
    ortho_scale (the shorter side the core frames); scale=0.01 scales every length once."""
    result = monaca.convert(monaca.synthetic_clip(), view__orthographic=True)
    cut = result.schedule.cuts[0].camera
    assert cut.orthographic
    out = tmp_path / "o.gltf"
    monaca.write_gltf(result, out)
    g = pygltflib.GLTF2().load(str(out))
    cam = g.cameras[0]
    assert cam.type == "orthographic" and cam.perspective is None
    assert cam.orthographic.ymag == pytest.approx(cut.ortho_scale / 2) == cam.orthographic.xmag
    assert cam.orthographic.zfar > cam.orthographic.znear > 0
    assert gltf_structure.check(out) == []
    small = tmp_path / "small.glb"
    monaca.write_gltf(result, small, scale=0.01)
    h = pygltflib.GLTF2().load(str(small))
    assert h.cameras[0].orthographic.ymag == pytest.approx(cut.ortho_scale / 200)
    for a, b in zip(g.nodes, h.nodes):
        if a.translation:
            np.testing.assert_allclose(np.multiply(a.translation, 0.01), b.translation, rtol=1e-12)
    assert gltf_structure.check(small) == []
    with pytest.raises(monaca.SettingsError, match="gltf.scale"):
        monaca.write_gltf(result, tmp_path / "bad.glb", scale=-1)
