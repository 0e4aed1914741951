"""Named, composable processing steps from a measured record to the FRF of the target signals.

A :class:`Processed` pair (response, force) flows through steps, each a
frozen object called on it that returns a new one; :class:`Processing`
chains them and says which ran.  The steps:

* :class:`IntegrateVelocity` — velocity to displacement, with drift handling;
* :class:`GateForce` — the force set to zero after the burst, where the drive
  is known to be zero and the record holds only sensor noise;
* :class:`TargetTransform` — T⁻¹: ``z = e^(ωi t) x``, ``f = e^(ωi t) F``
  (:func:`febeam.frequency.spectral.target_signal`);
* :class:`Truncate` — the record cut to its usable length
  (:func:`febeam.measurement.usable_record`);
* :class:`SelectBand` — the frequencies at which the DFT is evaluated;
* :class:`BandPass` — a zero-phase band-pass of both channels isolating the
  target mode, for when lower modes grow in z.

:func:`transfer_function` evaluates ``H = Z/F`` of the processed pair.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from .. import _checks
from ..errors import AnalysisError
from ..numerics.lazy import scipy_signal
from ..excitation.signals import Sampled
from ..frequency.spectral import FRF, frf, grid_spacing, target_signal
from .record import MeasuredRecord
from .sensors import MOTION_QUANTITIES

DRIFT = ("linear", "mean", "highpass", "none")


@dataclass(frozen=True, eq=False)
class Processed:
    """A response and a force record part-way through processing.

    Attributes
    ----------
    t : ndarray, shape (n,)
        Sample times [s], uniform.
    response : ndarray, shape (n,)
        Response samples [m, m/s or m/s^2] (their target signal once ``target``).
    force : ndarray, shape (n,)
        Force samples [N] (its target signal once ``target``).
    quantity : str
        What ``response`` is: ``"displacement"``, ``"velocity"`` or ``"acceleration"``.
    omega_i : float
        Decay exponent of the excitation [rad/s].
    target : bool
        True once T⁻¹ has been applied to both.
    band : tuple of float, optional
        ``(low, high, points)``: the DFT frequencies [rad/s] and their number; None: the FFT grid.
    steps : tuple of str
        The steps applied, in order.
    """

    t: np.ndarray
    response: np.ndarray
    force: np.ndarray
    quantity: str
    omega_i: float
    target: bool = False
    band: tuple[float, float, int] | None = None
    steps: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        _, _, n = grid_spacing(self.t)
        for name in ("t", "response", "force"):
            a = np.array(getattr(self, name), dtype=float)
            if a.shape != (n,):
                raise AnalysisError(f"{name} must have shape ({n},) like t, got {a.shape}")
            a.setflags(write=False)
            object.__setattr__(self, name, a)
        _checks.one_of("quantity", self.quantity, MOTION_QUANTITIES, AnalysisError)
        _checks.finite("omega_i", self.omega_i, AnalysisError)

    @classmethod
    def from_record(cls, record: MeasuredRecord, omega_i: float, response: str | None = None,
                    force: str = "force") -> "Processed":
        """The response and force channels of a measured record.

        Parameters
        ----------
        record : MeasuredRecord
            What was measured.
        omega_i : float
            Decay exponent of the excitation [rad/s].
        response : str, optional
            Response channel name; default the first motion channel.
        force : str
            Force channel name.
        """
        if response is None:
            motion = [c.name for c in record.channels.values() if c.quantity in MOTION_QUANTITIES]
            if not motion:
                raise AnalysisError(f"the record has no motion channel; it has {', '.join(record.channels)}")
            response = motion[0]
        r = record.channel(response)
        return cls(record.t, r.values, record.channel(force).values, r.quantity, omega_i)

    def _with(self, step: str, **changes) -> "Processed":
        return dataclasses.replace(self, steps=self.steps + (step,), **changes)

    def __repr__(self) -> str:
        return (f"Processed({self.quantity}{' target' if self.target else ''}, {self.t.size} samples, "
                f"omega_i={self.omega_i:g} rad/s, steps: {' > '.join(self.steps) or 'none'})")


def _not_target(p: Processed, step: str) -> None:
    if p.target:
        raise AnalysisError(f"{step} must come before TargetTransform: it acts on the recorded (physical) signals")


@dataclass(frozen=True)
class IntegrateVelocity:
    """Velocity to displacement by the trapezoidal rule, with drift handling.

    Parameters
    ----------
    drift : {"linear", "mean", "highpass", "none"}
        What is removed from the integral: a fitted straight line
        (:func:`scipy.signal.detrend`; the ramp a velocity offset integrates
        to), the mean (the unknown integration constant), a zero-phase
        Butterworth high-pass at ``highpass_hz`` (also the random walk the
        integrated noise makes), or nothing.
    highpass_hz : float, optional
        High-pass corner [Hz] for ``drift="highpass"``, well below the target mode.
    order : int
        Butterworth order of the high-pass (applied forwards and backwards).

    Notes
    -----
    :math:`x_k = \\sum_{j<k} \\tfrac{\\Delta t}{2}(v_j + v_{j+1})`, error
    :math:`O(\\Delta t^2)` (exact for the piecewise-linear interpolant,
    :meth:`febeam.excitation.signals.Signal.integral`).  Any offset the
    integral keeps — a constant, a ramp, a residual random walk — is
    multiplied by :math:`e^{\\omega_i t}` in the target signal and grows
    without bound in z at ωi > 0.  Q_eff of the velocity FRF is that of the
    displacement FRF (the two differ by the factor :math:`|i\\omega - \\omega_i|`,
    nearly constant across a resonance peak), so the default processing works
    on velocity and never integrates.
    """

    drift: str = "linear"
    highpass_hz: float | None = None
    order: int = 2

    def __post_init__(self) -> None:
        _checks.one_of("drift", self.drift, DRIFT, AnalysisError)
        if self.drift == "highpass":
            if self.highpass_hz is None:
                raise AnalysisError("drift='highpass' needs highpass_hz, the corner frequency [Hz]")
            _checks.positive("highpass_hz", self.highpass_hz, AnalysisError)
        _checks.count("order", self.order, 1, AnalysisError)

    @property
    def label(self) -> str:
        """Name of the step in :attr:`Processed.steps`."""
        extra = f" {self.highpass_hz:g} Hz" if self.drift == "highpass" else ""
        return f"integrate velocity (drift: {self.drift}{extra})"

    def __call__(self, p: Processed) -> Processed:
        """Apply the step to ``p``."""
        _not_target(p, "IntegrateVelocity")
        if p.quantity != "velocity":
            raise AnalysisError(f"IntegrateVelocity needs a velocity response, got {p.quantity}")
        x = Sampled(p.t, p.response, outside="hold").integral(p.t)
        if self.drift == "linear":
            x = scipy_signal().detrend(x, type="linear")
        elif self.drift == "mean":
            x = x - x.mean()
        elif self.drift == "highpass":
            _, dt, _ = grid_spacing(p.t)
            sos = scipy_signal().butter(self.order, self.highpass_hz, "highpass", fs=1.0 / dt, output="sos")
            x = scipy_signal().sosfiltfilt(sos, x)
        return p._with(self.label, response=x, quantity="displacement")


@dataclass(frozen=True)
class GateForce:
    """Zero the force record after the burst, where the drive is known to be zero.

    Parameters
    ----------
    after : float
        End of the burst [s] (``N pi / omega0`` for the paper's burst); force
        samples at ``t > after`` are set to 0 — they held sensor noise only,
        which T⁻¹ would multiply by ``e^(omega_i t)``.
    """

    after: float

    def __post_init__(self) -> None:
        _checks.finite("after", self.after, AnalysisError)

    @property
    def label(self) -> str:
        """Name of the step in :attr:`Processed.steps`."""
        return f"gate force after {self.after:.6g} s"

    def gated(self, t, force) -> np.ndarray:
        """``force`` with its samples at ``t > after`` set to 0.

        Parameters
        ----------
        t : array_like, shape (n,)
            Sample times [s].
        force : array_like, shape (n,)
            Force samples [N] (or its target signal: the gate is the same).

        Returns
        -------
        ndarray, shape (n,)
        """
        return np.where(np.asarray(t) > self.after, 0.0, force)

    def __call__(self, p: Processed) -> Processed:
        """Apply the step to ``p``."""
        _not_target(p, "GateForce")
        return p._with(self.label, force=self.gated(p.t, p.force))


@dataclass(frozen=True)
class TargetTransform:
    """T⁻¹: the target signals ``z = e^(omega_i t) x`` and ``f = e^(omega_i t) F`` (section 2.2)."""

    @property
    def label(self) -> str:
        """Name of the step in :attr:`Processed.steps`."""
        return "T^-1"

    def __call__(self, p: Processed) -> Processed:
        """Apply the step to ``p``."""
        _not_target(p, "TargetTransform")
        return p._with(self.label, response=target_signal(p.t, p.response, p.omega_i),
                       force=target_signal(p.t, p.force, p.omega_i), target=True)


@dataclass(frozen=True)
class Truncate:
    """Keep the record up to ``stop``: the usable record (:func:`febeam.measurement.usable_record`).

    Parameters
    ----------
    stop : float
        Last time kept [s].
    """

    stop: float

    def __post_init__(self) -> None:
        _checks.finite("stop", self.stop, AnalysisError)

    @property
    def label(self) -> str:
        """Name of the step in :attr:`Processed.steps`."""
        return f"truncate at {self.stop:.6g} s"

    def kept(self, t) -> np.ndarray:
        """Which samples of a record at times ``t`` [s] the step keeps: ``t <= stop`` (bool, shape of ``t``).

        Raises
        ------
        AnalysisError
            If that keeps fewer than 2 samples.
        """
        t = np.asarray(t)
        keep = t <= self.stop
        if np.count_nonzero(keep) < 2:
            raise AnalysisError(f"Truncate(stop={self.stop!r} s) keeps fewer than 2 samples of a record starting at "
                                f"{t[0]:.6g} s")
        return keep

    def __call__(self, p: Processed) -> Processed:
        """Apply the step to ``p``."""
        keep = self.kept(p.t)
        return p._with(self.label, t=p.t[keep], response=p.response[keep], force=p.force[keep])


def _check_band(low, high, low_check) -> None:
    lo = low_check("low", low, AnalysisError)
    if not _checks.finite("high", high, AnalysisError) > lo:
        raise AnalysisError(f"high must be > low, got low={low!r}, high={high!r} rad/s")


@dataclass(frozen=True)
class SelectBand:
    """Evaluate the DFT on ``points`` frequencies from ``low`` to ``high`` around the target mode.

    Parameters
    ----------
    low, high : float
        Band [rad/s], 0 <= low < high.
    points : int
        Number of frequencies, >= 2 (the DTFT is defined between FFT bins).
    """

    low: float
    high: float
    points: int = 401

    def __post_init__(self) -> None:
        _check_band(self.low, self.high, _checks.non_negative)
        _checks.count("points", self.points, 2, AnalysisError)

    @property
    def label(self) -> str:
        """Name of the step in :attr:`Processed.steps`."""
        return f"band {self.low:.6g}..{self.high:.6g} rad/s"

    def __call__(self, p: Processed) -> Processed:
        """Apply the step to ``p``."""
        return p._with(self.label, band=(float(self.low), float(self.high), int(self.points)))


@dataclass(frozen=True)
class BandPass:
    """Zero-phase Butterworth band-pass of response and force, isolating the target mode.

    Parameters
    ----------
    low, high : float
        Pass band [rad/s], 0 < low < high < the Nyquist frequency.
    order : int
        Butterworth order, applied forwards and backwards
        (:func:`scipy.signal.sosfiltfilt`: no phase, squared magnitude).

    Notes
    -----
    Both channels get the same filter, so their ratio H = Z/F is unchanged
    where F carries the load; what the filter removes is a lower mode that
    grows like :math:`e^{(\\omega_i - \\zeta_k\\omega_k)t}` in z when
    :math:`\\omega_i > \\zeta_k\\omega_k` and would dominate the record.

    A zero-phase filter spreads a signal both ways in time.  The record is
    therefore extended with zeros at both ends by the length of the filter's
    impulse response (until its energy is complete to 1e-12) and returned
    with those samples: the DFT of the result is then exactly
    :math:`|B(\\omega)|^2` times that of the record (zero outside it), on
    either channel, and H is unchanged.  Cutting the filtered record back
    to its span would lose what leaked out of it and bias H by ~1 % near the
    band edges.
    """

    low: float
    high: float
    order: int = 4

    def __post_init__(self) -> None:
        _check_band(self.low, self.high, _checks.positive)
        _checks.count("order", self.order, 1, AnalysisError)

    @property
    def label(self) -> str:
        """Name of the step in :attr:`Processed.steps`."""
        return f"band-pass {self.low:.6g}..{self.high:.6g} rad/s (zero phase)"

    def __call__(self, p: Processed) -> Processed:
        """Apply the step to ``p``."""
        t0, dt, n = grid_spacing(p.t)
        if self.high >= np.pi / dt:
            raise AnalysisError(f"BandPass high = {self.high:.6g} rad/s must be below the Nyquist frequency "
                                f"pi/dt = {np.pi / dt:.6g} rad/s")
        sos = scipy_signal().butter(self.order, [self.low, self.high], "bandpass", fs=2 * np.pi / dt, output="sos")
        pad = _impulse_length(sos, dt, self.high - self.low)
        k = np.arange(-pad, n + pad)
        filtered = [scipy_signal().sosfiltfilt(sos, np.pad(x, pad), padlen=0) for x in (p.response, p.force)]
        return p._with(self.label, t=t0 + k * dt, response=filtered[0], force=filtered[1])


def _impulse_length(sos: np.ndarray, dt: float, bandwidth: float) -> int:
    """Samples until the impulse response of ``sos`` holds all but 1e-12 of its energy."""
    n = max(64, int(200 * 2 * np.pi / (bandwidth * dt)))  # some hundred periods of the envelope
    impulse = np.zeros(n)
    impulse[0] = 1.0
    e = np.cumsum(scipy_signal().sosfilt(sos, impulse) ** 2)
    return int(np.searchsorted(e, e[-1] * (1 - 1e-12))) + 1


@dataclass(frozen=True)
class Processing:
    """A named sequence of processing steps.

    Parameters
    ----------
    steps : tuple
        Steps (callables ``Processed -> Processed`` with a ``label``), applied in order.
    name : str
        Name for reports (``"paper"``, ``"best"``, ...).
    """

    steps: tuple = ()
    name: str = "custom"

    def __post_init__(self) -> None:
        steps = tuple(self.steps)
        for s in steps:
            if not callable(s) or not hasattr(s, "label"):
                raise AnalysisError(f"processing steps must be step objects (IntegrateVelocity, GateForce, ...), "
                                    f"got {s!r}")
        object.__setattr__(self, "steps", steps)

    def then(self, *steps) -> "Processing":
        """This processing followed by ``steps``.

        Parameters
        ----------
        *steps
            Further steps.
        """
        return Processing(self.steps + tuple(steps), self.name)

    def __call__(self, p: Processed) -> Processed:
        """Apply every step to ``p`` in order."""
        for step in self.steps:
            p = step(p)
        return p

    def __repr__(self) -> str:
        return f"Processing({self.name!r}: {' > '.join(s.label for s in self.steps) or 'no steps'})"


def transfer_function(p: Processed) -> FRF:
    """``H = Z/F`` of a processed pair (:func:`febeam.frequency.spectral.frf`).

    Parameters
    ----------
    p : Processed
        The processed response and force.  Without :class:`TargetTransform`
        among its steps, T⁻¹ is applied here.

    Returns
    -------
    FRF
        On the band of :class:`SelectBand` when one ran, else on the FFT grid
        ``2 pi k / T`` (Δf = 1/T, the paper's eq. 4-11).
    """
    omega = None if p.band is None else np.linspace(*p.band)
    return frf(p.t, p.force, p.response, 0.0 if p.target else p.omega_i, omega)
