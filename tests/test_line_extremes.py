"""The per-column reduction of long lines against a brute-force per-column min/max written here."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from febeam.errors import AnalysisError
from febeam.viz.line_extremes import column_extremes


def _brute_force_columns(x, y, columns):
    """For each column k = floor((x - x0) / (x1 - x0) * columns) (x1 in the last): (first, last, min y, max y)."""
    span = float(x[-1] - x[0])
    out = {}
    for i in range(len(x)):
        k = 0 if span == 0 else min(math.floor((float(x[i]) - float(x[0])) / span * columns), columns - 1)
        if k not in out:
            out[k] = [i, i, y[i], y[i]]
        else:
            out[k][1] = i
            out[k][2] = min(out[k][2], y[i])
            out[k][3] = max(out[k][3], y[i])
    return out


def _check(x, y, columns):
    keep = column_extremes(x, y, columns)
    assert np.all(np.diff(keep) > 0)
    assert len(keep) <= 4 * columns
    assert keep[0] == 0 and keep[-1] == len(x) - 1  # the endpoints
    assert y[keep].max() == y.max() and y[keep].min() == y.min()  # the global extremes
    kept = set(keep.tolist())
    for first, last, lo, hi in _brute_force_columns(x, y, columns).values():
        assert first in kept and last in kept
        inside = [i for i in keep if first <= i <= last]
        assert min(y[inside]) == lo and max(y[inside]) == hi  # every column keeps its min and max
    return keep


def test_a_decaying_oscillation_keeps_every_column_extreme():
    t = np.arange(0.0, 10.0, 1e-4)  # 1e5 samples, 87 Hz: 25 periods per 1000-column pixel
    x = 1e-3 * np.exp(-0.4 * t) * np.sin(549.2 * t + 0.3)
    keep = _check(t, x, 1000)
    assert len(keep) <= 4000
    # the reduced line still reaches the envelope of every column: within one column's decay of e^(-0.4 t)
    col = np.minimum((t[keep] / t[-1] * 1000).astype(int), 999)
    peak = np.array([np.abs(x[keep][col == k]).max() for k in range(1000)])
    centre = (np.arange(1000) + 0.5) * t[-1] / 1000
    np.testing.assert_allclose(peak, 1e-3 * np.exp(-0.4 * centre), rtol=2e-3)


@settings(max_examples=200, deadline=None)
@given(n=st.integers(5, 400), columns=st.integers(1, 60), seed=st.integers(0, 2**32 - 1),
       uneven=st.booleans())
def test_random_lines_against_the_brute_force(n, columns, seed, uneven):
    rng = np.random.default_rng(seed)
    x = np.cumsum(rng.exponential(size=n)) if uneven else np.arange(n) * 0.25
    y = rng.integers(-3, 4, size=n).astype(float)  # many ties: the first occurrence of an extreme is kept
    _check(x, y, columns)


def test_short_lines_turning_lines_and_gaps():
    assert np.array_equal(column_extremes([0, 1, 2], [5, 1, 7], 1), [0, 1, 2])
    x = np.array([0.0, 2.0, 1.0, 3.0, 4.0, 5.0])  # turns back in x: nothing is dropped
    assert np.array_equal(column_extremes(x, np.zeros(6), 1), np.arange(6))
    t = np.linspace(0, 1, 1001)
    y = np.sin(40 * t)
    y[500] = np.nan  # a gap in the line stays a gap
    keep = column_extremes(t, y, 10)
    assert 500 in keep and np.nanmax(y[keep]) == np.nanmax(y) and np.nanmin(y[keep]) == np.nanmin(y)
    assert len(column_extremes(np.zeros(50), np.arange(50.0), 7)) == 2  # one x: one column, first = min, last = max


def test_bad_arguments_are_named():
    with pytest.raises(AnalysisError, match="columns"):
        column_extremes(np.arange(10.0), np.arange(10.0), 0)
    with pytest.raises(AnalysisError, match="equal length"):
        column_extremes(np.arange(10.0), np.arange(9.0), 3)
