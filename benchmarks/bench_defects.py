"""Capture defects and extremes on the shared captures (issues 16 and 20): what the tests
assert, with the figures, and the costs the tests do not time.

    .venv/bin/python benchmarks/bench_defects.py [--quick] [--repeat N]

Sections:
  splice     cmu/cgspeed_mb/05_02.bvh written twice into one clip (the second copy's synthetic
             T-pose frame at the seam): the single take's key poses found again in each half
             within 2 frames, and the conversion's time against twice the single take's
             (issue 16: <= 3x), both conversions timed in this process.
  glitch     one frame of a shared take with the root or a hand moved by 2 H: the clean
             conversion's key poses farther than 0.5 s from it found again within 2 frames.
  long       (not with --quick) the CMU 31-joint takes spliced end to end, each with its
             T-pose frame, repeated to 10k and 100k frames: time, seams found, growth
             exponent (issue 16: < 20 s at 100k, exponent <= 1.1).
  extremes   limb extremes by issue 20's measure (find_peaks on a hand's or foot's distance
             from the hips, prominence 0.25 H and 0.15 H, 0.3 s apart), drawn within 50 ms
             by MoNACA and by even downsampling (ds), with keyposes.extremes on and off.
Nothing here asserts a time.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _timing import MOCAP, fmt_time, growth_exponent, load_note, markdown_table, measure, versions  # noqa: E402

import monaca  # noqa: E402


def rebuild(m, rotations, translations, offsets=None):
    return monaca.Motion.from_arrays(m.joint_names, m.parents, m.skeleton.offsets if offsets is None else offsets,
                                     m.fps, rotations, m.translated_joints, translations, m.skeleton.rotation_orders,
                                     m.convention)


def found_again(reference, keys, offset=0, tol=2):
    keys = np.asarray(keys)
    return sum(bool(np.min(np.abs(keys - (k + offset))) <= tol) for k in reference)


def splice(repeat: int):
    m = monaca.read_bvh(MOCAP / "cmu/cgspeed_mb/05_02.bvh")
    twice = rebuild(m, np.concatenate([m.rotations] * 2), np.concatenate([m.translations] * 2))
    single, spliced = monaca.convert(m), monaca.convert(twice)
    t1 = measure(lambda: monaca.convert(m), repeat=repeat)
    t2 = measure(lambda: monaca.convert(twice), repeat=repeat)
    k1 = list(single.schedule.keyposes)
    halves = [found_again(k1, spliced.schedule.keyposes, off) for off in (0, m.num_frames)]
    seams = [d for d in spliced.schedule.defects if d.kind == "seam"]
    print("## Splice: 05_02 twice in one clip\n")
    print(markdown_table(
        ["clip", "frames", "key poses", "takes", "seams", "first half", "second half", "convert (median)", "CPU"],
        [["05_02", m.num_frames, len(k1), len(single.schedule.takes), 0, "", "", fmt_time(t1.median), fmt_time(t1.cpu)],
         ["05_02 twice", twice.num_frames, len(spliced.schedule.keyposes), len(spliced.schedule.takes), len(seams),
          f"{halves[0]}/{len(k1)}", f"{halves[1]}/{len(k1)}", fmt_time(t2.median), fmt_time(t2.cpu)]]))
    print(f"\nTime of the splice against twice the single take: {t2.median / (2 * t1.median):.2f}x wall, "
          f"{t2.cpu / (2 * t1.cpu):.2f}x CPU (target <= 3x: "
          f"{'met' if t2.median <= 3 * 2 * t1.median else 'missed'}).\n")


def glitch():
    rows = []
    for name, joint, frame in (("cmu/cgspeed_mb/05_02.bvh", "Hips", 500), ("cmu/cgspeed_mb/05_13.bvh", "Hips", 600),
                               ("bandai_namco/dataset-1_punch_normal_001.bvh", "Hips", 100),
                               ("bandai_namco/dataset-1_punch_normal_001.bvh", "Hand_L", 100)):
        m = monaca.read_bvh(MOCAP / name)
        r0 = monaca.convert(m)
        H, fps = r0.schedule.source.height, r0.schedule.source.fps
        tr = np.array(m.translations)
        tr[frame, list(m.translated_joints).index(m.joint_names.index(joint)), 0] += 2 * H
        r1 = monaca.convert(rebuild(m, np.array(m.rotations), tr))
        at = frame * fps / m.fps
        far = [k for k in r0.schedule.keyposes if abs(k - at) > 0.5 * fps]
        spikes = [d.frames for d in r1.schedule.defects if d.kind == "spike"]
        rows.append([Path(name).stem, joint, frame, f"{found_again(far, r1.schedule.keyposes)}/{len(far)}", spikes])
    print("## Glitch: one frame moved by 2 H\n")
    print(markdown_table(["clip", "joint", "file frame", "keys > 0.5 s away equal", "spike frames (working)"], rows))
    print()


def long_splice(repeat: int):
    takes = [monaca.read_bvh(MOCAP / f"cmu/cgspeed_mb/{n}.bvh") for n in ("05_02", "05_13", "06_14")]
    base = takes[0]
    rot = np.concatenate([t.rotations for t in takes])
    tr = np.concatenate([t.translations for t in takes])
    rows, times = [], {}
    for n in (10_000, 100_000):
        reps = -(-n // len(rot))
        clip = rebuild(base, np.tile(rot, (reps, 1, 1))[:n], np.tile(tr, (reps, 1, 1))[:n])
        r = monaca.convert(clip)
        t = measure(lambda: monaca.convert(clip), repeat=max(1, repeat // 2))
        times[n] = t.median
        seams = sum(d.kind == "seam" for d in r.schedule.defects)
        rows.append([n, len(r.schedule.takes), seams, len(r.schedule.keyposes), fmt_time(t.median), fmt_time(t.cpu)])
    print("## Long splice: CMU takes end to end with their T-pose frames\n")
    print(markdown_table(["frames", "takes", "seams", "key poses", "convert (median)", "CPU"], rows))
    import resource

    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2**20  # KiB -> GiB (Linux)
    print(f"\nGrowth exponent 10k -> 100k: {growth_exponent(10_000, times[10_000], 100_000, times[100_000]):.2f} "
          f"(target <= 1.1); 100k in {fmt_time(times[100_000])} (target < 20 s); this process's peak "
          f"resident memory so far {peak:.2f} GB (target < 2 GB).\n")


def extremes():
    from scipy.signal import find_peaks

    clips = sorted(MOCAP.rglob("*.bvh"))
    rows = []
    for prominence in (0.25, 0.15):
        counts = {}
        for method in ("monaca", "ds"):
            for on in (True, False):
                hit = total = 0
                for p in clips:
                    m = monaca.read_bvh(p)
                    r = monaca.convert(m, method=method, keyposes__extremes=on)
                    s = r.schedule
                    P, roles = r.working.world_positions(), monaca.detect_roles(m)
                    first, fps, H = s.source.first_frame, s.source.fps, s.source.height
                    drawn = np.array(sorted({d.source_frame for d in s.drawings if d.role != "obake"}))
                    for limb in ("left_wrist", "right_wrist", "left_ankle", "right_ankle"):
                        d = np.linalg.norm(P[first:, roles[limb]] - P[first:, roles["hips"]], axis=1) / H
                        for f in find_peaks(d, prominence=prominence, distance=round(0.3 * fps))[0] + first:
                            total += 1
                            hit += bool(np.min(np.abs(drawn - f)) <= 0.05 * fps + 1e-9)
                counts[(method, on)] = f"{hit}/{total} ({100 * hit / max(total, 1):.0f}%)"
        rows.append([f"{prominence} H", counts[("monaca", True)], counts[("ds", True)], counts[("monaca", False)],
                     counts[("ds", False)]])
    print(f"## Limb extremes drawn within 50 ms ({len(clips)} shared clips)\n")
    print(markdown_table(["prominence", "MoNACA", "DS", "MoNACA, extremes off", "DS, extremes off"], rows))
    print("\nDS takes MoNACA's key poses (spec §4), so with extremes on it draws them as keys too.\n")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="without the 10k/100k-frame splice")
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    if not MOCAP.is_dir():
        print(f"shared captures not found at {MOCAP}; nothing to measure")
        return
    print(versions())
    print(load_note())
    print()
    splice(args.repeat)
    glitch()
    if not args.quick:
        long_splice(args.repeat)
    extremes()
    print(load_note())


if __name__ == "__main__":
    main()
