#!/usr/bin/env python3
"""Checks the restart part of node_faults_inside.sh (run 3) from its own
candump -L log: the node's frames (0x18A00020-2F) and the phase markers
(0x18DA0F01, first byte = phase).

Phases: 0C node A starts (--idle, boot counter file) and gets a Goal, its
plan published through a tbf trickle; 0D A was killed with SIGKILL in the
middle of that publication; 0E node B starts with the same counter file;
0F B gets the Goal again; 10 a replan through a faster trickle; 11 B got
SIGTERM while publishing it; 12 end.

What a receiver must see: A's plan cut short; B's first frame a Heartbeat
in idle with a new Epoch and PlanId 0; B's plans numbered from 1 again,
complete and valid; the plan in flight at SIGTERM finished after the
signal; and a receiver that drops its plan in assembly on an Epoch change
never assembles a plan from frames of both runs.
Exit 0 when every check passes, 1 otherwise (each failure printed).

usage: node_restart_check.py DBC SCENARIO.json CANDUMP_LOG
"""
import json
import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import node_e2e_check as e2e  # noqa: E402  (parse_dbc, decode, read_log, Grid)

MARKER_ID = 0x18DA0F01
VEHICLE = (2, 5, 2)   # sent as VehiclePosition to both runs
GOAL = (37, 5, 2)     # sent as Goal to both runs
IDLE = 0


def receiver(messages, frames):
    """A receiver with the Epoch rule: a plan is a header and then its
    waypoints in sequence with the header's low id byte; a new header, a
    gap or a Heartbeat with another Epoch drops the plan in assembly.
    Returns the plans (complete or not) with the times of their frames,
    the heartbeats and the problems seen."""
    plans, hbs, problems = [], [], []
    cur, epoch = None, None
    for t, fid, ext, data in frames:
        if not ext or not 0x18A00020 <= fid <= 0x18A0002F:
            continue
        dec = e2e.decode(messages, fid, data)
        if dec is None:
            problems.append(f"undecodable node frame {fid:08X}#{data.hex()} at {t:.6f}")
            continue
        name, s = dec
        if name == "Heartbeat":
            hbs.append((t, s))
            if epoch is not None and s["Epoch"] != epoch and cur is not None:
                cur["dropped"] = "epoch change"
                cur = None
            epoch = s["Epoch"]
        elif name == "PlanHeader":
            cur = {"id": s["PlanId"], "count": s["WaypointCount"], "epoch": epoch, "times": [t],
                   "cells": [], "dropped": None}
            plans.append(cur)
        elif name == "Waypoint":
            if cur is None:
                continue  # no plan in assembly: ignored
            if s["PlanIdLow"] != cur["id"] & 0xFF or s["Sequence"] != len(cur["cells"]):
                cur["dropped"] = f"PlanIdLow {s['PlanIdLow']} seq {s['Sequence']} after {len(cur['cells'])}"
                cur = None
                continue
            cur["times"].append(t)
            cur["cells"].append((s["CellX"], s["CellY"], s["CellZ"]))
            if len(cur["cells"]) == cur["count"]:
                cur = None
    return plans, hbs, problems


def complete(p):
    return p["dropped"] is None and p["count"] > 0 and len(p["cells"]) == p["count"]


def main():
    dbc, scenario_path, log = sys.argv[1:4]
    messages = e2e.parse_dbc(dbc)
    with open(scenario_path, encoding="utf-8") as f:
        grid = e2e.Grid(json.load(f))
    frames = e2e.read_log(log)
    failures = []

    def check(ok, msg):
        if not ok:
            failures.append(msg)
            print(f"node_restart_check: FAIL: {msg}")
        return ok

    m = {}
    for t, fid, _, data in frames:
        if fid == MARKER_ID and data:
            m.setdefault(data[0], t)
    for k in (0x0C, 0x0D, 0x0E, 0x0F, 0x10, 0x11, 0x12):
        if not check(k in m, f"marker {k:02X} not in the log"):
            return 1
    plans, hbs, problems = receiver(messages, frames)
    for p in problems:
        check(False, p)
    node_frames = [f for f in frames if f[2] and 0x18A00020 <= f[1] <= 0x18A0002F]
    a_frames = [f for f in node_frames if m[0x0C] < f[0] < m[0x0E]]
    b_frames = [f for f in node_frames if f[0] > m[0x0E]]
    check(not [f for f in node_frames if m[0x0D] + 0.25 < f[0] < m[0x0E]],
          "node frames between the SIGKILL (+0.25 s) and the restart")
    hb_a = [(t, s) for t, s in hbs if t < m[0x0E]]
    hb_b = [(t, s) for t, s in hbs if t > m[0x0E]]
    if not check(hb_a and hb_b, f"heartbeats: {len(hb_a)} from run A, {len(hb_b)} from run B"):
        return 1
    ea = {s["Epoch"] for _, s in hb_a}
    eb = {s["Epoch"] for _, s in hb_b}
    check(len(ea) == 1 and len(eb) == 1 and ea != eb,
          f"Epoch: run A {sorted(ea)}, run B {sorted(eb)} (one each, different)")
    check(hb_a[0][1]["State"] == IDLE and hb_a[0][1]["PlanId"] == 0, f"run A first heartbeat {hb_a[0][1]}")

    # A: killed in the middle of its first plan's publication
    pa = [p for p in plans if m[0x0C] < p["times"][0] < m[0x0D]]
    if check(len(pa) == 1, f"run A: {len(pa)} plan headers before the SIGKILL (expected 1)"):
        p = pa[0]
        check(p["id"] == 1, f"run A: plan id {p['id']}, expected 1")
        check(0 < len(p["cells"]) < p["count"],
              f"run A: plan {p['id']} has {len(p['cells'])} of {p['count']} waypoints: the SIGKILL "
              "did not come in the middle of the publication")
        check(p["dropped"] == "epoch change", f"run A: the cut plan was not dropped on the Epoch change ({p['dropped']})")
        print(f"node_restart_check: run A (epoch {sorted(ea)}): plan {p['id']} cut at "
              f"{len(p['cells'])}/{p['count']} waypoints by SIGKILL")

    # B: back in idle, first frame a heartbeat, nothing planned before the Goal
    if check(bool(b_frames), "run B sent nothing"):
        t0, fid0, _, data0 = b_frames[0]
        dec = e2e.decode(messages, fid0, data0)
        check(dec is not None and dec[0] == "Heartbeat",
              f"run B: first frame {dec[0] if dec else hex(fid0)}, expected a Heartbeat")
    before_goal = [s for t, s in hb_b if t < m[0x0F]]
    check(len(before_goal) >= 1 and all(s["State"] == IDLE and s["PlanId"] == 0 for s in before_goal),
          f"run B before the Goal: heartbeats {before_goal} (expected idle, PlanId 0)")
    check(not [p for p in plans if m[0x0E] < p["times"][0] < m[0x0F]], "run B published before the Goal")

    # B: plans again from PlanId 1; a complete, valid plan
    pb = [p for p in plans if p["times"][0] > m[0x0F]]
    if check(len(pb) >= 2, f"run B: {len(pb)} plans after the Goal (expected 1 and the replan)"):
        check([p["id"] for p in pb[:2]] == [1, 2], f"run B: plan ids {[p['id'] for p in pb]}, expected 1, 2")
        for p in pb[:2]:
            if check(complete(p), f"run B: plan {p['id']} {len(p['cells'])}/{p['count']} ({p['dropped']})"):
                problem = grid.path_problem(p["cells"], VEHICLE, GOAL)
                check(problem is None, f"run B: plan {p['id']}: {problem}")
            check(p["epoch"] in eb, f"run B: plan {p['id']} assembled under Epoch {p['epoch']}")
        # SIGTERM in the middle of plan 2; it was finished after the signal
        p2 = pb[1]
        check(m[0x10] < p2["times"][0] < m[0x11] < p2["times"][-1],
              f"SIGTERM: plan 2 header {p2['times'][0] - m[0x11]:+.3f} s, last waypoint "
              f"{p2['times'][-1] - m[0x11]:+.3f} s from the signal (expected header before, end after)")
        after = len([t for t in p2["times"] if t > m[0x11]])
        print(f"node_restart_check: run B (epoch {sorted(eb)}): plans {[p['id'] for p in pb]}, "
              f"plan 2 had {after} of {len(p2['times'])} frames to go at SIGTERM, finished "
              f"{p2['times'][-1] - m[0x11]:.3f} s after it")

    # Never a plan mixed from two runs: every complete plan's frames lie in one run.
    for p in plans:
        if complete(p):
            runs = {"A" if t < m[0x0E] else "B" for t in p["times"]}
            check(len(runs) == 1, f"plan {p['id']} assembled from frames of runs {sorted(runs)}")
    print(f"node_restart_check: {len(a_frames)} frames from run A, {len(b_frames)} from run B, "
          f"{sum(complete(p) for p in plans)} complete plans")
    if failures:
        print(f"node_restart_check: verdict FAIL ({len(failures)} problems)")
        return 1
    print("node_restart_check: verdict PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
