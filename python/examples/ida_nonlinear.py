"""The building's own incremental dynamic analysis on Dask: yielding stories, no laboratory.

Runs fixtures/sweeps/ida-base-isolated-nonlinear.ron (the 5-story base-isolated building with a
lead-rubber isolation story and bilinear stories, the dampers across the isolation story of the
numerical model itself: no actuator, no interlock of the laboratory) by hunt-and-fill, wave by
wave, one Dask task per run, then prints the lognormal fragilities (median PGA and dispersion per
controller and limit state) that rild fits from the rows. `cargo xtask sweep` runs the same file
in one process and also draws ida-curves.svg and fragility.svg.

    python python/examples/ida_nonlinear.py --workers 2                  # LocalCluster
    python python/examples/ida_nonlinear.py --scheduler tcp://host:8786  # an existing cluster

Resumable: rows already in --out are kept, and the hunt plans the same runs again.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import rild
import rild.sweep

REPO = Path(__file__).resolve().parents[2]
SPEC = REPO / "fixtures" / "sweeps" / "ida-base-isolated-nonlinear.ron"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(REPO / "target" / "rild" / "ida-nonlinear"))
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--scheduler", default=None)
    args = parser.parse_args()
    from dask.distributed import Client, LocalCluster

    if args.scheduler:
        client = Client(args.scheduler)
    else:
        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True, dashboard_address=None)
        client = Client(cluster)
    with client:
        start = time.perf_counter()
        frame = rild.sweep.dask_sweep(SPEC, client, args.out)
        wall = time.perf_counter() - start
    print(f"{len(frame)} runs in the output, {wall:.1f} s wall this time")
    frame.to_csv(Path(args.out) / "ida-rows.csv", index=False)
    table = rild.sweep.fragility(SPEC, args.out)
    print(table)


if __name__ == "__main__":
    main()
