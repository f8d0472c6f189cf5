#!/usr/bin/env python3
"""Static stack bounds of core and node (docs/reliability.md).

Reads the GCC call graphs (-fcallgraph-info=su: one .ci file per translation
unit, with -fstack-usage figures in the node labels) of a build, and
  - fails on any cycle in the call graph (recursion, direct or mutual);
  - fails on any function whose frame is dynamic and unbounded (alloca, VLA);
    "dynamic,bounded" frames (GCC knows the bound) are counted and listed;
  - reports the worst-case stack depth from every GridPlanner::step and
    PlannerNode::tick instantiation (own frame + deepest callee chain).
Calls through a pointer (the hal:: virtual interfaces: CanBus, Clock,
LogSink) reach code outside core/node; they are listed and counted as 0
here (the port adds its own depth). Calls to functions without a .ci entry
(libc/libm: memcpy, sqrt) are counted as 0 and listed.
Usage: check_stack.py BUILD_DIR [--max-bytes N]   exit 0 ok, 1 finding"""
import os
import re
import subprocess
import sys

NODE = re.compile(r'^node: \{ title: "([^"]*)" label: "([^"]*)"')
EDGE = re.compile(r'^edge: \{ sourcename: "([^"]*)" targetname: "([^"]*)"')
USAGE = re.compile(r"(\d+) bytes \(([a-z,]+)\)")


def norm(title):
    # "path/file.cpp:_Zmangled" -> "_Zmangled" (one name across translation units)
    if title.startswith("/") and ":" in title:
        return title.rsplit(":", 1)[1]
    return title


def demangle(names):
    try:
        out = subprocess.run(["c++filt"], input="\n".join(names), capture_output=True, text=True,
                             check=True).stdout.splitlines()
        return dict(zip(names, out))
    except (OSError, subprocess.CalledProcessError):
        return {n: n for n in names}


def main():
    args = sys.argv[1:]
    if not args:
        print(__doc__)
        return 2
    build = args[0]
    limit = None
    if "--max-bytes" in args:
        limit = int(args[args.index("--max-bytes") + 1])
    files = []
    for sub in ("core", "node"):
        for root, _, names in os.walk(os.path.join(build, sub)):
            files += [os.path.join(root, n) for n in names if n.endswith(".ci")]
    if not files:
        print("check_stack: no .ci files under %s/core, %s/node (build with "
              "-fstack-usage -fcallgraph-info=su)" % (build, build))
        return 2
    frame = {}      # name -> bytes
    kind = {}       # name -> static | dynamic,bounded | dynamic
    edges = {}      # name -> set of callees
    for path in sorted(files):
        for line in open(path, encoding="utf-8", errors="replace"):
            m = NODE.match(line)
            if m:
                name = norm(m.group(1))
                u = USAGE.search(m.group(2))
                if u:
                    frame[name] = max(frame.get(name, 0), int(u.group(1)))
                    k = u.group(2)
                    if kind.get(name) != "dynamic":
                        kind[name] = k
                continue
            m = EDGE.match(line)
            if m:
                edges.setdefault(norm(m.group(1)), set()).add(norm(m.group(2)))
    # a callee emitted only as clones (f.part.0, f.isra.0, f.constprop.0):
    # take the largest clone's frame and calls
    for n in list({c for cs in edges.values() for c in cs} - set(frame)):
        clones = [d for d in frame if d.startswith(n + ".")]
        if clones:
            frame[n] = max(frame[d] for d in clones)
            kind[n] = "static" if all(kind[d] == "static" for d in clones) else "dynamic,bounded"
            for d in clones:
                edges.setdefault(n, set()).update(edges.get(d, ()))
    defined = set(frame)
    names = sorted(defined | {c for cs in edges.values() for c in cs})
    dm = demangle(names)

    failed = False
    # cycles: iterative Tarjan over the defined functions
    index, low, on, stack, comps = {}, {}, set(), [], []
    counter = [0]
    for root in sorted(defined):
        if root in index:
            continue
        work = [(root, iter(sorted(edges.get(root, ()))))]
        index[root] = low[root] = counter[0]
        counter[0] += 1
        stack.append(root)
        on.add(root)
        while work:
            v, it = work[-1]
            advanced = False
            for w in it:
                if w not in defined:
                    continue
                if w not in index:
                    index[w] = low[w] = counter[0]
                    counter[0] += 1
                    stack.append(w)
                    on.add(w)
                    work.append((w, iter(sorted(edges.get(w, ())))))
                    advanced = True
                    break
                if w in on:
                    low[v] = min(low[v], index[w])
            if advanced:
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[v])
            if low[v] == index[v]:
                comp = []
                while True:
                    w = stack.pop()
                    on.discard(w)
                    comp.append(w)
                    if w == v:
                        break
                if len(comp) > 1 or v in edges.get(v, ()):
                    comps.append(comp)
    if comps:
        failed = True
        print("FAIL: recursion in core/node (call-graph cycles):")
        for comp in comps:
            print("  " + " -> ".join(dm.get(n, n) for n in comp))
    unbounded = sorted(n for n, k in kind.items() if k == "dynamic")
    bounded = sorted(n for n, k in kind.items() if k == "dynamic,bounded")
    if unbounded:
        failed = True
        print("FAIL: dynamic (unbounded) stack frames:")
        for n in unbounded:
            print("  %6d  %s" % (frame[n], dm.get(n, n)))

    # worst-case depth (the graph is acyclic if we got here)
    memo = {}

    def depth(n):
        if n in memo:
            return memo[n]
        best, via = 0, []
        for c in edges.get(n, ()):
            if c in defined:
                d, chain = depth(c)
                if d > best:
                    best, via = d, chain
        memo[n] = (frame.get(n, 0) + best, [n] + via)
        return memo[n]

    external = sorted({c for cs in edges.values() for c in cs if c not in defined})
    print("check_stack: %d functions from %d translation units; %d static frames, "
          "%d dynamic-but-bounded, %d unbounded; %d call-graph cycles" %
          (len(defined), len(files), sum(1 for k in kind.values() if k == "static"), len(bounded),
           len(unbounded), len(comps)))
    print("  callees outside core/node, counted as 0: %s" %
          ", ".join(sorted({dm.get(c, c).split("(")[0] for c in external})))
    if not comps:
        # step(std::uint32_t): "j" (unsigned int) on x86-64 and aarch64 Linux,
        # "m" (unsigned long) on arm-none-eabi
        roots = [n for n in sorted(defined)
                 if re.search(r"GridPlanner.*4stepE[jm]$|PlannerNode.*4tickEv$", n)]
        print("worst-case stack depth (bytes, own frame + deepest chain; + the hal port's):")
        worst = 0
        for r in roots:
            d, chain = depth(r)
            worst = max(worst, d)
            print("  %6d  %s" % (d, dm.get(r, r)))
            if os.environ.get("AUVPLAN_STACK_CHAIN"):
                for n in chain:
                    print("            %6d  %s" % (frame.get(n, 0), dm.get(n, n)[:110]))
        if limit is not None and worst > limit:
            failed = True
            print("FAIL: worst case %d bytes > --max-bytes %d" % (worst, limit))
    print("check_stack: %s" % ("FAILED" if failed else "ok"))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
