#!/usr/bin/env bash
# The PRISM-language front end's figures (docs/benchmarks.md, issue 17): construction of every case study of
# 10,000 states or more from its source, one process per model (so each row's peak memory is its own),
# beside PRISM's construction time; a York model's text to its Pmax; carepath-prism as a whole process.
#
# usage: bench/run-prism.sh [-r REPETITIONS] [-f MODEL_REGEX] [-b BUILD_DIR]
#   -r  repetitions of each benchmark (default 3; medians are printed)
#   -f  which case studies, a regex on their names (default: all of 10,000 states or more)
# The corpus is read from $CAREPATH_BENCHMARK_CORPUS, else ../shared/reference/benchmarks beside the repo.
set -euo pipefail

repo=$(cd "$(dirname "$0")/.." && pwd)
reps=3 filter='.*' build="$repo/build"
while getopts 'r:f:b:h' opt; do
  case $opt in
    r) reps=$OPTARG ;;
    f) filter=$OPTARG ;;
    b) build=$OPTARG ;;
    *) sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'; exit 2 ;;
  esac
done
bench="$build/bin/carepath-bench"
[[ -x $bench ]] || { echo "run-prism: $bench not found; build first (make build)" >&2; exit 2; }
corpus=${CAREPATH_BENCHMARK_CORPUS:-$repo/../shared/reference/benchmarks}
[[ -f $corpus/results.json ]] || { echo "run-prism: no benchmark corpus at $corpus (results.json missing)" >&2; exit 2; }
export CAREPATH_BENCHMARK_CORPUS=$corpus

echo "== machine: $(nproc) CPUs, load $(cut -d' ' -f1-3 /proc/loadavg)"
"$bench" --benchmark_filter='MachineClock' 2>/dev/null | grep '^BM_' || true
models=$(python3 -c "
import json, re, sys
d = json.load(open('$corpus/results.json'))
print(' '.join(b['name'] for b in d['benchmarks'] if b['states'] >= 10000 and re.search(sys.argv[1], b['name'])))" "$filter")
echo "== construction (best build of each repetition; median over $reps)"
for m in $models; do
  CAREPATH_CORPUS_MODELS=$m "$bench" --benchmark_filter='PrismBuild' --benchmark_repetitions="$reps" \
    --benchmark_report_aggregates_only=true 2>/dev/null | grep '_median' || echo "$m: failed"
done
echo "== York text to Pmax, and carepath-prism as a process"
"$bench" --benchmark_filter='PrismYork|CarepathPrism' --benchmark_repetitions="$reps" \
  --benchmark_report_aggregates_only=true 2>/dev/null | grep '_median'
