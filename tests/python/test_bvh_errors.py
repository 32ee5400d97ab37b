"""Bad BVH input (issue 2): every malformed variant raises the documented exception with the
file and a line number, and never crashes the interpreter."""

from __future__ import annotations

import os
import random
from pathlib import Path

import pytest

import monaca

GOOD = (Path(__file__).resolve().parents[1] / "data" / "two_joints.bvh").read_text()  # shared with fuzz/make_corpus.py


def variant(old: str, new: str, count: int = 1) -> str:
    assert old in GOOD, old
    return GOOD.replace(old, new, count)


# (id, text, line the error must point at, a word the message must contain). The line is the
# one holding the unexpected token (or the line after the last one, at the end of the file).
CASES = [
    ("empty file", "", 1, "empty"),
    ("only whitespace", "  \n\n\t\n", 4, "empty"),
    ("binary garbage", "\x00\x89PNG\r\n\x1a\n\xff\xfe garbage", 1, "HIERARCHY"),
    ("truncated header", GOOD[: GOOD.index("JOINT Spine")], 6, "ends inside joint"),
    ("missing ROOT", variant("ROOT Hips", "BONE Hips"), 2, "ROOT"),
    ("missing MOTION", GOOD[: GOOD.index("MOTION")], 16, "MOTION"),
    ("missing OFFSET", variant("  OFFSET 0 10 0\n", ""), 8, "OFFSET"),
    ("short OFFSET", variant("OFFSET 0 10 0", "OFFSET 0 10"), 9, "CHANNELS"),
    ("non-numeric OFFSET", variant("OFFSET 0 10 0", "OFFSET 0 ten 0"), 8, "number"),
    ("channel count larger than names", variant("CHANNELS 3 Zrotation", "CHANNELS 4 Zrotation"), 10, "channel"),
    ("channel count not a number", variant("CHANNELS 3", "CHANNELS three"), 9, "channel count"),
    ("channel count above 6", variant("CHANNELS 3", "CHANNELS 7"), 9, "channel count"),
    ("unknown channel name", variant("CHANNELS 3 Zrotation", "CHANNELS 3 Wrotation"), 9, "Wrotation"),
    ("repeated channel", variant("CHANNELS 3 Zrotation Xrotation Yrotation", "CHANNELS 3 Zrotation Zrotation Yrotation"), 9, "repeated"),
    ("two rotation channels", variant("CHANNELS 3 Zrotation Xrotation Yrotation", "CHANNELS 2 Zrotation Xrotation"), 9, "rotation channels"),
    ("duplicate joint names", variant("JOINT Spine", "JOINT Hips"), 6, "twice"),
    ("unbalanced braces: extra close", variant("}\nMOTION", "}\n}\nMOTION"), 16, "unbalanced"),
    ("unbalanced braces: missing close", variant("  }\n}\nMOTION", "  }\nMOTION"), 15, "'}'"),
    ("missing Frames", variant("Frames: 2\n", ""), 17, "Frames:"),
    ("zero frames", variant("Frames: 2", "Frames: 0"), 17, "at least one frame"),
    ("negative frames", variant("Frames: 2", "Frames: -3"), 17, "at least one frame"),
    ("fractional frames", variant("Frames: 2", "Frames: 2.5"), 17, "whole number"),
    ("zero frame time", variant("Frame Time: 0.0083333", "Frame Time: 0"), 18, "greater than 0"),
    ("negative frame time", variant("Frame Time: 0.0083333", "Frame Time: -0.01"), 18, "greater than 0"),
    ("non-numeric frame time", variant("Frame Time: 0.0083333", "Frame Time: fast"), 18, "seconds"),
    ("frame count larger than the data", variant("Frames: 2", "Frames: 5"), 21, "data ends after 2 frames"),
    ("fewer values than channels", variant("1 20 0 0 0 0 4 5 6", "1 20 0 0 0 0 4 5"), 20, "8 values"),
    ("more values than channels", variant("1 20 0 0 0 0 4 5 6", "1 20 0 0 0 0 4 5 6 7"), 20, "more than"),
    ("non-numeric value", variant("0 20 0 0 0 0 1 2 3", "0 20 0 0 0 0 1 two 3"), 19, "expected a number"),
    ("NaN value", variant("0 20 0 0 0 0 1 2 3", "0 20 0 nan 0 0 1 2 3"), 19, "not finite"),
    ("inf value", variant("1 20 0 0 0 0 4 5 6", "1 20 0 0 inf 0 4 5 6"), 20, "not finite"),
    ("NaN offset", variant("OFFSET 0 10 0", "OFFSET 0 nan 0"), 8, "not finite"),
    ("End Site without OFFSET", variant("      OFFSET 0 5 0\n", ""), 12, "OFFSET"),
]


@pytest.mark.parametrize("text,line,word", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_malformed_bvh_raises_parse_error_with_line(text: str, line: int, word: str) -> None:
    with pytest.raises(monaca.ParseError) as info:
        monaca.parse_bvh(text, "bad.bvh")
    err = info.value
    assert err.file == "bad.bvh"
    assert err.line == line, str(err)
    assert str(err).startswith(f"bad.bvh:{line}: "), str(err)
    assert word.lower() in str(err).lower(), str(err)
    assert isinstance(err, monaca.MonacaError) and isinstance(err, ValueError)


def test_there_are_at_least_twenty_variants() -> None:
    assert len(CASES) >= 20


def test_files_report_their_path(tmp_path) -> None:
    path = tmp_path / "broken.bvh"
    path.write_text(variant("Frames: 2", "Frames: 9"))
    with pytest.raises(monaca.ParseError, match=r"broken\.bvh:21:"):
        monaca.read_bvh(path)
    with pytest.raises(monaca.MonacaIOError, match="cannot open"):
        monaca.read_bvh(tmp_path / "absent.bvh")
    with pytest.raises(monaca.SettingsError, match="convention"):
        monaca.read_bvh(path, convention="sideways")


def test_random_corruptions_never_crash() -> None:
    """Bytes of a valid file flipped, deleted or duplicated at random: a Motion or a
    MonacaError, nothing else (the C++ fuzz target goes much further, issue 10)."""
    rng = random.Random(1234)
    raw = GOOD.encode()
    for _ in range(2000):
        data = bytearray(raw)
        for _ in range(rng.randint(1, 4)):
            op = rng.randrange(3)
            i = rng.randrange(len(data))
            if op == 0:
                data[i] = rng.randrange(256)
            elif op == 1:
                del data[i : i + rng.randint(1, 8)]
            else:
                data[i:i] = data[i : i + rng.randint(1, 8)]
        text = data.decode("latin-1")
        try:
            monaca.parse_bvh(text, "fuzz.bvh")
        except monaca.MonacaError:
            pass


def test_write_to_unwritable_place_leaves_nothing(tmp_path) -> None:
    m = monaca.parse_bvh(GOOD)
    target = tmp_path / "no" / "such" / "dir" / "x.bvh"
    with pytest.raises(monaca.MonacaIOError):
        monaca.write_bvh(m, target)
    assert not target.parent.exists()
    good = tmp_path / "x.bvh"
    monaca.write_bvh(m, good)
    assert os.listdir(tmp_path) == ["x.bvh"] or sorted(os.listdir(tmp_path)) == ["no", "x.bvh"]
