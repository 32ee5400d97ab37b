#!/usr/bin/env bash
# Runs every benchmark and writes benchmarks/RESULTS.md (the tables the README's Performance
# section includes). One command:
#
#     bash benchmarks/run_all.sh            # everything (about a minute on 2 cores:
#                                           # the 100k-frame and 1-hour cases dominate)
#     bash benchmarks/run_all.sh --quick    # without the 100k/400k-frame and 1-hour cases
#                                           # (bench_formats.py, about a minute with the hour,
#                                           # then writes the longest clip instead)
#
# Progress goes to stderr; RESULTS.md is replaced only when every benchmark has run (it is
# written to a temporary file first). Nothing here asserts a time: the targets are printed
# as met or missed with the numbers.
set -euo pipefail
cd "$(dirname "$0")/.."
py=.venv/bin/python
quick=()
[[ "${1:-}" == "--quick" ]] && quick=(--quick)

out=benchmarks/RESULTS.md
# The tree's state before the temporary file below exists (it would count as a change).
rev=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
dirty=$(git status --porcelain 2>/dev/null | grep -q . && echo " + uncommitted changes" || true)
tmp=$(mktemp benchmarks/.RESULTS.XXXXXX.md)
trap 'rm -f "$tmp"' EXIT
{
  echo "# MoNACA benchmark results"
  echo
  echo "Written by \`bash benchmarks/run_all.sh${quick:+ --quick}\` on $(date -u '+%Y-%m-%d %H:%M UTC'), commit ${rev}${dirty};"
  echo "$(nproc) CPUs ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')), load average at start $(cut -d' ' -f1-3 /proc/loadavg)."
  echo "Times are medians of repeated runs within one process; every ratio compares two measurements of the same run."
  echo "The machine is shared: the load average printed with each table says how busy it was."
  echo
} >"$tmp"

section() {  # section TITLE KIND COMMAND...   (KIND: md = markdown output, text = fenced)
  local title=$1 kind=$2
  shift 2
  echo "run_all: $title ..." >&2
  local t0=$SECONDS
  local body
  if ! body=$("$@"); then
    body="(failed: $*)"$'\n'"$body"
  fi
  {
    if [[ $kind == text ]]; then
      echo "## $title"
      echo
      echo '```'
      echo "$body"
      echo '```'
    else
      echo "$body"
    fi
    echo
    echo "<sub>\`$*\` — $((SECONDS - t0)) s wall</sub>"
    echo
  } >>"$tmp"
}

section "Reading and forward kinematics (issue 2)" text $py benchmarks/bench_read_fk.py
section "Motion analysis (issue 3)" md $py benchmarks/bench_analysis.py "${quick[@]}"
section "In-between selection: C++ core vs pure NumPy (issue 4)" text $py benchmarks/bench_partition.py
section "monaca convert end to end (issue 5)" md $py benchmarks/bench_convert.py --costliest
section "Output formats against BVH (issue 18)" md $py benchmarks/bench_formats.py "${quick[@]}"
if $py -c "import bpy" >/dev/null 2>&1; then
  section "Converting inside Blender (issue 8)" text $py benchmarks/bench_blender.py
fi
section "Methods compared (issue 7)" md $py benchmarks/bench_methods.py "${quick[@]}"
section "In-between engine: worst cases, growth, spacing per method (issue 15)" md $py benchmarks/bench_inbetweens.py "${quick[@]}"
section "Capture defects and extremes (issues 16, 20)" md $py benchmarks/bench_defects.py "${quick[@]}"

echo "Load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)." >>"$tmp"
mv "$tmp" "$out"
trap - EXIT
echo "run_all: wrote $out" >&2
