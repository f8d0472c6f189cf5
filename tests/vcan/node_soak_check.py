#!/usr/bin/env python3
"""Checks the soak part of node_e2e_inside.sh: the node's frames
(0x18A00020-2F) and the Goal frames from candump -L, and the memory samples
(one line per Goal switch: "t=S VmRSS=kB RssAnon=kB VmHWM=kB").

- RSS flat: RssAnon grows by at most RSS_ANON_MAX_GROWTH_KB and VmRSS by at
  most VM_RSS_MAX_GROWTH_KB from the first sample to any later one;
- no counter stuck: in every WINDOW_S window the Heartbeat UptimeS and the
  DiagnosticsRx FramesReceived and FramesMalformed and DiagnosticsPlanner
  Expansions go up, and every rolling counter of the node steps +1 mod 16;
- plans keep coming: a complete PlanHeader + waypoints in every WINDOW_S
  window, the last Goal's plan among them.
- with PLAN_ONCE (the node map's `auvplan-node --plan-once` line, e.g.
  tests/node/maps/node_e2e.plan): the node's plan 1 (the map's start to its
  goal, before the first Goal frame) is complete and its waypoints have the
  line's cell count and FNV-1a path hash, so the plan on the bus is the one
  the host build plans, bit for bit, whichever build the node is.
Prints the samples, counters and plan count. Exit 0 when every check passes.

usage: node_soak_check.py DBC CANDUMP_LOG MEM_SAMPLES SOAK_SECONDS [PLAN_ONCE]
"""
import os
import re
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import node_e2e_check as e2e  # noqa: E402  (parse_dbc, decode, read_log)

RSS_ANON_MAX_GROWTH_KB = 16   # 4 pages: no allocation after start-up
VM_RSS_MAX_GROWTH_KB = 256    # VmRSS also counts file pages (code first run late)
WINDOW_S = 5.0
COUNTED = {"Heartbeat": ["UptimeS"], "DiagnosticsRx": ["FramesReceived", "FramesMalformed"],
           "DiagnosticsPlanner": ["Expansions"]}


def path_hash(cells):
    """FNV-1a over x, y, z of each cell as 4 little-endian bytes (tools/node/main.cpp, --plan-once)."""
    h = 0xCBF29CE484222325
    for cell in cells:
        for v in cell:
            for b in range(4):
                h ^= ((v & 0xFFFFFFFF) >> (8 * b)) & 0xFF
                h = (h * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return h


def main():
    dbc, log, mem_path, soak_s = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4])
    plan_once = sys.argv[5] if len(sys.argv) > 5 else None
    messages = e2e.parse_dbc(dbc)
    frames = e2e.read_log(log)
    failures = []

    def check(ok, msg):
        if not ok:
            failures.append(msg)
            print(f"node_soak_check: FAIL: {msg}")
        return ok

    series = {k: [] for k in COUNTED}
    counters = {}
    plans, cur = [], None
    goals = []
    for t, fid, ext, data in frames:
        if not ext:
            continue
        if fid == 0x18A00013:
            goals.append(t)
            continue
        if not 0x18A00020 <= fid <= 0x18A0002F:
            continue
        dec = e2e.decode(messages, fid, data)
        if not check(dec is not None, f"undecodable node frame {fid:08X}#{data.hex()}"):
            continue
        name, s = dec
        counters.setdefault(name, []).append(s["Counter"])
        if name in series:
            series[name].append((t, s))
        if name == "PlanHeader":
            cur = {"id": s["PlanId"], "count": s["WaypointCount"], "t": t, "n": 0, "cells": []}
            plans.append(cur)
        elif name == "Waypoint" and cur is not None:
            if s["PlanIdLow"] == cur["id"] & 0xFF and s["Sequence"] == cur["n"]:
                cur["n"] += 1
                cur["t_end"] = t
                cur["cells"].append((s["CellX"], s["CellY"], s["CellZ"]))
    if not check(frames and series["Heartbeat"], "no heartbeats in the soak log"):
        return 1
    t0 = series["Heartbeat"][0][0]
    t1 = series["Heartbeat"][-1][0]
    check(t1 - t0 >= soak_s - 2, f"heartbeats span {t1 - t0:.1f} s of a {soak_s:.0f} s soak")

    for name, vals in counters.items():
        bad = sum(1 for a, b in zip(vals, vals[1:]) if (b - a) % 16 != 1)
        check(bad == 0, f"{name}: rolling counter not +1 mod 16 at {bad} of {len(vals) - 1} steps")
    # every window of WINDOW_S from the first Goal (the soak's start; the
    # node's start-up before it may take longer than a window under TCG):
    # each counted signal went up
    w = goals[0] if goals else t0
    windows = 0
    while w + WINDOW_S <= t1 + 1e-6:
        windows += 1
        for name, sigs in COUNTED.items():
            inside = [s for t, s in series[name] if w <= t <= w + WINDOW_S]
            for sig in sigs:
                vals = [s[sig] for s in inside]
                check(len(vals) >= 2 and vals[-1] != vals[0],
                      f"{name}.{sig} stuck in [{w - t0:.1f}, {w - t0 + WINDOW_S:.1f}] s: {vals}")
        done = [p for p in plans if p["n"] == p["count"] and w <= p.get("t_end", -1) <= w + WINDOW_S]
        check(bool(done), f"no complete plan in [{w - t0:.1f}, {w - t0 + WINDOW_S:.1f}] s")
        w += WINDOW_S
    check(windows >= 1, "soak shorter than one window")
    complete = [p for p in plans if p["n"] == p["count"] and p["count"] > 0]
    if goals:
        check(any(p["t"] > goals[-1] for p in complete), "no complete plan after the last Goal")

    if plan_once:
        with open(plan_once, encoding="ascii") as f:
            ref = re.search(r"(\d+) cells, path hash ([0-9a-f]{16})", f.read())
        if check(ref is not None, f"{plan_once}: no 'N cells, path hash H' in it"):
            n_ref, h_ref = int(ref.group(1)), int(ref.group(2), 16)
            first = [p for p in plans if p["id"] == 1 and (not goals or p["t"] < goals[0])]
            if check(bool(first) and first[0]["n"] == first[0]["count"],
                     "plan 1 (the map's start to goal) is not complete on the bus before the first Goal"):
                cells = first[0]["cells"]
                h = path_hash(cells)
                print(f"node_soak_check: plan 1 on the bus: {len(cells)} cells, path hash {h:016x} "
                      f"({os.path.basename(plan_once)}: {n_ref} cells, {h_ref:016x})")
                check(len(cells) == n_ref and h == h_ref,
                      f"plan 1 on the bus is not the plan of {plan_once}")

    samples, partial = [], 0
    with open(mem_path, encoding="ascii") as f:
        for line in f:
            kv = dict(x.split("=", 1) for x in line.split() if "=" in x)
            if all(k in kv for k in ("t", "VmRSS", "RssAnon")):
                samples.append({k: int(v) for k, v in kv.items()})
            else:
                partial += 1  # /proc read cut short (the node exiting, a signal)
    # one sample per Goal switch (1.5 s, longer when TCG is slow)
    if check(len(samples) >= max(2, int(soak_s / 4)), f"{len(samples)} memory samples in {soak_s:.0f} s"):
        first = samples[0]
        for key, bound in (("RssAnon", RSS_ANON_MAX_GROWTH_KB), ("VmRSS", VM_RSS_MAX_GROWTH_KB)):
            top = max(s[key] for s in samples)
            check(top - first[key] <= bound,
                  f"{key} grew from {first[key]} kB to {top} kB (bound +{bound} kB)")
        step = max(1, len(samples) // 10)
        print("node_soak_check: memory (t s: VmRSS/RssAnon kB): " + ", ".join(
            f"{s['t']}: {s['VmRSS']}/{s['RssAnon']}" for s in samples[::step] + [samples[-1]]))
    check(partial <= 1, f"{partial} incomplete memory samples")
    last = {name: series[name][-1][1] for name in series if series[name]}
    firsts = {name: series[name][0][1] for name in series if series[name]}
    print(f"node_soak_check: {t1 - t0:.1f} s, {len(complete)} complete plans of {len(plans)} headers, "
          f"{len(goals)} goals, {windows} windows of {WINDOW_S:.0f} s")
    for name, sigs in COUNTED.items():
        if name in last:
            print(f"node_soak_check: {name}: " + ", ".join(
                f"{sig} {firsts[name][sig]} -> {last[name][sig]}" for sig in sigs))
    if failures:
        print(f"node_soak_check: verdict FAIL ({len(failures)} problems)")
        return 1
    print("node_soak_check: verdict PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
