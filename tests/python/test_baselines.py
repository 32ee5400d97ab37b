"""Baselines (spec §4; issue 7): DS, Morishima et al. 2007, Roberts et al. 2018.

* Brute force over every subset of in-between frames (n <= 3, intervals of up to 25 frames,
  random motions), with objectives written here in NumPy, independent of the core: both
  dynamic programmes find the true optimum (Morishima: max sum of pose distances; Roberts:
  min of the max point-to-line error, and min of the SSE variant).
* Roberts on real captures against a straightforward NumPy port of the Python reference
  (richard-roberts/KeyframeSelection: ``ErrorTableLibrary.max_point_to_line_distance`` and
  the ``Salient`` selector): 6 keyframes on a window of <= 200 frames of every shared clip
  give the same frames (all 11 clips match exactly; only a float-level near-tie between
  different table entries would be allowed to differ, with the same optimal error).
* Real-data brute force for n <= 2 on a 60-frame window of every clip, for both programmes.
* DS spacing, and errors naming the parameter.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

import monaca
from monaca import baselines as bl
from monaca.errors import InputError, SettingsError

# ---------------------------------------------------------------------------------------
# Independent NumPy objectives.


def np_pose_distance(P: np.ndarray, a: int, b: int) -> float:
    """Σ_j |x_j(a) - x_j(b)|: Morishima's pose distance as documented."""
    return float(np.linalg.norm(P[a] - P[b], axis=-1).sum())


def np_morishima_objective(P: np.ndarray, frames) -> float:
    return sum(np_pose_distance(P, a, b) for a, b in zip(frames[:-1], frames[1:]))


def roberts_points(P: np.ndarray, offset: int = 0) -> np.ndarray:
    """Their point per frame: the frame number, then the stacked xyz of every joint."""
    F = P.shape[0]
    t = (offset + np.arange(F, dtype=np.float64))[:, None]
    return np.hstack([t, P.reshape(F, -1)])


def ref_max_point_to_line_distance(points: np.ndarray):
    """Port of KeyframeSelection src/analysis/error_table_library.py
    (ErrorTableLibrary.max_point_to_line_distance), the per-point loop written with NumPy
    over the points: start = points[0], end = points[-1], es = end - start; for each point,
    ratio = (p - start)·es / es·es and distance = |(p - start) - ratio·es| (999999999 for a
    zero chord); the largest distance starting from 0.0 with a strict '>'."""
    start, end = points[0], points[-1]
    es = end - start
    den = float(np.dot(es, es))
    if den == 0.0:
        return 999999999.0, -1
    ps = points - start
    ratio = ps @ es / den
    dist = np.linalg.norm(ps - ratio[:, None] * es, axis=1)
    idx = int(np.argmax(dist))
    if dist[idx] > 0.0:
        return float(dist[idx]), idx
    return 0.0, -1


def ref_sse(points: np.ndarray) -> float:
    """The SSE variant's segment error: Σ of squared point-to-line distances."""
    start, end = points[0], points[-1]
    es = end - start
    ps = points - start
    ratio = ps @ es / float(np.dot(es, es))
    return float((np.linalg.norm(ps - ratio[:, None] * es, axis=1) ** 2).sum())


def ref_error_table(X: np.ndarray, error: str = "max") -> np.ndarray:
    """The reference's ErrorTable over every pair (s, e), s < e, of the points X."""
    L = X.shape[0]
    T = np.zeros((L, L))
    for s in range(L):
        for e in range(s + 1, L):
            seg = X[s:e + 1]
            T[s, e] = ref_max_point_to_line_distance(seg)[0] if error == "max" else ref_sse(seg)
    return T


def ref_salient(T: np.ndarray, n_keyframes: int):
    """Port of KeyframeSelection src/selection/salient.py (Salient.compute), run from 2 keys
    up to n_keyframes: for every end, the best k ascending with `if min_error > combined`
    (strict, so the smallest k wins ties), combined = max(error(start..k), error(k, end))."""
    L = T.shape[0]
    start, end = 0, L - 1
    optimal = {e: ([start, e], T[start, e]) for e in range(start + 1, end + 1)}
    for n_kf in range(3, n_keyframes + 1):
        nxt = {}
        for curr_end in range(start + n_kf - 1, end + 1):
            min_error, best = math.inf, None
            for k in range(start + n_kf - 2, curr_end):
                sel_k, err_k = optimal[k]
                combined = max(err_k, T[k, curr_end])
                if min_error > combined:
                    min_error = combined
                    best = sel_k + [curr_end]
            nxt[curr_end] = (best, min_error)
        optimal = nxt
    return optimal[end]


def ref_selection_error(T: np.ndarray, frames, error: str = "max") -> float:
    vals = [T[a, b] for a, b in zip(frames[:-1], frames[1:])]
    return max(vals) if error == "max" else sum(vals)


# ---------------------------------------------------------------------------------------
# Helpers.


def random_motion(rng, frames: int, joints: int, dim: int, offset: float = 0.0) -> np.ndarray:
    """Random walks (steps in [-1, 1]): ties between selections have probability zero."""
    start = offset + rng.uniform(-5, 5, size=(1, joints, dim))
    return start + np.cumsum(rng.uniform(-1, 1, size=(frames, joints, dim)), axis=0)


def brute(first: int, last: int, n: int, objective, maximize: bool):
    """(best value, runner-up value, best frames) over every selection of n in-betweens."""
    scored = []
    for inner in itertools.combinations(range(first + 1, last), n):
        frames = [first, *inner, last]
        scored.append((objective(frames), frames))
    scored.sort(key=lambda t: -t[0] if maximize else t[0])
    runner = scored[1][0] if len(scored) > 1 else (-math.inf if maximize else math.inf)
    return scored[0][0], runner, scored[0][1]


def window(P: np.ndarray, length: int):
    """A window of at most `length` frames from the middle of the clip, and its start."""
    F = P.shape[0]
    s = max(0, (F - length) // 2)
    return P[s:s + length], s


# ---------------------------------------------------------------------------------------
# DS.


def test_downsample_frames_even_spread():
    assert bl.downsample_frames(0, 10, 4).tolist() == [2, 4, 6, 8]
    assert bl.downsample_frames(10, 20, 3).tolist() == [13, 15, 18]  # 12.5, 15, 17.5
    for first in (0, 3, 500):
        for N in range(1, 50):
            for n in range(N):
                f = bl.downsample_frames(first, first + N, n).astype(int)
                assert len(f) == n
                allf = np.concatenate([[first], f, [first + N]])
                gaps = np.diff(allf)
                assert gaps.min() >= N // (n + 1) and gaps.max() <= -(-N // (n + 1))
                # Nearest to first + i N / (n + 1), in integers (exact at the halves).
                dev = 2 * (n + 1) * (f - first) - 2 * np.arange(1, n + 1) * N
                assert np.all(np.abs(dev) <= n + 1)
    with pytest.raises(SettingsError) as e:
        bl.downsample_frames(0, 10, 10)
    assert e.value.parameter == "count"


# ---------------------------------------------------------------------------------------
# Brute force on random data (n <= 3, L <= 25).


@pytest.mark.parametrize("dim", [2, 3])
def test_morishima_matches_brute_force(dim):
    rng = np.random.default_rng(11 + dim)
    unique = checked = 0
    for trial in range(40):
        L = 3 + trial % 23
        pad = trial % 3
        P = random_motion(rng, L + 2 * pad, 3, dim, offset=100.0 * (trial % 3))
        first, last = pad, pad + L - 1
        for n in range(0, min(3, L - 2) + 1):
            got = bl.morishima_inbetweens(P, first, last, n)
            best, runner, frames = brute(first, last, n, lambda s: np_morishima_objective(P, s), True)
            assert got.frames[0] == first and got.frames[-1] == last
            assert len(got.inbetweens) == n
            assert np_morishima_objective(P, got.frames.tolist()) == pytest.approx(best, rel=1e-12)
            assert got.objective == pytest.approx(best, rel=1e-12)
            if best - runner > 1e-9 * best:
                assert got.frames.tolist() == frames
                unique += 1
            checked += 1
    assert unique > checked // 2


@pytest.mark.parametrize("error", ["max", "sse"])
def test_roberts_matches_brute_force(error):
    rng = np.random.default_rng(5 if error == "max" else 6)
    unique = checked = 0
    for trial in range(40):
        L = 3 + trial % 23
        pad = trial % 3
        P = random_motion(rng, L + 2 * pad, 4, 3, offset=50.0 * (trial % 3))
        X = roberts_points(P)
        first, last = pad, pad + L - 1
        seg = ref_max_point_to_line_distance if error == "max" else None

        def objective(frames):
            vals = [seg(X[a:b + 1])[0] if seg else ref_sse(X[a:b + 1])
                    for a, b in zip(frames[:-1], frames[1:])]
            return max(vals) if error == "max" else sum(vals)

        for n in range(0, min(3, L - 2) + 1):
            got = bl.roberts_inbetweens(P, first, last, n, error=error)
            best, runner, frames = brute(first, last, n, objective, False)
            assert got.frames[0] == first and got.frames[-1] == last
            assert objective(got.frames.tolist()) == pytest.approx(best, rel=1e-9, abs=1e-12)
            assert got.objective == pytest.approx(best, rel=1e-9, abs=1e-12)
            if runner - best > 1e-7 * (1 + best):
                assert got.frames.tolist() == frames
                unique += 1
            checked += 1
    assert unique > checked // 4


def test_roberts_segment_error_is_the_reference_error():
    rng = np.random.default_rng(2)
    P = random_motion(rng, 40, 6, 3, offset=300.0)
    X = roberts_points(P)
    for i, j in [(0, 39), (3, 17), (10, 12), (5, 6)]:
        want = ref_max_point_to_line_distance(X[i:j + 1])[0]
        assert bl.roberts_segment_error(P, i, j) == pytest.approx(want, rel=1e-12, abs=1e-12)
        assert bl.roberts_segment_error(P, i, j, error="sse") == pytest.approx(
            ref_sse(X[i:j + 1]) if j > i + 1 else 0.0, rel=1e-12, abs=1e-12)
    # time_scale multiplies the frame coordinate.
    Xs = X.copy()
    Xs[:, 0] *= 0.1
    assert bl.roberts_segment_error(P, 2, 30, time_scale=0.1) == pytest.approx(
        ref_max_point_to_line_distance(Xs[2:31])[0], rel=1e-12)


# ---------------------------------------------------------------------------------------
# Real captures.


def test_roberts_matches_the_python_reference_on_real_data(mocap_clip):
    """6 keyframes on a window of <= 200 frames: the same frames as the NumPy port of the
    reference, tie rule included, and the same optimal error."""
    m = monaca.read_bvh(mocap_clip)
    P, s = window(m.world_positions(), 200)
    k = min(6, P.shape[0])
    T = ref_error_table(roberts_points(P, offset=s))  # absolute frame numbers, as theirs
    ref_frames, ref_error = ref_salient(T, k)
    got = bl.roberts_keyframes(P, k)
    assert got.frames[0] == 0 and got.frames[-1] == P.shape[0] - 1 and len(got.frames) == k
    assert got.objective == pytest.approx(ref_error, rel=1e-9)
    if got.frames.tolist() != ref_frames:
        # Allowed only for a float-level near-tie between DIFFERENT table entries (the core's
        # table is computed another way, so its last bits differ). An exact tie (a minimax
        # plateau: the same entry dominates several choices) is decided by the tie rule —
        # smallest k — which must then agree with theirs; this check fails if it did not
        # (with '<=' instead of '<', 6 of the 11 shared clips pick other frames).
        mine = ref_selection_error(T, got.frames.tolist())
        assert 0.0 < mine - ref_error <= 1e-9 * ref_error, (got.frames.tolist(), ref_frames)
    # The per-interval call on the clip (absolute frames) picks the same frames, and so does
    # the released code's way of building the table (every pair, point by point).
    full = m.world_positions()
    inter = bl.roberts_inbetweens(full, s, s + P.shape[0] - 1, k - 2)
    assert (inter.frames - s).tolist() == got.frames.tolist()
    direct = bl.roberts_inbetweens(full, s, s + P.shape[0] - 1, k - 2, table="direct")
    assert direct.objective == pytest.approx(inter.objective, rel=1e-12)
    if direct.frames.tolist() != inter.frames.tolist():
        # As above: only a float-level near-tie between different table entries.
        assert abs(ref_selection_error(T, (direct.frames - s).tolist()) - ref_error) <= 1e-9 * ref_error


def test_roberts_error_table_matches_the_reference_on_real_data(mocap_clip):
    m = monaca.read_bvh(mocap_clip)
    P, s = window(m.world_positions(), 80)
    L = P.shape[0]
    for error in ("max", "sse"):
        want = ref_error_table(roberts_points(P, offset=s), error)
        got = bl.roberts_error_table(m.world_positions(), s, s + L - 1, error=error)
        assert got.shape == (L, L)
        scale = 1.0 + want
        assert np.max(np.abs(got - want) / scale) < 1e-9
        # The released code's way: every entry point by point, the reference's own numbers.
        direct = bl.roberts_error_table(m.world_positions(), s, s + L - 1, error=error, table="direct")
        assert np.max(np.abs(direct - want) / scale) < 1e-12
        assert direct[3, 17] == bl.roberts_segment_error(m.world_positions(), s + 3, s + 17, error=error)


def test_dynamic_programmes_match_brute_force_on_real_data(mocap_clip):
    m = monaca.read_bvh(mocap_clip)
    full = m.world_positions()
    P, s = window(full, 60)
    L = P.shape[0]
    D = np.array([[np_pose_distance(P, a, b) for b in range(L)] for a in range(L)])
    X = roberts_points(P, offset=s)
    T = {e: ref_error_table(X, e) for e in ("max", "sse")}
    for n in range(0, min(2, L - 2) + 1):
        best, _, _ = brute(0, L - 1, n, lambda f: sum(D[a, b] for a, b in zip(f[:-1], f[1:])), True)
        got = bl.morishima_inbetweens(full, s, s + L - 1, n)
        assert got.objective == pytest.approx(best, rel=1e-12)
        for error in ("max", "sse"):
            best, _, _ = brute(0, L - 1, n, lambda f: ref_selection_error(T[error], f, error), False)
            got = bl.roberts_inbetweens(full, s, s + L - 1, n, error=error)
            assert ref_selection_error(T[error], (got.frames - s).tolist(), error) == pytest.approx(
                best, rel=1e-9, abs=1e-12)


# ---------------------------------------------------------------------------------------
# Interface.


def test_selection_and_2d_input():
    rng = np.random.default_rng(0)
    P2 = random_motion(rng, 30, 5, 2)
    sel = bl.morishima_inbetweens(P2, 4, 25, 3)
    assert isinstance(sel, bl.Selection)
    assert sel.inbetweens.tolist() == sel.frames[1:-1].tolist()
    assert sel.objective == pytest.approx(bl.morishima_objective(P2, sel.frames))
    assert bl.morishima_pose_distance(P2, 3, 7) == pytest.approx(np_pose_distance(P2, 3, 7))
    r = bl.roberts_keyframes(P2, 5, error="sse")
    assert r.objective == pytest.approx(bl.roberts_selection_error(P2, r.frames, error="sse"))


def test_errors_name_the_parameter():
    P = np.zeros((30, 2, 3))
    cases = [
        (lambda: bl.morishima_inbetweens(P, 0, 10, 10), "count"),
        (lambda: bl.roberts_inbetweens(P, 0, 10, -1), "count"),
        (lambda: bl.roberts_inbetweens(P, 10, 10, 0), "last"),
        (lambda: bl.roberts_inbetweens(P, 0, 30, 0), "last"),
        (lambda: bl.roberts_keyframes(P, 1), "num_keyframes"),
        (lambda: bl.roberts_keyframes(P, 3, error="mean"), "error"),
        (lambda: bl.roberts_keyframes(P, 3, time_scale=0.0), "roberts.time_scale"),
        (lambda: bl.roberts_inbetweens(P, 0, 10, 1, table="fast"), "table"),
        (lambda: bl.roberts_inbetweens(np.zeros((30, 6)), 0, 10, 1), "points"),
        (lambda: bl.roberts_selection_error(P, [0, 4, 4]), "frames"),
    ]
    for call, parameter in cases:
        with pytest.raises(SettingsError) as e:
            call()
        assert e.value.parameter == parameter
    big = np.zeros((bl.ROBERTS_MAX_FRAMES + 1, 1, 3))
    with pytest.raises(SettingsError, match="at most 4096 frames"):
        bl.roberts_inbetweens(big, 0, bl.ROBERTS_MAX_FRAMES, 2)
    Q = P.copy()
    Q[6, 1, 0] = np.nan
    with pytest.raises(InputError, match="joint 1 at frame 6"):
        bl.morishima_inbetweens(Q, 0, 10, 2)
