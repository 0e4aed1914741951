"""The analytic signal ``x + i H[x]`` of a real record, and its modulus (the Hilbert envelope).

The discrete construction (Marple 1999, as :func:`scipy.signal.hilbert`): the
FFT of the record, the negative frequencies set to zero, the positive ones
doubled, DC (and, for an even length, the Nyquist bin) kept once, then the
inverse FFT.  Written on :mod:`numpy.fft` alone, so that the envelope does not
import :mod:`scipy.signal` (and with it :mod:`scipy.stats`, ~0.7 s) nor :mod:`scipy.fft`
(and with it :mod:`scipy.special`, ~0.07 s).
"""

from __future__ import annotations

import numpy as np

from ..errors import AnalysisError


def analytic_signal(x) -> np.ndarray:
    """Analytic signal of the real record ``x`` along its last axis.

    Parameters
    ----------
    x : array_like, real, shape (..., n)
        Samples of a real signal (any unit), n >= 1.

    Returns
    -------
    ndarray, complex, shape (..., n)
        ``x + i H[x]`` (same unit as ``x``): its real part is ``x``, its
        imaginary part the discrete Hilbert transform of ``x``.

    Raises
    ------
    AnalysisError
        ``x`` is complex or has no samples.
    """
    x = np.asarray(x)
    if np.iscomplexobj(x):
        raise AnalysisError(f"the analytic signal needs a real record, got dtype {x.dtype}")
    x = np.asarray(x, dtype=float)
    if x.ndim == 0 or x.shape[-1] == 0:
        raise AnalysisError(f"the analytic signal needs at least one sample, got shape {x.shape}")
    n = x.shape[-1]
    h = np.zeros(n)
    h[0] = 1.0
    if n % 2 == 0:
        h[n // 2] = 1.0  # Nyquist, kept once
        h[1:n // 2] = 2.0
    else:
        h[1:(n + 1) // 2] = 2.0
    return np.fft.ifft(np.fft.fft(x, axis=-1) * h, axis=-1)


def hilbert_envelope(x) -> np.ndarray:
    """``|x + i H[x]|``: the Hilbert envelope of the real record ``x`` (same shape and unit as ``x``)."""
    return np.abs(analytic_signal(x))
