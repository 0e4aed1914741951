"""Figures: each returns its Figure, axes have units, marks match closed forms."""

import numpy as np
import pytest
from matplotlib.figure import Figure

import febeam
from febeam.viz import figures
from febeam.viz.rerun_log import FrfCurve, Trace


def _labels_have_units(fig):
    for ax in fig.axes:
        for lab in (ax.get_xlabel(), ax.get_ylabel()):
            assert lab and ("[" in lab or "(" in lab), f"axis label without a unit: {lab!r}"


def _legend_texts(ax):
    return [t.get_text() for t in ax.get_legend().get_texts()]


@pytest.fixture(scope="module")
def beam_system():
    return febeam.Beam.rectangular(0.13, 0.02, 4.76e-3, 4.35e9, 1180, n_elements=20).system()


def test_envelope_marks_match_the_closed_form():
    # x(t) = A t e^(-a t) sin(w t): envelope A t e^(-a t), maximum A / (a e) at t = 1/a (eq. 2-18 form)
    A, a, w = 2e-3, 5.0, 99.87
    t = np.arange(0, 1.0, 1e-4)
    x = A * t * np.exp(-a * t) * np.sin(w * t)
    env = figures.hilbert_envelope(x)
    k = np.argmax(env)
    assert env[k] == pytest.approx(A / (a * np.e), rel=2e-3)
    assert t[k] == pytest.approx(1 / a, abs=5e-3)
    fig = figures.envelope_plot(t, x, x_max_theory=A / (a * np.e), t_max_theory=1 / a)
    assert isinstance(fig, Figure)
    _labels_have_units(fig)
    texts = " ".join(_legend_texts(fig.axes[0]))
    assert "Hilbert envelope" in texts and "X_max" in texts and "t_max = 0.2" in texts


def test_frf_plot_normalises_every_curve():
    w = np.linspace(50, 150, 501)
    curves = [FrfCurve(wi, w, 1 / np.abs(1e4 - w**2 + 2j * (5 - wi) * w + 1e-3), q_eff=q)
              for wi, q in ((0, 10.0), (5, 1000.0))]
    fig = figures.frf_plot(curves, omega_r=99.87)
    ax = fig.axes[0]
    peaks = [line.get_ydata().max() for line in ax.get_lines()[:2]]
    np.testing.assert_allclose(peaks, 1.0)
    _labels_have_units(fig)
    assert any("Q_eff = 1000" in s for s in _legend_texts(ax))


def test_qeff_plots_on_given_axes():
    from matplotlib.figure import Figure as F

    fig = F()
    ax1, ax2 = fig.subplots(1, 2)
    assert figures.qeff_omega_i_plot([0, 2.5, 5, 7.5], [10, 30, 800, 25], ax=ax1, omega_i_star=5.0) is fig
    T = np.arange(10.0, 101.0, 10.0)
    assert figures.qeff_record_length_plot(T, 31.4 * T, ax=ax2, omega_i=5.0) is fig
    assert "31.4 per s" in " ".join(_legend_texts(ax2))
    _labels_have_units(fig)


def test_model_figures(beam_system, tmp_path):
    modal = febeam.modes(beam_system, 3)
    damped = beam_system.with_rayleigh(0.0, 2 * 0.028 / 549.2)
    poles = febeam.poles(damped, 3)
    for fig in (figures.mode_shapes_plot(beam_system, modal), figures.pole_map_plot(poles, highlight=1)):
        assert isinstance(fig, Figure)
        _labels_have_units(fig)
        assert fig.axes[0].get_legend() is not None
    path = figures.save_figure(figures.mode_shapes_plot(beam_system, modal), tmp_path / "modes.png")
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert [p.name for p in tmp_path.iterdir()] == ["modes.png"]


def test_convergence_plot_shows_the_fourth_order_slope():
    beam = febeam.Beam.rectangular(0.13, 0.02, 4.76e-3, 4.35e9, 1180, n_elements=4)
    ns = np.array([2, 4, 8, 16])
    exact = [beam.analytic_frequency(bl) for bl in (1.875104068711961, 4.694091132974174)]
    omega = np.array([febeam.modes(beam.refined(int(n)).system(), 2).omega for n in ns])
    fig = figures.convergence_plot(ns, omega, exact)
    texts = _legend_texts(fig.axes[0])
    slope1 = float(texts[0].split("slope ")[1].rstrip(")"))
    assert slope1 == pytest.approx(4.0, abs=0.3)
    _labels_have_units(fig)


def test_response_plot_zooms_the_signals_and_draws_the_envelopes_on_a_log_scale():
    a, w = 2.0, 50.0
    t = np.linspace(0, 5, 20001)
    tr = Trace(a, t, np.sin(w * t) * np.exp(-a * t), np.sin(w * t), output="tip")
    fig = figures.response_plot(tr, t_shown=1.0)
    assert len(fig.axes) == 5
    for ax in fig.axes[:4]:
        assert ax.get_lines()[0].get_xdata().max() <= 1.0
    z = fig.axes[1].get_lines()[0].get_ydata()
    np.testing.assert_allclose(z, 1e3 * np.sin(w * t[t <= 1.0]), atol=1e-9)  # z = e^(a t) x [mm]
    env = fig.axes[4]
    assert env.get_yscale() == "log"
    tx, px = env.get_lines()[0].get_data()
    half = 0.5 * (tx[1] - tx[0])
    assert tx.max() >= 5.0 - 2 * half  # the whole record
    # the envelope of x is e^(-a t): the peak of a block lies within its half length of the centre
    assert np.all(px <= np.exp(-a * (tx - half)) + 1e-12) and np.all(px >= np.exp(-a * (tx + half)) * 0.99)
    for ax in fig.axes:  # the upper three share the time axis of the fourth
        assert "[" in ax.get_ylabel()
    assert all("[s]" in ax.get_xlabel() for ax in fig.axes[3:])


def test_peak_envelope_of_a_decaying_sine():
    t = np.arange(0, 2.0, 1e-4)
    tm, peak = figures.peak_envelope(t, 3e-3 * np.exp(-4.0 * t) * np.sin(300 * t))
    size = (tm[1] - tm[0])
    assert size >= 2 * (2 * np.pi / 300) - 1e-4  # at least two periods per block
    np.testing.assert_allclose(peak, 3e-3 * np.exp(-4.0 * tm), rtol=4.0 * size)


def test_qeff_plot_draws_a_dense_curve_its_optimum_and_the_simulated_points():
    wi = np.linspace(0, 10, 101)
    q = 1 / (np.abs(wi - 5.2) + 0.01)
    fig = figures.qeff_omega_i_plot(wi, q, omega_i_star=5.0, simulated=([0, 5], [0.2, 90]))
    ax = fig.axes[0]
    texts = " ".join(_legend_texts(ax))
    assert "optimum of this record: ωi = 5.2 rad/s" in texts and "ωi* = ζωn = 5 rad/s" in texts
    assert ax.get_yscale() == "log" and ax.get_xlim()[1] >= 10
    _labels_have_units(fig)


def test_envelope_plot_draws_the_theory_line_and_its_note():
    A, a, w = 2e-3, 5.0, 99.87
    t = np.arange(0, 1.0, 1e-4)
    fig = figures.envelope_plot(t, A * t * np.exp(-a * t) * np.sin(w * t), theory=(t, A * t * np.exp(-a * t)),
                                theory_label="eq. 2-18", x_max_theory=A / (a * np.e), t_max_theory=1 / a,
                                note="a note")
    ax = fig.axes[0]
    line = [ln for ln in ax.get_lines() if ln.get_label() == "eq. 2-18"][0]
    assert line.get_ydata().max() == pytest.approx(1e3 * A / (a * np.e), rel=1e-6)
    assert any(tx.get_text() == "a note" for tx in ax.texts)


def test_frf_plot_states_the_record_length_and_resolution():
    w = np.linspace(90, 110, 2001)
    c = FrfCurve(5.0, w, np.abs(np.sinc((w - 100) * 10 / (2 * np.pi))), q_eff=100.0, omega_peak=100.0, bandwidth=0.56)
    fig = figures.frf_plot([c], record_length=10.0)
    text = " ".join(t.get_text() for t in fig.axes[0].texts)
    assert "T = 10 s" in text and "2π/T = 0.628 rad/s" in text and "every 0.01 rad/s" in text
    assert "not damping" in text
    (inset,) = fig.axes[0].child_axes  # the zoomed inset on the sharpest peak
    lo, hi = inset.get_lines()[0].get_xdata()[[0, -1]]
    assert lo == pytest.approx(100 - 4 * 0.56, abs=0.01) and hi == pytest.approx(100 + 4 * 0.56, abs=0.01)


def test_mode_shapes_plot_uses_the_vtu_display_scale(beam_system):
    modal = febeam.modes(beam_system, 3)
    fig = figures.mode_shapes_plot(beam_system, modal)
    ax = fig.axes[0]
    for line in ax.get_lines()[:3]:  # peak |w| = 10 % of L = 13 mm (the cantilever's tip is a node)
        assert np.abs(line.get_ydata()).max() == pytest.approx(13.0, rel=1e-9)
    assert "10% of L" in ax.get_title() and "mode_j_mass_normalised" in ax.get_title()


def test_a_long_record_is_drawn_from_its_column_extremes():
    # 4e5 samples on a 6.5 in panel: far more than the 300 columns per inch the line is reduced to
    t = np.arange(400_000) * 2.5e-5
    x = 1e-3 * np.exp(-0.5 * t) * np.sin(2 * np.pi * 2000.0 * t)
    fig = figures.response_plot(Trace(0.5, t, x, np.sin(t), output="tip"))
    tx, y = fig.axes[0].get_lines()[0].get_data()
    columns = int(np.ceil(fig.axes[0].get_position().width * fig.get_figwidth() * figures.LINE_RESOLUTION))
    assert len(tx) <= 4 * columns < len(t) / 10
    assert tx[0] == t[0] and tx[-1] == t[-1]  # the endpoints
    assert y.max() == 1e3 * x.max() and y.min() == 1e3 * x.min()  # the extremes, as drawn in mm
    np.testing.assert_array_equal(y, 1e3 * x[np.searchsorted(t, tx)])  # samples of the record, not averages


def _inside(fig):
    """The figure has no layout engine (one draw per save) and all its text lies inside it."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    assert fig.get_layout_engine() is None
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    box = fig.get_tightbbox(canvas.get_renderer())  # [in]: every label, legend, note and title
    W, H = fig.get_size_inches()
    assert box.x0 >= 0 and box.y0 >= 0 and box.x1 <= W and box.y1 <= H, (box, W, H)


def test_the_fixed_margins_hold_every_label(beam_system):
    w = np.linspace(90, 110, 2001)
    c = FrfCurve(5.0, w, np.abs(np.sinc((w - 100) * 10 / (2 * np.pi))), q_eff=100.0, omega_peak=100.0, bandwidth=0.56)
    _inside(figures.frf_plot([c], record_length=10.0))
    _inside(figures.frf_plot([c], normalise=False))
    A, a = 2e-3, 5.0
    t = np.arange(0, 1.0, 1e-4)
    _inside(figures.envelope_plot(t, A * t * np.exp(-a * t) * np.sin(99.87 * t), theory=(t, A * t * np.exp(-a * t)),
                                  x_max_theory=A / (a * np.e), t_max_theory=1 / a, note="a note on the drive"))
    wi = np.linspace(0, 10, 101)
    _inside(figures.qeff_omega_i_plot(wi, 1 / (np.abs(wi - 5.2) + 1e-3), omega_i_star=5.0))  # log y up to 1e3
    tr = Trace(2.0, t, -0.1234 * np.sin(50 * t) * np.exp(-2 * t), -4e3 * np.sin(50 * t), output="tip")  # f to 3e4: ticks "−20000"
    _inside(figures.response_plot(tr, t_shown=0.5))
    damped = beam_system.with_rayleigh(0.0, 2 * 0.028 / 549.2)
    _inside(figures.mode_shapes_plot(beam_system, febeam.modes(beam_system, 6), poles=febeam.poles(damped, 6)))
    _inside(figures.pole_map_plot(febeam.poles(damped, 6), highlight=1))


def test_response_plot_in_a_figure_that_lays_itself_out():
    import io

    t = np.linspace(0, 1, 2001)
    fig = Figure(figsize=(7.5, 9.0), layout="constrained")
    assert figures.response_plot(Trace(1.0, t, np.sin(50 * t), np.cos(50 * t)), fig=fig) is fig
    assert len(fig.axes) == 5 and fig.get_layout_engine() is not None
    fig.savefig(io.BytesIO(), format="png")
    tops = [ax.get_position().y1 for ax in fig.axes]
    assert tops == sorted(tops, reverse=True)  # stacked, top to bottom


def test_a_q_eff_curve_with_nothing_measured_says_so():
    # a record too short for any peak (febeam run --duration 0.001): every Q_eff is nan; the figure is drawn,
    # with the reason in it, where it used to fail on an empty array
    import math

    fig = figures.qeff_omega_i_plot([0.0, 5.0, 10.0], [math.nan] * 3, omega_i_star=5.0)
    texts = [t.get_text() for t in fig.axes[0].texts]
    assert texts == ["no Q_eff could be read at any ωi of this curve"]
    assert fig.axes[0].get_xlim() == (0.0, 6.25)  # 0 to 1.25 omega_i*: no measured point widens it
