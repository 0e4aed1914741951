"""Benchmark of the transient integrators on the paper's aluminium cantilever.

Problem (issue 3): L 0.132 m, b 20.32 mm, h 2.03 mm, E 68 GPa, rho 2700, 40 elements, Rayleigh
zeta = 0.0036 on modes 1 and 2; tip force tone burst F0 = 1 N, omega0 = 565 rad/s, N = 48,
omega_i = 1.9 rad/s; 2 s at dt = 1e-5 s.

For every integrator: median wall time of several runs and the peak-relative error of the tip
displacement, max|x - x_ref| / max|x_ref|, printed with time ratios to febeam's exact method and to
the peer, measured in the same run, with the machine's load average before and after.

Reference (shares no code with febeam): the 40-element cantilever written out in this file with
numpy - the Hermite element stiffness and consistent mass in closed form, assembled and clamped; the
Rayleigh alpha, beta from its own omega_1, omega_2.  Its modes come from the *flexibility* matrix
F = K^-1, also written in closed form (the Euler-Bernoulli cantilever's deflection and rotation under a
unit nodal force or moment, which cubic Hermite elements reproduce exactly at the nodes): the
eigenproblem L^T F L y = omega^-2 y (M = L L^T) is well conditioned for the low modes, unlike K's
(cond ~ 3e8 at 40 elements).  Each modal coordinate is then solved in closed form - the burst is a sum
of A e^{st} terms, so q = particular + homogeneous solution, free decay after the burst: the exact
solution of the block-diagonal first-order system.  Checks printed: max|K F - I| (the element matrices
and the closed-form flexibility describe the same model), and the closed form of modes 1-2 against
DOP853 at rtol 1e-12.

Peer (optional, skipped when absent): OpenSeesPy (``pip install febeam[bench]``) on the same model -
40 elasticBeamColumn elements with the consistent mass (``-cMass``), axial DOFs fixed, the same Rayleigh
alpha and beta, the tip burst as a Path time series sampled at dt, Newmark average acceleration
(gamma = 1/2, beta = 1/4).  A linear elastic model is OpenSees's best case: the manual's advice is
``algorithm Linear -factorOnce`` (form and factorise the effective matrix once).  The full run times
every documented solver (BandSPD, ProfileSPD, BandGeneral, SparseSYM, UmfPack, FullGeneral) with and
without ``-factorOnce``, stepping from Python (``analyze(1, dt)`` + ``nodeDisp``) or in one
``analyze(n, dt)`` with a Node recorder (``-precision 17``), on a short record, and scores the fastest
on the full record.  Its bundled libblas.so.3 is not on the loader path of the wheel's opensees.so, so
it is preloaded (``ctypes.CDLL(..., RTLD_GLOBAL)``) before the import.

Also printed: the exact method's throughput in coordinate-samples per second (coordinates x steps /
wall time, over the record and over the steps under the load, the only ones it steps) beside the rate
of the bare recurrence ``scipy.signal.lfilter([1], [1, -mu], u)`` on one complex coordinate, measured
in the same run; and the ratio to the peer with the modes solved once (``modal_basis``).  The exact
method takes the steps under the load with its block kernel (outputs as matrix products per block of
steps, ``febeam.numerics.block_response``); the same run times the per-coordinate recurrence it
replaced (``ExactModal(kernel="recurrence")``) and prints how far apart the two are.  The closing
SUMMARY lines gather the numbers of the targets.  Long records and memory: ``long_records.py``; a
general damping matrix on large meshes: ``exact_general_c.py``.

Usage: python validation/benchmarks/transient.py [--quick] [--repeat N] [--no-opensees]
"""

from __future__ import annotations

import argparse
import ctypes
import importlib.util
import os
import statistics
import tempfile
import time

import numpy as np
import scipy.linalg as sla
import scipy.signal as ssig
from scipy.integrate import solve_ivp

import febeam
from febeam.errors import StabilityError
from febeam.excitation.signals import ToneBurst
from febeam.transient import (CentralDifference, ExactModal, GeneralizedAlpha, HHT, Newmark, PointForce, simulate,
                              time_grid)


LENGTH, WIDTH, THICKNESS, MODULUS, DENSITY = 0.132, 20.32e-3, 2.03e-3, 68e9, 2700.0  # [m, m, m, Pa, kg/m^3]
N_ELEMENTS, ZETA = 40, 0.0036
F0, OMEGA0, CYCLES, OMEGA_I = 1.0, 565.0, 48, 1.9  # [N, rad/s, -, rad/s]


def aluminium(n_elements: int = N_ELEMENTS):
    beam = febeam.Beam.rectangular(LENGTH, WIDTH, THICKNESS, MODULUS, DENSITY, n_elements=n_elements)
    return febeam.rayleigh_for_modes(beam.system(), [1, 2], [ZETA, ZETA])[0]


BURST = ToneBurst(F0, OMEGA0, CYCLES, OMEGA_I)
LOAD = PointForce(BURST, at="tip")


# ------------------------------------------------------------------ independent reference (numpy only)
def cantilever_matrices(n: int = N_ELEMENTS):
    """K, M [N/m, kg] of the clamped uniform beam, DOFs (w_1, theta_1, ..., w_n, theta_n)."""
    EI, rhoA, h = MODULUS * WIDTH * THICKNESS**3 / 12, DENSITY * WIDTH * THICKNESS, LENGTH / n
    ke = EI / h**3 * np.array([[12, 6 * h, -12, 6 * h], [6 * h, 4 * h * h, -6 * h, 2 * h * h],
                               [-12, -6 * h, 12, -6 * h], [6 * h, 2 * h * h, -6 * h, 4 * h * h]])
    me = rhoA * h / 420 * np.array([[156, 22 * h, 54, -13 * h], [22 * h, 4 * h * h, 13 * h, -3 * h * h],
                                    [54, 13 * h, 156, -22 * h], [-13 * h, -3 * h * h, -22 * h, 4 * h * h]])
    K, M = np.zeros((2 * n + 2,) * 2), np.zeros((2 * n + 2,) * 2)
    for e in range(n):
        K[2 * e:2 * e + 4, 2 * e:2 * e + 4] += ke
        M[2 * e:2 * e + 4, 2 * e:2 * e + 4] += me
    return K[2:, 2:], M[2:, 2:]  # node 0 clamped


def cantilever_flexibility(n: int = N_ELEMENTS):
    """K^-1 in closed form: deflection w and rotation theta at node x_i under a unit force / moment at x_j."""
    EI = MODULUS * WIDTH * THICKNESS**3 / 12
    x = LENGTH * np.arange(1, n + 1) / n
    xi, a = x[:, None], x[None, :]
    lo, c = np.minimum(xi, a), np.where(xi <= a, 1.0, 0.0)  # c: response point between clamp and load
    w_P = np.where(c > 0, xi**2 * (3 * a - xi), a**2 * (3 * xi - a)) / (6 * EI)
    th_P = np.where(c > 0, xi * (2 * a - xi), a**2) / (2 * EI)
    w_M = np.where(c > 0, xi**2 / 2, a * (2 * xi - a) / 2) / EI
    th_M = lo / EI
    F = np.empty((2 * n, 2 * n))
    F[0::2, 0::2], F[1::2, 0::2], F[0::2, 1::2], F[1::2, 1::2] = w_P, th_P, w_M, th_M
    return F


def reference_tip(t: np.ndarray):
    """Tip displacement [m] at times ``t`` by closed-form modal superposition; also the checks' inputs."""
    K, M = cantilever_matrices()
    F = cantilever_flexibility()
    L = np.linalg.cholesky(M)
    mu, Y = sla.eigh(L.T @ F @ L)
    order = np.argsort(-mu)
    omega = 1.0 / np.sqrt(mu[order])
    phi = sla.solve_triangular(L.T, Y[:, order], lower=False)  # M-orthonormal
    alpha = 2 * ZETA * omega[0] * omega[1] / (omega[0] + omega[1])
    beta = 2 * ZETA / (omega[0] + omega[1])
    zeta = alpha / (2 * omega) + beta * omega / 2
    # F(t) = F0 e^{-omega_i t} sin(omega0 t / N) sin(omega0 t) = Re sum_k A_k e^{s_k t}, 0 <= t <= T_b
    s = np.array([-OMEGA_I + 1j * OMEGA0 * (1 - 1 / CYCLES), -OMEGA_I + 1j * OMEGA0 * (1 + 1 / CYCLES)])
    A = np.array([F0 / 2, -F0 / 2])
    t_b = CYCLES * np.pi / OMEGA0
    tip, checks = np.zeros(len(t)), []
    during = t <= t_b
    E = np.exp(np.outer(t[during], s))  # the load's exponentials, shared by every mode
    for j in range(len(omega)):
        w, z, g = omega[j], zeta[j], phi[-2, j]  # g: the tip force's modal weight
        r_big = -z * w - np.sqrt(complex(z * z - 1)) * w  # roots of r^2 + 2 z w r + w^2 (no cancellation)
        r_small = w * w / r_big
        G = g * A / (s**2 + 2 * z * w * s + w * w)  # particular solution sum_k G_k e^{s_k t}

        def free(q0, v0, tau):
            c1 = (v0 - r_small * q0) / (r_big - r_small)
            return np.real(c1 * np.exp(r_big * tau) + (q0 - c1) * np.exp(r_small * tau))

        def free_v(q0, v0, tau):
            c1 = (v0 - r_small * q0) / (r_big - r_small)
            return np.real(c1 * r_big * np.exp(r_big * tau) + (q0 - c1) * r_small * np.exp(r_small * tau))

        qp0, vp0 = np.real(G.sum()), np.real((G * s).sum())
        td = t[during]
        q = np.empty(len(t))
        q[during] = np.real(E @ G) + free(-qp0, -vp0, td)
        qb = np.real(np.exp(s * t_b) @ G) + free(-qp0, -vp0, t_b)
        vb = np.real((s * np.exp(s * t_b)) @ G) + free_v(-qp0, -vp0, t_b)
        q[~during] = free(qb, vb, t[~during] - t_b)
        tip += g * q
        if j < 2:
            checks.append(((w, z, g, s, A, t_b), g * q))
    info = {"K F - I": float(np.abs(K @ F - np.eye(len(K))).max()), "omega": omega, "alpha": alpha, "beta": beta,
            "modes 1-2": checks}
    return tip, info


def dop853_modes(t: np.ndarray, checks) -> float:
    """Largest difference [m] between the closed form and DOP853 (rtol 1e-12) for modes 1 and 2's tip share."""
    worst = 0.0
    for (w, z, g, s, A, t_b), closed in checks:
        def rhs(tau, y):
            f = np.real(A @ np.exp(s * tau)) if tau <= t_b else 0.0
            return [y[1], g * f - 2 * z * w * y[1] - w * w * y[0]]

        y, y0 = np.empty(len(t)), [0.0, 0.0]
        for seg in (t <= t_b, t > t_b):  # the burst's end is a kink of the load: restart there
            ts = t[seg]
            if not ts.size:
                continue
            t0 = 0.0 if seg[0] else t_b
            sol = solve_ivp(rhs, (t0, ts[-1]), y0, method="DOP853", rtol=1e-12, atol=1e-20, t_eval=ts,
                            dense_output=True)
            y[seg] = sol.y[0]
            y0 = sol.sol(t_b) if seg[0] else y0
        worst = max(worst, float(np.abs(g * y - closed).max()))
    return worst


# ------------------------------------------------------------------ peer: OpenSeesPy
def import_opensees():
    """``(openseespy.opensees, "")``, or ``(None, why not)``."""
    spec = importlib.util.find_spec("openseespylinux")
    if spec is not None and spec.origin:
        blas = os.path.join(os.path.dirname(spec.origin), "lib", "libblas.so.3")
        if os.path.exists(blas):
            try:
                ctypes.CDLL(blas, mode=ctypes.RTLD_GLOBAL)
            except OSError as exc:
                return None, f"its bundled libblas could not be loaded ({exc})"
    try:
        import openseespy.opensees as ops
    except ImportError:
        return None, "not installed (optional peer; pip install openseespy, or febeam[bench])"
    except RuntimeError as exc:  # openseespy wraps every import failure of the binary in a RuntimeError
        return None, f"installed but its binary does not load ({exc})"
    return ops, ""


# --quick's setting: the manual's advice for elastic models.  In the full run's survey every solver with
# -factorOnce is within the noise of the best (300-440 us/step at load 2-9 on 2 cores) and ~1.8x faster than without.
BEST_OPENSEES = ("BandSPD", True, "python")
OPENSEES_SYSTEMS = ("BandSPD", "ProfileSPD", "BandGeneral", "SparseSYM", "UmfPack", "FullGeneral")


def opensees_newmark(ops, system, t, soe: str = BEST_OPENSEES[0], factor_once: bool = BEST_OPENSEES[1],
                     stepping: str = BEST_OPENSEES[2]):
    """Tip displacement [m] of the benchmark problem by OpenSeesPy's Newmark (see the module docstring)."""
    d = system.damping
    area, inertia = WIDTH * THICKNESS, WIDTH * THICKNESS**3 / 12
    dt = float(t[1] - t[0])
    x = system.mesh.node_x
    tip = len(x)
    ops.wipe()
    ops.model("basic", "-ndm", 2, "-ndf", 3)
    for i, xi in enumerate(x):
        ops.node(i + 1, float(xi), 0.0)
    ops.fix(1, 1, 1, 1)  # the clamp
    for i in range(2, tip + 1):
        ops.fix(i, 1, 0, 0)  # no axial motion (decoupled from bending; febeam's beam has no axial DOFs)
    ops.geomTransf("Linear", 1)
    for e in range(tip - 1):
        ops.element("elasticBeamColumn", e + 1, e + 1, e + 2, area, MODULUS, inertia, 1,
                    "-mass", DENSITY * area, "-cMass")
    ops.rayleigh(d.alpha, d.beta, 0.0, 0.0)
    n_burst = min(len(t), int(np.ceil(BURST.duration / dt)) + 2)  # the Path series is 0 after its last value
    ops.timeSeries("Path", 1, "-dt", dt, "-values", *BURST(t[:n_burst]).tolist())
    ops.pattern("Plain", 1, 1)
    ops.load(tip, 0.0, 1.0, 0.0)
    ops.constraints("Plain")
    ops.numberer("RCM")
    ops.system(soe)
    ops.algorithm("Linear", *(["-factorOnce"] if factor_once else []))
    ops.integrator("Newmark", 0.5, 0.25)
    ops.analysis("Transient")
    y = np.zeros(len(t))
    if stepping == "recorder":
        fd, path = tempfile.mkstemp(suffix=".out")
        os.close(fd)
        try:
            ops.recorder("Node", "-file", path, "-precision", 17, "-node", tip, "-dof", 2, "disp")
            if ops.analyze(len(t) - 1, dt) != 0:
                raise RuntimeError("OpenSees analyze failed")
            ops.wipe()  # flushes and closes the recorder
            y[1:] = np.loadtxt(path)
        finally:
            os.remove(path)
        return y
    for k in range(1, len(t)):
        if ops.analyze(1, dt) != 0:
            raise RuntimeError(f"OpenSees analyze failed at step {k}")
        y[k] = ops.nodeDisp(tip, 2)
    ops.wipe()
    return y


def opensees_survey(ops, system, dt, repeat):
    """Median us/step of every documented solver setting on a 0.05 s record; rows (setting, us/step)."""
    t = time_grid(0.05, dt)
    rows = []
    for soe in OPENSEES_SYSTEMS:
        for factor_once in (False, True):
            for stepping in ("python", "recorder"):
                setting = (soe, factor_once, stepping)
                wall, _ = median_time(lambda: opensees_newmark(ops, system, t, *setting), repeat)
                rows.append((setting, 1e6 * wall / (len(t) - 1)))
    return rows


# ------------------------------------------------------------------ timing
def median_time(fn, repeat):
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def lfilter_rate(n: int, repeat: int) -> float:
    """Samples per second of ``lfilter([1], [1, -mu], u)`` on one complex coordinate of ``n`` samples."""
    rng = np.random.default_rng(0)
    u = rng.standard_normal(n) + 1j * rng.standard_normal(n)
    mu = np.exp((-2.0 + 593j) * 1e-5)
    wall, _ = median_time(lambda: ssig.lfilter([1.0], [1.0, -mu], u, zi=np.array([0j])), repeat)
    return n / wall


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="0.1 s record, scaling study at 10^3 elements only")
    ap.add_argument("--repeat", type=int, default=None, help="runs per integrator (median reported)")
    ap.add_argument("--no-opensees", action="store_true", help="skip the OpenSeesPy peer even when installed")
    args = ap.parse_args(argv)
    repeat = args.repeat or (3 if args.quick else 5)
    duration = 0.1 if args.quick else 2.0
    dt = 1e-5
    system = aluminium()
    t = time_grid(duration, dt)
    n_steps = len(t) - 1
    load0 = os.getloadavg()
    print(f"aluminium cantilever, {N_ELEMENTS} elements ({system.n_dof} DOFs), tip burst F0 = 1 N, omega0 = 565 rad/s, "
          f"N = 48, omega_i = 1.9 rad/s; {duration:g} s at dt = {dt:g} s ({n_steps} steps); median of {repeat}; "
          f"load average {load0[0]:.2f} on {len(os.sched_getaffinity(0))} cores")
    t0 = time.perf_counter()
    ref, info = reference_tip(t)
    t_ref = time.perf_counter() - t0
    peak = np.abs(ref).max()
    d = system.damping
    print(f"reference: closed-form modes of the closed-form flexibility, numpy only ({t_ref:.2f} s); peak {peak:.6e} m")
    print(f"  checks: max|K F - I| = {info['K F - I']:.1e}; modes 1-2 closed form vs DOP853 (rtol 1e-12): "
          f"{dop853_modes(t, info['modes 1-2']) / peak:.1e} of the peak; Rayleigh alpha, beta vs febeam's: "
          f"{abs(info['alpha'] / d.alpha - 1):.1e}, {abs(info['beta'] / d.beta - 1):.1e} relative\n")

    basis = febeam.transient.modal_basis(system, OMEGA0)  # what `febeam run` solves once for all its loads
    candidates = [
        ("exact (default: modes <= 200 omega0 + static)", ExactModal()),
        ("exact (default, modes solved once: modal_basis)", ExactModal(modes=basis)),
        ("exact (modes solved once, per-coordinate recurrence)", ExactModal(modes=basis, kernel="recurrence")),
        ("exact (3 modes + static)", ExactModal(n_modes=3)),
        ("exact (60 modes + static)", ExactModal(n_modes=60)),
        ("newmark (average acceleration)", Newmark()),
        ("hht (alpha = -0.05)", HHT()),
        ("generalized-alpha (rho_inf = 0.9)", GeneralizedAlpha()),
        ("central difference", CentralDifference()),
    ]
    rows, coords, forced, tips = {}, {}, {}, {}
    for label, method in candidates:
        try:
            wall, res = median_time(lambda: simulate(system, LOAD, t, method=method), repeat)
        except StabilityError as exc:
            rows[label] = None
            print(f"{label:48s} refused: {str(exc)[:110]}")
            continue
        coords[label] = res.counters.get("coordinates")
        tips[label] = res["tip_displacement"]
        forced[label] = res.counters.get("forced_steps")
        rows[label] = (wall, np.abs(res["tip_displacement"] - ref).max() / peak)
    nm_x = simulate(system, LOAD, t, method=Newmark())["tip_displacement"]
    peer_note, survey = "skipped (--no-opensees)", []
    if not args.no_opensees:
        ops, why = import_opensees()
        if ops is None:
            peer_note = why
        else:
            setting = BEST_OPENSEES
            if not args.quick:
                survey = opensees_survey(ops, system, dt, 3)
                setting = min(survey, key=lambda r: r[1])[0]
            label = f"OpenSeesPy newmark ({setting[0]}, Linear{' -factorOnce' if setting[1] else ''}, {setting[2]})"
            wall, x = median_time(lambda: opensees_newmark(ops, system, t, *setting), repeat)
            rows[label] = (wall, np.abs(x - ref).max() / peak)
            peer_note = (f"same model and discretisation as febeam's newmark: they differ by "
                         f"{np.abs(x - nm_x).max() / peak:.1e} of the peak")
    exact = rows["exact (default: modes <= 200 omega0 + static)"]
    peer = next((r for k, r in rows.items() if k.startswith("OpenSeesPy")), None)
    print(f"\n{'integrator':66s} {'wall [s]':>9s} {'us/step':>8s} {'error/peak':>11s} {'t / t_exact':>11s}"
          + (f" {'t / t_peer':>10s}" if peer else ""))
    for label, row in rows.items():
        if row is None:
            print(f"{label:66s} {'refused (dt > 2/omega_max)':>40s}")
            continue
        wall, err = row
        print(f"{label:66s} {wall:9.3f} {1e6 * wall / n_steps:8.2f} {err:11.2e} {wall / exact[0]:11.3g}"
              + (f" {wall / peer[0]:10.3g}" if peer else ""))
    print(f"\nOpenSeesPy: {peer_note}")
    if peer:
        print(f"  the peer at its best setting takes {peer[0] / exact[0]:.0f}x the exact method's time, with "
              f"{peer[1] / exact[1]:.2g}x its error")
    if survey:
        print("  settings surveyed (0.05 s record, median of 3, us/step):")
        for (soe, fo, stepping), us in sorted(survey, key=lambda r: r[1]):
            print(f"    {soe:12s} Linear{' -factorOnce' if fo else '            '}  {stepping:8s} {us:8.1f}")
    m = coords["exact (default: modes <= 200 omega0 + static)"]
    solved_once = rows["exact (default, modes solved once: modal_basis)"]
    if peer:
        print(f"  with the modes solved once (modal_basis, as `febeam run` does): {peer[0] / solved_once[0]:.0f}x "
              "(target >= 500)")
    rate = m * n_steps / exact[0]
    fixed, _ = median_time(lambda: simulate(system, LOAD, t[:101], method=ExactModal()), repeat)  # modes, setup
    marginal = m * (n_steps - 100) / max(exact[0] - fixed, 1e-9)
    bare = lfilter_rate(n_steps, repeat)
    print(f"\nexact method: {m} coordinates x {n_steps} steps in {exact[0]:.3f} s = {rate:.3g} coordinate-samples/s "
          f"({marginal:.3g} without the {fixed:.3f} s it takes on 100 steps: modes, setup); bare lfilter recurrence "
          f"(one complex coordinate, same run) {bare:.3g} samples/s: ratio {bare / rate:.1f} overall, "
          f"{bare / marginal:.1f} per sample (target <= 2)")
    k_f = forced["exact (default: modes <= 200 omega0 + static)"]
    print(f"  the recurrence steps only the {k_f} steps under the load (the free decay after it is closed form): "
          f"{m * k_f / exact[0]:.3g} coordinate-samples/s of them, lfilter / exact = {bare * exact[0] / (m * k_f):.1f}")
    once = "exact (default, modes solved once: modal_basis)"
    old_new = np.abs(tips[once] - tips["exact (modes solved once, per-coordinate recurrence)"]).max() / peak
    print(f"  block kernel vs the per-coordinate recurrence (same modes): {old_new:.1e} of the peak apart")
    load1 = os.getloadavg()
    print(f"load average before {load0[0]:.2f}, after {load1[0]:.2f} (1 min)")
    print("\nSUMMARY (same run)")
    print(f"  febeam exact, modes solved once: {solved_once[0]:.4f} s; default (modes solved in the call): "
          f"{exact[0]:.4f} s; error {solved_once[1]:.2e} of the peak vs the independent reference (target <= 1e-8)")
    if peer:
        print(f"  OpenSeesPy at its best setting: {peer[0]:.3f} s; ratio {peer[0] / solved_once[0]:.0f}x with the modes "
              f"solved once, {peer[0] / exact[0]:.0f}x with them solved in the call (target >= 500)")
    rate_once = m * n_steps / solved_once[0]
    print(f"  lfilter {bare:.3g} samples/s; febeam {rate_once:.3g} coordinate-samples/s (modes solved once), "
          f"{rate:.3g} (default): lfilter / febeam = {bare / rate_once:.2f}, {bare / rate:.2f} (target <= 2)")

    print("\ncost growth with the mesh (same load; Newmark timed on 200 steps, exact on the full record)")
    print(f"{'elements':>8s} {'DOFs':>6s} {'newmark us/step':>15s} {'exact wall [s]':>14s} {'exact modes':>11s}")
    sizes = (40, 1000) if args.quick else (40, 1000, 10000)
    for ne in sizes:
        sys_n = aluminium(ne)
        ts = time_grid(200 * dt, dt)
        nm, _ = median_time(lambda: simulate(sys_n, LOAD, ts, method="newmark"), 1)
        ex, r = median_time(lambda: simulate(sys_n, LOAD, t, method="exact"), 1)
        print(f"{ne:8d} {sys_n.n_dof:6d} {1e6 * nm / 200:15.1f} {ex:14.3f} {r.counters['modes']:11d}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
