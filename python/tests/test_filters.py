"""The all-pass and biquads against scipy.signal, which implements the same difference
equations: agreement to 1e-12 relative to the signal's peak (a few ulps of rounding per
sample over a few thousand samples of a stable recursion)."""

import numpy as np
import pytest
from scipy import signal

import rild

DT = 0.0005
RNG = np.random.default_rng(7)
X = RNG.standard_normal(4000)


def close(a, b, rtol=1e-12):
    scale = max(np.max(np.abs(b)), 1e-300)
    assert np.max(np.abs(np.asarray(a) - np.asarray(b))) <= rtol * scale


@pytest.mark.parametrize("f_hz", [0.25, 3.0, 200.0])
def test_allpass_equals_lfilter_with_its_coefficients(f_hz):
    b, a = rild.allpass_coefficients(f_hz, DT)
    close(rild.allpass(X, f_hz, DT), signal.lfilter(b, a, X))


@pytest.mark.parametrize("f_hz", [0.25, 3.0, 200.0])
def test_allpass_phase_is_a_quarter_turn_at_its_frequency_with_unit_gain(f_hz):
    b, a = rild.allpass_coefficients(f_hz, DT)
    w, h = signal.freqz(b, a, worN=[2 * np.pi * f_hz * DT, 0.1, 1.0, 3.0])
    assert abs(np.angle(h[0]) - np.pi / 2) < 1e-9
    assert np.allclose(np.abs(h), 1.0, atol=1e-12)


def test_stateful_allpass_continues_across_calls_and_resets():
    f = rild.AllPass(0.25, DT)
    y = np.concatenate([f.process(X[:1234]), f.process(X[1234:])])
    close(y, rild.allpass(X, 0.25, DT), rtol=0.0)
    assert abs(f.frequency_hz - 0.25) < 1e-12 and f.dt == DT
    f.reset()
    close(f.process(X), y, rtol=0.0)
    f.retune(0.5)
    assert abs(f.frequency_hz - 0.5) < 1e-12


def test_input_is_read_through_strides_without_a_copy_request():
    strided = np.repeat(X, 2)[::2]
    assert not strided.flags["C_CONTIGUOUS"] or strided.strides[0] != 8
    close(rild.allpass(strided, 1.0, DT), rild.allpass(X, 1.0, DT), rtol=0.0)


@pytest.mark.parametrize("btype", ["lowpass", "highpass"])
@pytest.mark.parametrize("order", [1, 2, 4, 5])
def test_butterworth_matches_scipy_response_and_sosfilt(btype, order):
    fc = 5.0
    sos = rild.butter_sos(order, fc, DT, btype)
    ref = signal.butter(order, fc, btype=btype, fs=1 / DT, output="sos")
    w = np.linspace(0.0, np.pi * 0.99, 64)
    _, h = signal.sosfreqz(sos, worN=w)
    _, h_ref = signal.sosfreqz(ref, worN=w)
    assert np.max(np.abs(h - h_ref)) < 1e-9
    close(rild.sosfilt(sos, X), signal.sosfilt(sos, X))


def test_biquad_equals_lfilter_and_keeps_state():
    b, a = signal.butter(2, 10.0, fs=1 / DT)
    close(rild.biquad_filter(b, a, X), signal.lfilter(b, a, X))
    q = rild.Biquad(list(b), list(a))
    close(np.concatenate([q.process(X[:10]), q.process(X[10:])]), signal.lfilter(b, a, X))
    nb, na = q.coefficients
    assert na[0] == 1.0 and np.allclose(nb, b / a[0])


def test_bad_parameters_raise_rild_errors_with_the_rust_message():
    with pytest.raises(rild.RildError, match="omega_f_rad_s"):
        rild.allpass(X, 2000.0, DT)  # above Nyquist (1 kHz)
    with pytest.raises(ValueError, match="a0"):
        rild.biquad_filter([1.0], [0.0, 1.0], X)
    with pytest.raises(rild.RildError, match="shape"):
        rild.sosfilt(np.ones((2, 5)), X)
    with pytest.raises(rild.RildError, match="1-D"):
        rild.allpass(np.ones((2, 2)), 1.0, DT)
