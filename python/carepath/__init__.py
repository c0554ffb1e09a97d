"""carepath: the planner of Hamilton et al. (FMAS 2022) and its probabilistic verification, in process.

    import carepath
    env = carepath.core.Environment.load("examples/environments/bungalow.json")
    plan = carepath.planner.Planner(env, profile="york2022").plan(25, 17)
    r = carepath.mdp.check(model, 'Pmax=? [F "goal"]')

Submodules: carepath.core (environments, heat overlays), carepath.planner (Algorithm 1, validation,
synthesis, missions, campaigns), carepath.mdp (models from files or numpy arrays, check). docs/python.md.
"""

import sys as _sys

from ._carepath import __commit__, __version__, core, mdp, planner

# `import carepath.core` and `from carepath.planner import Planner` work as for ordinary submodules.
for _name in ("core", "mdp", "planner"):
    _sys.modules[__name__ + "." + _name] = globals()[_name]
del _name

__all__ = ["core", "mdp", "planner", "__version__", "__commit__"]
