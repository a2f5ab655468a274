"""Modal analysis, the noncausal solver and the record readers against the Rust command line
(`cargo xtask modal --json`, `cargo xtask response`), which runs the same crates: agreement
to the CLI's printed precision (10 significant digits in its CSV, full precision in JSON)."""

import csv
from pathlib import Path

import numpy as np
import pytest

import rild


def test_modal_equals_the_cli(cli_json):
    ref = cli_json("modal", "base-isolated-5story", "--json")
    got = rild.modal("base-isolated-5story")
    assert np.array_equal(got["frequencies_hz"], ref["frequencies_hz"])
    assert np.array_equal(got["damping_ratios"], ref["damping_ratios"])
    assert np.array_equal(got["mode_shapes"], np.array(ref["mode_shapes"]))
    assert got["dof_labels"] == ["0", "1", "2", "3", "4", "5"]
    assert np.all(np.diff(got["frequencies_hz"]) > 0) and got["frequencies_hz"][0] > 0


def read_csv(path: Path) -> dict[str, np.ndarray]:
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return {name: np.array([float(r[i]) for r in rows[1:]]) for i, name in enumerate(rows[0])}


def test_noncausal_equals_the_cli_response(cli, tmp_path):
    cli("response", "base-isolated-5story", "--record", "kobe-jma-ns", "--scale", "0.3",
        "--device", "rild:story=0:eta=0.6", "--out", str(tmp_path))
    ref = read_csv(tmp_path / "timeseries.csv")
    rec = rild.load_record("kobe-jma-ns", scale=0.3)
    out = rild.noncausal("base-isolated-5story", rec["acceleration"], rec["dt"], ["rild:story=0:eta=0.6"])
    labels = out["dof_labels"]
    for i, label in enumerate(labels):
        for key, col in (("displacement", f"x_{label}_m"), ("absolute_acceleration", f"a_abs_{label}_m_per_s2")):
            r = ref[col]
            assert np.max(np.abs(out[key][i] - r)) <= 1e-9 * np.max(np.abs(r)), col
    force = ref["f_rild_story0_n"]
    assert np.max(np.abs(out["device_force"][0] - force)) <= 1e-9 * np.max(np.abs(force))
    assert out["drift"].shape == (6, len(rec["acceleration"]))
    assert np.max(np.abs(out["drift"][0] - out["displacement"][0])) <= 1e-12 * np.max(np.abs(out["drift"][0]))


def test_noncausal_rild_is_a_quarter_turn_ahead_of_the_drift():
    # Ideal RILD: F = ηk·(−H{x}); its loop with the drift has no in-phase part, so the
    # least-squares slope of F against x is ~0 (docs/theory.md §1), while a viscous force
    # is also in quadrature: both slopes well under 1 % of ηk.
    info = rild.structure_info("base-isolated-5story")
    k0 = info["links"][0][1]
    rec = rild.load_record("hachinohe-ns", 0.5)
    out = rild.noncausal("base-isolated-5story", rec["acceleration"], rec["dt"], ["rild:story=0:eta=0.6"])
    x, f = out["drift"][0], out["device_force"][0]
    slope = np.dot(x - x.mean(), f - f.mean()) / np.dot(x - x.mean(), x - x.mean())
    assert abs(slope) < 0.01 * 0.6 * k0
    # A zero slope alone is met by no force at all: the force must also be ηk·x̃ with
    # x̃ = −H{x} (docs/theory.md §1), H the imaginary part of scipy's analytic signal, here
    # formed independently of rild. Zero-padding differs, so the two agree to a few per cent
    # near the ends only; over the record, correlation ≥ 0.99 and equal RMS to 2 %.
    signal = pytest.importorskip("scipy.signal")
    expected = -0.6 * k0 * np.imag(signal.hilbert(x, N=4 * len(x)))[: len(x)]
    assert np.corrcoef(f, expected)[0, 1] > 0.99
    assert abs(np.std(f) / np.std(expected) - 1.0) < 0.02


def test_records_load_parse_and_resample():
    names = rild.record_names()
    assert {"kobe-jma-ns", "hachinohe-ns", "tohoku-myg004-ns"} <= set(names)
    rec = rild.load_record("kobe-jma-ns")
    assert rec["pga"] == pytest.approx(np.max(np.abs(rec["acceleration"])), rel=1e-15)
    half = rild.load_record("kobe-jma-ns", scale=0.5, dt=rec["dt"] / 2)
    assert half["dt"] == rec["dt"] / 2
    assert np.allclose(half["acceleration"][::2][: len(rec["acceleration"])], 0.5 * rec["acceleration"], atol=1e-12)
    text = (Path(rild.fixtures_dir()) / "ground-motions" / "kobe-jma-ns.txt").read_text()
    parsed = rild.parse_record(text, "shared", "kobe.txt")
    assert np.array_equal(parsed["acceleration"], rec["acceleration"])


def test_bad_inputs_name_what_is_wrong():
    with pytest.raises(rild.RildError, match="no-such-structure"):
        rild.modal("no-such-structure")
    with pytest.raises(rild.RildError, match="no story `9`"):
        rild.noncausal("base-isolated-5story", np.zeros(10), 0.01, ["rild:story=9:eta=0.6"])
    with pytest.raises(rild.RildError, match="nope"):
        rild.load_record("nope")
    with pytest.raises(rild.RildError, match="bad.txt"):
        rild.parse_record("not a record\n", "shared", "bad.txt")
    with pytest.raises(rild.RildError, match="format"):
        rild.parse_record("", "xml")


def test_records_past_100_g_are_refused_with_file_and_line(tmp_path):
    # Issue 33: a record of 1e300 samples, or a scale carrying one past 100 g, gave a
    # "complete" run with null statistics; refused where read (file:line) or scaled (the field).
    huge = tmp_path / "huge.txt"
    huge.write_text("# dt_s: 0.01\n# npts: 3\n0.00 0.0\n0.01 1e300\n0.02 0.0\n")
    with pytest.raises(rild.RildError, match=r"huge\.txt:4: acceleration: `1e300`.*100 g"):
        rild.load_record(str(huge))
    with pytest.raises(rild.RildError, match=r"huge\.txt:4: acceleration: `1e300`"):
        rild.run("base-isolated", records=[(str(huge), 1.0)], controllers=["passive-on"])
    with pytest.raises(rild.RildError, match=r"scale = 1e300: record `kobe-jma-ns` scaled has sample \d+"):
        rild.load_record("kobe-jma-ns", scale=1e300)
    with pytest.raises(rild.RildError, match=r"scale = 1e300: record kobe-jma-ns: sample \d+ scaled"):
        rild.run("base-isolated", records=[("kobe-jma-ns", 1e300)], controllers=["passive-on"])


def test_records_read_alike_with_lf_crlf_or_cr_line_endings(tmp_path):
    text = (Path(rild.fixtures_dir()) / "ground-motions" / "kobe-jma-ns.txt").read_text()
    lf = rild.parse_record(text, "shared", "kobe.txt")
    for ending in ["\r\n", "\r"]:
        path = tmp_path / "kobe.txt"
        path.write_bytes(text.replace("\n", ending).encode())
        assert np.array_equal(rild.load_record(str(path))["acceleration"], lf["acceleration"]), repr(ending)
