"""The shared numerical kernels in febeam.numerics, against independent references.

* phi_k: the defining series sum_j z^j / (j + k)! summed in decimal arithmetic
  with enough digits to absorb its cancellation (and scipy.special.exprel on
  the real axis);
* exp_scaled / underflow_time: Python's math.exp element by element and the
  closed form t_u = ln(1e300) / Omega;
* uniform_spacing / whole_steps: grids whose spacing is known in closed form.
"""

from __future__ import annotations

import math
from decimal import Decimal, localcontext

import numpy as np
import pytest
import scipy.special

from febeam.errors import AnalysisError
from febeam.numerics import (EXP_LIMIT, GRID_TOL, RECORD_TOL, UNDERFLOW_RATIO, exp_scaled, phi, phi1, phi2,
                             underflow_time, uniform_spacing, whole_steps)

PHI_RTOL = 1e-14


# ----------------------------------------------------------------------- phi
def _phi_reference(z: complex, k: int) -> complex:
    """sum_j z^j / (j + k)! in decimal arithmetic (the series itself, no closed form)."""
    r = abs(z)
    # The largest term is below e^|z|; the result is above ~1/(|z| + 1)^2: keep 40 digits beyond that ratio.
    digits = 40 + int(r / math.log(10)) + int(2 * math.log10(r + 1.0))
    with localcontext() as ctx:
        ctx.prec = digits
        zr, zi = Decimal(z.real), Decimal(z.imag)
        tr, ti = Decimal(1) / math.factorial(k), Decimal(0)
        sr, si = Decimal(0), Decimal(0)
        tiny = Decimal(10) ** (-digits)
        j = 0
        # Past j = 2|z| the ratio of successive terms is below 1/2, so the remainder is below twice the term.
        while j <= 2 * r + 10 or abs(tr) + abs(ti) > tiny * (abs(sr) + abs(si)):
            sr, si = sr + tr, si + ti
            d = j + k + 1
            tr, ti = (tr * zr - ti * zi) / d, (tr * zi + ti * zr) / d
            j += 1
        return complex(float(sr), float(si))


def _phi_points() -> np.ndarray:
    radii = np.logspace(-12, 3, 16)
    angles = np.array([0.0, np.pi, np.pi / 2, -np.pi / 2, np.pi / 4, 3 * np.pi / 4, -2.0, 0.3, 2.9])
    z = (radii[:, None] * np.exp(1j * angles[None, :])).ravel()
    z = np.concatenate([z, [0.999999, -1.000001, 0.7 + 0.7j, -0.5 - 0.9j]])  # either side of the series radius
    return z[z.real <= 700.0]  # e^z overflows a double beyond Re z ~ 709.8


@pytest.mark.parametrize("order", [1, 2])
def test_phi_matches_its_series_in_high_precision(order):
    z = _phi_points()
    got = phi(z, order)
    ref = np.array([_phi_reference(complex(v), order) for v in z])
    rel = np.abs(got - ref) / np.abs(ref)
    worst = int(np.argmax(rel))
    assert rel[worst] <= PHI_RTOL, f"phi{order}({z[worst]}) off by {rel[worst]:.2e} relative"


def test_phi1_on_the_real_axis_matches_scipy_exprel():
    x = np.concatenate([-np.logspace(-12, 3, 61), np.logspace(-12, np.log10(700.0), 61)])
    ref = scipy.special.exprel(x)
    assert np.max(np.abs(phi1(x).real - ref) / ref) <= PHI_RTOL
    assert np.all(phi1(x).imag == 0)


def test_phi_at_zero_and_shapes():
    assert phi1(0.0) == 1.0 and phi2(0.0) == 0.5  # sum_j 0^j / (j + k)! = 1/k!
    assert phi1(np.zeros((2, 3))).shape == (2, 3)
    # phi2(z) = (phi1(z) - 1) / z: the two orders agree with each other's definition
    z = np.array([2.0 + 3.0j, -40.0 + 1.0j, 300.0j])
    assert np.allclose(phi2(z), (phi1(z) - 1) / z, rtol=1e-14, atol=0)
    with pytest.raises(AnalysisError, match="order must be 1 or 2, got 3"):
        phi(z, 3)


def test_callers_share_one_phi():
    from febeam.excitation import signals
    from febeam.frequency import theory

    assert signals.phi1 is phi1 and signals.phi2 is phi2
    x = np.array([0.01 + 0.02j, -3.0 + 10.0j])
    assert np.array_equal(theory.record_window(x.imag, x.real), np.abs(phi2(x)))


# --------------------------------------------------------------- exponential
def test_exp_scaled_is_the_product_with_the_exponential():
    t = np.linspace(0.0, 2.0, 9)
    v = np.cos(7.0 * t)
    for sign in (1, -1):
        ref = [math.exp(sign * 3.5 * (ti - 0.25)) * vi for ti, vi in zip(t, v)]
        assert np.allclose(exp_scaled(t, v, 3.5, sign=sign, origin=0.25), ref, rtol=1e-15, atol=0)
    # the factor broadcasts over the trailing axes of the record (time along axis 0)
    V = np.column_stack([v, 2 * v]).astype(complex)
    out = exp_scaled(t, V, 3.5)
    assert out.shape == (9, 2) and np.allclose(out[:, 1], [2 * math.exp(3.5 * ti) * vi for ti, vi in zip(t, v)],
                                               rtol=1e-15, atol=0)
    # T and its inverse undo each other
    assert np.allclose(exp_scaled(t, exp_scaled(t, v, 3.5, sign=-1), 3.5), v, rtol=1e-15, atol=1e-16)


def test_exp_scaled_refuses_overflow_and_names_the_argument():
    omega = 10.0  # e^(omega t) reaches the limit 700 at t = 70 s
    ok = np.linspace(0.0, 69.99, 7)
    assert np.all(np.isfinite(exp_scaled(ok, np.ones(7), omega)))
    long = np.linspace(0.0, 100.0, 11)
    with pytest.raises(AnalysisError, match=r"e\^\(omega_i t\) overflows") as info:
        exp_scaled(long, np.ones(11), omega)
    msg = str(info.value)
    assert "omega_i = 10 rad/s" in msg and "t = 70 s" in msg and "reaches 1000" in msg
    # a decay with a negative rate grows: refused too, under the caller's name for the argument
    with pytest.raises(AnalysisError, match=r"e\^\(-shift t\) overflows.*shift = -10 rad/s"):
        exp_scaled(long, np.ones(11), -omega, sign=-1, name="shift")
    assert EXP_LIMIT < math.log(np.finfo(float).max)
    with pytest.raises(AnalysisError, match="omega must be a finite rate"):
        exp_scaled(long, np.ones(11), math.nan, name="omega")
    with pytest.raises(AnalysisError, match="time along axis 0 with 11 samples"):
        exp_scaled(long, np.ones(5), 1.0)
    with pytest.raises(AnalysisError, match="sign must be"):
        exp_scaled(long, np.ones(11), 1.0, sign=2)


def test_exp_scaled_underflows_exactly_and_silently():
    t = np.array([0.0, 700.0, 740.0, 745.0, 746.0, 800.0])
    with np.errstate(under="raise"):  # the kernel itself must not warn about its underflow
        got = exp_scaled(t, np.full(t.size, 3.0), 1.0, sign=-1)
    ref = np.array([3.0 * math.exp(-ti) for ti in t])  # correctly rounded, subnormal, then 0
    assert np.array_equal(got, ref)
    assert 0 < got[2] < np.finfo(float).tiny and got[-1] == 0.0


def test_underflow_time_is_the_closed_form():
    omega = 50.0
    t = np.linspace(0.0, 20.0, 201)
    t_u = underflow_time(t, omega)
    assert t_u == pytest.approx(math.log(1e300) / omega, rel=1e-15)
    # on either side of t_u the factor is above / below the ratio
    assert math.exp(-omega * t_u * (1 - 1e-12)) > UNDERFLOW_RATIO > math.exp(-omega * t_u * (1 + 1e-12))
    assert underflow_time(t, omega, origin=2.0) == pytest.approx(2.0 + t_u, rel=1e-15)
    assert underflow_time(t[:100], omega) is None  # the record ends (9.9 s) before 13.8 s
    assert underflow_time(t, 0.0) is None and underflow_time(t, -omega) is None  # no decay
    assert underflow_time(t, -omega, sign=1) == pytest.approx(t_u, rel=1e-15)


# ------------------------------------------------------------------ timegrid
def test_uniform_spacing_of_closed_form_grids():
    t0, dt, n = uniform_spacing(np.linspace(0.5, 2.5, 2001))
    assert (t0, n) == (0.5, 2001) and dt == pytest.approx(1e-3, rel=1e-15)
    # a long grid built as k dt: only round-off separates it from uniform
    t0, dt, n = uniform_spacing(np.arange(200_001) * 1e-4)
    assert (t0, n) == (0.0, 200_001) and dt == pytest.approx(1e-4, rel=1e-14)


def test_uniform_spacing_tolerances():
    t = np.linspace(0.0, 1.0, 1001)  # dt = 1e-3 s
    jitter = t.copy()
    jitter[500] += 5e-9 * 1e-3  # 5e-9 dt: beyond GRID_TOL, well within RECORD_TOL
    assert 5e-9 > GRID_TOL
    with pytest.raises(AnalysisError, match=r"uniformly sampled.*sample 500 .* at most 1e-09 dt allowed.*time_grid"):
        uniform_spacing(jitter, hint="build it with time_grid")
    assert uniform_spacing(jitter, tol=RECORD_TOL)[2] == 1001
    jitter[500] += 2e-3 * 1e-3
    with pytest.raises(AnalysisError, match=r"sample 500 at t = 0\.500002 s is 0\.002 dt off"):
        uniform_spacing(jitter, tol=RECORD_TOL)


@pytest.mark.parametrize("bad, message", [
    (np.array([0.0]), "at least 2 sample times"),
    (np.zeros((3, 2)), "1-D array"),
    (np.array([0.0, np.nan, 2.0]), "finite"),
    (np.array([2.0, 1.0, 0.0]), "increasing"),
    (np.array([0.0, 0.1, 0.3]), "uniformly sampled"),
])
def test_uniform_spacing_rejects(bad, message):
    with pytest.raises(AnalysisError, match=message):
        uniform_spacing(bad)


def test_whole_steps():
    assert whole_steps(20.0, 1e-4) == 200_000
    assert whole_steps(0.3, 0.1) == 3  # 3 * 0.1 = 0.30000000000000004
    for duration, dt in [(0.35, 0.1), (1e-4, 1e-4), (20.0 + 1e-7, 1e-4)]:
        with pytest.raises(AnalysisError, match="whole number"):
            whole_steps(duration, dt)
    with pytest.raises(AnalysisError, match="dt"):
        whole_steps(1.0, 0.0)


def test_simulate_and_spectral_share_the_grid_check():
    from febeam.frequency.spectral import grid_spacing
    from febeam.numerics.timegrid import as_grid

    def _check_grid(t):  # what simulate does with an array grid
        return np.asarray(as_grid(t))

    t = np.linspace(0.0, 1.0, 101)
    assert np.array_equal(_check_grid(t), t[0] + uniform_spacing(t)[1] * np.arange(101))
    assert grid_spacing(t) == uniform_spacing(t)
    jitter = t.copy()
    jitter[50] += 1e-6 * 0.01  # 1e-6 dt: a recorded grid, not an arithmetic one
    assert grid_spacing(jitter)[2] == 101
    with pytest.raises(AnalysisError, match="uniformly sampled"):
        _check_grid(jitter)
