"""Exports the hard key intervals of the shared CMU captures as small in-repo fixtures
(tests/data/intervals/), so that the in-between solver's regression tests run without
../shared (issue 15). Only CMU clips: the Bandai Namco licence forbids sharing adapted
material, and a projected trajectory is one.

    .venv/bin/python scripts/export_interval_fixtures.py

Each fixture is one interval's 2D trajectories as the in-between stage sees them (units of H,
float32, the main joints where the whole skeleton is not needed), its joint weights W_j, its
fastest frame k_h and what makes it hard; tests/python/test_partition_fixtures.py reads them.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
MOCAP = ROOT.parent / "shared" / "mocap"
OUT = ROOT / "tests" / "data" / "intervals"

sys.path.insert(0, str(ROOT / "tests" / "python"))

import monaca  # noqa: E402
import test_partition_mocap as T  # noqa: E402  (the mocap test's scaffolding: one camera, main joints)


def from_scaffolding(clip: str, start: int):
    for a, b, iv, W in T.intervals(MOCAP / clip):
        if a == start:
            return iv, W
    raise KeyError((clip, start))


def from_conversion(clip: str, index: int, **settings):
    """One interval of a conversion. The fixtures made before issue 20 (extremes as key poses)
    name keyposes__extremes=False, so that they stay the intervals their tests were written for."""
    r = monaca.convert(monaca.read_bvh(str(MOCAP / clip)), **settings)
    iv = r.schedule.intervals[index]
    return r.interval_projection(index), np.asarray(r.analysis.weights[index]), (iv.start, iv.end)


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    cases = []

    def save(name: str, X, W, source: str, why: str, **extra) -> None:
        X = np.ascontiguousarray(X, dtype=np.float32).astype(np.float64)
        W = np.asarray(W, dtype=np.float64)
        np.savez_compressed(OUT / f"{name}.npz", positions=X.astype(np.float32), weights=W)
        kh = monaca.partition.fastest_frame(X)
        cases.append({"name": name, "source": source, "frames": int(X.shape[0]), "joints": int(X.shape[1]),
                      "fastest_frame": int(kh), "why": why, **extra})

    X, W = from_scaffolding("cmu/iclone_cc/002_08.bvh", 1224)
    save("002_08_1224_1498", X, W, "cmu/iclone_cc/002_08.bvh [1224, 1498], main joints, one camera",
         "60 fps resampled (steps in equal pairs), a flat speed over 200 frames and still ends: dense counts "
         "(5 frames per segment) cannot all be spaced unimodally; the old engine's hardest case",
         counts=[10, 30, 50, 53])
    X, W = from_scaffolding("cmu/cgspeed_mb/05_02.bvh", 95)
    save("05_02_95_219", X, W, "cmu/cgspeed_mb/05_02.bvh [95, 219], main joints, one camera",
         "the motion speeds up into the end key; the old engine's Catmull-Rom and natural cubic failures at "
         "n = 22, 23", counts=[5, 12, 22, 23])
    X, W = from_scaffolding("cmu/cgspeed_mb/05_02.bvh", 219)
    save("05_02_219_290", X, W, "cmu/cgspeed_mb/05_02.bvh [219, 290], main joints, one camera",
         "even spacing's D is jagged frame to frame (a 120 fps capture with a rate-halved look): one frame "
         "moves the spread from 0.3% to 30%", counts=[1, 2, 3])
    X, W, span = from_conversion("cmu/cgspeed_mb/05_02.bvh", 0, keyposes=1, inbetweens=1, keyposes__extremes=False)
    main = sorted(set(int(v) for v in monaca.detect_roles(monaca.read_bvh(str(MOCAP / "cmu/cgspeed_mb/05_02.bvh")))
                      .as_dict().values()))
    save("05_02_long", X[:, main], W[main], f"cmu/cgspeed_mb/05_02.bvh {list(span)} with --keyposes 1, the "
         "pipeline's camera, the 14 main joints",
         "892 frames with 40 in-betweens (the issue's cost cliff): beyond the exact programme's budget, so a "
         "grid and window passes", counts=[40])
    X, W, span = from_conversion("cmu/cgspeed_mb/05_13.bvh", 7, keyposes__extremes=False)
    save("05_13_fast_even", X, W, f"cmu/cgspeed_mb/05_13.bvh {list(span)}, the pipeline's camera, every joint",
         "detected fast, but its speed is even: no span around k_h carries half of D with its 8 in-betweens, "
         "so the fast rule is not applied", counts=[8])
    X, W, span = from_conversion("cmu/iclone_cc/006_14.bvh", 6, keyposes__extremes=False)  # [308, 409], fast
    save("006_14_shot", X, W, f"cmu/iclone_cc/006_14.bvh {list(span)}, the pipeline's camera, every joint",
         "the basketball shot: a fast interval whose omission and obake apply", counts=[4, 6])
    # Since issue 20 the extremes join the key poses: --keyposes 1 --inbetweens 40 gives five
    # intervals, the first 432 frames long with 28 in-betweens (the slots' limit) and the fourth fast.
    X, W, span = from_conversion("cmu/cgspeed_mb/05_02.bvh", 0, keyposes=1, inbetweens=40)
    save("05_02_432", X, W, f"cmu/cgspeed_mb/05_02.bvh {list(span)} with --keyposes 1 --inbetweens 40, the "
         "pipeline's camera, every joint",
         "432 frames with 28 in-betweens: every frame fits the pass budget, but above the coarse first "
         "attempt's 3e6 states, so every second frame and windows first", counts=[28])
    X, W, span = from_conversion("cmu/cgspeed_mb/05_02.bvh", 3, keyposes=1, inbetweens=40)
    save("05_02_fast_260", X, W, f"cmu/cgspeed_mb/05_02.bvh {list(span)} with --keyposes 1 --inbetweens 40, "
         "the pipeline's camera, every joint",
         "a fast interval of 260 frames with 15 in-betweens: the fast rule's three phases put it above the "
         "coarse first attempt's states too", counts=[15])
    (OUT / "README.json").write_text(json.dumps({"made_by": "scripts/export_interval_fixtures.py",
                                                 "units": "H (the character height)", "cases": cases}, indent=2)
                                     + "\n")
    for c in cases:
        print(c["name"], c["frames"], "frames", c["joints"], "joints")


if __name__ == "__main__":
    main()
