"""Spectra and FRFs of target signals against closed-form transforms and an ODE reference."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from febeam.frequency import spectral as sp
from febeam.errors import AnalysisError


def test_czt_and_fft_equal_the_direct_dtft():
    rng = np.random.default_rng(1)
    dt = 1e-3
    t = 0.25 + dt * np.arange(4000)
    x = rng.standard_normal(t.size)
    w = np.linspace(100.0, 130.0, 301)
    direct = sp.spectrum(t, x, w, method="dtft").dft
    assert np.abs(sp.spectrum(t, x, w, method="czt").dft - direct).max() < 1e-9 * np.abs(direct).max()
    fft = sp.spectrum(t, x)
    ref = sp.spectrum(t, x, fft.omega[100:140], method="dtft").dft
    assert np.allclose(fft.dft[100:140], ref, rtol=0, atol=1e-9 * np.abs(ref).max())


def test_chirp_z_is_scipys_to_the_bit_and_the_geometric_series_on_a_run_sized_record():
    import scipy.signal

    # a run's record: 100001 samples, 2501 frequencies; the closed form of sum_n e^{(a - i w) n dt} as reference
    dt, n, a = 1e-4, 100_001, -15.6 + 549.0j
    t = dt * np.arange(n)
    w = np.linspace(480.0, 590.0, 2501)
    q = np.exp((a - 1j * w) * dt)
    exact = (1 - q**n) / (1 - q)
    got = sp.spectrum(t, np.exp(a * t), w, method="czt").dft
    assert np.abs(got - exact).max() < 1e-9 * np.abs(exact).max()
    rng = np.random.default_rng(5)
    for size, m in ((n, 2501), (4000, 301), (7, 30)):
        x = rng.standard_normal(size) + 1j * rng.standard_normal(size)
        grid = 300.0 + 0.04 * np.arange(m)
        step = (grid[-1] - grid[0]) / (m - 1)  # the grid's own step, as spectrum reads it
        ref = scipy.signal.CZT(size, m=m, w=complex(np.exp(-1j * step * dt)), a=complex(np.exp(1j * grid[0] * dt)))(x)
        # the same arithmetic on the same pocketfft (numpy's): equal to round-off (to the bit, with numpy 2.4)
        assert np.max(np.abs(sp._dtft_czt(x, dt, grid) - ref)) <= 1e-13 * np.max(np.abs(ref))


def test_dtft_of_exponential_is_the_geometric_series():
    # sum_n e^{(a - i w) n dt} = (1 - q^N) / (1 - q), q = e^{(a - i w) dt}: independent closed form
    dt, n, a = 1e-3, 5000, -0.7 + 40j
    t = dt * np.arange(n)
    w = np.array([35.0, 40.0, 40.013, 52.5])
    q = np.exp((a - 1j * w) * dt)
    exact = (1 - q**n) / (1 - q)
    got = sp.spectrum(t, np.exp(a * t), w, method="dtft").dft
    assert np.allclose(got, exact, rtol=1e-10)


def test_amplitude_of_a_sinusoid_at_its_frequency():
    dt, n = 1e-3, 20000  # T = 20 s
    t = dt * np.arange(n)
    for w0 in (2 * np.pi * 37 / 20, 100.05):  # on an FFT bin, and between two
        x = 0.3 * np.sin(w0 * t + 0.4)
        amp = sp.drive_amplitude(t, x, w0)[0]
        assert amp == pytest.approx(0.3, rel=2.0 / (w0 * n * dt))  # leakage of the mirror frequency
    # the nearest-bin reading loses the scalloping factor sinc(delta/2) (independent formula)
    w0 = 2 * np.pi * 1000.5 / 20
    x = np.sin(w0 * t)
    nearest = sp.drive_amplitude(t, x, w0, bin="nearest")[0]
    assert nearest == pytest.approx(2 / np.pi, rel=5e-3)


def test_hann_window_keeps_the_amplitude_of_an_on_bin_sinusoid():
    dt, n = 1e-3, 8000
    t = dt * np.arange(n)
    w0 = 2 * np.pi * 50 / (n * dt)
    amp = sp.spectrum(t, 2.0 * np.cos(w0 * t), [w0], method="dtft", window="hann").amplitude[0]
    assert amp == pytest.approx(2.0, rel=1e-3)


def _burst_record(omega_i, cycles, T, w0=100.0, dt=1e-3, m=1.0, k=1e4, c=10.0):
    """A sine-windowed burst on the SDOF m, k, c and its response by DOP853 at rtol 1e-12 (independent of febeam)."""
    t = dt * np.arange(int(round(T / dt)))
    tb = cycles * np.pi / w0

    def load(tt):
        return np.where(tt <= tb, np.exp(-omega_i * tt) * np.sin(w0 * tt / cycles) * np.sin(w0 * tt), 0.0)

    opts = dict(rtol=1e-12, atol=1e-20, method="DOP853", dense_output=True)
    s1 = solve_ivp(lambda tt, y: [y[1], (load(tt) - k * y[0] - c * y[1]) / m], (0, tb), [0, 0], **opts)
    s2 = solve_ivp(lambda tt, y: [y[1], (-k * y[0] - c * y[1]) / m], (tb, T), s1.y[:, -1], **opts)
    x = np.where(t <= tb, s1.sol(np.minimum(t, tb))[0], s2.sol(np.maximum(t, tb))[0])
    return t, load(t), x


def _transformed_frf(om, omega_i=0.0, m=1.0, k=1e4, c=10.0):
    # M z'' + (C - 2 W M) z' + (K - W C + W^2 M) z = f (REFERENCES.md, transformed equation)
    return 1 / (k - omega_i * c + omega_i**2 * m - m * om**2 + 1j * om * (c - 2 * omega_i * m))


@pytest.mark.parametrize("omega_i", [0.0, 3.0])
def test_frf_of_a_simulated_burst_matches_the_transformed_transfer_function(omega_i):
    t, load, x = _burst_record(omega_i, cycles=20, T=8.0)
    om = np.linspace(90, 110, 201)
    frf = sp.frf(t, load, x, omega_i, om)
    assert np.abs(frf.H / _transformed_frf(om, omega_i) - 1).max() < 1e-5
    assert frf.record_length == pytest.approx(8.0)


@pytest.fixture(scope="module")
def ten_cycle_burst():
    return _burst_record(0.0, cycles=10, T=20.0)


@pytest.mark.parametrize("window", [None, "rectangular", "boxcar", np.ones(20000), "hann", "hamming",
                                    ("tukey", 0.25), "blackman", np.linspace(1.0, 0.5, 20000)])
def test_every_window_frf_accepts_gives_the_true_frf(ten_cycle_burst, window):
    # A taper on both z and f of a transient is not the FRF (hann gave Q_eff = 18.4 for the exact 9.95):
    # whatever frf() returns must be the transfer function, or it must refuse.
    t, load, x = ten_cycle_burst
    om = np.linspace(80, 120, 401)
    try:
        frf = sp.frf(t, load, x, 0.0, om, window=window)
    except AnalysisError as exc:
        assert "not its FRF" in str(exc) and "rectangular" in str(exc)
        assert window is not None and not (isinstance(window, str) and window in ("rectangular", "boxcar"))
        return
    assert np.abs(frf.H / _transformed_frf(om) - 1).max() < 1e-5


def test_rectangular_frf_of_a_burst_gives_the_exact_q(ten_cycle_burst):
    from scipy.optimize import brentq

    from febeam.frequency.qeff import qeff

    t, load, x = ten_cycle_burst
    amp = lambda w: np.abs(_transformed_frf(w))  # noqa: E731
    wp = 100 * np.sqrt(1 - 2 * 0.05**2)
    lo = brentq(lambda w: amp(w) - amp(wp) / np.sqrt(2), 50, wp, xtol=1e-13)
    hi = brentq(lambda w: amp(w) - amp(wp) / np.sqrt(2), wp, 150, xtol=1e-13)
    exact = wp / (hi - lo)  # 9.9499
    q = qeff(sp.frf(t, load, x, 0.0, np.linspace(80, 120, 4001)))
    assert q.q_eff == pytest.approx(exact, rel=1e-5)


def test_bad_inputs_give_clear_errors():
    t = np.linspace(0, 1, 101)
    x = np.sin(10 * t)
    bad_t = t.copy()
    bad_t[50] += 0.003
    with pytest.raises(AnalysisError, match="uniformly sampled"):
        sp.spectrum(bad_t, x, [10.0])
    with pytest.raises(AnalysisError, match="increasing"):
        sp.spectrum(t[::-1], x, [10.0])
    with pytest.raises(AnalysisError, match="Nyquist"):
        sp.spectrum(t, x, [400.0])
    with pytest.raises(AnalysisError, match="leave omega unset"):
        sp.spectrum(t, x, [10.0], method="fft")
    with pytest.raises(AnalysisError, match="shape"):
        sp.spectrum(t, x[:-1], [10.0])
    with pytest.raises(AnalysisError, match="window"):
        sp.spectrum(t, x, [10.0], window="no-such-window")
    with pytest.raises(AnalysisError, match="NaN"):
        sp.spectrum(t, np.full(101, np.nan), [10.0])
    with pytest.raises(AnalysisError, match="overflows"):
        sp.target_signal(t * 100, x, 10.0)
    with pytest.raises(AnalysisError, match="method must be one of"):
        sp.spectrum(t, x, [10.0], method="welch")


def test_load_band_refuses_a_single_tone_and_accepts_a_burst():
    dt, T = 1e-3, 20.0
    t = dt * np.arange(int(T / dt))
    res = 2 * np.pi / T
    # a tone of length T: |F| ~ |sinc((w - w0) T / 2)| is above 10 % within ~2.5 bins either side, at any offset
    for offset in (0.0, 0.25, 0.5, 0.9):
        w0 = (318 + offset) * res
        with pytest.raises(sp.NarrowbandLoadError, match="single-frequency"):
            sp.load_band(t, np.sin(w0 * t))
        # the same tone decaying as e^{-omega_i t}: its target f = e^{omega_i t} F is the tone again
        with pytest.raises(sp.NarrowbandLoadError):
            sp.load_band(t, np.exp(-5.0 * t) * np.sin(w0 * t), 5.0)
        assert sp.load_band(t, np.sin(w0 * t), min_bins=0).n_bins <= 5.5
    # a 10-cycle sine-windowed burst at 100 rad/s: half-sine window of length Tb = 10 pi / 100, main lobe
    # of its transform within +-3 pi / Tb = 30 rad/s of w0 (independent closed form)
    w0, n_cyc = 100.0, 10
    tb = n_cyc * np.pi / w0
    burst = np.where(t <= tb, np.sin(w0 * t / n_cyc) * np.sin(w0 * t), 0.0)
    band = sp.load_band(t, burst)
    assert w0 - 3 * np.pi / tb < band.omega_low < w0 < band.omega_high < w0 + 3 * np.pi / tb
    assert band.n_bins > 100 and "bins" in repr(band)
    with pytest.raises(AnalysisError, match="zero throughout"):
        sp.load_band(t, np.zeros_like(t))
    with pytest.raises(AnalysisError, match="level"):
        sp.load_band(t, burst, level=1.5)


def test_fft_length_is_scipys_next_fast_len_for_complex_data():
    import scipy.fft

    for n in [*range(1, 2000), 2**20 + 1, 1_000_001, 2_002_499, 3**13 + 1, 11**6 - 1, 7**7 + 3]:
        assert sp._fast_length(n) == scipy.fft.next_fast_len(n, real=False), n
