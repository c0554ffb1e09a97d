"""carepath.planner from Python: the golden paths of framework-spec §2.3, Algorithm 1's choices, validation
against its closed form and the CLI, the golden mission plans of §6, synthesis, and campaigns equal to the CLI's."""

import json
import random
import subprocess
import threading

import numpy as np
import pytest

import carepath

planner = carepath.planner

# framework-spec §6: york2022's Mission_One (tasks 3 6 9 12 16 24 28 29, end 22) from every bungalow start.
GOLDEN_PLANS = {
    1: ([1, 3, 6, 16, 12, 9, 29, 28, 24, 22], 0.7310636189971624),
    2: ([2, 3, 6, 16, 12, 9, 29, 28, 24, 22], 0.7347373055247863),
    3: ([3, 3, 6, 16, 12, 9, 29, 28, 24, 22], 0.7535767236151656),
    4: ([4, 6, 3, 16, 12, 9, 29, 28, 24, 22], 0.7347372170069216),
    5: ([5, 6, 3, 16, 12, 9, 29, 28, 24, 22], 0.7385245222492254),
    6: ([6, 6, 3, 16, 12, 9, 29, 28, 24, 22], 0.757461048460744),
    7: ([7, 6, 3, 16, 12, 9, 29, 28, 24, 22], 0.7385245222492254),
    8: ([8, 3, 6, 16, 12, 9, 29, 28, 24, 22], 0.7310636189971624),
    9: ([9, 9, 6, 3, 16, 12, 29, 28, 24, 22], 0.7200979566886329),
    10: ([10, 16, 3, 6, 12, 9, 29, 28, 24, 22], 0.7127878818640585),
    11: ([11, 16, 3, 6, 12, 9, 29, 28, 24, 22], 0.7310643039222162),
    12: ([12, 12, 16, 3, 6, 9, 29, 28, 24, 22], 0.7423688322920834),
    13: ([13, 16, 3, 6, 12, 9, 29, 28, 24, 22], 0.727372059963013),
    14: ([14, 16, 3, 6, 12, 9, 29, 28, 24, 22], 0.7384487918406224),
    15: ([15, 16, 3, 6, 12, 9, 29, 28, 24, 22], 0.7384487918406224),
    16: ([16, 16, 3, 6, 12, 9, 29, 28, 24, 22], 0.7421595897895702),
    17: ([17, 16, 3, 6, 12, 9, 29, 28, 24, 22], 0.7347565478814193),
    18: ([18, 16, 3, 6, 12, 9, 29, 28, 24, 22], 0.7384487918406224),
    19: ([19, 16, 3, 6, 12, 9, 29, 28, 24, 22], 0.727372059963013),
    20: ([20, 12, 16, 3, 6, 9, 29, 28, 24, 22], 0.6829793257087167),
    21: ([21, 16, 3, 6, 12, 9, 29, 28, 24, 22], 0.7055510837040202),
    22: ([22, 24, 28, 29, 9, 12, 6, 3, 16, 22], 0.6949678879536209),
    23: ([23, 9, 6, 3, 16, 12, 29, 28, 24, 22], 0.6984950179879738),
    24: ([24, 24, 28, 29, 9, 12, 6, 3, 16, 22], 0.7055511552828638),
    25: ([25, 29, 12, 16, 3, 6, 9, 28, 24, 22], 0.7057500049016119),
    26: ([26, 3, 6, 16, 12, 9, 29, 28, 24, 22], 0.7092965553355384),
    27: ([27, 28, 29, 12, 16, 3, 6, 9, 24, 22], 0.7164974669051898),
    28: ([28, 28, 29, 12, 16, 3, 6, 9, 24, 22], 0.7200979566886327),
    29: ([29, 29, 12, 16, 3, 6, 9, 28, 24, 22], 0.7128607912947771),
    30: ([30, 29, 12, 16, 3, 6, 9, 28, 24, 22], 0.7092964873383032),
}


def test_golden_paths_of_the_original_code(bungalow):
    plan = planner.Planner(bungalow, profile="york2022").plan(25, 17)
    assert plan.status == "planned" and plan.has_path
    assert plan.distance.path.nodes == [25, 10, 11, 14, 17]
    assert plan.distance.path.length == pytest.approx(3.1, abs=1e-12)
    assert plan.probability.path.nodes == [25, 26, 9, 8, 11, 14, 17]
    assert plan.probability.path.success_product == 0.9366774125352189
    assert plan.probability.path.length == pytest.approx(5.1, abs=1e-12)
    # york2022 validates on the base map, where Pf = 0 makes both certain, and keeps the distance path on ties.
    assert plan.distance.validation.success_probability == 1.0
    assert plan.probability.validation.success_probability == 1.0
    assert plan.selected == "distance" and plan.chosen.path.nodes == [25, 10, 11, 14, 17]
    assert planner.Planner(bungalow).plan(15, 6).distance.path.nodes == [15, 11, 8, 4, 6]


def test_the_paper_profile_validates_on_the_heated_map(bungalow):
    # Figure 3: the human at 15 going to 6 blocks the distance path's moves.
    plan = planner.Planner(bungalow).plan(25, 17, human=15, human_task=6)
    assert plan.human_prediction == [15, 11, 8, 4, 6]
    assert plan.validated_on_heated_map and plan.heated_edges > 0
    assert plan.distance.validation.success_probability == 0.0
    assert plan.selected == "probability"
    assert plan.chosen.validation.success_probability > 0.9
    # The same through an explicit overlay.
    heat, predicted = planner.heat_from_human(bungalow, 15, 6)
    assert predicted == [15, 11, 8, 4, 6]
    again = planner.Planner(bungalow).plan(25, 17, heat=heat)
    assert again.chosen.path.nodes == plan.chosen.path.nodes
    assert again.chosen.validation.success_probability == plan.chosen.validation.success_probability


def test_validation_is_the_closed_form(bungalow):
    rng = random.Random(11)
    v = planner.Validator()
    for trial in range(200):
        n = 1 + trial % 40
        ps = np.array([0.5 + 0.5 * rng.random() for _ in range(n)])
        pf = np.array([(1 - p) * rng.random() for p in ps])
        d = np.array([0.5 + rng.random() for _ in range(n)])
        r = v.validate_moves(d, ps, 1 - ps - pf, pf)
        closed = float(np.prod(ps / (ps + pf)))
        assert r.success_probability == pytest.approx(closed, rel=1e-14, abs=0)
        assert r.guarantee == "direct" and r.states == n + 4
        # Expected distance: each move is tried 1/(Ps+Pf) times, reached with the product of the earlier ones.
        reach = np.concatenate(([1.0], np.cumprod(ps / (ps + pf))[:-1]))
        assert r.expected_distance == pytest.approx(float(np.sum(reach * d / (ps + pf))), rel=1e-12)


def test_base_map_validation_and_refusals(bungalow):
    v = planner.Validator()
    path = [25, 10, 11, 14, 17]
    r = v.validate(bungalow, path)
    assert r.success_probability == 1.0 and r.valid and r.status == "converged"
    expected = sum(bungalow.edge((a, b))["distance"] / bungalow.edge((a, b))["outcome"].success
                   for a, b in zip(path, path[1:]))
    assert r.expected_distance == pytest.approx(expected, abs=1e-12)
    assert v.validate(bungalow, np.array(path, dtype=np.int64)).expected_distance == r.expected_distance
    assert v.validate(bungalow, [7]).success_probability == 1.0  # already there
    with pytest.raises(ValueError, match=r"25 -> 17 \(path\[0..1\]\) is not an edge"):
        v.validate(bungalow, [25, 17])
    with pytest.raises(ValueError, match=r"path\[2\]: node 99 is not in the environment 'bungalow' \(nodes 1..30\)"):
        v.validate(bungalow, [25, 10, 99])
    with pytest.raises(ValueError, match="no node"):
        v.validate(bungalow, [])
    with pytest.raises(ValueError, match=r"path\[0\]: node -3"):
        v.validate(bungalow, [-3])
    with pytest.raises(TypeError, match=r"path\[1\]: a node id \(int\) expected, got float"):
        v.validate(bungalow, [25, 10.0])
    with pytest.raises(ValueError, match="dtype float64, expected an integer array"):
        v.validate(bungalow, np.array([25.0, 10.0]))
    with pytest.raises(ValueError, match="not contiguous"):
        v.validate(bungalow, np.array([25, 0, 10, 0], dtype=np.int64)[::2])
    with pytest.raises(ValueError, match=r"move 1: .* is not a distribution"):
        v.validate_moves([1.0, 1.0], [0.9, 0.9], [0.1, 0.2], [0.0, 0.0])
    with pytest.raises(ValueError, match="lengths 2, 2, 2, 1 differ"):
        v.validate_moves([1.0, 1.0], [0.9, 0.9], [0.1, 0.1], [0.0])
    with pytest.raises(ValueError, match="dtype float32, expected float64"):
        v.validate_moves(np.ones(2, dtype=np.float32), [1.0, 1.0], [0.0, 0.0], [0.0, 0.0])


def test_the_validation_model_agrees_with_prism_semantics(bungalow):
    heat, _ = planner.heat_from_human(bungalow, 15, 6)
    v = planner.Validator()
    for path in ([25, 26, 9, 8, 11, 14, 17], [25, 10, 12, 19, 18, 17], [1, 2, 4, 6]):
        check_closed_form(v, bungalow, heat, path)


def check_closed_form(v, bungalow, heat, path):
    r = v.validate(bungalow, path, heat=heat)
    model = v.model
    assert model.state_count == len(path) + 3 == r.states  # the path, the failure state, (end, fail), (end, final)
    assert model.transition_count > 0
    closed = 1.0
    for a, b in zip(path, path[1:]):
        t = heat.outcome((a, b))
        closed *= t.success / (t.success + t.fail) if t.success > 0 else 0.0  # a blocked move: never
    assert r.success_probability == pytest.approx(closed, rel=1e-14)


def test_validate_many_equals_one_by_one_in_every_form(bungalow):
    rng = random.Random(5)
    paths = []
    for _ in range(300):
        walk = [rng.randint(1, 30)]
        for _ in range(rng.randint(0, 12)):
            walk.append(rng.choice(bungalow.neighbours(walk[-1])))
        paths.append(walk)
    heat, _ = planner.heat_from_human(bungalow, 15, 6)
    v = planner.Validator()
    batch = v.validate_many(bungalow, paths, heat=heat)
    assert len(batch) == len(paths)
    for i, p in enumerate(paths):
        one = v.validate(bungalow, p, heat=heat)
        assert batch.success_probability[i] == one.success_probability
        assert batch.expected_distance[i] == one.expected_distance
        assert batch.valid[i]
    nodes = np.array([x for p in paths for x in p], dtype=np.uint32)
    offsets = np.cumsum([0] + [len(p) for p in paths])
    csr = v.validate_many(bungalow, heat=heat, nodes=nodes, offsets=offsets)
    np.testing.assert_array_equal(csr.success_probability, batch.success_probability)
    square = np.array([[25, 10, 11, 14, 17], [25, 26, 9, 8, 11]], dtype=np.int32)
    rows = v.validate_many(bungalow, square)
    assert rows.success_probability.tolist() == [1.0, 1.0]
    # Refusals: raised by default, naming the path; reported with strict=False.
    with pytest.raises(ValueError, match=r"paths\[1\]: 25 -> 17 \(path\[0..1\]\) is not an edge"):
        v.validate_many(bungalow, [[25, 10], [25, 17]])
    loose = v.validate_many(bungalow, [[25, 10], [25, 17], []], strict=False)
    assert loose.valid.tolist() == [True, False, False]
    names = planner.ValidationBatch.status_names
    assert [names[s] for s in loose.status] == ["converged", "not-a-walk", "empty-path"]
    with pytest.raises(ValueError, match=r"paths\[1\]\[0\]: node 0 is not in the environment"):
        v.validate_many(bungalow, [[25], [0]])
    with pytest.raises(ValueError, match=r"paths\[1\]\[2\]: node 31 is not in the environment"):
        v.validate_many(bungalow, np.array([[1, 2, 4], [1, 2, 31]]))
    with pytest.raises(ValueError, match="offsets"):
        v.validate_many(bungalow, nodes=nodes, offsets=offsets[:-1])


def test_the_golden_mission_plans(bungalow):
    mp = planner.MissionPlanner(bungalow, profile="york2022")
    tasks = [3, 6, 9, 12, 16, 24, 28, 29]
    for start, (order, product) in GOLDEN_PLANS.items():
        plan = mp.order(start, tasks, end=22)
        assert plan.order == order, start
        assert plan.success_product == pytest.approx(product, abs=1e-12)
    with pytest.raises(ValueError, match=r"tasks\[1\]: node 31"):
        mp.order(1, [3, 31], end=22)
    with pytest.raises(ValueError, match="20"):
        mp.order(1, list(range(1, 23)), end=22)


def test_synthesis_is_never_worse_than_either_path(bungalow):
    heat, _ = planner.heat_from_human(bungalow, 15, 6)
    s = planner.Synthesiser(bungalow)
    p = planner.Planner(bungalow)
    for a, b in [(25, 17), (1, 30), (5, 22), (12, 3)]:
        best = s.synthesise(a, b, heat=heat)
        plan = p.plan(a, b, heat=heat)
        for c in (plan.distance, plan.probability):
            assert best.success_probability >= c.validation.success_probability - 1e-12
        # The policy's path starts at a and follows the policy to b.
        nodes = best.path.nodes
        assert nodes[0] == a and nodes[-1] == b
        assert all(best.policy[u] == v for u, v in zip(nodes, nodes[1:]))


def test_node_arguments_are_checked(bungalow):
    p = planner.Planner(bungalow)
    with pytest.raises(ValueError, match="to: node 99 is not in the environment 'bungalow' \\(nodes 1..30\\)"):
        p.plan(25, 99)
    with pytest.raises(ValueError, match="from: node 0"):
        p.plan(0, 3)
    with pytest.raises(ValueError, match="human: node 31"):
        p.plan(1, 3, human=31)
    with pytest.raises(ValueError, match="human_task needs human"):
        p.plan(1, 3, human_task=4)
    with pytest.raises(ValueError, match="profile 'yorkk'"):
        planner.Planner(bungalow, profile="yorkk")
    other = carepath.core.Environment.from_dict(bungalow.to_dict())
    with pytest.raises(ValueError, match="another Environment"):
        p.plan(1, 3, heat=carepath.core.HeatOverlay(other))


def counts(levels):
    keys = ["uncertainty", "episodes", "success", "catastrophic", "stuck", "episodes_with_redirect", "redirects",
            "max_redirects", "steps", "holds", "validations"]
    return [{k: level[k] for k in keys} for level in levels]


def test_a_campaign_equals_the_clis(bungalow, cli):
    levels = [0.0, 0.5, 1.0]
    r = planner.simulate(bungalow, profile="york2022", episodes=500, uncertainties=levels, seed=7, threads=2,
                         settings={"heat_touch_scale": 0.9})
    run = subprocess.run([cli, "simulate", bungalow.source, "--profile", "york2022", "--episodes", "500",
                          "--uncertainty", "0,0.5,1", "--seed", "7", "--threads", "2", "--json", "--quiet"],
                         capture_output=True, text=True, check=True)
    theirs = json.loads(run.stdout)
    assert counts(r.records()) == counts(theirs["levels"])
    assert r.mission == "code_mission_one" and r.profile == "york2022" and not r.validate
    # The same counts on one thread, and from the JSON the result writes.
    one = planner.simulate(bungalow, profile="york2022", episodes=500, uncertainties=levels, seed=7, threads=1)
    assert counts(one.records()) == counts(r.records())
    assert counts(json.loads(r.to_json())["levels"]) == counts(r.records())


def test_campaign_results_save_and_load(bungalow, tmp_path):
    r = planner.simulate(bungalow, {"tasks": [3, 6], "end": 22, "name": "short"}, episodes=50,
                         uncertainties=[0.3], strategy="replan")
    r.save(tmp_path / "out")
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["results.csv", "results.json", "success.svg"]
    back = planner.CampaignResult.load(tmp_path / "out" / "results.json")
    assert counts(back.records()) == counts(r.records())
    assert back.mission == "short" and back.strategy == "replan"
    rec = r.records()[0]
    assert rec["success_low99"] <= rec["success_percent"] <= rec["success_high99"]


def test_a_progress_callback_sees_the_campaign_and_can_stop_it(bungalow):
    seen = []
    planner.simulate(bungalow, episodes=2000, uncertainties=[0.5], progress=lambda d, t: seen.append((d, t)))
    assert seen[-1] == (2000, 2000) and all(t == 2000 for _, t in seen)

    class Stop(Exception):
        pass

    def stop(done, total):
        raise Stop(f"{done} of {total}")

    with pytest.raises(Stop):
        planner.simulate(bungalow, episodes=10**9, uncertainties=[0.5], progress=stop)


def test_campaign_options_are_checked(bungalow):
    with pytest.raises(ValueError, match="no mission 'tidy_up'"):
        planner.simulate(bungalow, "tidy_up", episodes=10)
    with pytest.raises(ValueError, match="no_such_option: no such option"):
        planner.simulate(bungalow, episodes=10, settings={"no_such_option": 1})
    with pytest.raises(ValueError, match="shard 3/2"):
        planner.simulate(bungalow, episodes=10, shard=(3, 2))
    with pytest.raises(ValueError, match=r"mission\['end'\]: node 40"):
        planner.simulate(bungalow, {"tasks": [3], "end": 40}, episodes=10)
    with pytest.raises(ValueError, match="episodes"):
        planner.simulate(bungalow, episodes=0)


def test_a_campaign_releases_the_gil(bungalow):
    # A Python thread keeps counting while a campaign runs on the main thread.
    ticks = []
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks.append(1)
            done.wait(0.001)

    t = threading.Thread(target=count)
    t.start()
    planner.simulate(bungalow, episodes=3000, uncertainties=[0.5, 1.0], threads=1)
    done.set()
    t.join()
    assert len(ticks) > 20


def test_a_heat_map_refilled_per_step_equals_a_fresh_one(bungalow):
    hm = planner.HeatMap(bungalow)
    overlay = hm.overlay
    for human, task in [(15, 6), (3, None), (22, 1), (15, 6)]:
        predicted = hm.update(human, task)
        fresh, fresh_predicted = planner.heat_from_human(bungalow, human, task)
        assert predicted == fresh_predicted
        assert hm.overlay is overlay  # the same overlay, refilled
        assert sorted(overlay.heated_edges) == sorted(fresh.heated_edges)
        for e in fresh.heated_edges:
            assert overlay.outcome(e) == fresh.outcome(e)
    assert hm.update(3) == [3, 3]


def test_records_become_a_dataframe(bungalow):
    pandas = pytest.importorskip("pandas")
    r = planner.simulate(bungalow, episodes=30, uncertainties=[0.0, 0.5])
    frame = r.to_dataframe()
    assert isinstance(frame, pandas.DataFrame)
    assert list(frame["uncertainty"]) == [0.0, 0.5] and list(frame["episodes"]) == [30, 30]
    assert frame.loc[0, "success"] == r.records()[0]["success"]
