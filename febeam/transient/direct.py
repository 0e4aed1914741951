"""Direct time integrators: Newmark-beta, HHT-alpha, generalized-alpha, central difference.

All implicit schemes share one loop (generalized-alpha, Chung & Hulbert 1993),
of which Newmark (alpha_m = alpha_f = 0) and HHT (alpha_m = 0) are special
cases.  The effective matrix is factorised once (sparse LU on sparse systems).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from .. import _checks
from ..errors import AnalysisError, StabilityError
from ..progress import Progress
from ..threads import blas_threads
from .base import Integrator, Problem, Solution, Timer, factorize, highest_frequency


def _output_map(problem: Problem):
    """``out(x, v, a)`` = Cd x + Cv v + Ca a, skipping zero maps (vector-matrix products: no BLAS gemv threading)."""
    maps = [(i, np.ascontiguousarray(C.T)) for i, C in enumerate((problem.Cd, problem.Cv, problem.Ca)) if np.any(C)]
    n_out = problem.n_out

    def out(x, v, a):
        y = np.zeros(n_out)
        for i, CT in maps:
            y += (x, v, a)[i] @ CT
        return y

    return out


def _alpha_loop(problem: Problem, beta: float, gamma: float, alpha_m: float, alpha_f: float) -> Solution:
    """Generalized-alpha time stepping (Newmark when alpha_m = alpha_f = 0).

    .. math:: M a_{n+1-\\alpha_m} + C v_{n+1-\\alpha_f} + K x_{n+1-\\alpha_f} = f_{n+1-\\alpha_f},

    with the Newmark updates
    :math:`x_{n+1} = x_n + h v_n + h^2[(\\tfrac12-\\beta)a_n + \\beta a_{n+1}]`,
    :math:`v_{n+1} = v_n + h[(1-\\gamma)a_n + \\gamma a_{n+1}]`.
    """
    sys_ = problem.integrated_system()
    M, K = sys_.M, sys_.K
    C = sys_.C
    h = problem.dt
    h2 = h * h
    n_t, n = problem.n_t, sys_.n_dof
    with Timer() as timer, blas_threads(0 if sp.issparse(M) else n):
        S = (1 - alpha_m) * M + (1 - alpha_f) * h2 * beta * K
        if C is not None:
            S = S + (1 - alpha_f) * h * gamma * C
        solve = factorize(S)
        solve_M = factorize(M)
        x, v = (np.array(u, dtype=float) for u in problem.initial_state())
        f = problem.load(0)
        r0 = f - K @ x - (C @ v if C is not None else 0.0)
        a = solve_M(r0)
        out = _output_map(problem)
        Y = np.empty((n_t, problem.n_out))
        Y[0] = out(x, v, a)
        fields = problem.field
        if fields:
            X, V, A = (np.empty((n_t, n)) for _ in range(3))
            X[0], V[0], A[0] = x, v, a
        B, G = problem.B, problem.samples()
        c1, c2 = h2 * (0.5 - beta), h * (1 - gamma)
        d1, d2 = h2 * beta, h * gamma
        plain = alpha_m == 0.0 and alpha_f == 0.0
        stride = max(1, n_t // 200)
        with Progress(n_t - 1, problem.progress_desc) as bar:
            for k in range(1, n_t):
                xt = x + h * v + c1 * a
                vt = v + c2 * a
                if plain:
                    rhs = B @ G[k] - K @ xt
                    if C is not None:
                        rhs -= C @ vt
                else:
                    fa = B @ ((1 - alpha_f) * G[k] + alpha_f * G[k - 1])
                    rhs = fa - K @ ((1 - alpha_f) * xt + alpha_f * x)
                    if alpha_m:
                        rhs -= alpha_m * (M @ a)
                    if C is not None:
                        rhs -= C @ ((1 - alpha_f) * vt + alpha_f * v)
                a = solve(rhs)
                x = xt + d1 * a
                v = vt + d2 * a
                Y[k] = out(x, v, a)
                if fields:
                    X[k], V[k], A[k] = x, v, a
                if k % stride == 0:
                    bar.update(stride)
    counters = {"steps": n_t - 1, "factorizations": 2, "solves": n_t, "wall_time": timer.elapsed}
    if fields:
        return Solution(Y, X, V, A, counters)
    return Solution(Y, counters=counters)


@dataclass(frozen=True)
class Newmark(Integrator):
    """Newmark-beta; average acceleration (beta = 1/4, gamma = 1/2) by default.

    Parameters
    ----------
    beta : float
        Displacement parameter, 0 < beta <= 1/2.
    gamma : float
        Velocity parameter, >= 1/2 (gamma > 1/2 damps at first order).

    Notes
    -----
    Unconditionally stable for ``2 beta >= gamma >= 1/2``.  With beta = 1/4,
    gamma = 1/2 there is no numerical damping and the relative period error is
    ``(Omega/2)/arctan(Omega/2) - 1 ~ Omega^2/12``, ``Omega = omega dt``.
    """

    beta: float = 0.25
    gamma: float = 0.5
    name = "newmark"

    def __post_init__(self) -> None:
        b = _checks.positive("beta", self.beta, AnalysisError)
        g = _checks.finite("gamma", self.gamma, AnalysisError)
        if b > 0.5:
            raise AnalysisError(f"beta must satisfy 0 < beta <= 1/2, got {self.beta!r}")
        if g < 0.5:
            raise AnalysisError(f"gamma must be >= 1/2 (smaller values amplify), got {self.gamma!r}")

    def solve(self, problem: Problem) -> Solution:
        if 2 * self.beta < self.gamma:
            w, _ = highest_frequency(problem.integrated_system())
            # Conditionally stable: Omega_crit = 1 / sqrt(gamma/2 - beta) (undamped).
            crit = 1.0 / math.sqrt(self.gamma / 2 - self.beta)
            if w * problem.dt > crit:
                raise StabilityError(
                    f"dt = {problem.dt:g} s exceeds the stability limit {crit / w:.3g} s of Newmark(beta={self.beta}, "
                    f"gamma={self.gamma}) for omega_max = {w:.4g} rad/s"
                )
        return _alpha_loop(problem, self.beta, self.gamma, 0.0, 0.0)


@dataclass(frozen=True)
class HHT(Integrator):
    """Hilber–Hughes–Taylor alpha method (second order, tunable high-frequency damping).

    Parameters
    ----------
    alpha : float
        -1/3 <= alpha <= 0 (0: average-acceleration Newmark).

    Notes
    -----
    .. math:: M a_{n+1} + (1+\\alpha)(C v_{n+1} + K x_{n+1}) - \\alpha (C v_n + K x_n)
              = (1+\\alpha) f_{n+1} - \\alpha f_n,

    with :math:`\\gamma = (1-2\\alpha)/2`, :math:`\\beta = (1-\\alpha)^2/4`.
    """

    alpha: float = -0.05
    name = "hht"

    def __post_init__(self) -> None:
        a = _checks.finite("alpha", self.alpha, AnalysisError)
        if not -1 / 3 <= a <= 0:
            raise AnalysisError(f"alpha must satisfy -1/3 <= alpha <= 0, got {self.alpha!r}")

    def solve(self, problem: Problem) -> Solution:
        a = self.alpha
        return _alpha_loop(problem, (1 - a) ** 2 / 4, (1 - 2 * a) / 2, 0.0, -a)


@dataclass(frozen=True)
class GeneralizedAlpha(Integrator):
    """Generalized-alpha (Chung & Hulbert 1993), parametrised by the spectral radius at infinity.

    Parameters
    ----------
    rho_inf : float
        0 <= rho_inf <= 1; 1 is average-acceleration Newmark (no dissipation).

    Notes
    -----
    :math:`\\alpha_m = (2\\rho_\\infty - 1)/(\\rho_\\infty + 1)`,
    :math:`\\alpha_f = \\rho_\\infty/(\\rho_\\infty + 1)`,
    :math:`\\gamma = 1/2 - \\alpha_m + \\alpha_f`,
    :math:`\\beta = (1 - \\alpha_m + \\alpha_f)^2/4`.
    """

    rho_inf: float = 0.9
    name = "generalized-alpha"

    def __post_init__(self) -> None:
        r = _checks.finite("rho_inf", self.rho_inf, AnalysisError)
        if not 0 <= r <= 1:
            raise AnalysisError(f"rho_inf must satisfy 0 <= rho_inf <= 1, got {self.rho_inf!r}")

    def coefficients(self) -> dict[str, float]:
        """alpha_m, alpha_f, beta, gamma."""
        r = self.rho_inf
        am = (2 * r - 1) / (r + 1)
        af = r / (r + 1)
        return {"alpha_m": am, "alpha_f": af, "gamma": 0.5 - am + af, "beta": (1 - am + af) ** 2 / 4}

    def solve(self, problem: Problem) -> Solution:
        c = self.coefficients()
        return _alpha_loop(problem, c["beta"], c["gamma"], c["alpha_m"], c["alpha_f"])


@dataclass(frozen=True)
class CentralDifference(Integrator):
    """Central difference (explicit; diagonal M and C need no factorisation).

    Refuses with :class:`~febeam.errors.StabilityError` when
    ``dt > 2/omega_max``, omega_max the highest natural frequency of the
    integrated system, whatever its damping (see Notes).

    Notes
    -----
    .. math:: \\left(\\frac{M}{h^2} + \\frac{C}{2h}\\right) x_{n+1} = f_n - \\left(K - \\frac{2M}{h^2}\\right)x_n
              - \\left(\\frac{M}{h^2} - \\frac{C}{2h}\\right) x_{n-1},

    :math:`v_n = (x_{n+1} - x_{n-1})/2h`, :math:`a_n = (x_{n+1} - 2x_n + x_{n-1})/h^2`.

    Stability: for one mode (frequency omega, damping ratio zeta >= 0,
    :math:`\\Omega = \\omega h`) the free recurrence is
    :math:`(1 + \\zeta\\Omega)x_{n+1} - (2 - \\Omega^2)x_n + (1 - \\zeta\\Omega)x_{n-1} = 0`.
    Its characteristic polynomial :math:`a\\lambda^2 + b\\lambda + c` has
    :math:`a + b + c = \\Omega^2 > 0`, :math:`|c| < a` for zeta > 0 and
    :math:`a - b + c = 4 - \\Omega^2`, so (Jury's test) both roots lie in the
    unit disc exactly when :math:`\\Omega < 2`: the damping, taken implicitly
    through the central velocity, does not shorten the step.  (The limit
    :math:`(2/\\omega)(\\sqrt{1+\\zeta^2} - \\zeta)` belongs to the variant with
    a half-step, lagged velocity in the damping force, which this is not.)
    """

    name = "central-difference"

    def parameters(self) -> dict:
        return {}

    def solve(self, problem: Problem) -> Solution:
        sys_ = problem.integrated_system()
        M, K, C = sys_.M, sys_.K, sys_.C
        h = problem.dt
        n_t, n = problem.n_t, sys_.n_dof
        with Timer() as timer, blas_threads(0 if sp.issparse(M) else n):
            w, _ = highest_frequency(sys_)
            crit = 2.0 / w if w > 0 else math.inf  # independent of damping: see Notes
            if h > crit:
                raise StabilityError(
                    f"dt = {h:g} s exceeds the central-difference stability limit {crit:.4g} s "
                    f"(2/omega_max with omega_max = {w:.5g} rad/s); use dt <= {crit:.4g} s "
                    "or an implicit method (newmark, hht, generalized-alpha, exact)"
                )
            Md = M.diagonal() if sp.issparse(M) else np.diag(M)
            diag_M = _is_diagonal(M)
            diag_C = C is None or _is_diagonal(C)
            Leff = M / (h * h) + (C / (2 * h) if C is not None else 0 * M)
            if diag_M and diag_C:
                d = (Leff.diagonal() if sp.issparse(Leff) else np.diag(Leff)).copy()
                solve = lambda b: b / d  # noqa: E731
                n_fact = 0
            else:
                solve = factorize(Leff)
                n_fact = 1
            x0, v0 = (np.array(u, dtype=float) for u in problem.initial_state())
            f0 = problem.load(0)
            a0 = factorize(M)(f0 - K @ x0 - (C @ v0 if C is not None else 0.0))
            x_prev = x0 - h * v0 + 0.5 * h * h * a0
            x = x0
            Kc = K - (2.0 / (h * h)) * M
            Mm = M / (h * h) - (C / (2 * h) if C is not None else 0 * M)
            B, G = problem.B, problem.samples()
            out = _output_map(problem)
            Y = np.empty((n_t, problem.n_out))
            fields = problem.field
            if fields:
                X, V, A = (np.empty((n_t, n)) for _ in range(3))
            del Md
            stride = max(1, n_t // 200)
            with Progress(n_t, problem.progress_desc) as bar:
                for k in range(n_t):
                    # The load at t_{n_t} (one step past the record) is needed only for the last v and a.
                    fk = B @ G[k]
                    x_next = solve(fk - Kc @ x - Mm @ x_prev)
                    v = (x_next - x_prev) / (2 * h)
                    a = (x_next - 2 * x + x_prev) / (h * h)
                    Y[k] = out(x, v, a)
                    if fields:
                        X[k], V[k], A[k] = x, v, a
                    x_prev, x = x, x_next
                    if k % stride == 0:
                        bar.update(stride)
        counters = {"steps": n_t - 1, "factorizations": n_fact + 1, "solves": n_t + 1, "wall_time": timer.elapsed,
                    "omega_max": w, "dt_critical": crit}
        if fields:
            return Solution(Y, X, V, A, counters)
        return Solution(Y, counters=counters)


def _is_diagonal(A) -> bool:
    if sp.issparse(A):
        A = sp.coo_array(A)
        return bool(np.all((A.row == A.col) | (A.data == 0)))
    A = np.asarray(A)
    return bool(np.count_nonzero(A - np.diag(np.diag(A))) == 0)
