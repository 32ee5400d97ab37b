"""The Blender add-on's mapping layer without Blender (hosts/blender/monaca_blender/mapping.py).

The mapping module is loaded from its file (the add-on package's __init__ registers Blender
classes, this module must not need bpy). The reference is an independent numpy model of
Blender's pose evaluation written with 4x4 matrices exactly as Blender composes them::

    pose_j = pose_parent · rest_parent^-1 · rest_j · basis_j,   world = matrix_world · pose_j

on random armatures (random bone rolls like FBX/glTF rigs, random tree, a random
similarity object transform) and random pose channels in every rotation mode. The core side
of the reference is the BVH-style FK (G_j = G_p q_j, x_j = x_p + G_p o_j), in numpy and by
monaca itself.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
_PKG = ROOT / "hosts" / "blender" / "monaca_blender"


def _load(name: str):
    spec = importlib.util.spec_from_file_location(f"_monaca_blender_{name}", _PKG / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod
    spec.loader.exec_module(mod)
    return mod


mp = _load("mapping")
st = _load("settings_table")
rg = _load("rigs")

A = mp.AXIS_CORE_FROM_BLENDER


# ---------------------------------------------------------------------------------------
# References
# ---------------------------------------------------------------------------------------


def random_rotation(rng, n=None):
    q = rng.normal(size=(4,) if n is None else (n, 4))
    return mp.quat_wxyz_to_matrix(q)


def random_armature(rng, j=12, *, scale=None, connected_every=0):
    parent_names = [None]
    for i in range(1, j):
        parent_names.append(f"b{rng.integers(0, i)}")
    names = [f"b{i}" for i in range(j)]
    # shuffle the given order so depth_first_order has work to do
    perm = rng.permutation(j)
    names_s = [names[i] for i in perm]
    parents_s = [parent_names[i] for i in perm]
    order = mp.depth_first_order(names_s, parents_s)
    ordered = [names_s[i] for i in order]
    pos = {n: i for i, n in enumerate(ordered)}
    parents = [pos[parents_s[i]] if parents_s[i] else -1 for i in order]
    ml = np.tile(np.eye(4), (j, 1, 1))
    ml[:, :3, :3] = random_rotation(rng, j)
    ml[:, :3, 3] = rng.normal(scale=10.0, size=(j, 3))
    connected = np.zeros(j, dtype=bool)
    if connected_every:
        connected[1::connected_every] = True
    s = float(rng.uniform(0.01, 3.0)) if scale is None else scale
    m = np.eye(4)
    m[:3, :3] = s * random_rotation(rng)
    m[:3, 3] = rng.normal(scale=5.0, size=3)
    return mp.RestSkeleton(ordered, parents, ml, connected, m)


def blender_fk(rest, basis_rot, basis_loc):
    """World (Blender) heads (F, J, 3) and pose rotations (F, J, 3, 3), Blender's way."""
    f, j = basis_rot.shape[:2]
    L = rest.matrix_local
    Linv = np.linalg.inv(L)
    basis = np.tile(np.eye(4), (f, j, 1, 1))
    basis[:, :, :3, :3] = basis_rot
    loc = basis_loc.copy()
    loc[:, rest.connected] = 0.0  # Blender ignores a connected bone's location
    basis[:, :, :3, 3] = loc
    pose = np.empty((f, j, 4, 4))
    for b, p in enumerate(rest.parents):
        if p < 0:
            pose[:, b] = L[b] @ basis[:, b]
        else:
            pose[:, b] = pose[:, p] @ Linv[p] @ L[b] @ basis[:, b]
    world = rest.object_matrix @ pose
    return world[:, :, :3, 3], pose[:, :, :3, :3]


def core_fk(parents, offsets, rot_xyzw, translated, translations):
    """The core's FK in numpy: positions (F, J, 3) and world rotations (F, J, 3, 3)."""
    q = mp.quat_wxyz_to_matrix(mp.xyzw_to_wxyz(rot_xyzw))
    f, j = q.shape[:2]
    local = np.tile(offsets, (f, 1, 1))
    for c, jj in enumerate(translated):
        local[:, jj] = translations[:, c]
    g = np.empty_like(q)
    x = np.empty((f, j, 3))
    for b, p in enumerate(parents):
        if p < 0:
            g[:, b] = q[:, b]
            x[:, b] = local[:, b]
        else:
            g[:, b] = g[:, p] @ q[:, b]
            x[:, b] = x[:, p] + np.einsum("fab,fb->fa", g[:, p], local[:, b])
    return x, g


def random_pose(rng, rest, frames=5, modes=None):
    j = rest.num_bones
    modes = modes or [mp.ROTATION_MODES[i % len(mp.ROTATION_MODES)] for i in range(j)]
    rot = np.empty((frames, j, 3, 3))
    for b, mode in enumerate(modes):
        n = mp.rotation_channel_count(mode)
        vals = rng.normal(size=(frames, n)) * (2.0 if n == 3 else 1.0)
        rot[:, b] = mp.rotation_channels_to_matrix(mode, vals)
    loc = rng.normal(scale=3.0, size=(frames, j, 3))
    translated = rng.random(j) < 0.5
    translated[0] = True
    loc[:, ~translated] = 0.0
    return rot, loc, translated, modes


# ---------------------------------------------------------------------------------------
# Tests
# ---------------------------------------------------------------------------------------


def test_axis_matches_blenders_bvh_importer():
    """Core axes = BVH axes as Blender's importer maps them (core (x, y, z) = (X, Z, -Y))."""
    sys.path.insert(0, str(ROOT / "tests" / "blender"))
    try:
        import bpy_bvh_oracle  # bpy-free at import
    finally:
        sys.path.pop(0)
    np.testing.assert_array_equal(A, bpy_bvh_oracle.AXIS_BVH_FROM_BLENDER)
    np.testing.assert_array_equal(mp.core_from_blender_points([1.0, 2.0, 3.0]), [1.0, 3.0, -2.0])
    assert np.linalg.det(A) == pytest.approx(1.0)  # a rotation: handedness kept


@pytest.mark.parametrize("seed", range(6))
def test_pose_to_core_matches_blender_fk(seed):
    rng = np.random.default_rng(seed)
    rest = random_armature(rng, j=15, connected_every=4 if seed % 2 else 0)
    rot, loc, translated, _ = random_pose(rng, rest)
    arrays = mp.motion_arrays_from_pose(rest, rot, loc, translated, 30.0)
    heads, pose_rot = blender_fk(rest, rot, loc)
    x, g = core_fk(arrays.parents, arrays.offsets, arrays.rotations,
                   arrays.translated_joints, arrays.translations)
    scale = np.abs(heads).max()
    np.testing.assert_allclose(x, mp.core_from_blender_points(heads), atol=1e-10 * scale)
    # world rotation = the rotation from rest to pose, in core axes: K P R^T K^T
    qobj, _, _ = mp.object_similarity(rest.object_matrix)
    k = A @ qobj
    expect = np.einsum("ab,fjbc,jdc,ed->fjae", k, pose_rot, rest.rest_rotation, k)
    np.testing.assert_allclose(g, expect, atol=1e-10)
    # connected bones are never translated joints
    assert not set(arrays.translated_joints) & set(np.nonzero(rest.connected)[0])


def test_pose_to_core_matches_monaca_fk():
    monaca = pytest.importorskip("monaca")
    rng = np.random.default_rng(42)
    rest = random_armature(rng, j=20)
    rot, loc, translated, _ = random_pose(rng, rest, frames=7)
    motion = mp.motion_arrays_from_pose(rest, rot, loc, translated, 24.0).to_motion(monaca)
    heads, _ = blender_fk(rest, rot, loc)
    P = np.asarray(motion.world_positions())
    np.testing.assert_allclose(P, mp.core_from_blender_points(heads),
                               atol=1e-9 * np.abs(heads).max())
    assert list(motion.joint_names) == rest.names


@pytest.mark.parametrize("seed", range(6))
def test_round_trip_pose_core_pose(seed):
    """core -> pose is the inverse of pose -> core: the same matrix_basis rotation and, for
    translated bones, the same location; untranslated bones get location 0."""
    rng = np.random.default_rng(100 + seed)
    rest = random_armature(rng, j=10, connected_every=3 if seed % 2 else 0)
    rot, loc, translated, _ = random_pose(rng, rest)
    arrays = mp.motion_arrays_from_pose(rest, rot, loc, translated, 30.0)
    keys = mp.pose_from_motion_arrays(rest, arrays.joint_names, arrays.rotations,
                                      arrays.translated_joints, arrays.translations)
    np.testing.assert_allclose(mp.quat_wxyz_to_matrix(keys.rotation), rot, atol=1e-10)
    eff = translated & ~rest.connected
    np.testing.assert_array_equal(keys.translated, eff)
    np.testing.assert_allclose(keys.location[:, eff], loc[:, eff], atol=1e-9 * np.abs(loc).max())
    assert np.all(keys.location[:, ~eff] == 0)
    # and the written pose evaluates to the same world heads
    h0, _ = blender_fk(rest, rot, loc)
    h1, _ = blender_fk(rest, mp.quat_wxyz_to_matrix(keys.rotation), keys.location)
    np.testing.assert_allclose(h1, h0, atol=1e-9 * np.abs(h0).max())


def test_core_to_pose_from_a_core_motion():
    """A motion made in core terms (random local rotations, root translation) written as
    keys evaluates, Blender's way, to the core's own world positions."""
    rng = np.random.default_rng(7)
    rest = random_armature(rng, j=14)
    f = 6
    q = rng.normal(size=(f, rest.num_bones, 4))
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    offsets = mp.rest_offsets(rest)
    tr = offsets[0] + rng.normal(scale=2.0, size=(f, 1, 3))
    x, _ = core_fk(rest.parents, offsets, q, [0], tr)
    keys = mp.pose_from_motion_arrays(rest, rest.names, q, [0], tr)
    heads, _ = blender_fk(rest, mp.quat_wxyz_to_matrix(keys.rotation), keys.location)
    np.testing.assert_allclose(mp.core_from_blender_points(heads), x, atol=1e-9 * np.abs(x).max())


def test_joints_matched_by_name_and_missing_bone_named():
    rng = np.random.default_rng(3)
    rest = random_armature(rng, j=6)
    rot, loc, translated, _ = random_pose(rng, rest)
    arrays = mp.motion_arrays_from_pose(rest, rot, loc, translated, 30.0)
    perm = [5, 3, 1, 0, 2, 4]
    names = [arrays.joint_names[i] for i in perm]
    inv = {j: c for c, j in enumerate(perm)}
    keys = mp.pose_from_motion_arrays(rest, names, arrays.rotations[:, perm],
                                      [inv[j] for j in arrays.translated_joints],
                                      arrays.translations)
    np.testing.assert_allclose(mp.quat_wxyz_to_matrix(keys.rotation), rot, atol=1e-10)
    with pytest.raises(mp.MappingError, match="b"):
        mp.pose_from_motion_arrays(rest, names[:-1], arrays.rotations[:, perm[:-1]], [], np.zeros((5, 0, 3)))


def test_connected_bone_cannot_be_moved():
    rng = np.random.default_rng(11)
    rest = random_armature(rng, j=5, connected_every=2)
    j = int(np.nonzero(rest.connected)[0][0])
    f = 2
    q = np.tile([0.0, 0.0, 0.0, 1.0], (f, rest.num_bones, 1))
    off = mp.rest_offsets(rest)
    ok = mp.pose_from_motion_arrays(rest, rest.names, q, [j], np.tile(off[j], (f, 1, 1)))
    assert not ok.translated[j]
    with pytest.raises(mp.MappingError, match="connected"):
        mp.pose_from_motion_arrays(rest, rest.names, q, [j], np.tile(off[j] + 1.0, (f, 1, 1)))


@pytest.mark.parametrize("order", mp.EULER_ORDERS)
def test_euler_matches_scipy(order):
    """Blender's Euler order 'XYZ' (X applied first) is scipy's extrinsic 'xyz'."""
    Rotation = pytest.importorskip("scipy.spatial.transform").Rotation
    rng = np.random.default_rng(5)
    ang = rng.uniform(-np.pi, np.pi, size=(200, 3))
    ang[:10, 1] = np.pi / 2  # gimbal lock on the middle axis
    m = mp.euler_to_matrix(ang, order)
    per_order = np.stack([ang[:, "XYZ".index(c)] for c in order], axis=1)
    ref = Rotation.from_euler(order.lower(), per_order).as_matrix()
    np.testing.assert_allclose(m, ref, atol=1e-12)
    back = mp.matrix_to_euler(m, order)
    np.testing.assert_allclose(mp.euler_to_matrix(back, order), m, atol=1e-9)
    # compat: the closest equivalent triple to a reference is found
    shifted = ang + 2 * np.pi * rng.integers(-2, 3, size=ang.shape)
    near = mp.matrix_to_euler(m, order, compat=shifted)
    np.testing.assert_allclose(mp.euler_to_matrix(near, order), m, atol=1e-9)
    assert np.all(np.abs(near - shifted).sum(axis=1)[10:] < 1e-6)


@pytest.mark.parametrize("mode", mp.ROTATION_MODES)
def test_rotation_channels_round_trip(mode):
    rng = np.random.default_rng(9)
    q = rng.normal(size=(50, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    vals = mp.quat_to_rotation_channels(mode, q)
    assert vals.shape == (50, mp.rotation_channel_count(mode))
    np.testing.assert_allclose(mp.rotation_channels_to_matrix(mode, vals),
                               mp.quat_wxyz_to_matrix(q), atol=1e-10)
    if mode == "QUATERNION":  # one hemisphere from key to key
        assert np.all(np.sum(vals[1:] * vals[:-1], axis=1) >= 0)


def test_quaternion_matrix_round_trip_and_convention():
    Rotation = pytest.importorskip("scipy.spatial.transform").Rotation
    rng = np.random.default_rng(1)
    q = rng.normal(size=(300, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    m = mp.quat_wxyz_to_matrix(q)
    np.testing.assert_allclose(m, Rotation.from_quat(mp.wxyz_to_xyzw(q)).as_matrix(), atol=1e-12)
    back = mp.matrix_to_quat_wxyz(m)
    np.testing.assert_allclose(np.abs(np.sum(back * q, axis=1)), 1.0, atol=1e-12)
    # a pose bone with scale: its rotation
    np.testing.assert_allclose(mp.quat_wxyz_to_matrix(mp.matrix_to_quat_wxyz(m * 2.5, polar=True)), m, atol=1e-12)


def test_depth_first_order_and_object_checks():
    order = mp.depth_first_order(["c", "a", "b", "r2", "r"], ["a", "r", "a", None, None])
    names = [["c", "a", "b", "r2", "r"][i] for i in order]
    assert names.index("r") < names.index("a") < names.index("c")
    assert names.index("a") < names.index("b")
    with pytest.raises(mp.MappingError, match="not a bone"):
        mp.depth_first_order(["a"], ["x"])
    q, s, t = mp.object_similarity(np.diag([0.01, 0.01, 0.01, 1.0]))
    assert s == pytest.approx(0.01) and np.allclose(q, np.eye(3))
    with pytest.raises(mp.MappingError, match="not uniform"):
        mp.object_similarity(np.diag([1.0, 2.0, 1.0, 1.0]))
    with pytest.raises(mp.MappingError, match="mirrored"):
        mp.object_similarity(np.diag([1.0, 1.0, -1.0, 1.0]))


def test_camera_pose_looks_at_target():
    cam = {"position": [3.0, 1.5, 4.0], "target": [0.0, 1.0, 0.0], "up": [0.0, 1.0, 0.0],
           "fov_deg": 40.0, "orthographic": False, "ortho_scale": 1.0}
    p = mp.camera_pose(cam, (1920, 1080), (36.0, 24.0))
    r = mp.quat_wxyz_to_matrix(np.array(p.rotation))
    pos = mp.blender_from_core_points(np.array(cam["position"]))
    tgt = mp.blender_from_core_points(np.array(cam["target"]))
    fwd = (tgt - pos) / np.linalg.norm(tgt - pos)
    np.testing.assert_allclose(-r[:, 2], fwd, atol=1e-12)       # looks along local -Z
    assert r[:, 1] @ np.array([0.0, 0.0, 1.0]) > 0               # local +Y toward Blender +Z
    assert abs(r[:, 0] @ np.array([0.0, 0.0, 1.0])) < 1e-12      # no roll
    np.testing.assert_allclose(p.location, pos)
    assert p.sensor_fit == "VERTICAL"                            # landscape: shorter = height
    assert np.degrees(2 * np.arctan(24.0 / (2 * p.lens))) == pytest.approx(40.0)
    assert mp.camera_pose(cam, (1080, 1920)).sensor_fit == "HORIZONTAL"
    # and back: a Blender camera -> core camera
    m = np.eye(4)
    m[:3, :3] = r
    m[:3, 3] = pos
    back = mp.core_camera_from_blender(m, 40.0, distance=np.linalg.norm(tgt - pos))
    np.testing.assert_allclose(back["target"], cam["target"], atol=1e-12)
    np.testing.assert_allclose(back["position"], cam["position"], atol=1e-12)


def test_keys_buffers_and_paths():
    co = mp.interleave_co(np.array([1.0, 4.0]), np.array([0.5, -2.0]))
    assert co.dtype == np.float32 and list(co) == [1.0, 0.5, 4.0, -2.0]
    np.testing.assert_array_equal(mp.out_frame_to_scene([0, 3, 6], 1, 24, 24), [1, 4, 7])
    np.testing.assert_array_equal(mp.out_frame_to_scene([0, 3], 1, 120, 24), [1, 16])
    assert mp.bone_path('a"b\\c', "location") == 'pose.bones["a\\"b\\\\c"].location'
    rng = np.random.default_rng(2)
    rest = random_armature(rng, j=3)
    keys = mp.PoseKeys(np.tile([1.0, 0, 0, 0], (2, 3, 1)), np.zeros((2, 3, 3)), np.zeros(3, bool))
    ch = mp.pose_channel_keys(rest, keys, np.array([1.0, 4.0]), ["QUATERNION", "XYZ", "AXIS_ANGLE"],
                              [True, False, False], [False, False, True])
    paths = [(c.data_path, c.index) for c in ch]
    assert (mp.bone_path(rest.names[0], "rotation_quaternion"), 3) in paths
    assert (mp.bone_path(rest.names[0], "location"), 2) in paths
    assert (mp.bone_path(rest.names[1], "rotation_euler"), 2) in paths
    assert (mp.bone_path(rest.names[2], "rotation_axis_angle"), 0) in paths
    assert (mp.bone_path(rest.names[1], "location"), 0) not in paths
    scale = [c for c in ch if c.data_path.endswith(".scale")]
    assert len(scale) == 3 and all(list(c.values) == [1.0] for c in scale)


def test_settings_table():
    monaca = pytest.importorskip("monaca")
    table, origin = st.core_table(monaca)
    assert origin == "core" and table
    names = [s.name for s in table]
    assert len(names) == len(set(names))
    props = [s.prop for s in table]
    assert len(props) == len(set(props))
    for s in table:
        if s.type in ("float", "int"):
            assert s.min <= s.default <= s.max, s.name
        if s.type == "choice":
            assert s.default in s.choices, s.name
    j = st.settings_json({"timing.koma": 2, "method": "monaca"}, keyposes_frames=[0, 50, 99],
                         roles={"head": "Head", "hips": ""}, intervals=[{"interval": 1, "koma": 3}])
    assert j == {"timing": {"koma": 2}, "method": "monaca", "keyposes": {"frames": [0, 50, 99]},
                 "roles": {"head": "Head"}, "intervals": [{"interval": 1, "koma": 3}]}
    assert st.get_path(j, "timing.koma") == 2 and st.get_path(j, "view.fov_deg", 40) == 40
    known = set(names)
    assert all(dotted in known for _, dotted in st.OVERRIDE_FIELDS)


def test_generated_settings_module_is_the_core_table():
    """build_extension.py's settings_generated.py holds the core's table as it is; the
    checkout has none (the add-on reads the installed package's)."""
    monaca = pytest.importorskip("monaca")
    text = st.module_text(monaca.setting_infos())
    assert "from .settings_table import SettingInfo" in text
    ns = {"SettingInfo": st.SettingInfo}
    exec(compile(text.replace("from .settings_table import SettingInfo", ""), "settings_generated.py", "exec"), ns)
    table, _ = st.core_table(monaca)
    assert ns["TABLE"] == table
    assert st.generated_table() == ()
    assert st.core_table(None) == ((), "none")


@pytest.mark.parametrize("mode", mp.ROTATION_MODES)
def test_rotation_channels_are_continuous_and_batched(mode):
    """A smooth rotation sequence gives channel values without jumps (no 2π wraps, no Euler
    flips, one quaternion hemisphere), for several bones at once."""
    t = np.linspace(0, 6 * np.pi, 400)
    axis = np.array([0.3, 0.8, -0.5]) / np.linalg.norm([0.3, 0.8, -0.5])
    q1 = np.concatenate([np.cos(t / 2)[:, None], np.sin(t / 2)[:, None] * axis], axis=1)
    q2 = np.concatenate([np.cos(t / 3)[:, None], np.sin(t / 3)[:, None] * axis[[2, 0, 1]]], axis=1)
    q = np.stack([q1, q2], axis=1)                       # (F, 2, 4)
    vals = mp.quat_to_rotation_channels(mode, q)
    assert vals.shape == (400, 2, mp.rotation_channel_count(mode))
    np.testing.assert_allclose(mp.rotation_channels_to_matrix(mode, vals),
                               mp.quat_wxyz_to_matrix(q), atol=1e-9)
    if mode != "AXIS_ANGLE":  # an axis-angle's axis flips at angle 2π by construction
        assert np.abs(np.diff(vals, axis=0)).max() < 0.5
    one = mp.quat_to_rotation_channels(mode, q[:, 1])
    np.testing.assert_allclose(one, vals[:, 1], atol=1e-12)


# ---------------------------------------------------------------------------------------
# Evaluated poses (issue 17): world poses -> core motion -> pose channels
# ---------------------------------------------------------------------------------------


def blender_pose_matrices(rest, basis_rot, basis_loc):
    """Armature-space pose matrices (F, J, 4, 4), Blender's way (as blender_fk)."""
    f, j = basis_rot.shape[:2]
    L = rest.matrix_local
    Linv = np.linalg.inv(L)
    basis = np.tile(np.eye(4), (f, j, 1, 1))
    basis[:, :, :3, :3] = basis_rot
    loc = basis_loc.copy()
    loc[:, rest.connected] = 0.0
    basis[:, :, :3, 3] = loc
    pose = np.empty((f, j, 4, 4))
    for b, p in enumerate(rest.parents):
        pose[:, b] = L[b] @ basis[:, b] if p < 0 else pose[:, p] @ Linv[p] @ L[b] @ basis[:, b]
    return pose


@pytest.mark.parametrize("seed", range(4))
def test_evaluated_pose_to_core_and_back(seed):
    """A pose read as Blender evaluates it (armature-space matrices, a moving object) gives a
    core motion whose FK is Blender's world pose; written back through the hierarchy it
    gives the same world pose (a visual key)."""
    rng = np.random.default_rng(300 + seed)
    rest = random_armature(rng, j=12, connected_every=3 if seed % 2 else 0)
    rot, loc, translated, _ = random_pose(rng, rest, frames=6)
    pose = blender_pose_matrices(rest, rot, loc)
    om = np.tile(rest.object_matrix, (6, 1, 1))
    om[:, :3, 3] += rng.normal(scale=2.0, size=(6, 3))       # object motion counts
    g, x = mp.world_from_pose_matrices(rest, pose, om)
    heads = np.einsum("fab,fjb->fja", om[:, :3, :3], pose[:, :, :3, 3]) + om[:, None, :3, 3]
    np.testing.assert_allclose(x, mp.core_from_blender_points(heads), atol=1e-9 * np.abs(heads).max())
    arrays = mp.motion_arrays_from_world(rest, g, x, 30.0)
    assert 0 in arrays.translated_joints
    x2, g2 = core_fk(arrays.parents, arrays.offsets, arrays.rotations,
                     arrays.translated_joints, arrays.translations)
    np.testing.assert_allclose(x2, x, atol=1e-9 * np.abs(x).max())
    np.testing.assert_allclose(g2, g, atol=1e-9)
    # untranslated bones keep their rest offset (only the moving ones are translated joints)
    moved = {b for b in range(rest.num_bones) if (translated[b] and not rest.connected[b])}
    assert set(arrays.translated_joints) - {0} <= moved
    # back to pose channels under the object of the first frame, then Blender's FK again
    rig = mp.FullRig(rest.names, rest.parents, rest.matrix_local, rest.connected)
    gw, xw = mp.core_world(rest, arrays.joint_names, arrays.rotations, arrays.translated_joints,
                           arrays.translations, arrays.parents, arrays.offsets)
    keys = mp.basis_from_world(rig, rest.names, gw, xw, om[0])
    pose2 = blender_pose_matrices(rest, mp.quat_wxyz_to_matrix(keys.rotation), keys.location)
    heads2 = np.einsum("ab,fjb->fja", om[0, :3, :3], pose2[:, :, :3, 3]) + om[0, :3, 3]
    # the object now stands still: its motion is in the root bone
    np.testing.assert_allclose(mp.core_from_blender_points(heads2), x, atol=1e-8 * np.abs(x).max())


def test_evaluated_subset_through_unread_bones():
    """Reading only some bones (deform bones, the role chains): parents are the nearest read
    ancestor, and written keys pass through the unread bones at rest."""
    rng = np.random.default_rng(7)
    rest = random_armature(rng, j=10)
    rot, loc, _, _ = random_pose(rng, rest, frames=4)
    unread = {2, 5, 7}
    for b in unread:  # an unread bone is at rest (it has no keys in the output)
        rot[:, b] = np.eye(3)
        loc[:, b] = 0.0
    pose = blender_pose_matrices(rest, rot, loc)
    kept = [b for b in range(rest.num_bones) if b not in unread]
    parents = rg.nearest_kept_parents(rest.parents, kept)
    sub = mp.RestSkeleton([rest.names[k] for k in kept], parents, rest.matrix_local[kept],
                          rest.connected[kept], rest.object_matrix)
    om = np.tile(rest.object_matrix, (4, 1, 1))
    g, x = mp.world_from_pose_matrices(sub, pose[:, kept], om)
    arrays = mp.motion_arrays_from_world(sub, g, x, 24.0)
    rig = mp.FullRig(rest.names, rest.parents, rest.matrix_local, rest.connected)
    keys = mp.basis_from_world(rig, sub.names, g, x, rest.object_matrix)
    np.testing.assert_allclose(mp.quat_wxyz_to_matrix(keys.rotation), rot[:, kept], atol=1e-9)
    assert len(arrays.joint_names) == len(kept)


def test_rig_roles_rigify_mixamo_and_controls():
    rigify = ["root", "DEF-spine", "DEF-spine.001", "DEF-spine.006", "ORG-spine", "MCH-hand_ik.L",
              "hand_ik.L", "ORG-hand.L"] + [f"{p}{b}" for p in ("DEF-", "ORG-") for b in (
              "upper_arm.L", "upper_arm.R", "forearm.L", "forearm.L.001", "forearm.R", "hand.L",
              "hand.R", "thigh.L", "thigh.R", "shin.L", "shin.R", "foot.L", "foot.R")]
    roles = rg.rig_roles(rigify, [-1] * len(rigify))
    assert roles["left_elbow"] == "DEF-forearm.L" and roles["left_wrist"] == "DEF-hand.L"
    assert roles["head"] == "DEF-spine.006" and roles["hips"] == "DEF-spine"
    assert all(b.startswith("DEF-") for b in roles.values()) and len(roles) == 14
    org = [n for n in rigify if not n.startswith("DEF-")] + ["ORG-spine.006"]
    assert all(b.startswith("ORG-") for b in rg.rig_roles(org, [-1] * len(org)).values())
    mixamo = [f"mixamorig:{b}" for b in rg.MIXAMO.values()] + ["mixamorig:LeftHandIndex1"]
    assert rg.rig_roles(mixamo, [-1] * len(mixamo))["left_wrist"] == "mixamorig:LeftHand"
    # a game rig: controls are never roles, deform bones win
    names = ["pelvis", "hand_ik.L", "hand.L", "hand.R", "foot.L", "foot_ik.L", "foot.R",
             "head", "head_ctrl", "hand_pole.R"]
    parents = [-1, 0, 0, 0, 0, 0, 0, 0, 0, 0]
    deform = [True, False, True, True, True, False, True, True, False, False]
    got = rg.rig_roles(names, parents, deform)
    assert got == {"left_wrist": "hand.L", "right_wrist": "hand.R", "left_ankle": "foot.L",
                   "right_ankle": "foot.R", "head": "head"}
    assert rg.is_control("MCH-forearm_fk.L") and rg.is_control("hand_ik.L")
    assert not rg.is_control("DEF-hand.L")
    assert rg.name_tokens("mixamorig:LeftForeArm") == ["left", "fore", "arm"]


def test_read_bones_deform_and_fast_path():
    names = ["root", "hips", "spine", "head", "arm.L", "hand.L", "ctrl", "finger.L"]
    parents = [-1, 0, 1, 2, 2, 4, 0, 5]
    deform = [False, True, True, True, True, True, False, True]
    assert rg.read_bones(names, parents, deform) == [1, 2, 3, 4, 5, 7]
    assert rg.read_bones(names, parents, [True] * 8) == list(range(8))
    # the fast path: the needed bones and the chains between them, still deform only
    assert rg.read_bones(names, parents, deform, ["head", "hand.L"]) == [2, 3, 4, 5]
    assert rg.nearest_kept_parents(parents, [1, 3, 5]) == [-1, 0, 0]
    with pytest.raises(ValueError, match="nope"):
        rg.read_bones(names, parents, deform, ["nope"])


def test_overrides_follow_their_start_key():
    ov = [{"start": 57, "koma": 2}, {"start": 200, "count": 3}]
    out, stale = rg.overrides_by_start(ov, [0, 57, 130, 212, 479])
    assert out == [{"interval": 1, "koma": 2}] and stale == [200]
    out, _ = rg.overrides_by_start(ov, [0, 20, 57, 130, 200, 479])
    assert out == [{"interval": 2, "koma": 2}, {"interval": 4, "count": 3}]
    # the last key starts no interval
    assert rg.overrides_by_start([{"start": 479}], [0, 479]) == ([], [479])


def test_bvh_frame_rate():
    assert rg.bvh_frame_rate("MOTION\nFrames: 3\nFrame Time: 0.0083333\n") == 120.0
    assert rg.bvh_frame_rate("Frame Time:\t0.0333333") == 30.0
    assert rg.bvh_frame_rate("Frame Time: 0.04") == 25.0
    assert rg.bvh_frame_rate("Frame Time: 0.007") == pytest.approx(1 / 0.007)
    assert rg.bvh_frame_rate("Frame Time: 0") is None and rg.bvh_frame_rate("HIERARCHY") is None


@pytest.mark.mocap
def test_rate_guess_on_the_shared_captures(mocap_clips):
    """Every shared capture looks right at its own rate (no false warning), its rate is
    guessed within a factor 2, and a 120 fps CMU capture read at 24 fps is flagged."""
    monaca = pytest.importorskip("monaca")
    flagged = 0
    for clip in mocap_clips:
        m = monaca.read_bvh(str(clip))
        P = np.asarray(m.world_positions())
        assert rg.character_height(P) == pytest.approx(float(monaca.character_height(P)), rel=1e-9)
        g = rg.guess_rate(P)
        assert 0.5 <= g / m.fps <= 2.0, (clip.name, g, m.fps)
        assert rg.rate_warning(P, m.fps) == "", clip.name
        if m.fps == 120.0:
            w = rg.rate_warning(P, 24.0)
            assert "24 fps" in w and "Source Rate" in w, clip.name
            flagged += 1
    assert flagged >= 4
    assert rg.guess_rate(np.zeros((5, 3, 3))) is None
