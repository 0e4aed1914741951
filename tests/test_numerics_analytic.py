"""The analytic signal on numpy.fft against scipy.signal.hilbert and against closed forms."""

import numpy as np
import pytest
from scipy.signal import hilbert

from febeam.errors import AnalysisError
from febeam.numerics.analytic import analytic_signal, hilbert_envelope


@pytest.mark.parametrize("n", [1, 2, 3, 8, 9, 1000, 1001])
def test_matches_scipy_signal_hilbert(n):
    rng = np.random.default_rng(n)
    x = rng.standard_normal(n)
    ref = hilbert(x)
    assert np.max(np.abs(analytic_signal(x) - ref)) <= 1e-14 * max(1.0, np.max(np.abs(ref)))
    assert np.allclose(hilbert_envelope(x), np.abs(ref), rtol=0, atol=1e-14 * max(1.0, np.max(np.abs(ref))))


def test_along_the_last_axis_of_a_stack():
    x = np.random.default_rng(1).standard_normal((3, 64))
    assert np.max(np.abs(analytic_signal(x) - hilbert(x, axis=-1))) < 1e-14


def test_cosine_on_whole_periods_gives_exp_i():
    # cos(w t) over whole periods: analytic signal e^(i w t) exactly, envelope 1
    n, k = 512, 7
    t = np.arange(n)
    a = analytic_signal(np.cos(2 * np.pi * k * t / n))
    assert np.max(np.abs(a - np.exp(2j * np.pi * k * t / n))) < 1e-13
    assert np.max(np.abs(hilbert_envelope(3.0 * np.sin(2 * np.pi * k * t / n)) - 3.0)) < 1e-13


def test_refuses_complex_and_empty_records():
    with pytest.raises(AnalysisError, match="real record"):
        analytic_signal(np.ones(4, dtype=complex))
    with pytest.raises(AnalysisError, match="at least one sample"):
        analytic_signal(np.array([]))
