"""Benchmark: wall time of the main commands, each run as a fresh subprocess, and where ``febeam run`` spends it.

Run ``python validation/benchmarks/cli_speed.py [--quick] [--root DIR] [--repeats N]``.  Times
``febeam poles`` (acrylic and aluminium), ``febeam modes``, ``febeam sweep`` and ``febeam run`` on the shipped models (the import of the package
included, as a user sees it) and prints the median of N runs (default 5; ``--quick``: 2) with the
load average of the machine, which the numbers depend on, and the ratio of each median to its target
(``run``: 2 s; ``poles``, ``modes`` and ``sweep``: 0.5 s).  ``--baseline DIR`` points at another checkout of
febeam (an older commit, say, from ``git archive``): its runs alternate with this checkout's, so that
both see the same load, and the ratio is printed.  A fresh interpreter per run: nothing is warm but
the operating system's file cache and febeam's bytecode, compiled first (as after any first run).

Then ``febeam run`` is timed by phase (unless ``--no-phases``): the same command in a fresh
interpreter whose functions are wrapped with timers as their modules are imported, each phase's own
time (a phase inside another is not counted twice): ``imports`` (the command's modules up to the
start of the work), ``model`` (loading and calibrating the model file), ``solve`` (modes, poles, the
plan), ``simulations`` (the transient runs and their FRFs), ``figures`` (the PNGs, matplotlib's
import included, where this process draws them; where a process forked as the command starts draws
them while this one computes the run and writes the other files, the time this one waits for it), ``sweep`` (the closed-form sweep of the Q_eff figure), ``rrd``, ``xdmf``, ``vtu``,
``npz``, and ``rest`` (the wall time outside them: the interpreter's start and end, the summary,
printing).  Medians of N further runs (``--quick``: one).  A library imported lazily counts in the
phase that first needs it.
"""

from __future__ import annotations

import argparse
import importlib.abc
import importlib.machinery
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

#: Target wall time of each command [s].
TARGETS = {"poles": 0.5, "poles-al": 0.5, "modes": 0.5, "sweep": 0.5, "run": 2.0}

#: The timed phases of ``febeam run``: module -> [(function, phase)], ``None`` for the module's own import.
#: A name missing from a checkout is skipped (its time goes to the phase around it).
PHASES = {
    "febeam.cli.main": [(None, "imports")],
    "febeam.cli.run": [(None, "imports"), ("load", "model"), ("_write_timeseries", "npz")],
    "febeam.experiment.run": [(None, "imports"), ("_plan", "solve"), ("_simulate_one", "simulations")],
    "febeam.viz.run_report": [(None, "figures"), ("run_figures", "figures"), ("qeff_curve", "sweep"),
                              ("record_run", "rrd")],
    "febeam.viz.export": [("write_nodal_deflection_xdmf", "xdmf"), ("write_modes_vtu", "vtu")],
    # the figures drawn by the process forked as the command starts: waiting for it
    "febeam.cli._figure_process": [("FigureProcess.accepted", "figures"), ("FigureProcess.paths", "figures")],
}
PHASE_ORDER = ("imports", "model", "solve", "simulations", "figures", "sweep", "rrd", "xdmf", "vtu", "npz", "rest")


def commands(out: str) -> dict[str, list[str]]:
    """The timed command lines (after ``python -m febeam``), by name."""
    return {
        "poles": ["poles", "models/acrylic.toml"],
        "poles-al": ["poles", "models/aluminium.toml"],
        "modes": ["modes", "models/acrylic.toml"],
        "sweep": ["sweep", "models/two_dof.toml"],
        "run": ["run", "models/acrylic.toml", "--out", out, "--force"],
    }


def _env(root: Path) -> dict:
    return dict(os.environ, PYTHONPATH=str(root), MPLBACKEND="Agg", FEBEAM_PROGRESS="0")


def _compile(root: Path) -> None:
    """Compile the checkout's bytecode, as pip does at install and Python on a first run, so that no timed
    run compiles febeam (with PYTHONDONTWRITEBYTECODE set, each would: ~0.1 s)."""
    import compileall

    if not compileall.compile_dir(str(root / "febeam"), quiet=1):
        raise SystemExit(f"febeam in {root} does not compile")
    print(f"bytecode of {root / 'febeam'} compiled before timing")


def time_command(root: Path, argv: list[str], repeats: int) -> list[float]:
    """Wall times [s] of ``python -m febeam argv`` run ``repeats`` times from ``root``."""
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        done = subprocess.run([sys.executable, "-m", "febeam", *argv], cwd=root, env=_env(root),
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        times.append(time.perf_counter() - t0)
        if done.returncode != 0:
            raise SystemExit(f"febeam {' '.join(argv)} failed ({done.returncode}): {done.stderr.strip()}")
    return times


# ------------------------------------------------------------- phases (in the child interpreter)
class _Clock:
    """Exclusive time per phase: entering a phase pauses the one around it."""

    def __init__(self) -> None:
        self.totals: dict[str, float] = {}
        self.stack: list[list] = []  # [phase, start of its current slice]

    def __call__(self, phase: str, fn, *args, **kwargs):
        now = time.perf_counter()
        if self.stack:
            outer = self.stack[-1]
            self.totals[outer[0]] = self.totals.get(outer[0], 0.0) + now - outer[1]
        self.stack.append([phase, now])
        try:
            return fn(*args, **kwargs)
        finally:
            now = time.perf_counter()
            self.totals[phase] = self.totals.get(phase, 0.0) + now - self.stack.pop()[1]
            if self.stack:
                self.stack[-1][1] = now


def _timed(clock: _Clock, phase: str, fn):
    def wrapper(*args, **kwargs):
        return clock(phase, fn, *args, **kwargs)

    return wrapper


class _Instrument(importlib.abc.MetaPathFinder):
    """Times the import of the modules of :data:`PHASES` and wraps their functions as they are loaded."""

    def __init__(self, clock: _Clock) -> None:
        self.clock = clock

    def find_spec(self, name, path, target=None):
        if name not in PHASES:
            return None
        spec = importlib.machinery.PathFinder.find_spec(name, path)
        if spec is None or spec.loader is None:
            return spec
        run_module, clock = spec.loader.exec_module, self.clock

        def exec_module(module):
            own = [phase for attr, phase in PHASES[name] if attr is None]
            if own:
                clock(own[0], run_module, module)
            else:
                run_module(module)
            for attr, phase in PHASES[name]:
                if attr is None:
                    continue
                *owner, leaf = attr.split(".")  # "Class.method" or "function"
                holder = getattr(module, owner[0], None) if owner else module
                if callable(getattr(holder, leaf, None)):
                    setattr(holder, leaf, _timed(clock, phase, getattr(holder, leaf)))

        spec.loader.exec_module = exec_module
        return spec


def _child(argv: list[str]) -> int:
    """Run ``febeam argv`` here with the phases timed; print them as JSON on the last line of stdout."""
    clock = _Clock()
    sys.meta_path.insert(0, _Instrument(clock))
    t0 = time.perf_counter()
    main = clock("imports", __import__, "febeam.cli.main", fromlist=["main"]).main
    saved, sys.argv = sys.stdout, ["febeam", *argv]  # main() without arguments: as the febeam command runs it
    with open(os.devnull, "w") as sink:
        sys.stdout = sink
        try:
            code = main()
        finally:
            sys.stdout = saved
    clock.totals["_inside"] = time.perf_counter() - t0
    print(json.dumps(clock.totals))
    return code


def time_phases(root: Path, argv: list[str]) -> tuple[float, dict[str, float]]:
    """Wall time [s] of one instrumented ``febeam run`` and its phase times [s] (``rest``: the remainder)."""
    t0 = time.perf_counter()
    done = subprocess.run([sys.executable, __file__, "--child", *argv], cwd=root, env=_env(root),
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    wall = time.perf_counter() - t0
    if done.returncode != 0:
        raise SystemExit(f"instrumented febeam {' '.join(argv)} failed ({done.returncode}): {done.stderr.strip()}")
    totals = json.loads(done.stdout.strip().splitlines()[-1])
    totals.pop("_inside")
    totals["rest"] = wall - sum(totals.values())
    return wall, totals


def _print_phases(roots: dict[str, Path], argv: list[str], repeats: int) -> None:
    before = os.getloadavg()[0]
    walls: dict[str, list[float]] = {k: [] for k in roots}
    phases: dict[str, dict[str, list[float]]] = {k: {} for k in roots}
    for _ in range(repeats):
        for key, root in roots.items():
            wall, totals = time_phases(root, argv)
            walls[key].append(wall)
            for name, value in totals.items():
                phases[key].setdefault(name, []).append(value)
    after = os.getloadavg()[0]
    print(f"\nfebeam run by phase: median of {repeats} instrumented fresh runs [s]; load average "
          f"{before:.2f} / {after:.2f}")
    names = [p for p in PHASE_ORDER if any(p in phases[k] for k in roots)]
    print(f"{'phase':<12}" + "".join(f"{k:>10}" for k in roots) + ("  baseline / this" if len(roots) > 1 else ""))
    for name in names:
        meds = {k: statistics.median(phases[k].get(name, [0.0] * repeats)) for k in roots}
        ratio = (f"  {meds['baseline'] / meds['this']:>8.2f}x" if len(roots) > 1 and meds["this"] > 0 else "")
        print(f"{name:<12}" + "".join(f"{meds[k]:>10.3f}" for k in roots) + ratio)
    print(f"{'wall':<12}" + "".join(f"{statistics.median(walls[k]):>10.3f}" for k in roots))


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ["--child"]:
        return _child(argv[1:])
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="two runs of each command (CI)")
    p.add_argument("--repeats", type=int, help="runs per command (default 5, --quick 2)")
    p.add_argument("--root", type=Path, default=ROOT, help="febeam checkout to time (default: this one)")
    p.add_argument("--baseline", type=Path, help="another febeam checkout, timed alternately with --root")
    p.add_argument("--only", action="append", choices=tuple(commands("")), help="time only these commands")
    p.add_argument("--no-phases", action="store_true", help="do not time the phases of febeam run")
    a = p.parse_args(argv)
    repeats = a.repeats or (2 if a.quick else 5)
    roots = {"this": a.root} if a.baseline is None else {"baseline": a.baseline, "this": a.root}
    for root in roots.values():
        _compile(root)
    print(f"median wall time of {repeats} fresh runs each; {', '.join(f'{k} = {v}' for k, v in roots.items())}")
    print(f"{'command':<8} {'checkout':<9} {'median [s]':>10} {'min [s]':>8} {'target [s]':>10} {'/ target':>8}  "
          "load average before / after")
    with tempfile.TemporaryDirectory() as tmp:
        cmds = commands(str(Path(tmp) / "run"))
        for name, argv_ in cmds.items():
            if a.only and name not in a.only:
                continue
            before = os.getloadavg()[0]
            times: dict[str, list[float]] = {k: [] for k in roots}
            for _ in range(repeats):
                for key, root in roots.items():
                    times[key] += time_command(root, argv_, 1)
            after = os.getloadavg()[0]
            for key in roots:
                med = statistics.median(times[key])
                print(f"{name:<8} {key:<9} {med:>10.3f} {min(times[key]):>8.3f} {TARGETS[name]:>10.2f} "
                      f"{med / TARGETS[name]:>8.2f}  {before:.2f} / {after:.2f}")
            if a.baseline is not None:
                ratio = statistics.median(times["baseline"]) / statistics.median(times["this"])
                print(f"{name:<8} speed-up {ratio:.2f}x", flush=True)
        if not a.no_phases and (not a.only or "run" in a.only):
            _print_phases(roots, cmds["run"], 1 if a.quick else repeats)
    return 0


if __name__ == "__main__":
    sys.exit(main())
