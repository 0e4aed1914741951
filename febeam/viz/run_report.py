"""Pictures and recordings of a :class:`~febeam.experiment.RunResult`.

Adapters from the run's result objects to the plain-array inputs of
:mod:`febeam.viz.rerun_log` and :mod:`febeam.viz.figures`, and the set of
figures ``febeam run`` writes.
"""

from __future__ import annotations

import math
import os
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np

from ..errors import AnalysisError
from ..experiment.run import signal_kind
from ..threads import can_fork
from .figures import (envelope_plot, frf_plot, mode_shapes_plot, pole_map_plot, qeff_omega_i_plot,
                      response_plot, save_figure)
from .rerun_log import FrfCurve, RecordingInfo, Trace, modes_summary, write_recording


def traces(run) -> list[Trace]:
    """One :class:`Trace` per simulation of ``run``."""
    at = run.load_at
    load_at = 0.0 if at is None else at.coordinate
    # Trace computes e^(omega_i t) even when z and f are given (as here); on long records it overflows unused.
    with np.errstate(over="ignore"):
        return [Trace(omega_i=s.omega_i, t=s.t, x=s.x, F=s.load, z=s.z, f=s.f, w_nodes=s.w_frames,
                      frame_index=s.frame_index, x_nodes=s.frame_x, output=run.output.description, load_at=load_at,
                      output_at=run.output.coordinate, load_unit=run.load_unit)
                for s in run.simulations]


def frf_curves(run) -> list[FrfCurve]:
    """One :class:`FrfCurve` (|H| over the run's band) per simulation."""
    return [FrfCurve(s.omega_i, s.omega, np.abs(s.H), s.q_eff,
                     omega_peak=None if s.qeff is None else float(s.qeff.omega_peak),
                     bandwidth=None if s.qeff is None else float(s.qeff.bandwidth))
            for s in run.simulations]


def qeff_markdown(run) -> str:
    """The Q_eff table as Markdown."""
    lines = ["| ωi [rad/s] | Q_eff | ratio to ωi = 0 | ωp [rad/s] | Δω [rad/s] |", "|---|---|---|---|---|"]
    for row in run.table():
        q = "n/a" if row["q_eff"] is None else f"{row['q_eff']:.5g}"
        r = "–" if row["ratio"] is None else f"{row['ratio']:.4g}"
        wp = "–" if row["omega_peak"] is None else f"{row['omega_peak']:.6g}"
        bw = "–" if row["bandwidth"] is None else f"{row['bandwidth']:.4g}"
        lines.append(f"| {row['omega_i']:.4g} | {q} | {r} | {wp} | {bw} |")
    lines.append("")
    lines.append(f"target mode {run.target_mode}: ωi* = {run.omega_i_star:.5g} rad/s, "
                 f"ωr* = {run.omega_r_star:.6g} rad/s")
    for note in run.notes:
        lines.append(f"- {note}")
    return "\n".join(lines)


def summary_markdown(run, model_lines=()) -> str:
    """Model summary (model report, excitation, modes and poles) as Markdown."""
    ex = run.excitation
    lines = [f"## {run.model_name}", ""]
    lines += [f"    {s}" for s in model_lines]
    lines += ["", f"**Excitation**: {ex['kind']} at {ex['where']}, {ex['signal']}, ω0 = {ex['omega0']:.6g} rad/s, "
              f"N = {ex['cycles']}, amplitude {ex['amplitude']:g} {ex['load_unit']}; record {ex['duration']:g} s "
              f"at dt = {ex['dt']:g} s; output: {ex['output']}", ""]
    lines.append(modes_summary(run.system, run.modal, run.poles))
    return "\n".join(lines)


def record_run(run, path: str | os.PathLike, *, spawn: bool = False, model_lines=(),
               recording_id: str | None = None, max_samples: int | None = 50_000) -> RecordingInfo:
    """Write the .rrd of a whole run (see :mod:`febeam.viz.rerun_log` for its entities)."""
    return write_recording(path, system=run.system, modal=run.modal, poles=run.poles, traces=traces(run),
                           frfs=frf_curves(run), summary=summary_markdown(run, model_lines),
                           qeff_table=qeff_markdown(run), spawn=spawn, recording_id=recording_id,
                           max_samples=max_samples)


def qeff_curve(run, *, n_coarse: int = 17, n_fine: int = 9, n_omega0: int = 61) -> tuple[np.ndarray, np.ndarray]:
    """Q_eff against omega_i from the closed-form sweep (:func:`febeam.frequency.sweep.sweep`), for Fig. 3-1b.

    The sweep drives the run's structure, at the run's load and output, with
    F0 e^(-omega_i t) sin(omega0 t) over the run's record (T, dt) and reads
    Q_eff off |Z(omega0)| (eq. 3-3), in closed form: no simulation.  The
    omega_i grid covers 0 to 2 omega_i* (``n_coarse`` points) and, densely,
    omega_i* +- 10 % (``n_fine`` points), where the peak is; omega0 spans
    omega_r* +- max(100 rad/s, 6 half-power widths at omega_i = 0).

    Parameters
    ----------
    run : RunResult
        The run.
    n_coarse, n_fine, n_omega0 : int
        Grid sizes.

    Returns
    -------
    omega_i : ndarray, shape (n,)
        Decay exponents [rad/s], increasing.
    q_eff : ndarray, shape (n,)
        Q_eff [–]; nan where the sweep could not measure it.
    """
    import warnings

    from ..frequency.sweep import sweep
    from ..threads import blas_threads

    ws, wr = run.omega_i_star, run.omega_r_star
    wi = np.unique(np.concatenate([np.linspace(0.0, 2.0 * ws, n_coarse), ws * (1 + np.linspace(-0.1, 0.1, n_fine))]))
    ref = run.reference
    half = 100.0 if ref is None or ref.qeff is None else max(100.0, 6.0 * float(ref.qeff.bandwidth))
    w0 = np.linspace(max(wr - half, 1e-3), wr + half, n_omega0)
    # one BLAS thread for the small dense eigenproblem: 3-4x faster on a loaded 2-core machine (measured)
    with warnings.catch_warnings(), blas_threads(2 * run.system.n_dof):
        warnings.simplefilter("ignore")  # unmeasurable points come back as nan
        res = sweep(run.system, wi, w0, duration=run.duration, dt=run.dt, force=run.load_vector, output=run.output,
                    windows=None, progress=False)
    return wi, np.array(res.q_eff[:, 0], dtype=float)


def _theory_envelope(run, t: np.ndarray):
    """Eq. 2-18 for the target mode alone under a sustained F0 e^(-omega_i* t) sin(omega_r* t):
    envelope F0 t e^(-omega_i* t) / (2 m omega_r*), with 1/m = |c phi| |b phi| (mass-normalised phi)."""
    k = run.target_mode - 1 + run.modal.n_rigid
    phi = run.modal.shapes[:, k]
    gain = abs(run.output.vector @ phi) * abs(run.load_vector @ phi)  # 1 / modal mass seen from load and output [1/kg]
    best = run.target
    amp = run.signal.amplitude * gain / (2 * run.omega_r_star)
    return amp * t * np.exp(-best.omega_i * t), amp / (math.e * best.omega_i), 1.0 / best.omega_i


def run_figures(run, folder: str | os.PathLike, *, processes: int | None = None,
                meanwhile: Callable[[], object] | None = None,
                also: dict[str, Callable[[], Path]] | None = None) -> dict[str, Path]:
    """Write the run's figures (PNG) into ``folder``, and the caller's files ``also``; return {name: path}.

    ``frf.png`` (normalised amplitude-frequency curves of every omega_i, with
    Q_eff in the legend, the record length and resolution) is the headline
    figure; ``qeff_vs_omega_i.png`` draws the closed-form sweep of
    :func:`qeff_curve` through the run's points; the response figures show
    the burst and its decay (:func:`~febeam.viz.rerun_log.event_window`) and
    the envelopes on a log scale; ``envelope.png`` adds eq. 2-18.  Each
    figure is drawn once, when it is written (:func:`figure_writers`).

    Parameters
    ----------
    run : RunResult
        The run.
    folder : str or path-like
        Existing folder to write into.
    processes : int, optional
        1: draw every figure in this process.  2: draw them in this process
        and a forked copy of it, each taking the next figure not yet taken,
        the costliest first (the same PNGs, byte for byte).  Default: 2
        where that is safe and can help (Linux, this process runs a single
        thread, two CPUs are available), else 1.
    meanwhile : callable, optional
        Other work of the caller (writing the run's other files, say), called
        once with no arguments in this process: first, while the forked copy
        draws, then this process draws what is left; or after all figures with
        one process.  Its result is ignored; an exception it raises stops the
        figure process and propagates.
    also : dict, optional
        {name: write} of the caller's other files: each ``write()`` writes
        one and returns its path, in whichever process is free after the
        figures (so it must not depend on state either process changes).
        Their paths come after the figures' in the returned dict.
    """
    if processes not in (None, 1, 2):
        raise AnalysisError(f"processes must be 1 or 2, got {processes!r}")
    writers = figure_writers(run, folder)
    also = dict(also or {})
    if set(also) & set(writers):
        raise AnalysisError(f"also has the names of figures: {sorted(set(also) & set(writers))}")
    if processes is None:
        processes = 2 if can_fork() else 1
    if processes == 1:
        done = {name: write() for name, write in {**writers, **also}.items()}
        if meanwhile is not None:
            meanwhile()
        return done
    import matplotlib.backends.backend_agg  # noqa: F401 -- imported once, before the fork, not by each process
    import matplotlib.figure  # noqa: F401

    first = [n for n in COSTLIEST_FIRST if n in writers] + [n for n in writers if n not in COSTLIEST_FIRST]
    done = _written_in_fork({**{n: writers[n] for n in first}, **also}, meanwhile)
    return {name: done[name] for name in [*writers, *also]}


#: The figures of :func:`figure_writers`, costliest first (CPU of each, measured on ``febeam run
#: models/acrylic.toml``): the two processes take them in this order, so the last to finish waits for
#: at most one of the cheap ones.
COSTLIEST_FIRST = ("response_reference", "response", "qeff", "envelope", "frf", "modes", "poles")


def _written_in_fork(writers: dict[str, Callable[[], Path]],
                     meanwhile: Callable[[], object] | None = None) -> dict[str, Path]:
    """Call every writer once, in this process or in a forked child; {name: path} of all.

    The child starts drawing at once; this process calls ``meanwhile()`` first.  Each process then
    takes the next writer nobody has taken (in the order of ``writers``) until none is left.  When the
    fork fails, this process calls ``meanwhile()`` and then every writer itself.
    """
    import multiprocessing

    ctx = multiprocessing.get_context("fork")
    names = list(writers)
    taken = ctx.Value("i", 0)  # how many writers have been taken, by either process (shared memory)

    def draw() -> dict[str, Path]:
        done = {}
        while True:
            with taken.get_lock():
                k = taken.value
                taken.value = k + 1
            if k >= len(names):
                return done
            done[names[k]] = writers[names[k]]()

    receive, send = ctx.Pipe(duplex=False)

    def child() -> None:
        try:
            result = ("ok", draw())
        except BaseException as exc:  # noqa: BLE001 -- every failure goes back to the parent
            result = ("error", exc)
        send_outcome(send, result, "process drawing figures")

    proc = ctx.Process(target=child, name="febeam-figures", daemon=True)
    try:
        proc.start()
    except OSError:  # no fork now (out of memory, or of processes): every writer here, after meanwhile
        receive.close()
        send.close()
        if meanwhile is not None:
            meanwhile()
        return {name: write() for name, write in writers.items()}
    send.close()  # the child holds the only writing end: its death ends receive.recv() with EOFError
    status = None
    try:
        if meanwhile is not None:
            meanwhile()
        done = draw()
        try:
            status, value = receive.recv()
        except EOFError:
            status, value = "error", None
    finally:
        if status is None:  # this process failed: the child's figures are not wanted
            proc.terminate()
        proc.join()
        receive.close()
    if status == "error":
        raise value or AnalysisError(f"the process drawing figures ended without a result "
                                     f"(exit code {proc.exitcode})")
    return {**done, **value}


def send_outcome(send, outcome: tuple[str, object], what: str) -> None:
    """Send a forked process's outcome, ``("ok", value)`` or ``("error", exception)``, to its parent.

    Parameters
    ----------
    send : multiprocessing.connection.Connection
        The writing end of the pipe to the parent.
    outcome : tuple
        ``("ok", value)`` or ``("error", exception)``.
    what : str
        The process, for the messages ("process drawing figures").

    Notes
    -----
    An exception's frames do not pickle: where it was raised goes along as a note
    (:meth:`BaseException.add_note`), which a traceback printed by the parent shows and a one-line
    error message (``str(exc)``) leaves out.  An exception that does not pickle is sent as an
    :class:`~febeam.errors.AnalysisError` with its text.
    """
    import traceback

    status, value = outcome
    if status == "error" and isinstance(value, BaseException) and value.__traceback__ is not None:
        frames = "".join(traceback.format_tb(value.__traceback__)).rstrip()
        value.add_note(f"raised in the {what} (pid {os.getpid()}), most recent call last:\n{frames}")
    try:
        send.send(outcome)
    except Exception:  # an exception that does not pickle: send its text
        send.send(("error", AnalysisError(f"the {what} failed: {value!r}")))


def figure_writers(run, folder: str | os.PathLike) -> dict[str, Callable[[], Path]]:
    """What :func:`run_figures` writes: {name: write}, where ``write()`` draws that figure, saves it into
    ``folder`` and returns its path.  Nothing is drawn or computed before ``write()`` is called (the
    closed-form sweep of ``qeff_vs_omega_i.png`` included)."""
    from .rerun_log import event_window

    folder = Path(folder)
    best, ref = run.target, run.reference
    writers: dict[str, Callable[[], Path]] = {}

    def frf() -> Path:
        fig = frf_plot(frf_curves(run), omega_r=run.omega_r_star, record_length=run.duration)
        fig.axes[0].set_title(f"{run.model_name}: amplitude–frequency response of z(t) for each ωi")
        return save_figure(fig, folder / "frf.png")

    def qeff() -> Path:
        qs = [(s.omega_i, s.q_eff) for s in run.simulations if s.q_eff is not None]
        wi, q = qeff_curve(run)
        fig = qeff_omega_i_plot(wi, q, omega_i_star=run.omega_i_star, simulated=np.array(qs).T if qs else None,
                                label=f"closed-form sweep: sine drive, T = {run.duration:g} s (eq. 3-3)",
                                simulated_label=f"this run ({signal_kind(run.signal)}, FRF of z/f)")
        fig.axes[0].set_title(f"{run.model_name}: Q_eff of mode {run.target_mode} against ωi")
        return save_figure(fig, folder / "qeff_vs_omega_i.png")

    def response(sim, name: str):
        def write() -> Path:
            trs = traces(run)
            tr = {t.omega_i: t for t in trs}
            return save_figure(response_plot(tr[sim.omega_i], t_shown=event_window(trs)), folder / name)
        return write

    def envelope() -> Path:
        # Fig. 3-3: the displacement at omega_i* and its envelope, with eq. 2-18 for the target mode alone.
        kw = {}
        if best.omega_i > 0:
            env, x_max, t_max = _theory_envelope(run, best.t)
            kw = dict(theory=(best.t, env), x_max_theory=x_max, t_max_theory=t_max,
                      theory_label="eq. 2-18: F0 t e^(−ωi* t) / (2 m ωr*), sustained sine at ωr*, target mode alone")
            sig = run.signal
            if signal_kind(sig) == "burst" or not math.isclose(sig.omega0, run.omega_r_star, rel_tol=1e-3):
                kw["note"] = (f"this run drives a {signal_kind(sig)} at ω0 = {sig.omega0:.5g} rad/s"
                              + (f" ending at t = {sig.duration:.3g} s" if hasattr(sig, "duration") else "")
                              + f", not the sustained sine at ωr* = {run.omega_r_star:.5g} rad/s of eq. 2-18")
        fig = envelope_plot(best.t, best.x, t_max_shown=min(best.t[-1], 5.0 / max(best.omega_i, 1e-9)), **kw)
        fig.axes[0].set_title(f"{run.model_name}: x(t) at {run.output.description} for ωi = {best.omega_i:.4g} rad/s")
        return save_figure(fig, folder / "envelope.png")

    writers["frf"] = frf
    if run.omega_i_star > 0:
        writers["qeff"] = qeff
    writers["modes"] = lambda: save_figure(mode_shapes_plot(run.system, run.modal, poles=run.poles),
                                           folder / "modes.png")
    writers["poles"] = lambda: save_figure(pole_map_plot(run.poles, highlight=run.target_mode), folder / "poles.png")
    writers["response"] = response(best, "response_optimal.png")
    if ref is not None and ref is not best:
        writers["response_reference"] = response(ref, "response_omega_i_0.png")
    writers["envelope"] = envelope
    return writers
