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
