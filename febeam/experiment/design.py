"""Design a test as it will be measured: ``febeam design`` as a function.

:func:`design` takes a loaded model with ``[experiment]`` and ``[measurement]``
tables and, per target mode, says what the instruments will deliver: the
mode's pole and optimal decay exponent with its uncertainty (from the
measured spread of ζ), the recommended drive, the peak motion, the usable
record before the response sinks into the noise floor, and Q_eff noise-free
and as measured — the median and 5–95 % band of a seeded Monte Carlo over
noise realisations and over ζ drawn from its measured spread, so that ωi is
mis-set as it would be in the lab.  It returns one immutable
:class:`DesignResult`.

How it is computed
------------------
* The response is simulated once per decay exponent (exact modal
  superposition in the z frame, as ``febeam run``) and passed once through
  the chain without noise and without ADC (:func:`febeam.measurement.measure`:
  band limit, anti-alias filter, resampling).
* Noise is additive: a realisation is that noise-free record plus each
  sensor's noise drawn exactly as :func:`~febeam.measurement.measure` draws it
  (same generator calls), then the ADC (clipping, quantisation), then the
  chain's processing preset and one FRF.  A realisation therefore costs one
  FRF, not one simulation.
* ζ drawn from its spread.  A structure of damping ζ' driven and processed
  at ωi sees the same z-frame dynamics as the nominal model (ζ) at
  ``ωi + ωn (ζ - ζ')`` (the growth rate of z is ``ωi - ζωn``; ωd changes by
  ``ωn ζ δζ``, negligible), so each draw is simulated on the nominal model at
  its shifted ωi.  The physical response depends on ωi only through the load
  during the burst, so it is interpolated linearly between simulated decay
  exponents; the relative error is below ``(Δ t_b)^2 / 8`` for nodes Δ apart
  and a burst of length t_b (about 3e-3 for the bundled models).  Draws are
  clipped at ±4 sd.
* The usable record T_u: the noise-free recorded envelope, ``A e^{-ζωn t}``
  with A fitted after the burst, meets the channel's noise rms (sensor noise
  and quantisation, ``sqrt(σ² + LSB²/12)``) at
  :func:`febeam.measurement.usable_record`; the "best" processing truncates
  there.  The same T_u is used for every ωi and every draw: it is what the
  planner fixes before the test.
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from dataclasses import dataclass, field

import numpy as np

from .. import _checks
from ..errors import AnalysisError
from ..frequency import qeff as qeff_mod
from ..frequency import spectral
from ..frequency.theory import record_limit
from ..measurement import (MeasurementChain, Processed, best_processing, measure, paper_processing,
                           transfer_function, usable_record)
from ..measurement.measure import _digitise, _noise
from ..measurement.sensors import MOTION_QUANTITIES, Sensor
from ..numerics.analytic import hilbert_envelope
from ..numerics.exponential import exp_scaled
from ..transient import Output, simulate
from . import run as _run

DRIVES = ("recommended", "file")
RANGE_USE = 0.8  # the recommended drive keeps the peak within this fraction of a sensor's range
CLIP_SD = 4.0  # zeta draws are clipped at this many standard deviations
Z_GROWTH_LIMIT = 600.0  # largest exponent (omega_i - omega_i*_j) t of a mode's growth in z simulated: e^600 ~ 4e260
_ENVELOPE_POINTS = 2000


# ------------------------------------------------------------------ results
@dataclass(frozen=True, eq=False)
class QeffPoint:
    """Q_eff at one decay exponent: noise-free and as measured.

    Attributes
    ----------
    omega_i : float
        Decay exponent set by the planner [rad/s].
    q_ideal : float or None
        Noise-free Q_eff of the whole record, displacement at the model's
        output (``febeam run``'s value).
    q_ideal_usable : float or None
        The same, the record truncated at the usable record T_u.
    q_clean : float or None
        Through the measurement chain without noise or ADC (sensor band,
        anti-alias filter, resampling, processing preset).
    q_median, q_low, q_high : float or None
        Median and 5 % / 95 % quantiles over the Monte Carlo realisations.
    n_failed : int
        Realisations for which no Q_eff could be read (a band edge outside
        the band, no peak): left out of the quantiles.
    q : ndarray, shape (n_mc,)
        Q_eff of each realisation (NaN where it failed).
    """

    omega_i: float
    q_ideal: float | None
    q_ideal_usable: float | None
    q_clean: float | None
    q_median: float | None
    q_low: float | None
    q_high: float | None
    n_failed: int
    q: np.ndarray

    def as_dict(self) -> dict:
        """The scalar fields as a JSON-ready dict."""
        return {k: getattr(self, k) for k in ("omega_i", "q_ideal", "q_ideal_usable", "q_clean", "q_median",
                                               "q_low", "q_high", "n_failed")}


@dataclass(frozen=True, eq=False)
class ModeDesign:
    """The design of a test of one mode.

    Attributes
    ----------
    mode : int
        1-based mode.
    omega_n : float
        Undamped natural frequency [rad/s].
    zeta : float
        Damping ratio of the pole, ``omega_i* / |omega*|``.
    zeta_sd : float
        Standard deviation of ζ used for the draws (the measured spread; 0 when
        the mode was not measured and none was given).
    omega_r_star, omega_i_star : float
        Real and imaginary part of the pole [rad/s].
    omega_i_star_sd : float
        ``omega_n * zeta_sd`` [rad/s]: how far ωi is mis-set (one sd).
    omega_i_record_optimum : float or None
        ωi of the highest noise-free Q_eff over T_u on the grid (a parabola
        through the three best points) [rad/s]; the burst's law puts it at
        omega_i* (:mod:`febeam.frequency.burst_record`).
    omega0 : float
        Drive (centre) frequency [rad/s].
    cycles : int
        Burst cycles N.
    burst_duration : float
        ``N pi / omega0`` [s].
    amplitude : float
        Drive amplitude F0 [N].
    peaks : dict
        ``{quantity: (peak, time)}`` of |displacement| [m], |velocity| [m/s],
        |acceleration| [m/s^2] at the response sensor and |force| [N] at
        the chosen ωi, noise-free; times [s] after the trigger.
    noise_rms : float
        Noise rms of the response channel, quantisation included (its unit).
    envelope_amplitude : float
        A of the fitted post-burst envelope ``A e^{-ζωn t}`` (response unit).
    usable_record : float
        T_u [s] after the trigger: where that envelope meets ``noise_rms``
        (``inf`` without noise).
    record_length : float
        Length of the record after the trigger [s].
    stop : float
        End of the record that is processed: ``min(T_u, record_length)`` for
        the "best" preset, ``record_length`` for "paper" [s].
    q_law, q_law_usable : float
        ``omega_d T' / 5.566`` with ``T' = T - t_b/2`` for the record and for
        the processed record (:func:`febeam.frequency.theory.record_limit`, ``kind="burst"``).
    chosen : QeffPoint
        Q_eff at ωi = omega_i* (the planner's setting).
    curve : tuple of QeffPoint
        Q_eff against ωi (ascending), ``chosen`` among them.
    best : QeffPoint
        The point of ``curve`` with the highest median as measured.
    envelope_t, envelope : ndarray, shape (n,)
        Times [s] and noise-free envelope of the recorded response at the
        chosen ωi (response unit), for the figure.
    response_quantity, response_unit : str
        What the response sensor records.
    n_clipped : int
        Clipped samples over all realisations at the chosen ωi.
    notes : tuple of str
        What a real setup cannot deliver, and other warnings.
    """

    mode: int
    omega_n: float
    zeta: float
    zeta_sd: float
    omega_r_star: float
    omega_i_star: float
    omega_i_star_sd: float
    omega_i_record_optimum: float | None
    omega0: float
    cycles: int
    burst_duration: float
    amplitude: float
    peaks: dict
    noise_rms: float
    envelope_amplitude: float
    usable_record: float
    record_length: float
    stop: float
    q_law: float
    q_law_usable: float
    chosen: QeffPoint
    curve: tuple[QeffPoint, ...]
    best: QeffPoint
    envelope_t: np.ndarray
    envelope: np.ndarray
    response_quantity: str
    response_unit: str
    n_clipped: int
    notes: tuple[str, ...] = field(default=())

    def as_dict(self) -> dict:
        """JSON-ready fields (keys documented in :mod:`febeam.cli.design`)."""
        d = {k: getattr(self, k) for k in (
            "mode", "omega_n", "zeta", "zeta_sd", "omega_r_star", "omega_i_star", "omega_i_star_sd",
            "omega_i_record_optimum", "omega0", "cycles", "burst_duration", "amplitude", "noise_rms",
            "envelope_amplitude", "record_length", "stop", "q_law", "q_law_usable", "response_quantity",
            "response_unit", "n_clipped")}
        d["usable_record"] = None if math.isinf(self.usable_record) else self.usable_record
        d["peaks"] = {k: {"value": v, "time": t} for k, (v, t) in self.peaks.items()}
        d["chosen"] = self.chosen.as_dict()
        d["best"] = self.best.as_dict()
        d["curve"] = [p.as_dict() for p in self.curve]
        d["notes"] = list(self.notes)
        return d


@dataclass(frozen=True, eq=False)
class DesignResult:
    """What a test of a model's modes will measure (:func:`design`).

    Attributes
    ----------
    model_name : str
    chain : MeasurementChain
        The instruments and acquisition.
    processing : str
        The processing preset, ``"best"`` or ``"paper"``.
    drive : str
        ``"recommended"`` (ω0 at omega_r*, F0 within the ranges) or ``"file"``.
    n_mc : int
        Monte Carlo realisations per decay exponent.
    seed : int
        Seed of the Monte Carlo.
    modes : tuple of ModeDesign
        One per target mode, in the order asked.
    """

    model_name: str
    chain: MeasurementChain
    processing: str
    drive: str
    n_mc: int
    seed: int
    modes: tuple[ModeDesign, ...]

    def mode(self, k: int) -> ModeDesign:
        """The design of mode ``k`` (1-based).

        Parameters
        ----------
        k : int
            Mode number.
        """
        for m in self.modes:
            if m.mode == k:
                return m
        raise AnalysisError(f"no design for mode {k}; designed: {', '.join(str(m.mode) for m in self.modes)}")

    def as_dict(self) -> dict:
        """JSON-ready summary (keys documented in :mod:`febeam.cli.design`)."""
        return {"model": self.model_name, "chain": repr(self.chain), "processing": self.processing,
                "drive": self.drive, "n_mc": self.n_mc, "seed": self.seed,
                "modes": [m.as_dict() for m in self.modes]}

    def report(self) -> str:
        """A table for people: one block per mode."""
        out = [f"design of {self.model_name}: {self.chain!r}, drive {self.drive}, {self.n_mc} realisations "
               f"per omega_i (seed {self.seed})"]
        for m in self.modes:
            out += _mode_report(m, self.n_mc)
        return "\n".join(out)

    def __repr__(self) -> str:
        parts = ", ".join(f"mode {m.mode}: Q_eff {_fmt(m.chosen.q_median)} [{_fmt(m.chosen.q_low)}, "
                          f"{_fmt(m.chosen.q_high)}] at T_u={_fmt(m.usable_record)} s" for m in self.modes)
        return f"DesignResult({self.model_name!r}, {self.processing}, n_mc={self.n_mc}; {parts})"


def _fmt(v, spec: str = ".4g") -> str:
    return "n/a" if v is None or (isinstance(v, float) and math.isnan(v)) else format(v, spec)


def _mode_report(m: ModeDesign, n_mc: int) -> list[str]:
    u = m.response_unit
    c = m.chosen
    lines = [
        "",
        f"mode {m.mode}: omega_n = {m.omega_n:.6g} rad/s, zeta = {m.zeta:.5g} (sd {m.zeta_sd:.3g})",
        f"  pole: omega_r* = {m.omega_r_star:.6g} rad/s, omega_i* = {m.omega_i_star:.5g} +- "
        f"{m.omega_i_star_sd:.3g} rad/s; noise-free record optimum {_fmt(m.omega_i_record_optimum, '.5g')} rad/s "
        "on the grid (the burst's law: omega_i*)",
        f"  drive: burst at omega0 = {m.omega0:.6g} rad/s, N = {m.cycles} cycles ({m.burst_duration:.4g} s), "
        f"F0 = {m.amplitude:.4g} N",
        "  peaks at the sensor: " + ", ".join(
            f"{q} {v:.3g} {un} at {t:.3g} s" for q, un in (("displacement", "m"), ("velocity", "m/s"),
                                                          ("acceleration", "m/s^2"), ("force", "N"))
            for v, t in [m.peaks[q]]),
        f"  {m.response_quantity} noise {m.noise_rms:.3g} {u} rms; envelope {m.envelope_amplitude:.3g} {u} "
        f"e^(-{m.omega_i_star:.4g} t): usable record T_u = {_fmt(m.usable_record)} s of {m.record_length:.4g} s; "
        f"processed to {m.stop:.4g} s",
        f"  Q_eff noise-free: {_fmt(c.q_ideal)} over T (law {m.q_law:.4g}), {_fmt(c.q_ideal_usable)} over "
        f"{m.stop:.4g} s (law {m.q_law_usable:.4g})",
        f"  Q_eff as measured at omega_i*: median {_fmt(c.q_median)}, 5-95 % {_fmt(c.q_low)}..{_fmt(c.q_high)} "
        f"({n_mc - c.n_failed}/{n_mc} read)",
        f"  best omega_i under noise: {m.best.omega_i:.5g} rad/s ("
        + ("= omega_i*" if abs(m.best.omega_i - m.omega_i_star) < 1e-9
           else f"omega_i* {m.best.omega_i - m.omega_i_star:+.3g}") + "), "
        f"median Q_eff {_fmt(m.best.q_median)}",
        "  omega_i [rad/s]  Q ideal(T)  Q ideal(T_u)  Q chain  median     5 %    95 %  failed",
    ]
    for p in m.curve:
        mark = " *" if p is c else ""
        lines.append(f"  {p.omega_i:14.5g}  {_fmt(p.q_ideal):>10}  {_fmt(p.q_ideal_usable):>12}  "
                     f"{_fmt(p.q_clean):>7}  {_fmt(p.q_median):>6}  {_fmt(p.q_low):>6}  {_fmt(p.q_high):>6}  "
                     f"{p.n_failed:6d}{mark}")
    lines += [f"  note: {n}" for n in m.notes]
    return lines


# ---------------------------------------------------------------- helpers
def envelope_fit(t, y, start: float, rate: float, period: float) -> float:
    """Amplitude A of a decaying envelope ``A e^(-rate t)`` fitted to a record after ``start``.

    Parameters
    ----------
    t : array_like, shape (n,)
        Uniform times [s].
    y : array_like, shape (n,)
        Record (any unit); an oscillation whose envelope decays at ``rate``.
    start : float
        Time after which the record is a free decay (the end of the burst) [s].
    rate : float
        Decay rate of the envelope ζωn [1/s], >= 0.
    period : float
        Period of the oscillation [s], > 0.

    Returns
    -------
    float
        The median of ``|y_a(t)| e^(rate t)`` over ten periods from two
        periods after ``start`` (``y_a`` the analytic signal, away from its
        ends); ``|y_a|`` is the envelope of a narrowband oscillation.
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    rate = _checks.non_negative("rate", rate, AnalysisError)
    period = _checks.positive("period", period, AnalysisError)
    env = hilbert_envelope(y)
    lo, hi = start + 2 * period, start + 12 * period
    sel = (t >= lo) & (t <= min(hi, t[-1] - 2 * period))
    if np.count_nonzero(sel) < 4:
        raise AnalysisError(f"the record ({t[-1]:.4g} s) is too short to fit the decay after {start:.4g} s")
    return float(np.median(env[sel] * np.exp(rate * t[sel])))


def _q(H, search) -> float:
    """Q_eff of a curve or NaN when none can be read."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            return float(qeff_mod.qeff(H, search=search).q_eff)
        except AnalysisError:
            return math.nan


def _n_freq(lo: float, hi: float, T: float) -> int:
    """Frequencies on the band: 16 per record bin 2 pi / T, 401..20001 (as ``febeam run``)."""
    return int(min(max(round((hi - lo) / (2 * math.pi / T / 16)) + 1, 401), 20001))


@dataclass(frozen=True, eq=False)
class _Node:
    """One simulated decay exponent: the noise-free record through the chain and the ideal Q_eff."""

    omega_i: float
    channels: dict  # sensor name -> noise-free recorded values (scaled to the drive amplitude later)
    q_ideal: float
    q_ideal_usable: float | None
    motion: dict  # physical histories at the sensor (simulation grid)
    note: str = ""  # why the ideal Q_eff is missing or unreliable


def _simulate_node(system, plan, wi: float, sensor: Sensor, clean: MeasurementChain) -> tuple[_Node, tuple]:
    """The node at ``wi`` and the record times, ideal z and f (for the truncated ideal Q_eff)."""
    t = plan.t
    load = _run._decayed(plan.load, wi)
    outs = [Output(plan.output, name="response")] + [Output(sensor.at, q, name=q) for q in MOTION_QUANTITIES]
    res = simulate(system, load, t, method=plan.integrator, outputs=outs, shift=wi, progress=f"omega_i = {wi:g}")
    z, f = res["response"], plan.load.signal(t)
    H = spectral.frf(t, f, z, 0.0, omega=plan.omega_grid)
    q, note = _run._qeff(H, plan.search, plan.load.signal)
    zd, zv, za = (res[q] for q in MOTION_QUANTITIES)
    # physical motion from the z frame: x = e^{-wi t} z, and the product rule for its derivatives
    motion = {"displacement": exp_scaled(t, zd, wi, sign=-1),
              "velocity": exp_scaled(t, zv - wi * zd, wi, sign=-1),
              "acceleration": exp_scaled(t, za - 2 * wi * zv + wi * wi * zd, wi, sign=-1),
              "force": np.asarray(res.loads[:, 0], dtype=float)}
    rec = measure(t, {sensor.quantity: motion[sensor.quantity], "force": motion["force"]}, clean, 0)
    channels = {name: np.asarray(c.values) for name, c in rec.channels.items()}
    return _Node(wi, channels, math.nan if q is None else float(q.q_eff), None, motion, note), (rec.t, z, f)


def _ideal_usable(plan, tzf, stop: float) -> float:
    t, z, f = tzf
    keep = plan.t <= stop
    lo, hi = plan.band
    H = spectral.frf(plan.t[keep], f[keep], z[keep], 0.0, omega=np.linspace(lo, hi, _n_freq(lo, hi, stop)))
    return _q(H, plan.search)


def _quantiles(q: np.ndarray):
    ok = q[np.isfinite(q)]
    if ok.size == 0:
        return None, None, None
    lo, med, hi = np.percentile(ok, [5.0, 50.0, 95.0])
    return float(med), float(lo), float(hi)


# ------------------------------------------------------------------ design
def design(model, *, modes=None, n_mc: int = 200, seed: int = 0, drive: str = "recommended",
           omega_i=(), n_grid: int = 13, zeta_sd: float | None = None, force_limit: float | None = None,
           target_peak: float | None = None, chain: MeasurementChain | None = None,
           progress: bool | None = None) -> DesignResult:
    """What a test of the model's modes will measure, noise and a mis-set ωi included.

    Parameters
    ----------
    model : Model
        From :func:`febeam.load_model`, with ``[experiment]`` and (unless
        ``chain`` is given) ``[measurement]`` tables.
    modes : sequence of int, optional
        1-based target modes (default: the file's ``target_mode``).
    n_mc : int
        Monte Carlo realisations per decay exponent, >= 1.
    seed : int
        Seed; realisation k of mode K draws its noise from
        ``numpy.random.default_rng((seed, K, k))`` exactly as
        :func:`febeam.measurement.measure` would, the ζ draws from
        ``default_rng((seed, K, -1 mod 2**32))``.  The same seed gives the same result.
    drive : {"recommended", "file"}
        ``"recommended"``: ω0 at omega_r* of the mode, the file's N, F0 for
        ``target_peak``, else ``force_limit`` (every e-fold of F0 lengthens
        the usable record by 1/(ζωn)), else the file's; capped by
        ``force_limit`` and at 80 % of each sensor's range.  ``"file"``: the file's ω0, N and F0.
    omega_i : sequence of float
        Further decay exponents [rad/s] to report (with ``drive="file"`` and
        the file's target mode, the file's list is added too).
    n_grid : int
        Decay exponents on the local grid around omega_i*, spaced
        ``0.5 / T'`` (T' the processed record less half the burst), >= 1.
    zeta_sd : float, optional
        Standard deviation of ζ for the draws (default: the measured spread
        for the measured mode, else 0).
    force_limit : float, optional
        Largest force the shaker can deliver [N].
    target_peak : float, optional
        Wanted peak of the response sensor's quantity (its unit).
    chain : MeasurementChain, optional
        The instruments (default: the model file's ``[measurement]``).
    progress : bool, optional
        Progress bar (default: when stderr is a terminal).

    Returns
    -------
    DesignResult

    Notes
    -----
    Module docstring.  Q_eff is :math:`\\omega_p/\\Delta\\omega` (eq. 2-5) of
    the FRF of the processed target signals; noise-free over a record T' of
    constant-amplitude z it is :math:`\\omega_d T'/5.566`
    (:mod:`febeam.frequency.burst_record`).
    """
    exp = getattr(model, "experiment", None)
    if exp is None:
        raise AnalysisError(f"model {model.name!r} has no [experiment] table: nothing to design")
    chain = chain if chain is not None else getattr(model, "measurement", None)
    if chain is None:
        raise AnalysisError(f"model {model.name!r} has no [measurement] table: add the instruments (see "
                            "models/README.md) or pass chain=")
    if not isinstance(chain, MeasurementChain):
        raise AnalysisError(f"chain must be a MeasurementChain, got {type(chain).__name__}")
    _checks.one_of("drive", drive, DRIVES, AnalysisError)
    n_mc = _checks.count("n_mc", n_mc, 1, AnalysisError)
    n_grid = _checks.count("n_grid", n_grid, 1, AnalysisError)
    seed = _checks.count("seed", seed, 0, AnalysisError)
    for name, v in (("force_limit", force_limit), ("target_peak", target_peak)):
        if v is not None:
            _checks.positive(name, v, AnalysisError)
    if zeta_sd is not None:
        _checks.non_negative("zeta_sd", zeta_sd, AnalysisError)
    extra = tuple(_checks.non_negative("omega_i", v, AnalysisError) for v in omega_i)
    targets = (exp.target_mode,) if modes is None else tuple(modes)
    if not targets:
        raise AnalysisError("modes must name at least one mode")
    results = tuple(_design_mode(model, chain, _checks.count("mode", k, 1, AnalysisError), n_mc=n_mc, seed=seed,
                                 drive=drive, extra=extra, n_grid=n_grid, zeta_sd=zeta_sd,
                                 force_limit=force_limit, target_peak=target_peak, progress=progress)
                    for k in targets)
    return DesignResult(model.name, chain, chain.processing, drive, n_mc, seed, results)


def _response_sensor(chain: MeasurementChain) -> Sensor:
    for s in chain.sensors:
        if s.quantity in MOTION_QUANTITIES:
            return s
    raise AnalysisError(f"the measurement chain has no response sensor; it has {', '.join(s.name for s in chain.sensors)}")


def _design_mode(model, chain, K, *, n_mc, seed, drive, extra, n_grid, zeta_sd, force_limit, target_peak, progress):
    from ..progress import track

    exp = model.experiment
    notes: list[str] = []
    sensor = _response_sensor(chain)
    probe = _run._plan(model, (), None, None, max(K, 6), False, 1, 16)
    if K > probe.poles.n_modes:
        raise AnalysisError(f"mode must be in 1..{probe.poles.n_modes}, got {K}")
    omega_n = float(probe.modal.omega[K - 1])
    wr, wi_star = float(probe.poles.omega_r[K - 1]), float(probe.poles.omega_i[K - 1])
    zeta = wi_star / math.hypot(wr, wi_star)
    fs = chain.acquisition.sample_rate_hz
    if fs is not None and wr / (2 * math.pi) >= chain.acquisition.passband * fs / 2:
        raise AnalysisError(
            f"mode {K} at {wr / (2 * math.pi):.5g} Hz lies above the acquisition's passband "
            f"({chain.acquisition.passband:g} x fs/2 = {chain.acquisition.passband * fs / 2:.5g} Hz): "
            "raise [measurement] sample_rate_hz")
    if drive == "file":
        exp_k = dataclasses.replace(exp, target_mode=K, omega_i=exp.omega_i if K == exp.target_mode else ())
    else:
        exp_k = dataclasses.replace(exp, omega0=wr, target_mode=K, omega_i=())
    model_k = dataclasses.replace(model, experiment=exp_k)
    system = model.system
    measured = getattr(model, "measured", None)
    if zeta_sd is None:
        zeta_sd = measured.zeta_sd if measured is not None and measured.mode == K else 0.0
        if zeta_sd > 0.0 and len(measured.zeta) < 10:
            notes.append(f"the spread of zeta comes from {len(measured.zeta)} tests: the sd itself is uncertain by "
                         f"about {1 / math.sqrt(2 * (len(measured.zeta) - 1)):.0%}")
        if zeta_sd == 0.0:
            notes.append(f"mode {K} has no measured spread of zeta: omega_i is taken as exactly omega_i* "
                         "(pass zeta_sd to draw it)")
    wi_sd = omega_n * zeta_sd
    # In z every mode j grows or decays as e^{(omega_i - omega_i*_j) t}: keep the slowest-decaying one
    # representable over the simulated record (a higher target mode makes the lower ones grow in z).
    wi_hi = max(2.0 * wi_star + CLIP_SD * wi_sd, *extra, 0.0)
    growth = wi_hi - float(np.min(probe.poles.omega_i))
    duration = None
    if growth > 0 and growth * exp_k.duration > Z_GROWTH_LIMIT:
        duration = Z_GROWTH_LIMIT / growth
        notes.append(f"at omega_i up to {wi_hi:.4g} rad/s the slowest-decaying mode grows in z as "
                     f"e^({growth:.4g} t): simulated over {duration:.4g} s instead of the file's {exp_k.duration:g} s")
        acq = chain.acquisition
        if acq.record_length is not None and acq.record_length >= duration:
            chain = MeasurementChain(chain.sensors, dataclasses.replace(acq, record_length=None), chain.processing)
    plan = _run._plan(model_k, extra, duration, None, max(K, 6), False, 1, 16)
    t_b = exp_k.cycles * math.pi / exp_k.omega0 if exp_k.signal == "burst" else None
    if t_b is None:
        raise AnalysisError("design reads Q_eff of a tone burst; the file's [experiment] signal is \"cf\" (a "
                            "continuous drive gives one spectral line per run: sweep omega0 with `febeam sweep`)")
    clean = chain.noise_free().with_force()  # no noise, no ADC range; an ideal force channel if none
    force_name = next((s.name for s in chain.sensors if s.quantity == "force"), "force")

    # 1. the planner's setting, omega_i*: the drive amplitude, the peaks, the usable record
    chosen, tzf = _simulate_node(system, plan, wi_star, sensor, clean)
    if chosen.note:
        notes.append(f"noise-free Q_eff over the whole record at omega_i*: {chosen.note}")
    motion = chosen.motion
    t_rec = tzf[0]
    F_file = exp_k.amplitude
    peak_resp = float(np.max(np.abs(chosen.channels[sensor.name])))
    F0 = F_file
    if drive == "recommended":
        if target_peak is not None:
            F0 = F_file * target_peak / peak_resp
        elif force_limit is not None:  # all the shaker gives: each e-fold of F0 adds 1/(zeta omega_n) to T_u
            F0 = force_limit
        caps = []
        if force_limit is not None:
            caps.append((force_limit, f"the shaker's force limit {force_limit:g} N"))
        if sensor.full_scale is not None:
            caps.append((RANGE_USE * sensor.full_scale / peak_resp * F_file,
                         f"{RANGE_USE:.0%} of the {sensor.name} range {sensor.full_scale:g} {sensor.unit}"))
        fsens = next((s for s in chain.sensors if s.quantity == "force"), None)
        if fsens is not None and fsens.full_scale is not None:
            caps.append((RANGE_USE * fsens.full_scale, f"{RANGE_USE:.0%} of the force sensor range "
                                                        f"{fsens.full_scale:g} N"))
        for cap, why in caps:
            if F0 > cap:
                F0 = cap
                notes.append(f"F0 capped at {cap:.4g} N: {why}")
    elif force_limit is not None and F0 > force_limit:
        notes.append(f"the file's F0 = {F0:g} N exceeds the shaker's force limit {force_limit:g} N")
    if target_peak is not None and F0 < F_file * target_peak / peak_resp * (1 - 1e-12):
        notes.append(f"the wanted peak {target_peak:g} {sensor.unit} needs "
                     f"F0 = {F_file * target_peak / peak_resp:.4g} N, more than the limits allow")
    scale = F0 / F_file
    peaks = {}
    for q, x in motion.items():
        k = int(np.argmax(np.abs(x)))
        peaks[q] = (float(abs(x[k]) * scale), float(plan.t[k]))
    for s in chain.sensors:
        if s.full_scale is not None and peaks[s.quantity][0] > s.full_scale:
            notes.append(f"the {s.name} peak {peaks[s.quantity][0]:.3g} {s.unit} exceeds its range "
                         f"{s.full_scale:g} {s.unit}: the record will clip")

    # the channel's noise as recorded (the real chain once), quantisation included
    rec = measure(plan.t, {sensor.quantity: scale * motion[sensor.quantity], "force": scale * motion["force"]},
                  chain, np.random.default_rng((seed, K, 0)))
    ch = rec.channel(sensor.name)
    sigma = math.hypot(ch.noise_rms, ch.lsb / math.sqrt(12.0))
    record_end = float(t_rec[-1])
    y_chosen = scale * chosen.channels[sensor.name]
    post = t_rec >= 0.0
    A = envelope_fit(t_rec[post], y_chosen[post], t_b, wi_star, 2 * math.pi / wr)
    T_u = usable_record(A, sigma, wi_star)
    if chain.processing == "best":
        stop = min(T_u, record_end)
        if T_u <= t_b + 4 * math.pi / wr:
            notes.append(f"the response is at the noise floor ({sigma:.3g} {sensor.unit}) by the end of the burst "
                         f"(T_u = {T_u:.3g} s): raise F0 or use a quieter sensor")
            stop = min(record_end, t_b + 4 * math.pi / wr)
        elif T_u > record_end:
            notes.append(f"the record ({record_end:.4g} s) ends before the response reaches the noise floor "
                         f"(T_u = {T_u:.4g} s): a longer record would raise Q_eff")
    else:
        stop = record_end
        if T_u < record_end:
            notes.append(f"the paper's processing transforms the whole record, {record_end - T_u:.3g} s of it "
                         "past the noise floor, where T^-1 multiplies noise by e^(omega_i t)")
    T_eff = stop - t_b / 2
    q_law_usable = float(record_limit(wr, T_eff, "burst"))
    q_law = float(record_limit(wr, plan.duration - t_b / 2, "burst"))

    # 2. the decay exponents to report and to simulate (brackets for the zeta draws)
    h = 0.5 / T_eff
    half = (n_grid - 1) // 2
    grid = [wi_star + h * (k - half) for k in range(n_grid)]
    reported = sorted({round(v, 12) for v in [*grid, *plan.omegas] if 0.0 <= v <= wi_hi})
    margin = CLIP_SD * wi_sd
    sim_at = list(reported)
    if margin > 0:
        for v in reported:
            for side in (-1, 1):
                if not any(0 < side * (u - v) <= 1.5 * margin for u in sim_at) and v + side * margin >= 0:
                    sim_at.append(v + side * margin)
    sim_at = sorted(set(sim_at))
    nodes = {}
    for v in track(sim_at, desc="simulate", show=progress):
        if abs(v - wi_star) < 1e-12:
            node, zf = chosen, tzf
        else:
            node, zf = _simulate_node(system, plan, v, sensor, clean)
        if v in reported:
            node = dataclasses.replace(node, q_ideal_usable=_ideal_usable(plan, zf, stop), motion=None)
        else:
            node = dataclasses.replace(node, motion=None)
        nodes[v] = node
    node_w = np.array(sim_at)

    # 3. the Monte Carlo: noise and zeta draws, one FRF per realisation
    draws = np.random.default_rng((seed, K, 2**32 - 1)).standard_normal(n_mc)
    delta = omega_n * zeta_sd * np.clip(draws, -CLIP_SD, CLIP_SD)  # omega_n (zeta - zeta'): the mis-set omega_i
    keep = t_rec <= stop
    proc = (best_processing(gate=t_b, stop=stop, band=plan.band, points=_n_freq(*plan.band, T_eff))
            if chain.processing == "best" else paper_processing())
    points, n_clipped = [], 0
    for v in track(reported, desc="Monte Carlo", show=progress):
        clean_q = _process(t_rec[keep], {n: scale * a[keep] for n, a in nodes[v].channels.items()}, sensor,
                           force_name, v, proc, plan.search)
        qs, clipped = monte_carlo(chain, nodes, node_w, v + delta, scale, fs or 1.0 / plan.dt, t_rec, keep,
                                  sensor, force_name, proc, plan.search, (seed, K))
        if abs(v - wi_star) < 1e-9:
            n_clipped += clipped
        med, lo, hi = _quantiles(qs)
        nd = nodes[v]
        points.append(QeffPoint(v, None if math.isnan(nd.q_ideal) else nd.q_ideal,
                                None if nd.q_ideal_usable is None or math.isnan(nd.q_ideal_usable)
                                else nd.q_ideal_usable,
                                None if math.isnan(clean_q) else clean_q, med, lo, hi,
                                int(np.count_nonzero(~np.isfinite(qs))), qs))
    point_at = {p.omega_i: p for p in points}
    chosen_pt = point_at[round(wi_star, 12)] if round(wi_star, 12) in point_at else min(
        points, key=lambda p: abs(p.omega_i - wi_star))
    best = max((p for p in points if p.q_median is not None), key=lambda p: p.q_median, default=chosen_pt)
    if n_clipped:
        notes.append(f"{n_clipped} samples clipped over the {n_mc} realisations at omega_i*")
    if best is not chosen_pt and best.q_median is not None and chosen_pt.q_median is not None:
        notes.append(f"under noise the highest median Q_eff ({best.q_median:.4g}) is at omega_i = "
                     f"{best.omega_i:.5g} rad/s, not at omega_i* ({chosen_pt.q_median:.4g}); the difference is "
                     + ("within" if best.q_low is not None and chosen_pt.q_median >= best.q_low else "outside")
                     + " the 5-95 % band")
    env = hilbert_envelope(y_chosen[post])
    shown = t_rec[post] <= min(record_end - 4 * math.pi / wr, max(3.0 * stop, stop + 0.5))  # no end effect
    stride = max(1, np.count_nonzero(shown) // _ENVELOPE_POINTS)
    env_t, env = t_rec[post][shown][::stride].copy(), env[shown][::stride].copy()
    for a in (env_t, env):
        a.setflags(write=False)
    return ModeDesign(
        mode=K, omega_n=omega_n, zeta=zeta, zeta_sd=float(zeta_sd), omega_r_star=wr, omega_i_star=wi_star,
        omega_i_star_sd=wi_sd, omega_i_record_optimum=_parabola_max(points), omega0=exp_k.omega0,
        cycles=exp_k.cycles, burst_duration=t_b, amplitude=F0, peaks=peaks, noise_rms=sigma,
        envelope_amplitude=A, usable_record=T_u, record_length=record_end, stop=stop, q_law=q_law,
        q_law_usable=q_law_usable, chosen=chosen_pt, curve=tuple(points), best=best, envelope_t=env_t,
        envelope=env, response_quantity=sensor.quantity, response_unit=sensor.unit, n_clipped=n_clipped,
        notes=tuple(notes + list(plan.notes)))


def _parabola_max(points) -> float | None:
    """ωi of the largest noise-free Q_eff over the processed record, a parabola through the three best."""
    pts = [(p.omega_i, p.q_ideal_usable) for p in points if p.q_ideal_usable is not None]
    if len(pts) < 3:
        return None
    w, q = map(np.array, zip(*pts))
    k = int(np.argmax(q))
    if k == 0 or k == len(q) - 1:
        return float(w[k])
    c = np.polyfit(w[k - 1:k + 2], q[k - 1:k + 2], 2)
    return float(-c[1] / (2 * c[0])) if c[0] < 0 else float(w[k])


def monte_carlo(chain, nodes, node_w, omega_i, scale, fs, t, keep, sensor, force_name, proc, search, key):
    """Q_eff of realisations: the noise-free record at each decay exponent plus the chain's noise, one FRF each.

    Parameters
    ----------
    chain : MeasurementChain
        The instruments.
    nodes : dict
        Simulated decay exponent [rad/s] -> node with the noise-free recorded channels.
    node_w : ndarray
        The node decay exponents, ascending [rad/s].
    omega_i : ndarray, shape (n,)
        Decay exponent of each realisation (drive and processing) [rad/s].
    scale : float
        Drive amplitude over the simulated one.
    fs : float
        Sampling rate [Hz].
    t : ndarray
        Record times [s].
    keep : ndarray of bool
        Samples processed (up to the usable record).
    sensor : Sensor
        The response sensor.
    force_name : str
        Name of the force channel.
    proc : Processing
        The processing steps.
    search : (float, float)
        Frequency range of the peak [rad/s].
    key : tuple of int
        Realisation k draws from ``numpy.random.default_rng((*key, k))``.

    Returns
    -------
    q : ndarray, shape (n,)
        Q_eff per realisation, NaN where none could be read (read-only).
    n_clipped : int
        Clipped samples over all realisations.
    """
    qs = np.full(len(omega_i), math.nan)
    n_clipped = 0
    for k, w in enumerate(omega_i):
        values, clipped = _realisation(chain, nodes, node_w, float(w), scale, fs, np.random.default_rng((*key, k)))
        n_clipped += clipped
        qs[k] = _process(t[keep], {n: a[keep] for n, a in values.items()}, sensor, force_name, float(w), proc, search)
    qs.setflags(write=False)
    return qs, n_clipped


def _realisation(chain, nodes, node_w, w, scale, fs, rng):
    """The recorded channels of one realisation at decay exponent ``w``: interpolated record, noise, ADC."""
    j = int(np.clip(np.searchsorted(node_w, w) - 1, 0, max(len(node_w) - 2, 0)))
    if len(node_w) == 1:
        a, lo, hi = 0.0, node_w[0], node_w[0]
    else:
        lo, hi = node_w[j], node_w[j + 1]
        a = float(np.clip((w - lo) / (hi - lo), 0.0, 1.0))
    out, clipped = {}, 0
    n0, n1 = nodes[lo].channels, nodes[hi].channels
    for s in chain.sensors:  # the generator calls of measure(): one noise draw per sensor, in order
        y = scale * ((1 - a) * n0[s.name] + a * n1[s.name]) if a else scale * n0[s.name]
        noise, _, _ = _noise(s, y.size, fs, rng)
        d = _digitise(s, y + noise, chain.acquisition.bits)
        out[s.name], clipped = d.values, clipped + d.n_clipped
    for name in n0:
        if name not in out:  # the ideal force channel of a chain without a force sensor
            out[name] = scale * ((1 - a) * n0[name] + a * n1[name])
    return out, clipped


def _process(t, channels, sensor, force_name, w, proc, search) -> float:
    try:
        p = proc(Processed(t, channels[sensor.name], channels[force_name], sensor.quantity, w))
        return _q(transfer_function(p), search)
    except (AnalysisError, FloatingPointError):
        return math.nan
