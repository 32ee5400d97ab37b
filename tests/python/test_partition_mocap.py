"""The in-between solver on every key interval of every shared capture (issues 4 and 15).

Scaffolding (documented, shared with benchmarks/bench_partition.py through ``clip_2d``):
clips are read with monaca.read_bvh and resampled to 120 fps; key poses come from
monaca.analysis.select_keyposes (defaults; it drops the synthetic T-pose frame 0 of the CMU
files 05_02, 05_13 and 06_14); the 2D trajectories are the main joints (the role map's 14
joints) projected through one camera for the whole clip, monaca.view's Eq. (1) view over
the usable frames fitted by fit_camera (when monaca.view is not installed: an orthographic
projection onto the vertical plane containing the dominant horizontal axis), in units of H.

For every count n from 1 to the interval's maximum, min(N − 1, slots − 1) with slots = the
interval's length at 24 fps (every output frame a drawing, the densest koma), the tsume
result meets C1, C2 and the not-extreme bound on its exact D — the guarantee, at every count
— or has fewer in-betweens than asked and says so (``relaxation``). Measured (Catmull-Rom,
the conversion's curve, 1753 cases): 39 relaxed, all where the requested count leaves fewer
than 7 frames (1/17 s) per segment, each to the largest count kept below it (dataset-2_walk
[0, 381] from n ≥ 56 to 55, dataset-1_slash [0, 215] from n ≥ 37 to 33: a walk's steps and a
slash's wind-ups cannot be spaced unimodally that densely); natural cubic: 66, the same
intervals. Every other case keeps its count.

How far the surrogate the solver programmes on is from the exact D, at the solution
(Catmull-Rom: chords normalized on the placement itself, the calibration's model; 386
placements, n = 1, 2, 3 and half the maximum): median 5.2e-4, 99th percentile 2.9e-3,
maximum 4.5e-3 absolute (D sums to 1); 1.9% relative at most (test_surrogate_is_close).

Even spacing is within 0.02 of the best any placement reaches for n = 1 and 2, and the
automatic count respects the slots and the DTW threshold.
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


# The conversion's default curve (centripetal Catmull-Rom) at every count; the natural cubic
# (the paper's "highly exaggerating" choice) and linear at a few counts per interval.
def _counts(N: int, curve: str):
    top = max_count(N)
    if curve == "catmull_rom":
        return range(1, top + 1)
    return sorted({1, 2, max(1, top // 2), top} & set(range(1, top + 1)))


@pytest.mark.parametrize("curve", ["catmull_rom", "natural_cubic", "linear"])
def test_tsume_conditions_on_every_interval_and_count(mocap_clip: Path, curve: str):
    cases = 0
    for a, b, iv, W in intervals(mocap_clip):
        N = b - a
        if N < 2:
            continue
        kept = 0  # the largest count so far placed without relaxation
        for n in _counts(N, curve):
            r = P.partition_tsume(iv, n, P.InbetweenSettings(curve=curve), weights=W)
            where = f"{mocap_clip.name} [{a}, {b}] n={n} {curve}"
            cases += 1
            f = r.frames
            assert r.requested == n and len(f) == r.count + 2, where
            assert f[0] == 0 and f[-1] == N and np.all(np.diff(f) > 0), where
            assert abs(r.distances.sum() - 1.0) < 1e-9, where
            np.testing.assert_array_equal(r.distances, P.segment_distances(iv, f, curve, weights=W))
            sh = r.fastest_segment
            assert f[sh] < r.fastest_frame <= f[sh + 1], where
            # The guarantee, at every count: C1, C2 and the not-extreme bound on the exact D.
            assert P.spacing_conditions(r.distances, sh) == (True, True), where
            assert P.adjacent_ratio(r.distances) <= 3.0 * (1 + 1e-9), where
            assert r.c1 and r.c2 and r.ratio_ok, where
            if r.relaxation == "none":
                assert r.count == n, where
                kept = n
                continue
            # Relaxed: fewer, said so, only where the count leaves few frames per segment, and
            # to no fewer than a smaller count already kept (the relaxation searches down).
            assert r.relaxation == "fewer" and r.count < n, where
            assert N / (n + 1) < 8.0, f"{where}: relaxed to {r.count}"
            assert r.count >= kept, f"{where}: relaxed to {r.count}, {kept} was kept"
    assert cases > 0


def test_surrogate_is_close_to_the_exact_distances(mocap_clip: Path):
    """At the solution, the chord surrogate normalized on the placement itself (what the
    solver programmes on after calibrating, Catmull-Rom) is within 1e-2 of the exact D, and
    within 5% of each segment's D (measured: 4.5e-3 and 1.9% at most)."""
    for a, b, iv, W in intervals(mocap_clip):
        N = b - a
        if N < 4:
            continue
        for n in sorted({1, 2, 3, max(1, max_count(N) // 2)}):
            if n > N - 1:
                continue
            r = P.partition_tsume(iv, n, weights=W)
            chords = np.linalg.norm(np.diff(iv[r.frames], axis=0), axis=2)
            total = chords.sum(0)
            ok = (W > 0) & (total > 1e-12)
            approx = (chords[:, ok] / total[ok] * W[ok]).sum(1) / W[ok].sum()
            where = f"{mocap_clip.name} [{a}, {b}] n={n}"
            assert np.abs(approx - r.distances).max() < 1e-2, where
            assert (np.abs(approx - r.distances) / r.distances).max() < 0.05, where


def test_distances_agree_with_accurate_curve_lengths(mocap_clip: Path):
    """D from the core's error-bounded quadrature equals Algorithm 1 rebuilt from
    monaca.Curve's adaptive lengths, for one placement per interval."""
    for a, b, iv, W in intervals(mocap_clip):
        N = b - a
        if N < 4:
            continue
        n = min(3, N - 1)
        f = P.partition_tsume(iv, n, P.InbetweenSettings(curve="natural_cubic"), weights=W).frames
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
        np.testing.assert_allclose(P.segment_distances(iv, f, "natural_cubic", weights=W), D / wsum, rtol=1e-9,
                                   atol=1e-12)


def test_even_spacing_is_the_best_whole_frames_allow_for_one_and_two_inbetweens(mocap_clip: Path):
    """Against exhaustive search (every placement of n = 1, and of n = 2 on intervals of at
    most 90 frames, Catmull-Rom): even spacing's max D / min D − 1 is within 0.02 of the
    smallest any placement reaches, and within 10% wherever some placement is within 9%."""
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
                       for D in (P.segment_distances(iv, L, "catmull_rom", weights=W) for L in placements))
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
        assert r.dtw_error == P.rebuild_error(iv, r.frames, s.curve), where
        assert r.c1 and r.c2 and r.ratio_ok, where
        assert r.relaxation == "none" and r.count == r.requested, where
