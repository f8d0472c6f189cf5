#!/usr/bin/env python3
"""How close can any map get to the paper's Tables 1 to 3? A seeded search
over obstacle layouts on the 15^3 map.

Each candidate layout is 2 to 5 cuboids (sides 2 to 4 cells) placed at
random between start (1,1,1) and goal (13,14,14), keeping both and their
neighbours free. For each layout the rows of the paper's Tables 1 to 3 are
run with the same pop-ups as docs/paper.md (tools/paper/make_scenarios.py,
MAP3D_EVENTS): Table 1 at c = 0, 0.3, 0.5, 0.7 (k = 0), Table 2 at k = 0,
0.5, 0.8, 1 (c = 0, lattice), Table 3 at (c, k) = (0, 0) and (0.5, 2).

Distance to the paper: the mean absolute difference over the 26 numbers
the paper prints for those rows: num and L (moves) of Table 1, turn and L
of Table 2, num, turn and L of Table 3 (executed paths). The paper map of
docs/paper.md is scored the same way, for reference. The best layout is
written as a scenario (default tools/scenarios/paper/fit_map3d.yaml; c =
0.5, k = 2, the pop-ups), so the reader can run and plot it.

Usage: fit_maps.py [--auvplan PATH] [--layouts N] [--seed S] [--out FILE]
Reproducible: the same N and S give the same layouts and the same choice.
Python 3 standard library only.
"""

import argparse
import json
import os
import random
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import make_scenarios as ms  # noqa: E402
from paper_tables import PAPER_T1, PAPER_T2, PAPER_T3, find_auvplan  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_OUT = os.path.normpath(os.path.join(HERE, "..", "scenarios", "paper", "fit_map3d.yaml"))
ZERO3 = [0.0, 0.0, 0.0]
# (table, c, k, the paper's numbers as {metric: value})
ROWS = ([("1", c, 0.0, {"num": v[0], "moves": v[1]}) for c, v in sorted(PAPER_T1.items())] +
        [("2", 0.0, k, {"turn": v[0], "moves": v[1]}) for k, v in sorted(PAPER_T2.items())] +
        [("3", c, k, {"num": PAPER_T3[(c, k)][0], "turn": PAPER_T3[(c, k)][1],
                      "moves": PAPER_T3[(c, k)][2]}) for c, k in ((0.0, 0.0), (0.5, 2.0))])


def random_layout(rng):
    start, goal = (1, 1, 1), (13, 14, 14)
    boxes = []
    while len(boxes) < rng.randrange(2, 6) or not boxes:
        lo = [rng.randrange(0, 13) for _ in range(3)]
        hi = [min(14, a + rng.randrange(1, 4)) for a in lo]
        if any(all(lo[i] - 1 <= p[i] <= hi[i] + 1 for i in range(3)) for p in (start, goal)):
            continue
        boxes.append([lo, hi])
    return {"size": [15, 15, 15], "start": list(start), "goal": list(goal), "obstacles": boxes}


def run(auvplan, path):
    proc = subprocess.run([auvplan, "plan", path, "--json"], stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, universal_newlines=True, timeout=300)
    try:
        res = json.loads(proc.stdout)
    except ValueError:
        return None
    return (res.get("executed") or {}).get("metrics") if res.get("status") == "ok" else None


def score(auvplan, layout, tmp, tag):
    paths = []
    for i, (_, c, k, _) in enumerate(ROWS):
        p = os.path.join(tmp, "%s_%02d.yaml" % (tag, i))
        with open(p, "w") as fh:
            fh.write(ms.scenario_text("fit candidate", layout, c, k, "lattice", "none", 0.0,
                                      ZERO3, ms.MAP3D_EVENTS))
        paths.append(p)
    with ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
        metrics = list(pool.map(lambda p: run(auvplan, p), paths))
    if any(m is None for m in metrics):
        return None, metrics
    diffs = [abs(m[key] - want) for (_, _, _, paper), m in zip(ROWS, metrics)
             for key, want in paper.items()]
    return sum(diffs) / len(diffs), metrics


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--auvplan")
    ap.add_argument("--layouts", type=int, default=40)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", default=DEFAULT_OUT)
    args = ap.parse_args()
    auvplan = find_auvplan(args.auvplan)
    rng = random.Random(args.seed)
    with tempfile.TemporaryDirectory() as tmp:
        ref, ref_m = score(auvplan, ms.MAP3D, tmp, "paper_map")
        best = (None, None, None, None)
        failed = 0
        for n in range(args.layouts):
            layout = random_layout(rng)
            d, m = score(auvplan, layout, tmp, "cand")
            if d is None:
                failed += 1
                continue
            if best[0] is None or d < best[0]:
                best = (d, n, layout, m)
    d, n, layout, m = best
    if layout is None:
        raise SystemExit("no layout planned every row")
    with open(args.out, "w") as fh:
        fh.write(ms.scenario_text(
            "Closest of %d seeded layouts (fit_maps.py --layouts %d --seed %d: layout %d) to the "
            "paper's Tables 1 to 3; c = 0.5, k = 2" % (args.layouts, args.layouts, args.seed, n),
            layout, 0.5, 2.0, "lattice", "none", 0.0, ZERO3, ms.MAP3D_EVENTS).replace(
                "tools/paper/make_scenarios.py", "tools/paper/fit_maps.py"))
    print("%d layouts (seed %d), %d did not plan every row; best: layout %d, %d cuboids %s" % (
        args.layouts, args.seed, failed, n, len(layout["obstacles"]), layout["obstacles"]))
    print("mean |difference| from the paper's 26 numbers: best %.2f, docs/paper.md's map %.2f" %
          (d, ref))
    print("wrote %s" % os.path.relpath(args.out))
    print()
    print("| table | c | k | paper | best layout | docs/paper.md's map |")
    print("|---|--:|--:|---|---|---|")
    for (t, c, k, paper), mb, mr in zip(ROWS, m, ref_m):
        keys = list(paper)

        def cell(x):
            return ", ".join("%s %g" % (key, round(x[key], 2)) for key in keys)
        print("| %s | %g | %g | %s | %s | %s |" % (t, c, k, cell(paper), cell(mb), cell(mr)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
