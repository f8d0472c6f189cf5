#!/usr/bin/env python3
"""make_mission.py OUT.json [--size W H D] [--boxes N] [--current U] [--range R] [--seed S]

Writes a sensor mission for auvplan-sim (docs/sim.md): random obstacle
boxes (unknown to the node: prior none), start and goal in opposite
corners, a uniform current of U (in units of the vehicle speed 1.0) across
the track."""
import argparse
import json
import random

ap = argparse.ArgumentParser()
ap.add_argument("out")
ap.add_argument("--size", type=int, nargs=3, default=[128, 128, 32])
ap.add_argument("--boxes", type=int, default=300)
ap.add_argument("--current", type=float, default=0.3)
ap.add_argument("--range", type=float, default=8.0)
ap.add_argument("--seed", type=int, default=1)
a = ap.parse_args()
rng = random.Random(a.seed)
w, h, d = a.size
start, goal = [2, 2, d // 2], [w - 3, h - 3, d // 2]
boxes = []
while len(boxes) < a.boxes:
    lo = [rng.randrange(w), rng.randrange(h), rng.randrange(d)]
    hi = [min(lo[0] + rng.randrange(1, 8), w - 1), min(lo[1] + rng.randrange(1, 8), h - 1),
          min(lo[2] + rng.randrange(1, 12), d - 1)]
    if any(all(lo[i] - 1 <= p[i] <= hi[i] + 1 for i in range(3)) for p in (start, goal)):
        continue
    boxes.append({"box": [lo, hi]})
scenario = {
    "name": f"sim mission {w}x{h}x{d}, {a.boxes} unknown boxes, current {a.current} V",
    "grid": {"size": [w, h, d], "corner_cutting": False},
    "start": start, "goal": goal, "obstacles": boxes,
    "cost": {"obstacle": {"c": 0.0, "r_min": 0.0, "r_max": 0.0},
             "turn": {"k": 0.0, "mode": "greedy"},
             "current": {"a": 0.0, "model": "none"}},
    "vehicle": {"speed": 1.0},
    "current": {"uniform": [a.current * 0.6, -a.current * 0.8, 0.0]},
    "sensor": {"range": a.range, "fov": 360, "prior": "none"},
}
with open(a.out, "w") as f:
    json.dump(scenario, f)
