"""Benchmark: the Monte Carlo of `febeam design` against one noise-free run.

Run ``python validation/benchmarks/design_mc.py [--quick]``.  For models/acrylic.toml (its
``[measurement]`` chain: vibrometer velocity and force at 2560 Hz, "best" processing) at omega_i*:

* one noise-free run: the simulation of the response (exact modal superposition over the 10 s
  record at dt = 1e-4 s) and its FRF, as `febeam run` does per omega_i;
* one FRF of the processed record (gate, T^-1, usable record, band) -- the least a realisation costs;
* the Monte Carlo: n realisations (1000; --quick 100) of the chain's noise added to the noise-free
  record computed once, each processed and read for Q_eff.

Reported: median CPU and wall times of several repeats, the cost of a realisation in FRFs, and the
ratio of the whole Monte Carlo to one noise-free run.  Nothing is asserted: the numbers are measured
on this machine in this run.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

import febeam  # noqa: E402
from febeam.experiment import design as D  # noqa: E402
from febeam.frequency.spectral import frf  # noqa: E402
from febeam.measurement import Processed, best_processing, transfer_function  # noqa: E402


def _timed(fn, repeats):
    cpu, wall, out = [], [], None
    for _ in range(repeats):
        c0, w0 = time.process_time(), time.perf_counter()
        out = fn()
        cpu.append(time.process_time() - c0)
        wall.append(time.perf_counter() - w0)
    return statistics.median(cpu), statistics.median(wall), out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="100 realisations instead of 1000 (CI)")
    p.add_argument("--model", default=str(Path(__file__).resolve().parents[2] / "models" / "acrylic.toml"))
    a = p.parse_args(argv)
    n = 100 if a.quick else 1000
    repeats = 3
    model = febeam.load_model(a.model)
    # the design's own numbers for this model: omega_i*, the burst, the usable record
    m = febeam.design(model, n_mc=1, n_grid=1, zeta_sd=0.0, drive="file").mode(1)
    plan = D._run._plan(model, (), None, None, None, False, 1, 16)
    chain = model.measurement
    sensor = D._response_sensor(chain)
    clean = chain.noise_free().with_force()
    wi = m.omega_i_star

    cpu_run, wall_run, (node, (t_rec, _, _)) = _timed(
        lambda: D._simulate_node(model.system, plan, wi, sensor, clean), repeats)
    keep = t_rec <= m.stop
    n_freq = D._n_freq(*plan.band, m.stop - m.burst_duration / 2)
    proc = best_processing(gate=m.burst_duration, stop=m.stop, band=plan.band, points=n_freq)
    pair = Processed(t_rec[keep], node.channels[sensor.name][keep], node.channels["force"][keep], sensor.quantity, wi)
    cpu_frf, wall_frf, _ = _timed(lambda: transfer_function(proc(pair)), 5)
    t_full = plan.t
    f_full = plan.load.signal(t_full)
    cpu_frf_full, _, _ = _timed(lambda: frf(t_full, f_full, node.motion["displacement"], 0.0, omega=plan.omega_grid), 3)
    nodes, node_w = {wi: node}, np.array([wi])
    w = np.full(n, wi)
    cpu_mc, wall_mc, (q, _) = _timed(
        lambda: D.monte_carlo(chain, nodes, node_w, w, 1.0, chain.acquisition.sample_rate_hz, t_rec, keep, sensor,
                              "force", proc, plan.search, (0, 1)), repeats if a.quick else 1)
    per = cpu_mc / n
    print(f"model {model.name}: omega_i* = {wi:.5g} rad/s, usable record {m.stop:.4g} s of {m.record_length:.4g} s, "
          f"{np.count_nonzero(keep)} samples processed, {n_freq} frequencies")
    print(f"one noise-free run (simulation + FRF):  {cpu_run * 1e3:8.1f} ms CPU  ({wall_run * 1e3:.1f} ms wall)")
    print(f"one FRF of the whole 10 s record:       {cpu_frf_full * 1e3:8.1f} ms CPU")
    print(f"one FRF of the processed record:        {cpu_frf * 1e3:8.2f} ms CPU  ({wall_frf * 1e3:.2f} ms wall)")
    print(f"Monte Carlo, {n} realisations:        {cpu_mc:8.3f} s CPU  ({wall_mc:.3f} s wall); "
          f"{per * 1e3:.2f} ms each = {per / cpu_frf:.2f} FRFs of the processed record")
    print(f"ratio: Monte Carlo of {n} / one noise-free run = {cpu_mc / cpu_run:.3g} (CPU); a simulation per "
          f"realisation would cost {n * cpu_run / cpu_mc:.3g} x more; a realisation = "
          f"{per / cpu_frf_full:.2f} FRFs of the whole record")
    med, lo, hi = np.percentile(q[np.isfinite(q)], [50, 5, 95])
    print(f"Q_eff as measured: median {med:.4g}, 5-95 % {lo:.4g}..{hi:.4g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
