"""``febeam qeff`` of several records: H1 or H2 averaged over repeated bursts, then Q_eff.

The records (one per .csv/.npz file, or the force/response pairs of a UFF58
file) share one time grid, each starting with its burst at t = 0.  Each is
multiplied by ``e^{omega_i t}`` (the target signals z, f), and the averaged
estimator (:func:`febeam.frequency.estimators.frf_estimate`) replaces the
single-record ratio Z / F.  ``--gate`` and ``--stop`` gate and cut every record alike, before the
transform (:func:`febeam.cli._time_records.usable_span`).
"""

from __future__ import annotations

import argparse

import numpy as np

from ..errors import AnalysisError
from ..frequency import qeff as _qeff
from ..frequency import spectral
from ..frequency.estimators import frf_estimate
from ._common import print_json
from ._time_records import read_time_records, stack, usable_span
from .qeff import (band_pass_arg, check_points, check_window, checked_load, excited_band, result_line, span_dict,
                   span_text)


def run_records(args: argparse.Namespace) -> int:
    """Q_eff of the averaged FRF of every record in ``args.file``; return the exit code."""
    recs = [read_time_records(path, load=args.load, response=args.response, omega_i=args.omega_i)
            for path in args.file]
    for r in recs:
        if r.signal == "cf":
            raise AnalysisError(f"{r.path} records a continuous drive (signal = cf): it has no FRF away from omega0")
    t, loads, responses = stack(recs)
    stated = {r.omega_i for r in recs if r.omega_i is not None}
    omega_i = args.omega_i
    if omega_i is None:
        if len(stated) != 1:
            raise AnalysisError("give --omega-i: the records state " + (
                f"different omega_i {sorted(stated)}" if stated else "no omega_i (UFF files carry none)"))
        omega_i = stated.pop()
    span = usable_span(t, loads, responses, args.gate, args.stop)
    t, responses, loads = span.apply(t, responses, forces=(loads,))
    check_points(args.points, t.size)
    check_window(args.omega, t)
    if args.band_pass is not None:  # each record on x and F, before the transform
        passed = [band_pass_arg(t, f, x, args.band_pass, omega_i) for f, x in zip(loads, responses)]
        t, loads, responses = passed[0][0], np.vstack([p[1] for p in passed]), np.vstack([p[2] for p in passed])
    excited = excited_band(t, loads[0], loads[0], omega_i, args.file[0])
    spectral._frf_window(args.window, t.size)
    lo, hi = excited if args.omega is None else args.omega
    omega = np.linspace(lo, hi, args.points)
    est = frf_estimate(t, loads, responses, omega_i, omega, estimator=args.estimator)
    if not np.all(np.isfinite(est.H)):
        raise AnalysisError(f"the load spectrum vanishes inside {lo:.6g}..{hi:.6g} rad/s: narrow --omega")
    search = _qeff.resonance_window(est, args.mode_omega) if args.omega is None or args.mode_omega else None
    res = checked_load(_qeff.qeff(est, args.method, search=search), t, loads[0], omega_i)
    coherence = float(np.min(est.coherence))
    if args.json:
        print_json({"files": list(args.file), "records": est.n_records, "estimator": est.estimator,
                    "omega_i": omega_i, "min_coherence": coherence, **span_dict(span), **res.as_dict()})
        return 0
    print(f"{est.n_records} records ({', '.join(args.file)}), {est.estimator}, omega_i = {omega_i:g} rad/s, "
          f"record {est.record_length:g} s{span_text(span)}, window {lo:.6g}..{hi:.6g} rad/s, "
          f"min coherence {coherence:.3g}")
    print(result_line(res))
    return 0
