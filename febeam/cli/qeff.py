"""``febeam qeff FILE``: Q_eff of a recorded time series (``febeam simulate --out``, ``febeam run``'s
``timeseries.npz``, or any .npz/.csv record; format: :mod:`febeam.io.records`).

Without ``--omega`` the FRF is evaluated only where the load carries the excitation (the band of
the recorded load, a burst's main lobe, intersected with that of the target load, which noise
amplified by ``e^(omega_i t)`` can spread over the whole spectrum), and Q_eff is read in the
window around the dominant resonance of the response spectrum there (or the one nearest
``--mode-omega``), :func:`febeam.frequency.qeff.resonance_window`.  A peak on a zero of the load
spectrum is refused, and a Q_eff at the record's bound (``omega_p T / 5.566``) is flagged
unresolved.  ``--band-pass`` isolates the target mode when a lower mode grows in z
(:func:`febeam.frequency.qeff.band_passed`).

``--gate`` and ``--stop`` process a measured record as ``febeam design`` does (the "best" preset,
:func:`febeam.measurement.best_processing`): the load zeroed after the burst, where the drive is 0
and the force sensor records noise that ``e^(omega_i t)`` amplifies, and the record cut at its usable
length T_u (:func:`febeam.measurement.usable_record`), past which the response is below its noise
floor.  Both apply to the recorded signals, before ``--band-pass`` and the transform
(:func:`febeam.cli._time_records.usable_span`).

A velocity channel gives the same Q_eff as displacement (the two FRFs differ by the factor
``|i omega - omega_i|``, nearly constant across a peak) and is the better choice: a displacement
integrated from velocity keeps an offset that ``e^(omega_i t)`` amplifies without bound at
omega_i > 0 (the paper's processing; :class:`febeam.measurement.processing.IntegrateVelocity`).
"""

from __future__ import annotations

import argparse
import dataclasses
import warnings

import numpy as np

from .. import budget
from ..frequency import qeff as _qeff
from ..frequency import spectral
from ..errors import AnalysisError
from ..io.records import TARGET_PREFIX, read_record
from ._common import add_json_arg, print_json
from ._time_records import Span, is_uff, response_channel, usable_span

#: Memory of the chirp-z transforms per frequency point (complex FFT buffers of two signals) [bytes].
CZT_BYTES_PER_POINT = 128

HELP = "Q_eff of a recorded time series (columns t, load and a response) for a given omega_i"


def _window_arg(text: str) -> tuple[float, float]:
    parts = text.split(":")
    try:
        lo, hi = (float(p) for p in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be low:high [rad/s], got {text!r}") from None
    if not lo < hi:
        raise argparse.ArgumentTypeError(f"needs low < high, got {text!r}")
    return lo, hi


def _finite_arg(text: str) -> float:
    """argparse type: a finite number."""
    try:
        v = float(text)
    except ValueError:
        v = float("nan")
    if not np.isfinite(v):
        raise argparse.ArgumentTypeError(f"must be a finite number [rad/s], got {text!r}")
    return v


def _positive_arg(text: str) -> float:
    """argparse type: a finite number > 0."""
    v = _finite_arg(text)
    if not v > 0:
        raise argparse.ArgumentTypeError(f"must be a number > 0 [rad/s], got {text!r}")
    return v


def _seconds_or_auto(text: str) -> float | str:
    """argparse type of ``--gate`` and ``--stop``: ``auto`` or a finite time >= 0 [s]."""
    if text.strip().lower() == "auto":
        return "auto"
    try:
        v = float(text)
    except ValueError:
        v = float("nan")
    if not (np.isfinite(v) and v >= 0):
        raise argparse.ArgumentTypeError(f"must be a time >= 0 [s] after the trigger, or 'auto', got {text!r}")
    return v


def check_points(points: int, n_samples: int) -> None:
    """Refuse a ``--points`` below 11 or one whose chirp-z transforms of ``n_samples`` samples do not fit in memory."""
    if points < 11:
        raise AnalysisError(f"--points must be >= 11, got {points}")
    budget.require_memory("--points", points, CZT_BYTES_PER_POINT * (points + n_samples),
                          "the chirp-z transforms of the load and the response")


def check_window(omega, t) -> None:
    """Refuse an ``--omega`` window beyond the record's Nyquist frequency pi/dt."""
    if omega is None:
        return
    nyquist = np.pi / float(t[1] - t[0])
    if omega[1] > nyquist or omega[0] < 0:
        raise AnalysisError(f"--omega {omega[0]:g}:{omega[1]:g} must lie within 0..pi/dt = {nyquist:.6g} rad/s "
                            "(the record's Nyquist frequency)")


def band_pass_arg(t, load, resp, band, omega_i):
    """:func:`febeam.frequency.qeff.band_passed` with its errors naming ``--band-pass``."""
    try:
        return _qeff.band_passed(t, load, resp, band, omega_i)
    except AnalysisError as exc:
        raise AnalysisError(f"--band-pass {band[0]:g}:{band[1]:g}: {exc}") from None


def add_args(parser: argparse.ArgumentParser) -> None:
    """Declare the options of this subcommand on ``parser``."""
    parser.add_argument("file", metavar="FILE", nargs="+", help="time series, .csv or .npz (keys t, load, responses) "
                        "or UFF58 .uff/.unv; several records (files, or hits in a UFF file) are averaged (H1/H2)")
    parser.add_argument("--estimator", choices=("H1", "H2"), default="H1", help="FRF estimator of several records")
    parser.add_argument("--omega-i", type=_finite_arg, help="decay exponent [rad/s]: picks the file's record at this "
                        "omega_i (within 0.1 %%; a run's file holds several); needed when the file records none")
    parser.add_argument("--response", help="response column (default: the only one besides t and load); a velocity "
                        "gives the same Q_eff as displacement and is preferred: velocity integrated to displacement "
                        "keeps an offset that e^(omega_i t) amplifies")
    parser.add_argument("--load", default="load", help="load column (default 'load')")
    parser.add_argument("--omega", type=_window_arg, metavar="LOW:HIGH",
                        help="frequency window [rad/s] (default: where the recorded and the target load spectra are "
                        "both above 10%% of their peaks, then the window around the dominant resonance there)")
    parser.add_argument("--band-pass", type=_window_arg, metavar="LOW:HIGH",
                        help="zero-phase band-pass [rad/s] of the recorded load and response before the transform, "
                        "the record's end cut where the filter rings: isolates the target mode when a lower one "
                        "grows in z (omega_i above its omega_i*)")
    parser.add_argument("--mode-omega", type=_positive_arg, metavar="OMEGA",
                        help="frequency of the mode to measure [rad/s]: the resonance nearest it (within 10%%) "
                        "instead of the dominant one")
    parser.add_argument("--gate", type=_seconds_or_auto, metavar="SECONDS|auto",
                        help="set the recorded load to 0 after this time [s] from the trigger, the end of the burst: "
                        "after it the force sensor records only noise, which e^(omega_i t) amplifies (the paper's "
                        "drive is 0 there; febeam.measurement.processing.GateForce). 'auto': the last load sample "
                        "above 6 x the load's noise rms (measured before the trigger, t < 0, else over the record's "
                        "last tenth). Allowed: from that end of the burst to the record's end")
    parser.add_argument("--stop", type=_seconds_or_auto, metavar="SECONDS|auto",
                        help="cut the record at this time [s] from the trigger, the usable record T_u: past it the "
                        "response is below its noise floor and T^-1 adds only amplified noise "
                        "(febeam.measurement.processing.Truncate). 'auto': T_u as `febeam design` computes it "
                        "(febeam.measurement.usable_record), from the response's noise rms before the trigger "
                        "(needs pre-trigger samples, t < 0) and its free decay after the burst; capped at the "
                        "record's end. Allowed: after the end of the burst (see --gate) up to the record's end")
    parser.add_argument("--points", type=int, default=4001, help="frequencies in the window (default 4001)")
    parser.add_argument("--method", choices=("half-power", "parametric"), default="half-power")
    parser.add_argument("--window", default=None, help="only 'rectangular' (the default): a taper on both signals "
                        "of a transient record does not give its FRF, so a taper is refused")
    add_json_arg(parser)


def run(args: argparse.Namespace) -> int:
    """Estimate Q_eff from the time series in ``args.file``; return the exit code."""
    if len(args.file) > 1 or is_uff(args.file[0]):
        from ._qeff_records import run_records

        return run_records(args)
    args.file = args.file[0]
    rec = read_record(args.file, omega_i=args.omega_i)
    try:
        return _run_record(args, rec)
    except AnalysisError as exc:  # a fault of the record's data: say which file
        if str(args.file) in str(exc):
            raise
        raise AnalysisError(f"{args.file}: {exc}") from None


def _run_record(args: argparse.Namespace, rec) -> int:
    cols = rec.channels
    args.response = response_channel(rec, args.file, args.load, args.response)
    omega_i = rec.omega_i if rec.omega_i is not None else args.omega_i
    if omega_i is None:
        raise AnalysisError(f"{args.file} records no omega_i: give --omega-i")
    check_points(args.points, rec.t.size)
    check_window(args.omega, rec.t)
    if rec.signal == "cf":
        raise AnalysisError(
            f"{args.file} records a continuous drive (signal = cf) at the single frequency omega0 = "
            f"{rec.meta.get('omega0', '?')} rad/s: it has no FRF away from omega0, so no Q_eff; "
            "use `febeam sweep MODEL` (one record per omega0) or record a burst (`febeam simulate --signal burst`)"
        )
    t, load, resp = rec.t, cols[args.load], cols[args.response]
    # The target signals e^(omega_i t) F and e^(omega_i t) x, when the record holds them (febeam run), are
    # exact where the physical ones underflowed: use them, with no further transform.
    targets = (TARGET_PREFIX + args.load, TARGET_PREFIX + args.response)
    target_cols = [cols[k] for k in targets] if all(k in cols for k in targets) else []
    span = usable_span(t, load[None, :], resp[None, :], args.gate, args.stop)
    if target_cols:
        t, resp, target_resp, load, target_load = span.apply(t, resp, target_cols[1], forces=(load, target_cols[0]))
        target_cols = [target_load, target_resp]
    else:
        t, resp, load = span.apply(t, resp, forces=(load,))
    recorded = load
    transform = omega_i
    if args.band_pass is not None:  # on x and F, where the lower modes decay; then the transform
        t, load, resp = band_pass_arg(t, load, resp, args.band_pass, omega_i)
        recorded = load
    elif target_cols:
        (load, resp), transform = target_cols, 0.0
    excited = excited_band(t, recorded, load, transform, args.file)  # refuses a single tone, window or not
    lo, hi = args.omega if args.omega is not None else excited
    omega = np.linspace(lo, hi, args.points)
    frf = spectral.frf(t, load, resp, transform, omega, window=args.window)
    search = None
    if args.omega is None or args.mode_omega is not None:
        search = _qeff.resonance_window(frf, args.mode_omega)
    try:
        res = checked_load(_qeff.qeff(frf, args.method, search=search), t, load, transform)
    except _qeff.BandEdgeError as exc:
        if omega_i <= 0 or args.band_pass is not None:
            raise
        raise _qeff.BandEdgeError(f"{exc}; at omega_i = {omega_i:g} rad/s any mode whose omega_i* is smaller grows in z "
                                  "and its leakage can bury the target's peak: if there is one, isolate the target "
                                  "mode with --band-pass LOW:HIGH around it") from None
    if args.json:
        print_json({"file": str(args.file), "response": args.response, "omega_i": omega_i,
                    "window": [lo, hi], "search": None if search is None else list(search), **span_dict(span),
                    **res.as_dict()})
        return 0
    found = "" if search is None else f", resonance {search[0]:.6g}..{search[1]:.6g} rad/s"
    print(f"{args.file}: response {args.response!r}, omega_i = {omega_i:g} rad/s, record {frf.record_length:g} s"
          f"{span_text(span)}, window {lo:.6g}..{hi:.6g} rad/s{found}")
    print(result_line(res))
    return 0


def span_dict(span: Span) -> dict:
    """The ``--gate`` and ``--stop`` applied, for ``--json``: ``gate``, ``stop`` [s] (null: none), and
    ``usable_record`` (T_u [s] of ``--stop auto``) when measured."""
    out = {"gate": span.gate, "stop": span.stop}
    if span.usable_record is not None:
        out["usable_record"] = span.usable_record
    return out


def span_text(span: Span) -> str:
    """The ``--gate`` and ``--stop`` applied, for the summary line ("" when neither)."""
    text = "" if span.gate is None else f", load gated after {span.gate:.6g} s"
    if span.stop is not None:
        text += f", cut at {span.stop:.6g} s"
        if span.usable_record is not None:
            text += f" (T_u = {span.usable_record:.6g} s)"
    return text


LATE_LOAD_GROWTH = 2.0  # rms of the target load over the last tenth / over the first half above it: amplified noise


def checked_load(res: _qeff.QeffResult, t, load, omega_i: float) -> _qeff.QeffResult:
    """``res``, flagged unresolved (with a warning) when the target load is mostly amplified noise.

    The target excitation ``f = e^(omega_i t) F`` of a test is a burst, an impact or a steady drive: it
    does not grow over the record.  Sensor noise on F does, as ``e^(omega_i t)``; when the rms of f over
    the record's last tenth exceeds ``LATE_LOAD_GROWTH`` times that over its first half, F (hence
    H = Z / F) describes that noise, not the drive.
    """
    f = spectral.target_signal(t, load, omega_i)
    n = f.size
    early = float(np.sqrt(np.mean(f[: n // 2] ** 2)))
    late = float(np.sqrt(np.mean(f[n - max(n // 10, 1):] ** 2)))
    if not late > LATE_LOAD_GROWTH * early:
        return res
    warnings.warn(f"the target load e^(omega_i t) F grows over the record (rms {late / early:.3g} x larger over its "
                  f"last tenth than over its first half): it is the load's noise amplified by e^(omega_i t) (up to "
                  f"e^{omega_i * (t[-1] - t[0]):.3g}), so Q_eff describes the noise, not the structure; set the force "
                  "to zero after the excitation (febeam.measurement.processing.GateForce), or use a shorter record "
                  "or a smaller omega_i", _qeff.ResolutionWarning, stacklevel=2)
    return dataclasses.replace(res, resolved=False)


def excited_band(t, recorded, load, omega_i: float, name) -> tuple[float, float]:
    """Where both the recorded load and the target load ``e^(omega_i t) load`` carry the excitation [rad/s].

    The recorded load's band is the burst's (its noise is not amplified); the target load's alone can
    spread over the whole spectrum when noise after the burst is multiplied by ``e^(omega_i t)``.
    """
    try:
        target = spectral.load_band(t, load, omega_i)
        own = spectral.load_band(t, recorded, 0.0, min_bins=0.0)
    except spectral.NarrowbandLoadError as exc:
        raise AnalysisError(f"{name}: {exc} (`febeam sweep MODEL`)") from None
    lo, hi = max(target.omega_low, own.omega_low), min(target.omega_high, own.omega_high)
    return (lo, hi) if lo < hi else (own.omega_low, own.omega_high)


def result_line(res: _qeff.QeffResult) -> str:
    """The one-line summary of a Q_eff estimate that ``febeam qeff`` prints."""
    limited = (f", at the record's bound {res.record_limit:.6g}: RECORD-LIMITED" if res.record_limited else "")
    return (f"Q_eff = {res.q_eff:.6g}  (omega_p = {res.omega_peak:.6g} rad/s, bandwidth {res.bandwidth:.4g} rad/s, "
            f"band {res.omega_low:.6g}..{res.omega_high:.6g} rad/s, {res.method}{limited})"
            + ("" if res.resolved else "  UNRESOLVED: see the warning"))
