"""The laboratory's incremental dynamic analysis of the 5-story base-isolated building on Dask.

The actuator RTHS, not the building alone: the actuator's interlocks stop runs at the larger
scales, and the curves past a stop show the laboratory. The building's own IDA (yielding
stories, no laboratory, fragilities) is python/examples/ida_nonlinear.py.

Runs fixtures/sweeps/ida-base-isolated.ron (the six shipped records × eight scales × fixed
CFB and passive-on, the base-isolated scenario's 200 kN MR damper on its actuator) as one
Dask task per run, gathers the rows into a DataFrame, and draws peak isolation drift and
peak roof acceleration against record scale.

    python python/examples/ida.py --workers 2                  # LocalCluster, 2 processes
    python python/examples/ida.py --scheduler tcp://host:8786  # an existing cluster

Resumable: rows already in --out are kept. Needs matplotlib for the figure.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import rild
import rild.sweep

REPO = Path(__file__).resolve().parents[2]
SPEC = REPO / "fixtures" / "sweeps" / "ida-base-isolated.ron"


def sweep(args) -> "pandas.DataFrame":  # noqa: F821
    from dask.distributed import Client, LocalCluster

    if args.scheduler:
        client = Client(args.scheduler)
    else:
        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True, dashboard_address=None)
        client = Client(cluster)
    with client:
        todo = len(rild.sweep.pending(SPEC, args.out))
        start = time.perf_counter()
        frame = rild.sweep.dask_sweep(SPEC, client, args.out)
        wall = time.perf_counter() - start
    if todo:
        print(f"{todo} runs on {args.workers if not args.scheduler else 'the cluster'} workers: {wall:.1f} s wall, "
              f"{todo / wall * 3600:.0f} runs/h; mean run {frame['seconds'].mean():.2f} s, "
              f"max {frame['seconds'].max():.2f} s (each row's own timer)")
    return frame


def label_of(record: str) -> str:
    """`SUBSTITUTE-for-sakishima-chichi-chy101-n` → `substitute (chy101-n)`."""
    if record.startswith("SUBSTITUTE-for-"):
        return "substitute (" + "-".join(record.split("-")[-2:]) + ")"
    return record


def figure(frame, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    records = list(dict.fromkeys(frame["record"]))
    colours = plt.cm.tab10.colors
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.6), constrained_layout=True)
    panels = [("peak_drift_m", 100.0, "peak isolation drift (cm)"),
              ("roof_peak_abs_accel_m_per_s2", 1.0, "peak roof absolute acceleration (m/s²)")]
    for ax, (column, factor, label) in zip(axes, panels):
        for i, record in enumerate(records):
            for controller, style in (("cfb", "-o"), ("passive-on", "--s")):
                rows = frame[(frame["record"] == record) & (frame["controller"] == controller)].sort_values("scale")
                ax.plot(rows["scale"], rows[column] * factor, style, color=colours[i % 10], ms=3.5, lw=1.3,
                        label=f"{label_of(record)} · {controller}")
        ax.set_xlabel("record scale")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    stopped = frame[frame["stopped"].notna() & (frame["stopped"] != "")]
    for ax, (column, factor, _) in zip(axes, panels):
        ax.plot(stopped["scale"], stopped[column] * factor, "x", color="k", ms=7, zorder=5)
    handles, labels = axes[1].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside right center", fontsize=7.5, frameon=False)
    fig.suptitle("Laboratory IDA (actuator RTHS), 5-story base-isolated building: fixed CFB (solid) against passive-on (dashed)"
                 + (f"; × the actuator's interlock stopped the run ({len(stopped)} of {len(frame)}): peaks up to the stop"
                    if len(stopped) else ""), fontsize=9)
    fig.savefig(path)
    fig.savefig(path.with_suffix(".png"), dpi=110)
    print(f"wrote {path} and {path.with_suffix('.png')}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(REPO / "target" / "rild" / "ida"))
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--scheduler", default=None)
    parser.add_argument("--figure", default=str(REPO / "docs" / "figures" / "ida-base-isolated.svg"))
    args = parser.parse_args()
    frame = sweep(args)
    frame.to_csv(Path(args.out) / "ida.csv", index=False)
    figure(frame, Path(args.figure))


if __name__ == "__main__":
    main()
