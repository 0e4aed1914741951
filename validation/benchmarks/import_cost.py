"""Benchmark: where the import time of scipy's linear algebra goes, with and without deferred numpy submodules.

Run ``python validation/benchmarks/import_cost.py [--quick] [--repeats N]``.  Each run is a fresh
interpreter that imports, in this order and timing each step, numpy, ``scipy._lib._util`` (scipy's
array-API layer, which every scipy subpackage imports first), ``scipy.sparse``, ``scipy.linalg``
and ``scipy.sparse.linalg`` (ARPACK: what ``febeam modes``/``poles`` solve with; it imports
scipy.linalg itself, so no cheaper scipy entry point exists for them).  ``plain`` imports them as
they are; ``deferred`` first calls :func:`febeam.cli._lazy_numpy.defer`, as the ``febeam`` command
does, so that scipy's copy of the numpy namespace does not run ``numpy.f2py``, ``numpy.testing``,
``numpy.polynomial`` and ``numpy.ctypeslib``.  The two alternate, so both see the same load; the
medians of N runs (default 9, ``--quick``: 3), the ratio of the totals and the load average are
printed.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

STEPS = ("numpy", "defer", "scipy._lib._util", "scipy.sparse", "scipy.linalg", "scipy.sparse.linalg")

PROBE = """
import sys, time
t = [time.perf_counter()]
import numpy
t.append(time.perf_counter())
if sys.argv[1] == "deferred":
    from febeam.cli._lazy_numpy import defer
    defer()
t.append(time.perf_counter())
for name in ("scipy._lib._util", "scipy.sparse", "scipy.linalg", "scipy.sparse.linalg"):
    __import__(name)
    t.append(time.perf_counter())
unused = ("numpy.f2py.crackfortran", "numpy.testing._private.utils", "unittest", "numpy.polynomial.polynomial")
print(" ".join(f"{b - a:.6f}" for a, b in zip(t, t[1:])), sum(m in sys.modules for m in unused))
"""


def one_run(mode: str) -> tuple[list[float], int]:
    """Step times [s] of one fresh interpreter, and how many of the unused numpy modules it ran."""
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    done = subprocess.run([sys.executable, "-c", PROBE, mode], capture_output=True, text=True, env=env, cwd=ROOT)
    if done.returncode != 0:
        raise SystemExit(f"the import probe failed ({done.returncode}): {done.stderr.strip()}")
    *times, unused = done.stdout.split()
    return [float(x) for x in times], int(unused)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="three runs of each (CI)")
    p.add_argument("--repeats", type=int, help="runs of each (default 9, --quick 3)")
    a = p.parse_args(argv)
    repeats = a.repeats or (3 if a.quick else 9)
    before = os.getloadavg()[0]
    rows: dict[str, list[list[float]]] = {"plain": [], "deferred": []}
    ran: dict[str, int] = {}
    for _ in range(repeats):
        for mode in rows:
            times, ran[mode] = one_run(mode)
            rows[mode].append(times)
    after = os.getloadavg()[0]
    print(f"median of {repeats} fresh interpreters, step by step [ms]; load average {before:.2f} / {after:.2f}")
    print(f"{'':<9}" + "".join(f"{s:>21}" for s in STEPS) + f"{'total':>9}  unused numpy modules run")
    totals = {}
    for mode, runs in rows.items():
        med = [statistics.median(col) for col in zip(*runs)]
        totals[mode] = statistics.median(sum(r) for r in runs)
        print(f"{mode:<9}" + "".join(f"{1e3 * v:>21.1f}" for v in med) + f"{1e3 * totals[mode]:>9.1f}  {ran[mode]} of 4")
    print(f"import speed-up {totals['plain'] / totals['deferred']:.2f}x "
          f"({1e3 * (totals['plain'] - totals['deferred']):.0f} ms saved)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
