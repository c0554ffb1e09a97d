#!/usr/bin/env bash
# Runs each libFuzzer target of a `fuzz` preset build for SECONDS (default 60) on a scratch copy of its
# seed corpus (tests/data/fuzz/<target>/, plus the PRISM models of tests/data/ under 4 KB for prism_language
# and examples/environments/ for environment), and fails on the first crash, leak, timeout or out-of-memory.
# Usage: tests/fuzz/run.sh [BUILD_DIR] [SECONDS] [TARGET...]     (BUILD_DIR default: build-fuzz)
# Prints each target's executions; a crashing input is left in BUILD_DIR/fuzz/findings/.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build-fuzz}
seconds=${2:-60}
shift $(( $# > 2 ? 2 : $# ))
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(explicit drn properties environment prism_language solver)
findings="$build/fuzz/findings"
mkdir -p "$findings"
status=0
for t in "${targets[@]}"; do
  exe="$build/fuzz/fuzz_$t"
  if [ ! -x "$exe" ]; then
    echo "fuzz: $exe not found (build it: cmake --preset fuzz && cmake --build --preset fuzz)" >&2
    exit 2
  fi
  corpus=$(mktemp -d)
  [ -d "tests/data/fuzz/$t" ] && cp -r "tests/data/fuzz/$t/." "$corpus/"
  # Seeds the repository holds already, taken where they are rather than copied into tests/data/fuzz/.
  case $t in
    prism_language) find tests/data/prism-tests tests/data/benchmarks \( -name '*.pm' -o -name '*.nm' -o -name '*.sm' \) \
                      -size -4k -exec cp {} "$corpus/" \; ;;
    environment) cp examples/environments/*.json "$corpus/" ;;
  esac
  log="$build/fuzz/$t.log"
  # -timeout: one input may run 10 s at most; -rss_limit_mb: 2 GB; -max_len: 64 KB of input.
  if ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      "$exe" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
      -artifact_prefix="$findings/${t}-" "$corpus" > "$log" 2>&1; then
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
    echo "fuzz_$t: $runs executions in ${seconds} s, no finding"
  else
    echo "fuzz_$t: FINDING (log: $log, input: $findings/${t}-*)" >&2
    tail -40 "$log" >&2
    status=1
  fi
  rm -rf "$corpus"
done
exit $status
