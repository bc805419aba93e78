#!/usr/bin/python3
"""Multi-process tests of resbed: every case spawns the real binaries.

    multiprocess.py CASE      run one case (ctest runs each inside its own
                              network namespace through tools/netns-run.sh)
    multiprocess.py --list    one line per case: name, timeout [s], labels,
                              serial|parallel, cost [s] (tests/integration/CMakeLists.txt
                              makes the CTest tests mp_<name> from it)

The cases are the @case functions (mp_support.py) of the generic modules
tests/integration/cases_*.py and of every chapter's
chapters/<ch>/tests/multiprocess_cases.py: a new chapter's cases need no
edit here or in CMake. Environment: RESBED_BIN (build/bin), RESBED_TMP
(scratch directory for run outputs).
"""
import glob
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import mp_support  # noqa: E402
from runreader.chapters import chapter_files, load_module  # noqa: E402


def case_modules():
    """[(module name, path)]: the generic case modules, then the chapters'."""
    generic = [(os.path.basename(p)[:-3], p) for p in sorted(glob.glob(os.path.join(HERE, "cases_*.py")))]
    return generic + [("%s_multiprocess_cases" % ch, p)
                      for ch, p in chapter_files(os.path.join("tests", "multiprocess_cases.py"))]


def load_cases():
    for name, path in case_modules():
        load_module(name, path)
    return mp_support.CASES


def main(argv):
    cases = load_cases()
    if argv == ["--list"]:
        for name, (_, timeout, labels, serial, cost) in sorted(cases.items()):
            print("%s %d %s %s %d" % (name, timeout, ",".join(labels), "serial" if serial else "parallel", cost))
        return 0
    if len(argv) != 1 or argv[0] not in cases:
        print("usage: multiprocess.py --list | " + "|".join(sorted(cases)))
        return 2
    cases[argv[0]][0]()
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
