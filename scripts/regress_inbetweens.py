"""Before/after check of an in-between engine change on every shared clip.

    .venv/bin/python scripts/regress_inbetweens.py dump BEFORE.json   # on the old build
    .venv/bin/python scripts/regress_inbetweens.py dump AFTER.json    # on the new build
    .venv/bin/python scripts/regress_inbetweens.py compare BEFORE.json AFTER.json

`dump` converts every BVH under ../shared/mocap under each setting of SETTINGS (the defaults,
each curve, even spacing, few key poses with fixed and automatic counts, koma 2, no extremes,
no fast motion) and writes every interval's frames, exact D, count, relaxation, passes and
stepped error. `compare` lists the intervals that differ, and says how many placements
changed and in how many the stepped error (the solver's objective) rose. A speed-up meant to
change nothing must show no difference; one that may (a heuristic's bound) shows what it
changed. To dump an older commit, install it aside, e.g.
``git worktree add /tmp/old REV && pip install --no-deps --no-build-isolation --target
/tmp/oldpkg /tmp/old`` and run with ``PYTHONPATH=/tmp/oldpkg``. The files stay outside the
repository (they derive from the shared captures).
"""

from __future__ import annotations

import json
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any, Dict, List, Tuple

MOCAP = Path(__file__).resolve().parents[1].parent / "shared" / "mocap"

#: name -> settings overrides (monaca.Settings' dict form).
SETTINGS: Dict[str, Dict[str, Any]] = {
    "default": {},
    "natural": {"inbetweens": {"curve": "natural_cubic"}},
    "linear": {"inbetweens": {"curve": "linear"}},
    "even": {"inbetweens": {"spacing": "even"}},
    "keys3": {"keyposes": {"count": 3}},
    "keys3-nofast": {"keyposes": {"count": 3}, "fast": {"enabled": False}},
    "koma2": {"timing": {"koma": 2}},
    "no-extremes": {"keyposes": {"extremes": False}},
    "keys1-n12": {"keyposes": {"count": 1}, "inbetweens": {"count": 12}},
    "keys1-n30": {"keyposes": {"count": 1}, "inbetweens": {"count": 30}},
    "keys1-n40": {"keyposes": {"count": 1}, "inbetweens": {"count": 40}},
    "keys1-n40-no-extremes": {"keyposes": {"count": 1, "extremes": False}, "inbetweens": {"count": 40}},
    "keys2-auto": {"keyposes": {"count": 2}},
    "keys1-n30-natural": {"keyposes": {"count": 1}, "inbetweens": {"count": 30, "curve": "natural_cubic"}},
    "keys1-n30-koma2": {"keyposes": {"count": 1}, "inbetweens": {"count": 30}, "timing": {"koma": 2}},
    "keys1-n60-koma2-no-extremes": {"keyposes": {"count": 1, "extremes": False}, "inbetweens": {"count": 60},
                                    "timing": {"koma": 2}},
}
FIELDS = ("frames", "distances", "count", "requested", "relaxation", "passes", "stepped_error")


def convert(job: Tuple[str, str, Dict[str, Any]]) -> Tuple[str, Dict[str, Any], float]:
    import monaca

    clip, name, overrides = job
    motion = monaca.read_bvh(clip)
    t0 = time.perf_counter()
    r = monaca.convert(motion, monaca.Settings(overrides))
    seconds = time.perf_counter() - t0
    intervals = []
    for ib in r.analysis.inbetweens:
        row = {f: getattr(ib, f) for f in FIELDS}
        row["frames"] = [int(f) for f in row["frames"]]
        row["distances"] = [float(d) for d in row["distances"]]
        row["relaxation"] = str(row["relaxation"])
        intervals.append(row)
    return f"{Path(clip).name}:{name}", {"keys": [int(k) for k in r.schedule.keyposes], "intervals": intervals}, seconds


def dump(out: str) -> None:
    clips = sorted(str(p) for p in MOCAP.rglob("*.bvh"))
    if not clips:
        sys.exit(f"regress_inbetweens: no BVH under {MOCAP}")
    jobs = [(c, name, o) for c in clips for name, o in SETTINGS.items()]
    results: Dict[str, Any] = {}
    times: Dict[str, float] = {}
    with ProcessPoolExecutor(2) as pool:
        for key, value, seconds in pool.map(convert, jobs):
            results[key] = value
            times[key] = seconds
    Path(out).write_text(json.dumps({"conversions": results, "seconds": times}))
    print(f"{len(jobs)} conversions, {sum(times.values()):.1f} s of converting -> {out}")


def compare(before_path: str, after_path: str) -> None:
    before, after = (json.loads(Path(p).read_text()) for p in (before_path, after_path))
    a, b = before["conversions"], after["conversions"]
    differ = placements = worse = 0
    for key in sorted(set(a) & set(b)):
        if a[key] == b[key]:
            continue
        differ += 1
        if a[key]["keys"] != b[key]["keys"]:
            print(f"{key}: key poses differ")
            continue
        for i, (u, v) in enumerate(zip(a[key]["intervals"], b[key]["intervals"])):
            if u == v:
                continue
            changed: List[str] = [f for f in FIELDS if u[f] != v[f]]
            print(f"{key} interval {i}: {', '.join(changed)}; stepped error {u['stepped_error']:.5f} -> "
                  f"{v['stepped_error']:.5f}, count {u['count']} -> {v['count']}, passes {u['passes']} -> {v['passes']}")
            if "frames" in changed:
                placements += 1
                worse += v["stepped_error"] > u["stepped_error"] * (1 + 1e-9)
    ta, tb = before["seconds"], after["seconds"]
    print(f"{differ} of {len(set(a) & set(b))} conversions differ; {placements} placements changed, "
          f"the stepped error higher in {worse}; converting {sum(ta.values()):.1f} s -> {sum(tb.values()):.1f} s")


def main() -> None:
    if len(sys.argv) == 3 and sys.argv[1] == "dump":
        dump(sys.argv[2])
    elif len(sys.argv) == 4 and sys.argv[1] == "compare":
        compare(sys.argv[2], sys.argv[3])
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main()
