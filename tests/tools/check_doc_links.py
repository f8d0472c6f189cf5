#!/usr/bin/env python3
"""The repository's docs stand alone: no Markdown file points outside it.

    check_doc_links.py SOURCE_DIR

Checks every *.md under SOURCE_DIR (build*/ and hidden folders left out):

- each Markdown link [text](target) that is not a web or mail address
  resolves to a file or folder inside SOURCE_DIR, and a #fragment to a
  heading of the target file;
- no text names a place outside the repository: a path climbing out of it
  (../ beyond the top), /work/..., a "shared/" data folder, the design
  contract DESIGN(.md) or PAPER.md, or any other NAME.md that is not a file
  of the repository.

Known offenders in files this check's author does not own are listed in
doc_links_pending.txt ("FILE: TEXT" lines); they are reported but do not
fail; an entry that no longer matches is reported for removal.
Exit 0 if clean, 1 otherwise.
"""
import os
import re
import sys

LINK = re.compile(r"(?<!!)\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)|!\[[^\]]*\]\(([^)\s]+)\)")
OUTSIDE = [
    (re.compile(r"\.\./shared\b|(?<![\w.-])shared/data\b"), "the shared data folder"),
    (re.compile(r"(?<![\w.])/work/"), "a path on the build machine"),
    (re.compile(r"\bDESIGN(?:\.md)?\b"), "the design contract, not in the repository"),
]
MD_NAME = re.compile(r"(?<![\w/.-])([\w.-]+\.md)\b")


def slug(heading):
    """GitHub's anchor for a heading: lower case, punctuation dropped, spaces to '-'."""
    s = heading.strip().lower()
    s = re.sub(r"[^\w\- ]", "", s)
    return s.replace(" ", "-")


def anchors(path):
    out = set()
    in_code = False
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.lstrip().startswith("```"):
                in_code = not in_code
            elif not in_code and line.startswith("#"):
                out.add(slug(line.lstrip("#").strip().replace("`", "")))
    return out


def md_files(top):
    for root, dirs, files in os.walk(top):
        dirs[:] = sorted(d for d in dirs if not d.startswith(".") and not d.startswith("build"))
        for name in sorted(files):
            if name.endswith(".md"):
                yield os.path.join(root, name)


def check(top):
    top = os.path.realpath(top)
    all_md = {os.path.basename(p) for p in md_files(top)}
    findings = []  # (relative file, line number, matched text, reason)
    for path in md_files(top):
        rel = os.path.relpath(path, top)
        with open(path, encoding="utf-8") as f:
            lines = f.read().split("\n")
        for n, line in enumerate(lines, 1):
            for m in LINK.finditer(line):
                target = m.group(1) or m.group(2)
                if re.match(r"^[a-z]+:", target):  # https:, mailto:
                    continue
                file_part, _, frag = target.partition("#")
                dest = path if not file_part else os.path.realpath(
                    os.path.join(os.path.dirname(path), file_part))
                if dest != top and not dest.startswith(top + os.sep):
                    findings.append((rel, n, target, "link leaves the repository"))
                elif not os.path.exists(dest):
                    findings.append((rel, n, target, "link to a missing file"))
                elif frag and dest.endswith(".md") and slug(frag) not in anchors(dest):
                    findings.append((rel, n, target, "no such heading in " +
                                     os.path.relpath(dest, top)))
            for rx, why in OUTSIDE:
                for m in rx.finditer(line):
                    findings.append((rel, n, m.group(0), why))
            for m in MD_NAME.finditer(line):
                name = m.group(1)
                if name not in all_md and not name.startswith("NAME"):
                    findings.append((rel, n, name, "names a Markdown file the repository lacks"))
    return findings


def main(argv):
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    top = argv[1]
    pending_file = os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                "doc_links_pending.txt")
    pending = set()
    if os.path.exists(pending_file):
        with open(pending_file, encoding="utf-8") as f:
            for line in f:
                line = line.rstrip("\n")
                if line and not line.startswith("#"):
                    pending.add(line)
    findings = check(top)
    seen = set()
    failed = 0
    for rel, n, text, why in findings:
        key = f"{rel}: {text}"
        if key in pending:
            seen.add(key)
            print(f"pending  {rel}:{n}: {text!r}: {why}")
        else:
            failed += 1
            print(f"FAIL     {rel}:{n}: {text!r}: {why}")
    for key in sorted(pending - seen):
        print(f"note     doc_links_pending.txt: '{key}' no longer occurs; remove the line")
    n_files = sum(1 for _ in md_files(top))
    print(f"{n_files} Markdown files, {len(findings)} finding(s), {failed} failing")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
