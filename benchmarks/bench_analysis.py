"""Speed of the motion analysis (issue 3; spec §3.1–3.3): the longest shared clip, and the
growth of cost up to 100,000 frames.

    .venv/bin/python benchmarks/bench_analysis.py [--quick] [--repeat N]

The analysis is the first half of the pipeline, stage by stage as ``monaca.convert`` runs
it (each through the public Python API, the work in C++):

  resample     the clip brought to the 120 fps working rate (slerp; 30/60 fps clips only)
  FK           world positions of every joint and frame
  H + roles    character height and joint-role detection
  speed        the speed distribution S(k) with its per-frame sigmoid joint weighting
  key poses    T-pose guard, low-pass, valley candidates and their strengths, selection
  contacts     foot contact spans of both ankles
  cuts         pose triangles and candidate views of every frame, Eq. (1) per frame, the
               imaginary line, Algorithm 3's merging, and a camera per cut
  projection   every frame through its cut's camera into 2D (units of H)
  total        the whole sequence timed as one call

Cases: the longest shared clip (most frames at 120 fps), then 1k, 10k, 100k and 400k frames
made by concatenating it forward and backward at 120 fps (no seams: the speed profile is the
clip's, repeated; the synthetic clip when the captures are absent). Each row is the median of
the runs (5 by default, at every length: one slow run on a shared machine must not decide the
growth); the exponent b of t ∝ F^b is printed for 10k → 100k and for 100k → 400k, for the
total and for each stage, from the wall-time medians and from the process CPU-time medians
(the machine is shared: wall time includes waiting for a core). Nothing is asserted.

Reading the two exponents: between 10k and 100k frames the buffers (a clip's positions are
5 MB at 10k, 53 MB at 100k) leave the caches and glibc's reuse window (allocations above its
mmap threshold, at most 32 MB, are fresh pages faulted in on every call), a one-time step in
the cost per frame; from 100k frames on, every buffer is in that regime, and the growth there
is the algorithm's. Both are printed; "linear" is judged on the second.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _timing import (  # noqa: E402
    MOCAP,
    WORKING_FPS,
    at_working_rate,
    concatenated,
    fmt_time,
    growth_exponent,
    load_note,
    longest_clip,
    markdown_table,
    measure,
    tpose_excluded_start,
    versions,
)

import monaca  # noqa: E402
from monaca import analysis as A  # noqa: E402
from monaca import view as V  # noqa: E402

STAGES = ("resample", "FK", "H + roles", "speed", "key poses", "contacts", "cuts", "projection")


def analyse(motion):
    """The analysis as the pipeline runs it; returns the per-stage callables' results."""
    m = at_working_rate(motion)
    P3 = np.asarray(m.world_positions())
    H = monaca.character_height(P3)
    roles = monaca.detect_roles(m)
    speed = A.speed_distribution(P3, m.fps)
    kp = A.select_keyposes_from_speed(speed, m.fps)
    first = int(kp.first_usable_frame)
    feet = [roles["left_ankle"], roles["right_ankle"]]
    A.foot_contacts(P3, m.fps, feet, height=H, first_usable_frame=first)
    keys = [int(k) for k in kp.keyposes]
    keys[0] = 0
    plan = V.plan_cuts(P3, roles, kp.speed, keys, m.fps, H)
    for c in plan.cuts:
        V.project(P3[c.frames[0] : c.frames[1] + 1], c.camera, H)
    return plan


def stage_times(motion, repeat: int):
    """Median wall time of each stage (inputs of a stage computed once, outside its timing),
    and the median CPU time of the process over each."""
    t, cpu = {}, {}

    def run(stage, stmt):
        r = measure(stmt, repeat=repeat)
        t[stage], cpu[stage] = r.median, r.cpu

    if abs(motion.fps - WORKING_FPS) > 1e-9:
        run("resample", lambda: at_working_rate(motion))
    else:
        t["resample"] = cpu["resample"] = float("nan")
    m = at_working_rate(motion)
    run("FK", lambda: m.world_positions())
    P3 = np.asarray(m.world_positions())
    run("H + roles", lambda: (monaca.character_height(P3), monaca.detect_roles(m)))
    H = monaca.character_height(P3)
    roles = monaca.detect_roles(m)
    run("speed", lambda: A.speed_distribution(P3, m.fps))
    speed = A.speed_distribution(P3, m.fps)
    run("key poses", lambda: A.select_keyposes_from_speed(speed, m.fps))
    kp = A.select_keyposes_from_speed(speed, m.fps)
    first = int(kp.first_usable_frame)
    feet = [roles["left_ankle"], roles["right_ankle"]]
    run("contacts", lambda: A.foot_contacts(P3, m.fps, feet, height=H, first_usable_frame=first))
    keys = [int(k) for k in kp.keyposes]
    keys[0] = 0
    run("cuts", lambda: V.plan_cuts(P3, roles, kp.speed, keys, m.fps, H))
    plan = V.plan_cuts(P3, roles, kp.speed, keys, m.fps, H)
    run("projection", lambda: [V.project(P3[c.frames[0] : c.frames[1] + 1], c.camera, H)
                               for c in plan.cuts])
    run("total", lambda: analyse(motion))
    info = {"frames": m.num_frames, "joints": m.num_joints, "keys": len(kp.keyposes), "cuts": len(plan.cuts)}
    return t, cpu, info


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="stop at 10k frames")
    ap.add_argument("--repeat", type=int, default=5, help="runs per measurement (default 5, at every length)")
    args = ap.parse_args(argv)
    start_note = load_note()

    path = longest_clip()
    if path is not None:
        clip, name = monaca.read_bvh(str(path)), str(path.relative_to(MOCAP))
    else:
        clip, name = monaca.synthetic_clip(), "synthetic clip"
    clip120 = at_working_rate(clip)
    start = tpose_excluded_start(clip120)

    cases = [(f"{name} ({clip.num_frames} frames at {clip.fps:g} fps)", clip, args.repeat)]
    for L in [1000, 10_000] + ([] if args.quick else [100_000, 400_000]):
        cases.append((f"{L // 1000}k frames (concatenated)", concatenated(clip120, L, start), args.repeat))

    rows, totals = [], {}
    for label, motion, rep in cases:
        print(f"bench_analysis: {label} ...", file=sys.stderr, flush=True)
        t, cpu, info = stage_times(motion, rep)
        totals[label] = (info["frames"], t, cpu)
        per_kf = t["total"] / info["frames"] * 1e3
        rows.append([label, info["frames"], info["joints"], info["keys"], info["cuts"],
                     *[fmt_time(t[s]) for s in STAGES], fmt_time(t["total"]), f"{per_kf * 1e3:.3g} µs"])

    print("## Motion analysis (issue 3): speed, key poses, contacts, views and cuts\n")
    print(f"{versions()}; at start: {start_note}; at the end: {load_note()}.\n")
    print(f"Medians of {args.repeat} runs in one process. `total` times the whole sequence as one "
          "call; the stages are timed one by one on the previous stage's output.\n")
    print(markdown_table(["case", "frames", "joints", "keys", "cuts", *STAGES, "total", "per frame"], rows))
    print()
    long = [v for k, v in totals.items() if "concatenated" in k and v[0] >= 10_000]
    for (n1, t1, c1), (n2, t2, c2) in zip(long, long[1:]):
        asymptotic = n1 >= 100_000
        for what, x1, x2 in (("wall time", t1, t2), ("CPU time", c1, c2)):
            # (a stage that did not run, like resampling at 120 fps, is NaN, and NaN > 0 is False)
            parts = ", ".join(f"{s} {growth_exponent(n1, x1[s], n2, x2[s]):.2f}"
                              for s in STAGES if x1[s] > 0 and x2[s] > 0)
            b = growth_exponent(n1, x1["total"], n2, x2["total"])
            verdict = (f"{'linear' if b <= 1.1 else 'NOT linear'}, target ≤ 1.1" if asymptotic
                       else "includes the step out of the caches and the allocator's reuse, see the docstring")
            print(f"Growth from {n1} to {n2} frames ({what}): total b = {b:.3f} ({verdict}); per stage: {parts}.\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
