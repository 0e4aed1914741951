"""Benchmark: time and memory of the exact integrator on long records.

Problem: the aluminium cantilever of ``transient.py`` (40 elements, Rayleigh zeta = 0.0036 on modes 1
and 2) under the paper's tip tone burst (omega0 = 565 rad/s, N = 48, omega_i = 1.9 rad/s, 0.27 s long),
at dt = 1e-5 s, one output (the tip displacement), the modes solved once (``modal_basis``).  Records
of 2, 20 and 200 s with every sample returned, 200 and 2000 s with every 100th (``decimate=100``), and
2000 s with every sample when not ``--quick`` and the machine has the memory for its 2e8 returned
samples (``--quick``: 2 and 20 s, and 20 s decimated).  The grid is ``time_grid(..., lazy=True)``: no
full-length time, load or per-mode array is ever held, so the memory is that of the returned samples
(times, load, output: 24 bytes each) plus a fixed working set.

Each record runs in a fresh process: once timed, once under ``tracemalloc`` (every numpy allocation is
traced; its peak is printed per step and per returned sample), with the growth of the peak resident
memory (``ru_maxrss``) over the process's state just before the call (modes solved, imports done) as
a check.  Printed: wall time, time per step and its ratio to the 2 s record's (linear time: ~1), the
memory, and the exact method's throughput in coordinate-samples per second beside the rate of the
bare recurrence ``scipy.signal.lfilter`` on one complex coordinate, measured in the same run.

Usage: python -m validation.benchmarks.long_records [--quick]
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import time

DT = 1e-5  # [s]


def one(duration: float, decimate: int) -> dict:
    """Run one record in this process: wall time [s], tracemalloc peak and ru_maxrss growth [bytes]."""
    import tracemalloc

    from febeam.transient import ExactModal, modal_basis, simulate, time_grid
    from validation.benchmarks.transient import LOAD, OMEGA0, aluminium

    system = aluminium()
    basis = modal_basis(system, OMEGA0)
    method = ExactModal(modes=basis, decimate=decimate)
    simulate(system, LOAD, time_grid(0.01, DT, lazy=True), method=method)  # warm up the code paths
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    t0 = time.perf_counter()
    res = simulate(system, LOAD, time_grid(duration, DT, lazy=True), method=method)
    wall = time.perf_counter() - t0
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024 - before
    info = {"duration": duration, "decimate": decimate, "steps": res.counters["steps"], "samples": len(res.t),
            "wall": wall, "rss": rss, "coordinates": res.counters["coordinates"],
            "forced_steps": res.counters["forced_steps"], "kernel": res.counters["kernel"], "peak": res.peak()[0]}
    del res
    tracemalloc.start()
    simulate(system, LOAD, time_grid(duration, DT, lazy=True), method=method)
    info["traced"] = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return info


def run_child(duration: float, decimate: int) -> dict:
    out = subprocess.run([sys.executable, "-m", "validation.benchmarks.long_records", "--one", str(duration),
                          "--decimate", str(decimate)], capture_output=True, text=True, check=True,
                         env=dict(os.environ, FEBEAM_PROGRESS="0"))
    return json.loads(out.stdout.strip().splitlines()[-1])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="2 and 20 s records only")
    ap.add_argument("--one", type=float, default=None, help=argparse.SUPPRESS)
    ap.add_argument("--decimate", type=int, default=1, help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.one is not None:
        print(json.dumps(one(args.one, args.decimate)))
        return 0
    from febeam.budget import available_bytes

    runs = [(2.0, 1), (20.0, 1), (20.0, 100)] if args.quick else [(2.0, 1), (20.0, 1), (200.0, 1), (200.0, 100),
                                                                 (2000.0, 100), (2000.0, 1)]
    load0 = os.getloadavg()[0]
    print(f"aluminium cantilever, 40 elements, tip burst (0.27 s), dt = {DT:g} s, one output, lazy grid; "
          f"load average {load0:.2f} on {len(os.sched_getaffinity(0))} cores")
    print(f"{'record [s]':>10s} {'every':>5s} {'steps':>11s} {'wall [s]':>9s} {'ns/step':>8s} {'x 2 s':>6s} "
          f"{'traced [MB]':>11s} {'B/step':>7s} {'B/sample':>8s} {'rss [MB]':>9s}")
    base = None
    rows = []
    for duration, every in runs:
        need = 3 * 8 * duration / DT / every  # the returned times, load and output
        if need > 0.4 * available_bytes():
            print(f"{duration:10g} {every:5d}  skipped: its {need / 1e9:.1f} GB of returned samples do not fit")
            continue
        try:
            r = run_child(duration, every)
        except subprocess.CalledProcessError as exc:
            print(f"{duration:10g} {every:5d}  failed: {exc.stderr.strip().splitlines()[-1][:90]}")
            continue
        rows.append(r)
        per_step = r["wall"] / r["steps"]
        base = base or per_step
        print(f"{duration:10g} {every:5d} {r['steps']:11d} {r['wall']:9.3f} {1e9 * per_step:8.2f} "
              f"{per_step / base:6.2f} {r['traced'] / 1e6:11.2f} {r['traced'] / r['steps']:7.2f} "
              f"{r['traced'] / r['samples']:8.1f} {r['rss'] / 1e6:9.1f}")
    from validation.benchmarks.transient import lfilter_rate  # one measure of the bare recurrence, both benchmarks

    bare = lfilter_rate(200_000, 5)
    if rows:
        r = rows[0]
        rate = r["coordinates"] * r["steps"] / r["wall"]
        forced = r["coordinates"] * r["forced_steps"] / r["wall"]
        print(f"\nthroughput of the 2 s record ({r['kernel']} kernel): {r['coordinates']} coordinates x {r['steps']} "
              f"steps in {r['wall']:.3f} s = {rate:.3g} coordinate-samples/s ({forced:.3g} counting only the "
              f"{r['forced_steps']} steps under the load, the rest being closed form); bare lfilter (same run) "
              f"{bare:.3g} samples/s: lfilter / exact = {bare / rate:.2f} over the record, {bare / forced:.2f} under "
              "the load (target <= 2)")
    print("memory: 'traced' is the tracemalloc peak of the call (every numpy array it allocates); the returned "
          "samples take 24 B each (time, load, output)")
    print(f"load average before {load0:.2f}, after {os.getloadavg()[0]:.2f} (1 min)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
