"""bench/side-by-side.py: carepath beside PRISM per property and per whole call, on a one-model corpus made here,
with a stand-in PRISM that prints PRISM's lines (so the parsing, pairing and ratios are tested without a JVM)."""

import json
import os
import shutil
import stat
import subprocess
import sys

from conftest import SOURCE

SCRIPT = SOURCE / "bench" / "side-by-side.py"
NAME = "consensus_coin2_K4"
FAKE_PRISM = r'''#!/usr/bin/env python3
import os, re, sys, time
props = [a for a in sys.argv[1:] if a.endswith(".props")][0]
if os.environ.get("FAKE_PRISM_LOG"):
    with open(os.environ["FAKE_PRISM_LOG"], "a") as log:
        log.write("run\n")
sound = "-ii" in sys.argv
# FAKE_PRISM_NEEDS=N: as PRISM on a model that needs more than N iterations (consensus_coin2_K16 at 10000).
needs = int(os.environ.get("FAKE_PRISM_NEEDS", "0"))
maxiters = int(sys.argv[sys.argv.index("-maxiters") + 1]) if "-maxiters" in sys.argv else 10000
for line in open(props):
    line = line.strip().rstrip(";")
    if not line or line.startswith("//") or line.startswith("label") or line.startswith("const"):
        continue
    print("Model checking: " + line)
    if needs > maxiters:
        print()
        print(f"Error: Iterative method did not converge within {maxiters} iterations.")
        continue
    print("Time for model checking: " + ("2.5" if sound else "1.5") + " seconds.")
    print()
    print("Result: 0.5")
time.sleep(0.05)
'''


def corpus(tmp_path):
    root = tmp_path / "corpus"
    shutil.copytree(SOURCE / "tests" / "data" / "benchmarks" / NAME, root / NAME)
    props = [line.strip().rstrip(";") for line in (root / NAME / f"{NAME}.props").read_text().splitlines()
             if line.strip().startswith(("P", "R"))]
    (root / "results.json").write_text(json.dumps({"benchmarks": [{"name": NAME, "constants": "K=4"}]}))
    (root / "quiet_times.json").write_text(json.dumps({"benchmarks": {NAME: {
        "properties": [{"property": p, "explicit_default_check_s": 0.08, "explicit_ii_check_s": 0.16} for p in props],
        "wall_s": {"explicit_default": 1.9, "explicit_ii": 2.1}}}}))
    return root, props


def fake_prism(tmp_path):
    prism = tmp_path / "prism"
    prism.write_text(FAKE_PRISM)
    prism.chmod(prism.stat().st_mode | stat.S_IEXEC)
    return prism


def test_recorded_times_and_a_prism_run_side_by_side(tmp_path, cli):
    root, props = corpus(tmp_path)
    prism = fake_prism(tmp_path)
    out_json = tmp_path / "runs.json"
    out_md = tmp_path / "table.md"
    run = subprocess.run([sys.executable, str(SCRIPT), "--corpus", str(root), "--carepath", cli, "--prism", str(prism),
                          "--pairs", "2", "--json", str(out_json), "--markdown", str(out_md)],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    table = out_md.read_text().splitlines()
    assert table[0].startswith("| case study | property | default: PRISM / carepath | ratio | sound:")
    assert len(table) == 2 + len(props) + 1  # header, rule, a line per property, the whole call
    for line in table[2:]:
        assert line.startswith(f"| {NAME} | ") and line.count("|") == 7, line
        assert line.count("×") == 2  # a ratio in each mode
    assert " 1.5 / " in table[2] and " 2.5 / " in table[2]  # the stand-in's default and sound times
    data = json.loads(out_json.read_text())
    rows = [r for r in data["rows"] if r["property"] != "(whole call)"]
    assert len(rows) == 2 * len(props) == 8  # four properties, default and sound
    for r in rows:
        assert r["prism"] == (2.5 if r["mode"] == "sound" else 1.5)  # the stand-in's "Time for model checking"
        assert 0 < r["carepath"] < 0.1 and abs(r["ratio"] - r["prism"] / r["carepath"]) < 1e-9
        assert len(r["loads"]) == 4  # two pairs: each run's load average
    calls = [r for r in data["rows"] if r["property"] == "(whole call)"]
    assert len(calls) == 2 and all(r["prism"] >= 0.05 for r in calls)
    assert all(0 <= r["carepath_system"] < 30 for r in calls)  # each carepath process's system time, median
    assert all(len(one) == 4 for entry in data["runs"] for one in entry["carepath"])  # checks, wall, load, sys
    assert "default: check time, worst" in run.stdout and "target >= 50x" in run.stdout
    # Without --prism: the recorded quiet times stand in for PRISM.
    run = subprocess.run([sys.executable, str(SCRIPT), "--corpus", str(root), "--carepath", cli, "--pairs", "1",
                          "--mode", "default"], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    assert "(recorded quiet times)" in run.stdout and "whole call, worst" in run.stdout


def test_warm_up_runs_are_made_and_dropped(tmp_path, cli):
    root, _ = corpus(tmp_path)
    prism = fake_prism(tmp_path)
    log = tmp_path / "prism.log"
    out_json = tmp_path / "runs.json"
    run = subprocess.run([sys.executable, str(SCRIPT), "--corpus", str(root), "--carepath", cli, "--prism", str(prism),
                          "--pairs", "2", "--warmup", "2", "--mode", "default", "--json", str(out_json)],
                         capture_output=True, text=True, timeout=300, env={**os.environ, "FAKE_PRISM_LOG": str(log)})
    assert run.returncode == 0, run.stderr
    assert "2 warm-up runs before each" in run.stdout
    assert len(log.read_text().splitlines()) == 2 * (1 + 2)  # each measured PRISM run after two dropped ones
    data = json.loads(out_json.read_text())
    (entry,) = data["runs"]
    assert entry["warmup"] == 2 and len(entry["carepath"]) == 2 and len(entry["prism"]) == 2  # only the measured
    run = subprocess.run([sys.executable, str(SCRIPT), "--corpus", str(root), "--carepath", cli, "--warmup", "-1"],
                         capture_output=True, text=True, timeout=60)
    assert run.returncode != 0 and "--warmup must be 0 or more" in run.stderr


def test_a_property_prism_leaves_unconverged_says_so_and_maxiters_reaches_prism(tmp_path, cli):
    root, props = corpus(tmp_path)
    prism = fake_prism(tmp_path)
    env = {**os.environ, "FAKE_PRISM_NEEDS": "50000"}
    base = [sys.executable, str(SCRIPT), "--corpus", str(root), "--carepath", cli, "--prism", str(prism),
            "--pairs", "1", "--mode", "default"]
    run = subprocess.run(base, capture_output=True, text=True, timeout=300, env=env)
    assert run.returncode == 0, run.stderr
    assert f"default: {len(props)} properties without a ratio (no PRISM time)" in run.stdout
    assert "error: Iterative method did not converge within 10000 iterations." in run.stdout
    assert "default: check time, worst" not in run.stdout  # no ratio to take the worst of
    run = subprocess.run(base + ["--prism-maxiters", "100000"], capture_output=True, text=True, timeout=300, env=env)
    assert run.returncode == 0, run.stderr
    assert "without a ratio" not in run.stdout and "default: check time, worst" in run.stdout


def test_a_missing_corpus_is_named(tmp_path, cli):
    run = subprocess.run([sys.executable, str(SCRIPT), "--corpus", str(tmp_path / "none"), "--carepath", cli],
                         capture_output=True, text=True)
    assert run.returncode != 0 and "no benchmark corpus at" in run.stderr


ALTERNATE = SOURCE / "bench" / "alternate-checks.py"


def test_alternate_checks_prints_a_median_per_property_and_variant(tmp_path, cli):
    root, props = corpus(tmp_path)
    run = subprocess.run([sys.executable, str(ALTERNATE), "--corpus", str(root), "--rounds", "2", NAME,
                          f"{cli} --threads 1", cli], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    lines = run.stdout.splitlines()
    assert lines[0].startswith(f"{NAME}: 2 rounds, load ")
    assert lines[1].strip() == f"[0] {cli} --threads 1" and lines[2].strip() == f"[1] {cli}"
    rows = lines[3:]
    assert len(rows) == len(props)
    for row in rows:
        assert "[0] " in row and "[1] " in row and row.rstrip().endswith(" s")


def test_alternate_checks_names_a_missing_case_study(tmp_path, cli):
    root, _ = corpus(tmp_path)
    run = subprocess.run([sys.executable, str(ALTERNATE), "--corpus", str(root), "no_such_model", cli],
                         capture_output=True, text=True, timeout=60)
    assert run.returncode != 0
    assert "no_such_model.props" in run.stderr and "--corpus" in run.stderr
