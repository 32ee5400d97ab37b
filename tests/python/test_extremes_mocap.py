"""Extremes as key poses, kept through fast motion (issue 20, "What must be shown").

The limb extremes are measured here independently of the product's detector, as the issue
defines them: local maxima of a hand's or a foot's distance from the hips with at least
0.25 H prominence and 0.3 s apart (scipy.signal.find_peaks), drawn when a key or an
in-between (not an obake) lies within 50 ms. On the built-in synthetic clip the extremes are
known from its script: the top of the jump and the throw's full extension.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path
from typing import List, Tuple

import numpy as np
import pytest
from scipy.signal import find_peaks

import monaca
from monaca.synthetic import TIMELINE

LIMBS = ("left_wrist", "right_wrist", "left_ankle", "right_ankle")
TOLERANCE_S = 0.05


@lru_cache(maxsize=None)
def converted(path: str, method: str):
    m = monaca.read_bvh(path)
    return m, monaca.convert(m, method=method)


@lru_cache(maxsize=None)
def synthetic(**overrides):
    m = monaca.synthetic_clip()
    return m, monaca.convert(m, **overrides)


def limb_extremes(motion, result, prominence: float = 0.25) -> List[Tuple[int, str]]:
    """The issue's measure on the working motion (120 fps), usable frames only."""
    s = result.schedule
    P = result.working.world_positions()
    roles = monaca.detect_roles(motion)
    first, fps, H = s.source.first_frame, s.source.fps, s.source.height
    out = []
    for limb in LIMBS:
        d = np.linalg.norm(P[first:, roles[limb]] - P[first:, roles["hips"]], axis=1) / H
        peaks, _ = find_peaks(d, prominence=prominence, distance=max(1, round(0.3 * fps)))
        out += [(int(p) + first, limb) for p in peaks]
    return sorted(out)


def drawn_frames(schedule) -> np.ndarray:
    return np.array(sorted({d.source_frame for d in schedule.drawings if d.role != "obake"}))


def is_drawn(schedule, frame: int) -> bool:
    return bool(np.min(np.abs(drawn_frames(schedule) - frame)) <= TOLERANCE_S * schedule.source.fps + 1e-9)


def recall(paths, method: str) -> Tuple[int, int]:
    hit = total = 0
    for p in paths:
        m, r = converted(str(p), method)
        ex = limb_extremes(m, r)
        hit += sum(is_drawn(r.schedule, f) for f, _ in ex)
        total += len(ex)
    return hit, total


# ----------------------------------------------------------------------- constructed motion


def test_synthetic_throw_and_jump_apex_are_extreme_keys() -> None:
    m, r = synthetic()
    s = r.schedule
    fps = s.source.fps
    P = r.working.world_positions()
    roles = monaca.detect_roles(m)
    span = {name: (a, b) for a, b, name in TIMELINE}
    keys = dict(zip(s.keyposes, s.keyposes_kind))
    assert list(r.analysis.keyposes_kind) == list(s.keyposes_kind)

    def extreme_key_near(frame: float) -> int:
        near = [k for k, kind in keys.items() if kind == "extreme" and abs(k - frame) <= TOLERANCE_S * fps]
        assert near, (frame, keys)
        return near[0]

    # The throw at full extension: the right hand farthest from the hips in the throw and
    # its follow-through.
    a, b = round(span["throw"][0] * fps), round(span["follow-through"][1] * fps)
    reach = np.linalg.norm(P[a:b, roles["right_wrist"]] - P[a:b, roles["hips"]], axis=1)
    throw = extreme_key_near(a + int(np.argmax(reach)))
    # The top of the jump: the hips' highest frame in the jump.
    a, b = round(span["jump"][0] * fps), round(span["land"][1] * fps)
    extreme_key_near(a + int(np.argmax(P[a:b, roles["hips"], 1])))
    # The throw is fast: the omission and obake come before and/or after it, never over it.
    for iv in s.intervals:
        if iv.omitted is not None:
            assert not iv.omitted[0] < throw < iv.omitted[1], iv
    assert any(iv.omitted is not None and throw in (iv.omitted[0], iv.omitted[1]) for iv in s.intervals)
    # Held for timing.extreme_hold koma slots (default 2).
    koma = s.intervals[0].koma
    hold = [d.hold for d in s.drawings if d.role == "key" and d.source_frame == throw]
    assert hold == [2 * koma]
    _, r1 = synthetic(timing__extreme_hold=1)
    assert [d.hold for d in r1.schedule.drawings if d.role == "key" and d.source_frame == throw] == [koma]


def test_extremes_off_leaves_valley_keys_only() -> None:
    _, r = synthetic(keyposes__extremes=False)
    kinds = r.schedule.keyposes_kind
    assert "extreme" not in kinds and set(kinds) <= {"valley", "fixed"}
    assert kinds[0] == kinds[-1] == "fixed"


def test_contact_keys_are_foot_landings() -> None:
    _, r = synthetic(keyposes__contact_keys=True)
    s = r.schedule
    landings = {span[0] for side in r.analysis.contacts for span in side}
    contact = [k for k, kind in zip(s.keyposes, s.keyposes_kind) if kind == "contact"]
    assert contact and set(contact) <= landings


@pytest.mark.parametrize("name,value", [("keyposes.extreme_prominence", 0.0), ("keyposes.extreme_separation", -1),
                                        ("keyposes.apex_prominence", 20.0), ("timing.extreme_hold", 0)])
def test_bad_extreme_settings_name_the_setting(name: str, value) -> None:
    with pytest.raises(monaca.SettingsError, match=name.replace(".", r"\.")):
        monaca.convert(monaca.synthetic_clip(seconds=2.0), **{name.replace(".", "__"): value})


# ----------------------------------------------------------------------------- shared clips


def test_limb_extremes_are_drawn(mocap_clips) -> None:
    """>= 95% of the limb extremes within 50 ms (issue 20: 63% before, DS 83% on the held-out
    set). DS shares MoNACA's key poses, the extremes among them, so its figure is reported,
    not bounded."""
    hit, total = recall(mocap_clips, "monaca")
    ds_hit, ds_total = recall(mocap_clips, "ds")
    print(f"limb extremes drawn within 50 ms: MoNACA {hit}/{total}, DS {ds_hit}/{ds_total}")
    assert total >= 10, "too few extremes on the shared clips to measure"
    assert hit >= 0.95 * total, (hit, total)


def test_no_omitted_span_contains_an_extreme(mocap_clip: Path) -> None:
    """Neither an extreme key nor an extreme of the independent measure lies inside an omitted
    span (farther than the 50 ms tolerance from its drawn ends)."""
    m, r = converted(str(mocap_clip), "monaca")
    s = r.schedule
    tol = TOLERANCE_S * s.source.fps
    extreme_keys = [k for k, kind in zip(s.keyposes, s.keyposes_kind) if kind == "extreme"]
    found = [f for f, _ in limb_extremes(m, r)]
    for iv in s.intervals:
        if iv.omitted is None:
            continue
        a, b = iv.omitted
        assert not any(a < k < b for k in extreme_keys), (iv, extreme_keys)
        assert not any(a + tol < f < b - tol for f in found), (iv, found)


def test_interior_keys_sit_in_a_valley_or_at_an_extreme(mocap_clip: Path) -> None:
    """Every interior key is a local minimum of the filtered speed (valley keys) or within
    50 ms of a peak of a limb's distance from the hips (prominence 0.15 H) or of the hips'
    height (0.03 H) found here with find_peaks (extreme keys)."""
    m, r = converted(str(mocap_clip), "monaca")
    s = r.schedule
    fps, H, first = s.source.fps, s.source.height, s.source.first_frame
    P = r.working.world_positions()
    roles = monaca.detect_roles(m)
    peaks: List[int] = []
    for limb in LIMBS:
        d = np.linalg.norm(P[first:, roles[limb]] - P[first:, roles["hips"]], axis=1) / H
        peaks += list(find_peaks(d, prominence=0.15)[0] + first)
    peaks += list(find_peaks(P[first:, roles["hips"], 1] / H, prominence=0.03)[0] + first)
    fs = np.asarray(r.analysis.filtered_speed)
    ends = {f for t in s.takes for f in t}
    for k, kind in zip(s.keyposes, s.keyposes_kind):
        if k in ends:
            assert kind == "fixed"
        elif kind == "valley":
            assert fs[k] <= fs[k - 1] and fs[k] <= fs[k + 1], (k, fs[k - 1:k + 2])
        else:
            assert kind == "extreme", (k, kind)
            assert peaks and min(abs(k - p) for p in peaks) <= TOLERANCE_S * fps, (k, sorted(peaks))
