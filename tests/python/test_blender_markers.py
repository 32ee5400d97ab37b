"""The Blender add-on's marker names without Blender (hosts/blender/monaca_blender/markers.py):
key markers with their kind (issue 20, panel (C): ``K3·x`` for an extreme), capture-defect
markers (issue 16) and the speed graph's extreme points."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest

import monaca

ROOT = Path(__file__).resolve().parents[2]
_PKG = ROOT / "hosts" / "blender" / "monaca_blender"


def _load(name: str):
    spec = importlib.util.spec_from_file_location(f"_monaca_blender_{name}", _PKG / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod
    spec.loader.exec_module(mod)
    return mod


mk = _load("markers")


def test_key_marker_names_carry_the_kind() -> None:
    assert mk.key_marker_name(2, "extreme") == "K3\u00b7x"
    assert mk.key_marker_name(0, "valley") == "K1"
    assert mk.key_marker_name(3, "contact") == "K4\u00b7c"
    assert mk.key_marker_name(0, "fixed") == "K1\u00b7f"
    assert mk.key_marker_name(4) == "K5"  # a schedule without kinds
    with pytest.raises(ValueError, match="keyposes_kind"):
        mk.key_marker_name(0, "apex")


def test_key_markers_round_scene_frames_and_check_lengths() -> None:
    assert mk.key_markers([1.0, 10.4, 20.6], ["fixed", "extreme", "fixed"]) == [
        ("K1\u00b7f", 1), ("K2\u00b7x", 10), ("K3\u00b7f", 21)]
    assert mk.key_markers([1.0, 2.0]) == [("K1", 1), ("K2", 2)]
    with pytest.raises(ValueError, match="2 kinds for 3 key poses"):
        mk.key_markers([1, 2, 3], ["valley", "valley"])


def test_defect_markers_mark_first_and_last_frames() -> None:
    defects = [{"kind": "frozen", "frames": (400, 429), "action": "held"},
               {"kind": "spike", "frames": (100, 100), "action": "repaired"}]
    half = lambda fs: [f / 2 + 1 for f in fs]  # noqa: E731  working 120 fps -> a 60 fps scene from frame 1
    assert mk.defect_markers(defects, half) == [("spike: repaired", 51), ("frozen: held", 201),
                                                ("frozen end", 216)]


def test_markers_of_a_conversion_name_its_extremes_and_defects() -> None:
    """On the synthetic clip with a glitch: the extreme keys' markers end in ·x, and the
    schedule's spike is marked at its frame."""
    m = monaca.synthetic_clip()
    r0 = monaca.convert(m)
    H = r0.schedule.source.height
    tr = m.translations.copy()
    tr[300, 0, 0] += 2 * H
    g = monaca.Motion.from_arrays(m.joint_names, m.parents, m.skeleton.offsets, m.fps, m.rotations,
                                  m.translated_joints, tr, m.skeleton.rotation_orders, m.convention)
    s = monaca.convert(g).schedule
    names = mk.key_markers(list(s.keyposes), list(s.keyposes_kind))
    extreme = [k for k, kind in zip(s.keyposes, s.keyposes_kind) if kind == "extreme"]
    assert extreme
    assert [f for n, f in names if n.endswith("\u00b7x")] == extreme
    marks = mk.defect_markers(s.defects, lambda fs: fs)
    assert ("spike: repaired", 300) in marks
    assert mk.extreme_points(list(s.keyposes), list(s.keyposes_kind), s.source.num_frames) == extreme


def test_camera_markers_as_a_cut_plan():
    """As Blender switches cameras: the last marker at or before the source's start counts
    from frame 0, markers at or after its end and the earlier of two on one working frame
    are left out (with a note each), the rest in frame order."""
    to_working = lambda f: int(round((f - 10) * 120 / 60))  # the source starts at scene frame 10, 60 fps
    marks = [(50.0, "late", "cam3"), (2.0, "before", "cam0"), (8.0, "start", "cam1"), (30.0, "mid", "cam2"),
             (30.2, "mid too", "cam4"), (200.0, "after", "cam5")]
    plan, notes = mk.camera_marker_plan(marks, to_working, last_frame=300)
    assert plan == [(0, "start", "cam1"), (40, "mid too", "cam4"), (80, "late", "cam3")]
    assert any("'before'" in n for n in notes) and any("'mid'" in n and "'mid too'" in n for n in notes)
    assert any("'after'" in n and "end" in n for n in notes)
    assert mk.camera_marker_plan([], to_working, 300) == ([], [])


def test_plan_entries_are_named_by_their_markers():
    text = "cuts.plan[2]: starts at frame 40, whose nearest key pose (38) is where cuts.plan[1] (frame 39) already starts"
    named = mk.name_plan_entries(text, ["A", "B", "C"])
    assert named.startswith("camera marker 'C' (cuts.plan[2]): ") and "camera marker 'B' (cuts.plan[1])" in named
    assert mk.name_plan_entries("cuts.plan[5]: x", ["A"]) == "cuts.plan[5]: x"
