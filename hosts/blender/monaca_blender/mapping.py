"""Blender armature/action <-> MoNACA's neutral skeleton and motion; result -> keys and
camera. Plain numpy: this module never imports bpy (glTF-Blender-IO keeps its format logic
in ``io/`` the same way), so every formula here is unit-tested without Blender
(tests/python/test_blender_mapping.py) and checked against Blender's own evaluation in
tests/blender/test_addon.py.

Conventions
===========

Axes.  MoNACA's core is Y up; Blender is Z up (-Y forward).  ``A = AXIS_CORE_FROM_BLENDER``
maps Blender world coordinates to core coordinates: core ``(x, y, z) = (X, Z, -Y)``.  It is
the inverse of what Blender's BVH importer applies with its defaults (Blender
``(X, Y, Z) = BVH (x, -z, y)``, see tests/blender/bpy_bvh_oracle.py), so a BVH file imported
into Blender and read back here is in the file's own axes again.

Blender's pose (full inheritance, the only mode supported; :func:`check_bones` says which
bone breaks it).  With ``L_j = bone.matrix_local`` (armature space: rest rotation ``R_j``,
rest head ``h_j``) and ``Basis_j = pose_bone.matrix_basis`` (rotation ``B_j``,
translation ``b_j``)::

    P_j = P_p · L_p^-1 · L_j · Basis_j        (P_root = L_root · Basis_root)

and the world matrix is ``M · P_j`` with ``M`` the armature object's ``matrix_world``, a
similarity ``[s·Q | t]`` (rotation Q, uniform scale s).

The core (BVH-style): rest orientation identity, offsets in the parent's frame, local
rotation relative to the parent's world rotation: ``G_j = G_p · q_j``,
``x_j = x_p + G_p · o_j``.  Writing ``K = A·Q``, the two agree exactly when

    q_j = K · R_j · B_j · R_j^T · K^T                              (rotation)
    o_j = s · K · (h_j - h_p + R_j · b_j)                          (non-root offset/translation)
    o_r = s · K · (h_r + R_r · b_r) + A · t                        (root position)

i.e. a pose bone's rotation is conjugated into armature axes by its rest rotation, then into
core axes; its location is a displacement along the bone's rest axes added to the rest
offset.  ``G_j = K · P_j,rot · R_j^T · K^T`` (the rotation taking the rest pose to the
pose), and ``x_j = A · (world head of bone j)``.  Going back is the same equations solved for
``B_j`` and ``b_j`` (:func:`pose_from_motion_arrays`).

Position channels.  A bone is a *translated joint* of the core motion when it has location
channels and is not connected (Blender ignores location on connected bones); its
translations replace its offset (``convention="replace"``, as Blender reads BVH).  Pose
scale is not part of the core's motion and is written back as 1.

Quaternions.  The core passes (x, y, z, w) (scalar last, as scipy); Blender's
``rotation_quaternion`` and mathutils are (w, x, y, z).  Every function here says which.
Eulers follow Blender: order ``"XYZ"`` means X is applied first, ``R = Rz · Ry · Rx``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Dict, Iterable, List, Optional, Sequence, Tuple

import numpy as np

#: core (x, y, z) = A @ Blender (X, Y, Z): core = (X, Z, -Y); Blender = A.T @ core.
AXIS_CORE_FROM_BLENDER = np.array(
    [[1.0, 0.0, 0.0],
     [0.0, 0.0, 1.0],
     [0.0, -1.0, 0.0]]
)

EULER_ORDERS = ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX")
ROTATION_MODES = EULER_ORDERS + ("QUATERNION", "AXIS_ANGLE")


class MappingError(ValueError):
    """An armature or motion the mapping cannot represent (the message names the bone)."""


# ---------------------------------------------------------------------------------------
# Rotations (vectorized over any leading shape)
# ---------------------------------------------------------------------------------------


def quat_wxyz_to_matrix(q: np.ndarray) -> np.ndarray:
    """(…, 4) quaternions (w, x, y, z), normalized here as Blender does -> (…, 3, 3)."""
    q = np.asarray(q, dtype=np.float64)
    n = np.linalg.norm(q, axis=-1, keepdims=True)
    q = np.where(n > 0, q / np.where(n > 0, n, 1.0), np.array([1.0, 0.0, 0.0, 0.0]))
    w, x, y, z = np.moveaxis(q, -1, 0)
    m = np.empty(q.shape[:-1] + (3, 3))
    m[..., 0, 0] = 1 - 2 * (y * y + z * z)
    m[..., 0, 1] = 2 * (x * y - w * z)
    m[..., 0, 2] = 2 * (x * z + w * y)
    m[..., 1, 0] = 2 * (x * y + w * z)
    m[..., 1, 1] = 1 - 2 * (x * x + z * z)
    m[..., 1, 2] = 2 * (y * z - w * x)
    m[..., 2, 0] = 2 * (x * z - w * y)
    m[..., 2, 1] = 2 * (y * z + w * x)
    m[..., 2, 2] = 1 - 2 * (x * x + y * y)
    return m


def matrix_to_quat_wxyz(m: np.ndarray, *, polar: bool = False) -> np.ndarray:
    """(…, 3, 3) rotation matrices -> unit quaternions (w, x, y, z) with w >= 0.

    Shepperd's method (the largest of the four diagonal combinations), stable for every
    rotation. ``polar=True`` first takes the nearest rotation (SVD), for matrices that may
    carry scale or drift; the rotations this module builds are orthonormal to rounding
    already, so it is off by default (it would cost most of the read time)."""
    m = np.asarray(m, dtype=np.float64)
    if polar:
        m = orthonormalize(m)
    shape = m.shape[:-2]
    m = m.reshape(-1, 3, 3)
    t = np.stack([
        m[:, 0, 0] + m[:, 1, 1] + m[:, 2, 2],
        m[:, 0, 0] - m[:, 1, 1] - m[:, 2, 2],
        -m[:, 0, 0] + m[:, 1, 1] - m[:, 2, 2],
        -m[:, 0, 0] - m[:, 1, 1] + m[:, 2, 2],
    ], axis=1)
    k = np.argmax(t, axis=1)
    q = np.empty((m.shape[0], 4))
    for case in range(4):
        i = np.nonzero(k == case)[0]
        if i.size == 0:
            continue
        a = m[i]
        r = np.sqrt(np.maximum(1.0 + t[i, case], 1e-300))
        s = 0.5 / r
        if case == 0:
            q[i] = np.stack([0.5 * r, (a[:, 2, 1] - a[:, 1, 2]) * s,
                             (a[:, 0, 2] - a[:, 2, 0]) * s, (a[:, 1, 0] - a[:, 0, 1]) * s], 1)
        elif case == 1:
            q[i] = np.stack([(a[:, 2, 1] - a[:, 1, 2]) * s, 0.5 * r,
                             (a[:, 0, 1] + a[:, 1, 0]) * s, (a[:, 0, 2] + a[:, 2, 0]) * s], 1)
        elif case == 2:
            q[i] = np.stack([(a[:, 0, 2] - a[:, 2, 0]) * s, (a[:, 0, 1] + a[:, 1, 0]) * s,
                             0.5 * r, (a[:, 1, 2] + a[:, 2, 1]) * s], 1)
        else:
            q[i] = np.stack([(a[:, 1, 0] - a[:, 0, 1]) * s, (a[:, 0, 2] + a[:, 2, 0]) * s,
                             (a[:, 1, 2] + a[:, 2, 1]) * s, 0.5 * r], 1)
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    q[q[:, 0] < 0] *= -1.0
    return q.reshape(shape + (4,))


def orthonormalize(m: np.ndarray) -> np.ndarray:
    """The nearest rotation to each (…, 3, 3) matrix (polar decomposition)."""
    u, _, vt = np.linalg.svd(m)
    r = u @ vt
    flip = np.linalg.det(r) < 0  # a mirror (negative scale): keep a proper rotation
    if np.any(flip):
        u = u.copy()
        u[flip, :, -1] *= -1
        r = u @ vt
    return r


def wxyz_to_xyzw(q: np.ndarray) -> np.ndarray:
    q = np.asarray(q)
    return np.concatenate([q[..., 1:], q[..., :1]], axis=-1)


def xyzw_to_wxyz(q: np.ndarray) -> np.ndarray:
    q = np.asarray(q)
    return np.concatenate([q[..., 3:], q[..., :3]], axis=-1)


def _axis_matrix(axis: int, angle: np.ndarray) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    m = np.zeros(np.shape(angle) + (3, 3))
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    m[..., axis, axis] = 1.0
    m[..., i, i] = c
    m[..., j, j] = c
    m[..., i, j] = -s
    m[..., j, i] = s
    return m


def euler_to_matrix(angles: np.ndarray, order: str) -> np.ndarray:
    """Blender Euler (…, 3) in radians, values per axis X, Y, Z (as ``rotation_euler``),
    applied in ``order`` (first letter first) -> (…, 3, 3)."""
    angles = np.asarray(angles, dtype=np.float64)
    m = None
    for letter in order:
        a = "XYZ".index(letter)
        r = _axis_matrix(a, angles[..., a])
        m = r if m is None else r @ m
    return m


def matrix_to_euler(m: np.ndarray, order: str, compat: Optional[np.ndarray] = None) -> np.ndarray:
    """(…, 3, 3) -> Blender Euler (…, 3) (values per axis X, Y, Z) for ``order``.

    Of the two Euler triples of a rotation (and their 2π shifts) the one closest to
    ``compat`` (same shape as the result) is returned, like mathutils'
    ``to_euler(order, compat)``; without it, the one with the smaller middle angle."""
    if order not in EULER_ORDERS:
        raise MappingError(f"rotation order {order!r}: expected one of {', '.join(EULER_ORDERS)}")
    m = np.asarray(m, dtype=np.float64)
    i, j, k = ("XYZ".index(c) for c in order)
    sign = 1.0 if (j - i) % 3 == 1 else -1.0  # even permutation of XYZ
    cy = np.hypot(m[..., i, i], m[..., j, i])
    b = np.arctan2(-sign * m[..., k, i], cy)
    regular = cy > 1e-9
    a = np.where(regular, np.arctan2(sign * m[..., k, j], m[..., k, k]),
                 np.arctan2(-sign * m[..., j, k], m[..., j, j]))
    c = np.where(regular, np.arctan2(sign * m[..., j, i], m[..., i, i]), 0.0)
    first = np.zeros(m.shape[:-2] + (3,))
    first[..., i], first[..., j], first[..., k] = a, b, c
    if compat is None:
        return first
    second = _other_euler(first, order)
    return _closest_euler(first, second, np.asarray(compat, dtype=np.float64))


def _other_euler(e: np.ndarray, order: str) -> np.ndarray:
    """The second Euler triple of the same rotation: (a + π, π - b, c + π) in order."""
    i, j, k = ("XYZ".index(c) for c in order)
    out = np.empty_like(e)
    out[..., i] = e[..., i] + np.pi
    out[..., j] = np.pi - e[..., j]
    out[..., k] = e[..., k] + np.pi
    return out


def _closest_euler(first: np.ndarray, second: np.ndarray, compat: np.ndarray) -> np.ndarray:
    best = []
    for cand in (first, second):
        best.append(cand + 2 * np.pi * np.round((compat - cand) / (2 * np.pi)))
    d0 = np.abs(best[0] - compat).sum(axis=-1, keepdims=True)
    d1 = np.abs(best[1] - compat).sum(axis=-1, keepdims=True)
    return np.where(d1 < d0, best[1], best[0])


def axis_angle_to_matrix(v: np.ndarray) -> np.ndarray:
    """Blender ``rotation_axis_angle`` (…, 4) = (angle, x, y, z) -> (…, 3, 3)."""
    v = np.asarray(v, dtype=np.float64)
    angle, axis = v[..., 0], v[..., 1:]
    n = np.linalg.norm(axis, axis=-1)
    ok = n > 1e-12
    axis = np.where(ok[..., None], axis / np.where(ok, n, 1.0)[..., None], [0.0, 1.0, 0.0])
    half = 0.5 * np.where(ok, angle, 0.0)
    q = np.concatenate([np.cos(half)[..., None], axis * np.sin(half)[..., None]], axis=-1)
    return quat_wxyz_to_matrix(q)


def quat_wxyz_to_axis_angle(q: np.ndarray) -> np.ndarray:
    """(…, 4) (w, x, y, z) -> (angle, x, y, z) with a unit axis ((0, 1, 0) for no rotation,
    Blender's default axis)."""
    q = np.asarray(q, dtype=np.float64)
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    s = np.linalg.norm(q[..., 1:], axis=-1)
    angle = 2.0 * np.arctan2(s, q[..., 0])
    ok = s > 1e-12
    axis = np.where(ok[..., None], q[..., 1:] / np.where(ok, s, 1.0)[..., None], [0.0, 1.0, 0.0])
    return np.concatenate([angle[..., None], axis], axis=-1)


def rotation_channels_to_matrix(mode: str, values: np.ndarray) -> np.ndarray:
    """A pose bone's rotation channels in its ``rotation_mode`` -> (…, 3, 3).

    ``values``: (…, 4) (w, x, y, z) for QUATERNION, (…, 4) (angle, x, y, z) for
    AXIS_ANGLE, (…, 3) X, Y, Z angles for an Euler order."""
    if mode == "QUATERNION":
        return quat_wxyz_to_matrix(values)
    if mode == "AXIS_ANGLE":
        return axis_angle_to_matrix(values)
    if mode in EULER_ORDERS:
        return euler_to_matrix(values, mode)
    raise MappingError(f"rotation mode {mode!r}: expected one of {', '.join(ROTATION_MODES)}")


def rotation_channel_count(mode: str) -> int:
    return 3 if mode in EULER_ORDERS else 4


def quat_to_rotation_channels(mode: str, q_wxyz: np.ndarray) -> np.ndarray:
    """(F, …, 4) unit quaternions (w, x, y, z), keys in time order along the first axis ->
    (F, …, 3|4) channel values for ``mode``, continuous from key to key (quaternion hemisphere, Euler 2π and
    flip compatibility) so the graph editor shows no jumps that are not in the pose."""
    q = np.array(q_wxyz, dtype=np.float64, copy=True)
    if mode == "QUATERNION":
        for f in range(1, len(q)):
            flip = np.sum(q[f] * q[f - 1], axis=-1) < 0
            q[f] = np.where(flip[..., None], -q[f], q[f])
        return q
    if mode == "AXIS_ANGLE":
        return quat_wxyz_to_axis_angle(q)
    if mode in EULER_ORDERS:
        first = matrix_to_euler(quat_wxyz_to_matrix(q), mode)  # all keys at once
        second = _other_euler(first, mode)
        out = np.empty_like(first)
        out[0] = first[0]
        for f in range(1, len(q)):  # continuity is sequential; the work per key is tiny
            out[f] = _closest_euler(first[f], second[f], out[f - 1])
        return out
    raise MappingError(f"rotation mode {mode!r}: expected one of {', '.join(ROTATION_MODES)}")


# ---------------------------------------------------------------------------------------
# The armature
# ---------------------------------------------------------------------------------------


@dataclass
class RestSkeleton:
    """An armature's rest data as plain arrays, bones in an order with parents first.

    Attributes:
        names: bone names.
        parents: parent index per bone, -1 for a root; ``parents[j] < j``.
        matrix_local: (J, 4, 4) ``bone.matrix_local`` (armature space, rest).
        connected: (J,) ``bone.use_connect`` (Blender ignores such a bone's location).
        object_matrix: (4, 4) the armature object's ``matrix_world``.
    """

    names: List[str]
    parents: List[int]
    matrix_local: np.ndarray
    connected: np.ndarray
    object_matrix: np.ndarray = field(default_factory=lambda: np.eye(4))

    def __post_init__(self) -> None:
        self.matrix_local = np.asarray(self.matrix_local, dtype=np.float64).reshape(-1, 4, 4)
        self.connected = np.asarray(self.connected, dtype=bool).reshape(-1)
        self.object_matrix = np.asarray(self.object_matrix, dtype=np.float64).reshape(4, 4)
        j = len(self.names)
        if len(self.parents) != j or self.matrix_local.shape[0] != j or self.connected.size != j:
            raise MappingError(
                f"armature arrays disagree: {j} names, {len(self.parents)} parents, "
                f"{self.matrix_local.shape[0]} rest matrices, {self.connected.size} flags")
        for i, p in enumerate(self.parents):
            if not (-1 <= p < i):
                raise MappingError(f"bone {self.names[i]!r}: parent index {p} does not come "
                                   f"before it (use depth_first_order)")

    @property
    def num_bones(self) -> int:
        return len(self.names)

    @property
    def rest_rotation(self) -> np.ndarray:
        return self.matrix_local[:, :3, :3]

    @property
    def rest_head(self) -> np.ndarray:
        return self.matrix_local[:, :3, 3]

    def index(self) -> Dict[str, int]:
        return {n: i for i, n in enumerate(self.names)}


def depth_first_order(names: Sequence[str], parent_names: Sequence[Optional[str]]) -> List[int]:
    """An order of the bones in which every parent comes before its children: depth first,
    siblings (and roots) in their given order. ``parent_names[j]`` is None for a root."""
    index = {n: i for i, n in enumerate(names)}
    children: Dict[Optional[int], List[int]] = {}
    for i, p in enumerate(parent_names):
        if p is not None and p not in index:
            raise MappingError(f"bone {names[i]!r}: parent {p!r} is not a bone")
        children.setdefault(None if p is None else index[p], []).append(i)
    order: List[int] = []
    stack = list(reversed(children.get(None, [])))
    while stack:
        i = stack.pop()
        order.append(i)
        stack.extend(reversed(children.get(i, [])))
    if len(order) != len(names):
        raise MappingError("the bone hierarchy has a cycle")
    return order


def object_similarity(matrix: np.ndarray, tol: float = 1e-5) -> Tuple[np.ndarray, float, np.ndarray]:
    """Splits an object's ``matrix_world`` into rotation Q, uniform scale s and translation t.

    Raises:
        MappingError: a non-uniform scale, shear or mirror (the core has no such transform).
    """
    m = np.asarray(matrix, dtype=np.float64)
    lin = m[:3, :3]
    scales = np.linalg.norm(lin, axis=0)
    s = float(np.mean(scales))
    if s <= 0 or np.ptp(scales) > tol * s:
        raise MappingError(f"the armature object's scale {tuple(np.round(scales, 6))} is not "
                           f"uniform; apply the scale (Ctrl+A > Scale) first")
    q = lin / s
    if np.abs(q.T @ q - np.eye(3)).max() > tol or np.linalg.det(q) < 0:
        raise MappingError("the armature object's transform is sheared or mirrored; "
                           "apply its rotation and scale first")
    return q, s, m[:3, 3].copy()


# ---------------------------------------------------------------------------------------
# Pose -> core motion, core motion -> pose
# ---------------------------------------------------------------------------------------


@dataclass
class MotionArrays:
    """The arguments of ``monaca.Motion.from_arrays`` (core axes, ``convention="replace"``).

    rotations are (F, J, 4) scalar-last (x, y, z, w); translations (F, T, 3) for the joints
    in ``translated_joints``."""

    joint_names: List[str]
    parents: List[int]
    offsets: np.ndarray
    fps: float
    rotations: np.ndarray
    translated_joints: List[int]
    translations: np.ndarray

    def to_motion(self, monaca_module):
        return monaca_module.Motion.from_arrays(
            self.joint_names, self.parents, self.offsets, float(self.fps), self.rotations,
            self.translated_joints, self.translations, [], "replace")


def _frame_of(rest: RestSkeleton):
    q, s, t = object_similarity(rest.object_matrix)
    k = AXIS_CORE_FROM_BLENDER @ q
    return k, s, AXIS_CORE_FROM_BLENDER @ t


def rest_offsets(rest: RestSkeleton) -> np.ndarray:
    """(J, 3) the core offsets: rest displacement from the parent's head, in core axes and
    world units (the root's is its world position)."""
    k, s, t = _frame_of(rest)
    h = rest.rest_head
    out = np.empty((rest.num_bones, 3))
    for j, p in enumerate(rest.parents):
        if p < 0:
            out[j] = s * (k @ h[j]) + t
        else:
            out[j] = s * (k @ (h[j] - h[p]))
    return out


def motion_arrays_from_pose(
    rest: RestSkeleton,
    basis_rotation: np.ndarray,
    basis_location: np.ndarray,
    translated: Sequence[bool],
    fps: float,
) -> MotionArrays:
    """Blender pose channels -> the core motion.

    Args:
        rest: the armature.
        basis_rotation: (F, J, 3, 3) the rotation part of each ``matrix_basis`` (see
            :func:`rotation_channels_to_matrix`), or (F, J, 4) quaternions (w, x, y, z).
        basis_location: (F, J, 3) each pose bone's ``location``.
        translated: (J,) which bones are translated joints (have location channels);
            connected bones are never translated (Blender ignores their location).
        fps: the action's frame rate.
    """
    br = np.asarray(basis_rotation, dtype=np.float64)
    if br.shape[-1] == 4 and br.ndim == 3:
        br = quat_wxyz_to_matrix(br)
    bl = np.asarray(basis_location, dtype=np.float64)
    n = rest.num_bones
    if br.ndim != 4 or br.shape[1:] != (n, 3, 3) or bl.shape != (br.shape[0], n, 3):
        raise MappingError(f"pose arrays: expected rotations (F, {n}, 3, 3) and locations "
                           f"(F, {n}, 3), got {br.shape} and {bl.shape}")
    k, s, t = _frame_of(rest)
    r = rest.rest_rotation
    h = rest.rest_head
    # q_j = K R_j B_j R_j^T K^T
    kr = k @ r                                                # (J, 3, 3) K R_j
    q = kr @ br @ np.swapaxes(kr, -1, -2)                     # K R B R^T K^T (broadcast over F)
    rotations = wxyz_to_xyzw(matrix_to_quat_wxyz(q))
    tr = [j for j in range(n) if bool(translated[j]) and not rest.connected[j]]
    offsets = rest_offsets(rest)
    translations = np.zeros((br.shape[0], len(tr), 3))
    for c, j in enumerate(tr):
        p = rest.parents[j]
        disp = np.einsum("ab,fb->fa", r[j], bl[:, j])            # R_j b_j, armature axes
        if p < 0:
            translations[:, c] = s * np.einsum("ab,fb->fa", k, h[j] + disp) + t
        else:
            translations[:, c] = s * np.einsum("ab,fb->fa", k, (h[j] - h[p]) + disp)
    return MotionArrays(
        joint_names=list(rest.names), parents=list(rest.parents), offsets=offsets,
        fps=float(fps), rotations=rotations, translated_joints=tr, translations=translations)


@dataclass
class PoseKeys:
    """Pose bone channel values per key: ``rotation`` (F, J, 4) ``matrix_basis`` rotation as
    quaternions (w, x, y, z), ``location`` (F, J, 3) pose bone locations, and ``translated``
    (J,) which bones carry a translation of their own in the motion."""

    rotation: np.ndarray
    location: np.ndarray
    translated: np.ndarray


def pose_from_motion_arrays(
    rest: RestSkeleton,
    joint_names: Sequence[str],
    rotations_xyzw: np.ndarray,
    translated_joints: Sequence[int],
    translations: np.ndarray,
) -> PoseKeys:
    """The core motion -> Blender pose channels (the inverse of
    :func:`motion_arrays_from_pose`), joints matched to bones by name.

    ``rotations_xyzw`` (F, Jm, 4) and ``translations`` (F, T, 3) as ``Motion.rotations`` and
    ``Motion.translations``. Bones that are not translated joints get location 0 (their rest
    offset). Raises MappingError when a bone is missing from the motion or a translated joint
    is a connected bone whose translation differs from its rest offset.
    """
    names = list(joint_names)
    where = {n: i for i, n in enumerate(names)}
    missing = [b for b in rest.names if b not in where]
    if missing:
        raise MappingError(f"the motion has no joint for bone(s) {', '.join(missing[:8])}"
                           f"{' …' if len(missing) > 8 else ''}")
    qm = np.asarray(rotations_xyzw, dtype=np.float64)
    tm = np.asarray(translations, dtype=np.float64)
    f = qm.shape[0]
    col = [where[b] for b in rest.names]
    g = quat_wxyz_to_matrix(xyzw_to_wxyz(qm[:, col]))          # (F, J, 3, 3) core local
    k, s, t = _frame_of(rest)
    r = rest.rest_rotation
    h = rest.rest_head
    kr = k @ r
    b = np.swapaxes(kr, -1, -2) @ g @ kr                       # B_j = (K R_j)^T q_j (K R_j)
    loc = np.zeros((f, rest.num_bones, 3))
    translated = np.zeros(rest.num_bones, dtype=bool)
    tcol = {int(jm): c for c, jm in enumerate(translated_joints)}
    offsets = rest_offsets(rest)
    for j, name in enumerate(rest.names):
        c = tcol.get(where[name])
        if c is None:
            continue
        o = tm[:, c]
        p = rest.parents[j]
        if p < 0:
            arm = np.einsum("ba,fb->fa", k, (o - t) / s) - h[j]   # K^T (o - A t)/s - h_r
        else:
            arm = np.einsum("ba,fb->fa", k, o / s) - (h[j] - h[p])
        disp = np.einsum("ba,fb->fa", r[j], arm)                  # R_j^T (...)
        if rest.connected[j]:
            err = np.abs(o - offsets[j]).max()
            if err > 1e-6 * max(1.0, float(np.abs(offsets).max())):
                raise MappingError(f"bone {name!r} is connected (Blender ignores its location) "
                                   f"but the motion moves it by {err:.3g} from its rest offset")
            continue
        loc[:, j] = disp
        translated[j] = True
    return PoseKeys(rotation=matrix_to_quat_wxyz(b), location=loc, translated=translated)


# ---------------------------------------------------------------------------------------
# Evaluated poses (scene.monaca.pose_source = "EVALUATED")
# ---------------------------------------------------------------------------------------
#
# Blender's evaluated pose of a bone is its armature-space matrix ``P_j`` (``pose_bone.matrix``,
# after constraints, IK, drivers and the NLA) and the object's ``matrix_world`` ``M`` of that
# frame (object motion included). In core axes the world rotation (rest -> pose) and the
# head are
#
#     G_j = K · P_j,rot · R_j^T · K^T,      x_j = A · (M · head_j),      K = A · Q
#
# with Q the rotation of M (uniform scale s). The core motion is then the local rotation
# ``q_j = G_p^T G_j`` and the local offset ``o_j = G_p^T (x_j - x_p)`` per frame; a joint whose
# offset stays at its rest offset keeps it, any other (the root, stretchy or copy-location
# bones) is a translated joint. The read bones may be a subset of the armature (the deform
# bones, or only the chains the roles need): ``parents`` then name the nearest read ancestor.


def world_from_pose_matrices(rest: RestSkeleton, pose: np.ndarray,
                             object_matrices: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """(F, J, 4, 4) armature-space pose matrices and (F, 4, 4) object matrices -> the core
    world rotations G (F, J, 3, 3) and positions x (F, J, 3)."""
    pose = np.asarray(pose, dtype=np.float64)
    om = np.asarray(object_matrices, dtype=np.float64)
    f, j = pose.shape[:2]
    if pose.shape[2:] != (4, 4) or om.shape != (f, 4, 4) or j != rest.num_bones:
        raise MappingError(f"evaluated pose arrays: expected ({f}, {rest.num_bones}, 4, 4) and "
                           f"({f}, 4, 4), got {pose.shape} and {om.shape}")
    a = AXIS_CORE_FROM_BLENDER
    g = np.empty((f, j, 3, 3))
    x = np.empty((f, j, 3))
    r_t = np.swapaxes(rest.rest_rotation, -1, -2)
    for k in range(f):
        q, _s, _t = object_similarity(om[k])
        prot = orthonormalize(pose[k, :, :3, :3])  # drop any pose scale (not in the core)
        kq = a @ q
        g[k] = kq @ prot @ r_t @ kq.T
        heads = pose[k, :, :3, 3] @ om[k, :3, :3].T + om[k, :3, 3]
        x[k] = heads @ a.T
    return g, x


def motion_arrays_from_world(rest: RestSkeleton, world_rotations: np.ndarray,
                             positions: np.ndarray, fps: float,
                             tol: Optional[float] = None) -> MotionArrays:
    """Core world rotations (F, J, 3, 3) and positions (F, J, 3) of the bones of ``rest`` ->
    the core motion (local rotations, rest offsets, translated joints where an offset moves
    by more than ``tol``; default 1e-5 of the largest rest offset)."""
    g = np.asarray(world_rotations, dtype=np.float64)
    x = np.asarray(positions, dtype=np.float64)
    f, j = g.shape[:2]
    offsets = rest_offsets(rest)
    local = np.empty_like(g)
    loc = np.empty((f, j, 3))
    for b, p in enumerate(rest.parents):
        if p < 0:
            local[:, b] = g[:, b]
            loc[:, b] = x[:, b]
        else:
            gp_t = np.swapaxes(g[:, p], -1, -2)
            local[:, b] = gp_t @ g[:, b]
            loc[:, b] = np.einsum("fab,fb->fa", gp_t, x[:, b] - x[:, p])
    scale = max(1e-12, float(np.abs(offsets[1:]).max()) if j > 1 else 1.0)
    tol = 1e-5 * scale if tol is None else float(tol)
    tr = [b for b, p in enumerate(rest.parents)
          if p < 0 or float(np.abs(loc[:, b] - offsets[b]).max()) > tol]
    rotations = wxyz_to_xyzw(matrix_to_quat_wxyz(local))
    return MotionArrays(joint_names=list(rest.names), parents=list(rest.parents),
                        offsets=offsets, fps=float(fps), rotations=rotations,
                        translated_joints=tr, translations=loc[:, tr].copy())


def core_world(rest: RestSkeleton, joint_names: Sequence[str], rotations_xyzw: np.ndarray,
               translated_joints: Sequence[int], translations: np.ndarray,
               parents: Sequence[int], offsets: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """The core's forward kinematics (G_j = G_p q_j, x_j = x_p + G_p o_j) for the joints
    named like the bones of ``rest``: world rotations (F, J, 3, 3) and positions (F, J, 3),
    bones in ``rest`` order."""
    names = list(joint_names)
    q = quat_wxyz_to_matrix(xyzw_to_wxyz(np.asarray(rotations_xyzw, dtype=np.float64)))
    f, jm = q.shape[:2]
    local = np.tile(np.asarray(offsets, dtype=np.float64), (f, 1, 1))
    tm = np.asarray(translations, dtype=np.float64)
    for c, jj in enumerate(translated_joints):
        local[:, jj] = tm[:, c]
    g = np.empty_like(q)
    x = np.empty((f, jm, 3))
    for b, p in enumerate(parents):
        if p < 0:
            g[:, b] = q[:, b]
            x[:, b] = local[:, b]
        else:
            g[:, b] = g[:, p] @ q[:, b]
            x[:, b] = x[:, p] + np.einsum("fab,fb->fa", g[:, p], local[:, b])
    where = {n: i for i, n in enumerate(names)}
    missing = [b for b in rest.names if b not in where]
    if missing:
        raise MappingError(f"the motion has no joint for bone(s) {', '.join(missing[:8])}")
    col = [where[b] for b in rest.names]
    return g[:, col], x[:, col]


@dataclass
class FullRig:
    """Every bone of an armature (not only the read ones), for writing evaluated poses back:
    ``names``/``parents`` (depth first), ``matrix_local`` (J, 4, 4), ``connected``."""

    names: List[str]
    parents: List[int]
    matrix_local: np.ndarray
    connected: np.ndarray


def basis_from_world(rig: FullRig, read: Sequence[str], world_rotations: np.ndarray,
                     positions: np.ndarray, object_matrix: np.ndarray) -> PoseKeys:
    """Core world rotations (F, R, 3, 3) and positions (F, R, 3) of the ``read`` bones ->
    their pose channels (``matrix_basis`` rotation as (w, x, y, z), location) under an
    object at ``object_matrix``, through the armature's real hierarchy
    ``Basis_j = (P_p · L_p^-1 · L_j)^-1 · P_j``; bones that are not read are taken at rest
    (identity basis). The inverse of :func:`world_from_pose_matrices` for full inheritance.
    Rows of the result follow ``read``."""
    g = np.asarray(world_rotations, dtype=np.float64)
    x = np.asarray(positions, dtype=np.float64)
    f = g.shape[0]
    a = AXIS_CORE_FROM_BLENDER
    q, s, t = object_similarity(object_matrix)
    kq = a @ q
    L = np.asarray(rig.matrix_local, dtype=np.float64)
    Linv = np.linalg.inv(L)
    index = {n: i for i, n in enumerate(rig.names)}
    rpos = {n: i for i, n in enumerate(read)}
    P = np.tile(np.eye(4), (f, len(rig.names), 1, 1))
    rot = np.empty((f, len(read), 3, 3))
    loc = np.zeros((f, len(read), 3))
    for j, name in enumerate(rig.names):
        p = rig.parents[j]
        parent_frame = L[j] if p < 0 else P[:, p] @ Linv[p] @ L[j]       # (4,4) or (F,4,4)
        parent_frame = np.broadcast_to(parent_frame, (f, 4, 4))
        r = rpos.get(name)
        if r is None:
            P[:, j] = parent_frame                                        # at rest
            continue
        want = np.tile(np.eye(4), (f, 1, 1))
        want[:, :3, :3] = kq.T @ g[:, r] @ kq @ L[j, :3, :3]              # P_rot
        head_world = x[:, r] @ a                                          # A^T x (row form)
        want[:, :3, 3] = ((head_world - t) / s) @ q                       # M^-1 (Q^T (.-t)/s)
        basis = np.linalg.inv(parent_frame) @ want
        if rig.connected[j]:  # Blender ignores a connected bone's location: the head stays
            basis[:, :3, 3] = 0.0
            want = parent_frame @ basis
        P[:, j] = want
        rot[:, r] = basis[:, :3, :3]
        loc[:, r] = basis[:, :3, 3]
    translated = np.array([not rig.connected[index[n]] for n in read], dtype=bool)
    return PoseKeys(rotation=matrix_to_quat_wxyz(rot, polar=True), location=loc,
                    translated=translated)


def core_from_blender_points(points: np.ndarray) -> np.ndarray:
    """Blender world points (…, 3) -> core axes."""
    return np.asarray(points, dtype=np.float64) @ AXIS_CORE_FROM_BLENDER.T


def blender_from_core_points(points: np.ndarray) -> np.ndarray:
    """Core points (…, 3) -> Blender world axes."""
    return np.asarray(points, dtype=np.float64) @ AXIS_CORE_FROM_BLENDER


def core_world_rotations_to_blender(world_xyzw: np.ndarray) -> np.ndarray:
    """Core world rotations G (…, 4) (x, y, z, w) -> the same rotations expressed in Blender
    world axes, (…, 3, 3): ``A^T G A``."""
    g = quat_wxyz_to_matrix(xyzw_to_wxyz(np.asarray(world_xyzw, dtype=np.float64)))
    a = AXIS_CORE_FROM_BLENDER
    return a.T @ g @ a


# ---------------------------------------------------------------------------------------
# Camera
# ---------------------------------------------------------------------------------------


@dataclass(frozen=True)
class CameraPose:
    """A Blender camera for one cut: ``location`` (3,), ``rotation`` quaternion (w, x, y, z)
    for ``rotation_mode='QUATERNION'``, ``sensor_fit`` and ``lens`` (mm) or ``ortho_scale``."""

    location: Tuple[float, float, float]
    rotation: Tuple[float, float, float, float]
    orthographic: bool
    sensor_fit: str
    lens: float
    ortho_scale: float


def look_at_rotation(position: np.ndarray, target: np.ndarray, up: np.ndarray) -> np.ndarray:
    """Rotation (3, 3) of a Blender camera (looks along its local -Z, local +Y up) at
    ``position`` aimed at ``target``; all in Blender world axes."""
    f = np.asarray(target, float) - np.asarray(position, float)
    nf = np.linalg.norm(f)
    if nf == 0:
        raise MappingError("camera position equals its target")
    f /= nf
    x = np.cross(f, np.asarray(up, float))
    nx = np.linalg.norm(x)
    if nx < 1e-9:
        raise MappingError("camera up vector is parallel to its viewing direction")
    x /= nx
    z = -f
    y = np.cross(z, x)
    return np.stack([x, y, z], axis=1)


def camera_pose(camera, resolution: Tuple[int, int], sensor: Tuple[float, float] = (36.0, 24.0)) -> CameraPose:
    """A core camera (``position``/``target``/``up`` Y up, ``fov_deg`` across the frame's
    shorter side, ``orthographic``/``ortho_scale``; a Camera, a CutCamera or a mapping) ->
    Blender camera object/data values for a render of ``resolution`` (x, y) pixels.

    The fit is set to the frame's shorter side (VERTICAL for landscape) so that Blender's
    ``lens`` (and ``ortho_scale``) measure the same angle (extent) as the core's."""
    get = (lambda k: camera[k]) if isinstance(camera, dict) else (lambda k: getattr(camera, k))
    pos = blender_from_core_points(np.asarray(get("position"), float))
    tgt = blender_from_core_points(np.asarray(get("target"), float))
    up = blender_from_core_points(np.asarray(get("up"), float))
    rot = look_at_rotation(pos, tgt, up)
    q = matrix_to_quat_wxyz(rot, polar=True)
    rx, ry = resolution
    fit = "VERTICAL" if ry <= rx else "HORIZONTAL"
    size = sensor[1] if fit == "VERTICAL" else sensor[0]
    fov = float(get("fov_deg"))
    lens = size / (2.0 * np.tan(np.radians(fov) / 2.0))
    try:
        ortho = bool(get("orthographic"))
        scale = float(get("ortho_scale"))
    except (KeyError, AttributeError):
        ortho, scale = False, 1.0
    return CameraPose(location=tuple(float(v) for v in pos), rotation=tuple(float(v) for v in q),
                      orthographic=ortho, sensor_fit=fit, lens=float(lens), ortho_scale=scale)


def fov_shorter_side(lens: float, sensor: Tuple[float, float], sensor_fit: str,
                     resolution: Tuple[int, int]) -> float:
    """A Blender perspective camera's full angle of view across the frame's shorter side, in
    degrees (the core's ``fov_deg``), following Blender's sensor fit rules: AUTO fits the
    sensor width to the longer side, HORIZONTAL the width to x, VERTICAL the height to y."""
    rx, ry = float(resolution[0]), float(resolution[1])
    sw, sh = float(sensor[0]), float(sensor[1])
    fit = sensor_fit
    if fit == "AUTO":
        fit, size = ("HORIZONTAL", sw) if rx >= ry else ("VERTICAL", sw)
    else:
        size = sw if fit == "HORIZONTAL" else sh
    # extent of the fitted side on the sensor is `size`; the other side scales by aspect
    if fit == "HORIZONTAL":
        half_x, half_y = size / 2.0, size / 2.0 * ry / rx
    else:
        half_y, half_x = size / 2.0, size / 2.0 * rx / ry
    half = min(half_x, half_y)
    return float(np.degrees(2.0 * np.arctan(half / float(lens))))


def bone_axis_in_core(rest: RestSkeleton, bone: int, axis: str) -> np.ndarray:
    """The core-axes rest direction of a bone's local axis (``"POS_X"`` … ``"NEG_Z"``), for
    ``monaca.view.face_directions_from_bone`` (whose rotations are the core's world
    rotations, rest -> pose): ``K · R_j · e_axis``."""
    sign = -1.0 if axis.startswith("NEG") else 1.0
    e = np.zeros(3)
    e["XYZ".index(axis[-1])] = sign
    k, _, _ = _frame_of(rest)
    return k @ rest.rest_rotation[bone] @ e


def core_camera_from_blender(matrix_world: np.ndarray, fov_deg: float, distance: float = 1.0) -> dict:
    """A Blender camera object (its ``matrix_world``) -> a core camera dict (Y up): position,
    a target ``distance`` along its view axis, up = its local +Y."""
    m = np.asarray(matrix_world, float)
    rot = orthonormalize(m[:3, :3])
    pos = m[:3, 3]
    fwd = -rot[:, 2]
    up = rot[:, 1]
    return {
        "position": core_from_blender_points(pos).tolist(),
        "target": core_from_blender_points(pos + distance * fwd).tolist(),
        "up": core_from_blender_points(up).tolist(),
        "fov_deg": float(fov_deg),
    }


# ---------------------------------------------------------------------------------------
# Keys
# ---------------------------------------------------------------------------------------


def out_frame_to_scene(out_frames: Iterable[int], frame_start: float, scene_fps: float,
                       fps_out: float) -> np.ndarray:
    """Output frame numbers (at ``fps_out``) -> scene frames: ``frame_start`` is output frame
    0 and one output frame lasts ``scene_fps / fps_out`` scene frames (1 when the scene runs
    at the output rate, as the add-on sets it by default)."""
    return float(frame_start) + np.asarray(list(out_frames), dtype=np.float64) * (
        float(scene_fps) / float(fps_out))


def interleave_co(frames: np.ndarray, values: np.ndarray) -> np.ndarray:
    """(K,) frames and (K,) values -> the flat (2K,) float32 buffer of
    ``keyframe_points.foreach_set("co", …)``."""
    co = np.empty((len(frames), 2), dtype=np.float32)
    co[:, 0] = frames
    co[:, 1] = values
    return co.reshape(-1)


@dataclass
class ChannelKeys:
    """Keys of one F-Curve: ``data_path``, ``index``, ``frames`` (K,), ``values`` (K,),
    ``group`` (the bone name, for the dope sheet)."""

    data_path: str
    index: int
    frames: np.ndarray
    values: np.ndarray
    group: str = ""


def bone_path(bone: str, prop: str, escape=None) -> str:
    """``pose.bones["<bone>"].<prop>`` with the name escaped as ``bpy.utils.escape_identifier``
    does (backslash and double quote)."""
    name = escape(bone) if escape else bone.replace("\\", "\\\\").replace('"', '\\"')
    return f'pose.bones["{name}"].{prop}'


def pose_channel_keys(
    rest: RestSkeleton,
    keys: PoseKeys,
    key_frames: np.ndarray,
    rotation_modes: Sequence[str],
    write_location: Sequence[bool],
    write_scale: Sequence[bool] = (),
    escape=None,
) -> List[ChannelKeys]:
    """Every F-Curve of the output action for the pose: rotation in each bone's own
    ``rotation_mode`` (so the rig's settings are left alone), location for the bones in
    ``write_location`` (0 where the motion does not translate the bone), scale 1 (one key)
    for the bones in ``write_scale`` (where the source animated scale)."""
    out: List[ChannelKeys] = []
    frames = np.asarray(key_frames, dtype=np.float64)
    values: Dict[int, np.ndarray] = {}
    for mode in sorted(set(rotation_modes)):  # one vectorized conversion per rotation mode
        cols = [j for j, m in enumerate(rotation_modes) if m == mode]
        conv = quat_to_rotation_channels(mode, keys.rotation[:, cols])
        for c, j in enumerate(cols):
            values[j] = conv[:, c]
    for j, name in enumerate(rest.names):
        mode = rotation_modes[j]
        vals = values[j]
        prop = {"QUATERNION": "rotation_quaternion", "AXIS_ANGLE": "rotation_axis_angle"}.get(
            mode, "rotation_euler")
        for i in range(vals.shape[1]):
            out.append(ChannelKeys(bone_path(name, prop, escape), i, frames, vals[:, i], name))
        if write_location[j]:
            for i in range(3):
                out.append(ChannelKeys(bone_path(name, "location", escape), i, frames,
                                       keys.location[:, j, i], name))
        if len(write_scale) and write_scale[j]:
            for i in range(3):
                out.append(ChannelKeys(bone_path(name, "scale", escape), i, frames[:1],
                                       np.ones(1), name))
    return out


__all__ = [
    "AXIS_CORE_FROM_BLENDER",
    "EULER_ORDERS",
    "ROTATION_MODES",
    "MappingError",
    "RestSkeleton",
    "MotionArrays",
    "PoseKeys",
    "CameraPose",
    "ChannelKeys",
    "depth_first_order",
    "object_similarity",
    "rest_offsets",
    "motion_arrays_from_pose",
    "pose_from_motion_arrays",
    "rotation_channels_to_matrix",
    "quat_to_rotation_channels",
    "camera_pose",
    "core_camera_from_blender",
    "pose_channel_keys",
    "world_from_pose_matrices",
    "motion_arrays_from_world",
    "core_world",
    "FullRig",
    "basis_from_world",
    "out_frame_to_scene",
    "interleave_co",
]
