"""Batch conversion: every BVH below a folder, in parallel processes (``monaca batch``).

:func:`convert_tree` finds every ``*.bvh`` below ``in_dir`` (any case of the suffix; files
under ``out_dir`` are left out when it lies inside ``in_dir``), converts each one in a
worker process (:class:`concurrent.futures.ProcessPoolExecutor`, ``spawn`` start method, so
it behaves the same on every platform and never forks a process holding threads) and
writes, mirroring the input tree, ``OUT_DIR/<rel>.bvh`` (the 24 fps stepped motion; or
``.glb``, ``.gltf``, ``.usda``, ``.usdc`` as ``format`` says, :mod:`monaca.writers`) and
``OUT_DIR/<rel>.json`` (the schedule), both or neither, as ``monaca convert`` does.

* **Up to date.** A clip is skipped when both outputs exist, both are at least as new as
  the input, and the schedule records the same settings as this run (so changing
  ``--koma`` converts again; ``force=True`` converts everything).
* **One bad file never stops the batch.** Every error is caught in the worker and recorded
  with its message (a MonacaError's own one-line message, else ``Type: message``). A worker
  that dies outright (a crash in native code) breaks the pool: the pool is replaced and the
  clips that were in flight are run again one at a time, each in a fresh process, so the
  culprit is found and reported ("worker process died") and the others still convert.
* **Summary.** :class:`BatchSummary` holds one :class:`ClipReport` per clip (in path
  order), is written as JSON (``"format": "monaca.batch"``, default
  ``OUT_DIR/batch_summary.json``) and prints as a table (:meth:`BatchSummary.table`).
* **Progress.** One bar over the clips on stderr (tqdm) when stderr is a terminal, or as
  ``progress`` says; nothing when piped.
"""

from __future__ import annotations

import json
import os
import sys
import time
from collections import deque
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable, Dict, List, Optional, Tuple, Union

from .errors import MonacaError, SettingsError
from .writers import FORMATS, check_format, require, write_result

if TYPE_CHECKING:
    from .pipeline import Settings

#: convert_clip's signature: (src, output, schedule, settings_json, rel) -> report dict.
Worker = Callable[[str, str, str, str, str], Dict[str, Any]]

PathLike = Union[str, "os.PathLike[str]"]

#: The summary's default file name inside the output folder.
SUMMARY_NAME = "batch_summary.json"


@dataclass
class ClipReport:
    """One clip of a batch.

    Attributes:
        path: the input, relative to the input folder (POSIX separators).
        status: ``"converted"``, ``"skipped"`` (outputs up to date) or ``"failed"``.
        outputs: the converted motion and the schedule written (or found up to date).
        frames, fps: the input's frames and rate (None when it could not be read).
        drawings, keyposes, out_frames, cuts: the conversion's counts (None unless converted).
        seconds: time spent on the clip in its worker (reading, converting, writing).
        error: the error message of a failed clip.
    """

    path: str
    status: str
    outputs: List[str] = field(default_factory=list)
    frames: Optional[int] = None
    fps: Optional[float] = None
    drawings: Optional[int] = None
    keyposes: Optional[int] = None
    out_frames: Optional[int] = None
    cuts: Optional[int] = None
    seconds: float = 0.0
    error: str = ""


@dataclass
class BatchSummary:
    """The result of :func:`convert_tree`."""

    input_dir: str
    output_dir: str
    workers: int
    clips: List[ClipReport]
    elapsed: float
    settings: Dict[str, Any] = field(default_factory=dict)
    summary_path: str = ""

    def count(self, status: str) -> int:
        return sum(c.status == status for c in self.clips)

    @property
    def converted(self) -> int:
        return self.count("converted")

    @property
    def skipped(self) -> int:
        return self.count("skipped")

    @property
    def failed(self) -> int:
        return self.count("failed")

    @property
    def failures(self) -> List[ClipReport]:
        return [c for c in self.clips if c.status == "failed"]

    @property
    def clips_per_minute(self) -> float:
        """Clips converted (not skipped) per minute of wall time."""
        done = self.converted + self.failed
        return 60.0 * done / self.elapsed if self.elapsed > 0 else 0.0

    def to_dict(self) -> Dict[str, Any]:
        return {
            "format": "monaca.batch",
            "version": 1,
            "input_dir": self.input_dir,
            "output_dir": self.output_dir,
            "workers": self.workers,
            "elapsed_s": round(self.elapsed, 4),
            "counts": {"clips": len(self.clips), "converted": self.converted, "skipped": self.skipped,
                       "failed": self.failed},
            "drawings": sum(c.drawings or 0 for c in self.clips),
            "clips": [asdict(c) for c in self.clips],
            "settings": self.settings,
        }

    def table(self, width: int = 100) -> str:
        """The summary as a text table: one row per clip, then the totals and the failures."""
        name_w = min(max([len(c.path) for c in self.clips] + [4]), 48)
        lines = [f"{'clip':<{name_w}}  {'status':<9}  {'frames':>12}  {'drawings':>8}  {'time':>7}"]
        lines.append("-" * len(lines[0]))
        for c in self.clips:
            name = c.path if len(c.path) <= name_w else "…" + c.path[-(name_w - 1):]
            frames = f"{c.frames}@{c.fps:g}" if c.frames is not None and c.fps is not None else "-"
            drawings = str(c.drawings) if c.drawings is not None else "-"
            secs = f"{c.seconds:.2f} s" if c.status != "skipped" else "-"
            status = c.status if c.status != "failed" else "FAILED"
            lines.append(f"{name:<{name_w}}  {status:<9}  {frames:>12}  {drawings:>8}  {secs:>7}")
        lines.append("-" * len(lines[0]))
        lines.append(f"{len(self.clips)} clips: {self.converted} converted, {self.skipped} skipped, {self.failed} failed; "
                     f"{sum(c.drawings or 0 for c in self.clips)} drawings; {self.elapsed:.1f} s with "
                     f"{self.workers} worker{'s' if self.workers != 1 else ''}"
                     + (f" ({self.clips_per_minute:.1f} clips/min)" if self.converted + self.failed else ""))
        if self.failures:
            lines.append("failures:")
            for c in self.failures:
                msg = " ".join(c.error.split())
                if len(msg) > width:
                    msg = msg[: width - 1] + "…"
                lines.append(f"  {c.path}: {msg}")
        return "\n".join(lines)


# --- files --------------------------------------------------------------------------------


def find_clips(in_dir: PathLike, out_dir: Optional[PathLike] = None) -> List[Path]:
    """Every ``*.bvh`` (any case) below ``in_dir``, sorted, leaving out files under
    ``out_dir``. Raises SettingsError when ``in_dir`` is not a folder."""
    root = Path(in_dir)
    if not root.is_dir():
        raise SettingsError(f"input: {root}: is not a folder", "input")
    out = Path(out_dir).resolve() if out_dir is not None else None
    clips = []
    for p in root.rglob("*"):
        if p.suffix.lower() != ".bvh" or not p.is_file():
            continue
        if out is not None and out in p.resolve().parents:
            continue
        clips.append(p)
    return sorted(clips, key=lambda p: p.relative_to(root).as_posix())


def outputs_for(rel: Path, out_dir: PathLike, format: str = "bvh") -> Tuple[Path, Path]:
    """The converted motion (in ``format``, see :data:`monaca.writers.FORMATS`) and the
    schedule written for the input ``rel`` (relative to the input folder)."""
    base = Path(out_dir) / rel
    return base.with_suffix(FORMATS[check_format(format)]), base.with_suffix(".json")


def up_to_date(src: Path, output: Path, schedule: Path, settings: Dict[str, Any]) -> bool:
    """Both outputs exist, are not older than ``src``, and the schedule was made with
    ``settings``."""
    try:
        t_src = src.stat().st_mtime_ns
        if min(output.stat().st_mtime_ns, schedule.stat().st_mtime_ns) < t_src:
            return False
        with open(schedule, encoding="utf-8") as f:
            recorded = json.load(f).get("settings")
    except (OSError, ValueError, AttributeError):
        return False
    return bool(recorded == settings)


# --- the worker ---------------------------------------------------------------------------


def convert_clip(src: str, output: str, schedule: str, settings_json: str, rel: str) -> Dict[str, Any]:
    """Converts one clip and writes its outputs, ``output`` in the format of its extension;
    never raises (a failure is reported in the returned dict, a :class:`ClipReport` as a
    dict). Runs in a worker process."""
    start = time.perf_counter()
    report: Dict[str, Any] = {"path": rel, "status": "failed", "outputs": []}
    try:
        import monaca

        settings = monaca.Settings(json.loads(settings_json))
        motion = monaca.read_bvh(src)
        report["frames"], report["fps"] = int(motion.num_frames), float(motion.fps)
        # One thread per worker: the batch runs its files in parallel processes already.
        result = monaca.convert(motion, settings, source_path=src, threads=1)
        os.makedirs(os.path.dirname(output) or ".", exist_ok=True)
        monaca.write_schedule(result.schedule, schedule)
        try:
            write_result(result, output)
        except BaseException:
            Path(schedule).unlink(missing_ok=True)
            raise
        s = result.schedule
        report.update(status="converted", outputs=[output, schedule], drawings=len(s.drawings),
                      keyposes=len(s.keyposes), out_frames=int(s.num_out_frames), cuts=len(s.cuts))
    except MonacaError as exc:
        report["error"] = str(exc)
    except MemoryError:
        report["error"] = "MemoryError: out of memory"
    except Exception as exc:  # never stop the batch for one bad file
        report["error"] = f"{type(exc).__name__}: {exc}"
    report["seconds"] = time.perf_counter() - start
    return report


def _pool(workers: int) -> ProcessPoolExecutor:
    import multiprocessing

    return ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"))


def _run_alone(job: Tuple[str, str, str, str, str], worker: Worker = convert_clip) -> Dict[str, Any]:
    """Runs one job in a fresh single-worker pool; a dead worker becomes a failure."""
    start = time.perf_counter()
    pool = _pool(1)
    try:
        report: Dict[str, Any] = pool.submit(worker, *job).result()
        return report
    except BrokenProcessPool:
        return {"path": job[4], "status": "failed", "outputs": [], "seconds": time.perf_counter() - start,
                "error": "worker process died while converting this clip (a crash in native code?)"}
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def default_workers() -> int:
    """The CPUs this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not on Linux
        return max(1, os.cpu_count() or 1)


def convert_tree(in_dir: PathLike, out_dir: PathLike, *, workers: Optional[int] = None, settings: Optional[Settings] = None,
                 force: bool = False, progress: Optional[bool] = None,
                 summary_path: Optional[PathLike] = None, format: str = "bvh", _worker: Optional[Worker] = None,
                 **overrides: Any) -> BatchSummary:
    """Converts every BVH below ``in_dir`` into ``out_dir`` (see the module docstring).

    Args:
        in_dir, out_dir: the folders (``out_dir`` is created).
        workers: processes (default: the CPUs available).
        settings: :class:`monaca.Settings` for every clip (keyword ``overrides`` on top).
        force: convert clips whose outputs are up to date too.
        progress: a progress bar on stderr; None: when stderr is a terminal.
        summary_path: the summary JSON (default ``out_dir/batch_summary.json``).
        format: the output format, one of :data:`monaca.writers.FORMATS` (default ``"bvh"``).
        _worker: tests only: a stand-in for :func:`convert_clip` (same arguments and result).

    Raises:
        SettingsError: ``in_dir`` is not a folder, equals ``out_dir``, a bad setting,
            worker count or format. Nothing a single clip does raises.
        MissingPackageError: an OpenUSD format without usd-core (``pip install 'monaca[usd]'``).
    """
    import monaca
    from tqdm import tqdm

    start = time.perf_counter()
    worker = convert_clip if _worker is None else _worker
    root, out = Path(in_dir), Path(out_dir)
    n_workers = default_workers() if workers is None else int(workers)
    if not 1 <= n_workers <= 256:
        raise SettingsError(f"workers: expected 1..256, got {n_workers}", "workers")
    if root.is_dir() and out.exists() and root.resolve() == out.resolve():
        raise SettingsError("output: must differ from the input folder (the outputs would replace the inputs)",
                            "output")
    fmt = check_format(format)
    require(fmt)
    s = (settings or monaca.Settings()).copy(**overrides)
    settings_dict = s.to_dict()
    settings_json = s.to_json()
    clips = find_clips(root, out)
    out.mkdir(parents=True, exist_ok=True)

    reports: Dict[str, ClipReport] = {}
    jobs = []
    for src in clips:
        rel = src.relative_to(root)
        output, sched = outputs_for(rel, out, fmt)
        key = rel.as_posix()
        if not force and up_to_date(src, output, sched, settings_dict):
            reports[key] = ClipReport(path=key, status="skipped", outputs=[str(output), str(sched)])
            continue
        jobs.append((str(src), str(output), str(sched), settings_json, key))
    # largest first: better balance between the workers
    jobs.sort(key=lambda j: -os.path.getsize(j[0]))

    enabled = sys.stderr.isatty() if progress is None else bool(progress)
    bar = tqdm(total=len(clips), initial=len(reports), desc="batch", unit="clip", disable=not enabled,
               file=sys.stderr, dynamic_ncols=True)

    def record(d: Dict[str, Any]) -> None:
        reports[d["path"]] = ClipReport(**d)
        bar.update(1)
        bar.set_postfix_str(f"{d['path']}" + (f" ({sum(r.status == 'failed' for r in reports.values())} failed)"
                                              if any(r.status == "failed" for r in reports.values()) else ""))

    try:
        if jobs:
            pending = deque(jobs)
            pool = _pool(min(n_workers, len(jobs)))
            inflight: Dict[Any, Tuple[Any, ...]] = {}
            try:
                while pending or inflight:
                    while pending and len(inflight) < n_workers:
                        job = pending.popleft()
                        inflight[pool.submit(worker, *job)] = job
                    done, _ = wait(list(inflight), return_when=FIRST_COMPLETED)
                    suspects = []
                    for fut in done:
                        job = inflight.pop(fut)
                        try:
                            record(fut.result())
                        except BrokenProcessPool:
                            suspects.append(job)
                        except Exception as exc:  # e.g. a result that cannot be sent back
                            record({"path": job[4], "status": "failed", "outputs": [], "seconds": 0.0,
                                    "error": f"{type(exc).__name__}: {exc}"})
                    if suspects:  # a worker died: find the culprit, go on with a new pool
                        suspects.extend(inflight.values())
                        inflight.clear()
                        pool.shutdown(wait=False, cancel_futures=True)
                        for job in suspects:
                            record(_run_alone(job, worker))
                        pool = _pool(min(n_workers, max(len(pending), 1)))
            finally:
                pool.shutdown(wait=True, cancel_futures=True)
    finally:
        bar.close()

    summary = BatchSummary(
        input_dir=str(root), output_dir=str(out), workers=n_workers,
        clips=[reports[k] for k in sorted(reports)], elapsed=time.perf_counter() - start,
        settings=settings_dict)
    target = Path(summary_path) if summary_path is not None else out / SUMMARY_NAME
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = target.with_name(target.name + ".tmp")
    tmp.write_text(json.dumps(summary.to_dict(), indent=2) + "\n", encoding="utf-8")
    os.replace(tmp, target)
    summary.summary_path = str(target)
    return summary


__all__ = [
    "SUMMARY_NAME",
    "ClipReport",
    "BatchSummary",
    "find_clips",
    "outputs_for",
    "up_to_date",
    "convert_clip",
    "convert_tree",
    "default_workers",
]
