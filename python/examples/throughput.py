"""Per-run time of `rild.run` and sweep throughput on Dask LocalClusters of 1 and 2 worker
processes, the numbers docs/python.md quotes.

    python python/examples/throughput.py                    # the defaults below
    python python/examples/throughput.py --repeats 5 --runs 8 --workers 1 2

The per-run time is `rild.run("base-isolated", records=[("kobe-jma-ns", 0.3)],
controllers=["cfb"], timeseries=False)` (the noncausal reference and one controller: what a
sweep row costs), the median of --repeats after one warm-up. The sweep is the first --runs
runs of fixtures/sweeps/ida-base-isolated.ron, into a fresh folder each time (nothing
resumed), timed from submission to the gathered DataFrame.
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time
from pathlib import Path

import rild
import rild.sweep

REPO = Path(__file__).resolve().parents[2]
SPEC = REPO / "fixtures" / "sweeps" / "ida-base-isolated.ron"


def per_run(repeats: int) -> float:
    args = dict(records=[("kobe-jma-ns", 0.3)], controllers=["cfb"], timeseries=False)
    rild.run("base-isolated", **args)
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        rild.run("base-isolated", **args)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def subset(n: int) -> dict:
    runs = [p["run"] for p in rild.sweep.expand(SPEC)[:n]]
    return {"study": "base-isolated", "runs": runs}


def sweep(spec: dict, workers: int) -> tuple[float, float]:
    from dask.distributed import Client, LocalCluster

    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        # Workers import rild once before the clock starts.
        client.run(lambda: __import__("rild"))
        with tempfile.TemporaryDirectory() as out:
            start = time.perf_counter()
            frame = rild.sweep.dask_sweep(spec, client, out)
            wall = time.perf_counter() - start
    return wall, float(frame["seconds"].sum())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--runs", type=int, default=8)
    parser.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    args = parser.parse_args()
    print(f"cores: {os.cpu_count()}, load average at start: {os.getloadavg()[0]:.2f}")
    t = per_run(args.repeats)
    print(f"rild.run base-isolated, kobe-jma-ns × 0.3, cfb: {t:.3f} s per run (median of {args.repeats})")
    spec = subset(args.runs)
    for w in args.workers:
        wall, busy = sweep(spec, w)
        print(f"dask, {w} worker process(es): {args.runs} runs in {wall:.1f} s wall = "
              f"{args.runs / wall * 3600:.0f} runs/h ({busy:.1f} s summed run time)")


if __name__ == "__main__":
    main()
