"""A five-line MDP from numpy arrays, checked without files: from state 0, choice 0 reaches the goal (2) with
probability 1/2 and the sink (1) otherwise; choice 1 stays put. Pmax of reaching the goal is 1/2."""

import numpy as np

import carepath

m = carepath.mdp.Model.from_arrays(group_start=np.array([0, 2, 3, 4]), row_start=np.array([0, 2, 3, 4, 5]),
                                   columns=np.array([1, 2, 0, 1, 2]), values=np.array([0.5, 0.5, 1.0, 1.0, 1.0]),
                                   labels={"goal": np.array([False, False, True])})
r = carepath.mdp.check(m, 'Pmax=? [F "goal"]', sound=True, policy=True)
print(f"Pmax = {r.value} in [{r.lower}, {r.upper}] ({r.guarantee}, {r.status}, {r.iterations} iterations)")
print("per state:", r.values, "policy:", r.policy)
