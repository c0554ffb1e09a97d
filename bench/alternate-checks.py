#!/usr/bin/env python3
"""Two or more carepath builds (or option sets) alternating on one case study of the benchmark corpus.

Each round runs `EXE check --explicit DIR --props DIR/NAME.props --json [EXTRA...]` once per variant, in
turn, and keeps each property's check time (precompute + solve); prints the medians per property and
variant, with the load average over the rounds. A variant is the executable and its extra options in one
argument: "build/bin/carepath --threads 1". For A/B measures on a shared, noisy machine (docs/benchmarks.md).

usage: bench/alternate-checks.py [--corpus DIR] [--rounds N] [--sound] NAME VARIANT [VARIANT...]
"""
import argparse
import json
import os
import pathlib
import shlex
import statistics
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--corpus", default=str(ROOT.parent / "shared" / "reference" / "benchmarks"))
    parser.add_argument("--rounds", type=int, default=8)
    parser.add_argument("--sound", action="store_true")
    parser.add_argument("name", help="a case study's folder in the corpus, e.g. zeroconf_N1000_K6")
    parser.add_argument("variants", nargs="+", help='"EXE [OPTIONS...]", e.g. "build/bin/carepath --threads 1"')
    args = parser.parse_args()
    folder = pathlib.Path(args.corpus) / args.name
    props = folder / f"{args.name}.props"
    if not props.exists():
        sys.exit(f"alternate-checks: no {props} (the corpus lives in ../shared/reference/benchmarks; give --corpus)")
    if args.rounds < 1:
        sys.exit("alternate-checks: --rounds must be at least 1")
    times = {v: {} for v in args.variants}
    loads = []
    for _ in range(args.rounds):
        for variant in args.variants:
            exe, *extra = shlex.split(variant)
            if not pathlib.Path(exe).exists():
                sys.exit(f"alternate-checks: no executable {exe}")
            loads.append(os.getloadavg()[0])
            cmd = [exe, "check", "--explicit", str(folder), "--props", str(props), "--json", *extra]
            if args.sound:
                cmd.append("--sound")
            out = subprocess.run(cmd, capture_output=True, text=True)
            if out.returncode != 0:
                sys.exit(f"alternate-checks: {variant} failed: {out.stderr.strip()}")
            for row in json.loads(out.stdout):
                t = row.get("times", {})
                times[variant].setdefault(row["property"], []).append(t.get("precompute", 0.0) + t.get("solve", 0.0))
    print(f"{args.name}{' (sound)' if args.sound else ''}: {args.rounds} rounds, load {min(loads):.2f}-{max(loads):.2f}")
    for i, variant in enumerate(args.variants):
        print(f"  [{i}] {variant}")
    for prop in times[args.variants[0]]:
        cells = "  ".join(f"[{i}] {statistics.median(times[v].get(prop, [float('nan')])):.4f} s"
                          for i, v in enumerate(args.variants))
        print(f"  {prop:36s} {cells}")


if __name__ == "__main__":
    main()
