"""Capture defects on the shared captures (issue 16, "What must be shown").

Each defect is made from a shared take the way a real library brings it: the take written
twice into one clip (a splice, with its synthetic T-pose frame at the seam), one frame with
the root or a hand moved by 2 H (a glitch), 30 frames replaced by copies of one pose (a
frozen tracker). Every clip is converted once per module; the splice's cost against the
single take is a benchmark (benchmarks/bench_defects.py), not a timed assertion here.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path
from typing import List

import numpy as np
import pytest

import monaca

SPLICE = "cmu/cgspeed_mb/05_02.bvh"      # frame 0 is a synthetic T-pose
GLITCH_ROOT = ("cmu/cgspeed_mb/05_02.bvh", "Hips", 500)
GLITCH_HAND = ("bandai_namco/dataset-1_punch_normal_001.bvh", "Hand_L", 100)  # every joint has position channels
FROZEN = ("cmu/cgspeed_mb/05_13.bvh", 400)


def rebuild(m, rotations, translations):
    return monaca.Motion.from_arrays(m.joint_names, m.parents, m.skeleton.offsets, m.fps, rotations,
                                     m.translated_joints, translations, m.skeleton.rotation_orders, m.convention)


@lru_cache(maxsize=None)
def clean(mocap_dir: Path, name: str):
    m = monaca.read_bvh(mocap_dir / name)
    return m, monaca.convert(m)


@lru_cache(maxsize=None)
def spliced(mocap_dir: Path):
    m, _ = clean(mocap_dir, SPLICE)
    twice = rebuild(m, np.concatenate([m.rotations] * 2), np.concatenate([m.translations] * 2))
    return twice, monaca.convert(twice)


@lru_cache(maxsize=None)
def glitched(mocap_dir: Path, name: str, joint: str, frame: int):
    m, r = clean(mocap_dir, name)
    H = r.schedule.source.height
    tr = np.array(m.translations)
    tr[frame, list(m.translated_joints).index(m.joint_names.index(joint)), 0] += 2.0 * H
    g = rebuild(m, np.array(m.rotations), tr)
    return g, monaca.convert(g)


def near(frames: List[int], f: int, tol: int) -> bool:
    return any(abs(f - x) <= tol for x in frames)


def test_shared_takes_have_no_defect_but_their_tpose(mocap_dir: Path, mocap_clip: Path) -> None:
    """No false positive on the shared takes as they are (issue 16): at most the synthetic
    T-pose frame 0 of the CMU conversions, one take over the usable frames."""
    _, r = clean(mocap_dir, mocap_clip.relative_to(mocap_dir).as_posix())
    s = r.schedule
    assert [(d.kind, d.frames, d.action) for d in s.defects] in ([], [("tpose", (0, 0), "excluded")])
    assert s.takes == ((s.source.first_frame, s.source.num_frames - 1),)


def test_splice_is_two_takes_with_the_single_takes_keys(mocap_dir: Path) -> None:
    m, single = clean(mocap_dir, SPLICE)
    twice, r = spliced(mocap_dir)
    s = r.schedule
    F = m.num_frames  # both at 120 fps: source frames are working frames
    assert single.schedule.source.fps == s.source.fps == m.fps
    # The seam: the last frame of the first take to the first usable one of the second, its
    # T-pose frame (frame 0 of the second copy) excluded.
    seams = [d for d in s.defects if d.kind == "seam"]
    assert len(seams) == 1 and seams[0].action == "split", s.defects
    assert seams[0].frames[0] <= F <= seams[0].frames[1]
    assert ("tpose", (F, F), "excluded") in [(d.kind, d.frames, d.action) for d in s.defects]
    assert len(s.takes) == 2
    (a0, a1), (b0, b1) = s.takes
    assert (a0, a1) == single.schedule.takes[0]
    assert a1 < F < b0 and b1 == 2 * F - 1
    # Each take converted as a clip of its own: keys at its ends, >= 90% of the single
    # take's key poses again in each half within 2 frames.
    keys = list(s.keyposes)
    assert {a0, a1, b0, b1} <= set(keys)
    k1 = list(single.schedule.keyposes)
    for offset in (0, F):
        found = sum(near(keys, k + offset, 2) for k in k1)
        assert found >= 0.9 * len(k1), (offset, found, len(k1), k1, keys)
    # No drawing shows the seam's T-pose frame.
    assert all(d.source_frame != F for d in s.drawings)
    # The seam is a cut: one starts at the second take's first key in the output.
    out_of_key = {d.source_frame: d.out_frame for d in s.drawings if d.role == "key"}
    assert out_of_key[b0] in [c.out_start for c in s.cuts], (out_of_key[b0], s.cuts)
    # The seam interval is held: the last key of the first take, no in-between to the next.
    seam_iv = [iv for iv in s.intervals if iv.start == a1]
    assert len(seam_iv) == 1 and seam_iv[0].end == b0 and not seam_iv[0].inbetweens and seam_iv[0].omitted is None


@pytest.mark.parametrize("case", [GLITCH_ROOT, GLITCH_HAND], ids=["root", "hand"])
def test_glitch_frame_is_repaired_and_never_drawn(mocap_dir: Path, case) -> None:
    name, joint, frame = case
    m, r0 = clean(mocap_dir, name)
    g, r1 = glitched(mocap_dir, name, joint, frame)
    s0, s1 = r0.schedule, r1.schedule
    fps, H = s1.source.fps, s0.source.height
    ratio = fps / m.fps
    lo, hi = (frame - 1) * ratio, (frame + 1) * ratio  # the working frames the glitch reaches
    # The schedule names the frame.
    spikes = [d for d in s1.defects if d.kind == "spike"]
    assert len(spikes) == 1 and spikes[0].action == "repaired", s1.defects
    assert spikes[0].frames[0] <= frame * ratio <= spikes[0].frames[1]
    assert lo < spikes[0].frames[0] and spikes[0].frames[1] < hi
    assert any("spike" in n and str(spikes[0].frames[0]) in n for n in s1.notices), s1.notices
    # >= 90% of the clean conversion's key poses farther than 0.5 s from the glitch are found
    # again within 2 frames.
    far = [k for k in s0.keyposes if abs(k - frame * ratio) > 0.5 * fps]
    assert far
    same = sum(near(list(s1.keyposes), k, 2) for k in far)
    assert same >= 0.9 * len(far), (same, len(far), s0.keyposes, s1.keyposes)
    # No drawing shows the glitch: every drawing within 0.5 s of it is within 0.15 H (the
    # pose editing moves the clean conversion's drawings up to 0.06 H) of the clean source
    # pose at its frame; the glitched joint was 2 H away.
    clean_world = r0.working.world_positions()
    drawn = r1.drawings.world_positions()
    checked = 0
    for i, d in enumerate(s1.drawings):
        if abs(d.source_frame - frame * ratio) <= 0.5 * fps:
            err = np.linalg.norm(drawn[i] - clean_world[d.source_frame], axis=1).max() / H
            assert err < 0.15, (d, err)
            checked += 1
    assert checked >= 2
    # And the glitched working motion itself is repaired: the joint is back within 0.15 H.
    W = r1.working.world_positions()
    j = m.joint_names.index(joint)
    assert np.linalg.norm(W[:, j] - clean_world[:, j], axis=1).max() / H < 0.15


def test_frozen_span_is_reported_and_held(mocap_dir: Path) -> None:
    name, a = FROZEN
    m, _ = clean(mocap_dir, name)
    rot, tr = np.array(m.rotations), np.array(m.translations)
    rot[a:a + 30] = rot[a]
    tr[a:a + 30] = tr[a]
    s = monaca.convert(rebuild(m, rot, tr)).schedule
    ratio = s.source.fps / m.fps
    frozen = [d for d in s.defects if d.kind == "frozen"]
    assert len(frozen) == 1 and frozen[0].action == "held", s.defects
    assert abs(frozen[0].frames[0] - a * ratio) <= ratio and abs(frozen[0].frames[1] - (a + 29) * ratio) <= ratio
    inside = {d.source_frame for d in s.drawings if a * ratio <= d.source_frame <= (a + 29) * ratio}
    assert len(inside) <= 1, inside
