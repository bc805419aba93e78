"""Multi-process cases of plant kind fmu (plant/fmu/, issue 25): the test
FMUs of tests/fmu/ (build/fmu/) against the built-in plants they export, over
Cyclone and Fast DDS, shortened: the flagship (scenarios/fmu_grid_luenberger.yaml
against grid_luenberger.yaml) and chapter 6's ch6_no_faults with the double
pendulum FMU. Model Exchange within 1e-8, Co-Simulation within 1e-8 of the
built-in plant at rtol 1e-12 (RK4 with 10 substeps, tests/fmu/README.md; CVODE
at the scenarios' own tolerances is itself ~1e-5 off), the same digest on
both transports, and an FMU's fmi2Error failing the run with exit 1."""
import csv
import os

from mp_support import BIN, FLAGSHIP, ROOT, TMP, case, fail, out_dir, resbed, summary

FMU_DIR = os.path.abspath(os.path.join(BIN, "..", "fmu"))
FMU_FLAGSHIP = "scenarios/fmu_grid_luenberger.yaml"
SHORT = ["--set", "duration=2", "--set", "attacks[0].intervals=[[1.0, 1.5]]"]
CH6_SHORT = ["--set", "duration=1"]
TIGHT = ["--set", "plant.integrator.rtol=1e-12", "--set", "plant.integrator.atol=1e-14"]


def rows(path, name):
    with open(os.path.join(path, "traces", name)) as f:
        return [[float(v) for v in r] for r in list(csv.reader(f))[1:]]


def largest_difference(a, b, name):
    ra, rb = rows(a, name), rows(b, name)
    if len(ra) != len(rb) or not ra:
        fail(f"{name}: {len(ra)} rows against {len(rb)}")
    return max(abs(x - y) for p, q in zip(ra, rb) for x, y in zip(p, q))


def run(scenario, transport, name, extra=()):
    path = out_dir(name)
    proc, wall = resbed("run", scenario, "--transport", transport, "--out", path, "--quiet", *extra)
    if proc.returncode != 0:
        fail(f"{name}: exited {proc.returncode}: {proc.stderr}")
    s = summary(path)
    if not s["success"] or s["steps_completed"] != s["steps_planned"]:
        fail(f"{name}: incomplete: {s}")
    print(f"{name}: {s['steps_completed']} steps in {wall:.1f} s, digest {s['trace_digest']}")
    return path, s


def ch6_fmu_scenario(interface):
    """ch6_no_faults with the plant replaced by build/fmu/double_pendulum.fmu."""
    with open(os.path.join(ROOT, "scenarios", "ch6_containment.yaml")) as f:
        text = f.read()
    head, rest = text.split("\nplant:\n", 1)
    builtin = rest[:rest.index("\ntopology:\n")]
    rest = rest[rest.index("\ntopology:\n"):]
    # the built-in plant's keys become the agents' model (the followers read it)
    bodies = "".join("\n  " + line for line in builtin.split("\n")
                     if not line.startswith("  model:") and not line.startswith("  integrator:"))
    attacks = rest.index("\nattacks:\n")
    rest = rest[:attacks] + "\nattacks: []" + rest[rest.index("\nrecording:"):]
    plant = f"""
plant:
  model: fmu
  path: {FMU_DIR}/double_pendulum.fmu
  interface: {interface}
  inputs: [[u1_1, u1_2], [u2_1, u2_2], [u3_1, u3_2]]
  sensors:
    - {{agent: 1, channels: [[y1_1, y1_2]]}}
    - {{agent: 2, channels: [[y2_1, y2_2]]}}
    - {{agent: 3, channels: [[y3_1, y3_2]]}}
  integrator: {{rtol: 1.0e-10, atol: 1.0e-12}}
  agents_model:
    model: double_pendulum_group""" + bodies
    os.makedirs(TMP, exist_ok=True)
    path = os.path.join(TMP, f"ch6_fmu_{interface}.yaml")
    with open(path, "w") as f:
        f.write(head.replace("name: ch6_containment", "name: ch6_fmu_" + interface) + plant + rest)
    return path


def compare(kind, builtin, fmu_runs, bound):
    for name, path in fmu_runs.items():
        for trace in ("true_state.csv", "estimate_agent_1.csv"):
            d = largest_difference(builtin, path, trace)
            print(f"{kind} {name} {trace}: largest difference {d:.3g} (bound {bound:g})")
            if not d < bound:
                fail(f"{kind} {name}: {trace} differs from the built-in plant's by {d:.3g} > {bound:g}")


@case(timeout=900)
def fmu_plant_against_builtin():
    """The FMU plants of the flagship and of chapter 6 give the built-in
    plants' traces, Model Exchange over Cyclone and Fast DDS with one digest,
    Co-Simulation within its solver's accuracy."""
    builtin, _ = run(FLAGSHIP, "inproc", "fmu-flagship-builtin", SHORT)
    me = {t: run(FMU_FLAGSHIP, t, f"fmu-flagship-me-{t}", SHORT) for t in ("cyclone", "fastdds")}
    if me["cyclone"][1]["trace_digest"] != me["fastdds"][1]["trace_digest"]:
        fail(f"flagship FMU: digests differ between transports: {me['cyclone'][1]['trace_digest']} "
             f"{me['fastdds'][1]['trace_digest']}")
    compare("flagship", builtin, {t: p for t, (p, _) in me.items()}, 1e-8)
    cs, _ = run(FMU_FLAGSHIP, "fastdds", "fmu-flagship-cs-fastdds", [*SHORT, "--set", "plant.interface=co_simulation"])
    tight, _ = run(FLAGSHIP, "inproc", "fmu-flagship-builtin-tight", [*SHORT, *TIGHT])
    compare("flagship", tight, {"co_simulation": cs}, 1e-8)

    ch6_builtin, _ = run("scenarios/ch6_no_faults.yaml", "inproc", "fmu-ch6-builtin", CH6_SHORT)
    ch6_me = {t: run(ch6_fmu_scenario("model_exchange"), t, f"fmu-ch6-me-{t}", CH6_SHORT) for t in ("cyclone", "fastdds")}
    if ch6_me["cyclone"][1]["trace_digest"] != ch6_me["fastdds"][1]["trace_digest"]:
        fail("ch6 FMU: digests differ between transports")
    compare("ch6", ch6_builtin, {t: p for t, (p, _) in ch6_me.items()}, 1e-8)
    ch6_cs, _ = run(ch6_fmu_scenario("co_simulation"), "cyclone", "fmu-ch6-cs-cyclone", CH6_SHORT)
    ch6_tight, _ = run("scenarios/ch6_no_faults.yaml", "inproc", "fmu-ch6-builtin-tight", [*CH6_SHORT, *TIGHT])
    compare("ch6", ch6_tight, {"co_simulation": ch6_cs}, 1e-8)


@case(timeout=300)
def fmu_plant_error_fails_the_run():
    """An FMU that returns fmi2Error fails the run with exit 1 naming the
    function and the FMU's message; its logger's lines are in the plant log
    and the traces keep the steps before it."""
    path = out_dir("fmu-error")
    proc, _ = resbed("run", FMU_FLAGSHIP, "--transport", "cyclone", "--out", path, "--quiet", *SHORT,
                     "--set", "recording.every=1", "--set", "plant.parameters=[{name: fail_at_time, value: 0.5}]")
    if proc.returncode != 1:
        fail(f"exited {proc.returncode}, not 1: {proc.stderr}")
    with open(os.path.join(path, "logs", "plant.log")) as f:
        log = f.read()
    want = "fmi2GetDerivatives returned fmi2Error at t = "
    if want not in log or "deliberate failure at t = " not in log or "[fmi2OK] logAll: instantiated" not in log:
        fail(f"the plant log does not name the function, the FMU's message and its logger lines:\n{log}")
    if want not in proc.stderr and "plant" not in proc.stderr:
        fail(f"the run's error does not name the plant: {proc.stderr}")
    kept = rows(path, "true_state.csv")
    if not kept or not 0.45 <= kept[-1][1] <= 0.5:
        fail(f"traces do not end at the last completed step before t = 0.5: last row {kept[-1] if kept else None}")
    print("exit 1;", [line for line in log.splitlines() if want in line][0])
