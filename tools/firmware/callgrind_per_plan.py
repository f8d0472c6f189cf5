#!/usr/bin/env python3
"""Host instructions per expansion of the firmware scenarios, from callgrind.

Reads the profile parts that auvplan-firmware-host writes under callgrind
(one part per plan() call, named "SCENARIO plan K exp N") and prints, per
scenario, the x86-64 instructions (Ir) per expansion of the first plan, the
replans and the closing fresh plan (K = -1), as the firmware prints them for
the emulated M7.
  valgrind --tool=callgrind --callgrind-out-file=OUT build/tools/firmware/host/auvplan-firmware-host
  tools/firmware/callgrind_per_plan.py OUT"""
import glob
import re
import sys


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    tally = {}
    for path in glob.glob(sys.argv[1] + ".*"):
        label = ir = None
        with open(path) as f:
            for line in f:
                m = re.match(r"desc: Trigger: Client Request: (\S+) plan (-?\d+) exp (\d+)", line)
                if m:
                    label = (m.group(1), int(m.group(2)), int(m.group(3)))
                m = re.match(r"summary: (\d+)", line)
                if m:
                    ir = int(m.group(1))
        if label is None or ir is None:
            continue
        name, plan, exp = label
        phase = "fresh" if plan < 0 else ("first" if plan == 0 else "replans")
        t = tally.setdefault(name, {}).setdefault(phase, [0, 0])
        t[0] += ir
        t[1] += exp
    if not tally:
        print("callgrind_per_plan: no plan parts in %s.*" % sys.argv[1])
        return 1
    for name in sorted(tally):
        parts = []
        for phase in ("first", "replans", "fresh"):
            ir, exp = tally[name].get(phase, [0, 0])
            per = "%.1f" % (ir / exp) if exp else "-"
            parts.append("%s %d / %d exp = %s" % (phase, ir, exp, per))
        print("x86-64 Ir %s: %s" % (name, "; ".join(parts)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
