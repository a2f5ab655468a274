"""`rild.run` against `cargo xtask run … --json`: the same runner, so the summaries agree in
every field and text, and in every number to conftest.REL (two builds of the same code)."""

import json

import numpy as np
import pytest

import rild
from conftest import assert_same

ARGS = dict(records=[("northridge-sylmar-ns", 0.2)], controllers=["cfb"], overrides={"dt_s": 0.001})


def strip(summary):
    return json.loads(json.dumps(summary))


def test_run_equals_the_cli_summary(cli_json):
    ref = cli_json("run", "base-isolated", "--record", "northridge-sylmar-ns", "--scale", "0.2",
                   "--controller", "cfb", "--set", "dt_s=0.001", "--json", "--no-figures",
                   "--out", "target/rild/pytest-run")
    (got,) = rild.run("base-isolated", **ARGS)
    assert_same(strip(got.summary), ref[0])
    assert [r["controller"] for r in got.summary["runs"]] == ["noncausal", "cfb"]


def test_run_carries_the_engineering_outputs():
    """Issue 34: the same arrays from Python as in summary.json, one spectrum per floor."""
    (got,) = rild.run("base-isolated", **ARGS, timeseries=False)
    for run in got.summary["runs"]:
        fs = run["floor_spectra"]
        assert len(fs["psa_m_per_s2"]) == len(fs["floors"]) == 6
        assert all(len(p) == len(fs["periods_s"]) >= 65 for p in fs["psa_m_per_s2"])
        assert {0.5, 1.0, 2.0, 4.0, fs["first_mode_period_s"]} <= set(fs["periods_s"])
        e = run["energy"]
        # theory.md §12's held-step factor of the 5-story building at 1 kHz (1.0e-3 at 2 kHz).
        assert abs(e["balance_error"]) < 4e-3 and 0 < sum(e["devices_j"]) < e["input_j"]
        assert (e["coupling_j"] is None) == (run["controller"] == "noncausal")
        assert len(run["envelopes"]["story_drift_ratio"]) == 6 and run["base_shear"]["coefficient"] > 0


def test_timeseries_come_back_as_a_frame_or_arrays(tmp_path):
    (frame,) = rild.run("base-isolated", **ARGS)
    (arrays,) = rild.run("base-isolated", **ARGS, as_frame=False, out_dir=str(tmp_path))
    pd = pytest.importorskip("pandas")
    assert isinstance(frame.timeseries, pd.DataFrame)
    assert isinstance(arrays.timeseries["drift_cfb_m"], np.ndarray)
    assert list(frame.timeseries.columns) == list(arrays.timeseries)
    assert np.array_equal(frame.timeseries["drift_cfb_m"].to_numpy(), arrays.timeseries["drift_cfb_m"])
    # The kept folder holds what the CLI writes; the peak in the summary is the series' peak
    # at the full loop rate, so at least the decimated series' peak.
    assert (tmp_path / "northridge-sylmar-ns-20pct" / "summary.json").exists()
    peak = frame.row("cfb")["peak_drift_m"]
    assert peak >= np.max(np.abs(arrays.timeseries["drift_cfb_m"])) - 1e-15
    assert frame.out_dir is None


def test_overrides_reach_the_scenario_and_bad_ones_are_refused():
    overrides = {"dt_s": 0.002, "loss_factor": 0.4, "passive_on_current_a": 1.1}
    (r,) = rild.run("base-isolated", **{**ARGS, "overrides": overrides}, timeseries=False)
    assert r.timeseries is None
    # Each value reaches the scenario the run used (its settings in summary.json) ...
    settings = r.summary["settings"]
    assert r.summary["dt_s"] == 0.002
    assert (settings["loss_factor"], settings["passive_on_current_a"]) == (0.4, 1.1)
    # ... and acts: the CFB's force is ηk·x̃, so η = 0.4 instead of the scenario's 0.6 lowers
    # the desired force and with it the damper's (not in proportion: the drift grows).
    (base,) = rild.run("base-isolated", **{**ARGS, "overrides": {"dt_s": 0.002}}, timeseries=False)
    assert base.summary["settings"]["loss_factor"] == 0.6
    assert r.row("cfb")["peak_force_n"] < 0.85 * base.row("cfb")["peak_force_n"]
    with pytest.raises(rild.RildError, match="no field `no_such_field`"):
        rild.run("base-isolated", {"no_such_field": 1}, **{k: v for k, v in ARGS.items() if k != "overrides"})
    with pytest.raises(rild.RildError, match="unknown study"):
        rild.run("no-such-study")
    with pytest.raises(rild.RildError, match="unknown controller `nope`"):
        rild.run("base-isolated", controllers=["nope"])
    with pytest.raises(rild.RildError, match="no controller 'x'"):
        r.row("x")


def test_every_study_is_listed_as_on_the_command_line_and_the_template_runs(cli, cli_json):
    # `rild.studies()` and `cargo xtask run --list` read the same registry.
    listed = [line.split()[0] for line in cli("run", "--list").splitlines() if line.strip()]
    assert list(rild.studies()) == listed
    assert {"base-isolated", "suspension", "benchmark", "passive", "cfb-decay"} <= set(listed)
    # The template study through both paths: the same summary, and its decay within 1 % of the
    # closed form it is checked against.
    ref = cli_json("run", "cfb-decay", "--set", "cycles=4", "--json", "--no-figures",
                   "--out", "target/rild/pytest-cfb-decay")
    (got,) = rild.run("cfb-decay", {"cycles": 4})
    assert_same(strip(got.summary), ref)
    assert abs(got.summary["decrement_relative_error"]) < 0.01
    assert list(got.timeseries.keys() if isinstance(got.timeseries, dict) else got.timeseries.columns) == [
        "time_s", "ground_accel_m_per_s2", "drift_m", "cfb_force_n"]
    with pytest.raises(rild.RildError, match="takes no --record"):
        rild.run("cfb-decay", records=[("kobe-jma-ns", 0.3)])
