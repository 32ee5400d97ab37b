#!/usr/bin/env bash
# Fuzzes the BVH, schedule and glTF readers with libFuzzer (issues 10, 18): builds the targets
# with clang into build/fuzz (ASan + UBSan + coverage), writes the seed corpora with the
# project's own code (fuzz/make_corpus.py), runs the three targets side by side for SECONDS
# (default 60) and prints how many inputs each executed. Exits non-zero when a target
# crashes, leaks, times out (-timeout=10 per input) or allocates past -rss_limit_mb=2048; the
# input that did it is kept as BUILD/artifacts/<target>-crash-… (BUILD: build/fuzz, or
# MONACA_FUZZ_BUILD; replay: BUILD/fuzz/<target> FILE).
#   scripts/fuzz.sh [SECONDS]      MONACA_JOBS=N sets the build parallelism (default 2)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
case "$seconds" in ''|*[!0-9]*) echo "usage: scripts/fuzz.sh [SECONDS]" >&2; exit 2;; esac

apt_packages=(clang-14 libclang-rt-14-dev libglm-dev nlohmann-json3-dev)
missing=()
for p in "${apt_packages[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
  sudo=""; [ "$(id -u)" -ne 0 ] && sudo="sudo"
  echo "fuzz: installing Debian packages: ${missing[*]}"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
fi
# The corpus generator runs the installed package (monaca.synthetic_clip, monaca.convert).
if ! .venv/bin/python -c "import monaca" >/dev/null 2>&1; then
  bash scripts/setup.sh
fi

# MONACA_FUZZ_BUILD=DIR: a build directory configured already with -DMONACA_BUILD_FUZZERS=ON
# and clang (scripts/sanitize.sh's build/asan is, so scripts/test.sh compiles the instrumented
# library once for both).
build="${MONACA_FUZZ_BUILD:-build/fuzz}"
if [ -n "${MONACA_FUZZ_BUILD:-}" ]; then
  grep -q '^MONACA_BUILD_FUZZERS:BOOL=ON' "$build/CMakeCache.txt" 2>/dev/null || {
    echo "fuzz: MONACA_FUZZ_BUILD=$build is not a build directory with MONACA_BUILD_FUZZERS=ON" >&2; exit 2; }
else
  generator=()
  command -v ninja >/dev/null 2>&1 && generator=(-G Ninja)
  # -O1 keeps the instrumented build short; no -DNDEBUG, so assertions stay on.
  CC=clang-14 CXX=clang++-14 cmake -S . -B "$build" "${generator[@]}" \
    -DMONACA_BUILD_FUZZERS=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
    -DMONACA_BUILD_TESTS=OFF -DMONACA_BUILD_EXAMPLES=OFF -DMONACA_BUILD_PYTHON=OFF >/dev/null
fi
echo "fuzz: building fuzz_bvh, fuzz_schedule and fuzz_gltf with clang-14 in $build"
mkdir -p "$build"
cmake --build "$build" --target fuzz_bvh fuzz_schedule fuzz_gltf -j"${MONACA_JOBS:-2}" >"$build/build.log" 2>&1 || {
  tail -50 "$build/build.log"; echo "fuzz: the build failed (log: $build/build.log)"; exit 1; }

seeds="$build/corpus/seeds"
rm -rf "$seeds"
.venv/bin/python fuzz/make_corpus.py "$seeds"

# The three targets run side by side (a machine of two cores gives each about two thirds of
# one for SECONDS), each printing its verdict into a file of its own.
run() {  # target, seed subdirectory, dictionary
  local target=$1 kind=$2 dict=$3
  local corpus="$build/corpus/$kind" log="$build/logs/$target.log" verdict="$build/logs/$target.verdict"
  mkdir -p "$corpus" "$build/logs" "$build/artifacts"
  local rc=0
  # -max_total_time ends the run; `timeout` only guards against a fuzzer that does not stop.
  timeout --kill-after=30 $((seconds + 300)) "$build/fuzz/$target" \
    -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -dict="$dict" \
    -print_final_stats=1 -artifact_prefix="$build/artifacts/$target-" \
    "$corpus" "$seeds/$kind" >"$log" 2>&1 || rc=$?
  local execs rate rss
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  rss=$(sed -n 's/^stat::peak_rss_mb: *//p' "$log" | tail -1)
  if [ "$rc" -ne 0 ]; then
    { grep -E -A 30 "ERROR: |runtime error:|fuzz_(bvh|schedule|gltf): " "$log" | head -60 || tail -40 "$log"
      echo "fuzz: $target FAILED (exit $rc) after ${execs:-?} executions; log: $log; input: $(ls -t "$build"/artifacts/"$target"-* 2>/dev/null | head -1)"
    } >"$verdict"
    return 1
  fi
  echo "fuzz: $target: ${execs:-?} executions in ${seconds} s (${rate:-?}/s, peak RSS ${rss:-?} MB), corpus $(ls "$corpus" | wc -l) inputs: no crash, leak or timeout" >"$verdict"
}
rm -f "$build"/logs/*.verdict
pids=()
run fuzz_bvh bvh fuzz/bvh.dict & pids+=($!)
run fuzz_schedule schedule fuzz/schedule.dict & pids+=($!)
run fuzz_gltf gltf fuzz/gltf.dict & pids+=($!)
status=0
for pid in "${pids[@]}"; do wait "$pid" || status=1; done
cat "$build"/logs/fuzz_bvh.verdict "$build"/logs/fuzz_schedule.verdict "$build"/logs/fuzz_gltf.verdict
exit "$status"
