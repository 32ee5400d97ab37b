"""Shared helpers of the benchmarks: timing, long clips made by concatenation, the shared
captures, isolated runs for peak memory, and markdown tables.

Timing model (issue 7): timeit's (one call per run, the garbage collector off, a number of
repeats), the median reported (and the best, and the median CPU time of the process: the
machine is shared, and wall time then includes waiting for a core); every ratio is between
two measurements of the same run of the same process. Nothing here asserts a time.
"""

from __future__ import annotations

import gc
import json
import math
import os
import platform
import statistics
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Iterable, List, NamedTuple, Optional, Sequence

ROOT = Path(__file__).resolve().parents[1]
MOCAP = ROOT.parent / "shared" / "mocap"
WORKING_FPS = 120.0


class Timing(NamedTuple):
    """A measurement: median and best wall time of ``runs`` calls, and the median CPU time
    of this process over a call (seconds). On a busy machine wall time includes the time
    the process waited for a core; CPU time does not."""

    median: float
    best: float
    runs: int
    cpu: float = float("nan")


def measure(stmt: Callable[[], object], setup: Callable[[], object] = lambda: None,
            repeat: int = 5) -> Timing:
    """Times ``stmt`` ``repeat`` times, one call per run, ``setup`` before each (untimed),
    with the garbage collector off during the call — timeit's model (``Timer.repeat(repeat,
    number=1)``), recording the process CPU time of each call beside the wall time."""
    wall, cpu = [], []
    for _ in range(max(1, repeat)):
        setup()
        gc_was_on = gc.isenabled()
        gc.disable()
        try:
            c0, w0 = time.process_time(), time.perf_counter()
            stmt()
            w1, c1 = time.perf_counter(), time.process_time()
        finally:
            if gc_was_on:
                gc.enable()
        wall.append(w1 - w0)
        cpu.append(c1 - c0)
    return Timing(statistics.median(wall), min(wall), len(wall), statistics.median(cpu))


def load_note() -> str:
    """CPUs and load average now: the benchmarks share the machine."""
    try:
        la = os.getloadavg()
        load = f"load average {la[0]:.2f} / {la[1]:.2f} / {la[2]:.2f} (1 / 5 / 15 min)"
    except OSError:
        load = "load average unknown"
    return f"{os.cpu_count()} CPUs, {load}"


def versions() -> str:
    import numpy as np

    import monaca

    return (f"monaca {getattr(monaca, '__version__', '?')}, numpy {np.__version__}, "
            f"Python {platform.python_version()}, {platform.machine()}")


def fmt_time(seconds: float) -> str:
    """Seconds in a readable unit (µs, ms or s, 3 significant digits)."""
    if seconds != seconds:  # NaN
        return "—"
    if seconds < 1e-3:
        return f"{seconds * 1e6:.3g} µs"
    if seconds < 1.0:
        return f"{seconds * 1e3:.3g} ms"
    return f"{seconds:.3g} s"


def growth_exponent(n1: float, t1: float, n2: float, t2: float) -> float:
    """b in t ∝ n^b through two points (log-log slope)."""
    if n1 <= 0 or n2 <= 0 or t1 <= 0 or t2 <= 0 or n1 == n2:
        return float("nan")
    return math.log(t2 / t1) / math.log(n2 / n1)


def markdown_table(headers: Sequence[str], rows: Iterable[Sequence[object]],
                   align: Optional[str] = None) -> str:
    """A GitHub pipe table; ``align`` one letter per column (l, r, c), default text left,
    the rest right."""
    rows = [[str(c) for c in r] for r in rows]
    if align is None:
        align = "l" + "r" * (len(headers) - 1)
    rule = {"l": ":--", "r": "--:", "c": ":-:"}
    out = ["| " + " | ".join(headers) + " |",
           "|" + "|".join(rule[a] for a in align) + "|"]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(out)


# --- clips ---------------------------------------------------------------------------------


def shared_clips() -> List[Path]:
    """Every BVH file under ../shared/mocap (empty when the captures are absent)."""
    return sorted(MOCAP.rglob("*.bvh")) if MOCAP.is_dir() else []


def frames_at_working_rate(motion) -> int:
    return int(round(motion.num_frames * WORKING_FPS / motion.fps))


def longest_clip() -> Optional[Path]:
    """The shared clip with the most frames at the working rate (120 fps)."""
    import monaca

    clips = shared_clips()
    if not clips:
        return None
    return max(clips, key=lambda p: frames_at_working_rate(monaca.read_bvh(str(p))))


def at_working_rate(motion):
    return motion if abs(motion.fps - WORKING_FPS) < 1e-9 else motion.resample(WORKING_FPS)


def ping_pong_frames(num_frames: int, length: int, start: int = 0) -> List[int]:
    """Frame indices ``start, …, F-1, F-2, …, start, start+1, …`` of total ``length``: a clip
    played forward, then backward, and so on. Unlike a plain repetition there is no jump at
    the seams (no teleport of the root, no pose discontinuity), so the speed profile of the
    long clip is the clip's own, repeated."""
    if num_frames - start < 2:
        raise ValueError("need at least two frames to concatenate")
    period = list(range(start, num_frames)) + list(range(num_frames - 2, start, -1))
    reps = -(-length // len(period))
    return (period * reps)[:length]


def concatenated(motion, length: int, start: int = 0):
    """``motion`` (frames ``start..``) concatenated forward/backward to ``length`` frames at
    its own rate (:func:`ping_pong_frames`)."""
    return motion.select_frames(ping_pong_frames(motion.num_frames, length, start), motion.fps)


def tpose_excluded_start(motion) -> int:
    """The first usable frame of a clip (1 when frame 0 is a synthetic T-pose)."""
    from monaca import analysis as A

    s = A.speed_distribution(motion)
    return int(A.detect_tpose_frame(s).first_usable_frame)


# --- isolated runs -------------------------------------------------------------------------


@dataclass
class IsolatedRun:
    ok: bool
    result: dict
    returncode: Optional[int]
    stderr: str
    wall: float


def run_isolated(code: str, args: Sequence[str] = (), timeout: Optional[float] = None) -> IsolatedRun:
    """Runs ``code`` in a fresh Python (this interpreter) so that its peak memory is its own.
    The code prints one JSON object on its last stdout line; that is ``result``. On a
    timeout the child is killed and ``ok`` is False."""
    import time

    t0 = time.perf_counter()
    try:
        p = subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True,
                           timeout=timeout, cwd=str(ROOT))
    except subprocess.TimeoutExpired as e:
        err = e.stderr.decode() if isinstance(e.stderr, bytes) else (e.stderr or "")
        out = e.stdout.decode() if isinstance(e.stdout, bytes) else (e.stdout or "")
        partial = {}
        for line in out.splitlines():
            if line.startswith("{"):
                try:
                    partial = json.loads(line)
                except ValueError:
                    pass
        return IsolatedRun(False, partial, None, err, time.perf_counter() - t0)
    wall = time.perf_counter() - t0
    result = {}
    for line in p.stdout.splitlines():
        if line.startswith("{"):
            try:
                result = json.loads(line)
            except ValueError:
                pass
    return IsolatedRun(p.returncode == 0 and bool(result), result, p.returncode, p.stderr, wall)


#: Prelude for isolated children: peak resident memory of this process so far, in bytes.
PEAK_RSS_PRELUDE = r'''
import json, resource, sys, time
def _status_bytes(field):
    """A memory line of /proc/self/status (kB) in bytes, or None where there is none."""
    try:
        for line in open("/proc/self/status"):
            if line.startswith(field + ":"):
                return int(line.split()[1]) * 1024
    except OSError:
        pass
    return None
def peak_rss():
    """Peak resident set size of this process (VmHWM; ru_maxrss as a fallback), bytes."""
    v = _status_bytes("VmHWM")
    return v if v is not None else resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
def current_rss():
    v = _status_bytes("VmRSS")
    return v if v is not None else 0
'''
