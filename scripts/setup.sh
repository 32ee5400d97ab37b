#!/usr/bin/env bash
# Sets up a fresh machine for MoNACA: Debian packages the C++ core needs, a virtual
# environment in .venv, and the package built from this checkout.
#   scripts/setup.sh          the package and its runtime dependencies
#   scripts/setup.sh --test   also the test oracles (scipy, splines, dtaidistance, bvhio, pygltflib,
#                             bpy) and the OpenUSD writer's usd-core
set -euo pipefail
cd "$(dirname "$0")/.."

extras=""
[ "${1:-}" = "--test" ] && extras="[test,blender,usd]"

apt_packages=(libglm-dev doctest-dev nlohmann-json3-dev)
# ccache: scripts/test.sh builds the same core for two Pythons and the C++ tests.
[ "${1:-}" = "--test" ] && apt_packages+=(ccache)
missing=()
for p in "${apt_packages[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
  sudo=""; [ "$(id -u)" -ne 0 ] && sudo="sudo"
  echo "setup: installing Debian packages: ${missing[*]}"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
fi

if [ "${1:-}" = "--test" ] && command -v ccache >/dev/null 2>&1; then
  export CMAKE_CXX_COMPILER_LAUNCHER=ccache CMAKE_C_COMPILER_LAUNCHER=ccache
fi

if [ ! -x .venv/bin/python ]; then
  echo "setup: creating .venv"
  python3 -m venv .venv
fi
py=.venv/bin/python
# The build backend is installed once into the venv so rebuilds reuse build/ (no isolation).
$py -m pip install -q --disable-pip-version-check "scikit-build-core>=0.10" "pybind11>=2.12" "numpy>=1.26,<2"
echo "setup: building and installing monaca${extras}"
$py -m pip install -q --disable-pip-version-check --no-build-isolation ".${extras}"
