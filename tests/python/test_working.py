"""The working motion of a conversion (spec §3.1: analysis at 120 fps): a source already at
the working rate is used in place (an hour of capture is not copied), any other is resampled."""

from __future__ import annotations

import pytest

import monaca


def test_source_at_working_rate_is_used_in_place() -> None:
    m = monaca.synthetic_clip()
    assert m.fps == 120.0
    r = monaca.convert(m)
    assert r.working is m
    assert r.schedule.source.num_frames == m.num_frames


def test_other_rates_are_resampled() -> None:
    m = monaca.synthetic_clip()
    slow = m.select_frames(list(range(0, m.num_frames, 4)), 30.0)
    r = monaca.convert(slow)
    assert r.working is not slow
    assert r.working.fps == 120.0
    assert r.working.num_frames == 4 * (slow.num_frames - 1) + 1


def test_not_a_motion_is_a_type_error() -> None:
    with pytest.raises(TypeError, match="monaca.Motion"):
        monaca.convert("clip.bvh")
