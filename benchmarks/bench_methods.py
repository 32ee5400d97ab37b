"""MoNACA against its baselines (issue 7, spec §4): one table of time per clip and the
quality measures of :mod:`monaca.quality`, per method, measured in one run.

    .venv/bin/python benchmarks/bench_methods.py [--quick] [--repeat N] [--hour-timeout S]

Methods: ``monaca`` (the in-between solver, fast motion), ``ds`` (uniform downsampling),
``morishima`` (Morishima et al. 2007, DP), ``roberts`` (Roberts et al. 2018, minimax DP, its
error table from a Gram matrix: only the spans the programme can use, each distance in O(1)).
On the paper's case also ``roberts, direct table``: the same selection with the table built
as the released code builds it (every pair of the interval, each point by point: the O(L³)
the paper times), the form the issue's "Roberts ≥ 20× MoNACA" compares; both are printed.
Every method gets MoNACA's key poses and in-between counts and the same koma timing (spec
§4), as ``monaca.convert(method=...)`` does.

Columns:
  extraction   (wall; CPU = this process's CPU time, which the machine's load does not
               inflate) in-between extraction alone, summed over the key intervals, with the counts
               n the MoNACA conversion chose (the baselines' input): MoNACA = the solver on
               the interval's 2D trajectories (monaca.partition.
               partition_tsume, the pipeline's curve and joint weights); Morishima / Roberts
               = their DP on the world positions (monaca.baselines); DS = the even frames.
               Median of --repeat runs, one call per interval per run, inputs sliced before.
  auto n       MoNACA's extraction as the pipeline runs it, choosing n itself
               (choose_inbetweens: the smallest n whose DTW error is below the threshold).
  x MoNACA     ratio to the MoNACA row of the same case, same run.
  convert      monaca.convert(method=...) end to end (analysis, cameras, in-betweens, timing,
               pose editing), median of runs. Baselines run MoNACA's automatic count first
               to get n, so their convert includes it.
  quality      drawings; DTW stepped / rebuilt (RMS, units of H); Roberts' chord error / H;
               jumps = share of intervals (≥ 2 in-betweens) whose consecutive screen
               displacements differ by more than 5× (monaca.quality, "Screen jumps");
               C1∧C2 = share of intervals with in-betweens meeting both spacing conditions on
               MoNACA's distance D, every method over the same intervals: those MoNACA did
               not make fast (their spacing slows into the omission by design); fast = share of drawings in fast spans (in brackets the
               share of time there). Definitions: monaca/quality.py.

Cases: the paper's (the 369-frame 120 fps jump window, frames 1..369 of
cmu/cgspeed_mb/05_13.bvh, with 5 fixed key poses: first, last and the 3 strongest automatic
ones, as benchmarks/bench_partition.py), every shared clip with default settings, and 1k /
10k / 100k frames made by concatenating 05_13 forward and backward (no seams; the synthetic
clip when the captures are absent). Then a 1-hour 120 fps capture (432,000 frames, the same
concatenation) converted end to end in a subprocess of its own, for time and peak memory.
Targets (issue 7) are checked and printed, never asserted.
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _timing import (  # noqa: E402
    MOCAP,
    PEAK_RSS_PRELUDE,
    Timing,
    concatenated,
    fmt_time,
    growth_exponent,
    load_note,
    markdown_table,
    measure,
    run_isolated,
    shared_clips,
    tpose_excluded_start,
    versions,
)

import monaca  # noqa: E402
from monaca import analysis as A  # noqa: E402
from monaca import baselines as B  # noqa: E402
from monaca import partition as P  # noqa: E402
from monaca.quality import Quality, quality  # noqa: E402

METHODS = ("monaca", "ds", "morishima", "roberts")
#: Roberts with the released code's error table (every pair, point by point: O(L³·J·dim));
#: the same selection as "roberts" (Gram table), timed on the paper's case only.
ROBERTS_DIRECT = "roberts, direct table"
PAPER = {"morishima": 0.738, "roberts": 2.63, "monaca": 0.833}  # s, Python in Blender, i9-11900K
JUMP = MOCAP / "cmu" / "cgspeed_mb" / "05_13.bvh"
HOUR_FRAMES = 432_000


@dataclass
class Case:
    name: str
    motion: object
    settings: Dict[str, object] = field(default_factory=dict)
    repeat: int = 3
    convert_baselines: bool = True
    auto_count: bool = True
    roberts_direct: bool = False


@dataclass
class Row:
    case: str
    frames: int
    keys: int
    n: int
    method: str
    extraction: float
    auto: float = float("nan")
    convert: float = float("nan")
    q: Optional[Quality] = None
    extraction_cpu: float = float("nan")
    auto_cpu: float = float("nan")
    convert_cpu: float = float("nan")


# --- in-between extraction alone ------------------------------------------------------------


def _inbetween_settings(schedule) -> P.InbetweenSettings:
    s = schedule.settings.get("inbetweens", {})
    keep = {f: s[f] for f in ("curve", "spacing", "dtw_threshold", "dtw_window", "max_adjacent_ratio",
                              "still_threshold", "even_tolerance") if f in s}
    return P.InbetweenSettings(**keep)


def _slots(schedule) -> List[int]:
    """Koma slots per interval: key-to-key output frames over the interval's koma."""
    key_out = sorted(d.out_frame for d in schedule.drawings if d.role == "key")
    return [(key_out[i + 1] - key_out[i]) // iv.koma for i, iv in enumerate(schedule.intervals)]


def extraction_jobs(res):
    """Closures running each method's in-between extraction over all intervals of a MoNACA
    conversion with the counts it chose, MoNACA's automatic count, a check of the latter
    against the pipeline, and the total count."""
    sch, an = res.schedule, res.analysis
    proj = np.asarray(an.projected, dtype=np.float64)
    world = np.ascontiguousarray(res.working.world_positions(), dtype=np.float64)
    first = int(sch.source.first_frame)
    keys = [int(k) for k in sch.keyposes]
    weights = list(an.weights)
    if len(weights) != len(sch.intervals):
        ent, mean = P.joint_weighting(proj[first:], [k - first for k in keys])
        weights = [P.joint_weights(res.interval_projection(i), ent, mean) for i in range(len(sch.intervals))]
    base = _inbetween_settings(sch)
    obake = int(sch.settings.get("fast", {}).get("obake", 1))
    obake_hold = int(sch.settings.get("timing", {}).get("obake_hold", 0))
    slots = _slots(sch)
    ivs = []
    for i, iv in enumerate(sch.intervals):
        a, b = iv.start, iv.end
        n = int(an.inbetweens[i].count)
        # The pipeline keeps a slot per obake of a fast interval when obake hold a whole koma.
        held = iv.koma if obake_hold == 0 else min(obake_hold, iv.koma)
        reserved = obake if an.fast[i] and held == iv.koma else 0
        max_count = max(0, min(slots[i] - 1 - reserved, b - a - 1))
        ivs.append((a, b, n, max_count, np.ascontiguousarray(res.interval_projection(i)),
                    np.asarray(weights[i], dtype=np.float64)))

    def monaca_fixed():
        return [P.partition_tsume(sub, n, base, weights=w).frames for _, _, n, _, sub, w in ivs]

    def monaca_auto():
        return [P.choose_inbetweens(sub, mc, base, weights=w).frames for _, _, _, mc, sub, w in ivs]

    def ds():
        return [B.downsample_frames(a, b, n) for a, b, n, *_ in ivs]

    def morishima():
        return [B.morishima_inbetweens(world, a, b, n).frames for a, b, n, *_ in ivs]

    def roberts():
        return [B.roberts_inbetweens(world, a, b, n).frames for a, b, n, *_ in ivs]

    def roberts_direct():
        return [B.roberts_inbetweens(world, a, b, n, table="direct").frames for a, b, n, *_ in ivs]

    jobs = {"monaca": monaca_fixed, "ds": ds, "morishima": morishima, "roberts": roberts,
            ROBERTS_DIRECT: roberts_direct}

    def check_auto(frames_per_interval):
        """Intervals where the replayed automatic count is not what the pipeline chose."""
        return [i for i, (fr, d) in enumerate(zip(frames_per_interval, an.inbetweens))
                if list(fr) != list(d.frames)]

    return jobs, monaca_auto, check_auto, sum(n for _, _, n, *_ in ivs)


# --- cases ----------------------------------------------------------------------------------


def paper_case() -> Optional[Case]:
    if not JUMP.exists():
        return None
    m = monaca.read_bvh(str(JUMP))
    window = m.select_frames(list(range(1, 370)), m.fps)  # after the synthetic T-pose frame 0
    keys = [int(k) for k in A.select_keyposes(np.asarray(window.world_positions()), window.fps, count=3).keyposes]
    return Case("paper: 05_13 frames 1..369, 5 keys", window, {"keyposes_frames": keys}, repeat=7,
                roberts_direct=True)


def long_source():
    """(motion, first usable frame, name) of the clip concatenated for long cases."""
    if JUMP.exists():
        m = monaca.read_bvh(str(JUMP))
        return m, tpose_excluded_start(m), "05_13"
    return monaca.synthetic_clip(), 0, "synthetic"


def length_cases(lengths, repeat_small: int) -> List[Case]:
    m, start, name = long_source()
    out = []
    for L in lengths:
        out.append(Case(f"{L // 1000}k frames ({name} concatenated)", concatenated(m, L, start),
                        repeat=repeat_small if L <= 1000 else 1, convert_baselines=L <= 10_000,
                        auto_count=L <= 10_000))
    return out


# --- running --------------------------------------------------------------------------------


def run_case(case: Case, log) -> List[Row]:
    rep = case.repeat
    s = monaca.Settings(**case.settings) if case.settings else monaca.Settings()
    results, conv = {}, {}
    for method in METHODS:
        if method != "monaca" and not case.convert_baselines:
            continue
        c0, t0 = time.process_time(), time.perf_counter()
        results[method] = monaca.convert(case.motion, s, method=method)
        conv[method] = Timing(time.perf_counter() - t0, time.perf_counter() - t0, 1,
                              time.process_time() - c0)  # a single run is the measurement
        if rep > 1:
            conv[method] = measure(lambda: monaca.convert(case.motion, s, method=method), repeat=rep)
    jobs, auto_job, check_auto, n_total = extraction_jobs(results["monaca"])
    nan = Timing(float("nan"), float("nan"), 0, float("nan"))
    auto = nan
    if case.auto_count:
        mismatch = check_auto(auto_job())
        if mismatch:
            log(f"  note: {case.name}: the replayed automatic count differs from the pipeline in intervals {mismatch}")
        auto = measure(auto_job, repeat=rep)
    ext = {m: measure(jobs[m], repeat=rep if m == "monaca" else max(rep, 3)) for m in METHODS}
    sch = results["monaca"].schedule
    F = int(sch.source.num_frames) - int(sch.source.first_frame)
    rows = []
    for method in METHODS:
        # Every method's spacing rate over the same intervals: MoNACA's fast ones left out.
        q = quality(results[method], fast_intervals=[iv.fast for iv in sch.intervals]) if method in results else None
        a = auto if method == "monaca" else nan
        c = conv.get(method, nan)
        rows.append(Row(case.name, F, len(sch.keyposes), n_total, method, ext[method].median, a.median, c.median,
                        q, ext[method].cpu, a.cpu, c.cpu))
    if case.roberts_direct:
        if [list(f) for f in jobs[ROBERTS_DIRECT]()] != [list(f) for f in jobs["roberts"]()]:
            log(f"  note: {case.name}: Roberts' direct and Gram tables selected different frames (a tie)")
        d = measure(jobs[ROBERTS_DIRECT], repeat=max(rep, 3))
        rows.append(Row(case.name, F, len(sch.keyposes), n_total, ROBERTS_DIRECT, d.median, extraction_cpu=d.cpu))
    return rows


def hour_case(timeout: float) -> dict:
    """The 1-hour capture in a process of its own: build (untimed), convert, write."""
    code = PEAK_RSS_PRELUDE + r'''
import os, tempfile
sys.path.insert(0, os.path.join(os.getcwd(), "benchmarks"))
from _timing import concatenated, tpose_excluded_start, MOCAP
import monaca
frames = int(sys.argv[1])
jump = MOCAP / "cmu" / "cgspeed_mb" / "05_13.bvh"
if jump.exists():
    m = monaca.read_bvh(str(jump)); start = tpose_excluded_start(m); name = "05_13"
else:
    m = monaca.synthetic_clip(); start = 0; name = "synthetic"
base_rss = current_rss()
t = time.perf_counter(); long = concatenated(m, frames, start); t_build = time.perf_counter() - t
del m
input_rss = current_rss()
print(json.dumps({"stage": "built", "frames": frames, "source": name, "base_rss": base_rss,
                  "input_rss": input_rss, "build": t_build}), flush=True)
try:
    open("/proc/self/clear_refs", "w").write("5")  # reset VmHWM: the peak from here on
    reset = True
except OSError:
    reset = False
c = time.process_time(); t = time.perf_counter(); r = monaca.convert(long)
t_convert = time.perf_counter() - t; cpu_convert = time.process_time() - c
convert_peak = peak_rss()
out = tempfile.mkdtemp(prefix="monaca-hour-")
t = time.perf_counter()
monaca.write_schedule(r.schedule, os.path.join(out, "hour.json"))
monaca.write_bvh(r.motion, os.path.join(out, "hour.bvh"))
t_write = time.perf_counter() - t
size = sum(os.path.getsize(os.path.join(out, f)) for f in os.listdir(out))
for f in os.listdir(out): os.unlink(os.path.join(out, f))
os.rmdir(out)
print(json.dumps({"stage": "done", "frames": frames, "source": name, "base_rss": base_rss,
                  "input_rss": input_rss, "build": t_build, "convert": t_convert, "convert_cpu": cpu_convert, "write": t_write,
                  "peak_rss": peak_rss(), "convert_peak_rss": convert_peak, "hwm_reset": reset,
                  "drawings": len(r.schedule.drawings), "keyposes": len(r.schedule.keyposes),
                  "out_frames": r.motion.num_frames, "output_bytes": size}), flush=True)
'''
    run = run_isolated(code, [str(HOUR_FRAMES)], timeout=timeout)
    out = dict(run.result)
    out["ok"] = run.ok
    out["wall"] = run.wall
    out["returncode"] = run.returncode
    out["stderr"] = run.stderr[-2000:]
    return out


def fmt_q(x: float, digits: int = 3) -> str:
    return "—" if x is None or x != x else f"{x:.{digits}g}"


def render(rows: List[Row]) -> str:
    by_case: Dict[str, Dict[str, Row]] = {}
    for r in rows:
        by_case.setdefault(r.case, {})[r.method] = r
    headers = ["case", "frames", "keys", "n", "method", "extraction", "CPU", "× MoNACA", "auto n",
               "convert", "× MoNACA", "drawings", "DTW step", "DTW curve", "Roberts err",
               "C1∧C2", "jumps", "fast [time]"]
    out = []
    for case, per in by_case.items():
        mon = per["monaca"]
        for m in list(METHODS) + [k for k in per if k not in METHODS]:
            r = per[m]
            q = r.q
            out.append([
                case if m == "monaca" else "", r.frames if m == "monaca" else "",
                r.keys if m == "monaca" else "", r.n if m == "monaca" else "", m,
                fmt_time(r.extraction), fmt_time(r.extraction_cpu),
                f"{r.extraction / mon.extraction:.3g}" if mon.extraction > 0 else "—",
                fmt_time(r.auto) if m == "monaca" else "",
                fmt_time(r.convert), f"{r.convert / mon.convert:.3g}" if mon.convert == mon.convert and r.convert == r.convert else "—",
                q.drawings if q else "—", fmt_q(q.dtw_step) if q else "—", fmt_q(q.dtw_curve) if q else "—",
                fmt_q(q.roberts_error) if q else "—", fmt_q(q.spacing_rate, 2) if q else "—",
                fmt_q(q.jump_rate, 2) if q else "—",
                f"{q.fast_share:.2f} [{q.fast_time_share:.2f}]" if q else "—",
            ])
    return markdown_table(headers, out, align="lrrrl" + "r" * 13)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="skip the 100k and 1-hour cases")
    ap.add_argument("--repeat", type=int, default=3, help="runs per measurement of the shared clips (default 3)")
    ap.add_argument("--hour-timeout", type=float, default=1800.0,
                    help="seconds before the 1-hour conversion is stopped (default 1800)")
    ap.add_argument("--no-hour", action="store_true", help="skip the 1-hour case")
    ap.add_argument("--only", default="paper,clips,lengths,hour",
                    help="comma-separated parts to run: paper, clips, lengths, hour (default all)")
    args = ap.parse_args(argv)
    only = set(args.only.split(","))
    if "hour" not in only:
        args.no_hour = True

    def log(msg):
        print(msg, file=sys.stderr, flush=True)

    start_note = load_note()
    cases: List[Case] = []
    pc = paper_case() if "paper" in only else None
    if pc:
        cases.append(pc)
    if "clips" in only:
        for p in shared_clips():
            cases.append(Case(str(p.relative_to(MOCAP)), monaca.read_bvh(str(p)), repeat=args.repeat))
    if "lengths" in only:
        cases += length_cases([1000, 10_000] + ([] if args.quick else [100_000]), args.repeat)

    rows: List[Row] = []
    for c in cases:
        log(f"bench_methods: {c.name} ...")
        rows += run_case(c, log)

    print("## MoNACA and the baselines: time per clip and quality\n")
    print(f"{versions()}; at start: {start_note}; at end of the table: {load_note()}.\n")
    print("Times are medians of repeated runs in this one process; ratios are against the MoNACA row of the "
          "same case in the same run. Columns: see benchmarks/bench_methods.py; measures: monaca/quality.py.\n")
    print(render(rows))
    print()

    # Growth of cost.
    lens = {r.frames: r for r in rows if r.method == "monaca" and "concatenated" in r.case}
    ext_rows = {(r.frames, r.method): r for r in rows if "concatenated" in r.case}
    sizes = sorted(lens)
    exp_convert = exp_convert_cpu = float("nan")
    if len(sizes) >= 2:
        n1, n2 = (sizes[-2], sizes[-1])
        exp_convert = growth_exponent(n1, lens[n1].convert, n2, lens[n2].convert)
        exp_convert_cpu = growth_exponent(n1, lens[n1].convert_cpu, n2, lens[n2].convert_cpu)
        print(f"Growth of cost from {n1} to {n2} frames (fitted exponent b of t ∝ F^b): "
              f"MoNACA convert end to end b = {exp_convert:.3f} (wall), {exp_convert_cpu:.3f} (CPU); "
              "in-between extraction (wall): "
              + ", ".join(f"{m} {growth_exponent(n1, ext_rows[(n1, m)].extraction, n2, ext_rows[(n2, m)].extraction):.3f}"
                          for m in METHODS) + ".\n")

    hour = None
    if not (args.quick or args.no_hour):
        log(f"bench_methods: 1-hour capture ({HOUR_FRAMES} frames) in a subprocess, timeout {args.hour_timeout:.0f} s ...")
        hour = hour_case(args.hour_timeout)
        gib = 1024 ** 3
        if hour.get("stage") == "done":
            print(f"1-hour capture: {hour['frames']} frames at 120 fps ({hour['source']} concatenated) -> "
                  f"{hour['drawings']} drawings, {hour['out_frames']} output frames. convert {hour['convert']:.1f} s "
                  f"wall ({hour['convert_cpu']:.1f} s CPU), write BVH + schedule {hour['write']:.1f} s "
                  f"({hour['output_bytes'] / 1e6:.0f} MB); peak RSS {hour['peak_rss'] / gib:.2f} GiB "
                  f"(interpreter + modules {hour['base_rss'] / gib:.2f} GiB; with the input motion built "
                  f"{hour['input_rss'] / gib:.2f} GiB).\n")
        else:
            print(f"1-hour capture: did NOT finish (returncode {hour.get('returncode')}, "
                  f"{hour['wall']:.0f} s wall, timeout {args.hour_timeout:.0f} s); last stage reached: "
                  f"{hour.get('stage', 'none')}. stderr tail: {hour.get('stderr', '')[-300:]!r}\n")

    # Targets (issue 7), checked, not asserted.
    print("### Targets (issue 7), measured here\n")
    t = []
    paper = {r.method: r for r in rows if pc and r.case == pc.name}
    if paper:
        p_mo, p_mr, p_rb = paper["monaca"], paper["morishima"], paper["roberts"]
        mo, mr, rb = p_mo.extraction, p_mr.extraction, p_rb.extraction
        t.append(["paper case: MoNACA extraction ≤ Morishima's DP",
                  f"{fmt_time(mo)} vs {fmt_time(mr)} wall, MoNACA / Morishima = {mo / mr:.3g} "
                  f"(CPU {fmt_time(p_mo.extraction_cpu)} vs {fmt_time(p_mr.extraction_cpu)}); paper 1.13",
                  "met" if mo <= mr else "missed"])
        t.append(["paper case: MoNACA extraction < 2 ms", f"{fmt_time(mo)} wall (CPU {fmt_time(p_mo.extraction_cpu)})",
                  "met" if mo < 2e-3 else "missed"])
        rd = paper[ROBERTS_DIRECT].extraction  # the paper's case always times the direct table
        t.append(["paper case: Roberts ≥ 20× MoNACA",
                  f"Roberts as the released code computes its table (every pair, point by point; the "
                  f"O(L³) the paper times) / MoNACA = {rd / mo:.3g} ({fmt_time(rd)}); with MoNACA's Gram "
                  f"table (the same selection, what `--method roberts` runs) {rb / mo:.3g} ({fmt_time(rb)}); "
                  f"paper 3.16", "met (released code's table)" if rd >= 20 * mo else "missed"])
        t.append(["(paper case, MoNACA choosing n itself)", f"{fmt_time(p_mo.auto)} = {p_mo.auto / mr:.3g}× Morishima, "
                  f"Roberts / it = {rb / p_mo.auto:.3g}", ""])
        t.append(["(the paper's times: Python in Blender, i9-11900K)",
                  f"Morishima {PAPER['morishima']} s, Roberts {PAPER['roberts']} s, MoNACA {PAPER['monaca']} s; "
                  f"here (C++) faster by: Morishima {PAPER['morishima'] / mr:.3g}×, Roberts {PAPER['roberts'] / rb:.3g}×, "
                  f"MoNACA {PAPER['monaca'] / mo:.3g}×", ""])
    if exp_convert == exp_convert:
        t.append(["convert cost exponent ≤ 1.1 (10k → 100k frames)",
                  f"{exp_convert:.3f} wall, {exp_convert_cpu:.3f} CPU",
                  "met" if max(exp_convert, exp_convert_cpu) <= 1.1 else
                  ("met on CPU time" if exp_convert_cpu <= 1.1 else "missed")])
    if hour is not None:
        if hour.get("stage") == "done":
            total = hour["convert"] + hour["write"]
            t.append(["1 hour (432,000 frames) converted < 10 s",
                      f"{total:.1f} s wall = convert {hour['convert']:.1f} s ({hour['convert_cpu']:.1f} s CPU) "
                      f"+ write {hour['write']:.1f} s", "met" if total < 10 else "missed"])
            t.append(["1 hour: peak memory < 2 GB", f"{hour['peak_rss'] / 1e9:.2f} GB peak RSS of its process",
                      "met" if hour["peak_rss"] < 2e9 else "missed"])
        else:
            t.append(["1 hour (432,000 frames) converted < 10 s", f"not finished in {hour['wall']:.0f} s", "missed"])
            t.append(["1 hour: peak memory < 2 GB", "not measured (the run did not finish)", "—"])
    print(markdown_table(["target", "measured", "verdict"], t, align="lll"))
    print(f"\nLoad at the end: {load_note()}.")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
