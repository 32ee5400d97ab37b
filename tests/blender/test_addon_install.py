"""The extension zip through Blender's own extension system, headless (issues 8 and 17).

scripts/test.sh builds ONE zip with a cp311 and a cp313 ``monaca`` wheel
(hosts/blender/build_extension.py) and hands it to every Blender run as MONACA_TEST_ZIP: bpy
4.2.0 and 5.0.1 (Python 3.11) and 5.3.1 (Python 3.13) each install that same file. Without
MONACA_TEST_ZIP the test builds a zip itself (``--no-wheel``, fast: the add-on then uses the
environment's ``monaca``).

A fresh Python process with its own Blender user folder (BLENDER_USER_RESOURCES, so nothing
touches the developer's Blender) installs the zip with
``bpy.ops.extensions.package_install_files``, checks that the add-on is enabled, disables and
re-enables it twice through ``addon_utils`` (what the Preferences checkbox does), and, with
the environment's own ``monaca`` hidden when the zip bundles wheels (so the wheel Blender
installed for its Python is the one imported), imports a shared capture with the installed
copy's ``monaca.import_bvh`` (no rate typed: the scene stays at 24 fps) and converts it with
``monaca.convert``: the result lasts as long as the capture, within one output frame.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
import zipfile
from pathlib import Path

import pytest

pytestmark = pytest.mark.blender

ROOT = Path(__file__).resolve().parents[2]

SCRIPT = textwrap.dedent(r"""
    import importlib, importlib.machinery, importlib.util, json, os, sys
    zip_path, bvh, hide = sys.argv[1], sys.argv[2], sys.argv[3] == "1"
    if hide:  # the environment's monaca must not be the one the add-on finds
        env_dir = os.path.dirname(os.path.dirname(importlib.util.find_spec("monaca").origin))
        class HideEnvMonaca:
            def find_spec(self, name, path=None, target=None):
                if name != "monaca":
                    return None
                paths = [p for p in sys.path if os.path.realpath(p) != os.path.realpath(env_dir)]
                spec = importlib.machinery.PathFinder.find_spec(name, paths)
                if spec is None:
                    raise ModuleNotFoundError("monaca (the environment's copy is hidden)")
                return spec
        sys.meta_path.insert(0, HideEnvMonaca())
    import bpy, addon_utils
    out = {"python": list(sys.version_info[:2]), "blender": list(bpy.app.version)}
    r = bpy.ops.extensions.package_install_files(filepath=zip_path, repo="user_default",
                                                 enable_on_install=True)
    out["install"] = sorted(r)
    mod = "bl_ext.user_default.monaca_blender"
    def state():
        return [mod in bpy.context.preferences.addons, hasattr(bpy.types.Scene, "monaca"),
                hasattr(bpy.types, "MONACA_PT_main"), "convert" in dir(bpy.ops.monaca)]
    out["enabled"] = state()
    out["toggles"] = []
    for _ in range(2):
        addon_utils.disable(mod, default_set=True)
        out["toggles"].append(state())
        addon_utils.enable(mod, default_set=True)
        out["toggles"].append(state())
    pkg = importlib.import_module(mod)
    status = pkg.package_status()
    out["package"] = [status.ok, status.message, status.location]
    scene = bpy.context.scene
    out["scene_fps"] = scene.render.fps / scene.render.fps_base
    out["import"] = sorted(bpy.ops.monaca.import_bvh(filepath=bvh))
    arm = scene.monaca.character
    source = arm.animation_data.action
    out["recorded"] = source.get("monaca_source_fps")
    out["typed"] = scene.monaca.source_fps
    frames = int(source.frame_range[1] - source.frame_range[0]) + 1
    out["convert"] = sorted(bpy.ops.monaca.convert())
    out["actions"] = [source.name, arm.animation_data.action.name]
    sched = json.loads(scene.monaca.schedule_json)
    last = sched["drawings"][-1]
    out["duration"] = [frames, last["out_frame"], sched["fps_out"]]
    print("RESULT " + json.dumps(out))
""")


def _zip(tmp_path) -> Path:
    given = os.environ.get("MONACA_TEST_ZIP", "")
    if given:
        return Path(given)
    args = [sys.executable, str(ROOT / "hosts" / "blender" / "build_extension.py"),
            "--output-dir", str(tmp_path / "dist"), "--no-wheel"]
    subprocess.run(args, check=True, capture_output=True, text=True, timeout=600)
    zips = sorted((tmp_path / "dist").glob("monaca_blender-*.zip"))
    assert len(zips) == 1
    return zips[0]


def test_extension_zip_installs_and_converts(tmp_path, bpy_module, mocap_dir):
    import monaca

    zip_path = _zip(tmp_path)
    with zipfile.ZipFile(zip_path) as zf:
        wheels = [n for n in zf.namelist() if n.endswith(".whl")]
        manifest = zf.read(next(n for n in zf.namelist() if n.endswith("blender_manifest.toml"))).decode()
        generated = zf.read(next(n for n in zf.namelist() if n.endswith("settings_generated.py"))).decode()
    # The panel's table, written from the bundled package's own: every setting, none by hand.
    assert all(f"'{i['name']}'" in generated for i in monaca.setting_infos())
    if os.environ.get("MONACA_TEST_ZIP"):  # the zip scripts/test.sh builds: both Pythons
        tags = sorted(w.rsplit("/", 1)[-1].split("-")[-3] for w in wheels)
        assert tags == ["cp311", "cp313"], wheels
        assert all("manylinux" in w for w in wheels), wheels
        assert 'platforms = ["linux-x64"]' in manifest and 'blender_version_max = "5.4.0"' in manifest
    clip = mocap_dir / "cmu" / "cgspeed_mb" / "06_14.bvh"  # 480 frames at 120 fps
    script = tmp_path / "install.py"
    script.write_text(SCRIPT)
    env = dict(os.environ, BLENDER_USER_RESOURCES=str(tmp_path / "blender-user"))
    proc = subprocess.run([sys.executable, str(script), str(zip_path), str(clip),
                           "1" if wheels else "0"], env=env,
                          capture_output=True, text=True, timeout=600)
    lines = [l for l in proc.stdout.splitlines() if l.startswith("RESULT ")]
    assert proc.returncode == 0 and lines, proc.stdout[-2000:] + proc.stderr[-2000:]
    out = json.loads(lines[-1][len("RESULT "):])
    assert out["install"] == ["FINISHED"]
    assert out["enabled"] == [True, True, True, True]
    assert out["toggles"] == [[False, False, False, False], [True, True, True, True]] * 2
    ok, message, location = out["package"]
    assert ok, message
    if wheels:  # the wheel Blender installed for its own Python, not the environment's
        assert str(tmp_path / "blender-user") in location, location
    assert out["import"] == ["FINISHED"] and out["convert"] == ["FINISHED"]
    assert out["scene_fps"] == 24.0 and out["typed"] == 0.0 and out["recorded"] == 120.0
    assert out["actions"][1] == out["actions"][0] + ".monaca"
    frames, last_out, fps_out = out["duration"]
    ref = monaca.read_bvh(str(clip))
    assert frames == ref.num_frames
    # the last drawing (the last key) sits where the capture ends, within one output frame
    assert abs(last_out - (frames - 1) / 120.0 * fps_out) <= 1.0, out["duration"]
