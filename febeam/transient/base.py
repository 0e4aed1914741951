"""The contract every time integrator fulfils, and the problem it is handed.

An integrator is a small immutable object holding its parameters (``Newmark(beta=0.25,
gamma=0.5)``).  :func:`febeam.transient.simulate` builds one :class:`Problem` —
system, uniform time grid, loads as spatial vectors times signals, initial
conditions and the linear output maps — and calls :meth:`Integrator.solve`,
which returns a :class:`Solution`.

Contract for implementers (as scipy's ``OdeSolver``):

* ``name`` (class attribute) is the key in :data:`METHODS`;
* ``parameters()`` returns the settings as a dict of plain values;
* ``solve(problem)`` integrates over ``problem.t`` and returns the outputs
  ``Y[k] = Cd x_k + Cv v_k + Ca a_k`` at every time (time along axis 0),
  the full fields when ``problem.field`` is set, and cost counters;
* it integrates the physical system when ``problem.shift == 0`` and the
  transformed system of ``z = exp(shift t) x`` otherwise (initial conditions
  ``z(0) = x0``, ``z'(0) = v0 + shift x0``), with loads ``problem.signals``
  which are already those of the integrated frame;
* it never modifies the problem; it raises :class:`~febeam.errors.StabilityError`
  or :class:`~febeam.errors.AnalysisError` rather than return a wrong answer.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.sparse as sp

from ..errors import AnalysisError
from ..excitation.signals import Signal
from ..model.system import LinearSystem, RayleighDamping
from ..numerics.timegrid import UniformGrid


def transformed_system(system: LinearSystem, omega: float) -> LinearSystem:
    """The system of ``z = exp(omega t) x``.

    Notes
    -----
    .. math:: M \\ddot z + (C - 2\\Omega M)\\dot z + (K - \\Omega C + \\Omega^2 M) z = e^{\\Omega t} F(t)

    Rayleigh damping stays Rayleigh: ``C' = (alpha - 2 Omega) M + beta K``,
    ``K' = (1 - Omega beta) K + (Omega^2 - Omega alpha) M``.
    """
    if omega == 0.0:
        return system
    M, K = system.M, system.K
    C = system.damping_matrix()
    C2 = C - 2.0 * omega * M
    K2 = K - omega * C + omega * omega * M
    return LinearSystem(M=M, K=K2, C=C2, dof_labels=system.dof_labels, base_influence=system.base_influence,
                        mesh=system.mesh, name=f"{system.name} (z, Omega={omega:g})")


#: Rows of the loads' samples formed per pass of :meth:`Problem.samples`.
SAMPLE_ROWS = 1 << 16


@dataclass(frozen=True, eq=False)
class Problem:
    """A linear transient problem on a uniform time grid.

    Attributes
    ----------
    system : LinearSystem
        The physical system.
    t : ndarray, shape (n_t,), or UniformGrid
        Uniform time grid [s], starting at ``t[0]``; a
        :class:`~febeam.numerics.timegrid.UniformGrid` describes it without
        holding its samples (:meth:`times` gives any range).
    B : ndarray, shape (n_dof, n_loads)
        Spatial load vectors.
    signals : tuple of Signal, length n_loads
        Time functions of the loads in the integrated frame.
    G : ndarray, shape (n_t, n_loads), or None
        ``signals`` sampled on ``t``; None: sampled when asked for, a range at
        a time (:meth:`samples`).
    x0, v0 : ndarray, shape (n_dof,)
        Physical initial displacement [m] and velocity [m/s].
    Cd, Cv, Ca : ndarray, shape (n_out, n_dof)
        Output maps from displacement, velocity and acceleration.
    field : bool
        Whether the full fields are wanted.
    shift : float
        Omega [rad/s]: integrate ``z = exp(Omega t) x`` when nonzero.
    """

    system: LinearSystem
    t: np.ndarray
    B: np.ndarray
    signals: tuple[Signal, ...]
    G: np.ndarray | None
    x0: np.ndarray
    v0: np.ndarray
    Cd: np.ndarray
    Cv: np.ndarray
    Ca: np.ndarray
    field: bool = False
    shift: float = 0.0
    progress_desc: str = "simulate"
    _memo: dict = dataclasses.field(default_factory=dict, init=False, repr=False, compare=False)

    @property
    def dt(self) -> float:
        """Time step [s]."""
        if isinstance(self.t, UniformGrid):
            return self.t.dt
        return float(self.t[1] - self.t[0])

    def times(self, lo: int = 0, hi: int | None = None, step: int = 1) -> np.ndarray:
        """Times [s] of the samples ``lo, lo + step, ... < hi`` (default: every sample)."""
        if isinstance(self.t, UniformGrid):
            return self.t.times(lo, hi, step)
        return np.asarray(self.t[lo:hi:step], dtype=float)

    def samples(self, lo: int = 0, hi: int | None = None, step: int = 1) -> np.ndarray:
        """The loads at the samples ``lo, lo + step, ... < hi``, shape (n_samples, n_loads).

        Rows of ``G`` when the problem holds it, else the signals sampled there (those at every
        ``step``-th sample of the whole grid are kept: the integrator and the result share them).
        """
        if self.G is not None:
            return self.G[lo:hi:step]
        key = (lo, hi if hi is not None else self.n_t, step)
        if key in self._memo:
            return self._memo[key]
        grid = self.t if isinstance(self.t, UniformGrid) else None
        G = np.empty((len(range(*key)), len(self.signals)))
        for r in range(0, len(G), SAMPLE_ROWS):  # a chunk of rows at a time: no temporary of G's length
            a, b = lo + r * step, min(lo + (r + SAMPLE_ROWS) * step, key[1])
            for j, g in enumerate(self.signals):
                G[r : r + SAMPLE_ROWS, j] = g.on_grid(grid, a, b, step) if grid else g(self.times(a, b, step))
        if key[:2] == (0, self.n_t):
            self._memo[key] = G
        return G

    @property
    def n_t(self) -> int:
        """Number of time samples."""
        return len(self.t)

    @property
    def n_out(self) -> int:
        """Number of outputs."""
        return self.Cd.shape[0]

    def integrated_system(self) -> LinearSystem:
        """The system actually integrated (transformed when ``shift`` is nonzero)."""
        return transformed_system(self.system, self.shift)

    def initial_state(self) -> tuple[np.ndarray, np.ndarray]:
        """Initial displacement and velocity of the integrated variable."""
        return self.x0, self.v0 + self.shift * self.x0

    def load(self, k: int) -> np.ndarray:
        """Load vector at time index ``k``, shape (n_dof,)."""
        return self.B @ self.samples(k, k + 1)[0]


@dataclass(frozen=True, eq=False)
class Solution:
    """What an integrator returns (see the module contract)."""

    Y: np.ndarray
    X: np.ndarray | None = None
    V: np.ndarray | None = None
    A: np.ndarray | None = None
    counters: dict = field(default_factory=dict)


@dataclass(frozen=True)
class Integrator:
    """Base class of the time integrators (see the module docstring for the contract)."""

    name = "integrator"

    def parameters(self) -> dict[str, Any]:
        """The integrator's settings."""
        return {k: getattr(self, k) for k in self.__dataclass_fields__}

    def solve(self, problem: Problem) -> Solution:  # pragma: no cover - abstract
        raise NotImplementedError


class Timer:
    """Wall-clock timer for cost counters."""

    def __enter__(self) -> "Timer":
        self.t0 = time.perf_counter()
        return self

    def __exit__(self, *exc: object) -> None:
        self.elapsed = time.perf_counter() - self.t0


def factorize(A: Any):
    """A solver for ``A x = b`` factorised once: sparse LU (SuperLU) or dense LU."""
    if sp.issparse(A):
        import scipy.sparse.linalg as spla

        lu = spla.splu(sp.csc_array(A))
        return lu.solve
    import scipy.linalg as sla

    A = np.asarray(A, dtype=float)
    if A.shape == (1, 1):
        a = float(A[0, 0])
        if a == 0.0:
            raise AnalysisError("singular effective matrix")
        return lambda b: b / a
    lu = sla.lu_factor(A, check_finite=False)
    return lambda b: sla.lu_solve(lu, b, check_finite=False)


def highest_frequency(system: LinearSystem) -> tuple[float, float]:
    """Highest natural frequency [rad/s] of ``K phi = omega^2 M phi`` and that mode's damping ratio."""
    import scipy.linalg as sla
    import scipy.sparse.linalg as spla

    n = system.n_dof
    if n <= 400:
        lam = float(sla.eigh(system.dense("K"), system.dense("M"), eigvals_only=True)[-1])
    else:
        lam = float(spla.eigsh(sp.csc_array(system.K), k=1, M=sp.csc_array(system.M), which="LM",
                               return_eigenvectors=False, v0=np.ones(n))[0])
    w = float(np.sqrt(max(lam, 0.0)))
    zeta = 0.0
    if isinstance(system.damping, RayleighDamping) and w > 0:
        zeta = float(system.damping.zeta(w))
    return w, zeta
