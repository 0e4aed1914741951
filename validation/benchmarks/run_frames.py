"""Benchmark: the animation frames of ``febeam run`` against one dense output per node.

Problem: models/acrylic.toml with its element count changed (40, 1000 and 3000 elements;
``--quick``: 40 and 1000), the paper's decayed burst at omega_i = 7 rad/s, the 3000 frames of a
bundled run (16 per period of omega0: every 7th sample of dt = 1e-4 s), the modes solved once
(``modal_basis``).  Timed, medians of ``--repeat`` runs in this process, with ``os.getloadavg()``:

* ``per node``: the former route, :func:`febeam.transient.simulate` with one ``Output(Location)`` per
  node, every node (each a dense (n_dof,) row; many outputs take the per-coordinate ``lfilter``
  recurrence);
* ``frames``: :func:`febeam.experiment.run.frame_deflection` (modal coordinates by the block kernel,
  times the shapes' rows at the nodes' DOFs), at the display points (every node up to 1000, else
  every k-th with both ends: ``febeam.viz.shapes.display_points``).

Printed per mesh: both times, their ratio, the largest difference at the display points relative to
the peak, and the traced (``tracemalloc``) peak of each.

Usage: python -m validation.benchmarks.run_frames [--quick] [--repeat N]
"""

from __future__ import annotations

import argparse
import os
import re
import tempfile
import tracemalloc
from dataclasses import replace
from pathlib import Path

import numpy as np

MODEL = Path(__file__).resolve().parents[2] / "models" / "acrylic.toml"
OMEGA_I = 7.0  # [rad/s]


def _model(n_elements: int):
    from febeam.model.modelfile import load_model

    text = re.sub(r"(?m)^n_elements = 40", f"n_elements = {n_elements}", MODEL.read_text())
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "acrylic.toml"
        path.write_text(text)
        return load_model(path)


def _routes(model):
    from febeam.excitation.signals import T
    from febeam.experiment.run import _plan, frame_deflection
    from febeam.model.location import locate
    from febeam.numerics.exponential import exp_scaled
    from febeam.transient import Output, simulate
    from febeam.viz.shapes import node_positions

    plan = _plan(model, (), None, None, None, True, 3000, 16)
    system = model.system
    load = replace(plan.load, signal=T(plan.load.signal, OMEGA_I))
    tf = plan.t[plan.frame_index]
    xs = node_positions(system)

    def per_node():
        outs = [Output(locate(system, float(x)), name=f"n{i}") for i, x in enumerate(xs)]
        res = simulate(system, load, tf, method=plan.integrator, outputs=outs, shift=OMEGA_I, progress="")
        return exp_scaled(tf, np.column_stack([res[o.name] for o in outs]), OMEGA_I, sign=-1)

    def frames():
        return frame_deflection(system, load, tf, plan.frame_points, plan.integrator, OMEGA_I)

    return per_node, frames, len(tf), plan.frame_points


def _traced(fn) -> int:
    tracemalloc.start()
    fn()
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return peak


def main(argv=None) -> None:
    from validation.benchmarks.transient import median_time  # the timing the other benchmarks use

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="40 and 1000 elements only")
    parser.add_argument("--repeat", type=int, default=3, help="timed runs per route (median)")
    args = parser.parse_args(argv)
    meshes = (40, 1000) if args.quick else (40, 1000, 3000)
    print(f"load average {os.getloadavg()[0]:.2f}; medians of {args.repeat} runs; omega_i = {OMEGA_I} rad/s")
    print(f"{'elements':>8} {'frames':>6} {'points':>6} {'per node [s]':>12} {'frames [s]':>10} {'ratio':>7} "
          f"{'max diff/peak':>13} {'traced MB (per node / frames)':>30}")
    for n in meshes:
        per_node, frames, n_frames, points = _routes(_model(n))
        n_points = len(points)
        t_old, w_old = median_time(per_node, args.repeat)
        t_new, w_new = median_time(frames, args.repeat)
        w_old = w_old[:, points]
        diff = np.abs(w_new - w_old).max() / np.abs(w_old).max()
        m_old, m_new = _traced(per_node) / 2**20, _traced(frames) / 2**20
        print(f"{n:>8} {n_frames:>6} {n_points:>6} {t_old:>12.3f} {t_new:>10.3f} {t_old / t_new:>7.1f} "
              f"{diff:>13.2e} {m_old:>14.1f} / {m_new:<13.1f}")
    print(f"load average {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
