"""The installed Python package, used as a script would: plan 25 -> 17 on the environment given (york2022)."""
import sys

import carepath

env = carepath.core.Environment.load(sys.argv[1])
plan = carepath.planner.Planner(env, profile="york2022").plan(25, 17)
print("python plan=" + ",".join(map(str, plan.chosen.path.nodes)), "version=" + carepath.__version__,
      "module=" + carepath._carepath.__file__)
