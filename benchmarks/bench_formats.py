"""Writing each output format against writing BVH (issue 18), for the 1-hour case.

    .venv/bin/python benchmarks/bench_formats.py [--quick] [--repeat N]

The 1-hour 120 fps capture of bench_methods.py (432,000 frames: cmu/cgspeed_mb/05_13.bvh
concatenated forward and backward, the synthetic clip when the captures are absent) is
converted once (untimed here; bench_methods.py times it); then each writer writes that one
result into a temporary folder, N times (median; one call per run, the garbage collector
off):

  bvh    monaca.write_bvh(result.motion): every output frame (86,400), holds repeated (C++)
  glb    monaca.write_gltf to .glb: one STEP key per drawing, the mesh, extras (C++)
  gltf   the same as JSON with the buffer in a base64 data URI (C++)
  usda   monaca.write_usd to .usda: one time sample per drawing (usd-core, text)
  usdc   monaca.write_usd to .usdc (usd-core, crate)

Every write is atomic (temporary file, then rename), as in use. The ratio is the format's
median over BVH's, both measured in this run of this process; the size is the file's.
--quick writes the longest shared clip instead of the hour. Nothing is asserted.
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _timing import (  # noqa: E402
    MOCAP,
    concatenated,
    fmt_time,
    load_note,
    longest_clip,
    markdown_table,
    measure,
    tpose_excluded_start,
    versions,
)

import monaca  # noqa: E402
from monaca import writers  # noqa: E402

HOUR_FRAMES = 432_000  # as bench_methods.py


def log(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def case(quick: bool):
    """(name, motion) of the case to write."""
    if quick:
        clip = longest_clip()
        if clip is not None:
            return clip.relative_to(MOCAP).as_posix(), monaca.read_bvh(str(clip))
        return "synthetic clip", monaca.synthetic_clip()
    jump = MOCAP / "cmu" / "cgspeed_mb" / "05_13.bvh"
    if jump.exists():
        m, name = monaca.read_bvh(str(jump)), "05_13"
        start = tpose_excluded_start(m)
    else:
        m, name, start = monaca.synthetic_clip(), "synthetic", 0
    return f"1 hour at 120 fps ({HOUR_FRAMES:,} frames of {name})", concatenated(m, HOUR_FRAMES, start)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="the longest shared clip instead of the 1-hour case")
    ap.add_argument("--repeat", type=int, default=3, help="runs per format (default 3)")
    args = ap.parse_args(argv)

    name, motion = case(args.quick)
    log(f"bench_formats: converting {name} ...")
    t = time.perf_counter()
    result = monaca.convert(motion)
    t_convert = time.perf_counter() - t
    del motion
    s = result.schedule
    tmp = Path(tempfile.mkdtemp(prefix="monaca-formats-"))
    rows, times = [], {}
    try:
        for fmt, ext in writers.FORMATS.items():
            if fmt in ("usda", "usdc"):
                try:
                    writers.require(fmt)
                except monaca.MissingPackageError as exc:
                    log(f"bench_formats: {fmt} skipped: {exc}")
                    continue
            out = tmp / f"result{ext}"
            log(f"bench_formats: writing {out.name} x{args.repeat} ...")
            tm = measure(lambda: writers.write_result(result, out), repeat=args.repeat)
            times[fmt] = tm
            rows.append((fmt, out.stat().st_size))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)

    base = times["bvh"].median
    table = markdown_table(
        ["format", "write (median)", "best", "CPU", "file size", "vs BVH"],
        [(f"`{ext_of(fmt)}`", fmt_time(times[fmt].median), fmt_time(times[fmt].best), fmt_time(times[fmt].cpu),
          f"{size / 1e6:.1f} MB", f"{times[fmt].median / base:.2f}×") for fmt, size in rows])
    print(f"### Writing each output format (issue 18)\n")
    print(f"{name}: {len(s.drawings):,} drawings over {s.num_out_frames:,} output frames at {s.fps_out:g} fps, "
          f"{len(s.cuts)} cut(s), {result.drawings.num_joints} joints; converted once in {t_convert:.1f} s "
          f"(not part of the times). Medians of {args.repeat} writes of that one result; the ratio is each "
          f"format's median over BVH's, both from this run.\n")
    print(table)
    print(f"\n{versions()}; {load_note()}.")
    return 0


def ext_of(fmt: str) -> str:
    return writers.FORMATS[fmt]


if __name__ == "__main__":
    sys.exit(main())
