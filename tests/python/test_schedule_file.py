"""The schedule file written from Python is the core's canonical text and reads back equal
(spec §6), on every shared clip (cuts on, several cuts, fast intervals with obake)."""

from __future__ import annotations

import json
from pathlib import Path

import monaca
from monaca import _core


def test_schedule_round_trip(mocap_clip: Path, tmp_path: Path) -> None:
    r = monaca.convert(monaca.read_bvh(str(mocap_clip)), **{"cuts.min_duration": 0.5})
    text = r.schedule.to_json()
    assert text == _core.normalize_schedule(text, "<again>")
    # to_json hands back the text the schedule was read from; the field-by-field path (what
    # a schedule built or edited in Python writes) must give the same text.
    assert _core.normalize_schedule(json.dumps(r.schedule.to_dict()), "<fields>") == text
    path = tmp_path / "s.json"
    monaca.write_schedule(r.schedule, str(path))
    back = monaca.read_schedule(str(path))
    assert back == r.schedule
    assert back.to_dict() == r.schedule.to_dict()


def test_edited_settings_are_written(tmp_path: Path) -> None:
    # The text a schedule was read from is reused only while its settings are unchanged.
    r = monaca.convert(monaca.synthetic_clip())
    before = r.schedule.to_json()
    r.schedule.settings["timing"]["koma"] = 2 if r.schedule.settings["timing"]["koma"] != 2 else 3
    after = r.schedule.to_json()
    assert after != before
    assert monaca.Schedule.from_json(after).settings == r.schedule.settings


def test_takes_defects_and_key_kinds_round_trip(tmp_path: Path) -> None:
    """Issues 16 and 20: a schedule with two takes, a spike, a seam with its T-pose frame and
    extreme keys reads back equal, field by field too; a bad kind is an error naming it."""
    import numpy as np
    import pytest

    m = monaca.synthetic_clip(seconds=4.0)
    rot, tr = np.array(m.rotations), np.array(m.translations)
    tr[100, 0, 0] += 2 * monaca.character_height(m.world_positions())
    rot[0] = [0.0, 0.0, 0.0, 1.0]  # the second copy's frame 0 is a synthetic T-pose at the seam
    tr[0] = np.array(m.translations)[0]
    twice = monaca.Motion.from_arrays(m.joint_names, m.parents, m.skeleton.offsets, m.fps, np.concatenate([rot, rot]),
                                      m.translated_joints, np.concatenate([tr, tr]), m.skeleton.rotation_orders,
                                      m.convention)
    s = monaca.convert(twice).schedule
    kinds = {d.kind for d in s.defects}
    assert {"spike", "seam"} <= kinds and len(s.takes) == 2 and "extreme" in s.keyposes_kind
    text = s.to_json()
    assert _core.normalize_schedule(json.dumps(s.to_dict()), "<fields>") == text
    path = tmp_path / "s.json"
    monaca.write_schedule(s, str(path))
    assert monaca.read_schedule(str(path)) == s
    d = json.loads(text)
    d["keyposes_kind"][1] = "apex"
    with pytest.raises(monaca.ParseError, match=r"keyposes_kind\[1\]"):
        _core.normalize_schedule(json.dumps(d), "<bad>")
    d = json.loads(text)
    d["defects"][0]["action"] = "ignored"
    with pytest.raises(monaca.ParseError, match=r"defects\[0\]\.action"):
        _core.normalize_schedule(json.dumps(d), "<bad>")


def test_the_schedule_is_the_cores_read_only_classes() -> None:
    """Issue 19: the schedule and its parts are the core's classes (schedule.hpp, bound), not
    a second definition: read-only, parts equal and hashable by their fields, sequences made
    once per schedule, pickled as the file's text."""
    import pickle

    import pytest

    s = monaca.convert(monaca.synthetic_clip(seconds=3.0)).schedule
    assert type(s) is _core.Schedule and type(s.drawings[0]) is _core.Drawing
    assert s.drawings is s.drawings and s.intervals is s.intervals and s.cuts is s.cuts
    with pytest.raises(AttributeError):
        s.fps_out = 12.0  # type: ignore[misc]
    with pytest.raises(AttributeError):
        s.drawings[0].hold = 9  # type: ignore[misc]
    again = monaca.Schedule.from_json(s.to_json())
    assert again == s and again is not s
    assert again.drawings == s.drawings and {*again.drawings} == {*s.drawings}
    assert again.intervals[0] == s.intervals[0] and hash(again.cuts[0]) == hash(s.cuts[0])
    assert again.drawings[0] != again.drawings[1]
    d = s.drawings[1]
    assert s.drawing_at(d.out_frame) is d and s.drawing_at(d.out_end - 1) is d
    assert s.num_out_frames == s.drawings[-1].out_end == len(s.source_frames())
    with pytest.raises(IndexError, match="outside 0.."):
        s.drawing_at(s.num_out_frames)
    assert pickle.loads(pickle.dumps(s)) == s
    assert s.cuts[0].camera.to_dict()["position"] == list(s.cuts[0].camera.position)
