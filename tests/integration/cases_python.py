"""Multi-process cases of the Python kinds (python/, docs/extending.md): the
numpy Luenberger estimator of examples/python equals the C++ kind to 1e-12,
inproc and over Cyclone DDS, with bit-identical traces across the two; a
Python module that cannot be imported or a class that lacks the API is
rejected with exit 2 at its key before anything starts; a Python exception
fails the run with exit 1 naming the agent and the file:line."""
import os
import tempfile

from mp_support import FLAGSHIP, ROOT, SHORT, case, fail, out_dir, read_csv, resbed, summary

PYTHON_FLAGSHIP = "examples/python/grid_luenberger_python.yaml"


def run(scenario, transport, name, extra=()):
    path = out_dir(name)
    proc, wall = resbed("run", scenario, "--transport", transport, "--out", path, "--quiet", *SHORT, *extra)
    if proc.returncode != 0:
        fail(f"{name}: exited {proc.returncode}: {proc.stderr}")
    s = summary(path)
    if not s["success"] or s["steps_completed"] != s["steps_planned"]:
        fail(f"{name}: incomplete: {s}")
    print(f"{name}: {s['steps_completed']} steps in {wall:.1f} s, digest {s['trace_digest']}")
    return path, s


def largest_difference(a, b, agents=4):
    """The largest |a - b| over every recorded estimate entry of every agent."""
    worst = 0.0
    for i in range(1, agents + 1):
        ra = read_csv(os.path.join(a, "traces", f"estimate_agent_{i}.csv"))
        rb = read_csv(os.path.join(b, "traces", f"estimate_agent_{i}.csv"))
        if len(ra) != len(rb) or not ra:
            fail(f"agent {i}: {len(ra)} rows against {len(rb)}")
        for x, y in zip(ra, rb):
            if x["step"] != y["step"]:
                fail(f"agent {i}: step {x['step']} against {y['step']}")
            values = [k for k in x if k not in ("step", "time")]
            if len(values) != 8:
                fail(f"agent {i}: {len(values)} recorded values, expected 8")
            worst = max(worst, max(abs(float(x[k]) - float(y[k])) for k in values))
    return worst


@case(timeout=300)
def python_luenberger_matches_cpp():
    """The numpy Luenberger (examples/python/luenberger_agent.py) against the
    C++ kind luenberger on the flagship (3 s, DoS included), every step
    recorded: equal to 1e-12 inproc and over Cyclone, and its traces
    bit-identical across the two transports."""
    every = ["--set", "recording.every=1"]
    cpp, _ = run(FLAGSHIP, "inproc", "py-cpp-inproc", every)
    py_inproc, s_inproc = run(PYTHON_FLAGSHIP, "inproc", "py-python-inproc", every)
    py_cyclone, s_cyclone = run(PYTHON_FLAGSHIP, "cyclone", "py-python-cyclone", every)
    for name, path in (("inproc", py_inproc), ("cyclone", py_cyclone)):
        worst = largest_difference(cpp, path)
        print(f"{name}: largest |python - C++| over every estimate entry: {worst:.3g}")
        if not worst <= 1e-12:
            fail(f"{name}: the Python estimates differ from the C++ kind's by {worst:.3g} > 1e-12")
    keys = ("trace_digest", "true_state_digest", "attack_log_digest")
    if any(s_inproc[k] != s_cyclone[k] for k in keys):
        fail(f"the Python run differs between inproc and cyclone: {[(s_inproc[k], s_cyclone[k]) for k in keys]}")
    agents = [a["algorithm"] for a in s_cyclone["agents"]]
    if agents != ["python"] * 4:
        fail(f"summary agents' algorithms: {agents}")


def scenario_with(directory, module_text, class_name="Agent", extra=""):
    """A copy of the Python flagship whose agents run `class_name` of a module
    written into `directory` (found there: the default python_path)."""
    with open(os.path.join(directory, "user_agent.py"), "w") as f:
        f.write(module_text)
    path = os.path.join(directory, "scenario.yaml")
    with open(path, "w") as f:
        f.write(f"extends: {os.path.join(ROOT, PYTHON_FLAGSHIP)}\nagents:\n")
        for i in range(1, 5):
            f.write(f"  - {{id: {i}, algorithm: python, python: {{module: user_agent, class: {class_name}}}}}\n")
        f.write(extra)
    return path


GOOD = '''
import numpy as np
class Agent:
    recorded = ["a", "b", "c", "d"]
    def __init__(self, setup, params):
        self.n = 0
    def step(self, inputs):
        self.n += 1
        if inputs.k == 7 and self.fail_at_7:
            raise ZeroDivisionError("at step seven")
        return {"record": np.zeros(4)}
    fail_at_7 = False
'''


@case(timeout=120)
def python_agent_errors():
    """Bad Python is named before anything starts (exit 2, file:line: key:
    reason); a Python exception during the run ends it with exit 1 naming
    the agent, the exception and the file:line that raised it."""
    with tempfile.TemporaryDirectory() as tmp:
        def expect(code, module_text, must, class_name="Agent"):
            d = tempfile.mkdtemp(dir=tmp)
            path = scenario_with(d, module_text, class_name)
            proc, _ = resbed("run", path, "--transport", "inproc", "--out", os.path.join(d, "run"), "--quiet", *SHORT)
            for text in must:
                if text not in proc.stderr:
                    fail(f"exit {proc.returncode}, expected {code} with {text!r} in: {proc.stderr}")
            if proc.returncode != code:
                fail(f"exit {proc.returncode}, expected {code}: {proc.stderr}")
            if code == 2 and os.path.exists(os.path.join(d, "run", "summary.json")):
                fail("a rejected scenario started a run")
            print(f"exit {code}: {proc.stderr.strip().splitlines()[-1][:200]}")
        scen = "scenario.yaml:"  # every rejection names the file and line of the key
        expect(2, "import numpy\nx = = 1\n", [scen, "module", "SyntaxError", "user_agent.py"])
        expect(2, "import no_such_module_here\n", [scen, "module", "ModuleNotFoundError", "no_such_module_here"])
        expect(2, GOOD, [scen, "class", "has no class 'Missing'"], class_name="Missing")
        expect(2, GOOD.replace("def step(self, inputs)", "def other(self, inputs)"),
               [scen, "class", "has no method step(self, inputs)", "user_agent.py:3"])
        expect(2, GOOD.replace("def __init__(self, setup, params)", "def __init__(self, setup)"),
               [scen, "class", "cannot be constructed as Agent(setup, params)"])
        expect(2, GOOD.replace('recorded = ["a", "b", "c", "d"]', 'recorded = ["a"]'),
               [scen, "class", "first n_x = 4 values"])
        expect(1, GOOD.replace("fail_at_7 = False", "fail_at_7 = True"),
               ["agent 1 (python user_agent.Agent)", "ZeroDivisionError: at step seven", "user_agent.py:10 in step"])
        expect(1, GOOD.replace('return {"record": np.zeros(4)}', 'return {"record": np.zeros(3)}'),
               ["agent 1 (python user_agent.Agent)", "'record' has 3 entries, expected 4"])
