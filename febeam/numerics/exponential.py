r"""A record times :math:`e^{\pm\Omega t}`, with one overflow and underflow policy.

The paper's operator and its inverse (section 2.2) act on sampled records as

.. math:: x(t) = T_\Omega[z](t) = e^{-\Omega t} z(t), \qquad
          z(t) = T_\Omega^{-1}[x](t) = e^{\Omega t} x(t).

:func:`exp_scaled` is the one place febeam forms such a product.  Its policy:

* **overflow is refused**: when the exponent :math:`\pm\Omega (t - t_0)`
  exceeds :data:`EXP_LIMIT` anywhere on the record, it raises
  :class:`~febeam.errors.AnalysisError` naming the argument, its value and
  the longest record it allows (a product with ``inf`` would only show up
  later as an inf or NaN far from its cause);
* **underflow is exact**: a negative exponent gives the correctly rounded
  values, which reach subnormal numbers and then 0 on long records
  (no warning); :func:`underflow_time` says from when a caller should
  report them as underflowed (e^(...) below :data:`UNDERFLOW_RATIO`).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..errors import AnalysisError

__all__ = ["EXP_LIMIT", "UNDERFLOW_RATIO", "exp_on_grid", "exp_scaled", "underflow_time"]

#: Largest exponent accepted by :func:`exp_scaled`: e^700 = 1.0e304, a margin of 4 decades below the
#: largest double (e^709.78) for the factor the exponential multiplies.
EXP_LIMIT = 700.0

#: e^(-Omega t) below which a decayed signal is reported as underflowed: x = e^(-Omega t) z with a
#: z of order 1e-4 m reaches the smallest normal double (2.2e-308) there.
UNDERFLOW_RATIO = 1e-300


def _sign(sign: int) -> int:
    if sign not in (1, -1):
        raise AnalysisError(f"sign must be +1 or -1, got {sign!r}")
    return sign


def exp_scaled(t: Any, values: Any, omega: float, *, sign: int = 1, origin: float = 0.0,
               name: str = "omega_i") -> np.ndarray:
    r"""``e^{sign omega (t - origin)} * values``, time along axis 0.

    Parameters
    ----------
    t : array_like, shape (n_t,)
        Sample times [s] (any shape; the leading axes of ``values`` match it).
    values : array_like, shape (n_t, ...)
        The record (any unit, real or complex); the factor broadcasts over
        its trailing axes.
    omega : float
        Exponent rate :math:`\Omega` [rad/s].
    sign : {1, -1}
        +1 for :math:`T_\Omega^{-1}` (z = e^(Omega t) x), -1 for
        :math:`T_\Omega` (x = e^(-Omega t) z).
    origin : float
        Time t0 [s] at which the factor is 1.
    name : str
        Name of ``omega`` in the caller's interface, for the error message.

    Returns
    -------
    ndarray, shape of ``values``
        The scaled record (a new array); underflowed entries hold their
        correctly rounded values (subnormal or 0).

    Raises
    ------
    AnalysisError
        If ``values`` does not have ``n_t`` rows, or if the exponent exceeds
        :data:`EXP_LIMIT` on the record (``e^(...)`` would overflow).

    Notes
    -----
    .. math:: y(t) = e^{s \Omega (t - t_0)}\, v(t), \qquad s = \pm 1,
              \qquad s \Omega (t - t_0) \le 700 \text{ required.}
    """
    sign = _sign(sign)
    t = np.asarray(t, dtype=float)
    v = np.asarray(values)
    if v.shape[:t.ndim] != t.shape:
        raise AnalysisError(f"values must have time along axis 0 with {t.size} samples, got shape {v.shape}")
    omega = float(omega)
    if not math.isfinite(omega):
        raise AnalysisError(f"{name} must be a finite rate [rad/s], got {omega!r}")
    rate = sign * omega
    arg = rate * (t - origin)
    if arg.size:
        k = np.unravel_index(int(np.argmax(arg)), arg.shape)
        if not arg[k] <= EXP_LIMIT:
            e = f"e^({'' if sign > 0 else '-'}{name} t)"
            end = origin + EXP_LIMIT / rate
            raise AnalysisError(
                f"{e} overflows: {'' if sign > 0 else '-'}{name} * t reaches {arg[k]:.4g} at t = {t[k]:.6g} s "
                f"(at most {EXP_LIMIT:g} allowed); with {name} = {omega:g} rad/s the record must end by "
                f"t = {end:.4g} s: shorten the record or work in the transformed frame"
            )
    with np.errstate(under="ignore"):
        return np.exp(arg).reshape(t.shape + (1,) * (v.ndim - t.ndim)) * v


def underflow_time(t: Any, omega: float, *, sign: int = -1, origin: float = 0.0) -> float | None:
    r"""Time after which ``e^{sign omega (t - origin)}`` < :data:`UNDERFLOW_RATIO`.

    Parameters
    ----------
    t : array_like, shape (n_t,)
        Sample times [s] of the record.
    omega : float
        Exponent rate :math:`\Omega` [rad/s].
    sign : {1, -1}
        As in :func:`exp_scaled` (default -1: the decay :math:`T_\Omega`).
    origin : float
        Time t0 [s] at which the factor is 1.

    Returns
    -------
    float or None
        :math:`t_u = t_0 + \ln(\text{UNDERFLOW\_RATIO}) / (s\Omega)` [s], or
        None when the factor does not decay or stays above the ratio up to
        the end of the record.
    """
    rate = _sign(sign) * float(omega)
    t = np.asarray(t, dtype=float)
    if rate >= 0 or t.size == 0:
        return None
    t_u = origin + math.log(UNDERFLOW_RATIO) / rate
    return t_u if t_u < float(np.max(t)) else None


#: Samples per row of :func:`exp_on_grid`'s decomposition n = GRID_ROW q + i.
GRID_ROW = 256
#: Samples formed per pass of :func:`exp_on_grid` (its index arrays are a fixed working set).
GRID_CHUNK = 1 << 16


def exp_on_grid(s: Any, t0: float, dt: float, lo: int, hi: int, step: int = 1) -> np.ndarray:
    r""":math:`e^{s_k (t_0 + n\,\Delta t)}` for the samples ``n = lo, lo + step, ... < hi`` of a uniform grid.

    Parameters
    ----------
    s : array_like, complex, shape (n_s,)
        Exponents [1/s].
    t0, dt : float
        First time [s] and step [s] of the grid.
    lo, hi, step : int
        Sample range and stride.

    Returns
    -------
    ndarray, complex, shape (n_s, len(range(lo, hi, step)))

    Notes
    -----
    With :math:`n = 256 q + i`, :math:`0 \le i < 256`,
    :math:`e^{s t_n} = e^{s (t_0 + 256 q \Delta t)}\, e^{s i \Delta t}`: two exponentials evaluated
    directly and one product (a few ulp of the result, besides the round-off eps |s t| of the phase
    that sampling the times carries too; no accumulation), ~30 times fewer complex exponentials
    than sample by sample.  The factors depend on n only, so a sample has the same value whatever
    the range and stride it is asked with.  Overflows to inf where :math:`e^{s t}` does.
    """
    s = np.atleast_1d(np.asarray(s, dtype=complex))
    n = len(range(lo, hi, step))
    out = np.empty((s.size, n), dtype=complex)
    if n <= 0:
        return out
    with np.errstate(over="ignore", invalid="ignore"):
        table = np.exp(np.multiply.outer(s, dt * np.arange(GRID_ROW)))  # (n_s, GRID_ROW)
        if step == 1:  # whole rows: one broadcast product, then the range
            q0, q1 = lo // GRID_ROW, (hi - 1) // GRID_ROW + 1
            first = np.exp(np.multiply.outer(s, t0 + dt * (GRID_ROW * np.arange(q0, q1))))
            full = (first[:, :, None] * table[:, None, :]).reshape(s.size, -1)
            return full[:, lo - GRID_ROW * q0 : hi - GRID_ROW * q0]
        for j in range(0, n, GRID_CHUNK):
            q, i = np.divmod(lo + step * np.arange(j, min(j + GRID_CHUNK, n)), GRID_ROW)
            rows = np.arange(q[0], q[-1] + 1)
            first = np.exp(np.multiply.outer(s, t0 + dt * (GRID_ROW * rows)))  # (n_s, rows)
            np.multiply(first[:, q - q[0]], table[:, i], out=out[:, j : j + len(q)])
    return out
