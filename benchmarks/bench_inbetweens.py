"""The in-between engine (issue 15): its cost at the worst cases the issue names, its growth in
the interval's length L and the count n, and what it draws against the baselines.

    .venv/bin/python benchmarks/bench_inbetweens.py [--quick] [--repeat N]

1. Whole commands (``monaca convert``, a process each, as a user runs it; median of
   --repeat runs, interleaved so that the machine's load hits every method alike, every
   other round in reverse order, and each ratio the median of the two commands' ratios
   round by round):
   * cmu/cgspeed_mb/05_02.bvh ``--keyposes 1 --inbetweens 40 --no-keyposes-extremes`` (the
     issue's one long interval): MoNACA against ``--method morishima`` with the same keys
     and counts (target: ratio ≤ 1), and the same without ``--no-keyposes-extremes``;
   * the same with the automatic count (``--keyposes 1``) against that Morishima run
     (target ≤ 3);
   * a 10,000-frame file of shared takes spliced end to end (05_02 and 05_13, one subject,
     one hierarchy; their synthetic T-pose frames and the root's jump back at each seam
     included): MoNACA, default settings (target < 10 s);
   * the two 05_02 conversions again in this process (``monaca.convert``, interleaved, the
     fastest of 5 × --repeat): the engines' difference without a process's start-up,
     reading and writing, which are most of a command's time.
2. Growth: ``partition_tsume`` on the longest interval of 05_02 (its 2D main joints,
   Catmull-Rom) cut to L = 250 … 1000 frames with n = 10, and at L = 1000 with n = 5 … 40;
   the exponent of time in L and in n between the ends, with the solver's resolution
   (``grid`` > 1 where a pass would exceed its budget, partition.hpp).
3. Spacing and fidelity per method over every shared clip (default settings; every method
   on MoNACA's key poses and counts, rated on the intervals MoNACA did not make fast):
   C1∧C2 and the not-extreme bound on MoNACA's D, the share of intervals with a screen jump
   (monaca.quality, "Screen jumps": consecutive displacements of the main joints differ by
   more than 5×; target: MoNACA's no more than DS's) and the stepped DTW error over those
   intervals (target ≤ 1.1× DS's).

Nothing is asserted here; tests/python/test_spacing_vs_ds.py asserts the targets of 3.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Dict, List, Sequence

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _timing import MOCAP, growth_exponent, load_note, markdown_table, measure, shared_clips, versions  # noqa: E402

import monaca  # noqa: E402
from monaca import partition as P  # noqa: E402
from monaca.quality import quality, total_error  # noqa: E402

CLIP = MOCAP / "cmu" / "cgspeed_mb" / "05_02.bvh"
SPLICE = (MOCAP / "cmu" / "cgspeed_mb" / "05_02.bvh", MOCAP / "cmu" / "cgspeed_mb" / "05_13.bvh")


def spliced_bvh(takes: Sequence[Path], frames: int, out: Path) -> int:
    """Writes the takes' frames end to end (cycling through them) until at least `frames`, under
    the first take's hierarchy (the takes must share it); returns the frame count."""
    header, motion = None, []
    texts = []
    for t in takes:
        lines = t.read_text().replace("\r\n", "\n").split("\n")
        at = lines.index("MOTION")
        if header is None:
            header = lines[: at + 1]
            frame_time = lines[at + 2]
        elif lines[:at] != header[:-1]:
            raise ValueError(f"{t}: another hierarchy than {takes[0]}")
        texts.append([ln for ln in lines[at + 3 :] if ln.strip()])
    k = 0
    while len(motion) < frames:
        motion.extend(texts[k % len(texts)])
        k += 1
    out.write_text("\n".join([*header, f"Frames: {len(motion)}", frame_time, *motion]) + "\n")
    return len(motion)


def command(args: Sequence[str]) -> float:
    """Wall time of one ``monaca convert`` process."""
    cmd = [sys.executable, "-c", "from monaca.cli import main; main()", "convert", *args, "-q"]
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t0


def commands(cases: Dict[str, List[str]], repeat: int) -> Dict[str, List[float]]:
    """Every case's wall times, ``repeat`` rounds of one run each, in turn, every other round
    in reverse order: a command run right after another is not always the same one (measured:
    MoNACA always first in its pair read 1.01 where alternating reads 0.99)."""
    times: Dict[str, List[float]] = {name: [] for name in cases}
    names = list(cases)
    for r in range(repeat):
        for name in names if r % 2 == 0 else names[::-1]:
            times[name].append(command(cases[name]))
    return times


def paired_ratio(a: Sequence[float], b: Sequence[float]) -> float:
    """The median over rounds of a's time over b's in the same round: the shared machine's
    load drifts over seconds, and two commands run back to back see nearly the same."""
    return statistics.median(x / y for x, y in zip(a, b))


def whole_commands(repeat: int, quick: bool) -> str:
    tmp = Path(tempfile.mkdtemp(prefix="monaca-bench-"))
    out = lambda name: ["-o", str(tmp / f"{name}.bvh"), "--schedule", str(tmp / f"{name}.json")]  # noqa: E731
    # The issue's case is one key pose: an 892-frame interval. Since issue 20 the limbs'
    # extremes join the key poses by default, so `--keyposes 1` alone gives five intervals;
    # both are measured.
    one = ["--no-keyposes-extremes"]
    cases = {
        "monaca, keyposes 1, 40 in-betweens": [str(CLIP), "--keyposes", "1", "--inbetweens", "40", *one, *out("a")],
        "morishima, keyposes 1, 40 in-betweens": [str(CLIP), "--keyposes", "1", "--inbetweens", "40", *one,
                                                  "--method", "morishima", *out("b")],
        "monaca, keyposes 1, automatic count": [str(CLIP), "--keyposes", "1", *one, *out("c")],
        "monaca, keyposes 1 + extremes, 40": [str(CLIP), "--keyposes", "1", "--inbetweens", "40", *out("e")],
        "morishima, keyposes 1 + extremes, 40": [str(CLIP), "--keyposes", "1", "--inbetweens", "40",
                                                 "--method", "morishima", *out("f")],
    }
    spliced = tmp / "spliced.bvh"
    n_spliced = spliced_bvh(SPLICE, 10_000, spliced)
    if not quick:
        cases[f"monaca, {n_spliced} frames of spliced takes"] = [str(spliced), *out("d")]
    runs = commands(cases, repeat)
    t = {name: statistics.median(v) for name, v in runs.items()}
    names = list(cases)
    ratio = lambda a, b: f"{paired_ratio(runs[names[a]], runs[names[b]]):.2f}"  # noqa: E731
    rows = [
        ["05_02 `--keyposes 1 --inbetweens 40 --no-keyposes-extremes` (one 892-frame interval)",
         f"{t[names[0]]:.2f} s", f"{t[names[1]]:.2f} s (Morishima)", ratio(0, 1), "≤ 1"],
        ["the same, automatic count", f"{t[names[2]]:.2f} s", f"{t[names[1]]:.2f} s (Morishima, 40)",
         ratio(2, 1), "≤ 3"],
        ["05_02 `--keyposes 1 --inbetweens 40`, extremes on (five intervals, the longest 432 frames)",
         f"{t[names[3]]:.2f} s", f"{t[names[4]]:.2f} s (Morishima)", ratio(3, 4), "≤ 1"],
    ]
    if not quick:
        rows.append([f"{n_spliced} frames of 05_02 + 05_13 spliced", f"{t[names[5]]:.2f} s", "—", "—", "< 10 s"])
    # The conversions alone, in this process: a command's few milliseconds of in-betweens sit
    # in a quarter of a second of start-up, reading and writing.
    m = monaca.read_bvh(str(CLIP))
    for extremes, label in ((False, "`--no-keyposes-extremes`"), (True, "extremes on")):
        s = monaca.Settings({"keyposes": {"count": 1, "extremes": extremes}, "inbetweens": {"count": 40}})
        best = {method: float("inf") for method in ("monaca", "morishima")}
        for _ in range(5 * repeat):
            for method in best:
                t0 = time.perf_counter()
                monaca.convert(m, s, method=method)
                best[method] = min(best[method], time.perf_counter() - t0)
        rows.append([f"the same conversion in one process, {label} (fastest of {5 * repeat}, interleaved)",
                     f"{best['monaca'] * 1e3:.1f} ms", f"{best['morishima'] * 1e3:.1f} ms (Morishima)",
                     f"{best['monaca'] / best['morishima']:.2f}", "—"])
    return ("### Whole commands (`monaca convert`, a process each)\n\n" + load_note() + "\n\n" +
            f"Times: medians of {repeat} runs; ratios of whole commands: the median over the {repeat} rounds "
            "of the two commands' ratio in the same round.\n\n" +
            markdown_table(["case", "MoNACA", "baseline, same run", "ratio", "target"], rows))


def growth(repeat: int) -> str:
    m = monaca.read_bvh(str(CLIP))
    r = monaca.convert(m, keyposes=1, inbetweens=1, fast=False, keyposes__extremes=False)
    i = max(range(len(r.schedule.intervals)), key=lambda k: r.schedule.intervals[k].end - r.schedule.intervals[k].start)
    iv = r.interval_projection(i)
    roles = r.analysis.roles.as_dict()
    from monaca.plots import MAIN_ROLES

    main = sorted({int(roles[n]) for n in MAIN_ROLES if n in roles})
    X = np.ascontiguousarray(iv[:, main])
    rows, pts_L, pts_n = [], [], []
    for L, n in [(250, 10), (500, 10), (min(1000, len(X) - 1), 10), (min(1000, len(X) - 1), 5),
                 (min(1000, len(X) - 1), 20), (min(1000, len(X) - 1), 40)]:
        sub = X[: L + 1]
        res = P.partition_tsume(sub, n)
        t = measure(lambda: P.partition_tsume(sub, n), repeat=repeat)
        rows.append([L, n, f"{t.median * 1e3:.1f} ms", f"{t.cpu * 1e3:.1f} ms", res.grid, res.band, res.passes,
                     res.relaxation])
        if n == 10:
            pts_L.append((L, t.cpu))
        if L == min(1000, len(X) - 1):
            pts_n.append((n, t.cpu))
    pts_n.sort()
    eL = growth_exponent(pts_L[0][0], pts_L[0][1], pts_L[-1][0], pts_L[-1][1])
    en = growth_exponent(pts_n[0][0], pts_n[0][1], pts_n[-1][0], pts_n[-1][1])
    return ("### Growth in the interval's length L and the count n (`partition_tsume`, 05_02's longest "
            "interval, 10 main joints)\n\n" + load_note() + "\n\n" +
            markdown_table(["L", "n", "wall", "CPU", "grid", "band", "passes", "relaxation"], rows) +
            f"\n\nExponent of CPU time in L ({pts_L[0][0]} → {pts_L[-1][0]}, n = 10): {eL:.2f}; "
            f"in n ({pts_n[0][0]} → {pts_n[-1][0]}, L = {pts_n[0][0] and pts_L[-1][0]}): {en:.2f}. "
            "The exact programme is O(n·L²); beyond its budget the grid grows with L, so the exponent "
            "in L falls below 2.")


def spacing_table() -> str:
    methods = ("monaca", "ds", "morishima", "roberts")
    acc = {m: {"c12": [], "ratio": [], "jump": [], "err": []} for m in methods}
    lengths: List[int] = []
    for clip in shared_clips():
        motion = monaca.read_bvh(str(clip))
        ref = monaca.convert(motion)
        fast = [iv.fast for iv in ref.schedule.intervals]
        rated = [i for i, iv in enumerate(ref.schedule.intervals) if not iv.fast and len(iv.inbetweens) >= 2]
        for i in rated:
            src = ref.interval_projection(i)
            lengths.append(src.shape[0] * src.shape[1])
        for m in methods:
            r = ref if m == "monaca" else monaca.convert(motion, method=m)
            q = quality(r, fast_intervals=fast)
            W = r.analysis.weights
            for i in rated:
                iv = r.schedule.intervals[i]
                acc[m]["c12"].append(bool(q.c1[i] and q.c2[i]))
                frames = [0, *(f - iv.start for f in iv.inbetweens), iv.end - iv.start]
                D = P.segment_distances(r.interval_projection(i), frames, iv.curve, np.asarray(W[i]))
                acc[m]["ratio"].append(P.adjacent_ratio(D) <= 3.0 * (1 + 1e-9))
                acc[m]["jump"].append(bool(q.jumps[i] is not None and q.jumps[i] > 5.0))
                acc[m]["err"].append(q.dtw_step_per_interval[i])
    ds_err = total_error(acc["ds"]["err"], lengths)
    ds_jump = float(np.mean(acc["ds"]["jump"]))
    rows = []
    for m in methods:
        e = total_error(acc[m]["err"], lengths)
        rows.append([m, len(acc[m]["c12"]), f"{np.mean(acc[m]['c12']):.2f}", f"{np.mean(acc[m]['ratio']):.2f}",
                     f"{np.mean(acc[m]['jump']):.3f} ({int(np.sum(acc[m]['jump']))})",
                     f"{e:.4f}", f"{e / ds_err:.2f}"])
    verdict = (f"MoNACA's jumps {np.mean(acc['monaca']['jump']):.3f} against DS's {ds_jump:.3f} (target: no more); "
               f"stepped error {total_error(acc['monaca']['err'], lengths) / ds_err:.2f}× DS's (target ≤ 1.1).")
    return ("### Spacing and fidelity per method (every shared clip, MoNACA's key poses and counts, the "
            "intervals MoNACA did not make fast with ≥ 2 in-betweens)\n\n" +
            markdown_table(["method", "intervals", "C1∧C2 (MoNACA's D)", "adjacent D ≤ 3×", "screen jumps > 5×",
                            "stepped DTW (H)", "× DS"], rows) + "\n\n" + verdict)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="skip the 10,000-frame splice")
    # Whole commands differ by a few milliseconds in a quarter of a second of process start,
    # reading and writing: fewer runs than this and the shared machine's noise decides them.
    ap.add_argument("--repeat", type=int, default=15)
    args = ap.parse_args()
    print(f"## In-between engine (issue 15)\n\n{versions()}\n")
    print(whole_commands(args.repeat, args.quick) + "\n")
    print(growth(args.repeat) + "\n")
    print(spacing_table())


if __name__ == "__main__":
    main()
