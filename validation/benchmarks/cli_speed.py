"""Benchmark: wall time of the main commands, each run as a fresh subprocess.

Run ``python validation/benchmarks/cli_speed.py [--quick] [--root DIR] [--repeats N]``.  Times
``febeam poles`` (acrylic and aluminium), ``febeam modes``, ``febeam sweep`` and ``febeam run`` on the
shipped models (the import of the package included, as a user sees it) and prints the median of N
runs (default 5; ``--quick``: 2) with the load average of the machine, which the numbers depend on.
``--baseline DIR`` points at another checkout of febeam (an older commit, say, from ``git archive``):
its runs alternate with this checkout's, so that both see the same load, and the ratio is printed.
A fresh interpreter per run: nothing is warm but the operating system's file cache.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def commands(out: str) -> dict[str, list[str]]:
    """The timed command lines (after ``python -m febeam``), by name."""
    return {
        "poles": ["poles", "models/acrylic.toml"],
        "poles-al": ["poles", "models/aluminium.toml"],
        "modes": ["modes", "models/acrylic.toml"],
        "sweep": ["sweep", "models/two_dof.toml"],
        "run": ["run", "models/acrylic.toml", "--out", out, "--force"],
    }


def time_command(root: Path, argv: list[str], repeats: int) -> list[float]:
    """Wall times [s] of ``python -m febeam argv`` run ``repeats`` times from ``root``."""
    env = dict(os.environ, PYTHONPATH=str(root), MPLBACKEND="Agg", FEBEAM_PROGRESS="0")
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        done = subprocess.run([sys.executable, "-m", "febeam", *argv], cwd=root, env=env,
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        times.append(time.perf_counter() - t0)
        if done.returncode != 0:
            raise SystemExit(f"febeam {' '.join(argv)} failed ({done.returncode}): {done.stderr.strip()}")
    return times


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="two runs of each command (CI)")
    p.add_argument("--repeats", type=int, help="runs per command (default 5, --quick 2)")
    p.add_argument("--root", type=Path, default=ROOT, help="febeam checkout to time (default: this one)")
    p.add_argument("--baseline", type=Path, help="another febeam checkout, timed alternately with --root")
    p.add_argument("--only", action="append", choices=tuple(commands("")), help="time only these commands")
    a = p.parse_args(argv)
    repeats = a.repeats or (2 if a.quick else 5)
    roots = {"this": a.root} if a.baseline is None else {"baseline": a.baseline, "this": a.root}
    print(f"median wall time of {repeats} fresh runs each; {', '.join(f'{k} = {v}' for k, v in roots.items())}")
    print(f"{'command':<8} {'checkout':<9} {'median [s]':>10} {'min [s]':>8}  load average before / after")
    with tempfile.TemporaryDirectory() as tmp:
        for name, argv_ in commands(str(Path(tmp) / "run")).items():
            if a.only and name not in a.only:
                continue
            before = os.getloadavg()[0]
            times: dict[str, list[float]] = {k: [] for k in roots}
            for _ in range(repeats):
                for key, root in roots.items():
                    times[key] += time_command(root, argv_, 1)
            after = os.getloadavg()[0]
            for key in roots:
                print(f"{name:<8} {key:<9} {statistics.median(times[key]):>10.3f} {min(times[key]):>8.3f}  "
                      f"{before:.2f} / {after:.2f}")
            if a.baseline is not None:
                ratio = statistics.median(times["baseline"]) / statistics.median(times["this"])
                print(f"{name:<8} speed-up {ratio:.2f}x", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
