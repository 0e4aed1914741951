r"""Checks of uniform time grids: is ``t`` uniform, its spacing, and record lengths.

Two tolerances, both in units of the step dt, for the two kinds of grid
febeam receives:

* :data:`GRID_TOL` — grids built by arithmetic (``arange``, ``linspace``,
  :func:`febeam.transient.time_grid`): only round-off may separate them from
  :math:`t_0 + k\,\Delta t`;
* :data:`RECORD_TOL` — sample times of a measured or exported record (CSV
  columns printed to a few significant digits, clocks with jitter).

Every check also allows the round-off of representing the times
themselves, :data:`ROUNDOFF` times the largest |t|.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .. import _checks
from ..errors import AnalysisError

__all__ = ["GRID_TOL", "MAX_SAMPLES", "RECORD_TOL", "ROUNDOFF", "SAMPLES_PER_PERIOD", "UniformGrid", "as_grid",
           "check_sampling", "uniform_spacing", "whole_steps"]

#: Largest deviation of a sample time from the uniform grid, in units of dt, for grids built by arithmetic.
GRID_TOL = 1e-9
#: Largest deviation of a sample time from the uniform grid, in units of dt, for recorded sample times.
RECORD_TOL = 1e-3
#: Round-off allowance, relative to the largest |t|, added to either tolerance.
ROUNDOFF = 1e-12


def uniform_spacing(t: Any, *, tol: float = GRID_TOL, name: str = "t",
                    hint: str = "resample onto a uniform grid first") -> tuple[float, float, int]:
    r"""Check that ``t`` is a uniform, increasing time grid; return ``(t0, dt, n)``.

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times [s], n >= 2.
    tol : float
        Largest allowed deviation of a sample time from the uniform grid, in
        units of dt (:data:`GRID_TOL` or :data:`RECORD_TOL`).
    name : str
        Name of ``t`` in the caller's interface, for the error messages.
    hint : str
        What the error message tells the user to do about a non-uniform grid.

    Returns
    -------
    t0 : float
        First sample time [s].
    dt : float
        Sampling interval ``(t[-1] - t[0]) / (n - 1)`` [s].
    n : int
        Number of samples.

    Raises
    ------
    AnalysisError
        If ``t`` is not one-dimensional with n >= 2, not finite, not
        increasing, or a sample lies farther than ``tol * dt`` (plus
        round-off) from the uniform grid.

    Notes
    -----
    .. math:: \Delta t = \frac{t_{n-1} - t_0}{n - 1}, \qquad
              \max_k |t_k - (t_0 + k\,\Delta t)| \le \mathrm{tol}\,\Delta t
              + 10^{-12} \max_k |t_k|.
    """
    tol = _checks.positive("tol", tol, AnalysisError)
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or t.size < 2:
        raise AnalysisError(f"{name} must be a 1-D array of at least 2 sample times, got shape {t.shape}")
    if not all(np.isfinite(t[lo : lo + CHECK_CHUNK]).all() for lo in range(0, t.size, CHECK_CHUNK)):
        raise AnalysisError(f"{name} must be finite, got NaN or inf sample times")
    n = t.size
    dt = (t[-1] - t[0]) / (n - 1)
    if not dt > 0:
        raise AnalysisError(f"{name} must be increasing, got {name}[0] = {t[0]!r} and {name}[-1] = {t[-1]!r}")
    worst, dev = _worst_deviation(t, dt)
    if dev > tol * dt + ROUNDOFF * max(abs(t[0]), abs(t[-1])):
        lo, hi = _step_range(t)
        raise AnalysisError(
            f"{name} must be uniformly sampled: steps range from {lo:.6g} to {hi:.6g} s "
            f"(sample {worst} at {name} = {t[worst]:.6g} s is {dev / dt:.3g} dt off the uniform grid, "
            f"at most {tol:.3g} dt allowed); {hint}"
        )
    return float(t[0]), float(dt), n


#: Samples of ``t`` inspected at a time by the grid checks (a fixed working set on any record length).
CHECK_CHUNK = 1 << 18


def _worst_deviation(t: np.ndarray, dt: float) -> tuple[int, float]:
    """Index and size [s] of the largest ``|t_k - (t_0 + k dt)|``, in chunks of :data:`CHECK_CHUNK` samples."""
    worst, dev = 0, 0.0
    for lo in range(0, t.size, CHECK_CHUNK):
        d = np.abs(t[lo : lo + CHECK_CHUNK] - (t[0] + dt * np.arange(lo, min(lo + CHECK_CHUNK, t.size))))
        k = int(np.argmax(d))
        if d[k] > dev:
            worst, dev = lo + k, float(d[k])
    return worst, dev


def _step_range(t: np.ndarray) -> tuple[float, float]:
    """Smallest and largest step of ``t`` [s], in chunks."""
    lo, hi = np.inf, -np.inf
    for a in range(0, t.size - 1, CHECK_CHUNK):
        s = np.diff(t[a : a + CHECK_CHUNK + 1])
        lo, hi = min(lo, float(s.min())), max(hi, float(s.max()))
    return lo, hi


#: Most samples of a :class:`UniformGrid`: sample numbers up to 2**53 are exact in double precision, so
#: that ``t0 + dt k`` tells every sample apart (and ``len`` and numpy's indices hold them).
MAX_SAMPLES = 2**53


@dataclass(frozen=True)
class UniformGrid:
    r"""The uniform time grid :math:`t_k = t_0 + k\,\Delta t`, k = 0..n-1, described without its samples.

    A record of any length costs nothing until its times are asked for, a range at a time
    (:meth:`times`); ``np.asarray(grid)`` gives every sample.

    Attributes
    ----------
    t0 : float
        First sample time [s].
    dt : float
        Step [s], > 0.
    n : int
        Number of samples, >= 2.
    """

    t0: float
    dt: float
    n: int

    def __post_init__(self) -> None:
        # described, not sampled: nothing else checks these (a negative dt ran backwards in time, dt = 0 divided by 0)
        t0 = _checks.finite("UniformGrid t0", self.t0, AnalysisError)
        dt = _checks.positive("UniformGrid dt", self.dt, AnalysisError)
        n = _checks.count("UniformGrid n", self.n, 2, AnalysisError)
        if n > MAX_SAMPLES:
            raise AnalysisError(f"UniformGrid n must be at most 2**53 = {MAX_SAMPLES} samples (sample numbers exact "
                                f"in double precision), got {n}")
        object.__setattr__(self, "t0", t0)
        object.__setattr__(self, "dt", dt)
        object.__setattr__(self, "n", n)

    def __len__(self) -> int:
        return self.n

    def __getitem__(self, k: int) -> float:
        """Time [s] of sample ``k`` (an integer index; negative counts from the end)."""
        if isinstance(k, bool) or not isinstance(k, (int, np.integer)):
            raise AnalysisError(f"a UniformGrid is indexed by sample number; use .times(lo, hi, step) for ranges, "
                                f"got {k!r}")
        k = int(k) + (self.n if k < 0 else 0)
        if not 0 <= k < self.n:
            raise AnalysisError(f"sample {k} is outside the grid of {self.n} samples")
        return self.t0 + self.dt * k

    def times(self, lo: int = 0, hi: int | None = None, step: int = 1) -> np.ndarray:
        """Times [s] of the samples ``lo, lo + step, ... < hi`` (default: all): ``t0 + dt k``, made in place."""
        t = np.arange(lo, self.n if hi is None else hi, step, dtype=float)  # whole numbers: exact
        t *= self.dt
        t += self.t0
        return t

    def __array__(self, dtype: Any = None, copy: Any = None) -> np.ndarray:
        if copy is False:
            raise ValueError("a UniformGrid holds no samples to share: its times are made when asked for")
        t = self.times()
        return t if dtype is None else t.astype(dtype)

    @property
    def end(self) -> float:
        """Last sample time [s]."""
        return self.t0 + self.dt * (self.n - 1)

    def count_before(self, x: float, side: str = "left", lo: int = 0, hi: int | None = None, step: int = 1) -> int:
        """``np.searchsorted(self.times(lo, hi, step), x, side)`` without the times: how many lie below ``x``.

        ``side="right"`` also counts the samples equal to ``x``.  The times compared are those
        :meth:`times` returns, bit for bit.
        """
        n = len(range(lo, self.n if hi is None else hi, step))
        if not math.isfinite(x):
            return n if x > 0 else 0
        t0, dt = self.t0, self.dt

        def below(j: int) -> bool:
            tj = t0 + dt * (lo + step * j)
            return tj <= x if side == "right" else tj < x

        j = int(min(max(math.floor(((x - t0) / dt - lo) / step) + 1, 0), n))
        while j < n and below(j):
            j += 1
        while j > 0 and not below(j - 1):
            j -= 1
        return j


def as_grid(t: Any, *, tol: float = GRID_TOL, name: str = "t",
            hint: str = "build it with febeam.transient.time_grid") -> UniformGrid:
    """``t`` as a :class:`UniformGrid`: a grid passes through, an array is checked by :func:`uniform_spacing`.

    Parameters
    ----------
    t : UniformGrid or array_like, shape (n,)
        Sample times [s].
    tol, name, hint
        As in :func:`uniform_spacing`.

    Returns
    -------
    UniformGrid
        ``t0 + k dt`` with ``dt = (t[-1] - t[0]) / (n - 1)``.
    """
    if isinstance(t, UniformGrid):
        return t
    t0, dt, n = uniform_spacing(np.ravel(t), tol=tol, name=name, hint=hint)
    return UniformGrid(t0, dt, n)


def whole_steps(duration: float, dt: float, *, minimum: int = 2) -> int:
    r"""Number of steps dt in a record of length ``duration``, which must be a whole number.

    Parameters
    ----------
    duration : float
        Record length T [s], > 0.
    dt : float
        Sampling interval [s], > 0.
    minimum : int
        Smallest number of steps accepted.

    Returns
    -------
    int
        :math:`N = T / \Delta t` (samples at t = 0, dt, ..., T - dt).

    Raises
    ------
    AnalysisError
        If ``duration`` or ``dt`` is not positive, or T differs from
        :math:`N\Delta t` by more than :data:`GRID_TOL` dt (plus round-off),
        or N < ``minimum``.
    """
    duration = _checks.positive("duration", duration, AnalysisError)
    dt = _checks.positive("dt", dt, AnalysisError)
    n = int(round(duration / dt))
    if n < minimum or abs(n * dt - duration) > GRID_TOL * dt + ROUNDOFF * duration:
        raise AnalysisError(f"duration must be a whole number (>= {minimum}) of time steps dt = {dt:g} s, "
                            f"got {duration:g} s ({duration / dt:.9g} steps)")
    return n


#: Fewest samples per period of the highest drive frequency that febeam accepts (dt omega <= 2 pi / 8 = pi / 4):
#: coarser records misplace the peak of a burst response and alias its spectrum.
SAMPLES_PER_PERIOD = 8


def check_sampling(dt: float, omega: float, *, dt_name: str = "dt", omega_name: str = "omega0") -> None:
    r"""Refuse a sampling interval that gives fewer than :data:`SAMPLES_PER_PERIOD` samples per period of ``omega``.

    The one sampling rule of every command and analysis that records a drive at
    ``omega`` (a burst shorter than one step is refused by it too).

    Parameters
    ----------
    dt : float
        Sampling interval [s], > 0.
    omega : float
        Highest (or centre) drive frequency [rad/s], >= 0.
    dt_name, omega_name : str
        Names of the two in the caller's interface, for the message.

    Raises
    ------
    AnalysisError
        If :math:`\Delta t\,\omega > 2\pi / 8`.
    """
    if dt * omega > 2 * np.pi / SAMPLES_PER_PERIOD:
        raise AnalysisError(f"{dt_name} = {dt:g} s gives only {2 * np.pi / (dt * omega):.3g} samples per period of "
                            f"{omega_name} = {omega:g} rad/s (at least {SAMPLES_PER_PERIOD} needed); use {dt_name} "
                            f"<= {2 * np.pi / SAMPLES_PER_PERIOD / omega:.3g} s")
