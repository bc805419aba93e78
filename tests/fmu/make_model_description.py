#!/usr/bin/python3
"""Writes the modelDescription.xml of the test FMUs (tests/fmu/*.c): the
variable tables below follow the value references of the C sources.
Usage: make_model_description.py MODEL INTERFACES OUT.xml [--fmi-version V] [--needs-tool]
INTERFACES: me, cs or me,cs."""
import sys

LINEAR = dict(
    guid="{6b1f8b8e-resbed-linear-exosystem-1}",
    states=["x1", "x2", "x3", "x4", "d1", "d2", "d3", "d4"],
    start=[5, 5, 5, 5, 0.3, 0.3, 0.3, 0.3],
    inputs=["gamma1", "gamma2", "gamma3", "gamma4"],
    outputs=[f"y{i}_{r}" for i in range(1, 5) for r in (1, 2)],
    parameters=[(f"A[{i},{j}]", v) for (i, j), v in zip([(i, j) for i in range(1, 5) for j in range(1, 5)],
                [-0.837, 0.5427, 0, 0, -0.5427, -0.837, 0, 0, 0, 0, -0.9851, 0, 0, 0, 0, -0.9556])]
    + [(f"S[{i},{j}]", v) for (i, j), v in zip([(i, j) for i in range(1, 5) for j in range(1, 5)],
                [1.5, 0, -3, 0, 0, -1.5, 0, 3, 3, 0, -1.5, 0, -3, 0, 1.5, 0])]
    + [(f"D[{r},{c}]", v) for (r, c), v in zip([(r, c) for r in (1, 2) for c in range(1, 5)],
                [0.24, 0.42, 0.16, 0.18, 0.22, 0.4, 0.16, 0.16])],
)
PENDULUM = dict(
    guid="{0c6a2d4e-resbed-double-pendulum-1}",
    states=[f"f{b}.{n}" for b in (1, 2, 3) for n in ("y1", "y2", "y1dot", "y2dot")],  # as double_pendulum_group
    start=[0.1, 0.4, 0, 0, 0.6, 0.3, 0, 0, 0, 0.2, 0, 0],
    inputs=[f"u{b}_{j}" for b in (1, 2, 3) for j in (1, 2)],
    outputs=[f"y{b}_{j}" for b in (1, 2, 3) for j in (1, 2)],
    parameters=[(f"M{p}_{b}", v) for b, m3 in ((1, 0.25), (2, 0.5), (3, 0.3)) for p, v in ((1, 1), (2, 1), (3, m3))],
)
BALL = dict(
    guid="{3e9a71c2-resbed-bouncing-ball-1}",
    states=["h", "v"],
    start=[1, 0],
    inputs=[],
    outputs=["height", "bounces", "marks", "mark_time"],
    parameters=[("e", 0.8), ("g", 9.81), ("t_mark", 0.3005)],
    indicators=1,
)


def main():
    model, interfaces, out = sys.argv[1], sys.argv[2].split(","), sys.argv[3]
    version = sys.argv[5] if len(sys.argv) > 5 and sys.argv[4] == "--fmi-version" else "2.0"
    needs_tool = ' needsExecutionTool="true"' if "--needs-tool" in sys.argv else ""
    m = {"linear_exosystem": LINEAR, "double_pendulum": PENDULUM, "bouncing_ball": BALL}[model]
    n = len(m["states"])
    rows, vr = [], 0

    def var(name, attrs, real):
        nonlocal vr
        rows.append(f'    <ScalarVariable name="{name}" valueReference="{vr}" {attrs}><Real {real}/></ScalarVariable>')
        vr += 1

    for s, v in zip(m["states"], m["start"]):
        var(s, 'causality="local" variability="continuous" initial="exact"', f'start="{v}"')
    for i, s in enumerate(m["states"]):
        var(f"der({s})", 'causality="local" variability="continuous" initial="calculated"', f'derivative="{i + 1}"')
    for s in m["inputs"]:
        var(s, 'causality="input" variability="continuous"', 'start="0"')
    first_output = vr + 1
    for s in m["outputs"]:
        var(s, 'causality="output" variability="continuous" initial="calculated"', "")
    for s, v in m["parameters"]:
        var(s, 'causality="parameter" variability="fixed" initial="exact"', f'start="{v}"')
    var("fail_at_time", 'causality="parameter" variability="fixed" initial="exact"', 'start="-1"')
    ident = model
    parts = [f'<?xml version="1.0" encoding="UTF-8"?>',
             f'<fmiModelDescription fmiVersion="{version}" modelName="{model}" guid="{m["guid"]}" '
             f'generationTool="resbed tests/fmu" numberOfEventIndicators="{m.get("indicators", 0)}">']
    if "me" in interfaces:
        parts.append(f'  <ModelExchange modelIdentifier="{ident}"{needs_tool}/>')
    if "cs" in interfaces:
        parts.append(f'  <CoSimulation modelIdentifier="{ident}" canHandleVariableCommunicationStepSize="true"/>')
    parts.append("  <ModelVariables>")
    parts += rows
    parts.append("  </ModelVariables>")
    parts.append("  <ModelStructure>")
    parts.append("    <Outputs>")
    parts += [f'      <Unknown index="{first_output + i}"/>' for i in range(len(m["outputs"]))]
    parts.append("    </Outputs>")
    parts.append("    <Derivatives>")
    parts += [f'      <Unknown index="{n + i + 1}"/>' for i in range(n)]
    parts.append("    </Derivatives>")
    parts.append("  </ModelStructure>")
    parts.append("</fmiModelDescription>")
    with open(out, "w") as f:
        f.write("\n".join(parts) + "\n")


if __name__ == "__main__":
    main()
