"""Excitation signals: harmonic, complex-frequency, tone bursts, sampled records.

Every signal is a callable: ``signal(t)`` samples it on any time grid [s].
A signal with a closed form also exposes it (:attr:`Signal.pieces`) as sums
of complex exponentials on time windows,

.. math:: g(t) = \\sum_{p} [a_p \\le t < b_p]\\;
          \\mathrm{Re} \\sum_k A_{pk}\\, e^{s_{pk} t},

so that an exact solver can integrate the response to it in closed form
(no hold or interpolation error at any step size).

The operator of the paper (section 2.2),

.. math:: T_\\Omega[f](t) = e^{-\\Omega t} f(t), \\qquad
          T_\\Omega^{-1}[f](t) = e^{\\Omega t} f(t),

acts on signals (:func:`T`, :func:`T_inverse`, exact on closed forms: every
exponent shifts by ``-Omega``) and on sampled arrays (:func:`apply_T`,
:func:`apply_T_inverse`).
"""

from __future__ import annotations

import csv
import math
import os
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .. import _checks
from ..errors import AnalysisError, ModelError
from ..numerics.exponential import exp_on_grid, exp_scaled
from ..numerics.timegrid import UniformGrid
from ..numerics.phi import phi1, phi2

__all__ = [
    "Signal", "Piece", "ExpSignal", "Harmonic", "ComplexFrequency", "ToneBurst", "Sampled",
    "T", "T_inverse", "apply_T", "apply_T_inverse", "phi1", "phi2",
]


# ------------------------------------------------------------------ pieces
@dataclass(frozen=True)
class Piece:
    """One window of a closed-form signal: ``Re sum_k amp_k exp(s_k t)`` for ``start <= t < stop``.

    Attributes
    ----------
    start, stop : float
        Window [s]; ``stop`` may be ``inf``.
    amp : ndarray, complex, shape (n_terms,)
        Complex amplitudes A_k [signal unit].
    s : ndarray, complex, shape (n_terms,)
        Complex exponents s_k [1/s] (``-omega_i + i omega`` for a decaying oscillation).
    """

    start: float
    stop: float
    amp: np.ndarray
    s: np.ndarray

    def __post_init__(self) -> None:
        amp = np.atleast_1d(np.asarray(self.amp, dtype=complex))
        s = np.atleast_1d(np.asarray(self.s, dtype=complex))
        if amp.shape != s.shape or amp.ndim != 1:
            raise ModelError(f"Piece amp and s must be 1-d of equal length, got {amp.shape} and {s.shape}")
        if not (np.all(np.isfinite(amp)) and np.all(np.isfinite(s))):
            raise ModelError("Piece amp and s must be finite")
        if not (self.stop > self.start):
            raise ModelError(f"Piece window must have stop > start, got [{self.start}, {self.stop})")
        amp.setflags(write=False)
        s.setflags(write=False)
        object.__setattr__(self, "amp", amp)
        object.__setattr__(self, "s", s)

    def shifted(self, omega: float) -> "Piece":
        """This piece multiplied by ``exp(-omega t)``."""
        return Piece(self.start, self.stop, self.amp, self.s - omega)

    def value(self, t: np.ndarray) -> np.ndarray:
        """Value at ``t`` (0 outside the window)."""
        t = np.asarray(t, dtype=float)
        inside = (t >= self.start) & (t < self.stop)
        out = np.zeros(t.shape)
        ti = t[inside]
        out[inside] = np.real(np.exp(np.multiply.outer(ti, self.s)) @ self.amp)
        return out


# ------------------------------------------------------------------ signals
class Signal:
    """Base class of every excitation signal.

    Contract for subclasses: implement :meth:`_sample` (values on a float
    array of times) and, when the signal has a closed form, :attr:`pieces`
    (a tuple of :class:`Piece`); :attr:`omega_max` should give the highest
    angular frequency present [rad/s] when known.
    """

    #: Unit of the values, for reports (a signal does not know whether it is a force).
    label: str = "signal"

    def __call__(self, t: Any) -> np.ndarray:
        """Sample the signal at times ``t`` [s] (any shape); returns floats of the same shape."""
        t = np.asarray(t, dtype=float)
        if not np.all(np.isfinite(t)):
            raise AnalysisError("t must hold finite times [s]")
        with np.errstate(over="ignore", invalid="ignore"):
            values = self._sample(t)
        bad = ~np.isfinite(values)
        if np.any(bad):
            raise AnalysisError(f"{self!r} overflows double precision at t = {float(t[bad].flat[0]):.6g} s (a growth "
                                "e^(-omega_i t) with omega_i < 0 reaches 1e308 when -omega_i t > 709); sample it "
                                "over a shorter time or use a smaller growth rate")
        return values

    def _sample(self, t: np.ndarray) -> np.ndarray:
        return sum((p.value(t) for p in self.pieces), np.zeros(t.shape))

    def on_grid(self, grid: UniformGrid, lo: int = 0, hi: int | None = None, step: int = 1) -> np.ndarray:
        """The signal at the samples ``lo, lo + step, ... < hi`` of a uniform grid: ``self(grid.times(lo, hi, step))``.

        Closed forms are evaluated window by window on the samples inside it
        (:func:`~febeam.numerics.exponential.exp_on_grid`, ~15x faster; it agrees with sampling the
        times to the round-off of the phase, eps |s t|); other signals are sampled at the times.

        Parameters
        ----------
        grid : UniformGrid
            The grid.
        lo, hi, step : int
            Sample range and stride (default: every sample).

        Returns
        -------
        ndarray, shape (len(range(lo, hi, step)),)
        """
        pieces = self.pieces
        hi = grid.n if hi is None else hi
        if pieces is None:
            return self(grid.times(lo, hi, step))
        out = np.zeros(len(range(lo, hi, step)))
        for p in pieces:
            j0 = grid.count_before(p.start, "left", lo, hi, step)  # first sample at or after the start
            j1 = grid.count_before(p.stop, "left", lo, hi, step)  # first at or after the stop
            if j1 > j0:  # Re sum_k A_k e^{s_k t}, term by term (elementwise: a sample's value whatever the range)
                E = exp_on_grid(p.s, grid.t0, grid.dt, lo + step * j0, lo + step * j1, step)
                for a, e in zip(p.amp, E):
                    out[j0:j1] += a.real * e.real - a.imag * e.imag
        if not np.isfinite(out).all():
            return self(grid.times(lo, hi, step))  # raises the overflow error, naming the time
        return out

    @property
    def pieces(self) -> tuple[Piece, ...] | None:
        """Closed form as windows of complex exponentials, or ``None`` (sampled signals)."""
        return None

    @property
    def has_closed_form(self) -> bool:
        """True when :attr:`pieces` is available."""
        return self.pieces is not None

    @property
    def omega_max(self) -> float | None:
        """Highest angular frequency |Im s| of the closed form [rad/s], or None."""
        if self.pieces is None:
            return None
        return max((float(np.max(np.abs(p.s.imag))) for p in self.pieces), default=0.0)

    @property
    def breakpoints(self) -> np.ndarray:
        """Times [s] where the signal's closed form switches window."""
        if self.pieces is None:
            return np.zeros(0)
        b = {p.start for p in self.pieces} | {p.stop for p in self.pieces if np.isfinite(p.stop)}
        return np.array(sorted(b))

    # -------------------------------------------------------- operations
    def decayed(self, omega_i: float) -> "Signal":
        """``T_omega_i[self]``: this signal times ``exp(-omega_i t)``."""
        return T(self, omega_i)

    def scaled(self, factor: float) -> "Signal":
        """This signal times ``factor``."""
        f = _checks.finite("factor", factor, AnalysisError)
        if self.pieces is None:
            return _Scaled(self, f)
        return ExpSignal(tuple(Piece(p.start, p.stop, p.amp * f, p.s) for p in self.pieces),
                         name=f"{f:g}*{self!r}")

    def __mul__(self, factor: float) -> "Signal":
        return self.scaled(factor)

    __rmul__ = __mul__

    def __add__(self, other: "Signal") -> "Signal":
        if not isinstance(other, Signal):
            return NotImplemented
        if self.pieces is not None and other.pieces is not None:
            return ExpSignal(self.pieces + other.pieces, name=f"{self!r} + {other!r}")
        return _Sum((self, other))

    def derivative(self) -> "Signal":
        """The time derivative [unit/s].

        Closed forms are differentiated exactly; a jump of the signal at a
        window edge (which would make the derivative an impulse) raises
        :class:`~febeam.errors.AnalysisError`.
        """
        pieces = self.pieces
        if pieces is None:
            raise AnalysisError(f"{self!r} has no closed form to differentiate; sample it and use Sampled")
        self._check_continuous()
        return ExpSignal(tuple(Piece(p.start, p.stop, p.amp * p.s, p.s) for p in pieces), name=f"d/dt {self!r}")

    def _check_continuous(self) -> None:
        pieces = self.pieces
        scale = max((float(np.sum(np.abs(p.amp))) for p in pieces), default=0.0) or 1.0
        for tb in self.breakpoints:
            left = sum(float(np.real(np.exp(p.s * tb) @ p.amp)) for p in pieces if p.start < tb <= p.stop)
            right = sum(float(np.real(np.exp(p.s * tb) @ p.amp)) for p in pieces if p.start <= tb < p.stop)
            if abs(left - right) > 1e-9 * scale * max(1.0, float(np.max([np.abs(np.exp(p.s.real * tb)).max()
                                                                           for p in pieces]))):
                raise AnalysisError(
                    f"{self!r} jumps by {right - left:.3g} at t = {tb:.6g} s, so its derivative holds an impulse; "
                    "give the base motion as an acceleration instead"
                )

    def integral(self, t: Any, order: int = 1) -> np.ndarray:
        """Running integral from t = 0 (``order`` 1) or double integral (``order`` 2) at times ``t``.

        Exact for closed forms; for sampled signals exact for the
        piecewise-linear interpolant.  ``t`` must be ascending from 0.
        """
        if order not in (1, 2):
            raise AnalysisError(f"order must be 1 or 2, got {order!r}")
        t = np.asarray(t, dtype=float)
        pieces = self.pieces
        if pieces is None:
            return _integrate_samples(t, self(t), order)
        out = np.zeros(t.shape, dtype=float)
        for p in pieces:
            a = max(p.start, 0.0)
            if not p.stop > a:
                continue
            tau = np.clip(t - a, 0.0, p.stop - a)  # time spent inside the window
            ea = np.exp(p.s * a) * p.amp
            z = np.multiply.outer(tau, p.s)
            I1 = np.real((tau[..., None] * phi1(z)) @ ea)
            if order == 1:
                out += I1
            else:
                I2 = np.real((tau[..., None] ** 2 * phi2(z)) @ ea)
                after = np.clip(t - p.stop, 0.0, None) if np.isfinite(p.stop) else 0.0
                out += I2 + I1 * after
        return out


@dataclass(frozen=True, eq=False, repr=False)
class ExpSignal(Signal):
    """A signal given by its closed form: windows of complex exponentials (see :class:`Piece`)."""

    _pieces: tuple[Piece, ...]
    name: str = "ExpSignal"

    @property
    def pieces(self) -> tuple[Piece, ...]:
        return self._pieces

    def __repr__(self) -> str:
        return self.name


@dataclass(frozen=True, repr=False)
class Harmonic(Signal):
    """Harmonic signal ``amplitude * sin(omega t + phase)`` for t >= 0 (0 before).

    Parameters
    ----------
    amplitude : float
        Amplitude [N, or m/s^2 for a base acceleration].
    omega : float
        Angular frequency [rad/s], >= 0.
    phase : float
        Phase [rad].
    """

    amplitude: float
    omega: float
    phase: float = 0.0

    def __post_init__(self) -> None:
        _checks.finite("amplitude", self.amplitude, AnalysisError)
        _checks.non_negative("omega", self.omega, AnalysisError)
        _checks.finite("phase", self.phase, AnalysisError)

    @property
    def pieces(self) -> tuple[Piece, ...]:
        # sin(x) = Re(-i e^{ix})
        return (Piece(0.0, math.inf, [-1j * self.amplitude * np.exp(1j * self.phase)], [1j * self.omega]),)

    def __repr__(self) -> str:
        ph = f", phase={self.phase:g}" if self.phase else ""
        return f"Harmonic(amplitude={self.amplitude:g}, omega={self.omega:g} rad/s{ph})"


@dataclass(frozen=True, repr=False)
class ComplexFrequency(Signal):
    """Complex-frequency excitation ``F0 exp(-omega_i t) sin(omega0 t)`` for t >= 0 (eq. 3-1).

    Parameters
    ----------
    amplitude : float
        F0 [N, or m/s^2 for a base acceleration].
    omega0 : float
        Oscillating part of the complex frequency [rad/s], > 0 (at 0 the
        load ``sin(0 t)`` vanishes identically).
    omega_i : float
        Decay exponent [rad/s] (0: harmonic).

    Notes
    -----
    .. math:: F(t) = \\mathrm{Re}\\left[F_0 e^{i(\\omega_0 + i\\omega_i)t - i\\pi/2}\\right]
              = T_{\\omega_i}[F_0 \\sin\\omega_0 t]   \\quad\\text{(eq. 2-9)}
    """

    amplitude: float
    omega0: float
    omega_i: float = 0.0

    def __post_init__(self) -> None:
        _checks.finite("amplitude", self.amplitude, AnalysisError)
        if _checks.finite("omega0", self.omega0, AnalysisError) <= 0:
            raise AnalysisError(f"omega0 must be > 0 rad/s (at omega0 = 0 the load F0 e^(-omega_i t) sin(omega0 t) "
                                f"is identically zero), got {self.omega0!r}")
        _checks.finite("omega_i", self.omega_i, AnalysisError)

    @property
    def pieces(self) -> tuple[Piece, ...]:
        return (Piece(0.0, math.inf, [-1j * self.amplitude], [-self.omega_i + 1j * self.omega0]),)

    def __repr__(self) -> str:
        return f"ComplexFrequency(amplitude={self.amplitude:g}, omega0={self.omega0:g} rad/s, " \
               f"omega_i={self.omega_i:g} rad/s)"


@dataclass(frozen=True, repr=False)
class ToneBurst(Signal):
    """The paper's N-cycle sine-windowed tone burst, optionally decayed (eq. expt_force).

    Parameters
    ----------
    amplitude : float
        F0 [N, or m/s^2 for a base acceleration].
    omega0 : float
        Centre frequency [rad/s], > 0.
    cycles : int
        N; the burst lasts ``N pi / omega0`` [s] (N/2 periods of the carrier).
    omega_i : float
        Decay exponent [rad/s] (0: plain burst).

    Notes
    -----
    .. math:: F(t) = F_0 e^{-\\omega_i t} \\sin\\frac{\\omega_0 t}{N}\\sin\\omega_0 t,
              \\quad 0 \\le t \\le N\\pi/\\omega_0, \\qquad 0 \\text{ after,}

    written in closed form as
    :math:`\\tfrac{F_0}{2}\\mathrm{Re}[e^{(-\\omega_i + i\\omega_0(1 - 1/N))t}
    - e^{(-\\omega_i + i\\omega_0(1 + 1/N))t}]`.
    """

    amplitude: float
    omega0: float
    cycles: int
    omega_i: float = 0.0

    def __post_init__(self) -> None:
        _checks.finite("amplitude", self.amplitude, AnalysisError)
        _checks.positive("omega0", self.omega0, AnalysisError)
        _checks.count("cycles", self.cycles, 1, AnalysisError)
        _checks.finite("omega_i", self.omega_i, AnalysisError)

    @property
    def duration(self) -> float:
        """Length of the burst ``N pi / omega0`` [s]."""
        return self.cycles * math.pi / self.omega0

    @property
    def pieces(self) -> tuple[Piece, ...]:
        w, n, F0 = self.omega0, self.cycles, self.amplitude
        s = [-self.omega_i + 1j * w * (1 - 1 / n), -self.omega_i + 1j * w * (1 + 1 / n)]
        return (Piece(0.0, self.duration, [F0 / 2, -F0 / 2], s),)

    def __repr__(self) -> str:
        return f"ToneBurst(amplitude={self.amplitude:g}, omega0={self.omega0:g} rad/s, cycles={self.cycles}, " \
               f"omega_i={self.omega_i:g} rad/s)"


class Sampled(Signal):
    """A sampled record, linearly interpolated between samples (first-order hold).

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times [s], strictly increasing.
    values : array_like, shape (n,)
        Samples [signal unit].
    outside : {"zero", "hold"}
        Value outside ``[t[0], t[-1]]``: 0 (a load that stops) or the nearest sample.
    name : str
        Description for reports.
    """

    def __init__(self, t: Any, values: Any, *, outside: str = "zero", name: str = "Sampled") -> None:
        t = np.array(t, dtype=float).ravel()
        v = np.array(values, dtype=float).ravel()
        if t.shape != v.shape:
            raise AnalysisError(f"t and values must have the same length, got {t.size} and {v.size}")
        if t.size < 2:
            raise AnalysisError(f"a sampled signal needs at least 2 samples, got {t.size}")
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(v))):
            raise AnalysisError("t and values of a sampled signal must be finite (no NaN or inf)")
        if not np.all(np.diff(t) > 0):
            raise AnalysisError("t of a sampled signal must be strictly increasing")
        _checks.one_of("outside", outside, ("zero", "hold"), AnalysisError)
        t.setflags(write=False)
        v.setflags(write=False)
        self.t, self.values, self.outside, self.name = t, v, outside, name

    @classmethod
    def from_csv(cls, path: str | os.PathLike, time_column: int | str = 0, value_column: int | str = 1,
                 **kwargs: Any) -> "Sampled":
        """Read a record from a CSV file (``#`` lines are comments; a header row is optional).

        Parameters
        ----------
        path : path-like
            The file.
        time_column, value_column : int or str
            Column index or header name of the time [s] and value columns.
        """
        rows = []
        header = None
        with open(path, newline="", encoding="utf-8") as fh:
            for row in csv.reader(line for line in fh if not line.lstrip().startswith("#")):
                if not row or all(not c.strip() for c in row):
                    continue
                try:
                    rows.append([float(c) for c in row])
                except ValueError:
                    if header is None and not rows:
                        header = [c.strip() for c in row]
                        continue
                    raise AnalysisError(f"{path}: non-numeric row {row!r}") from None

        def col(c: int | str) -> int:
            if isinstance(c, str):
                if header is None or c not in header:
                    raise AnalysisError(f"{path}: no column named {c!r}; header is {header}")
                return header.index(c)
            return int(c)

        if not rows:
            raise AnalysisError(f"{path}: no data rows")
        data = np.array(rows)
        return cls(data[:, col(time_column)], data[:, col(value_column)], name=f"Sampled({os.fspath(path)!r})",
                   **kwargs)

    def _sample(self, t: np.ndarray) -> np.ndarray:
        if self.outside == "zero":
            return np.interp(t, self.t, self.values, left=0.0, right=0.0)
        return np.interp(t, self.t, self.values)

    @property
    def breakpoints(self) -> np.ndarray:
        return self.t

    def derivative(self) -> "Signal":
        """Derivative by second-order finite differences on the samples."""
        return Sampled(self.t, np.gradient(self.values, self.t), outside="zero" if self.outside == "zero" else "hold",
                       name=f"d/dt {self.name}")

    def __repr__(self) -> str:
        return f"{self.name}[{self.t.size} samples on {self.t[0]:g}..{self.t[-1]:g} s]"


@dataclass(frozen=True, repr=False)
class _Scaled(Signal):
    inner: Signal
    factor: float

    def _sample(self, t: np.ndarray) -> np.ndarray:
        return self.factor * self.inner(t)

    def __repr__(self) -> str:
        return f"{self.factor:g}*{self.inner!r}"


@dataclass(frozen=True, repr=False)
class _Sum(Signal):
    parts: tuple[Signal, ...]

    def _sample(self, t: np.ndarray) -> np.ndarray:
        return sum((p(t) for p in self.parts), np.zeros(t.shape))

    def __repr__(self) -> str:
        return " + ".join(repr(p) for p in self.parts)


@dataclass(frozen=True, repr=False)
class _Modulated(Signal):
    """``exp(-omega t) * inner(t)`` for an inner signal without closed form."""

    inner: Signal
    omega: float

    def _sample(self, t: np.ndarray) -> np.ndarray:
        return exp_scaled(t, self.inner(t), self.omega, sign=-1, name="omega")

    def __repr__(self) -> str:
        return f"T[{self.omega:g}]({self.inner!r})"


# ------------------------------------------------------------- T operator
def T(signal: Signal, omega: float) -> Signal:
    """The paper's operator ``T_Omega[f](t) = exp(-Omega t) f(t)``.

    Parameters
    ----------
    signal : Signal
        Target excitation f.
    omega : float
        Decay exponent Omega [rad/s].

    Returns
    -------
    Signal
        Exact (closed form, every exponent shifted by ``-Omega``) when ``signal`` has one.
    """
    if not isinstance(signal, Signal):
        raise AnalysisError(f"signal must be a febeam.signals.Signal, got {type(signal).__name__}")
    w = _checks.finite("omega", omega, AnalysisError)
    if w == 0.0:
        return signal
    if isinstance(signal, ToneBurst):
        return ToneBurst(signal.amplitude, signal.omega0, signal.cycles, signal.omega_i + w)
    if isinstance(signal, ComplexFrequency):
        return ComplexFrequency(signal.amplitude, signal.omega0, signal.omega_i + w)
    if isinstance(signal, Harmonic) and signal.phase == 0.0 and signal.omega > 0:
        return ComplexFrequency(signal.amplitude, signal.omega, w)
    if signal.pieces is not None:
        return ExpSignal(tuple(p.shifted(w) for p in signal.pieces), name=f"T[{w:g}]({signal!r})")
    return _Modulated(signal, w)


def T_inverse(signal: Signal, omega: float) -> Signal:
    """The inverse operator ``T_Omega^{-1}[f](t) = exp(+Omega t) f(t) = T_{-Omega}[f]``."""
    return T(signal, -_checks.finite("omega", omega, AnalysisError))


def apply_T(t: Any, values: Any, omega: float) -> np.ndarray:
    """``exp(-Omega t) * values`` for sampled data; time along axis 0.

    Parameters
    ----------
    t : array_like, shape (n_t,)
        Times [s].
    values : array_like, shape (n_t, ...)
        Samples.
    omega : float
        Omega [rad/s].
    """
    return exp_scaled(t, values, _checks.finite("omega", omega, AnalysisError), sign=-1, name="omega")


def apply_T_inverse(t: Any, values: Any, omega: float) -> np.ndarray:
    """``exp(+Omega t) * values``: the target response ``z = T^{-1}[x]`` of a sampled response."""
    return exp_scaled(t, values, _checks.finite("omega", omega, AnalysisError), sign=1, name="omega")


def _integrate_samples(t: np.ndarray, v: np.ndarray, order: int) -> np.ndarray:
    """Running integral(s) from t[0] of the piecewise-linear interpolant of v (exact)."""
    if t.size == 0:
        return np.zeros(0)
    h = np.diff(t)
    I1 = np.concatenate([[0.0], np.cumsum(h * (v[:-1] + v[1:]) / 2)])
    if order == 1:
        return I1
    inc = h * I1[:-1] + h * h * (v[:-1] / 3 + v[1:] / 6)
    return np.concatenate([[0.0], np.cumsum(inc)])
