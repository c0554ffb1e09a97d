#!/usr/bin/env bash
# Runs the PRISM corpus benchmark pinned to the CPU that the machine probe finds the fastest, then prints the
# table of docs/benchmarks.md and the issue's targets (carepath-bench-report).
#
# usage: bench/run-corpus.sh [-r REPETITIONS] [-f MODEL_REGEX] [-o OUT.json] [-m MIN_CLOCK] [-b BUILD_DIR]
#                            [--prism PATH]
#   -r  repetitions of each benchmark (default 3)
#   -f  which models, a regex on their names (default: all)
#   -o  where the Google Benchmark JSON goes (default build/corpus-<date>.json); written atomically
#   -m  report only repetitions whose probe read at least this many adds per ns before and after (default 0: all)
#   --prism PATH  then the side-by-side table (bench/side-by-side.py): each property's check time and each
#       properties file's whole call beside PRISM run in the same invocation, alternating, with each run's load
#       average; without --prism, beside PRISM's recorded quiet times
# The corpus is read from $CAREPATH_BENCHMARK_CORPUS, else ../shared/reference/benchmarks beside the repo.
set -euo pipefail

repo=$(cd "$(dirname "$0")/.." && pwd)
reps=3 filter='.*' out='' min_clock=0 build="$repo/build" prism=''
rest=()
while [[ $# -gt 0 ]]; do
  case $1 in
    --prism) prism=${2:?--prism needs a path}; shift 2 ;;
    --prism=*) prism=${1#*=}; shift ;;
    *) rest+=("$1"); shift ;;
  esac
done
set -- "${rest[@]+"${rest[@]}"}"
while getopts 'r:f:o:m:b:h' opt; do
  case $opt in
    r) reps=$OPTARG ;;
    f) filter=$OPTARG ;;
    o) out=$OPTARG ;;
    m) min_clock=$OPTARG ;;
    b) build=$OPTARG ;;
    *) sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//'; exit 2 ;;
  esac
done
bench="$build/bin/carepath-bench"
report="$build/bin/carepath-bench-report"
for exe in "$bench" "$report"; do
  [[ -x $exe ]] || { echo "run-corpus: $exe not found; build first (make build)" >&2; exit 2; }
done
corpus=${CAREPATH_BENCHMARK_CORPUS:-$repo/../shared/reference/benchmarks}
[[ -f $corpus/quiet_times.json ]] || {
  echo "run-corpus: no benchmark corpus at $corpus (quiet_times.json missing); set CAREPATH_BENCHMARK_CORPUS" >&2
  exit 2
}
export CAREPATH_BENCHMARK_CORPUS=$corpus
[[ -n $out ]] || out="$build/corpus-$(date +%Y%m%d-%H%M%S).json"

# The probe on each CPU this process may use; pin to the fastest. Without taskset, run unpinned.
cpu=''
if command -v taskset > /dev/null; then
  best=0
  for c in $(taskset -c -p $$ | sed 's/.*: //' | tr ',' ' '); do
    [[ $c == *-* ]] && c=$(seq -s ' ' "${c%-*}" "${c#*-}")
    for one in $c; do
      rate=$(taskset -c "$one" "$bench" --benchmark_filter=MachineClock --benchmark_format=json 2> /dev/null |
        sed -n 's/.*"adds_per_ns": \([0-9.eE+-]*\).*/\1/p' | tail -1)
      [[ -n $rate ]] && rate=$(awk -v a="$rate" 'BEGIN { printf "%.2f", a }')
      echo "run-corpus: CPU $one: ${rate:-?} adds per ns"
      if [[ -n $rate ]] && awk -v a="$rate" -v b="$best" 'BEGIN { exit !(a > b) }'; then best=$rate cpu=$one; fi
    done
  done
fi

tmp="$out.tmp.$$"
trap 'rm -f "$tmp"' EXIT
pin=()
[[ -n $cpu ]] && pin=(taskset -c "$cpu")
echo "run-corpus: ${pin[*]:-unpinned} $bench, models '$filter', $reps repetitions -> $out"
"${pin[@]}" "$bench" --benchmark_filter="Corpus/($filter)/" --benchmark_repetitions="$reps" \
  --benchmark_out_format=json --benchmark_out="$tmp" > /dev/null
mv "$tmp" "$out"
"$report" --min-clock "$min_clock" "$out"

# The side-by-side table: per property and per whole call, beside PRISM (run here with --prism, else recorded).
side=(python3 "$repo/bench/side-by-side.py" --carepath "$build/bin/carepath" --corpus "$corpus" --filter "$filter"
      --pairs "$reps" --json "${out%.json}-side-by-side.json")
[[ -n $prism ]] && side+=(--prism "$prism")
# Not pinned: PRISM's JVM runs its compiler and collector on threads of their own, and pinning both tools to one
# CPU would charge those to PRISM's times.
"${side[@]}"
