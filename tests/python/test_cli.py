"""The `monaca` command line: real subprocesses, as a user or a pipeline script runs it."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

MONACA = [sys.executable, "-m", "monaca.cli"]


def run(*args: str, check: bool = True) -> subprocess.CompletedProcess:
    proc = subprocess.run([*MONACA, *args], capture_output=True, text=True, timeout=300)
    if check:
        assert proc.returncode == 0, proc.stderr
    return proc


def test_help_lists_subcommands() -> None:
    out = run("--help").stdout
    assert "inspect" in out


def test_inspect_synthetic_json() -> None:
    info = json.loads(run("inspect", "--json").stdout)
    assert info["file"] == "<synthetic>"
    assert info["fps"] == 120.0
    assert info["roles"]["left_wrist"] == "LeftHand"
    assert 1.5 < info["height"] < 1.9


def test_inspect_shared_clip(mocap_dir: Path) -> None:
    clip = mocap_dir / "cmu" / "iclone_cc" / "002_08.bvh"
    info = json.loads(run("inspect", str(clip), "--json").stdout)
    assert info["frames"] == 750 and info["joints"] == 100
    assert info["root_convention"] == "add"
    assert info["roles"]["hips"] == "CC_Base_Hip"
    text = run("inspect", str(clip)).stdout
    assert "CC_Base_L_Forearm" in text


def test_bad_file_is_a_clear_error_not_a_traceback(tmp_path: Path) -> None:
    bad = tmp_path / "bad.bvh"
    bad.write_text("HIERARCHY\nROOT Hips\n{\n OFFSET 0 0\n")
    proc = run("inspect", str(bad), check=False)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    assert f"{bad}:" in proc.stderr
    proc = run("inspect", str(tmp_path / "missing.bvh"), check=False)
    assert proc.returncode == 2 and "cannot open" in proc.stderr


def test_convert_reports_capture_defects(tmp_path: Path) -> None:
    """Issue 16: `monaca convert` says in one line what it found and did, and the schedule
    file lists the defect."""
    import numpy as np

    import monaca

    m = monaca.synthetic_clip(seconds=4.0)
    H = monaca.character_height(m.world_positions())
    tr = np.array(m.translations)
    tr[200, 0, 0] += 2 * H
    g = monaca.Motion.from_arrays(m.joint_names, m.parents, m.skeleton.offsets, m.fps, m.rotations,
                                  m.translated_joints, tr, m.skeleton.rotation_orders, m.convention)
    src = tmp_path / "glitch.bvh"
    monaca.write_bvh(g, src)
    proc = run("convert", str(src), "-o", str(tmp_path / "out.bvh"), "--schedule", str(tmp_path / "s.json"))
    lines = [ln for ln in proc.stdout.splitlines() if "capture defects" in ln]
    assert len(lines) == 1 and "1 spike frame repaired" in lines[0] and "spike 200" in lines[0], proc.stdout
    sched = json.loads((tmp_path / "s.json").read_text())
    assert sched["defects"] == [{"kind": "spike", "frames": [200, 200], "action": "repaired"}]
    assert sched["takes"] == [[0, m.num_frames - 1]]
