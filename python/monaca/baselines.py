"""The baselines the paper compares MoNACA against (spec §4; paper §2.2, §2.3, §7.1).

The paper runs every method with MoNACA's key poses and the same in-between counts, so each
baseline chooses the ``count`` in-betweens of one key interval ``[first, last]`` with both
keys fixed. Roberts' method is also callable on a whole clip with a keyframe count, as its
released code is. All the work is done by the C++ core (``cpp/src/baselines.cpp``; the
header ``monaca/baselines.hpp`` documents the same readings).

Poses are ``(frames, joints, dim)`` arrays — :meth:`monaca.Motion.world_positions` gives
``(F, J, 3)``; a camera projection gives ``(F, J, 2)`` — and frame numbers in and out are
absolute frames of that array.

Methods:

**DS** (:func:`downsample_frames`): the in-betweens spread evenly by time; in-between i is
the frame nearest ``first + i (last - first) / (count + 1)``, halves rounded up.

**Morishima et al. 2007** (:func:`morishima_inbetweens`) [15, 16]: the in-betweens that
maximize the sum of the distances between consecutive chosen poses (keys included), by exact
dynamic programming, O(L²·J·dim + n·L²). Reading (decision): MoNACA's paper describes the
method only as "the poses maximizing the sum of distances between in-between poses, chosen by
dynamic programming"; the pose distance is taken as the sum over joints of the Euclidean
distances of the joints' points, ``d(a, b) = Σ_j |x_j(a) - x_j(b)|``, in the space the caller
passes (world 3D for MoCaToon, which works on the captured poses; a 2D projection works too).
[16]'s eased interpolation of long intervals concerns output timing and is not done here.

**Roberts et al. 2018, "Salient Poses"** (:func:`roberts_inbetweens`,
:func:`roberts_keyframes`) [9], as their released code does it (richard-roberts'
SalientPosesMaya — ``src/kernel.cl``, ``src/ErrorTable.cpp``, ``src/Selector.cpp``,
``scripts/salient_api.py`` — and the Python reference KeyframeSelection —
``src/analysis/error_table_library.py``, ``src/selection/salient.py``):

* the point of frame f is ``(f, x_0, y_0, z_0, x_1, ...)``: the raw frame number (no
  normalization) followed by the world xyz of every joint;
* ``err(i, j)`` is the largest distance of a point k, ``i < k < j``, from the infinite
  *line* through points i and j (the projection is not clamped to the segment); 0 for
  ``j = i + 1``;
* the selection minimizes the *maximum* segment error,
  ``E(m, e) = min_k max(E(m-1, k), err(k, e))``, k ascending with a strict ``<`` (the
  smallest k wins ties, as in their code).

Option ``error="sse"``: the sum-of-squared-errors variant,
``err(i, j) = Σ_k dist(k, line ij)²`` added over segments (total squared chord error).
Option ``time_scale``: the frame coordinate is ``time_scale * f`` (1 = their code). The core
computes the error table in O(L³) from a Gram matrix of the mean-centred coordinates, in
float64 (their C++/OpenCL code is float32, the Python reference float64). At most
:data:`ROBERTS_MAX_FRAMES` frames per call (:data:`MORISHIMA_MAX_FRAMES` for Morishima).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable

import numpy as np

from ._typing import ArrayLike, FloatArray, IntArray
from . import _core

#: Frames allowed in one Roberts call (its error table is O(L³) time, L² memory).
ROBERTS_MAX_FRAMES: int = _core.ROBERTS_MAX_FRAMES
#: Frames allowed in one Morishima call.
MORISHIMA_MAX_FRAMES: int = _core.MORISHIMA_MAX_FRAMES

ROBERTS_ERRORS = ("max", "sse")


@dataclass(frozen=True)
class Selection:
    """A baseline's choice.

    Attributes:
        frames: chosen frames, both ends included, strictly increasing (int array).
        objective: Morishima: the sum of pose distances (maximized); Roberts: the selection
            error (minimized; max of the segment errors, or the sum for ``"sse"``),
            evaluated directly on the input.
    """

    frames: IntArray
    objective: float

    @property
    def inbetweens(self) -> IntArray:
        """The frames without the two ends."""
        return self.frames[1:-1]


def _poses(poses: ArrayLike) -> FloatArray:
    return np.ascontiguousarray(poses, dtype=np.float64)


def downsample_frames(first: int, last: int, count: int) -> IntArray:
    """DS: ``count`` in-betweens of ``[first, last]`` spread evenly by time (only the
    in-betweens, not the ends). They are distinct, strictly inside, each the frame nearest
    its even time (halves up), and consecutive gaps differ by at most one frame.

    Raises:
        SettingsError: ``first < 0``, ``last <= first`` or ``count`` outside
            ``[0, last - first - 1]``.
    """
    return _core.downsample_frames(int(first), int(last), int(count))


def morishima_pose_distance(poses: ArrayLike, a: int, b: int) -> float:
    """Σ_j |x_j(a) - x_j(b)|: the pose distance of the Morishima baseline."""
    return _core.morishima_pose_distance(_poses(poses), int(a), int(b))


def morishima_objective(poses: ArrayLike, frames: Iterable[int]) -> float:
    """The sum of :func:`morishima_pose_distance` over consecutive ``frames``."""
    return _core.morishima_objective(_poses(poses), [int(f) for f in frames])


def morishima_inbetweens(poses: ArrayLike, first: int, last: int, count: int) -> Selection:
    """Morishima et al.: the ``count`` in-betweens of ``[first, last]`` maximizing the sum of
    pose distances between consecutive chosen frames (keys fixed), by exact dynamic
    programming; on ties the earliest frames win.

    Args:
        poses: ``(F, J, dim)`` per-frame joint points (world positions or a projection).
        first, last: the interval's keys, frames of ``poses``.
        count: in-betweens, ``0 <= count <= last - first - 1``.

    Raises:
        SettingsError: bad range or count, or more than :data:`MORISHIMA_MAX_FRAMES` frames.
        InputError: a non-finite value inside ``[first, last]`` (frame and joint named).
    """
    frames, objective = _core.morishima_inbetweens(_poses(poses), int(first), int(last), int(count))
    return Selection(frames, float(objective))


def roberts_segment_error(points: ArrayLike, i: int, j: int, *, error: str = "max",
                          time_scale: float = 1.0) -> float:
    """``err(i, j)`` computed point by point as the reference does: the largest distance of
    a point strictly between i and j from the line through points i and j (``"max"``), or
    the sum of the squared distances (``"sse"``)."""
    return _core.roberts_segment_error(_poses(points), int(i), int(j), error, float(time_scale))


def roberts_selection_error(points: ArrayLike, frames: Iterable[int], *, error: str = "max",
                            time_scale: float = 1.0) -> float:
    """The Roberts chord error of any selection (e.g. any schedule's drawings): the max of
    the segment errors (``"max"``) or their sum (``"sse"``). ``frames`` strictly increasing."""
    return _core.roberts_selection_error(_poses(points), [int(f) for f in frames], error,
                                         float(time_scale))


def roberts_error_table(points: ArrayLike, first: int, last: int, *, error: str = "max",
                        time_scale: float = 1.0, table: str = "gram") -> FloatArray:
    """The ``(L, L)`` error table of ``[first, last]`` the dynamic programme uses:
    element ``[i, j]`` is ``err(first + i, first + j)`` for ``i < j``, 0 elsewhere.
    ``table``: ``"gram"`` (from a Gram matrix) or ``"direct"`` (every entry point by point,
    :func:`roberts_segment_error`, as the released code)."""
    return _core.roberts_error_table(_poses(points), int(first), int(last), error,
                                     float(time_scale), table)


def roberts_inbetweens(points: ArrayLike, first: int, last: int, count: int, *, error: str = "max",
                       time_scale: float = 1.0, table: str = "gram") -> Selection:
    """Roberts et al. on one key interval: the ``count`` in-betweens of ``[first, last]``
    (keys fixed) minimizing the selection error — what the pipeline uses.

    Args:
        points: ``(F, J, dim)`` joint positions; the released code uses world xyz.
        first, last: the interval's keys.
        count: in-betweens, ``0 <= count <= last - first - 1``.
        error: ``"max"`` (minimax of the point-to-line distance, the released code) or
            ``"sse"`` (total squared distance).
        time_scale: weight of the frame coordinate, range [1e-6, 1e6] (1 = their code).
        table: ``"gram"`` (only the spans the programme can use, each distance in O(1) from a
            Gram matrix; the default) or ``"direct"`` (every pair of the window, point by
            point, as the released code's error table: O(L³·J·dim), the cost the paper
            times). Both give the same selection.

    Raises:
        SettingsError: bad range, count or option, or more than :data:`ROBERTS_MAX_FRAMES`.
        InputError: a non-finite value inside ``[first, last]``.
    """
    frames, objective = _core.roberts_inbetweens(_poses(points), int(first), int(last),
                                                 int(count), error, float(time_scale), table)
    return Selection(frames, float(objective))


def roberts_keyframes(points: ArrayLike, num_keyframes: int, *, error: str = "max",
                      time_scale: float = 1.0) -> Selection:
    """Roberts et al. on a whole clip, as the released code is called: the
    ``num_keyframes`` frames (0 and ``F - 1`` included) minimizing the selection error.

    Raises:
        SettingsError: ``num_keyframes`` outside ``[2, F]`` and as :func:`roberts_inbetweens`.
    """
    frames, objective = _core.roberts_keyframes(_poses(points), int(num_keyframes), error,
                                                float(time_scale))
    return Selection(frames, float(objective))


__all__ = [
    "Selection",
    "downsample_frames",
    "morishima_pose_distance",
    "morishima_objective",
    "morishima_inbetweens",
    "roberts_segment_error",
    "roberts_selection_error",
    "roberts_error_table",
    "roberts_inbetweens",
    "roberts_keyframes",
    "ROBERTS_MAX_FRAMES",
    "MORISHIMA_MAX_FRAMES",
    "ROBERTS_ERRORS",
]
