"""Benchmark: accuracy and cost of the beam eigensolvers at every mesh size (issue 2, item 11).

Run ``python -m validation.benchmarks.eigen_accuracy [--quick]``.

On the aluminium cantilever of the paper (L 0.132 m, b 20.32 mm, h 2.03 mm,
E 68 GPa, rho 2700 kg/m^3) and meshes of 10 ... 10^5 elements it measures

* the relative error of omega_1 ... omega_4 against the analytic values
  (beta_n L of the Euler–Bernoulli cantilever), for
  - febeam's default, ``modes(system, 10)`` (the "flexibility" solver),
  - the plain method, ``modes(system, 10, method="shift-invert")``, run in a child
    process with a time limit (its Lanczos iteration stalls on fine meshes), and
  - the textbook call ``scipy.sparse.linalg.eigsh(K, 10, M, sigma=0)`` as a second baseline;
* the FE discretisation error, from the h^4 law fitted to the default solver's
  errors on the 10/20/40-element meshes (where round-off is negligible), so that
  the target reads "within 1e-8 of the analytic value or of the discretisation
  error, whichever is larger";
* wall times (median of several runs, each on a fresh copy of the system: ``modes()`` keeps the
  result of a system object) for 10 modes, and wall and CPU time for ``poles()`` of the
  Rayleigh-damped 10^5-element cantilever (target < 3 s wall), with the load average;
* where that time goes (assembly, the Rayleigh C, the digest of K that gives the beam solver its
  authority, the flexibility Lanczos, ``modes()``, ``poles()``) and the effect of febeam's BLAS thread
  cap (:mod:`febeam.threads`) on each and on 200 Newmark steps: wall and CPU time with the default
  ``FEBEAM_BLAS_THREADS=auto`` and with ``off`` (OpenBLAS's own thread count), alternating in the same
  run, with the load average.

Writes ``validation/out/eigen_accuracy.png`` (error and time against n, log-log)
and ``validation/out/eigen_accuracy.md``; prints the table and the time ratios.
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np
import scipy.sparse.linalg as spla

from febeam import Beam, modes, poles
from febeam.io.atomic import atomic_path, write_text
from febeam.threads import ENV as THREADS_ENV
from febeam.threads import thread_limit

BETA_L = np.array([1.875104068711961, 4.694091132974174, 7.854757438237613, 10.995540734875465])
MESHES = [10, 20, 40, 100, 300, 1000, 3000, 10_000, 30_000, 100_000]
QUICK_MESHES = [10, 20, 40, 300, 3000]
TARGET = 1e-8
OUT = Path(__file__).resolve().parents[1] / "out"


def aluminium(n_elements: int) -> Beam:
    """The paper's aluminium cantilever (Table 2) on ``n_elements`` elements."""
    return Beam.rectangular(0.132, 20.32e-3, 2.03e-3, 68e9, 2700.0, n_elements=n_elements, name="aluminium")


def exact_omega() -> np.ndarray:
    """omega_1..omega_4 of the continuous cantilever [rad/s]."""
    beam = aluminium(10)
    return np.array([beam.analytic_frequency(x) for x in BETA_L])


def _fresh(system):
    """An equal copy of ``system`` that febeam has not solved yet.

    ``modes()`` keeps the result of each system object (systems are immutable): timing a second call on the
    same object would time that look-up.  The copy is made outside the clock.
    """
    return system.replace()


def _median_time(fn, repeats: int, system=None, cpu: bool = False):
    """Median wall time of ``fn()`` (``fn(copy)`` with a fresh copy of ``system`` per run) and its last result.

    With ``cpu``: the median (wall, CPU) times of this process.
    """
    times, cpus, out = [], [], None
    for _ in range(repeats):
        args = () if system is None else (_fresh(system),)
        c0, t0 = time.process_time(), time.perf_counter()
        out = fn(*args)
        times.append(time.perf_counter() - t0)
        cpus.append(time.process_time() - c0)
    if cpu:
        return (statistics.median(times), statistics.median(cpus)), out
    return statistics.median(times), out


def _repeats(n: int, quick: bool) -> int:
    if quick:
        return 3 if n <= 3000 else 1
    return 5 if n <= 10_000 else 3


def _default(system):
    res = modes(system, 10)
    return res.omega[:4], res.method


def _textbook(system):
    lam = spla.eigsh(system.K.tocsc(), k=10, M=system.M.tocsc(), sigma=0.0, which="LM", return_eigenvectors=False)
    return np.sort(np.sqrt(np.abs(lam)))[:4]


def _shift_invert_child(n: int, repeats: int, queue) -> None:
    system = aluminium(n).system()
    t, res = _median_time(lambda s: modes(s, 10, method="shift-invert"), repeats, system)
    queue.put((t, res.omega[:4], res.n_iter))


def plain_shift_invert(n: int, repeats: int, limit: float):
    """febeam's plain shift-invert solve in a child process; ``None`` if it exceeds ``limit`` seconds."""
    ctx = mp.get_context("fork" if sys.platform != "win32" else "spawn")
    queue = ctx.Queue()
    proc = ctx.Process(target=_shift_invert_child, args=(n, repeats, queue), daemon=True)
    proc.start()
    proc.join(limit)
    if proc.is_alive():
        proc.terminate()  # our own child, by handle
        proc.join()
        return None
    return queue.get() if not queue.empty() else None


def _with_threads(setting: str, fn):
    """``fn()`` with ``FEBEAM_BLAS_THREADS`` set to ``setting`` (the previous value restored)."""
    before = os.environ.get(THREADS_ENV)
    os.environ[THREADS_ENV] = setting
    try:
        return fn()
    finally:
        if before is None:
            del os.environ[THREADS_ENV]
        else:
            os.environ[THREADS_ENV] = before


def blas_default_threads() -> int:
    """BLAS threads outside febeam's hot paths (what ``FEBEAM_BLAS_THREADS=off`` leaves)."""
    from threadpoolctl import threadpool_info

    return max((lib["num_threads"] for lib in threadpool_info() if lib["user_api"] == "blas"), default=1)


def thread_effect(cases, repeats: int):
    """Median wall and CPU times with the thread cap (``auto``) and without (``off``), runs interleaved.

    ``cases`` is a list of ``(label, system, fn)``: ``fn(copy)`` runs on a fresh copy of ``system`` each
    time (``fn()`` when ``system`` is None).  Returns rows ``(label, (wall, cpu) capped, (wall, cpu)
    uncapped, load_before, load_after)``.
    """
    rows = []
    for label, system, fn in cases:
        _median_time(fn, 1, system)  # warm-up (imports, first-call costs)
        load0 = os.getloadavg()[0]
        auto, off = [], []
        for _ in range(repeats):
            for setting, acc in (("auto", auto), ("off", off)):
                acc.append(_with_threads(setting, lambda: _median_time(fn, 1, system, cpu=True)[0]))
        med = [tuple(statistics.median(x[k] for x in acc) for k in (0, 1)) for acc in (auto, off)]
        rows.append((label, med[0], med[1], load0, os.getloadavg()[0]))
        print(f"  threads: {label}: capped {med[0][0]:.3g} s (CPU {med[0][1]:.3g} s), uncapped {med[1][0]:.3g} s "
              f"(CPU {med[1][1]:.3g} s)", flush=True)
    return rows


def discretisation_law(meshes, errors):
    """Fit |err_k| = C_k n^-p_k on the coarse meshes; returns (p, C), each shape (4,)."""
    ln = np.log(np.asarray(meshes, dtype=float))
    p, c = [], []
    for k in range(errors.shape[1]):
        slope, icpt = np.polyfit(ln, np.log(np.abs(errors[:, k])), 1)
        p.append(-slope)
        c.append(np.exp(icpt))
    return np.array(p), np.array(c)


def run(meshes, quick: bool, limit: float, poles_n: int):
    exact = exact_omega()
    rows = []
    for n in meshes:
        system = aluminium(n).system()
        reps = _repeats(n, quick)
        t_def, (w_def, method) = _median_time(_default, reps, system)
        t_tb, w_tb = _median_time(lambda: _textbook(system), reps)
        si = plain_shift_invert(n, reps, limit) if limit > 0 else None
        rows.append(
            dict(
                n=n,
                method=method,
                err_default=w_def / exact - 1,
                t_default=t_def,
                err_textbook=w_tb / exact - 1,
                t_textbook=t_tb,
                err_plain=None if si is None else si[1] / exact - 1,
                t_plain=None if si is None else si[0],
                iters_plain=None if si is None else si[2],
            )
        )
        print(f"  n = {n:>6}: default {t_def:.3g} s, eigsh {t_tb:.3g} s, "
              f"shift-invert {'> %g s' % limit if si is None else '%.3g s' % si[0]}", flush=True)
    coarse = [r for r in rows if r["n"] in (10, 20, 40)]
    p, c = discretisation_law([r["n"] for r in coarse], np.array([r["err_default"] for r in coarse]))
    for r in rows:
        r["disc"] = c * float(r["n"]) ** (-p)
        r["bound"] = np.maximum(TARGET, 1.5 * r["disc"])  # 1.5: the fitted law is an estimate
        r["ok"] = bool(np.all(np.abs(r["err_default"]) <= r["bound"]))
    # poles of the Rayleigh-damped cantilever
    base = aluminium(poles_n).system()
    damped = base.with_rayleigh(0.5, 1e-7)
    load0 = os.getloadavg()[0]
    (t_poles, c_poles), pr = _median_time(lambda s: poles(s, 10), 3, damped, cpu=True)
    pole_info = (poles_n, t_poles, c_poles, pr, load0, os.getloadavg()[0])
    modes_n = 3000 if quick else 10_000
    from febeam.excitation.signals import ToneBurst
    from febeam.modal.beam_flexibility import accepts, lowest_modes
    from febeam.transient import PointForce, simulate, time_grid

    steps = time_grid(200e-5, 1e-5)
    burst = PointForce(ToneBurst(1.0, 565.0, 48, 1.9), at="tip")
    newmark_system = aluminium(modes_n).system().with_rayleigh(0.5, 1e-7)
    # where the time of poles() goes at poles_n elements, stage by stage, with and without the cap
    stages = [(f"assembly, Beam.system(), {poles_n} elements", None, lambda: aluminium(poles_n).system()),
              ("Rayleigh C = alpha M + beta K", base, lambda s: s.with_rayleigh(0.5, 1e-7)),
              ("accepts(): digest of K (is it the mesh's own?)", damped, accepts),
              ("flexibility Lanczos, lowest_modes(10)", damped, lambda s: lowest_modes(s, 10)),
              ("modes(10) (Lanczos, 2 digests, normalisation)", damped, lambda s: modes(s, 10)),
              ("poles(10) (modes, then the proportional poles)", damped, lambda s: poles(s, 10)),
              (f"Newmark, 200 steps, {modes_n} elements", newmark_system,
               lambda s: simulate(s, burst, steps, method="newmark"))]
    if quick:  # the stages whose cost does not show in the others
        stages = [stages[k] for k in (0, 3, 5, 6)]
    threads = thread_effect(stages, 3 if quick else 5)
    return rows, (p, c), pole_info, threads


def _fmt(x):
    return "—" if x is None else f"{x:.1e}"


def report(rows, law, pole_info, limit, threads=()) -> str:
    p, c = law
    poles_n, t_poles, c_poles, pr, load0, load1 = pole_info
    lines = [
        "# Eigen-accuracy benchmark (issue 2, item 11)",
        "",
        "Aluminium cantilever (L 0.132 m, b 20.32 mm, h 2.03 mm, E 68 GPa, rho 2700 kg/m^3); relative error of",
        "omega_1..omega_4 against the analytic Euler–Bernoulli values; wall time for 10 modes (median).",
        f"Target: |error| <= max({TARGET:g}, 1.5 x FE discretisation error), the latter from the h^4 law fitted",
        "on 10/20/40 elements: fitted slopes p = " + ", ".join(f"{x:.3f}" for x in p) + " (omega_1..omega_4).",
        "",
        "| n | default: err w1 | w2 | w3 | w4 | disc. est. w1 | w4 | ok | shift-invert: err w1 | w4 | eigsh(sigma=0): err w1 | w4 |"
        " t default [s] | t shift-invert [s] | t eigsh [s] | t_si / t_def | t_eigsh / t_def |",
        "|---:|---:|---:|---:|---:|---:|---:|:-:|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for r in rows:
        e, d = r["err_default"], r["disc"]
        ep = r["err_plain"]
        lines.append(
            f"| {r['n']} | {e[0]:.1e} | {e[1]:.1e} | {e[2]:.1e} | {e[3]:.1e} | {d[0]:.1e} | {d[3]:.1e} | "
            f"{'yes' if r['ok'] else '**NO**'} | {_fmt(None if ep is None else ep[0])} | {_fmt(None if ep is None else ep[3])} | "
            f"{r['err_textbook'][0]:.1e} | {r['err_textbook'][3]:.1e} | {r['t_default']:.3g} | "
            f"{'> %g' % limit if r['t_plain'] is None else '%.3g' % r['t_plain']} | {r['t_textbook']:.3g} | "
            f"{'—' if r['t_plain'] is None else '%.2f' % (r['t_plain'] / r['t_default'])} | "
            f"{r['t_textbook'] / r['t_default']:.2f} |"
        )
    worst = max(float(np.max(np.abs(r["err_default"]) / r["bound"])) for r in rows)
    lines += [
        "",
        f"All meshes within the target: **{'yes' if all(r['ok'] for r in rows) else 'NO'}** "
        f"(worst |error| / bound = {worst:.2g}).",
        "",
        f"`poles()` of the Rayleigh-damped (alpha 0.5 1/s, beta 1e-7 s) {poles_n}-element cantilever, 10 poles: "
        f"**{t_poles:.2f} s** (median of 3; target < 3 s; CPU {c_poles:.2f} s, load average {load0:.2f} before, "
        f"{load1:.2f} after), method {pr.method!r}; omega_1* = {pr.omega_r[0]:.4f} + {pr.omega_i[0]:.4f}i rad/s.",
        "On a shared machine a one-thread solve gets about cores / load of a core: wall ~ CPU x max(1, load / cores).",
        "",
        f"BLAS threads (febeam.threads): outside febeam's hot paths {blas_default_threads()}; inside them, with "
        f"`{THREADS_ENV}=auto` (the default), {thread_limit()} for Lanczos and sparse factors. Median wall and CPU "
        "time, runs with and without the cap interleaved, each on a fresh copy of the system (febeam keeps the "
        "modes of a system object it has solved):",
        "",
        "| call | capped (auto) wall [s] | CPU [s] | uncapped (off) wall [s] | CPU [s] | uncapped / capped (wall) "
        "| load avg before, after |",
        "|---|---:|---:|---:|---:|---:|---:|",
        *[f"| {label} | {ta[0]:.3g} | {ta[1]:.3g} | {to[0]:.3g} | {to[1]:.3g} | **{to[0] / ta[0]:.2f}** | "
          f"{l0:.2f}, {l1:.2f} |" for label, ta, to, l0, l1 in threads],
        "",
        "`—` / `> limit`: the plain shift-invert solve did not finish within the time limit "
        "(its Lanczos iteration stalls once the factorisation of K is inaccurate).",
        "",
        f"Machine load average during the run (1 min, from {len(os.sched_getaffinity(0)) if hasattr(os, 'sched_getaffinity') else os.cpu_count()} "
        f"usable cores): {os.getloadavg()[0]:.2f} at the end; timings on a shared machine scale with it.",
        "",
        "![error and time against mesh size](eigen_accuracy.png)",
        "",
    ]
    return "\n".join(lines)


def figure(rows, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = np.array([r["n"] for r in rows], dtype=float)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4.6))
    floor = 1e-17  # exact zeros drawn at the bottom of the log axis
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k in range(4):
        e = np.maximum(np.abs([r["err_default"][k] for r in rows]), floor)
        ax1.loglog(n, e, "o-", color=colors[k], label=f"$\\omega_{k + 1}$")
        tb = np.maximum(np.abs([r["err_textbook"][k] for r in rows]), floor)
        ax1.loglog(n, tb, "x--", color=colors[k], alpha=0.7)
        pl = [(r["n"], abs(r["err_plain"][k])) for r in rows if r["err_plain"] is not None]
        if pl:
            a = np.array(pl)
            ax1.loglog(a[:, 0], np.maximum(a[:, 1], floor), "s:", color=colors[k], alpha=0.7, mfc="none")
        ax1.loglog(n, [r["disc"][k] for r in rows], "-", color=colors[k], lw=0.6, alpha=0.5)
    ax1.axhline(TARGET, color="k", lw=0.8, ls="--")
    ax1.text(n[0], TARGET * 1.5, "1e-8", fontsize=8)
    ax1.set_xlabel("elements n")
    ax1.set_ylabel("|relative error| of $\\omega_k$")
    ax1.set_title("accuracy (thin lines: fitted $h^4$ discretisation error)")
    from matplotlib.lines import Line2D

    styles = [Line2D([], [], color="gray", ls="-", marker="o", label="default (flexibility)"),
              Line2D([], [], color="gray", ls=":", marker="s", mfc="none", label="shift-invert (febeam plain)"),
              Line2D([], [], color="gray", ls="--", marker="x", label="eigsh($\\sigma$=0)")]
    first = ax1.legend(fontsize=7, loc="lower left")
    ax1.add_artist(first)
    ax1.legend(handles=styles, fontsize=7, loc="upper right")
    ax2.loglog(n, [r["t_default"] for r in rows], "o-", label="default (flexibility)")
    ax2.loglog(n, [r["t_textbook"] for r in rows], "x--", label="eigsh($\\sigma$=0)")
    pl = [(r["n"], r["t_plain"]) for r in rows if r["t_plain"] is not None]
    if pl:
        a = np.array(pl)
        ax2.loglog(a[:, 0], a[:, 1], "s:", mfc="none", label="shift-invert (febeam plain)")
    ax2.set_xlabel("elements n")
    ax2.set_ylabel("wall time for 10 modes [s] (median)")
    ax2.set_title("cost")
    ax2.legend(fontsize=8)
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=120, format="png")
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="reduced mesh list, a few seconds (CI)")
    ap.add_argument("--limit", type=float, default=None,
                    help="time limit [s] per mesh of the plain shift-invert solve (default 60, quick 1)")
    ap.add_argument("--out", type=Path, default=OUT, help="output folder (default validation/out)")
    a = ap.parse_args(argv)
    meshes = QUICK_MESHES if a.quick else MESHES
    limit = a.limit if a.limit is not None else (1.0 if a.quick else 60.0)
    poles_n = 10_000 if a.quick else 100_000
    print(f"eigen accuracy: meshes {meshes}, plain shift-invert limited to {limit:g} s per mesh", flush=True)
    rows, law, pole_info, threads = run(meshes, a.quick, limit, poles_n)
    text = report(rows, law, pole_info, limit, threads)
    print()
    print(text)
    a.out.mkdir(parents=True, exist_ok=True)
    figure(rows, a.out / "eigen_accuracy.png")
    write_text(a.out / "eigen_accuracy.md", text)
    print(f"wrote {a.out / 'eigen_accuracy.md'} and {a.out / 'eigen_accuracy.png'}")
    return 0 if all(r["ok"] for r in rows) and (a.quick or pole_info[1] < 3.0) else 1


if __name__ == "__main__":
    raise SystemExit(main())
