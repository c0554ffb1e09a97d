#!/usr/bin/env python3
"""carepath beside PRISM on the benchmark corpus, per property and per whole call (issue 24's measure).

For each case study (a folder of ../shared/reference/benchmarks: PRISM's explicit export, its .props and the
PRISM-language source), one properties file per process:
- carepath: `carepath check --explicit DIR --props NAME.props --json [--sound]`; a property's check time is
  its precompute + solve (the `times` of the JSON), the whole call the process's wall time (read + check);
- PRISM, when --prism is given: `prism NAME.nm -const C NAME.props -explicit [-ii]`, run in the same invocation,
  alternating with carepath pair by pair, each run with the load average read before it; a property's check
  time is PRISM's "Time for model checking", the whole call the process's wall time (build + check).
  Without --prism, PRISM's figures are the recorded ones (quiet_times.json: a quiet machine, one run).
Prints a row per property (medians over the pairs) with the ratio PRISM / carepath, the whole calls, and the
worst ratios against the targets (check >= 50x in each mode, whole call >= 25x); --json writes every run.
--warmup N runs each tool N times more before each of its measured runs, the same call, and drops them (as
hyperfine's --warmup): without it every carepath run follows a PRISM run, and on a VM whose host takes back
the memory a large process frees (PRISM's JVM), carepath's first property pays for faulting fresh memory in
(the `sys` column); with it, the measured run finds the memory its warm-up freed.

usage: bench/side-by-side.py [--prism PATH] [--carepath build/bin/carepath] [--corpus DIR] [--filter REGEX]
                             [--mode default|sound|both] [--pairs N] [--warmup N] [--prism-maxiters N]
                             [--json OUT] [--markdown OUT]
"""

import argparse
import json
import os
import pathlib
import re
import resource
import statistics
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
PRISM_CHECK = re.compile(r"^Model checking: (.*)$")
PRISM_TIME = re.compile(r"^Time for model checking: ([0-9.eE+-]+) seconds\.")
PRISM_RESULT = re.compile(r"^Result: (\S+)")
PRISM_ERROR = re.compile(r"^Error: (.*)$")


def normalise(prop):
    """A property's text without spaces, so PRISM's echo and the .props line compare equal."""
    return re.sub(r"\s+", "", prop)


def run(cmd, timeout):
    """The process's output, wall time, the load average before it, and its system time (the kernel's share:
    on a VM, fresh memory the host has to back shows there — docs/benchmarks.md)."""
    load = os.getloadavg()[0]
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_stime
    t0 = time.perf_counter()
    out = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    wall = time.perf_counter() - t0
    return out, wall, load, resource.getrusage(resource.RUSAGE_CHILDREN).ru_stime - before


def carepath_run(exe, folder, name, sound, timeout):
    cmd = [exe, "check", "--explicit", str(folder), "--props", str(folder / f"{name}.props"), "--json"]
    if sound:
        cmd.append("--sound")
    out, wall, load, system = run(cmd, timeout)
    if out.returncode not in (0, 3):
        raise RuntimeError(f"carepath failed on {name}: {out.stderr.strip()}")
    rows = json.loads(out.stdout)
    rows = rows if isinstance(rows, list) else [rows]
    checks = {}
    for r in rows:
        t = r.get("times", {})
        checks[normalise(r["property"])] = (t.get("precompute", 0.0) + t.get("solve", 0.0), r.get("value"))
    return checks, wall, load, system


def prism_run(exe, folder, name, source, constants, sound, timeout, maxiters=None):
    cmd = [exe, str(source)]
    if constants:
        cmd += ["-const", constants]
    cmd += [str(folder / f"{name}.props"), "-explicit", "-javamaxmem", "12g"]
    if sound:
        cmd.append("-ii")
    if maxiters is not None:
        cmd += ["-maxiters", str(maxiters)]
    out, wall, load, system = run(cmd, timeout)
    checks, current = {}, None
    for line in out.stdout.splitlines():
        if m := PRISM_CHECK.match(line):
            current = normalise(m.group(1))
        elif (m := PRISM_TIME.match(line)) and current is not None:
            checks[current] = [float(m.group(1)), None]
        elif (m := PRISM_RESULT.match(line)) and current in checks:
            checks[current][1] = m.group(1)
        elif (m := PRISM_ERROR.match(line)) and current is not None:
            checks.setdefault(current, [None, "error: " + m.group(1)])
    if out.returncode != 0 and not checks:
        raise RuntimeError(f"PRISM failed on {name}: {(out.stdout + out.stderr).strip()[-400:]}")
    return {k: tuple(v) for k, v in checks.items()}, wall, load, system


def median(xs):
    xs = [x for x in xs if x is not None]
    return statistics.median(xs) if xs else None


def ratio(a, b):
    return a / b if a is not None and b not in (None, 0) else None


def write_atomically(path, text):
    """The text written beside `path` and renamed onto it: a reader never sees half a file."""
    tmp = pathlib.Path(path + ".tmp")
    tmp.write_text(text)
    tmp.replace(path)


def markdown_table(rows):
    """The rows as one Markdown table: a line per case study and property, both modes side by side."""
    def seconds(x):
        return "-" if x is None else f"{x:.4g}"

    def cells(r):  # two columns: the times and the ratio (or what PRISM said instead)
        if r is None:
            return " | |"
        times = f"{seconds(r['prism'])} / {seconds(r['carepath'])} s"
        ratio = f"{r['ratio']:.1f}×" if r["ratio"] else (r.get("prism_note") or "-")
        return f" {times} | {ratio} |"

    by_key = {(r["name"], r["property"], r["mode"]): r for r in rows}
    keys = list(dict.fromkeys((r["name"], r["property"]) for r in rows))
    lines = ["| case study | property | default: PRISM / carepath | ratio | sound: PRISM / carepath | ratio |",
             "| --- | --- | ---: | ---: | ---: | ---: |"]
    for name, prop in keys:
        shown = prop if prop == "(whole call)" else f"`{prop}`"
        lines.append(f"| {name} | {shown} |" + cells(by_key.get((name, prop, "default")))
                     + cells(by_key.get((name, prop, "sound"))))
    return "\n".join(lines) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--prism", help="a PRISM binary (prism/bin/prism) to run side by side")
    parser.add_argument("--carepath", default=str(ROOT / "build" / "bin" / "carepath"))
    parser.add_argument("--corpus", default=os.environ.get("CAREPATH_BENCHMARK_CORPUS",
                                                           str(ROOT.parent / "shared" / "reference" / "benchmarks")))
    parser.add_argument("--filter", default=".*", help="a regex on the case studies' names")
    parser.add_argument("--mode", choices=["default", "sound", "both"], default="both")
    parser.add_argument("--pairs", type=int, default=3, help="alternating runs of each (default 3)")
    parser.add_argument("--warmup", type=int, default=0,
                        help="runs of each tool dropped before each of its measured runs (default 0)")
    parser.add_argument("--prism-maxiters", type=int,
                        help="PRISM's -maxiters (its default 10000 leaves consensus_coin2_K16 unconverged)")
    parser.add_argument("--timeout", type=float, default=1800)
    parser.add_argument("--json", help="write every run here")
    parser.add_argument("--markdown", help="write the rows here as a Markdown table (docs/benchmarks.md's form)")
    args = parser.parse_args()

    corpus = pathlib.Path(args.corpus)
    if not (corpus / "results.json").exists() or not (corpus / "quiet_times.json").exists():
        sys.exit(f"side-by-side: no benchmark corpus at {corpus} (results.json, quiet_times.json); give --corpus")
    if not pathlib.Path(args.carepath).exists():
        sys.exit(f"side-by-side: no carepath binary at {args.carepath}; build first (make build)")
    if args.prism and not pathlib.Path(args.prism).exists():
        sys.exit(f"side-by-side: no PRISM binary at {args.prism}")
    results = {b["name"]: b for b in json.load(open(corpus / "results.json"))["benchmarks"]}
    quiet = json.load(open(corpus / "quiet_times.json"))["benchmarks"]
    modes = ["default", "sound"] if args.mode == "both" else [args.mode]
    names = [n for n in sorted(quiet) if re.search(args.filter, n) and (corpus / n).is_dir()]
    if args.warmup < 0:
        sys.exit("side-by-side: --warmup must be 0 or more")
    print(f"side-by-side: {len(names)} case studies, modes {', '.join(modes)}, {args.pairs} pairs, "
          f"{args.warmup} warm-up runs before each, PRISM "
          f"{args.prism or '(recorded quiet times)'}; load {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    rows, runs = [], []
    for name in names:
        folder = corpus / name
        sources = sorted(folder.glob("*.nm")) + sorted(folder.glob("*.pm"))
        for mode in modes:
            sound = mode == "sound"
            ours, theirs = [], []
            constants = results[name].get("constants", "")
            def ours_once():
                return carepath_run(args.carepath, folder, name, sound, args.timeout)

            def theirs_once():
                return prism_run(args.prism, folder, name, sources[0], constants, sound, args.timeout,
                                 args.prism_maxiters)

            for _ in range(args.pairs):
                for _ in range(args.warmup):
                    ours_once()
                ours.append(ours_once())
                if args.prism:
                    for _ in range(args.warmup):
                        theirs_once()
                    theirs.append(theirs_once())
            runs.append({"name": name, "mode": mode, "warmup": args.warmup, "carepath": ours, "prism": theirs})
            key = "explicit_ii_check_s" if sound else "explicit_default_check_s"
            recorded = {normalise(p["property"]): p.get(key) for p in quiet[name]["properties"]}
            for prop in (normalise(p["property"]) for p in quiet[name]["properties"]):
                mine = median(r[0].get(prop, (None,))[0] for r in ours)
                note = None
                if args.prism:
                    prism = median(r[0].get(prop, (None,))[0] for r in theirs)
                    # No time: what PRISM said instead (its error, e.g. not converged within -maxiters).
                    said = [r[0][prop][1] for r in theirs if prop in r[0] and r[0][prop][0] is None]
                    note = said[0] if prism is None and said else None
                else:
                    prism = recorded.get(prop)
                rows.append(dict(name=name, mode=mode, property=prop, carepath=mine, prism=prism, prism_note=note,
                                 ratio=ratio(prism, mine), loads=[r[2] for r in ours] + [r[2] for r in theirs]))
            wall_mine = median(r[1] for r in ours)
            wall_prism = median(r[1] for r in theirs) if args.prism else quiet[name]["wall_s"].get(
                "explicit_ii" if sound else "explicit_default")
            rows.append(dict(name=name, mode=mode, property="(whole call)", carepath=wall_mine, prism=wall_prism,
                             ratio=ratio(wall_prism, wall_mine), loads=[r[2] for r in ours] + [r[2] for r in theirs],
                             carepath_system=median(r[3] for r in ours)))

    print(f"{'case study':34} {'mode':7} {'property':44} {'PRISM s':>9} {'carepath s':>11} {'ratio':>8}  load"
          "  (whole calls: carepath's system time)")
    for r in rows:
        fmt = lambda x: f"{x:.4f}" if x is not None else "-"  # noqa: E731
        loads = "-".join(f"{x:.1f}" for x in (min(r["loads"]), max(r["loads"]))) if r["loads"] else ""
        times = f"{r['ratio']:.1f}x" if r["ratio"] else "-"
        system = f"  sys {r['carepath_system']:.3f} s" if r.get("carepath_system") is not None else ""
        note = f"  PRISM {r['prism_note']}" if r.get("prism_note") else ""
        print(f"{r['name']:34} {r['mode']:7} {r['property'][:44]:44} {fmt(r['prism']):>9} {fmt(r['carepath']):>11} "
              f"{times:>8}  {loads}{system}{note}")
    for mode in modes:
        checks = [r for r in rows if r["mode"] == mode and r["property"] != "(whole call)" and r["ratio"]]
        calls = [r for r in rows if r["mode"] == mode and r["property"] == "(whole call)" and r["ratio"]]
        if checks:
            worst = min(checks, key=lambda r: r["ratio"])
            print(f"{mode}: check time, worst {worst['ratio']:.1f}x ({worst['name']} {worst['property']}), median "
                  f"{statistics.median(r['ratio'] for r in checks):.1f}x over {len(checks)} properties; target >= 50x: "
                  f"{'met' if worst['ratio'] >= 50 else 'not met'}")
        untimed = [r for r in rows if r["mode"] == mode and r["property"] != "(whole call)" and not r["ratio"]]
        if untimed:
            print(f"{mode}: {len(untimed)} properties without a ratio (no PRISM time): "
                  + "; ".join(f"{r['name']} {r['property']}" + (f" ({r['prism_note']})" if r.get("prism_note") else "")
                              for r in untimed))
        if calls:
            worst = min(calls, key=lambda r: r["ratio"])
            print(f"{mode}: whole call, worst {worst['ratio']:.1f}x ({worst['name']}), median "
                  f"{statistics.median(r['ratio'] for r in calls):.1f}x; target >= 25x: "
                  f"{'met' if worst['ratio'] >= 25 else 'not met'}")
    if args.markdown:
        write_atomically(args.markdown, markdown_table(rows))
    if args.json:
        write_atomically(args.json, json.dumps({"rows": rows, "runs": runs}, indent=1))


if __name__ == "__main__":
    main()
