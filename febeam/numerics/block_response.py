r"""Outputs of a diagonal linear recurrence, a block of steps at a time, as matrix products (BLAS).

The recurrence is that of first-order modal coordinates advanced exactly over a step h,

.. math:: \eta_j[n+1] = \mu_j \eta_j[n] + u_j[n], \qquad \mu_j = e^{\lambda_j h},
          \qquad u_j[n] = \sum_p w_{jp}\, x_p[n],

driven by real input sequences :math:`x_p` (a load's samples, or the real and imaginary parts of
:math:`e^{s t_n}`) and read through a few outputs :math:`y_c[n] = \mathrm{Re}\sum_j W_{jc}\eta_j[n]`.
Over a block of L steps from step :math:`a`,

.. math:: y_c[a + 1 + i] = \mathrm{Re}\sum_j W_{jc}\,\mu_j^{i+1}\eta_j[a]
          + \sum_p \sum_{i' \le i} h_{pc}[i - i']\, x_p[a + i'], \qquad
          h_{pc}[d] = \mathrm{Re}\sum_j W_{jc} w_{jp}\,\mu_j^d,

the initial-state part one product (blocks x m) @ (m x L) and the forced part one product
(blocks x P L) @ (P L x L) with the lower-triangular Toeplitz matrices of :math:`h_{pc}`; the
states at the block starts follow from the recurrence over blocks
:math:`\eta[a + L] = \mu^L\eta[a] + \sum_{i'} \mu^{L - 1 - i'} u[a + i']`, whose inputs are one more
product and which is solved by a parallel prefix scan (log2 of the blocks vectorised passes, each
multiplying by :math:`\mu^{L d}`, :math:`|\mu| \le 1` for decaying coordinates: no growth of
round-off).  Every power is :math:`e^{\lambda_j h k}` evaluated directly, never a repeated product.
Only the returned samples (every ``every``-th) are formed: the Toeplitz matrices keep their
columns only (L is a multiple of ``every``, so every block has its returned samples at the same
places).  Cost per step, for :math:`n_c` outputs: :math:`P\,n_c L/\text{every} + 2m(P + n_c/\text{every})`
real multiply-adds in BLAS products; memory: the outputs plus a working set of a few times
:data:`CHUNK_STEPS` x P values.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

__all__ = ["BlockInputs", "block_length", "forced_outputs"]

#: Steps of one time chunk (its inputs, nb x P L values, are generated at once).
CHUNK_STEPS = 1 << 16
#: Block length L (rounded to a multiple of the decimation) when every sample is returned.
BLOCK = 64


@dataclass(frozen=True, eq=False)
class BlockInputs:
    """The driving terms of the recurrence over a span of steps.

    Attributes
    ----------
    weights : ndarray, complex, shape (m, P)
        :math:`w_{jp}`: input weight of sequence p into coordinate j (per step).
    samples : callable
        ``samples(lo, hi)`` -> real array (P, hi - lo): :math:`x_p[n]` for ``lo <= n < hi``.
    impulses : sequence of (int, ndarray)
        Extra increments ``(k, delta)``: :math:`u_j[k] \\mathrel{+}= \\delta_j` (delta complex, shape (m,)).
    """

    weights: np.ndarray
    samples: Callable[[int, int], np.ndarray]
    impulses: tuple = ()


def block_length(every: int) -> int:
    """Steps per block for outputs at every ``every``-th sample: a multiple of ``every`` near :data:`BLOCK`."""
    return every * max(1, round(BLOCK / every))


def forced_outputs(out: np.ndarray, W: np.ndarray, lam: np.ndarray, h: float, eta: np.ndarray, a: int, b: int,
                   last: int, every: int, inputs: BlockInputs) -> tuple[int, np.ndarray | None]:
    """Add the outputs at the samples ``a < n <= end`` to ``out``; the recurrence is driven over steps ``a <= n < b``.

    Parameters
    ----------
    out : ndarray, float, shape (n_rows, n_cols)
        Outputs at the samples ``0, every, 2 every, ...`` (row r is sample ``r every``); added to.
    W : ndarray, complex, shape (m, n_cols)
        Output weights: :math:`y_c = \\mathrm{Re}\\sum_j W_{jc}\\eta_j`.
    lam : ndarray, complex, shape (m,)
        Rates :math:`\\lambda_j` [1/s].
    h : float
        Step [s].
    eta : ndarray, complex, shape (m,)
        The coordinates at sample ``a``.
    a, b : int
        Steps ``a <= n < b`` carry the inputs (zero from ``b`` on).
    last : int
        Index of the record's last sample (no output is formed beyond it).
    every : int
        Decimation of the outputs.
    inputs : BlockInputs
        The inputs.

    Returns
    -------
    end : int
        The sample up to which the outputs were added: the end of the last whole block
        (at or after ``b``), or ``last``.
    state : ndarray, complex, shape (m,), or None
        The coordinates at sample ``end`` (None when the blocks reached past ``last``).
    """
    lam = np.asarray(lam, dtype=complex)
    m, n_cols = W.shape
    L = block_length(every)
    n_blocks = -(-(b - a) // L)
    end = a + n_blocks * L
    z = lam * h
    wts = inputs.weights
    n_p = wts.shape[1]
    i0 = (-(a + 1)) % every  # block positions i of the returned samples a + 1 + i
    pos = np.arange(i0, L, every)
    n_c = len(pos)
    lags = np.arange(L)
    power = np.exp(np.multiply.outer(lags, z))  # mu^d, d = 0..L-1, (L, m)
    # Toeplitz blocks: T[p L + i', c n_c + q] = h_pc[pos_q - i'] (0 above the diagonal)
    H = np.real(power @ (W[:, None, :] * wts[:, :, None]).reshape(m, n_p * n_cols))  # (L, P n_cols): h_pc[d]
    H = H.reshape(L, n_p, n_cols)
    D = pos[None, :] - lags[:, None]  # (L, n_c)
    T = np.where((D >= 0)[:, None, None, :], H[np.clip(D, 0, None)].transpose(0, 2, 3, 1), 0.0)  # (i', P, cols, q)
    T = np.ascontiguousarray(T.transpose(1, 0, 2, 3)).reshape(n_p * L, n_cols * n_c)
    # State inputs: R[p L + i', j] = w_jp mu_j^(L-1-i'), as real columns (re, im interleaved)
    R = np.ascontiguousarray((power[::-1][None, :, :] * wts.T[:, None, :]).reshape(n_p * L, m))
    Rf = R.view(np.float64)
    # Initial-state part: E[j, c n_c + q] = W_jc mu_j^(pos_q + 1), as rows (re, -im) interleaved
    E = (W[:, :, None] * np.exp(np.multiply.outer(z, pos + 1))[:, None, :]).reshape(m, n_cols * n_c)
    Ef = np.empty((2 * m, n_cols * n_c))
    Ef[0::2], Ef[1::2] = E.real, -E.imag
    A_L = z * L  # log of mu^L
    per_chunk = max(1, CHUNK_STEPS // L)
    last_row = last // every
    state = np.asarray(eta, dtype=complex).copy()
    imp = [(int(k), np.asarray(d, dtype=complex)) for k, d in inputs.impulses if a <= k < b]
    for c0 in range(0, n_blocks, per_chunk):
        nb = min(per_chunk, n_blocks - c0)
        lo = a + c0 * L
        hi = lo + nb * L
        X = np.zeros((n_p, nb * L))
        if lo < b:
            X[:, : min(hi, b) - lo] = inputs.samples(lo, min(hi, b))
        X = np.ascontiguousarray(X.reshape(n_p, nb, L).transpose(1, 0, 2)).reshape(nb, n_p * L)
        C = (X @ Rf).view(np.complex128)  # (nb, m): inputs of the recurrence over blocks
        Y = X @ T  # (nb, n_cols n_c): forced part
        for k, d in imp:
            if lo <= k < hi:
                blk, ik = divmod(k - lo, L)
                C[blk] += d * np.exp(z * (L - 1 - ik))
                q = pos >= ik
                resp = np.real((W * d[:, None]).T @ np.exp(np.multiply.outer(z, pos[q] - ik)))  # (cols, q)
                Y[blk].reshape(n_cols, n_c)[:, q] += resp
        S = np.empty((nb + 1, m), dtype=complex)  # states at the block starts, by a prefix scan
        S[0] = state
        S[1:] = C
        step = 1
        while step <= nb:
            S[step:] = S[step:] + np.exp(A_L * step) * S[:-step]
            step *= 2
        Y += S[:-1].view(np.float64) @ Ef
        state = S[-1]
        r0 = (lo + 1 + i0) // every  # row of the chunk's first returned sample
        rows = min(nb * n_c, last_row + 1 - r0)
        if rows > 0:
            out[r0 : r0 + rows] += Y.reshape(nb, n_cols, n_c).transpose(0, 2, 1).reshape(nb * n_c, n_cols)[:rows]
    if end > last:
        return last, None
    return end, state
