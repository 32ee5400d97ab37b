"""The Blender add-on's steps without Blender (hosts/blender/monaca_blender/pipeline.py): each
runs a monaca.Conversion only as far as it needs (issue 19) and returns what the whole
conversion finds at that stage."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import monaca

ROOT = Path(__file__).resolve().parents[2]
if str(ROOT / "hosts" / "blender") not in sys.path:
    sys.path.insert(0, str(ROOT / "hosts" / "blender"))

from monaca_blender import pipeline  # noqa: E402  (bpy-free: the package imports no bpy)


@pytest.fixture(scope="module")
def motion() -> monaca.Motion:
    return monaca.synthetic_clip(seconds=3.0)


@pytest.fixture(scope="module")
def whole(motion: monaca.Motion) -> monaca.ConversionResult:
    return monaca.convert(motion)


def test_keyposes_are_the_conversions(motion: monaca.Motion, whole: monaca.ConversionResult) -> None:
    step = pipeline.keyposes(monaca, motion, {})
    assert step.frames == list(whole.schedule.keyposes) and step.kinds == list(whole.schedule.keyposes_kind)
    assert step.fps == 120.0 and len(step.speed) == motion.num_frames
    np.testing.assert_array_equal(step.speed, whole.analysis.speed)
    np.testing.assert_array_equal(step.filtered, whole.analysis.filtered_speed)
    assert step.takes == whole.analysis.takes and step.defects == []
    # the user's keys in the settings do not change what the step finds
    assert pipeline.keyposes(monaca, motion, {"keyposes": {"frames": [0, 100, 360]}}).frames == step.frames
    fixed = pipeline.keyposes(monaca, motion, {}, fixed=[200])
    assert 200 in fixed.frames and fixed.kinds[fixed.frames.index(200)] == "fixed"


def test_contacts_are_the_detected_ones(motion: monaca.Motion, whole: monaca.ConversionResult) -> None:
    # the user's spans in the settings are left out: the step shows the detection
    step = pipeline.contacts(monaca, motion, {"contacts": {"spans": [[[0, 5]], []]}}, {})
    names = list(motion.joint_names)
    roles = monaca.detect_roles(motion)
    assert step.feet == [names[roles["left_ankle"]], names[roles["right_ankle"]]]
    assert step.spans == [list(foot) for foot in whole.analysis.contacts] and step.fps == 120.0


def test_viewpoint_is_the_conversions_cut_plan(motion: monaca.Motion, whole: monaca.ConversionResult) -> None:
    keys = [int(k) for k in whole.schedule.keyposes]
    step = pipeline.viewpoint(monaca, motion, {}, {}, keys)
    assert len(step.cuts) == len(whole.schedule.cuts) and len(step.triangles) == motion.num_frames
    assert step.cuts[0][0] == 0 and step.cuts[-1][1] == motion.num_frames - 1
    for (first, last, camera), cut in zip(step.cuts, whole.schedule.cuts):
        assert first <= last
        np.testing.assert_allclose(camera["position"], cut.camera.position, rtol=1e-12)
    # the user's camera: one cut over the clip, the camera as given
    camera = {"position": [0.0, 1.0, 5.0], "target": [0.0, 1.0, 0.0]}
    (cut,) = pipeline.viewpoint(monaca, motion, {"camera": camera}, {}, keys).cuts
    assert cut[:2] == (0, motion.num_frames - 1)
    np.testing.assert_allclose(cut[2]["position"], camera["position"])
    # without key frames: the settings' own key poses (here the automatic ones)
    assert pipeline.viewpoint(monaca, motion, {}, {}).cuts == step.cuts
    assert step.height == pytest.approx(whole.schedule.source.height, rel=1e-12)
    # a face bone (the settings' face joint and axis) gives the conversion's cuts with it:
    # the hips' +X, a quarter turn from the shoulder line's normal, turns the views
    face = {"face": {"joint": "Hips", "axis": [1.0, 0.0, 0.0]}}
    with_face = pipeline.viewpoint(monaca, motion, face, {})
    expected = monaca.convert(motion, monaca.Settings(face)).schedule.cuts
    assert len(with_face.cuts) == len(expected)
    for (_f, _l, camera), cut in zip(with_face.cuts, expected):
        np.testing.assert_allclose(camera["position"], cut.camera.position, rtol=1e-12)
    assert [c[2]["position"] for c in with_face.cuts] != [c[2]["position"] for c in step.cuts]


def test_the_cached_conversion_reruns_only_the_stages_whose_settings_changed(motion: monaca.Motion) -> None:
    """The operators' conversion (pipeline.convert_cached, issue 19: results cached per stage):
    for the same source, a pose-editing setting re-runs pose editing and the output only, and
    the result is a fresh conversion's to the bit; another source starts over."""
    cache: dict = {}
    pipeline.convert_cached(monaca, cache, "Scene", "source", motion, {})
    c = cache["Scene"][1]
    assert all(c.run_count(s) == 1 for s in monaca.Conversion.stage_names())
    sj = {"pose_edit": {"twist_omission": False}}
    cached = pipeline.convert_cached(monaca, cache, "Scene", "source", motion, sj)
    assert cache["Scene"][1] is c
    assert [c.run_count(s) for s in monaca.Conversion.stage_names()] == [1, 1, 1, 1, 1, 1, 2, 2]
    fresh = monaca.convert(motion, monaca.Settings(sj))
    assert cached.schedule.to_json() == fresh.schedule.to_json()
    np.testing.assert_array_equal(cached.motion.rotations, fresh.motion.rotations)
    np.testing.assert_array_equal(cached.motion.translations, fresh.motion.translations)
    pipeline.convert_cached(monaca, cache, "Scene", "another source", motion, sj)
    assert cache["Scene"][1] is not c
    with pytest.raises(monaca.SettingsError, match="timing.koma"):
        pipeline.convert_cached(monaca, cache, "Scene", "another source", motion, {"timing": {"koma": 9}})


def test_a_running_conversion_is_not_shared(motion: monaca.Motion) -> None:
    """A conversion the user cancelled runs on in its worker thread: while it runs it is not in
    the cache, so a new run builds its own instead of changing the settings under it. Settings
    the core rejects leave the cached stages as they were; a run that fails is not put back."""
    cache: dict = {}
    pipeline.convert_cached(monaca, cache, "Scene", "source", motion, {})
    first = cache["Scene"][1]
    seen: list = []

    class Watched:
        """monaca with Conversion.run wrapped to see the cache while a run is under way."""

        Settings = monaca.Settings

        class Conversion(monaca.Conversion):
            def run(self, *a: Any, **k: Any) -> Any:
                seen.append(dict(cache))
                if fail:
                    raise RuntimeError("simulated failure")
                return super().run(*a, **k)

    fail = False

    pipeline.convert_cached(Watched, cache, "Scene", "other source", motion, {})
    assert seen == [{}]
    assert cache["Scene"][1] is not first
    with pytest.raises(monaca.SettingsError):
        pipeline.convert_cached(monaca, cache, "Scene", "other source", motion, {"timing": {"koma": 9}})
    assert cache["Scene"][0] == "other source"
    fail = True
    with pytest.raises(RuntimeError, match="simulated"):
        pipeline.convert_cached(Watched, cache, "Scene", "other source", motion, {"timing": {"koma": 3}})
    assert "Scene" not in cache
