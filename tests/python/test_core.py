"""carepath.core from Python: environments from files and dicts, their records, heat overlays, and errors that
carry the CLI's own messages."""

import json
import subprocess

import numpy as np
import pytest

import carepath
from conftest import EXAMPLES

core = carepath.core


def test_the_bungalow_as_the_file_gives_it(bungalow):
    data = json.loads((EXAMPLES / "bungalow.json").read_text())
    assert bungalow.name == "bungalow"
    assert bungalow.node_count == 30 == len(data["nodes"])
    assert bungalow.edge_count == len(data["edges"])
    assert bungalow.directed_edge_count == 2 * bungalow.edge_count
    assert bungalow.nodes == list(range(1, 31))
    assert bungalow.connected_components == 1
    # Every edge of the file is there both ways, with its distance and its level's triple.
    levels = {r.name: r for r in bungalow.risk_levels}
    for e in data["edges"]:
        u, v = e["from"], e["to"]
        for a, b in ((u, v), (v, u)):
            d = bungalow.edge((a, b))
            assert d["distance"] == pytest.approx(e["distance"], abs=0)
            assert d["risk"] == e["risk"]
            assert d["outcome"] == levels[e["risk"]].outcome
    assert bungalow.find_edge(25, 17) is None
    assert bungalow.neighbours(25) == sorted(bungalow.neighbours(25))
    assert 25 in bungalow.neighbours(10) and 10 in bungalow.neighbours(25)


def test_edge_arrays_are_the_edges_in_id_order(bungalow):
    cols = bungalow.edge_arrays()
    assert cols["source"].dtype == np.uint32 and cols["success"].dtype == np.float64
    assert len(cols["source"]) == bungalow.directed_edge_count
    for i, (u, v) in enumerate(bungalow.edges):
        assert (cols["source"][i], cols["target"][i]) == (u, v)
        assert bungalow.find_edge(u, v) == i
    np.testing.assert_allclose(cols["success"] + cols["retry"] + cols["fail"], 1.0, rtol=0, atol=1e-12)


def test_dict_round_trip_gives_the_same_environment(bungalow):
    again = core.Environment.from_dict(bungalow.to_dict())
    assert again == bungalow
    assert again.content_hash == bungalow.content_hash
    assert again.source == "<dict>"
    assert core.Environment.from_json(bungalow.to_json()) == bungalow


def test_missions_and_safe_nodes(bungalow):
    m = bungalow.mission("paper_evaluation")
    assert sorted(m.unordered_tasks) == [3, 6, 9, 12, 16, 24, 29]
    assert m.end == 22
    assert len(bungalow.safe_nodes) > 0 and all(bungalow.has_node(v) for v in bungalow.safe_nodes)
    with pytest.raises(KeyError, match="no mission 'tidy_up'"):
        bungalow.mission("tidy_up")


def test_save_writes_a_file_that_reads_back(bungalow, tmp_path):
    path = tmp_path / "home.json"
    bungalow.save(path)
    assert core.Environment.load(str(path)) == bungalow
    assert [p.name for p in tmp_path.iterdir()] == ["home.json"]  # no temporary left beside it


@pytest.mark.parametrize(
    "mutate",
    [
        lambda d: d.pop("risk_levels"),
        lambda d: d["edges"][3].update(to=99),
        lambda d: d["edges"][0].update(distance=-1.0),
        lambda d: d["edges"][1].update(risk="XX"),
    ],
)
def test_errors_carry_the_cli_message(bungalow, cli, tmp_path, mutate):
    data = bungalow.to_dict()
    mutate(data)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(data))
    with pytest.raises(core.InvalidEnvironment) as raised:
        core.Environment.load(str(path))
    message = str(raised.value)
    assert message.startswith(str(path) + ": ")
    run = subprocess.run([cli, "info", str(path)], capture_output=True, text=True)
    assert run.returncode == 1
    assert run.stderr == f"carepath: error: {message}\n"
    # The dict form names the same field, with "<dict>" for the file.
    with pytest.raises(ValueError) as from_dict:
        core.Environment.from_dict(data)
    assert str(from_dict.value) == message.replace(str(path), "<dict>", 1)


def test_a_missing_file_is_a_file_not_found_error_with_the_cli_message(cli, tmp_path):
    path = tmp_path / "none.json"
    with pytest.raises(FileNotFoundError) as raised:
        core.Environment.load(str(path))
    assert raised.value.filename == str(path)
    run = subprocess.run([cli, "info", str(path)], capture_output=True, text=True)
    assert run.stderr == f"carepath: error: {raised.value.strerror}\n"


def test_a_disconnected_home_warns(bungalow):
    data = bungalow.to_dict()
    data["edges"] = [e for e in data["edges"] if 30 not in (e["from"], e["to"])]
    with pytest.warns(UserWarning, match="connected"):
        env = core.Environment.from_dict(data)
    assert env.connected_components == 2 and len(env.warnings) == 1


def test_heat_overlay_overrides_without_touching_the_base_map(bungalow):
    heat = core.HeatOverlay(bungalow)
    e = bungalow.find_edge(25, 10)
    base = bungalow.edge(e)["outcome"]
    heat.set((25, 10), 0.5, 0.4, 0.1)
    assert heat.is_heated(e) and heat.heated_edges == [e]
    assert tuple(heat.outcome(e)) == (0.5, 0.4, 0.1)
    assert bungalow.edge(e)["outcome"] == base
    heat.clear()
    assert heat.outcome(e) == base and heat.heated_edges == []
    with pytest.raises(ValueError, match="not a distribution"):
        heat.set(e, 0.5, 0.6, 0.1)
    with pytest.raises(ValueError, match="no edge 25 -> 17"):
        heat.set((25, 17), 1.0, 0.0)
    with pytest.raises(ValueError, match="not an edge id"):
        heat.set(10_000, 1.0, 0.0)
    with pytest.raises(ValueError, match="node 99 is not in the environment 'bungalow'"):
        heat.set((25, 99), 1.0, 0.0)
    with pytest.raises(ValueError, match="not a distribution"):
        core.OutcomeTriple(0.9, 0.2, 0.0)


def test_generated_homes_have_the_nodes_asked_for():
    env = core.Environment.generate("corridor-rooms", nodes=200, seed=3)
    assert env.node_count == 200 and env.connected_components == 1
    assert core.Environment.generate("corridor-rooms", nodes=200, seed=3) == env
    with pytest.raises(ValueError, match="layout 'maze'"):
        core.Environment.generate("maze")
