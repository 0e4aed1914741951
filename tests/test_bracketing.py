"""Bracketing root and minimum finders (numerics.bracketing) against closed forms and scipy.optimize."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq, minimize_scalar

from febeam.errors import AnalysisError, ConvergenceError
from febeam.frequency import theory as th
from febeam.numerics.bracketing import EPS, bracketed_minimum, bracketed_root


def _counted(f):
    calls = []

    def g(x):
        calls.append(x)
        return f(x)
    return g, calls


ROOTS = [  # f, bracket, the root in closed form
    (lambda x: x * x - 2.0, (0.0, 2.0), math.sqrt(2.0)),
    (lambda x: x**3 - 2.0, (0.0, 5.0), 2.0 ** (1.0 / 3.0)),
    (lambda x: (x - 1.0) * (x - 2.0) * (x - 3.0), (1.5, 2.7), 2.0),  # a polynomial with known roots
    (lambda x: x**4 - 10.0 * x**2 + 9.0, (2.0, 10.0), 3.0),  # (x^2 - 1)(x^2 - 9)
    (lambda x: math.exp(x) - 1e6, (0.0, 100.0), math.log(1e6)),  # a very uneven bracket
    (lambda x: math.tan(x) - 1.0, (0.0, 1.5), math.pi / 4),
    (lambda x: (x - 1.0) ** 5, (0.0, 5.0), 1.0),  # a flat (quintuple) root: interpolation stalls, bisection steps in
    (lambda x: math.copysign(1.0, x - 0.3), (0.0, 1.0), 0.3),  # a jump: only the sign change is located
    (lambda x: 1e-30 * math.atan(x - 1e-3), (-5.0, 5.0), 1e-3),  # tiny values of f
]


@pytest.mark.parametrize("f, bracket, root", ROOTS)
def test_root_within_its_stated_tolerance_of_the_closed_form(f, bracket, root):
    g, calls = _counted(f)
    x = bracketed_root(g, *bracket)
    assert abs(x - root) <= 2 * (1e-14 + 4 * EPS * abs(root))  # the documented bound, default xtol and rtol
    assert len(calls) <= 2 + 3 * math.ceil(math.log2((bracket[1] - bracket[0]) / 1e-14))


def test_sinc_half_power_point():
    # sin x / x = 1/sqrt 2 at x_h = 1.39156 (the burst bound's constant): against theory's own Newton iteration
    x = bracketed_root(lambda x: math.sin(x) / x - 1 / math.sqrt(2), 0.5, 3.0)
    assert x == pytest.approx(1.39156, abs=5e-6)
    assert x == pytest.approx(th.record_limit_divisor("burst") / 4, rel=1e-14)


def test_root_converges_about_as_fast_as_brent():
    g, calls = _counted(lambda x: math.cos(x) - x)
    x = bracketed_root(g, 0.0, 1.0)
    assert x == pytest.approx(brentq(lambda x: math.cos(x) - x, 0.0, 1.0, xtol=1e-15, rtol=8.9e-16), abs=3e-14)
    assert len(calls) <= 10  # superlinear: bisection would need ~47


def test_root_tolerances_are_honoured():
    root = math.sqrt(2.0)
    for xtol in (1e-3, 1e-6, 1e-10):
        assert abs(bracketed_root(lambda x: x * x - 2.0, 0.0, 2.0, xtol=xtol) - root) <= 2 * (xtol + 4 * EPS * root)
    x = bracketed_root(lambda x: x * x - 2.0, 0.0, 2.0, xtol=0.0, rtol=1e-6)
    assert abs(x - root) <= 2e-6 * root


def test_root_at_an_end_or_met_exactly():
    assert bracketed_root(lambda x: x - 1.0, 1.0, 2.0) == 1.0
    assert bracketed_root(lambda x: x - 2.0, 1.0, 2.0) == 2.0
    assert bracketed_root(lambda x: x, -1.0, 1.0) == 0.0  # the first bisection lands on it


def test_root_bad_input_is_named():
    with pytest.raises(AnalysisError, match="same sign"):
        bracketed_root(lambda x: x * x + 1.0, -1.0, 1.0)
    with pytest.raises(AnalysisError, match="a < b"):
        bracketed_root(lambda x: x, 1.0, -1.0)
    with pytest.raises(AnalysisError, match="a < b"):
        bracketed_root(lambda x: x, 0.0, math.inf)
    with pytest.raises(AnalysisError, match="finite"):
        bracketed_root(lambda x: math.nan if x > 0.5 else x - 0.7, 0.0, 1.0)
    with pytest.raises(AnalysisError, match="rtol"):
        bracketed_root(lambda x: x, -1.0, 2.0, rtol=1e-17)
    with pytest.raises(AnalysisError, match="xtol"):
        bracketed_root(lambda x: x, -1.0, 2.0, xtol=-1.0)
    with pytest.raises(AnalysisError, match="maxiter"):
        bracketed_root(lambda x: x, -1.0, 2.0, maxiter=0)
    with pytest.raises(ConvergenceError, match="3 evaluations"):
        bracketed_root(lambda x: math.cos(x) - x, 0.0, 1.0, maxiter=3)


MINIMA = [  # f, bracket, the minimiser in closed form
    (math.cos, (2.0, 4.0), math.pi),
    (lambda x: (x - 0.7) ** 2 + 3.0, (0.0, 6.0), 0.7),
    (lambda x: x * math.log(x), (1e-6, 1.0), 1 / math.e),
    (lambda x: x**4 - 8.0 * x, (0.0, 3.0), 2.0 ** (1.0 / 3.0)),  # f' = 4x^3 - 8
    (lambda x: abs(x - 0.3), (0.0, 1.0), 0.3),  # a kink: the golden-section steps alone
    (lambda x: x, (0.0, 1.0), 0.0),  # monotonic: the end
]


@pytest.mark.parametrize("f, bracket, xmin", MINIMA)
def test_minimum_within_its_stated_tolerance_of_the_closed_form(f, bracket, xmin):
    g, calls = _counted(f)
    x, fx = bracketed_minimum(g, *bracket, xtol=1e-8)
    assert abs(x - xmin) <= 2 * (1e-8 + 1e-10 * abs(xmin))
    assert fx == f(x)
    assert len(calls) <= 2 + math.ceil(math.log((bracket[1] - bracket[0]) / 1e-8) / 0.48)  # golden-section pace


def test_minimum_of_a_smooth_function_is_superlinear():
    g, calls = _counted(lambda x: (x - 0.7) ** 2 + 3.0)
    bracketed_minimum(g, 0.0, 6.0)
    assert len(calls) <= 10  # the parabola is exact: golden section alone would need ~42


def test_minimum_bad_input_is_named():
    with pytest.raises(AnalysisError, match="a < b"):
        bracketed_minimum(math.cos, 4.0, 2.0)
    with pytest.raises(AnalysisError, match="finite"):
        bracketed_minimum(lambda x: math.inf, 0.0, 1.0)
    with pytest.raises(ConvergenceError, match="2 evaluations"):
        bracketed_minimum(math.cos, 2.0, 4.0, maxiter=2)


# ------------------------------------------------------------ theory's uses of them
def _half_width_reference(s):
    """u_h(s) by scipy's brentq, as theory computed it before (tightest tolerances)."""
    level = float(th.record_window(0.0, s)) / math.sqrt(2)
    hi = max(4.0, 2.0 * abs(s) + 4.0)
    while float(th.record_window(hi, s)) > level:
        hi *= 2.0
    return brentq(lambda u: float(th.record_window(u, s)) - level, 1e-9, hi, xtol=1e-15, rtol=8.9e-16)


@pytest.mark.parametrize("s", [0.0, 2.1466782, -3.0, 5.0, 40.0, -40.0, -400.0, 600.0])
def test_record_half_width_matches_brentq(s):
    assert th.record_half_width(s) == pytest.approx(_half_width_reference(s), rel=1e-12, abs=1e-12)


def test_record_half_width_documented_constants():
    assert th.record_half_width(0.0) == pytest.approx(3.4767, abs=5e-5)
    assert th.record_limit_divisor("burst") == pytest.approx(5.5662, abs=5e-5)
    assert th.record_limit_divisor("sweep") == pytest.approx(6.9533, abs=5e-5)
    assert th.record_half_width(2.147) == pytest.approx(3.177, abs=5e-4)
    # its level: the window at u_h is 1/sqrt 2 of the peak to round-off
    u = th.record_half_width(0.0)
    assert float(th.record_window(u, 0.0)) * math.sqrt(2) == pytest.approx(float(th.record_window(0.0, 0.0)), rel=1e-14)


def test_record_limit_excess_matches_scipy_minimize_scalar():
    best = minimize_scalar(th.record_half_width, bounds=(0.0, 6.0), method="bounded", options={"xatol": 1e-8})
    assert best.x == pytest.approx(2.1467, abs=1e-4)
    assert th.record_limit_excess("sweep") == pytest.approx(th.record_half_width(0.0) / best.fun, rel=1e-12)
    assert th.record_limit_excess("sweep") == pytest.approx(1.094, abs=5e-4)
    # the minimum found is a minimum of the curve sampled finely around it
    s = np.linspace(2.0, 2.3, 301)
    assert th.record_half_width(0.0) / th.record_limit_excess("sweep") <= min(th.record_half_width(float(v)) for v in s)
