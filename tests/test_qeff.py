"""Half-power and parametric Q_eff against the exact half-power band of a damped oscillator."""

import dataclasses
import warnings

import numpy as np
import pytest
from scipy.optimize import brentq

from febeam.frequency import qeff as Q
from febeam.errors import AnalysisError

WN, ZETA = 100.0, 0.05


def amplitude(w, wn=WN, zeta=ZETA):
    return 1.0 / np.abs(wn**2 - w**2 + 2j * zeta * wn * w)


def exact_q(wn=WN, zeta=ZETA):
    """Half-power band by root finding on |H| itself (independent of febeam's closed form)."""
    wp = wn * np.sqrt(1 - 2 * zeta**2)
    level = amplitude(wp, wn, zeta) / np.sqrt(2)
    lo = brentq(lambda w: amplitude(w, wn, zeta) - level, 1e-9, wp, xtol=1e-14)
    hi = brentq(lambda w: amplitude(w, wn, zeta) - level, wp, 10 * wn, xtol=1e-14)
    return wp / (hi - lo), wp, lo, hi


def test_half_power_of_the_exact_curve():
    q, wp, lo, hi = exact_q()
    w = np.arange(60.0, 140.0, 0.1)
    r = Q.half_power(w, amplitude(w))
    assert r.q_eff == pytest.approx(q, rel=1e-4)
    assert r.omega_low == pytest.approx(lo, abs=1e-3) and r.omega_high == pytest.approx(hi, abs=1e-3)
    assert r.omega_peak == pytest.approx(wp, abs=1e-3)
    assert q == pytest.approx(np.sqrt(1 - 2 * ZETA**2) / (2 * ZETA), rel=2 * ZETA**2)
    with pytest.raises(dataclasses.FrozenInstanceError):
        r.q_eff = 1.0
    assert "Q_eff=" in repr(r)


def test_band_edge_error_converges_at_second_order():
    q = exact_q()[0]
    steps = np.array([1.6, 0.8, 0.4, 0.2, 0.1, 0.05])
    err = []
    for h in steps:
        w = np.arange(60.0 + h / 3, 140.0, h)  # off-centre grid: no edge lands on a sample
        err.append(abs(Q.half_power(w, amplitude(w)).q_eff - q))
    slope = np.polyfit(np.log(steps), np.log(err), 1)[0]
    assert 1.7 < slope < 2.5  # O(h^2): linear edges, parabolic peak


def test_parametric_works_below_grid_resolution():
    q = exact_q()[0]
    w = np.arange(80.0, 125.0, 4.5)  # only 2-3 samples in a 10 rad/s band
    with pytest.warns(Q.ResolutionWarning, match="samples lie inside"):
        coarse = Q.half_power(w, amplitude(w))
    assert not coarse.resolved
    fit = Q.parametric(w, amplitude(w), min_points=5)
    assert fit.q_eff == pytest.approx(q, rel=1e-6)
    assert fit.zeta_fit == pytest.approx(ZETA, rel=1e-6)
    cfit = Q.parametric(w, 1.0 / (WN**2 - w**2 + 2j * ZETA * WN * w))
    assert cfit.q_eff == pytest.approx(q, rel=1e-9)
    assert abs(coarse.q_eff - q) > 100 * abs(fit.q_eff - q)


def test_parametric_and_half_power_agree_when_resolved():
    w = np.arange(70.0, 130.0, 0.05)
    a = amplitude(w)
    assert Q.estimate(w, a, "parametric").q_eff == pytest.approx(Q.estimate(w, a).q_eff, rel=1e-4)


def test_search_window_picks_one_mode():
    w = np.arange(5.0, 100.0, 0.05)
    a = amplitude(w, 15.0, 0.02) + 0.3 * amplitude(w, 80.0, 0.01) * (80 / 15) ** 2
    r1 = Q.half_power(w, a, search=(5, 40))
    r2 = Q.half_power(w, a, search=(40, 100))
    assert r1.omega_peak == pytest.approx(15 * np.sqrt(1 - 2 * 0.02**2), rel=1e-3)
    assert r2.q_eff == pytest.approx(exact_q(80.0, 0.01)[0], rel=0.02)


def test_bad_curves_give_clear_errors():
    w = np.arange(98.0, 103.0, 0.1)
    with pytest.raises(Q.BandEdgeError, match="lower half-power edge lies below the grid"):
        Q.half_power(w, amplitude(w))
    w = np.arange(99.0, 140.0, 0.1)
    with pytest.raises(Q.BandEdgeError, match="lower half-power edge"):
        Q.half_power(w, amplitude(w))
    w = np.arange(60.0, 99.0, 0.1)
    with pytest.raises(Q.BandEdgeError, match="boundary"):
        Q.half_power(w, amplitude(w))
    w = np.arange(60.0, 140.0, 0.1)
    with pytest.raises(AnalysisError, match="holds 0 samples"):
        Q.half_power(w, amplitude(w), search=(200, 300))
    with pytest.raises(AnalysisError, match="strictly increasing"):
        Q.half_power(w[::-1], amplitude(w))
    with pytest.raises(AnalysisError, match="finite"):
        Q.half_power(w, np.where(w > 100, np.nan, 1.0))
    with pytest.raises(AnalysisError, match="method must be one of"):
        Q.estimate(w, amplitude(w), "circle")
    with pytest.raises(AnalysisError, match="zero everywhere"):
        Q.half_power(w, np.zeros_like(w))


def test_no_warning_when_resolved():
    w = np.arange(60.0, 140.0, 0.1)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert Q.half_power(w, amplitude(w)).resolved


def record_limited_frf(w, wd, T):
    """Transform over [0, T] of the undamped impulse response sin(wd t)/wd: the z-frame FRF of a record at
    omega_i = omega_i* (closed form; |H| ~ sinc((w - wd) T / 2) near wd, half-power Q = wd T / 5.566)."""
    def seg(a):  # int_0^T e^{i a t} dt
        return (np.exp(1j * a * T) - 1) / (1j * a)
    return (seg(wd - w) - seg(-wd - w)) / (2j * wd)


def test_parametric_fit_is_flagged_on_a_record_limited_curve():
    wd, T = 99.87, 20.0
    x_h = brentq(lambda x: np.sin(x) / x - 1 / np.sqrt(2), 0.5, 2.0)  # sinc half-width, 1.3916
    q_theory = wd * T / (4 * x_h)  # 358.9
    w = np.arange(98.0, 102.0, 0.004) + 1e-4  # off wd: no 0/0 sample
    H = record_limited_frf(w, wd, T)
    with pytest.warns(Q.RecordLimitWarning, match="record-limited"):
        hp = Q.half_power(w, H, record_length=T)  # the sinc of the record: at its bound, so flagged
    assert not hp.resolved and hp.record_limited and hp.q_eff == pytest.approx(q_theory, rel=2e-3)
    for data in (H, np.abs(H)):  # complex and amplitude fits
        with pytest.warns(Q.FitWarning, match="residual") as rec:
            fit = Q.parametric(w, data, record_length=T)
        assert not fit.resolved and fit.fit_residual > Q.MAX_FIT_RESIDUAL
        assert "record-limited" in str(rec[0].message) and "UNRESOLVED" in repr(fit)
        assert abs(fit.q_eff / q_theory - 1) > 0.05  # the Lorentzian answer is wrong here: hence the flag
    # without T only the residual speaks, and still flags it
    with pytest.warns(Q.FitWarning, match="residual"):
        assert not Q.parametric(w, np.abs(H)).resolved


def test_parametric_fit_is_resolved_on_a_damping_limited_curve():
    q = exact_q()[0]
    w = np.arange(70.0, 130.0, 0.05)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for data in (amplitude(w), 1.0 / (WN**2 - w**2 + 2j * ZETA * WN * w)):
            fit = Q.parametric(w, data, record_length=20.0)  # zeta omega_n T = 100
            assert fit.resolved and fit.fit_residual < 1e-8
            assert fit.q_eff == pytest.approx(q, rel=1e-6)
            assert fit.q_eff == pytest.approx(Q.half_power(w, data).q_eff, rel=1e-4)
    # the same curve claimed to come from a record too short for it to decay: flagged
    with pytest.warns(Q.FitWarning, match="zeta omega_n T = 0.5"):
        assert not Q.parametric(w, amplitude(w), record_length=0.1).resolved
    with pytest.raises(AnalysisError, match="max_residual"):
        Q.parametric(w, amplitude(w), max_residual=0.0)


def test_grid_step_is_the_median_step_around_the_peak():
    # the step reported with each Q_eff, against numpy's median of the same (at most 6) steps, odd and even counts
    from febeam.frequency.qeff import _grid_step

    rng = np.random.default_rng(7)
    for n in (3, 4, 5, 8, 30):
        w = 100.0 + np.cumsum(rng.uniform(0.01, 1.0, n))
        for k in range(1, n - 1):
            lo, hi = max(0, k - 3), min(n, k + 4)
            assert _grid_step(w, k) == float(np.median(np.diff(w[lo:hi])))
    assert _grid_step(np.array([0.0, 1.0, 3.0, 6.0]), 1) == 2.0  # steps 1, 2, 3
    assert _grid_step(np.array([0.0, 1.0, 3.0, 6.0, 10.0]), 2) == 2.5  # steps 1, 2, 3, 4
