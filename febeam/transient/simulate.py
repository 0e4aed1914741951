"""``simulate``: the public entry point of transient analysis."""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any

import numpy as np

from .. import _checks, budget
from ..errors import AnalysisError
from ..excitation.signals import Sampled, Signal, T_inverse
from ..model.system import LinearSystem
from ..numerics.exponential import exp_scaled
from ..numerics.timegrid import MAX_SAMPLES, UniformGrid, as_grid
from .base import Integrator, Problem
from .direct import CentralDifference, GeneralizedAlpha, HHT, Newmark
from .loads import BaseExcitation, NodalLoad, PointForce
from .modal import ExactModal
from .outputs import Output, as_output
from .result import TransientResult

#: Method name -> integrator class.
METHODS: dict[str, type[Integrator]] = {
    "exact": ExactModal,
    "newmark": Newmark,
    "hht": HHT,
    "generalized-alpha": GeneralizedAlpha,
    "central-difference": CentralDifference,
}


#: Arrays of the grid's length a simulation holds at least (t, the load, one response, the integrator's work).
GRID_ARRAYS = 4


def time_grid(duration: float, dt: float, *, lazy: bool = False) -> np.ndarray | UniformGrid:
    """Uniform grid ``0, dt, ..., duration`` [s] (the last point within dt/1e6 of ``duration``).

    Parameters
    ----------
    duration : float
        Record length [s], at least one step.
    dt : float
        Step [s].
    lazy : bool
        Return a :class:`~febeam.numerics.timegrid.UniformGrid` (the same times, none of them
        held) instead of the array: :func:`simulate` then never holds a full-length array with the
        exact method, whose memory is that of the returned samples (see ``decimate``).

    Returns
    -------
    ndarray, shape (n_t,), or UniformGrid
    """
    duration = _checks.positive("duration", duration, AnalysisError)
    dt = _checks.positive("dt", dt, AnalysisError)
    steps = np.floor(duration / dt * (1 + 1e-12) + 1e-9)
    if steps < 1:
        raise AnalysisError(f"duration ({duration:g} s) must be at least one step dt ({dt:g} s)")
    if steps + 1 > MAX_SAMPLES:  # beyond, sample numbers are not exact (and len() overflows)
        raise AnalysisError(f"duration / dt = {duration:g} s / {dt:g} s is {steps:.3g} steps; a record holds at "
                            f"most 2**53 = {MAX_SAMPLES:.3g} samples")
    if lazy:
        return UniformGrid(0.0, dt, int(steps) + 1)
    # the grid, the load and at least one response: refuse before numpy tries to allocate them
    budget.require_memory("duration / dt", f"{duration:g} s / {dt:g} s", GRID_ARRAYS * budget.FLOAT * (steps + 1),
                          f"{steps + 1:.3g} time samples")
    return np.arange(int(steps) + 1) * dt


def _as_method(method: str | Integrator) -> Integrator:
    if isinstance(method, Integrator):
        return method
    if isinstance(method, str):
        if method not in METHODS:
            raise AnalysisError(f"method must be one of {', '.join(repr(m) for m in METHODS)} "
                                f"or an Integrator instance, got {method!r}")
        return METHODS[method]()
    raise AnalysisError(f"method must be a name or an Integrator instance, got {method!r}")


def simulate(
    system: LinearSystem,
    loads: Any,
    t: Any,
    *,
    method: str | Integrator = "exact",
    outputs: Sequence[Any] = ("tip",),
    x0: Any = None,
    v0: Any = None,
    field: bool = False,
    shift: float = 0.0,
    decimate: int | None = None,
    progress: str = "simulate",
) -> TransientResult:
    """Transient response of a linear system to loads.

    Parameters
    ----------
    system : LinearSystem
        The system (beam or lumped).
    loads : PointForce, NodalLoad, BaseExcitation, or a sequence of them
        The excitation; at most one :class:`BaseExcitation`.
    t : array_like, shape (n_t,), or UniformGrid
        Uniform time grid [s] (see :func:`time_grid`; ``time_grid(..., lazy=True)``
        describes it without holding its samples).
    method : str or Integrator
        ``"exact"`` (default, modal superposition without discretisation
        error), ``"newmark"``, ``"hht"``, ``"generalized-alpha"``,
        ``"central-difference"``, or an instance such as
        ``Newmark(beta=0.3025, gamma=0.6)``.
    outputs : sequence of Output or location
        What to record; a bare ``"tip"``, DOF label or position [m] records
        the displacement there.  Default: the tip displacement.
    x0, v0 : array_like, shape (n_dof,), optional
        Initial displacement [m] and velocity [m/s] relative to the supports (default rest).
    field : bool
        Also return the displacement, velocity and acceleration of every DOF.
    shift : float
        Omega [rad/s]. When nonzero, integrate the transformed system of
        ``z = exp(Omega t) x`` directly (outputs then hold z, z', z''),
        which stays representable on long records where ``exp(Omega t)``
        overflows a product ``exp(Omega t) x(t)``.
    decimate : int, optional
        Return every ``decimate``-th sample only (times ``t[::decimate]``);
        the integration still steps at the grid's dt, so the returned samples
        are those of the full run.  The exact method then also holds only the
        returned samples in memory (24 bytes each for one load and one output,
        plus a fixed working set, when ``t`` is a lazy grid: no array of the
        grid's length is made).  Default: the integrator's own setting
        (``ExactModal(decimate=...)``), else 1.
    progress : str
        Label of the progress bar (drawn only on a terminal).

    Returns
    -------
    TransientResult

    Notes
    -----
    Physical frame:
    :math:`M\\ddot x + C\\dot x + Kx = f(t) = \\sum_j b_j g_j(t)`; under base
    excitation :math:`f = -M r\\, a_b(t)` in relative coordinates.
    Transformed frame (``shift`` = Omega, section 2.2 of the paper):

    .. math:: M\\ddot z + (C - 2\\Omega M)\\dot z + (K - \\Omega C + \\Omega^2 M) z
              = e^{\\Omega t} f(t), \\qquad z(0) = x(0),\\ \\dot z(0) = \\dot x(0) + \\Omega x(0).
    """
    if not isinstance(system, LinearSystem):
        raise AnalysisError(f"system must be a LinearSystem, got {type(system).__name__}")
    integrator = _as_method(method)
    grid = as_grid(t)
    every = getattr(integrator, "decimate", 1) if decimate is None else _checks.count("decimate", decimate, 1,
                                                                                         AnalysisError)
    if every > grid.n - 1:  # one returned sample: no record (and an int beyond C long overflows the kernels)
        raise AnalysisError(f"decimate must be at most the record's {grid.n - 1} steps (every decimate-th of its "
                            f"{grid.n} samples is returned, at least two), got {every}")
    exact = isinstance(integrator, ExactModal)
    if exact and integrator.decimate != every:
        integrator = dataclasses.replace(integrator, decimate=every)
    rows = (grid.n - 1) // every + 1
    # What will be held: the returned samples (times, loads, outputs, fields) and, for the step-by-step
    # methods, the grid, the sampled loads and their working arrays at every step.
    per_row = 2 + len(tuple(outputs)) + (3 * system.n_dof if field else 0)
    held = rows * per_row + (0 if exact else GRID_ARRAYS * grid.n)
    budget.require_memory("duration / dt", f"{grid.end - grid.t0:g} s / {grid.dt:g} s", budget.FLOAT * held,
                          f"{rows:.3g} returned samples" + ("" if exact else f" of {grid.n:.3g} time steps"))
    t_out = grid.times(0, None, every)
    shift = _checks.finite("shift", shift, AnalysisError)
    if isinstance(loads, (PointForce, NodalLoad, BaseExcitation)):
        loads = (loads,)
    loads = tuple(loads)
    if not loads:
        raise AnalysisError("loads must hold at least one load (PointForce, NodalLoad or BaseExcitation)")
    base = None
    cols, sigs, applied, names = [], [], [], []
    for ld in loads:
        if not isinstance(ld, (PointForce, NodalLoad, BaseExcitation)):
            raise AnalysisError(f"loads must be PointForce, NodalLoad or BaseExcitation, got {ld!r}")
        if isinstance(ld, BaseExcitation):
            if base is not None:
                raise AnalysisError("at most one BaseExcitation per simulation")
            base = ld
        b, g = ld.resolve(system)
        cols.append(b)
        sigs.append(g)
        applied.append(g if isinstance(ld, BaseExcitation) else ld.signal)
        names.append(repr(ld))
    B = np.column_stack(cols)
    if shift:
        sigs = [T_inverse(g, shift) for g in sigs]
    for g in sigs:  # an overflow at the grid's ends is refused before any work (the exact method checks
        g(np.array([grid.t0, grid.end]))  # every chunk it samples, the others sample every step below)
    if exact:  # sampled a chunk at a time where needed (the returned samples at least)
        t, G = grid, None
    else:
        t = grid.times()
        G = np.empty((len(t), len(sigs)))  # filled column by column: one sampled signal at a time in memory
        for j, g in enumerate(sigs):
            G[:, j] = g(t)
    n = system.n_dof

    def vec(v, name):
        if v is None:
            return np.zeros(n)
        v = np.array(v, dtype=float)
        if v.shape != (n,) or not np.all(np.isfinite(v)):
            raise AnalysisError(f"{name} must be a finite array of shape ({n},), got shape {v.shape}")
        return v

    x0, v0 = vec(x0, "x0"), vec(v0, "v0")
    outs = [as_output(o) for o in outputs]
    Cd, Cv, Ca, onames, base_add = [], [], [], [], []
    for o in outs:
        name, c, rb = o.resolve(system)
        if name in onames:
            raise AnalysisError(f"two outputs are named {name!r}; give one a name=")
        z = np.zeros(n)
        Cd.append(c if o.quantity == "displacement" else z)
        Cv.append(c if o.quantity == "velocity" else z)
        Ca.append(c if o.quantity == "acceleration" else z)
        onames.append(name)
        base_add.append((o.quantity, rb if o.frame == "absolute" else 0.0))
    problem = Problem(system=system, t=t, B=B, signals=tuple(sigs), G=G, x0=x0, v0=v0,
                      Cd=np.array(Cd).reshape(len(outs), n), Cv=np.array(Cv).reshape(len(outs), n),
                      Ca=np.array(Ca).reshape(len(outs), n), field=field, shift=shift, progress_desc=progress)
    sol = integrator.solve(problem)
    # The applied signals at the returned samples; in the physical frame they are the problem's own.
    applied = problem.samples(0, None, every) if not shift else np.column_stack([g(t_out) for g in applied])
    X, V, A = sol.X, sol.V, sol.A
    Y = np.asarray(sol.Y)
    if len(Y) != len(t_out):  # an integrator that returns every step: keep the asked-for ones
        Y, X, V, A = (None if a is None else a[::every] for a in (Y, X, V, A))
    if not Y.flags.writeable:
        Y = Y.copy()
    if base is not None and any(rb for _, rb in base_add):
        ub, vb, ab = base.motion(t_out - grid.t0)
        for k, (q, rb) in enumerate(base_add):
            if rb:
                m = {"displacement": ub, "velocity": vb, "acceleration": ab}[q]
                if shift:
                    # z_abs = e^{Omega t}(u + r u_b): derivatives of e^{Omega t} u_b by the product rule.
                    m = {"displacement": ub, "velocity": vb + shift * ub,
                         "acceleration": ab + 2 * shift * vb + shift * shift * ub}[q]
                Y[:, k] += rb * (exp_scaled(t_out, m, shift, name="shift") if shift else m)
    return TransientResult(
        t=t_out,
        outputs={nm: np.ascontiguousarray(Y[:, k]) for k, nm in enumerate(onames)},
        loads=np.ascontiguousarray(applied),
        load_names=tuple(names),
        method=integrator.name,
        parameters=integrator.parameters(),
        counters=dict(sol.counters),
        shift=shift,
        displacement=X,
        velocity=V,
        acceleration=A,
        dof_labels=system.dof_labels,
        system_name=system.name,
    )
