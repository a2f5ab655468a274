"""The sweep three ways — `cargo xtask sweep` (rayon), `rild.sweep.run_local` and Dask on a
LocalCluster with two worker processes — give the same rows (every column but the wall time),
and a sweep resumes: only runs without a row are run again."""

import csv
import json
import os
import time
from pathlib import Path

import numpy as np
import pytest

import rild
import rild.sweep
from conftest import REL

SPEC = Path(__file__).resolve().parents[2] / "fixtures" / "sweeps" / "smoke.ron"


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def same_rows(frame, cli_rows):
    assert len(frame) == len(cli_rows)
    for (_, got), want in zip(frame.iterrows(), cli_rows):
        for name, text in want.items():
            if name == "seconds":
                continue
            value = got[name]
            if isinstance(value, str):
                assert value == text, name
            elif text == "":
                assert value is None or np.isnan(value), name
            else:
                assert float(value) == pytest.approx(float(text), rel=REL, abs=0.0), name


def test_a_relative_scenario_is_the_sweep_files_neighbour_not_the_working_directorys(tmp_path):
    scenario = Path(__file__).resolve().parents[2] / "fixtures" / "scenarios" / "base-isolated.ron"
    (tmp_path / "scen.ron").write_text(scenario.read_text())
    (tmp_path / "sweep.ron").write_text(
        '(study: "base-isolated", scenario: "scen.ron", runs: [(record: "hachinohe-ns", scale: 0.1, controller: "cfb")])')
    text = rild.sweep.spec_text(str(tmp_path / "sweep.ron"))
    assert str(tmp_path / "scen.ron") in text
    assert len(rild.sweep.expand(str(tmp_path / "sweep.ron"))) == 1


@pytest.fixture(scope="module")
def cli_sweep(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("cli")
    cli("sweep", str(SPEC), "--out", str(out), "--no-timeseries", "--jobs", "2")
    return out


def test_expansion_matches_the_spec():
    runs = rild.sweep.expand(SPEC)
    assert [(r["run"]["record"], r["run"]["scale"]) for r in runs] == [
        ("northridge-sylmar-ns", 0.1), ("northridge-sylmar-ns", 0.2), ("hachinohe-ns", 0.1), ("hachinohe-ns", 0.2)]
    assert len({r["id"] for r in runs}) == 4
    same = rild.sweep.expand({"study": "base-isolated", "set": ["dt_s=0.001"],
                              "grid": {"records": ["northridge-sylmar-ns", "hachinohe-ns"],
                                       "scales": [0.1, 0.2], "controllers": ["cfb"]}})
    assert [r["id"] for r in same] == [r["id"] for r in runs]
    with pytest.raises(rild.RildError, match="no runs"):
        rild.sweep.expand({"study": "base-isolated", "grid": {"records": [], "scales": [1.0], "controllers": ["cfb"]}})


def test_cli_table_csv_and_npy_agree(cli_sweep):
    rows = read_csv(cli_sweep / "results.csv")
    table = np.load(cli_sweep / "results.npy")
    names = json.loads((cli_sweep / "results.json").read_text())["npy_columns"]
    assert table.shape == (4, len(names)) and len(rows) == 4
    col = {name: table[:, i] for i, name in enumerate(names)}
    assert "record" not in col and "index" in col
    for i, row in enumerate(rows):
        assert row["controller"] == "cfb" and col["index"][i] == int(row["index"])
        assert col["peak_drift_m"][i] == float(row["peak_drift_m"])
        assert col["roof_peak_abs_accel_m_per_s2"][i] == float(row["roof_peak_abs_accel_m_per_s2"])
    # Linear reference: the noncausal peaks scale with the record.
    by = {(r["record"], float(r["scale"])): float(r["ref_peak_drift_m"]) for r in rows}
    for rec in ("northridge-sylmar-ns", "hachinohe-ns"):
        assert by[(rec, 0.2)] == pytest.approx(2 * by[(rec, 0.1)], rel=1e-9)


def test_local_sweep_equals_the_cli_and_resumes(cli_sweep, tmp_path):
    frame = rild.sweep.run_local(SPEC, str(tmp_path))
    same_rows(frame, read_csv(cli_sweep / "results.csv"))
    assert rild.sweep.pending(SPEC, str(tmp_path)) == []
    # A sweep finished by the CLI is complete for Python too: same ids, same row files.
    assert rild.sweep.pending(SPEC, str(cli_sweep)) == []


def test_dask_sweep_on_two_worker_processes_equals_the_cli(cli_sweep, tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        start = time.perf_counter()
        frame = rild.sweep.dask_sweep(SPEC, client, str(tmp_path))
        wall = time.perf_counter() - start
        same_rows(frame, read_csv(cli_sweep / "results.csv"))
        pids = set(client.run(os.getpid).values())
        assert len(pids) == 2 and os.getpid() not in pids
        # Resume: drop one row; only that run goes to the cluster again.
        victim = rild.sweep.expand(SPEC)[2]["id"]
        os.remove(tmp_path / "runs" / victim / "row.json")
        assert [p["id"] for p in rild.sweep.pending(SPEC, str(tmp_path))] == [victim]
        again = rild.sweep.dask_sweep(SPEC, client, str(tmp_path))
        same_rows(again, read_csv(cli_sweep / "results.csv"))
    print(f"dask sweep of 4 runs on 2 workers: {wall:.2f} s wall, {frame['seconds'].sum():.2f} s of runs")


def test_placement_keeps_a_record_on_one_worker_and_every_worker_busy():
    runs = [{"id": f"{r}-{k}", "run": {"record": r}} for r in "abc" for k in range(4)]
    two = rild.sweep.placement(runs, ["w0", "w1"])
    # Three records on two workers: each record's runs on one worker, records dealt in turn.
    for r in "abc":
        assert len({two[f"{r}-{k}"] for k in range(4)}) == 1
    assert [two[f"{r}-0"] for r in "abc"] == ["w0", "w1", "w0"]
    # Three records on five workers: every worker gets runs, a record's runs stay on its own
    # workers (a, with two workers, alternates between them).
    five = rild.sweep.placement(runs, [f"w{i}" for i in range(5)])
    assert set(five.values()) == {f"w{i}" for i in range(5)}
    assert [five[f"a-{k}"] for k in range(4)] == ["w0", "w3", "w0", "w3"]
    assert {five[f"c-{k}"] for k in range(4)} == {"w2"}
    assert rild.sweep.placement(runs, []) == {}


def test_a_failing_run_is_reported_with_its_rust_message(tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    spec = {"study": "base-isolated", "set": ["dt_s=0.001"],
            "runs": [{"record": "no-such-record", "scale": 1.0, "controller": "cfb"}]}
    with distributed.Client(processes=False, n_workers=1, threads_per_worker=1, dashboard_address=None) as client:
        with pytest.raises(rild.RildError, match="no-such-record"):
            rild.sweep.dask_sweep(spec, client, str(tmp_path))


#: A small IDA (two curves of four runs at 1 kHz): hunt, bracket and fill, wave by wave.
IDA = {"study": "base-isolated", "set": ["dt_s=0.001"],
       "ida": {"records": ["northridge-sylmar-ns", "hachinohe-ns"], "controllers": ["cfb"],
               "first_scale": 0.1, "step": 0.2, "max_scale": 1.0, "resolution": 0.05, "runs_per_curve": 4,
               "limit": {"column": "peak_drift_m", "value": 0.06},
               "limit_states": [{"name": "drift 6 cm", "column": "peak_drift_m", "value": 0.06},
                                {"name": "drift 3 cm", "column": "peak_drift_m", "value": 0.03}]}}


def test_an_ida_on_dask_equals_the_cli_wave_by_wave_and_fits_the_same_fragilities(cli, tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    spec_file = tmp_path / "ida-test.ron"
    spec_file.write_text(rild.sweep.to_ron(IDA))
    cli_out = tmp_path / "cli"
    cli("sweep", str(spec_file), "--out", str(cli_out), "--no-timeseries", "--jobs", "2")
    cli_rows = read_csv(cli_out / "results.csv")
    assert rild.sweep.is_ida(IDA) and rild.sweep.expand(IDA) == []
    first = rild.sweep.pending(IDA, str(tmp_path / "dask"))
    assert [p["run"]["scale"] for p in first] == [0.1, 0.1], "one run per curve in a wave"
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        frame = rild.sweep.dask_sweep(IDA, client, str(tmp_path / "dask"))
    same_rows(frame, cli_rows)
    assert len(frame) == 8 and rild.sweep.pending(IDA, str(tmp_path / "dask")) == []
    assert rild.sweep.pending(IDA, str(cli_out)) == []
    table = rild.sweep.fragility(IDA, str(cli_out))
    with open(cli_out / "fragility.csv", newline="") as f:
        want = list(csv.DictReader(f))
    assert len(table) == len(want) == 2
    for (_, got), row in zip(table.iterrows(), want):
        assert (got["limit_state"], got["controller"], int(got["n"])) == (row["limit_state"], row["controller"], int(row["n"]))
        for name in ("median_pga_g", "beta"):
            if row[name] == "":
                assert got[name] is None or np.isnan(got[name]), name
            else:
                assert float(got[name]) == pytest.approx(float(row[name]), rel=REL), name
    assert "PGA" in table.attrs["intensity_measure"]
