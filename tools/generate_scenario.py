#!/usr/bin/python3
"""Generates a scenario of the flagship's kind at any size: a power grid of N
distributed generators on a sparse line graph, one distributed Luenberger
estimator per generator with one sensor (of the whole state, (1.3), or with
--scheme local of its own generator's state), and an attack set that grows
with it (DoS on a share of the estimate links, FDI on a share of the sensors).

  /usr/bin/python3 tools/generate_scenario.py ring --agents 64 --out runs/ring64.yaml
  /usr/bin/python3 tools/generate_scenario.py grid --agents 100 --dos-fraction 0.1 --fdi-fraction 0.05
  /usr/bin/python3 tools/generate_scenario.py ring --agents 128 --scheme local --out runs/ring128-local.yaml
  build/bin/resbed run runs/ring64.yaml --transport cyclone

The model (every number follows from N, the shape and the options):
  x' = A x,  A = -(diag(a_i) + c * L_lines)     (n_x = N, no exosystem)
  y_i = x_i                                       (agent i's one sensor)
where L_lines is the Laplacian of the power lines (ring: i -- i+1 mod N;
grid: a rows x cols lattice, rows = the largest divisor of N not above
sqrt(N)), a_i = 0.5 + 0.1 (i mod 3) the generators' own damping and c the
line coupling. A is symmetric and negative definite, so the design below is
stable without an LMI: K_i = k e_i (output injection on the own state) and
L_ij = -l I (consensus on the same graph) make the stacked error dynamics
blockdiag(A - K_i C_i) - l (L_lines (x) I) symmetric negative definite.

The communication topology is the power-line graph itself, so every agent
has 2 (ring) or at most 4 (grid) neighbours however large N is.

Schemes (--scheme):
  whole (default)  agent kind `luenberger`: each agent estimates the whole
                   state (n_x = N entries), so its work per step grows with N.
  local            agent kind `local_luenberger`: agent i estimates only its
                   own generator's state x_i,
                     xhat_i' = A_ii xhat_i + sum_{j in N_i} A_ij xhat_j + k (y_i - xhat_i),
                   from the estimates its line neighbours send, so its work
                   per step grows with its neighbourhood, not with N. Its
                   error obeys e' = (A - k I) e (every neighbour delivered):
                   stable for k > max eig(A), i.e. for every k >= 0 here.

Attacks (deterministic in --seed): DoS on round(dos_fraction * links) of the
directed estimate links, each over one window inside the run; FDI (a bias)
on round(fdi_fraction * N) of the sensors over the second half of the run.
The result is a plain scenario: `resbed run` validates it like any other.
"""
import argparse
import math
import random
import sys

import yaml


def line_graph(shape, n):
    """Undirected edges (i, j), 1-based, i < j, of the power-line graph."""
    if shape == "ring":
        if n < 3:
            raise SystemExit("generate_scenario: ring: --agents must be at least 3")
        return sorted({tuple(sorted((i, i % n + 1))) for i in range(1, n + 1)})
    rows = max(r for r in range(1, int(math.isqrt(n)) + 1) if n % r == 0)
    cols = n // rows
    if rows == 1:
        raise SystemExit(f"generate_scenario: grid: --agents {n} has no factorisation rows x cols with rows >= 2 "
                         "(use a composite N, or ring)")
    edges = []
    for r in range(rows):
        for c in range(cols):
            i = r * cols + c + 1
            if c + 1 < cols:
                edges.append((i, i + 1))
            if r + 1 < rows:
                edges.append((i, i + cols))
    return sorted(edges)


def number(x):
    """A float as YAML writes it shortest and exactly (ints stay ints)."""
    return int(x) if float(x).is_integer() else float(x)


def generate(shape, n, coupling, gain, consensus, duration, step, seed, dos_fraction, fdi_fraction, fdi_bias,
             scheme="whole"):
    edges = line_graph(shape, n)
    degree = [0] * (n + 1)
    for i, j in edges:
        degree[i] += 1
        degree[j] += 1
    A = [[0.0] * n for _ in range(n)]
    for i in range(1, n + 1):
        A[i - 1][i - 1] = -(0.5 + 0.1 * (i % 3)) - coupling * degree[i]
    for i, j in edges:
        A[i - 1][j - 1] = coupling
        A[j - 1][i - 1] = coupling
    laplacian = [[0] * n for _ in range(n)]
    for i in range(1, n + 1):
        laplacian[i - 1][i - 1] = degree[i]
    for i, j in edges:
        laplacian[i - 1][j - 1] = -1
        laplacian[j - 1][i - 1] = -1

    rng = random.Random(seed)
    directed = [(i, j) for i, j in edges] + [(j, i) for i, j in edges]
    directed.sort()
    attacks = []
    for i, j in sorted(rng.sample(directed, round(dos_fraction * len(directed)))):
        start = round(rng.uniform(0.1, 0.6) * duration / step) * step
        length = round(rng.uniform(0.1, 0.3) * duration / step) * step
        attacks.append({"name": f"dos_estimate_{i}_to_{j}", "kind": "dos", "links": [f"estimate:{i}->{j}"],
                        "intervals": [[number(round(start, 9)), number(round(start + length, 9))]]})
    for i in sorted(rng.sample(range(1, n + 1), round(fdi_fraction * n))):
        attacks.append({"name": f"fdi_sensor_{i}", "kind": "fdi", "links": [f"measurement:plant->{i}"],
                        "from": number(round(duration / 2, 9)), "bias": number(fdi_bias)})

    scenario = {
        "name": f"{shape}{n}",
        "description": (f"Generated by tools/generate_scenario.py {shape} --agents {n}: {n} generators on a "
                        f"{shape} of power lines, one {'local (own-state) ' if scheme == 'local' else ''}Luenberger estimator per generator, "
                        f"{sum(a['kind'] == 'dos' for a in attacks)} DoS and {sum(a['kind'] == 'fdi' for a in attacks)} FDI attacks."),
        "duration": number(duration),
        "step": number(step),
        "seed": seed,
        "plant": {
            "model": "linear_exosystem",
            "A": [[number(v) for v in row] for row in A],
            "B": {"zeros": [n, 0]},
            "S": [],
            "x0": [number(5 * math.cos(i)) for i in range(n)],
            "d0": [],
            "noise": {"kind": "none"},
            "sensors": [{"agent": i, "C": [[1 if k == i else 0 for k in range(1, n + 1)]]} for i in range(1, n + 1)],
        },
        "topology": {"laplacian": laplacian},
        "agent_defaults": {
            "algorithm": "luenberger",
            "luenberger": {"augmented": False, "L": {"eye": n, "scale": number(-consensus)}},
        },
        "agents": [{"id": i, "luenberger": {"K": [[number(gain) if k == i else 0] for k in range(1, n + 1)]}}
                   for i in range(1, n + 1)],
        "attacks": attacks,
        "recording": {"every": 10},
        "lockstep": {"step_timeout": 10, "discovery_timeout": max(30, n)},
    }
    if scheme == "local":
        # Agent i estimates x_i alone; A_ij comes from the plant, the neighbours' x_j over the links.
        scenario["agent_defaults"] = {"algorithm": "local_luenberger"}
        scenario["agents"] = [{"id": i, "local_luenberger": {"L": [[number(gain)]]}} for i in range(1, n + 1)]
    return scenario


class FlowRows(yaml.SafeDumper):
    """Matrix rows (lists of numbers) in flow style, everything else block."""


def _represent_list(dumper, data):
    flow = all(isinstance(v, (int, float)) for v in data)
    return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flow)


FlowRows.add_representer(list, _represent_list)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("shape", choices=["ring", "grid"], help="power-line graph: ring, or a rows x cols lattice")
    parser.add_argument("--agents", type=int, required=True, help="N, the number of generators (= agents)")
    parser.add_argument("--out", help="scenario file to write (default: standard output)")
    parser.add_argument("--duration", type=float, default=1.0, help="[s] (default 1)")
    parser.add_argument("--step", type=float, default=0.001, help="[s] lockstep step h (default 0.001)")
    parser.add_argument("--seed", type=int, default=1, help="scenario seed, also picks the attacked links and sensors")
    parser.add_argument("--coupling", type=float, default=1.0, help="line coupling c (default 1)")
    parser.add_argument("--gain", type=float, default=5.0, help="k in K_i = k e_i, with --scheme local L_i = k (default 5)")
    parser.add_argument("--consensus", type=float, default=2.0, help="l in L_ij = -l I (default 2; --scheme whole only)")
    parser.add_argument("--scheme", choices=["whole", "local"], default="whole",
                        help="whole: each agent estimates all N states (luenberger); local: its own state from its "
                             "neighbours' estimates (local_luenberger); default whole")
    parser.add_argument("--dos-fraction", type=float, default=0.05, help="share of directed estimate links under DoS (default 0.05)")
    parser.add_argument("--fdi-fraction", type=float, default=0.05, help="share of sensors under FDI (default 0.05)")
    parser.add_argument("--fdi-bias", type=float, default=2.0, help="the FDI bias on an attacked sensor (default 2)")
    a = parser.parse_args(argv)
    if a.agents < 2:
        parser.error("--agents must be at least 2")
    for name in ("dos_fraction", "fdi_fraction"):
        if not 0 <= getattr(a, name) <= 1:
            parser.error(f"--{name.replace('_', '-')} must be in [0, 1]")
    scenario = generate(a.shape, a.agents, a.coupling, a.gain, a.consensus, a.duration, a.step, a.seed,
                        a.dos_fraction, a.fdi_fraction, a.fdi_bias, a.scheme)
    text = ("# " + scenario["description"] + "\n# " + " ".join(["tools/generate_scenario.py"] + (argv or sys.argv[1:]))
            + "\n" + yaml.dump(scenario, Dumper=FlowRows, sort_keys=False, width=1 << 20))
    if a.out:
        with open(a.out, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
