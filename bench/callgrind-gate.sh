#!/usr/bin/env bash
# Instructions per solver call on the validation path, counted by callgrind: Solver::reachability on the
# 57-move York validation model (the topological pass) and Solver::total_reward on its general-path twin
# (precomputation, SCC search, per-SCC solves). The gate for moving solver code: within 1% of before.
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
valgrind --tool=callgrind --callgrind-out-file="$out/cg.out" "$bench" \
  --benchmark_filter='BM_ValidateYorkModelSolveOnly/57/0|BM_YorkModelGeneralPath/57' --benchmark_min_time=0.05 \
  > /dev/null 2>&1
callgrind_annotate --inclusive=yes --tree=caller "$out/cg.out" 2> /dev/null |
  awk '/< .*carepath::mdp::Solver::(reachability|total_reward)\(/ {
         name = $0; sub(/.*Solver::/, "", name); sub(/\(.*/, "", name)
         ir = $1; gsub(/,/, "", ir)
         calls = $0; sub(/.*\) \(/, "", calls); sub(/x\).*/, "", calls); gsub(/,/, "", calls)
         total[name] += ir; count[name] += calls }
       END { for (n in total) printf "%-14s %10.0f instructions per call (%d calls)\n", n, total[n] / count[n], count[n] }' |
  sort
