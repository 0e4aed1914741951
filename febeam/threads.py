"""How many BLAS threads febeam's hot paths may use.

OpenBLAS starts one thread per core and lets them spin while they wait for work.  febeam's hot
paths hand BLAS small or memory-bound operations: Lanczos vectors (``n_dof x ncv`` matrix-vector
products), SuperLU's supernodes of a banded matrix, dense eigensolves of a few hundred DOFs.  For
those the extra threads buy nothing, and on a shared machine, where another process holds the
other cores, they cost much more than they save: each spinning thread waits for a core the
scheduler has given away (measured by ``validation/benchmarks/eigen_accuracy.py``, which prints
the ratio with and without the limit).

:func:`blas_threads` wraps such a block and caps the BLAS threads (through threadpoolctl) for its
duration, restoring the previous setting on exit.  The cap comes from the environment variable
``FEBEAM_BLAS_THREADS``:

* unset or ``auto`` — one thread, unless the block factorises or multiplies a dense matrix of at
  least :data:`DENSE_PARALLEL` rows *and* cores are idle (1-minute load average, this process
  counted as one task): then as many threads as idle cores;
* a positive integer ``N`` — at most ``N`` threads in febeam's hot paths, whatever the load
  (``1`` when many febeam processes run at once, one per core);
* ``off`` — febeam never changes the BLAS threads (``OPENBLAS_NUM_THREADS`` and friends decide).

The thread count of a BLAS library is global to the process: the cap also applies to other Python
threads while a febeam hot path runs.

Idle OpenBLAS threads spin for about 2**28 cycles (~0.1 s) before they sleep, also right after the
library loads: numpy and scipy each load their own OpenBLAS, so a process burns ~0.2 s of CPU in
threads that have nothing to do (on a 2-core machine, as long as ``febeam poles`` computes).  The
``febeam`` command therefore calls :func:`short_idle_spin` before it imports numpy: the idle threads
sleep at once (``OPENBLAS_THREAD_TIMEOUT``, OpenBLAS's minimum 4, 2**4 cycles).  The number of
threads, and what each computes, stay as they were; a parallel block wakes its threads from sleep
instead of from a spin, which costs microseconds against the milliseconds of the dense blocks
(:data:`DENSE_PARALLEL` rows and up) that febeam lets run in parallel.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Iterator
from contextlib import contextmanager

from .errors import AnalysisError

ENV = "FEBEAM_BLAS_THREADS"
DENSE_PARALLEL = 1000  # rows of a dense factorisation from which more BLAS threads can pay off
IDLE_SPIN_ENV = "OPENBLAS_THREAD_TIMEOUT"  # read by OpenBLAS when it loads: idle threads spin 2**value cycles
IDLE_SPIN = "4"  # OpenBLAS's minimum (its default is 28)

_controller = None


def _blas():
    """threadpoolctl's controller of the loaded BLAS libraries (built once: scanning them costs ~0.3 ms)."""
    global _controller
    if _controller is None:
        from threadpoolctl import ThreadpoolController

        _controller = ThreadpoolController().select(user_api="blas")
    return _controller


def usable_cores() -> int:
    """Number of cores this process may run on (its CPU affinity where the platform reports it)."""
    if hasattr(os, "sched_getaffinity"):
        return max(1, len(os.sched_getaffinity(0)))
    return max(1, os.cpu_count() or 1)


def can_fork() -> bool:
    """Whether this process may fork a copy of itself to share its work: Linux (macOS's system
    libraries, Accelerate BLAS among them, are not fork-safe), a single Python thread running (a fork
    copies only the calling thread, so a lock another thread holds would stay held) and two usable
    cores or more (else the copy only takes turns with this process)."""
    import multiprocessing
    import threading

    if not sys.platform.startswith("linux"):
        return False
    return ("fork" in multiprocessing.get_all_start_methods() and threading.active_count() == 1
            and usable_cores() >= 2)


def idle_cores() -> int:
    """Cores not taken by other processes: usable cores minus (1-minute load average - 1), at least 1."""
    try:
        others = max(0.0, os.getloadavg()[0] - 1.0)  # this process is one of the runnable tasks
    except (AttributeError, OSError):  # no load average (Windows)
        others = 0.0
    return max(1, int(usable_cores() - others))


def thread_limit(n_dense: int = 0) -> int | None:
    """The BLAS thread cap for a block of febeam numerics, or ``None`` for no cap.

    Parameters
    ----------
    n_dense : int
        Rows of the largest dense matrix the block factorises or multiplies (level-3 BLAS);
        0 when it hands BLAS only vectors, thin matrices or sparse factors.

    Returns
    -------
    int or None
        Maximum number of BLAS threads (see the module docstring for the rule), ``None`` when
        ``FEBEAM_BLAS_THREADS=off``.

    Raises
    ------
    AnalysisError
        If ``FEBEAM_BLAS_THREADS`` is neither ``auto``, ``off`` nor a positive integer.
    """
    setting = os.environ.get(ENV, "auto").strip().lower()
    if setting in ("", "auto"):
        return idle_cores() if n_dense >= DENSE_PARALLEL else 1
    if setting == "off":
        return None
    try:
        value = int(setting)
    except ValueError:
        value = 0
    if value < 1:
        raise AnalysisError(f"{ENV} must be 'auto', 'off' or a positive integer, got {os.environ[ENV]!r}")
    return value


def short_idle_spin() -> bool:
    """Let OpenBLAS's idle threads sleep at once instead of spinning ~0.1 s, for a process about to load numpy.

    Sets ``OPENBLAS_THREAD_TIMEOUT`` to :data:`IDLE_SPIN` unless it is set already, ``FEBEAM_BLAS_THREADS``
    is ``off`` (febeam then leaves the BLAS threads alone) or numpy is loaded (its OpenBLAS has read the
    environment; setting it then would reach only child processes).  Child processes inherit it.

    Returns
    -------
    bool
        True when the variable was set.
    """
    if IDLE_SPIN_ENV in os.environ or "numpy" in sys.modules:
        return False
    if os.environ.get(ENV, "auto").strip().lower() == "off":
        return False
    os.environ[IDLE_SPIN_ENV] = IDLE_SPIN
    return True


@contextmanager
def blas_threads(n_dense: int = 0) -> Iterator[int | None]:
    """Cap the BLAS threads for the duration of a ``with`` block (never raises them).

    Parameters
    ----------
    n_dense : int
        Rows of the largest dense matrix the block factorises or multiplies; see
        :func:`thread_limit`.

    Yields
    ------
    int or None
        The BLAS thread count inside the block (``None`` when ``FEBEAM_BLAS_THREADS=off``).
    """
    cap = thread_limit(n_dense)
    if cap is None:
        yield None
        return
    blas = _blas()
    current = max((lib.num_threads for lib in blas.lib_controllers), default=cap)
    if current <= cap:
        yield current
        return
    with blas.limit(limits=cap):
        yield cap
