"""carepath.mdp from Python: the York corpus against PRISM's exact values (1e-12) from explicit files and from
the PRISM language, models from arrays equal to the same models read from files, numpy results without copies,
bad arrays refused by name, and one solver per thread."""

import csv
import threading

import numpy as np
import pytest

import carepath
from conftest import SOURCE, YORK

mdp = carepath.mdp


def york_rows():
    with open(YORK / "results.csv", newline="") as f:
        return list(csv.DictReader(f))


def explicit(model_file, sta=False):
    stem = str(YORK / "explicit" / model_file[: -len(".prism")])
    return mdp.read_prism_explicit(tra=stem + ".tra", lab=stem + ".lab", srew=[stem + ".srew"],
                                   trew=[stem + ".trew"], sta=stem + ".sta" if sta else None)


def label_form(prop):
    # The explicit files carry labels "goal" and "end" for the PRISM model's targets.
    return prop.replace("(end & s=final)", '"goal"').replace("F end ]", 'F "end" ]')


def in_threads(work, count):
    """work() on `count` threads at once: the lists they return, joined; the first exception raised again."""
    results, errors = [], []

    def run():
        try:
            results.extend(work())
        except Exception as e:  # noqa: BLE001 - raised again below
            errors.append(e)

    threads = [threading.Thread(target=run) for _ in range(count)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    if errors:
        raise errors[0]
    return results


def close(value, expected):
    if expected == float("inf"):
        return value == float("inf")
    return abs(value - expected) <= 1e-12


def test_the_york_corpus_from_explicit_files_matches_prism_exact():
    rows = york_rows()
    assert len(rows) == 230
    models = {}
    for row in rows:
        f = row["model_file"]
        if f not in models:
            models[f] = explicit(f)
            m = models[f]
            assert (m.state_count, m.choice_count, m.transition_count) == (
                int(row["states"]), int(row["choices"]), int(row["transitions"]))
        expected = float(row["value_precise"])
        r = mdp.check(models[f], label_form(row["property"]))
        assert r.status == "converged" and r.guarantee == "direct" and r.lower == r.value == r.upper
        assert close(r.value, expected), (f, row["property"], r.value, expected)
        s = mdp.check(models[f], label_form(row["property"]), sound=True)
        assert s.status == "converged" and s.guarantee == "sound-bounds"
        assert s.lower <= expected <= s.upper, (f, row["property"], s.lower, s.upper)


def test_the_york_corpus_from_the_prism_language_matches_prism_exact():
    rows = york_rows()
    seen = {}
    for row in rows:
        f = row["model_file"]
        if f not in seen:
            seen[f] = mdp.read_prism(str(YORK / "models" / f))
            assert seen[f].is_prism_language and seen[f].constants["final"] == int(row["final"])
            assert seen[f].state_count == int(row["states"])
        r = mdp.check(seen[f], row["property"])  # as PRISM wrote it: F (end & s=final), with the model's constants
        assert close(r.value, float(row["value_precise"])), (f, row["property"], r.value)
    # And with the .sta file, the explicit model reads the same property text given `final`.
    f = rows[0]["model_file"]
    r = mdp.check(explicit(f, sta=True), rows[0]["property"], constants={"final": int(rows[0]["final"])})
    assert close(r.value, float(rows[0]["value_precise"]))


def arrays_of(m):
    return dict(group_start=np.array(m.group_start), row_start=np.array(m.row_start), columns=np.array(m.columns),
                values=np.array(m.values))


def test_a_model_from_arrays_equals_the_model_read_from_files():
    rows = york_rows()
    for f in sorted({r["model_file"] for r in rows})[:12]:
        files = explicit(f)
        built = mdp.Model.from_arrays(**arrays_of(files), labels={"goal": files.label("goal"),
                                                                  "end": np.flatnonzero(files.label("end"))},
                                      rewards={"distance": np.array(files.reward("distance"))},
                                      initial_state=files.initial_state)
        np.testing.assert_array_equal(built.group_start, files.group_start)
        np.testing.assert_array_equal(built.values, files.values)
        for row in (r for r in rows if r["model_file"] == f):
            a = mdp.check(built, label_form(row["property"]), policy=True)
            b = mdp.check(files, label_form(row["property"]), policy=True)
            assert a.value == b.value and a.iterations == b.iterations
            np.testing.assert_array_equal(a.values, b.values)
            np.testing.assert_array_equal(a.policy, b.policy)


def chain():
    """A five-line MDP: from 0, choice 0 reaches the goal 2 with 1/2 (else the sink 1); choice 1 stays."""
    return mdp.Model.from_arrays(group_start=[0, 2, 3, 4], row_start=[0, 2, 3, 4, 5], columns=[1, 2, 0, 1, 2],
                                 values=[0.5, 0.5, 1.0, 1.0, 1.0], labels={"goal": [2]},
                                 rewards={"steps": np.array([1.0, 1.0, 0.0])})


def test_results_are_numpy_views_that_keep_their_memory():
    m = chain()
    r = mdp.check(m, 'Pmax=? [F "goal"]', policy=True)
    assert r.value == 0.5 and r.guarantee == "direct" and r.iterations == 0
    values = r.values
    assert values.dtype == np.float64 and not values.flags.writeable and not values.flags.owndata
    np.testing.assert_array_equal(values, [0.5, 0.0, 1.0])
    assert r.policy.tolist() == [0, 0, 0]
    del r  # the view keeps the result alive
    assert values.tolist() == [0.5, 0.0, 1.0]
    assert mdp.check(m, 'Pmin=? [F "goal"]').value == 0.0
    assert mdp.check(m, 'R{"steps"}max=? [F "goal"]').value == float("inf")
    cols = m.columns
    assert cols.dtype == np.uint32 and not cols.flags.writeable
    with pytest.raises(ValueError):
        cols[0] = 2


def test_sound_mode_gives_bounds_and_interval_iteration_counts_sweeps():
    # A two-state loop 0 <-> 1 (closed forms: P(goal) = 0.4 / 0.75 from 0, expected steps to absorption 2).
    m = mdp.Model.from_arrays([0, 1, 2, 3, 4], [0, 3, 5, 6, 7], [1, 2, 3, 0, 3, 2, 3],
                              [0.5, 0.4, 0.1, 0.5, 0.5, 1.0, 1.0], labels={"goal": [2], "sink": [3]},
                              rewards={"t": [1.0, 1.0, 0.0, 0.0]})
    exact = mdp.check(m, 'P=? [F "goal"]')
    assert exact.value == pytest.approx(0.4 / 0.75, abs=1e-15) and exact.guarantee == "direct"
    r = mdp.check(m, 'P=? [F "goal"]', sound=True, method="interval-iteration", epsilon=1e-9)
    assert r.guarantee == "sound-bounds" and r.iterations > 0
    assert r.lower <= 0.4 / 0.75 <= r.upper and r.upper - r.lower <= 2e-9
    assert len(r.lower_values) == 4 and np.all(r.lower_values <= r.upper_values)
    gs = mdp.check(m, 'P=? [F "goal"]', method="value-iteration", epsilon=1e-9)
    assert gs.guarantee == "estimate" and gs.value == pytest.approx(0.4 / 0.75, rel=1e-8)
    assert mdp.check(m, 'R{"t"}=? [F ("goal" | "sink")]').value == pytest.approx(2.0, abs=1e-14)
    assert mdp.check(m, 'R{"t"}=? [F "goal"]').value == float("inf")  # the sink is reached with probability > 0


def test_scipy_sparse_matrices_are_models():
    sparse = pytest.importorskip("scipy.sparse")
    p = sparse.csr_matrix(np.array([[0.0, 0.5, 0.5], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]))
    m = mdp.Model.from_arrays(matrix=p, labels={"goal": np.array([False, False, True])})
    assert m.type == "dtmc" and mdp.check(m, 'P=? [F "goal"]').value == 0.5
    rows = sparse.coo_matrix(np.array([[0.5, 0.0, 0.5], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]))
    mm = mdp.Model.from_arrays(matrix=rows, group_start=[0, 2, 3, 4], labels={"goal": [2]})
    assert mm.state_count == 3 and mm.choice_count == 4
    assert mdp.check(mm, 'Pmax=? [F "goal"]').value == 1.0  # choice 0 retries until it reaches 2
    with pytest.raises(ValueError, match="4 rows for 3 states"):
        mdp.Model.from_arrays(matrix=rows)


@pytest.mark.parametrize(
    "change,message",
    [
        (dict(values=[0.5, 0.4, 1.0, 1.0, 1.0]), r"state 0.*choice 0.*sum"),
        (dict(values=[0.5, 0.5, 1.0, 1.0]), "lengths 5 and 4 differ"),
        (dict(columns=[1, 2, 0, 1, 7]), "state 2"),
        (dict(columns=np.array([1.0, 2.0, 0.0, 1.0, 2.0])), "columns: dtype float64, expected an integer array"),
        (dict(values=np.array([1, 1, 1, 1, 1], dtype=np.int64)), "values: dtype int64, expected float64"),
        (dict(values=np.array([0.5, 0, 0.5, 0, 1.0, 0, 1.0, 0, 1.0, 0])[::2]), "values: the array is not contiguous"),
        (dict(values=np.ones((5, 1))), "values: a 1-D array expected"),
        (dict(group_start=[0, 2, 3]), "group_start: starts at 0 and ends at 3; expected 0 and the number of choices"),
        (dict(row_start=[0, 2, 3, 4, 6]), "row_start: starts at 0 and ends at 6"),
        (dict(columns=[1, 2, 0, 1, -2]), r"columns\[4\]: -2 is negative"),
        (dict(values=[0.5, 0.5, 1.0, 1.0, float("nan")]), "state 2"),
        (dict(labels={"goal": [5]}), r"labels\['goal'\]\[0\]: 5 is above 2"),
        (dict(labels={"goal": np.array([True, False])}), r"labels\['goal'\]: a boolean mask of 2 entries for 3 states"),
        (dict(rewards={"r": np.ones(2)}), r"rewards\['r'\]: 2 entries; expected one per choice \(4\) or per state \(3\)"),
        (dict(rewards={"r": np.array([1.0, -1.0, 0.0])}), "not a finite non-negative number"),
        (dict(initial_state=3), "initial_state 3: not a state"),
        (dict(type="ctmc"), "type 'ctmc'"),
    ],
)
def test_bad_arrays_are_refused_by_name(change, message):
    args = dict(group_start=[0, 2, 3, 4], row_start=[0, 2, 3, 4, 5], columns=[1, 2, 0, 1, 2],
                values=[0.5, 0.5, 1.0, 1.0, 1.0], labels={"goal": [2]})
    args.update(change)
    with pytest.raises(ValueError, match=message):
        mdp.Model.from_arrays(**args)


def test_property_and_file_errors_are_exceptions():
    m = chain()
    with pytest.raises(ValueError, match="unknown label|no label"):
        mdp.check(m, 'Pmax=? [F "nowhere"]')
    with pytest.raises(ValueError):
        mdp.check(m, "Pmax=? [F ")
    with pytest.raises(ValueError, match="'final' is given twice"):
        mdp.check(m, 'Pmax=? [F "goal"]', constants="final=24,final=8")
    with pytest.raises(ValueError, match="method 'fast'"):
        mdp.check(m, 'Pmax=? [F "goal"]', method="fast")
    with pytest.raises(mdp.ModelError, match="cannot|No such|open"):
        mdp.read_prism_explicit(tra=str(YORK / "missing.tra"))
    with pytest.raises(mdp.LanguageError):
        mdp.read_prism(str(SOURCE / "tests" / "python" / "conftest.py"))
    assert issubclass(mdp.LanguageError, mdp.ModelError) and issubclass(mdp.ModelError, ValueError)


def test_one_solver_per_thread_gives_the_same_results():
    f = york_rows()[0]["model_file"]
    m = explicit(f)
    prop = 'R{"distance"}max=? [F "end"]'
    expected = mdp.check(m, prop, policy=True)

    def work():
        solver = mdp.Solver()
        values = [solver.check(m, prop).value for _ in range(200)]
        return values + [mdp.check(m, prop).value for _ in range(200)]  # the module's per-thread solver

    out = in_threads(work, 4)
    assert len(out) == 1600 and set(out) == {expected.value}


def test_checks_of_one_model_reuse_its_analysis_and_agree_with_the_closed_form():
    # States 0 and 2 form a cycle: Pmax by choice a, x0 = 1/2 + 1/4 x0 = 2/3; Pmin 0 (b forever). Repeated
    # checks of a model keep its graph sets and SCC decompositions (mdp::ModelAnalysis), the same answers as
    # a fresh copy's; threads that find the kept analysis busy check without it.
    def cycle():
        return mdp.Model.from_arrays(
            group_start=np.array([0, 2, 3, 4, 5], dtype=np.uint32),
            row_start=np.array([0, 2, 4, 5, 7, 8], dtype=np.uint32),
            columns=np.array([1, 2, 3, 2, 1, 0, 3, 3], dtype=np.uint32),
            values=np.array([0.5, 0.5, 0.2, 0.8, 1.0, 0.5, 0.5, 1.0]),
            labels={"goal": np.array([False, True, False, False])})

    m = cycle()
    expected = {'Pmax=? [F "goal"]': 2.0 / 3.0, 'Pmin=? [F "goal"]': 0.0}
    for _ in range(3):
        for prop, value in expected.items():
            kept, fresh = mdp.check(m, prop), mdp.check(cycle(), prop)
            assert kept.value == pytest.approx(value, abs=1e-12)
            assert (kept.value, kept.iterations) == (fresh.value, fresh.iterations)
    out = in_threads(lambda: [mdp.check(m, 'Pmax=? [F "goal"]').value for _ in range(300)], 4)
    assert len(out) == 1200 and set(out) == {mdp.check(cycle(), 'Pmax=? [F "goal"]').value}


def test_a_solver_shared_between_threads_refuses_instead_of_racing():
    f = york_rows()[0]["model_file"]
    m = explicit(f)
    shared = mdp.Solver()
    refused, done = [], []

    def work():
        for _ in range(2000):
            try:
                shared.check(m, 'Pmax=? [F "goal"]')
                done.append(1)
            except RuntimeError as e:
                assert "in use by another thread" in str(e)
                refused.append(1)

    threads = [threading.Thread(target=work) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(refused) + len(done) == 8000  # every call either ran alone or was refused; none crashed


def test_reader_errors_carry_the_cli_message(cli, tmp_path):
    import subprocess

    bad = tmp_path / "bad.tra"
    bad.write_text("1 2 1\n0 0 1.5\n")
    with pytest.raises(mdp.ModelError) as raised:
        mdp.read_prism_explicit(tra=str(bad))
    assert str(raised.value) == f"{bad}:2: expected a non-negative integer for the target state, found '1.5'"
    run = subprocess.run([cli, "check", "--tra", str(bad), "-p", 'P=? [F "x"]'], capture_output=True, text=True)
    assert run.returncode == 1 and run.stderr == f"carepath: error: {raised.value}\n"


def test_a_large_gz_file_reads_the_same_on_one_thread_and_two(tmp_path):
    import gzip
    import random

    rng = random.Random(7)
    states = 60000
    lines = [f"{states} {2 * states}"]
    for s in range(states):
        digits = rng.randrange(1, 10**10 - 1)
        lines.append(f"{s} {rng.randrange(states)} 0.{digits:010d}")
        lines.append(f"{s} {(s + 1) % states} 0.{10**10 - digits:010d}")
    tra = tmp_path / "large.tra.gz"
    tra.write_bytes(gzip.compress(("\n".join(lines) + "\n").encode(), 6))
    assert tra.stat().st_size >= 1 << 20  # large enough to be inflated on a second thread
    two, one = mdp.read_prism_explicit(tra=str(tra)), mdp.read_prism_explicit(tra=str(tra), threads=1)
    assert (two.state_count, two.transition_count) == (states, 2 * states)
    assert (two.columns == one.columns).all() and (two.values == one.values).all()
    assert (two.row_start == one.row_start).all()
    broken = tmp_path / "broken.tra.gz"
    broken.write_bytes(gzip.compress(("\n".join(lines[:3] + ["0 x 1"] + lines[3:]) + "\n").encode(), 6))
    messages = []
    for threads in (0, 1):
        with pytest.raises(mdp.ModelError) as raised:
            mdp.read_prism_explicit(tra=str(broken), threads=threads)
        messages.append(str(raised.value))
    assert messages[0] == messages[1] == f"{broken}:4: expected a non-negative integer for the target state, found 'x'"


def test_drn_files_read_as_the_same_model(cli, tmp_path):
    import subprocess

    f = york_rows()[0]["model_file"]
    stem = str(YORK / "explicit" / f[: -len(".prism")])
    drn = tmp_path / "m.drn"
    subprocess.run([cli, "convert", "--tra", stem + ".tra", "--lab", stem + ".lab", "--srew", stem + ".srew",
                    "--trew", stem + ".trew", "--to", "drn", "-o", str(drn)], check=True, capture_output=True)
    a, b = mdp.read_drn(str(drn)), explicit(f)
    np.testing.assert_array_equal(a.group_start, b.group_start)
    np.testing.assert_array_equal(a.columns, b.columns)
    np.testing.assert_array_equal(a.values, b.values)
    for prop in ('Pmax=? [F "goal"]', 'R{"distance"}min=? [F "end"]'):
        assert mdp.check(a, prop).value == mdp.check(b, prop).value


def random_model_arrays(rng):
    """A valid random MDP: 1..5 states, 1..3 choices each, 1..3 transitions a choice with probabilities summing to 1."""
    states = int(rng.integers(1, 6))
    group_start, row_start, columns, values = [0], [0], [], []
    for _ in range(states):
        for _ in range(int(rng.integers(1, 4))):
            k = int(rng.integers(1, 4))
            targets = rng.choice(states, size=min(k, states), replace=False)
            weights = rng.integers(1, 5, size=len(targets)).astype(float)
            columns += targets.tolist()
            values += (weights / weights.sum()).tolist()
            row_start.append(len(columns))
        group_start.append(len(row_start) - 1)
    return dict(group_start=np.array(group_start), row_start=np.array(row_start), columns=np.array(columns),
                values=np.array(values), labels={"a": [int(rng.integers(0, states))]})


def corrupt(rng, args):
    """One random fault (or none) in a valid model's arrays."""
    key = rng.choice(["group_start", "row_start", "columns", "values", "labels", "none", "none"])
    if key == "none":
        return args
    if key == "labels":
        args["labels"] = {"a": [int(rng.integers(-3, 9))]}
        return args
    a = args[key].copy()
    fault = int(rng.integers(0, 5))
    i = int(rng.integers(0, len(a)))
    if fault == 0:
        a[i] = rng.choice([-1, 0, 1, 7, 2**32, -2**40]) if key != "values" else rng.choice([-0.5, 0.0, 2.0, np.nan, np.inf])
    elif fault == 1:
        a = a[:-1]
    elif fault == 2:
        a = np.append(a, a[-1])
    elif fault == 3:
        a = a.astype(np.float32 if key != "values" else np.int64)
    else:
        a = np.repeat(a, 2)[::2]  # a strided view
    args[key] = a
    return args


def test_random_garbage_arrays_raise_and_never_crash():
    rng = np.random.default_rng(7)
    built = refused = 0
    for trial in range(3000):
        args = corrupt(rng, random_model_arrays(rng))
        try:
            m = mdp.Model.from_arrays(**args)
        except (ValueError, TypeError, OverflowError):
            refused += 1
            continue
        built += 1
        r = mdp.check(m, 'Pmax=? [F "a"]', sound=bool(trial % 2))
        assert r.lower <= r.value <= r.upper and 0.0 <= r.value <= 1.0
    print(f"built {built}, refused {refused}")
    assert refused > 0 and built > 0
