"""Per-run time of `rild.run` and sweep throughput on Dask LocalClusters of 1 and 2 worker
processes against `cargo xtask sweep` of the same sweep, the numbers docs/python.md quotes.

    python python/examples/throughput.py                    # the defaults below
    python python/examples/throughput.py --repeats 5 --runs 8 --workers 1 2
    python python/examples/throughput.py --xtask target/release/xtask   # also the command line

The per-run time is `rild.run("base-isolated", records=[("kobe-jma-ns", 0.3)],
controllers=["cfb"], timeseries=False)` (the noncausal reference and one controller: what a
sweep row costs), the median of --repeats after one warm-up. The sweep is
fixtures/sweeps/ida-base-isolated.ron (96 runs), or its first --runs runs, into a fresh folder
each time (nothing resumed), timed from submission to the gathered DataFrame. With --xtask (a
release build of the command line), the whole sweep also runs as `xtask sweep <file>
--no-timeseries` and each Dask time is given as a ratio to it (issue 38 asks for Dask on two
workers within 20 % of the command line).
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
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


def subset(n: int | None):
    """The whole sweep file (an IDA, planned wave by wave) or its first `n` runs as a list."""
    if n is None:
        return SPEC
    runs = [p["run"] for p in rild.sweep.expand(SPEC)[:n]]
    return {"study": "base-isolated", "runs": runs}


def command_line(xtask: str) -> float:
    """Wall time (s) of the whole sweep through the command line, into a fresh folder."""
    with tempfile.TemporaryDirectory() as out:
        start = time.perf_counter()
        subprocess.run([xtask, "sweep", str(SPEC), "--no-timeseries", "--out", os.path.join(out, "sweep")],
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=REPO)
        return time.perf_counter() - start


def sweep(spec, workers: int) -> tuple[float, float, int]:
    from dask.distributed import Client, LocalCluster

    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        # Workers import rild once before the clock starts.
        client.run(lambda: __import__("rild"))
        with tempfile.TemporaryDirectory() as out:
            start = time.perf_counter()
            frame = rild.sweep.dask_sweep(spec, client, out)
            wall = time.perf_counter() - start
    return wall, float(frame["seconds"].sum()), len(frame)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--runs", type=int, default=None, help="the first N runs only (default: the whole sweep)")
    parser.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--xtask", help="a release build of the command line, to time the whole sweep with")
    args = parser.parse_args()
    print(f"cores: {os.cpu_count()}, load average at start: {os.getloadavg()[0]:.2f}")
    t = per_run(args.repeats)
    print(f"rild.run base-isolated, kobe-jma-ns × 0.3, cfb: {t:.3f} s per run (median of {args.repeats})")
    reference = None
    if args.xtask:
        reference = command_line(args.xtask)
        print(f"{args.xtask} sweep (the whole file, --no-timeseries): {reference:.1f} s wall")
    spec = subset(args.runs)
    for w in args.workers:
        wall, busy, runs = sweep(spec, w)
        ratio = f", {wall / reference:.2f}× the command line" if reference and args.runs is None else ""
        print(f"dask, {w} worker process(es): {runs} runs in {wall:.1f} s wall = "
              f"{runs / wall * 3600:.0f} runs/h ({busy:.1f} s summed run time){ratio}")
    print(f"load average at the end: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
