"""Reduce a long line to the samples a pixel column can show: per column its first, last, lowest and highest.

A line of n samples drawn over c pixel columns (n >> c) looks the same when
each column keeps only four of its samples: the first and the last (which
draw the segments joining it to its neighbours) and the minimum and the
maximum (which set the vertical stroke inside it).  This is the M4
aggregation of Jugel et al. (2014, Proc. VLDB Endow. 7(10) 797-808); every
extreme survives, so an oscillation keeps its true envelope, unlike a strided
subsample which can miss the peaks.  The figures (:mod:`febeam.viz.figures`)
draw long records through it; the Rerun viewer does the same at display time
(``aggregation_policy="MinMax"``, :func:`febeam.viz.rerun_log.log_series`).
"""

from __future__ import annotations

import numpy as np

from ..errors import AnalysisError


def column_extremes(x, y, columns: int) -> np.ndarray:
    """Indices of the samples that draw the line (x, y) over ``columns`` equal columns of the x range.

    Parameters
    ----------
    x : array_like, shape (n,)
        Abscissae, non-decreasing and finite (e.g. times [s]); column k holds
        the samples with ``floor((x - x[0]) / (x[-1] - x[0]) * columns) = k``
        (the last sample in the last column).
    y : array_like, shape (n,)
        Ordinates (any unit).  Non-finite samples are all kept (they break
        the line where they are).
    columns : int
        Number of columns, >= 1 (at least the pixel width of the drawn line).

    Returns
    -------
    ndarray of int, shape (m,)
        Increasing indices into ``x`` and ``y``, m <= 4 ``columns`` plus the
        non-finite samples: in each column the first and last sample and the
        first occurrence of its minimum and of its maximum.  The record's
        endpoints and its global extremes are among them.  All indices when
        ``x`` is not non-decreasing and finite (a curve that turns back in x
        has no per-column envelope).
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    if x.ndim != 1 or y.shape != x.shape:
        raise AnalysisError(f"x and y must be 1-D of equal length, got shapes {x.shape} and {y.shape}")
    if int(columns) != columns or columns < 1:
        raise AnalysisError(f"columns must be a whole number >= 1, got {columns!r}")
    n = len(x)
    if n <= 4 or not np.all(np.isfinite(x)) or np.any(np.diff(x) < 0):
        return np.arange(n)
    span = x[-1] - x[0]
    col = np.zeros(n, dtype=np.intp) if span == 0 else np.minimum(((x - x[0]) / span * columns).astype(np.intp),
                                                                  int(columns) - 1)
    starts = np.flatnonzero(np.diff(col, prepend=-1))  # col is non-decreasing: each column is one run
    ends = np.append(starts[1:], n) - 1
    seg = np.repeat(np.arange(len(starts)), np.diff(np.append(starts, n)))
    finite = np.isfinite(y)
    keep = [starts, ends, np.flatnonzero(~finite)]
    if finite.any():
        with np.errstate(invalid="ignore"):  # a column of only nan reduces to nan and matches nothing
            for reduce in (np.fmin, np.fmax):
                hit = np.flatnonzero(y == reduce.reduceat(y, starts)[seg])
                keep.append(hit[np.diff(seg[hit], prepend=-1) != 0])  # first hit of each column
    kept = np.zeros(n, dtype=bool)  # sorted and unique, in O(n) (np.unique sorts: 8 ms for a 2e5-sample record)
    kept[np.concatenate(keep)] = True
    return np.flatnonzero(kept)
