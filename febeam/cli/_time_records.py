"""The load and response time records of a test file, as ``febeam qeff`` and ``febeam identify`` read them.

One place decides which column is the response (:func:`response_channel`), what a
UFF58 file's force/response pairs are (:func:`read_time_records`), and whether the
records of several files can be averaged: one time grid, one unit per channel
(:func:`stack`).  Every error names the file.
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
