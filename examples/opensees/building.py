"""The 5-story base-isolated building of docs/studies.md §1 in OpenSees (openseespy).

A shear building in one dimension: node 0 is the ground (fixed), node 1 the base mat
(floor "0"), nodes 2-6 floors 1-5; each story is a zeroLength element with an Elastic
material carrying the story's stiffness and, as its `eta`, the story's viscous damping, and for
a fixture with yielding stories (--fixture, e.g. base-isolated-5story-nonlinear.ron) the
Steel01 laws of nonlinear.py. The numbers are read from rild's own fixture (default
fixtures/structures/base-isolated-5story.ron) so the two models cannot drift apart. Relative
coordinates under UniformExcitation, Newmark average acceleration, one step per rild loop
step; Newton iterations where a story yields (the adapter element exchanges with rild's site
once per step, when time advances, and is a spring with that step's offset within the
iterations).

Isolation-story device (--device):
  adapter      OpenSees' `adapter` element on the base mat: rild's site (cargo xtask
               opensees-site) supplies the MR damper's force each step (docs/opensees.md);
  viscous:C    a linear dashpot of C N·s/m across the isolation story (integrator check);
  none         the bare structure.

Writes a CSV with one row per step (time, ground acceleration, every floor's displacement
relative to the ground and absolute acceleration, the isolation device's force) and a JSON
with the peaks; prints the JSON.
"""

import argparse
import json
import sys
import time
from pathlib import Path

import openseespy.opensees as ops

from nonlinear import add_stories, drifts_summary, read_fixture

REPO = Path(__file__).resolve().parents[2]
FIXTURE = REPO / "fixtures" / "structures" / "base-isolated-5story.ron"
def build(mass, stiffness, damping, laws, device, adapter_port, adapter_stiffness):
    """The building and its isolation-story device; returns whether any story yields."""
    ops.wipe()
    ops.model("basic", "-ndm", 1, "-ndf", 1)
    nonlinear = add_stories(ops, mass, stiffness, damping, laws)
    if device == "adapter":
        # One node, one DOF: the deformation is the base mat's displacement relative to the
        # ground; -stif must be the site's --adapter-stiffness.
        ops.element("adapter", 100, "-node", 1, "-dof", 1, "-stif", adapter_stiffness, adapter_port)
    elif device.startswith("viscous:"):
        ops.uniaxialMaterial("Elastic", 100, 0.0, float(device.split(":", 1)[1]))
        ops.element("zeroLength", 100, 0, 1, "-mat", 100, "-dir", 1)
    elif device != "none":
        sys.exit(f"--device {device}: choose adapter, viscous:C or none")
    return nonlinear


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--ground", required=True, type=Path, help="ground acceleration, m/s², one sample per step")
    p.add_argument("--dt", type=float, default=0.0005, help="step (s); the loop step of the scenario")
    p.add_argument("--device", default="adapter")
    p.add_argument("--port", type=int, default=8090, help="the adapter element's ipPort")
    p.add_argument("--adapter-stiffness", type=float, default=1000.0, help="the adapter's -stif (N/m)")
    p.add_argument("--out", type=Path, required=True, help="output folder")
    p.add_argument("--fixture", type=Path, default=FIXTURE, help="rild ShearBuilding fixture (RON)")
    a = p.parse_args()

    ground = [float(v) for v in a.ground.read_text().split()]
    mass, stiffness, damping, laws = read_fixture(a.fixture)
    nonlinear = build(mass, stiffness, damping, laws, a.device, a.port, a.adapter_stiffness)
    ops.timeSeries("Path", 1, "-dt", a.dt, "-values", *ground)
    ops.pattern("UniformExcitation", 1, 1, "-accel", 1)
    ops.constraints("Plain")
    ops.numberer("Plain")
    ops.system("FullGeneral")
    ops.test("NormDispIncr", 1.0e-12, 50)
    # Linear stories: every element is linear within a step (the adapter is a spring with a
    # per-step offset), so one solve per step is exact; yielding ones iterate.
    ops.algorithm("Newton" if nonlinear else "Linear")
    ops.integrator("Newmark", 0.5, 0.25)
    ops.analysis("Transient")

    floors = len(mass)
    rows = []
    started = time.perf_counter()
    device_tag = 100 if a.device != "none" else None
    # OpenSees step k+1 ends at t_{k+1} = (k+1)·dt; as many steps as ground samples.
    for k in range(len(ground)):
        if ops.analyze(1, a.dt) != 0:
            sys.exit(f"OpenSees analysis failed at step {k + 1}")
        t = ops.getTime()
        ag = ground[k + 1] if k + 1 < len(ground) else 0.0
        disp = [ops.nodeDisp(i, 1) for i in range(1, floors + 1)]
        acc = [ops.nodeAccel(i, 1) + ag for i in range(1, floors + 1)]
        force = ops.eleForce(device_tag, 2 if a.device != "adapter" else 1) if device_tag else 0.0
        rows.append((t, ag, *disp, *acc, force))
    wall = time.perf_counter() - started

    a.out.mkdir(parents=True, exist_ok=True)
    header = ["time_s", "ground_acceleration_m_per_s2"]
    header += [f"x_{i}_m" for i in range(floors)] + [f"abs_acc_{i}_m_per_s2" for i in range(floors)]
    header += ["device_force_n"]
    with open(a.out / "opensees.csv.partial", "w") as f:
        f.write(",".join(header) + "\n")
        for r in rows:
            f.write(",".join(f"{v:.9e}" for v in r) + "\n")
    Path(a.out / "opensees.csv.partial").replace(a.out / "opensees.csv")

    def peak(col):
        return max(abs(r[col]) for r in rows)

    drifts = [max(abs(r[2 + i] - (r[1 + i] if i > 0 else 0.0)) for r in rows) for i in range(floors)]
    summary = {
        "device": a.device,
        "dt_s": a.dt,
        "steps": len(rows),
        "peak_isolation_drift_m": drifts[0],
        "peak_base_acceleration_m_per_s2": peak(2 + floors),
        "peak_roof_acceleration_m_per_s2": peak(2 + 2 * floors - 1),
        "peak_device_force_n": peak(2 + 2 * floors),
        "fixture": a.fixture.name,
        **drifts_summary([r[2:2 + floors] for r in rows]),
        "wall_s": wall,
        "steps_per_second": len(rows) / wall,
    }
    (a.out / "opensees.json").write_text(json.dumps(summary, indent=2) + "\n")
    print(json.dumps(summary, indent=2))
    ops.wipe()


if __name__ == "__main__":
    main()
