"""Where a generated block of figures lives: README.md or one of docs/*.md, found by its markers.

The tools that write measured tables (tools/baselines, faults-table, estimation-table,
compare/estimate-table) write between `<!-- NAME begin -->` and `<!-- NAME end -->` in whichever
of those files holds the markers, so a table can move between documents without the tool
changing. A marker pair must be in exactly one file.
"""
import glob
import os

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def documents():
    """The files that may hold blocks: README.md, then docs/*.md in name order."""
    return [os.path.join(ROOT, "README.md")] + sorted(glob.glob(os.path.join(ROOT, "docs", "*.md")))


def home(begin, end):
    """The one document that holds the markers; raises LookupError naming what is wrong."""
    found = []
    for path in documents():
        with open(path) as f:
            text = f.read()
        i, j = text.find(begin), text.find(end)
        if i >= 0 and j > i:
            found.append(path)
    names = ", ".join(os.path.relpath(p, ROOT) for p in found)
    if len(found) != 1:
        raise LookupError(f"{'no' if not found else len(found)} document(s) hold {begin} ... {end}"
                          f"{': ' + names if found else ' (README.md, docs/*.md)'}; exactly one must")
    return found[0]


def replace_block(text, begin, end, body):
    """`text` with what lies between the markers replaced by body (on lines of its own)."""
    i, j = text.find(begin), text.find(end)
    return text[:i + len(begin)] + "\n" + body + "\n" + text[j:]
