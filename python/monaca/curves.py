"""Trajectory curves and DTW distance (spec §3.4, §3.5; paper §5.1).

In-between selection measures how far a joint travels between two chosen frames as the arc
length of a curve rebuilt from the chosen frames alone (so capture noise between drawings
does not count), and chooses how many in-betweens to draw by the DTW distance between the
original 2D trajectories and those rebuilt curves. Both are computed by the C++ core.

Curve kinds:

``"natural_cubic"``
    C2 cubic spline, zero second derivative at both ends; equals
    ``scipy.interpolate.CubicSpline(knots, points, bc_type="natural")``.
``"catmull_rom"``
    Centripetal Catmull-Rom (alpha = 0.5), the path of
    ``splines.CatmullRom(points, alpha=0.5, endconditions="natural")``. Frame time maps
    linearly onto the package's centripetal parameter inside each segment, so positions,
    lengths and curvature are the package's, while the frame-time velocity jumps in
    magnitude (not direction) at interior knots. Repeated consecutive points are allowed
    (the segment stays at the point).
``"linear"``
    Straight segments.
"""

from __future__ import annotations

from typing import Callable, Optional, Union

import numpy as np

from ._typing import ArrayLike, FloatArray
from . import _core
from .errors import SettingsError

KINDS = ("natural_cubic", "catmull_rom", "linear")


class Curve:
    """A curve through ``points`` (``(m + 1, 2)`` or ``(m + 1, 3)``) at ``knots`` (``(m + 1,)``,
    strictly increasing frame numbers), evaluated as a function of frame time on
    ``[knots[0], knots[-1]]``. One point gives a constant, two points a straight line.

    Raises:
        SettingsError: no point, non-increasing or non-finite knots, wrong shapes, an
            unknown ``kind``; evaluation outside the knots (parameter ``"t"``).
        InputError: a non-finite point.
    """

    def __init__(self, knots: ArrayLike, points: ArrayLike, kind: str = "natural_cubic") -> None:
        pts = np.ascontiguousarray(points, dtype=np.float64)
        if pts.ndim != 2 or pts.shape[1] not in (2, 3):
            raise SettingsError(
                f"points: expected shape (points, 2) or (points, 3), got {pts.shape}", "points"
            )
        core = _core.Curve2D if pts.shape[1] == 2 else _core.Curve3D
        self._curve = core(kind, np.ascontiguousarray(knots, dtype=np.float64).reshape(-1), pts)

    @property
    def kind(self) -> str:
        return self._curve.kind

    @property
    def knots(self) -> FloatArray:
        return self._curve.knots

    @property
    def points(self) -> FloatArray:
        return self._curve.points

    @property
    def dim(self) -> int:
        return int(self._curve.points.shape[1])

    @property
    def num_segments(self) -> int:
        return self._curve.num_segments

    def _per_point(self, t: ArrayLike, order: int) -> FloatArray:
        ts = np.asarray(t, dtype=np.float64)
        out = self._curve.evaluate(ts.reshape(-1), order)
        return out.reshape(ts.shape + (self.dim,))

    def _per_time(self, fn: Callable[[FloatArray], FloatArray], t: ArrayLike) -> Union[float, FloatArray]:
        ts = np.asarray(t, dtype=np.float64)
        out = fn(ts.reshape(-1)).reshape(ts.shape)
        return float(out) if out.ndim == 0 else out

    def evaluate(self, t: ArrayLike, order: int = 0) -> FloatArray:
        """Position (``order=0``) or its first/second derivative with respect to frame time
        at ``t`` (scalar or array); the result has shape ``t.shape + (dim,)``."""
        return self._per_point(t, order)

    __call__ = evaluate

    def derivative(self, t: ArrayLike) -> FloatArray:
        """d/dt at ``t``."""
        return self._per_point(t, 1)

    def second_derivative(self, t: ArrayLike) -> FloatArray:
        """d²/dt² at ``t``."""
        return self._per_point(t, 2)

    def speed(self, t: ArrayLike) -> Union[float, FloatArray]:
        """|dP/dt| at ``t`` (float for a scalar ``t``)."""
        return self._per_time(self._curve.speed, t)

    def curvature(self, t: ArrayLike) -> Union[float, FloatArray]:
        """Unsigned curvature (1 / radius) at ``t``; 0 where the speed is 0."""
        return self._per_time(self._curve.curvature, t)

    def segment_length(self, i: int) -> float:
        """Arc length between ``knots[i]`` and ``knots[i + 1]`` (adaptive Gauss–Kronrod,
        relative error estimate below 1e-12)."""
        return float(self._curve.segment_length(int(i)))

    def segment_lengths(self) -> FloatArray:
        """All segment lengths, shape ``(num_segments,)``."""
        return self._curve.segment_lengths()

    def arc_length(self, a: float, b: float) -> float:
        """Arc length between frame times ``a <= b``."""
        return float(self._curve.arc_length(float(a), float(b)))

    def __repr__(self) -> str:
        return f"Curve(kind={self.kind!r}, dim={self.dim}, num_segments={self.num_segments})"


def dtw_distance(a: ArrayLike, b: ArrayLike, window: Optional[int] = None) -> float:
    """DTW distance between two sequences of frames, as ``dtaidistance.dtw_ndim.distance``
    defines it: the square root of the least sum of squared Euclidean frame distances
    along a warping path.

    Args:
        a, b: arrays of shape ``(frames, ...)``; every frame is flattened, so ``(F, J, 2)``
            trajectories of J joints compare as 2J-vectors. Frame shapes must match.
        window: dtaidistance's Sakoe–Chiba band: cell (i, j) is allowed iff
            ``j - i < window + max(0, len(b) - len(a))`` and
            ``i - j < window + max(0, len(a) - len(b))``; ``1`` allows no warping for equal
            lengths; ``None`` or ``0`` means no band.

    Raises:
        SettingsError: an empty sequence, frame shapes that differ, a negative window.
        InputError: a non-finite value.
    """
    aa = np.ascontiguousarray(a, dtype=np.float64)
    bb = np.ascontiguousarray(b, dtype=np.float64)
    if aa.ndim == 1:
        aa = aa.reshape(-1, 1)
    if bb.ndim == 1:
        bb = bb.reshape(-1, 1)
    if aa.shape[1:] != bb.shape[1:]:
        raise SettingsError(
            f"b: frames have shape {bb.shape[1:]}, but those of a have {aa.shape[1:]}", "b"
        )
    frame_size = int(np.prod(aa.shape[1:]))
    aa = aa.reshape(aa.shape[0], frame_size)
    bb = bb.reshape(bb.shape[0], frame_size)
    return float(_core.dtw_distance(aa, bb, 0 if window is None else int(window)))


__all__ = ["Curve", "KINDS", "dtw_distance"]
