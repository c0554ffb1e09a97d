#!/usr/bin/env python3
"""How the living area's and the CSI cobot's missions, safe locations and human tasks were chosen (issue 21).

The original code gives these two homes no mission and no safe location, so carepath chooses them by rules
stated here and reproducible with this script (standard library only; prints JSON, changes no file):

- end: the most central node (smallest sum of shortest-path distances; ties to the smaller id) — a dock
  reachable from everywhere, as the bungalow's end 22 lies on its main corridor;
- safe locations: the ceil(15% of N) nodes of smallest degree, ties to the larger eccentricity (farther
  from everything), then the smaller id — corners where a waiting person blocks the fewest routes (the
  bungalow has 4 of 30);
- robot tasks: ceil(25% of N) - 1 nodes by farthest-point sampling from the end over shortest-path
  distance, never a safe location or the end (tasks spread over the home; the bungalow's Table 1 mission
  lists 7 tasks of 30 nodes plus its end: ceil(7.5) - 1);
- human tasks (the two-phase mission): the next two farthest-point samples — places of the home the
  robot does not visit, so the human's chores cross the robot's routes.
"""
import heapq
import json
import math
import sys


def load(path):
    with open(path) as f:
        d = json.load(f)
    n = len(d["nodes"])
    adj = {v: [] for v in range(1, n + 1)}
    for e in d["edges"]:
        adj[e["from"]].append((e["to"], e["distance"]))
        adj[e["to"]].append((e["from"], e["distance"]))
    return n, adj


def dijkstra(adj, s):
    dist = {s: 0.0}
    heap = [(0.0, s)]
    while heap:
        d, u = heapq.heappop(heap)
        if d > dist[u]:
            continue
        for v, w in adj[u]:
            if d + w < dist.get(v, math.inf):
                dist[v] = d + w
                heapq.heappush(heap, (d + w, v))
    return dist


def choose(path):
    n, adj = load(path)
    dist = {v: dijkstra(adj, v) for v in adj}
    end = min(adj, key=lambda v: (sum(dist[v].values()), v))
    ecc = {v: max(dist[v].values()) for v in adj}
    safe_count = math.ceil(0.15 * n)
    safe = sorted(sorted(adj, key=lambda v: (len(adj[v]), -ecc[v], v))[:safe_count])
    picked = [end]
    order = []
    while len(order) < math.ceil(0.25 * n) - 1 + 2:
        best = max((v for v in adj if v not in picked and v not in safe),
                   key=lambda v: (min(dist[v][p] for p in picked), -v))
        picked.append(best)
        order.append(best)
    tasks = sorted(order[:-2])
    human = order[-2:]
    return {"end": end, "safe_nodes": safe, "tasks": tasks, "human_tasks": human}


if __name__ == "__main__":
    for path in sys.argv[1:]:
        print(path, json.dumps(choose(path)))
