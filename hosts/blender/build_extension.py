"""Builds the Blender extension zip: ``dist/monaca_blender-<version>.zip``.

    .venv/bin/python hosts/blender/build_extension.py            # a wheel for this Python
    .venv/bin/python hosts/blender/build_extension.py \
        --python .venv/bin/python --python .venv-blender53/bin/python   # cp311 + cp313
    .venv/bin/python hosts/blender/build_extension.py --wheel W [--wheel W2]  # existing wheels
    .venv/bin/python hosts/blender/build_extension.py --no-wheel # use the environment's monaca

Steps: stage hosts/blender/monaca_blender/ (sources and blender_manifest.toml) under
build/blender-extension/, build one ``monaca`` wheel per ``--python`` from this checkout
(``pip wheel``, reusing each Python's incremental CMake build directory and the dev-install
lock), make each a manylinux wheel with ``auditwheel repair`` where auditwheel is installed
(``pip install auditwheel patchelf``; ``--no-manylinux`` keeps the plain ``linux_x86_64``
tag), list them in the manifest (``wheels``, ``platforms``), then pack the zip with
Blender's own extension builder (``blender_ext.py build`` from the installed ``bpy`` package
or a Blender found on PATH, which also validates the manifest); without one, a plain zip
with the same layout.

Blender picks the wheel for its own Python when it installs the zip: 4.2-5.0 run Python
3.11, 5.1-5.3 Python 3.13, so one zip with a cp311 and a cp313 wheel serves 4.2 LTS to 5.3.
Blender 4.2.0 does not match Python tags (its wheel filter has a TODO for it): of two wheels
of one version it installs the one whose file name sorts last, which is cp313. So every wheel
but the cp311 one gets the build tag ``0`` (``wheel tags --build 0``), which sorts before
``cp311``; 5.0 and later filter by Python tag first and are unaffected.
The zip is marked for the platforms its wheels were built for (here: linux-x64); wheels for
other platforms are built on those platforms and passed with ``--wheel`` (hosts/blender/
README.md).

Install in Blender: Edit > Preferences > Get Extensions > Install from Disk…, or
``blender --command extension install-file -r user_default -e dist/monaca_blender-<version>.zip``.

The add-on's settings properties come from the core's table: the staged add-on gets a
``settings_generated.py`` written from ``setting_infos()`` of the first bundled wheel (read
with a Python that can import it; with ``--no-wheel``, of this Python's ``monaca``), so
the panel is laid out by the same table before the package is imported.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import glob
import os
import re
import shutil
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path
from typing import List, Optional, Sequence

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
PACKAGE = HERE / "monaca_blender"
STAGE = ROOT / "build" / "blender-extension"
WHEELS = ROOT / "build" / "blender-wheels"


def manifest_version(text: str) -> str:
    m = re.search(r'^version\s*=\s*"([^"]+)"', text, re.M)
    if not m:
        raise SystemExit("blender_manifest.toml has no version")
    return m.group(1)


@contextlib.contextmanager
def build_lock():
    """The lock scripts/dev-install.sh holds, so a wheel build and a dev install never share
    the CMake build directory at the same time."""
    (ROOT / "build").mkdir(exist_ok=True)
    with open(ROOT / "build" / ".dev-install.lock", "w") as fh:
        try:
            import fcntl  # noqa: PLC0415

            fcntl.flock(fh, fcntl.LOCK_EX)
        except ImportError:  # Windows: no lock
            pass
        yield


def build_wheel(python: str, out_dir: Path) -> Path:
    """``pip wheel`` of this checkout with ``python`` (its own build/<wheel tag> directory)."""
    tmp = out_dir / "raw"
    if tmp.exists():
        shutil.rmtree(tmp)
    tmp.mkdir(parents=True)
    with build_lock():
        subprocess.run([python, "-m", "pip", "wheel", "-q", "--disable-pip-version-check",
                        "--no-deps", "--no-build-isolation", "-w", str(tmp), str(ROOT)],
                       check=True)
    wheels = sorted(tmp.glob("monaca-*.whl"))
    if len(wheels) != 1:
        raise SystemExit(f"expected one monaca wheel in {tmp}, found {wheels}")
    return wheels[0]


def auditwheel_command(pythons: Sequence[str]) -> Optional[List[str]]:
    """How to run auditwheel: a Python that has it installed, else one on PATH."""
    for py in pythons:
        r = subprocess.run([py, "-c", "import auditwheel"], capture_output=True)
        if r.returncode == 0:
            return [py, "-m", "auditwheel"]
    exe = shutil.which("auditwheel")
    return [exe] if exe else None


def repair_manylinux(wheel: Path, auditwheel: List[str], out_dir: Path) -> Path:
    """``auditwheel repair``: the manylinux tag the wheel's symbols allow (the core needs only
    the C and C++ runtimes, so nothing is grafted in)."""
    env = dict(os.environ)
    # patchelf from PyPI installs its binary beside the Python that has it
    env["PATH"] = os.pathsep.join([str(Path(auditwheel[0]).parent), env.get("PATH", "")])
    before = set(out_dir.glob("*.whl"))
    r = subprocess.run(auditwheel + ["repair", "-w", str(out_dir), str(wheel)],
                       capture_output=True, text=True, env=env)
    if r.returncode != 0:
        raise SystemExit(f"auditwheel repair {wheel.name} failed:\n{r.stdout}{r.stderr}")
    new = sorted(set(out_dir.glob("*.whl")) - before)
    if len(new) != 1:
        raise SystemExit(f"auditwheel repair of {wheel.name} made {new}")
    return new[0]


def build_wheels(pythons: Sequence[str], manylinux: bool) -> List[Path]:
    if WHEELS.exists():
        shutil.rmtree(WHEELS)
    WHEELS.mkdir(parents=True)
    audit = auditwheel_command(pythons) if manylinux and sys.platform.startswith("linux") else None
    if manylinux and sys.platform.startswith("linux") and audit is None:
        print("build_extension: auditwheel not found (pip install auditwheel patchelf); "
              "bundling plain linux wheels", file=sys.stderr)
    out = []
    for py in pythons:
        raw = build_wheel(py, WHEELS)
        if audit is not None:
            whl = repair_manylinux(raw, audit, WHEELS)
        else:
            whl = WHEELS / raw.name
            shutil.move(str(raw), whl)
        out.append(whl)
    shutil.rmtree(WHEELS / "raw", ignore_errors=True)
    tags = [python_tag(w) for w in out]
    if len(set(tags)) != len(tags):
        raise SystemExit(f"two wheels for the same Python: {[w.name for w in out]}")
    return out


def for_blender42(wheels: Sequence[Path], pythons: Sequence[str]) -> List[Path]:
    """The wheels with build tag ``0`` on every one that is not cp311 (and has no build tag),
    when a cp311 wheel is among them, so that Blender 4.2.0 installs the cp311 one (module
    docstring). Wheels outside build/blender-wheels are copied there first, not changed."""
    if not any(python_tag(w) == "cp311" for w in wheels):
        return list(wheels)
    todo = [w for w in wheels if python_tag(w) != "cp311" and len(w.stem.split("-")) == 5]
    if not todo:
        return list(wheels)
    tagger = wheel_tags_command(pythons)
    out = []
    for w in wheels:
        if w in todo:
            if w.parent.resolve() != WHEELS.resolve():
                WHEELS.mkdir(parents=True, exist_ok=True)
                w = Path(shutil.copy2(w, WHEELS / w.name))
            w = build_tag_zero(w, tagger)
        out.append(w)
    return out


def python_tag(wheel: Path) -> str:
    """``cp311`` of ``monaca-0.1.0[-0]-cp311-cp311-linux_x86_64.whl``."""
    return wheel.stem.split("-")[-3]


def wheel_tags_command(pythons: Sequence[str]) -> List[str]:
    """How to run the ``wheel`` package's ``tags`` command: a Python that has it."""
    for py in list(pythons) + [sys.executable]:
        if subprocess.run([py, "-c", "import wheel"], capture_output=True).returncode == 0:
            return [py, "-m", "wheel", "tags"]
    raise SystemExit("build_extension: the 'wheel' package is needed to give the cp313 wheel "
                     "its build tag for Blender 4.2 (pip install wheel)")


def build_tag_zero(wheel: Path, tagger: List[str]) -> Path:
    """The same wheel with build tag ``0`` (file name, WHEEL and RECORD rewritten)."""
    r = subprocess.run(tagger + ["--build", "0", "--remove", str(wheel)],
                       capture_output=True, text=True)
    tagged = wheel.with_name(r.stdout.strip().splitlines()[-1]) if r.stdout.strip() else None
    if r.returncode != 0 or tagged is None or not tagged.exists():
        raise SystemExit(f"wheel tags --build 0 {wheel.name} failed:\n{r.stdout}{r.stderr}")
    return tagged


def wheel_platforms(wheel: Path) -> List[str]:
    """Blender platform names for a wheel's platform tag (``linux_x86_64`` -> ``linux-x64``,
    ``manylinux_2_28_x86_64`` -> ``linux-x64``, ``win_amd64`` -> ``windows-x64``); [] for
    a pure wheel."""
    out = []
    for plat in wheel.stem.split("-")[-1].split("."):
        if plat == "any":
            return []
        head = plat.split("_", 1)[0]
        system = next((dst for src, dst in (("macosx", "macos"), ("manylinux", "linux"),
                                            ("musllinux", "linux"), ("linux", "linux"),
                                            ("win", "windows")) if head.startswith(src)), head)
        machine = "x86_64" if plat.endswith("x86_64") else plat.rsplit("_", 1)[-1]
        machines = {"x86_64": ["x64"], "amd64": ["x64"], "aarch64": ["arm64"],
                    "arm64": ["arm64"], "universal2": ["x64", "arm64"]}.get(machine, [machine])
        out += [f"{system}-{m}" for m in machines]
    return sorted(set(out))


_INFOS = "import json, monaca; print(json.dumps(monaca.setting_infos()))"


def setting_infos_of(wheels: Sequence[Path], pythons: Sequence[str]) -> list:
    """``monaca.setting_infos()`` of the first wheel, unpacked and imported by the first of
    ``pythons`` that can (a wheel holds a compiled module for one Python); without wheels,
    of the ``monaca`` this Python imports."""
    if not wheels:
        return json.loads(subprocess.run([sys.executable, "-c", _INFOS], check=True,
                                         capture_output=True, text=True).stdout)
    errors = []
    with tempfile.TemporaryDirectory() as tmp:
        with zipfile.ZipFile(wheels[0]) as zf:
            zf.extractall(tmp)
        env = dict(os.environ, PYTHONPATH=tmp)
        for py in list(pythons) + [sys.executable]:
            r = subprocess.run([py, "-I", "-c", f"import sys; sys.path.insert(0, {tmp!r}); " + _INFOS],
                               capture_output=True, text=True, env=env)
            if r.returncode == 0:
                return json.loads(r.stdout)
            errors.append(f"{py}: {r.stderr.strip().splitlines()[-1:] or r.returncode}")
    raise SystemExit(f"build_extension: no Python could import {wheels[0].name} to read its settings "
                     f"table ({'; '.join(map(str, errors))}); pass the Python it was built for with --python")


def stage(wheels: Sequence[Path], infos: list) -> Path:
    sys.path.insert(0, str(PACKAGE.parent))
    from monaca_blender import settings_table  # noqa: PLC0415 (bpy-free)

    if STAGE.exists():
        shutil.rmtree(STAGE)
    dst = STAGE / "monaca_blender"
    shutil.copytree(PACKAGE, dst, ignore=shutil.ignore_patterns("__pycache__", "*.pyc", "wheels",
                                                                "settings_generated.py"))
    (dst / "settings_generated.py").write_text(settings_table.module_text(infos))
    manifest = (dst / "blender_manifest.toml").read_text()
    if wheels:
        (dst / "wheels").mkdir()
        plats: List[str] = []
        for w in wheels:
            shutil.copy2(w, dst / "wheels" / w.name)
            plats += wheel_platforms(w)
        extra = "wheels = [\n" + "".join(f'  "./wheels/{w.name}",\n' for w in wheels) + "]\n"
        if plats:
            extra += "platforms = [" + ", ".join(f'"{p}"' for p in sorted(set(plats))) + "]\n"
        manifest = manifest.replace("\n[build]", "\n" + extra + "\n[build]", 1)
        (dst / "blender_manifest.toml").write_text(manifest)
    return dst


def blender_ext_script() -> Optional[Path]:
    """Blender's extension builder: from the installed bpy module, else a blender on PATH."""
    try:
        import importlib.util  # noqa: PLC0415

        spec = importlib.util.find_spec("bpy")
        if spec is not None and spec.origin:
            base = Path(spec.origin).parent
            hits = sorted(base.glob("*/scripts/addons_core/bl_pkg/cli/blender_ext.py"))
            if hits:
                return hits[-1]
    except Exception:
        pass
    blender = shutil.which("blender")
    if blender:
        hits = glob.glob(str(Path(blender).resolve().parent / "*" / "scripts" / "addons_core"
                             / "bl_pkg" / "cli" / "blender_ext.py"))
        if hits:
            return Path(sorted(hits)[-1])
    return None


def pack(src: Path, out: Path, python: str) -> Path:
    out.parent.mkdir(parents=True, exist_ok=True)
    if out.exists():
        out.unlink()
    script = blender_ext_script()
    if script is not None:
        subprocess.run([python, str(script), "build", "--source-dir", str(src),
                        "--output-filepath", str(out)], check=True, stdout=subprocess.DEVNULL)
        return out
    print("build_extension: Blender's blender_ext.py not found; writing the zip directly",
          file=sys.stderr)
    with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as zf:
        for p in sorted(src.rglob("*")):
            if p.is_file() and "__pycache__" not in p.parts:
                zf.write(p, p.relative_to(src).as_posix())
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--wheel", type=Path, action="append",
                   help="bundle this monaca wheel instead of building one (repeatable)")
    g.add_argument("--no-wheel", action="store_true",
                   help="bundle no wheel: the add-on uses a monaca importable by Blender")
    ap.add_argument("--output-dir", type=Path, default=ROOT / "dist")
    ap.add_argument("--python", action="append",
                    help="a Python that builds a wheel (repeatable; default: this one)")
    ap.add_argument("--no-manylinux", action="store_true",
                    help="keep the plain linux_x86_64 wheels (no auditwheel repair)")
    args = ap.parse_args(argv)

    version = manifest_version((PACKAGE / "blender_manifest.toml").read_text())
    wheels: List[Path] = []
    if args.wheel:
        wheels = [w.resolve() for w in args.wheel]
    elif not args.no_wheel:
        wheels = build_wheels(args.python or [sys.executable], not args.no_manylinux)
    wheels = for_blender42(wheels, args.python or [sys.executable])
    src = stage(wheels, setting_infos_of(wheels, args.python or [sys.executable]))
    out = pack(src, args.output_dir / f"monaca_blender-{version}.zip", sys.executable)
    with zipfile.ZipFile(out) as zf:
        names = zf.namelist()
    what = ", wheels " + ", ".join(w.name for w in wheels) if wheels else ", no wheel"
    print(f"{out}  ({len(names)} files{what})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
