#!/usr/bin/env python3
"""Checks the candump -L log and the facts of node_faults_inside.sh.

The log holds the node's frames (0x18A00020-2F), the script's phase markers
(0x18DA0F01, first byte = phase), the Goal frames and the controller error
frames it injected. The facts file holds key=value figures sampled in the
VM (memory, CPU time, qdisc drop counts, the node's exit summary).
The DBC and the path checks come from node_e2e_check.py.

Phases (marker bytes): 01/02 flood, 03 obstacle W then goal G2, 04/05 every
node send refused (ENOBUFS), 06/07 tbf trickle, 0A node run 2 (error frames),
0B end. Exit 0 when every check passes, 1 otherwise (each failure printed).

usage: node_faults_check.py DBC SCENARIO.json CANDUMP_LOG FACTS
"""
import json
import os
import sys

sys.dont_write_bytecode = True  # the source tree may be read-only (the VM) or shared
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import node_e2e_check as e2e  # noqa: E402  (parse_dbc, decode, read_log, Grid)

MARKER_ID = 0x18DA0F01
ERR_FLAG = 0x20000000
VEHICLE = (2, 5, 2)            # the scenario's start; no VehiclePosition is sent
SCENARIO_GOAL = (37, 5, 2)
G1 = (37, 35, 3)               # sent just before the flood
G2 = (37, 20, 2)               # sent after the obstacle W
W = ((26, 4, 0), (27, 8, 5))   # ObstacleReport appear, after the flood

# Bounds. Heartbeats are due every 1 s; under TCG with five cangen
# processes on the one vCPU the node's timer wakes late by up to a few
# hundred ms (measured: docs/vcan_testing.md).
HB_MAX_GAP_S = 1.5             # anywhere outside the windows where sending is refused
HB_MAX_GAP_FLOOD_S = 1.5
# CPU share of the node while every send fails. A busy loop is ~100% (the
# node is the only runnable process then); a 10 ms tick with one refused
# write measured 3-7% (idle 3-10%: TCG speed follows the host's load).
CPU_BLOCK_MAX = 0.5
RSS_ANON_MAX_GROWTH_KB = 16    # 4 pages: no allocation after start-up
HWM_MAX_GROWTH_KB = 256        # VmHWM also counts file pages (code first run in the flood)
BUSOFF_GRACE_S = 0.02          # a frame sent in the tick that reads the bus-off frame
# SocketCanBus ends a bus-off latch by itself: one probe write per
# SocketCanOptions::bus_off_probe_ms (1 s), the first a period after the
# bus-off frame; vcan has carrier, so the kernel takes it. TCG may wake the
# node's timer late.
BUSOFF_PROBE_S = 1.0
BUSOFF_PROBE_LATE_S = 0.5
# Frames the node may read between two DiagnosticsRx: max_rx per tick, at
# most one tick per timer period (+10% for candump's timestamps vs the
# node's snapshot times, +1 tick for the interval's ends).
RX_TICK_MARGIN = 1.1


class Checker:
    def __init__(self):
        self.failures = 0

    def check(self, ok, msg):
        if not ok:
            self.failures += 1
            print(f"node_faults_check: FAIL: {msg}")
        return ok


def read_facts(path):
    facts = {}
    with open(path, encoding="ascii") as f:
        for line in f:
            if "=" in line:
                k, v = line.strip().split("=", 1)
                facts[k] = v
    return facts


def assemble(messages, frames):
    """What a receiver sees: plans (one per header), heartbeats, diagnostics."""
    out = {"plans": [], "Heartbeat": [], "DiagnosticsRx": [], "DiagnosticsDrops": [],
           "DiagnosticsPlanner": [], "DiagnosticsTx": [], "outbound": [], "problems": []}
    cur = None
    for t, fid, ext, data in frames:
        if not ext or not 0x18A00020 <= fid <= 0x18A0002F:
            continue
        out["outbound"].append(t)
        dec = e2e.decode(messages, fid, data)
        if dec is None:
            out["problems"].append(f"undecodable outbound frame {fid:08X}#{data.hex()} at {t:.6f}")
            continue
        name, s = dec
        if name == "PlanHeader":
            if cur is not None and len(cur["cells"]) != cur["count"]:
                cur["preempted"] = True
            cur = {"id": s["PlanId"], "count": s["WaypointCount"], "t_header": t, "t_first": None,
                   "t_last": None, "cells": [], "preempted": False}
            out["plans"].append(cur)
        elif name == "Waypoint":
            if cur is None or len(cur["cells"]) >= cur["count"]:
                out["problems"].append(f"Waypoint seq {s['Sequence']} at {t:.6f} outside a plan")
                continue
            if s["PlanIdLow"] != cur["id"] & 0xFF or s["Sequence"] != len(cur["cells"]):
                out["problems"].append(
                    f"plan {cur['id']}: waypoint PlanIdLow {s['PlanIdLow']} seq {s['Sequence']} after "
                    f"{len(cur['cells'])} waypoints (gap) at {t:.6f}")
                continue
            cur["t_first"] = cur["t_first"] or t
            cur["t_last"] = t
            cur["cells"].append((s["CellX"], s["CellY"], s["CellZ"]))
        elif name in out:
            out[name].append((t, s))
    return out


def complete(p):
    return len(p["cells"]) == p["count"] and p["count"] > 0


def first_plan(run, plan_id, after):
    for p in run["plans"]:
        if p["id"] == plan_id and p["t_header"] > after:
            return p
    return None


def last_before(series, t):
    prev = None
    for ts, s in series:
        if ts >= t:
            break
        prev = (ts, s)
    return prev


def gaps(heartbeats, lo=float("-inf"), hi=float("inf"), skip=()):
    """Intervals between consecutive heartbeats with the later one in (lo, hi];
    intervals that overlap one of the skip windows are left out."""
    out = []
    for (a, _), (b, _) in zip(heartbeats, heartbeats[1:]):
        if not lo < b <= hi:
            continue
        if any(a < w_hi and b > w_lo for w_lo, w_hi in skip):
            continue
        out.append((b - a, b))
    return out


def main():
    dbc, scenario_path, log, facts_path = sys.argv[1:5]
    messages = e2e.parse_dbc(dbc)
    with open(scenario_path, encoding="utf-8") as f:
        scenario = json.load(f)
    grid = e2e.Grid(scenario)
    grid_w = e2e.Grid(scenario)
    grid_w.add_box(*W)
    facts = read_facts(facts_path)
    frames = e2e.read_log(log)
    c = Checker()

    markers = {}
    errors = []
    g2_t = None
    for t, fid, ext, data in frames:
        if fid == MARKER_ID and data:
            markers.setdefault(data[0], t)
        elif ext and fid & ERR_FLAG:
            errors.append((t, fid & ~ERR_FLAG, data))
        elif fid == 0x18A00013 and data and int.from_bytes(data, "little") & 0x1FFFFFFF == (
                G2[0] | G2[1] << 10 | G2[2] << 20):
            g2_t = g2_t or t
    for m in (1, 2, 3, 4, 5, 6, 7, 0x0A, 0x0B):
        if not c.check(m in markers, f"marker {m:02X} not in the log"):
            return 1
    m = markers
    run1 = assemble(messages, [f for f in frames if f[0] < m[0x0A]])
    run2 = assemble(messages, [f for f in frames if f[0] > m[0x0A]])
    for run, name in ((run1, "run 1"), (run2, "run 2")):
        for p in run["problems"]:
            c.check(False, f"{name}: {p}")
        hb = run["Heartbeat"]
        counters = [s["Counter"] for _, s in hb]
        c.check(all((b - a) % 16 == 1 for a, b in zip(counters, counters[1:])),
                f"{name}: heartbeat rolling counter not +1 mod 16 (a refused send must not use up a value): {counters}")
        for p in run["plans"]:
            if not complete(p) and not p["preempted"] and p is not run["plans"][-1]:
                c.check(False, f"{name}: plan {p['id']} at {p['t_header']:.3f} incomplete and not preempted")
        print(f"node_faults_check: {name}: {len(run['outbound'])} node frames, {len(hb)} heartbeats, "
              "plans " + ", ".join(f"{p['id']}({len(p['cells'])}/{p['count']}{' preempted' if p['preempted'] else ''})"
                                   for p in run["plans"]))

    def valid_plan(run, plan_id, after, g, goal, what):
        p = first_plan(run, plan_id, after)
        if not c.check(p is not None, f"{what}: no PlanHeader {plan_id} after {after:.3f}"):
            return None
        if not c.check(complete(p), f"{what}: plan {plan_id} has {len(p['cells'])} of {p['count']} waypoints"):
            return None
        problem = g.path_problem(p["cells"], VEHICLE, goal)
        c.check(problem is None, f"{what}: plan {plan_id}: {problem}")
        return p

    hb1 = run1["Heartbeat"]
    # ---- 0. before the faults
    p1 = valid_plan(run1, 1, 0, grid, SCENARIO_GOAL, "start-up")

    # ---- 1. flood
    t1, t2 = m[1], m[2]
    flood_s = t2 - t1
    flood_frames = int(facts.get("flood_bus_frames", "0"))
    print(f"node_faults_check: flood {flood_s:.2f} s, {flood_frames} frames on vcan0 "
          f"({flood_frames / flood_s:.0f} frames/s)")
    in_flood = [(t, s) for t, s in hb1 if t1 < t <= t2]
    c.check(len(in_flood) >= int(flood_s) - 1, f"flood: {len(in_flood)} heartbeats in {flood_s:.2f} s")
    g_flood = gaps(hb1, t1, t2 + 1.0)
    if c.check(bool(g_flood), "flood: no heartbeat interval to measure"):
        worst = max(g for g, _ in g_flood)
        print(f"node_faults_check: flood: {len(in_flood)} heartbeats, intervals "
              f"{min(g for g, _ in g_flood):.3f}..{worst:.3f} s, states {sorted({s['State'] for _, s in in_flood})}")
        c.check(worst <= HB_MAX_GAP_FLOOD_S, f"flood: heartbeat interval {worst:.3f} s > {HB_MAX_GAP_FLOOD_S} s")
    c.check(any(s["State"] == 1 for _, s in in_flood), "flood: no heartbeat says planning (1) during the flood")
    p2 = valid_plan(run1, 2, 0, grid, G1, "flood")
    if p2:
        c.check(p2["t_header"] > t1, "set-up: the plan for G1 was published before the flood began")
        print(f"node_faults_check: flood: plan 2 (G1) header {p2['t_header'] - t2:+.3f} s after the flood end")
    before = {k: last_before(run1[k], t1) for k in ("DiagnosticsRx", "DiagnosticsDrops")}
    after = {k: last_before(run1[k], m[4]) for k in ("DiagnosticsRx", "DiagnosticsDrops")}
    if c.check(all(before.values()) and all(after.values()), "flood: Diagnostics frames missing"):
        d = {}
        for k, sig in (("DiagnosticsRx", "FramesReceived"), ("DiagnosticsRx", "FramesMalformed"),
                       ("DiagnosticsDrops", "FramesDropped"), ("DiagnosticsDrops", "RxOverruns"),
                       ("DiagnosticsDrops", "CounterJumps")):
            bits = 30 if k == "DiagnosticsRx" else 20
            d[sig] = (after[k][1][sig] - before[k][1][sig]) % (1 << bits)
        print("node_faults_check: flood: counter increase " + ", ".join(f"{k} {v}" for k, v in d.items()))
        for sig in d:
            c.check(d[sig] > 0, f"flood: {sig} did not increase")
        c.check(d["FramesReceived"] + d["RxOverruns"] <= flood_frames + 10,
                f"flood: received {d['FramesReceived']} + kernel drops {d['RxOverruns']} > {flood_frames} sent")
        live = [s for t, s in run1["DiagnosticsRx"] if t1 < t <= t2]
        c.check(any(s["FramesMalformed"] > before["DiagnosticsRx"][1]["FramesMalformed"] for s in live),
                "flood: no DiagnosticsRx during the flood reports the malformed frames")
        # The node reads at most max_rx frames per tick and ticks only on its
        # timer, so between two DiagnosticsRx snapshots (dt apart) it read at
        # most max_rx * (dt / tick + 1) frames, however busy the bus was.
        # (Kernel drops are frames it did not read; FramesDropped is a part
        # of FramesReceived.)
        rx_series = [(t, s) for t, s in run1["DiagnosticsRx"]
                     if before["DiagnosticsRx"][0] <= t <= t2 + 1.0]
        max_rx = int(facts["max_rx"])
        tick_s = int(facts["tick_ms"]) / 1000
        rates = []
        for (ta, sa), (tb, sb) in zip(rx_series, rx_series[1:]):
            dt = tb - ta
            read = (sb["FramesReceived"] - sa["FramesReceived"]) % (1 << 30)
            bound = max_rx * (dt / tick_s * RX_TICK_MARGIN + 1)
            if t1 <= ta and tb <= t2:  # intervals inside the flood
                rates.append(read / dt)
            c.check(read <= bound, f"flood: {read} frames read in {dt:.3f} s "
                    f"(> {bound:.0f} = {max_rx} per {tick_s * 1000:.0f} ms tick): ticks are not bounded by the timer")
        budget_rate = max_rx / tick_s
        if c.check(len(rates) >= 2, f"flood: {len(rates)} DiagnosticsRx intervals in the flood"):
            print(f"node_faults_check: flood: node read {min(rates):.0f}..{max(rates):.0f} frames/s per "
                  f"DiagnosticsRx interval (budget {budget_rate:.0f}/s = {max_rx} per {tick_s * 1000:.0f} ms tick)")
        cpu_flood = (int(facts["cpu_flood_ticks"]) / int(facts["clk_tck"]) /
                     (int(facts["cpu_flood_ms"]) / 1000))
        print(f"node_faults_check: flood: node CPU {cpu_flood * 100:.1f}% over "
              f"{int(facts['cpu_flood_ms']) / 1000:.2f} s")

    # memory
    def kb(label, key):
        return int(facts[f"mem_{label}_{key}"])
    labels = [k[4:-6] for k in facts if k.startswith("mem_") and k.endswith("_VmRSS")]
    for label in labels:
        print(f"node_faults_check: memory {label}: " +
              ", ".join(f"{k} {kb(label, k)} kB" for k in ("VmRSS", "VmHWM", "RssAnon", "RssFile")))
    anon = kb("end", "RssAnon") - kb("before", "RssAnon")
    anon_peak = max(kb(x, "RssAnon") for x in labels) - kb("before", "RssAnon")
    hwm = kb("end", "VmHWM") - kb("before", "VmHWM")
    c.check(max(anon, anon_peak) <= RSS_ANON_MAX_GROWTH_KB,
            f"memory: RssAnon grew by {max(anon, anon_peak)} kB (> {RSS_ANON_MAX_GROWTH_KB})")
    c.check(hwm <= HWM_MAX_GROWTH_KB, f"memory: VmHWM grew by {hwm} kB (> {HWM_MAX_GROWTH_KB})")

    # recovery: W on plan 2 -> detour (plan 3), then G2 (plan 4)
    lo, hi = W
    inside = [cell for cell in (p2["cells"] if p2 else [])
              if all(lo[i] <= cell[i] <= hi[i] for i in range(3))]
    c.check(bool(inside), "set-up: W does not lie on the plan for G1")
    p3 = valid_plan(run1, 3, m[3], grid_w, G1, "recovery (W)")
    c.check(g2_t is not None, "the Goal G2 frame is not in the log")
    p4 = valid_plan(run1, 4, g2_t or m[3], grid_w, G2, "recovery (G2)")
    if p3 and p4:
        print(f"node_faults_check: recovery: W -> detour plan 3 complete after "
              f"{(p3['t_last'] - m[3]) * 1000:.0f} ms ({p3['count']} waypoints, {len(inside)} cells of plan 2 in W); "
              f"goal G2 -> plan 4 complete after {(p4['t_last'] - g2_t) * 1000:.0f} ms")
    last_hb = last_before(hb1, m[4])
    c.check(last_hb is not None and last_hb[1]["State"] == 2 and last_hb[1]["PlanId"] == 4,
            f"recovery: last heartbeat before the TX faults is {last_hb[1] if last_hb else None}, "
            "expected path_valid with plan 4")

    # ---- 2a. every send refused
    t4, t5 = m[4], m[5]
    sent_blocked = [t for t in run1["outbound"] if t4 < t < t5]
    if not c.check(not sent_blocked, f"TX blocked: {len(sent_blocked)} node frames on the bus while blocked"):
        print(f"  blocked {t4:.6f}..{t5:.6f}; node frames at +{sent_blocked[0] - t4:.3f}..+{sent_blocked[-1] - t4:.3f} s")
    enobufs = int(facts.get("enobufs_block", "0"))
    c.check(enobufs > 0, "TX blocked: the qdisc dropped nothing (no ENOBUFS)")
    tick = int(facts["clk_tck"])
    cpu_block = int(facts["cpu_block_ticks"]) / tick / (int(facts["cpu_block_ms"]) / 1000)
    cpu_idle = int(facts["cpu_idle_ticks"]) / tick / (int(facts["cpu_idle_ms"]) / 1000)
    print(f"node_faults_check: TX blocked {t5 - t4:.2f} s: {enobufs} sends refused with ENOBUFS "
          f"({enobufs / (t5 - t4):.0f}/s); node CPU {cpu_block * 100:.1f}% (idle before: {cpu_idle * 100:.1f}%)")
    c.check(cpu_block < CPU_BLOCK_MAX, f"TX blocked: node CPU {cpu_block * 100:.1f}% (busy loop?)")
    # The filter goes away between marker 05 and the first frame the kernel
    # takes again (tc's own run time); delays are measured from that frame.
    p5 = valid_plan(run1, 5, t5, grid_w, G2, "after the block")
    resumed = [t for t in run1["outbound"] if t > t5]
    hb_after = [t for t, _ in hb1 if t > t5]
    if c.check(bool(resumed) and bool(hb_after), "TX blocked: nothing sent after the unblock") and p5:
        u = resumed[0]
        print(f"node_faults_check: unblocked ({(u - t5) * 1000:.0f} ms after marker 05) -> heartbeat after "
              f"{(hb_after[0] - u) * 1000:.0f} ms, plan 5 header after {(p5['t_header'] - u) * 1000:.0f} ms, "
              f"complete after {(p5['t_last'] - u) * 1000:.0f} ms ({p5['count']} waypoints)")
        c.check(hb_after[0] - u < 0.1, "TX blocked: the pending heartbeat is not sent at once after the unblock")
        c.check(p5["t_last"] - u < 1.0, "TX blocked: plan 5 took more than 1 s after the unblock")

    # ---- 2b. tbf trickle
    t6, t7 = m[6], m[7]
    enobufs_tbf = int(facts.get("enobufs_tbf", "0"))
    c.check(enobufs_tbf > 0, "tbf: no send refused (test set-up)")
    p6 = valid_plan(run1, 6, t6, grid_w, G2, "tbf")
    if p6:
        under = p6["t_last"] < t7
        print(f"node_faults_check: tbf: {enobufs_tbf} sends refused; plan 6 ({p6['count']} waypoints) took "
              f"{(p6['t_last'] - p6['t_header']) * 1000:.0f} ms, {'completed under' if under else 'after'} the tbf")
    deferred = int(facts.get("node1_tx_deferred", "-1"))
    c.check(deferred == enobufs + enobufs_tbf,
            f"node tx_deferred {deferred} != kernel drops {enobufs} + {enobufs_tbf}")
    # The same on the bus: DiagnosticsTx.TxDeferred from the last one before
    # the block to the last one before the tbf (a snapshot taken at least a
    # status period after the unblock), and from there to the last one of the
    # run (a status period after the tbf is gone). No send error, no bus-off.
    txd = run1["DiagnosticsTx"]
    tx_before, tx_mid = last_before(txd, t4), last_before(txd, t6)
    tx_end = txd[-1] if txd else None
    if c.check(None not in (tx_before, tx_mid, tx_end) and tx_mid[0] > t5 and tx_end[0] > t7,
               "run 1: DiagnosticsTx missing before the block / after the block / after the tbf"):
        d_block = (tx_mid[1]["TxDeferred"] - tx_before[1]["TxDeferred"]) % (1 << 24)
        d_tbf = (tx_end[1]["TxDeferred"] - tx_mid[1]["TxDeferred"]) % (1 << 24)
        print(f"node_faults_check: DiagnosticsTx run 1: TxDeferred {tx_before[1]['TxDeferred']} -> "
              f"{tx_mid[1]['TxDeferred']} (+{d_block}, qdisc {enobufs}) -> {tx_end[1]['TxDeferred']} "
              f"(+{d_tbf}, qdisc {enobufs_tbf}); exit summary {deferred}")
        c.check(d_block == enobufs, f"DiagnosticsTx: TxDeferred +{d_block} over the block, qdisc dropped {enobufs}")
        c.check(d_tbf == enobufs_tbf, f"DiagnosticsTx: TxDeferred +{d_tbf} over the tbf, qdisc dropped {enobufs_tbf}")
        c.check(tx_end[1]["TxDeferred"] == deferred,
                f"DiagnosticsTx: last TxDeferred {tx_end[1]['TxDeferred']} != exit summary {deferred}")
    bad = [(t, s) for t, s in txd if s["TxErrors"] != 0 or s["BusState"] != 0 or s["BusOffCount"] != 0]
    c.check(bool(txd) and not bad, f"run 1: DiagnosticsTx with send errors / not error-active / bus-off: {bad[:3]}")

    g_all = gaps(hb1, skip=[(t4, t5)])
    worst = max(g for g, _ in g_all)
    c.check(worst <= HB_MAX_GAP_S, f"run 1: heartbeat interval {worst:.3f} s > {HB_MAX_GAP_S} s outside the block")
    print(f"node_faults_check: run 1 heartbeat intervals (outside the block) "
          f"{min(g for g, _ in g_all):.3f}..{worst:.3f} s")

    # ---- 3. controller error frames (run 2)
    def err(ident, byte1=None):
        for t, i, data in errors:
            if i == ident and (byte1 is None or (len(data) > 1 and data[1] == byte1)):
                return t
        return None
    e_pas, e_off, e_rst, e_act = err(0x04, 0x20), err(0x40), err(0x100), err(0x04, 0x40)
    if c.check(None not in (e_pas, e_off, e_rst, e_act), "error frames missing from the log"):
        hb2 = run2["Heartbeat"]
        p21 = valid_plan(run2, 1, m[0x0A], grid, SCENARIO_GOAL, "run 2")
        c.check(any(e_pas < t < e_off for t, _ in hb2), "error-passive: heartbeats stopped")
        # No restart frame comes before e_rst (it is "lost"): the node's
        # first frame after the bus-off is the port's probe, a probe period
        # later, and the plan goes out again from its header.
        after_off = [t for t in run2["outbound"] if t > e_off + BUSOFF_GRACE_S]
        t_back = after_off[0] if after_off else None
        if c.check(t_back is not None and t_back < e_rst,
                   "bus-off: the node stayed silent until the (late) restart frame: no recovery by itself"):
            c.check(e_off + BUSOFF_PROBE_S - 0.05 <= t_back <= e_off + BUSOFF_PROBE_S + BUSOFF_PROBE_LATE_S,
                    f"bus-off: first node frame {t_back - e_off:.3f} s after the bus-off "
                    f"(expected the probe {BUSOFF_PROBE_S} s after it)")
        else:
            t_back = e_rst
        again = first_plan(run2, p21["id"] if p21 else 1, t_back - 0.001)
        if c.check(again is not None and complete(again),
                   "bus-off: the current plan was not sent again (header + all waypoints) after the recovery"):
            c.check(again["cells"] == p21["cells"], "bus-off: the plan sent again differs")
        hb_back = [(t, s) for t, s in hb2 if t >= t_back]
        c.check(bool(hb_back) and hb_back[0][0] - t_back < 1.2, "bus-off: no heartbeat within 1.2 s of the recovery")
        g2 = gaps(hb2, skip=[(e_off, t_back)])
        if again and hb_back:
            print(f"node_faults_check: bus-off: silent for {t_back - e_off:.3f} s, back by the probe "
                  f"{t_back - e_rst:+.3f} s from the late restart frame; plan "
                  f"{again['id']} again from its header after {(again['t_header'] - t_back) * 1000:.0f} ms, "
                  f"heartbeat after {(hb_back[0][0] - t_back) * 1000:.0f} ms; heartbeat states "
                  f"{sorted({s['State'] for _, s in hb2})}; intervals outside bus-off "
                  f"{min(g for g, _ in g2):.3f}..{max(g for g, _ in g2):.3f} s; "
                  f"tx_deferred {facts.get('node2_tx_deferred')}")
        c.check(max(g for g, _ in g2) <= HB_MAX_GAP_S, "run 2: heartbeat gap outside bus-off")
        # Nothing else reaches the node in run 2 (the markers are filtered out
        # by its CAN_RAW_FILTER): FramesReceived goes up by the 4 error frames.
        # The first DiagnosticsRx after the last one is a fresh snapshot (the
        # bus is back, nothing pending).
        rx_before = last_before(run2["DiagnosticsRx"], e_pas)
        rx_end = next(((t, s) for t, s in run2["DiagnosticsRx"] if t > e_act), None)
        if c.check(rx_before is not None and rx_end is not None, "run 2: DiagnosticsRx missing"):
            got = rx_end[1]["FramesReceived"] - rx_before[1]["FramesReceived"]
            c.check(got == 4, f"run 2: FramesReceived went up by {got}, expected the 4 error frames")
        c.check(int(facts.get("node2_tx_deferred", "0")) > 0, "run 2: no deferred sends during bus-off")
        # DiagnosticsTx: error-passive after the first error frame; nothing
        # during bus-off; after the recovery BusOffCount 1 (the first one is
        # the snapshot taken while bus-off, BusState 2, if a status period
        # fell inside it, else a fresh one: error-passive, 1); error-active
        # again after CRTL_ACTIVE (the last frame of the run, a status period
        # later); TxDeferred = the node's exit summary.
        tx2 = run2["DiagnosticsTx"]
        passive = [s for t, s in tx2 if e_pas < t < e_off]
        c.check(bool(passive) and all(s["BusState"] == 1 and s["BusOffCount"] == 0 for s in passive),
                f"error-passive: DiagnosticsTx {passive} (expected BusState 1 error_passive, BusOffCount 0)")
        after_rst = [(t, s) for t, s in tx2 if t >= t_back]
        if c.check(bool(after_rst), "bus-off: no DiagnosticsTx after the recovery"):
            first = after_rst[0][1]
            c.check(first["BusState"] in (1, 2) and first["BusOffCount"] == 1,
                    f"bus-off: first DiagnosticsTx after the recovery {first} (expected BusOffCount 1, "
                    "BusState 2 bus_off or 1 error_passive)")
            last_t, last = after_rst[-1]
            c.check(last_t > e_act + 0.05 and last["BusState"] == 0 and last["BusOffCount"] == 1,
                    f"error-active: last DiagnosticsTx {last} at {last_t - e_act:+.3f} s from CRTL_ACTIVE "
                    "(expected BusState 0, BusOffCount 1)")
            d2 = int(facts.get("node2_tx_deferred", "-1"))
            c.check(last["TxDeferred"] == d2 and last["TxErrors"] == 0,
                    f"run 2: last DiagnosticsTx TxDeferred {last['TxDeferred']} / TxErrors {last['TxErrors']}, "
                    f"exit summary {d2} tx deferred")
            print(f"node_faults_check: DiagnosticsTx run 2: " + ", ".join(
                f"{t - m[0x0A]:.2f}s state {s['BusState']} bus-offs {s['BusOffCount']} deferred {s['TxDeferred']}"
                for t, s in tx2))

    print(f"node_faults_check: script {int(facts.get('script_ms', '0')) / 1000:.1f} s in the VM")
    if c.failures:
        print(f"node_faults_check: verdict FAIL ({c.failures} problems)")
        return 1
    print("node_faults_check: verdict PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
