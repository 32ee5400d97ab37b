#!/usr/bin/env bash
# The whole C++ test suite under AddressSanitizer + UndefinedBehaviorSanitizer (issue 10).
# Configures build/asan with -DMONACA_SANITIZE=ON (clang-14 when it is installed, else the
# system gcc), builds monaca_tests, runs every cpp.* test with leak detection on, and exits
# non-zero on any failure or sanitizer report. The build takes the portable fallbacks
# (-DMONACA_SCALAR=ON: no SSE2 paths, two-word 128-bit sums), so CI compiles and tests them;
# scripts/test.sh tests the SIMD paths.
#   scripts/sanitize.sh            MONACA_JOBS=N sets the build and test parallelism (default 2)
set -euo pipefail
cd "$(dirname "$0")/.."

apt_packages=(libglm-dev doctest-dev nlohmann-json3-dev)
missing=()
for p in "${apt_packages[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
  sudo=""; [ "$(id -u)" -ne 0 ] && sudo="sudo"
  echo "sanitize: installing Debian packages: ${missing[*]}"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
fi

# With clang the directory is configured for the fuzz targets too (MONACA_BUILD_FUZZERS: the
# library gains libFuzzer's coverage instrumentation, which the sanitizer runtimes accept), so
# that scripts/fuzz.sh can build them on the same instrumented library (MONACA_FUZZ_BUILD).
if command -v clang++-14 >/dev/null 2>&1 && dpkg -s libclang-rt-14-dev >/dev/null 2>&1; then
  cc=clang-14; cxx=clang++-14; fuzzers=ON
else
  cc=gcc; cxx=g++; fuzzers=OFF
fi
generator=()
command -v ninja >/dev/null 2>&1 && generator=(-G Ninja)
build=build/asan
# -O1: the sanitizers' usual level; it keeps the instrumented build and the run short.
# No -DNDEBUG: assertions (GLM's index checks among them) stay on.
CC=$cc CXX=$cxx cmake -S . -B "$build" "${generator[@]}" \
  -DMONACA_SANITIZE=ON -DMONACA_SCALAR=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
  -DMONACA_BUILD_TESTS=ON -DMONACA_BUILD_FUZZERS=$fuzzers -DMONACA_BUILD_EXAMPLES=OFF -DMONACA_BUILD_PYTHON=OFF >/dev/null
echo "sanitize: building monaca_tests with $cxx (ASan + UBSan)"
start=$SECONDS
cmake --build "$build" --target monaca_tests -j"${MONACA_JOBS:-2}" >"$build/build.log" 2>&1 || {
  tail -50 "$build/build.log"; echo "sanitize: the build failed (log: $build/build.log)"; exit 1; }
echo "sanitize: built in $((SECONDS - start)) s"

# The consumer.find_package test installs and links the library into a separate project; it
# checks packaging, not code, and an instrumented archive cannot link there, so only the
# tests of monaca_tests (cpp.*) run here; scripts/test.sh runs the consumer check.
log="$build/ctest.log"
status=0
ASAN_OPTIONS=detect_leaks=1:halt_on_error=1:abort_on_error=0:detect_stack_use_after_return=1 \
UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  ctest --test-dir "$build" -R '^cpp\.' -j"${MONACA_JOBS:-2}" --output-on-failure --output-log "$log" || status=$?
# A report always fails its test (halt_on_error, -fno-sanitize-recover); the log is searched
# as well so that nothing printed by a sanitizer can pass unnoticed.
if grep -E -q "ERROR: (AddressSanitizer|LeakSanitizer)|runtime error:|UndefinedBehaviorSanitizer" "$log"; then
  grep -E -m 20 "ERROR: (AddressSanitizer|LeakSanitizer)|runtime error:|UndefinedBehaviorSanitizer" "$log"
  echo "sanitize: sanitizer reports found (log: $log)"
  exit 1
fi
if [ "$status" -ne 0 ]; then
  echo "sanitize: tests failed (log: $log)"
  exit "$status"
fi
echo "sanitize: every C++ test passed under ASan + UBSan with no reports"
