"""monaca.Conversion, the conversion as stage jobs (issue 19): any prefix of the stages then
the rest gives exactly convert(); a stage's own input (key poses, camera, contact spans)
gives what the matching setting gives; bad input is a SettingsError naming the setting; the
analysis refers into the conversion and is never left viewing replaced storage."""

from __future__ import annotations

import gc
from typing import Any, Dict

import numpy as np
import pytest

import monaca
import monaca.view
from monaca import _core

STAGES = ["analysis", "contacts", "keyposes", "cuts", "inbetweens", "timing", "pose_edit", "output"]


@pytest.fixture(scope="module")
def motion() -> monaca.Motion:
    return monaca.synthetic_clip(seconds=3.0)


@pytest.fixture(scope="module")
def reference(motion: monaca.Motion) -> monaca.ConversionResult:
    return monaca.convert(motion, threads=1)


def same(a: monaca.ConversionResult, b: monaca.ConversionResult) -> None:
    assert a.schedule.to_json() == b.schedule.to_json()
    for name in ("motion", "drawings"):
        x, y = getattr(a, name), getattr(b, name)
        assert np.array_equal(np.asarray(x.rotations), np.asarray(y.rotations)), name
        assert np.array_equal(np.asarray(x.translations), np.asarray(y.translations)), name
    assert np.array_equal(a.analysis.world, b.analysis.world)
    assert np.array_equal(a.analysis.projected, b.analysis.projected)


def test_stage_names() -> None:
    assert monaca.Conversion.stage_names() == STAGES


@pytest.mark.parametrize("stage", STAGES)
def test_run_until_then_run_is_convert(motion: monaca.Motion, reference: monaca.ConversionResult, stage: str) -> None:
    c = monaca.Conversion(motion, threads=1)
    c.run_until(stage)
    assert c.has_run(stage)
    later = STAGES[STAGES.index(stage) + 1:]
    assert c.next_stage() == (later[0] if later else "")
    c.run()
    assert c.next_stage() == "" and all(c.run_count(s) == 1 for s in STAGES)
    same(c.result(), reference)
    # result() copies: the conversion keeps its results, and a further run does nothing.
    c.run()
    assert all(c.run_count(s) == 1 for s in STAGES)
    same(c.take_result(), reference)
    assert c.next_stage() == "analysis"


def test_schedule_and_analysis_as_far_as_run(motion: monaca.Motion, reference: monaca.ConversionResult) -> None:
    c = monaca.Conversion(motion, monaca.Settings(), threads=1)
    c.run_until("keyposes")
    a = c.analysis
    assert type(a) is _core.Analysis and isinstance(a, monaca.Analysis)
    assert list(a.keyposes) == list(reference.schedule.keyposes)
    assert a.keyposes_kind == list(reference.schedule.keyposes_kind)
    assert a.contacts == reference.analysis.contacts
    assert a.speed.dtype == np.float64 and not a.speed.flags.writeable
    assert a.projected.shape[0] == 0  # "cuts" has not run
    assert isinstance(c.schedule, monaca.Schedule)
    with pytest.raises(monaca.SettingsError) as e:
        c.result()
    assert e.value.parameter == "stage"
    del a
    c.run_until("cuts")
    plan = c.cut_plan
    assert isinstance(plan, monaca.view.CutPlan) and plan.cuts
    assert plan.cuts[0].frames[0] == 0 and plan.cuts[-1].frames[1] == motion.num_frames - 1
    # the schedule's cuts are the same cuts on the output frames
    assert len(plan.cuts) == len(reference.schedule.cuts)
    for planned, cut in zip(plan.cuts, reference.schedule.cuts):
        np.testing.assert_allclose(planned.camera.position, cut.camera.position, rtol=1e-12)


def test_set_keyposes_is_the_setting(motion: monaca.Motion) -> None:
    keys = [0, 60, 150, 250, motion.num_frames - 1]
    want = monaca.convert(motion, monaca.Settings(keyposes_frames=keys), threads=1)
    c = monaca.Conversion(motion, threads=1)
    c.run_until("keyposes")
    c.set_keyposes(keys)
    assert c.next_stage() == "keyposes"
    c.run()
    assert list(c.schedule.keyposes) == keys
    same(c.result(), want)
    assert c.run_count("analysis") == 1 and c.run_count("contacts") == 1 and c.run_count("keyposes") == 2
    assert c.settings["keyposes_frames"] == keys


def test_set_camera_and_contact_spans_are_the_settings(motion: monaca.Motion) -> None:
    camera: Dict[str, Any] = {"position": [0.0, 100.0, 500.0], "target": [0.0, 90.0, 0.0]}
    c = monaca.Conversion(motion, threads=1)
    c.run()
    c.set_camera(camera)
    assert c.next_stage() == "cuts"
    c.run()
    same(c.result(), monaca.convert(motion, monaca.Settings(camera=camera), threads=1))
    c.set_camera(None)
    spans = [[(0, 40), (120, 200)], [(50, 110)]]
    c.set_contact_spans(spans)
    assert c.next_stage() == "contacts"
    c.run()
    assert c.analysis.contacts == [list(s) for s in spans]
    c.set_contact_spans(None)
    c.run()
    same(c.result(), monaca.convert(motion, threads=1))


def test_set_cut_plan_is_the_setting(motion: monaca.Motion, reference: monaca.ConversionResult) -> None:
    """The host's own cuts (paper §6 (D)): each camera from the key pose nearest its frame,
    exactly as the cuts.plan setting gives them."""
    keys = list(reference.schedule.keyposes)
    front: Dict[str, Any] = {"position": [0.0, 100.0, 500.0], "target": [0.0, 90.0, 0.0]}
    side = monaca.view.Camera(position=[500.0, 110.0, 0.0], target=[0.0, 90.0, 0.0])
    c = monaca.Conversion(motion, threads=1)
    c.run_until("keyposes")
    c.set_cut_plan([(0, front), (keys[2] + 3, side)])
    assert c.next_stage() == "cuts"
    c.run()
    r = c.result()
    plan = [{"first_frame": 0, "camera": front}, {"first_frame": keys[2] + 3, "camera": side.to_dict()}]
    same(r, monaca.convert(motion, monaca.Settings({"cuts": {"plan": plan}}), threads=1))
    assert [c_.camera.position for c_ in r.schedule.cuts] == [(0.0, 100.0, 500.0), (500.0, 110.0, 0.0)]
    assert all(d.cut == (1 if d.interval >= 2 else 0) for d in r.schedule.drawings)
    assert r.schedule.settings["cuts"]["plan"][1]["first_frame"] == keys[2] + 3
    # Two cuts nearest one key pose: refused when the cuts stage knows the keys.
    c.set_cut_plan([(0, front), (keys[2], side), (keys[2] + 1, front)])
    with pytest.raises(monaca.SettingsError) as e:
        c.run()
    assert e.value.parameter == "cuts.plan[2]" and f"nearest key pose ({keys[2]})" in str(e.value)
    assert c.next_stage() == "cuts"
    c.set_cut_plan([])
    c.run()
    same(c.result(), reference)


def test_bad_input_names_the_setting(motion: monaca.Motion) -> None:
    c = monaca.Conversion(motion)
    cases = [
        (lambda: c.run_until("bogus"), "stage"),
        (lambda: c.discard("bogus"), "stage"),
        (lambda: c.set_keyposes([10, 5]), "keyposes.frames"),
        (lambda: c.set_keyposes([-1, 5]), "keyposes.frames"),
        (lambda: c.set_camera({"position": [0, 1, 2], "target": [0, 1, 2]}), "camera.target"),
        (lambda: c.set_camera({"lens": 50}), "camera.lens"),
        (lambda: c.set_cut_plan([(10, {"position": [0, 1, 2]}), (5, {"position": [0, 1, 2]})]), "cuts.plan[1].first_frame"),
        (lambda: c.set_cut_plan([(0, {"position": [0, 1, 2], "target": [0, 1, 2]})]), "cuts.plan[0].camera.target"),
        (lambda: c.set_cut_plan([(0, {"lens": 50})]), "cuts.plan[0].camera.lens"),
        (lambda: c.set_contact_spans([[(5, 2)], []]), "contacts.spans"),
        (lambda: c.set_contact_spans([[(0, 2)]]), "contacts.spans"),
        (lambda: c.set_threads(-1), "threads"),
        (lambda: monaca.Conversion(motion, {"timing": {"koma": 0}}), "timing.koma"),
    ]
    for call, parameter in cases:
        with pytest.raises(monaca.SettingsError) as e:
            call()
        assert e.value.parameter == parameter, (parameter, str(e.value))
    c.run_until("analysis")  # now the clip's frames are known
    with pytest.raises(monaca.SettingsError) as e:
        c.set_keyposes([0, motion.num_frames + 10])
    assert e.value.parameter == "keyposes.frames"
    assert c.settings["keyposes_frames"] == []  # unchanged after a refusal
    with pytest.raises(TypeError):
        monaca.Conversion(np.zeros((3, 2, 4)))  # type: ignore[arg-type]


def test_analysis_keeps_the_conversion_alive(motion: monaca.Motion) -> None:
    c = monaca.Conversion(motion, threads=1)
    c.run_until("keyposes")
    speed = c.analysis.speed
    world = c.analysis.world
    want = np.array(speed)
    del c
    gc.collect()
    assert np.array_equal(speed, want) and world.shape[0] == motion.num_frames


def test_no_view_outlives_the_storage_it_shows(motion: monaca.Motion) -> None:
    """A stage that would run again (or a discard, or take_result) is refused while an array,
    item or the analysis itself is referenced: it would replace the storage they view."""
    c = monaca.Conversion(motion, threads=1)
    c.run_until("keyposes")
    held: Any = c.analysis.speed
    c.run_until("keyposes")  # cached: nothing runs, nothing is replaced
    for call in (c.run, lambda: c.discard("analysis")):
        with pytest.raises(monaca.MonacaError, match="still referenced"):
            call()
    held = c.analysis.candidates[0]
    with pytest.raises(monaca.MonacaError, match="still referenced"):
        c.run()
    held = None  # noqa: F841
    gc.collect()
    c.run()
    a = c.analysis
    with pytest.raises(monaca.MonacaError, match="still referenced"):
        c.take_result()
    del a
    assert c.take_result().schedule.keyposes


def test_working_motion_is_the_callers_at_the_working_rate(motion: monaca.Motion) -> None:
    c = monaca.Conversion(motion, threads=1)
    c.run()
    assert c.result().working is motion  # the synthetic clip is at 120 fps
