"""Compares OpenSees + rild site with rild alone (examples/opensees/run.sh writes the inputs).

The criterion: the coupled run's peak isolation drift and base (floor 0) absolute acceleration
must agree with rild's own run within the difference of the two integrators, measured twice
and added:
  (a) in the loop: rild alone with its Newmark average-acceleration integrator against rild
      alone with the scenario's ZOH, same controller, damper and actuator (how much the
      nonlinear closed loop moves when only rild's integrator changes), as the difference of
      the peaks;
  (b) on the structure alone, with a linear dashpot across the isolation story: OpenSees'
      Newmark against rild's ZOH, as the largest difference at any instant. Two responses that
      differ by at most e at every instant have peaks that differ by at most e, so (b) bounds
      what the two programs' integrators alone can do to a peak; the difference of the two
      peaks can be far smaller by chance (it is here), so it is printed but not used.
Most of (b) is how the two programs hold the ground motion within a step: rild's integrators
hold each sample over its step, OpenSees' Newmark interpolates it linearly, so OpenSees runs
half a step ahead. The script shows it by reading OpenSees' response half a step later.
Exits 1 when a quantity is off by more than (a) + (b); prints the table either way.
"""

import csv
import json
import sys
from pathlib import Path

def rild_run(out, folder):
    records = json.loads((out / f"{folder}.json").read_text())
    runs = [r for r in records[0]["runs"] if r["controller"] == "cfb"]
    if not runs:
        sys.exit(f"{folder}.json: no cfb run")
    return runs[0]


def columns(path, names):
    """The named columns of a CSV, keyed by step index (time / dt, rounded)."""
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        missing = [n for n in names + ["time_s"] if n not in (reader.fieldnames or [])]
        if missing:
            sys.exit(f"{path}: no column {missing}; have {reader.fieldnames}")
        rows = list(reader)
    dt = float(rows[1]["time_s"]) - float(rows[0]["time_s"])
    return {n: {round(float(r["time_s"]) / dt): float(r[n]) for r in rows} for n in names}


def largest_difference(a, b, lag=0.0):
    """max |a(t) − b(t − lag·dt)| over the common steps, with b read between samples for lag = 1/2."""
    worst = 0.0
    for i, x in a.items():
        if i - 1 not in b or i not in b:
            continue
        y = b[i] if lag == 0.0 else (1.0 - lag) * b[i] + lag * b[i - 1]
        worst = max(worst, abs(x - y))
    return worst


def report_site(site, coupled):
    """Prints the coupled run's steps and round trips; returns whether it completed."""
    rep = site["report"]
    rt = rep["round_trip"]
    print()
    print(f"coupled run: {rep['steps_done']}/{rep['steps']} steps, ended: {rep['ended']}")
    print(f"round trip per step (site: trial response sent -> reply read): mean {rep['round_trip_mean_ns'] / 1e3:.1f} µs, "
          f"p50 {rt['p50_ns'] / 1e3:.1f} µs, p99 {rt['p99_ns'] / 1e3:.1f} µs, max {rt['max_ns'] / 1e3:.1f} µs")
    print(f"coupled steps per second: {rep['steps_per_second']:.0f} (site), OpenSees loop {coupled['steps_per_second']:.0f}; "
          f"real time needs {1 / site['dt_s']:.0f}")
    return rep["completed"]


def main(out):
    zoh, newmark = rild_run(out, "rild-zoh"), rild_run(out, "rild-newmark")
    coupled = json.loads((out / "coupled" / "opensees.json").read_text())
    site = json.loads((out / "site" / "summary.json").read_text())
    visc_os = json.loads((out / "viscous-opensees" / "opensees.json").read_text())
    visc_rild = columns(out / "viscous-rild" / "timeseries.csv", ["x_0_m", "a_abs_0_m_per_s2"])
    visc_os_series = columns(out / "viscous-opensees" / "opensees.csv", ["x_0_m", "abs_acc_0_m_per_s2"])

    rows = []
    failed = False
    for name, key_rild, key_os, rild_col, os_col in [
        ("peak isolation drift (m)", "peak_drift_m", "peak_isolation_drift_m", "x_0_m", "x_0_m"),
        ("peak base abs. acceleration (m/s²)", "peak_abs_accel_m_per_s2", "peak_base_acceleration_m_per_s2",
         "a_abs_0_m_per_s2", "abs_acc_0_m_per_s2"),
    ]:
        r = zoh[key_rild]
        in_loop = abs(newmark[key_rild] - r) / r
        pointwise = largest_difference(visc_rild[rild_col], visc_os_series[os_col])
        half_step = largest_difference(visc_rild[rild_col], visc_os_series[os_col], lag=0.5)
        visc_peak = max(abs(v) for v in visc_rild[rild_col].values())
        structure = pointwise / visc_peak
        peaks_only = abs(visc_os[key_os] - visc_peak) / visc_peak
        bound = in_loop + structure
        diff = abs(coupled[key_os] - r) / r
        ok = diff <= bound
        failed |= not ok
        rows.append((name, r, newmark[key_rild], coupled[key_os], diff, in_loop, structure, bound, ok,
                     peaks_only, half_step / visc_peak))

    print("| quantity | rild alone (ZOH) | rild alone (Newmark) | OpenSees + rild site | coupled vs rild | "
          "(a) in-loop integrator | (b) structure-alone integrator | bound (a)+(b) | within |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, r, n, c, d, a, b, bound, ok, _, _ in rows:
        print(f"| {name} | {r:.6f} | {n:.6f} | {c:.6f} | {100 * d:.4f} % | {100 * a:.4f} % | {100 * b:.4f} % | "
              f"{100 * bound:.4f} % | {'yes' if ok else 'NO'} |")
    print()
    print("(b) is the largest difference at any instant, relative to the peak. On the structure alone:")
    for name, *_, peaks_only, half_step in rows:
        print(f"  {name}: peaks alone differ by {100 * peaks_only:.4f} %; with OpenSees read half a step later "
              f"the largest difference is {100 * half_step:.4f} % (the ground-motion hold, not the integrators)")
    if not report_site(site, coupled):
        print("FAILED: the coupled run did not complete")
        sys.exit(1)
    if failed:
        print("FAILED: the coupled run is off by more than the integrators' difference")
        sys.exit(1)
    print("coupled run within the integrators' difference")


if __name__ == "__main__":
    main(Path(sys.argv[1] if len(sys.argv) > 1 else "target/rild/opensees-example"))
