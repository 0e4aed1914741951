"""Closed-form sweeps against ODE time stepping, the exact half-power Q and the finite-record theory."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from febeam import chain, sdof
from febeam.frequency import theory as th
from febeam.frequency import spectral as sp
from febeam.frequency import sweep as S
from febeam.errors import AnalysisError
from febeam.model.system import LinearSystem

SDOF = sdof(1.0, 1e4, 10.0)
TWO = chain([2.0, 0.5], [600.0, 3000.0], [4.0, 0.4], labels=["x1", "x2"])
S_STAR = 2.1466782  # argmin of the record half-width u_h(s) (qeff_theory), checked below


def stepped_amplitude(system, force, output, omega_i, omega0, T, dt):
    """Reference: integrate the ODE (DOP853, tight tolerances), sample, transform, read at omega0."""
    M, C, K = system.dense("M"), system.dense("C"), system.dense("K")
    n = system.n_dof
    b = np.zeros(n)
    b[system.dof(force)] = 1.0
    Minv = np.linalg.inv(M)
    t = dt * np.arange(int(round(T / dt)))

    def rhs(tt, y):
        u = np.exp(-omega_i * tt) * np.sin(omega0 * tt)
        return np.concatenate([y[n:], Minv @ (b * u - C @ y[n:] - K @ y[:n])])

    sol = solve_ivp(rhs, (0, t[-1]), np.zeros(2 * n), t_eval=t, rtol=1e-11, atol=1e-15, method="DOP853")
    x = sol.y[system.dof(output)]
    return sp.drive_amplitude(t, sp.target_signal(t, x, omega_i), omega0)[0]


@pytest.mark.parametrize("system,force,output,omega_i,omega0", [
    (SDOF, "x1", "x1", 0.0, 97.0), (SDOF, "x1", "x1", 5.0, 99.87), (SDOF, "x1", "x1", 7.0, 105.0),
    (TWO, "x2", "x2", 0.7869, 15.4), (TWO, "x2", "x2", 0.3, 86.9), (TWO, "x2", "x1", 1.0, 50.0),
])
def test_closed_form_equals_time_stepping(system, force, output, omega_i, omega0):
    T, dt = 3.0, 1e-3
    model = S.exponential_model(system, force, output)
    got = abs(S.drive_response(model, omega_i, [omega0], duration=T, dt=dt)[0])
    assert got == pytest.approx(stepped_amplitude(system, force, output, omega_i, omega0, T, dt), rel=1e-6)


def test_drive_exactly_at_the_pole_is_finite_and_continuous():
    model = S.exponential_model(SDOF, "x1", "x1")
    p = model.poles[0]
    r = S.drive_response(model, p.imag, [p.real, p.real + 1e-6, p.real + 1e-2], duration=2.0, dt=1e-3)
    assert np.all(np.isfinite(r))
    assert r[0] == pytest.approx(r[1], rel=1e-5)
    t = 1e-3 * np.arange(2000)
    x = S.complex_frequency_response(model, p.imag, p.real, t)
    assert abs(r[0]) == pytest.approx(sp.drive_amplitude(t, sp.target_signal(t, x, p.imag), p.real)[0], rel=1e-9)


def test_plain_sdof_matches_exact_half_power_q():
    T = 200.0
    res = S.sweep(SDOF, [0.0], S.grid(60, 140, 0.1), duration=T, dt=1e-3, force="x1", output="x1")
    # the free transient weighs ~ 1 / (zeta omega_n T) in the record
    assert res.q_eff[0, 0] == pytest.approx(th.half_power_q(0.05), rel=1 / (0.05 * 100 * T))
    para = S.sweep(SDOF, [0.0], S.grid(60, 140, 0.1), duration=T, dt=1e-3, force="x1", output="x1",
                   method="parametric")
    assert para.q_eff[0, 0] == pytest.approx(res.q_eff[0, 0], rel=2e-3)


def test_record_half_width_minimum():
    assert th.record_half_width(S_STAR) < th.record_half_width(S_STAR - 0.01)
    assert th.record_half_width(S_STAR) < th.record_half_width(S_STAR + 0.01)


def _peak_location(res, window):
    q = res.q_eff[:, window]
    j = int(np.nanargmax(q))
    x, y = res.omega_i[j - 1:j + 2], q[j - 1:j + 2]
    c2, c1, _ = np.polyfit(x, y, 2)
    return -c1 / (2 * c2)


@pytest.mark.parametrize("T", [20.0, 80.0])
def test_sdof_sweep_peaks_at_the_optimal_decay_exponent(T):
    res = S.sweep(SDOF, 5.0 + np.arange(-8, 17) * 0.25 / T, S.grid(90, 110, 0.1), duration=T, dt=1e-3, force="x1", output="x1")
    # finite record: the maximum sits at omega_i* + s*/T, tending to omega_i* = 5 as T grows
    assert _peak_location(res, 0) == pytest.approx(5.0 + S_STAR / T, abs=0.1 / T)
    q_star = res.q_eff[np.argmin(abs(res.omega_i - 5.0)), 0]
    assert q_star == pytest.approx(th.qeff_finite(100 * np.sqrt(1 - 0.05**2), T), rel=0.01)


def test_two_dof_sweep_peaks_at_each_modal_optimum():
    T = 20.0
    res = S.sweep(TWO, S.grid(0.4, 1.2, 0.02), S.grid(5, 100, 0.1), duration=T, dt=1e-3, force="x2", output="x2")
    assert res.modes == (1, 2)
    assert res.poles == pytest.approx([15.4089 + 0.7869j, 86.9528 + 0.7131j], abs=1e-4)
    for w, pole in enumerate(res.poles):
        assert _peak_location(res, w) == pytest.approx(pole.imag + S_STAR / T, abs=0.01)


def test_record_length_sweep_grows_in_proportion_to_T():
    Ts = np.array([10.0, 20.0, 40.0, 80.0])
    rec = S.record_length_sweep(SDOF, [5.0], Ts, S.grid(95, 105, 0.1), dt=1e-3, force="x1", output="x1")
    q = rec.q_eff[:, 0, 0]
    slope = np.polyfit(np.log(Ts), np.log(q), 1)[0]
    assert slope == pytest.approx(1.0, abs=0.01)
    assert q == pytest.approx(th.qeff_finite(100 * np.sqrt(1 - 0.05**2), Ts), rel=0.01)


def test_paper_grid_without_refinement_warns_of_resolution():
    with pytest.warns(Warning):
        res = S.sweep(SDOF, [5.0], S.grid(10, 200, 0.1), duration=20.0, dt=1e-3, force="x1", output="x1",
                      refine=False)
    assert res.qeff[0][0] is not None and not res.qeff[0][0].resolved


def test_failures_are_recorded_or_raised():
    with pytest.warns(RuntimeWarning, match="omega_i = 0"):
        res = S.sweep(SDOF, [0.0], S.grid(98, 103, 0.1), duration=20.0, dt=1e-3, force="x1", output="x1")
    assert np.isnan(res.q_eff[0, 0]) and "lower half-power edge" in res.errors[0]
    with pytest.raises(AnalysisError, match="lower half-power edge"):
        S.sweep(SDOF, [0.0], S.grid(98, 103, 0.1), duration=20.0, dt=1e-3, force="x1", output="x1",
                on_error="raise")


def test_bad_inputs():
    model = S.exponential_model(SDOF, "x1", "x1")
    with pytest.raises(AnalysisError, match="whole number"):
        S.drive_response(model, 0.0, [100.0], duration=1.00005, dt=1e-3)
    with pytest.raises(AnalysisError, match="overflows"):
        S.drive_response(model, 50.0, [100.0], duration=20.0, dt=1e-3)
    with pytest.raises(AnalysisError, match="Nyquist"):
        S.drive_response(model, 0.0, [4000.0], duration=1.0, dt=1e-3)
    with pytest.raises(Exception, match="not a DOF"):
        S.exponential_model(SDOF, "x9", "x1")
    free = LinearSystem(M=np.eye(2), K=np.array([[1.0, -1.0], [-1.0, 1.0]]))
    with pytest.raises(AnalysisError, match="rigid-body"):
        S.exponential_model(free, "x1", "x2")
    with pytest.raises(AnalysisError, match="stop must be >= start"):
        S.grid(10, 5, 0.1)


def test_parametric_sweep_agrees_at_zero_and_is_flagged_at_the_optimum():
    import warnings

    from febeam.frequency.qeff import FitWarning, RecordLimitWarning

    kw = dict(duration=20.0, dt=1e-3, force="x1", output="x1")
    with warnings.catch_warnings():
        warnings.simplefilter("error", FitWarning)
        fit0 = S.sweep(SDOF, [0.0], S.grid(80, 120, 0.1), method="parametric", **kw).qeff[0][0]
    hp0 = S.sweep(SDOF, [0.0], S.grid(80, 120, 0.1), **kw).qeff[0][0]
    assert fit0.resolved and fit0.q_eff == pytest.approx(hp0.q_eff, rel=1e-3)
    # at omega_i* = 5 the curve is record-limited: half-power follows omega_d T / 5.566 (finite-record theory),
    # the Lorentzian fit does not (310 against 287), and says so
    with pytest.warns(FitWarning, match="residual"):
        fit5 = S.sweep(SDOF, [5.0], S.grid(80, 120, 0.1), method="parametric", **kw).qeff[0][0]
    with pytest.warns(RecordLimitWarning):  # at omega_i* the record, not the damping, sets the width
        hp5 = S.sweep(SDOF, [5.0], S.grid(80, 120, 0.1), **kw).qeff[0][0]
    assert not hp5.resolved and hp5.record_limited and hp5.q_eff == pytest.approx(th.qeff_finite(100 * np.sqrt(1 - 0.05**2), 20.0), rel=0.01)
    assert not fit5.resolved and fit5.fit_residual > 0.01


def test_geometric_grid_is_the_sum_of_the_samples():
    # G(q) = sum_{m<n} e^{q m}, q = (a_k - i nu_j) dt, summed term by term; entries near a pole (|e^q - 1| < 1/2)
    # and far from it (the factorised form), decaying, growing and heavily damped poles, Im q beyond pi
    from febeam.frequency.sweep import _geometric, _geometric_grid

    dt, n = 1e-3, 400
    a = np.array([-0.5 + 100j, -0.5 - 100j, 0.3 + 2500j, -2.0 + 7000j, -3e4 + 0j, 0.0 + 101.0j])
    nu = np.linspace(20.0, 3000.0, 97)
    m = np.arange(n)
    ref = np.exp(((a[None, :] - 1j * nu[:, None]) * dt)[..., None] * m).sum(axis=-1)
    got = _geometric_grid(a, nu, dt, n)
    # 3e-12: the rounding of the summed terms' phases q m (up to ~3e3 rad); the expm1 form is off the sum by as much
    assert np.max(np.abs(got - ref) / np.maximum(np.abs(ref), 1.0)) < 1e-11
    old = _geometric((a[None, :] - 1j * nu[:, None]) * dt, n)
    # 1.4e-13 measured: eps times the phases n dt nu (up to 1.2e3 rad) that the two forms round differently
    assert np.max(np.abs(got - old) / np.maximum(np.abs(old), 1.0)) < 1e-12
    close = np.abs(np.exp((a[None, :] - 1j * nu[:, None]) * dt) - 1) < 0.5
    assert close.any() and (~close).any()  # both branches are exercised
    # every entry near a pole, whichever pole (the grid screens the poles by |e^{a dt}| first), is expm1's
    assert np.array_equal(got[close], old[close])
    assert close[:, 4].sum() == 0 and close[:, [0, 2, 5]].any(axis=0).all()


@pytest.mark.parametrize("a, delta", [
    (0.0 + 0.0j, 0.0 + 0.0j),  # a drive on an undamped pole: sum m = n (n - 1) / 2
    (1e-9j, 3e-12 - 2e-12j),  # on the pole to round-off
    (-0.11j - 1e-6, 4e-9 + 3e-9j),  # the mirror term of a drive on the pole (the conjugate pole)
    (2e-5 + 0.3j, -7e-9j),  # a growing z, |n delta| = 7e-4
    (-3e-5 + 1.0j, 6e-9 + 6e-9j),  # near the limit |n delta| = 1e-3: five moments
])
def test_divided_geometric_is_the_divided_difference_summed_over_the_samples(a, delta):
    # reference: sum_{m<n} (e^{(a + delta) m} - e^{a m}) / delta summed term by term in extended precision,
    # with e^{delta m} - 1 by its Taylor series (|delta m| < 1e-3: the 8 terms are exact to ~1e-27)
    n = 100_000
    m = np.arange(n, dtype=np.longdouble)
    x = np.clongdouble(delta) * m
    phi = sum(x**j / np.longdouble(math.factorial(j + 1)) for j in range(8))
    ref = complex(np.sum(np.exp(np.clongdouble(a) * m) * m * phi))
    scale = float(np.sum(m * np.abs(np.exp(np.clongdouble(a) * m))))  # the sum's own round-off scale
    got = S._divided_geometric(a, delta, n)
    assert abs(got - ref) <= 1e-14 * scale + 1e-15 * abs(ref)
    if a == 0 and delta == 0:
        assert got == n * (n - 1) / 2
