"""Optimal viewpoint, cameras, projection and cuts (spec §3.2, §3.3) through the Python API.

Oracles: a numpy transcription of the pose triangle and of Eq. (1) by its definition
(every candidate scored, O(L^2)), a numpy look-at projection, and the symmetries the
definitions imply (a rotation about Y rotates every view, a translation moves every camera,
a change of units changes nothing in units of H). On the shared captures: the default face
direction points where the walks go, and a walk is seen from the side (as the paper reports
for its walk, §7 (c)).
"""

from __future__ import annotations

import itertools
from functools import lru_cache

import numpy as np
import pytest

import monaca
from monaca import analysis as A
from monaca import view as V
from monaca.errors import InputError, SettingsError

TRIANGLE_ROLES = ["head", "left_elbow", "right_elbow", "left_wrist", "right_wrist",
                  "left_knee", "right_knee", "left_ankle", "right_ankle", "hips"]
SIN_10 = np.sin(np.radians(10.0))


@lru_cache(maxsize=None)
def synthetic():
    m = monaca.synthetic_clip()
    roles = monaca.detect_roles(m)
    P = np.asarray(m.world_positions())
    S = A.speed_distribution(P, m.fps)
    keys = A.select_keyposes(P, m.fps).keyposes
    return m, roles, P, S, keys


def yaw_matrix(deg: float) -> np.ndarray:
    """Rotation about +Y: +Z goes to (sin, 0, cos)."""
    a = np.radians(deg)
    return np.array([[np.cos(a), 0.0, np.sin(a)], [0.0, 1.0, 0.0], [-np.sin(a), 0.0, np.cos(a)]])


def yaw_dir(deg: float) -> np.ndarray:
    return yaw_matrix(deg) @ np.array([0.0, 0.0, 1.0])


def t_pose(roles, num_joints: int, frames: int = 4, deg: float = 0.0) -> np.ndarray:
    """A T-pose facing yaw ``deg`` (left at +X for 0), every role joint placed, the other
    joints at the hips."""
    d = roles.as_dict()
    layout = {"head": (0, 1.7, 0), "hips": (0, 1.0, 0), "left_elbow": (0.5, 1.5, 0),
              "right_elbow": (-0.5, 1.5, 0), "left_wrist": (0.8, 1.5, 0),
              "right_wrist": (-0.8, 1.5, 0), "left_knee": (0.1, 0.5, 0),
              "right_knee": (-0.1, 0.5, 0), "left_ankle": (0.1, 0.05, 0),
              "right_ankle": (-0.1, 0.05, 0), "left_shoulder": (0.2, 1.5, 0),
              "right_shoulder": (-0.2, 1.5, 0), "left_thigh": (0.1, 0.95, 0),
              "right_thigh": (-0.1, 0.95, 0)}
    P = np.tile(np.array(layout["hips"], dtype=float), (frames, num_joints, 1))
    for role, xyz in layout.items():
        P[:, d[role]] = xyz
    return P @ yaw_matrix(deg).T


def oracle_analysis(P: np.ndarray, roles):
    """Pose triangle, face direction and candidate per frame, written from spec §3.2."""
    d = roles.as_dict()
    s = P[:, d["left_shoulder"]] - P[:, d["right_shoulder"]]
    face = np.stack([-s[:, 2], np.zeros(len(s)), s[:, 0]], axis=1)  # (L - R) x Y
    face /= np.linalg.norm(face, axis=1, keepdims=True)
    idx = [d[r] for r in TRIANGLE_ROLES]
    best2 = np.full(len(P), -1.0)
    best = np.zeros((len(P), 3))
    for a, b, c in itertools.combinations(idx, 3):
        cr = np.cross(P[:, b] - P[:, a], P[:, c] - P[:, a])
        l2 = np.einsum("ij,ij->i", cr, cr)
        better = l2 > best2
        best2[better], best[better] = l2[better], cr[better]
    area = 0.5 * np.sqrt(best2)
    normal = best / np.linalg.norm(best, axis=1, keepdims=True)
    normal[np.einsum("ij,ij->i", normal, face) < 0] *= -1.0
    horizontal = np.hypot(normal[:, 0], normal[:, 2])
    cand = normal * np.array([1.0, 0.0, 1.0])
    cand = np.where((horizontal >= SIN_10)[:, None], cand / horizontal[:, None], face)
    return area, normal, face, cand


def eq1_scores(area, normal, cand, speed, first, last):
    """Eq. (1)'s sum for every candidate of the range."""
    r = slice(first, last + 1)
    w = area[r] * speed[r]
    return np.array([np.sum(w * np.abs(normal[r] @ c)) for c in cand[r]])


def look_at(P: np.ndarray, camera: V.Camera, H: float) -> np.ndarray:
    f = camera.target - camera.position
    dist = np.linalg.norm(f)
    f = f / dist
    s = np.cross(f, camera.up)
    s /= np.linalg.norm(s)
    u = np.cross(s, f)
    q = P - camera.position
    x, y, z = q @ s, q @ u, q @ f
    if camera.orthographic:
        return np.stack([x, y], axis=-1) / H
    return np.stack([x, y], axis=-1) * (dist / z)[..., None] / H


def angle_deg(a, b) -> float:
    return float(np.degrees(np.arctan2(np.linalg.norm(np.cross(a, b)), np.dot(a, b))))


# --- settings and cameras ---------------------------------------------------------------


def test_settings_defaults_come_from_the_core_and_ranges_name_the_parameter():
    assert V.ViewSettings() == V.ViewSettings(fov_deg=40.0, orthographic=False, margin=0.1)
    assert V.CutSettings() == V.CutSettings(enabled=True, min_angle_deg=30.0, min_duration=1.0)
    V.ViewSettings().validate()
    V.CutSettings().validate()
    for settings, parameter in [(V.ViewSettings(fov_deg=0.5), "view.fov_deg"),
                                (V.ViewSettings(margin=float("nan")), "view.margin"),
                                (V.CutSettings(min_angle_deg=181.0), "cuts.min_angle_deg"),
                                (V.CutSettings(min_duration=-1.0), "cuts.min_duration")]:
        with pytest.raises(SettingsError) as e:
            settings.validate()
        assert e.value.parameter == parameter
        assert "allowed range" in str(e.value)


def test_camera_round_trips_through_a_dict_and_is_validated():
    c = V.Camera(position=(1, 2, 3), target=(0, 1, 0), fov_deg=25.0)
    d = c.to_dict()
    assert d["position"] == [1.0, 2.0, 3.0] and d["up"] == [0.0, 1.0, 0.0]
    back = V.Camera.from_dict(d)
    np.testing.assert_array_equal(back.position, c.position)
    assert back.fov_deg == 25.0
    with pytest.raises(SettingsError) as e:
        V.Camera.from_dict({"position": [0, 0, 1], "lens": 50})
    assert e.value.parameter == "camera.lens"
    with pytest.raises(SettingsError) as e:
        V.Camera(position=(0, 1, 0), target=(0, 1, 0)).validate()
    assert e.value.parameter == "camera.target"
    with pytest.raises(SettingsError):
        V.Camera(position=(0, 5, 0), target=(0, 0, 0)).validate()  # up along the view axis


# --- pose triangles and Eq. (1) ---------------------------------------------------------


def test_pose_triangles_and_candidates_match_the_numpy_transcription():
    m, roles, P, S, _ = synthetic()
    a = V.analyse_views(P, roles)
    area, normal, face, cand = oracle_analysis(P, roles)
    assert a.num_frames == len(P)
    np.testing.assert_allclose(a.areas, area, rtol=1e-12)
    np.testing.assert_allclose(a.normals, normal, atol=1e-9)
    np.testing.assert_allclose(a.face, face, atol=1e-12)
    np.testing.assert_allclose(a.candidates, cand, atol=1e-9)
    assert a.triangle_joints.shape == (len(P), 3)
    tri_joints = {roles[r] for r in TRIANGLE_ROLES}
    assert set(np.unique(a.triangle_joints)) <= tri_joints
    np.testing.assert_allclose(V.face_directions(P, roles), face, atol=1e-12)
    # A Motion is accepted where positions are.
    np.testing.assert_array_equal(V.analyse_views(m, roles).areas, a.areas)


def test_eq1_finds_the_best_candidate_brute_force_finds():
    _, roles, P, S, keys = synthetic()
    a = V.analyse_views(P, roles)
    area, normal, _, cand = oracle_analysis(P, roles)
    ranges = [(0, len(P) - 1)] + list(zip(keys[:-1], keys[1:])) + [(100, 100), (37, 212)]
    for first, last in ranges:
        v = V.optimal_view(a, S, first, last)
        scores = eq1_scores(area, normal, cand, S, first, last)
        assert v[1] == 0.0 and np.linalg.norm(v) == pytest.approx(1.0, abs=1e-12)
        assert V.view_score(a, S, v, first, last) >= scores.max() * (1 - 1e-9), (first, last)
        # The answer is one of the range's candidates.
        assert np.min(np.linalg.norm(a.candidates[first:last + 1] - v, axis=1)) == 0.0


def test_a_t_pose_is_seen_from_the_front_and_turns_with_the_pose():
    m, roles, _, _, _ = synthetic()
    for deg in (0.0, 90.0, -120.0):
        P = t_pose(roles, m.num_joints, deg=deg)
        a = V.analyse_views(P, roles)
        v = V.optimal_view(a, np.ones(len(P)))
        np.testing.assert_allclose(v, yaw_dir(deg), atol=1e-12)
        # Largest triangle: wrists + an ankle, base 1.6, height 1.45.
        np.testing.assert_allclose(a.areas, 0.5 * 1.6 * 1.45, rtol=1e-12)
        front = V.view_score(a, np.ones(len(P)), v)
        grid = [V.view_score(a, np.ones(len(P)), yaw_dir(deg + t)) for t in range(1, 180)]
        assert max(grid) < front


def test_rotating_the_clip_about_y_rotates_every_view_and_camera():
    m, roles, P, S, keys = synthetic()
    R = yaw_matrix(90.0)
    Q = P @ R.T
    a, b = V.analyse_views(P, roles), V.analyse_views(Q, roles)
    np.testing.assert_allclose(V.optimal_view(b, S), R @ V.optimal_view(a, S), atol=1e-9)
    p, q = V.plan_cuts(P, roles, S, keys, m.fps), V.plan_cuts(Q, roles, S, keys, m.fps)
    assert [c.frames for c in p.cuts] == [c.frames for c in q.cuts]
    for c, d in zip(p.cuts, q.cuts):
        np.testing.assert_allclose(d.view, R @ c.view, atol=1e-9)
    np.testing.assert_allclose(q.line.camera_side, R @ p.line.camera_side, atol=1e-9)


def test_face_direction_from_a_bone():
    yaw = np.radians(np.array([0.0, 90.0, -45.0]))
    # (F, J=1, 4) scalar-last quaternions of a rotation about Y.
    q = np.zeros((3, 1, 4))
    q[:, 0, 1] = np.sin(yaw / 2)
    q[:, 0, 3] = np.cos(yaw / 2)
    f = V.face_directions_from_bone(q, 0, (0, 0, 1))
    np.testing.assert_allclose(f, np.stack([yaw_dir(np.degrees(t)) for t in yaw]), atol=1e-12)
    with pytest.raises(SettingsError):
        V.face_directions_from_bone(q, 1)
    # The synthetic head bone (zero rotation = facing +Z) agrees with the shoulder line to
    # within the head's own turn.
    m, roles, P, _, _ = synthetic()
    head = V.face_directions_from_bone(m.world_rotations(), roles["head"])
    shoulders = V.face_directions(P, roles)
    angles = np.degrees(np.arccos(np.clip(np.einsum("ij,ij->i", head, shoulders), -1, 1)))
    assert np.median(angles) < 10.0 and angles.max() < 45.0
    # A caller-given face direction is used: facing away flips every candidate.
    a = V.analyse_views(P, roles, face_directions=-shoulders)
    assert np.all(np.einsum("ij,ij->i", a.normals, -shoulders) >= 0.0)


# --- cameras and projection -------------------------------------------------------------


def test_projection_of_known_points_perspective_and_orthographic():
    cam = V.Camera(position=(0, 0, 10), target=(0, 0, 0))
    pts = np.array([[[1.0, 2.0, 0.0], [1.0, -2.0, -10.0]]])
    np.testing.assert_allclose(V.project(pts, cam, 2.0), [[[0.5, 1.0], [0.25, -0.5]]], atol=1e-12)
    ortho = V.Camera(position=(0, 0, 10), target=(0, 0, 0), orthographic=True)
    np.testing.assert_allclose(V.project(pts, ortho, 2.0), [[[0.5, 1.0], [0.5, -1.0]]], atol=1e-12)
    # A dict works as a camera; looking along +X, +Z is to the right.
    side = {"position": [-5, 1, 0], "target": [0, 1, 0]}
    np.testing.assert_allclose(V.project(np.array([[[0, 1, 1.0]]]), side, 1.0), [[[1, 0]]],
                               atol=1e-12)
    with pytest.raises(InputError, match="frame 0, joint 0"):
        V.project(np.array([[[0, 0, 11.0]]]), cam, 1.0)  # behind the camera
    with pytest.raises(SettingsError):
        V.project(pts, cam, 0.0)


def test_projection_matches_a_numpy_look_at_and_is_unit_free():
    m, roles, P, S, keys = synthetic()
    H = monaca.character_height(P)
    cam = V.fit_camera(P, roles, yaw_dir(30.0), H)
    q = V.project(P, cam, H)
    assert q.shape == (len(P), m.num_joints, 2)
    np.testing.assert_allclose(q, look_at(P, cam, H), atol=1e-12)
    # Centimetres instead of metres, and moved: the same 2D coordinates in units of H.
    P2 = 100.0 * P + np.array([300.0, 0.0, -50.0])
    cam2 = V.fit_camera(P2, roles, yaw_dir(30.0), 100.0 * H)
    np.testing.assert_allclose(V.project(P2, cam2, 100.0 * H), q, atol=1e-9)
    ortho = V.fit_camera(P, roles, yaw_dir(30.0), H, orthographic=True)
    np.testing.assert_allclose(V.project(P, ortho, H), look_at(P, ortho, H), atol=1e-12)


def test_fitted_camera_is_at_root_height_and_holds_every_joint():
    m, roles, P, S, keys = synthetic()
    H = monaca.character_height(P)
    for deg in (0.0, 75.0, 180.0):
        cam = V.fit_camera(P, roles, yaw_dir(deg), H, first=100, last=400, fov_deg=30.0)
        assert cam.position[1] == pytest.approx(P[100:401, roles["hips"], 1].mean(), rel=1e-12)
        assert cam.target[1] == pytest.approx(cam.position[1], rel=1e-12)
        np.testing.assert_allclose(-cam.forward(), yaw_dir(deg), atol=1e-12)
        assert cam.fov_deg == 30.0
        xy = look_at(P[100:401], cam, H)
        # In units of H on the target plane the frame's half-height is d·tan(15°)/H.
        half = np.linalg.norm(cam.target - cam.position) * np.tan(np.radians(15.0)) / H
        assert np.abs(xy).max() <= half
        assert np.abs(xy).max() >= 0.5 * half  # and not needlessly far away
    with pytest.raises(SettingsError) as e:
        V.fit_camera(P, roles, (0, 1, 0), H)
    assert e.value.parameter == "view"
    with pytest.raises(SettingsError) as e:
        V.fit_camera(P, roles, (0, 0, 1), H, fov=30)
    assert e.value.parameter == "view.fov"


# --- cuts -------------------------------------------------------------------------------


def check_rules(plan: V.CutPlan, keys, F: int, fps: float) -> None:
    cuts = plan.cuts
    assert cuts[0].frames[0] == 0 and cuts[-1].frames[1] == F - 1
    for prev, cut in zip(cuts, cuts[1:]):
        assert cut.frames[0] == prev.frames[1] + 1
        assert cut.intervals[0] == prev.intervals[1] + 1
    for cut in cuts:
        assert cut.frames[0] in set(int(k) for k in keys) | {0}
        assert cut.duration == pytest.approx((cut.frames[1] - cut.frames[0] + 1) / fps)
        assert cut.camera.position[1] == pytest.approx(cut.camera.target[1])
        np.testing.assert_allclose(-cut.camera.forward(), cut.view, atol=1e-12)
    if len(cuts) > 1:
        s = plan.cut_settings
        for cut in cuts:
            assert cut.duration >= s.min_duration
            assert np.dot(cut.view, plan.line.camera_side) >= -1e-12
        for prev, cut in zip(cuts, cuts[1:]):
            assert angle_deg(prev.view, cut.view) >= s.min_angle_deg


def test_cuts_on_the_synthetic_clip_follow_the_rules():
    m, roles, P, S, keys = synthetic()
    plan = V.plan_cuts(m, roles, S, keys)
    assert len(plan.cuts) >= 2  # idle, walk, jump and throw are not all seen alike
    check_rules(plan, keys, len(P), m.fps)
    assert plan.cut_of_frame(0) == 0 and plan.cut_of_frame(len(P) - 1) == len(plan.cuts) - 1
    for settings in (V.CutSettings(min_duration=0.3), V.CutSettings(min_angle_deg=60.0),
                     V.CutSettings(min_duration=3.0)):
        check_rules(V.plan_cuts(m, roles, S, keys, cuts=settings), keys, len(P), m.fps)


def test_cuts_off_and_a_caller_camera_give_one_cut():
    m, roles, P, S, keys = synthetic()
    off = V.plan_cuts(m, roles, S, keys, cuts=V.CutSettings(enabled=False))
    assert len(off.cuts) == 1
    assert off.cuts[0].frames == (0, len(P) - 1)
    assert off.cuts[0].intervals == (0, len(keys) - 2)
    np.testing.assert_allclose(off.cuts[0].view, V.optimal_view(V.analyse_views(P, roles), S),
                               atol=1e-12)
    cam = V.Camera(position=(3, 2, 4), target=(0, 1, 0), fov_deg=25.0)
    fixed = V.plan_cuts(m, roles, S, keys, camera=cam)
    assert len(fixed.cuts) == 1
    np.testing.assert_array_equal(fixed.cuts[0].camera.position, cam.position)
    assert fixed.cuts[0].camera.fov_deg == 25.0
    np.testing.assert_allclose(fixed.cuts[0].view, [0.6, 0.0, 0.8], atol=1e-12)


def test_cut_planning_errors_name_what_is_wrong():
    m, roles, P, S, keys = synthetic()
    with pytest.raises(SettingsError) as e:
        V.plan_cuts(P, roles, S, [0, 300, 200], m.fps)
    assert e.value.parameter == "keyposes"
    with pytest.raises(SettingsError) as e:
        V.plan_cuts(P, roles, S, keys, m.fps, cuts=V.CutSettings(min_duration=-2.0))
    assert e.value.parameter == "cuts.min_duration"
    with pytest.raises(InputError, match="speed"):
        V.plan_cuts(P, roles, S[:-1], keys, m.fps)
    with pytest.raises(TypeError):
        V.plan_cuts(P, roles, S, keys)  # an array needs its fps


# --- shared captures --------------------------------------------------------------------

WALKS = {"02_01_reexported.bvh", "dataset-1_walk_normal_001.bvh",
         "dataset-2_walk_normal_001.bvh"}


@pytest.mark.mocap
def test_views_and_cuts_on_the_shared_captures(mocap_clip):
    m = monaca.read_bvh(mocap_clip)
    roles = monaca.detect_roles(m)
    P = np.asarray(m.world_positions())
    k = A.select_keyposes(P, m.fps)
    S = A.speed_distribution(P, m.fps)
    first = k.first_usable_frame
    a = V.analyse_views(P, roles)
    plan = V.plan_cuts(P, roles, S, k.keyposes, m.fps)
    check_rules(plan, k.keyposes, len(P), m.fps)
    H = monaca.character_height(P)
    for cut in plan.cuts:  # every joint of a cut in front of its camera
        V.project(P[cut.frames[0]:cut.frames[1] + 1], cut.camera, H)
    if mocap_clip.name in WALKS:
        hips = P[:, roles["hips"]]
        travel = (hips[-1] - hips[first]) * np.array([1.0, 0.0, 1.0])
        travel /= np.linalg.norm(travel)
        # (L - R) x Y points where the walker goes, frame by frame (within the sway).
        along = a.face[first:] @ travel
        assert np.median(along) > np.cos(np.radians(15.0)) and along.min() > 0.5
        # A walk is seen from the side: Eq. (1) over the clip is within 20° of it.
        v = V.optimal_view(a, S, first)
        assert abs(angle_deg(v, travel) - 90.0) < 20.0


def test_positions_handed_out_by_the_module_give_the_plan_and_projection_of_a_copy():
    """Motion.world_positions() arrays are read in place (bindings.hpp); the cuts, cameras
    and projections must be those of a fresh copy of the same values, and of a slice."""
    m, roles, P, S, keys = synthetic()
    held = m.world_positions()
    fresh = np.array(held, copy=True)
    a = V.plan_cuts(held, roles, S, keys, m.fps, monaca.character_height(fresh))
    b = V.plan_cuts(fresh, roles, S, keys, m.fps, monaca.character_height(fresh))
    assert [c.frames for c in a.cuts] == [c.frames for c in b.cuts]
    for x, y in zip(a.cuts, b.cuts):
        np.testing.assert_array_equal(x.view, y.view)
        np.testing.assert_array_equal(x.camera.position, y.camera.position)
    H = monaca.character_height(fresh)
    cam = a.cuts[0].camera
    np.testing.assert_array_equal(V.project(held, cam, H), V.project(fresh, cam, H))
    np.testing.assert_array_equal(V.project(held[10:30], cam, H), V.project(fresh[10:30], cam, H))
    an, bn = V.analyse_views(held, roles), V.analyse_views(fresh, roles)
    np.testing.assert_array_equal(an.candidates, bn.candidates)
