"""Writes the seed corpora of the fuzz targets (issue 10), made by the project's own code.

    python fuzz/make_corpus.py OUT_DIR

OUT_DIR/bvh/       synthetic_clip() written by monaca.write_bvh at a few frame counts and
                   rates, plus small hand-written variants of the BVH syntax the reader
                   accepts (one-line braces, CRLF, several roots, fixed joints, '+' signs…).
OUT_DIR/schedule/  schedule files written by monaca.convert(...).schedule.to_json() for the
                   synthetic clip under a few settings, plus a minimal hand-written one.
OUT_DIR/gltf/      glTF assets of a short synthetic conversion from the glTF writer (.glb,
                   .gltf, and a .glb without the mesh), for the glTF reader (issue 18).

Seeds are kept small (tens of kB at most) so the fuzzers stay fast; libFuzzer grows the
corpus from them. The same arguments always give the same files.
"""

from __future__ import annotations

import os
import sys
import tempfile
from pathlib import Path

import monaca

SMALL = (Path(__file__).resolve().parents[1] / "tests" / "data" / "two_joints.bvh").read_text()  # shared with the BVH error tests

VARIANTS = {
    "small": SMALL,
    "crlf": SMALL.replace("\n", "\r\n"),
    "tabs_one_line_braces": SMALL.replace("ROOT Hips\n{", "ROOT Hips {").replace("  ", "\t"),
    "plus_signs_exponents": SMALL.replace("0 20 0 0 0 0 1 2 3", "+0 2e1 -0 0.0 0E0 0 1 +2 3.0e0"),
    "ntsc_30": SMALL.replace("0.0083333", "0.0333667"),
    "add_convention": SMALL.replace("OFFSET 0 0 0", "OFFSET 1 95 2"),
    "xyz_order": SMALL.replace("Zrotation Xrotation Yrotation", "Xrotation Yrotation Zrotation"),
    "fixed_joint": SMALL.replace("    CHANNELS 3 Zrotation Xrotation Yrotation\n", "    CHANNELS 0\n")
    .replace("0 20 0 0 0 0 1 2 3", "0 20 0 0 0 0").replace("1 20 0 0 0 0 4 5 6", "1 20 0 0 0 0"),
    "partial_position": SMALL.replace("CHANNELS 6 Xposition Yposition Zposition", "CHANNELS 4 Yposition")
    .replace("0 20 0 0 0 0 1 2 3", "20 0 0 0 1 2 3").replace("1 20 0 0 0 0 4 5 6", "21 0 0 0 4 5 6"),
    "two_roots": SMALL.replace("MOTION", "ROOT Prop\n{\n  OFFSET 1 0 0\n  CHANNELS 3 Xposition Yposition Zposition\n}\nMOTION")
    .replace("1 2 3\n", "1 2 3 7 8 9\n").replace("4 5 6\n", "4 5 6 7 8 9\n"),
    "blank_lines": SMALL.replace("MOTION\n", "\n\nMOTION\n\n").replace("0 20 0 0 0 0 1 2 3\n", "0 20 0 0 0 0 1 2 3\n\n   \n"),
    "spaced_name": SMALL.replace("JOINT Spine", "JOINT Bip01 Spine"),
    "one_frame": SMALL.replace("Frames: 2", "Frames: 1").replace("1 20 0 0 0 0 4 5 6\n", ""),
}

MINIMAL_SCHEDULE = """{
  "format": "monaca.schedule", "version": 1,
  "source": {"path": "x.bvh", "fps": 120.0, "num_frames": 13, "height": 1.7,
             "file_fps": 120.0, "file_frames": 13},
  "fps_out": 24, "method": "monaca",
  "keyposes": [0, 12],
  "intervals": [{"start": 0, "end": 12, "koma": 2, "inbetweens": [5], "fast": false,
                 "omitted": null, "obake": [], "spacing": "tsume"}],
  "drawings": [{"source_frame": 0, "out_frame": 0, "hold": 2, "role": "key", "interval": 0, "cut": 0},
               {"source_frame": 5, "out_frame": 2, "hold": 2, "role": "inbetween", "interval": 0, "cut": 0},
               {"source_frame": 12, "out_frame": 4, "hold": 2, "role": "key", "interval": 0, "cut": 0}],
  "cuts": [{"out_start": 0, "out_end": 6, "camera": {"position": [0, 1, 5], "target": [0, 1, 0],
            "up": [0, 1, 0], "fov_deg": 40}}],
  "settings": {}, "notices": ["a notice", 3]
}
"""


def bvh_text(motion) -> str:
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "clip.bvh")
        monaca.write_bvh(motion, path)
        with open(path, encoding="utf-8") as f:
            return f.read()


def write(path: str, text: str) -> None:
    with open(path, "w", encoding="utf-8", newline="") as f:
        f.write(text)


def main(out: str) -> int:
    bvh_dir = os.path.join(out, "bvh")
    sched_dir = os.path.join(out, "schedule")
    gltf_dir = os.path.join(out, "gltf")
    os.makedirs(bvh_dir, exist_ok=True)
    os.makedirs(sched_dir, exist_ok=True)
    os.makedirs(gltf_dir, exist_ok=True)

    clip = monaca.synthetic_clip()
    # A few frame counts of the project's own clip (frames spread over the whole script).
    for n in (1, 2, 3, 8):
        frames = [round(i * (clip.num_frames - 1) / max(n - 1, 1)) for i in range(n)]
        write(os.path.join(bvh_dir, f"synthetic_{n}f.bvh"), bvh_text(clip.select_frames(frames, clip.fps)))
    # Other rates, as files from 30 fps capture come.
    write(os.path.join(bvh_dir, "synthetic_30fps_6f.bvh"),
          bvh_text(monaca.synthetic_clip(seconds=0.2, fps=30.0, seed=1)))
    # Long enough (121 working frames) for the whole conversion to give several intervals.
    write(os.path.join(bvh_dir, "synthetic_30fps_31f.bvh"),
          bvh_text(monaca.synthetic_clip(seconds=1.0, fps=30.0, seed=4)))
    write(os.path.join(bvh_dir, "synthetic_120fps_13f.bvh"),
          bvh_text(monaca.synthetic_clip(seconds=0.1, fps=120.0, seed=2)))
    for name, text in VARIANTS.items():
        monaca.parse_bvh(text, name)  # every seed is valid input
        write(os.path.join(bvh_dir, f"hand_{name}.bvh"), text)

    # Schedules from the real pipeline.
    write(os.path.join(sched_dir, "synthetic_default.json"), monaca.convert(clip).schedule.to_json())
    write(os.path.join(sched_dir, "synthetic_koma2_ds.json"),
          monaca.convert(clip, koma=2, method="ds", keyposes=4).schedule.to_json())
    short = monaca.synthetic_clip(seconds=2.0, seed=3)
    write(os.path.join(sched_dir, "synthetic_2s_keys.json"),
          monaca.convert(short, keyposes_frames=[0, 100, 240]).schedule.to_json())
    monaca.Schedule.from_json(MINIMAL_SCHEDULE)
    write(os.path.join(sched_dir, "hand_minimal.json"), MINIMAL_SCHEDULE)

    # glTF assets written by the glTF writer: binary and JSON, with and without the mesh.
    from monaca.gltf import format_gltf

    small = monaca.convert(monaca.synthetic_clip(seconds=1.5, seed=5))
    for name, kw in (("small.glb", {}), ("small.gltf", {"binary": False}), ("bare.glb", {"mesh": False})):
        with open(os.path.join(gltf_dir, name), "wb") as f:
            f.write(format_gltf(small, **kw))

    for d in (bvh_dir, sched_dir, gltf_dir):
        files = sorted(os.listdir(d))
        size = sum(os.path.getsize(os.path.join(d, f)) for f in files)
        print(f"make_corpus: {len(files)} seeds, {size} bytes in {d}")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1]))
