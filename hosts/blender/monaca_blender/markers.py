"""What the add-on's timeline markers say: key poses with their kind, capture defects, and
which speed-graph points are extremes; and what the user's camera markers ask for (a cut
plan). Plain Python: this module never imports bpy, so the
names and frames are unit-tested without Blender (tests/python/test_blender_mapping.py);
:mod:`.io_blender` only creates the markers.

Key markers (paper §6 (C), issue 20): ``K1``, ``K2`` … in key order, with the key's kind
after a middle dot when it is not a speed valley: ``K3·x`` an extreme (a limb at full
extension, a jump's top), ``K4·c`` a foot landing (contact key), ``K1·f`` a fixed key (the
clip's and each take's ends, the user's fixed keys, the ends of a frozen span).

Defect markers (issue 16): one at the first frame of each detected defect, named by its kind
and what the conversion does with it (``spike: repaired``, ``seam: split``, ``T-pose:
excluded``, ``frozen: held``), and ``… end`` at its last frame when it spans more than one
frame. They only mark the source timeline: nothing in the source action changes.
"""

from __future__ import annotations

import re
from typing import Callable, List, Mapping, Optional, Sequence, Tuple

#: The kind's letter in a key marker's name; valleys (the paper's key poses) have none.
KIND_SUFFIX: Mapping[str, str] = {"valley": "", "extreme": "x", "contact": "c", "fixed": "f"}
SEPARATOR = "\u00b7"  # middle dot

DEFECT_LABEL: Mapping[str, str] = {"spike": "spike", "seam": "seam", "tpose": "T-pose", "frozen": "frozen"}


def key_marker_name(index: int, kind: Optional[str] = None) -> str:
    """``K{index + 1}`` with ``·x`` / ``·c`` / ``·f`` for an extreme, contact or fixed key.

    Raises:
        ValueError: an unknown kind (the schedule's ``keyposes_kind`` knows four).
    """
    if kind is None or kind == "":
        return f"K{index + 1}"
    if kind not in KIND_SUFFIX:
        raise ValueError(f"keyposes_kind: unknown key pose kind {kind!r}; expected one of "
                         f"{', '.join(KIND_SUFFIX)}")
    suffix = KIND_SUFFIX[kind]
    return f"K{index + 1}{SEPARATOR}{suffix}" if suffix else f"K{index + 1}"


def key_markers(frames: Sequence[float], kinds: Optional[Sequence[str]] = None) -> List[Tuple[str, int]]:
    """``(name, frame)`` per key pose; ``frames`` already on the scene timeline. ``kinds``
    (one per key, or None for files written before key kinds existed).

    Raises:
        ValueError: ``kinds`` of another length than ``frames``, or an unknown kind.
    """
    if kinds is not None and len(kinds) and len(kinds) != len(frames):
        raise ValueError(f"keyposes_kind: {len(kinds)} kinds for {len(frames)} key poses")
    ks = list(kinds) if kinds is not None and len(kinds) else [None] * len(frames)
    return [(key_marker_name(i, k), int(round(f))) for i, (f, k) in enumerate(zip(frames, ks))]


def defect_markers(defects: Sequence, to_scene: Callable[[Sequence[int]], Sequence[float]]) -> List[Tuple[str, int]]:
    """``(name, frame)`` for each defect (objects with ``kind``, ``frames`` (first, last) and
    ``action``, or dicts with those keys), frames mapped by ``to_scene`` (working-rate
    frames -> scene frames). Sorted by frame."""
    out: List[Tuple[str, int]] = []
    for d in defects:
        get = d.get if isinstance(d, Mapping) else (lambda k, _d=d: getattr(_d, k))
        kind, (a, b), action = str(get("kind")), get("frames"), str(get("action"))
        label = f"{DEFECT_LABEL.get(kind, kind)}: {action}"
        fa, fb = (int(round(v)) for v in to_scene([int(a), int(b)]))
        out.append((label, fa))
        if int(b) > int(a):
            out.append((f"{DEFECT_LABEL.get(kind, kind)} end", fb))
    return sorted(out, key=lambda t: t[1])


def extreme_points(keys: Sequence[int], kinds: Sequence[str], num_points: int) -> List[int]:
    """Indices of the speed graph's points (one per working frame) that are extreme keys: the
    add-on gives them Blender's ``EXTREME`` keyframe type, so the Graph Editor marks them."""
    if len(kinds) != len(keys):
        return []
    return [int(k) for k, kind in zip(keys, kinds) if kind == "extreme" and 0 <= int(k) < num_points]


__all__ = ["KIND_SUFFIX", "SEPARATOR", "DEFECT_LABEL", "key_marker_name", "key_markers", "defect_markers",
           "extreme_points"]


def camera_marker_plan(marks: Sequence[Tuple[float, str, object]], to_working: Callable[[float], int],
                       last_frame: int) -> Tuple[List[Tuple[int, str, object]], List[str]]:
    """The host's cut plan (core setting ``cuts.plan``) from the scene's markers bound to
    cameras, Blender's marker camera switching: ``(scene frame, marker name, camera)`` ->
    ``[(working frame, marker name, camera)]`` in frame order, and notes on markers left out.

    As in Blender, the camera shown at a frame is the last marker's at or before it: of the
    markers at or before the source's first frame only the last counts (from working frame
    0); a marker at or after the source's ``last_frame`` (working rate) shows nothing of it
    and is left out, as is the earlier of two markers on one working frame. The core then
    starts each camera at the key pose nearest its frame.
    """
    ordered = sorted(((float(f), str(n), c) for f, n, c in marks), key=lambda t: (t[0], t[1]))
    plan: List[Tuple[int, str, object]] = []
    notes: List[str] = []
    for frame, name, cam in ordered:
        w = max(0, int(to_working(frame)))
        if w >= last_frame:
            notes.append(f"camera marker {name!r} is at or after the source's end: left out")
            continue
        if plan and plan[-1][0] == w:
            notes.append(f"camera marker {plan[-1][1]!r} is replaced by {name!r} on the same frame")
            plan.pop()
        plan.append((w, name, cam))
    return plan, notes


def name_plan_entries(text: str, names: Sequence[str]) -> str:
    """A core message about ``cuts.plan[i]`` with the marker the entry came from named."""
    def named(m: "re.Match[str]") -> str:
        i = int(m.group(1))
        return f"camera marker {names[i]!r} ({m.group(0)})" if 0 <= i < len(names) else m.group(0)

    return re.sub(r"cuts\.plan\[(\d+)\]", named, text)
