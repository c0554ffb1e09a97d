"""Algorithm 1 over the bungalow in a Python loop, with validation at every step (the paper's Section 2).

The robot goes from 25 to 17 while a human walks from 15 to 6 (the paper's Figure 3). At every step the
human's predicted path heats the map, Algorithm 1 plans both paths and validates them in process, and the
robot takes the chosen path's first move if its success probability clears 0.9, else holds. Outcomes are
drawn from the heated triples, as the paper's simulation does.

    PYTHONPATH=build/python python3 examples/python/algorithm1_loop.py [--seed 1] [--uncertainty 0.3]
"""

import argparse
import pathlib
import random
import time

import carepath

HERE = pathlib.Path(__file__).resolve().parent
BUNGALOW = HERE.parent / "environments" / "bungalow.json"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--environment", default=str(BUNGALOW))
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--uncertainty", type=float, default=0.3, help="chance per step that the human wanders")
    parser.add_argument("--episodes", type=int, default=200, help="episodes to run (the first is narrated)")
    args = parser.parse_args()

    env = carepath.core.Environment.load(args.environment)
    planner = carepath.planner.Planner(env, profile="paper")
    heat = carepath.planner.HeatMap(env, profile="paper")  # the human model and one overlay, refilled per step
    rng = random.Random(args.seed)
    planner.plan(25, 17)  # the first call also imports numpy (some 0.1 s, once): not a step's cost
    arrived, plan_seconds, plans = 0, 0.0, 0
    for episode in range(args.episodes):
        ok, seconds, steps = run_episode(env, planner, heat, rng, args.uncertainty, narrate=episode == 0)
        arrived += ok
        plan_seconds += seconds
        plans += steps
    print(f"{arrived} of {args.episodes} episodes arrived; Algorithm 1 with the heat map (prediction, heat, two "
          f"searches, two validations) took {1e6 * plan_seconds / max(plans, 1):.2f} us a step from Python")


def run_episode(env, planner, heat, rng, uncertainty, narrate):
    robot, goal, human, human_goal = 25, 17, 15, 6
    plan_seconds, steps = 0.0, 0
    while robot != goal and steps < 100:
        steps += 1
        # The human moves: a random neighbour with probability `uncertainty`, else along its shortest path.
        if human != human_goal:
            if rng.random() < uncertainty:
                human = rng.choice(env.neighbours(human))
            else:
                human = planner.plan(human, human_goal).distance.path.nodes[1]
        # Algorithm 1 on the map heated by the human's predicted path (validation at every step).
        t0 = time.perf_counter()
        heat.update(human, human_goal if human != human_goal else None)
        plan = planner.plan(robot, goal, heat=heat.overlay)
        plan_seconds += time.perf_counter() - t0
        chosen = plan.chosen
        say = print if narrate else (lambda *a: None)
        if not chosen.path.found or len(chosen.path.nodes) < 2:
            say(f"step {steps:2}: robot {robot} holds (no safe path); human at {human}")
            continue
        nxt = chosen.path.nodes[1]
        triple = heat.overlay.outcome((robot, nxt))
        if triple.success < 0.9:
            say(f"step {steps:2}: robot {robot} holds (move {robot}->{nxt} Ps {triple.success:.3f}); human at {human}")
            continue
        r = rng.random() * (triple.success + triple.retry + triple.fail)
        outcome = "moved" if r < triple.success else "stayed" if r < triple.success + triple.retry else "FAILED"
        say(f"step {steps:2}: {plan.selected:11} path {chosen.path.nodes} P={chosen.validation.success_probability:.4f}"
            f" -> {outcome}; human at {human}")
        if outcome == "FAILED":
            return False, plan_seconds, steps
        if outcome == "moved":
            robot = nxt
    if narrate:
        print(f"episode 0: {'arrived' if robot == goal else 'did not arrive'} after {steps} steps")
    return robot == goal, plan_seconds, steps


if __name__ == "__main__":
    main()
