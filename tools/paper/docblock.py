"""Generated blocks in docs/paper.md: the text between
<!-- BEGIN NAME --> and <!-- END NAME --> is what a script prints, so a
test can tell when the page and a fresh run disagree. Standard library only.
"""

import difflib
import os


def _markers(name):
    return "<!-- BEGIN %s -->\n" % name, "<!-- END %s -->" % name


def read_block(doc, name):
    """The block's text, or None when the page has no such block."""
    with open(doc) as fh:
        text = fh.read()
    begin, end = _markers(name)
    i = text.find(begin)
    j = text.find(end, i + len(begin)) if i >= 0 else -1
    if i < 0 or j < 0:
        return None
    return text[i + len(begin):j]


def write_block(doc, name, body):
    """Replaces the block's text (the markers must exist already)."""
    with open(doc) as fh:
        text = fh.read()
    begin, end = _markers(name)
    i = text.find(begin)
    j = text.find(end, i + len(begin)) if i >= 0 else -1
    if i < 0 or j < 0:
        raise SystemExit("%s: no block %s (add the markers %r and %r)" %
                         (doc, name, begin.strip(), end))
    with open(doc, "w") as fh:
        fh.write(text[:i + len(begin)] + body + text[j:])


def check_block(doc, name, body):
    """0 when the page's block equals body, else prints a diff and gives 1."""
    have = read_block(doc, name)
    if have is None:
        print("%s: no block %s" % (doc, name))
        return 1
    if have == body:
        print("%s: block %s matches a fresh run" % (os.path.basename(doc), name))
        return 0
    print("%s: block %s differs from a fresh run (regenerate with --write-doc):" % (doc, name))
    for line in difflib.unified_diff(have.splitlines(), body.splitlines(), "docs", "fresh run",
                                     lineterm="", n=1):
        print(line)
    return 1
