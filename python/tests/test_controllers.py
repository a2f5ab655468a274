"""Controllers stepping over arrays, against closed forms: CFB is ηk times the all-pass (the
same recursion as scipy's lfilter), V-D on a pure sinusoid returns its frequency, MCFB's
all-pass frequencies are the quarter car's undamped modes (a 2×2 eigenproblem in numpy)."""

import numpy as np
import pytest
from scipy import linalg, signal

import rild

DT = 0.0005
T = np.arange(40000) * DT


def test_cfb_is_eta_k_times_the_allpass():
    x = 0.01 * np.sin(2 * np.pi * 0.3 * T) + 0.002 * np.sin(2 * np.pi * 1.7 * T)
    c = rild.Cfb(DT, loss_factor=0.6, stiffness_n_per_m=1.2e6, frequency_hz=0.25)
    b, a = rild.allpass_coefficients(0.25, DT)
    expected = 0.6 * 1.2e6 * signal.lfilter(b, a, x)
    f = np.concatenate([c.step(x[:777]), c.step(x[777:])])
    assert np.max(np.abs(f - expected)) <= 1e-12 * np.max(np.abs(expected))
    assert c.gain_n_per_m == pytest.approx(0.72e6, rel=1e-15)


def test_cfb_clip_reads_the_velocity_and_keeps_forces_dissipative():
    x = 0.01 * np.sin(2 * np.pi * 0.4 * T)
    v = np.gradient(x, DT)
    c = rild.Cfb(DT, loss_factor=0.6, stiffness_n_per_m=1e6, frequency_hz=0.25, clip_to_dissipative=True)
    with pytest.raises(rild.RildError, match="velocity"):
        c.step(x)
    f = c.step(x, v)
    assert np.all(f * v >= 0.0)
    with pytest.raises(rild.RildError, match="samples"):
        c.step(x, v[:-1])


def test_adaptive_vd_finds_the_frequency_of_a_sinusoid():
    f0 = 0.5
    x = 0.02 * np.sin(2 * np.pi * f0 * T)
    v = 0.02 * 2 * np.pi * f0 * np.cos(2 * np.pi * f0 * T)
    c = rild.AdaptiveCfb(DT, loss_factor=0.6, stiffness_n_per_m=1e6, estimator="vd",
                         nominal_frequency_hz=0.25, sampling_rate_hz=250.0, sampling_range_s=4.0)
    assert (c.window_samples, c.downsample_factor) == (1001, 8)
    force, estimate = c.step(x, velocity=v)
    # The 4 s window holds exactly two periods of 0.5 Hz, where V-D is exact up to the
    # one-sample edge of its 1001-sample window (docs/theory.md §7): well under 0.2 %.
    tail = estimate[T > 10.0]
    assert np.max(np.abs(tail / (2 * np.pi * f0) - 1.0)) < 2e-3
    assert np.all(np.isfinite(force))


def test_adaptive_ad_needs_the_acceleration_and_names_bad_fields():
    x = np.zeros(100)
    c = rild.AdaptiveCfb(DT, loss_factor=0.6, stiffness_n_per_m=1e6, estimator="ad", nominal_frequency_hz=0.25)
    with pytest.raises(rild.RildError, match="acceleration"):
        c.step(x)
    with pytest.raises(rild.RildError, match="sampling_rate_hz"):
        rild.AdaptiveCfb(DT, loss_factor=0.6, stiffness_n_per_m=1e6, nominal_frequency_hz=0.25,
                         sampling_rate_hz=-1.0)
    with pytest.raises(rild.RildError, match="estimator"):
        rild.AdaptiveCfb(DT, loss_factor=0.6, stiffness_n_per_m=1e6, estimator="x", nominal_frequency_hz=0.25)


def test_mcfb_tunes_its_allpasses_to_the_quarter_car_modes():
    q = rild.QUARTER_CAR
    m = np.diag([q["sprung_mass_kg"], q["unsprung_mass_kg"]])
    ks, kt = q["suspension_stiffness_n_per_m"], q["tire_stiffness_n_per_m"]
    k = np.array([[ks, -ks], [-ks, ks + kt]])
    w = np.sqrt(linalg.eigh(k, m, eigvals_only=True))
    c = rild.Mcfb(0.001, loss_factor=0.6)
    assert np.allclose(sorted(c.frequencies_rad_s), w, rtol=1e-12)
    t = np.arange(5000) * 0.001
    zs, zu = 0.02 * np.sin(2 * np.pi * 1.2 * t), 0.003 * np.sin(2 * np.pi * 9.0 * t)
    f = c.step(zs, zu)
    assert f.shape == t.shape and np.all(np.isfinite(f)) and np.max(np.abs(f)) > 0
