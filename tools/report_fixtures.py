"""The run directories of tools/test_report.py: synthetic runs of chapters 3
and 4 with known MSE (computed here, independently of report.py), a partial
and a broken run, and about 120 malformed run directories (a fixed catalogue
of every class of malformation, plus seeded random mutations)."""
import json
import math
import os
import random
import shutil

def write_csv(path, header, rows):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(",".join(header) + "\n")
        for r in rows:
            f.write(",".join(repr(v) if isinstance(v, float) else str(v) for v in r) + "\n")


# --------------------------------------------------------------------------- synthetic runs

DT = 0.01          # recorded every 10 steps of 1 ms
ROWS = 101         # t = 0 .. 1 s
DURATION = 1.0


def truth_row(k, nx, nd):
    t = k * DT
    x = [5.0 * math.exp(-t) * math.cos(t + c) for c in range(nx)]
    d = [0.3 * math.sin(2 * t + c) for c in range(nd)]
    return [k * 10, t] + x + d


def estimate_row(k, nx, nd, agent):
    t = k * DT
    tr = truth_row(k, nx, nd)
    z = [tr[2 + c] - (1.0 + 0.5 * agent + c) * math.exp(-3 * t) - 0.01 * agent * math.sin(7 * t + c)
         for c in range(nx)]
    z += [tr[2 + nx + c] + 0.1 * math.exp(-t) for c in range(nd)]
    return [k * 10, t] + z


def mse_of(rows_truth, rows_est, nx):
    """(times, mse) with the definition of run_summary.hpp, in plain Python."""
    times, mse = [], []
    n_agents = len(rows_est)
    for r in range(len(rows_truth)):
        if any(r >= len(e) or e[r][0] != rows_truth[r][0] for e in rows_est):
            break
        s = 0.0
        for e in rows_est:
            s += sum((rows_truth[r][2 + c] - e[r][2 + c]) ** 2 for c in range(nx))
        times.append(rows_truth[r][1])
        mse.append(s / n_agents)
    return times, mse


def mean_over(times, mse, a, b):
    v = [m for t, m in zip(times, mse) if a - 1e-12 <= t <= b + 1e-12]
    return sum(v) / len(v) if v else None


def scenario_yaml(name, agents, attacks_yaml="attacks: []\n"):
    agents_yaml = "agents:\n" + "".join("  - id: %d\n    algorithm: luenberger\n    luenberger:\n"
                                        "      augmented: true\n" % i for i in agents)
    return ("name: %s\ndescription: \"synthetic\"\nduration: %s\nstep: 0.001\nseed: 1\n"
            "plant:\n  model: linear_exosystem\n  A:\n    - [-1, 0]\n    - [0, -1]\n"
            "%s%s"
            "recording:\n  every: 10\n"
            "metrics:\n  windows:\n    early: [0, 0.25]\n    late: [0.5, 1]\n" % (name, DURATION, agents_yaml, attacks_yaml))


def make_run(root, name, nx, nd, agents, internals, summary_extra=None, attacks_yaml="attacks: []\n",
             corrupt=None, partial=False, missing=None, rows=ROWS):
    """Writes a run directory; returns the expected metrics."""
    d = os.path.join(root, name)
    tr = [truth_row(k, nx, nd) for k in range(rows)]
    est = {i: [estimate_row(k, nx, nd, i) for k in range(rows)] for i in agents}
    if partial:  # agent 1 stopped at row 60
        est[agents[0]] = est[agents[0]][:60]
    write_csv(os.path.join(d, "traces", "true_state.csv"),
              ["step", "time"] + ["x%d" % (c + 1) for c in range(nx)] + ["d%d" % (c + 1) for c in range(nd)], tr)
    for i in agents:
        if i == missing:  # this agent wrote no estimate trace
            continue
        write_csv(os.path.join(d, "traces", "estimate_agent_%d.csv" % i),
                  ["step", "time"] + ["z%d" % (c + 1) for c in range(nx + nd)], est[i])
    for i, cols in internals.items():
        table = [[k * 10, k * DT] + [f(k * DT, i) for f in cols.values()] for k in range(rows)]
        write_csv(os.path.join(d, "traces", "internals_agent_%d.csv" % i), ["step", "time"] + list(cols), table)
    with open(os.path.join(d, "scenario.yaml"), "w") as f:
        f.write(scenario_yaml(name, agents, attacks_yaml))
    if missing is not None:  # the MSE over all agents is undefined
        return d, None
    times, mse = mse_of(tr, [est[i] for i in agents], nx)
    expected = {
        "mse_tail": mean_over(times, mse, DURATION - DURATION / 3.0, DURATION),
        "mse_mean": mean_over(times, mse, 0.0, DURATION),
        "mse_final": mse[-1],
        "mse_windows": {"early": mean_over(times, mse, 0, 0.25), "late": mean_over(times, mse, 0.5, 1)},
    }
    if summary_extra is not None:
        metrics = json.loads(json.dumps(expected))
        if corrupt:
            metrics[corrupt] *= 2.0
        summary = {"scenario": name, "transport": "inproc", "success": True, "steps_planned": 1001,
                   "steps_completed": 1001, "step_s": 0.001, "sim_time_s": 1.0,
                   "trace_digest": "00000000deadbeef", "true_state_digest": "0123456789abcdef",
                   "attack_log_digest": "cbf29ce484222325", "metrics": metrics,
                   # a uint64 seed (>= 2^63): a key the checker keeps as is, never a problem of the run
                   "derived_seeds": {"plant.noise": 18446744073709551557}}
        summary["metrics"].update(summary_extra.pop("metrics_extra", {}))
        summary.update(summary_extra)
        with open(os.path.join(d, "summary.json"), "w") as f:
            json.dump(summary, f, indent=2)
    return d, expected


def build_runs(root):
    ch4_internals = {i: {"eps_hat": lambda t, i: 3.0 * (1 - math.exp(-2 * t)) + 0.1 * i,
                         "varpi": lambda t, i: 0.5 + 0.1 * math.exp(-t),
                         "mu_sq": lambda t, i: abs(math.sin(9 * t + i)),
                         "event": lambda t, i: 1 if int(round(t / DT)) % (3 + i) == 0 else 0,
                         "dos_mode": lambda t, i: 1 if 0.2 <= t < 0.4 else 0,
                         "gain_norm": lambda t, i: 2.0 + i}  # unknown column: generic figure
                     for i in (1, 2, 3)}
    ch4_agents = [{"id": i, "transmissions": 20 + i, "min_inter_event_s": 0.03, "periodic_equivalent": 1001,
                   "blocked": 2 * i, "epsilon_hat_final": 3.0 + 0.1 * i} for i in (1, 2, 3)]
    ch4 = make_run(root, "ch4", 2, 1, [1, 2, 3], ch4_internals, summary_extra={
        "agents": ch4_agents,
        "attacks": [{"name": "dos_links", "kind": "dos", "active_windows": [[0.2, 0.4], [0.7, 0.75]]},
                    {"name": "fdi_sine", "kind": "fdi", "active_windows": [[0.5, 1.0]]}]})
    ch3_internals = {i: {"residue": lambda t, i: 0.2 + (2.0 if t >= 0.5 else 0.0) * i,
                         "threshold": lambda t, i: 1.0,
                         "alarm": lambda t, i: 1 if t >= 0.52 else 0,
                         "stage": lambda t, i: 1 if t < 0.3 else (2 if t < 0.52 else 3),
                         "f_hat1": lambda t, i: 5.0 * (t >= 0.5),
                         "f_hat2": lambda t, i: 0.0}
                     for i in (1, 2)}
    ch3_agents = [{"id": i, "transmissions": 1001, "periodic_equivalent": 1001, "detection_times_s": [0.52],
                   "false_alarms": 0} for i in (1, 2)]
    ch3 = make_run(root, "ch3", 2, 2, [1, 2], ch3_internals, summary_extra={"agents": ch3_agents, "attacks": [],
                                                                          "metrics_extra": {"detection_delay_s": 0.0234}},
                   attacks_yaml="attacks:\n  - name: bias\n    kind: fdi\n    links: [\"measurement:plant->1\"]\n"
                                "    intervals: [[0.5, 1]]\n    bias: 5\n  - name: dos\n    kind: dos\n"
                                "    links: [\"estimate:1->2\"]\n    intervals: [[0.1, 0.2]]\n",
                   corrupt="mse_mean")
    partial = make_run(root, "partial", 2, 0, [1, 2], {}, summary_extra=None, partial=True)
    broken = make_run(root, "broken", 2, 0, [1, 2], {}, summary_extra=None, missing=2)
    return ch4, ch3, partial, broken


# --------------------------------------------------------------------------- malformed run directories
#
# Issue 15, item 6: `resbed report` must never end in a Python traceback. A
# malformed run directory is a row whose status names the file and the error;
# the other directories are still reported, and the exit code stays 0
# (docs/report.md). The mutants are generated from one seed (--seed): a fixed
# catalogue that covers every class the issue names, plus seeded random
# mutations of a random file of a complete run.

MUTANT_ROWS = 21  # a short run keeps 100 reports fast
RUN_FILES = ["summary.json", "scenario.yaml", "traces/true_state.csv", "traces/estimate_agent_1.csv",
             "traces/estimate_agent_2.csv", "traces/internals_agent_1.csv", "traces/transmissions.csv"]
EXTRA_FILES = ["traces/internals_agent_1.csv", "traces/transmissions.csv"]  # only in base_run(extras=True)
# summary.json keys report.py reads, with a value of the right type (the
# random retype mutation replaces one of them by a value of another type).
SUMMARY_KEYS = [(["scenario"], str), (["transport"], str), (["success"], bool), (["steps_planned"], int),
                (["steps_completed"], int), (["sim_time_s"], float), (["trace_digest"], str),
                (["metrics"], dict), (["metrics", "mse_tail"], float), (["metrics", "mse_windows"], dict),
                (["metrics", "mse_windows", "early"], float), (["agents"], list), (["agents", 0], dict),
                (["agents", 0, "id"], int), (["agents", 1, "transmissions"], int), (["attacks"], list),
                (["attacks", 0], dict), (["attacks", 0, "name"], str), (["attacks", 0, "active_windows"], list),
                (["attacks", 0, "active_windows", 0], list)]
DEEP = 100000


def base_run(root, name, extras=False, rows=MUTANT_ROWS):
    """A complete, consistent two-agent run (summary, scenario, traces; with
    extras also an internals trace and transmissions.csv, which cost two more
    figures)."""
    internals = {1: {"eps_hat": lambda t, i: 1.0 + t}} if extras else {}
    agents = [{"id": i, "transmissions": 7 * i, "periodic_equivalent": 1001, "min_inter_event_s": 0.03,
               "detection_times_s": [0.1]} for i in (1, 2)]
    d, _ = make_run(root, name, 1, 1, [1, 2], internals, summary_extra={
        "agents": agents, "attacks": [{"name": "dos_links", "kind": "dos", "active_windows": [[0.05, 0.1]]},
                                      {"name": "fdi", "kind": "fdi", "active_windows": [[0.1, 0.2]]}]},
        attacks_yaml="attacks:\n  - name: dos_links\n    kind: dos\n    links: [\"estimate:*\"]\n"
                     "    intervals: [[0.05, 0.1]]\n", rows=rows)
    if not extras:
        return d
    with open(os.path.join(d, "traces", "transmissions.csv"), "w") as f:
        f.write("step,time,kind,from,to,channel,message,outcome\n")
        for k in range(0, rows, 2):
            f.write("%d,%r,estimate,agent_1,agent_2,0,data,delivered\n" % (k * 10, k * DT))
    return d


def _path(d, rel):
    return os.path.join(d, *rel.split("/"))


def put(d, rel, data):
    p = _path(d, rel)
    remove(p)
    os.makedirs(os.path.dirname(p), exist_ok=True)
    with open(p, "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode("utf-8", "surrogatepass"))


def remove(p):
    if os.path.islink(p) or os.path.isfile(p) or (os.path.exists(p) and not os.path.isdir(p)):
        os.unlink(p)
    elif os.path.isdir(p):
        shutil.rmtree(p)


def get(d, rel):
    with open(_path(d, rel), "rb") as f:
        return f.read()


def replace_by_dir(d, rel):
    p = _path(d, rel)
    remove(p)
    os.makedirs(os.path.join(p, "inner"))


def replace_by_fifo(d, rel):
    p = _path(d, rel)
    remove(p)
    os.mkfifo(p)


def replace_by_link(d, rel, target):
    p = _path(d, rel)
    remove(p)
    os.symlink(target, p)


def set_json(d, keys, raw):
    """summary.json with the value at keys replaced by the JSON text raw
    (raw text, so that it can hold what json.dumps cannot: huge integers,
    100 000-deep nesting, lone surrogates, NaN)."""
    doc = json.loads(get(d, "summary.json"))
    node = doc
    for k in keys[:-1]:
        node = node[k]
    node[keys[-1]] = "@@RAW@@"
    put(d, "summary.json", json.dumps(doc, indent=1).replace('"@@RAW@@"', raw))


def edit_text(d, rel, old, new):
    text = get(d, rel).decode()
    assert old in text, (rel, old)
    put(d, rel, text.replace(old, new, 1))


def csv_lines(d, rel):
    return get(d, rel).decode().splitlines()


def deep_list(n):
    return "[" * n + "]" * n


WRONG_TYPE_VALUES = {str: ['"text"', "[1, 2]", '{"a": 1}'], bool: ['"false"', "0", "null"],
                     int: ['"12"', "1.5", "[1]", "true", "-3", "1e400"], float: ['"0.5"', "[0.5]", "true", "{}"],
                     dict: ["[1, 2]", '"map"', "3"], list: ['{"id": 1}', '"list"', "7"]}


def catalogue():
    """(name, mutate(d), fragment the status must contain). Every class of
    malformation issue 15 lists has at least one entry."""
    huge = "9" * 400       # a JSON integer far beyond 2^63 (and beyond float)
    huger = "9" * 5000     # beyond Python's 4300-digit int conversion limit
    S = "summary.json"
    Y = "scenario.yaml"
    T = "traces/true_state.csv"
    E = "traces/estimate_agent_1.csv"
    I = "traces/internals_agent_1.csv"
    X = "traces/transmissions.csv"
    c = [
        # summary.json: wrong JSON type or shape
        ("summary_list", lambda d: put(d, S, "[1, 2, 3]"), S),
        ("summary_string", lambda d: put(d, S, '"summary"'), S),
        ("summary_number", lambda d: put(d, S, "42"), S),
        ("summary_null", lambda d: put(d, S, "null"), S),
        ("summary_agents_object", lambda d: set_json(d, ["agents"], '{"id": 1}'), S),
        ("summary_agents_scalars", lambda d: set_json(d, ["agents"], '[1, "x", null]'), S),
        ("summary_agent_id_string", lambda d: set_json(d, ["agents", 0, "id"], '"one"'), S),
        ("summary_attacks_string", lambda d: set_json(d, ["attacks"], '"dos"'), S),
        ("summary_window_one_number", lambda d: set_json(d, ["attacks", 0, "active_windows"], "[[1]]"), S),
        ("summary_window_text", lambda d: set_json(d, ["attacks", 0, "active_windows"], '[[0.1, "x"]]'), S),
        ("summary_window_infinite", lambda d: set_json(d, ["attacks", 0, "active_windows"], "[[1e999, 2]]"), S),
        ("summary_metrics_list", lambda d: set_json(d, ["metrics"], "[1, 2]"), S),
        ("summary_mse_windows_string", lambda d: set_json(d, ["metrics", "mse_windows"], '"abc"'), S),
        ("summary_mse_window_string", lambda d: set_json(d, ["metrics", "mse_windows", "early"], '"x"'), S),
        ("summary_success_string", lambda d: set_json(d, ["success"], '"false"'), S),
        ("summary_scenario_object", lambda d: set_json(d, ["scenario"], '{"a": 1}'), S),
        ("summary_digest_list", lambda d: set_json(d, ["trace_digest"], "[1]"), S),
        ("summary_steps_negative", lambda d: set_json(d, ["steps_completed"], "-5"), S),
        ("summary_nan_token", lambda d: set_json(d, ["metrics", "mse_final"], "NaN"), S),
        ("summary_lone_surrogate", lambda d: set_json(d, ["scenario"], '"\\ud800abc"'), S),
        # 100 000-deep nesting
        ("summary_deep_array", lambda d: put(d, S, deep_list(DEEP)), S),
        ("summary_deep_object", lambda d: put(d, S, '{"a":' * DEEP + "1" + "}" * DEEP), S),
        ("summary_deep_metric", lambda d: set_json(d, ["metrics", "mse_tail"], deep_list(DEEP)), S),
        ("summary_nested_agent_key", lambda d: set_json(d, ["agents", 0, "extra"], deep_list(500)), S),
        ("summary_nested_metric", lambda d: set_json(d, ["metrics", "extra"], deep_list(500)), S),
        # huge integers
        ("summary_huge_steps", lambda d: set_json(d, ["steps_completed"], huge), S),
        ("summary_huger_steps", lambda d: set_json(d, ["steps_completed"], huger), S),
        ("summary_huge_mse", lambda d: set_json(d, ["metrics", "mse_tail"], huge), S),
        ("summary_huge_transmissions", lambda d: set_json(d, ["agents", 1, "transmissions"], huge), S),
        ("summary_huge_agent_id", lambda d: set_json(d, ["agents", 0, "id"], huge), S),
        # unreadable, empty, binary, special files
        ("summary_truncated", lambda d: put(d, S, get(d, S)[:40]), S),
        ("summary_empty", lambda d: put(d, S, b""), S),
        ("summary_binary", lambda d: put(d, S, b"\xff\xfe\x00\x89PNG garbage"), S),
        ("summary_directory", lambda d: replace_by_dir(d, S), S),
        ("summary_fifo", lambda d: replace_by_fifo(d, S), S),
        ("summary_dev_zero", lambda d: replace_by_link(d, S, "/dev/zero"), S),
        ("summary_symlink_loop", lambda d: replace_by_link(d, S, "summary.json"), S),
        ("summary_too_large", lambda d: os.truncate(_path(d, S), 17 * 1024 * 1024), S),
        # scenario.yaml
        ("yaml_invalid_utf8", lambda d: put(d, Y, get(d, Y).replace(b"synthetic", b"synth\xff\xfetic")), Y),
        ("yaml_nul", lambda d: put(d, Y, get(d, Y).replace(b"duration", b"dura\x00tion")), Y),
        ("yaml_deep_intervals", lambda d: edit_text(d, Y, "intervals: [[0.05, 0.1]]", "intervals: " + deep_list(DEEP)), Y),
        ("yaml_huge_duration", lambda d: edit_text(d, Y, "duration: 1.0", "duration: " + huger), Y),
        ("yaml_duration_text", lambda d: edit_text(d, Y, "duration: 1.0", "duration: long"), Y),
        ("yaml_duration_negative", lambda d: edit_text(d, Y, "duration: 1.0", "duration: -1"), Y),
        ("yaml_interval_flat", lambda d: edit_text(d, Y, "intervals: [[0.05, 0.1]]", "intervals: [1, 2]"), Y),
        ("yaml_window_text", lambda d: edit_text(d, Y, "early: [0, 0.25]", "early: [a, b]"), Y),
        ("yaml_agent_id_huge", lambda d: edit_text(d, Y, "- id: 1\n", "- id: %s\n" % huger), Y),
        ("yaml_directory", lambda d: replace_by_dir(d, Y), Y),
        ("yaml_empty", lambda d: put(d, Y, b""), Y),
        ("yaml_fifo", lambda d: replace_by_fifo(d, Y), Y),
        # traces: binary bytes, too few columns, huge numbers, special files
        ("truth_binary", lambda d: put(d, T, get(d, T)[:60] + b"\xc3\x28\xff" + get(d, T)[60:]), T),
        ("truth_nul", lambda d: put(d, T, get(d, T)[:60] + b"\x00" + get(d, T)[60:]), T),
        ("truth_one_column", lambda d: put(d, T, "step\n" + "\n".join(str(10 * k) for k in range(MUTANT_ROWS)) + "\n"), T),
        ("truth_no_state_columns", lambda d: put(d, T, "step,time\n0,0\n10,0.01\n"), T),
        ("truth_columns_out_of_order", lambda d: put(d, T, "x1,d1,step,time\n1,2,0,0\n1,2,10,0.01\n"), T),
        ("truth_short_row_inside", lambda d: put(d, T, "\n".join(csv_lines(d, T)[:5] + ["40,0.04"] + csv_lines(d, T)[5:]) + "\n"), T),
        ("truth_all_rows_short", lambda d: put(d, T, "\n".join([csv_lines(d, T)[0]] + [",".join(l.split(",")[:3]) for l in csv_lines(d, T)[1:]]) + "\n"), T),
        ("truth_directory", lambda d: replace_by_dir(d, T), T),
        ("truth_shorter_than_estimates", lambda d: put(d, T, "\n".join(csv_lines(d, T)[:8]) + "\n"), T),
        ("traces_is_a_file", lambda d: (shutil.rmtree(_path(d, "traces")), put(d, "traces", "not a directory\n")), "traces"),
        ("estimate_one_column", lambda d: put(d, E, "step\n0\n10\n"), E),
        ("estimate_huge_integers", lambda d: put(d, E, "\n".join(csv_lines(d, E)[:3] + ["20,0.02,%s,1" % huge] + csv_lines(d, E)[4:]) + "\n"), E),
        ("estimate_huger_integers", lambda d: put(d, E, "\n".join(csv_lines(d, E)[:3] + ["20,0.02,%s,1" % huger] + csv_lines(d, E)[4:]) + "\n"), E),
        ("estimate_text_cell", lambda d: put(d, E, "\n".join(csv_lines(d, E)[:3] + ["20,0.02,abc,1"] + csv_lines(d, E)[4:]) + "\n"), E),
        ("estimate_empty", lambda d: put(d, E, b""), E),
        ("estimate_huge_field", lambda d: put(d, E, csv_lines(d, E)[0] + "\n" + "7" * 200000 + "\n"), E),
        ("estimate_dev_zero", lambda d: replace_by_link(d, E, "/dev/zero"), E),
        ("estimate_huge_agent_id", lambda d: shutil.copy(_path(d, E), _path(d, "traces/estimate_agent_99999999999999999999.csv")),
         "estimate_agent_99999999999999999999.csv"),
        ("internals_one_column", lambda d: put(d, I, "step\n0\n10\n"), I),
        ("internals_binary_header", lambda d: put(d, I, b"step,time,\xff\xfe\n0,0,1\n"), I),
        ("transmissions_binary", lambda d: put(d, X, get(d, X) + b"\x80\x81\x82\n"), X),
        ("transmissions_directory", lambda d: replace_by_dir(d, X), X),
        ("transmissions_nul", lambda d: put(d, X, get(d, X) + b"10,0.1,estimate,agent_1\x00,agent_2,0,data,ok\n"), X),
    ]
    return c


def extreme_but_valid():
    """Directories that are not malformed but stress the report (no traceback,
    no hang; the status may be ok)."""
    E = "traces/estimate_agent_1.csv"
    mathtext = "$\\frac{$x_^ {broken"
    return [
        ("name_mathtext", lambda d: (set_json(d, ["scenario"], json.dumps(mathtext)),
                                     edit_text(d, "scenario.yaml", "name: name_mathtext", "name: '%s'" % mathtext))),
        ("name_one_megabyte", lambda d: set_json(d, ["scenario"], json.dumps("n" * (1 << 20)))),
        ("estimate_1e308", lambda d: put(d, E, "\n".join(csv_lines(d, E)[:3] + ["20,0.02,1e308,-1e308"] + csv_lines(d, E)[4:]) + "\n")),
        ("estimate_inf_nan", lambda d: put(d, E, "\n".join(csv_lines(d, E)[:3] + ["20,0.02,inf,nan"] + csv_lines(d, E)[4:]) + "\n")),
        ("internals_many_columns", lambda d: put(d, "traces/internals_agent_1.csv",
                                                 "step,time," + ",".join("$c_%d" % k for k in range(200)) + "\n"
                                                 + "".join("%d,%r,%s\n" % (10 * k, k * DT, ",".join(["1"] * 200)) for k in range(MUTANT_ROWS)))),
        ("window_far_outside", lambda d: set_json(d, ["attacks", 0, "active_windows"], "[[1e300, 1.5e300], [-1e300, 0.5]]")),
    ]


def random_mutation(d, rng, rel):
    """One seeded mutation of the file rel of the run; returns what it did."""
    kinds = ["binary", "nul", "empty", "directory", "fifo", "dev_zero"]
    if rel == "summary.json":
        kinds += ["retype", "retype", "retype", "huge_int", "deep"]
    elif rel == "scenario.yaml":
        kinds += ["deep_value"]
    else:
        kinds += ["few_columns", "bad_cell"]
    kind = rng.choice(kinds)
    data = get(d, rel)
    if kind == "binary":  # bytes that are never valid UTF-8 at a random offset
        at = rng.randrange(len(data) + 1)
        junk = bytes([rng.choice([0xff, 0xfe, 0xc0, 0xc1, 0xf5])]) + bytes(rng.randrange(256) for _ in range(rng.randrange(8)))
        put(d, rel, data[:at] + junk + data[at:])
    elif kind == "nul":
        at = rng.randrange(1, len(data))
        put(d, rel, data[:at] + b"\x00" + data[at:])
    elif kind == "empty":
        put(d, rel, b"")
    elif kind == "directory":
        replace_by_dir(d, rel)
    elif kind == "fifo":
        replace_by_fifo(d, rel)
    elif kind == "dev_zero":
        replace_by_link(d, rel, "/dev/zero")
    elif kind == "retype":
        keys, typ = rng.choice(SUMMARY_KEYS)
        set_json(d, keys, rng.choice(WRONG_TYPE_VALUES[typ]))
    elif kind == "huge_int":
        keys, _ = rng.choice([k for k in SUMMARY_KEYS if k[1] in (int, float)])
        set_json(d, keys, "9" * rng.choice([20, 400, 5000]))
    elif kind == "deep":
        keys, _ = rng.choice(SUMMARY_KEYS)
        set_json(d, keys, deep_list(rng.choice([100, 5000, DEEP])))
    elif kind == "deep_value":
        key = rng.choice(["duration: 1.0", "intervals: [[0.05, 0.1]]", "early: [0, 0.25]"])
        edit_text(d, rel, key, key.split(":")[0] + ": " + deep_list(rng.choice([2000, DEEP])))
    elif kind == "few_columns":
        lines = data.decode().splitlines()
        put(d, rel, "\n".join(",".join(l.split(",")[:1]) for l in lines) + "\n")
    elif kind == "bad_cell":
        lines = data.decode().splitlines()
        r = rng.randrange(1, len(lines))
        cells = lines[r].split(",")
        cells[rng.randrange(min(len(cells), 2))] = rng.choice(["abc", "9" * 400, "1.2.3", "--"])
        lines[r] = ",".join(cells)
        put(d, rel, "\n".join(lines) + "\n")
    return "%s (%s)" % (rel, kind)


def build_malformed(root, seed, n_random):
    """[(dir, description, fragment or None)]: the catalogue, the valid
    extremes and n_random seeded mutations, each in its own directory."""
    rng = random.Random(seed)
    out = []
    for name, mutate, fragment in catalogue():
        d = base_run(root, name, extras=fragment in (EXTRA_FILES))
        mutate(d)
        out.append((d, name, fragment))
    for name, mutate in extreme_but_valid():
        d = base_run(root, name, extras=True)
        mutate(d)
        out.append((d, name, None))
    for k in range(n_random):
        rel = rng.choice(RUN_FILES)
        d = base_run(root, "random_%02d" % k, extras=rel in EXTRA_FILES)
        what = random_mutation(d, rng, rel)
        out.append((d, "random_%02d: %s" % (k, what), rel))
    return out
