"""``febeam simulate MODEL``: one transient run of a model's excitation, written as a time series.

Defaults come from the model file's ``[experiment]``; every option overrides
one of them.  ``--out`` writes ``.npz`` or ``.csv`` (atomically) with the
columns ``t`` [s], ``load`` (the applied excitation F(t): force [N], or base
acceleration [m/s^2] under ``--base``) and one per output (e.g.
``tip_displacement`` [m]); CSV files start with ``# key = value`` metadata
lines, npz files hold the same metadata as 0-d arrays (the record format of
:mod:`febeam.io.records`, which ``febeam qeff`` reads).

``--rerun PATH`` also writes a Rerun recording (.rrd) of the first output
point: x(t), the target response z(t) = e^(omega_i t) x(t), the applied F(t)
and the target f(t), and the animated structure when the displacement field
fits in memory.  When omega_i != 0 the recording integrates the transformed
system (``shift = omega_i``, section 2.2), so that z is computed directly and
x = e^(-omega_i t) z; with the exact method that equals the series of
``--out`` to round-off, with a step-by-step method to within its
discretisation error.  ``--spawn`` also opens a viewer when one can start.

``--xdmf PATH`` (beam models) writes the physical deflection of every node
as an XDMF time series for ParaView (at most 2000 evenly strided steps).
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path


from ..errors import AnalysisError, ModelError
from ..experiment.run import drive_signal, resolve_omega_i
from ..io.outfolder import published_or_none
from ..io.records import Record, write_record
from ..numerics.timegrid import check_sampling
from ..transient import METHODS, BaseExcitation, Output, PointForce, simulate, time_grid
from ._common import add_json_arg, add_model_arg, load, location_arg, positive_int, print_json

HELP = "simulate the model's tone burst or complex-frequency drive; write the time series (.npz/.csv)"


def add_args(parser: argparse.ArgumentParser) -> None:
    """Declare the options of this subcommand on ``parser``."""
    add_model_arg(parser)
    parser.add_argument("--signal", choices=("burst", "cf"), help="sine-windowed N-cycle burst or continuous "
                        "F0 exp(-omega_i t) sin(omega0 t) (default: the model's)")
    parser.add_argument("--omega0", type=float, help="driving (centre) frequency [rad/s]")
    parser.add_argument("--cycles", type=positive_int, help="burst cycles N")
    parser.add_argument("--omega-i", help="decay exponent [rad/s], or 'optimal' for omega_i* of the target mode "
                        "(default: the last entry of the model's omega_i list)")
    parser.add_argument("--amplitude", type=float, help="F0 [N], or base acceleration amplitude [m/s^2] with --base")
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--base", action="store_true", help="drive the supports (base acceleration)")
    where.add_argument("--force-at", help="point force at a position [m] along the beam, 'tip', or a DOF label")
    parser.add_argument("--output", action="append", help="output point: 'tip', a position [m] or a DOF label "
                        "(repeatable; default: the model's)")
    parser.add_argument("--quantity", choices=("displacement", "velocity", "acceleration"), default="displacement",
                        help="quantity recorded at each output point (default displacement)")
    parser.add_argument("--absolute", action="store_true", help="record absolute motion (base excitation)")
    parser.add_argument("--duration", type=float, help="record length [s]")
    parser.add_argument("--dt", type=float, help="time step [s]")
    parser.add_argument("--method", choices=tuple(METHODS), default="exact", help="integrator (default exact)")
    parser.add_argument("--decimate", type=positive_int, default=1, metavar="K",
                        help="write every K-th sample only (the integration still steps at --dt; with the exact "
                        "method the returned samples are those of the full run and only they are held in memory)")
    parser.add_argument("--out", metavar="PATH", help="write the time series to PATH (.npz or .csv)")
    parser.add_argument("--rerun", metavar="PATH", help="write a Rerun recording (.rrd) of x, z, F, f at the first "
                        "output point and the animated structure")
    parser.add_argument("--xdmf", metavar="PATH", help="write the deflection of every node as an XDMF time series "
                        "(.xdmf, ParaView; beam models; at most 2000 evenly strided steps)")
    parser.add_argument("--spawn", action="store_true",
                        help="with --rerun: also open a Rerun viewer, when a display and the 'rerun' executable "
                        "are available")
    add_json_arg(parser)


#: Largest displacement field (n_t * n_dof values) kept for the animation of ``--rerun``
#: (with velocity and acceleration, 3 x 8 bytes each: 300 MB).
FIELD_LIMIT = 12_500_000


def _omega_i(value, model) -> float:
    """--omega-i (or the model's last omega_i): a number [rad/s] or 'optimal'."""
    if isinstance(value, str) and value != "optimal":
        try:
            value = float(value)
        except ValueError:
            raise ModelError(f"--omega-i must be a number [rad/s] or 'optimal', got {value!r}") from None
        if not math.isfinite(value):
            raise ModelError(f"--omega-i must be finite, got {value!r}")
    return resolve_omega_i(value, model.system, model.experiment.target_mode if model.experiment else 1)


def run(args: argparse.Namespace) -> int:
    """Simulate the model's experiment as the options say; write or print the result; return the exit code."""
    model = load(args)
    ex = model.experiment

    def pick(opt, attr, what):
        if opt is not None:
            return opt
        if ex is None:
            raise ModelError(f"{model.name}: the model file has no [experiment]; give {what}")
        return getattr(ex, attr)

    signal = pick(args.signal, "signal", "--signal")
    omega0 = pick(args.omega0, "omega0", "--omega0")
    cycles = pick(args.cycles, "cycles", "--cycles")
    amplitude = pick(args.amplitude, "amplitude", "--amplitude")
    duration = pick(args.duration, "duration", "--duration")
    dt = pick(args.dt, "dt", "--dt")
    omega_i = _omega_i(args.omega_i if args.omega_i is not None else (ex.omega_i[-1] if ex else 0.0), model)
    sig = drive_signal(signal, amplitude, omega0, cycles, omega_i)
    if args.base or (args.force_at is None and ex is not None and ex.excitation == "base"):
        load_ = BaseExcitation(sig)
        excitation = "base"
    else:
        if args.force_at is not None:
            at = location_arg(args.force_at)
        elif ex is not None:
            at = ex.position if ex.position is not None else ex.dof
        else:
            raise ModelError("give --force-at or --base")
        load_ = PointForce(sig, at=at)
        excitation = "force"
    points = [location_arg(o) for o in args.output] if args.output else [ex.output if ex else "tip"]
    frame = "absolute" if args.absolute else "relative"
    outputs = [Output(p, args.quantity, frame) for p in points]
    if args.spawn and not args.rerun:
        raise ModelError("--spawn needs --rerun PATH (the recording to show)")
    check_suffix("--rerun", args.rerun, (".rrd",))
    check_suffix("--out", args.out, (".npz", ".csv"))
    check_suffix("--xdmf", args.xdmf, (".xdmf",))
    if args.xdmf and model.system.mesh is None:
        raise ModelError(f"--xdmf needs a beam model (a deflection along a mesh); {model.name!r} is a lumped system")
    t = time_grid(duration, dt, lazy=True)  # simulate holds the returned samples only (exact method)
    check_sampling(t.dt, float(omega0), dt_name="--dt" if args.dt is not None else "dt",
                   omega_name="--omega0" if args.omega0 is not None else "omega0")
    n_out = (len(t) - 1) // args.decimate + 1  # returned samples
    if args.xdmf and n_out * model.system.n_dof > FIELD_LIMIT:
        raise ModelError(f"--xdmf needs the displacement field, {n_out} x {model.system.n_dof} values (at most "
                         f"{FIELD_LIMIT}); shorten --duration or raise --dt or --decimate")
    animate = bool(args.rerun) and n_out * model.system.n_dof <= FIELD_LIMIT
    if args.rerun and not animate:
        print(f"note: no animation in the recording: the displacement field would hold {n_out} x "
              f"{model.system.n_dof} values (at most {FIELD_LIMIT}); shorten --duration or raise --dt or --decimate",
              file=sys.stderr)
    reuse = bool(args.rerun) and args.quantity == "displacement" and omega_i == 0.0
    res = simulate(model.system, load_, t, method=args.method, outputs=outputs, decimate=args.decimate,
                   field=(animate and reuse) or bool(args.xdmf), progress=f"simulate {model.name}")
    written = (args.out, args.rerun, args.xdmf, args.xdmf and str(Path(args.xdmf).with_suffix(".h5")))
    with published_or_none(written):  # a failure after the first file leaves none of them
        return _write_and_report(args, model, res, t, sig, load_, excitation, signal, omega0, omega_i, cycles,
                                 amplitude, points, frame, reuse, animate)


def _write_and_report(args, model, res, t, sig, load_, excitation, signal, omega0, omega_i, cycles, amplitude,
                      points, frame, reuse, animate) -> int:
    meta = {"model": model.name, "excitation": excitation, "signal": signal, "omega0": float(omega0),
            "omega_i": float(omega_i), "cycles": int(cycles), "amplitude": float(amplitude),
            "method": res.method, "dt": float(res.dt), "duration": float(t[-1])}
    if args.decimate > 1:
        meta["decimate"] = int(args.decimate)  # dt is the spacing of the written samples: decimate x --dt
    if args.out:
        units = {"load": "m/s^2" if excitation == "base" else "N",
                 **{name: QUANTITY_UNITS[args.quantity] for name in res.outputs}}
        write_series(args.out, res, {**meta, "where": "base" if excitation == "base" else str(load_.at)}, units)
    if args.xdmf:
        from ..viz.export import write_deflection_xdmf

        write_deflection_xdmf(model.system, res.t, res.displacement, args.xdmf, name=f"omega_i = {omega_i:.6g} rad/s",
                              info={"omega_i": f"{float(omega_i)!r} rad/s"})
    summary = {"model": model.name, "meta": meta, "outputs": res.summary(),
               "counters": {k: v for k, v in res.counters.items() if isinstance(v, (int, float, str))}}
    if args.xdmf:
        summary["xdmf"] = str(args.xdmf)
    if args.rerun:
        info = record(args, model.system, load_, t, Output(points[0], "displacement", frame), omega_i,
                      res if reuse else None, animate, "m/s^2" if excitation == "base" else "N")
        summary["rerun"] = {"path": str(info.path), "frames": info.n_frames, "spawned": info.spawned}
        if args.spawn and not info.spawned:
            print(f"note: {info.message}; the recording is in {info.path}", file=sys.stderr)
    if args.json:
        print_json(summary)
    else:
        print(f"{model.name}: {sig!r} ({excitation}), {len(res.t)} samples at dt = {res.dt:g} s, method {res.method}")
        for name, s in res.summary().items():
            print(f"  {name}: peak {s['peak']:.6g} at t = {s['t_peak']:.6g} s")
        if args.out:
            print(f"  wrote {args.out}")
        if args.rerun:
            print(f"  wrote {args.rerun}")
        if args.xdmf:
            print(f"  wrote {args.xdmf}")
    return 0


def record(args: argparse.Namespace, system, load_, t, output: Output, omega_i: float, res, animate: bool,
           load_unit: str):
    """Write the ``--rerun`` recording of ``output``; returns the :class:`~febeam.viz.rerun_log.RecordingInfo`.

    ``res`` (or None) is a physical-frame result of an undecayed load whose
    first output is the displacement at ``output`` (with the field when
    ``animate``); otherwise the displacement is simulated again, in the z
    frame (``shift = omega_i``) so that z = e^(omega_i t) x comes out directly.
    """
    from ..viz.rerun_log import record_transient

    if res is None:
        res = simulate(system, load_, t, method=args.method, outputs=[output], field=animate, shift=omega_i,
                       decimate=args.decimate, progress="simulate (recording)")
    return record_transient(res, args.rerun, system=system if animate else None, output=next(iter(res.outputs)),
                            omega_i=omega_i, spawn=args.spawn, load_unit=load_unit)


def check_suffix(option: str, path: str | None, allowed: tuple[str, ...]) -> None:
    """Refuse ``path`` (given to ``option``) unless it ends in one of ``allowed``; None passes."""
    if path is not None and not any(str(path).endswith(a) for a in allowed):
        raise ModelError(f"{option} must end in {' or '.join(allowed)}, got {str(path)!r}")


#: Unit of each recorded quantity (SI).
QUANTITY_UNITS = {"displacement": "m", "velocity": "m/s", "acceleration": "m/s^2"}


def write_series(path: str, res, meta: dict, units: dict[str, str]) -> None:
    """Write ``t``, ``load`` and the outputs of ``res`` as one :class:`~febeam.io.records.Record` (.npz/.csv).

    ``meta`` holds omega_i [rad/s], signal, excitation and the rest of the
    run's description; ``units`` the unit of ``load`` and of every output.
    """
    fields = {k: meta[k] for k in ("omega_i", "signal", "excitation", "where") if meta.get(k) is not None}
    rest = {k: v for k, v in meta.items() if k not in fields and v is not None}
    write_record(path, Record(t=res.t, channels={"load": res.load, **res.outputs}, units=units, meta=rest,
                              **fields))
