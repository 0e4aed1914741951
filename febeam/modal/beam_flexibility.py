"""Accurate low modes of a meshed beam at any mesh size.

The assembled stiffness matrix of an Euler–Bernoulli mesh has a condition
number that grows like n^4; a shift-invert eigensolve through a factorisation
of K therefore loses about ``eps * kappa(K)`` in relative accuracy, which at
10^4 elements is a few percent and at 10^5 meaningless.

This module never factorises K.  It writes every beam displacement through
*element deformation coordinates*: for element e between nodes a, b with chord
rotation ``psi = (w_b - w_a) / h``, the end rotations relative to the chord
``d1 = theta_a - psi`` and ``d2 = theta_b - psi``.  In these coordinates the
strain energy is block-diagonal and perfectly conditioned,

.. math:: U = \\tfrac12 \\sum_e \\frac{EI_e}{h_e}
          \\begin{bmatrix} d_1 \\\\ d_2 \\end{bmatrix}^T
          \\begin{bmatrix} 4 & 2 \\\\ 2 & 4 \\end{bmatrix}
          \\begin{bmatrix} d_1 \\\\ d_2 \\end{bmatrix},

and nodal displacements follow from the deformations and the left end's
rigid DOFs by cumulative sums (``u = T z``): the beam is integrated from its
left end like a chain.  A static solve ``K u = b`` becomes ``T^T b``
(reverse cumulative sums), a 2x2 solve per element, a dense solve of at most
4 unknowns for the right end's support reactions, and ``T z`` — O(n)
operations, each well conditioned.  Lanczos (ARPACK's shift-invert mode at
sigma = 0, in the M inner product) on the flexibility operator ``K^+ M`` then
yields ``1/omega^2`` for the lowest modes to nearly machine precision,
independently of the mesh size.

Rigid-body modes (free or sliding ends) are found exactly from the
kinematics and deflated by an M-orthogonal projection.

The deformation coordinates are those of the Euler–Bernoulli element
(theta = dw/dx, energy EI/h [[4, 2], [2, 4]]): :class:`BeamFlexibility` refuses
a mesh of any other element, and :func:`accepts` tells callers (``modes``,
``poles``, the exact modal integrator) to take their general sparse solvers.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..errors import AnalysisError
from ..model.beam.elements import EULER_BERNOULLI
from ..model.system import LinearSystem
from ..threads import blas_threads

# Left-end rigid DOFs (w0, theta0) left free by each support.
_LEFT_FREE = {
    "clamped": (False, False),
    "pinned": (False, True),
    "sliding": (True, False),
    "free": (True, True),
}


def _scaled_pinv(S: np.ndarray, n_r: int) -> np.ndarray:
    """Pseudo-inverse of the KKT matrix ``[[0, A_r^T], [A_r, -A D A^T]]`` as ``P (P S P)^+ P``.

    ``P = diag(p, ..., q, ...)`` brings both blocks to unit size: ``q^2 |A D A^T| = 1``,
    ``p q |A_r| = 1``.  Unscaled (or row-equilibrated), the entries of ``S^+`` that are small
    but matter (``~ A D A^T / A_r^2``) are swamped by round-off of the O(1) ones: the static
    solve of a 6-element pinned-pinned beam with EI = 1e7 N m^2 was off by 7e-9, and with
    EI = 4e-8 N m^2 pinv's cut-off dropped a singular value (omega_1 off by 36 %).
    """
    ada = np.abs(S[n_r:, n_r:]).max() if S[n_r:, n_r:].size else 0.0
    ar = np.abs(S[n_r:, :n_r]).max() if S[n_r:, :n_r].size else 0.0
    q = 1.0 / np.sqrt(ada) if ada > 0 else 1.0
    p = 1.0 / (ar * q) if ar > 0 else 1.0
    d = np.concatenate([np.full(n_r, p), np.full(len(S) - n_r, q)])
    return d[:, None] * np.linalg.pinv(d[:, None] * S * d[None, :], rcond=1e-12) * d[None, :]


def accepts(system: LinearSystem) -> bool:
    """True when :class:`BeamFlexibility` can solve ``system``: a beam mesh of Euler–Bernoulli elements
    whose K is still the stiffness the mesh was assembled into (``system.mesh_stiffness_exact``).

    Parameters
    ----------
    system : LinearSystem
        Any system.
    """
    return system.mesh is not None and system.mesh.element == EULER_BERNOULLI and system.mesh_stiffness_exact


class BeamFlexibility:
    """Well-conditioned static solver and rigid modes of a meshed beam system.

    The stiffness is rebuilt from the mesh's EI, never read from ``system.K``
    (only M is read from the system): the system's K must be the one its mesh
    was assembled into (:attr:`~febeam.model.system.LinearSystem.mesh_stiffness_exact`).

    Parameters
    ----------
    system : LinearSystem
        A system built by :class:`febeam.beam.Beam` (``system.mesh`` set),
        whose K has not been replaced since.

    Raises
    ------
    AnalysisError
        If the system has no mesh, or its K is no longer the mesh's.
    """

    def __init__(self, system: LinearSystem) -> None:
        if system.mesh is None:
            raise AnalysisError(f"BeamFlexibility needs a beam system; {system.name!r} has no mesh")
        if not system.mesh_stiffness_exact:
            raise AnalysisError(
                f"the K of {system.name!r} is not the stiffness its mesh was assembled into (it was replaced or "
                "modified); the beam solver would solve the mesh's own K: use a general solver"
            )
        self._build(system)

    def _build(self, system: LinearSystem) -> None:
        mesh = system.mesh
        if mesh.element != EULER_BERNOULLI:  # (the mirrored copy of _mirror comes here directly)
            raise AnalysisError(f"BeamFlexibility solves Euler–Bernoulli meshes only, got element "
                                f"{mesh.element.name!r} in {system.name!r}; use a general sparse solver")
        self.system = system
        self._inner = None
        if np.sum(mesh.dof_map[-1] < 0) > np.sum(mesh.dof_map[0] < 0):
            # Integrate from the more constrained end: from a free left end the reactions of a
            # constrained right end cancel the loads' moments and cost up to ~1e-7 in omega.
            self._mirror(system)
            return
        self.h = mesh.h
        self.n = mesh.n_elements
        self.n_nodes = self.n + 1
        self.dof_map = mesh.dof_map
        self.free_full = np.flatnonzero(self.dof_map.ravel() >= 0)
        self.left_free = np.array(_LEFT_FREE[mesh.supports[0]])
        self.n_r = int(self.left_free.sum())
        c = self.h / (12.0 * mesh.EI)
        self._c = c  # D = c [[4, -2], [-2, 4]] per element
        # Right-end constraints: full DOFs of the last node fixed by its support.
        fixed_last = np.flatnonzero(self.dof_map[-1] < 0)
        rows = []
        for k in fixed_last:
            f = np.zeros((self.n_nodes, 2))
            f[-1, k] = 1.0
            rows.append(self._Tt_full(f))
        self.n_c = len(rows)
        A = np.array(rows).reshape(self.n_c, self.n_r + 2 * self.n)
        self._A_r = A[:, : self.n_r]
        self._A_d = A[:, self.n_r :]
        # Small KKT matrix in (r, lambda).
        ADA = np.array([[a @ self._D(b) for b in self._A_d] for a in self._A_d]).reshape(self.n_c, self.n_c)
        S = np.zeros((self.n_r + self.n_c,) * 2)
        S[: self.n_r, self.n_r :] = self._A_r.T
        S[self.n_r :, : self.n_r] = self._A_r
        S[self.n_r :, self.n_r :] = -ADA
        self._S_pinv = _scaled_pinv(S, self.n_r) if S.size else S
        # Rigid-body modes: left rigid motions that satisfy the right constraints.
        if self.n_r:
            if self.n_c:
                scale = np.abs(self._A_r).max() or 1.0
                N = sla.null_space(self._A_r / scale, rcond=1e-10)
            else:
                N = np.eye(self.n_r)
        else:
            N = np.zeros((0, 0))
        R = np.column_stack([self.T(np.concatenate([v, np.zeros(2 * self.n)])) for v in N.T]) if N.size else None
        if R is not None and R.shape[1]:
            MR = system.M @ R
            G = R.T @ MR
            Lc = np.linalg.cholesky(G)
            R = np.linalg.solve(Lc, R.T).T  # M-orthonormal rigid modes
            self.rigid = R
            self._MR = system.M @ R
        else:
            self.rigid = np.zeros((system.n_dof, 0))
            self._MR = self.rigid

    def _mirror(self, system: LinearSystem) -> None:
        """Delegate to the mirrored beam (x -> L - x, w -> w, theta -> -theta)."""
        mesh = system.mesh
        dm = mesh.dof_map[::-1]
        keep = dm.ravel() >= 0
        perm = dm.ravel()[keep]  # mirrored DOF k is original DOF perm[k] ...
        sgn = np.tile([1.0, -1.0], len(dm))[keep]  # ... times sgn[k]
        new_map = -np.ones_like(dm)
        new_map.ravel()[keep] = np.arange(int(keep.sum()))
        S = sp.diags_array(sgn, format="csr")
        mirrored = LinearSystem(
            M=(S @ sp.csr_array(system.M)[perm][:, perm] @ S).tocsr(),
            K=(S @ sp.csr_array(system.K)[perm][:, perm] @ S).tocsr(),
            dof_labels=tuple(system.dof_labels[i] for i in perm),
            mesh=dataclasses.replace(
                mesh,
                node_x=mesh.node_x[-1] - mesh.node_x[::-1],
                EI=mesh.EI[::-1].copy(),
                rhoA=mesh.rhoA[::-1].copy(),
                supports=(mesh.supports[1], mesh.supports[0]),
                dof_map=new_map,
                stiffness_digest="",  # not checked again: the mirror of an exact mesh is exact
            ),
            name=system.name,
        )
        self._inner = BeamFlexibility.__new__(BeamFlexibility)
        self._inner._build(mirrored)
        self._perm, self._sgn = perm, sgn
        self.rigid = self._from_mirror(self._inner.rigid)
        self._MR = system.M @ self.rigid

    def _to_mirror(self, b: np.ndarray) -> np.ndarray:
        return self._sgn * b[self._perm]

    def _from_mirror(self, u: np.ndarray) -> np.ndarray:
        out = np.empty_like(u)
        out[self._perm] = (self._sgn * u.T).T
        return out

    # ---------------------------------------------------------- kinematics
    def _D(self, g: np.ndarray) -> np.ndarray:
        """Element flexibility: deformation from generalised load, g = (g_d1, g_d2)."""
        n = self.n
        g1, g2 = g[:n], g[n:]
        c = self._c
        return np.concatenate([c * (4 * g1 - 2 * g2), c * (-2 * g1 + 4 * g2)])

    def _T_full(self, z: np.ndarray) -> np.ndarray:
        n = self.n
        r, d1, d2 = z[: self.n_r], z[self.n_r : self.n_r + n], z[self.n_r + n :]
        w0 = theta0 = 0.0
        k = 0
        if self.left_free[0]:
            w0 = r[k]
            k += 1
        if self.left_free[1]:
            theta0 = r[k]
        theta = np.empty(n + 1)
        theta[0] = 0.0
        np.cumsum(d2 - d1, out=theta[1:])
        theta += theta0
        psi = theta[:-1] - d1
        w = np.empty(n + 1)
        w[0] = 0.0
        np.cumsum(self.h * psi, out=w[1:])
        w += w0
        return np.column_stack([w, theta])

    def _Tt_full(self, f: np.ndarray) -> np.ndarray:
        fw, ft = f[:, 0], f[:, 1]
        Sw = np.cumsum(fw[::-1])[::-1][1:]  # sum over nodes after element j
        P = self.h * Sw
        ct = ft.copy()
        ct[:-1] += P
        St = np.cumsum(ct[::-1])[::-1]
        g_r = []
        if self.left_free[0]:
            g_r.append(fw.sum())
        if self.left_free[1]:
            g_r.append(St[0])
        St = St[1:]
        return np.concatenate([np.asarray(g_r, dtype=float), -P - St, St])

    def T(self, z: np.ndarray) -> np.ndarray:
        """System DOFs from coordinates z = (left rigid DOFs, d1, d2)."""
        return self._T_full(z).ravel()[self.free_full]

    def Tt(self, b: np.ndarray) -> np.ndarray:
        """Transpose of :meth:`T`: generalised loads from nodal loads ``b``."""
        f = np.zeros(2 * self.n_nodes)
        f[self.free_full] = b
        return self._Tt_full(f.reshape(-1, 2))

    # ------------------------------------------------------------- solves
    def project_load(self, b: np.ndarray) -> np.ndarray:
        """Remove from ``b`` the part that excites the rigid modes (P^T b)."""
        if self.rigid.shape[1] == 0:
            return b
        return b - self._MR @ (self.rigid.T @ b)

    def project(self, u: np.ndarray) -> np.ndarray:
        """M-orthogonal projection of ``u`` away from the rigid modes (P u)."""
        if self.rigid.shape[1] == 0:
            return u
        return u - self.rigid @ (self._MR.T @ u)

    def solve(self, b: np.ndarray) -> np.ndarray:
        """Static deflection ``u`` with ``K u = P^T b``, M-orthogonal to the rigid modes.

        Parameters
        ----------
        b : ndarray, shape (n_dof,)
            Nodal loads [N, N m].
        """
        if self._inner is not None:
            return self._from_mirror(self._inner.solve(self._to_mirror(b)))
        g = self.Tt(self.project_load(b))
        g_r, g_d = g[: self.n_r], g[self.n_r :]
        Dg = self._D(g_d)
        if self.n_r + self.n_c:
            rhs = np.concatenate([g_r, -(self._A_d @ Dg)])
            sol = self._S_pinv @ rhs
            r, lam = sol[: self.n_r], sol[self.n_r :]
            d = Dg - self._D(self._A_d.T @ lam) if self.n_c else Dg
        else:
            r, d = g_r, Dg
        return self.project(self.T(np.concatenate([r, d])))


def lowest_modes(system: LinearSystem, k: int, tol: float = 0.0) -> tuple[np.ndarray, np.ndarray, int]:
    """The ``k`` lowest modes of a beam system, accurate at any mesh size.

    Parameters
    ----------
    system : LinearSystem
        A beam system (``system.mesh`` set).
    k : int
        Number of modes, rigid-body modes included.
    tol : float
        ARPACK relative tolerance (0: machine precision).

    Returns
    -------
    omega : ndarray, shape (k,)
        Natural frequencies [rad/s], ascending; rigid-body modes first, at 0.
    shapes : ndarray, shape (n_dof, k)
        Mass-normalised mode shapes.
    n_iter : int
        Number of flexibility applications (the cost counter).
    """
    flex = BeamFlexibility(system)
    M = system.M
    n_rig = flex.rigid.shape[1]
    k_el = k - min(k, n_rig)
    omegas = [np.zeros(min(k, n_rig))]
    shapes = [flex.rigid[:, : min(k, n_rig)]]
    count = 0
    if k_el:
        n = system.n_dof

        def apply(b: np.ndarray) -> np.ndarray:
            nonlocal count
            count += 1
            return flex.solve(np.ravel(b))

        # ARPACK's shift-invert mode at sigma = 0 with K^+ applied by the flexibility solver: it iterates
        # on K^+ M in the M inner product and hands the solver M x, which it has formed anyway (one M
        # product per step).  Mode 2 on M K^+ M with an M^-1 solve, the same operator, needed two more M
        # products and a banded solve per step: 1.5x the time at 10^5 elements, with 10x the residual.
        K_plus = spla.LinearOperator((n, n), matvec=apply, dtype=float)
        ncv = min(n - n_rig, max(2 * k_el + 1, 20))
        v0 = np.cos(np.arange(n) * 0.7) + 1.0  # deterministic start
        with blas_threads():  # Lanczos hands BLAS only n x ncv products: extra threads just spin
            lam, vec = spla.eigsh(system.K, k=k_el, M=M, sigma=0.0, which="LM", OPinv=K_plus, tol=tol, ncv=ncv,
                                  v0=v0)
        order = np.argsort(lam)
        lam, vec = lam[order], vec[:, order]
        omegas.append(np.sqrt(lam))
        shapes.append(vec)
    return np.concatenate(omegas), np.column_stack(shapes), count
