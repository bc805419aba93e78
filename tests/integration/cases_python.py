"""Multi-process cases of the Python kinds (python/, docs/extending.md): the
numpy Luenberger estimator of examples/python equals the C++ kind to 1e-12
and its stealthy ramp attack equals the built-in fdi with the same signal,
inproc and over Cyclone DDS, with bit-identical traces across the two; a
Python module that cannot be imported or a class that lacks the API is
rejected with exit 2 at its key before anything starts; a Python exception
fails the run with exit 1 naming the agent or attack and the file:line."""
import os
import tempfile

from mp_support import FLAGSHIP, ROOT, SHORT, case, fail, out_dir, read_csv, resbed, summary

PYTHON_FLAGSHIP = "examples/python/grid_luenberger_python.yaml"
RAMP = "examples/python/grid_stealthy_ramp.yaml"
# The ramp of 3 s runs: from 1 s, saturated at 2 s.
RAMP_SHORT = ["--set", "attacks[1].from=1", "--set", "attacks[1].params.rate=0.5"]
FDI_RAMP = ["--set", 'attacks[1]={name: stealthy_ramp_1, kind: fdi, links: ["measurement:plant->1"], from: 1, '
            'signal: "min(0.5*(t-1), 0.5)"}']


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


def attack_log(path):
    """The attack log's rows without the kind column (python against fdi)."""
    return [{k: v for k, v in row.items() if k != "kind"} for row in read_csv(os.path.join(path, "traces", "attack_log.csv"))]


@case(timeout=300)
def python_attack_matches_fdi():
    """The stealthy ramp of examples/python (attack kind python) against the
    built-in fdi with the same signal: the same traces and the same attack
    log (its actions logged as ground truth like a built-in kind's), inproc
    and over Cyclone, the Python run bit-identical across the two."""
    fdi, s_fdi = run(RAMP, "inproc", "py-ramp-fdi", RAMP_SHORT + FDI_RAMP)
    py_inproc, s_inproc = run(RAMP, "inproc", "py-ramp-python-inproc", RAMP_SHORT)
    py_cyclone, s_cyclone = run(RAMP, "cyclone", "py-ramp-python-cyclone", RAMP_SHORT)
    log = attack_log(fdi)
    altered = [r for r in log if r["attack"] == "stealthy_ramp_1"]
    if len(altered) != 2001 or any(r["action"] != "altered" for r in altered):
        fail(f"the fdi ramp should alter the 2001 samples of steps 1000..3000: {len(altered)} rows, {altered[:2]}")
    for name, path, s in (("inproc", py_inproc, s_inproc), ("cyclone", py_cyclone, s_cyclone)):
        if (s["trace_digest"], s["true_state_digest"]) != (s_fdi["trace_digest"], s_fdi["true_state_digest"]):
            fail(f"{name}: the Python ramp's run differs from the fdi ramp's: {s['trace_digest']} vs {s_fdi['trace_digest']}")
        if attack_log(path) != log:
            fail(f"{name}: the attack log differs from the fdi ramp's")
        links = {(l["from"], l["to"], l["kind"]): l["altered"] for l in s["links"]}
        if links != {(l["from"], l["to"], l["kind"]): l["altered"] for l in s_fdi["links"]}:
            fail(f"{name}: per-link altered counts differ: {links}")
    if s_inproc["attack_log_digest"] != s_cyclone["attack_log_digest"]:
        fail("the Python ramp's attack log differs between inproc and cyclone")
    print(f"python ramp = fdi ramp: {len(altered)} samples altered, digest {s_fdi['trace_digest']}")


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
def python_errors():
    """Bad Python is named before anything starts (exit 2, file:line: key:
    reason); a Python exception during the run ends it with exit 1 naming
    the agent or attack, the exception and the file:line that raised it."""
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

        def expect_attack(code, module_text, keys, must):
            d = tempfile.mkdtemp(dir=tmp)
            with open(os.path.join(d, "user_attack.py"), "w") as f:
                f.write(module_text)
            path = os.path.join(d, "scenario.yaml")
            with open(path, "w") as f:
                f.write(f"extends: {os.path.join(ROOT, FLAGSHIP)}\nattacks:\n"
                        f"  - {{name: mine, kind: python, links: [\"measurement:plant->1\"], from: 0.5, module: user_attack, {keys}}}\n")
            proc, _ = resbed("run", path, "--transport", "inproc", "--out", os.path.join(d, "run"), "--quiet",
                             "--set", "duration=1")
            for text in must:
                if text not in proc.stderr:
                    fail(f"attack: exit {proc.returncode}, expected {code} with {text!r} in: {proc.stderr}")
            if proc.returncode != code:
                fail(f"attack: exit {proc.returncode}, expected {code}: {proc.stderr}")
            print(f"attack, exit {code}: {proc.stderr.strip().splitlines()[0][:200]}")
        ATTACK = "def ramp(sample):\n    if sample.step == 600:\n        raise KeyError('boom')\n    return sample.values + 1\n"
        expect_attack(2, ATTACK, "function: missing", [scen, "attacks[0].function", "has no function 'missing'"])
        expect_attack(2, ATTACK, "function: ramp, class: Ramp", [scen, "attacks[0].class", "either function or class"])
        expect_attack(2, "class Ramp:\n    def apply(self):\n        pass\n", "class: Ramp",
                      [scen, "attacks[0].class", "cannot be constructed as Ramp(setup, params)"])
        expect_attack(1, ATTACK, "function: ramp",
                      ["attack 'mine' (python user_attack.ramp)", "KeyError: 'boom'", "user_attack.py:3 in ramp"])
