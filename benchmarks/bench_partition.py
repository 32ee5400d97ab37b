"""Benchmark of in-between selection (spec §3.5, issue 4): all key intervals of

* the paper-sized case: a 369-frame 120 fps window with 5 key poses cut from the shared jump
  clip cmu/cgspeed_mb/05_13.bvh (jetés; frames 1..369, after the synthetic T-pose frame 0;
  key poses = first, last and the 3 strongest automatic ones), and
* the longest shared clip (cmu/iclone_cc/002_08.bvh, resampled to 120 fps, default keys),

timing the C++ core's solver (partition.hpp: the exact programme over a surrogate of D,
checked on the exact D) against a pure-NumPy implementation of the paper's greedy Algorithm 2
(below, vectorized over joints, without any repair: the paper's own algorithm as a Python
program would run it, the reference for "the paper's Python") and against the paper's 0.833 s
(Python in Blender, Core i9-11900K, for its whole pose extraction on a 369-frame jump with 5
key poses). Ratios are printed, never asserted (STYLE.md habit 7).

Counts: per interval the automatic count (default DTW threshold) capped by the interval's
slots at the default 3-koma timing, as the pipeline would; the NumPy reference runs the same
counts. 2D: the main joints through one monaca.view camera (Eq. (1) over the window).

    .venv/bin/python benchmarks/bench_partition.py
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

import monaca
from monaca import analysis as A
from monaca import partition as P

ROOT = Path(__file__).resolve().parents[1]
MOCAP = ROOT.parent / "shared" / "mocap"
PAPER_SECONDS = 0.833
FPS = 120.0
KOMA = 3

# 8-point Gauss–Legendre, two panels per segment (the core's first level).
_X, _W = np.polynomial.legendre.leggauss(8)
_S = np.concatenate([0.25 + 0.25 * _X, 0.75 + 0.25 * _X])
_WS = np.concatenate([_W, _W]) * 0.25


def numpy_distances(iv: np.ndarray, L: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Algorithm 1 with natural cubic splines, all joints at once: (m,) D."""
    t = L.astype(float)
    Pts = iv[L]  # (m+1, J, 2)
    m = len(L) - 1
    h = np.diff(t)
    M = np.zeros_like(Pts)
    if m >= 2:
        A_ = np.zeros((m - 1, m - 1))
        idx = np.arange(m - 1)
        A_[idx, idx] = 2 * (h[:-1] + h[1:])
        A_[idx[1:], idx[:-1]] = h[1:-1]
        A_[idx[:-1], idx[1:]] = h[1:-1]
        slope = np.diff(Pts, axis=0) / h[:, None, None]
        rhs = 6 * np.diff(slope, axis=0)
        M[1:-1] = np.linalg.solve(A_, rhs.reshape(m - 1, -1)).reshape(rhs.shape)
    hh = (h * h)[:, None, None]
    c1 = (Pts[1:] - Pts[:-1]) - hh * (2 * M[:-1] + M[1:]) / 6
    c2 = 0.5 * hh * M[:-1]
    c3 = hh * (M[1:] - M[:-1]) / 6
    s = _S[:, None, None, None]
    speed = np.linalg.norm(c1 + s * (2 * c2 + 3 * s * c3), axis=-1)  # (nodes, m, J)
    lengths = np.tensordot(_WS, speed, axes=1)  # (m, J)
    total = lengths.sum(0)
    use = (total > 1e-12) & (w > 0)
    if not use.any():
        return np.full(m, 1.0 / m)
    return (lengths[:, use] / total[use] * w[use]).sum(1) / w[use].sum()


def numpy_curvature(iv, L, w, i):
    """Weighted curvature at knot i (unscaled by the joints' lengths, unlike the core: it
    only orders the two ends in the widening step)."""
    t = L.astype(float)
    Pts = iv[L]
    m = len(L) - 1
    h = np.diff(t)
    M = np.zeros_like(Pts)
    if m >= 2:
        A_ = np.diag(2 * (h[:-1] + h[1:])) + np.diag(h[1:-1], 1) + np.diag(h[1:-1], -1)
        slope = np.diff(Pts, axis=0) / h[:, None, None]
        rhs = 6 * np.diff(slope, axis=0)
        M[1:-1] = np.linalg.solve(A_, rhs.reshape(m - 1, -1)).reshape(rhs.shape)
    seg = min(i, m - 1)
    u = 0.0 if i < m else 1.0
    v = (Pts[seg + 1] - Pts[seg]) / h[seg] - h[seg] * (2 * M[seg] + M[seg + 1]) / 6 \
        + u * h[seg] * M[seg] + u * u * h[seg] * (M[seg + 1] - M[seg]) / 2
    a = M[seg] + u * (M[seg + 1] - M[seg])
    sp = np.linalg.norm(v, axis=-1)
    k = np.abs(v[:, 0] * a[:, 1] - v[:, 1] * a[:, 0]) / np.maximum(sp ** 3, 1e-300)
    return float((w * k).sum())


def numpy_partition(iv: np.ndarray, n: int, w: np.ndarray, kh: int, ratio_max: float = 3.0) -> np.ndarray:
    """Algorithm 2's greedy steps (the core's readings), without the final pass."""
    N = len(iv) - 1
    path = np.linalg.norm(np.diff(iv, axis=0), axis=-1).sum(0)
    e = np.where(path > 0, w / np.maximum(path, 1e-300), 0.0)
    D = lambda L: numpy_distances(iv, np.asarray(L), w)
    seg_of = lambda L: int(np.searchsorted(L, kh, side="left")) - 1
    L = [0, min(max(kh, 1), N - 1), N]
    d = D(L)
    target = d[1] / d.sum()
    best, best_err = L[1], np.inf
    for k in range(1, N):
        dk = D([0, k, N])
        err = abs(dk[0] / dk.sum() - target)
        if err < best_err:
            best, best_err = k, err
    L[1] = best
    for _ in range(2, n + 1):
        taken = set(L)
        c = next(k for dd in range(N + 1) for k in (kh - dd, kh + dd) if 1 <= k <= N - 1 and k not in taken)
        L = sorted(L + [c])
        l = L.index(c)
        p, q = l - 1, l
        d = D(L)
        want_q = d[q] < d[p]
        sg = seg_of(L)
        if want_q and sg == p and L[l] == kh and kh - 1 > L[l - 1]:
            L[l] = kh - 1
        if not want_q and sg == q and L[l - 1] < kh < L[l + 1]:
            L[l] = kh
        Mx = seg_of(L)
        for _guard in range(N):  # secure
            d = D(L)
            if d[Mx] >= np.delete(d, Mx).max(initial=0):
                break
            moved = False
            for i, step in ((Mx, -1), (Mx + 1, +1)):
                if 0 < i < len(L) - 1 and L[i - 1] < L[i] + step < L[i + 1]:
                    L[i] += step
                    moved = True
                    break
            if not moved:
                break
        if Mx in (p, q):  # widen
            other = q if Mx == p else p
            d = D(L)
            tgt = d[other] / (d[Mx] + d[other])
            err = abs(d[Mx] / (d[Mx] + d[other]) - tgt)
            outer = l - 1 if Mx == p else l + 1
            din = 1 if Mx == p else -1
            for _guard in range(N):
                order = [(l, din), (outer, -din)]
                if numpy_curvature(iv, np.asarray(L), w, l) > numpy_curvature(iv, np.asarray(L), w, outer):
                    order.reverse()
                ok = False
                for i, step in order:
                    if 0 < i < len(L) - 1 and L[i - 1] < L[i] + step < L[i + 1]:
                        L[i] += step
                        dd = D(L)
                        e2 = abs(dd[Mx] / (dd[Mx] + dd[other]) - tgt)
                        if e2 < err:
                            err, ok = e2, True
                            break
                        L[i] -= step
                if not ok:
                    break
        last = len(L) - 1
        order = []
        for dd in range(1, last + 1):
            if Mx - dd >= 1:
                order.append(Mx - dd)
            if Mx + 1 + dd <= last - 1:
                order.append(Mx + 1 + dd)
        for i in order:  # Eq. (2) under the "not extreme" rule
            a, b, cur = L[i - 1], L[i + 1], L[i]
            if b - a < 3:
                continue
            ks = np.arange(a + 1, b)
            score = (e * (np.linalg.norm(iv[ks] - iv[a], axis=-1) + np.linalg.norm(iv[ks] - iv[b], axis=-1))).sum(1)
            left = i < Mx
            inner, outer_s, nb = (i, i - 1, i + 1) if left else (i - 1, i, i - 2)
            fallback, fb_bad, placed = cur, np.inf, False
            for k in ks[np.argsort(-score, kind="stable")]:
                L[i] = int(k)
                d = D(L)
                bad = max(0, d[outer_s] - d[inner]) + max(0, d[inner] - d[nb])
                if bad <= 1e-12 and max(d[inner], d[outer_s]) <= ratio_max * min(d[inner], d[outer_s]) \
                        and max(d[nb], d[inner]) <= ratio_max * min(d[nb], d[inner]):
                    placed = True
                    break
                if bad < fb_bad:
                    fallback, fb_bad = int(k), bad
            if not placed:
                L[i] = fallback
    return np.asarray(L)


def project_main(m: "monaca.Motion", first: int):
    from monaca import view as V

    P3 = np.asarray(m.world_positions(), dtype=float)
    roles = monaca.detect_roles(m)
    main = sorted(set(int(v) for v in roles.as_dict().values()))
    H = monaca.character_height(P3[first:])
    analysis = V.analyse_views(P3, roles)
    view = V.optimal_view(analysis, A.speed_distribution(P3, FPS), first, len(P3) - 1)
    cam = V.fit_camera(P3, roles, view, H, first=first, last=len(P3) - 1)
    return np.ascontiguousarray(np.asarray(V.project(P3, cam, H))[:, main])


def best_of(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def run_case(name: str, X: np.ndarray, keys, first: int = 0):
    ent, mean = P.joint_weighting(X[first:], [k - first for k in keys])
    ivs = []
    for a, b in zip(keys[:-1], keys[1:]):
        iv = X[a : b + 1]
        N = b - a
        slots = max(0, min(N - 1, N * 24 // int(FPS) // KOMA - 1))
        ivs.append((iv, P.joint_weights(iv, ent, mean), slots))
    chosen = [P.choose_inbetweens(iv, slots, weights=W) for iv, W, slots in ivs]
    counts = [r.count for r in chosen]

    t_auto = best_of(lambda: [P.choose_inbetweens(iv, s, weights=W) for iv, W, s in ivs], 5)
    t_fixed = best_of(lambda: [P.partition_tsume(iv, n, weights=W) for (iv, W, _), n in zip(ivs, counts)], 5)
    t_numpy = best_of(lambda: [numpy_partition(iv, n, W, P.fastest_frame(iv))
                               for (iv, W, _), n in zip(ivs, counts) if n >= 1], 1)
    frames = len(X) - first
    print(f"\n{name}: {frames} frames, {len(keys)} key poses, {X.shape[1]} joints, "
          f"in-betweens per interval {counts}")
    print(f"  {'implementation':<44} {'time':>10} {'vs paper':>10} {'vs NumPy':>10}")
    rows = [("C++ core, automatic count (solver + DTW)", t_auto),
            ("C++ core, the solver, same n", t_fixed),
            ("pure NumPy, Algorithm 2 greedy, same n", t_numpy),
            ("paper (Python in Blender, i9-11900K)", PAPER_SECONDS)]
    for label, t in rows:
        print(f"  {label:<44} {t * 1e3:>8.2f}ms {PAPER_SECONDS / t:>9.1f}x {t_numpy / t:>9.1f}x")


def main() -> int:
    jump = MOCAP / "cmu" / "cgspeed_mb" / "05_13.bvh"
    if not jump.exists():
        print(f"shared captures not found under {MOCAP}", file=sys.stderr)
        return 1
    m = monaca.read_bvh(str(jump))
    X = project_main(m, 1)[1:370]  # the 369-frame window after the T-pose frame
    P3 = np.asarray(m.world_positions(), dtype=float)[1:370]
    keys = [int(k) for k in A.select_keyposes(P3, FPS, count=3).keyposes]
    run_case("paper-sized case (05_13.bvh frames 1..369)", X, keys)

    def frames_at_120(p: Path) -> float:
        mm = monaca.read_bvh(str(p))
        return mm.num_frames * FPS / mm.fps

    longest = max(MOCAP.rglob("*.bvh"), key=frames_at_120)
    ml = monaca.read_bvh(str(longest))
    if abs(ml.fps - FPS) > 1e-6:
        ml = ml.resample(FPS)
    kp = A.select_keyposes(ml)
    first = int(kp.first_usable_frame)
    run_case(f"longest shared clip ({longest.relative_to(MOCAP)})", project_main(ml, first),
             [int(k) for k in kp.keyposes], first)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
