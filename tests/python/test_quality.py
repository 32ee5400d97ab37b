"""The quality measures of monaca.quality on constructed cases whose answer is known, on
conversions of the built-in synthetic clip, and (marker mocap) on the shared jump capture
05_13, whose fast intervals the spacing rate leaves out."""

from __future__ import annotations

import math

import numpy as np
import pytest

import monaca
from monaca import partition as P
from monaca import quality as Q


def brute_dtw(a: np.ndarray, b: np.ndarray) -> float:
    """Textbook DTW: sqrt of the least sum of squared frame distances."""
    a = a.reshape(len(a), -1)
    b = b.reshape(len(b), -1)
    C = np.full((len(a) + 1, len(b) + 1), np.inf)
    C[0, 0] = 0.0
    for i in range(1, len(a) + 1):
        for j in range(1, len(b) + 1):
            C[i, j] = ((a[i - 1] - b[j - 1]) ** 2).sum() + min(C[i - 1, j], C[i, j - 1], C[i - 1, j - 1])
    return math.sqrt(C[-1, -1])


def line_interval(xs) -> np.ndarray:
    """One joint moving along x through the given positions, plus a still joint: (N+1, 2, 2)."""
    xs = np.asarray(xs, dtype=float)
    iv = np.zeros((len(xs), 2, 2))
    iv[:, 0, 0] = xs
    iv[:, 1] = (0.3, 0.7)
    return iv


@pytest.fixture(scope="module")
def clip():
    return monaca.synthetic_clip()


@pytest.fixture(scope="module")
def conversions(clip):
    """The synthetic clip converted by every method without fast motion (so every method
    gets the same counts and no obake)."""
    return {m: monaca.convert(clip, method=m, fast=False) for m in ("monaca", "ds", "morishima", "roberts")}


# --- constructed cases ----------------------------------------------------------------------


def test_stepped_error_is_the_dtw_of_the_drawn_poses():
    rng = np.random.default_rng(3)
    iv = np.cumsum(rng.normal(size=(30, 3, 2)), axis=0) * 0.01
    frames = [0, 4, 11, 20, 29]
    expect = brute_dtw(iv, iv[frames]) / math.sqrt(30 * 3)
    assert Q.stepped_error(iv, frames) == pytest.approx(expect, rel=1e-12)
    # The keys are always part of the drawn poses.
    assert Q.stepped_error(iv, [4, 11, 20]) == pytest.approx(expect, rel=1e-12)


def test_errors_are_zero_when_every_frame_is_drawn():
    rng = np.random.default_rng(5)
    iv = rng.normal(size=(12, 4, 2))
    every = list(range(12))
    assert Q.stepped_error(iv, every) == 0.0
    for curve in ("natural_cubic", "catmull_rom", "linear"):
        assert Q.rebuilt_error(iv, every, curve) == pytest.approx(0.0, abs=1e-12)


def test_rebuilt_error_is_zero_for_motion_linear_between_keys():
    iv = line_interval(np.linspace(0.0, 1.0, 21))
    assert Q.rebuilt_error(iv, [0, 20], "linear") == pytest.approx(0.0, abs=1e-12)
    # ... while holding the two key poses is not.
    assert Q.stepped_error(iv, [0, 20]) > 0.1


def test_total_error_is_the_rms_over_all_frames():
    # Two intervals: 10 frames at error 1, 30 frames at error 0 -> sqrt(10 / 40).
    assert Q.total_error([1.0, 0.0], [10, 30]) == pytest.approx(0.5)
    assert Q.total_error([0.2, 0.2], [7, 100]) == pytest.approx(0.2)
    assert Q.total_error([], []) == 0.0


def test_roberts_error_is_zero_for_linear_motion_and_the_chord_distance_otherwise():
    F = 16
    world = np.zeros((F, 2, 3))
    world[:, 0, 0] = 2.0 * np.arange(F)  # linear in time: every point on the chord
    world[:, 1, 2] = -0.5 * np.arange(F)
    assert monaca.baselines.roberts_selection_error(world, [0, 7, F - 1]) == pytest.approx(0.0, abs=1e-9)
    # One joint bumped by h at frame 5 only: its point leaves the chord 0 -> 10 by h.
    bumped = world.copy()
    bumped[5, 1, 1] = 0.25
    assert monaca.baselines.roberts_selection_error(bumped, [0, 10, F - 1]) == pytest.approx(0.25, rel=1e-9)
    # (the bump is orthogonal to the chord's direction (1, 2, 0, 0, 0, 0, -0.5)); drawing every
    # frame leaves no point off a chord.
    assert monaca.baselines.roberts_selection_error(bumped, list(range(F))) == 0.0


def test_spacing_conditions_of_a_constructed_interval():
    # One joint along x with step lengths 1 1 2 4 8 4 2 1 1 (the fastest step is 4 -> 5,
    # k_h = 5); with the linear curve D is each segment's share of the path.
    steps = [1, 1, 2, 4, 8, 4, 2, 1, 1]
    iv = line_interval(np.concatenate([[0.0], np.cumsum(steps)]))
    N = len(steps)
    assert np.allclose(P.segment_distances(iv, [0, 3, 6, N], "linear"), np.array([4, 16, 4]) / 24)
    cases = [
        # (frames, k_h, lengths per segment, C1, C2)
        ([0, 3, 6, N], 5, "4 16 4", True, True),  # largest at k_h, shrinking toward both keys
        ([0, 4, 5, N], 5, "8 8 8", True, True),  # ties break neither condition
        ([0, 5, 6, N], 5, "16 4 4", True, True),  # k_h's segment is the first
        ([0, 3, 4, 6, N], 5, "4 4 12 4", True, True),
        ([0, 2, 4, 6, N], 3, "2 6 12 4", False, False),  # k_h in the 6; D rises past it
        ([0, 3, 5, 6, N], 6, "4 12 4 4", False, False),  # k_h in a short segment
    ]
    for frames, kh, _lengths, c1, c2 in cases:
        assert Q.interval_spacing(iv, frames, kh, "linear") == (c1, c2), frames


def test_spacing_c1_without_c2():
    # Steps 4 1 1 1 8 1 1 1 1 1, segments [0,1] [1,4] [4,5] [5,10] of lengths 4 3 8 5 and
    # k_h = 5: k_h's segment is the largest (C1), but toward key 0 D rises again (3, then 4).
    steps = [4, 1, 1, 1, 8, 1, 1, 1, 1, 1]
    iv = line_interval(np.concatenate([[0.0], np.cumsum(steps)]))
    assert Q.interval_spacing(iv, [0, 1, 4, 5, 10], 5, "linear") == (True, False)


def test_fast_frames_rule():
    speed = np.array([100.0, 1.0, 2.0, 8.0, 10.0, 7.4, 3.0])  # frame 0: an excluded T-pose spike
    H = 2.0
    fast = Q.fast_frames(speed, H, 0.75, 1.5, first=1)
    assert fast.tolist() == [False, False, False, True, True, False, False]
    # The absolute floor: 1.5 H/s = 3 units/s; at threshold 0.1 frames 2.. pass the relative
    # rule but frames 1 and 2 stay below the floor.
    fast = Q.fast_frames(speed, H, 0.1, 1.5, first=1)
    assert fast.tolist() == [False, False, False, True, True, True, True]
    assert not Q.fast_frames(np.zeros(5), 1.0, 0.5, 0.0).any()


# --- conversions ----------------------------------------------------------------------------


def test_every_frame_drawn_gives_zero_reconstruction_error(clip):
    # At a 24 fps working rate, 1-koma timing and as many in-betweens as fit, every source
    # frame is a drawing (even downsampling keeps the count; MoNACA's tsume would place fewer
    # where every frame breaks its spacing conditions; an extreme key's longer hold,
    # timing.extreme_hold, would take the frame after it).
    r = monaca.convert(clip, analysis__fps=24, koma=1, inbetweens=100000, fast=False, method="ds",
                       timing__extreme_hold=1)
    sch = r.schedule
    assert sorted(d.source_frame for d in sch.drawings) == list(range(sch.source.num_frames))
    q = Q.quality(r)
    assert q.dtw_step == 0.0
    assert q.dtw_curve == pytest.approx(0.0, abs=1e-12)
    assert all(e == 0.0 for e in q.dtw_step_per_interval)
    assert q.roberts_error == pytest.approx(0.0, abs=1e-12)
    assert q.drawings == sch.source.num_frames
    # Drawing every frame once spends exactly the fast spans' share of time there.
    assert q.fast_share == pytest.approx(q.fast_time_share)


def test_monaca_spacing_rate_is_one_when_every_interval_meets_c1_c2(conversions):
    r = conversions["monaca"]
    flags = [(d.c1, d.c2) for d in r.analysis.inbetweens]
    assert all(c1 and c2 for c1, c2 in flags), "the synthetic clip's intervals should all meet C1/C2"
    q = Q.quality(r)
    assert q.c1_rate == 1.0 and q.c2_rate == 1.0 and q.spacing_rate == 1.0
    # Per interval the measure agrees with the pipeline's own flags (same D, same k_h).
    for i, iv in enumerate(r.schedule.intervals):
        if iv.inbetweens:
            assert (q.c1[i], q.c2[i]) == flags[i]
        else:
            assert q.c1[i] is None and q.c2[i] is None
    assert q.spaced_intervals == sum(1 for iv in r.schedule.intervals if iv.inbetweens)


def test_spacing_rate_counts_intervals(conversions):
    q = Q.quality(conversions["ds"])
    flags = [(a and b) for a, b in zip(q.c1, q.c2) if a is not None]
    assert q.spacing_rate == pytest.approx(sum(flags) / len(flags))
    assert q.c1_rate >= q.spacing_rate and q.c2_rate >= q.spacing_rate


@pytest.mark.mocap
def test_spacing_rate_leaves_fast_intervals_out(mocap_dir):
    """On 05_13 (a jump: four fast intervals) MoNACA meets C1/C2 on every interval it spaces
    by tsume; a fast one slows into its omitted span by design and is left out, unless the
    caller asks otherwise; a baseline is rated on the same intervals when given the flags."""
    m = monaca.read_bvh(str(mocap_dir / "cmu" / "cgspeed_mb" / "05_13.bvh"))
    r = monaca.convert(m, monaca.Settings())
    fast = [iv.fast for iv in r.schedule.intervals]
    assert any(fast)
    q = Q.quality(r)
    assert q.spacing_rate == 1.0
    assert all(q.c1[i] is None for i, f in enumerate(fast) if f)
    assert q.spaced_intervals == sum(1 for iv in r.schedule.intervals if iv.inbetweens and not iv.fast)
    everything = Q.quality(r, fast_intervals=[False] * len(fast))
    assert everything.spaced_intervals == sum(1 for iv in r.schedule.intervals if iv.inbetweens)
    ds = monaca.convert(m, monaca.Settings(), method="ds")
    assert not any(iv.fast for iv in ds.schedule.intervals)  # baselines do not treat fast motion
    qd = Q.quality(ds, fast_intervals=fast)
    assert all(qd.c1[i] is None for i, f in enumerate(fast) if f)
    assert qd.spaced_intervals < Q.quality(ds).spaced_intervals
    with pytest.raises(ValueError, match="fast_intervals"):
        Q.quality(r, fast_intervals=[False])


def test_counts_and_shapes_for_every_method(conversions):
    qs = {m: Q.quality(r) for m, r in conversions.items()}
    base = conversions["monaca"].schedule
    for m, q in qs.items():
        sch = conversions[m].schedule
        K = len(sch.intervals)
        assert q.method == m
        assert q.drawings == len(sch.drawings) == q.keys + q.inbetweens + q.obake
        assert q.keys == len(sch.keyposes) and q.obake == 0
        assert len(q.dtw_step_per_interval) == len(q.dtw_curve_per_interval) == K
        assert q.dtw_step >= 0 and q.dtw_curve >= 0 and q.roberts_error >= 0
        assert min(q.dtw_step_per_interval) <= q.dtw_step <= max(q.dtw_step_per_interval)
        assert 0.0 <= q.fast_share <= 1.0 and 0.0 <= q.fast_time_share <= 1.0
        # The baselines get MoNACA's key poses and counts (spec §4).
        assert sch.keyposes == base.keyposes
        assert q.inbetweens == qs["monaca"].inbetweens
    # Roberts' selection is optimal per interval for Roberts' own chord error, and the
    # clip's error is the max over intervals, so no method beats it.
    assert qs["roberts"].roberts_error <= min(q.roberts_error for q in qs.values()) * (1 + 1e-9)


def test_quality_of_another_schedule_against_the_same_source(conversions):
    r = conversions["monaca"]
    q_own = Q.quality(conversions["ds"])
    q_other = Q.quality(r, conversions["ds"].schedule)
    assert q_other.method == "ds"
    assert q_other.dtw_step == pytest.approx(q_own.dtw_step)
    assert q_other.roberts_error == pytest.approx(q_own.roberts_error)
    assert q_other.c1 == q_own.c1 and q_other.c2 == q_own.c2


def test_fewer_drawings_give_larger_stepped_error(clip):
    lo = Q.quality(monaca.convert(clip, inbetweens=1, fast=False))
    hi = Q.quality(monaca.convert(clip, inbetweens=3, fast=False))
    assert lo.inbetweens < hi.inbetweens
    assert lo.dtw_step > hi.dtw_step


def test_rebuilt_error_is_the_automatic_counts_own_error(conversions):
    # Per interval, dtw_curve is the DTW error MoNACA's automatic count stopped on.
    r = conversions["monaca"]
    q = Q.quality(r)
    for e, d in zip(q.dtw_curve_per_interval, r.analysis.inbetweens):
        assert e == pytest.approx(d.dtw_error, rel=1e-9, abs=1e-15)
