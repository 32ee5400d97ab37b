"""Production rigs and captures, bpy-free: which bones play the roles, which bones the
conversion reads, whether the source rate looks right, and per-interval overrides keyed by
their interval's start key. Plain Python and numpy (tested in tests/python/test_blender_mapping.py).

Roles.  The core detects roles by name and structure (``monaca.detect_roles``: names pick the
hands, feet and head, the parents give elbows, shoulders, knees and thighs). A production rig
has several bones per body part: Rigify has the deform bone ``DEF-forearm.L`` and its twist
segment ``DEF-forearm.L.001``, the original ``ORG-forearm.L``, mechanism bones ``MCH-…`` and
controls ``hand_ik.L``, ``forearm_fk.L``; the parent of ``DEF-hand.L`` is a twist segment, not
the elbow. :func:`rig_roles` names the roles for such rigs (Rigify's ``DEF-`` names, else its
``ORG-`` names; Mixamo's ``mixamorig:`` names) and, for any other rig, picks the hands, feet
and head among the deform bones and never a control or mechanism bone; the core derives the
rest from the hierarchy.
"""

from __future__ import annotations

import re
from typing import Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

#: Words of bones that animate others instead of the skin (controls, IK targets, poles,
#: mechanism): never a role.
CONTROL_WORDS = frozenset({
    "ik", "fk", "pole", "target", "tgt", "ctrl", "ctl", "control", "controller", "mch",
    "tweak", "handle", "helper", "vis", "wgt", "widget", "ikfk", "parent", "socket", "prop",
})

ROLE_NAMES = ("head", "hips", "left_shoulder", "right_shoulder", "left_elbow", "right_elbow",
              "left_wrist", "right_wrist", "left_thigh", "right_thigh", "left_knee",
              "right_knee", "left_ankle", "right_ankle")

#: Rigify (the human metarig, Blender 4.2-5.3): role -> bone name without the prefix.
RIGIFY = {
    "hips": "spine", "head": "spine.006",
    "left_shoulder": "upper_arm.L", "right_shoulder": "upper_arm.R",
    "left_elbow": "forearm.L", "right_elbow": "forearm.R",
    "left_wrist": "hand.L", "right_wrist": "hand.R",
    "left_thigh": "thigh.L", "right_thigh": "thigh.R",
    "left_knee": "shin.L", "right_knee": "shin.R",
    "left_ankle": "foot.L", "right_ankle": "foot.R",
}
RIGIFY_PREFIXES = ("DEF-", "ORG-")

#: Mixamo: role -> bone name after the ``mixamorig:`` (or ``mixamorig1:`` …) namespace.
MIXAMO = {
    "hips": "Hips", "head": "Head",
    "left_shoulder": "LeftArm", "right_shoulder": "RightArm",
    "left_elbow": "LeftForeArm", "right_elbow": "RightForeArm",
    "left_wrist": "LeftHand", "right_wrist": "RightHand",
    "left_thigh": "LeftUpLeg", "right_thigh": "RightUpLeg",
    "left_knee": "LeftLeg", "right_knee": "RightLeg",
    "left_ankle": "LeftFoot", "right_ankle": "RightFoot",
}
_MIXAMO_NS = re.compile(r"^mixamorig\d*:")


def name_tokens(name: str) -> List[str]:
    """The core's tokenization (cpp/src/roles.cpp ``name_tokens``): namespace dropped,
    split at non-alphanumerics, letter/digit changes and camel case, lower case."""
    cut = max(name.rfind(":"), name.rfind("|"))
    s = name[cut + 1:] if cut >= 0 else name
    out: List[str] = []
    cur = ""
    for i, c in enumerate(s):
        if not c.isalnum() or not c.isascii():
            if cur:
                out.append(cur)
            cur = ""
            continue
        if c.isdigit():
            if cur and not cur[-1].isdigit():
                out.append(cur)
                cur = ""
            cur += c
            continue
        if cur and cur[-1].isdigit():
            out.append(cur)
            cur = ""
        if c.isupper() and cur:
            prev_lower = s[i - 1].islower()
            next_lower = i + 1 < len(s) and s[i + 1].islower()
            prev_upper = s[i - 1].isupper()
            if prev_lower or (prev_upper and next_lower):
                out.append(cur)
                cur = ""
        cur += c.lower()
    if cur:
        out.append(cur)
    return out


def is_control(name: str) -> bool:
    """A control, IK/FK, pole, target or mechanism bone (Rigify ``MCH-``, ``hand_ik.L``)."""
    if name.startswith(("MCH-", "WGT-", "VIS_", "CTRL-", "CTL_")):
        return True
    return bool(CONTROL_WORDS.intersection(name_tokens(name)))


def _side(tokens: Sequence[str]) -> int:
    left = any(t in ("left", "l", "lft") for t in tokens)
    right = any(t in ("right", "r", "rt", "rgt") for t in tokens)
    return 0 if left == right else (-1 if left else 1)


_SKIP = frozenset({"end", "top", "nub", "site", "tip", "thumb", "index", "middle", "mid",
                   "ring", "pinky", "little", "finger", "fingers", "toe", "toes", "toebase",
                   "carpal", "metacarpal", "share", "twist", "roll"})


def _depths(parents: Sequence[int]) -> List[int]:
    d: List[int] = []
    for p in parents:
        d.append(0 if p < 0 else d[p] + 1)
    return d


def rig_roles(names: Sequence[str], parents: Sequence[int],
              deform: Optional[Sequence[bool]] = None) -> Dict[str, str]:
    """Role -> bone for the rigs the core's names do not cover (a bone order with parents
    first). Rigify and Mixamo get every role; any other rig the hands, feet and head (the
    ends the core's structure starts from), chosen among deform bones when there are any and
    never among controls. Roles it cannot name are left out (the core detects them)."""
    present = set(names)
    for prefix in RIGIFY_PREFIXES:
        hit = {r: prefix + b for r, b in RIGIFY.items() if prefix + b in present}
        if len(hit) >= len(RIGIFY) - 1:  # an older Rigify names the head DEF-head / ORG-head
            if "head" not in hit and prefix + "head" in present:
                hit["head"] = prefix + "head"
            return hit
    mix: Dict[str, str] = {}
    for n in names:
        m = _MIXAMO_NS.match(n)
        if m:
            tail = n[m.end():]
            for r, b in MIXAMO.items():
                if tail == b and r not in mix:
                    mix[r] = n
    if len(mix) == len(MIXAMO):
        return mix
    deform = [True] * len(names) if deform is None else [bool(d) for d in deform]
    use_deform = any(deform) and not all(deform)
    depth = _depths(parents)
    out: Dict[str, str] = {}
    wants = (("left_wrist", -1, ("wrist",), ("hand",)), ("right_wrist", 1, ("wrist",), ("hand",)),
             ("left_ankle", -1, ("ankle",), ("foot",)), ("right_ankle", 1, ("ankle",), ("foot",)),
             ("head", 0, ("head",), ()))
    for role, side, preferred, fallback in wants:
        best: Optional[Tuple[int, int, int, int]] = None
        for j, n in enumerate(names):
            t = name_tokens(n)
            if is_control(n) or _SKIP.intersection(t):
                continue
            if side != 0 and _side(t) != side:
                continue
            prio = 0 if any(w in t for w in preferred) else (1 if any(w in t for w in fallback) else 99)
            if prio == 99:
                continue
            key = (0 if (deform[j] or not use_deform) else 1, prio, depth[j], j)
            if best is None or key < best:
                best = key
        if best is not None:
            out[role] = names[best[3]]
    return out


def read_bones(names: Sequence[str], parents: Sequence[int], deform: Sequence[bool],
               needed: Sequence[str] = ()) -> List[int]:
    """The bones an evaluated read samples (indices, parents first): the deform bones when
    the rig has both deform and other bones (a production rig: controls and mechanism bones
    move the deform ones), else every bone; with ``needed`` (the fast path) only those bones
    and the bones on their chains up to their common ancestor."""
    j = len(names)
    keep = [bool(d) for d in deform]
    if not any(keep) or all(keep):
        keep = [True] * j
    if needed:
        index = {n: i for i, n in enumerate(names)}
        chains = []
        for n in needed:
            if n not in index:
                raise ValueError(f"bone {n!r} is not in the armature")
            chain = []
            k = index[n]
            while k >= 0:
                chain.append(k)
                k = parents[k]
            chains.append(chain)
        common = set(chains[0])
        for c in chains[1:]:
            common &= set(c)
        top = max(common, key=lambda k: _depths(parents)[k]) if common else -1
        sel = set()
        for c in chains:
            for k in c:
                sel.add(k)
                if k == top:
                    break
        keep = [i in sel and (keep[i] or names[i] in needed) for i in range(j)]
    return [i for i in range(j) if keep[i]]


def nearest_kept_parents(parents: Sequence[int], kept: Sequence[int],
                         names: Optional[Sequence[str]] = None) -> List[int]:
    """Parents of the kept bones among the kept bones (nearest kept ancestor, -1 for none),
    as positions in ``kept``. With ``names``, a non-kept ancestor that has a kept counterpart
    by Rigify's naming (``ORG-spine.003`` / ``MCH-…`` -> ``DEF-spine.003``) stands for it: a
    Rigify rig's deform bones hang from ORG and MCH bones, not from each other."""
    pos = {k: i for i, k in enumerate(kept)}
    by_name = {names[k]: k for k in kept} if names is not None else {}
    out = []
    for k in kept:
        p = parents[k]
        found = -1
        while p >= 0:
            if p in pos:
                found = p
                break
            if names is not None:
                head, sep, tail = names[p].partition("-")
                c = by_name.get("DEF-" + tail) if sep and head in ("ORG", "MCH") else None
                if c is not None and c != k:
                    found = c
                    break
            p = parents[p]
        out.append(pos[found] if found >= 0 else -1)
    return out


def parents_first(parents: Sequence[int]) -> List[int]:
    """An order of the nodes with every parent before its children (depth first)."""
    children: Dict[int, List[int]] = {}
    for i, p in enumerate(parents):
        children.setdefault(p, []).append(i)
    order: List[int] = []
    stack = list(reversed(children.get(-1, [])))
    while stack:
        i = stack.pop()
        order.append(i)
        stack.extend(reversed(children.get(i, [])))
    if len(order) != len(parents):
        raise ValueError("the bones' parents form a cycle")
    return order


# ---------------------------------------------------------------------------------------
# The source rate
# ---------------------------------------------------------------------------------------

#: Capture rates to choose from when a rate is guessed (mocap systems and video).
COMMON_RATES = (24.0, 25.0, 30.0, 50.0, 60.0, 100.0, 120.0, 240.0)

#: The rate guess scores each common rate by how human the motion looks at it: the 90th
#: percentile of the joints' speed near HUMAN_SPEED (character heights per second) and the
#: joints' characteristic angular frequency (rms acceleration / rms velocity, root-relative,
#: smoothed over 25 ms) near HUMAN_OMEGA (rad/s). On the 11 shared captures (CMU 120 fps,
#: Character Creator 60, Bandai Namco 30 fps: walks, runs, punches, sword slashes) the speed
#: alone ranges 0.5-2.8 H/s and the frequency 4.6-13 rad/s, but together they guess every
#: clip's rate within a factor 2 (tests/python/test_blender_mapping.py).
HUMAN_SPEED = 1.1
HUMAN_OMEGA = 9.0
#: A rate is flagged only when the guess is at least this factor away from it: 120 fps read
#: as 24 (5x) is, 30 read as 24 (1.25x) is not (within the spread of real takes).
RATE_FACTOR = 3.0


def character_height(positions: np.ndarray) -> float:
    """Spec §2 H: the 95th percentile over frames of the joints' vertical (core Y) extent."""
    y = np.asarray(positions, dtype=np.float64)[..., 1]
    return float(np.percentile(y.max(axis=1) - y.min(axis=1), 95))


def _smooth(x: np.ndarray, sigma: float) -> np.ndarray:
    if sigma < 0.3:
        return x
    r = int(np.ceil(3 * sigma))
    if len(x) <= 2 * r + 3:
        return x
    t = np.arange(-r, r + 1)
    k = np.exp(-0.5 * (t / sigma) ** 2)
    k /= k.sum()
    flat = x.reshape(len(x), -1)
    out = np.empty((len(x) - 2 * r, flat.shape[1]))
    for c in range(flat.shape[1]):
        out[:, c] = np.convolve(flat[:, c], k, mode="valid")
    return out.reshape((-1,) + x.shape[1:])


def motion_look(positions: np.ndarray, rate: float, height: Optional[float] = None) -> Tuple[float, float]:
    """(90th percentile joint speed in H/s, characteristic angular frequency in rad/s) of
    core positions (F, J, 3) played at ``rate``."""
    p = np.asarray(positions, dtype=np.float64)
    h = character_height(p) if height is None else float(height)
    if not h > 0:
        return float("nan"), float("nan")
    speed = np.linalg.norm(np.diff(p, axis=0), axis=-1) * rate / h
    rel = _smooth((p - p[:, :1]) / h, 0.025 * rate)
    v = np.diff(rel, axis=0) * rate
    a = np.diff(v, axis=0) * rate
    rv = float(np.sqrt(np.mean(np.sum(v * v, axis=-1)))) if v.size else 0.0
    ra = float(np.sqrt(np.mean(np.sum(a * a, axis=-1)))) if a.size else 0.0
    return float(np.percentile(speed, 90)), (ra / rv if rv > 0 else float("nan"))


def guess_rate(positions: np.ndarray) -> Optional[float]:
    """The common capture rate at which the motion looks most human, or None (too short,
    or still)."""
    p = np.asarray(positions, dtype=np.float64)
    if p.ndim != 3 or p.shape[0] < 16:
        return None
    h = character_height(p)
    best = None
    for r in COMMON_RATES:
        v, w = motion_look(p, r, h)
        if not (np.isfinite(v) and np.isfinite(w) and v > 0 and w > 0):
            return None
        score = abs(np.log(v / HUMAN_SPEED)) + abs(np.log(w / HUMAN_OMEGA))
        if best is None or score < best[0]:
            best = (score, r)
    return best[1]


def rate_warning(positions: np.ndarray, fps: float, *, what: str = "the scene rate") -> str:
    """A warning when the motion at ``fps`` looks like a capture at a rate at least
    :data:`RATE_FACTOR` away ("" when it looks right or cannot be told)."""
    g = guess_rate(positions)
    if g is None or not fps > 0:
        return ""
    ratio = g / fps
    if 1.0 / RATE_FACTOR < ratio < RATE_FACTOR:
        return ""
    return (f"the action is read at {what} ({fps:g} fps) but moves like a capture at about "
            f"{g:g} fps ({ratio:.2g}x); set (A) Source Rate to the file's rate (or type "
            f"{fps:g} to keep it), or import with File > Import > Motion Capture for MoNACA, "
            f"which records it")


def bvh_frame_rate(header: str) -> Optional[float]:
    """The rate of a BVH file from its ``Frame Time:`` line (a rounded ``0.0333333`` is read
    as the nominal 30 fps, as the core's reader does), or None."""
    m = re.search(r"Frame\s+Time\s*:\s*([0-9.eE+-]+)", header)
    if not m:
        return None
    try:
        dt = float(m.group(1))
    except ValueError:
        return None
    if not (dt > 0 and np.isfinite(dt)):
        return None
    fps = 1.0 / dt
    nearest = round(fps)
    if nearest > 0 and abs(fps - nearest) <= 1e-4 * nearest:
        return float(nearest)
    return fps


# ---------------------------------------------------------------------------------------
# Per-interval overrides
# ---------------------------------------------------------------------------------------


def overrides_by_start(overrides: Sequence[Mapping], keys: Sequence[int]) -> Tuple[List[Dict], List[int]]:
    """Overrides stored by their interval's start key (``{"start": frame, …}``) -> the core's
    ``intervals`` (``{"interval": index, …}``) for the current key poses ``keys``; the starts
    that are no longer a key pose (or are the last one) are returned apart (stale)."""
    ks = sorted({int(k) for k in keys})
    pos = {k: i for i, k in enumerate(ks[:-1])}
    out: List[Dict] = []
    stale: List[int] = []
    for o in overrides:
        d = dict(o)
        start = int(d.pop("start"))
        i = pos.get(start)
        if i is None:
            stale.append(start)
            continue
        d["interval"] = i
        out.append(d)
    out.sort(key=lambda d: d["interval"])
    return out, stale


__all__ = ["rig_roles", "read_bones", "nearest_kept_parents", "parents_first", "is_control", "name_tokens",
           "motion_look", "guess_rate", "rate_warning", "bvh_frame_rate", "overrides_by_start",
           "character_height", "COMMON_RATES", "HUMAN_SPEED", "HUMAN_OMEGA", "RATE_FACTOR"]
