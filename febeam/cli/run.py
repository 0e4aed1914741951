"""``febeam run MODEL``: the model file's experiment, end to end.

Loads (and calibrates) the model, prints its modes and complex poles,
simulates the tone burst at omega_i = 0, at omega_i* of the target mode and at
any further omega_i, estimates Q_eff of each, and writes figures, a Rerun
recording, the time series, the mode shapes (``modes.vtu``, beams) and the
deflection of every run at the animation frames (``deflection_omega_i_<value>.xdmf``,
one XDMF time series per omega_i for ParaView, heavy data in the ``.h5`` beside it) and a JSON summary into an output folder
(default ``febeam-out/<model name>``).  Every file is written under a
temporary name and renamed; an existing, non-empty folder is refused unless
``--force`` is given.

On Linux with two cores or more, the figures are drawn by a process forked as
the command starts, which loads the model and computes the run itself while
this one does and writes the recording and the other files
(:mod:`febeam.cli._figure_process`; a run too large to compute twice has its
figures drawn after it).  A failure, Ctrl-C or SIGTERM kills that process and
its own figure process before the folder is cleaned, so nothing is written
into the folder afterwards.  Killed by SIGKILL, this process cleans nothing
up: the folder keeps what was written, and figures the copy was drawing then
are still written into it.
"""

from __future__ import annotations

import argparse
import contextlib
import sys
from pathlib import Path

import numpy as np

from ..io.atomic import write_text
from ..io.outfolder import output_folder, published_or_none
from ..io.records import Record, write_records
from ..errors import FebeamError
from ._common import add_json_arg, add_model_arg, format_table, json_text, load, print_json

HELP = "run the model's tone-burst experiment: modes, poles, Q_eff per omega_i, figures, .rrd, JSON"


def add_args(parser: argparse.ArgumentParser) -> None:
    """Declare the options of this subcommand on ``parser``."""
    add_model_arg(parser)
    parser.add_argument("--out", metavar="DIR", help="output folder (default: febeam-out/<model name>)")
    parser.add_argument("--force", action="store_true", help="write into an existing, non-empty output folder")
    parser.add_argument("--omega-i", metavar="RAD_S", type=float, action="append", default=[],
                        help="a further decay exponent to run [rad/s] (repeatable)")
    parser.add_argument("--duration", metavar="S", type=float, help="record length [s] (default: the model file's)")
    parser.add_argument("--dt", metavar="S", type=float, help="sampling interval [s] (default: the model file's)")
    parser.add_argument("--modes", metavar="N", type=int, help="number of modes to report (default 6)")
    parser.add_argument("--rerun", metavar="PATH", help="write the Rerun recording here (default: DIR/run.rrd)")
    parser.add_argument("--no-rerun", action="store_true", help="do not write a Rerun recording")
    parser.add_argument("--spawn", action="store_true",
                        help="also open a Rerun viewer, when a display and the 'rerun' executable are available")
    parser.add_argument("--no-figures", action="store_true", help="do not draw the PNG figures")
    add_json_arg(parser)


def _write_timeseries(run, path: Path) -> Path:
    """One record per omega_i (in run order) in one npz: the physical F and x and the target f and z."""
    ex = run.excitation
    meta = {k: v for k, v in {"model": run.model_name, "omega0": ex["omega0"], "cycles": ex["cycles"],
                              "amplitude": ex["amplitude"], "output": ex["output"],
                              "output_position": ex["output_position"], "method": "exact"}.items() if v is not None}
    unit = ex["load_unit"]
    records = [Record(t=s.t, channels={"load": s.load, "response": s.x, "target_load": s.f, "target_response": s.z},
                      units={"load": unit, "response": "m", "target_load": unit, "target_response": "m"},
                      omega_i=s.omega_i, signal=ex["signal"], excitation=ex["kind"], where=ex["where"], meta=meta)
               for s in run.simulations]
    return write_records(path, records)


def _file_writers(run, folder: Path) -> dict:
    """{name: write} of the run's files other than the figures and the recording: ``modes.vtu``, one
    deflection XDMF per animated run and ``timeseries.npz``; each ``write()`` writes its file and returns
    its path (any process may call it)."""
    writers = {}
    if run.system.mesh is not None:
        def vtu() -> Path:
            from ..viz.export import write_modes_vtu

            return write_modes_vtu(run.system, run.modal, folder / "modes.vtu")
        writers["modes_vtu"] = vtu

    def deflection(s, key: str):
        def write() -> Path:
            from ..viz.export import write_nodal_deflection_xdmf

            series = [(f"omega_i = {s.omega_i:.6g} rad/s", s.t[s.frame_index], s.w_frames,
                       {"omega_i": f"{s.omega_i!r} rad/s"})]
            return write_nodal_deflection_xdmf(run.system, series, folder / f"deflection_{key}.xdmf",
                                               max_steps=None, x=s.frame_x)
        return write

    animated = [s for s in run.simulations if s.w_frames is not None]
    if animated:
        from ..viz.rerun_log import omega_i_key

        # one file per run: ParaView's Xdmf3 reader merges several temporal collections of one file into a
        # single unnamed block, so the runs would be drawn on top of each other
        for s in animated:
            key = omega_i_key(s.omega_i)
            writers[f"deflection_xdmf_{key}"] = deflection(s, key)
    writers["timeseries"] = lambda: _write_timeseries(run, folder / "timeseries.npz")
    return writers


def _animation(run) -> dict | None:
    """Frames and points of the animated deflection (the XDMF files' and the recording's), or None."""
    from ..viz.shapes import node_positions

    s = next((s for s in run.simulations if s.w_frames is not None), None)
    if s is None:
        return None
    n_nodes = len(node_positions(run.system))
    return {"frames": int(s.w_frames.shape[0]), "points": int(s.w_frames.shape[1]), "nodes": n_nodes,
            "thinned": bool(s.w_frames.shape[1] < n_nodes)}


def _summary(run, model, files: dict) -> dict:
    pol = run.poles
    return {
        "model": run.model_name,
        "description": getattr(model, "description", ""),
        "system": repr(run.system),
        "excitation": run.excitation,
        "target_mode": run.target_mode,
        "omega_i_star": run.omega_i_star,
        "omega_r_star": run.omega_r_star,
        "modes": [{"mode": j + 1, "omega_n": run.modal.omega[j], "frequency_hz": run.modal.omega[j] / (2 * np.pi)}
                  for j in range(run.modal.n_modes)],
        "poles": [pol.mode(j + 1) for j in range(pol.n_modes)],
        "qeff": [dict(row, detail=None if s.qeff is None else s.qeff.as_dict())
                 for row, s in zip(run.table(), run.simulations)],
        "notes": list(run.notes),
        "animation": _animation(run),
        "files": {k: str(v) for k, v in files.items()},
    }


def run(args: argparse.Namespace) -> int:
    """Run the model's experiment and write the output folder; return the exit code."""
    if args.rerun is not None and not args.rerun.endswith(".rrd"):
        raise FebeamError(f"--rerun must end in .rrd, got {args.rerun!r}")
    kw = dict(omega_i=args.omega_i, duration=args.duration, dt=args.dt, n_modes=args.modes)
    early = _figure_process(args, kw)  # forked before the model is loaded: it loads and computes it too
    # a failure ends the figure process before it propagates: before the folder is taken (the copy has
    # written nothing), and inside the folder's block, before its clean-up (nothing writes into it afterwards)
    with early or contextlib.nullcontext():
        from ..experiment.run import run_experiment

        model = load(args)
        folder = _folder(args, model)
        # created and locked now: a second run into it is refused; a failure removes what this run published
        with output_folder(folder, force=args.force), published_or_none([args.rerun]), \
                early or contextlib.nullcontext():
            if early is not None:
                early.go()
            out = sys.stderr if args.json else sys.stdout
            for line in model.report():
                print(line, file=out)
            result = run_experiment(model, **kw)
            if early is not None and not _copy_did(early, early.accepted):
                early = None  # a run too large to compute twice, or a failed copy: its figures are drawn here
            return _written(args, model, folder, result, early, out)


def _folder(args: argparse.Namespace, model) -> Path:
    return Path(args.out) if args.out else Path("febeam-out") / model.name


def _figure_process(args: argparse.Namespace, kw: dict):
    """The process that draws the figures while this one computes (:mod:`._figure_process`), or None:
    no figures asked for, or no fork possible (the platform, or the fork failed)."""
    from ..threads import can_fork

    if args.no_figures or not can_fork():
        return None
    from ._figure_process import FigureProcess, worth_computing_twice

    def prepare():
        from ..experiment.run import run_experiment, run_size

        model = load(args)
        try:
            n_samples, n_runs = run_size(model, omega_i=args.omega_i, duration=args.duration, dt=args.dt)
        except FebeamError:  # the run refuses it, in the command's process, with its own message
            return None
        if not worth_computing_twice(model.system.n_dof, n_samples, n_runs):
            return None
        # the figures show no animation frames
        return run_experiment(model, progress=False, animate=False, **kw), _folder(args, model)

    try:
        return FigureProcess(prepare)
    except OSError:  # no fork now (out of memory, or of processes): the figures are drawn after the run
        return None


def _copy_did(early, step):
    """``step()`` of the figure process (its :meth:`~._figure_process.FigureProcess.accepted` or
    :meth:`~._figure_process.FigureProcess.paths`), or None when the copy failed, and has ended.

    The copy computes what this process has computed already: its failure is its own (out of memory,
    killed), not the run's, and this process draws the figures instead.  A failure of the figures
    themselves then comes again, from here.
    """
    try:
        return step()
    except Exception:  # noqa: BLE001 -- whatever ended the copy, this process can do its work
        early.stop()
        return None


def _written(args: argparse.Namespace, model, folder: Path, result, early, out) -> int:
    """Print the run's tables, write its files (the figures in ``early``, when it draws them) and summary."""
    pol = result.poles
    rows = [(j + 1, result.modal.omega[j + result.modal.n_rigid], pol.zeta[j], pol.omega_r[j], pol.omega_i[j])
            for j in range(pol.n_modes)]
    print("\nmodes and complex poles omega* = omega_r* + i omega_i*", file=out)
    print(format_table(("mode", "omega_n [rad/s]", "zeta", "omega_r* [rad/s]", "omega_i* [rad/s]"), rows,
                       ("{}", "{:.6g}", "{:.5g}", "{:.6g}", "{:.5g}")), file=out)

    files: dict[str, Path] = {}
    recording: dict[str, Path] = {}

    def write_recording() -> None:
        """The Rerun recording: written in this process (Rerun runs threads of its own)."""
        if args.no_rerun:
            return
        from ..viz.run_report import record_run

        info = record_run(result, Path(args.rerun) if args.rerun else folder / "run.rrd", spawn=args.spawn,
                          model_lines=model.report())
        recording["rerun"] = info.path
        if args.spawn and not info.spawned:
            print(f"note: {info.message}; the recording is in {info.path}", file=sys.stderr)

    writers = _file_writers(result, folder)
    if early is not None:  # the figures are being drawn elsewhere: the other files here, meanwhile
        write_recording()
        done = {name: write() for name, write in writers.items()}
        figures = _copy_did(early, early.paths)
        if figures is None:  # the copy failed (out of memory, killed) drawing them: they are drawn here
            from ..viz.run_report import run_figures

            figures = run_figures(result, folder)
        done = {**figures, **done}
    elif not args.no_figures:
        from ..viz.run_report import run_figures

        done = run_figures(result, folder, meanwhile=write_recording, also=writers)
    else:
        write_recording()
        done = {name: write() for name, write in writers.items()}
    files.update({name: path for name, path in done.items() if name not in writers})  # the figures first
    files.update(recording)
    for name in writers:
        files[name] = done[name]
        heavy = done[name].with_suffix(".h5")
        if name.startswith("deflection_xdmf_") and heavy.exists():  # its heavy data (HDF5, with h5py)
            files[name.replace("_xdmf_", "_h5_")] = heavy
    summary = _summary(result, model, files)
    files["summary"] = folder / "summary.json"
    summary["files"]["summary"] = str(files["summary"])
    write_text(files["summary"], json_text(summary))

    table = [(r["omega_i"], "n/a" if r["q_eff"] is None else r["q_eff"], "–" if r["ratio"] is None else r["ratio"])
             for r in result.table()]
    print(f"\nQ_eff of mode {result.target_mode} (omega_i* = {result.omega_i_star:.5g} rad/s; noise-free, ideal "
          "instruments)", file=out)
    print(format_table(("omega_i [rad/s]", "Q_eff", "ratio to omega_i = 0"), table, ("{:.5g}", "{:.5g}", "{:.4g}")),
          file=out)
    for note in result.notes:
        print(f"note: {note}", file=sys.stderr)
    print("note: these are noise-free values: e^(omega_i t) amplifies the instruments' noise, so a real test reads "
          "Q_eff only over the record above its noise floor; `febeam design MODEL` predicts what the model's "
          "[measurement] chain will measure (median and 5-95 % band)", file=sys.stderr)
    print(f"\nwrote {len(files)} files to {folder}", file=out)
    for name, path in files.items():
        print(f"  {path}", file=out)
    if args.json:
        print_json(summary)
    return 0
