#!/usr/bin/env python3
"""The paper's trial-and-error choice of c and k against `auvplan tune`.

Objective: the paper's Table 3 score S3 with L in moves (num + turn +
moves), summed over a set of maps, static runs, lattice mode, no current
(a = 0). Maps: the paper map (tools/scenarios/paper/map3d_static.yaml with c
and k replaced) and 20 seeded random 15^3 maps, written to a temporary
directory: maps 0 to 9 are the training set, 10 to 19 are held out.

Settings compared:
- the paper's picks: c = 0.5, k = 2 (its Table 3) and c = 0.2, k = 8 (its text);
- trial and error: the best of the settings the paper tried (c in
  {0, 0.3, 0.5, 0.7} x k in {0, 0.5, 0.8, 1}, plus its two picks and k = 3,
  6, 9 at c = 0), chosen on the training maps;
- `auvplan tune --objective S3_moves --c 0:1 --k 0:9 --a 0:0` on the
  training maps (default grid of 5 points per axis, 3 refinement rounds).
Every setting is then scored on the held-out maps, and the paper map is
tuned and scored on its own (in-sample: one map).

Prints one Markdown table; --doc FILE fails when the page's tune_vs_paper
block differs from this run, --write-doc FILE rewrites it.
Usage: tune_vs_paper.py [--auvplan PATH] [--doc FILE | --write-doc FILE]
Python 3 standard library only.
"""

import argparse
import io
import json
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
PAPER_MAP = os.path.normpath(os.path.join(HERE, "..", "scenarios", "paper", "map3d_static.yaml"))
PICKS = [(0.5, 2.0), (0.2, 8.0)]
TRIED = sorted(set([(c, k) for c in (0.0, 0.3, 0.5, 0.7) for k in (0.0, 0.5, 0.8, 1.0)] +
                   PICKS + [(0.0, 3.0), (0.0, 6.0), (0.0, 9.0)]))
N_MAPS = 20


def random_map(seed):
    rng = random.Random(seed)
    size, start, goal = [15, 15, 15], [1, 1, 1], [13, 14, 14]
    boxes = []
    while len(boxes) < 6:
        lo = [rng.randrange(0, 15) for _ in range(3)]
        hi = [min(14, a + rng.randrange(1, 4)) for a in lo]
        if any(all(lo[i] - 1 <= p[i] <= hi[i] + 1 for i in range(3)) for p in (start, goal)):
            continue
        boxes.append((lo, hi))
    lines = ["grid: {size: %s, corner_cutting: false}" % size, "start: %s" % start,
             "goal: %s" % goal, "obstacles:"]
    lines += ["  - box: [%s, %s]" % (lo, hi) for lo, hi in boxes]
    lines += ["cost:", "  obstacle: {c: 0.5, r_min: 0.5, r_max: 3.0}",
              "  turn: {k: 1, mode: lattice}"]
    return "\n".join(lines) + "\n"


def tune(auvplan, files, extra):
    cmd = [auvplan, "tune"] + files + ["--objective", "S3_moves", "--a", "0:0", "--json",
                                       "--jobs", "2"] + extra
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          universal_newlines=True, timeout=600)
    try:
        return json.loads(proc.stdout)
    except ValueError:
        raise SystemExit("tune failed (exit %d): %s" % (proc.returncode, proc.stderr[:400]))


def score(auvplan, files, c, k):
    out = tune(auvplan, files, ["--c", "%r:%r" % (c, c), "--k", "%r:%r" % (k, k),
                                "--points", "1", "--rounds", "0", "--baseline",
                                "%r,%r,0" % (c, k)])
    v = out["best"]["objective"]
    return float("inf") if v is None else v


def tuned(auvplan, files):
    out = tune(auvplan, files, ["--c", "0:1", "--k", "0:9"])
    return out["best"]["c"], out["best"]["k"], out["evaluations"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--auvplan")
    ap.add_argument("--doc")
    ap.add_argument("--write-doc")
    args = ap.parse_args()
    auvplan = find_auvplan(args.auvplan)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        maps = []
        for seed in range(N_MAPS):
            path = os.path.join(tmp, "rand3d_%02d.yaml" % seed)
            with open(path, "w") as fh:
                fh.write(random_map(5000 + seed))
            maps.append(path)
        train, held = maps[:N_MAPS // 2], maps[N_MAPS // 2:]
        paper = [PAPER_MAP]

        with ThreadPoolExecutor(max_workers=2) as pool:  # each tune has 2 jobs too
            tried_train = dict(zip(TRIED, pool.map(lambda ck: score(auvplan, train, *ck),
                                                   TRIED)))
            tried_paper = dict(zip(TRIED, pool.map(lambda ck: score(auvplan, paper, *ck),
                                                   TRIED)))
        trial = min(TRIED, key=lambda ck: (tried_train[ck], ck))
        tc, tk, n_eval = tuned(auvplan, train)
        settings = [("paper's Table 3 pick", PICKS[0]), ("paper's text pick", PICKS[1]),
                    ("trial and error over the paper's %d settings" % len(TRIED), trial),
                    ("auvplan tune (%d points)" % n_eval, (tc, tk))]
        trial_p = min(TRIED, key=lambda ck: (tried_paper[ck], ck))
        pc, pk, _ = tuned(auvplan, paper)
        paper_best = {"paper's Table 3 pick": PICKS[0], "paper's text pick": PICKS[1],
                      "trial and error": trial_p, "auvplan tune": (pc, pk)}
        for label, (c, k) in settings:
            short = label.split(" over")[0].split(" (")[0]
            pck = paper_best[short]
            rows.append([label, "%.4g, %.4g" % (c, k),
                         "%.2f" % (tried_train[(c, k)] if (c, k) in tried_train
                                   else score(auvplan, train, c, k)),
                         "%.2f" % score(auvplan, held, c, k),
                         "%.4g, %.4g" % pck, "%.2f" % (tried_paper[pck] if pck in tried_paper
                                                      else score(auvplan, paper, *pck))])
    buf = io.StringIO()
    with redirect_stdout(buf):
        print()
        print("<!-- generated by tools/paper/tune_vs_paper.py: edit the script, not this block -->")
        print()
        hdr = ["setting (chosen on the 10 training maps)", "c, k", "S3 training (10 maps)",
               "S3 held out (10 maps)", "c, k chosen on the paper map", "S3 paper map"]
        print("| " + " | ".join(hdr) + " |")
        print("|---|---|--:|--:|---|--:|")
        for r in rows:
            print("| " + " | ".join(r) + " |")
        print()
    block = buf.getvalue()
    print(block)
    if args.write_doc:
        docblock.write_block(args.write_doc, "tune_vs_paper", block)
    if args.doc:
        return docblock.check_block(args.doc, "tune_vs_paper", block)
    return 0


if __name__ == "__main__":
    sys.exit(main())
