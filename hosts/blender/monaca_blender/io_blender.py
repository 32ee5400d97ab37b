"""The thin bpy layer: read an armature and its action into plain arrays, write keys, the
camera, markers and helper objects. All math is in :mod:`.mapping` (bpy-free).

Blender versions.  4.2/4.3 keep an action's F-Curves in ``action.fcurves``; 4.4 introduced
slotted actions (layers -> strips -> one channelbag per slot), still with ``action.fcurves``
as a proxy for the first slot; 5.0 removed that proxy.  :func:`is_slotted` decides once,
from ``bpy.app.version``, and every read/write goes through :func:`action_fcurves_for_read`
/ :func:`ensure_fcurve_collection`, which use ``bpy_extras.anim_utils`` helpers where the
running Blender has them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Iterable, List, Optional, Sequence, Tuple

import bpy
import numpy as np

from . import mapping, markers

#: Custom properties the add-on puts on IDs it writes (so it recognises its own output).
PROP_OUTPUT = "monaca_output"          # on an action: 1 = written by MoNACA
PROP_SOURCE = "monaca_source_action"   # on an output action: the source action's name
PROP_OBAKE = "monaca_obake"            # on the armature object, keyed: 1 while an obake shows
PROP_DRAWING = "monaca_drawing"        # on the armature object, keyed: index of the drawing
PROP_ROLE = "monaca_role"              # keyed: 0 key, 1 in-between, 2 obake
PROP_MARKERS = "monaca_markers"        # on the scene: "name@frame" of the markers we made
PROP_SOURCE_FPS = "monaca_source_fps"  # on a source action: the file's rate (monaca.import_bvh)

CAMERA_NAME = "MoNACA Camera"
TRIANGLE_NAME = "MoNACA Pose Triangle"
SPEED_NAME = "MoNACA Speed"

ROLE_CODES = {"key": 0, "inbetween": 1, "obake": 2}
#: Dope-sheet key types: key poses (genga) are keyframes, in-betweens (nakawari) breakdowns,
#: obake (ghost/smear drawings) jitter keys so they stand out.
KEY_TYPES = {"key": "KEYFRAME", "inbetween": "BREAKDOWN", "obake": "JITTER"}


def is_slotted() -> bool:
    """Blender 4.4+ (slotted actions; in 5.0 the only API)."""
    return bpy.app.version >= (4, 4, 0)


def _enum_value(struct, prop: str, ident: str) -> int:
    return struct.bl_rna.properties[prop].enum_items[ident].value


# ---------------------------------------------------------------------------------------
# Reading
# ---------------------------------------------------------------------------------------


def check_bones(obj, translated_names: Iterable[str] = (), only: Optional[Iterable[str]] = None) -> None:
    """Raises MappingError naming the bones whose settings the mapping does not model:
    rotation not inherited, a relative parent, or (for bones with location keys) location
    in parent space. With ``only``, just those bones (the ones the conversion reads and
    writes): a setting elsewhere in the rig does not matter."""
    bad: List[str] = []
    tr = set(translated_names)
    keep = None if only is None else set(only)
    for b in obj.data.bones:
        if keep is not None and b.name not in keep:
            continue
        if b.parent is not None and not b.use_inherit_rotation:
            bad.append(f"{b.name} (Inherit Rotation off)")
        if getattr(b, "use_relative_parent", False):
            bad.append(f"{b.name} (Relative Parenting)")
        if b.name in tr and not b.use_local_location and not b.use_connect:
            bad.append(f"{b.name} (Local Location off)")
    if bad:
        raise mapping.MappingError(
            "bone settings MoNACA cannot map: " + ", ".join(bad[:6]) + (" …" if len(bad) > 6 else ""))


def read_rest(obj) -> mapping.RestSkeleton:
    """The armature's rest data, bones in depth-first order (parents first)."""
    if obj is None or obj.type != "ARMATURE":
        raise mapping.MappingError("choose an armature object as the character")
    bones = obj.data.bones
    if len(bones) == 0:
        raise mapping.MappingError(f"armature {obj.name!r} has no bones")
    names = [b.name for b in bones]
    parent_names = [b.parent.name if b.parent else None for b in bones]
    order = mapping.depth_first_order(names, parent_names)
    ordered = [names[i] for i in order]
    pos = {n: i for i, n in enumerate(ordered)}
    parents = [pos[parent_names[i]] if parent_names[i] is not None else -1 for i in order]
    ml = np.array([[list(row) for row in bones[names[i]].matrix_local] for i in order])
    connected = np.array([bones[names[i]].use_connect for i in order], dtype=bool)
    mw = np.array([list(row) for row in obj.matrix_world])
    return mapping.RestSkeleton(ordered, parents, ml, connected, mw)


def _slot_for(id_block, action, slot_identifier: str = ""):
    """The slot of ``action`` that animates ``id_block`` (4.4+)."""
    ad = id_block.animation_data
    if ad is not None and ad.action == action and ad.action_slot is not None:
        return ad.action_slot
    if slot_identifier:
        for s in action.slots:
            if s.identifier == slot_identifier:
                return s
    from bpy_extras import anim_utils  # noqa: PLC0415

    fn = getattr(anim_utils, "action_get_first_suitable_slot", None)
    if fn is not None:
        return fn(action, id_block.id_type)
    for s in action.slots:
        if s.target_id_type in (id_block.id_type, "UNSPECIFIED"):
            return s
    return None


def action_fcurves_for_read(id_block, action, slot_identifier: str = "") -> list:
    """The F-Curves of ``action`` that animate ``id_block`` (its slot's channelbag on 4.4+,
    ``action.fcurves`` before)."""
    if not is_slotted():
        return list(action.fcurves)
    slot = _slot_for(id_block, action, slot_identifier)
    if slot is None:
        return []
    from bpy_extras import anim_utils  # noqa: PLC0415

    fn = getattr(anim_utils, "action_get_channelbag_for_slot", None)
    if fn is not None:
        cb = fn(action, slot)
    else:
        cb = None
        for layer in action.layers:
            for strip in layer.strips:
                cb = strip.channelbag(slot)
                if cb:
                    break
            if cb:
                break
    return list(cb.fcurves) if cb else []


def slot_identifier_of(id_block) -> str:
    ad = id_block.animation_data
    if is_slotted() and ad is not None and ad.action_slot is not None:
        return ad.action_slot.identifier
    return ""


def action_frames(action) -> Tuple[int, int]:
    """The integer frame range sampled from an action (its manual range if set)."""
    a, b = action.frame_range
    start, end = int(np.floor(a + 1e-6)), int(np.ceil(b - 1e-6))
    return start, max(start, end)


def sample_fcurve(fc, frames: np.ndarray) -> np.ndarray:
    """Values of an F-Curve at integer ``frames``: the keys themselves when the curve has a
    key on every one of them and no modifiers (the BVH importer's case; exact and fast),
    else ``fcurve.evaluate`` per frame."""
    n = len(fc.keyframe_points)
    if n and len(fc.modifiers) == 0:
        co = np.empty(2 * n, dtype=np.float32)
        fc.keyframe_points.foreach_get("co", co)
        t, v = co[0::2].astype(np.float64), co[1::2].astype(np.float64)
        ti = np.round(t)
        if np.all(np.abs(t - ti) < 1e-4):
            idx = np.searchsorted(ti, frames)
            idx = np.clip(idx, 0, n - 1)
            if np.all(ti[idx] == frames):
                return v[idx]
    ev = fc.evaluate
    return np.fromiter((ev(float(f)) for f in frames), dtype=np.float64, count=len(frames))


@dataclass
class SourcePose:
    """A sampled action: per frame and bone (rest order) the ``matrix_basis`` rotation and
    location, and which bones have location / scale keys."""

    frames: np.ndarray                 # scene frames sampled (integers)
    rotation: np.ndarray               # (F, J, 3, 3)
    location: np.ndarray               # (F, J, 3)
    translated: np.ndarray             # (J,) location keys (and not connected)
    scaled: np.ndarray                 # (J,) scale keys
    rotation_modes: List[str]
    evaluated: Any = None              # an EvaluatedRead when read from the depsgraph


_ROT_PROP = {"QUATERNION": "rotation_quaternion", "AXIS_ANGLE": "rotation_axis_angle"}


def read_action(obj, action, rest: mapping.RestSkeleton, slot_identifier: str = "",
                frame_range: Optional[Tuple[int, int]] = None) -> SourcePose:
    """Samples ``action`` on every integer frame of its range for every bone of ``rest``.
    Channels the action does not animate keep the pose bone's current value, as Blender
    shows them. Reads only: the action is not touched."""
    start, end = frame_range or action_frames(action)
    frames = np.arange(start, end + 1, dtype=np.float64)
    nf, nj = len(frames), rest.num_bones
    curves = {(fc.data_path, fc.array_index): fc
              for fc in action_fcurves_for_read(obj, action, slot_identifier)}
    esc = bpy.utils.escape_identifier
    rotation = np.empty((nf, nj, 3, 3))
    location = np.zeros((nf, nj, 3))
    translated = np.zeros(nj, dtype=bool)
    scaled = np.zeros(nj, dtype=bool)
    modes: List[str] = []
    for j, name in enumerate(rest.names):
        pb = obj.pose.bones[name]
        mode = pb.rotation_mode
        modes.append(mode)
        prop = _ROT_PROP.get(mode, "rotation_euler")
        path = mapping.bone_path(name, prop, esc)
        vals = np.tile(np.array(tuple(getattr(pb, prop)), dtype=np.float64), (nf, 1))
        for i in range(vals.shape[1]):
            fc = curves.get((path, i))
            if fc is not None:
                vals[:, i] = sample_fcurve(fc, frames)
        rotation[:, j] = mapping.rotation_channels_to_matrix(mode, vals)
        lpath = mapping.bone_path(name, "location", esc)
        loc = np.tile(np.array(tuple(pb.location), dtype=np.float64), (nf, 1))
        for i in range(3):
            fc = curves.get((lpath, i))
            if fc is not None:
                loc[:, i] = sample_fcurve(fc, frames)
                translated[j] = True
        location[:, j] = loc
        spath = mapping.bone_path(name, "scale", esc)
        scaled[j] = any((spath, i) in curves for i in range(3))
    translated &= ~rest.connected
    check_bones(obj, [n for n, t in zip(rest.names, translated) if t])
    return SourcePose(frames, rotation, location, translated, scaled, modes)


def armature_motion(monaca, obj, action, fps: float, slot_identifier: str = ""):
    """(Motion, rest, source pose): the action as a core Motion in core axes."""
    rest = read_rest(obj)
    pose = read_action(obj, action, rest, slot_identifier)
    arrays = mapping.motion_arrays_from_pose(rest, pose.rotation, pose.location,
                                             pose.translated, fps)
    return arrays.to_motion(monaca), rest, pose


# ---------------------------------------------------------------------------------------
# Reading the evaluated pose (scene.monaca.pose_source = "EVALUATED")
# ---------------------------------------------------------------------------------------


def full_rig(obj) -> mapping.FullRig:
    """Every bone of the armature, depth first (for writing evaluated poses back)."""
    rest = read_rest(obj)
    return mapping.FullRig(rest.names, rest.parents, rest.matrix_local, rest.connected)


@dataclass
class EvaluatedRead:
    """What an evaluated read sampled: the read bones (``rest``, a subset of ``rig`` with
    parents remapped to the nearest read ancestor), per frame their pose matrices and the
    object's matrix."""

    rig: mapping.FullRig
    rest: mapping.RestSkeleton
    frames: np.ndarray
    pose: np.ndarray             # (F, R, 4, 4) armature space
    object_matrix: np.ndarray    # (F, 4, 4)
    rotation_modes: List[str] = field(default_factory=list)


def evaluated_subset(obj, needed: Sequence[str] = ()) -> mapping.RestSkeleton:
    """The bones an evaluated read samples (:func:`rigs.read_bones`) as a RestSkeleton."""
    from . import rigs  # noqa: PLC0415

    rest = read_rest(obj)
    bones = obj.data.bones
    deform = [bones[n].use_deform for n in rest.names]
    kept = rigs.read_bones(rest.names, rest.parents, deform, needed)
    parents = rigs.nearest_kept_parents(rest.parents, kept, rest.names)
    order = rigs.parents_first(parents)            # a counterpart parent may come later
    where = {o: i for i, o in enumerate(order)}
    kept = [kept[o] for o in order]
    parents = [where[parents[o]] if parents[o] >= 0 else -1 for o in order]
    return mapping.RestSkeleton([rest.names[k] for k in kept], parents,
                                rest.matrix_local[kept], rest.connected[kept], rest.object_matrix)


def _pose_matrices(pose_bones, idx: np.ndarray, buf: np.ndarray) -> np.ndarray:
    pose_bones.foreach_get("matrix", buf)
    # RNA matrices are stored column-major: the flat buffer holds each bone's columns.
    return buf.reshape(-1, 4, 4).transpose(0, 2, 1)[idx]


class EvaluatedReader:
    """Samples the depsgraph's evaluated pose frame by frame (``step`` reads a few frames, so
    a modal operator can show progress and stop; ``scene.frame_current`` is restored by
    :meth:`finish`). Nothing in the file is changed."""

    def __init__(self, context, obj, frame_range: Tuple[int, int], needed: Sequence[str] = (),
                 source_action=None):
        self.context = context
        self.scene = context.scene
        self.obj = obj
        self.rest = evaluated_subset(obj, needed)
        self.rig = full_rig(obj)
        check_bones(obj, only=self.rest.names)
        names = [pb.name for pb in obj.pose.bones]
        where = {n: i for i, n in enumerate(names)}
        self.idx = np.array([where[n] for n in self.rest.names], dtype=np.int64)
        self.buf = np.empty(len(names) * 16, dtype=np.float32)
        a, b = frame_range
        self.frames = np.arange(int(a), int(b) + 1)
        self.pose = np.empty((len(self.frames), len(self.idx), 4, 4))
        self.om = np.empty((len(self.frames), 4, 4))
        self.done = 0
        self.saved = (self.scene.frame_current, self.scene.frame_subframe)
        self.modes = [obj.pose.bones[n].rotation_mode for n in self.rest.names]
        # The rig is read as it was before MoNACA: its source action (or none) instead of an
        # output version, MoNACA's NLA tracks muted. Put back by restore().
        ad = obj.animation_data
        self.saved_anim = None
        if ad is not None:
            cur = ad.action
            tracks = [t for t in ad.nla_tracks if is_monaca_track(t) and not t.mute]
            if (cur is not None and cur.get(PROP_OUTPUT)) or tracks:
                self.saved_anim = (cur, getattr(ad, "action_slot", None), tracks)
                for t in tracks:
                    t.mute = True
                if cur is not None and cur.get(PROP_OUTPUT):
                    ad.action = source_action

    @property
    def fraction(self) -> float:
        return self.done / max(1, len(self.frames))

    def step(self, count: int = 1 << 30) -> bool:
        """Reads up to ``count`` more frames; True when every frame is read."""
        end = min(len(self.frames), self.done + count)
        for k in range(self.done, end):
            self.scene.frame_set(int(self.frames[k]))
            dg = self.context.evaluated_depsgraph_get()
            ev = self.obj.evaluated_get(dg)
            self.pose[k] = _pose_matrices(ev.pose.bones, self.idx, self.buf)
            self.om[k] = np.array([list(r) for r in ev.matrix_world])
        self.done = end
        return self.done >= len(self.frames)

    def finish(self) -> EvaluatedRead:
        self.restore()
        return EvaluatedRead(self.rig, self.rest, self.frames.astype(np.float64), self.pose,
                             self.om, list(self.modes))

    def restore(self) -> None:
        if self.saved_anim is not None:
            cur, slot, tracks = self.saved_anim
            ad = self.obj.animation_data
            ad.action = cur
            if slot is not None and getattr(ad, "action_slot", None) != slot:
                try:
                    ad.action_slot = slot
                except (AttributeError, TypeError, RuntimeError):
                    pass
            for t in tracks:
                t.mute = False
            self.saved_anim = None
        self.scene.frame_set(self.saved[0], subframe=self.saved[1])


def evaluated_motion(monaca, ev: EvaluatedRead, fps: float):
    """(Motion, SourcePose) from an evaluated read: the core motion of the read bones."""
    g, x = mapping.world_from_pose_matrices(ev.rest, ev.pose, ev.object_matrix)
    arrays = mapping.motion_arrays_from_world(ev.rest, g, x, fps)
    n = ev.rest.num_bones
    pose = SourcePose(ev.frames, np.zeros((0, n, 3, 3)), np.zeros((0, n, 3)),
                      ~ev.rest.connected, np.zeros(n, dtype=bool), list(ev.rotation_modes))
    pose.evaluated = ev
    return arrays.to_motion(monaca), pose


# ---------------------------------------------------------------------------------------
# Writing keys
# ---------------------------------------------------------------------------------------


def assign_new_action(id_block, name: str):
    """A new action assigned to ``id_block`` (with a slot for it on 4.4+); returns
    (action, fcurve collection). The block's previous action is left as it was."""
    action = bpy.data.actions.new(name)
    ad = id_block.animation_data or id_block.animation_data_create()
    # 4.4+: the new slot takes the name of the slot the block had, so that assigning the
    # source action (or an earlier version) again finds its slot by Blender's own rule
    prev = getattr(ad, "action_slot", None) if is_slotted() else None
    slot_name = (getattr(prev, "name_display", "") or prev.identifier[2:]) if prev is not None else ""
    ad.action = action
    if not is_slotted():
        return action, action.fcurves, None
    slot = ad.action_slot
    if slot is None:
        slot = action.slots.new(id_type=id_block.id_type, name=slot_name or id_block.name)
        ad.action_slot = slot
    return action, ensure_fcurve_collection(action, slot), slot


def ensure_fcurve_collection(action, slot):
    """The F-Curve collection of ``slot`` in ``action`` (4.4+), created if needed."""
    from bpy_extras import anim_utils  # noqa: PLC0415

    fn = getattr(anim_utils, "action_ensure_channelbag_for_slot", None)  # 5.0+
    if fn is not None:
        return fn(action, slot).fcurves
    layer = action.layers[0] if len(action.layers) else action.layers.new("Layer")
    strip = layer.strips[0] if len(layer.strips) else layer.strips.new(type="KEYFRAME")
    return strip.channelbag(slot, ensure=True).fcurves


def _new_fcurve(collection, data_path: str, index: int, group: str):
    if not is_slotted():
        return collection.new(data_path, index=index, action_group=group)
    try:
        return collection.new(data_path, index=index, group_name=group)
    except TypeError:  # a 4.4 without group_name
        return collection.new(data_path, index=index)


def write_channels(collection, channels: Sequence[mapping.ChannelKeys],
                   key_types: Optional[Sequence[str]] = None) -> int:
    """Writes every channel's keys in bulk (``keyframe_points.add`` + ``foreach_set``) with
    CONSTANT interpolation; ``key_types`` (per key, for channels keyed on every drawing) sets
    the dope-sheet key type. Returns the number of keys written."""
    constant = _enum_value(bpy.types.Keyframe, "interpolation", "CONSTANT")
    type_values = None
    if key_types is not None:
        type_values = np.array([_enum_value(bpy.types.Keyframe, "type", t) for t in key_types],
                               dtype=np.int32)
    total = 0
    for ch in channels:
        n = len(ch.frames)
        if n == 0:
            continue
        fc = _new_fcurve(collection, ch.data_path, ch.index, ch.group)
        kp = fc.keyframe_points
        kp.add(n)
        kp.foreach_set("co", mapping.interleave_co(ch.frames, ch.values))
        kp.foreach_set("interpolation", np.full(n, constant, dtype=np.int32))
        if type_values is not None and len(type_values) == n:
            kp.foreach_set("type", type_values)
        fc.update()
        total += n
    return total


# ---------------------------------------------------------------------------------------
# The output: action, markers, camera
# ---------------------------------------------------------------------------------------


@dataclass
class OutputTiming:
    """How output frames land on the scene: ``scene = frame_start + out · scale``."""

    frame_start: float
    scene_fps: float
    fps_out: float

    def scene_frames(self, out_frames: Iterable[int]) -> np.ndarray:
        return mapping.out_frame_to_scene(out_frames, self.frame_start, self.scene_fps, self.fps_out)


@dataclass
class WriteReport:
    action: Any = None
    keys: int = 0
    drawings: int = 0
    markers: int = 0
    camera: Any = None
    cuts: int = 0
    notes: List[str] = field(default_factory=list)


def output_keys(obj, rest: mapping.RestSkeleton, source: SourcePose, motion,
                out_frames: np.ndarray) -> Tuple[mapping.RestSkeleton, mapping.PoseKeys]:
    """The pose channels of the converted motion at ``out_frames``, for the bones the source
    was read from: the action's own channels (ACTION), or, for an evaluated read, the
    channels that show the same world pose through the armature's hierarchy with the
    object where it is now (visual keys)."""
    rot = np.asarray(motion.rotations)[out_frames]
    tr = np.asarray(motion.translations)
    tr = tr[out_frames] if tr.size else np.zeros((len(out_frames), 0, 3))
    ev = source.evaluated
    if ev is None:
        return rest, mapping.pose_from_motion_arrays(rest, list(motion.joint_names), rot,
                                                     list(motion.translated_joints), tr)
    g, x = mapping.core_world(ev.rest, list(motion.joint_names), rot,
                              list(motion.translated_joints), tr, list(motion.parents),
                              np.asarray(motion.skeleton.offsets))
    mw = np.array([list(r) for r in obj.matrix_world])
    return ev.rest, mapping.basis_from_world(ev.rig, ev.rest.names, g, x, mw)


NLA_PREFIX = "MoNACA "


def is_monaca_track(track) -> bool:
    return track.name.startswith(NLA_PREFIX)


def push_to_nla(id_block, action, frame_start: float):
    """Puts ``action`` on a NLA track of its own (named after it) and mutes the tracks of
    earlier MoNACA versions, so the newest plays; the block then has no active action (the
    NLA shows the version). Earlier tracks and their actions are kept."""
    ad = id_block.animation_data or id_block.animation_data_create()
    for t in ad.nla_tracks:
        if is_monaca_track(t):
            t.mute = True
    track = ad.nla_tracks.new()
    track.name = NLA_PREFIX + action.name  # (NLA tracks hold no custom properties)
    strip = track.strips.new(action.name, int(round(frame_start)), action)
    slot = getattr(ad, "action_slot", None)
    if slot is not None and hasattr(strip, "action_slot") and strip.action_slot is None:
        strip.action_slot = slot
    ad.action = None
    return track


def write_pose_action(obj, rest: mapping.RestSkeleton, source: SourcePose, result,
                      timing: OutputTiming, source_action, *, nla: bool = False) -> WriteReport:
    """A NEW action on the armature with a key per drawing for every read bone (CONSTANT),
    the obake / drawing / role flags keyed as custom properties. Non-destructive: the source
    action and every earlier MoNACA version are kept as they are (the new one is named
    ``<source>.monaca``, then ``.monaca.001`` … by Blender's naming, and kept with a fake
    user); with ``nla`` it goes on a NLA track of its own."""
    schedule = result.schedule
    motion = result.motion
    drawings = list(schedule.drawings)
    if not drawings:
        raise mapping.MappingError("the schedule has no drawings")
    out_frames = np.array([d.out_frame for d in drawings], dtype=np.int64)
    if out_frames.max() >= motion.num_frames:
        raise mapping.MappingError(
            f"the converted motion has {motion.num_frames} frames but a drawing starts at "
            f"output frame {int(out_frames.max())}")
    bones, keys = output_keys(obj, rest, source, motion, out_frames)
    write_location = keys.translated | source.translated
    frames = timing.scene_frames(out_frames)
    channels = mapping.pose_channel_keys(bones, keys, frames, source.rotation_modes,
                                         write_location, source.scaled,
                                         escape=bpy.utils.escape_identifier)
    roles = [d.role for d in drawings]
    for prop, values in ((PROP_OBAKE, [1.0 if r == "obake" else 0.0 for r in roles]),
                         (PROP_DRAWING, [float(i) for i in range(len(drawings))]),
                         (PROP_ROLE, [float(ROLE_CODES.get(r, 1)) for r in roles])):
        if prop not in obj.keys():
            obj[prop] = 0
        channels.append(mapping.ChannelKeys(f'["{prop}"]', 0, frames, np.array(values), "MoNACA"))

    action, coll, _slot = assign_new_action(obj, f"{source_action.name}.monaca")
    action[PROP_OUTPUT] = 1
    action[PROP_SOURCE] = source_action.name
    try:
        action["monaca_schedule"] = schedule.to_json()
    except Exception:  # an older package without the schedule JSON writer
        pass
    n = write_channels(coll, channels, [KEY_TYPES.get(r, "BREAKDOWN") for r in roles])
    action.use_fake_user = True  # a version the user does not show any more stays in the file
    if nla:
        push_to_nla(obj, action, timing.frame_start)
    return WriteReport(action=action, keys=n, drawings=len(drawings))


def constrained_bones(obj, names: Sequence[str]) -> List[str]:
    """The bones among ``names`` with an active constraint (it overrides their keys)."""
    out = []
    for n in names:
        pb = obj.pose.bones.get(n)
        if pb is not None and any(not c.mute and c.influence > 0 for c in pb.constraints):
            out.append(n)
    return out


def clear_markers(scene) -> None:
    """Removes the timeline markers this add-on made (recorded by name and frame), leaving
    the user's own markers alone."""
    made = set(scene.get(PROP_MARKERS, []))
    for m in list(scene.timeline_markers):
        if f"{m.name}@{m.frame}" in made:
            scene.timeline_markers.remove(m)
    scene[PROP_MARKERS] = []


def add_markers(scene, items: Sequence[Tuple[str, int]]) -> int:
    made = list(scene.get(PROP_MARKERS, []))
    for name, frame in items:
        m = scene.timeline_markers.new(name, frame=int(frame))
        made.append(f"{m.name}@{m.frame}")
    scene[PROP_MARKERS] = made
    return len(items)


def schedule_markers(schedule, timing: OutputTiming) -> List[Tuple[str, int]]:
    """Markers for the key poses ("K1", "K3·x" for an extreme …, :mod:`.markers`) and obake
    drawings ("obake") of a schedule."""
    items: List[Tuple[str, int]] = []
    kinds = list(getattr(schedule, "keyposes_kind", ()) or ())
    index = {int(f): i for i, f in enumerate(schedule.keyposes)}
    k = 0
    for d in schedule.drawings:
        if d.role == "key":
            k += 1
            i = index.get(int(d.source_frame))
            name = (markers.key_marker_name(i, kinds[i] if len(kinds) == len(index) else None)
                    if i is not None else f"K{k}")
            items.append((name, int(round(timing.scene_frames([d.out_frame])[0]))))
        elif d.role == "obake":
            items.append(("obake", int(round(timing.scene_frames([d.out_frame])[0]))))
    return items


def ensure_camera(scene, name: str = CAMERA_NAME):
    """MoNACA's own camera object (created once, then reused)."""
    obj = bpy.data.objects.get(name)
    if obj is None or obj.type != "CAMERA":
        data = bpy.data.cameras.new(name)
        obj = bpy.data.objects.new(name, data)
    if scene.collection.objects.get(obj.name) is None and not any(
            obj.name in c.objects for c in scene.collection.children_recursive):
        scene.collection.objects.link(obj)
    obj.rotation_mode = "QUATERNION"
    obj["monaca_camera"] = 1
    return obj


def _field(obj, key):
    return obj[key] if isinstance(obj, dict) else getattr(obj, key)


def write_camera(scene, cuts: Sequence[Tuple[float, Any]], height: float,
                 camera_obj=None, *, nla: bool = False) -> Tuple[Any, int]:
    """Animates a camera with one key per cut (CONSTANT): ``cuts`` is (scene frame, core
    camera) per cut, in a NEW action (``MoNACA Camera.monaca``, ``.001`` …; the earlier
    versions are kept, with ``nla`` each on a NLA track of its own). Uses MoNACA's own camera
    unless ``camera_obj`` is given. Returns (camera object, number of cuts)."""
    cam = camera_obj or ensure_camera(scene)
    res = (scene.render.resolution_x, scene.render.resolution_y)
    sensor = (cam.data.sensor_width, cam.data.sensor_height)
    poses = [mapping.camera_pose(c, res, sensor) for _, c in cuts]
    frames = np.array([f for f, _ in cuts], dtype=np.float64)
    q = mapping.quat_to_rotation_channels("QUATERNION", np.array([p.rotation for p in poses]))
    loc = np.array([p.location for p in poses])
    first = poses[0]
    cam.data.type = "ORTHO" if first.orthographic else "PERSP"
    cam.data.sensor_fit = first.sensor_fit
    cam.data.lens = first.lens
    cam.data.ortho_scale = first.ortho_scale
    dist = max(float(np.linalg.norm(
        mapping.blender_from_core_points(np.asarray(_field(c, "target"), float)) - p.location))
        for (_, c), p in zip(cuts, poses))
    cam.data.clip_start = max(1e-4, 0.01 * height)
    cam.data.clip_end = max(cam.data.clip_end, 4.0 * dist + 4.0 * height)
    action, coll, _ = assign_new_action(cam, f"{cam.name}.monaca")
    action[PROP_OUTPUT] = 1
    action.use_fake_user = True  # earlier versions of the camera are kept
    channels = [mapping.ChannelKeys("location", i, frames, loc[:, i], "Camera") for i in range(3)]
    channels += [mapping.ChannelKeys("rotation_quaternion", i, frames, q[:, i], "Camera")
                 for i in range(4)]
    write_channels(coll, channels)
    lens = np.array([p.lens for p in poses])
    scales = np.array([p.ortho_scale for p in poses])
    dad = cam.data.animation_data
    if dad is not None and dad.action is not None and dad.action.get(PROP_OUTPUT):
        dad.action = None  # the earlier version's lens keys stay in their own action
    if np.ptp(lens) > 1e-9 or np.ptp(scales) > 1e-9:
        daction, dcoll, _ = assign_new_action(cam.data, f"{cam.name} Lens.monaca")
        daction[PROP_OUTPUT] = 1
        daction.use_fake_user = True
        write_channels(dcoll, [mapping.ChannelKeys("lens", 0, frames, lens, "Lens"),
                               mapping.ChannelKeys("ortho_scale", 0, frames, scales, "Lens")])
    if nla:
        push_to_nla(cam, action, float(frames[0]))
    return cam, len(cuts)


CUTS_COLLECTION = "MoNACA Cuts"


def write_cut_cameras(scene, cuts: Sequence[Tuple[float, Any]], height: float,
                      version: str) -> List[Any]:
    """One still camera per cut, in a collection of its own per version (``MoNACA Cuts``
    > ``<version>``; earlier versions' collections are kept, hidden), and a timeline marker
    ``C1``, ``C2`` … at each cut's first frame bound to its camera, so Blender's marker
    camera switching shows the cuts. Returns the cameras."""
    parent = bpy.data.collections.get(CUTS_COLLECTION)
    if parent is None:
        parent = bpy.data.collections.new(CUTS_COLLECTION)
    if scene.collection.children.get(parent.name) is None:
        scene.collection.children.link(parent)
    for c in parent.children:
        c.hide_viewport = True
        c.hide_render = True
    coll = bpy.data.collections.new(f"{version} cuts")
    parent.children.link(coll)
    res = (scene.render.resolution_x, scene.render.resolution_y)
    cams = []
    for i, (frame, core_cam) in enumerate(cuts):
        data = bpy.data.cameras.new(f"MoNACA Cut {i + 1}")
        cam = bpy.data.objects.new(f"MoNACA Cut {i + 1}", data)
        coll.objects.link(cam)
        pose = mapping.camera_pose(core_cam, res, (data.sensor_width, data.sensor_height))
        cam.rotation_mode = "QUATERNION"
        cam.location = pose.location
        cam.rotation_quaternion = pose.rotation
        data.type = "ORTHO" if pose.orthographic else "PERSP"
        data.sensor_fit = pose.sensor_fit
        data.lens = pose.lens
        data.ortho_scale = pose.ortho_scale
        dist = float(np.linalg.norm(mapping.blender_from_core_points(
            np.asarray(_field(core_cam, "target"), float)) - np.asarray(pose.location)))
        data.clip_start = max(1e-4, 0.01 * height)
        data.clip_end = max(data.clip_end, 4.0 * dist + 4.0 * height)
        cam["monaca_cut"] = i
        cam["monaca_version"] = version
        cams.append(cam)
    made = list(scene.get(PROP_MARKERS, []))
    for i, ((frame, _), cam) in enumerate(zip(cuts, cams)):
        m = scene.timeline_markers.new(f"C{i + 1}", frame=int(round(frame)))
        m.camera = cam
        made.append(f"{m.name}@{m.frame}")
    scene[PROP_MARKERS] = made
    return cams


def write_speed_graph(scene, frames: np.ndarray, speed: np.ndarray, filtered: np.ndarray,
                      extremes: Sequence[int] = ()):
    """The speed distribution as two F-Curves (``["speed"]``, ``["speed_filtered"]``) on a
    helper empty, so the Graph Editor shows it on the timeline (paper §6 (C)). The points at
    ``extremes`` (indices into ``frames``: the extreme key poses, issue 20) get Blender's
    ``EXTREME`` keyframe type on both curves, which the Graph Editor draws as extremes."""
    obj = bpy.data.objects.get(SPEED_NAME)
    if obj is None:
        obj = bpy.data.objects.new(SPEED_NAME, None)
        obj.empty_display_size = 0.01
        scene.collection.objects.link(obj)
    obj.hide_render = True
    for p in ("speed", "speed_filtered"):
        obj[p] = 0.0
    ad = obj.animation_data
    if ad is not None and ad.action is not None:
        bpy.data.actions.remove(ad.action)
    action, coll, _ = assign_new_action(obj, f"{SPEED_NAME}.monaca")
    action[PROP_OUTPUT] = 1
    lin = [mapping.ChannelKeys('["speed"]', 0, frames, np.asarray(speed), "Speed"),
           mapping.ChannelKeys('["speed_filtered"]', 0, frames, np.asarray(filtered), "Speed")]
    linear = _enum_value(bpy.types.Keyframe, "interpolation", "LINEAR")
    for ch in lin:
        fc = _new_fcurve(coll, ch.data_path, ch.index, ch.group)
        fc.keyframe_points.add(len(ch.frames))
        fc.keyframe_points.foreach_set("co", mapping.interleave_co(ch.frames, ch.values))
        fc.keyframe_points.foreach_set("interpolation", np.full(len(ch.frames), linear, np.int32))
        for i in extremes:
            if 0 <= int(i) < len(ch.frames):
                fc.keyframe_points[int(i)].type = "EXTREME"
        fc.update()
    return obj


def write_pose_triangle(scene, arm_obj, joint_names: Sequence[str],
                        triangles: Sequence[Tuple[int, int, int]], frame_start: float,
                        frames_per_working_frame: float):
    """The pose triangle (paper §6 (D)) as a one-face mesh that follows the armature: the
    per-frame joint triples are stored on the object; a frame-change handler moves the
    vertices to those bones' heads (see :mod:`.handlers`)."""
    obj = bpy.data.objects.get(TRIANGLE_NAME)
    if obj is None or obj.type != "MESH":
        mesh = bpy.data.meshes.new(TRIANGLE_NAME)
        mesh.from_pydata([(0, 0, 0), (1, 0, 0), (0, 1, 0)], [], [(0, 1, 2)])
        obj = bpy.data.objects.new(TRIANGLE_NAME, mesh)
        scene.collection.objects.link(obj)
    obj.display_type = "WIRE"
    obj.show_in_front = True
    obj.hide_render = True
    obj["monaca_armature"] = arm_obj.name
    obj["monaca_bones"] = list(joint_names)
    obj["monaca_triangles"] = [int(v) for t in triangles for v in t]
    if "monaca_source_triangles" in obj.keys():
        del obj["monaca_source_triangles"]
    obj["monaca_frame_start"] = float(frame_start)
    obj["monaca_frame_step"] = float(frames_per_working_frame)
    return obj


def retime_pose_triangle(schedule, timing: "OutputTiming") -> None:
    """After Apply the timeline is the output's: the pose triangle then shows, on every
    output frame, the triangle of the drawing shown there (its source frame's)."""
    obj = bpy.data.objects.get(TRIANGLE_NAME)
    if obj is None or "monaca_triangles" not in obj.keys():
        return
    tris = list(obj.get("monaca_source_triangles", obj["monaca_triangles"]))
    obj["monaca_source_triangles"] = tris
    n = len(tris) // 3
    per_out = []
    for d in schedule.drawings:
        s = min(max(int(d.source_frame), 0), n - 1)
        per_out += tris[3 * s:3 * s + 3] * int(d.hold)
    obj["monaca_triangles"] = per_out
    obj["monaca_frame_start"] = float(timing.frame_start)
    obj["monaca_frame_step"] = float(timing.scene_fps / timing.fps_out)


__all__ = ["is_slotted", "read_rest", "read_action", "armature_motion", "action_fcurves_for_read",
           "assign_new_action", "write_channels", "write_pose_action", "OutputTiming",
           "schedule_markers", "add_markers", "clear_markers", "write_camera", "ensure_camera",
           "write_speed_graph", "write_pose_triangle", "SourcePose", "WriteReport",
           "EvaluatedReader", "EvaluatedRead", "evaluated_motion", "write_cut_cameras",
           "push_to_nla", "constrained_bones", "output_keys"]
