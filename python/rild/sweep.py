"""Parameter sweeps from Python, on one machine or a Dask cluster.

A sweep is the same RON file ``cargo xtask sweep`` reads (or a dict of the same fields):
a study, overrides shared by every run, and the runs as a grid and/or a list. Each run is one
record at one scale under one controller; its row (parameters, wall time, the controller's
``summary.json`` metrics, the roof's peak acceleration, the reference's peaks) is the row
``cargo xtask sweep`` writes, and lands in ``<out_dir>/runs/<id>/row.json`` in the same
format, so a sweep started on the command line can be finished on Dask and the other way
round: a run whose ``row.json`` exists is skipped.

On a cluster::

    from dask.distributed import Client
    from dask_jobqueue import SLURMCluster
    cluster = SLURMCluster(cores=1, processes=1, memory="2GB", walltime="02:00:00")
    cluster.scale(jobs=50)
    frame = rild.sweep.dask_sweep(spec, Client(cluster), out_dir="/shared/scratch/ida")

``out_dir`` must be a folder every worker can write (a shared file system).

An IDA sweep (an ``ida`` block: hunt and fill per record × controller curve, docs/studies.md)
has no fixed list of runs: it runs wave by wave, each wave the next run of every unfinished
curve, planned by Rust from the rows on disk (``_rild.sweep_next``), so ``dask_sweep``,
``run_local``, ``pending`` and ``rows`` work for it too, and ``fragility`` fits its lognormal
fragilities from the rows with the same Rust code ``cargo xtask sweep`` uses.
"""

from __future__ import annotations

import json
import os
import tempfile
from typing import Any, Mapping

from . import _rild

__all__ = ["to_ron", "spec_text", "expand", "is_ida", "next_wave", "run_task", "pending", "rows", "frame",
           "run_local", "placement", "dask_sweep", "fragility"]


def to_ron(value: Any) -> str:
    """A Python value as RON: dicts as structs, lists as sequences, ``None`` as ``None``."""
    if isinstance(value, Mapping):
        return "(" + ", ".join(f"{k}: {to_ron(v)}" for k, v in value.items()) + ")"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(to_ron(v) for v in value) + "]"
    if value is None:
        return "None"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(float(value)) if isinstance(value, float) else str(value)
    return json.dumps(str(value))


def spec_text(spec: str | os.PathLike | Mapping[str, Any]) -> str:
    """The sweep as RON text, from a dict, a path to a ``.ron`` file or RON text itself."""
    if isinstance(spec, Mapping):
        return to_ron(spec)
    text = os.fspath(spec)
    if "\n" not in text and text.strip().endswith(".ron") and os.path.exists(text):
        # Read by rild, as `cargo xtask sweep` reads it: a relative `scenario` is resolved
        # against the file's folder (not the working directory), so the run ids agree too.
        return _rild.sweep_read(text)
    return text


def expand(spec: str | os.PathLike | Mapping[str, Any]) -> list[dict[str, Any]]:
    """Every run: ``{"index", "id", "run"}`` with ``run`` the run's fields, in sweep order. An
    IDA has none here (its runs are planned wave by wave: ``next_wave``)."""
    return [{"index": i, "id": rid, "run": json.loads(run)} for i, rid, run in _rild.sweep_expand(spec_text(spec))]


def is_ida(spec: str | os.PathLike | Mapping[str, Any]) -> bool:
    """Whether the sweep is an IDA (an ``ida`` block)."""
    return _rild.sweep_kind(spec_text(spec)) == "ida"


def _disk_rows(out_dir: str) -> list[dict[str, Any]]:
    """Every ``runs/<id>/row.json`` in ``out_dir`` (the planner keeps those of its own runs)."""
    runs = os.path.join(out_dir, "runs")
    names = sorted(os.listdir(runs)) if os.path.isdir(runs) else []
    return [row for row in (_read_row(_row_path(out_dir, n)) for n in names) if row is not None]


def next_wave(spec: str | os.PathLike | Mapping[str, Any], out_dir: str) -> list[dict[str, Any]]:
    """An IDA's next wave given the rows in ``out_dir``: ``{"index", "id", "run"}`` for the next
    run of every unfinished curve; empty when every curve is done."""
    planned = _rild.sweep_next(spec_text(spec), json.dumps(_disk_rows(out_dir)))
    return [{"index": i, "id": rid, "run": json.loads(run)} for i, rid, run in planned]


def _row_path(out_dir: str, run_id: str) -> str:
    return os.path.join(out_dir, "runs", run_id, "row.json")


def _read_row(path: str) -> dict[str, Any] | None:
    try:
        with open(path, encoding="utf-8") as f:
            return {name: value for name, value in json.load(f)}
    except (OSError, ValueError):
        return None


def run_task(text: str, planned: dict[str, Any], out_dir: str) -> dict[str, Any]:
    """One run (the unit of work of a Dask task): runs it through the study runner into
    ``out_dir/runs/<id>/``, writes its ``row.json`` atomically and returns the row. Rust
    releases the GIL while it runs."""
    run_dir = os.path.join(out_dir, "runs", planned["id"])
    os.makedirs(run_dir, exist_ok=True)
    cells = json.loads(_rild.sweep_run(text, json.dumps(planned["run"]), run_dir))
    fd, partial = tempfile.mkstemp(dir=run_dir, prefix=".row.", suffix=".partial")
    with os.fdopen(fd, "w", encoding="utf-8") as f:
        json.dump(cells, f, indent=2)
    os.replace(partial, os.path.join(run_dir, "row.json"))
    return {"index": planned["index"], **{name: value for name, value in cells}}


def pending(spec: str | os.PathLike | Mapping[str, Any], out_dir: str) -> list[dict[str, Any]]:
    """The runs of ``spec`` without a row in ``out_dir`` yet (an IDA: its next wave)."""
    if is_ida(spec):
        return next_wave(spec, out_dir)
    return [p for p in expand(spec) if _read_row(_row_path(out_dir, p["id"])) is None]


def rows(spec: str | os.PathLike | Mapping[str, Any], out_dir: str) -> list[dict[str, Any]]:
    """The rows ``out_dir`` holds for ``spec``, in sweep order (an IDA: its curves' runs)."""
    out = []
    text = spec_text(spec)
    if is_ida(text):
        for index, rid in _rild.sweep_ida_runs(text, json.dumps(_disk_rows(out_dir))):
            row = _read_row(_row_path(out_dir, rid))
            if row is not None:
                out.append({"index": index, **row})
        return out
    for p in expand(text):
        row = _read_row(_row_path(out_dir, p["id"]))
        if row is not None:
            out.append({"index": p["index"], **row})
    return out


def frame(rows_: list[dict[str, Any]]) -> Any:
    """Rows as a pandas DataFrame sorted by sweep index."""
    import pandas as pd

    return pd.DataFrame(rows_).sort_values("index").reset_index(drop=True)


def run_local(spec: str | os.PathLike | Mapping[str, Any], out_dir: str) -> Any:
    """The sweep in this process, one run after another (resuming; an IDA wave by wave); a
    DataFrame."""
    text = spec_text(spec)
    while True:
        todo = pending(text, out_dir)
        for p in todo:
            run_task(text, p, out_dir)
        if not todo or not is_ida(text):
            return frame(rows(text, out_dir))


def placement(todo: list[dict[str, Any]], workers: list[str]) -> dict[str, str]:
    """A preferred worker per run id, so that the runs of one record share a worker: a process
    solves a record's noncausal reference once and reuses it for every scale and controller
    (issue 38 measured the 96-run IDA on two workers at 12.5–13.3 s with this against
    14.8–15.0 s without, when both workers solved every record). With at least as many records
    as workers, records are dealt to workers in turn; with fewer, workers are dealt to records
    and a record's runs to its workers in turn, so every worker has runs. Empty without
    workers (a cluster still starting): the scheduler places the runs."""
    if not workers:
        return {}
    records = list(dict.fromkeys(p["run"]["record"] for p in todo))
    owners = {r: [] for r in records}
    if len(records) >= len(workers):
        for i, r in enumerate(records):
            owners[r].append(workers[i % len(workers)])
    else:
        for i, w in enumerate(workers):
            owners[records[i % len(records)]].append(w)
    dealt = {r: 0 for r in records}
    out = {}
    for p in todo:
        r = p["run"]["record"]
        out[p["id"]] = owners[r][dealt[r] % len(owners[r])]
        dealt[r] += 1
    return out


def _prefer(worker: str | None) -> dict[str, Any]:
    # A preference, not a restriction: a run goes elsewhere when its worker is gone or busy
    # while others idle (work stealing), so a dying worker or a slow record stalls nothing.
    return {} if worker is None else {"workers": [worker], "allow_other_workers": True}


def dask_sweep(spec: str | os.PathLike | Mapping[str, Any], client: Any, out_dir: str, *,
               retries: int = 1) -> Any:
    """The sweep on a Dask cluster: one task per run still without a row (each preferring the
    worker ``placement`` gives it), gathered into one DataFrame with the rows already there. A failed run raises after the others finish (its
    error is the Rust message); ``retries`` re-runs a task whose worker died. An IDA runs wave
    by wave: each wave's tasks in parallel, the next wave planned from the rows they wrote; a
    failed run raises after its wave."""
    from dask.distributed import wait

    text = spec_text(spec)
    os.makedirs(out_dir, exist_ok=True)
    ida = is_ida(text)
    while True:
        todo = pending(text, out_dir)
        if not todo:
            break
        preferred = placement(todo, list(client.scheduler_info().get("workers", {})))
        futures = [client.submit(run_task, text, p, out_dir, key=f"rild-run-{p['id']}", retries=retries,
                                 pure=False, **_prefer(preferred.get(p["id"]))) for p in todo]
        wait(futures)
        errors = [(p, f.exception()) for p, f in zip(todo, futures) if f.status == "error"]
        if errors:
            p, e = errors[0]
            raise _rild.RildError(f"{len(errors)} of {len(todo)} runs failed; first, run {p['index']} "
                                  f"({p['run']['record']} × {p['run']['scale']} · {p['run']['controller']}): {e}")
        if not ida:
            break
    return frame(rows(text, out_dir))


def fragility(spec: str | os.PathLike | Mapping[str, Any], out_dir: str) -> Any:
    """An IDA's lognormal fragilities from the rows in ``out_dir``, fitted by the same Rust code as
    ``cargo xtask sweep``'s ``fragility.csv``: a DataFrame, one row per limit state × controller
    (``median_pga_g``, ``beta``, ``n``, ``n_censored``; ``note`` says why a fit is missing). Its
    ``attrs`` hold ``intensity_measure`` and ``capacities`` (per limit state, controller and record)."""
    import pandas as pd

    result = json.loads(_rild.sweep_fragility(spec_text(spec), json.dumps(_disk_rows(out_dir))))
    table = pd.DataFrame(result["fits"])
    table.attrs["intensity_measure"] = result["intensity_measure"]
    table.attrs["capacities"] = result["capacities"]
    return table
