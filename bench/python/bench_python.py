"""Speed of carepath from Python (issue 22's targets), as medians of repetitions, with the load average.

    PYTHONPATH=build/python taskset -c 1 python3 bench/python/bench_python.py [--cli build/bin/carepath] [--json out.json]

- Validator.validate of the paper's 5-node path on the bungalow, call overhead included (target <= 2 us);
- Validator.validate_many over 10,000 paths: a list of lists, a 2-D array, nodes + offsets (target <= 400 ns a path);
- mdp.check of 'Pmax=? [F "goal"]' on a York-sized model (9 states) built from arrays (target <= 5 us);
- a campaign from Python against the CLI's, alternating, same options (target: within 5%).
Each figure is the median of --repeat runs of timeit loops (the first call, which imports numpy, excluded).
"""

import argparse
import json
import os
import pathlib
import statistics
import subprocess
import sys
import time
import timeit

import numpy as np

import carepath

ROOT = pathlib.Path(__file__).resolve().parents[2]
BUNGALOW = ROOT / "examples" / "environments" / "bungalow.json"
YORK = ROOT / "tests" / "data" / "york" / "explicit" / "york_fixed_000_dist_s8_f24"


def per_call(fn, number, repeat):
    fn()  # warm-up: sizes workspaces, imports numpy
    times = [t / number for t in timeit.repeat(fn, number=number, repeat=repeat)]
    return statistics.median(times), min(times), max(times)


def fmt_ns(stats):
    med, lo, hi = stats
    return f"{med * 1e9:9.1f} ns (min {lo * 1e9:.1f}, max {hi * 1e9:.1f})"


def campaign_pair(env, cli, episodes, threads):
    """One Python campaign and one CLI campaign with the same options; their wall times (engine and whole call)."""
    args = dict(profile="paper", episodes=episodes, threads=threads, seed=2022)
    t0 = time.perf_counter()
    r = carepath.planner.simulate(env, **args)
    py_call = time.perf_counter() - t0
    t0 = time.perf_counter()
    out = subprocess.run([cli, "simulate", str(BUNGALOW), "--episodes", str(episodes), "--threads", str(threads),
                          "--seed", "2022", "--json", "--quiet"], capture_output=True, text=True, check=True)
    cli_call = time.perf_counter() - t0
    theirs = json.loads(out.stdout)
    same = [l["success"] for l in theirs["levels"]] == [l["success"] for l in r.records()]
    return r.wall_seconds, theirs["wall_seconds"], py_call, cli_call, same


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cli", default=str(ROOT / "build" / "bin" / "carepath"))
    parser.add_argument("--repeat", type=int, default=7)
    parser.add_argument("--episodes", type=int, default=5000, help="per level, for the campaign pair")
    parser.add_argument("--pairs", type=int, default=5)
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--json", help="write the figures here")
    args = parser.parse_args()

    load = os.getloadavg()
    print(f"python {sys.version.split()[0]} ({sys.executable}), carepath {carepath.__version__} "
          f"({carepath.__commit__[:12]}), load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}")
    env = carepath.core.Environment.load(str(BUNGALOW))
    v = carepath.planner.Validator()
    path = [25, 10, 11, 14, 17]
    results = {}

    results["validate"] = per_call(lambda: v.validate(env, path), 100_000, args.repeat)
    print(f"Validator.validate (5 nodes, list)         {fmt_ns(results['validate'])}   target <= 2000 ns")
    arr = np.array(path, dtype=np.uint32)
    results["validate_array"] = per_call(lambda: v.validate(env, arr), 100_000, args.repeat)
    print(f"Validator.validate (5 nodes, uint32 array) {fmt_ns(results['validate_array'])}")

    n = 10_000
    rng = np.random.default_rng(1)
    walks = []
    for _ in range(n):  # random walks of 2..12 nodes
        w = [int(rng.integers(1, 31))]
        for _ in range(int(rng.integers(1, 12))):
            nb = env.neighbours(w[-1])
            w.append(nb[int(rng.integers(0, len(nb)))])
        walks.append(w)
    mean_nodes = sum(map(len, walks)) / n
    nodes = np.fromiter((x for w in walks for x in w), dtype=np.uint32)
    offsets = np.cumsum([0] + [len(w) for w in walks]).astype(np.uint32)
    five = np.tile(arr, (n, 1))
    for key, label, fn in [
        ("many_list", f"validate_many, list of {n} walks ({mean_nodes:.1f} nodes)", lambda: v.validate_many(env, walks)),
        ("many_csr", f"validate_many, nodes+offsets ({mean_nodes:.1f} nodes)",
         lambda: v.validate_many(env, nodes=nodes, offsets=offsets)),
        ("many_2d", "validate_many, 2-D array of 5-node paths", lambda: v.validate_many(env, five)),
    ]:
        med, lo, hi = per_call(fn, 20, args.repeat)
        results[key] = (med / n, lo / n, hi / n)
        print(f"{label:43}{fmt_ns(results[key])} a path   target <= 400 ns")

    files = carepath.mdp.read_prism_explicit(tra=str(YORK) + ".tra", lab=str(YORK) + ".lab")
    m = carepath.mdp.Model.from_arrays(np.array(files.group_start), np.array(files.row_start), np.array(files.columns),
                                       np.array(files.values), labels={"goal": files.label("goal")})
    results["check"] = per_call(lambda: carepath.mdp.check(m, 'Pmax=? [F "goal"]'), 50_000, args.repeat)
    print(f"mdp.check Pmax, {m.state_count}-state model from arrays    {fmt_ns(results['check'])}   target <= 5000 ns")
    solver = carepath.mdp.Solver()
    results["check_solver"] = per_call(lambda: solver.check(m, 'Pmax=? [F "goal"]'), 50_000, args.repeat)
    print(f"mdp.Solver().check, same                   {fmt_ns(results['check_solver'])}")

    if args.pairs > 0 and pathlib.Path(args.cli).exists():
        pairs = [campaign_pair(env, args.cli, args.episodes, args.threads) for _ in range(args.pairs)]
        py_engine = statistics.median(p[0] for p in pairs)
        cli_engine = statistics.median(p[1] for p in pairs)
        py_call = statistics.median(p[2] for p in pairs)
        cli_call = statistics.median(p[3] for p in pairs)
        results["campaign"] = dict(python_engine=py_engine, cli_engine=cli_engine, python_call=py_call,
                                   cli_call=cli_call, same_counts=all(p[4] for p in pairs), pairs=pairs)
        print(f"campaign, 11 levels x {args.episodes} episodes, {args.threads} thread(s), {args.pairs} alternating pairs:")
        print(f"  campaign wall time: Python {py_engine:.3f} s, CLI {cli_engine:.3f} s "
              f"(Python/CLI {py_engine / cli_engine:.3f}; target within 5%)")
        print(f"  whole call: Python simulate() {py_call:.3f} s, CLI process {cli_call:.3f} s "
              f"(Python/CLI {py_call / cli_call:.3f}); same success counts: {results['campaign']['same_counts']}")
    else:
        print(f"(campaign comparison skipped: --pairs {args.pairs}, CLI {args.cli})")
    load = os.getloadavg()
    print(f"load average at the end {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}")
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()
