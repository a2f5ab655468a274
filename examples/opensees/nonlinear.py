"""A shear building with nonlinear stories (docs/models.md I) in OpenSees and in rild, alone.

Reads a rild ShearBuilding fixture with `story_hysteresis` and builds it in OpenSees (openseespy):
each story a zeroLength element carrying, in parallel, an Elastic material (the column's
stiffness, or none for a Bilinear story, and the story's viscous damping as its `eta`) and a
Steel01 material for the law:
  Bilinear(F_y, b)            Steel01(F_y, k_column, b) and no elastic stiffness beside it;
  LeadRubber(Q, u_y)          Steel01(Q, Q/u_y, 0) beside the column;
  FrictionPendulum(mu, u_y)   Steel01(mu W, mu W/u_y, 0) beside the column, W the carried weight.
A linear dashpot of --viscous N·s/m across the isolation story. Newmark average acceleration,
Newton, NormDispIncr 1e-12.

Why the two programs can agree to the Newton tolerances: rild's step holds the ground
acceleration over the step, OpenSees' interpolates it linearly. Average acceleration advances
(x, v) through a_k + a_{k+1} only, in which OpenSees has P_k + P_{k+1} and rild 2 P_held; so rild
is given the step means P_held,k = (P_k + P_{k+1})/2 (`write-grounds` below) and the two
recurrences are the same. What is left: each program's Newton tolerance and rounding.

Subcommands:
  write-grounds RECORD SCALE DT OUT [SECONDS]   the record (its first SECONDS) resampled at DT
                                      (linear interpolation) for OpenSees, and its step means for
                                      rild (shared text format)
  opensees FIXTURE GROUND DT VISCOUS OUT/opensees.json   the OpenSees run
  summarise TIMESERIES_CSV STORIES OUT.json            rild's response as the same JSON
"""

import json
import math
import re
import sys
from pathlib import Path

G0 = 9.80665
UNIT = {"kg": 1.0, "t": 1000.0, "N/m": 1.0, "kN/m": 1000.0, "N*s/m": 1.0, "kN*s/m": 1000.0}


def read_fixture(path):
    """Masses (kg), story stiffnesses (N/m), dampings (N·s/m) and laws (all `Linear` where the
    fixture gives none) of a ShearBuilding fixture."""
    text = re.sub(r"//[^\n]*", "", Path(path).read_text())
    units = re.search(r'units:\s*\(mass:\s*"([^"]+)",\s*stiffness:\s*"([^"]+)",\s*damping:\s*"([^"]+)"\)', text)
    if not units:
        sys.exit(f"{path}: no `units: (mass: …, stiffness: …, damping: …)`")
    m_u, k_u, c_u = (UNIT[u] for u in units.groups())
    number = r"([0-9.eE+-]+)"
    stories = re.findall(rf"\(mass:\s*{number},\s*stiffness:\s*{number},\s*damping:\s*{number}\)", text)
    scale_match = re.search(r"damping_scale:\s*\[([^\]]*)\]", text)
    scale = [float(s) for s in scale_match.group(1).split(",") if s.strip()] if scale_match else []
    scale = scale or [1.0] * len(stories)
    if not stories:
        sys.exit(f"{path}: no stories")
    laws_match = re.search(r"story_hysteresis:\s*\[(.*?)\]\s*,?\s*\)", text, re.S)
    laws = []
    for kind, body in re.findall(r"(Linear|Bilinear|LeadRubber|FrictionPendulum)(?:\(([^)]*)\))?",
                                 laws_match.group(1) if laws_match else ""):
        fields = dict((k, float(v)) for k, v in re.findall(rf"(\w+):\s*{number}", body or ""))
        laws.append((kind, fields))
    # No `story_hysteresis`: every story linear.
    laws = laws or [("Linear", {})] * len(stories)
    if len(laws) != len(stories) or len(scale) != len(stories):
        sys.exit(f"{path}: {len(laws)} laws and {len(scale)} damping scales for {len(stories)} stories")
    mass = [float(m) * m_u for m, _, _ in stories]
    stiffness = [float(k) * k_u for _, k, _ in stories]
    damping = [float(c) * c_u * s for (_, _, c), s in zip(stories, scale)]
    return mass, stiffness, damping, laws


def read_record(path):
    """(dt, samples) of a record in the shared text format."""
    dt, samples = None, []
    for line in Path(path).read_text().splitlines():
        line = line.strip()
        if line.startswith("#"):
            m = re.match(r"#\s*dt_s:\s*([0-9.eE+-]+)", line)
            if m:
                dt = float(m.group(1))
        elif line:
            samples.append(float(line.split()[1]))
    if dt is None or not samples:
        sys.exit(f"{path}: no dt_s or no samples")
    return dt, samples


def write_shared(path, name, dt, values):
    lines = [f"# name: {name}", f"# dt_s: {dt!r}", f"# npts: {len(values)}", "# units: m/s^2"]
    lines += [f"{i * dt:.6f} {v!r}" for i, v in enumerate(values)]
    Path(path).write_text("\n".join(lines) + "\n")


def write_grounds(record, scale, dt, out, seconds=None):
    rdt, raw = read_record(record)
    n = int(math.floor((len(raw) - 1) * rdt / dt)) + 1
    if seconds is not None:
        n = min(n, int(round(seconds / dt)) + 1)
    at = []
    for i in range(n):
        s = i * dt / rdt
        j = min(int(s), len(raw) - 2)
        at.append(scale * (raw[j] + (s - j) * (raw[j + 1] - raw[j])))
    means = [0.5 * (at[i] + at[i + 1]) for i in range(n - 1)] + [0.5 * at[-1]]
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    write_shared(out / "ground-opensees.txt", f"{Path(record).stem} x {scale} at {dt} s", dt, at)
    write_shared(out / "ground-rild.txt", f"{Path(record).stem} x {scale}, step means", dt, means)


def drifts_summary(displacements):
    """Peak and residual (last sample) story drifts, base up, from per-step floor displacements."""
    stories = len(displacements[0])
    drift = [[row[i] - (row[i - 1] if i else 0.0) for i in range(stories)] for row in displacements]
    return {
        "peak_story_drift_m": [max(abs(d[i]) for d in drift) for i in range(stories)],
        "residual_story_drift_m": list(drift[-1]),
        "steps": len(displacements),
    }


def add_stories(ops, mass, stiffness, damping, laws):
    """Nodes 0 (the ground, fixed) to n and one zeroLength element per story, tags 1..n, with the
    materials of the module docs; returns whether any story is nonlinear."""
    ops.node(0, 0.0)
    ops.fix(0, 1)
    for i, m in enumerate(mass, start=1):
        ops.node(i, 0.0)
        ops.mass(i, m)
    for i, (k, c, (kind, f)) in enumerate(zip(stiffness, damping, laws), start=1):
        carried = sum(mass[i - 1:]) * G0
        column = 0.0 if kind == "Bilinear" else k
        ops.uniaxialMaterial("Elastic", 10 * i, column, c)
        mats = [10 * i]
        if kind == "Bilinear":
            ops.uniaxialMaterial("Steel01", 10 * i + 1, f["yield_force_n"], k, f["post_yield_ratio"])
        elif kind == "LeadRubber":
            q, u = f["characteristic_strength_n"], f["yield_displacement_m"]
            ops.uniaxialMaterial("Steel01", 10 * i + 1, q, q / u, 0.0)
        elif kind == "FrictionPendulum":
            q, u = f["friction_coefficient"] * carried, f["yield_displacement_m"]
            ops.uniaxialMaterial("Steel01", 10 * i + 1, q, q / u, 0.0)
        if kind != "Linear":
            mats.append(10 * i + 1)
        ops.element("zeroLength", i, i - 1, i, "-mat", *mats, "-dir", *([1] * len(mats)))
    return any(kind != "Linear" for kind, _ in laws)


def run_opensees(fixture, ground, dt, viscous, out_json):
    import openseespy.opensees as ops

    mass, stiffness, damping, laws = read_fixture(fixture)
    _, values = read_record(ground)
    ops.wipe()
    ops.model("basic", "-ndm", 1, "-ndf", 1)
    add_stories(ops, mass, stiffness, damping, laws)
    ops.uniaxialMaterial("Elastic", 1000, 0.0, viscous)
    ops.element("zeroLength", 1000, 0, 1, "-mat", 1000, "-dir", 1)
    ops.timeSeries("Path", 1, "-dt", dt, "-values", *values)
    ops.pattern("UniformExcitation", 1, 1, "-accel", 1)
    ops.constraints("Plain")
    ops.numberer("Plain")
    ops.system("FullGeneral")
    ops.test("NormDispIncr", 1.0e-12, 50)
    ops.algorithm("Newton")
    ops.integrator("Newmark", 0.5, 0.25)
    ops.analysis("Transient")
    rows = [[0.0] * len(mass)]
    for k in range(len(values) - 1):
        if ops.analyze(1, dt) != 0:
            sys.exit(f"OpenSees analysis failed at step {k + 1}")
        rows.append([ops.nodeDisp(i, 1) for i in range(1, len(mass) + 1)])
    ops.wipe()
    summary = drifts_summary(rows)
    Path(out_json).parent.mkdir(parents=True, exist_ok=True)
    Path(out_json).write_text(json.dumps(summary, indent=2) + "\n")
    print(json.dumps(summary))


def summarise_rild(timeseries, stories, out_json):
    with open(timeseries) as f:
        header = f.readline().strip().split(",")
        # Floors in DOF order, named by their labels (`x_0_m` for a base mat, `x_1_m`, …).
        cols = [i for i, h in enumerate(header) if re.fullmatch(r"x_.+_m", h)]
        if len(cols) != stories:
            sys.exit(f"{timeseries}: {len(cols)} displacement columns for {stories} stories")
        rows = [[float(v) for v in line.split(",")] for line in f if line.strip()]
    summary = drifts_summary([[r[c] for c in cols] for r in rows])
    Path(out_json).write_text(json.dumps(summary, indent=2) + "\n")
    print(json.dumps(summary))


if __name__ == "__main__":
    cmd, args = sys.argv[1], sys.argv[2:]
    if cmd == "write-grounds":
        write_grounds(args[0], float(args[1]), float(args[2]), args[3], float(args[4]) if len(args) > 4 else None)
    elif cmd == "opensees":
        run_opensees(args[0], args[1], float(args[2]), float(args[3]), args[4])
    elif cmd == "summarise":
        summarise_rild(args[0], int(args[1]), args[2])
    else:
        sys.exit(__doc__)
