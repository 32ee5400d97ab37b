"""`monaca convert -o OUT` and `monaca batch --format` pick the writer by the format (issue 18).

Real subprocesses, as a user or a pipeline runs them. Each output is read back by a reader
of its own format (monaca's BVH reader, pygltflib, pxr); an unknown extension is an error
that lists the formats and writes nothing; the schedule and the output are written both or
neither.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pygltflib
import pytest
from pxr import Usd

import monaca
from monaca import batch, writers
from monaca.synthetic import write_synthetic_bvh

MONACA = [sys.executable, "-m", "monaca.cli"]


def run(*args: str, check: bool = True) -> subprocess.CompletedProcess:
    proc = subprocess.run([*MONACA, *args], capture_output=True, text=True, timeout=300)
    if check:
        assert proc.returncode == 0, proc.stderr
    return proc


@pytest.fixture(scope="module")
def clip(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("in") / "walk.bvh"
    write_synthetic_bvh(path, seconds=2.0)
    return path


def drawing_count(schedule: Path) -> int:
    return len(monaca.read_schedule(schedule).drawings)


@pytest.mark.parametrize("name", ["out.bvh", "out.glb", "OUT.GLB", "out.gltf", "out.usda", "out.usdc"])
def test_convert_writes_the_format_of_the_extension(clip: Path, tmp_path: Path, name: str) -> None:
    out = tmp_path / name
    text = run("convert", str(clip), "-o", str(out)).stdout
    sched = out.with_suffix(".json")
    assert f"wrote {out} and {sched}" in text
    n = drawing_count(sched)
    ext = out.suffix.lower()
    if ext == ".bvh":
        assert monaca.read_bvh(out).num_frames == monaca.read_schedule(sched).num_out_frames
    elif ext in (".glb", ".gltf"):
        if ext == ".glb":  # the old behaviour wrote BVH text into out.glb
            assert out.read_bytes()[:4] == b"glTF"
        else:
            assert out.read_text().lstrip().startswith("{")
        g = pygltflib.GLTF2().load(str(out))
        assert {s.interpolation for s in g.animations[0].samplers} == {"STEP"}
        assert len(g.animations[0].extras["monaca"]["drawings"]["role"]) == n
    else:
        stage = Usd.Stage.Open(str(out))
        assert stage.GetRootLayer().GetFileFormat().formatId == ext[1:]
        anim = stage.GetPrimAtPath("/MoNACA/Character/Animation")
        assert len(anim.GetAttribute("rotations").GetTimeSamples()) == n
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted([out.name, sched.name])


def test_an_unknown_extension_lists_the_formats_and_writes_nothing(clip: Path, tmp_path: Path) -> None:
    for name in ("out.fbx", "out"):
        proc = run("convert", str(clip), "-o", str(tmp_path / name), check=False)
        assert proc.returncode == 2 and "Traceback" not in proc.stderr
        assert ".bvh, .glb, .gltf, .usda, .usdc" in proc.stderr, proc.stderr
    assert list(tmp_path.iterdir()) == []
    assert ".glb" in run("convert", "--help").stdout


def test_a_failed_output_takes_the_schedule_with_it(clip: Path, tmp_path: Path) -> None:
    out = tmp_path / "taken.glb"
    out.mkdir()  # a folder where the file should go: the rename fails
    sched = tmp_path / "s.json"
    proc = run("convert", str(clip), "-o", str(out), "--schedule", str(sched), check=False)
    assert proc.returncode == 2 and "taken.glb" in proc.stderr and "Traceback" not in proc.stderr
    assert not sched.exists() and out.is_dir() and list(out.iterdir()) == []
    assert sorted(p.name for p in tmp_path.iterdir()) == ["taken.glb"]  # no temporary file left


def test_format_of_and_check_format() -> None:
    assert writers.format_of("a/b.GlTf") == "gltf" and writers.format_of("x.usdc") == "usdc"
    with pytest.raises(monaca.SettingsError, match=r"\.bvh, \.glb, \.gltf, \.usda, \.usdc"):
        writers.format_of("x.usd")
    with pytest.raises(monaca.SettingsError, match="bvh, glb, gltf, usda, usdc"):
        writers.check_format("fbx")


@pytest.mark.parametrize("fmt", ["glb", "usdc"])
def test_batch_writes_the_format_and_skips_up_to_date_clips(clip: Path, tmp_path: Path, fmt: str) -> None:
    src, out = tmp_path / "in", tmp_path / "out"
    (src / "a").mkdir(parents=True)
    write_synthetic_bvh(src / "a" / "one.bvh", seconds=1.5)
    write_synthetic_bvh(src / "two.bvh", seconds=1.5, seed=1)
    proc = run("batch", str(src), "-o", str(out), "--format", fmt, "--workers", "2")
    assert "2 converted" in proc.stdout
    for rel in ("a/one.bvh", "two.bvh"):
        output, sched = batch.outputs_for(Path(rel), out, fmt)
        assert output.suffix == "." + fmt and output.is_file() and sched.is_file()
        n = drawing_count(sched)
        if fmt == "glb":
            g = pygltflib.GLTF2().load(str(output))
            assert len(g.animations[0].extras["monaca"]["drawings"]["role"]) == n
        else:
            stage = Usd.Stage.Open(str(output))
            anim = stage.GetPrimAtPath("/MoNACA/Character/Animation")
            assert len(anim.GetAttribute("rotations").GetTimeSamples()) == n
        assert not output.with_suffix(".bvh").exists()
    again = batch.convert_tree(src, out, workers=1, progress=False, format=fmt)
    assert [c.status for c in again.clips] == ["skipped", "skipped"]
    # Another format is another output: converted, not skipped.
    other = batch.convert_tree(src, out, workers=1, progress=False, format="bvh")
    assert [c.status for c in other.clips] == ["converted", "converted"]
    with pytest.raises(monaca.SettingsError, match="format"):
        batch.convert_tree(src, out, progress=False, format="fbx")


def test_a_gltf_input_converts_to_any_output(clip: Path, tmp_path: Path) -> None:
    """`monaca convert clip.glb -o OUT` reads the skinned animation (monaca.read_gltf) and
    writes any format; `inspect` reads it too. The input here is a glTF file of our own."""
    glb = tmp_path / "in.glb"
    run("convert", str(clip), "-o", str(glb))
    motion = monaca.read_gltf(glb)
    assert motion.fps == 24.0 and list(motion.joint_names) == list(monaca.read_bvh(clip).joint_names)
    out = tmp_path / "again.usda"
    text = run("convert", str(glb), "-o", str(out)).stdout
    assert f"{glb}: {motion.num_frames} frames at 24 fps" in text and out.is_file()
    info = json.loads(run("inspect", str(glb), "--json").stdout)
    assert info["frames"] == motion.num_frames and info["joints"] == motion.num_joints
    bad = tmp_path / "bad.gltf"
    bad.write_text('{"asset": {"version": "2.0"}}')
    proc = run("convert", str(bad), "-o", str(tmp_path / "x.bvh"), check=False)
    assert proc.returncode == 2 and "bad.gltf" in proc.stderr and "skins[0]" in proc.stderr
