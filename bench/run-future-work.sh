#!/bin/sh
# The paper's future work evaluated (docs/future-work.md): the three hold strategies on the three homes, for the
# one-phase evaluation mission and the two-phase mission with human tasks and task events, 11 uncertainty levels x
# EPISODES episodes per level, paper profile (validation on at every step). Writes OUT/<home>_<mission>_<strategy>/
# (carepath simulate --out) and OUT/<home>_<mission>/comparison.{md,csv,svg} (carepath compare), and prints each
# campaign's time.
# Usage: bench/run-future-work.sh [CAREPATH] [OUT] [EPISODES]   (defaults: build/bin/carepath, /tmp/future-work, 25000)
set -eu
CAREPATH=${1:-build/bin/carepath}
OUT=${2:-/tmp/future-work}
EPISODES=${3:-25000}
HERE=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$OUT"
for home in bungalow living_area csi_cobot; do
  one=future_work_evaluation
  [ "$home" = bungalow ] && one=paper_evaluation
  for mission in $one future_work_phases; do
    dirs=""
    for strategy in redirect replan replan-then-redirect; do
      dir="$OUT/${home}_${mission}_${strategy}"
      start=$(date +%s.%N)
      "$CAREPATH" simulate "$HERE/examples/environments/$home.json" --mission "$mission" --strategy "$strategy" \
        --episodes "$EPISODES" --threads 2 --quiet --out "$dir" > "$dir.txt"
      end=$(date +%s.%N)
      printf '%s %s %s: %.1f s (load %s)\n' "$home" "$mission" "$strategy" "$(echo "$end - $start" | bc)" \
        "$(cut -d' ' -f1 /proc/loadavg)"
      dirs="$dirs $dir"
    done
    # shellcheck disable=SC2086
    "$CAREPATH" compare $dirs --out "$OUT/${home}_${mission}" > /dev/null
  done
done
