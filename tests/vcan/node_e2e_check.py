#!/usr/bin/env python3
"""Checks a `candump -L` log of the auvplan-node e2e run (node_e2e_inside.sh).

Decodes every frame with the DBC (parsed here, stdlib only) and asserts:
- a plan from the vehicle to the CAN goal arrives before the obstacle report;
- every plan's waypoints are contiguous (Sequence 0..n-1, the header's
  PlanIdLow) and form a valid 8/26-neighbour path (free cells, no corner
  cutting) from the vehicle to the goal;
- after the obstacle report a new plan (new PlanId) avoids the obstacle;
- heartbeats come at 1 Hz: each within 0.4 s of a fixed 1 s schedule
  (candump timestamps);
- DiagnosticsRx counts the malformed frames that were sent.
Prints the latency from the obstacle report to the first waypoint of the new
plan. Exit 0 on success, 1 with a reason otherwise.

usage: node_e2e_check.py DBC SCENARIO.json CANDUMP_LOG --goal X,Y,Z --vehicle X,Y,Z
       --obstacle X,Y,Z,X,Y,Z --malformed N
"""
import argparse
import json
import re
import sys


def parse_dbc(path):
    """{frame_id: (name, {signal: (start, length, signed, factor, offset)})}"""
    messages = {}
    current = None
    bo = re.compile(r"^BO_\s+(\d+)\s+(\w+)\s*:\s*(\d+)")
    sg = re.compile(r"^\s*SG_\s+(\w+)\s*:\s*(\d+)\|(\d+)@1([+-])\s*\(([^,]+),([^)]+)\)")
    with open(path, encoding="ascii") as f:
        for line in f:
            m = bo.match(line)
            if m:
                frame_id = int(m.group(1)) & 0x1FFFFFFF  # bit 31 flags extended
                current = (m.group(2), {})
                messages[frame_id] = current
                continue
            m = sg.match(line)
            if m and current is not None:
                current[1][m.group(1)] = (int(m.group(2)), int(m.group(3)), m.group(4) == "-",
                                          float(m.group(5)), float(m.group(6)))
            elif line.strip() == "":
                current = None
    return messages


def decode(messages, frame_id, data):
    if frame_id not in messages or len(data) != 8:
        return None
    name, signals = messages[frame_id]
    word = int.from_bytes(data, "little")
    out = {}
    for sig, (start, length, signed, factor, offset) in signals.items():
        raw = (word >> start) & ((1 << length) - 1)
        if signed and raw & (1 << (length - 1)):
            raw -= 1 << length
        value = raw * factor + offset
        out[sig] = int(value) if factor == 1.0 and offset == 0.0 else value
    return name, out


def read_log(path):
    line_re = re.compile(r"^\((\d+\.\d+)\)\s+(\S+)\s+([0-9A-Fa-f]+)#([0-9A-Fa-f]*)$")
    frames = []
    with open(path, encoding="ascii", errors="replace") as f:
        for line in f:
            m = line_re.match(line.strip())
            if not m:
                continue
            ident = m.group(3)
            data = bytes.fromhex(m.group(4)) if len(m.group(4)) % 2 == 0 else b""
            frames.append((float(m.group(1)), int(ident, 16), len(ident) == 8, data))
    return frames


def cell_arg(text, n=3):
    parts = [int(v) for v in text.split(",")]
    if len(parts) != n:
        raise argparse.ArgumentTypeError(f"expected {n} comma-separated integers")
    return tuple(parts)


class Grid:
    def __init__(self, scenario):
        size = scenario["grid"]["size"]
        self.dims = tuple(size) + ((1,) if len(size) == 2 else ())
        self.dim = len(size)
        self.corner_cutting = scenario["grid"].get("corner_cutting", False)
        self.blocked = set()
        for ob in scenario.get("obstacles", []):
            if "box" in ob:
                self.add_box(ob["box"][0], ob["box"][1])
            elif "cell" in ob:
                self.add_box(ob["cell"], ob["cell"])

    def add_box(self, lo, hi):
        lo = tuple(lo) + (0,) * (3 - len(lo))
        hi = tuple(hi) + (0,) * (3 - len(hi))
        for x in range(lo[0], hi[0] + 1):
            for y in range(lo[1], hi[1] + 1):
                for z in range(lo[2], hi[2] + 1):
                    self.blocked.add((x, y, z))

    def free(self, c):
        return all(0 <= c[i] < self.dims[i] for i in range(3)) and c not in self.blocked

    def path_problem(self, cells, start, goal):
        if not cells:
            return "empty path"
        if cells[0] != start:
            return f"starts at {cells[0]}, not at the vehicle {start}"
        if cells[-1] != goal:
            return f"ends at {cells[-1]}, not at the goal {goal}"
        for k, c in enumerate(cells):
            if not self.free(c):
                return f"waypoint {k} {c} is not a free cell"
            if k == 0:
                continue
            a = cells[k - 1]
            d = tuple(c[i] - a[i] for i in range(3))
            if max(abs(v) for v in d) != 1 or (self.dim == 2 and d[2] != 0):
                return f"move {k} {a} -> {c} is not an {8 if self.dim == 2 else 26}-neighbour move"
            if not self.corner_cutting:
                for m in range(1, 8):
                    b = tuple(a[i] + (d[i] if m & (1 << i) else 0) for i in range(3))
                    if not self.free(b):
                        return f"move {k} {a} -> {c} cuts the corner of {b}"
        return None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dbc")
    ap.add_argument("scenario")
    ap.add_argument("log")
    ap.add_argument("--goal", type=cell_arg, required=True)
    ap.add_argument("--vehicle", type=cell_arg, required=True)
    ap.add_argument("--obstacle", type=lambda t: cell_arg(t, 6), required=True)
    ap.add_argument("--malformed", type=int, required=True)
    args = ap.parse_args()

    messages = parse_dbc(args.dbc)
    with open(args.scenario, encoding="utf-8") as f:
        grid = Grid(json.load(f))
    frames = read_log(args.log)
    ids = {name: fid for fid, (name, _) in messages.items()}
    failures = []

    def fail(msg):
        failures.append(msg)
        print(f"node_e2e_check: FAIL: {msg}")

    # Assemble plans as a receiver would.
    plans = []  # dicts: id, count, t_header, t_first, cells, complete
    building = None
    obstacle_t = None
    heartbeats = []
    diag_rx = []
    for t, fid, ext, data in frames:
        if not ext:
            continue
        dec = decode(messages, fid, data)
        if fid == ids["ObstacleReport"] and dec is not None and obstacle_t is None:
            s = dec[1]
            box = (s["MinX"], s["MinY"], s["MinZ"], s["MaxX"], s["MaxY"], s["MaxZ"])
            if box == args.obstacle and s["Action"] == 0:
                obstacle_t = t
        if dec is None:
            continue
        name, s = dec
        if name == "PlanHeader":
            building = {"id": s["PlanId"], "count": s["WaypointCount"], "t_header": t, "t_first": None,
                        "cells": [], "broken": None}
            plans.append(building)
        elif name == "Waypoint":
            if building is None:
                fail("a Waypoint before any PlanHeader")
                continue
            if s["PlanIdLow"] != building["id"] & 0xFF:
                building["broken"] = building["broken"] or f"PlanIdLow {s['PlanIdLow']} in plan {building['id']}"
            if s["Sequence"] != len(building["cells"]):
                building["broken"] = building["broken"] or (
                    f"sequence {s['Sequence']} after {len(building['cells'])} waypoints")
            if building["t_first"] is None:
                building["t_first"] = t
            building["cells"].append((s["CellX"], s["CellY"], s["CellZ"]))
        elif name == "Heartbeat":
            heartbeats.append((t, s))
        elif name == "DiagnosticsRx":
            diag_rx.append((t, s))

    print(f"node_e2e_check: {len(frames)} frames, {len(plans)} plan headers, {len(heartbeats)} heartbeats, "
          f"{len(diag_rx)} DiagnosticsRx")
    for p in plans:
        note = ""
        if p["broken"] or len(p["cells"]) != p["count"]:
            note = " (incomplete: %s)" % (p["broken"] or "%d received" % len(p["cells"]))
        print(f"  plan {p['id']}: {p['count']} waypoints at {p['t_header']:.6f}{note}")

    if obstacle_t is None:
        fail("the obstacle report is not in the log")
        obstacle_t = float("inf")
    lo, hi = args.obstacle[:3], args.obstacle[3:]

    def inside(c):
        return all(lo[i] <= c[i] <= hi[i] for i in range(3))

    def complete(p):
        return not p["broken"] and len(p["cells"]) == p["count"]

    # Every complete plan must be a valid path (on the map as it was then);
    # the ones from the vehicle to the CAN goal are the ones the test drives.
    with_wall = Grid.__new__(Grid)
    with_wall.__dict__ = dict(grid.__dict__, blocked=set(grid.blocked))
    with_wall.add_box(lo, hi)
    for p in plans:
        if complete(p) and p["cells"]:
            g = with_wall if p["t_header"] > obstacle_t else grid
            problem = g.path_problem(p["cells"], p["cells"][0], p["cells"][-1])
            if problem:
                fail(f"plan {p['id']}: {problem}")
    ours = [p for p in plans
            if complete(p) and p["cells"] and p["cells"][0] == args.vehicle and p["cells"][-1] == args.goal]
    before = [p for p in ours if p["t_header"] < obstacle_t]
    after = [p for p in ours if p["t_header"] > obstacle_t]
    if not before:
        fail(f"no complete plan from the vehicle {args.vehicle} to the goal {args.goal} before the obstacle report")
    if not after:
        fail("no complete plan from the vehicle to the goal after the obstacle report")
    if before and not any(inside(c) for c in before[-1]["cells"]):
        fail("the obstacle does not block the plan it was meant to block (test set-up)")
    if after:
        first = after[0]
        if before and first["id"] == before[-1]["id"]:
            fail(f"the plan after the obstacle has the old id {first['id']}")
        if any(inside(c) for c in first["cells"]):
            fail(f"plan {first['id']} goes through the obstacle")
        latency_ms = (first["t_first"] - obstacle_t) * 1000.0
        header_ms = (first["t_header"] - obstacle_t) * 1000.0
        print(f"node_e2e_check: obstacle report -> new plan {first['id']}: header after {header_ms:.1f} ms, "
              f"first waypoint after {latency_ms:.1f} ms ({first['count']} waypoints, "
              f"avoids the box {lo}..{hi})")

    # Heartbeats at 1 Hz on a fixed schedule: heartbeat i within 0.4 s of
    # anchor + i s (anchor: the median of t_i - i), so none is missing, none
    # extra and the rate does not drift. Single intervals are not bounded:
    # under TCG on a loaded host one heartbeat can leave 0.35 s late and the
    # next on time (gaps of 1.37 s then 0.64 s seen in CI).
    if len(heartbeats) < 4:
        fail(f"only {len(heartbeats)} heartbeats")
    gaps = [b[0] - a[0] for a, b in zip(heartbeats, heartbeats[1:])]
    offsets = sorted(h[0] - i for i, h in enumerate(heartbeats))
    anchor = offsets[len(offsets) // 2]
    late = [(i, h[0] - i - anchor) for i, h in enumerate(heartbeats) if abs(h[0] - i - anchor) > 0.4]
    span = heartbeats[-1][0] - heartbeats[0][0]
    print(f"node_e2e_check: {len(heartbeats)} heartbeats over {span:.3f} s, intervals "
          f"{min(gaps):.3f}..{max(gaps):.3f} s, largest offset from the 1 Hz schedule "
          f"{max(abs(h[0] - i - anchor) for i, h in enumerate(heartbeats)):.3f} s")
    if late:
        fail("heartbeats off the 1 Hz schedule by more than 0.4 s: " +
             ", ".join(f"#{i} {d:+.3f} s" for i, d in late))
    counters = [s["Counter"] for _, s in heartbeats]
    if any((b - a) % 16 != 1 for a, b in zip(counters, counters[1:])):
        fail(f"heartbeat rolling counter not +1 mod 16: {counters}")

    # The malformed frames are counted.
    if not diag_rx:
        fail("no DiagnosticsRx frames")
    else:
        last = diag_rx[-1][1]
        print(f"node_e2e_check: last DiagnosticsRx: received {last['FramesReceived']}, "
              f"malformed {last['FramesMalformed']}")
        if last["FramesMalformed"] != args.malformed:
            fail(f"DiagnosticsRx FramesMalformed {last['FramesMalformed']}, expected {args.malformed}")

    if failures:
        print(f"node_e2e_check: verdict FAIL ({len(failures)} problems)")
        return 1
    print("node_e2e_check: verdict PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
