"""run_experiment and its exact modal engine against closed forms."""

import math

import numpy as np
import pytest

import febeam
from febeam.errors import AnalysisError
from febeam.experiment import modal_response, run_experiment
from febeam.modelfile import load_model

MODELS = __import__("pathlib").Path(__file__).resolve().parents[1] / "models"


def _sdof_closed_form(t, m, k, c, F0, w):
    """Exact response from rest of m x'' + c x' + k x = F0 sin(w t) (underdamped)."""
    wn = math.sqrt(k / m)
    z = c / (2 * m * wn)
    wd = wn * math.sqrt(1 - z * z)
    D = (k - m * w * w) ** 2 + (c * w) ** 2
    a = F0 * (k - m * w * w) / D  # sin coefficient of the steady state
    b = -F0 * c * w / D           # cos coefficient
    A = -b                         # x(0) = 0
    B = (-a * w + z * wn * A) / wd  # x'(0) = 0
    return a * np.sin(w * t) + b * np.cos(w * t) + np.exp(-z * wn * t) * (A * np.cos(wd * t) + B * np.sin(wd * t))


def test_modal_response_matches_the_sdof_closed_form_at_second_order():
    s = febeam.sdof(1.0, 1e4, 10.0)
    errs = []
    for dt in (2e-3, 1e-3, 5e-4):
        t = np.arange(int(round(1.0 / dt)) + 1) * dt
        y, _ = modal_response(s, np.array([1.0]), t, np.sin(99.87 * t), np.array([1.0]))
        ref = _sdof_closed_form(t, 1.0, 1e4, 10.0, 1.0, 99.87)
        errs.append(np.abs(y - ref).max() / np.abs(ref).max())
    rates = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    np.testing.assert_allclose(rates, 2.0, atol=0.1)
    assert errs[-1] < (99.87 * 5e-4) ** 2 / 4  # FOH error of the sampled sine, O((w dt)^2)


def test_shifted_frame_gives_the_paper_peak_amplitude():
    # At omega_i = omega_i* and omega0 = omega_r*, x(t) = F0 t e^(-wi t) sin(wr t) / (2 m wr): X_max of eq. 2-18
    m, k, c = 1.0, 1e4, 10.0
    wi = c / (2 * m)
    wr = math.sqrt(k / m - wi**2)
    t = np.arange(20001) * 1e-4
    z, _ = modal_response(febeam.sdof(m, k, c), np.array([1.0]), t, np.sin(wr * t), np.array([1.0]), shift=wi)
    x = np.exp(-wi * t) * z
    assert np.abs(x).max() == pytest.approx(1 / (2 * math.e * m * wr * wi), rel=2e-3)
    # z'' + wr^2 z = sin(wr t)/m from rest: z = (sin(wr t) - wr t cos(wr t)) / (2 m wr^2), undamped resonance
    z_exact = (np.sin(wr * t) - wr * t * np.cos(wr * t)) / (2 * m * wr**2)
    assert np.abs(z - z_exact).max() < 1e-3 * np.abs(z_exact).max()


def test_acrylic_run_reproduces_the_papers_trend():
    run = run_experiment(load_model(MODELS / "acrylic.toml"), duration=2.0, dt=2e-4)
    assert [s.omega_i for s in run.simulations][:2] == [0.0, 7.0]
    assert run.omega_i_star == pytest.approx(0.02837 * 549.2, rel=2e-3)
    q = [s.q_eff for s in run.simulations]
    # omega_i = 0: the damped FRF, Q = sqrt(1 - 2 zeta^2) / (2 zeta sqrt(1 - zeta^2)) ~ 17.6 (eq. 2-5)
    zeta = run.poles.zeta[0]
    assert q[0] == pytest.approx(math.sqrt(1 - 2 * zeta**2) / (2 * zeta * math.sqrt(1 - zeta**2)), rel=0.01)
    assert q[0] < q[1] < q[2]
    # at omega_i* the width is set by the record: proportional to 1/T (Q_eff ~ T)
    run2 = run_experiment(load_model(MODELS / "acrylic.toml"), duration=4.0, dt=2e-4, animate=False)
    assert run2.simulations[-1].q_eff / run.simulations[-1].q_eff == pytest.approx(2.0, rel=0.1)
    assert run.ratio(run.simulations[0]) == 1.0
    assert run.simulations[0].w_frames.shape[1] == 41


def test_run_experiment_rejects_bad_input():
    model = load_model(MODELS / "acrylic.toml")
    with pytest.raises(AnalysisError, match="dt = 0.01 s gives only"):
        run_experiment(model, dt=0.01)
    with pytest.raises(AnalysisError, match="omega_i must be >= 0"):
        run_experiment(model, omega_i=[-1.0], duration=0.5)
    with pytest.raises(AnalysisError, match="overflows"):
        run_experiment(model, omega_i=[100.0], duration=10.0)
