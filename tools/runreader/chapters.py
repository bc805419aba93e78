"""Each chapter's Python, found by its place in chapters/<chapter>/ (adding a
chapter edits no central list):

    chapters/<ch>/report_figures.py           figures(run, report) -> [(suffix, draw)]: tools/report.py
    chapters/<ch>/tests/multiprocess_cases.py multi-process cases (@case): tests/integration/multiprocess.py
    chapters/<ch>/tests/digests.json          the committed digests of its scenarios
    chapters/<ch>/RESULTS.md                  written by chapters/<ch>/<ch>_results.py --write-results

Scenarios that belong to no chapter (the flagship, the attack gallery) keep
their digests in tests/integration/digests.json.
"""
import importlib.util
import json
import os

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CHAPTERS_DIR = os.path.join(ROOT, "chapters")
GENERIC_DIGESTS = os.path.join(ROOT, "tests", "integration", "digests.json")


def chapters():
    """The chapter folder names (ch1, ch3, ...), sorted."""
    if not os.path.isdir(CHAPTERS_DIR):
        return []
    return sorted(d for d in os.listdir(CHAPTERS_DIR) if os.path.isdir(os.path.join(CHAPTERS_DIR, d)))


def chapter_files(relpath):
    """[(chapter, path)] of every chapters/<chapter>/<relpath> that exists."""
    out = []
    for ch in chapters():
        path = os.path.join(CHAPTERS_DIR, ch, relpath)
        if os.path.isfile(path):
            out.append((ch, path))
    return out


def load_module(name, path):
    """Imports the file `path` as module `name` (exceptions propagate)."""
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def digest_files():
    """[(owner, path)]: every chapter's tests/digests.json, then the generic one."""
    return chapter_files(os.path.join("tests", "digests.json")) + [("generic", GENERIC_DIGESTS)]


def committed_digests():
    """{scenario name: {digest: value}} of every committed digests file. A
    scenario in two files is an error (ValueError naming both)."""
    out, owner = {}, {}
    for _, path in digest_files():
        if not os.path.isfile(path):
            continue
        with open(path) as f:
            doc = json.load(f)
        for name, digests in doc.items():
            if name in owner:
                raise ValueError("%s has committed digests in %s and in %s" % (name, owner[name], path))
            owner[name] = path
            out[name] = digests
    return out


def digests_file_for(name):
    """The digests file that holds (or, for a new scenario, should hold)
    scenario `name`: the file that lists it; else the chapter whose folder
    names its prefix (ch4_power_grid -> chapters/ch4/tests/digests.json);
    else tests/integration/digests.json."""
    for _, path in digest_files():
        if os.path.isfile(path):
            with open(path) as f:
                if name in json.load(f):
                    return path
    prefix = name.split("_")[0]
    if prefix in chapters():
        return os.path.join(CHAPTERS_DIR, prefix, "tests", "digests.json")
    return GENERIC_DIGESTS
