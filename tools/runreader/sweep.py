"""One `resbed sweep` directory (docs/sweeps.md):

    sweep.json      the plan: grid axes, common overrides, every run's id, dir, overrides
    runs.json       one typed row per run (runs.csv: the same as text)
    aggregate.csv   per cell and metric: n, mean, std, median, min, max, ci95
    runs/<id>/      the run directories

Sweep reads it strictly: a file it needs that is missing or malformed raises
RunError naming the file.
"""
import os

from . import files
from .files import Unreadable
from .run import RunDir, RunError


def is_sweep_dir(path):
    return os.path.isfile(os.path.join(path, "sweep.json"))


def overrides_of(run):
    """{key: value} of a planned run's `--set`s (seed first, then the common
    overrides, then the cell's: a later one wins)."""
    return dict(o.partition("=")[::2] for o in run.get("overrides", []))


class SweepRun:
    """A planned run of the sweep: its row of runs.json (None until
    collected), its plan entry, and its run directory when it exists."""

    def __init__(self, sweep, plan, row):
        self.sweep, self.plan, self.row = sweep, plan or {}, row or {}
        self.dir = self.row.get("dir") or self.plan.get("dir")
        self.path = os.path.join(sweep.path, self.dir) if self.dir else None
        sets = overrides_of(self.plan)
        self.overrides = sets
        self.scenario = self.row.get("scenario") or (self.plan.get("id") or "").split("/")[0]
        plan_id = self.plan.get("id") or ""
        self.cell = self.row.get("cell", "/".join(plan_id.split("/")[1:-1]))
        seed = self.row.get("seed", sets.get("seed"))
        self.seed = int(seed) if isinstance(seed, str) and seed.isdigit() else seed
        self.status = self.row.get("status") or ("ok" if self.exists else "not run")
        self.failure = self.row.get("failure") or ""

    @property
    def exists(self):
        return bool(self.path) and os.path.isfile(os.path.join(self.path, "summary.json"))

    def value(self, key):
        """The value of a swept or overridden key in this run (as given), or ''."""
        if key in self.row:
            return str(self.row[key])
        return self.overrides.get(key, "")

    def open(self):
        """Its RunDir; RunError if it was not run."""
        if not self.exists:
            raise RunError("%s: not run (%s)" % (self.dir or self.plan.get("id"), self.status))
        return RunDir(self.path)


class Sweep:
    def __init__(self, path):
        self.path = path
        if not os.path.isdir(path):
            raise RunError("%s: no such directory" % path)
        self.plan = self._json("sweep.json", required=True)
        if not isinstance(self.plan, dict):
            raise RunError("%s/sweep.json: expected a JSON object" % path)
        rows = self._json("runs.json", required=False)
        self._rows = rows if isinstance(rows, list) else None

    def _json(self, name, required):
        p = os.path.join(self.path, name)
        try:
            doc, _ = files.read_json(p, p)
        except Unreadable as exc:
            raise RunError(str(exc))
        if doc is None and required:
            raise RunError("%s: no %s (not a `resbed sweep` directory)" % (self.path, name))
        return doc

    @property
    def grid_keys(self):
        return [g["key"] for g in self.plan.get("grid", []) if isinstance(g, dict) and "key" in g]

    @property
    def common_overrides(self):
        return list(self.plan.get("overrides", []))

    @property
    def collected(self):
        """runs.json exists (`resbed sweep` writes it at the end, `--collect` too)."""
        return self._rows is not None

    def runs(self, seeds=None):
        """Every planned run (a SweepRun), in the order of the plan; with
        `seeds` (a set) only those seeds."""
        by_dir = {r.get("dir"): r for r in self._rows or [] if isinstance(r, dict)}
        plan = self.plan.get("runs") or []
        out = [SweepRun(self, p, by_dir.get(p.get("dir"))) for p in plan if isinstance(p, dict)]
        if not plan:  # a runs.json without the plan's run list
            out = [SweepRun(self, None, r) for r in self._rows or [] if isinstance(r, dict)]
        return [r for r in out if seeds is None or r.seed in seeds]

    def table(self, name):
        """runs.csv or aggregate.csv as a list of dicts of strings."""
        p = os.path.join(self.path, name)
        try:
            rows, _ = files.read_records(p, p, numeric=())
        except Unreadable as exc:
            raise RunError(str(exc))
        if rows is None:
            raise RunError("%s: no %s (run `resbed sweep ... --collect` to write it)" % (self.path, name))
        return rows
