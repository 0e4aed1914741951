"""The stabilisation diagram of an impact-test identification (matplotlib)."""

from __future__ import annotations

import numpy as np

from .figures import _axes, finish_axes


def stabilisation_plot(stab, ax=None, *, omega=None, H=None, chosen=None):
    """Draw LSCF poles against model order, over the FRF magnitude.

    Parameters
    ----------
    stab : febeam.identify.impact.Stabilisation
        The poles at each order.
    ax : matplotlib Axes, optional
        Where to draw; default a new Figure.
    omega : array_like, shape (n_freq,), optional
        Frequencies of the FRF to draw behind the poles [rad/s].
    H : array_like, shape (n_freq,), optional
        The FRF (its magnitude is drawn on a log axis on the right).
    chosen : sequence of float, optional
        Natural frequencies of the chosen poles [rad/s], marked by vertical lines.

    Returns
    -------
    matplotlib.figure.Figure
    """
    ax = _axes(ax)
    for n, w, s in zip(stab.orders, stab.omega_n, stab.stable):
        ax.plot(w[~s], np.full((~s).sum(), n), "o", mfc="none", color="0.6", ms=4)
        ax.plot(w[s], np.full(s.sum(), n), "s", color="C0", ms=4)
    ax.plot([], [], "s", color="C0", label="stable in omega_n and zeta")
    ax.plot([], [], "o", mfc="none", color="0.6", label="new or moving")
    for wc in chosen or ():
        ax.axvline(wc, color="C3", lw=0.8)
    ax.set_xlim(*stab.band)
    ax.set_xlabel("natural frequency omega_n [rad/s]")
    ax.set_ylabel("model order")
    if omega is not None and H is not None:
        w = np.asarray(omega, dtype=float)
        keep = (w >= stab.band[0]) & (w <= stab.band[1])
        twin = ax.twinx()
        twin.semilogy(w[keep], np.abs(np.asarray(H))[keep], color="C1", lw=0.8)
        twin.set_ylabel("|H|")
        finish_axes(twin)
    ax.legend(loc="upper left", fontsize="small")
    finish_axes(ax)
    return ax.figure
