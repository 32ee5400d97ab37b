"""`monaca.convert` end to end on every shared capture (issue 5, "What must be shown").

Schedule invariants of spec §6, for koma 2 and 3: drawings tile the output timeline; every
non-obake drawing starts on its interval's koma grid; key poses sit at their mapped frames;
the output length is the source duration at 24 fps within two koma; the written BVH has that
many frames at 1/24 s, and each frame's pose is its drawing's pose. And issue 4's spacing
guarantee on the conversions themselves, at koma 1 and 3.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest

import monaca
from monaca import partition as P
from monaca.quality import quality


@lru_cache(maxsize=None)
def _converted(path: str, koma: int):
    motion = monaca.read_bvh(path)
    return motion, monaca.convert(motion, koma=koma, source_path=path)


def mapped_key_frames(keys, komas, fps_in, fps_out):
    """Spec §3.7, written independently of the core: round(K·fps_out/fps_in) measured from
    the first key, snapped so every interval spans a whole, non-zero number of its koma."""
    out = [0]
    for i in range(1, len(keys)):
        k = komas[i - 1]
        raw = (keys[i] - keys[0]) * fps_out / fps_in
        m = max(1, int(np.floor((raw - out[-1]) / k + 0.5)))
        out.append(out[-1] + m * k)
    return out


@pytest.mark.parametrize("koma", [2, 3])
def test_schedule_invariants(mocap_clip: Path, koma: int) -> None:
    motion, result = _converted(str(mocap_clip), koma)
    s = result.schedule
    assert s.fps_out == 24 and s.source.fps == 120
    assert s.source.file_frames == motion.num_frames
    # Tiling: sorted, gapless, no overlap, from 0.
    assert s.drawings[0].out_frame == 0
    for a, b in zip(s.drawings, s.drawings[1:]):
        assert b.out_frame == a.out_frame + a.hold, (a, b)
    assert all(d.hold >= 1 for d in s.drawings)
    # Keys at their mapped frames; every interval has the requested koma.
    assert all(iv.koma == koma for iv in s.intervals)
    mapped = mapped_key_frames(s.keyposes, [iv.koma for iv in s.intervals], s.source.fps, s.fps_out)
    starts = {}
    for d in s.drawings:
        if d.role == "key" and d.source_frame == s.intervals[d.interval].start:
            starts.setdefault(d.interval, d.out_frame)
    assert [starts[i] for i in range(len(s.intervals))] == mapped[:-1]
    last = s.drawings[-1]
    assert last.role == "key" and last.source_frame == s.keyposes[-1] and last.out_frame == mapped[-1]
    assert last.hold == s.intervals[-1].koma
    # Grid.
    for d in s.drawings:
        if d.role != "obake":
            assert (d.out_frame - starts[d.interval]) % s.intervals[d.interval].koma == 0, d
    # Key poses, in-betweens and obake inside their intervals.
    for iv in s.intervals:
        assert all(iv.start < f < iv.end for f in iv.inbetweens)
        assert list(iv.inbetweens) == sorted(set(iv.inbetweens))
        for f in iv.obake:
            assert iv.omitted is not None and iv.omitted[0] < f < iv.omitted[1]
    # Output length: the source duration at 24 fps (from the first usable frame) within two koma.
    duration = (s.source.num_frames - 1 - s.source.first_frame) / s.source.fps
    assert abs(s.num_out_frames - duration * s.fps_out) <= 2 * koma
    # The converted motion: one frame per output frame, each its drawing's pose.
    assert result.motion.num_frames == s.num_out_frames
    assert result.motion.fps == 24
    P = result.motion.world_positions()
    D = result.drawings.world_positions()
    index = np.repeat(np.arange(len(s.drawings)), [d.hold for d in s.drawings])
    np.testing.assert_allclose(P, D[index], atol=1e-9 * s.source.height)
    # Cuts tile the output.
    assert s.cuts[0].out_start == 0 and s.cuts[-1].out_end == s.num_out_frames
    for a, b in zip(s.cuts, s.cuts[1:]):
        assert b.out_start == a.out_end


def test_written_bvh_steps_at_24_fps(mocap_clip: Path, tmp_path: Path) -> None:
    motion, result = _converted(str(mocap_clip), 3)
    out = tmp_path / "out.bvh"
    monaca.write_bvh(result.motion, out)
    text = out.read_text()
    assert "Frame Time: 0.04166667" in text
    back = monaca.read_bvh(out)
    s = result.schedule
    assert back.num_frames == s.num_out_frames
    assert back.fps == 24
    P = back.world_positions()
    Dw = result.drawings.world_positions()
    H = s.source.height
    for d_index, d in enumerate(s.drawings):
        frames = P[d.out_frame : d.out_frame + d.hold]
        # Every frame of a hold shows the same pose: the drawing's.
        assert np.abs(frames - Dw[d_index]).max() < 1e-5 * H, (d_index, d)
    # Keys keep their own twist (spec §3.6): the torso of a key drawing is the source's at its
    # source frame (only feet in contact may be pinned by IK).
    W = result.working.world_positions()
    torso = list(monaca.detect_roles(motion).torso_chain)
    for d_index, d in enumerate(s.drawings):
        if d.role == "key":
            assert np.abs(Dw[d_index][torso] - W[d.source_frame][torso]).max() < 1e-9 * H


def test_conversion_is_deterministic(tmp_path: Path, mocap_dir: Path) -> None:
    from click.testing import CliRunner

    from monaca.cli import main

    clip = mocap_dir / "cmu" / "cgspeed_mb" / "06_14.bvh"
    outputs = []
    for run in range(2):
        bvh, js = tmp_path / f"r{run}.bvh", tmp_path / f"r{run}.json"
        res = CliRunner().invoke(main, ["convert", str(clip), "-o", str(bvh), "--schedule", str(js), "-q"])
        assert res.exit_code == 0, res.output
        outputs.append((bvh.read_bytes(), js.read_bytes()))
    assert outputs[0] == outputs[1]
    assert len(outputs[0][0]) > 1000 and len(outputs[0][1]) > 1000


def test_schedule_file_round_trips(tmp_path: Path) -> None:
    result = monaca.convert(monaca.synthetic_clip())
    path = tmp_path / "s.json"
    monaca.write_schedule(result.schedule, path)
    back = monaca.read_schedule(path)
    assert back == result.schedule
    assert back.to_json() == path.read_text()


@pytest.mark.parametrize("koma", [1, 3])
def test_inbetweens_meet_the_spacing_conditions(mocap_clip: Path, koma: int) -> None:
    """Issue 15's guarantee on the conversions themselves (every joint, the pipeline's cameras
    per cut, the automatic count), at the densest koma and the default: every interval with
    in-betweens that is not fast meets C1, C2 and the not-extreme bound (adjacent D within
    ``inbetweens.max_adjacent_ratio``), by the pipeline's own flags and recomputed from the
    schedule's drawings; an interval relaxed to fewer in-betweens says so in the schedule, and
    at most 2% of them are (none on the shared clips when this was written). Fast intervals
    follow their own rule (test_fast_motion)."""
    _, result = _converted(str(mocap_clip), koma)
    q = quality(result)
    ratio = float(result.schedule.settings["inbetweens"]["max_adjacent_ratio"])
    spaced = relaxed = 0
    for i, iv in enumerate(result.schedule.intervals):
        rec = result.analysis.inbetweens[i]
        where = f"{mocap_clip.name} koma {koma} interval {i} [{iv.start}, {iv.end}]"
        assert iv.relaxation in P.RELAXATIONS, where
        assert (iv.relaxation == "none") == (len(iv.inbetweens) == iv.requested), where
        relaxed += iv.relaxation != "none"
        if iv.inbetweens and not iv.fast:
            spaced += 1
            assert rec.c1 and rec.c2 and rec.ratio_ok, where
            assert q.c1[i] and q.c2[i], where
            src = result.interval_projection(i)
            D = P.segment_distances(src, [0, *(f - iv.start for f in iv.inbetweens), iv.end - iv.start], iv.curve,
                                    np.asarray(result.analysis.weights[i]))
            assert P.adjacent_ratio(D) <= ratio * (1 + 1e-9), where
    assert spaced == q.spaced_intervals
    assert relaxed <= 0.02 * max(1, spaced)


def test_torso_twist_notice_stays_one_short_line(mocap_dir: Path) -> None:
    """The notice naming the intervals whose key poses force a twist change lists at most 12
    of them and says how many in all (a long capture has thousands; a notice is one line of
    the schedule file and of the command's output)."""
    import re

    m = monaca.read_bvh(str(mocap_dir / "cmu" / "cgspeed_mb" / "05_13.bvh"))
    frames = list(range(1, m.num_frames)) + list(range(m.num_frames - 2, 0, -1))
    for motion in (m, m.select_frames(frames * 6, m.fps)):
        notes = [n for n in monaca.convert(motion).schedule.notices if n.startswith("torso twist")]
        assert len(notes) == 1
        found = re.search(r"in (\d+) intervals?: (.*)$", notes[0])
        assert found, notes[0]
        total, listed = int(found.group(1)), found.group(2).split(", ")
        if total <= 12:
            assert len(listed) == total and "..." not in listed
        else:
            assert len(listed) == 13 and listed[-1] == "..."
    assert total > 12  # the long one
