"""Replacing a PRISM subprocess call in a Python framework with one in-process call (docs/python.md).

The original framework validated a path by writing a PRISM model of it, running `prism model.prism -pf
'Pmax=? [F (end & s=final)]'` and reading the number from PRISM's output (1.4 s a call). With carepath the same
number comes from the path itself, in microseconds; or, to keep the framework's model files, from the same
.prism file read in process. Both are shown and compared here with PRISM's exact value for one corpus model.

    PYTHONPATH=build/python python3 examples/python/replace_prism_call.py
"""

import csv
import pathlib
import time

import carepath

ROOT = pathlib.Path(__file__).resolve().parents[2]
YORK = ROOT / "tests" / "data" / "york"


def prism_subprocess(model_file, prop):
    """What the original framework did (needs PRISM on PATH; shown, not run):

        out = subprocess.run(["prism", model_file, "-pf", prop], capture_output=True, text=True).stdout
        return float(re.search(r"Result: ([0-9.eE+-]+)", out).group(1))
    """
    raise NotImplementedError


def main():
    # 1. The same model file, read and checked in process (no JVM, no output parsing).
    row = next(csv.DictReader(open(YORK / "results.csv", newline="")))
    t0 = time.perf_counter()
    model = carepath.mdp.read_prism(str(YORK / "models" / row["model_file"]))
    r = carepath.mdp.check(model, row["property"])
    seconds = time.perf_counter() - t0
    print(f"{row['model_file']}: {row['property']} = {r.value!r} ({r.guarantee}); PRISM -exact: "
          f"{row['value_precise']}; read + build + check {1e3 * seconds:.2f} ms")
    assert abs(r.value - float(row["value_precise"])) <= 1e-12

    # 2. No file at all: validate the path itself (what Algorithm 1 does at every step).
    env = carepath.core.Environment.load(str(ROOT / "examples" / "environments" / "bungalow.json"))
    validator = carepath.planner.Validator()
    heat, _ = carepath.planner.heat_from_human(env, 15, 6)  # the paper's Figure 3: the human at 15 going to 6
    path = carepath.planner.Planner(env).plan(25, 17, heat=heat).chosen.path.nodes
    validator.validate(env, path, heat=heat)  # the first call also imports numpy (some 0.1 s, once)
    n = 20000
    t0 = time.perf_counter()
    for _ in range(n):
        v = validator.validate(env, path, heat=heat)
    per_call = (time.perf_counter() - t0) / n
    print(f"path {path} on the heated map: P = {v.success_probability:.12f}, expected distance "
          f"{v.expected_distance:.6f} ({v.guarantee}); {1e6 * per_call:.2f} us a call from Python")


if __name__ == "__main__":
    main()
