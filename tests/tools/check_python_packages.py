#!/usr/bin/env python3
"""Every Python module the repository's scripts import comes from a Debian
package listed in tools/packages.txt, the list tools/setup.sh installs.

    check_python_packages.py SOURCE_DIR

A test that skips when a module is missing (can_dbc_canmatrix without
python3-canmatrix) would otherwise be skipped on the README's own set-up,
and so never run. Modules of the standard library and the repository's own
.py files are left out; the package of module M is Debian's python3-M
(lower case, '_' as '-'), the naming rule of the Debian Python policy.
Exit 0 if every module is covered, 1 otherwise, 77 (skipped) on a Python
older than 3.10 (no sys.stdlib_module_names).
"""
import ast
import os
import sys


def py_files(top):
    for root, dirs, files in os.walk(top):
        dirs[:] = sorted(d for d in dirs if not d.startswith(".") and not d.startswith("build"))
        for name in sorted(files):
            if name.endswith(".py"):
                yield os.path.join(root, name)


def imports(path):
    """Top-level module names imported anywhere in the file (also inside try)."""
    with open(path, encoding="utf-8") as f:
        tree = ast.parse(f.read(), filename=path)
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                yield a.name.split(".")[0], node.lineno
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            yield node.module.split(".")[0], node.lineno


def main(argv):
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    if not hasattr(sys, "stdlib_module_names"):
        print("SKIPPED: needs Python >= 3.10 (sys.stdlib_module_names)")
        return 77
    top = os.path.realpath(argv[1])
    listed = set()
    with open(os.path.join(top, "tools", "packages.txt"), encoding="utf-8") as f:
        for line in f:
            line = line.split("#", 1)[0].strip()
            if line:
                listed.add(line)
    files = list(py_files(top))
    own = {os.path.splitext(os.path.basename(p))[0] for p in files}
    missing = {}
    for path in files:
        for module, line in imports(path):
            if module in sys.stdlib_module_names or module in own or module == "__future__":
                continue
            package = "python3-" + module.lower().replace("_", "-")
            print(f"{os.path.relpath(path, top)}:{line}: {module} -> {package}"
                  f"{'' if package in listed else '  NOT in tools/packages.txt'}")
            if package not in listed:
                missing.setdefault(package, []).append(f"{os.path.relpath(path, top)}:{line}")
    for package, where in sorted(missing.items()):
        print(f"FAIL: {package} is imported ({', '.join(where)}) but not in tools/packages.txt")
    print(f"{len(files)} Python files, {len(missing)} package(s) missing")
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
