#!/usr/bin/python3
"""The index of docs/results.md: one row per claim of the thesis, with its
verdict and a link to the chapter's RESULTS.md.

    tools/results_index.py            rewrite the index block of docs/results.md
    tools/results_index.py --check    exit 1 if it is not what the chapters' RESULTS.md say (CTest results_index)

Each chapters/<ch>/RESULTS.md has a block `claims` that its results script
writes (`chapters/<ch>/<ch>_results.py --write-results`: claim | verdict |
evidence); this tool copies claim and verdict of every row into the block
`index` of docs/results.md, chapter by chapter, in the order of the chapter
folders. Nothing in the index is typed by hand.
"""
import argparse
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from runreader.chapters import ROOT, chapter_files  # noqa: E402
from runreader.results import md_table, read_block, replace_blocks  # noqa: E402

INDEX = os.path.join(ROOT, "docs", "results.md")


def rows_of(table):
    """The body rows of a Markdown table as lists of cells (\\| kept escaped)."""
    out = []
    for line in table.splitlines()[2:]:
        if line.startswith("|"):
            out.append([c.strip() for c in re.split(r"(?<!\\)\|", line.strip())[1:-1]])
    return out


def anchor(title):
    """GitHub's anchor of a heading."""
    return re.sub(r"[^\w\- ]", "", title.lower()).strip().replace(" ", "-")


def index_block():
    rows, problems = [], []
    for chapter, path in chapter_files("RESULTS.md"):
        with open(path) as f:
            text = f.read()
        block = read_block(text, "claims")
        if block is None:
            problems.append("%s has no `claims` block" % os.path.relpath(path, ROOT))
            continue
        link = "[%s](../chapters/%s/RESULTS.md#%s)" % (chapter, chapter, anchor("claims"))
        for claim, verdict, *_ in rows_of(block):
            rows.append([link, claim, verdict])
    lines = md_table(["chapter", "claim", "verdict"], [])
    lines += ["| %s | %s | %s |" % tuple(r) for r in rows]  # cells are already escaped
    return "\n".join(lines) + "\n", problems


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--check", action="store_true", help="exit 1 if docs/results.md's index is out of date")
    a = ap.parse_args()
    block, problems = index_block()
    for p in problems:
        sys.stderr.write("results_index: %s\n" % p)
    with open(INDEX) as f:
        text = f.read()
    new = replace_blocks(text, {"index": block}, "tools/results_index.py")
    if a.check:
        if new != text or problems:
            sys.stderr.write("results_index: docs/results.md's index differs from the chapters' RESULTS.md "
                             "(run tools/results_index.py)\n")
            return 1
        print("results_index: docs/results.md's index is the chapters' claims")
        return 0
    with open(INDEX, "w") as f:
        f.write(new)
    print("results_index: wrote %d claims to docs/results.md" % (len(block.splitlines()) - 2))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
