"""In-between selection on every key interval of every shared capture (issue 4).

Scaffolding (documented, shared with benchmarks/bench_partition.py through ``clip_2d``):
clips are read with monaca.read_bvh and resampled to 120 fps; key poses come from
monaca.analysis.select_keyposes (defaults; it drops the synthetic T-pose frame 0 of the CMU
files 05_02, 05_13 and 06_14); the 2D trajectories are the main joints (the role map's 14
joints) projected through one camera for the whole clip, monaca.view's Eq. (1) view over
the usable frames fitted by fit_camera (when monaca.view is not installed: an orthographic
projection onto the vertical plane containing the dominant horizontal axis), in units of H.

For n from 1 to the interval's maximum, min(N − 1, slots − 1) with slots = the interval's
length at 24 fps (every output frame a drawing, the densest koma), the tsume result:

* chooses strictly increasing frames inside the interval, D sums to 1 and equals
  segment_distances of the chosen frames;
* meets C1 and C2 — the guarantee, not a rate: the only exception allowed is
  ``no_freedom`` (n = N − 1, every frame chosen). Measured: none of the 1753 cases ends
  ``not_found``, for either curve (natural cubic: 14 before the final pass's phase 2d, 1
  before phase 2e — 002_08.bvh [1224, 1498] at n = 53, 5.07 frames per segment; centripetal
  Catmull-Rom, the conversion's default curve: 8 before 2d, 3 before 2e — 05_02.bvh
  [95, 219] at n = 22, 23 and the same 002_08 case; see partition.hpp, Infeasibility).

How far the final pass moved points (issue 4; ``final_shift`` = Σ_i |L_i − L_i(greedy)| in
frames, over the 1753 natural-cubic cases): 529 cases (30%) needed no move; median 9
frames, 75th percentile 49, 90th 122, 99th 473, maximum 1549; per in-between a median of
0.86 frames, 95th percentile 11, maximum 46. By bins: 0: 529, 1: 57, 2: 55, 3–4: 76, 5–9:
170, 10–19: 185, 20–49: 243, 50–99: 207, 100–999: 228, ≥ 1000: 3. The large moves are the
577 cases whose placement came from a constructive phase (``fallback``: placed anew, not
nudged): median 78 frames, maximum 1549 (dataset-2_walk_normal_001.bvh [0, 381], n = 48),
per in-between median 4.4, maximum 46 (002_08.bvh [1224, 1498], n = 11). The 1176 cases
that the descent alone repaired moved a median of 2 frames (90th percentile 20, maximum 85;
per in-between median 0.2, maximum 5.7). 002_08.bvh n = 53, which only phase 2e meets,
moved 47 frames in all. (Measured after the re-placement of Eq. (2) stopped trying frames
that score below a point's own, which left more to the final pass: before it, 569 cases
needed no move and 540 a constructive phase.)

Even spacing is within 10% where whole frames allow it (``even_resolution``), and the
automatic count respects the slots and the DTW threshold.

Each clip's intervals and each interval's whole tsume sequence (n = 1 … max, one C++ call)
are computed once per session and shared by the tests below.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest

import monaca
from monaca import analysis as A
from monaca import partition as P

pytestmark = pytest.mark.mocap

FPS = 120.0
FPS_OUT = 24


def _project(P3: np.ndarray, roles, H: float, first: int) -> np.ndarray:
    try:
        from monaca import view as V
    except ImportError:  # scaffolding when the view stage is not installed
        horizontal = P3[first:, :, [0, 2]].reshape(-1, 2)
        _, vecs = np.linalg.eigh(np.cov((horizontal - horizontal.mean(0)).T))
        axis = vecs[:, -1]
        x = P3[:, :, 0] * axis[0] + P3[:, :, 2] * axis[1]
        return np.stack([x, P3[:, :, 1]], -1) / H
    speed = A.speed_distribution(P3, FPS)
    analysis = V.analyse_views(P3, roles)
    view = V.optimal_view(analysis, speed, first, len(P3) - 1)
    camera = V.fit_camera(P3, roles, view, H, first=first, last=len(P3) - 1)
    return np.asarray(V.project(P3, camera, H))


@lru_cache(maxsize=None)
def clip_2d(path: str):
    """(2D main-joint positions (F, 14, 2) in H, key poses, first usable frame)."""
    m = monaca.read_bvh(path)
    if abs(m.fps - FPS) > 1e-6:
        m = m.resample(FPS)
    P3 = np.asarray(m.world_positions(), dtype=float)
    kp = A.select_keyposes(m)
    first = int(kp.first_usable_frame)
    roles = monaca.detect_roles(m)
    main = sorted(set(int(v) for v in roles.as_dict().values()))
    H = monaca.character_height(P3[first:])
    X = _project(P3, roles, H, first)[:, main]
    return np.ascontiguousarray(X), [int(k) for k in kp.keyposes], first


def max_count(N: int) -> int:
    """The interval's maximum in-between count: its slots at 24 fps minus the key's."""
    return min(N - 1, max(1, N * FPS_OUT // int(FPS) - 1))


@lru_cache(maxsize=None)
def _intervals(path: str):
    X, keys, first = clip_2d(path)
    ent, mean = P.joint_weighting(X[first:], [k - first for k in keys])
    out = []
    for a, b in zip(keys[:-1], keys[1:]):
        iv = X[a : b + 1]
        out.append((a, b, iv, P.joint_weights(iv, ent, mean)))
    return tuple(out)


def intervals(path: Path):
    """(a, b, 2D positions of frames a..b, joint weights) of every key interval of the clip."""
    return _intervals(str(path))


@lru_cache(maxsize=None)
def sequence(path: str, a: int, b: int, curve: str = "natural_cubic"):
    """The tsume results for n = 1 … max_count(N) of interval [a, b] of the clip (default
    settings but the curve): element n − 1 is partition_tsume(iv, n) (PARTITION(n) builds on
    n − 1)."""
    for a_, b_, iv, W in _intervals(path):
        if (a_, b_) == (a, b):
            return tuple(P.partition_tsume_sequence(iv, max_count(b - a), P.InbetweenSettings(curve=curve),
                                                    weights=W))
    raise KeyError((a, b))


# The core's InbetweenSettings default (natural cubic) and the conversion's default curve
# (centripetal Catmull-Rom, settings "inbetweens.curve"): the guarantee is asserted for both.
@pytest.mark.parametrize("curve", ["natural_cubic", "catmull_rom"])
def test_tsume_conditions_on_every_interval_and_count(mocap_clip: Path, curve: str):
    cases = 0
    for a, b, iv, W in intervals(mocap_clip):
        N = b - a
        if N < 2:
            continue
        results = sequence(str(mocap_clip), a, b, curve)
        for n, r in enumerate(results, start=1):
            where = f"{mocap_clip.name} [{a}, {b}] n={n} {curve}"
            cases += 1
            f = r.frames
            assert r.count == n and len(f) == n + 2, where
            assert f[0] == 0 and f[-1] == N and np.all(np.diff(f) > 0), where
            assert abs(r.distances.sum() - 1.0) < 1e-9, where
            np.testing.assert_allclose(r.distances, P.segment_distances(iv, f, curve, weights=W), atol=1e-12)
            sh = r.fastest_segment
            assert f[sh] < r.fastest_frame <= f[sh + 1], where
            assert (r.c1, r.c2) == P.spacing_conditions(r.distances, sh), where
            if r.c1 and r.c2:
                assert r.infeasible == "none", where
                continue
            # The guarantee: C1/C2 may fail only when every frame is chosen (nothing can move).
            assert r.infeasible == "no_freedom" and n == N - 1, (
                f"{where}: C1/C2 not met ({r.infeasible}) at {N / (n + 1):.1f} frames per segment")
    assert cases > 0


def test_distances_agree_with_accurate_curve_lengths(mocap_clip: Path):
    """D from the core's error-bounded quadrature equals Algorithm 1 rebuilt from
    monaca.Curve's adaptive lengths, for one placement per interval."""
    for a, b, iv, W in intervals(mocap_clip):
        N = b - a
        if N < 4:
            continue
        n = min(3, N - 1)
        seq = sequence(str(mocap_clip), a, b)
        f = seq[n - 1].frames if len(seq) >= n else P.partition_tsume(iv, n, weights=W).frames
        D = np.zeros(len(f) - 1)
        wsum = 0.0
        for j in range(iv.shape[1]):
            if W[j] <= 0:
                continue
            lengths = monaca.Curve(f.astype(float), iv[f, j], "natural_cubic").segment_lengths()
            if lengths.sum() <= 1e-12:
                continue
            D += W[j] * lengths / lengths.sum()
            wsum += W[j]
        np.testing.assert_allclose(P.segment_distances(iv, f, weights=W), D / wsum, rtol=1e-9, atol=1e-12)


def test_even_spacing_within_tolerance_where_frames_allow(mocap_clip: Path):
    for a, b, iv, W in intervals(mocap_clip):
        N = b - a
        if N < 3:
            continue
        top = max_count(N)
        for n in sorted({1, 2, max(1, top // 2), top}):
            if n > N - 1:
                continue
            r = P.partition_even(iv, n, P.InbetweenSettings(spacing="even"), weights=W)
            where = f"{mocap_clip.name} [{a}, {b}] n={n}"
            assert np.all(np.diff(r.frames) > 0) and r.frames[-1] == N, where
            rho = r.even_resolution
            # ρ >= 1: one frame carries more than a mean segment, whole frames guarantee nothing.
            bound = np.inf if rho >= 1 else max(0.1, (1 + rho) / (1 - rho) - 1)
            assert r.even_spread <= bound + 1e-9, f"{where}: spread {r.even_spread:.3f}, resolution {rho:.3f}"
            assert r.even_ok == (r.even_spread <= 0.1), where


def test_even_spacing_is_the_best_whole_frames_allow_for_one_and_two_inbetweens(mocap_clip: Path):
    """Against exhaustive search (every placement of n = 1, and of n = 2 on intervals of at
    most 90 frames): even spacing's max D / min D − 1 is within 0.02 of the smallest any
    placement reaches (the search ranks placements by the estimate of D, within about 1e-2
    of D on a natural cubic, see partition.cpp), and it is within 10% wherever some
    placement is within 9%. Measured: 154 of the 156 cases are the optimum; the other two are
    2.6% against 1.6% and 2.0%."""
    for a, b, iv, W in intervals(mocap_clip):
        N = b - a
        for n in (1, 2):
            if N < n + 2 or (n == 2 and N > 90):
                continue
            r = P.partition_even(iv, n, P.InbetweenSettings(spacing="even"), weights=W)
            if n == 1:
                placements = [[0, k, N] for k in range(1, N)]
            else:
                placements = [[0, k, l, N] for k in range(1, N - 1) for l in range(k + 1, N)]
            best = min(float(D.max() / D.min() - 1.0)
                       for D in (P.segment_distances(iv, L, "natural_cubic", weights=W) for L in placements))
            where = f"{mocap_clip.name} [{a}, {b}] n={n}: spread {r.even_spread:.4f}, best {best:.4f}"
            assert r.even_spread <= best + 0.02, where
            if best <= 0.09:
                assert r.even_ok, where


def test_automatic_count_respects_slots_and_threshold(mocap_clip: Path):
    s = P.InbetweenSettings()
    for a, b, iv, W in intervals(mocap_clip):
        N = b - a
        slots = max_count(N) if N >= 2 else 0
        r = P.choose_inbetweens(iv, slots, s, weights=W)
        where = f"{mocap_clip.name} [{a}, {b}]"
        assert 0 <= r.count <= slots, where
        if r.still:
            assert r.count == 0, where
            continue
        assert r.cap_hit == (r.dtw_error > s.dtw_threshold), where
        # The error the count was chosen by is rebuild_error's (the core's DTW is pruned).
        assert r.dtw_error == P.rebuild_error(iv, r.frames), where
        if r.count >= 1:
            # The automatic count's frames are those of the tsume sequence at that count.
            np.testing.assert_array_equal(r.frames, sequence(str(mocap_clip), a, b)[r.count - 1].frames)
        if r.count >= 2:
            # The count before was not good enough (the count is the first that is).
            prev = sequence(str(mocap_clip), a, b)[r.count - 2]
            assert P.rebuild_error(iv, prev.frames) > s.dtw_threshold, where
