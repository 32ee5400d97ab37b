"""ConversionResult.analysis is a typed, read-only monaca.Analysis (issue 19): every field's
type, dtype and shape on a real conversion, the arrays as views of the core's storage, and
the stubs declaring the same types."""

from __future__ import annotations

import ast
import gc
from pathlib import Path
from typing import Dict, Tuple

import numpy as np
import pytest

import monaca
from monaca import _core

# A small real conversion: the 4 s synthetic clip (walk, crouch, jump, throw) with one root
# spike, so that every list (defects, extremes, fast motion) has items.
SPIKE = 200


@pytest.fixture(scope="module")
def result() -> monaca.ConversionResult:
    m = monaca.synthetic_clip(seconds=4.0)
    H = monaca.character_height(m.world_positions())
    tr = np.array(m.translations)
    tr[SPIKE, 0, 0] += 2 * H
    g = monaca.Motion.from_arrays(m.joint_names, m.parents, m.skeleton.offsets, m.fps, m.rotations,
                                  m.translated_joints, tr, m.skeleton.rotation_orders, m.convention)
    return monaca.convert(g, threads=1)


def _sizes(r: monaca.ConversionResult) -> Dict[str, int]:
    return {"frames": r.working.num_frames, "joints": len(r.working.joint_names), "keys": len(r.schedule.keyposes),
            "intervals": len(r.schedule.intervals), "drawings": len(r.schedule.drawings)}


# name: (dtype, shape in the sizes above; "n" any length)
ARRAYS: Dict[str, Tuple[type, Tuple[str, ...]]] = {
    "world": (np.float64, ("frames", "joints", "3")),
    "projected": (np.float64, ("frames", "joints", "2")),
    "interval_ends": (np.float64, ("intervals", "joints", "2")),
    "speed": (np.float64, ("frames",)),
    "filtered_speed": (np.float64, ("frames",)),
    "keyposes": (np.int32, ("keys",)),
    "automatic_keyposes": (np.int32, ("n",)),
    "fixed_keyposes": (np.int32, ("n",)),
    "fast": (np.bool_, ("intervals",)),
    "held": (np.bool_, ("intervals",)),
    "weights": (np.float64, ("intervals", "joints")),
    "twists": (np.float64, ("drawings", "2")),
}

# The stub's annotation of each array: numpy's shape type and dtype.
STUB_SHAPE = {"frames": "int", "joints": "int", "keys": "int", "intervals": "int", "drawings": "int", "n": "int",
              "2": "typing.Literal[2]", "3": "typing.Literal[3]"}

SCALARS = {"height": float, "first_usable_frame": int, "unreachable": int}

# name: element class (lists of bound objects)
OBJECT_LISTS = {"candidates": _core.KeyposeCandidate, "extremes": _core.Extreme, "defects": _core.Defect,
                "inbetweens": _core.InbetweenResult, "stages": _core.StageTime}


def test_analysis_is_the_bound_class(result: monaca.ConversionResult) -> None:
    an = result.analysis
    assert isinstance(an, monaca.Analysis) and type(an) is _core.Analysis
    with pytest.raises(TypeError):
        monaca.Analysis()  # made by convert() only
    with pytest.raises(AttributeError):
        an.height = 1.0  # type: ignore[misc]
    with pytest.raises(TypeError):
        an["speed"]  # type: ignore[index]  # no dict access: attributes only


def test_every_field_is_covered_here() -> None:
    public = {n for n in dir(_core.Analysis) if not n.startswith("_")}
    covered = set(ARRAYS) | set(SCALARS) | set(OBJECT_LISTS) | {
        "roles", "contacts", "keyposes_kind", "takes", "spikes", "holds", "fast_motion", "stage_seconds"}
    assert public == covered


@pytest.mark.parametrize("name", sorted(ARRAYS))
def test_array_dtype_and_shape(result: monaca.ConversionResult, name: str) -> None:
    dtype, shape = ARRAYS[name]
    sizes = _sizes(result)
    a = getattr(result.analysis, name)
    assert isinstance(a, np.ndarray) and a.dtype == dtype, (name, type(a), getattr(a, "dtype", None))
    assert a.ndim == len(shape), (name, a.shape)
    for got, want in zip(a.shape, shape):
        if want.isdigit():
            assert got == int(want), (name, a.shape)
        elif want != "n":
            assert got == sizes[want], (name, a.shape, sizes)
    assert not a.flags.writeable, name  # read-only: the core's result, shared by every access


def test_scalars_and_lists(result: monaca.ConversionResult) -> None:
    an, s = result.analysis, result.schedule
    sizes = _sizes(result)
    for name, t in SCALARS.items():
        assert type(getattr(an, name)) is t, name
    assert isinstance(an.roles, monaca.RoleMap)
    for name, cls in OBJECT_LISTS.items():
        items = getattr(an, name)
        assert isinstance(items, list) and items, name
        assert all(type(x) is cls for x in items), name
    assert len(an.inbetweens) == sizes["intervals"]
    assert isinstance(an.candidates[0].frame, int) and isinstance(an.candidates[0].strength, float)
    assert isinstance(an.candidates[0].selected, bool) and isinstance(an.candidates[0].rank, int)
    e = an.extremes[0]
    assert (type(e.frame), type(e.joint), type(e.apex), type(e.prominence), type(e.value), type(e.selected)) == (
        int, int, bool, float, float, bool)
    (d,) = an.defects
    assert (d.kind, d.frames, d.action) == ("spike", (SPIKE, SPIKE), "repaired")
    assert isinstance(d.joint, int) and isinstance(d.size, float)
    assert repr(d).startswith(f"Defect(kind='spike', frames=({SPIKE}, {SPIKE}), action='repaired', joint=")
    assert an.spikes == [(SPIKE, SPIKE)] and an.takes == [(0, sizes["frames"] - 1)] and an.holds == []
    # The same as the schedule writes.
    assert list(an.keyposes) == list(s.keyposes) and an.keyposes_kind == list(s.keyposes_kind)
    assert all(isinstance(k, str) for k in an.keyposes_kind)
    assert len(an.contacts) == 2
    assert all(isinstance(span, tuple) and len(span) == 2 and all(isinstance(f, int) for f in span)
               for foot in an.contacts for span in foot)
    assert any(an.contacts)
    # fast_motion: one per interval, None where the interval is not drawn as fast.
    assert len(an.fast_motion) == sizes["intervals"]
    fms = [(i, f) for i, f in enumerate(an.fast_motion) if f is not None]
    assert fms, "the synthetic throw is a fast interval"
    for i, f in fms:
        assert type(f) is _core.FastMotionResult and s.intervals[i].fast
        assert f.frames.dtype == np.int32 and f.frames.ndim == 1
        assert f.distances.dtype == np.float64 and f.distances.shape == (f.frames.size - 1,)
        assert f.obake.dtype == np.int32 and isinstance(f.omitted, tuple)
        assert [s.intervals[i].start + int(x) for x in f.frames[1:-1]] == list(s.intervals[i].inbetweens)
    for i, ib in enumerate(an.inbetweens):
        iv = s.intervals[i]
        assert ib.frames.dtype == np.int32 and ib.distances.dtype == np.float64
        assert ib.distances.shape == (ib.frames.size - 1,)
        if not iv.fast:
            assert [iv.start + int(x) for x in ib.frames[1:-1]] == list(iv.inbetweens)
    assert [t.stage for t in an.stages] == list(an.stage_seconds)
    assert all(isinstance(t.seconds, float) and t.seconds >= 0 for t in an.stages)
    assert all(isinstance(k, str) and isinstance(v, float) for k, v in an.stage_seconds.items())


def test_big_arrays_are_views_that_keep_the_result_alive() -> None:
    r = monaca.convert(monaca.synthetic_clip(seconds=2.0), threads=1)
    an = r.analysis
    for name in ("world", "projected", "interval_ends", "speed", "keyposes"):
        a, b = getattr(an, name), getattr(an, name)
        assert np.shares_memory(a, b), f"{name}: copied on access"
    proj, world = an.projected, an.world
    expect = float(np.abs(proj).sum()), float(np.abs(world).sum())
    del r, an
    gc.collect()
    assert (float(np.abs(proj).sum()), float(np.abs(world).sum())) == expect


def test_projected_goes_back_into_the_core_unchanged(result: monaca.ConversionResult) -> None:
    # The big arrays' owner is a capsule naming their C++ type, which frames_joints_arg takes
    # back in place instead of copying (bindings.hpp member_view); the answer is a copy's.
    an = result.analysis
    for name in ("world", "projected", "interval_ends"):
        assert type(getattr(an, name).base).__name__ == "PyCapsule", name
    got = monaca.analysis.speed_distribution(an.projected, fps=result.working.fps)
    want = monaca.analysis.speed_distribution(np.array(an.projected), fps=result.working.fps)
    np.testing.assert_array_equal(got, want)


def _stub_classes() -> Dict[str, Dict[str, str]]:
    stub = Path(monaca.__file__).with_name("_core.pyi")
    tree = ast.parse(stub.read_text())
    out: Dict[str, Dict[str, str]] = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            props = {}
            for item in node.body:
                if isinstance(item, ast.FunctionDef) and item.returns is not None:
                    props[item.name] = ast.unparse(item.returns)
            out[node.name] = props
    return out


def test_the_stubs_declare_every_field() -> None:
    classes = _stub_classes()
    for cls in ("Analysis", "KeyposeCandidate", "Extreme", "Defect", "FastMotionResult", "StageTime", "InbetweenResult"):
        assert cls in classes, f"_core.pyi lacks {cls}: run scripts/make_stubs.sh"
        public = {n for n in dir(getattr(_core, cls)) if not n.startswith("_")}
        assert public <= set(classes[cls]), (cls, sorted(public - set(classes[cls])))
        assert not any("Any" in t for t in classes[cls].values()), (cls, classes[cls])
    an = classes["Analysis"]
    for name, (dtype, shape) in ARRAYS.items():
        want = (f"numpy.ndarray[tuple[{', '.join(STUB_SHAPE[d] for d in shape)}], "
                f"numpy.dtype[numpy.{np.dtype(dtype).type.__name__}]]")
        assert an[name] == want, (name, an[name], want)
    assert an["height"] == "float" and an["roles"] == "RoleMap"
    for name, item in OBJECT_LISTS.items():
        assert an[name] == f"list[{item.__name__}]", (name, an[name])
    assert an["fast_motion"] == "list[FastMotionResult | None]"
    assert an["contacts"] == "list[list[tuple[int, int]]]"
    assert an["takes"] == an["spikes"] == an["holds"] == "list[tuple[int, int]]"
    assert an["keyposes_kind"] == "list[str]" and an["stage_seconds"] == "dict[str, float]"


def test_conversion_result_declares_the_class() -> None:
    import typing

    hints = typing.get_type_hints(monaca.ConversionResult)
    assert hints["analysis"] is monaca.Analysis
