"""Benchmark: the CPU that idle OpenBLAS threads burn in one ``febeam poles``, with and without the short spin.

Run ``python validation/benchmarks/blas_idle.py [--quick] [--repeats N]``.  ``febeam poles
models/acrylic.toml`` runs as a fresh process, alternately with ``OPENBLAS_THREAD_TIMEOUT=28``
(OpenBLAS's default: idle threads spin ~0.1 s, also right after the library loads) and with the
command's own setting (:func:`febeam.threads.short_idle_spin`: 4, they sleep at once).  Prints the
median wall and CPU time (user + system, every thread of the process) of N runs each (default 9,
``--quick``: 3), their ratio, and the load average; the printed table must be the same in both.
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
COMMAND = ["poles", "models/acrylic.toml"]


def one_run(timeout: str | None) -> tuple[float, float, str]:
    """Wall and CPU time [s] of one fresh ``febeam poles``, and what it printed."""
    env = {k: v for k, v in os.environ.items() if k != "OPENBLAS_THREAD_TIMEOUT"}
    env.update(PYTHONPATH=str(ROOT), MPLBACKEND="Agg", **({"OPENBLAS_THREAD_TIMEOUT": timeout} if timeout else {}))
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "febeam", *COMMAND], cwd=ROOT, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode != 0:
        raise SystemExit(f"febeam {' '.join(COMMAND)} failed ({done.returncode}): {done.stderr.strip()}")
    return wall, r1.ru_utime + r1.ru_stime - r0.ru_utime - r0.ru_stime, done.stdout


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="three runs of each (CI)")
    p.add_argument("--repeats", type=int, help="runs of each (default 9, --quick 3)")
    a = p.parse_args(argv)
    repeats = a.repeats or (3 if a.quick else 9)
    variants = {"spin 2**28 (OpenBLAS default)": "28", "spin 2**4 (febeam command)": None}
    before = os.getloadavg()[0]
    runs: dict[str, list[tuple[float, float, str]]] = {k: [] for k in variants}
    for _ in range(repeats):
        for name, timeout in variants.items():
            runs[name].append(one_run(timeout))
    after = os.getloadavg()[0]
    outputs = {r[2] for rs in runs.values() for r in rs}
    print(f"febeam {' '.join(COMMAND)}: median of {repeats} fresh runs each; load average {before:.2f} / {after:.2f}")
    med = {}
    for name, rs in runs.items():
        med[name] = (statistics.median(r[0] for r in rs), statistics.median(r[1] for r in rs))
        print(f"{name:<32} wall {med[name][0]:.3f} s  cpu {med[name][1]:.3f} s")
    (w0, c0), (w1, c1) = med.values()
    print(f"cpu ratio {c0 / c1:.2f}x, wall ratio {w0 / w1:.2f}x; printed output identical: {len(outputs) == 1}")
    return 0 if len(outputs) == 1 else 1


if __name__ == "__main__":
    sys.exit(main())
