"""The load and response time records of a test file, as ``febeam qeff`` and ``febeam identify`` read them.

One place decides which column is the response (:func:`response_channel`), what a
UFF58 file's force/response pairs are (:func:`read_time_records`), and whether the
records of several files can be averaged: one time grid, one unit per channel
(:func:`stack`), and which part of a record is processed: the force gated
after its burst and the record cut at its usable length
(:func:`usable_span`, ``--gate`` and ``--stop``).  Every error names the file.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import AnalysisError
from ..io.records import TARGET_PREFIX, read_record

UFF_SUFFIXES = (".uff", ".unv")


def is_uff(path) -> bool:
    """Whether ``path`` names a UFF58 file (by its suffix)."""
    return Path(path).suffix.lower() in UFF_SUFFIXES


def response_channel(rec, path, load: str, response: str | None) -> str:
    """The response channel of ``rec`` to read against its ``load`` channel (checked to exist).

    Parameters
    ----------
    rec : Record
        The record read from ``path``.
    path : str or Path
        Its file, named in the errors.
    load : str
        Load channel (``--load``).
    response : str or None
        Response channel (``--response``); None: the record's only channel besides the load and the target
        signals.

    Returns
    -------
    str
    """
    cols = rec.channels
    if load not in cols:
        raise AnalysisError(f"{path} has no column {load!r}; columns are {', '.join(cols)}")
    if response is None:
        others = [k for k in cols if k != load and not k.startswith(TARGET_PREFIX)]
        if len(others) != 1:
            raise AnalysisError(f"{path}: choose the response with --response (one of {', '.join(others) or 'none'})")
        response = others[0]
    if response not in cols:
        raise AnalysisError(f"{path} has no column {response!r}; columns are {', '.join(cols)}")
    return response


@dataclass(frozen=True, eq=False)
class TimeRecords:
    """The repeated (load, response) records of one file.

    Attributes
    ----------
    path : str
        The file.
    t : ndarray, shape (n,)
        Sample times [s].
    loads, responses : ndarray, shape (n_records, n)
        Loads [N] and responses (SI unit of their quantity).
    load_unit, response_unit : str
        Units (``""`` when the file does not say).
    response : str
        Name of the response channel (a UFF file's: its quantity).
    omega_i : float or None
        Decay exponent the file states [rad/s] (UFF files state none).
    signal : str or None
        ``"burst"`` or ``"cf"`` when the file says.
    """

    path: str
    t: np.ndarray
    loads: np.ndarray
    responses: np.ndarray
    load_unit: str
    response_unit: str
    response: str
    omega_i: float | None
    signal: str | None


def read_time_records(path, *, load: str = "load", response: str | None = None,
                      omega_i: float | None = None) -> TimeRecords:
    """The load and response records of a UFF58 file (all its pairs) or of a febeam record (.csv/.npz).

    Parameters
    ----------
    path : str or Path
        The file.
    load, response : str
        Channels of a .csv/.npz record (``--load``, ``--response``; see :func:`response_channel`).  A UFF
        file's force and response records are told apart by their quantity, so ``response`` must be None.
    omega_i : float, optional
        Picks the record at this decay exponent of a file holding several (:func:`febeam.io.records.read_record`).

    Returns
    -------
    TimeRecords
    """
    if is_uff(path):
        from ..io import uff

        return uff_time_records(path, uff.read_uff(path), response)
    rec = read_record(path, omega_i=omega_i)
    name = response_channel(rec, path, load, response)
    return TimeRecords(str(path), rec.t, rec.channels[load][None, :], rec.channels[name][None, :],
                       rec.units.get(load, ""), rec.units.get(name, ""), name, rec.omega_i, rec.signal)


def uff_time_records(path, functions, response: str | None = None) -> TimeRecords:
    """The (force, response) time-record pairs of the functions read from the UFF58 file ``path``.

    Parameters
    ----------
    path : str or Path
        The file, named in the errors.
    functions : sequence of UffFunction
        As :func:`febeam.io.uff.read_uff` read them.
    response : None
        ``--response``: refused (force and response records are told apart by their quantity).

    Returns
    -------
    TimeRecords
    """
    from ..io import uff

    if response is not None:
        raise AnalysisError(f"--response {response!r}: {path} is a UFF58 file, whose force and response time "
                            "records are told apart by their quantity; --response applies to .csv/.npz records")

    try:
        t, loads, responses = uff.time_pairs(functions)
    except uff.UffError as exc:
        raise AnalysisError(f"{path}: {exc}") from None
    quantity = next(f.quantity for f in functions if f.kind == "time" and f.quantity != "force")
    return TimeRecords(str(path), t, loads, responses, uff.SI_UNIT["force"], uff.SI_UNIT.get(quantity, ""),
                       quantity, None, None)


def stack(records) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The records of several files on their common time grid, checked to be averageable.

    Parameters
    ----------
    records : sequence of TimeRecords
        From :func:`read_time_records`, at least one.

    Returns
    -------
    t : ndarray, shape (n,)
    loads, responses : ndarray, shape (n_records, n)

    Raises
    ------
    AnalysisError
        Naming the file whose time grid (start, step, length) or unit (of the load or the response,
        where both files state one) differs from the first file's.
    """
    first = records[0]
    t = first.t
    dt = float(t[1] - t[0])
    for r in records[1:]:
        if r.t.shape != t.shape or not np.allclose(r.t, t, rtol=0, atol=1e-6 * dt):
            where = ""
            if r.t.shape == t.shape:  # same start, step and length as printed: say where the times part
                k = int(np.argmax(np.abs(r.t - t) > 1e-6 * dt))
                where = f" (sample {k} is at t = {r.t[k]:.9g} s, against {t[k]:.9g} s)"
            raise AnalysisError(
                f"{r.path}: {r.t.size} samples at dt = {r.t[1] - r.t[0]:.6g} s from t = {r.t[0]:.6g} s, but "
                f"{first.path} has {t.size} at dt = {dt:.6g} s from t = {t[0]:.6g} s{where}: records to average "
                "must share one time grid")
        for what, unit, unit0 in (("load", r.load_unit, first.load_unit),
                                  ("response", r.response_unit, first.response_unit)):
            if unit and unit0 and unit != unit0:
                raise AnalysisError(f"{r.path}: the {what} ({r.response if what == 'response' else 'load'}) is in "
                                    f"{unit!r}, but {first.path}'s is in {unit0!r}: records to average must hold "
                                    "one quantity in one unit")
    return t, np.vstack([r.loads for r in records]), np.vstack([r.responses for r in records])


# ------------------------------------------------------------ the processed part of a record
#: Force samples above this many noise rms belong to the burst (Gaussian noise exceeds 6 sigma with p = 2e-9).
BURST_NOISE_FACTOR = 6.0
#: Fraction of the force's peak below which a sample of a noise-free record is past the burst.
BURST_FLOOR = 1e-6
#: Samples before the trigger (t < 0) needed to measure a channel's noise floor.
MIN_PRE_TRIGGER = 32
#: The response's decay rate is fitted where its envelope exceeds this many noise rms.
DECAY_FIT_LEVEL = 30.0
#: Periods of the oscillation the decay-rate fit needs, after the two next to the burst and before the two next
#: to its end (the Hilbert envelope's edges).
DECAY_FIT_PERIODS = 10


@dataclass(frozen=True)
class Span:
    """The part of a record that is processed (``--gate``, ``--stop``).

    Attributes
    ----------
    gate : float or None
        The force is zeroed at ``t > gate`` [s] (:class:`febeam.measurement.processing.GateForce`); None: not gated.
    stop : float or None
        The record is cut at ``t <= stop`` [s] (:class:`febeam.measurement.processing.Truncate`); None: not cut.
    burst_end : float or None
        End of the burst as recorded [s] (:func:`burst_end`, the latest over the records).
    usable_record : float or None
        T_u [s] of ``--stop auto`` (:func:`usable_end`, the median over the records; may exceed the record).
    """

    gate: float | None = None
    stop: float | None = None
    burst_end: float | None = None
    usable_record: float | None = None

    def apply(self, t, *channels, forces=()):
        """The record's times, ``channels`` and ``forces`` cut at ``stop``, the ``forces`` gated after ``gate``.

        Parameters
        ----------
        t : ndarray, shape (n,)
            Sample times [s].
        *channels : ndarray, shape (..., n)
            Channels cut but not gated (responses).
        forces : sequence of ndarray, shape (..., n)
            Force channels (or their target signals), gated and cut.

        Returns
        -------
        tuple of ndarray
            ``(t, *channels, *forces)``, each cut.
        """
        from ..measurement.processing import GateForce, Truncate

        if self.gate is not None:
            forces = [GateForce(self.gate).gated(t, f) for f in forces]
        arrays = (t, *channels, *forces)
        if self.stop is None:
            return arrays
        keep = Truncate(self.stop).kept(t)
        return tuple(a[..., keep] for a in arrays)


def noise_floor(t, x) -> float | None:
    """The rms of ``x`` over the samples before the trigger (t < 0), the structure at rest [x's unit].

    Returns None when the record holds fewer than ``MIN_PRE_TRIGGER`` of them.
    """
    pre = np.asarray(t) < 0.0
    if np.count_nonzero(pre) < MIN_PRE_TRIGGER:
        return None
    return float(np.sqrt(np.mean(np.asarray(x)[pre] ** 2)))


def burst_end(t, force) -> float:
    """End of the burst as recorded: the time of the last force sample above the force's noise [s].

    Parameters
    ----------
    t : ndarray, shape (n,)
        Sample times [s]; the burst starts at t = 0.
    force : ndarray, shape (n,)
        Recorded force [N].

    Returns
    -------
    float
        The last t with ``|F| > max(BURST_NOISE_FACTOR sigma, BURST_FLOOR max|F|)``; sigma is the force's
        rms before the trigger (:func:`noise_floor`) or, without pre-trigger samples, over the record's
        last tenth (where a burst has ended).  The sensor's and the anti-alias filters' ringing after the
        drive is part of the recorded burst.

    Raises
    ------
    AnalysisError
        If no sample is above that level (a zero load, or one that does not end: a continuous drive).
    """
    f = np.abs(np.asarray(force, dtype=float))
    sigma = noise_floor(t, force)
    if sigma is None:
        tail = f[f.size - max(f.size // 10, 1):]
        sigma = float(np.sqrt(np.mean(tail ** 2)))
    above = np.nonzero(f > max(BURST_NOISE_FACTOR * sigma, BURST_FLOOR * float(np.max(f))))[0]
    if above.size == 0:
        raise AnalysisError(f"the force never exceeds {BURST_NOISE_FACTOR:g} x its noise rms ({sigma:.3g}): it has "
                            "no burst that ends within the record (a continuous drive?)")
    return float(t[above[-1]])


def usable_end(t, response, start: float) -> float:
    """The usable record T_u of one record, by the design's rule (:func:`febeam.measurement.usable_record`).

    Parameters
    ----------
    t : ndarray, shape (n,)
        Sample times [s]; the burst starts at t = 0 and at least ``MIN_PRE_TRIGGER`` samples precede it.
    response : ndarray, shape (n,)
        Recorded response (any unit).
    start : float
        End of the burst [s]: the response is a free decay after it.

    Returns
    -------
    float
        T_u [s]: where the free decay's envelope ``A e^(-rate t)`` meets the response's noise rms sigma
        before the trigger (sensor noise and quantisation, :func:`noise_floor`).  ``rate`` is the slope of
        ``ln |x_a|`` (the Hilbert envelope) fitted from two periods after ``start`` to two periods before the
        envelope first falls below ``DECAY_FIT_LEVEL`` sigma; A is
        :func:`febeam.experiment.design.envelope_fit` at that rate, as ``febeam design`` fits it; the period
        is that of the response spectrum's peak.  Physical, so the same for every omega_i.

    Raises
    ------
    AnalysisError
        If the record has no pre-trigger samples, or too little free decay above the noise to fit.
    """
    from ..experiment.design import envelope_fit
    from ..frequency import spectral
    from ..measurement import usable_record
    from ..numerics.analytic import hilbert_envelope

    sigma = noise_floor(t, response)
    if sigma is None:
        raise AnalysisError(f"--stop auto measures the response's noise floor on the samples before the trigger "
                            f"(t < 0, at least {MIN_PRE_TRIGGER}), but the record starts at t = {t[0]:.6g} s: "
                            "give --stop SECONDS")
    peak = spectral.spectrum(t, response)
    period = 2 * np.pi / float(peak.omega[1 + np.argmax(np.abs(peak.dft[1:]))])
    envelope = hilbert_envelope(response)
    lo = start + 2 * period
    low = np.nonzero((t > lo) & (envelope < DECAY_FIT_LEVEL * sigma))[0]
    hi = (t[low[0]] if low.size else t[-1]) - 2 * period
    sel = (t >= lo) & (t <= hi)
    if not hi - lo >= DECAY_FIT_PERIODS * period:
        raise AnalysisError(f"--stop auto: the response's envelope is above {DECAY_FIT_LEVEL:g} x its noise rms "
                            f"({sigma:.3g}) for less than {DECAY_FIT_PERIODS + 4} periods after the burst's end at "
                            f"{start:.6g} s: too little free decay to fit its rate; give --stop SECONDS")
    slope = np.polyfit(t[sel], np.log(envelope[sel]), 1)[0]
    if not slope < 0:
        raise AnalysisError(f"--stop auto: the response's envelope does not decay after the burst (fitted rate "
                            f"{-slope:.3g} 1/s): give --stop SECONDS")
    post = t >= 0.0
    amplitude = envelope_fit(t[post], response[post], start, -slope, period)
    return usable_record(amplitude, sigma, -slope)


def _at(value) -> str:
    return value if isinstance(value, str) else f"{value:g} s"


def usable_span(t, loads, responses, gate, stop) -> Span:
    """The ``--gate`` and ``--stop`` of records, checked against them and resolved (``"auto"``).

    Parameters
    ----------
    t : ndarray, shape (n,)
        Sample times [s], the burst starting at t = 0.
    loads, responses : ndarray, shape (n_records, n)
        Recorded forces [N] and responses.
    gate : float, "auto" or None
        End of the burst [s] after which the force is zeroed; ``"auto"``: :func:`burst_end` (the latest
        over the records).  Allowed: from that end to the record's end.
    stop : float, "auto" or None
        End of the processed record [s]; ``"auto"``: the median over the records of :func:`usable_end`,
        capped at the record's end.  Allowed: after the burst's end, up to the record's end.

    Returns
    -------
    Span
        With ``gate`` and ``stop`` None when not asked for.

    Raises
    ------
    AnalysisError
        Naming the option, its value and the allowed range.
    """
    if gate is None and stop is None:
        return Span()
    t_end = float(t[-1])
    try:
        end = max(burst_end(t, f) for f in loads)
    except AnalysisError as exc:
        raise AnalysisError(f"--{'gate' if gate is not None else 'stop'} {_at(gate if gate is not None else stop)}: "
                            f"{exc}") from None
    allowed = f"allowed: {end:.6g}..{t_end:.6g} s (the burst's end as recorded to the record's end)"
    if gate == "auto":
        gate = end
    elif gate is not None:
        if gate < end:
            raise AnalysisError(f"--gate {gate:g} s is before the end of the burst, the last force sample above "
                                f"{BURST_NOISE_FACTOR:g} x its noise rms at {end:.6g} s; {allowed}")
        if gate > t_end:
            raise AnalysisError(f"--gate {gate:g} s is beyond the record; {allowed}")
    t_u = None
    if stop == "auto":
        start = end if gate is None else gate
        t_u = float(np.median([usable_end(t, x, start) for x in responses]))
        if t_u <= start:
            raise AnalysisError(f"--stop auto: the response sinks into its noise floor at T_u = {t_u:.4g} s, before "
                                f"the burst's end at {start:.6g} s: nothing to measure")
        stop = min(t_u, t_end)
    elif stop is not None:
        if not stop > end:
            raise AnalysisError(f"--stop {stop:g} s is not after the end of the burst, the last force sample above "
                                f"{BURST_NOISE_FACTOR:g} x its noise rms at {end:.6g} s; {allowed}")
        if stop > t_end:
            raise AnalysisError(f"--stop {stop:g} s is beyond the record; {allowed}")
    return Span(gate, stop, end, t_u)
