"""The finite-record bound on Q_eff (theory.record_limit) against a brute-force DTFT of the ideal signals."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq, minimize_scalar

from febeam.frequency import qeff as Q
from febeam.frequency import theory as th
from febeam.errors import AnalysisError

WD, T, DT = 300.0, 10.0, 1e-3
TN = DT * np.arange(int(round(T / DT)))
# dropping the counter-rotating term in the closed forms costs ~1/(omega_d T) = 3e-4 here
COUNTER_ROTATING = 2e-3


def _dtft(z, w):
    return abs(np.sum(z * np.exp(-1j * w * TN)))


def _half_power_q(amplitude, centre):
    """Q = omega_p / (omega_+ - omega_-): peak by bounded search, edges by root finding of the half-power level."""
    peak = minimize_scalar(lambda w: -amplitude(w), bounds=(centre - 0.5 / T, centre + 0.5 / T), method="bounded",
                           options={"xatol": 1e-10})
    wp, level = peak.x, -peak.fun / math.sqrt(2)
    reach = 5.0 / T  # both edges lie within 3.5/T, before the first null (2 pi / T)
    lo = brentq(lambda w: amplitude(w) - level, wp - reach, wp, xtol=1e-12)
    hi = brentq(lambda w: amplitude(w) - level, wp, wp + reach, xtol=1e-12)
    return wp / (hi - lo)


def test_burst_bound_is_the_half_power_width_of_a_constant_amplitude_record():
    z = np.sin(WD * TN + 0.3)
    q = _half_power_q(lambda w: _dtft(z, w), WD)
    assert q == pytest.approx(float(th.record_limit(WD, T, "burst")), rel=COUNTER_ROTATING)
    assert th.record_limit_divisor("burst") == pytest.approx(4 * 1.39156, abs=1e-4)


def test_burst_divisor_is_four_sinc_half_power_points_to_the_last_bit():
    # the constant is derived at run time (Newton's iteration): against an independent bracketing root finder
    x_h = brentq(lambda x: math.sin(x) / x - 1 / math.sqrt(2), 0.5, 3.0, xtol=1e-15, rtol=8.9e-16)
    assert th.record_limit_divisor("burst") / 4 == pytest.approx(x_h, rel=1e-15)
    x = th.record_limit_divisor("burst") / 4
    assert abs(math.sin(x) / x - 1 / math.sqrt(2)) <= 2.3e-16


def test_sweep_bound_is_the_half_power_width_of_one_bin_per_driven_run():
    def bin_amplitude(w0):
        # undamped z driven from rest by sin(w0 t): closed form, and its limit at resonance
        if abs(w0 - WD) < 1e-9 * WD:
            z = (np.sin(WD * TN) - WD * TN * np.cos(WD * TN)) / (2 * WD**2)
        else:
            z = (np.sin(w0 * TN) - (w0 / WD) * np.sin(WD * TN)) / (WD**2 - w0**2)
        return _dtft(z, w0)

    q = _half_power_q(bin_amplitude, WD)
    assert q == pytest.approx(float(th.record_limit(WD, T, "sweep")), rel=COUNTER_ROTATING)
    assert th.record_limit_divisor("sweep") == pytest.approx(6.953, abs=1e-3)


def test_a_growing_or_decaying_free_record_is_wider_than_the_bound():
    # time reversal: e^{+s t} and e^{-s t} over [0, T] have the same |DTFT| shape, both wider than s = 0
    bound = float(th.record_limit(WD, T, "burst"))
    q = [_half_power_q(lambda w, z=np.exp(s * TN) * np.sin(WD * TN): _dtft(z, w), WD) for s in (-0.15, 0.15)]
    assert q[0] == pytest.approx(q[1], rel=1e-3)
    assert max(q) < 0.97 * bound


def test_record_limit_scales_with_omega_and_record_length_and_checks_input():
    assert th.record_limit([100.0, 200.0], [10.0, 5.0]) == pytest.approx([1000 / 5.5663, 1000 / 5.5663], rel=1e-4)
    with pytest.raises(AnalysisError, match="kind"):
        th.record_limit(100.0, 1.0, "impact")
    with pytest.raises(AnalysisError, match="duration"):
        th.record_limit(100.0, 0.0)


def test_a_curve_at_the_record_bound_is_flagged_not_resolved():
    # the DTFT of a free, undamped record: the peak is the record's sinc, Q_eff = omega_d T / 5.566
    z = np.sin(WD * TN)
    w = np.linspace(WD - 3.0, WD + 3.0, 601)
    a = np.array([_dtft(z, v) for v in w])
    with pytest.warns(Q.RecordLimitWarning, match="record-limited"):
        r = Q.half_power(w, a, record_length=T)
    assert not r.resolved and r.record_limit == pytest.approx(float(th.record_limit(r.omega_peak, T)))
    assert r.q_eff == pytest.approx(r.record_limit, rel=0.01)
    # the same curve read as a sweep's: above that bound too
    with pytest.warns(Q.RecordLimitWarning):
        assert not Q.half_power(w, a, record_length=T, record_kind="sweep").resolved
