"""The frames × joints budget (BvhLimits::max_frame_joints = 1e8, about 7 GB to convert):
a header or a motion beyond it is refused up front with the numbers, before the memory is
taken — never an out-of-memory kill of the host."""

from __future__ import annotations

from pathlib import Path

import pytest

import monaca


def _header(joints: int, frames: int) -> str:
    lines = ["HIERARCHY", "ROOT Hips", "{", "  OFFSET 0 0 0", "  CHANNELS 3 Zrotation Xrotation Yrotation"]
    for j in range(1, joints):
        lines += [f"  JOINT J{j}", "  {", "    OFFSET 0 1 0", "    CHANNELS 0", "  }"]
    lines += ["}", "MOTION", f"Frames: {frames}", "Frame Time: 0.008333"]
    return "\n".join(lines) + "\n0 0 0\n"


def test_bvh_header_beyond_the_budget_names_the_line(tmp_path: Path) -> None:
    path = tmp_path / "huge.bvh"
    path.write_text(_header(200, 600_000))  # 1.2e8 frame-joints, one data line present
    with pytest.raises(monaca.ParseError, match=r"600000 frames × 200 joints .* more than the supported 100000000") as e:
        monaca.read_bvh(str(path))
    assert "huge.bvh" in str(e.value)


def test_bvh_header_within_the_budget_reads_to_the_data_error(tmp_path: Path) -> None:
    path = tmp_path / "ok.bvh"
    path.write_text(_header(200, 400_000))  # 8e7: allowed, then the data is missing
    with pytest.raises(monaca.ParseError, match=r"but the data ends after 1 frames"):
        monaca.read_bvh(str(path))


def test_convert_beyond_the_budget_at_the_working_rate() -> None:
    clip = monaca.synthetic_clip()
    J = clip.num_joints
    frames = 100_000_000 // (J * 12_000) + 2  # at 0.01 fps: 12,000 working frames per frame
    slow = clip.select_frames([k % clip.num_frames for k in range(frames)], 0.01)
    with pytest.raises(monaca.InputError, match=r"frames at the working rate \(120 fps\) × \d+ joints, more than"):
        monaca.convert(slow)
