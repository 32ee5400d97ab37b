#!/usr/bin/env bash
# The add-on under Blender 5.3.1 (issue 17): Blender 5.1-5.3 run Python 3.13, so 5.3 gets a
# venv of its own (.venv-blender53, Python 3.13 from pyenv) with bpy 5.3.1, the numpy it
# pins and this package built from this checkout. Lean on purpose: the add-on's tests only
# (the FK oracle and the rest of pytest run under 5.0.1 and 4.2).
#   scripts/test_blender53.sh --setup   only create the venv (bpy and the build tools, no monaca)
set -euo pipefail
cd "$(dirname "$0")/.."
venv=.venv-blender53
if [ ! -x "$venv/bin/python" ]; then
  py313=""
  if command -v pyenv >/dev/null 2>&1 && [ -x "$(pyenv root)/versions/3.13.0/bin/python3.13" ]; then
    py313="$(pyenv root)/versions/3.13.0/bin/python3.13"
  elif command -v python3.13 >/dev/null 2>&1; then
    py313="$(command -v python3.13)"
  else
    echo "test_blender53: Python 3.13 not found (pyenv 3.13.0 or python3.13 on PATH)" >&2
    exit 1
  fi
  "$py313" -m venv "$venv"
fi
py=$venv/bin/python
$py -m pip install -q --disable-pip-version-check "bpy==5.3.1" pytest \
  "scikit-build-core>=0.10" "pybind11>=2.12" auditwheel patchelf
[ "${1:-}" = "--setup" ] && exit 0
# scripts/test.sh builds the extension's wheels once and passes their folder as
# MONACA_WHEEL_DIR: this venv then tests the same cp313 wheel the zip ships, not a rebuild.
wheel=""
[ -n "${MONACA_WHEEL_DIR:-}" ] && wheel="$(ls "$MONACA_WHEEL_DIR"/monaca-*-cp313-*.whl 2>/dev/null | head -1)"
if [ -n "$wheel" ]; then
  $py -m pip uninstall -q -y monaca >/dev/null 2>&1 || true
  $py -m pip install -q --disable-pip-version-check "$wheel"
else
  $py -m pip install -q --disable-pip-version-check --no-build-isolation --config-settings=build-dir=build/blender53 .
fi
start=$(date +%s)
MONACA_BPY_HARD_EXIT=1 MONACA_REQUIRE_BLENDER=1 $py -m pytest -q -p no:cacheprovider \
  tests/blender/test_addon.py tests/blender/test_addon_install.py "$@"
echo "test_blender53: Blender 5.3.1 tests took $(( $(date +%s) - start )) s"
