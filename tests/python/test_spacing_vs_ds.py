"""MoNACA's spacing against even downsampling on measures the solver does not optimize
(issue 15: "Against DS"), over every shared clip converted with the default settings and by
``method="ds"`` with the same key poses and counts.

* **Screen displacement between drawings.** For each key interval that is not fast and has at
  least two in-betweens, the drawings' (keys and in-betweens) main joints (the ten roles of
  Figure 2) are taken in the interval's own 2D view (``interval_projection``, units of H);
  s_k is their mean displacement from drawing k to drawing k + 1, and the interval *jumps*
  when two consecutive s differ by more than 5× (a hold, then a pop). The share of such
  intervals must be no more than DS's. This is not MoNACA's D (no curve, no per-joint
  normalization, no entropy weights, fewer joints).
* **Stepped DTW error** (quality.stepped_error: the sequence of drawn poses against every
  source frame, RMS over the same non-fast intervals, frame-weighted): MoNACA's at most
  1.1× DS's.

Measured when this was written: jumps in 0 of the 81 intervals for MoNACA, in 8 for DS;
stepped error 0.0224 H against 0.0243 H (0.92×).
"""

from __future__ import annotations

from functools import lru_cache
from typing import List, Tuple

import numpy as np
import pytest

import monaca
from monaca.plots import MAIN_ROLES
from monaca.quality import stepped_error, total_error

pytestmark = pytest.mark.mocap


@lru_cache(maxsize=None)
def _pair(path: str):
    m = monaca.read_bvh(path)
    r = monaca.convert(m)
    ds = monaca.convert(m, method="ds")
    return r, ds


def _main_joints(result) -> List[int]:
    roles = result.analysis.roles.as_dict()
    return sorted({int(roles[name]) for name in MAIN_ROLES if name in roles})


def _jump_and_error(result, schedule, i: int, joints: List[int]) -> Tuple[float, float, int]:
    """(largest ratio of consecutive screen displacements, stepped error, frames) of interval i
    of `schedule` (drawn through `result`'s analysis, which both schedules share)."""
    iv = schedule.intervals[i]
    src = result.interval_projection(i)
    frames = [0, *(f - iv.start for f in iv.inbetweens), iv.end - iv.start]
    pts = src[frames][:, joints]
    s = np.linalg.norm(np.diff(pts, axis=0), axis=2).mean(axis=1)
    ratio = 1.0
    for a, b in zip(s[:-1], s[1:]):
        lo, hi = min(a, b), max(a, b)
        if hi > 1e-9:
            ratio = max(ratio, hi / lo if lo > 0 else np.inf)
    return ratio, stepped_error(src, frames), src.shape[0] * src.shape[1]


def test_monaca_jumps_no_more_than_ds_and_is_as_faithful(mocap_clips):
    jumps = {"monaca": 0, "ds": 0}
    errors = {"monaca": [], "ds": []}
    lengths: List[int] = []
    spaced = 0
    for clip in mocap_clips:
        r, ds = _pair(str(clip))
        joints = _main_joints(r)
        assert [iv.start for iv in r.schedule.intervals] == [iv.start for iv in ds.schedule.intervals]
        for i, iv in enumerate(r.schedule.intervals):
            if iv.fast or len(iv.inbetweens) < 2:
                continue
            assert len(ds.schedule.intervals[i].inbetweens) == len(iv.inbetweens), (clip.name, i)
            spaced += 1
            for name, sch in (("monaca", r.schedule), ("ds", ds.schedule)):
                ratio, err, n = _jump_and_error(r, sch, i, joints)
                jumps[name] += ratio > 5.0
                errors[name].append(err)
            lengths.append(n)
    assert spaced >= 50
    ours, theirs = total_error(errors["monaca"], lengths), total_error(errors["ds"], lengths)
    print(f"\nnon-fast intervals with >= 2 in-betweens: {spaced}; jumps > 5x: MoNACA {jumps['monaca']}, "
          f"DS {jumps['ds']}; stepped DTW error: MoNACA {ours:.4f} H, DS {theirs:.4f} H ({ours / theirs:.2f}x)")
    assert jumps["monaca"] <= jumps["ds"]
    assert ours <= 1.1 * theirs
