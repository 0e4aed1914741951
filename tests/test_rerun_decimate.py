"""The samples a recording keeps of a long series (rerun_log._decimate), against brute-force references."""

import numpy as np
import pytest

from febeam.errors import AnalysisError
from febeam.viz.rerun_log import Trace, _decimate, write_recording


def _spans(t, columns, lo=None, hi=None):
    """Span of each sample, one span at a time: span k is [lo + k w, lo + (k + 1) w), the last one closed."""
    lo = t.min() if lo is None else lo
    hi = t.max() if hi is None else hi
    w = (hi - lo) / columns
    out = np.full(len(t), -1)
    for k in range(columns):
        out[(t >= lo + k * w) & ((t < lo + (k + 1) * w) | (k == columns - 1))] = k
    assert np.all(out >= 0)
    return out


def _drawn(t, y, keep):
    """The line through the kept samples, read at every sample time (straight segments, as the viewer draws)."""
    return np.interp(t, t[keep], y[keep])


def _burst_then_rest(n=20_000, seed=0):
    """A burst, then rest at zero, a plateau at 0.25 and a stretch of rounded noise (ties, repeated extremes)."""
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, 20.0, n)
    y = np.where(t < 4.0, np.sin(2 * np.pi * 3.1 * t) * np.exp(0.2 * t), 0.0)
    y[(t > 9.0) & (t < 11.0)] = 0.25
    noisy = (t > 12.0) & (t < 12.2)
    y[noisy] = np.round(rng.normal(size=noisy.sum()), 1)
    return t, y


def test_every_extreme_of_every_span_is_drawn():
    t, y = _burst_then_rest()
    for max_samples in (400, 2_000, 8_001):
        keep = _decimate(t, y, max_samples)
        assert len(keep) <= max_samples
        assert np.all(np.diff(keep) > 0) and keep[0] == 0 and keep[-1] == len(t) - 1
        assert y[keep].max() == y.max() and y[keep].min() == y.min()
        span, line = _spans(t, max_samples // 4), _drawn(t, y, keep)
        for k in range(max_samples // 4):
            inside = span == k
            assert line[inside].max() == y[inside].max() and line[inside].min() == y[inside].min(), k


def test_a_short_series_only_loses_samples_inside_runs_and_draws_the_same_line():
    t, y = _burst_then_rest(5_000)
    keep = _decimate(t, y, 10_000)
    np.testing.assert_array_equal(_drawn(t, y, keep), y)  # exactly the same line
    inner = [i for i in range(1, len(y) - 1) if y[i - 1] == y[i] == y[i + 1]]
    assert len(keep) == len(y) - len(inner) and not set(inner) & set(keep.tolist())
    assert len(keep) < 0.22 * len(y)  # the burst is 20 % of the record; each rest costs two samples


def test_non_finite_values_keep_the_bound_and_their_gaps():
    # the known defect: every nan was kept on top of the 4 per span, so a gappy series exceeded max_samples
    rng = np.random.default_rng(3)
    t = np.sort(rng.uniform(0.0, 10.0, 30_000))
    t[0], t[-1] = 0.0, 10.0
    y = rng.normal(size=t.size)
    bad = rng.random(t.size) < 0.2
    bad[[0, -1]] = False
    y[bad] = np.where(rng.random(bad.sum()) < 0.5, np.nan, np.inf)
    for max_samples in (500, 5_000):
        keep = _decimate(t, y, max_samples)
        assert len(keep) <= max_samples and np.all(np.diff(keep) > 0)
        columns = max_samples // 5
        span = _spans(t, columns)
        for k in range(columns):
            inside = span == k
            kept = np.zeros(t.size, dtype=bool)
            kept[keep] = True
            finite = inside & np.isfinite(y)
            assert y[kept & finite].max() == y[finite].max() and y[kept & finite].min() == y[finite].min()
            assert (kept & inside & ~np.isfinite(y)).any() == (inside & ~np.isfinite(y)).any()  # the gap stays


def test_times_out_of_order_keep_the_same_samples():
    t, y = _burst_then_rest(8_000, seed=1)
    perm = np.random.default_rng(2).permutation(len(t))
    ordered = _decimate(t, y, 1_000)
    shuffled = _decimate(t[perm], y[perm], 1_000)
    assert len(shuffled) == len(ordered)
    np.testing.assert_array_equal(t[perm][shuffled], t[ordered])  # in time order
    np.testing.assert_array_equal(y[perm][shuffled], y[ordered])


def test_none_keeps_all():
    t, y = _burst_then_rest(3_000)
    np.testing.assert_array_equal(_decimate(t, y, None), np.arange(3_000))


@pytest.mark.parametrize("bad", [4, 0, -3, 2.5, "1000", True])
def test_bad_max_samples(tmp_path, bad):
    t = np.linspace(0.0, 1.0, 100)
    with pytest.raises(AnalysisError, match="max_samples must be a whole number >= 5"):
        write_recording(tmp_path / "x.rrd", traces=[Trace(0.0, t, np.sin(t), np.cos(t))], max_samples=bad)


def test_non_finite_times_are_refused():
    t = np.linspace(0.0, 1.0, 10)
    t[4] = np.nan
    with pytest.raises(AnalysisError, match="t must hold finite times"):
        Trace(0.0, t, np.zeros(10), np.zeros(10))
