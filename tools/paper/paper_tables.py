#!/usr/bin/env python3
"""Runs the paper-reproduction scenarios and prints the paper's tables.

For every row of tools/scenarios/paper/manifest.json (written by
make_scenarios.py) this runs `auvplan plan FILE --json --repair-stats` and
prints Markdown: first the paper's Tables 1 to 7 side by side with ours, in
the paper's units (L in moves in Tables 1 to 3, Euclidean in 4 to 7;
"energy" = delta_sum) with the relative changes the paper reports, then our
detailed runs (L, num, turn, S1, S2, energy, delta_sum, cost, expansions).

With --check it also asserts the trends that docs/paper.md claims and exits
1 if a claimed trend fails. Each check is either a theorem of exact
optimisation (labelled "exact") or an observation on our reconstructed maps
("observed"); docs/paper.md says which is which. --doc FILE also fails when
the page's generated block (<!-- BEGIN paper_tables --> ... END) differs
from this run; --write-doc FILE rewrites that block.

Usage:
  paper_tables.py [--auvplan PATH] [--scenarios DIR] [--check] [--json FILE]
                  [--doc FILE | --write-doc FILE]
Python 3 standard library only.
"""

import argparse
import io
import json
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from contextlib import redirect_stdout

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import docblock  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
DEFAULT_SCENARIOS = os.path.join(ROOT, "tools", "scenarios", "paper")
BUILD_DIRS = ["build-paper", "build"]
METRICS = ["L", "num", "turn", "S1", "S2", "energy", "delta_sum", "cost"]
EPS = 1e-6  # metrics are printed with a few decimals; compare with slack

# Checks that we know fail on our maps. Each is reported (never hidden) and
# does not fail --check; docs/paper.md discusses every one. A listed check
# that starts to pass is reported too, so the docs can be brought up to date.
_PHYS = ("the paper's weights make across-current moves (4) dearer than upstream-oblique "
         "(3) and upstream (1) ones; physically upstream costs most")
_SAFE = "with c = 0.5 the no-current run already detours for safety; the paper path is shorter"
KNOWN_DEVIATIONS = {
    "t4.x.iso.paper_energy_le_none": _PHYS,
    "t4.x.full.paper_energy_le_none": _PHYS,
    "t5.y.iso.paper_energy_le_none": _PHYS,
    "t5.y.full.paper_energy_le_none": _PHYS,
    "t6.x.iso.paper_energy_le_none": _PHYS,
    "t6.x.full.paper_energy_le_none": _PHYS,
    "t6.y.iso.paper_energy_le_none": _PHYS,
    "t7.z.iso.paper_energy_le_none": _PHYS,
    "t7.z.full.paper_energy_le_none": _PHYS,
    "t6.x.full.paper_L_ge_none": _SAFE,
    "t6.y.full.paper_L_ge_none": _SAFE,
    "p2g.turn_vs_k": ("greedy eq. 6 adds the turn cost only to the next move: after the "
                      "second pop-up a larger k keeps the heading longer and pays more turns "
                      "later (replan path turn 3.57, 4.33, 5.00 at k = 0.5, 1, 3)"),
}


def find_auvplan(explicit):
    if explicit:
        return explicit
    if os.environ.get("AUVPLAN"):
        return os.environ["AUVPLAN"]
    for b in BUILD_DIRS:
        for sub in ("tools/cli/auvplan", "bin/auvplan", "auvplan"):
            p = os.path.join(ROOT, b, sub)
            if os.path.isfile(p) and os.access(p, os.X_OK):
                return p
    sys.exit("paper_tables.py: no auvplan binary; pass --auvplan PATH or set AUVPLAN")


def run(auvplan, path):
    proc = subprocess.run([auvplan, "plan", path, "--json", "--repair-stats"],
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          universal_newlines=True, timeout=600)
    try:
        out = json.loads(proc.stdout)
    except ValueError:
        out = {"status": "bad_output", "error": (proc.stdout + proc.stderr).strip()[:400]}
    out["_exit"] = proc.returncode
    if isinstance(out.get("initial_expansions"), int):
        out.setdefault("initial", {})["expansions"] = out["initial_expansions"]
    return out


def expansions(res, part="initial"):
    """Planner expansions of a run, wherever the CLI reports them."""
    for obj in (res.get(part) or {}, res):
        for key in ("expansions", "planner_expansions"):
            if isinstance(obj.get(key), (int, float)):
                return obj[key]
    return None


def row_metrics(res):
    """Metrics of the path the vehicle drove (the initial plan if no events)."""
    part = res.get("executed") or res.get("initial") or {}
    return part.get("metrics")


def fmt(v, nd=3):
    if v is None:
        return "–"
    if isinstance(v, float) and not float(v).is_integer():
        return ("%%.%df" % nd) % v
    return str(int(v))


def md_table(header, rows):
    lines = ["| " + " | ".join(header) + " |",
             "|" + "|".join("---" if i == 0 else "--:" for i in range(len(header))) + "|"]
    for r in rows:
        lines.append("| " + " | ".join(r) + " |")
    return "\n".join(lines)


def metric_cells(m):
    return [fmt(m.get(k)) if m else "–" for k in METRICS]


def print_table(table, results):
    if table["kind"].startswith("paper_"):
        return
    print("#### " + table["title"])
    print()
    header = ["run"] + METRICS + ["expansions"]
    if table["kind"] == "dynamic":
        rows = []
        for r in table["rows"]:
            res = results[r["file"]]
            ini = res.get("initial", {})
            rows.append(["initial plan"] + metric_cells(ini.get("metrics")) +
                        [fmt(expansions(res))])
            for rp in res.get("replans", []):
                label = "replan after %s moves at %s" % (rp.get("after_moves"), rp.get("at"))
                rows.append([label] + metric_cells(rp.get("metrics")) +
                            [fmt(rp.get("expansions"))])
            rows.append(["executed"] + metric_cells(res.get("executed", {}).get("metrics")) +
                        ["–"])
        print(md_table(header, rows))
    else:
        rows = []
        for r in table["rows"]:
            res = results[r["file"]]
            if res.get("status") != "ok":
                rows.append([r["label"]] + ["%s" % res.get("status")] + [""] * len(METRICS))
                continue
            rows.append([r["label"]] + metric_cells(row_metrics(res)) +
                        [fmt(expansions(res))])
        print(md_table(header, rows))
    print()


# --- the paper's tables side by side --------------------------------------

# The paper's own numbers (Sun, Zhang, Li, Zhu, J. Navigation 2022), as
# printed; docs/paper.md quotes them with the citation.
PAPER_T1 = {0.0: (13, 18, 31), 0.3: (10, 18, 28), 0.5: (6, 16, 22), 0.7: (4, 19, 23)}
PAPER_T2 = {0.0: (6.43, 15, 21.43), 0.5: (6.43, 15, 21.43), 0.8: (5.64, 15, 20.64),
            1.0: (5.22, 15, 20.22)}
PAPER_T3 = {(0.0, 0.0): (10, 8.43, 16, 34.43), (0.5, 2.0): (7, 6, 16, 29),
            (0.2, 8.0): (7, 6, 16, 29)}  # the text's (0.2, 8) names the same column
PAPER_T47 = [("t4", "x", "4", "2D, along x", 35.79, 54, 37.43, 48),
             ("t5", "y", "5", "2D, along y", 35.79, 58, 37.43, 52),
             ("t6", "x", "6", "3D, along x", 22.44, 35.3, 23.76, 32.6),
             ("t6", "y", "–", "3D, along y (ours only)", None, None, None, None),
             ("t7", "z", "7", "3D, along z", 22.44, 33.3, 23.76, 28.6)]


def num2(v):
    if v is None:
        return "–"
    if abs(v - round(v)) < 1e-9:
        return str(int(round(v)))
    return "%.2f" % v


def pct(a, b):
    """Relative change from a to b, in per cent."""
    if a is None or b is None:
        return None
    if abs(a) < 1e-12:
        return 0.0 if abs(b) < 1e-12 else None
    return 100.0 * (b - a) / a


def pct_txt(v):
    return "–" if v is None else ("%+.1f %%" % v).replace("+0.0 %", "0 %").replace("-0.0 %", "0 %")


def pair(*vals):
    return " / ".join(num2(v) if not isinstance(v, str) else v for v in vals)


def executed(results, row):
    return (results[row["file"]].get("executed") or {}).get("metrics") or {}


def n_replans(results, row):
    return len(results[row["file"]].get("replans", []))


def side_by_side(manifest, results):
    t = {tb["id"]: tb for tb in manifest["tables"]}
    out = []
    # Table 1
    rows = t["p1"]["rows"]
    base = executed(results, rows[0])
    p0 = PAPER_T1[0.0]
    out.append("#### Table 1: obstacle coefficient c (k = 0; paper / ours)\n")
    body = []
    for r in rows:
        m = executed(results, r)
        pp = PAPER_T1.get(r["c"], (None, None, None))
        body.append([r["label"], pair(pp[0], m.get("num")), pair(pp[1], m.get("moves")),
                     pair(pp[2], m.get("S1_moves")),
                     pair(pct_txt(pct(p0[0], pp[0])), pct_txt(pct(base.get("num"), m.get("num")))),
                     pair(pct_txt(pct(p0[2], pp[2])),
                          pct_txt(pct(base.get("S1_moves"), m.get("S1_moves")))),
                     str(n_replans(results, r))])
    out.append(md_table(["c", "num", "L (moves)", "S1 = num + L", "num vs c = 0",
                         "S1 vs c = 0", "replans"], body))
    out.append("")
    # Table 2: paper / ours lattice / ours greedy
    lat = t["p2"]["rows"]
    gre = {r["k"]: r for r in t["p2g"]["rows"]}
    out.append("#### Table 2: steering coefficient k (c = 0; paper / ours lattice / ours greedy)\n")
    body = []
    bl, bg = executed(results, lat[0]), executed(results, gre[lat[0]["k"]])
    p0 = PAPER_T2[0.0]
    for r in lat:
        ml, mg = executed(results, r), executed(results, gre[r["k"]])
        pp = PAPER_T2.get(r["k"], (None, None, None))
        body.append([r["label"], pair(pp[0], ml.get("turn"), mg.get("turn")),
                     pair(pp[1], ml.get("moves"), mg.get("moves")),
                     pair(pp[2], ml.get("S2_moves"), mg.get("S2_moves")),
                     pair(pct_txt(pct(p0[0], pp[0])), pct_txt(pct(bl.get("turn"), ml.get("turn"))),
                          pct_txt(pct(bg.get("turn"), mg.get("turn")))),
                     pair(str(n_replans(results, r)), str(n_replans(results, gre[r["k"]])))])
    out.append(md_table(["k", "turn", "L (moves)", "S2 = turn + L", "turn vs k = 0", "replans"],
                        body))
    out.append("")
    # Table 3
    rows = t["p3"]["rows"]
    base = executed(results, rows[0])
    p0 = PAPER_T3[(0.0, 0.0)]
    out.append("#### Table 3: c and k together (lattice; paper / ours)\n")
    body = []
    for r in rows:
        m = executed(results, r)
        pp = PAPER_T3[(r["c"], r["k"])]
        body.append([r["label"], pair(pp[0], m.get("num")), pair(pp[1], m.get("turn")),
                     pair(pp[2], m.get("moves")), pair(pp[3], m.get("S3_moves")),
                     pair(pct_txt(pct(p0[0], pp[0])), pct_txt(pct(base.get("num"), m.get("num")))),
                     pair(pct_txt(pct(p0[1], pp[1])),
                          pct_txt(pct(base.get("turn"), m.get("turn")))),
                     pair(pct_txt(pct(p0[2], pp[2])),
                          pct_txt(pct(base.get("moves"), m.get("moves"))))])
    out.append(md_table(["setting", "num", "turn", "L (moves)", "S3 = num + turn + L",
                         "num vs (0, 0)", "turn vs (0, 0)", "L vs (0, 0)"], body))
    out.append("")
    # Tables 4 to 7
    out.append("#### Tables 4 to 7: original (no current term) and improved (a = 1); "
               "L Euclidean, energy = delta_sum (paper / ours)\n")
    body = []
    for tid, axis, num, label, pl0, pe0, pl1, pe1 in PAPER_T47:
        g = {}
        for r in t[tid]["rows"]:
            if r["axis"] == axis:
                g[(r["variant"], r["model"])] = executed(results, r)
        for variant in ("iso", "full"):
            o, i = g[(variant, "none")], g[(variant, "paper")]
            body.append([num, label, variant,
                         pair(pl0, o.get("L")), pair(pl1, i.get("L")),
                         pair(pct_txt(pct(pl0, pl1)), pct_txt(pct(o.get("L"), i.get("L")))),
                         pair(pe0, o.get("delta_sum")), pair(pe1, i.get("delta_sum")),
                         pair(pct_txt(pct(pe0, pe1)),
                              pct_txt(pct(o.get("delta_sum"), i.get("delta_sum"))))])
    out.append(md_table(["table", "map, current", "ours", "L original", "L improved",
                         "L change", "energy original", "energy improved", "energy change"],
                        body))
    out.append("")
    print("\n".join(out))


# --- trend checks ---------------------------------------------------------

class Checks:
    def __init__(self):
        self.items = []  # (id, kind, ok, detail)

    def add(self, cid, kind, ok, detail):
        self.items.append((cid, kind, ok, detail))

    def report(self):
        failed = 0
        print("### Trend checks")
        print()
        for cid, kind, ok, detail in self.items:
            known = cid in KNOWN_DEVIATIONS
            if ok and not known:
                tag = "PASS"
            elif ok and known:
                tag = "PASS (listed as a known deviation: update docs/paper.md)"
            elif known:
                tag = "KNOWN DEVIATION (" + KNOWN_DEVIATIONS[cid] + ")"
            else:
                tag = "FAIL"
                failed += 1
            print("- %s [%s] %s: %s" % (tag, kind, cid, detail))
        print()
        return failed


def metric(results, row, key):
    m = row_metrics(results[row["file"]])
    return None if m is None else m.get(key)


def monotone(values, allow_exceptions, decreasing=True):
    """Number of steps that break a non-increasing (or non-decreasing) run."""
    breaks = 0
    for a, b in zip(values, values[1:]):
        if (b > a + EPS) if decreasing else (b < a - EPS):
            breaks += 1
    return breaks <= allow_exceptions, breaks


def check_sweep(checks, cid, kind, rows, results, key, allow):
    vals = [metric(results, r, key) for r in rows]
    if any(v is None for v in vals):
        checks.add(cid, kind, False, "a run failed: %s" % vals)
        return
    ok, breaks = monotone(vals, allow)
    checks.add(cid, kind, ok, "%s = %s, %d increase(s), %d allowed" % (
        key, [round(v, 3) for v in vals], breaks, allow))


def run_checks(manifest, results):
    checks = Checks()
    tables = {t["id"]: t for t in manifest["tables"]}

    # More c -> fewer dangerous cells. Exact optimisation guarantees only that
    # the threat sum sum(c/d)/c does not grow; num is a count of cells within
    # r_max and may tick up once, so one exception is allowed (and reported).
    check_sweep(checks, "t1.num_vs_c", "observed, 1 exception allowed", tables["t1"]["rows"],
                results, "num", 1)
    # More k -> smaller turn sum: a theorem for an exact optimum of A + k*turn.
    check_sweep(checks, "t2.turn_vs_k", "exact", tables["t2"]["rows"], results, "turn", 0)
    check_sweep(checks, "t2g.turn_vs_k", "observed, greedy eq. 6, 1 exception allowed",
                tables["t2g"]["rows"], results, "turn", 1)
    t3 = tables["t3"]["rows"]
    cs = sorted({r["c"] for r in t3})
    ks = sorted({r["k"] for r in t3})
    for k in ks:
        rows = sorted((r for r in t3 if r["k"] == k), key=lambda r: r["c"])
        check_sweep(checks, "t3.num_vs_c@k=%g" % k, "observed, 1 exception allowed", rows,
                    results, "num", 1)
    for c in cs:
        rows = sorted((r for r in t3 if r["c"] == c), key=lambda r: r["k"])
        check_sweep(checks, "t3.turn_vs_k@c=%g" % c, "exact", rows, results, "turn", 0)

    # Currents: per axis and variant, compare the models.
    for tid in ("t4", "t5", "t6", "t7"):
        rows = tables[tid]["rows"]
        groups = {}
        for r in rows:
            groups.setdefault((r["axis"], r["variant"]), {})[r["model"]] = r
        for (axis, variant), g in sorted(groups.items()):
            base = "%s.%s.%s" % (tid, axis, variant)
            exact = "exact" if variant == "iso" else "observed"
            m = {mod: row_metrics(results[g[mod]["file"]]) for mod in g}
            if any(v is None for v in m.values()):
                checks.add(base, exact, False, "a run failed")
                continue
            none, paper, energy = m["none"], m["paper"], m["energy"]
            checks.add(base + ".paper_L_ge_none", exact, paper["L"] >= none["L"] - EPS,
                       "L paper %.3f vs none %.3f" % (paper["L"], none["L"]))
            checks.add(base + ".paper_delta_le_none", exact,
                       paper["delta_sum"] <= none["delta_sum"] + EPS,
                       "delta_sum paper %.3f vs none %.3f" % (paper["delta_sum"],
                                                              none["delta_sum"]))
            checks.add(base + ".paper_energy_le_none", "observed",
                       paper["energy"] <= none["energy"] + EPS,
                       "energy paper %.3f vs none %.3f" % (paper["energy"], none["energy"]))
            checks.add(base + ".energy_le_paper", exact,
                       energy["energy"] <= paper["energy"] + EPS,
                       "energy energy-model %.3f vs paper %.3f" % (energy["energy"],
                                                                   paper["energy"]))
            checks.add(base + ".energy_le_none", exact,
                       energy["energy"] <= none["energy"] + EPS,
                       "energy energy-model %.3f vs none %.3f" % (energy["energy"],
                                                                  none["energy"]))

    # Dynamic obstacles: the vehicle arrives and the map did change its path.
    for r in tables["dynamic"]["rows"]:
        res = results[r["file"]]
        path = res.get("executed", {}).get("path") or []
        ok = res.get("status") == "ok" and len(res.get("replans", [])) >= 1 and bool(path)
        checks.add("dynamic.replanned", "observed", ok, "status %s, %d replan(s)" % (
            res.get("status"), len(res.get("replans", []))))
    return checks


def paper_checks(checks, manifest, results):
    """Trends of the paper's Tables 1 to 3, on the runs with pop-ups."""
    t = {tb["id"]: tb for tb in manifest["tables"]}

    def vals(rows, key):
        return [executed(results, r).get(key) for r in rows]

    for cid, rows, key in (("p1.num_vs_c", t["p1"]["rows"], "num"),
                           ("p2.turn_vs_k", t["p2"]["rows"], "turn"),
                           ("p2g.turn_vs_k", t["p2g"]["rows"], "turn")):
        v = vals(rows, key)
        if any(x is None for x in v):
            checks.add(cid, "observed", False, "a run failed: %s" % v)
            continue
        ok, breaks = monotone(v, 0)
        checks.add(cid, "observed (executed path, with replans)", ok,
                   "%s = %s, %d increase(s)" % (key, [round(x, 3) for x in v], breaks))
    rows = t["p3"]["rows"]
    m = [executed(results, r) for r in rows]
    for r, x in zip(rows[1:], m[1:]):
        for key in ("num", "turn"):
            checks.add("p3.%s_le_c0k0@%s" % (key, r["label"].replace(" ", "")),
                       "observed (executed path, with replans)",
                       x.get(key) is not None and x[key] <= m[0][key] + EPS,
                       "%s %s vs %s at c = 0, k = 0" % (key, x.get(key), m[0].get(key)))


def generated_block(manifest, results):
    buf = io.StringIO()
    with redirect_stdout(buf):
        print()
        print("<!-- generated by tools/paper/paper_tables.py: edit the script, not this block -->")
        print()
        print("### The paper's tables beside ours")
        print()
        side_by_side(manifest, results)
        print("### Our runs in full")
        print()
        for t in manifest["tables"]:
            print_table(t, results)
    return buf.getvalue()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--auvplan", help="path to the auvplan binary (default: $AUVPLAN, or "
                    "build-paper/ or build/ under the source tree)")
    ap.add_argument("--scenarios", default=DEFAULT_SCENARIOS, help="scenario directory")
    ap.add_argument("--check", action="store_true", help="assert the claimed trends")
    ap.add_argument("--json", help="also write the raw CLI results to this file")
    ap.add_argument("--doc", help="fail when this page's paper_tables block differs")
    ap.add_argument("--write-doc", help="rewrite this page's paper_tables block")
    args = ap.parse_args()

    auvplan = find_auvplan(args.auvplan)
    with open(os.path.join(args.scenarios, "manifest.json")) as fh:
        manifest = json.load(fh)
    files = sorted({r["file"] for t in manifest["tables"] for r in t["rows"]})
    # one CLI process per scenario, as many at a time as there are cores
    with ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
        outs = pool.map(lambda f: run(auvplan, os.path.join(args.scenarios, f)), files)
    results = dict(zip(files, outs))
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(results, fh, indent=1)

    block = generated_block(manifest, results)
    print(block)
    bad = [f for f, res in results.items() if res.get("status") != "ok"]
    for f in bad:
        print("run %s: status %s (exit %s) %s" % (f, results[f].get("status"),
                                                 results[f]["_exit"],
                                                 results[f].get("error", "")))
    if args.write_doc:
        docblock.write_block(args.write_doc, "paper_tables", block)
    doc_bad = docblock.check_block(args.doc, "paper_tables", block) if args.doc else 0
    if not args.check:
        return 1 if doc_bad else 0
    checks = run_checks(manifest, results)
    paper_checks(checks, manifest, results)
    failed = checks.report()
    if bad:
        print("%d scenario(s) did not plan" % len(bad))
    if failed or bad or doc_bad:
        print("paper trend check: %d claimed trend(s) failed%s" % (
            failed, ", and docs/paper.md is stale" if doc_bad else ""))
        return 1
    print("paper trend check: all claimed trends hold")
    return 0


if __name__ == "__main__":
    sys.exit(main())
