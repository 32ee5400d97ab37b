"""The Python face of the in-between stage (monaca.partition) on small constructed motions:
the wrappers, errors and the oracles that tie the core's numbers to monaca.Curve and
monaca.dtw_distance. The properties on real captures are in test_partition_mocap.py."""

from __future__ import annotations

import numpy as np
import pytest

import monaca
from monaca import partition as P


def ease(N: int = 60, peak: float = 0.4, joints: int = 3) -> np.ndarray:
    u = np.arange(N + 1) / N
    w = np.where(u < peak, 0.5 * u / peak, 0.5 + 0.5 * (u - peak) / (1 - peak))
    x = 0.5 * (1 - np.cos(np.pi * w))
    X = np.zeros((N + 1, joints, 2))
    X[:, 0] = np.stack([x, 0.2 * np.sin(np.pi * x)], -1)
    X[:, 1] = np.stack([0.3 * np.cos(2 * x), 0.3 * np.sin(2 * x) + 0.5], -1)
    X[:, 2:] = [0.1, -0.3]
    return X


@pytest.mark.parametrize("curve", ["natural_cubic", "catmull_rom", "linear"])
def test_distances_are_algorithm_1_on_monaca_curves(curve):
    X = ease(50, 0.3, 4)
    rng = np.random.default_rng(1)
    X[:, 3] = np.cumsum(rng.normal(0, 0.01, (51, 2)), 0)
    frames = [0, 6, 15, 27, 40, 50]
    W = np.array([1.0, 0.4, 3.0, 0.8])
    D = np.zeros(5)
    for j in (0, 1, 3):  # joint 2 is still: left out
        lengths = monaca.Curve(np.array(frames, float), X[frames, j], curve).segment_lengths()
        D += W[j] * lengths / lengths.sum()
    D /= W[[0, 1, 3]].sum()
    np.testing.assert_allclose(P.segment_distances(X, frames, curve, W), D, rtol=1e-9)


def test_rebuild_and_error_match_curves_and_dtw():
    X = ease(40)
    frames = [0, 10, 22, 40]
    R = P.rebuild_trajectories(X, frames, "catmull_rom")
    for j in range(X.shape[1]):
        c = monaca.Curve(np.array(frames, float), X[frames, j], "catmull_rom")
        np.testing.assert_allclose(R[:, j], c.evaluate(np.arange(41.0)), atol=1e-12)
    expected = monaca.dtw_distance(X, R) / np.sqrt(41 * X.shape[1])
    assert P.rebuild_error(X, frames, "catmull_rom") == pytest.approx(expected, rel=1e-12)


def test_tsume_and_even_results():
    X = ease(72, 0.35)
    for n in range(1, 13):
        r = P.partition_tsume(X, n)
        assert r.count == n and r.requested == n and r.relaxation == "none"
        assert r.c1 and r.c2 and r.ratio_ok
        assert r.adjacent_ratio == pytest.approx(P.adjacent_ratio(r.distances))
        assert r.distances[r.fastest_segment] >= r.distances.max() - 1e-12
        np.testing.assert_array_equal(r.inbetweens, r.frames[1:-1])
        # The result's fields are measure_inbetweens' of its own frames.
        m = P.measure_inbetweens(X, r.frames)
        np.testing.assert_array_equal(m.distances, r.distances)
        assert m.stepped_error == pytest.approx(r.stepped_error, rel=1e-12)
    e = P.partition_even(X, 4, P.InbetweenSettings(spacing="even"))
    assert e.spacing == "even" and e.even_ok
    assert e.distances.max() <= 1.1 * e.distances.min()


def test_count_inbetweens_agrees_with_choose_inbetweens():
    X = ease(96, 0.35)
    s = P.InbetweenSettings(dtw_threshold=0.002)
    r = P.choose_inbetweens(X, None, s)
    count, err, cap, still = P.count_inbetweens(X, None, s)
    assert (count, cap, still) == (r.count, r.cap_hit, r.still)
    assert err <= s.dtw_threshold and r.dtw_error <= s.dtw_threshold


def test_entropy_and_weights():
    F = 101
    clip = np.zeros((F, 2, 2))
    clip[:, 0, 0] = 0.01 * np.arange(F)               # constant speed: H = 1
    clip[40:, 1, 0] = np.minimum(np.arange(F - 40), 10) * 0.1  # one burst of 10 frames
    H = P.joint_entropy(clip)
    assert H[0] == pytest.approx(1.0)
    assert H[1] == pytest.approx(np.log(10) / np.log(100))
    ent, mean = P.joint_weighting(clip, [0, 50, 100])
    W = P.joint_weights(clip[:51], ent, mean)
    assert W[0] == pytest.approx(1.0)
    assert W[1] == pytest.approx(2.0 ** (1 - H[1]))


def test_automatic_count_and_cap():
    X = ease(96, 0.35)
    loose = P.choose_inbetweens(X, None, P.InbetweenSettings(dtw_threshold=0.02))
    tight = P.choose_inbetweens(X, None, P.InbetweenSettings(dtw_threshold=0.001))
    assert 1 <= loose.count <= tight.count
    assert loose.dtw_error <= 0.02 and not loose.cap_hit
    capped = P.choose_inbetweens(X, 1, P.InbetweenSettings(dtw_threshold=0.001))
    assert capped.count == 1 and capped.cap_hit
    still = P.choose_inbetweens(np.zeros((30, 3, 2)), 5)
    assert still.still and still.count == 0 and list(still.frames) == [0, 29]


def test_errors_name_the_parameter():
    X = ease(10)
    with pytest.raises(monaca.SettingsError, match=r"inbetweens.count.*\[0, 9\]"):
        P.partition_tsume(X, 10)
    with pytest.raises(monaca.SettingsError, match="inbetweens.dtw_threshold"):
        P.InbetweenSettings(dtw_threshold=0.0).validate()
    with pytest.raises(monaca.SettingsError, match="inbetweens.max_adjacent_ratio"):
        P.choose_inbetweens(X, 3, P.InbetweenSettings(max_adjacent_ratio=0.5))
    with pytest.raises(monaca.SettingsError, match="inbetweens.spacing"):
        P.InbetweenSettings(spacing="fast").validate()
    with pytest.raises(monaca.SettingsError, match="curve"):
        P.InbetweenSettings(curve="bezier").validate()
    with pytest.raises(monaca.SettingsError, match="frames"):
        P.segment_distances(X, [0, 4, 4, 10])
    with pytest.raises(monaca.SettingsError, match="weights"):
        P.partition_tsume(X, 2, weights=[1.0])
    with pytest.raises(monaca.SettingsError, match="interval"):
        P.partition_tsume(np.zeros((10, 3)), 2)
    bad = X.copy()
    bad[3, 1, 0] = np.nan
    with pytest.raises(monaca.InputError):
        P.partition_tsume(bad, 2)
