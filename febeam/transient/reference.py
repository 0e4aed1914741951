"""A slow, independent reference: the matrix exponential of the augmented state-space system.

Used by the tests and the benchmark to check the integrators.  The state
``y = (x, v)`` obeys ``y' = A y + [0; M^{-1} f(t)]``.  For a closed-form load
each exponential term ``e^{s t}`` is itself a state (``w' = s w``), so that
``expm`` of the augmented matrix advances the whole thing exactly; windows
that open or close inside a step are handled by splitting the step.  A
sampled load is taken as piecewise linear (first-order hold) by augmenting
with ``(g, g')``.  Dense: for systems of up to a few hundred DOFs.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla

from ..errors import AnalysisError
from .base import Problem, transformed_system


def expm_reference(problem: Problem) -> np.ndarray:
    """Outputs ``Y`` (n_t, n_out) of ``problem`` by matrix exponentials (see the module docstring)."""
    sys_ = transformed_system(problem.system, problem.shift)
    n = sys_.n_dof
    if n > 600:
        raise AnalysisError(f"expm_reference is dense; {n} DOFs is too many (at most 600)")
    M = sys_.dense("M")
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ sys_.dense("K"), -Minv @ sys_.dense("C")]])
    t = problem.times()
    h = problem.dt
    Bx = np.vstack([np.zeros((n, problem.B.shape[1])), Minv @ problem.B])  # (2n, n_loads)
    x0, v0 = problem.initial_state()
    y = np.concatenate([x0, v0]).astype(complex)
    closed = [l for l, s in enumerate(problem.signals) if s.pieces is not None]
    sampled = [l for l, s in enumerate(problem.signals) if s.pieces is None]
    # All exponential terms of all closed-form loads: (load, piece, amplitude, exponent).
    terms = []
    for l in closed:
        for pc in problem.signals[l].pieces:
            for A_, s_ in zip(pc.amp, pc.s):
                terms.append((l, pc.start, pc.stop, A_ / 2, s_))
                terms.append((l, pc.start, pc.stop, np.conj(A_) / 2, np.conj(s_)))
    K = len(terms)
    S = np.array([tm[4] for tm in terms], dtype=complex)
    Bw = np.column_stack([Bx[:, tm[0]] * tm[3] for tm in terms]) if K else np.zeros((2 * n, 0))
    ns = len(sampled)
    cache: dict[float, tuple] = {}

    def propagators(tau: float):
        key = round(tau / h, 14)
        if key not in cache:
            N = 2 * n + K + 2 * ns
            Aa = np.zeros((N, N), dtype=complex)
            Aa[: 2 * n, : 2 * n] = A
            Aa[: 2 * n, 2 * n : 2 * n + K] = Bw
            Aa[2 * n : 2 * n + K, 2 * n : 2 * n + K] = np.diag(S)
            if ns:
                Aa[: 2 * n, 2 * n + K : 2 * n + K + ns] = Bx[:, sampled]
                Aa[2 * n + K : 2 * n + K + ns, 2 * n + K + ns :] = np.eye(ns)
            E = sla.expm(Aa * tau)
            cache[key] = (E[: 2 * n, : 2 * n], E[: 2 * n, 2 * n : 2 * n + K], E[: 2 * n, 2 * n + K :])
        return cache[key]

    cuts = sorted({b for tm in terms for b in (tm[1], tm[2]) if np.isfinite(b)})
    Cx = np.hstack([problem.Cd, problem.Cv])
    Y = np.empty((len(t), problem.n_out))

    def out(yv: np.ndarray, k: int) -> np.ndarray:
        x, v = yv[:n].real, yv[n:].real
        a = Minv @ (problem.B @ G[k] - sys_.dense("K") @ x - sys_.dense("C") @ v)
        return Cx @ np.concatenate([x, v]) + problem.Ca @ a

    G = problem.samples()
    Y[0] = out(y, 0)
    for k in range(len(t) - 1):
        t0, t1 = t[k], t[k + 1]
        inner = [c for c in cuts if t0 < c < t1]
        edges = [t0, *inner, t1]
        for a, b in zip(edges[:-1], edges[1:]):
            tau = b - a
            Phi, Gw, Gs = propagators(tau if (a, b) != (t0, t1) else h)
            mid = 0.5 * (a + b)
            # each exponential term's state e^{s a} at the sub-step's start, 0 where its window is shut
            w = np.array([np.exp(tm[4] * a) if tm[1] <= mid < tm[2] else 0.0 for tm in terms], dtype=complex)
            y = Phi @ y + Gw @ w
            if ns:
                g0 = G[k, sampled]
                slope = (G[k + 1, sampled] - g0) / h
                g_a = g0 + slope * (a - t0)
                y = y + Gs @ np.concatenate([g_a, slope])
        Y[k + 1] = out(y, k + 1)
    return Y
