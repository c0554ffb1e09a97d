#!/usr/bin/env bash
# Instructions per solver call on the validation path, counted by callgrind: Solver::reachability on the
# 57-move York validation model (the topological pass) and Solver::total_reward on its general-path twin
# (precomputation, SCC search, per-SCC solves). The gate for moving solver code: within 1% of before.
# Prints the steady-state cost: the first calls (which grow the workspace) cancel out between two runs.
#
# usage: bench/callgrind-gate.sh [BUILD_DIR]   (default build)
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$repo/build}
bench=${CAREPATH_BENCH:-$build/bin/carepath-bench}
[[ -x $bench ]] || { echo "callgrind-gate: $bench not found; build first (make build)" >&2; exit 2; }
command -v valgrind > /dev/null || { echo "callgrind-gate: valgrind not installed" >&2; exit 2; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# Two runs of different lengths: the difference of their counts over the difference of their calls is the
# steady-state cost of a call (the first calls, which grow the workspace, cancel out).
count() {  # min_time -> "name instructions calls" lines
  valgrind --tool=callgrind --callgrind-out-file="$out/cg.$1" "$bench" \
    --benchmark_filter='BM_ValidateYorkModelSolveOnly/57/0|BM_YorkModelGeneralPath/57' --benchmark_min_time="$1" \
    > /dev/null 2>&1
  callgrind_annotate --inclusive=yes --tree=caller "$out/cg.$1" 2> /dev/null |
    awk '/< .*carepath::mdp::Solver::(reachability|total_reward)\(/ {
           name = $0; sub(/.*Solver::/, "", name); sub(/\(.*/, "", name)
           ir = $1; gsub(/,/, "", ir)
           calls = $0; sub(/.*\) \(/, "", calls); sub(/x\).*/, "", calls); gsub(/,/, "", calls)
           total[name] += ir; count[name] += calls }
         END { for (n in total) print n, total[n], count[n] }'
}
count 0.02 > "$out/short"
count 0.2 > "$out/long"
join <(sort "$out/short") <(sort "$out/long") |
  awk '{ printf "%-14s %10.0f instructions per call (steady state: %d - %d calls)\n", $1, ($4 - $2) / ($5 - $3), $5, $3 }'
