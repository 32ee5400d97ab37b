"""Each key interval is measured through its own cut's camera, end key included.

A key frame ends one interval and starts the next; when a cut falls there the two intervals
see that frame through different cameras. The in-between stage must measure interval i (its
D of Algorithm 1, the DTW count) wholly through interval i's camera, and the quality
measures must see what the pipeline saw. Asserted on every shared clip, with cuts on and
with a short minimum cut duration so that clips get several cuts.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest

import monaca
from monaca import quality
from monaca import view as V
from monaca.partition import segment_distances


@lru_cache(maxsize=None)
def _converted(path: str):
    motion = monaca.read_bvh(path)
    return monaca.convert(motion, **{"cuts.min_duration": 0.5})


def _cut_of_interval(result) -> list:
    cut = {}
    for d in result.schedule.drawings:
        if d.role == "key" and d.interval not in cut:
            cut[d.interval] = d.cut
    return [cut[i] for i in range(len(result.schedule.intervals))]


def test_interval_seen_through_its_own_camera(mocap_clip: Path) -> None:
    r = _converted(str(mocap_clip))
    world = np.asarray(r.working.world_positions(), dtype=np.float64)
    H = float(r.analysis.height)
    cuts = _cut_of_interval(r)
    boundaries = 0
    for i, iv in enumerate(r.schedule.intervals):
        cam = r.schedule.cuts[cuts[i]].camera
        expected = V.project(world[iv.start : iv.end + 1], cam.to_dict(), H)
        got = r.interval_projection(i)
        where = f"{mocap_clip.name} interval {i}"
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12, err_msg=where)
        if i + 1 < len(cuts) and cuts[i + 1] != cuts[i]:
            boundaries += 1
            # `projected` keeps the next interval's view of the shared key.
            nxt = V.project(world[iv.end : iv.end + 1], r.schedule.cuts[cuts[i + 1]].camera.to_dict(), H)[0]
            np.testing.assert_allclose(r.analysis.projected[iv.end], nxt, rtol=0, atol=1e-12, err_msg=where)
        ib = r.analysis.inbetweens[i]
        if iv.inbetweens and not iv.fast and iv.end - iv.start >= 2:
            frames = [0] + [f - iv.start for f in iv.inbetweens] + [iv.end - iv.start]
            D = segment_distances(got, frames, iv.curve, r.analysis.weights[i])
            np.testing.assert_allclose(D, ib.distances, rtol=1e-12, atol=1e-15, err_msg=where)
    if len(r.schedule.cuts) > 1:
        assert boundaries == len(r.schedule.cuts) - 1


def test_quality_sees_what_the_pipeline_saw(mocap_clip: Path) -> None:
    r = _converted(str(mocap_clip))
    q = quality.quality(r)
    for i, iv in enumerate(r.schedule.intervals):
        ib = r.analysis.inbetweens[i]
        if not iv.inbetweens or iv.fast or iv.end - iv.start < 2:
            continue
        assert q.c1[i] == bool(ib.c1) and q.c2[i] == bool(ib.c2), f"{mocap_clip.name} interval {i}"


@pytest.mark.parametrize("clip", ["cmu/cgspeed_mb/05_13.bvh"])
def test_some_clip_has_a_cut_inside(mocap_dir: Path, clip: str) -> None:
    path = mocap_dir / clip
    if not path.exists():
        pytest.skip("shared capture missing")
    assert len(_converted(str(path)).schedule.cuts) > 1
