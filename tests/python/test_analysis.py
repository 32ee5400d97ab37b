"""Speed distribution, key poses and foot contacts (spec §3.1) through the Python API,
checked against independent oracles: a numpy transcription of the spec's speed formula,
scipy.ndimage.gaussian_filter1d for the low-pass, scipy.signal.find_peaks for the
candidates and scipy.signal.peak_prominences for their strengths."""

from __future__ import annotations

import numpy as np
import pytest

import monaca
from monaca import analysis as A
from monaca.errors import InputError, SettingsError

ndimage = pytest.importorskip("scipy.ndimage")
signal = pytest.importorskip("scipy.signal")


def spec_speed(positions: np.ndarray, fps: float) -> np.ndarray:
    """S(k) exactly as written in spec §3.1, in numpy."""
    d = np.linalg.norm(np.diff(positions, axis=0), axis=2)
    d = np.vstack([d[:1], d])  # d_j(0) := d_j(1)
    mean = d.mean(axis=1, keepdims=True)
    sd = d.std(axis=1, keepdims=True)
    eps = 1e-12 * mean
    with np.errstate(invalid="ignore", divide="ignore"):
        z = np.where(sd + eps > 0, (d - mean) / (sd + eps), 0.0)
    w = 1.0 / (1.0 + np.exp(-z))
    return fps * (w * d).sum(axis=1) / w.sum(axis=1)


def random_walk(F: int, J: int, dim: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    steps = rng.normal(size=(F, J, dim)) * rng.uniform(0.01, 0.2, size=(1, J, 1))
    return np.cumsum(steps, axis=0)


def bumpy(F: int) -> np.ndarray:
    k = np.arange(F)
    return (3.0 + np.sin(0.071 * k) + 0.6 * np.sin(0.193 * k + 1.0)
            + 0.3 * np.sin(0.517 * k + 2.0) + 0.1 * np.sin(1.37 * k))


# --- speed ------------------------------------------------------------------------------


@pytest.mark.parametrize("dim", [3, 2])
def test_speed_matches_the_spec_formula(dim):
    P = random_walk(300, 17, dim, seed=dim)
    np.testing.assert_allclose(A.speed_distribution(P, 120.0), spec_speed(P, 120.0), rtol=1e-12)
    d = A.joint_displacements(P)
    assert d.shape == (300, 17)
    np.testing.assert_allclose(d[1:], np.linalg.norm(np.diff(P, axis=0), axis=2), rtol=1e-12)
    np.testing.assert_array_equal(d[0], d[1])


def test_speed_of_one_moving_limb_exceeds_the_plain_mean():
    F, J = 50, 10
    P = np.zeros((F, J, 3))
    P[:, :, 1] = np.arange(J)[None, :]
    P[:, 3, 0] = 0.02 * np.arange(F)  # one joint moves, 0.02 per frame
    S = A.speed_distribution(P, 60.0)
    plain = 60.0 * 0.02 / J
    assert np.all(S > 2.0 * plain)
    np.testing.assert_allclose(S, spec_speed(P, 60.0), rtol=1e-12)


SMALL_BVH = """HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT Head
  {
    OFFSET 0 10 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    End Site
    {
      OFFSET 0 5 0
    }
  }
}
MOTION
Frames: 6
Frame Time: 0.025
0 0 0 0 0 0 0 0 0
1 0 0 0 0 0 0 0 0
3 0 0 0 0 0 10 0 0
6 0 0 0 0 0 20 0 0
8 0 0 0 0 0 20 0 0
9 0 0 0 0 0 20 0 0
"""


def test_speed_from_a_motion_uses_its_fps():
    m = monaca.parse_bvh(SMALL_BVH)
    assert m.fps == pytest.approx(40.0)
    P = np.asarray(m.world_positions())
    np.testing.assert_allclose(A.speed_distribution(m), spec_speed(P, 40.0), rtol=1e-12)
    np.testing.assert_allclose(A.speed_distribution(m), A.speed_distribution(P, m.fps))
    r = A.select_keyposes(m)
    assert r.keyposes[0] == 0 and r.keyposes[-1] == m.num_frames - 1
    with pytest.raises(TypeError):
        A.speed_distribution(P)


def test_speed_errors():
    P = random_walk(10, 3, 3, seed=0)
    P[4, 1, 2] = np.nan
    with pytest.raises(InputError, match="frame 4, joint 1"):
        A.speed_distribution(P, 120.0)
    with pytest.raises(InputError, match="fps"):
        A.speed_distribution(random_walk(10, 3, 3, seed=0), 0.0)
    with pytest.raises(SettingsError) as e:
        A.speed_distribution(np.zeros((10, 3, 4)), 120.0)
    assert e.value.parameter == "positions"


# --- low-pass ---------------------------------------------------------------------------


@pytest.mark.parametrize("edge", ["reflect", "nearest"])
@pytest.mark.parametrize("sigma_frames", [0.3, 1.0, 2.5, 6.0, 40.0, 300.0])
def test_lowpass_matches_scipy(edge, sigma_frames):
    x = np.random.default_rng(1).normal(size=120).cumsum()
    fps = 120.0
    got = A.gaussian_lowpass(x, sigma_frames / fps, fps, edge)
    want = ndimage.gaussian_filter1d(x, sigma_frames, mode=edge, truncate=4.0)
    np.testing.assert_allclose(got, want, rtol=1e-10, atol=1e-10)


def test_lowpass_sigma_zero_and_errors():
    x = np.arange(10.0)
    np.testing.assert_array_equal(A.gaussian_lowpass(x, 0.0, 30.0), x)
    with pytest.raises(SettingsError) as e:
        A.gaussian_lowpass(x, -1.0, 30.0)
    assert e.value.parameter == "sigma"
    with pytest.raises(SettingsError) as e:
        A.gaussian_lowpass(x, 0.1, 30.0, "wrap")
    assert e.value.parameter == "edge"


# --- T-pose guard ------------------------------------------------------------------------


def test_tpose_guard_on_a_synthetic_first_frame():
    P = random_walk(400, 12, 3, seed=3) * 0.05
    S = A.speed_distribution(P, 120.0)
    assert not A.detect_tpose_frame(S).fired
    P[0] = P[1] + np.random.default_rng(4).normal(size=(12, 3)) * 5.0  # a far-off frame 0
    S = A.speed_distribution(P, 120.0)
    c = A.detect_tpose_frame(S)
    assert c.fired and c.first_usable_frame == 1
    assert c.ratio > 10.0
    assert c.spike == pytest.approx(S[1])
    assert c.reference == pytest.approx(np.percentile(S[2:], 95))
    assert c.rest_max == pytest.approx(S[2:].max())
    assert "frame 0 excluded" in c.notice()
    assert not A.detect_tpose_frame(S, enabled=False).fired
    with pytest.raises(SettingsError) as e:
        A.detect_tpose_frame(S, ratio=1.0)
    assert e.value.parameter == "keyposes.tpose_ratio"


# --- key poses --------------------------------------------------------------------------


def test_candidates_and_strengths_match_scipy():
    s = bumpy(3000) + 0.05 * np.random.default_rng(5).normal(size=3000)
    fps = 120.0
    r = A.select_keyposes_from_speed(s, fps, tpose_guard=False, count=0)
    fs = ndimage.gaussian_filter1d(s, 0.05 * fps, mode="reflect", truncate=4.0)
    np.testing.assert_allclose(r.filtered_speed, fs, rtol=1e-10)
    minima, _ = signal.find_peaks(-fs)
    np.testing.assert_array_equal(r.candidates.frame, minima)
    W = r.window_frames
    assert W == 120
    prom, _, _ = signal.peak_prominences(-fs, minima, wlen=2 * W + 1)
    np.testing.assert_allclose(r.candidates.strength, prom, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(r.candidates.relative_strength, prom / np.ptp(fs), rtol=1e-9)


def test_plateaus_count_once_at_their_centre_like_find_peaks():
    s = np.array([5, 3, 3, 3, 6, 2, 2, 7, 4, 1, 1, 1, 1, 1, 8, 0, 0], dtype=float)
    r = A.select_keyposes_from_speed(s, 1.0, filter_sigma=0.0, tpose_guard=False,
                                     min_separation=0.0, count=100)
    minima, _ = signal.find_peaks(-s)
    np.testing.assert_array_equal(r.candidates.frame, minima)
    np.testing.assert_array_equal(r.candidates.frame, [2, 5, 11])


def test_more_count_is_a_superset_and_rank_is_the_order():
    s = bumpy(4000)
    previous = set(A.select_keyposes_from_speed(s, 120.0, count=0).keyposes)
    full = A.select_keyposes_from_speed(s, 120.0, count=10**6)
    n_max = full.automatic_count
    assert n_max >= 10
    for n in range(1, n_max + 3):
        r = A.select_keyposes_from_speed(s, 120.0, count=n)
        keys = set(r.keyposes)
        assert previous <= keys
        assert len(keys) == len(previous) + (1 if n <= n_max else 0)
        c = r.candidates
        np.testing.assert_array_equal(c.selected, (c.rank >= 0) & (c.rank < n))
        previous = keys
    keys = full.keyposes
    assert np.all(np.diff(keys) >= full.min_separation_frames)
    # Ranked candidates come in non-increasing strength.
    order = np.argsort(full.candidates.rank[full.candidates.rank >= 0])
    st = full.candidates.strength[full.candidates.rank >= 0][order]
    assert np.all(np.diff(st) <= 0)


def test_default_count_is_the_depth_threshold_prefix():
    s = bumpy(4000)
    r = A.select_keyposes_from_speed(s, 120.0)
    c = r.candidates
    ranked = c.rank >= 0
    expected = ranked & (c.relative_strength >= A.KeyposeSettings().depth_threshold)
    np.testing.assert_array_equal(c.selected, expected)
    # ... which is the same as asking for that many.
    same = A.select_keyposes_from_speed(s, 120.0, count=r.automatic_count)
    np.testing.assert_array_equal(same.keyposes, r.keyposes)


def test_fixed_keys():
    k = np.arange(800)
    s = 1.0 - 0.8 * np.exp(-0.5 * ((k - 200) / 25.0) ** 2) - 0.5 * np.exp(-0.5 * ((k - 600) / 25.0) ** 2)
    r = A.select_keyposes_from_speed(s, 120.0, count=1, filter_sigma=0.0, tpose_guard=False)
    np.testing.assert_array_equal(r.keyposes, [0, 200, 799])
    # A user key 10 frames after the deeper valley shrinks its window: the other one wins.
    r = A.select_keyposes_from_speed(s, 120.0, count=1, filter_sigma=0.0, tpose_guard=False,
                                     fixed=[210])
    np.testing.assert_array_equal(r.keyposes, [0, 210, 600, 799])
    np.testing.assert_array_equal(r.fixed, [210])
    with pytest.raises(SettingsError) as e:
        A.select_keyposes_from_speed(s, 120.0, fixed=[800])
    assert e.value.parameter == "keyposes.fixed"


def test_keyposes_of_a_motion_that_stops_at_known_times():
    # Every joint follows x(t) = t - sin(2πt)/(2π): speed 1 - cos(2πt), zero at t = 1, 2, 3.
    t = np.arange(481) / 120.0
    x = t - np.sin(2 * np.pi * t) / (2 * np.pi)
    P = np.zeros((481, 4, 3))
    P[:, :, 0] = x[:, None]
    P[:, :, 1] = np.arange(4)[None, :]
    r = A.select_keyposes(P, 120.0)
    assert r.automatic_count == 3
    assert r.keyposes[0] == 0 and r.keyposes[-1] == 480
    np.testing.assert_allclose(r.keyposes[1:-1], [120, 240, 360], atol=1)


def test_keypose_settings_defaults_and_validation():
    s = A.KeyposeSettings()
    assert (s.filter_sigma, s.window, s.min_separation, s.count, s.depth_threshold) == (
        0.05, 1.0, 0.25, -1, 0.03)
    assert s.filter_edge == "reflect" and s.tpose_guard and s.tpose_ratio == 10.0
    s.validate()
    for field, bad in [("filter_sigma", 2.5), ("window", 0.0), ("min_separation", -1.0),
                       ("count", -2), ("depth_threshold", 1.5), ("tpose_ratio", 1.0)]:
        with pytest.raises(SettingsError) as e:
            A.KeyposeSettings(**{field: bad}).validate()
        assert e.value.parameter == f"keyposes.{field}"
        assert "allowed range" in str(e.value)
    with pytest.raises(SettingsError) as e:
        A.select_keyposes_from_speed(bumpy(100), 120.0, windw=0.5)
    assert e.value.parameter == "keyposes.windw"
    with pytest.raises(SettingsError) as e:
        A.select_keyposes_from_speed(bumpy(100), 120.0, filter_edge="wrap")
    assert e.value.parameter == "keyposes.filter_edge"
    with pytest.raises(SettingsError) as e:
        A.select_keyposes_from_speed(bumpy(100), 120.0, count=2.5)
    assert e.value.parameter == "keyposes.count"


# --- contacts ---------------------------------------------------------------------------


def stepping(F: int, swings, side: float) -> np.ndarray:
    """An ankle planted at height 0.05 except in its swings (first, last), each moving it
    0.6 forward and lifting it by up to 0.1 (a character about 1 unit tall)."""
    p = np.zeros((F, 3))
    p[:, 1] = 0.05
    p[:, 2] = side
    x = 0.0
    for f in range(F):
        y, dx = 0.05, 0.0
        for a, b in swings:
            if a <= f <= b:
                u = (f - a + 1) / (b - a + 1)
                dx = 0.3 * (1 - np.cos(np.pi * u))
                y += 0.1 * np.sin(np.pi * u)
        p[f, 0], p[f, 1] = x + dx, y
        for a, b in swings:
            if f == b:
                x += 0.6
    return p


def two_feet(F: int = 600) -> np.ndarray:
    P = np.zeros((F, 3, 3))
    P[:, 1] = stepping(F, [(100, 159), (340, 399)], 0.1)
    P[:, 2] = stepping(F, [(220, 279), (460, 519)], -0.1)
    P[:, 0] = (P[:, 1] + P[:, 2]) / 2 + np.array([0.0, 0.9, 0.0])
    return P


def test_contacts_of_two_stepping_feet():
    P = two_feet()
    left, right = A.foot_contacts(P, 120.0, [1, 2], height=1.0)
    assert (left.joint, right.joint) == (1, 2)
    want = {1: [(0, 99), (160, 339), (400, 599)], 2: [(0, 219), (280, 459), (520, 599)]}
    for foot in (left, right):
        assert len(foot.spans) == len(want[foot.joint])
        for (a, b), (wa, wb) in zip(foot.spans, want[foot.joint]):
            assert abs(a - wa) <= 3 and abs(b - wb) <= 3
        assert foot.ground_level == pytest.approx(0.05)
        flags = foot.in_contact(600)
        assert flags.sum() == sum(b - a + 1 for a, b in foot.spans)
        # Wherever a foot is in contact it is slow, in H per second.
        assert np.all(foot.speed[flags] < A.ContactSettings().speed_threshold)


def test_contacts_default_height_and_unit_invariance():
    P = two_feet()
    a = A.foot_contacts(P, 120.0, [1, 2])  # H from monaca.character_height
    b = A.foot_contacts(P * 100.0, 120.0, [1, 2])
    assert [f.spans for f in a] == [f.spans for f in b]
    assert b[0].ground_level == pytest.approx(100.0 * a[0].ground_level)


def test_contact_spans_and_settings_errors():
    assert A.contact_spans([1, 1, 0, 1, 0, 0, 0, 1, 1, 1], 1, 1) == [(0, 3), (7, 9)]
    assert A.contact_spans([1, 1, 0, 1, 0, 0, 0, 1, 1, 1], 0, 3) == [(7, 9)]
    s = A.ContactSettings()
    assert (s.speed_threshold, s.height_tolerance, s.low_percentile, s.filter_sigma,
            s.max_gap, s.min_duration) == (0.2, 0.1, 5.0, 0.02, 0.05, 0.1)
    for field, bad in [("speed_threshold", -0.1), ("height_tolerance", 2.0),
                       ("low_percentile", 60.0), ("filter_sigma", 5.0), ("max_gap", -1.0),
                       ("min_duration", 11.0)]:
        with pytest.raises(SettingsError) as e:
            A.foot_contacts(two_feet(100), 120.0, [1], height=1.0, **{field: bad})
        assert e.value.parameter == f"contacts.{field}"
    with pytest.raises(SettingsError) as e:
        A.foot_contacts(two_feet(100), 120.0, [7], height=1.0)
    assert e.value.parameter == "contacts.feet"
    with pytest.raises(TypeError):
        A.foot_contacts(two_feet(100), 120.0)  # feet are needed without a skeleton


def test_positions_handed_out_by_the_module_are_read_in_place_with_the_same_results():
    """Motion.world_positions() arrays are read without a copy (bindings.hpp); a copy, a
    slice and an edited array must give what the same values give as a fresh array."""
    m = monaca.synthetic_clip()
    P = m.world_positions()
    fresh = np.array(P, copy=True)
    roles = monaca.detect_roles(m)
    feet = [roles["left_ankle"], roles["right_ankle"]]
    H = monaca.character_height(P)
    assert H == monaca.character_height(fresh)
    np.testing.assert_array_equal(A.speed_distribution(P, m.fps), A.speed_distribution(fresh, m.fps))
    np.testing.assert_array_equal(A.joint_displacements(P), A.joint_displacements(fresh))
    a = A.foot_contacts(P, m.fps, feet, height=H)
    b = A.foot_contacts(fresh, m.fps, feet, height=H)
    assert [c.spans for c in a] == [c.spans for c in b]
    np.testing.assert_array_equal(a[0].speed, b[0].speed)
    # A slice does not cover the held array: copied, same values.
    np.testing.assert_array_equal(A.speed_distribution(P[5:40], m.fps),
                                  A.speed_distribution(fresh[5:40], m.fps))
    # An edit through the array is what the in-place read sees.
    P[7, 3, 1] += 0.25
    fresh[7, 3, 1] += 0.25
    np.testing.assert_array_equal(A.speed_distribution(P, m.fps), A.speed_distribution(fresh, m.fps))
    # The array keeps its storage alive after the motion is gone.
    del m
    np.testing.assert_array_equal(A.speed_distribution(P, 120.0), A.speed_distribution(fresh, 120.0))
