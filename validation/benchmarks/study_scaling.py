"""Benchmark: a parameter study on 1 and on 2 worker processes (and on a 2-worker Dask LocalCluster).

Run ``python validation/benchmarks/study_scaling.py [--quick] [--cases N] [--outputs A,B]``.  The same
Monte Carlo study of ``models/acrylic.toml`` (zeta from its measured spread, E on a grid; outputs from
the closed-form sweep) runs in a ProcessPoolExecutor with 1 and with 2 workers, so both pay the same
process overhead, and, when Dask is installed, on LocalClusters of 1 and 2 spawned worker processes
(as ``dask worker`` starts them; each has imported febeam before the clock starts), and once in this
process.  Printed: wall times, the speed-up of 2 workers against 1, and the load average (the
machine's other work shares the cores).  The tables of every run, the serial one included, are checked
to be equal bit for bit (exit status 1 if not).
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from febeam.experiment.study import study  # noqa: E402

MODEL = str(ROOT / "models" / "acrylic.toml")


def _timed(executor, n: int, outputs) -> tuple[float, object]:
    t0 = time.perf_counter()
    res = study(MODEL, {"E": [4.2e9, 4.35e9, 4.5e9], "zeta": "spread"}, outputs, n=n, seed=1, executor=executor,
                progress=False)
    return time.perf_counter() - t0, res


def _warm(outputs) -> None:
    """Run one case, importing what the cases need (on each Dask worker, before the clock starts)."""
    study(MODEL, {}, outputs, progress=False)


def _same(a, b) -> bool:
    return all(a.table[k].tobytes() == b.table[k].tobytes() if a.table[k].dtype != object
               else list(a.table[k]) == list(b.table[k]) for k in a.columns)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="a small study (CI)")
    p.add_argument("--cases", type=int, help="Monte Carlo draws per E value (3 E values; default 40, --quick 2)")
    p.add_argument("--outputs", default="omega_n,mode_zeta,omega_i_star,q_eff,q_eff_0")
    p.add_argument("--no-dask", action="store_true", help="skip the Dask LocalCluster runs")
    a = p.parse_args(argv)
    n = a.cases or (2 if a.quick else 40)
    outputs = tuple(a.outputs.split(","))
    print(f"study of {3 * n} cases ({', '.join(outputs)}); load average {os.getloadavg()[0]:.2f} "
          f"on {os.cpu_count()} cores")
    times, tables = {}, {}
    _timed(None, 1, outputs)  # warm the file cache and this process's imports
    times["serial"], tables["serial"] = _timed(None, n, outputs)
    print(f"in this process: {times['serial']:.2f} s", flush=True)
    for workers in (1, 2):
        with ProcessPoolExecutor(workers) as ex:
            ex.submit(int, 0).result()  # start the pool before the clock
            times[f"pool-{workers}"], tables[f"pool-{workers}"] = _timed(ex, n, outputs)
        print(f"ProcessPoolExecutor({workers}): {times[f'pool-{workers}']:.2f} s; load {os.getloadavg()[0]:.2f}",
              flush=True)
    if not a.no_dask:
        try:
            import distributed
        except ImportError:
            print("Dask not installed (pip install 'febeam[study]'): LocalCluster runs skipped")
        else:
            for workers in (1, 2):
                with distributed.LocalCluster(n_workers=workers, processes=True, threads_per_worker=1,
                                              dashboard_address=None) as cluster, distributed.Client(cluster) as c:
                    c.run(_warm, outputs)
                    times[f"dask-{workers}"], tables[f"dask-{workers}"] = _timed(c.get_executor(), n, outputs)
                print(f"Dask LocalCluster({workers} workers): {times[f'dask-{workers}']:.2f} s; "
                      f"load {os.getloadavg()[0]:.2f}", flush=True)
    for kind in ("pool", "dask"):
        if f"{kind}-2" in times:
            print(f"speed-up of 2 workers against 1 ({kind}): {times[f'{kind}-1'] / times[f'{kind}-2']:.2f}x")
    runs = list(tables)
    same = all(_same(tables["serial"], tables[k]) for k in runs[1:])
    print(f"tables equal bit for bit across {', '.join(runs)}: {same}; load average now {os.getloadavg()[0]:.2f}")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
