"""Benchmark of the transient integrators on the paper's aluminium cantilever.

Problem (issue 3): L 0.132 m, b 20.32 mm, h 2.03 mm, E 68 GPa, rho 2700, 40 elements, Rayleigh
zeta = 0.0036 on modes 1 and 2; tip force tone burst F0 = 1 N, omega0 = 565 rad/s, N = 48,
omega_i = 1.9 rad/s; 2 s at dt = 1e-5 s.

For every integrator: median wall time of several runs and the peak-relative error of the tip
displacement, max|x - x_ref| / max|x_ref|, printed with ratios to febeam's Newmark in the same run.

Reference: exact modal superposition with 60 of the 80 modes from the well-conditioned beam
eigensolver and the static correction for the rest; its own uncertainty is printed (the change
when 40 modes are kept instead).  The modal integrator is checked against an independent dense
matrix-exponential reference in tests/test_transient_exact.py; that reference is not used here
because expm of the stiff 40-element state matrix (omega_max ~ 1e7 rad/s) loses accuracy.

Usage: python validation/benchmarks/transient.py [--quick] [--repeat N]
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

import febeam
from febeam.errors import StabilityError
from febeam.signals import ToneBurst
from febeam.transient import (CentralDifference, ExactModal, GeneralizedAlpha, HHT, Newmark, PointForce, simulate,
                              time_grid)


def aluminium(n_elements: int = 40):
    beam = febeam.Beam.rectangular(0.132, 20.32e-3, 2.03e-3, 68e9, 2700.0, n_elements=n_elements)
    return febeam.rayleigh_for_modes(beam.system(), [1, 2], [0.0036, 0.0036])[0]


LOAD = PointForce(ToneBurst(1.0, 565.0, 48, 1.9), at="tip")


def timed(system, method, t, repeat):
    times, res = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        res = simulate(system, LOAD, t, method=method)
        times.append(time.perf_counter() - t0)
    return statistics.median(times), res["tip_displacement"]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="0.3 s record, scaling study at 10^3 elements only")
    ap.add_argument("--repeat", type=int, default=None, help="runs per integrator (median reported)")
    args = ap.parse_args(argv)
    repeat = args.repeat or 3
    duration = 0.3 if args.quick else 2.0
    dt = 1e-5
    system = aluminium()
    t = time_grid(duration, dt)
    print(f"aluminium cantilever, 40 elements ({system.n_dof} DOFs), tip burst F0 = 1 N, omega0 = 565 rad/s, "
          f"N = 48, omega_i = 1.9 rad/s; {duration:g} s at dt = {dt:g} s ({len(t) - 1} steps); median of {repeat}")
    ref = simulate(system, LOAD, t, method=ExactModal(n_modes=60))["tip_displacement"]
    ref40 = simulate(system, LOAD, t, method=ExactModal(n_modes=40))["tip_displacement"]
    peak = np.abs(ref).max()
    print(f"reference: exact modal, 60 modes + static correction; peak {peak:.6e} m; "
          f"uncertainty (60 vs 40 modes) {np.abs(ref - ref40).max() / peak:.1e} of the peak\n")

    candidates = [
        ("exact (default: modes <= 200 omega0 + static)", ExactModal()),
        ("exact (3 modes + static)", ExactModal(n_modes=3)),
        ("exact (all 60 reference modes)", ExactModal(n_modes=60)),
        ("newmark (average acceleration)", Newmark()),
        ("hht (alpha = -0.05)", HHT()),
        ("generalized-alpha (rho_inf = 0.9)", GeneralizedAlpha()),
        ("central difference", CentralDifference()),
    ]
    rows = {}
    for label, method in candidates:
        try:
            wall, x = timed(system, method, t, repeat)
        except StabilityError as exc:
            rows[label] = None
            print(f"{label:48s} refused: {str(exc)[:110]}")
            continue
        rows[label] = (wall, np.abs(x - ref).max() / peak)
    base = rows["newmark (average acceleration)"]
    print(f"\n{'integrator':48s} {'wall [s]':>9s} {'us/step':>8s} {'error/peak':>11s} {'time ratio':>10s} "
          f"{'error ratio':>11s}   (ratios to newmark)")
    for label, row in rows.items():
        if row is None:
            print(f"{label:48s} {'refused (dt > 2/omega_max)':>40s}")
            continue
        wall, err = row
        print(f"{label:48s} {wall:9.3f} {1e6 * wall / (len(t) - 1):8.2f} {err:11.2e} {wall / base[0]:10.3g} "
              f"{err / base[1]:11.3g}")
    try:
        import openseespy  # noqa: F401
    except ImportError:
        print("\nOpenSeesPy: not installed (optional peer; pip install openseespy) - skipped")

    print("\ncost growth with the mesh (same load; Newmark timed on 200 steps, exact on the full record)")
    print(f"{'elements':>8s} {'DOFs':>6s} {'newmark us/step':>15s} {'exact wall [s]':>14s} {'exact modes':>11s}")
    sizes = (40, 1000) if args.quick else (40, 1000, 10000)
    for ne in sizes:
        sys_n = aluminium(ne)
        ts = time_grid(200 * dt, dt)
        t0 = time.perf_counter()
        simulate(sys_n, LOAD, ts, method="newmark")
        nm = (time.perf_counter() - t0) / 200
        t0 = time.perf_counter()
        r = simulate(sys_n, LOAD, t, method="exact")
        ex = time.perf_counter() - t0
        print(f"{ne:8d} {sys_n.n_dof:6d} {1e6 * nm:15.1f} {ex:14.3f} {r.counters['modes']:11d}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
