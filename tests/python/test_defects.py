"""Capture defects on constructed motions (issue 16): the built-in synthetic clip with a
glitch, a splice and a frozen span made into it, and as it is at scales where its throw is
faster than any captured joint."""

from __future__ import annotations

import numpy as np
import pytest

import monaca


def rebuild(m, rotations, translations):
    return monaca.Motion.from_arrays(m.joint_names, m.parents, m.skeleton.offsets, m.fps, rotations,
                                     m.translated_joints, translations, m.skeleton.rotation_orders, m.convention)


@pytest.mark.parametrize("seconds", [3.0, 4.0, 8.0])
def test_a_fast_throw_is_no_spike(seconds: float) -> None:
    """At 3 s the synthetic throw peaks at 34 H/s, above defects.jump_speed, but the hand
    passes through (it follows the chord between the frames around it): no defect."""
    m = monaca.synthetic_clip(seconds=seconds)
    assert monaca.defects.detect_defects(m).defects == []


def test_constructed_defects_are_found_and_named() -> None:
    m = monaca.synthetic_clip(seconds=4.0)
    H = float(monaca.character_height(m.world_positions()))
    rot, tr = np.array(m.rotations), np.array(m.translations)
    tr[100, 0, 1] += 2 * H                    # a glitch of the root
    rot[250:280] = rot[250]                   # a frozen tracker
    tr[250:280] = tr[250]
    spliced = rebuild(m, np.concatenate([rot, rot]), np.concatenate([tr, tr]))
    r = monaca.defects.detect_defects(spliced)
    F = m.num_frames
    got = [(d.kind, d.action) for d in r.defects]
    assert got.count(("spike", "repaired")) == 2 and got.count(("frozen", "held")) == 2
    assert got.count(("seam", "split")) == 1
    assert [d.frames for d in r.defects if d.kind == "spike"] == [(100, 100), (F + 100, F + 100)]
    assert len(r.takes) == 2 and r.takes[0][0] == 0 and r.takes[1][1] == 2 * F - 1
    seam = next(d for d in r.defects if d.kind == "seam")
    assert seam.frames == (r.takes[0][1], r.takes[1][0])


@pytest.mark.parametrize("name,value", [("jump_mads", 0.5), ("jump_speed", 0.0), ("spike_max_duration", 3.0),
                                        ("frozen_min_duration", 0.0), ("frozen_tolerance", 0.1)])
def test_bad_defect_settings_name_the_setting(name: str, value: float) -> None:
    clip = monaca.synthetic_clip(seconds=2.0)
    with pytest.raises(monaca.SettingsError, match=f"defects\\.{name}"):
        monaca.convert(clip, **{f"defects__{name}": value})
    with pytest.raises(monaca.SettingsError, match=f"defects\\.{name}"):
        monaca.defects.detect_defects(clip, **{name: value})
