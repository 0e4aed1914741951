"""Benchmark: time of the figures ``febeam run`` writes (:func:`febeam.viz.run_report.run_figures`).

Run ``python validation/benchmarks/run_figures.py [--quick] [--baseline DIR] [--repeats N] [--keep DIR]``.
Each repeat is a fresh interpreter that runs the experiment of ``models/acrylic.toml`` (``--quick``: a
2 s record instead of 10 s) and then times ``run_figures`` alone: wall time and the CPU time of the
process and of the children it waited for, which depends less on what else the machine runs.  ``--baseline DIR`` points at another
checkout of febeam (an older commit, say, from ``git archive``): its runs alternate with this
checkout's so that both see the same load, and the ratio of the medians is printed.  ``--keep DIR``
leaves the last PNGs of each checkout in ``DIR/<checkout>`` to look at.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

CHILD = r"""
import json, sys, time
from pathlib import Path
from febeam.experiment.run import run_experiment
from febeam.model.modelfile import load_model
run = run_experiment(load_model("models/acrylic.toml"), duration=float(sys.argv[2]) or None)
import matplotlib.figure  # the import is not the figures' work: both checkouts pay it alike
from febeam.viz.run_report import run_figures
import resource
def cpu():  # this process and the children it waited for (a figure process, say) [s]
    c = resource.getrusage(resource.RUSAGE_CHILDREN)
    return time.process_time() + c.ru_utime + c.ru_stime
w0, c0 = time.perf_counter(), cpu()
files = run_figures(run, Path(sys.argv[1]))
print(json.dumps({"wall": time.perf_counter() - w0, "cpu": cpu() - c0, "n": len(files)}))
"""


def time_once(root: Path, out: Path, duration: float) -> dict:
    """Run the experiment and time its figures in a fresh interpreter from ``root``."""
    out.mkdir(parents=True, exist_ok=True)
    env = dict(os.environ, PYTHONPATH=str(root), MPLBACKEND="Agg", FEBEAM_PROGRESS="0",
               OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")
    done = subprocess.run([sys.executable, "-c", CHILD, str(out), str(duration)], cwd=root, env=env,
                          capture_output=True, text=True)
    if done.returncode != 0:
        raise SystemExit(f"run_figures in {root} failed ({done.returncode}): {done.stderr.strip()[-2000:]}")
    return json.loads(done.stdout.strip().splitlines()[-1])


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="a 2 s record, one run (CI)")
    p.add_argument("--repeats", type=int, help="runs per checkout (default 3, --quick 1)")
    p.add_argument("--root", type=Path, default=ROOT, help="febeam checkout to time (default: this one)")
    p.add_argument("--baseline", type=Path, help="another febeam checkout, timed alternately with --root")
    p.add_argument("--keep", type=Path, help="leave the last PNGs of each checkout in KEEP/<checkout>")
    a = p.parse_args(argv)
    repeats = a.repeats or (1 if a.quick else 3)
    duration = 2.0 if a.quick else 0.0  # 0: the model's own record (10 s)
    roots = {"this": a.root} if a.baseline is None else {"baseline": a.baseline, "this": a.root}
    print(f"run_figures of models/acrylic.toml{' (2 s record)' if a.quick else ''}, median of {repeats} "
          f"fresh runs; {', '.join(f'{k} = {v}' for k, v in roots.items())}")
    before = os.getloadavg()[0]
    res: dict[str, list[dict]] = {k: [] for k in roots}
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(repeats):
            for key, root in roots.items():
                out = (a.keep / key) if a.keep else Path(tmp) / f"{key}_{i}"
                if a.keep and out.exists():
                    for f in out.glob("*.png"):
                        f.unlink()
                res[key].append(time_once(root, out, duration))
    after = os.getloadavg()[0]
    print(f"{'checkout':<9} {'figures':>7} {'wall [s]':>9} {'cpu [s]':>8}  load average before / after")
    med = {}
    for key, rs in res.items():
        med[key] = {m: statistics.median(r[m] for r in rs) for m in ("wall", "cpu")}
        print(f"{key:<9} {rs[0]['n']:>7} {med[key]['wall']:>9.3f} {med[key]['cpu']:>8.3f}  {before:.2f} / {after:.2f}")
    if a.baseline is not None:
        print(f"speed-up: wall {med['baseline']['wall'] / med['this']['wall']:.2f}x, "
              f"cpu {med['baseline']['cpu'] / med['this']['cpu']:.2f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
