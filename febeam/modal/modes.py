"""Undamped natural frequencies and mass-normalised mode shapes.

``modes(system, n)`` solves :math:`K \\phi = \\omega^2 M \\phi` and returns one
:class:`ModalResult`.  The solver is chosen automatically:

* ``"flexibility"`` for Euler–Bernoulli beam systems: Lanczos on the well-conditioned
  flexibility operator of :mod:`febeam.modal.beam_flexibility`; accurate to
  near machine precision at any mesh size (the assembled K is never factorised).
  It builds the stiffness from the mesh's EI, so it is taken only while the
  system's K is the one its mesh was assembled into
  (``system.mesh_stiffness_exact``); a beam whose K was replaced is solved by
  the general solvers below;
* ``"dense"`` (LAPACK ``eigh``) for small systems or when every mode is asked for;
* ``"shift-invert"`` (ARPACK about sigma) for large non-beam systems.

Each can also be asked for by name.  The plain ``"shift-invert"`` path on a
fine beam mesh loses accuracy like ``eps * cond(K) ~ eps n^4``; it is kept as
the baseline of ``validation/benchmarks/eigen_accuracy.py``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import weakref

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .. import _checks
from ..errors import AnalysisError, ModelError
from ..model.system import LinearSystem
from ..threads import blas_threads
from ._frozen import freeze_arrays
from .beam_flexibility import accepts, lowest_modes

METHODS = ("auto", "dense", "shift-invert", "flexibility")
DENSE_LIMIT = 400  # DOFs up to which "auto" takes the dense solver for non-beam systems


@dataclass(frozen=True, eq=False)
class ModalResult:
    """Undamped modes of a linear system.

    Attributes
    ----------
    omega : ndarray, shape (n_modes,)
        Natural frequencies [rad/s], ascending (rigid-body modes at 0 first).
    shapes : ndarray, shape (n_dof, n_modes)
        Mode shapes, mass-normalised: ``shapes.T @ M @ shapes = I``; the sign
        is fixed so that the largest translational component is positive.
    participation : ndarray, shape (n_modes,)
        Base-excitation participation factors ``Gamma_j = phi_j^T M r`` [kg^0.5].
    effective_mass : ndarray, shape (n_modes,)
        Effective modal masses ``Gamma_j^2`` [kg]; over all modes they sum to
        the translational mass ``r^T M r``.
    total_mass : float
        ``r^T M r`` [kg], for the effective-mass fraction.
    n_rigid : int
        Number of rigid-body (zero-frequency) modes.
    method : str
        Solver used.
    n_iter : int
        Operator applications (iterative solvers) or 0 (dense).
    system_name : str
        Name of the analysed system.
    """

    omega: np.ndarray
    shapes: np.ndarray
    participation: np.ndarray
    effective_mass: np.ndarray
    total_mass: float
    n_rigid: int
    method: str
    n_iter: int = 0
    system_name: str = ""
    dof_labels: tuple[str, ...] = field(default=(), repr=False)

    def __post_init__(self) -> None:
        freeze_arrays(self, ('omega', 'shapes', 'participation', 'effective_mass'))  # results are immutable

    @property
    def n_modes(self) -> int:
        """Number of modes held."""
        return len(self.omega)

    @property
    def frequency_hz(self) -> np.ndarray:
        """Natural frequencies [Hz]."""
        return self.omega / (2 * np.pi)

    @property
    def effective_mass_fraction(self) -> np.ndarray:
        """Effective modal mass as a fraction of the translational mass."""
        return self.effective_mass / self.total_mass

    def __repr__(self) -> str:
        shown = ", ".join(f"{w:.6g}" for w in self.omega[:6]) + (", ..." if self.n_modes > 6 else "")
        return f"ModalResult({self.system_name!r}, {self.n_modes} modes, omega=[{shown}] rad/s, method={self.method!r})"


def _normalise(system: LinearSystem, shapes: np.ndarray) -> np.ndarray:
    MPhi = system.M @ shapes
    norms = np.sqrt(np.einsum("ij,ij->j", shapes, MPhi))
    shapes = shapes / norms
    trans = system.base_influence != 0
    ref = np.where(trans[:, None], shapes, 0.0) if trans.any() else shapes
    # The first component within 1e-6 of the largest: on a symmetric structure the two ends tie, and
    # argmax alone would let round-off pick the sign (solvers then disagree on antisymmetric modes).
    a = np.abs(ref)
    idx = np.argmax(a >= (1 - 1e-6) * a.max(axis=0), axis=0)
    signs = np.sign(ref[idx, np.arange(shapes.shape[1])])
    signs[signs == 0] = 1.0
    return shapes * signs


def _dense(system: LinearSystem, n: int) -> tuple[np.ndarray, np.ndarray]:
    with blas_threads(system.n_dof):
        lam, vec = sla.eigh(system.dense("K"), system.dense("M"), subset_by_index=[0, n - 1])
    return lam, vec


def _shift_invert(system: LinearSystem, n: int, sigma: float | None) -> tuple[np.ndarray, np.ndarray, int]:
    K = sp.csc_array(system.K) if system.is_sparse else sp.csc_array(system.dense("K"))
    M = sp.csc_array(system.M) if system.is_sparse else sp.csc_array(system.dense("M"))
    if sigma is None:
        # A small negative shift keeps K - sigma M positive definite with rigid modes present.
        d = K.diagonal() / M.diagonal()
        sigma = -1e-6 * float(np.min(d[d > 0])) if np.any(d > 0) else -1.0
    lu = spla.splu((K - sigma * M).tocsc())
    count = 0

    def op(v: np.ndarray) -> np.ndarray:
        nonlocal count
        count += 1
        return lu.solve(np.ravel(v))

    OPinv = spla.LinearOperator(K.shape, matvec=op, dtype=float)
    v0 = np.cos(np.arange(K.shape[0]) * 0.7) + 1.0
    with blas_threads():
        lam, vec = spla.eigsh(K, k=n, M=M, sigma=sigma, which="LM", OPinv=OPinv, v0=v0)
    return lam, vec, count


def _require_semidefinite(system: LinearSystem, lam: np.ndarray) -> None:
    """Refuse eigenvalues omega^2 < 0 beyond round-off: K is not positive semi-definite (no real frequency)."""
    if not lam.size:
        return
    dk, dm = np.abs(system.K.diagonal()), np.abs(system.M.diagonal())
    scale = max(float(np.max(np.abs(lam))), float(np.max(dk / np.where(dm > 0, dm, np.inf))))
    if lam.min() < -1e-9 * scale:  # a rigid mode's round-off is eps of the spectrum's scale max(K_ii / M_ii)
        raise ModelError(f"K of {system.name!r} must be positive semi-definite (a stable structure), but the "
                         f"eigenvalue omega^2 = {lam.min():.6g} rad^2/s^2 is negative; check the signs of K")


def _rigid_count(system: LinearSystem, omega: np.ndarray, method: str) -> int:
    """Number of rigid-body modes among ``omega``.

    Beams whose K is the mesh's own: exact, from the support kinematics.  A dense or shift-invert solve
    returns a rigid mode at about ``sqrt(eps * lambda_max)``, which on a beam
    mesh exceeds any threshold relative to the modes asked for (60 free-free
    elements: 0.17 rad/s).  Other systems: ``omega^2`` below ``1e-9`` of the
    spectrum's scale ``max(K_ii / M_ii)``.
    """
    if method == "flexibility":
        return int(np.sum(omega == 0.0))
    if system.mesh is not None and system.mesh_stiffness_exact:
        return min(len(omega), system.mesh.n_rigid)
    dk = np.abs(system.K.diagonal())
    dm = np.abs(system.M.diagonal())
    lam_scale = float(np.max(dk / np.where(dm > 0, dm, np.inf))) if dk.size else 0.0
    if lam_scale <= 0.0:
        return len(omega)
    return int(np.sum(omega**2 <= 1e-9 * lam_scale))


def modes(system: LinearSystem, n: int | None = None, *, method: str = "auto", sigma: float | None = None) -> ModalResult:
    """Undamped natural frequencies and mass-normalised mode shapes.

    Parameters
    ----------
    system : LinearSystem
        The system; its damping is ignored.
    n : int, optional
        Number of lowest modes. Default: every mode for systems of up to
        400 DOFs, else 10.
    method : {"auto", "dense", "shift-invert", "flexibility"}
        Eigensolver (see the module docstring).
    sigma : float, optional
        Shift [rad^2/s^2] of the ``"shift-invert"`` solver.

    Returns
    -------
    ModalResult

    Notes
    -----
    .. math:: K \\phi_j = \\omega_j^2 M \\phi_j, \\qquad \\phi_j^T M \\phi_k = \\delta_{jk}
    """
    _checks.instance_of("system", system, LinearSystem, AnalysisError)
    _checks.one_of("method", method, METHODS, AnalysisError)
    n_dof = system.n_dof
    if n is None:
        n = n_dof if n_dof <= DENSE_LIMIT else min(10, n_dof)
    n = _checks.count("n", n, 1, AnalysisError)
    if n > n_dof:
        raise AnalysisError(f"n must be at most the number of DOFs ({n_dof}), got {n}")
    key = (n, method, sigma)
    done = _SOLVED.get(system)
    if done is not None and key in done:
        return done[key]
    result = _solve(system, n, method, sigma)
    _SOLVED.setdefault(system, {})[key] = result
    return result


#: Modal results already computed, per system object and request: systems and results are immutable, so
#: asking twice for the modes of one system (calibration, then a damping fit, say) solves them once.
_SOLVED: "weakref.WeakKeyDictionary[LinearSystem, dict]" = weakref.WeakKeyDictionary()


def _solve(system: LinearSystem, n: int, method: str, sigma: float | None) -> ModalResult:
    """The eigensolve behind :func:`modes` (arguments already checked)."""
    n_dof = system.n_dof
    beam = method in ("auto", "flexibility") and accepts(system)  # digests K: asked once
    if method == "auto":
        if beam and n < n_dof - 2 and n_dof >= 12:
            method = "flexibility"
        elif n_dof <= DENSE_LIMIT or n >= n_dof - 1:
            method = "dense"
        else:
            method = "shift-invert"
    n_iter = 0
    if method == "dense":
        lam, vec = _dense(system, n)
        omega = np.sqrt(np.clip(lam, 0.0, None))
    elif method == "shift-invert":
        if n >= n_dof - 1:
            raise AnalysisError(f"n must be below n_dof - 1 = {n_dof - 1} for method='shift-invert', got {n}")
        lam, vec, n_iter = _shift_invert(system, n, sigma)
        order = np.argsort(lam)
        lam, vec = lam[order], vec[:, order]
        omega = np.sqrt(np.clip(lam, 0.0, None))
    else:
        if not beam:
            raise AnalysisError("method='flexibility' needs a beam system of Euler–Bernoulli elements "
                                f"(built by febeam.Beam) whose K is still its mesh's own (not replaced), got "
                                f"{system.name!r}; use method='shift-invert' or 'dense'")
        if n >= n_dof - 2:
            raise AnalysisError(f"n must be below n_dof - 2 = {n_dof - 2} for method='flexibility', got {n}")
        omega, vec, n_iter = lowest_modes(system, n)
    if method != "flexibility":
        _require_semidefinite(system, lam)
    n_rigid = _rigid_count(system, omega, method)
    omega = np.where(np.arange(len(omega)) < n_rigid, 0.0, omega)
    shapes = _normalise(system, vec)
    gamma = shapes.T @ (system.M @ system.base_influence)
    return ModalResult(
        omega=omega,
        shapes=shapes,
        participation=gamma,
        effective_mass=gamma**2,
        total_mass=system.translational_mass,
        n_rigid=n_rigid,
        method=method,
        n_iter=n_iter,
        system_name=system.name,
        dof_labels=system.dof_labels,
    )


def elastic_frequencies(system: LinearSystem, mode_numbers) -> np.ndarray:
    """Natural frequencies [rad/s] of the given elastic modes (1-based, rigid-body modes skipped).

    Parameters
    ----------
    system : LinearSystem
        The system; its damping is ignored.
    mode_numbers : sequence of int
        Elastic mode numbers, each >= 1.

    Returns
    -------
    ndarray, shape (len(mode_numbers),)

    Raises
    ------
    AnalysisError
        If a number is not an integer >= 1 or exceeds the elastic modes available.
    """
    idx = [_checks.count(f"modes[{j}]", m, 1, AnalysisError) for j, m in enumerate(mode_numbers)]
    if not idx:
        raise AnalysisError("mode_numbers must hold at least one mode number, got none")
    # at least 8 modes, so that callers asking for different mode numbers share one (cached) solve
    res = modes(system, min(system.n_dof, max(max(idx) + 4, 8)))
    elastic = res.omega[res.n_rigid :]
    if max(idx) > len(elastic):
        raise AnalysisError(f"modes must be at most {len(elastic)}, got {max(idx)}")
    return elastic[np.array(idx) - 1]
