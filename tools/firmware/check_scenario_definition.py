#!/usr/bin/env python3
"""The firmware's built-in paper map against the scenario file it stands for.

The scenario firmware (tools/firmware/scenarios/) carries the paper's 3D map
(tools/scenarios/paper/map3d_dynamic.yaml) as a constexpr definition. This
check plans the YAML with the CLI (`auvplan plan FILE --json`) and the
definition with the host twin (`auvplan-firmware-host paper3d-lattice`), and
fails unless they agree on every plan: where the vehicle replanned, the boxes
the pop-ups placed, the path cells (FNV-1a over x, y, z as in the firmware)
and the path cost (the double's bits in the twin, the JSON number in the
CLI's output), and the flown path.
Usage: check_scenario_definition.py CLI TWIN SCENARIO.yaml
Exit 0 agree, 1 differ, 2 usage or a program failed."""
import json
import re
import struct
import subprocess
import sys


def fnv(cells):
    h = 2166136261
    for cell in cells:
        for v in cell:
            for b in range(4):
                h ^= (v & 0xFFFFFFFF) >> (8 * b) & 0xFF
                h = h * 16777619 & 0xFFFFFFFF
    return h


def bits(hex_text):
    return struct.unpack(">d", bytes.fromhex(hex_text[2:]))[0]


def main():
    if len(sys.argv) != 4:
        print(__doc__)
        return 2
    cli, twin, scenario = sys.argv[1:]
    try:
        doc = json.loads(subprocess.run([cli, "plan", scenario, "--json"], capture_output=True,
                                        text=True, check=True).stdout)
        lines = subprocess.run([twin, "paper3d-lattice"], capture_output=True, text=True,
                               check=True).stdout.splitlines()
    except (OSError, subprocess.CalledProcessError, json.JSONDecodeError) as e:
        print("check_scenario_definition: %s" % e)
        return 2
    # the CLI's plans: the first one, then one per replan
    cli_plans = [(0, doc["initial"]["path"], doc["initial"]["metrics"]["cost"], [])]
    for r in doc["replans"]:
        cli_plans.append((r["after_moves"], r["path"], r["metrics"]["cost"], r.get("placed", [])))
    twin_plans = []
    popups = {}
    flown = None
    for line in lines:
        m = re.match(r"\S+ popup \d+ moves (\d+) box \((\d+),(\d+),(\d+)\)-\((\d+),(\d+),(\d+)\)",
                     line)
        if m:
            v = [int(x) for x in m.groups()]
            popups.setdefault(v[0], []).append([v[1:4], v[4:7]])
        m = re.match(r"\S+ plan (\d+) moves (\d+) at ", line)
        if m:
            twin_plans.append({"moves": int(m.group(2))})
        m = re.match(r"\S+ plan (\d+) cells (\d+) fnv (0x[0-9a-f]+) cost (0x[0-9a-f]+)", line)
        if m:
            twin_plans[-1].update(cells=int(m.group(2)), fnv=int(m.group(3), 16),
                                  cost=bits(m.group(4)))
        m = re.match(r"\S+ done moves (\d+) .* flown fnv (0x[0-9a-f]+)", line)
        if m:
            flown = (int(m.group(1)), int(m.group(2), 16))
    bad = 0
    if len(twin_plans) != len(cli_plans):
        print("FAIL: %d plans in the CLI's run, %d in the twin's" % (len(cli_plans), len(twin_plans)))
        bad += 1
    for k, (cp, tp) in enumerate(zip(cli_plans, twin_plans)):
        moves, path, cost, placed = cp
        what = "plan %d (after %d moves)" % (k, moves)
        if tp.get("moves") != moves:
            print("FAIL: %s: the twin replanned after %s moves" % (what, tp.get("moves")))
            bad += 1
        if k > 0 and popups.get(moves, []) != placed:
            print("FAIL: %s: pop-ups %s in the CLI, %s in the twin" % (what, placed,
                                                                     popups.get(moves)))
            bad += 1
        if tp.get("cells") != len(path) or tp.get("fnv") != fnv(path):
            print("FAIL: %s: path of %d cells (fnv %08x) in the CLI, %s cells (fnv %08x) in the twin"
                  % (what, len(path), fnv(path), tp.get("cells"), tp.get("fnv", 0)))
            bad += 1
        if tp.get("cost") != cost:
            print("FAIL: %s: cost %r in the CLI, %r in the twin" % (what, cost, tp.get("cost")))
            bad += 1
    executed = doc["executed"]["path"]
    if flown != (len(executed) - 1, fnv(executed[1:])):
        print("FAIL: flown path: %d moves (fnv %08x) in the CLI, %s in the twin"
              % (len(executed) - 1, fnv(executed[1:]), flown))
        bad += 1
    if bad:
        return 1
    print("OK: %s and the firmware's definition agree on %d plans, their pop-ups, paths and costs,"
          " and the %d moves flown" % (scenario, len(cli_plans), len(executed) - 1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
