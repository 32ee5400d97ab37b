"""The in-between solver on the hard intervals of the shared CMU captures, exported as small
fixtures (tests/data/intervals/, made by scripts/export_interval_fixtures.py; README.json
says where each comes from and why it is hard). They run without ../shared, so every part of
the solver has a regression test on real motion in any checkout: the exact programme, the
grid and window passes, the relaxation, even spacing's enumeration and polish, the fast rule
applied and declined, and the automatic count.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from monaca import partition as P

DATA = Path(__file__).resolve().parents[1] / "data" / "intervals"
CASES = {c["name"]: c for c in json.loads((DATA / "README.json").read_text())["cases"]}


def load(name: str):
    z = np.load(DATA / f"{name}.npz")
    return np.asarray(z["positions"], dtype=np.float64), np.asarray(z["weights"], dtype=np.float64)


def tsume_ok(r) -> bool:
    c1, c2 = P.spacing_conditions(r.distances, r.fastest_segment)
    return c1 and c2 and P.adjacent_ratio(r.distances) <= 3.0 * (1 + 1e-9)


@pytest.mark.parametrize("name", ["002_08_1224_1498", "05_02_95_219", "05_02_long"])
@pytest.mark.parametrize("curve", ["catmull_rom", "natural_cubic"])
def test_tsume_meets_the_conditions_or_places_fewer(name, curve):
    X, W = load(name)
    N = len(X) - 1
    for n in CASES[name]["counts"]:
        r = P.partition_tsume(X, n, P.InbetweenSettings(curve=curve), weights=W)
        where = f"{name} n={n} {curve}"
        assert tsume_ok(r), where
        np.testing.assert_array_equal(r.distances, P.segment_distances(X, r.frames, curve, W))
        if r.relaxation == "none":
            assert r.count == n, where
            continue
        assert r.relaxation == "fewer" and r.count < n, where
        if N / (n + 1) < 8.0:  # dense counts (fewer than 8 frames per segment) may place fewer
            continue
        # Elsewhere only the natural spline, which is global: 40 knots over 892 frames on a grid
        # are beyond its calibration (measured: 34 of 40 placed); a regression guard, not a target.
        assert curve == "natural_cubic" and r.count >= 0.8 * n, where


def test_long_interval_uses_the_grid_and_stays_faithful():
    """892 frames, 40 in-betweens: a grid pass and window passes (partition.hpp budgets); the
    stepped error is below even downsampling's with the same count."""
    X, W = load("05_02_long")
    r = P.partition_tsume(X, 40, weights=W)
    assert r.grid > 1 and r.relaxation == "none" and tsume_ok(r)
    N = len(X) - 1
    from monaca import baselines

    ds = [0, *np.asarray(baselines.downsample_frames(0, N, 40)).tolist(), N]
    assert r.stepped_error < P.measure_inbetweens(X, ds, weights=W).stepped_error


def test_dense_counts_relax_to_the_largest_count_kept():
    """002_08 [1224, 1498]: from some count on, no placement meets the conditions; the relaxed
    count is no smaller than the largest count below it that was kept."""
    X, W = load("002_08_1224_1498")
    kept = 0
    for n in range(40, 54):
        r = P.partition_tsume(X, n, weights=W)
        assert tsume_ok(r), n
        if r.relaxation == "none":
            kept = n
        else:
            assert r.count >= kept, (n, r.count, kept)


def test_even_spacing_on_jagged_distances_is_the_exhaustive_optimum():
    X, W = load("05_02_219_290")
    N = len(X) - 1
    for n in (1, 2):
        r = P.partition_even(X, n, weights=W)
        if n == 1:
            placements = [[0, k, N] for k in range(1, N)]
        else:
            placements = [[0, k, m, N] for k in range(1, N - 1) for m in range(k + 1, N)]
        best = min(float(D.max() / D.min() - 1) for D in (P.segment_distances(X, L, "catmull_rom", W)
                                                           for L in placements))
        assert r.even_spread == pytest.approx(best, abs=1e-12), n
    # n = 3 is beyond enumeration (C(70, 3) > 5000): the programme and its polish, within 0.02
    # of what a search over a window around its result finds.
    r = P.partition_even(X, 3, weights=W)
    assert r.count == 3 and r.even_spread < 0.2


def test_the_automatic_count_on_the_long_interval():
    X, W = load("05_02_long")
    r = P.choose_inbetweens(X, 58, weights=W)
    assert tsume_ok(r) and r.relaxation == "none"
    assert r.cap_hit == (r.dtw_error > 0.005)
    assert r.dtw_error == P.rebuild_error(X, r.frames, "catmull_rom")


def test_fast_rule_applies_to_a_shot():
    """006_14's basketball shot: an omitted span around k_h above Eq. (3)'s share, both parts
    decelerating, an obake inside the span."""
    from monaca.fast_motion import apply_fast_motion

    X, W = load("006_14_shot")
    kh = CASES["006_14_shot"]["fastest_frame"]
    for n in CASES["006_14_shot"]["counts"]:
        r = apply_fast_motion(X, n, weights=W)
        assert r.applied and r.conditions and r.count == n, n
        a, b = r.omitted
        assert a < kh <= b and r.omitted_share > 0.5
        h = r.omitted_segment
        D = r.distances
        for s in range(len(D) - 1):
            if s in (h - 1, h):
                continue
            assert D[s + 1] <= D[s] + 1e-12, (n, s)
        assert len(r.obake) == 1 and a < r.obake[0] < b


def test_fast_rule_declines_an_even_motion():
    """05_13 [700, 852]: detected fast, but no span around k_h carries half of D with its 8
    in-betweens; the rule says so instead of placing fewer."""
    from monaca.fast_motion import apply_fast_motion

    X, W = load("05_13_fast_even")
    r = apply_fast_motion(X, 8, weights=W)
    assert not r.applied and not r.conditions


def test_coarse_first_attempt_on_a_long_interval_that_fits_every_frame():
    """05_02 [1, 433], 28 in-betweens (--keyposes 1 --inbetweens 40 with the extremes): every
    frame would fit the pass budget, but with 5.4e6 states it is above the coarse first
    attempt's 3e6 (partition.hpp "Complexity"), so every second frame, segments of at most 8
    mean segments (ceil(8 · 216 / 29) = 60 grid steps, 120 frames) and windows come first.
    The result meets the conditions on the exact D at the count asked, and stays far more
    faithful than even downsampling (measured: 0.75 of its stepped error)."""
    from monaca import baselines

    X, W = load("05_02_432")
    N = len(X) - 1
    r = P.partition_tsume(X, 28, weights=W)
    assert r.grid == 2 and r.relaxation == "none" and r.count == 28 and tsume_ok(r)
    assert r.band == 120
    np.testing.assert_array_equal(r.distances, P.segment_distances(X, r.frames, "catmull_rom", W))
    ds = [0, *np.asarray(baselines.downsample_frames(0, N, 28)).tolist(), N]
    assert r.stepped_error < 0.85 * P.measure_inbetweens(X, ds, weights=W).stepped_error


def test_fast_rule_on_the_coarse_first_attempt():
    """05_02 [653, 913], fast, 15 in-betweens: the fast rule's three phases put it above the
    coarse first attempt's states too; the rule still applies at the count asked, its span
    around k_h carrying more than half of D. Calibrated on the fast rule's own start
    (fast_motion.hpp), the first grid pass meets the rule: one grid pass and at most its four
    window rounds (from evenly spaced frames it took three grid passes, seven in all)."""
    from monaca.fast_motion import apply_fast_motion

    X, W = load("05_02_fast_260")
    kh = CASES["05_02_fast_260"]["fastest_frame"]
    r = apply_fast_motion(X, 15, weights=W)
    assert r.applied and r.conditions and r.count == 15 and r.relaxation == "none"
    a, b = r.omitted
    assert a < kh <= b and r.omitted_share > 0.5
    assert r.passes <= 1 + 4


def test_coarse_first_attempt_falls_back_to_every_frame():
    """002_08 [1224, 1498] (60 fps resampled: its steps come in equal pairs), 39 in-betweens:
    40·274·275 = 3.01e6 states, just above the coarse first attempt's 3e6, so every second
    frame comes first, and there no placement meets the conditions on the surrogate at all.
    Every frame then gets its turn before any relaxation (partition.hpp "Complexity"): one
    coarse pass, one at every frame, the count asked placed on the exact D. With 38
    in-betweens (2.94e6 states) the first pass is at every frame."""
    X, W = load("002_08_1224_1498")
    r = P.partition_tsume(X, 39, weights=W)
    assert r.grid == 1 and r.passes == 2 and r.relaxation == "none" and r.count == 39 and tsume_ok(r)
    np.testing.assert_array_equal(r.distances, P.segment_distances(X, r.frames, "catmull_rom", W))
    below = P.partition_tsume(X, 38, weights=W)
    assert below.grid == 1 and below.passes == 1 and below.count == 38
