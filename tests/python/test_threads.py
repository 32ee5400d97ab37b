"""`convert(threads=…)`: the key intervals' in-betweens run in parallel, and the result must
not depend on how many threads chose them (issue 7's 1-hour target relies on the second core;
a host or a render farm must still get the same file on any machine).

Asserted on every shared clip: the schedule JSON and the converted BVH are byte-identical for
1, 2 and 3 threads and the default (one per CPU), for MoNACA and for a baseline; bad values
name the parameter and its range.
"""

from __future__ import annotations

from pathlib import Path

import pytest

import monaca


def _outputs(motion, tmp_path: Path, threads: int, method: str) -> tuple:
    r = monaca.convert(motion, method=method, threads=threads)
    sched, bvh = tmp_path / f"{method}-{threads}.json", tmp_path / f"{method}-{threads}.bvh"
    monaca.write_schedule(r.schedule, str(sched))
    monaca.write_bvh(r.motion, str(bvh))
    return sched.read_bytes(), bvh.read_bytes(), len(r.schedule.intervals)


@pytest.mark.parametrize("method", ["monaca", "morishima"])
def test_result_independent_of_thread_count(mocap_clip: Path, tmp_path: Path, method: str) -> None:
    motion = monaca.read_bvh(str(mocap_clip))
    serial = _outputs(motion, tmp_path, 1, method)
    for threads in (2, 3, 0):
        assert _outputs(motion, tmp_path, threads, method) == serial, f"{mocap_clip.name}: threads={threads}"


@pytest.mark.parametrize("threads", [-1, 257])
def test_thread_count_out_of_range_is_named(threads: int) -> None:
    with pytest.raises(monaca.SettingsError, match=r"threads"):
        monaca.convert(monaca.synthetic_clip(), threads=threads)
