"""Effective quality factor of an amplitude-frequency curve.

``Q_eff = omega_p / delta_omega`` (eq. 2-5), with ``delta_omega`` the width of
the curve at ``1/sqrt(2)`` of its peak *amplitude* (not power).  Two
estimators, one result type:

* :func:`half_power` — read the peak and the two band edges off the sampled
  curve: a parabola through the three samples at the peak, band edges
  interpolated linearly between the samples that bracket the level;
* :func:`parametric` — fit a single-mode model
  ``|H| = A / |omega_n^2 - omega^2 + 2 i zeta omega_n omega|`` to the samples
  around the peak and take the model's exact half-power band.  It needs only a
  few samples across the peak, so it keeps working when the band is narrower
  than a few grid steps.  It describes damping-limited curves; a curve limited
  by the record length (Q_eff at omega_i = omega_i*) has a different, sinc-like
  shape, for which the half-power reading on a fine grid is the right estimate.

Bad data raise :class:`~febeam.errors.AnalysisError` (a peak on the grid
boundary, a band edge outside the data, too few samples to fit); a band that
holds fewer than ``min_points`` samples gives a :class:`ResolutionWarning`
and ``resolved=False``; a single-mode fit that does not describe the curve
(residual above ``max_residual``, or a record-limited curve) gives a
:class:`FitWarning` and ``resolved=False``; a Q_eff at or above the
finite-record bound of the record it came from
(:func:`febeam.frequency.theory.record_limit`, within ``RECORD_LIMIT_MARGIN``)
gives a :class:`RecordLimitWarning` and ``resolved=False``: such a value
measures the record length, not the mode.

:func:`qeff` of an FRF also refuses a peak whose half-power band reaches a
near-zero of the load spectrum (:class:`LoadZeroError`), where ``H = Z/F`` is
the ratio of two small numbers, and :func:`resonance_window` picks the band
around the dominant resonance of the response spectrum, so that no caller
searches the whole spectrum by default.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from .. import _checks
from ..errors import AnalysisError
from .spectral import LOAD_BAND_LEVEL
from .theory import RECORD_KINDS, ZETA_HALF_POWER_LIMIT, half_power_band, record_limit, record_limit_excess

_SQRT2 = math.sqrt(2.0)
METHODS = ("half-power", "parametric")
MAX_FIT_RESIDUAL = 0.01  # rms misfit / peak: damping-limited curves fit to <= 1e-3, record-limited ones to >= 2e-2
MIN_DECAY = 2 * math.pi  # zeta omega_n T below it: half-power width below two record bins 2 pi / T
RECORD_LIMIT_MARGIN = 0.05  # Q_eff above (1 - margin) x the record bound: the record, not the mode, sets the width
RESONANCE_FLOOR = 0.25  # resonance_window ends where |Z| falls below this fraction of its peak
MODE_SPAN = 0.1  # resonance_window with omega_mode: the resonance within omega_mode (1 -+ MODE_SPAN)


class ResolutionWarning(UserWarning):
    """The half-power band holds too few samples for a reliable Q_eff."""


class FitWarning(UserWarning):
    """The single-mode model does not describe the curve: the parametric Q_eff is unreliable."""


class RecordLimitWarning(ResolutionWarning):
    """Q_eff is at (or above) the finite-record bound: the peak is as narrow as the record allows."""


class LoadZeroError(AnalysisError):
    """The peak lies where the load spectrum (nearly) vanishes: H = Z / F is ill-defined there."""


class BandEdgeError(AnalysisError):
    """A half-power band edge lies outside the frequency grid (or the peak is on its boundary)."""


@dataclass(frozen=True, eq=False)
class QeffResult:
    """Effective quality factor of one resonance peak.

    Attributes
    ----------
    q_eff : float
        ``omega_peak / bandwidth``.
    omega_peak : float
        Peak frequency omega_p [rad/s].
    bandwidth : float
        Half-power (1/sqrt(2) amplitude) width ``omega_high - omega_low`` [rad/s].
    omega_low, omega_high : float
        Band edges [rad/s].
    peak_amplitude : float
        Amplitude at the peak (units of the curve).
    method : str
        ``"half-power"`` or ``"parametric"``.
    record_length : float or None
        Length of the time record the curve came from [s], when known.
    n_in_band : int
        Samples of the curve inside ``[omega_low, omega_high]``.
    grid_step : float
        Median spacing of the frequency grid near the peak [rad/s].
    resolved : bool
        ``n_in_band >= min_points`` (half-power); for the parametric estimate,
        a fit whose residual is at most ``max_residual`` on a curve that is not
        record-limited (``zeta_fit omega_n_fit T >= min_decay``); for both,
        and when the record length is known, ``q_eff`` below
        ``(1 - RECORD_LIMIT_MARGIN) * record_limit``.
    omega_n_fit, zeta_fit : float or None
        Parameters of the fitted single-mode model (parametric only) [rad/s, -].
    fit_residual : float or None
        RMS misfit of the single-mode model over the fitted samples, as a
        fraction of the peak amplitude (parametric only).
    record_limit : float or None
        The largest Q_eff the record can show,
        :func:`febeam.frequency.theory.record_limit` at ``omega_peak``,
        ``record_length`` and ``record_kind``; None without a record length.
    record_kind : str or None
        ``"burst"`` (one transform of one record) or ``"sweep"`` (one DTFT bin
        per run of a continuous drive).
    """

    q_eff: float
    omega_peak: float
    bandwidth: float
    omega_low: float
    omega_high: float
    peak_amplitude: float
    method: str
    record_length: float | None
    n_in_band: int
    grid_step: float
    resolved: bool
    omega_n_fit: float | None = None
    zeta_fit: float | None = None
    fit_residual: float | None = None
    record_limit: float | None = None
    record_kind: str | None = None

    @property
    def record_limited(self) -> bool:
        """Whether Q_eff is within ``RECORD_LIMIT_MARGIN`` of (or above) the record's bound."""
        return self.record_limit is not None and self.q_eff >= (1 - RECORD_LIMIT_MARGIN) * self.record_limit

    @property
    def record_resolution(self) -> float | None:
        """``2 pi / record_length`` [rad/s], the FFT bin spacing of the record."""
        return None if self.record_length is None else 2 * math.pi / self.record_length

    def as_dict(self) -> dict:
        """The scalar fields as a JSON-ready dict."""
        return {
            "q_eff": self.q_eff, "omega_peak": self.omega_peak, "bandwidth": self.bandwidth,
            "omega_low": self.omega_low, "omega_high": self.omega_high,
            "peak_amplitude": self.peak_amplitude, "method": self.method,
            "record_length": self.record_length, "n_in_band": self.n_in_band,
            "grid_step": self.grid_step, "resolved": self.resolved,
            "omega_n_fit": self.omega_n_fit, "zeta_fit": self.zeta_fit, "fit_residual": self.fit_residual,
            "record_limit": self.record_limit, "record_kind": self.record_kind, "record_limited": self.record_limited,
        }

    def __repr__(self) -> str:
        rec = "" if self.record_length is None else f", T={self.record_length:.6g} s"
        flag = "" if self.resolved else ", UNRESOLVED"
        if self.fit_residual is not None:
            rec += f", fit residual {self.fit_residual:.3g}"
        if self.record_limited:
            rec += f", RECORD-LIMITED (bound {self.record_limit:.6g})"
        return (f"QeffResult(Q_eff={self.q_eff:.6g}, omega_p={self.omega_peak:.6g} rad/s, "
                f"band={self.omega_low:.6g}..{self.omega_high:.6g} rad/s ({self.bandwidth:.4g}), "
                f"method={self.method!r}, {self.n_in_band} samples in band{rec}{flag})")


# --------------------------------------------------------------------- input
def _curve(omega, response, search):
    w = np.asarray(omega, dtype=float)
    r = np.asarray(response)
    if w.ndim != 1 or w.size < 3:
        raise AnalysisError(f"omega must be a 1-D array of at least 3 frequencies [rad/s], got shape {w.shape}")
    if r.shape != w.shape:
        raise AnalysisError(f"the response must have the shape of omega {w.shape}, got {r.shape}")
    if not np.issubdtype(r.dtype, np.number):
        raise AnalysisError(f"the response must be numeric, got dtype {r.dtype}")
    if not (np.all(np.isfinite(w)) and np.all(np.isfinite(r))):
        raise AnalysisError("omega and the response must be finite (no NaN or inf)")
    if np.any(np.diff(w) <= 0):
        raise AnalysisError("omega must be strictly increasing")
    if not np.iscomplexobj(r) and np.any(r < 0):
        raise AnalysisError("a real response must be an amplitude (>= 0); pass the complex FRF or its magnitude")
    if search is not None:
        lo, hi = (_checks.finite("search[0]", search[0], AnalysisError), _checks.finite("search[1]", search[1], AnalysisError))
        if not lo < hi:
            raise AnalysisError(f"search must be (low, high) with low < high [rad/s], got {search!r}")
        keep = (w >= lo) & (w <= hi)
        if keep.sum() < 3:
            raise AnalysisError(
                f"search window {lo:.6g}..{hi:.6g} rad/s holds {int(keep.sum())} samples of a grid "
                f"{w[0]:.6g}..{w[-1]:.6g} rad/s; at least 3 are needed"
            )
        w, r = w[keep], r[keep]
    return w, r


def _peak(w: np.ndarray, a: np.ndarray) -> int:
    k = int(np.argmax(a))
    if a[k] <= 0:
        raise AnalysisError("the amplitude curve is zero everywhere: no peak to measure")
    if k == 0 or k == w.size - 1:
        side = "lower" if k == 0 else "upper"
        raise BandEdgeError(
            f"the peak lies on the {side} boundary of the frequency grid (omega = {w[k]:.6g} rad/s, grid "
            f"{w[0]:.6g}..{w[-1]:.6g} rad/s): it may lie outside the data; widen the grid"
        )
    return k


def _parabolic_peak(w: np.ndarray, a: np.ndarray, k: int) -> tuple[float, float]:
    x = w[k - 1:k + 2]
    y = a[k - 1:k + 2]
    c2, c1, c0 = np.polyfit(x - x[1], y, 2)
    if c2 >= 0:
        return float(w[k]), float(a[k])
    xv = -c1 / (2 * c2)
    xv = float(np.clip(xv, x[0] - x[1], x[2] - x[1]))
    return float(x[1] + xv), float(max(c0 + c1 * xv + c2 * xv**2, a[k]))


def _grid_step(w: np.ndarray, k: int) -> float:
    """Median of the (at most 6) grid steps around sample k [rad/s]: np.median's value, without its array machinery."""
    lo, hi = max(0, k - 3), min(w.size, k + 4)
    steps = sorted(np.diff(w[lo:hi]).tolist())
    mid = len(steps) // 2
    return steps[mid] if len(steps) % 2 else (steps[mid - 1] + steps[mid]) / 2


def _record_bound(q: float, omega_peak: float, record_length: float | None, record_kind: str,
                  method: str) -> tuple[float | None, bool]:
    """The record's bound on Q_eff and whether ``q`` is within the margin of it (with a RecordLimitWarning)."""
    if record_length is None:
        return None, False
    limit = float(record_limit(omega_peak, record_length, record_kind))
    limited = q >= (1 - RECORD_LIMIT_MARGIN) * limit
    if limited:
        how = ("one transform of one record" if record_kind == "burst"
               else "one DTFT bin per run of a continuous drive")
        if q <= (1 + RECORD_LIMIT_MARGIN) * record_limit_excess(record_kind) * limit:
            why = ("the target displacement has (almost) no net damping, omega_i at or near omega_i*: the peak is "
                   "as narrow as the record allows, so the value measures the record length, not the mode; a "
                   "longer record gives a larger one")
        else:
            why = ("no such record can show it: the peak is not a single resonance of this record (another mode "
                   "growing in z, a zero of the load spectrum, noise) or the record length is wrong")
        warnings.warn(
            f"{method} Q_eff = {q:.6g} is record-limited: it is {q / limit:.3f} x the bound omega_p T / "
            f"{omega_peak * record_length / limit:.4g} = {limit:.6g} of a {record_length:.6g} s record read as "
            f"{how} (febeam.frequency.theory.record_limit); {why}", RecordLimitWarning, stacklevel=3,
        )
    return limit, limited


# ----------------------------------------------------------------- estimators
def half_power(omega, response, *, record_length: float | None = None, search=None,
               peak: str = "parabolic", min_points: int = 5, record_kind: str = "burst") -> QeffResult:
    """Q_eff from the half-power (1/sqrt(2) amplitude) band of a sampled curve.

    Parameters
    ----------
    omega : array_like, shape (n,)
        Strictly increasing frequencies [rad/s].
    response : array_like, shape (n,)
        Amplitude (>= 0) or complex FRF (its magnitude is used).
    record_length : float, optional
        Length of the time record behind the curve [s]: carried into the
        result, and Q_eff is checked against the record's bound.
    search : (float, float), optional
        Only the samples with ``search[0] <= omega <= search[1]`` [rad/s] are
        used: one mode of a multi-mode curve.
    peak : {"parabolic", "sample"}
        Peak from a parabola through the three highest samples, or the
        highest sample itself.
    min_points : int
        Fewer samples inside the band give a :class:`ResolutionWarning`.
    record_kind : {"burst", "sweep"}
        How the curve was read from the record(s), for the bound
        :func:`febeam.frequency.theory.record_limit`: ``"burst"``, one
        transform of one record; ``"sweep"``, one DTFT bin per run of a
        continuous drive.  A Q_eff within ``RECORD_LIMIT_MARGIN`` of the bound
        (or above it) gives a :class:`RecordLimitWarning` and ``resolved=False``.

    Returns
    -------
    QeffResult

    Raises
    ------
    BandEdgeError
        If the peak is on the grid boundary or the curve does not fall to
        ``peak / sqrt(2)`` on both sides within the data.

    Notes
    -----
    Eq. 2-5, :math:`Q_{eff} = \\omega_p / \\Delta\\omega`, with the band edges where
    :math:`|H(\\omega)| = |H(\\omega_p)|/\\sqrt{2}`, each interpolated linearly
    between the two samples that bracket that level.
    """
    _checks.one_of("peak", peak, ("parabolic", "sample"), AnalysisError)
    _checks.one_of("record_kind", record_kind, RECORD_KINDS, AnalysisError)
    min_points = _checks.count("min_points", min_points, 1, AnalysisError)
    if record_length is not None:
        record_length = _checks.positive("record_length", record_length, AnalysisError)
    w, r = _curve(omega, response, search)
    a = np.abs(r).astype(float)
    k = _peak(w, a)
    wp, ap = _parabolic_peak(w, a, k) if peak == "parabolic" else (float(w[k]), float(a[k]))
    level = ap / _SQRT2
    below = np.flatnonzero(a[:k] < level)
    if below.size == 0:
        raise BandEdgeError(
            f"the lower half-power edge lies below the grid: the curve does not fall to {level:.4g} "
            f"(peak / sqrt 2) between {w[0]:.6g} and the peak at {wp:.6g} rad/s; extend the grid downwards"
        )
    j = int(below[-1])
    w_lo = float(w[j] + (level - a[j]) * (w[j + 1] - w[j]) / (a[j + 1] - a[j]))
    above = np.flatnonzero(a[k + 1:] < level)
    if above.size == 0:
        raise BandEdgeError(
            f"the upper half-power edge lies above the grid: the curve does not fall to {level:.4g} "
            f"(peak / sqrt 2) between the peak at {wp:.6g} and {w[-1]:.6g} rad/s; extend the grid upwards"
        )
    j = k + 1 + int(above[0])
    w_hi = float(w[j - 1] + (level - a[j - 1]) * (w[j] - w[j - 1]) / (a[j] - a[j - 1]))
    n_in = int(np.count_nonzero((w >= w_lo) & (w <= w_hi)))
    resolved = n_in >= min_points
    if not resolved:
        warnings.warn(
            f"only {n_in} samples lie inside the half-power band {w_lo:.6g}..{w_hi:.6g} rad/s "
            f"(grid step {_grid_step(w, k):.3g} rad/s); the band edges are interpolated across steps as wide "
            f"as the band: refine the grid around the peak or use method='parametric'",
            ResolutionWarning, stacklevel=2,
        )
    bw = w_hi - w_lo
    limit, limited = _record_bound(wp / bw, wp, record_length, record_kind, "half-power")
    return QeffResult(wp / bw, wp, bw, w_lo, w_hi, ap, "half-power", record_length, n_in,
                      _grid_step(w, k), resolved and not limited, record_limit=limit,
                      record_kind=None if limit is None else record_kind)


def _model_abs(p, w):
    logA, wn, zeta = p
    return np.exp(logA) / np.abs(wn**2 - w**2 + 2j * zeta * wn * w)


def parametric(omega, response, *, record_length: float | None = None, search=None,
               fit_level: float = 0.5, min_points: int = 5, max_residual: float = MAX_FIT_RESIDUAL,
               min_decay: float = MIN_DECAY, record_kind: str = "burst") -> QeffResult:
    """Q_eff from a single-mode model fitted to the curve around its peak.

    Parameters
    ----------
    omega : array_like, shape (n,)
        Strictly increasing frequencies [rad/s].
    response : array_like, shape (n,)
        Amplitude (>= 0) or complex FRF.  Complex data are fitted with the
        complex model (linear least squares); amplitudes with ``|model|``
        (nonlinear least squares).
    record_length : float, optional
        Record length [s], carried into the result.
    search : (float, float), optional
        Frequency window of the mode [rad/s].
    fit_level : float
        The fit uses the contiguous samples around the peak whose amplitude
        is at least ``fit_level * peak`` (0 < fit_level < 1), and never fewer
        than ``min_points``.
    min_points : int
        Minimum number of samples in the fit (>= 4).
    max_residual : float
        Largest acceptable RMS misfit of the model over the fitted samples,
        as a fraction of the peak (default 0.01).
    min_decay : float
        Least ``zeta_fit omega_n_fit T`` for a curve that is not limited by the
        record length T (default 2 pi); checked when ``record_length`` is given.
    record_kind : {"burst", "sweep"}
        As in :func:`half_power`: the bound the fitted Q_eff is checked against.

    Returns
    -------
    QeffResult
        ``method="parametric"``, ``omega_n_fit``, ``zeta_fit``, ``fit_residual``;
        the band is the model's exact half-power band, so it may lie between
        grid samples.  ``resolved=False``, with a :class:`FitWarning`, when the
        residual exceeds ``max_residual`` or the curve is record-limited.

    Raises
    ------
    AnalysisError
        Peak on the grid boundary, too few samples, or a fit that is not an
        underdamped resonance.

    Notes
    -----
    Model (eq. 2-3): :math:`H(\\omega) = R / (\\omega_n^2 - \\omega^2 + 2i\\zeta\\omega_n\\omega)`.
    For complex data the equation :math:`H(\\omega)(a - \\omega^2 + i b \\omega) = R`
    with :math:`a = \\omega_n^2`, :math:`b = 2\\zeta\\omega_n` is linear in
    (a, b, R).  Q_eff is then that of the fitted curve:
    :math:`\\omega_\\pm^2 = \\omega_n^2(1 - 2\\zeta^2 \\pm 2\\zeta\\sqrt{1-\\zeta^2})`.

    The model is that of a response that has decayed within the record.  A
    record of length T truncates the fitted mode's impulse response where it
    has fallen to :math:`e^{-\\zeta\\omega_n T}`; the curve is then the model
    smeared by the record's :math:`\\mathrm{sinc}` of width :math:`2\\pi/T`.
    With :math:`\\zeta\\omega_n T < 2\\pi` the model's half-power width
    :math:`2\\zeta\\omega_n` is below two record bins :math:`2 (2\\pi/T)`: the
    curve is record-limited (Q_eff at :math:`\\omega_i \\approx \\omega_i^*`), its
    main lobe is sinc-like (half-power Q_eff :math:`\\approx \\omega T / 5.566`),
    and the model's Q_eff is not that of the curve.  Use :func:`half_power` on
    a fine grid there.
    """
    if record_length is not None:
        record_length = _checks.positive("record_length", record_length, AnalysisError)
    _checks.one_of("record_kind", record_kind, RECORD_KINDS, AnalysisError)
    fit_level = _checks.finite("fit_level", fit_level, AnalysisError)
    if not 0 < fit_level < 1:
        raise AnalysisError(f"fit_level must satisfy 0 < fit_level < 1, got {fit_level}")
    min_points = _checks.count("min_points", min_points, 4, AnalysisError)
    max_residual = _checks.positive("max_residual", max_residual, AnalysisError)
    min_decay = _checks.non_negative("min_decay", min_decay, AnalysisError)
    w, r = _curve(omega, response, search)
    a = np.abs(r).astype(float)
    k = _peak(w, a)
    lo = k
    while lo > 0 and a[lo - 1] >= fit_level * a[k]:
        lo -= 1
    hi = k
    while hi < w.size - 1 and a[hi + 1] >= fit_level * a[k]:
        hi += 1
    while hi - lo + 1 < min_points and (lo > 0 or hi < w.size - 1):
        if lo > 0 and (hi == w.size - 1 or k - lo <= hi - k):
            lo -= 1
        else:
            hi += 1
    if hi - lo + 1 < min_points:
        raise AnalysisError(f"the curve has {hi - lo + 1} samples; the fit needs min_points = {min_points}")
    ws, rs, as_ = w[lo:hi + 1], r[lo:hi + 1], a[lo:hi + 1]
    if np.iscomplexobj(r):
        # H (a - w^2 + i b w) = R, unknowns a, b, Re R, Im R; weight 1/|H| equalises the rows.
        wt = 1.0 / as_
        A = np.column_stack([rs, 1j * ws * rs, -np.ones_like(rs), -1j * np.ones_like(rs)]) * wt[:, None]
        rhs = ws**2 * rs * wt
        sol, *_ = np.linalg.lstsq(np.vstack([A.real, A.imag]), np.concatenate([rhs.real, rhs.imag]), rcond=None)
        a_fit, b_fit = sol[0], sol[1]
        if not a_fit > 0:
            raise AnalysisError(f"the complex single-mode fit gives omega_n^2 = {a_fit:.4g} <= 0: not a resonance")
        wn = math.sqrt(a_fit)
        zeta = abs(b_fit) / (2 * wn)
        R = sol[2] + 1j * sol[3]
        misfit = np.abs(R / (a_fit - ws**2 + 1j * b_fit * ws) - rs)
    else:
        wp0 = float(w[k])
        # initial damping from the fit window's width (or a grid step if it is narrow)
        width = max(float(ws[-1] - ws[0]), 2 * _grid_step(w, k))
        zeta0 = min(max(width / (4 * wp0), 1e-6), 0.3)
        A0 = a[k] * 2 * zeta0 * wp0**2
        import scipy.optimize  # here: the half-power estimate (the default) does without it

        res = scipy.optimize.least_squares(
            lambda p: (_model_abs(p, ws) - as_) / a[k],
            x0=[math.log(A0), wp0, zeta0],
            bounds=([-np.inf, ws[0] * 0.5, 0.0], [np.inf, ws[-1] * 2.0, 0.999]),
            x_scale=[1.0, wp0 * zeta0 + 1e-12, zeta0], xtol=1e-14, ftol=1e-14, gtol=1e-14,
        )
        if not res.success:
            raise AnalysisError(f"the single-mode fit did not converge: {res.message}")
        _, wn, zeta = res.x
        misfit = _model_abs(res.x, ws) - as_
    if not zeta < ZETA_HALF_POWER_LIMIT:
        raise AnalysisError(
            f"the fitted damping ratio {zeta:.4g} is beyond {ZETA_HALF_POWER_LIMIT:.4f}: "
            "no half-power band above 0 rad/s; not a resonance peak"
        )
    if zeta == 0:
        raise AnalysisError("the fitted damping ratio is 0: the curve is not resolved by a single-mode model")
    w_lo, wp, w_hi = (float(v) for v in half_power_band(wn, zeta))
    peak_amp = float(np.max(a)) if not np.iscomplexobj(r) else float(a[k])
    if not np.iscomplexobj(r):
        peak_amp = float(_model_abs(res.x, np.array([wp]))[0])
    n_in = int(np.count_nonzero((w >= w_lo) & (w <= w_hi)))
    bw = w_hi - w_lo
    residual = float(np.sqrt(np.mean(misfit**2)) / a[k])
    problems = []
    if residual > max_residual:
        problems.append(f"the single-mode model leaves an rms residual of {residual:.3g} of the peak over "
                        f"{ws.size} samples (max_residual = {max_residual:g})")
    decay = zeta * wn * record_length if record_length is not None else math.inf
    if decay < min_decay:
        problems.append(f"the fitted mode decays by only zeta omega_n T = {decay:.3g} over the record "
                        f"T = {record_length:.6g} s (< min_decay = {min_decay:.3g}): the curve is record-limited")
    if problems:
        warnings.warn(
            f"parametric Q_eff = {wp / bw:.6g} is unreliable: {'; '.join(problems)}. A record-limited curve "
            "(omega_i near omega_i*) is sinc-like, not a single-mode resonance: use method='half-power' on a "
            "fine grid", FitWarning, stacklevel=2,
        )
    limit, limited = _record_bound(wp / bw, wp, record_length, record_kind, "parametric")
    return QeffResult(wp / bw, wp, bw, w_lo, w_hi, peak_amp, "parametric", record_length, n_in,
                      _grid_step(w, k), not problems and not limited, float(wn), float(zeta), residual,
                      record_limit=limit, record_kind=None if limit is None else record_kind)


def estimate(omega, response, method: str = "half-power", **kwargs) -> QeffResult:
    """Q_eff of a curve by ``method`` (``"half-power"`` or ``"parametric"``).

    Parameters
    ----------
    omega : array_like, shape (n,)
        Frequencies [rad/s].
    response : array_like, shape (n,)
        Amplitude or complex FRF.
    method : {"half-power", "parametric"}
        Estimator.
    **kwargs
        Passed to :func:`half_power` or :func:`parametric`.

    Returns
    -------
    QeffResult
    """
    _checks.one_of("method", method, METHODS, AnalysisError)
    fn = half_power if method == "half-power" else parametric
    return fn(omega, response, **kwargs)


def _load_level(frf) -> np.ndarray:
    """``|F| / max|F|`` of an FRF, or ``sqrt(S_ff / max S_ff)`` of an averaged estimate."""
    if hasattr(frf, "S_ff"):
        a = np.sqrt(np.nan_to_num(frf.S_ff))
        return a / a.max()
    return frf.load_level


def _response_amplitude(frf) -> np.ndarray:
    """``|Z|`` of an FRF, or ``sqrt(S_zz)`` of an averaged estimate."""
    return np.sqrt(np.nan_to_num(frf.S_zz)) if hasattr(frf, "S_zz") else np.abs(frf.response.dft)


def qeff(frf, method: str = "half-power", *, load_floor: float = LOAD_BAND_LEVEL, **kwargs) -> QeffResult:
    """Q_eff of a :class:`~febeam.spectral.FRF` (its record length is carried over).

    Parameters
    ----------
    frf : FRF or FRFEstimate
        From :func:`febeam.spectral.frf` (or averaged,
        :func:`febeam.frequency.estimators.frf_estimate`).
    method : {"half-power", "parametric"}
        Estimator.
    load_floor : float
        Least load level ``|F| / max|F|`` (over the FRF's frequencies) inside
        the half-power band, 0 <= load_floor < 1 (default 0.1, the load band's
        level of :func:`febeam.frequency.spectral.load_band`).
    **kwargs
        Passed to the estimator (``search=(lo, hi)`` picks one mode; see
        :func:`resonance_window`).

    Returns
    -------
    QeffResult

    Raises
    ------
    LoadZeroError
        If the load spectrum falls below ``load_floor`` of its maximum inside
        the half-power band: the "peak" is then the ratio of two small numbers
        (a zero of the burst's spectrum, or its side lobes, over noise).
    """
    load_floor = _checks.finite("load_floor", load_floor, AnalysisError)
    if not 0 <= load_floor < 1:
        raise AnalysisError(f"load_floor must satisfy 0 <= load_floor < 1, got {load_floor}")
    kwargs.setdefault("record_length", frf.record_length)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        res = estimate(frf.omega, frf.H, method, **kwargs)
    level = _load_level(frf)
    inside = (frf.omega >= res.omega_low) & (frf.omega <= res.omega_high)
    at = np.concatenate([np.interp([res.omega_low, res.omega_peak, res.omega_high], frf.omega, level), level[inside]])
    if at.min() < load_floor:
        raise LoadZeroError(
            f"the peak at omega_p = {res.omega_peak:.6g} rad/s (Q_eff = {res.q_eff:.6g}) lies where the load spectrum "
            f"is only {at.min():.3g} of its maximum over {frf.omega[0]:.6g}..{frf.omega[-1]:.6g} rad/s (load_floor = "
            f"{load_floor:g}): a zero of the load spectrum, where H = Z / F is ill-defined; search only where the "
            "load carries the excitation (a burst's main lobe)"
        )
    for w in caught:  # the estimate's own warnings, once the peak is known to be one
        warnings.warn(w.message, stacklevel=2)
    return res


def resonance_window(frf, omega_mode: float | None = None, *, load_floor: float = LOAD_BAND_LEVEL,
                     floor: float = RESONANCE_FLOOR, mode_span: float = MODE_SPAN) -> tuple[float, float]:
    """The band around the dominant resonance of the response spectrum, where the load carries the excitation.

    Parameters
    ----------
    frf : FRF or FRFEstimate
        From :func:`febeam.spectral.frf` (or averaged), over a band holding the load (e.g.
        :func:`febeam.frequency.spectral.load_band`).
    omega_mode : float, optional
        Frequency of the mode to measure [rad/s]; default: the largest
        response ``|Z|`` where the load level is at least ``load_floor``.
    load_floor : float
        Least load level ``|F| / max|F|`` in the window, 0 < load_floor < 1.
    floor : float
        The window ends where ``|Z|`` falls below ``floor`` times its value at
        the resonance, 0 < floor < 1/sqrt(2) (default 0.25), or where the load
        falls below ``load_floor``.
    mode_span : float
        With ``omega_mode``, the resonance is the largest ``|Z|`` within
        ``omega_mode (1 -+ mode_span)`` (default 0.1).

    Returns
    -------
    (float, float)
        ``search`` window for :func:`qeff` [rad/s].

    Raises
    ------
    AnalysisError
        No frequency carries the load, or ``omega_mode`` lies outside the
        FRF's band or where the load level is below ``load_floor``.

    Notes
    -----
    The response spectrum ``Z = H F`` locates the resonance, not ``H``: at a
    zero of the load spectrum ``H`` is the ratio of two small numbers and can
    make a taller "peak" than the resonance.
    """
    load_floor = _checks.finite("load_floor", load_floor, AnalysisError)
    floor = _checks.finite("floor", floor, AnalysisError)
    if not 0 < load_floor < 1:
        raise AnalysisError(f"load_floor must satisfy 0 < load_floor < 1, got {load_floor}")
    if not 0 < floor < 1 / _SQRT2:
        raise AnalysisError(f"floor must satisfy 0 < floor < 1/sqrt(2), got {floor}")
    mode_span = _checks.positive("mode_span", mode_span, AnalysisError)
    w = frf.omega
    level = _load_level(frf)
    loaded = level >= load_floor
    z = _response_amplitude(frf)
    if omega_mode is None:
        candidates = loaded
    else:
        omega_mode = _checks.positive("omega_mode", omega_mode, AnalysisError)
        if not w[0] <= omega_mode <= w[-1]:
            raise AnalysisError(f"omega_mode = {omega_mode:.6g} rad/s lies outside the FRF's band "
                                f"{w[0]:.6g}..{w[-1]:.6g} rad/s")
        k0 = int(np.argmin(np.abs(w - omega_mode)))
        if not loaded[k0]:
            raise AnalysisError(f"omega_mode = {omega_mode:.6g} rad/s lies where the load spectrum is "
                                f"{level[k0]:.3g} of its maximum (< load_floor = {load_floor:g}): "
                                "the load does not excite it; drive closer to the mode")
        candidates = loaded & (np.abs(w - omega_mode) <= mode_span * omega_mode)
    if not np.any(candidates):
        raise AnalysisError(f"no frequency in {w[0]:.6g}..{w[-1]:.6g} rad/s carries the load above "
                            f"load_floor = {load_floor:g} of its maximum")
    k = int(np.flatnonzero(candidates)[np.argmax(z[candidates])])
    keep = loaded & (z >= floor * z[k])
    lo = hi = k
    while lo > 0 and keep[lo - 1]:
        lo -= 1
    while hi < w.size - 1 and keep[hi + 1]:
        hi += 1
    return float(w[lo]), float(w[hi])


def band_passed(t, load, response, band, omega_i: float = 0.0, *, order: int = 2, settle: float = 1e-6):
    """Load and response band-passed around the target mode *before* the transform, end transient cut off.

    Parameters
    ----------
    t : array_like, shape (n,)
        Uniform sample times [s].
    load, response : array_like, shape (n,)
        The recorded (physical) load F and response x, not yet multiplied by ``e^{omega_i t}``.
    band : (float, float)
        Pass band [rad/s], 0 < low < high < pi / dt: around the target mode, excluding the modes that
        grow in z.
    omega_i : float
        Decay exponent the record will be transformed with [rad/s]; the filter's envelope must decay
        faster than ``e^{omega_i t}`` grows.
    order : int
        Butterworth order, applied forwards and backwards (:func:`scipy.signal.sosfiltfilt`, zero phase).
    settle : float
        The end of the record is cut where the filter's slowest pole has not decayed to ``settle``.

    Returns
    -------
    t, load, response : ndarray, shape (m,)
        The filtered record on ``t[0] .. t[-1] - tau``, ``tau = ln(1/settle) / sigma_f`` with
        ``sigma_f`` the decay rate of the filter's slowest pole [s].

    Raises
    ------
    AnalysisError
        A band outside (0, pi/dt), a filter that settles too slowly for ``omega_i``, or a cut that
        leaves less than half of the record.

    Notes
    -----
    A lower mode j with :math:`\\omega_i > \\omega_i^*_j` grows in z as
    :math:`e^{(\\omega_i - \\omega_i^*_j) t}`; its leakage, not the target resonance, then fills
    the target's band.  No filter of the finished (zero-padded) record can remove that leakage,
    because it is part of the record's transform at the target frequency
    (:class:`febeam.measurement.processing.BandPass` filters the padded record, which multiplies
    the transform by :math:`|B|^2` and leaves H unchanged).  Filtering x, where the lower mode
    decays, removes it from the signal; what the filter cannot remove is its ringing at the record's
    end (the truncation of x), which :math:`e^{\\omega_i t}` would amplify, so the last ``tau`` of
    the record is dropped.  The Q_eff bound is then that of the shorter record.
    """
    t = np.asarray(t, dtype=float)
    dt = float(np.median(np.diff(t)))
    lo, hi = (_checks.positive("band[0]", band[0], AnalysisError), _checks.positive("band[1]", band[1], AnalysisError))
    if not lo < hi < math.pi / dt:
        raise AnalysisError(f"band must satisfy 0 < low < high < pi/dt = {math.pi / dt:.6g} rad/s, got {band!r}")
    order = _checks.count("order", order, 1, AnalysisError)
    omega_i = _checks.finite("omega_i", omega_i, AnalysisError)
    import scipy.signal  # here: only a general-damping run band-passes (its import takes about a second)

    sos = scipy.signal.butter(order, [lo, hi], "bandpass", fs=2 * math.pi / dt, output="sos")
    poles = np.concatenate([np.roots(s[3:]) for s in sos])
    sigma_f = float(np.min(-np.log(np.abs(poles)) / dt))
    if not sigma_f > max(omega_i, 0.0):
        raise AnalysisError(f"the band-pass {lo:.6g}..{hi:.6g} rad/s settles at {sigma_f:.4g} 1/s, slower than "
                            f"e^(omega_i t) grows (omega_i = {omega_i:g} rad/s): widen the band")
    tau = math.log(1 / settle) / sigma_f
    keep = t <= t[-1] - tau
    if keep.sum() < t.size / 2:
        raise AnalysisError(f"the band-pass {lo:.6g}..{hi:.6g} rad/s needs {tau:.4g} s to settle, more than half "
                            f"the record ({t[-1] - t[0]:.4g} s): widen the band")
    out = [scipy.signal.sosfiltfilt(sos, np.asarray(x, dtype=float))[keep] for x in (load, response)]
    return t[keep], out[0], out[1]
