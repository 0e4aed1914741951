"""The model file's experiment, run end to end: ``febeam run`` as a function.

:func:`run_experiment` takes a loaded :class:`~febeam.modelfile.Model`,
computes its modes and complex poles, simulates the file's tone-burst (or
complex-frequency) test at omega_i = 0, at omega_i* of the target mode and at
any further decay exponent asked for, and estimates Q_eff of each from the
target signals z = e^(omega_i t) x and f = e^(omega_i t) F (section 2.2, eqs.
4-2 to 4-4).  It returns one immutable :class:`RunResult`; writing files and
drawing are the CLI's and :mod:`febeam.viz`'s business.

The transient responses come from :func:`febeam.transient.simulate` (exact
modal superposition, integrated in the z frame of the transformed equation)
over modes solved once per run.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from .. import _checks
from ..errors import AnalysisError
from ..excitation.signals import ComplexFrequency, Signal, T, ToneBurst
from ..frequency.theory import outgrown
from ..modal import ModalResult, PoleResult, modes, poles
from ..model.location import Location, locate
from ..model.modelfile import SIGNALS
from ..model.system import LinearSystem
from ..numerics.exponential import UNDERFLOW_RATIO, exp_scaled, underflow_time
from ..numerics.timegrid import check_sampling
from ..progress import track
from ..model.points import MAX_DISPLAY_POINTS, display_points, node_dofs, node_positions
from ..transient import BaseExcitation, ExactModal, Output, PointForce, TransientResult, modal_basis, simulate, time_grid
from ..transient.base import Problem
from ..transient.modal import _take, dof_displacement
from ..numerics.timegrid import as_grid
from ..excitation.signals import T_inverse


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
        Response at the output [m] (underflowed to 0 after ``x_underflow_time``).
    load : ndarray, shape (n_t,)
        Applied excitation F(t) = e^(-omega_i t) f(t) [N] (or [m/s^2] for base excitation).
    z : ndarray, shape (n_t,)
        Target response e^(omega_i t) x(t) [m], computed in the z frame (no
        amplification of round-off).
    f : ndarray, shape (n_t,)
        Target excitation f(t).
    w_frames : ndarray, shape (n_frames, n_points) or None
        Deflection at the display points ``frame_x`` at the times ``t[frame_index]`` [m], for
        animation (exact at those points).
    frame_index : ndarray of int, shape (n_frames,) or None
    frame_x : ndarray, shape (n_points,) or None
        Positions [m] of the columns of ``w_frames``: the points of
        :func:`febeam.model.points.node_positions` numbered ``frame_points`` (every one of them up to
        :data:`febeam.model.points.MAX_DISPLAY_POINTS`, else every k-th with both ends; the run's
        notes say so).
    frame_points : ndarray of int, shape (n_points,) or None
        Indices of the columns of ``w_frames`` among the points of ``node_positions``.
    omega : ndarray, shape (n_freq,)
        Frequencies of the FRF [rad/s].
    H : ndarray, complex, shape (n_freq,)
        FRF Z(omega)/F(omega) of the target signals [m/N].
    qeff : QeffResult or None
        Q_eff of the target mode's peak; None when it could not be estimated.
        When another mode grows in z faster than the target mode
        (:func:`febeam.frequency.theory.outgrown`), it is read from the target
        mode alone (modal filter, or a band-pass of x under general damping), not
        from ``H``; the run's notes say so.  ``resolved=False`` (and a note)
        when it is at the finite-record bound of the record
        (:func:`febeam.frequency.theory.record_limit`, burst).
    qeff_note : str
        Why Q_eff is missing or unreliable ("" when fine).
    transient : TransientResult
        The z-frame simulation the response comes from (its output
        ``"response"`` is ``z``; method, parameters and cost counters).
    x_underflow_time : float or None
        Time [s] after which e^(-omega_i t) < 1e-300: from about there ``x``,
        ``load`` and ``w_frames`` hold their underflowed values (0, or
        subnormal numbers) while ``z``, ``f`` and ``H`` stay exact; None when
        the record ends before.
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
    transient: TransientResult
    x_underflow_time: float | None = None
    frame_x: np.ndarray | None = None
    frame_points: np.ndarray | None = None

    @property
    def q_eff(self) -> float | None:
        """Q_eff [-] or None."""
        return None if self.qeff is None else float(self.qeff.q_eff)

    def __repr__(self) -> str:
        q = "n/a" if self.qeff is None else f"{self.q_eff:.5g}"
        return (f"Simulation(omega_i={self.omega_i:.5g} rad/s, {len(self.t)} samples, Q_eff={q}, "
                f"method={self.transient.method!r})")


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
    load : PointForce or BaseExcitation
        The target excitation f(t) (no decay) where it acts; at omega_i the
        applied load is ``T(load.signal, omega_i)`` at the same place.
    output : Location
        Where the response x is read.
    duration : float
        Record length [s].
    dt : float
        Sampling interval [s].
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
    load: PointForce | BaseExcitation
    output: Location
    duration: float
    dt: float
    band: tuple[float, float]
    notes: tuple[str, ...] = field(default=())

    @property
    def signal(self) -> Signal:
        """The target excitation f(t) [N] (or [m/s^2] for base excitation)."""
        return self.load.signal

    @property
    def load_at(self) -> Location | None:
        """Where the force acts; None under base excitation."""
        return self.load.location(self.system) if isinstance(self.load, PointForce) else None

    @property
    def load_unit(self) -> str:
        """Unit of the load: ``"N"``, or ``"m/s^2"`` for base excitation."""
        return "N" if isinstance(self.load, PointForce) else "m/s^2"

    @property
    def load_vector(self) -> np.ndarray:
        """Spatial load vector b (n_dof,) of the excitation: f(t) b is the load [N] (``-M r`` for the base)."""
        return self.load.resolve(self.system)[0]

    @property
    def excitation(self) -> dict:
        """What was applied, as plain values (for JSON): kind, where, load_position, load_unit, signal, omega0
        [rad/s], cycles, amplitude, duration [s], dt [s], output, output_position."""
        at = self.load_at
        sig = self.signal
        return {
            "kind": "force" if at is not None else "base",
            "where": "base (supports)" if at is None else at.description,
            "load_position": 0.0 if at is None else at.coordinate, "load_unit": self.load_unit,
            "signal": signal_kind(sig), "omega0": sig.omega0, "cycles": getattr(sig, "cycles", None),
            "amplitude": sig.amplitude, "duration": self.duration, "dt": self.dt,
            "output": self.output.description, "output_position": self.output.coordinate,
        }

    @property
    def reference(self) -> Simulation | None:
        """The omega_i = 0 simulation."""
        return next((s for s in self.simulations if s.omega_i == 0.0), None)

    @property
    def target(self) -> Simulation:
        """The simulation at omega_i* of the target mode."""
        return min(self.simulations, key=lambda s: abs(s.omega_i - self.omega_i_star))

    def ratio(self, sim: Simulation) -> float | None:
        """Q_eff of ``sim`` over Q_eff at omega_i = 0."""
        ref = self.reference
        if ref is None or ref.q_eff is None or sim.q_eff is None:
            return None
        return sim.q_eff / ref.q_eff

    def table(self) -> list[dict]:
        """Rows (omega_i, Q_eff, ratio, omega_p, bandwidth, note, x_underflow_time) of the summary table."""
        rows = []
        for s in self.simulations:
            q = s.qeff
            rows.append({
                "omega_i": s.omega_i, "q_eff": s.q_eff, "ratio": self.ratio(s),
                "omega_peak": None if q is None else float(q.omega_peak),
                "bandwidth": None if q is None else float(q.bandwidth),
                "resolved": None if q is None else bool(q.resolved), "note": s.qeff_note,
                "x_underflow_time": s.x_underflow_time,
            })
        return rows

    def __repr__(self) -> str:
        qs = ", ".join(f"{s.omega_i:.4g}: {'n/a' if s.q_eff is None else format(s.q_eff, '.4g')}"
                       for s in self.simulations)
        return (f"RunResult({self.model_name!r}, target mode {self.target_mode}, "
                f"omega_i*={self.omega_i_star:.4g} rad/s, Q_eff by omega_i {{{qs}}})")


# ------------------------------------------------------------ signal and omega_i
def drive_signal(kind: str, amplitude: float, omega0: float, cycles: int, omega_i: float = 0.0) -> Signal:
    """The model file's drive as a signal: a tone burst (eq. expt_force) or a complex-frequency sine (eq. 3-1).

    Parameters
    ----------
    kind : {"burst", "cf"}
        ``"burst"``: :math:`F_0 e^{-\\omega_i t}\\sin(\\omega_0 t/N)\\sin(\\omega_0 t)` on
        :math:`0 \\le t \\le N\\pi/\\omega_0`; ``"cf"``: :math:`F_0 e^{-\\omega_i t}\\sin\\omega_0 t`.
    amplitude : float
        F0 [N] (or [m/s^2] for base excitation).
    omega0 : float
        Driving (centre) frequency [rad/s].
    cycles : int
        Burst cycles N (unused by ``"cf"``).
    omega_i : float
        Decay exponent [rad/s]; 0 gives the target excitation f(t).

    Returns
    -------
    Signal
    """
    _checks.one_of("signal", kind, SIGNALS, AnalysisError)
    if kind == "burst":
        return ToneBurst(amplitude, omega0, cycles, omega_i)
    return ComplexFrequency(amplitude, omega0, omega_i)


def signal_kind(signal: Signal) -> str:
    """``"burst"`` for a :class:`ToneBurst`, ``"cf"`` otherwise (the inverse of :func:`drive_signal`)."""
    return "burst" if isinstance(signal, ToneBurst) else "cf"


def resolve_omega_i(value, system: LinearSystem, target_mode: int = 1, *,
                    pole_result: PoleResult | None = None) -> float:
    """A decay exponent [rad/s] from a number or ``"optimal"`` (omega_i* of ``target_mode``, eq. 2-8).

    Parameters
    ----------
    value : float or "optimal"
        The decay exponent [rad/s], or ``"optimal"``.
    system : LinearSystem
        The damped system whose pole gives omega_i*.
    target_mode : int
        1-based mode of omega_i*.
    pole_result : PoleResult, optional
        Poles of ``system`` already computed (solved here only when missing and needed).

    Returns
    -------
    float
        omega_i [rad/s].
    """
    if isinstance(value, str) and value == "optimal":
        target_mode = _checks.count("target_mode", target_mode, 1, AnalysisError)
        pol = pole_result if pole_result is not None else poles(system, min(target_mode, system.n_dof))
        if target_mode > pol.n_modes:
            raise AnalysisError(f"target_mode must be in 1..{pol.n_modes}, got {target_mode}")
        return float(pol.omega_i[target_mode - 1])
    return _checks.finite("omega_i", value, AnalysisError)


# ----------------------------------------------------------------- running
def _omega_i_list(spec: Sequence, extra: Sequence, system: LinearSystem, target_mode: int,
                  pol: PoleResult) -> list[float]:
    """0, the file's and the caller's decay exponents, and omega_i*, without repeats [rad/s]."""
    star = resolve_omega_i("optimal", system, target_mode, pole_result=pol)
    out: list[float] = []
    for v in [0.0, *spec, *extra, star]:
        v = _checks.non_negative("omega_i", resolve_omega_i(v, system, target_mode, pole_result=pol), AnalysisError)
        if not any(abs(v - u) <= 1e-12 * max(1.0, abs(u)) for u in out):
            out.append(v)
    return out


def _frf_band(signal: Signal, omega_r: float, duration: float) -> tuple[float, float]:
    omega0 = signal.omega0
    if isinstance(signal, ToneBurst):
        half = 2.5 * omega0 / signal.cycles  # inside the burst's main lobe (first nulls at +-3 omega0 / N)
        return max(omega0 - half, 1e-6), omega0 + half
    half = max(20.0 * 2 * math.pi / duration, 0.05 * omega0)
    return max(min(omega0, omega_r) - half, 1e-6), max(omega0, omega_r) + half


@dataclass(frozen=True, eq=False)
class _Plan:
    """What to simulate, decided before any simulation: the modes, the grid, the load, the outputs."""

    modal: ModalResult
    basis: ModalResult
    poles: PoleResult
    target_mode: int
    omegas: list[float]
    duration: float
    dt: float
    t: np.ndarray
    load: PointForce | BaseExcitation
    output: Location
    frame_index: np.ndarray | None
    frame_points: np.ndarray | None  # indices among node_positions of the animated points (None: no frames)
    omega_grid: np.ndarray
    search: tuple[float, float]
    band: tuple[float, float]
    notes: tuple[str, ...]
    integrator: ExactModal
    isolation: ExactModal | None = None
    isolation_band: tuple[float, float] | None = None


def _isolation(basis: ModalResult, j: int, proportional: bool) -> tuple[ExactModal | None, tuple[float, float]]:
    """The modal filter of mode ``j`` and the band half-way to its neighbours [rad/s].

    With proportional damping the target mode's own contribution comes from the exact modal integrator
    over that mode alone (no static correction): a modal filter, exact in simulation.  A general C
    couples the modes, so None: x and F are band-passed before the transform instead
    (:func:`febeam.frequency.qeff.band_passed`).
    """
    w = basis.omega
    k = j - 1
    lo = 0.5 * (w[k - 1] + w[k]) if k > 0 else 0.5 * w[k]
    hi = 0.5 * (w[k] + w[k + 1]) if k + 1 < w.size else 1.5 * w[k]
    if proportional:
        return ExactModal(modes=basis, band=(float(lo), float(hi)), static_correction=False), (float(lo), float(hi))
    return None, (float(lo), float(hi))


def _experiment(model):
    """The model file's [experiment] table; refused when it has none."""
    exp = getattr(model, "experiment", None)
    if exp is None:
        raise AnalysisError(f"model {model.name!r} has no [experiment] table: nothing to run")
    return exp


def _record(exp, duration: float | None, dt: float | None) -> tuple[float, float]:
    duration = exp.duration if duration is None else _checks.positive("duration", duration, AnalysisError)
    dt = exp.dt if dt is None else _checks.positive("dt", dt, AnalysisError)
    if dt >= duration:
        raise AnalysisError(f"dt must be smaller than duration = {duration} s, got {dt}")
    check_sampling(dt, exp.omega0)
    return duration, dt


def _modes_and_poles(model, signal: Signal, n_modes: int | None) -> tuple[ModalResult, ModalResult, PoleResult]:
    """The modes solved once (the integrator's basis), the reported lowest ones, and their poles."""
    system = model.system
    k_modes = min(system.n_dof, 6) if n_modes is None else _checks.count("n_modes", n_modes, 1, AnalysisError)
    k_modes = min(k_modes, system.n_dof)
    basis = modal_basis(system, signal.omega_max)
    if basis.n_modes < k_modes:
        basis = modes(system, k_modes)
    if basis.n_rigid:
        raise AnalysisError(
            f"model {model.name!r} has {basis.n_rigid} rigid-body mode(s) (omega = 0: free or under-supported "
            "structure); `febeam run` simulates by exact modal superposition, which does not represent them. "
            "Support the structure in the model file's [beam] supports, or integrate step by step with "
            "`febeam simulate MODEL --method newmark`")
    modal = _take(basis, np.arange(k_modes)) if basis.n_modes > k_modes else basis
    return basis, modal, poles(system, k_modes, modal=modal)


def _plan(model, omega_i: Sequence, duration: float | None, dt: float | None, n_modes: int | None,
          animate: bool, max_frames: int, frames_per_cycle: int) -> _Plan:
    exp = _experiment(model)
    system = model.system
    duration, dt = _record(exp, duration, dt)
    f = drive_signal(exp.signal, exp.amplitude, exp.omega0, exp.cycles)
    if exp.excitation == "base":
        load = BaseExcitation(f)
    else:
        at = exp.position if exp.position is not None else exp.dof
        load = PointForce(f, at=locate(system, at, argument="position x" if exp.position is not None else "dof"))
    output = locate(system, exp.output, argument="output")
    basis, modal, pol = _modes_and_poles(model, f, n_modes)
    j = exp.target_mode
    if not 1 <= j <= pol.n_modes:
        raise AnalysisError(f"target_mode must be in 1..{pol.n_modes}, got {j}")
    wr_star = float(pol.omega_r[j - 1])
    omegas = _omega_i_list(exp.omega_i, omega_i, system, j, pol)
    t = time_grid(duration, dt)
    frame_index, frame_points = None, None
    notes = []
    if animate:
        stride = max(1, int(round(2 * math.pi / exp.omega0 / frames_per_cycle / dt)))
        frame_index = np.arange(0, len(t), stride)[:max_frames]
        if len(frame_index) >= 2:
            n_points = len(node_positions(system))
            frame_points = display_points(n_points)
            if len(frame_points) < n_points:
                notes.append(f"the animation shows {len(frame_points)} of the {n_points} nodes (every "
                             f"{int(frame_points[1])}-th node and both ends, at most {MAX_DISPLAY_POINTS} points); "
                             "the deflection at those nodes is exact")
        else:
            frame_index = None
    lo, hi = _frf_band(f, wr_star, duration)
    hi = min(hi, 0.9 * math.pi / dt)
    step = 2 * math.pi / duration / 16
    n_freq = int(min(max(round((hi - lo) / step) + 1, 401), 20001))
    if not lo < wr_star < hi:
        notes.append(f"the target mode's omega_r* = {wr_star:.5g} rad/s lies outside the burst's band "
                     f"{lo:.5g}..{hi:.5g} rad/s: move omega0 closer to it")
    proportional = system.C is None or system.damping is not None
    isolation, isolation_band = _isolation(basis, j, proportional)
    return _Plan(modal=modal, basis=basis, poles=pol, target_mode=j, omegas=omegas, duration=duration, dt=dt, t=t, load=load, output=output,
                 frame_index=frame_index, frame_points=frame_points, omega_grid=np.linspace(lo, hi, n_freq),
                 search=(max(lo, wr_star - 0.5 * (wr_star - lo)), min(hi, wr_star + 0.5 * (hi - wr_star))),
                 band=(float(lo), float(hi)), notes=tuple(notes),
                 # proportional damping: the modes solved once; a general C: the integrator's complex modes
                 integrator=ExactModal(modes=basis if proportional else None),
                 isolation=isolation, isolation_band=isolation_band)


def _decayed(load: PointForce | BaseExcitation, omega_i: float) -> PointForce | BaseExcitation:
    """The applied load F(t) = e^(-omega_i t) f(t) at the place of ``load``."""
    return replace(load, signal=T(load.signal, omega_i))


def _qeff(H, search, signal: Signal):
    """Q_eff of the target peak and a note ("" when fine), checked against the bound of H's record."""
    from ..frequency import qeff as qeff_mod

    if not isinstance(signal, ToneBurst):
        return None, ("continuous drive at one omega0: its spectrum is a single line, so one record gives no "
                      "Q_eff; sweep omega0 (`febeam sweep`)")
    note, q = "", None
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            q = qeff_mod.qeff(H, search=search)
        except AnalysisError as exc:
            note = str(exc)
    for w in caught:
        note = note or str(w.message)
    return q, note


def frame_deflection(system: LinearSystem, load: PointForce | BaseExcitation, tf: np.ndarray,
                     points: np.ndarray, integrator: ExactModal, omega_i: float = 0.0) -> np.ndarray:
    """Deflection x at some points of :func:`febeam.model.points.node_positions` at the times ``tf`` [m].

    Parameters
    ----------
    system : LinearSystem
        The system.
    load : PointForce or BaseExcitation
        The applied load F(t) (already decayed by ``omega_i``).
    tf : ndarray, shape (n_frames,)
        Uniform frame times [s].
    points : ndarray of int, shape (n_points,)
        Indices among the node positions (a support's node reads 0).
    integrator : ExactModal
        The exact modal integrator (its modes).
    omega_i : float
        Decay exponent [rad/s]: integrated as z = e^(omega_i t) x in the shifted frame, then undone.

    Returns
    -------
    ndarray, shape (n_frames, n_points)

    Notes
    -----
    The same modal superposition as :func:`febeam.transient.simulate` with one displacement output
    per node, formed from the modal coordinates and the shapes' rows at the nodes' DOFs
    (:func:`febeam.transient.modal.dof_displacement`): no dense per-node vector, no ``lfilter``.
    Recorded on the frame grid itself: the exact integrator has no step-size error.
    """
    n = system.n_dof
    b, g = load.resolve(system)
    sig = T_inverse(g, omega_i) if omega_i else g
    none = np.zeros((0, n))
    problem = Problem(system=system, t=as_grid(tf), B=b[:, None], signals=(sig,), G=None, x0=np.zeros(n),
                      v0=np.zeros(n), Cd=none, Cv=none, Ca=none, shift=omega_i, progress_desc="frames")
    dofs = node_dofs(system)[np.asarray(points)]
    held = dofs >= 0
    w = np.zeros((len(tf), len(dofs)))
    if held.any():
        w[:, held] = dof_displacement(integrator, problem, dofs[held])[0]
    return exp_scaled(tf, w, omega_i, sign=-1)


def _frames(system: LinearSystem, plan: _Plan, load, wi: float) -> np.ndarray:
    """Deflection at the display points at the frame times [m], shape (n_frames, n_points), over the same modes."""
    return frame_deflection(system, load, plan.t[plan.frame_index], plan.frame_points, plan.integrator, wi)


def _isolated_frf(system: LinearSystem, plan: _Plan, load, wi: float, x: np.ndarray, applied: np.ndarray):
    """FRF of the target mode alone and how it was isolated: the modal filter, or a band-pass of x and F."""
    from ..frequency import spectral
    from ..frequency.qeff import band_passed

    lo, hi = plan.isolation_band
    if plan.isolation is not None:
        res = simulate(system, load, plan.t, method=plan.isolation, outputs=[Output(plan.output, name="response")],
                       shift=wi, progress=f"omega_i = {wi:g}, mode {plan.target_mode}")
        return (spectral.frf(plan.t, plan.load.signal(plan.t), res["response"], 0.0, omega=plan.omega_grid),
                f"a modal filter (its own contribution, exact modal integration over the modes in {lo:.5g}..{hi:.5g} "
                "rad/s)")
    t, F, xb = band_passed(plan.t, applied, x, (lo, min(hi, 0.9 * math.pi / plan.dt)), wi)
    return (spectral.frf(t, F, xb, wi, omega=plan.omega_grid),
            f"a zero-phase band-pass of x and F, {lo:.5g}..{hi:.5g} rad/s, before the transform, on the first "
            f"{t[-1] - t[0]:.4g} s of the record (general damping: no modal filter)")


def _simulate_one(system: LinearSystem, plan: _Plan, wi: float) -> tuple[Simulation, list[str]]:
    """One simulated test at decay exponent ``wi``: the response on the record, the frames on their grid."""
    from ..frequency import spectral

    t = plan.t
    load = _decayed(plan.load, wi)
    with np.errstate(over="ignore", invalid="ignore"):  # an overflow is refused just below, by name
        res = simulate(system, load, t, method=plan.integrator, outputs=[Output(plan.output, name="response")],
                       shift=wi, progress=f"omega_i = {wi:g}")
    z = res["response"]
    if not np.all(np.isfinite(z)):
        t_bad = float(t[np.flatnonzero(~np.isfinite(z))[0]])
        raise AnalysisError(f"omega_i = {wi:g} rad/s: the target response z = e^(omega_i t) x overflows double "
                            f"precision at t = {t_bad:.4g} s of the {t[-1]:g} s record (it grows as "
                            "e^((omega_i - omega_i*) t)); use a smaller --omega-i or a shorter --duration")
    x = exp_scaled(t, z, wi, sign=-1)  # x and F underflow to 0 on long records; z and f do not
    animated = plan.frame_points is not None
    w_frames = _frames(system, plan, load, wi) if animated else None
    f_target = plan.load.signal(t)
    # H = Z / F of the target signals, straight from the z frame (omega_i = 0: nothing to undo).
    H = spectral.frf(t, f_target, z, 0.0, omega=plan.omega_grid)
    notes = []
    j = plan.target_mode
    H_q = H
    if isinstance(plan.load.signal, ToneBurst) and outgrown(plan.poles.omega_i, j, wi):  # a burst's Q_eff only
        grown = [str(k + 1) for k, d in enumerate(plan.poles.omega_i) if d < min(wi, plan.poles.omega_i[j - 1])]
        try:
            H_q, how = _isolated_frf(system, plan, load, wi, x, res.load)
            notes.append(f"omega_i = {wi:g} rad/s: mode(s) {', '.join(grown)} grow in z faster than mode {j} "
                         f"(their leakage can bury its peak); Q_eff is read from mode {j} isolated by {how}")
        except AnalysisError as exc:
            notes.append(f"omega_i = {wi:g} rad/s: mode(s) {', '.join(grown)} grow in z faster than mode {j}, which "
                         f"could not be isolated ({exc}); Q_eff is read from the whole response")
    q, note = _qeff(H_q, plan.search, plan.load.signal)
    notes += [f"omega_i = {wi:g} rad/s: {note}"] if note else []
    t_under = underflow_time(t, wi)
    if t_under is not None:
        notes.append(f"omega_i = {wi:g} rad/s: the physical x = e^(-omega_i t) z and F = e^(-omega_i t) f fall "
                     f"below {UNDERFLOW_RATIO:.0e} of the target signals after t = {t_under:.4g} s and are "
                     "stored as their underflowed values (0) from about there; z, f, H and Q_eff are computed "
                     "in the z frame and are not affected")
    sim = Simulation(omega_i=wi, t=t, x=x, load=res.load, z=z, f=f_target, w_frames=w_frames,
                     frame_index=plan.frame_index if animated else None, omega=H.omega, H=H.H, qeff=q,
                     qeff_note=note, transient=res, x_underflow_time=t_under,
                     frame_x=node_positions(system)[plan.frame_points] if animated else None,
                     frame_points=plan.frame_points if animated else None)
    return sim, notes


def run_size(model, *, omega_i: Sequence[float] = (), duration: float | None = None,
             dt: float | None = None) -> tuple[int, int]:
    """How large :func:`run_experiment` with these arguments is, without running it.

    Parameters
    ----------
    model, omega_i, duration, dt
        As for :func:`run_experiment`.

    Returns
    -------
    n_samples : int
        Samples of the record.
    n_runs : int
        Most simulations it runs: omega_i = 0, the file's and the further decay exponents without
        repeats, and omega_i* (which may equal one of them).

    Raises
    ------
    AnalysisError
        As :func:`run_experiment` for a model without an ``[experiment]`` table or a record it refuses.
    """
    exp = _experiment(model)
    duration, dt = _record(exp, duration, dt)
    given = [0.0, *exp.omega_i, *omega_i]  # as _omega_i_list takes them, omega_i* ("optimal") added once
    numbers = {float(v) for v in given if isinstance(v, (int, float))}
    named = {v for v in given if not isinstance(v, (int, float)) and v != "optimal"}
    return len(time_grid(duration, dt)), len(numbers) + len(named) + 1


def run_experiment(model, *, omega_i: Sequence[float] = (), duration: float | None = None,
                   dt: float | None = None, n_modes: int | None = None, animate: bool = True,
                   max_frames: int = 3000, frames_per_cycle: int = 16, progress: bool | None = None) -> RunResult:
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
    progress : bool, optional
        Show a progress bar (default: when stderr is a terminal).

    Returns
    -------
    RunResult

    Notes
    -----
    A pipeline: plan (modes solved once, poles from them, the omega_i list,
    the time grid, the load and output locations), then per omega_i one
    simulation of the response on the record and, for the animation, one of
    the node deflections on the frame grid, both over the modes solved once;
    then the result.  For each omega_i the applied load is
    F(t) = e^(-omega_i t) f(t), with f the burst
    :math:`F_0 \\sin(\\omega_0 t/N)\\sin(\\omega_0 t)` on
    :math:`0 \\le t \\le N\\pi/\\omega_0` (eq. expt_force) or the sine
    :math:`F_0\\sin\\omega_0 t` (eq. 3-1).  The response is computed by
    :func:`febeam.transient.simulate` with the exact modal integrator in the
    transformed frame of section 2.2 (``shift = omega_i``),

    .. math:: M\\ddot z + (C - 2\\omega_i M)\\dot z + (K - \\omega_i C + \\omega_i^2 M) z = f(t),

    so that the target response z = e^(omega_i t) x comes out directly (no
    product of a huge exponential and a tiny response) and x = e^(-omega_i t) z.
    The FRF is :math:`H = Z(\\omega)/F(\\omega)` of the target signals z and f
    (eqs. 4-2 to 4-4, eq. 4-4 read as :math:`|Z/F_a|`), and
    Q_eff = omega_p / delta_omega (eq. 2-5), read on the target mode's peak.
    """
    plan = _plan(model, omega_i, duration, dt, n_modes, animate, max_frames, frames_per_cycle)
    system = model.system
    sims, notes = [], list(plan.notes)
    for wi in track(plan.omegas, desc="simulate", show=progress):
        sim, sim_notes = _simulate_one(system, plan, wi)
        sims.append(sim)
        notes += sim_notes
    j = plan.target_mode
    return RunResult(model_name=model.name, system=system, modal=plan.modal, poles=plan.poles, target_mode=j,
                     omega_i_star=float(plan.poles.omega_i[j - 1]), omega_r_star=float(plan.poles.omega_r[j - 1]),
                     simulations=tuple(sims), load=plan.load, output=plan.output, duration=plan.duration,
                     dt=plan.dt, band=plan.band, notes=tuple(notes))
