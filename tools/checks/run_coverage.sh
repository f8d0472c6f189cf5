#!/usr/bin/env bash
# Line and branch coverage of the portable layers and the Linux port by their
# own unit suites, checked against committed floors. Usage:
#   tools/checks/run_coverage.sh [BUILD] [--write-docs]
# BUILD (default build-cov): a GCC --coverage build (-O0, NDEBUG as in
# Release, tools off) of the test programs in tests/core (with cost/),
# tests/node and tests/port_linux only; their CTest tests run (label heavy
# excluded), then one gcovr pass over core/, hal/, node/, port_linux/.
# Branch figures use --exclude-throw-branches (GCC counts an edge for every
# call that may throw; core and node are built without exceptions, the
# port's code never throws) and --exclude-unreachable-branches (edges GCC
# marks as never taken, e.g. after a noreturn call).
# Floors: tools/checks/coverage_floors.txt (MODULE LINES% BRANCHES%); any
# module below its floor fails. --write-docs rewrites the table between the
# coverage markers in docs/reliability.md with the figures measured.
set -uo pipefail

top=$(cd "$(dirname "$0")/../.." && pwd)
cd "$top"
dir=build-cov
write_docs=0
for a in "$@"; do
  case $a in
    --write-docs) write_docs=1 ;;
    -*) echo "usage: $0 [BUILD] [--write-docs]" >&2; exit 2 ;;
    *) dir=$a ;;
  esac
done
jobs=${AUVPLAN_JOBS:-2}
floors=tools/checks/coverage_floors.txt
command -v gcovr >/dev/null || { echo "$0: gcovr not found (apt-get install gcovr)" >&2; exit 2; }

t0=$SECONDS
mkdir -p "$dir"
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DAUVPLAN_BUILD_TOOLS=OFF -DCMAKE_UNITY_BUILD=ON \
  "-DCMAKE_CXX_FLAGS_RELEASE=-O0 -DNDEBUG" "-DCMAKE_C_FLAGS_RELEASE=-O0 -DNDEBUG" \
  "-DCMAKE_CXX_FLAGS=--coverage" "-DCMAKE_C_FLAGS=--coverage" \
  "-DCMAKE_EXE_LINKER_FLAGS=--coverage" >"$dir/coverage-configure.log" 2>&1 ||
  { cat "$dir/coverage-configure.log"; echo "$0: configure failed"; exit 1; }
suites=(tests/core tests/node tests/port_linux)
for s in "${suites[@]}"; do
  # every program of that test folder (and the libraries it links)
  cmake --build "$dir/$s" -j "$jobs" >"$dir/coverage-build.log" 2>&1 ||
    { tail -n 40 "$dir/coverage-build.log"; echo "$0: build of $s failed"; exit 1; }
done
t_build=$((SECONDS - t0))

find "$dir" -name '*.gcda' -delete
rc=0
# node_plan_once.* run the auvplan-node program (tools/node), which this
# build does not make: the modules measured here are the libraries.
for s in "${suites[@]}"; do
  ctest --test-dir "$dir/$s" -j "$jobs" --timeout 600 -LE heavy -E '^node_(aarch64_)?plan_once[.]' \
    --output-on-failure \
    >"$dir/coverage-ctest.log" 2>&1 || { tail -n 40 "$dir/coverage-ctest.log"; echo "$0: tests of $s failed"; rc=1; }
  grep -E 'tests passed' "$dir/coverage-ctest.log" | sed "s|^|  $s: |"
done
t_tests=$((SECONDS - t0 - t_build))

summary=$dir/coverage-summary.json
gcovr -r "$top" "$dir" -j "$jobs" \
  --filter '(core|hal|node|port_linux)/' \
  --exclude-throw-branches --exclude-unreachable-branches \
  --json-summary "$summary" >"$dir/coverage-gcovr.log" 2>&1 ||
  { tail -n 20 "$dir/coverage-gcovr.log"; echo "$0: gcovr failed"; exit 1; }
t_gcovr=$((SECONDS - t0 - t_build - t_tests))

python3 - "$summary" "$floors" "$write_docs" docs/reliability.md <<'EOF' || rc=1
import json, re, sys
summary, floors_path, write_docs, doc = sys.argv[1], sys.argv[2], sys.argv[3] == "1", sys.argv[4]
files = json.load(open(summary))["files"]
mods = {}
for f in files:
    m = f["filename"].split("/")[0]
    a = mods.setdefault(m, [0, 0, 0, 0, 0])
    a[0] += f["line_covered"]; a[1] += f["line_total"]
    a[2] += f["branch_covered"]; a[3] += f["branch_total"]; a[4] += 1
floors = {}
for line in open(floors_path):
    line = line.split("#")[0].split()
    if len(line) == 3:
        floors[line[0]] = (float(line[1]), float(line[2]))
pct = lambda c, t: 100.0 * c / t if t else 100.0
rows, bad = [], []
print(f"{'module':<11} {'lines':>18} {'branches':>18}   floor (lines / branches)")
for m in ("core", "node", "port_linux", "hal"):
    if m not in mods:
        if m in floors:
            bad.append(f"{m}: no coverage data")
        continue
    lc, lt, bc, bt, n = mods[m]
    lp, bp = pct(lc, lt), pct(bc, bt)
    fl = floors.get(m)
    note = f"{fl[0]:.1f} / {fl[1]:.1f}" if fl else "-"
    print(f"{m:<11} {lp:6.1f}% {lc:5}/{lt:<5} {bp:6.1f}% {bc:5}/{bt:<5}   {note}   ({n} files)")
    rows.append(f"| `{m}` | {lp:.1f} % ({lc} / {lt}) | {bp:.1f} % ({bc} / {bt}) | "
                + (f"{fl[0]:.0f} / {fl[1]:.0f} %" if fl else "-") + " |")
    if fl and (lp + 1e-9 < fl[0] or bp + 1e-9 < fl[1]):
        bad.append(f"{m}: {lp:.1f} % lines / {bp:.1f} % branches, floor {fl[0]} / {fl[1]}")
if write_docs:
    text = open(doc).read()
    table = "| module | lines | branches | floor (lines / branches) |\n|---|---|---|---|\n" + "\n".join(rows) + "\n"
    new, n = re.subn(r"(<!-- coverage:begin -->\n).*?(<!-- coverage:end -->)",
                     lambda mm: mm.group(1) + table + mm.group(2), text, flags=re.S)
    if n != 1:
        sys.exit(f"{doc}: no coverage markers")
    open(doc, "w").write(new)
    print(f"wrote the table to {doc}")
for b in bad:
    print("FAIL: below the coverage floor: " + b)
sys.exit(1 if bad else 0)
EOF
echo "coverage: build ${t_build} s, tests ${t_tests} s, gcovr ${t_gcovr} s; html: gcovr -r . $dir --filter 'port_linux/' --html-details -o cov.html"
exit "$rc"
