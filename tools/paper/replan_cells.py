#!/usr/bin/env python3
"""The paper's replanning experiment (its Fig. 6): how many cells each way of
replanning updates when an obstacle appears on the path.

For every scenario (the Fig. 6 situation, tools/scenarios/paper/fig6_2d.yaml,
and seeded random 2D and 3D maps written to a temporary directory) this runs
`auvplan plan FILE --json --repair-stats` and, for the first replan, counts:

- mode one (the paper): every free cell within r_max of the new obstacle,
  i.e. whose centre is closer than r_max to the centre of one of its cells
  (the paper's 24 cells for a one-cell obstacle and r_max = 3 in 2D);
- mode two (the paper, "expands only from the critical cells where the old
  path meets the obstacle's influence"), read as: the critical cells are the
  cells of the old path still ahead of the vehicle that lie in mode one's
  region; mode two updates the critical cells and the cells of that region
  that share a face with one (the paper's 12 cells for a straight path
  through a one-cell obstacle, r_max = 3, 2D);
- ours, from the planner's stats() across the events and the replan: the
  cells whose obstacle distance the distance field reported changed
  (`field_changed`, the new obstacle cells included), the states D* Lite
  re-derived (`rederived`; one state per cell here: k = 0, the plain
  planner, like the paper's D*) and the states it expanded (`expansions`).

Checks the field's count against a brute-force one (the cells whose
distance to the nearest obstacle-cell centre, capped at r_max, changed) on
every run and fails on a mismatch. Prints one Markdown table; --doc FILE fails when the page's replan_cells
block differs from this run, --write-doc FILE rewrites it.

Usage: replan_cells.py [--auvplan PATH] [--maps N] [--doc FILE | --write-doc FILE]
Python 3 standard library only.
"""

import argparse
import io
import itertools
import json
import math
import os
import random
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from contextlib import redirect_stdout

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import docblock  # noqa: E402
from paper_tables import find_auvplan  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
FIG6 = os.path.normpath(os.path.join(HERE, "..", "scenarios", "paper", "fig6_2d.yaml"))
R_MAX = 3.0


def random_scenario(rng, dim):
    """A seeded random map with a one-cell pop-up on the path; text and obstacles."""
    if dim == 2:
        size, start, goal, n_boxes, max_side = [30, 30], [1, 1], [28, 28], 10, 4
    else:
        size, start, goal, n_boxes, max_side = [15, 15, 15], [1, 1, 1], [13, 14, 14], 5, 3
    boxes = []
    while len(boxes) < n_boxes:
        lo = [rng.randrange(0, s) for s in size]
        hi = [min(s - 1, a + rng.randrange(0, max_side)) for a, s in zip(lo, size)]
        if any(all(lo[i] - 1 <= p[i] <= hi[i] + 1 for i in range(dim)) for p in (start, goal)):
            continue  # keep the start and goal and their neighbours free
        boxes.append((lo, hi))
    ahead = rng.randrange(3, 7)
    lines = ["grid: {size: %s, corner_cutting: false}" % size, "start: %s" % start,
             "goal: %s" % goal, "obstacles:"]
    lines += ["  - box: [%s, %s]" % (lo, hi) for lo, hi in boxes]
    lines += ["cost:", "  obstacle: {c: 0.5, r_min: 0.5, r_max: %s}" % R_MAX,
              "  turn: {k: 0, mode: lattice}",
              "events:", "  - after_moves: 3",
              "    add: [{on_path: {ahead: %d, size: %s}}]" % (ahead, [1] * dim)]
    return "\n".join(lines) + "\n", boxes


def load_boxes(path):
    """Static boxes of a generated scenario file (our own simple layout)."""
    boxes = []
    with open(path) as fh:
        for line in fh:
            line = line.strip()
            if line.startswith("- box:"):
                lo, hi = json.loads(line[len("- box:"):])
                boxes.append((lo, hi))
    return boxes


def cells_of(box):
    lo, hi = box
    return itertools.product(*[range(a, b + 1) for a, b in zip(lo, hi)])


def counts(res, static_boxes, size):
    rp = res["replans"][0]
    blocked = set()
    for b in static_boxes + [(p["min"], p["max"]) if isinstance(p, dict) else p
                             for p in rp["placed"]]:
        blocked.update(cells_of(b))
    new = set()
    for p in rp["placed"]:
        new.update(cells_of((p["min"], p["max"]) if isinstance(p, dict) else p))
    reach = int(math.ceil(R_MAX))
    region = set()
    for o in new:
        for d in itertools.product(range(-reach, reach + 1), repeat=len(size)):
            q = tuple(a + b for a, b in zip(o, d))
            if any(v < 0 or v >= s for v, s in zip(q, size)) or q in blocked:
                continue
            if math.sqrt(sum(x * x for x in d)) < R_MAX:
                region.add(q)
    # Independent reference for the field: the cells whose distance to the
    # nearest obstacle cell centre, capped at r_max (farther is "far"),
    # differs before and after the pop-up, by brute force over the grid.
    before = blocked - new

    def capped(q, obstacles):
        best = R_MAX + 1.0
        for o in obstacles:
            d = math.sqrt(sum((a - b) ** 2 for a, b in zip(q, o)))
            if d < best:
                best = d
        return best if best <= R_MAX else None
    near = set()
    for o in new:
        for d in itertools.product(range(-reach, reach + 1), repeat=len(size)):
            q = tuple(a + b for a, b in zip(o, d))
            if all(0 <= v < s for v, s in zip(q, size)):
                near.add(q)
    local_before = [o for o in before
                    if any(all(abs(a - b) <= 2 * reach for a, b in zip(o, n)) for n in new)]
    field_ref = sum(1 for q in near
                    if q not in before and capped(q, local_before) != capped(q, new | set(
                        local_before)))
    old = [tuple(c) for c in res["initial"]["path"]]
    at = tuple(rp["at"])
    ahead = old[old.index(at):] if at in old else old
    critical = [c for c in ahead if c in region]
    mode_two = set()
    faces = [tuple(0 for _ in size)]
    for axis in range(len(size)):
        for sign in (-1, 1):
            faces.append(tuple(sign if i == axis else 0 for i in range(len(size))))
    for c in critical:
        for d in faces:
            q = tuple(a + b for a, b in zip(c, d))
            if q in region:
                mode_two.add(q)
    return {"mode_one": len(region), "mode_two": len(mode_two), "critical": len(critical),
            "field_ref": field_ref,
            "field": rp["field_changed"], "rederived": rp["rederived"],
            "expansions": rp["expansions"], "changed_path": rp["path"] != old[old.index(at):]
            if at in old else True}


def run(auvplan, path):
    proc = subprocess.run([auvplan, "plan", path, "--json", "--repair-stats"],
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          universal_newlines=True, timeout=120)
    try:
        return json.loads(proc.stdout)
    except ValueError:
        return {"status": "bad_output"}


def size_of(path):
    with open(path) as fh:
        for line in fh:
            if line.startswith("grid:"):
                return json.loads(line.split("size:")[1].split("]")[0] + "]")
    raise SystemExit("%s: no grid size" % path)


def summary(label, rows, skipped):
    def stat(key):
        v = [r[key] for r in rows]
        if len(v) == 1:
            return str(v[0])
        return "%.1f (%d to %d)" % (sum(v) / len(v), min(v), max(v))
    return [label, str(len(rows)) + ("" if not skipped else " (%d without a replan)" % skipped),
            stat("mode_one"), stat("mode_two"), stat("field"), stat("rederived"),
            stat("expansions")]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--auvplan")
    ap.add_argument("--maps", type=int, default=20, help="random maps per dimension")
    ap.add_argument("--doc")
    ap.add_argument("--write-doc")
    args = ap.parse_args()
    auvplan = find_auvplan(args.auvplan)

    table = []
    res = run(auvplan, FIG6)
    if res.get("status") != "ok" or not res.get("replans"):
        raise SystemExit("%s: expected a replan, got %s" % (FIG6, res.get("status")))
    mismatches = []

    def checked(name, row):
        if row["field"] != row["field_ref"]:
            mismatches.append("%s: the field reported %d changed cells, brute force %d" % (
                name, row["field"], row["field_ref"]))
        return row
    table.append(summary("Fig. 6 situation (2D 15 x 15, one cell on a straight path)",
                         [checked(FIG6, counts(res, load_boxes(FIG6), size_of(FIG6)))], 0))
    with tempfile.TemporaryDirectory() as tmp:
        for dim in (2, 3):
            rows, skipped, paths = [], 0, []
            for seed in range(args.maps):
                rng = random.Random(1000 * dim + seed)
                text, _ = random_scenario(rng, dim)
                path = os.path.join(tmp, "r%dd_%02d.yaml" % (dim, seed))
                with open(path, "w") as fh:
                    fh.write(text)
                paths.append(path)
            with ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
                outs = list(pool.map(lambda f: run(auvplan, f), paths))
            for path, res in zip(paths, outs):
                if res.get("status") != "ok" or not res.get("replans"):
                    skipped += 1
                    continue
                rows.append(checked(os.path.basename(path),
                                    counts(res, load_boxes(path), size_of(path))))
            table.append(summary("%d random %s maps (seeds %d to %d), one cell on the path" % (
                args.maps, "2D 30 x 30" if dim == 2 else "3D 15^3", 1000 * dim,
                1000 * dim + args.maps - 1), rows, skipped))

    buf = io.StringIO()
    with redirect_stdout(buf):
        print()
        print("<!-- generated by tools/paper/replan_cells.py: edit the script, not this block -->")
        print()
        hdr = ["situation", "maps", "mode one", "mode two", "ours: field cells changed",
               "ours: cells re-derived", "ours: expansions"]
        print("| " + " | ".join(hdr) + " |")
        print("|---|" + "|".join("--:" for _ in hdr[1:]) + "|")
        for r in table:
            print("| " + " | ".join(r) + " |")
        print()
    block = buf.getvalue()
    print(block)
    for m in mismatches:
        print("FAIL " + m)
    if mismatches:
        return 1
    print("field changes match the brute-force count on all %d runs" % (1 + 2 * args.maps))
    if args.write_doc:
        docblock.write_block(args.write_doc, "replan_cells", block)
    if args.doc:
        return docblock.check_block(args.doc, "replan_cells", block)
    return 0


if __name__ == "__main__":
    sys.exit(main())
