#!/usr/bin/env bash
# The add-on and the FK oracle under Blender 4.2 LTS too (issue 8: "also Blender 4.2 LTS where
# the registry offers it"). Blender's bpy module pins its own numpy, so 4.2 gets a venv of its
# own (.venv-blender42) with the package built from this checkout.
#   scripts/test_blender42.sh --setup   only create the venv (bpy and the build tools, no monaca)
set -euo pipefail
cd "$(dirname "$0")/.."
venv=.venv-blender42
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
fi
py=$venv/bin/python
$py -m pip install -q --disable-pip-version-check "bpy==4.2.0" "numpy>=1.26,<2" pytest scipy \
  "scikit-build-core>=0.10" "pybind11>=2.12"
[ "${1:-}" = "--setup" ] && exit 0
# scripts/test.sh builds the extension's wheels once and passes their folder as
# MONACA_WHEEL_DIR: this venv then tests the same cp311 wheel the zip ships, not a rebuild.
wheel=""
[ -n "${MONACA_WHEEL_DIR:-}" ] && wheel="$(ls "$MONACA_WHEEL_DIR"/monaca-*-cp311-*.whl 2>/dev/null | head -1)"
if [ -n "$wheel" ]; then
  $py -m pip uninstall -q -y monaca >/dev/null 2>&1 || true
  $py -m pip install -q --disable-pip-version-check "$wheel"
else
  $py -m pip install -q --disable-pip-version-check --no-build-isolation --config-settings=build-dir=build/blender42 .
fi
MONACA_BPY_HARD_EXIT=1 MONACA_REQUIRE_BLENDER=1 $py -m pytest -q -p no:cacheprovider tests/blender/test_addon.py tests/blender/test_addon_install.py tests/blender/test_fk_vs_blender.py "$@"
