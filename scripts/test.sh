#!/usr/bin/env bash
# Sets up a fresh machine and runs the whole test suite: the type check (mypy), the C++ tests
# and the installed-package consumer check (ctest), then the Python tests (pytest), Blender's
# included.
set -euo pipefail
cd "$(dirname "$0")/.."
# Each step's wall time, printed at the end: CI's budget is 20 minutes, and this says where it goes.
timings=()
step() {
  local name="$1" start=$SECONDS
  shift
  "$@"
  timings+=("$(printf '%5d s  %s' $((SECONDS - start)) "$name")")
}
trap 'if [ ${#timings[@]} -gt 0 ]; then echo "test.sh: time per step"; printf "  %s\n" "${timings[@]}"; fi' EXIT

step setup bash scripts/setup.sh --test
# The Blender venvs (bpy 5.3.1 and 4.2: hundreds of MB each to fetch and unpack) are set up
# while the core is type-checked, built and tested; "Blender … venv" below waits for them.
mkdir -p build
bash scripts/test_blender53.sh --setup >build/blender53-setup.log 2>&1 &
venv53=$!
bash scripts/test_blender42.sh --setup >build/blender42-setup.log 2>&1 &
venv42=$!
trap 'kill $venv53 $venv42 2>/dev/null || true' INT TERM
venv_ready() {
  wait "$1" || { cat "$2"; echo "test.sh: setting up the venv failed (log: $2)" >&2; return 1; }
}
# The core's sources compile alike for the package (cp311 above, cp313 below) and the C++
# tests: ccache (installed by setup.sh --test) compiles them once.
if command -v ccache >/dev/null 2>&1; then
  export CMAKE_CXX_COMPILER_LAUNCHER=ccache CMAKE_C_COMPILER_LAUNCHER=ccache
fi

# The package's annotations, strict ([tool.mypy] in pyproject.toml); any error fails the run.
step mypy .venv/bin/python -m mypy

generator=()
command -v ninja >/dev/null 2>&1 && generator=(-G Ninja)
cmake -S . -B build/cpp "${generator[@]}" -DMONACA_BUILD_TESTS=ON -DCMAKE_BUILD_TYPE=Release >/dev/null
step "C++ build" cmake --build build/cpp -j2
step ctest ctest --test-dir build/cpp --output-on-failure -j2
step sanitize bash scripts/sanitize.sh
# The fuzz targets on sanitize.sh's instrumented library (built with clang there).
if grep -q '^MONACA_BUILD_FUZZERS:BOOL=ON' build/asan/CMakeCache.txt; then
  MONACA_FUZZ_BUILD=build/asan step fuzz bash scripts/fuzz.sh 60
else
  step fuzz bash scripts/fuzz.sh 60
fi

# One extension zip for every Blender (issue 17): a cp311 wheel (Blender 4.2-5.0) and a cp313
# wheel (5.1-5.3, built in the 5.3.1 venv), manylinux-repaired; each Blender run installs it,
# and the 4.2 and 5.3 venvs test the same two wheels (MONACA_WHEEL_DIR), built once.
step "Blender 5.3 venv" venv_ready $venv53 build/blender53-setup.log
.venv/bin/python -m pip install -q --disable-pip-version-check auditwheel patchelf wheel
step "extension zip" .venv/bin/python hosts/blender/build_extension.py --python .venv/bin/python \
  --python .venv-blender53/bin/python --output-dir build/extension
MONACA_TEST_ZIP="$PWD/build/extension/$(ls build/extension | grep '^monaca_blender-.*\.zip$' | head -1)"
export MONACA_TEST_ZIP
MONACA_WHEEL_DIR="$PWD/build/blender-wheels"
export MONACA_WHEEL_DIR

# The Blender oracle must run, not be skipped, wherever this script runs (CI included). Two
# workers (pytest-xdist): the tests are independent, and most of them are CPU-bound. The 20
# slowest are listed, for the CI budget.
MONACA_REQUIRE_BLENDER=1 step pytest .venv/bin/python -m pytest -n 2 --durations=20 "$@"
# The add-on and the FK oracle under Blender 4.2 LTS as well (its own venv: bpy pins numpy).
step "Blender 4.2 venv" venv_ready $venv42 build/blender42-setup.log
step "Blender 4.2" bash scripts/test_blender42.sh
# The add-on under Blender 5.3.1 (Python 3.13, its own venv).
step "Blender 5.3" bash scripts/test_blender53.sh
