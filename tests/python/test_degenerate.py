"""Degenerate motions through the whole pipeline (issue 10).

Every case gives a result whose schedule keeps its invariants (drawings tile the output, the
file validates and reads back the same, the stepped motion is finite) or a MonacaError of the
expected class whose message names what was wrong (the frame, the role, the setting). Each
case runs in a child interpreter with a 60 s limit, so a hang or a crash of the core fails
the case instead of the test run; the outcomes are tabulated in docs/bad-input.md.
"""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap

import pytest

TIMEOUT = 60  # seconds per case

PRELUDE = textwrap.dedent(
    '''
    import json
    import numpy as np
    import monaca

    BASE = monaca.synthetic_clip(seconds=2.0)  # 241 frames at 120 fps, 21 joints
    SK = BASE.skeleton
    NAMES = list(SK.joint_names)
    PARENTS = list(SK.parents)
    OFFSETS = np.array(SK.offsets, dtype=float)
    ROT = np.array(BASE.rotations, dtype=float)      # (F, J, 4) x, y, z, w
    TR = np.array(BASE.translations, dtype=float)    # (F, 1, 3): Hips

    def motion(names=NAMES, parents=PARENTS, offsets=OFFSETS, fps=120.0, rotations=ROT,
               translations=TR):
        return monaca.Motion.from_arrays(list(names), list(parents), np.asarray(offsets, float), fps,
                                         np.asarray(rotations, float), [0], np.asarray(translations, float))

    def without(drop):
        """The clip's skeleton without the joints whose name `drop` accepts (none is Hips)."""
        keep = [j for j, n in enumerate(NAMES) if not drop(n)]
        index = {j: i for i, j in enumerate(keep)}
        return motion(names=[NAMES[j] for j in keep],
                      parents=[index[PARENTS[j]] if PARENTS[j] >= 0 else -1 for j in keep],
                      offsets=OFFSETS[keep], rotations=ROT[:, keep])

    def bvh_text(m):
        import os, tempfile
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "m.bvh")
            monaca.write_bvh(m, path)
            with open(path) as f:
                return f.read()

    def parse_at_line(text, name, line):
        """parse_bvh, checking that a ParseError points at `line` (1-based) of `name`."""
        try:
            return monaca.parse_bvh(text, name)
        except monaca.ParseError as e:
            assert e.line == line and str(e).startswith(f"{name}:{line}: "), (e.line, line, str(e))
            raise

    def check(r):
        """The schedule invariants of spec section 6, from the outside."""
        s = r.schedule
        assert s.drawings, "no drawings"
        end = 0
        for i, d in enumerate(s.drawings):
            assert d.out_frame == end, f"drawing {i} starts at {d.out_frame}, expected {end}"
            assert d.hold >= 1, f"drawing {i} has hold {d.hold}"
            assert 0 <= d.source_frame < s.source.num_frames, f"drawing {i}: source frame {d.source_frame}"
            assert 0 <= d.interval < len(s.intervals)
            end = d.out_frame + d.hold
        assert s.drawings[0].role == "key" and s.drawings[-1].role == "key"
        assert s.drawings[-1].source_frame == s.keyposes[-1]
        assert s.num_out_frames == end == r.motion.num_frames
        assert list(s.keyposes) == sorted(set(s.keyposes)) and len(s.keyposes) == len(s.intervals) + 1
        assert s.cuts and s.cuts[0].out_start == 0 and s.cuts[-1].out_end == end
        for a, b in zip(s.cuts, s.cuts[1:]):
            assert a.out_end == b.out_start
        back = monaca.Schedule.from_json(s.to_json())  # to_json is validated by the core
        assert back == s, "the schedule file does not read back the same"
        assert np.isfinite(np.asarray(r.motion.world_positions())).all(), "non-finite output pose"
        return {"keyposes": list(s.keyposes),
                "drawings": [[d.source_frame, d.out_frame, d.hold, d.role] for d in s.drawings],
                "inbetweens": [list(iv.inbetweens) for iv in s.intervals],
                "notices": list(s.notices)}
    '''
)

RESULT = "result"

# (id, code whose last line is an expression, expected outcome). The expression is a
# ConversionResult (checked), another JSON-able value, or it raises. Expected: RESULT, or
# (error class name, words the message must contain).
CASES = [
    ("one frame", "monaca.convert(motion(rotations=ROT[:1], translations=TR[:1]))",
     ("InputError", ["1 frame", "at least two"])),
    ("two frames", "monaca.convert(motion(rotations=ROT[:2], translations=TR[:2]))", RESULT),
    ("three frames", "monaca.convert(motion(rotations=ROT[:3], translations=TR[:3]))", RESULT),
    ("perfectly still clip",
     "monaca.convert(motion(rotations=np.repeat(ROT[:1], 240, 0), translations=np.repeat(TR[:1], 240, 0)))",
     RESULT),
    ("constant speed (root translating uniformly, pose fixed)",
     "tr = np.repeat(TR[:1], 240, 0)\n"
     "tr[:, 0, 2] += np.arange(240) * (1.2 / 120.0)  # 1.2 m/s\n"
     "monaca.convert(motion(rotations=np.repeat(ROT[:1], 240, 0), translations=tr))",
     RESULT),
    ("key interval shorter than one koma (2 frames)",
     "monaca.convert(BASE, keyposes_frames=[0, 2, 120, 240])", RESULT),
    ("key interval shorter than one koma (1 frame)",
     "monaca.convert(BASE, keyposes_frames=[0, 1, 120, 240])", RESULT),
    ("skeleton without arms", "monaca.convert(without(lambda n: any(s in n for s in ('Shoulder', 'Arm', 'Hand'))))",
     ("RoleError", ["'left_wrist'", "not found", "joints: Hips"])),
    ("skeleton without hands", "monaca.convert(without(lambda n: 'Hand' in n))",
     ("RoleError", ["'left_wrist'", "not found"])),
    ("skeleton without a head", "monaca.convert(without(lambda n: n == 'Head'))",
     ("RoleError", ["'head'", "not found", "roles="])),
    ("skeleton without a head, Neck named as the head",
     "monaca.convert(without(lambda n: n == 'Head'), roles={'head': 'Neck'})", RESULT),
    ("skeleton without legs", "monaca.convert(without(lambda n: any(s in n for s in ('UpLeg', 'Leg', 'Foot', 'Toe'))))",
     ("RoleError", ["'left_ankle'", "not found"])),
    ("zero-length bones (hand, spine, head on their parents)",
     "off = OFFSETS.copy()\n"
     "for n in ('LeftHand', 'Spine1', 'Head', 'RightToeBase'):\n"
     "    off[NAMES.index(n)] = 0.0\n"
     "monaca.convert(motion(offsets=off))", RESULT),
    ("every joint at the same position",
     "monaca.convert(motion(offsets=np.zeros_like(OFFSETS), translations=np.zeros_like(TR)))",
     ("InputError", ["no height"])),
    ("huge coordinates (x 1e6): same schedule as the clip",
     "big = check(monaca.convert(motion(offsets=OFFSETS * 1e6, translations=TR * 1e6)))\n"
     "ref = check(monaca.convert(BASE))\n"
     "assert big['keyposes'] == ref['keyposes'] and big['drawings'] == ref['drawings'], (big, ref)\n"
     "big", RESULT),
    ("tiny coordinates (x 1e-6): same schedule as the clip",
     "small = check(monaca.convert(motion(offsets=OFFSETS * 1e-6, translations=TR * 1e-6)))\n"
     "ref = check(monaca.convert(BASE))\n"
     "assert small['keyposes'] == ref['keyposes'] and small['drawings'] == ref['drawings'], (small, ref)\n"
     "small", RESULT),
    ("NaN rotation in frame 37", "rot = ROT.copy(); rot[37, 5, 1] = np.nan\nmotion(rotations=rot)",
     ("InputError", ["frame 37", "'RightUpLeg'", "rotation is not finite"])),
    ("infinite translation in frame 12", "tr = TR.copy(); tr[12, 0, 2] = np.inf\nmotion(translations=tr)",
     ("InputError", ["frame 12", "'Hips'", "translation is not finite"])),
    ("NaN offset", "off = OFFSETS.copy(); off[3, 1] = np.nan\nmotion(offsets=off)",
     ("InputError", ["'LeftFoot'", "offset is not finite"])),
    ("NaN in frame 5 of BVH text",
     "lines = bvh_text(BASE).split('\\n')\n"
     "row = lines.index('MOTION') + 3 + 5  # 0-based index of frame 5's line\n"
     "values = lines[row].split(' '); values[7] = 'nan'; lines[row] = ' '.join(values)\n"
     "parse_at_line('\\n'.join(lines), 'nan.bvh', row + 1)", ("ParseError", ["frame 5", "value 8", "not finite"])),
    ("frame rate so low that 120 fps would need billions of frames",
     "monaca.convert(motion(fps=1e-9, rotations=ROT[:3], translations=TR[:3]))",
     ("InputError", ["frames at the working rate (120 fps)", "more than the supported 100000000 frame-joints"])),
    ("huge offsets (1e300) write and read back as BVH",
     "m = motion(offsets=OFFSETS * 1e300, rotations=ROT[:2], translations=TR[:2] * 1e300)\n"
     "back = monaca.parse_bvh(bvh_text(m), convention='replace')\n"
     "got, want = np.asarray(back.skeleton.offsets), np.asarray(m.skeleton.offsets)\n"
     "assert np.allclose(got, want, rtol=1e-12, atol=0), (got[:3], want[:3])\n"
     "True", RESULT),
    ("BVH header claiming 20 million frames over 2 frames of data",
     "text = bvh_text(motion(rotations=ROT[:2], translations=TR[:2])).replace('Frames: 2', 'Frames: 20000000')\n"
     "monaca.parse_bvh(text, 'claim.bvh')  # 20e6 frames x 21 joints: beyond the frames x joints budget",
     ("ParseError", ["claim.bvh", "20000000 frames", "more than the supported 100000000"])),
    ("BVH header claiming 4 million frames over 2 frames of data",
     "text = bvh_text(motion(rotations=ROT[:2], translations=TR[:2])).replace('Frames: 2', 'Frames: 4000000')\n"
     "monaca.parse_bvh(text, 'claim.bvh')  # 4e6 frames x 69 channels: 2.2 GB if reserved up front",
     ("ParseError", ["'Frames: 4000000'", "data ends after 2 frames"])),
    ("BVH joint name ending in '{' (write_bvh could not write it back)",
     "text = bvh_text(motion(rotations=ROT[:2], translations=TR[:2])).replace('JOINT Spine\\n', 'JOINT Spine{ {\\n', 1)\n"
     "monaca.parse_bvh(text, 'brace.bvh')", ("ParseError", ["brace.bvh:", "'Spine{' ends with '{'"])),
    ("schedule whose holds add up past the output limit",
     "s = json.loads(monaca.convert(BASE).schedule.to_json())\n"
     "s['drawings'][0]['hold'] += 2000000000 - s['drawings'][-1]['out_frame'] - 10\n"
     "monaca.Schedule.from_json(json.dumps(s), 'huge.json')",
     ("ParseError", ["huge.json:", "limit of the output length"])),
    # Bad settings: named, with the allowed range.
    ("koma 7", "monaca.convert(BASE, koma=7)", ("SettingsError", ["timing.koma", "7", "[1, 4]"])),
    ("fps_out 0", "monaca.convert(BASE, fps_out=0)", ("SettingsError", ["timing.fps_out", "[1, 240]"])),
    ("key pose outside the clip", "monaca.convert(BASE, keyposes_frames=[0, 100, 5000])",
     ("SettingsError", ["keyposes.frames", "5000", "outside"])),
    ("unknown setting", "monaca.Settings(timing__komma=2)", ("SettingsError", ["timing.komma", "unknown"])),
]

# Known failures, reported in issue 10 (docs/bad-input.md, "Open findings"). strict: the case
# starts passing when the core is fixed, and then this marker must go.
SLOW_KEYS = "key interval shorter than one koma on the 8 s clip, within 20 s (keyposes_frames=[0, 2, 500, 960])"
KNOWN: dict = {}
# The default conversion of this clip takes 0.2 s: 20 s is generous and keeps the known
# failure cheap.
TIMEOUTS = {SLOW_KEYS: 20}
CASES += [
    ("key interval shorter than one koma, inside a fast motion",
     "clip = motion(rotations=ROT_FULL[500:700], translations=TR_FULL[500:700])\n"
     "monaca.convert(clip, keyposes_frames=[0, 70, 72, 199])", RESULT),
    (SLOW_KEYS, "monaca.convert(FULL, keyposes_frames=[0, 2, 500, 960])", RESULT),
]

FULL_CLIP = (
    "FULL = monaca.synthetic_clip()  # the default 8 s clip, 961 frames\n"
    "ROT_FULL = np.array(FULL.rotations, dtype=float)\n"
    "TR_FULL = np.array(FULL.translations, dtype=float)\n"
)


def run_case(code: str, timeout: float = TIMEOUT) -> dict:
    body = code.strip().split("\n")
    needs_full = "FULL" in code
    script = PRELUDE + (FULL_CLIP if needs_full else "") + textwrap.dedent(
        """
        def _case():
        {body}
            return {last}

        try:
            _value = _case()
        except monaca.MonacaError as _e:
            print(json.dumps({{"error": type(_e).__name__, "message": str(_e)}}))
        else:
            if isinstance(_value, monaca.ConversionResult):
                _value = check(_value)
            elif isinstance(_value, monaca.Motion):
                _value = {{"frames": _value.num_frames}}
            print(json.dumps({{"result": _value}}))
        """
    ).format(body="\n".join("    " + line for line in body[:-1]) or "    pass", last=body[-1])
    try:
        proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        proc = None  # failed below, outside the handler, so the report is not the whole script
    if proc is None:
        pytest.fail(f"the case did not finish within {timeout} s (a hang or unbounded work)")
    if proc.returncode != 0:
        pytest.fail(f"the child interpreter failed (exit {proc.returncode}; negative = killed by a signal, "
                    f"i.e. a crash):\n{proc.stderr[-4000:]}")
    return json.loads(proc.stdout.strip().splitlines()[-1])


def _param(case):
    name, code, expected = case
    marks = [pytest.mark.xfail(strict=True, reason=KNOWN[name])] if name in KNOWN else []
    return pytest.param(code, expected, TIMEOUTS.get(name, TIMEOUT), id=name, marks=marks)


@pytest.mark.parametrize("code,expected,timeout", [_param(c) for c in CASES])
def test_degenerate_input(code: str, expected, timeout: float) -> None:
    out = run_case(code, timeout)
    if expected == RESULT:
        assert "result" in out, f"expected a result, got {out['error']}: {out['message']}"
    else:
        cls, words = expected
        assert "error" in out, f"expected {cls}, got a result: {str(out['result'])[:300]}"
        assert out["error"] == cls, f"expected {cls}, got {out['error']}: {out['message']}"
        for w in words:
            assert w in out["message"], f"{w!r} not in the message: {out['message']}"


def test_still_clip_needs_no_inbetweens() -> None:
    out = run_case("monaca.convert(motion(rotations=np.repeat(ROT[:1], 240, 0), "
                   "translations=np.repeat(TR[:1], 240, 0)))")["result"]
    assert out["keyposes"] == [0, 239]
    assert all(role == "key" for *_, role in out["drawings"]), out["drawings"]


def test_short_interval_is_kept_and_drawn_as_its_keys() -> None:
    out = run_case("monaca.convert(BASE, keyposes_frames=[0, 2, 120, 240])")["result"]
    assert out["keyposes"] == [0, 2, 120, 240]
    assert out["inbetweens"][0] == []
    assert [d[0] for d in out["drawings"][:2]] == [0, 2]
