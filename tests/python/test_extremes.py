"""The extreme detector's parts against scipy.signal on constructed signals (issue 20)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.signal import find_peaks, peak_prominences

import monaca
from monaca import extremes


@pytest.mark.parametrize("seed", range(5))
def test_peak_prominences_equal_scipy(seed: int) -> None:
    rng = np.random.default_rng(seed)
    x = np.cumsum(rng.normal(size=400))
    x[50:55] = x[50]  # a plateau
    peaks, _ = find_peaks(x)
    np.testing.assert_allclose(extremes.peak_prominences(x, peaks), peak_prominences(x, peaks)[0], atol=1e-12)


def test_limb_extremes_of_a_constructed_reach() -> None:
    """A hand that reaches out 0.4 H and back twice, 1 s apart, plus a 0.05 H wobble: two
    extremes at the reaches' tops, the wobble ignored."""
    fps, F, H = 120.0, 360, 1.0
    t = np.arange(F) / fps
    world = np.zeros((F, 2, 3))
    reach = 0.4 * (np.exp(-((t - 1.0) / 0.15) ** 2) + np.exp(-((t - 2.0) / 0.15) ** 2))
    world[:, 1, 0] = 0.3 + reach + 0.05 * np.sin(2 * np.pi * 6 * t)
    found = extremes.limb_extremes(world, fps, H, [1], 0)
    assert [abs(e.frame - f) <= 3 for e, f in zip(found, (120, 240))] == [True, True] and len(found) == 2
    assert all(e.prominence > 0.3 and not e.apex and e.joint == 1 for e in found)
    assert extremes.limb_extremes(world, fps, H, [1], 0, prominence=0.5) == []
    with pytest.raises(monaca.SettingsError, match="keyposes.extreme_prominence"):
        extremes.limb_extremes(world, fps, H, [1], 0, prominence=0.0)
