"""The figures of ``febeam run`` drawn while the run is being computed.

On two cores, ``febeam run`` is CPU-bound, and one process used to run
alone until the figures could start: the imports, the model, the run, then
matplotlib's import (~0.4 s).  :class:`FigureProcess` forks as the command
starts instead.  The copy loads the model and computes the run itself,
with the same code on the same input (the same numbers, bit for bit: its
PNGs equal those drawn from this process's result, as
``tests/test_figure_process.py`` checks), imports matplotlib, and, once this
process has taken the output folder (:meth:`FigureProcess.go`), draws the
figures in two processes (:func:`febeam.viz.run_report.run_figures`).
Meanwhile this process loads the model, computes the run, writes the
recording and the other files.  The run is computed twice, so the copy
declines a run too large for that (:func:`worth_computing_twice`); this
process then draws the figures after its run, as before.
"""

from __future__ import annotations

import os
import signal
import warnings
from collections.abc import Callable
from pathlib import Path

from ..errors import AnalysisError

#: Most bytes of recorded arrays (5 float64 arrays of the record per simulation) a run may hold to be
#: computed twice: the copy holds its own (the acrylic model's run: 3 x 100,001 samples, 12 MB).
TWICE_BYTES = 256 * 2**20
#: Most degrees of freedom of a model whose run is computed twice (loading and calibrating the model,
#: its modes and the simulations all grow with them).  Between 1000 and 2000 the two runs are not the same
#: bits by construction: a dense block of :data:`febeam.threads.DENSE_PARALLEL` rows or more takes its BLAS
#: threads from the load average at that moment (:func:`febeam.threads.thread_limit`), and a general dense
#: eigensolve differs in its last bits with 1 or 2 threads.  A run reaches one only in the dense modal solve:
#: a chain keeping every mode, whose tridiagonal K gives the same bits either way (checked at 1200 DOFs), or
#: a beam asked for ``--modes`` within 2 of its DOFs, whose figures may then differ in round-off.
TWICE_DOFS = 2000


def worth_computing_twice(n_dof: int, n_samples: int, n_runs: int) -> bool:
    """Whether a run is small enough to compute again in the figure process.

    Parameters
    ----------
    n_dof : int
        Degrees of freedom of the model.
    n_samples : int
        Samples of the record.
    n_runs : int
        Simulations of the run (decay exponents; an upper bound will do).
    """
    return n_dof <= TWICE_DOFS and 5 * 8 * n_samples * n_runs <= TWICE_BYTES


class FigureProcess:
    """A forked process that computes a run (``prepare()``) and writes its figures.

    Start it before this process loads the model; call :meth:`go` once this process holds the
    output folder (nothing is written into it before), :meth:`accepted` to learn whether the copy
    draws the figures (False: it declined, and has ended), then :meth:`paths`, which waits for the
    figures and returns {name: path} (as :func:`~febeam.viz.run_report.run_figures`) or raises what
    failed there.  :meth:`stop` ends it, and its own figure process, when this process fails.

    Parameters
    ----------
    prepare : callable
        Returns ``(run, folder)``: the run (a :class:`~febeam.experiment.RunResult`) and the output
        folder its figures go into (which exists once :meth:`go` is called), or None to decline.
        Whatever it prints is discarded, and its warnings are ignored: this process reports them.
    """

    def __init__(self, prepare: Callable[[], tuple[object, os.PathLike] | None]) -> None:
        import multiprocessing

        ctx = multiprocessing.get_context("fork")
        self._receive, send = ctx.Pipe(duplex=False)  # copy -> here: "accepted"/"declined", then the result
        wait, self._go = ctx.Pipe(duplex=False)  # here -> copy: the folder is ours
        self._accepted: bool | None = None
        self._ended = False  # the copy has ended and been waited for, and the pipes are closed

        def child() -> None:
            # a process group of its own, with the figure process it forks: stop() ends both at once
            os.setpgid(0, 0)
            # this process's ends: held here too, the go pipe would never read EOF when this process dies
            self._go.close()
            self._receive.close()
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, 1)  # what the model and the run print is this process's to print
            os.dup2(devnull, 2)
            try:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    prepared = prepare()
                    if prepared is None:
                        send.send(("declined", None))
                        return
                    run, folder = prepared
                    send.send(("accepted", None))
                    from ..viz.run_report import run_figures
                    import matplotlib.backends.backend_agg  # noqa: F401 -- before the folder is ours
                    import matplotlib.figure  # noqa: F401

                    try:
                        wait.recv()  # go(): the folder is the command's now
                    except EOFError:  # the command ended before the folder was its
                        return
                    result = ("ok", run_figures(run, folder))
            except BaseException as exc:  # noqa: BLE001 -- every failure goes back to the parent
                result = ("error", exc)
            from ..viz.run_report import send_outcome

            send_outcome(send, result, "process drawing the figures")

        # not a daemon: it forks a figure process of its own
        self._proc = ctx.Process(target=child, name="febeam-figures", daemon=False)
        self._proc.start()
        send.close()  # the copies hold the only writing ends: their deaths end recv() with EOFError
        wait.close()
        try:
            os.setpgid(self._proc.pid, self._proc.pid)  # here too: a stop() right away finds the group
        except OSError:  # it has set it itself, or has ended already
            pass

    def __enter__(self) -> "FigureProcess":
        return self

    def __exit__(self, *exc_info) -> None:
        """A failure in the ``with`` block ends the figure processes (:meth:`stop`), unless they have ended,
        before it propagates."""
        if exc_info[0] is not None and not self._ended:
            self.stop()

    def go(self) -> None:
        """Let the copy write into the output folder (this process holds it now)."""
        try:
            self._go.send(True)
        except OSError:  # it has ended: accepted() or paths() says how
            pass

    def _message(self) -> tuple[str, object]:
        try:
            return self._receive.recv()
        except EOFError:
            return "error", None

    def _failed(self, value) -> AnalysisError:
        self._proc.join()
        self._close()
        return value or AnalysisError(f"the process drawing the figures ended without a result "
                                      f"(exit code {self._proc.exitcode})")

    def accepted(self) -> bool:
        """Whether the copy computed the run and draws its figures (waits for its answer)."""
        if self._accepted is None:
            status, value = self._message()
            if status == "error":
                raise self._failed(value)
            self._accepted = status == "accepted"
            if not self._accepted:
                self._proc.join()
                self._close()
        return self._accepted

    def paths(self) -> dict[str, Path]:
        """Wait for the figures; {name: path} of each, in :func:`~febeam.viz.run_report.run_figures`'s order."""
        if not self.accepted():
            raise AnalysisError("the figure process declined the run: draw its figures here")
        status, value = self._message()
        if status == "error":
            raise self._failed(value)
        self._proc.join()
        self._close()
        return value

    def stop(self) -> None:
        """End the figure processes (this one failed: their figures are not wanted) and wait until
        they have: nothing writes into the folder after this returns.  Nothing to do once the copy has
        ended and been waited for (its process group's number may have been given to another)."""
        if self._ended:
            return
        try:
            os.killpg(self._proc.pid, signal.SIGKILL)
        except OSError:  # the group has ended already
            pass
        try:
            while True:  # until every process holding the pipe's writing end has ended
                self._receive.recv_bytes()
        except (EOFError, OSError):
            pass
        self._proc.join()
        self._close()

    def _close(self) -> None:
        self._ended = True
        self._receive.close()
        self._go.close()
