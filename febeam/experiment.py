"""The model file's experiment, run end to end: ``febeam run`` as a function.

:func:`run_experiment` takes a loaded :class:`~febeam.modelfile.Model`,
computes its modes and complex poles, simulates the file's tone-burst (or
complex-frequency) test at omega_i = 0, at omega_i* of the target mode and at
any further decay exponent asked for, and estimates Q_eff of each from the
target signals z = e^(omega_i t) x and f = e^(omega_i t) F (section 2.2, eqs.
4-2 to 4-4).  It returns one immutable :class:`RunResult`; writing files and
drawing are the CLI's and :mod:`febeam.viz`'s business.

The transient response comes from :func:`febeam.transient.simulate` when that
engine is installed, else from the exact state-space modal solution below
(:func:`modal_response`), which is exact to round-off for loads that are
linear between samples and otherwise second-order accurate in dt.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla
import scipy.signal

from . import _checks
from .errors import AnalysisError
from .modal import ModalResult, PoleResult, modes, poles
from .progress import track
from .system import LinearSystem


# ------------------------------------------------------------------ results
@dataclass(frozen=True, eq=False)
class Simulation:
    """One simulated test at one decay exponent.

    Attributes
    ----------
    omega_i : float
        Decay exponent [rad/s].
    t : ndarray, shape (n_t,)
        Times [s].
    x : ndarray, shape (n_t,)
        Response at the output [m].
    load : ndarray, shape (n_t,)
        Applied excitation F(t) = e^(-omega_i t) f(t) [N] (or [m/s^2] for base excitation).
    z : ndarray, shape (n_t,)
        Target response e^(omega_i t) x(t) [m], computed in the z frame (no
        amplification of round-off).
    f : ndarray, shape (n_t,)
        Target excitation f(t).
    w_frames : ndarray, shape (n_frames, n_points) or None
        Deflection at the nodes at the times ``t[frame_index]`` [m], for animation.
    frame_index : ndarray of int, shape (n_frames,) or None
    omega : ndarray, shape (n_freq,)
        Frequencies of the FRF [rad/s].
    H : ndarray, complex, shape (n_freq,)
        FRF Z(omega)/F(omega) of the target signals [m/N].
    qeff : QeffResult or None
        Q_eff of the target mode's peak; None when it could not be estimated.
    qeff_note : str
        Why Q_eff is missing or unreliable ("" when fine).
    engine : str
        What computed the response.
    """

    omega_i: float
    t: np.ndarray
    x: np.ndarray
    load: np.ndarray
    z: np.ndarray
    f: np.ndarray
    w_frames: np.ndarray | None
    frame_index: np.ndarray | None
    omega: np.ndarray
    H: np.ndarray
    qeff: object | None
    qeff_note: str
    engine: str

    @property
    def q_eff(self) -> float | None:
        """Q_eff [-] or None."""
        return None if self.qeff is None else float(self.qeff.q_eff)

    def __repr__(self) -> str:
        q = "n/a" if self.qeff is None else f"{self.q_eff:.5g}"
        return f"Simulation(omega_i={self.omega_i:.5g} rad/s, {len(self.t)} samples, Q_eff={q}, engine={self.engine!r})"


@dataclass(frozen=True, eq=False)
class RunResult:
    """Everything ``febeam run`` computed for a model.

    Attributes
    ----------
    model_name : str
    system : LinearSystem
        The (calibrated, damped) system simulated.
    modal : ModalResult
        Undamped modes.
    poles : PoleResult
        Complex poles omega* = omega_r* + i omega_i* per mode.
    target_mode : int
        1-based mode whose optimal decay exponent is used.
    omega_i_star : float
        omega_i* of the target mode [rad/s].
    omega_r_star : float
        omega_r* of the target mode [rad/s].
    simulations : tuple of Simulation
        One per decay exponent, in the order run (omega_i = 0 first).
    excitation : dict
        What was applied: kind, where, signal, omega0 [rad/s], cycles, amplitude,
        duration [s], dt [s], output.
    band : (float, float)
        Frequency range of the FRFs [rad/s].
    notes : tuple of str
        Warnings raised on the way.
    """

    model_name: str
    system: LinearSystem
    modal: ModalResult
    poles: PoleResult
    target_mode: int
    omega_i_star: float
    omega_r_star: float
    simulations: tuple[Simulation, ...]
    excitation: dict
    band: tuple[float, float]
    notes: tuple[str, ...] = field(default=())

    @property
    def reference(self) -> Simulation | None:
        """The omega_i = 0 simulation."""
        return next((s for s in self.simulations if s.omega_i == 0.0), None)

    def ratio(self, sim: Simulation) -> float | None:
        """Q_eff of ``sim`` over Q_eff at omega_i = 0."""
        ref = self.reference
        if ref is None or ref.q_eff is None or sim.q_eff is None:
            return None
        return sim.q_eff / ref.q_eff

    def table(self) -> list[dict]:
        """Rows (omega_i, Q_eff, ratio, omega_p, bandwidth) of the summary table."""
        rows = []
        for s in self.simulations:
            q = s.qeff
            rows.append({
                "omega_i": s.omega_i, "q_eff": s.q_eff, "ratio": self.ratio(s),
                "omega_peak": None if q is None else float(q.omega_peak),
                "bandwidth": None if q is None else float(q.bandwidth),
                "resolved": None if q is None else bool(q.resolved), "note": s.qeff_note,
            })
        return rows

    def __repr__(self) -> str:
        qs = ", ".join(f"{s.omega_i:.4g}: {'n/a' if s.q_eff is None else format(s.q_eff, '.4g')}"
                       for s in self.simulations)
        return (f"RunResult({self.model_name!r}, target mode {self.target_mode}, "
                f"omega_i*={self.omega_i_star:.4g} rad/s, Q_eff by omega_i {{{qs}}})")


# ------------------------------------------------------------------ loads
def _point_vector(system: LinearSystem, at) -> tuple[np.ndarray, float | None, str]:
    """Vector c with value = c @ u at a location; its position [m] (for pictures); a description."""
    if isinstance(at, str):
        if at == "tip":
            if system.mesh is not None:
                L = float(system.mesh.node_x[-1])
                return _beam_point_vector(system, L), L, "tip"
            at = system.dof_labels[-1]
        c = np.zeros(system.n_dof)
        k = system.dof(at)
        c[k] = 1.0
        pos = float(k + 1) if system.mesh is None else None
        return c, pos, at
    x = float(at)
    return _beam_point_vector(system, x), x, f"w at x = {x:g} m"


def _beam_point_vector(system: LinearSystem, x: float) -> np.ndarray:
    """Hermite weights c with w(x) = c @ u (also the consistent load vector of a unit point force)."""
    from .beam.elements import shape_functions

    mesh = system.mesh
    if mesh is None:
        raise AnalysisError(f"system {system.name!r} has no beam mesh; name a DOF instead of a position")
    if not -1e-12 <= x - mesh.node_x[0] <= mesh.length * (1 + 1e-12):
        raise AnalysisError(f"position must lie on the beam, 0 <= x <= {mesh.length} m, got {x!r}")
    e = int(np.clip(np.searchsorted(mesh.node_x, x, side="right") - 1, 0, mesh.n_elements - 1))
    h = mesh.h[e]
    N = shape_functions(np.array([np.clip((x - mesh.node_x[e]) / h, 0.0, 1.0)]), h)[0]
    c = np.zeros(system.n_dof)
    for a, k in enumerate((mesh.dof_map[e, 0], mesh.dof_map[e, 1], mesh.dof_map[e + 1, 0], mesh.dof_map[e + 1, 1])):
        if k >= 0:
            c[k] += N[a]
    return c


def _signal_values(kind: str, t: np.ndarray, amplitude: float, omega0: float, cycles: int) -> np.ndarray:
    """Target excitation f(t) (no decay): the burst of eq. expt_force or a sine (eq. 3-1)."""
    if kind == "burst":
        T_burst = cycles * math.pi / omega0
        on = (t >= 0) & (t <= T_burst)
        return np.where(on, amplitude * np.sin(omega0 * t / cycles) * np.sin(omega0 * t), 0.0)
    return amplitude * np.sin(omega0 * t)


# ------------------------------------------------------- the fallback engine
def _foh_weights(lam: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Exact first-order-hold discretisation of y' = lam y + u: (p, g0, g1) with
    y[k+1] = p y[k] + g0 u[k] + g1 u[k+1]."""
    a = lam * h
    p = np.exp(a)
    small = np.abs(a) < 1e-3
    a_s = np.where(small, 1.0, a)
    total = np.where(small, h * (1 + a / 2 + a**2 / 6 + a**3 / 24), np.expm1(a_s) / np.where(small, 1.0, lam))
    g1 = np.where(small, h * (0.5 + a / 6 + a**2 / 24 + a**3 / 120),
                  (np.expm1(a_s) - a_s) / np.where(small, 1.0, lam * a_s))
    return p, total - g1, g1


def state_modes(system: LinearSystem) -> tuple[np.ndarray, np.ndarray]:
    """Eigenvalues (2 n_dof,) and eigenvectors (2 n_dof, 2 n_dof) of the state matrix
    ``A = [[0, I], [-M^-1 K, -M^-1 C]]`` (dense)."""
    n = system.n_dof
    M, K, C = system.dense("M"), system.dense("K"), system.dense("C")
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    return sla.eig(A)


def modal_response(system: LinearSystem, b: np.ndarray, t: np.ndarray, f: np.ndarray, c_out: np.ndarray,
                   *, shift: float = 0.0, c_frames: np.ndarray | None = None,
                   frame_index: np.ndarray | None = None, basis=None) -> tuple[np.ndarray, np.ndarray | None]:
    """Response from rest of ``M q'' + C q' + K q = b g(t)`` by exact state-space modal superposition.

    Parameters
    ----------
    system : LinearSystem
        Any damped or undamped system (general C allowed); dense eigensolve of
        size 2 n_dof.
    b : ndarray, shape (n_dof,)
        Spatial load vector [N per unit of g].
    t : ndarray, shape (n_t,)
        Uniform times from 0 [s].
    f : ndarray, shape (n_t,)
        Load in the integrated frame: g(t) itself when ``shift = 0``, else the
        target load e^(shift t) g(t).
    c_out : ndarray, shape (n_dof,)
        Output row: the result is ``c_out @ q``.
    shift : float
        Omega [rad/s]: integrate ``z = e^(Omega t) q`` (eigenvalues lam + Omega).
    c_frames : ndarray, shape (n_points, n_dof), optional
        Further output rows, evaluated only at ``t[frame_index]``.
    basis : (ndarray, ndarray), optional
        :func:`state_modes` of ``system``, to reuse across calls.

    Returns
    -------
    y : ndarray, shape (n_t,)
        ``c_out @ q`` (or ``c_out @ z`` when shifted).
    frames : ndarray, shape (n_frames, n_points) or None

    Notes
    -----
    With the state ``s = (q, q')``, ``s' = A s + B g``, ``A = V diag(lam) V^-1``,
    each modal coordinate obeys ``y_j' = lam_j y_j + (V^-1 B)_j g``; in the z
    frame ``lam_j -> lam_j + Omega`` (the transformed equation of section 2.5).
    Each is advanced by its exact first-order-hold recursion (a two-tap IIR filter).
    """
    n = system.n_dof
    lam, V = state_modes(system) if basis is None else basis
    lam = lam + shift
    Bs = np.concatenate([np.zeros(n), np.linalg.solve(system.dense("M"), b)])
    beta = np.linalg.solve(V, Bs.astype(complex))
    h = float(t[1] - t[0])
    p, g0, g1 = _foh_weights(lam, h)
    out_w = np.concatenate([c_out, np.zeros(n)]) @ V
    y = np.zeros(len(t))
    frames = None
    if c_frames is not None and frame_index is not None:
        Cf = np.hstack([c_frames, np.zeros_like(c_frames)]) @ V  # (n_points, 2n)
        frames = np.zeros((len(frame_index), c_frames.shape[0]))
    fz = np.asarray(f, dtype=float)
    for j in range(2 * n):
        if beta[j] == 0:
            continue
        yj = scipy.signal.lfilter([g1[j] * beta[j], g0[j] * beta[j]], [1.0, -p[j]], fz)
        y += (out_w[j] * yj).real
        if frames is not None:
            frames += np.outer(yj[frame_index], Cf[:, j]).real
    return y, frames


# ----------------------------------------------------------------- running
def _resolve_omega_i(spec: Sequence, omega_i_star: float, extra: Sequence[float]) -> list[float]:
    vals = [0.0]
    for v in list(spec) + list(extra):
        vals.append(omega_i_star if v == "optimal" else float(v))
    vals.append(omega_i_star)
    out: list[float] = []
    for v in vals:
        v = _checks.non_negative("omega_i", v, AnalysisError)
        if not any(abs(v - u) <= 1e-12 * max(1.0, abs(u)) for u in out):
            out.append(v)
    return out


def _frf_band(omega0: float, cycles: int, signal: str, omega_r: float, duration: float) -> tuple[float, float]:
    if signal == "burst":
        half = 2.5 * omega0 / cycles  # inside the burst's main lobe (first nulls at +-3 omega0 / N)
    else:
        half = max(20.0 * 2 * math.pi / duration, 0.05 * omega0)
    if signal == "burst":
        return max(omega0 - half, 1e-6), omega0 + half
    return max(min(omega0, omega_r) - half, 1e-6), max(omega0, omega_r) + half


def run_experiment(model, *, omega_i: Sequence[float] = (), duration: float | None = None,
                   dt: float | None = None, n_modes: int | None = None, animate: bool = True,
                   max_frames: int = 3000, frames_per_cycle: int = 16, engine: str = "auto",
                   progress: bool | None = None) -> RunResult:
    """Run the experiment a model file describes.

    Parameters
    ----------
    model : Model
        From :func:`febeam.modelfile.load_model` (calibrated and damped); it
        must have an ``[experiment]`` table.
    omega_i : sequence of float
        Further decay exponents [rad/s] beyond the file's; omega_i = 0 and
        omega_i* of the target mode are always run.
    duration : float, optional
        Record length [s] (default: the file's).
    dt : float, optional
        Sampling interval [s] (default: the file's).
    n_modes : int, optional
        Modes and poles to report (default: up to 6).
    animate : bool
        Keep the nodal deflection at animation frames.
    max_frames : int
        Most animation frames.
    frames_per_cycle : int
        Animation frames per period of omega0.
    engine : {"auto", "modal"}
        ``"auto"``: :func:`febeam.transient.simulate` when available, else the
        exact modal solution; ``"modal"``: always the latter.
    progress : bool, optional
        Show a progress bar (default: when stderr is a terminal).

    Returns
    -------
    RunResult

    Notes
    -----
    For each omega_i the applied load is F(t) = e^(-omega_i t) f(t), with f
    the burst :math:`F_0 \\sin(\\omega_0 t/N)\\sin(\\omega_0 t)` on
    :math:`0 \\le t \\le N\\pi/\\omega_0` (eq. expt_force) or the sine
    :math:`F_0\\sin\\omega_0 t` (eq. 3-1); the FRF is
    :math:`H = Z(\\omega)/F(\\omega)` of the target signals (eq. 4-4 read as
    :math:`|Z/F_a|`) and Q_eff = omega_p / delta_omega (eq. 2-5), read on
    the target mode's peak.
    """
    from . import qeff as qeff_mod
    from . import spectral

    exp = getattr(model, "experiment", None)
    if exp is None:
        raise AnalysisError(f"model {model.name!r} has no [experiment] table: nothing to run")
    _checks.one_of("engine", engine, ("auto", "modal"), AnalysisError)
    system = model.system
    duration = exp.duration if duration is None else _checks.positive("duration", duration, AnalysisError)
    dt = exp.dt if dt is None else _checks.positive("dt", dt, AnalysisError)
    if dt >= duration:
        raise AnalysisError(f"dt must be smaller than duration = {duration} s, got {dt}")
    if dt * exp.omega0 > math.pi / 4:
        raise AnalysisError(f"dt = {dt} s gives only {2 * math.pi / (dt * exp.omega0):.3g} samples per period of "
                            f"omega0 = {exp.omega0} rad/s; use dt <= {math.pi / 4 / exp.omega0:.3g} s")
    k_modes = min(system.n_dof, 6) if n_modes is None else _checks.count("n_modes", n_modes, 1, AnalysisError)
    k_modes = min(k_modes, system.n_dof)
    modal = modes(system, k_modes)
    pol = poles(system, k_modes)
    j = exp.target_mode
    if not 1 <= j <= pol.n_modes:
        raise AnalysisError(f"target_mode must be in 1..{pol.n_modes}, got {j}")
    wi_star = float(pol.omega_i[j - 1])
    wr_star = float(pol.omega_r[j - 1])
    omegas = _resolve_omega_i(exp.omega_i, wi_star, omega_i)
    if max(omegas) * duration > 700:
        raise AnalysisError(f"omega_i * duration = {max(omegas) * duration:.4g} overflows e^(omega_i t); "
                            f"shorten the record to <= {700 / max(omegas):.4g} s")

    t = np.arange(int(round(duration / dt)) + 1) * dt
    if exp.excitation == "base":
        b = -(system.M @ system.base_influence)
        where, load_pos = "base (supports)", 0.0
        load_unit = "m/s^2"
    else:
        at = exp.position if exp.position is not None else exp.dof
        b, load_pos, where = _point_vector(system, at)
        load_unit = "N"
    c_out, out_pos, out_name = _point_vector(system, exp.output)
    frame_index = None
    c_frames = None
    if animate:
        stride = max(1, int(round(2 * math.pi / exp.omega0 / frames_per_cycle / dt)))
        frame_index = np.arange(0, len(t), stride)[:max_frames]
        if system.mesh is not None:
            idx = system.mesh.dof_map[:, 0]
            c_frames = np.zeros((len(idx), system.n_dof))
            held = idx >= 0
            c_frames[np.flatnonzero(held), idx[held]] = 1.0
        else:
            c_frames = np.eye(system.n_dof)
    lo, hi = _frf_band(exp.omega0, exp.cycles, exp.signal, wr_star, duration)
    hi = min(hi, 0.9 * math.pi / dt)
    step = 2 * math.pi / duration / 16
    n_freq = int(min(max(round((hi - lo) / step) + 1, 401), 20001))
    omega_grid = np.linspace(lo, hi, n_freq)
    search = (max(lo, wr_star - 0.5 * (wr_star - lo)), min(hi, wr_star + 0.5 * (hi - wr_star)))

    notes: list[str] = []
    if not lo < wr_star < hi:
        notes.append(f"the target mode's omega_r* = {wr_star:.5g} rad/s lies outside the burst's band "
                     f"{lo:.5g}..{hi:.5g} rad/s: move omega0 closer to it")
    f_target = _signal_values(exp.signal, t, exp.amplitude, exp.omega0, exp.cycles)
    sims = []
    basis = state_modes(system)
    for wi in track(omegas, desc="simulate", show=progress):
        z, frames = modal_response(system, b, t, f_target, c_out, shift=wi, c_frames=c_frames,
                                   frame_index=frame_index, basis=basis)
        decay = np.exp(-wi * t)
        x = decay * z
        load = decay * f_target
        w_frames = None if frames is None else frames * decay[frame_index][:, None]
        H = spectral.frf(t, load, x, wi, omega=omega_grid)
        note = ""
        q = None
        if exp.signal == "burst":
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                try:
                    q = qeff_mod.qeff(H, search=search)
                except AnalysisError as exc:
                    note = str(exc)
            for w in caught:
                note = note or str(w.message)
        else:
            note = ("continuous drive at one omega0: its spectrum is a single line, so one record gives no "
                    "Q_eff; sweep omega0 (`febeam sweep`)")
        if note:
            notes.append(f"omega_i = {wi:g} rad/s: {note}")
        sims.append(Simulation(omega_i=wi, t=t, x=x, load=load, z=z, f=f_target, w_frames=w_frames,
                               frame_index=frame_index, omega=H.omega, H=H.H, qeff=q, qeff_note=note,
                               engine="modal-exact"))
    excitation = {
        "kind": exp.excitation, "where": where, "load_position": load_pos, "load_unit": load_unit,
        "signal": exp.signal, "omega0": exp.omega0, "cycles": exp.cycles, "amplitude": exp.amplitude,
        "duration": duration, "dt": dt, "output": out_name, "output_position": out_pos,
    }
    return RunResult(model_name=model.name, system=system, modal=modal, poles=pol, target_mode=j,
                     omega_i_star=wi_star, omega_r_star=wr_star, simulations=tuple(sims), excitation=excitation,
                     band=(float(lo), float(hi)), notes=tuple(notes))
