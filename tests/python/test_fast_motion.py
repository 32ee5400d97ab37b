"""Fast motion (spec §3.5, paper §5.3) on a constructed interval with a sharp speed peak.

A character stands still but for the right arm, which eases up slowly, whips through most
of its arc in a few hundredths of a second, and eases out slowly — the kind of action a cel
animator omits. With omission on: the omitted (maximum) segment's share of the interval's
distance satisfies Eq. (3); obake drawings lie inside the omitted span; the drawings before
the span decelerate into it and those after it decelerate out of it (tame/tsume).
"""

from __future__ import annotations

import numpy as np
import pytest

import monaca
from monaca.partition import segment_distances


def smoothstep(x):
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3 - 2 * x)


def whip_clip(fps: float = 120.0):
    base = monaca.synthetic_clip(seconds=2.0, noise=0.0)
    sk = base.skeleton
    names = list(sk.joint_names)
    F = 241
    t = np.arange(F) / fps
    # Arm angle: 0 -> 0.5 rad slowly (0.1–0.8 s), 0.5 -> 2.6 rad in 60 ms (0.9–0.96 s),
    # 2.6 -> 2.9 rad slowly (1.05–1.8 s).
    angle = 0.5 * smoothstep((t - 0.1) / 0.7) + 2.1 * smoothstep((t - 0.9) / 0.06) + 0.3 * smoothstep((t - 1.05) / 0.75)
    rot = np.tile(np.array([0.0, 0.0, 0.0, 1.0]), (F, len(names), 1))
    arm = names.index("RightArm")
    # About +Z (the character faces +Z): the arm swings in the frontal plane, seen by the camera.
    rot[:, arm, 2] = np.sin(angle / 2)
    rot[:, arm, 3] = np.cos(angle / 2)
    tr = np.tile(np.asarray(base.translations)[0:1], (F, 1, 1))
    return monaca.Motion.from_arrays(names, list(sk.parents), np.asarray(sk.offsets), fps, rot, [0], tr,
                                     list(sk.rotation_orders))


@pytest.fixture(scope="module")
def converted():
    m = whip_clip()
    F = m.num_frames
    settings = monaca.Settings(keyposes_frames=[0, F - 1], inbetweens=6, omission=0.6, koma=2)
    return m, monaca.convert(m, settings)


def test_the_interval_is_detected_as_fast(converted) -> None:
    _, r = converted
    (iv,) = r.schedule.intervals
    assert iv.fast and iv.omitted is not None


def test_omission_satisfies_eq3(converted) -> None:
    _, r = converted
    (iv,) = r.schedule.intervals
    fm = r.analysis.fast_motion[0]
    frames = [0] + [f - iv.start for f in iv.inbetweens] + [iv.end - iv.start]
    assert fm is not None and list(fm.frames) == frames
    sub = r.interval_projection(0)
    D = segment_distances(sub, frames, iv.curve, r.analysis.weights[0])
    assert D.sum() == pytest.approx(1.0)
    a, b = iv.omitted
    h = frames.index(a - iv.start)
    assert frames[h + 1] == b - iv.start  # the omitted span is one segment
    assert D[h] > 0.6, D  # Eq. (3): d_max / sum d > thr_h
    assert D[h] == pytest.approx(fm.omitted_share, rel=1e-9)
    # It covers the whip: the frame of peak arm speed is inside the span.
    P = r.working.world_positions()
    hand = list(r.working.joint_names).index("RightHand")
    peak = int(np.argmax(np.linalg.norm(np.diff(P[:, hand], axis=0), axis=1))) + 1
    assert a < peak <= b


def test_obake_lie_inside_the_omitted_span(converted) -> None:
    _, r = converted
    (iv,) = r.schedule.intervals
    a, b = iv.omitted
    assert len(iv.obake) == 1
    assert all(a < f < b for f in iv.obake)
    obake = [d for d in r.schedule.drawings if d.role == "obake"]
    assert [d.source_frame for d in obake] == list(iv.obake)


def test_drawings_decelerate_into_and_out_of_the_span(converted) -> None:
    _, r = converted
    (iv,) = r.schedule.intervals
    frames = [0] + [f - iv.start for f in iv.inbetweens] + [iv.end - iv.start]
    sub = r.interval_projection(0)
    D = segment_distances(sub, frames, iv.curve, r.analysis.weights[0])
    h = frames.index(iv.omitted[0] - iv.start)
    before, after = D[:h], D[h + 1 :]
    assert len(before) >= 2 and len(after) >= 2, (before, after)
    # Decelerating in time: each segment no longer than the one before it.
    assert np.all(np.diff(before) <= 1e-9), before
    assert np.all(np.diff(after) <= 1e-9), after
    # In proportion to durations: the slow parts before (0.1–0.9 s) and after (0.96–1.8 s)
    # are about equally long, so they get about equally many in-betweens.
    assert abs(len(before) - len(after)) <= 1


def test_omission_off_keeps_plain_tsume_wari() -> None:
    m = whip_clip()
    r = monaca.convert(m, keyposes_frames=[0, m.num_frames - 1], inbetweens=6, koma=2, fast=False)
    (iv,) = r.schedule.intervals
    assert not iv.fast and iv.omitted is None and iv.obake == ()
