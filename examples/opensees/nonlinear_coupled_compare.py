"""Compares the coupled nonlinear building (OpenSees with Steel01 stories + rild's site) with
rild's own RTHS of the same building (examples/opensees/run-nonlinear.sh writes the inputs).

The criterion is compare.py's, with rild's Newmark–Newton step in place of its ZOH (the only
scheme that steps yielding stories): the coupled run's peak isolation drift and base absolute
acceleration must agree with rild's own run within two measured differences, added:
  (a) in the loop: rild alone on the served ground against rild alone on its step means, the
      load OpenSees' average-acceleration step sees when it interpolates the ground linearly
      (nonlinear.py says why): how much the yielding closed loop moves under exactly the input
      difference of the two programs, as the difference of the peaks;
  (b) on the structure alone, with a linear dashpot across the isolation story: OpenSees against
      rild on the served ground, the largest difference at any instant over the peak.
Also printed: the coupled run against rild on the step means (the two programs' steps then see
the same load; what remains is the exchange and the Newton tolerances), and every story's peak
and residual drift. Exits 1 when a quantity is off by more than (a) + (b).
"""

import json
import sys
from pathlib import Path

from compare import columns, largest_difference, report_site, rild_run


def main(out):
    alone, means = rild_run(out, "rild"), rild_run(out, "rild-step-means")
    coupled = json.loads((out / "coupled" / "opensees.json").read_text())
    site = json.loads((out / "site" / "summary.json").read_text())
    visc_rild = columns(out / "viscous-rild" / "timeseries.csv", ["x_0_m", "a_abs_0_m_per_s2"])
    visc_os = columns(out / "viscous-opensees" / "opensees.csv", ["x_0_m", "abs_acc_0_m_per_s2"])
    failed = False
    print("| quantity | rild alone | rild alone, step means | OpenSees + rild site | coupled vs rild | "
          "coupled vs step means | (a) in-loop ground hold | (b) structure alone | bound (a)+(b) | within |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for name, key_rild, key_os, rild_col, os_col in [
        ("peak isolation drift (m)", "peak_drift_m", "peak_isolation_drift_m", "x_0_m", "x_0_m"),
        ("peak base abs. acceleration (m/s²)", "peak_abs_accel_m_per_s2", "peak_base_acceleration_m_per_s2",
         "a_abs_0_m_per_s2", "abs_acc_0_m_per_s2"),
    ]:
        r, m, c = alone[key_rild], means[key_rild], coupled[key_os]
        in_loop = abs(m - r) / r
        peak = max(abs(v) for v in visc_rild[rild_col].values())
        structure = largest_difference(visc_rild[rild_col], visc_os[os_col]) / peak
        bound = in_loop + structure
        diff = abs(c - r) / r
        ok = diff <= bound
        failed |= not ok
        print(f"| {name} | {r:.6f} | {m:.6f} | {c:.6f} | {100 * diff:.4f} % | {100 * abs(c - m) / m:.4f} % | "
              f"{100 * in_loop:.4f} % | {100 * structure:.4f} % | {100 * bound:.4f} % | {'yes' if ok else 'NO'} |")
    print()
    print("story drifts, base up (mm): peak rild / coupled, residual rild / coupled")
    for i, (pr, pc, rc) in enumerate(zip(alone["envelopes"]["story_drift_m"], coupled["peak_story_drift_m"],
                                         coupled["residual_story_drift_m"])):
        rr = (alone["envelopes"].get("residual_story_drift_m") or [float("nan")] * 6)[i]
        print(f"  story {i}: {1e3 * pr:8.3f} / {1e3 * pc:8.3f}   {1e3 * rr:8.3f} / {1e3 * rc:8.3f}")
    if not report_site(site, coupled):
        print("FAILED: the coupled run did not complete")
        sys.exit(1)
    if alone.get("stopped") or means.get("stopped"):
        print(f"FAILED: rild's own run stopped: {alone.get('stopped') or means.get('stopped')}")
        sys.exit(1)
    if failed:
        print("FAILED: the coupled run is off by more than (a) + (b)")
        sys.exit(1)
    print("coupled nonlinear run within (a) + (b)")


if __name__ == "__main__":
    main(Path(sys.argv[1] if len(sys.argv) > 1 else "target/rild/opensees-nonlinear/coupled"))
