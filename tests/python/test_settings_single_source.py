"""Issue 19: every scalar setting is declared once (cpp/src/settings.def) and reads the same
everywhere: the core's table, ``monaca convert --help``, the Python ``Settings``, the
Blender add-on's table (its properties are generated from it: tests/blender checks the
properties themselves), with the same default and range; and it round-trips through the
settings JSON. No setting is added here: the test walks the table."""

from __future__ import annotations

import importlib.util
import json
import re
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

import monaca
from monaca import _core, cli
from monaca.errors import SettingsError

INFOS = monaca.setting_infos()
ROOT = Path(__file__).resolve().parents[2]


def _other(info):
    """A value other than the default, inside the range."""
    d = info["default"]
    if info["type"] == "bool":
        return not d
    if info["type"] == "choice":
        return next(c for c in info["choices"] if c != d)
    if info["type"] == "int":
        return d + 1 if d < info["max"] else d - 1
    x = d + (info["max"] - d) / 3.0
    return x if x != d else d - (d - info["min"]) / 3.0


def _kw(name: str) -> str:
    return name.replace(".", "__")


def test_the_table_is_every_scalar_of_the_settings_json_once():
    names = [i["name"] for i in INFOS]
    assert len(names) == len(set(names))
    data = json.loads(_core.normalize_settings("{}"))
    scalars = set()
    for group, value in data.items():
        if isinstance(value, dict):
            scalars |= {f"{group}.{k}" for k, v in value.items() if isinstance(v, (bool, int, float, str))}
        elif isinstance(value, (bool, int, float, str)):
            scalars.add(group)
    scalars.discard("face.joint")  # a joint's name, not a setting with a range
    assert scalars == set(names)
    for i in INFOS:
        assert i["section"], i["name"]  # every row says where the paper or spec describes it
        if i["type"] in ("float", "int"):
            assert i["min"] <= i["default"] <= i["max"], i["name"]
        if i["type"] == "choice":
            assert i["default"] in i["choices"], i["name"]


def test_every_setting_is_an_option_of_convert_with_its_default_and_range():
    params = {p.name: p for p in cli.convert.params}
    text = CliRunner().invoke(cli.main, ["convert", "--help"], terminal_width=200).output
    for info in INFOS:
        p = params["s_" + _kw(info["name"])]
        assert any(o.lstrip("-").replace("no-", "", 1) in text for o in p.opts), info["name"]
        m = re.search(r"\[default: ([^;\]\s]+)(?: [^;\]]+)?(?:; range (\S+)\.\.([^;\]]+))?", p.help)
        assert m, (info["name"], p.help)
        shown, lo, hi = m.groups()
        if info["type"] == "bool":
            assert shown == ("on" if info["default"] else "off"), info["name"]
        elif info["type"] == "choice":
            assert shown == info["default"] and set(p.type.choices) == set(info["choices"]), info["name"]
        else:
            assert float(shown) == pytest.approx(info["default"], rel=1e-5), info["name"]
            assert (float(lo), float(hi)) == pytest.approx((info["min"], info["max"]), rel=1e-5), info["name"]


@pytest.mark.parametrize("info", INFOS, ids=[i["name"] for i in INFOS])
def test_every_setting_in_python_settings_and_json(info):
    name = info["name"]
    s = monaca.Settings()
    assert s[name] == pytest.approx(info["default"]) if info["type"] == "float" else s[name] == info["default"]
    other = _other(info)
    t = s.copy(**{_kw(name): other})
    assert t[name] == other
    back = monaca.Settings(json.loads(t.to_json()))  # the JSON round trip, exact
    assert back[name] == other
    assert back.to_json() == t.to_json()
    if info["type"] in ("float", "int"):
        above = info["max"] + (1 if info["type"] == "int" else max(1.0, abs(info["max"])))
        with pytest.raises(SettingsError, match=re.escape(name) + r": value .* outside the allowed range"):
            s.copy(**{_kw(name): int(above) if info["type"] == "int" else above})


def test_every_setting_in_the_blender_table():
    spec = importlib.util.spec_from_file_location(
        "_monaca_blender_settings_table_ss", ROOT / "hosts" / "blender" / "monaca_blender" / "settings_table.py")
    st = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = st  # its dataclass looks its module up
    spec.loader.exec_module(st)
    table, origin = st.core_table(monaca)
    assert origin == "core"
    by = st.by_name(table)
    assert list(by) == [i["name"] for i in INFOS]
    for info in INFOS:
        b = by[info["name"]]
        assert (b.type, b.min, b.max, tuple(b.choices), b.unit, b.section) == (
            info["type"], info["min"], info["max"], tuple(info["choices"]), info["unit"], info["section"])
        assert b.default == info["default"]


def _stage_classes():
    from monaca import analysis, defects, extremes, fast_motion, partition, pose_edit, schedule, view

    return [analysis.KeyposeSettings, analysis.ContactSettings, defects.DefectSettings, extremes.ExtremeSettings,
            view.ViewSettings, view.CutSettings, partition.InbetweenSettings, fast_motion.FastMotionSettings,
            schedule.TimingSettings, pose_edit.PoseEditSettings]


def test_the_stage_classes_are_the_table():
    """The per-stage Python settings (monaca.analysis.KeyposeSettings, …) are the table: every
    row but the conversion-wide ones is a field of exactly one class, with the table's
    default, its type and its range (validate() names the setting just outside it); the
    stubs list every field (the drift issue 19 found: a stage class defaulting to
    natural_cubic while the conversion used catmull_rom, fields no caller could set)."""
    table = {i["name"]: i for i in INFOS}
    stubs = (ROOT / "python" / "monaca" / "_core.pyi").read_text()
    seen = []
    for cls in _stage_classes():
        default = cls()
        for field in cls.field_names():
            name = cls.setting_name(field)
            info = table[name]
            seen.append(name)
            value = getattr(default, field)
            assert value == info["default"] and type(value).__name__ == {"choice": "str"}.get(info["type"], info["type"]), \
                (cls.__name__, field)
            assert re.search(rf"def {field}\(self\) -> {type(value).__name__}:", stubs), (cls.__name__, field)
            assert f"{field}: {type(value).__name__} = {value!r}" in cls.__init__.__doc__
            changed = default.replace(**{field: _other(info)})
            assert getattr(changed, field) == _other(info) and changed != default
            if info["type"] in ("float", "int"):
                step = 1 if info["type"] == "int" else max(abs(info["max"]), 1.0) * 1e-6
                for bad in (info["min"] - step, info["max"] + step):
                    bad = int(bad) if info["type"] == "int" else bad
                    with pytest.raises(SettingsError, match=re.escape(name)):
                        default.replace(**{field: bad}).validate()
    assert sorted(seen) == sorted(set(table) - {"analysis.fps", "method"})


def test_a_stage_class_names_a_wrong_field_or_value():
    """Keyword construction and replace() name the setting and what it expects; the objects
    compare, copy and pickle as the dataclasses they replace."""
    import copy
    import pickle

    from monaca.analysis import KeyposeSettings

    with pytest.raises(SettingsError, match=r"keyposes\.windw: is not a setting of keyposes \(expected one of count,"):
        KeyposeSettings(windw=1.0)
    with pytest.raises(SettingsError, match=r"keyposes\.window: expected a number, got str 'wide'"):
        KeyposeSettings(window="wide")
    with pytest.raises(SettingsError, match=r"keyposes\.count: expected an integer, got float 2\.5"):
        KeyposeSettings(count=2.5)
    with pytest.raises(SettingsError, match=r"keyposes\.tpose_guard: expected True or False, got int 1"):
        KeyposeSettings(tpose_guard=1)
    with pytest.raises(SettingsError, match=r"keyposes\.filter_edge: unknown value 'wrap'; expected one of 'reflect', 'nearest'"):
        KeyposeSettings(filter_edge="wrap")
    s = KeyposeSettings(window=2.0, tpose_guard=False)
    s.count = 4
    with pytest.raises(SettingsError, match=r"keyposes\.count: expected an integer"):
        s.count = "4"
    assert s.to_dict() == {**KeyposeSettings().to_dict(), "window": 2.0, "tpose_guard": False, "count": 4}
    assert pickle.loads(pickle.dumps(s)) == s and copy.deepcopy(s) == s and copy.copy(s) is not s
    assert s != KeyposeSettings() and s != s.to_dict()
    assert repr(s).startswith("KeyposeSettings(count=4, filter_sigma=0.05,")
    with pytest.raises(TypeError):
        hash(s)
