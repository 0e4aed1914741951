"""The figure of a test design: Q_eff against omega_i as measured, and the response against the noise floor.

:func:`design_plot` draws one :class:`~febeam.experiment.design.ModeDesign`
on two Axes and returns the Figure (a new one when ``axes`` is None).
"""

from __future__ import annotations

import numpy as np


def design_plot(mode_design, axes=None):
    """Q_eff against omega_i (median, 5-95 % band, noise-free) and the envelope against the noise floor.

    Parameters
    ----------
    mode_design : ModeDesign
        One mode of a :class:`~febeam.experiment.design.DesignResult`.
    axes : sequence of two matplotlib Axes, optional
        Where to draw (default: a new Figure with two panels side by side).

    Returns
    -------
    matplotlib.figure.Figure
        Left: Q_eff [-] against omega_i [rad/s] on a log scale: the Monte
        Carlo median with its 5-95 % band, the noise-free values over the
        whole record and over the usable record, omega_i* with its ±1 sd
        spread.  Right: the noise-free envelope of the recorded response
        against time [s] on a log scale, the noise rms, the fitted decay and
        the usable record T_u.
    """
    from .figures import fixed_figure, finish_axes

    m = mode_design
    if axes is None:
        fig = fixed_figure((11.0, 4.2), margins=(0.75, 0.15, 0.55, 0.32))
        gap = 0.8  # [in] for the tick labels (10^-6) and the label of the right panel's y axis
        fig.subplots_adjust(wspace=gap / ((11.0 - 0.75 - 0.15 - gap) / 2))
        ax_q, ax_e = fig.subplots(1, 2)
    else:
        ax_q, ax_e = axes
        fig = ax_q.figure
    pts = [p for p in m.curve if p.q_median is not None]
    w = np.array([p.omega_i for p in m.curve])
    near = np.abs(w - m.omega_i_star) <= 6 * max(m.omega_i_star_sd, 1.0 / max(m.stop, 1e-12))
    local = [p for p in pts if near[list(m.curve).index(p)]]
    show = local if len(local) >= 3 else pts
    wq = np.array([p.omega_i for p in show])
    ax_q.fill_between(wq, [p.q_low for p in show], [p.q_high for p in show], color="C0", alpha=0.25,
                      label="as measured: 5-95 %")
    ax_q.plot(wq, [p.q_median for p in show], "o-", color="C0", ms=3, label="as measured: median")
    ideal = [(p.omega_i, p.q_ideal_usable) for p in m.curve if p.q_ideal_usable is not None and p in show]
    if ideal:
        ax_q.plot(*zip(*ideal), "--", color="C1", label=f"noise-free, record to T_u = {m.stop:.3g} s")
    full = [(p.omega_i, p.q_ideal) for p in m.curve if p.q_ideal is not None and p in show]
    if full:
        ax_q.plot(*zip(*full), ":", color="C2", label=f"noise-free, whole record {m.record_length:.3g} s")
    ax_q.axvline(m.omega_i_star, color="k", lw=0.8)
    if m.omega_i_star_sd > 0:
        ax_q.axvspan(m.omega_i_star - m.omega_i_star_sd, m.omega_i_star + m.omega_i_star_sd, color="k",
                     alpha=0.08, label="omega_i* ± 1 sd (measured zeta)")
    ax_q.set_yscale("log")
    ax_q.set_xlabel("omega_i [rad/s]")
    ax_q.set_ylabel("Q_eff [-]")
    ax_q.set_title(f"mode {m.mode}: Q_eff against omega_i", y=1.0)  # y given: not moved after measuring ticks
    ax_q.legend(fontsize=7)
    ax_e.semilogy(m.envelope_t, m.envelope, color="C0", lw=1, label=f"{m.response_quantity} envelope (noise-free)")
    t = np.asarray(m.envelope_t)
    ax_e.semilogy(t, m.envelope_amplitude * np.exp(-m.omega_i_star * t), "--", color="C1", lw=0.8,
                  label=f"fit {m.envelope_amplitude:.3g} e^(-{m.omega_i_star:.4g} t)")
    ax_e.axhline(m.noise_rms, color="C3", label=f"noise rms {m.noise_rms:.3g} {m.response_unit}")
    if np.isfinite(m.usable_record) and m.usable_record <= t[-1]:
        ax_e.axvline(m.usable_record, color="k", ls=":", label=f"T_u = {m.usable_record:.3g} s")
    floor = max(m.noise_rms, float(np.max(m.envelope)) * 1e-12) / 100
    ax_e.set_ylim(floor, float(np.max(m.envelope)) * 3)
    ax_e.set_xlabel("t [s]")
    ax_e.set_ylabel(f"{m.response_quantity} [{m.response_unit}]")
    ax_e.set_title("response against the noise floor", y=1.0)
    ax_e.legend(fontsize=7)
    finish_axes(ax_q)
    finish_axes(ax_e)
    return fig

