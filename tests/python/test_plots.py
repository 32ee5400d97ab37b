"""Pictures (monaca.plots and `monaca plot` / `sheet` / `inspect --plot`): the PNGs are read
back — format, exact size, not blank — and what they claim to show is checked against the
conversion they were drawn from."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import monaca
from monaca import plots
from monaca.errors import SettingsError

MONACA = [sys.executable, "-m", "monaca.cli"]


def assert_png(path: Path, size=None) -> np.ndarray:
    """A real PNG of ``size`` with a drawing on it (not blank, not flooded); its pixels."""
    with Image.open(path) as im:
        assert im.format == "PNG"
        if size is not None:
            assert im.size == tuple(size)
        px = np.asarray(im.convert("RGB")).astype(np.int32)
    background = np.all(px >= 245, axis=2)
    inked = 1.0 - background.mean()
    assert 0.01 < inked < 0.9, f"{path.name}: {inked:.1%} of the pixels are drawn"
    assert len(np.unique(px.reshape(-1, 3), axis=0)) > 20  # lines, text, colours
    return px


def colour_pixels(px: np.ndarray, rgb, tol: int = 40) -> int:
    return int(np.sum(np.all(np.abs(px - np.array(rgb)) <= tol, axis=2)))


@pytest.fixture(scope="module")
def result():
    return monaca.convert(monaca.synthetic_clip())


@pytest.fixture(scope="module")
def compared():
    from monaca.preview import convert_methods

    return convert_methods(monaca.synthetic_clip(seconds=5.0), ["ds", "roberts"])


def test_speed_graph(result, tmp_path: Path) -> None:
    info = plots.speed_graph(result, tmp_path / "speed.png", size=(1000, 450))
    assert info["size"] == (1000, 450)
    px = assert_png(tmp_path / "speed.png", (1000, 450))
    assert info["keyposes"] == list(result.schedule.keyposes)
    assert info["candidates"] == len(result.analysis.candidates)
    assert info["selected"] == sum(c.selected for c in result.analysis.candidates)
    assert info["contacts"] == [list(map(tuple, c)) for c in result.analysis.contacts]
    assert colour_pixels(px, (214, 39, 40)) > 200  # the key pose lines and diamonds (red)
    assert colour_pixels(px, (31, 78, 156), 30) > 200  # the filtered speed (blue)
    # The extreme keys (the synthetic clip's throw and jump top, issue 20) as magenta stars.
    extremes = [k for k, kind in zip(result.schedule.keyposes, result.schedule.keyposes_kind) if kind == "extreme"]
    assert extremes and info["extremes"] == extremes
    assert colour_pixels(px, plots.EXTREME_COLOUR_RGB, 30) > 30 * len(extremes)


def test_trajectory_plot_is_figure_2_of_an_inner_interval(result, tmp_path: Path) -> None:
    info = plots.trajectory_plot(result, tmp_path / "traj.png")
    assert_png(tmp_path / "traj.png", (900, 800))
    i = info["interval"]
    iv = result.schedule.intervals[i]
    ana = result.analysis.inbetweens[i]
    assert info["frames"] == sorted({iv.start, iv.end, *iv.inbetweens})
    assert info["fastest_frame"] == iv.start + ana.fastest_frame
    # the default is an interval whose fastest segment is an inner one (Figure 2's case)
    assert 0 < ana.fastest_segment < len(ana.frames) - 2
    assert set(info["joints"]) == set(plots.MAIN_ROLES)


def test_trajectory_plot_of_a_chosen_interval_and_joints(result, tmp_path: Path) -> None:
    info = plots.trajectory_plot(result, tmp_path / "t0.png", 0, joints=["left_wrist", "head"], size=(500, 400))
    assert info["interval"] == 0 and info["joints"] == ["left_wrist", "head"]
    assert_png(tmp_path / "t0.png", (500, 400))
    with pytest.raises(SettingsError, match="interval"):
        plots.trajectory_plot(result, tmp_path / "x.png", len(result.schedule.intervals))
    with pytest.raises(SettingsError, match="joints"):
        plots.trajectory_plot(result, tmp_path / "x.png", 0, joints=["tail"])
    assert not (tmp_path / "x.png").exists()


def test_spacing_chart_shows_tsume(result, tmp_path: Path) -> None:
    info = plots.spacing_chart(result, tmp_path / "spacing.png")
    px = assert_png(tmp_path / "spacing.png", (1000, 600))
    i = info["interval"]
    ana = result.analysis.inbetweens[i]
    assert np.allclose(info["distances"], ana.distances)
    assert info["fastest_segment"] == ana.fastest_segment
    assert info["c1"] == ana.c1 and info["c2"] == ana.c2
    assert info["c1"] and info["c2"]  # MoNACA's guarantee, restated by the chart
    assert info["ratio_ok"] and info["adjacent_ratio"] == pytest.approx(ana.adjacent_ratio)
    assert colour_pixels(px, (255, 127, 14), 20) > 100  # the fastest segment's bar (orange)


def test_spacing_chart_of_a_baseline_measures_d(compared, tmp_path: Path) -> None:
    label, ds = compared[1]
    assert ds.schedule.method == "ds"
    for i, iv in enumerate(ds.schedule.intervals):
        if len(iv.inbetweens) >= 2:
            break
    info = plots.spacing_chart(ds, tmp_path / "ds.png", i)
    assert_png(tmp_path / "ds.png", (1000, 600))
    assert len(info["distances"]) == len(iv.inbetweens) + 1
    assert abs(sum(info["distances"]) - 1.0) < 1e-6


def test_contact_sheet_one_method(result, tmp_path: Path) -> None:
    info = plots.contact_sheet(result, tmp_path / "sheet.png", columns=16)
    px = assert_png(tmp_path / "sheet.png", info["size"])
    s = result.schedule
    assert info["rows"] == ["MoNACA"]
    cells = info["cells"][0]
    assert [c[2] for c in cells] == [d.source_frame for d in s.drawings]  # every drawing, in order
    assert [c[3] for c in cells] == [d.role for d in s.drawings]
    assert info["columns"] == 16 and info["lines"] == -(-len(s.drawings) // 16)
    assert colour_pixels(px, plots.KEY_COLOUR, 30) > 100 * len(s.keyposes)  # key poses framed
    extremes = s.keyposes_kind.count("extreme")
    assert extremes and colour_pixels(px, plots.EXTREME_COLOUR_RGB, 30) > 50 * extremes  # the extremes' inner frames
    assert any(d.role == "obake" for d in s.drawings)  # the synthetic clip has obake …
    assert colour_pixels(px, plots.GHOST_COLOUR, 30) > 50  # … drawn and marked as ghosts


def test_contact_sheet_compares_methods_row_by_row(compared, tmp_path: Path) -> None:
    info = plots.contact_sheet(compared, tmp_path / "cmp.png", columns=12)
    assert_png(tmp_path / "cmp.png", info["size"])
    assert info["rows"] == ["MoNACA", plots.METHOD_LABELS["ds"], plots.METHOD_LABELS["roberts"]]
    # the key poses line up: same (line, column) for each key in every row
    keys = [[(c[0], c[1], c[2]) for c in row if c[3] == "key"] for row in info["cells"]]
    assert keys[0] == keys[1] == keys[2]
    # a taller picture than one row
    one = plots.contact_sheet(compared[:1], tmp_path / "one.png", columns=12)
    assert info["size"][1] > 2 * one["size"][1] * 0.8


def test_contact_sheet_interval_range(result, tmp_path: Path) -> None:
    info = plots.contact_sheet(result, tmp_path / "part.png", intervals=(5, 7))
    assert_png(tmp_path / "part.png", info["size"])
    want = [d.source_frame for d in result.schedule.drawings if 5 <= d.interval <= 7]
    assert [c[2] for c in info["cells"][0]] == want
    with pytest.raises(SettingsError, match="intervals"):
        plots.contact_sheet(result, tmp_path / "bad.png", intervals=(7, 5))


def test_stick_figure_of_a_100_joint_rig(mocap_dir: Path) -> None:
    m = monaca.read_bvh(mocap_dir / "cmu" / "iclone_cc" / "002_08.bvh")
    st = plots.stick_figure(m)
    names = [m.joint_names[j] for j in st.joints]
    assert len(names) < 30  # the main chains only: no face, finger or twist bones
    for want in ("CC_Base_Head", "CC_Base_L_Hand", "CC_Base_R_Foot", "CC_Base_Hip"):
        assert want in names
    assert all(p in set(st.joints) for _, p in st.bones)
    left = {m.joint_names[c] for (c, _), s in zip(st.bones, st.sides) if s == 1}
    assert "CC_Base_L_Forearm" in left and not any("_R_" in n for n in left)


def run(*args: str, check: bool = True) -> subprocess.CompletedProcess:
    proc = subprocess.run([*MONACA, *args], capture_output=True, text=True, timeout=300)
    if check:
        assert proc.returncode == 0, proc.stderr
    return proc


def test_cli_plot_kinds_and_inspect_plot(tmp_path: Path) -> None:
    out = run("plot", "--kind", "spacing", "--interval", "2", "--size", "640x400", "-o", str(tmp_path / "sp.png"))
    assert "interval 2" in out.stdout and out.stderr == ""
    assert_png(tmp_path / "sp.png", (640, 400))
    out = run("inspect", "--json", "--plot", str(tmp_path / "speed.png"))
    assert '"frames": 961' in out.stdout
    assert_png(tmp_path / "speed.png", (1200, 520))


def test_cli_sheet_compare(tmp_path: Path) -> None:
    out = run("sheet", "--compare", "ds,morishima", "--intervals", "5-8", "-o", str(tmp_path / "s.png"))
    assert "rows: MoNACA, DS (even downsampling), Morishima et al." in out.stdout
    assert out.stderr == ""  # no progress bar when stderr is not a terminal
    assert_png(tmp_path / "s.png")
