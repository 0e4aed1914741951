"""febeam design against independent references: the usable-record law of a free decay, the burst's
finite-record law (derived in febeam.frequency.burst_record), febeam run's Q_eff in the noise-free limit,
the measurement chain's own noise draws, seeded determinism and the 1/sqrt(n) convergence of the median."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

import febeam
from febeam.cli.main import main
from febeam.errors import AnalysisError, ModelError
from febeam.experiment import design as D
from febeam.frequency.burst_record import burst_window
from febeam.frequency.theory import record_limit, record_limit_divisor

BURST_HALF_WIDTH = record_limit_divisor("burst") / 4.0  # x_h, sin(x_h)/x_h = 1/sqrt(2)
from febeam.frequency.theory import lobe_half_width
from febeam.measurement import MeasurementChain, WhiteNoise, measure
from febeam.measurement.usable import usable_record

SDOF = """
[model]
name = "sdof_design"

[chain]          # omega_n = 100 rad/s, zeta = 0.02: omega_i* = 2 rad/s
m = [1.0]
k = [1.0e4]
c = [4.0]
labels = ["x1"]

[measured]
mode = 1
omega_n = [100.0, 100.0, 100.0]
zeta = [0.019, 0.020, 0.021]

[experiment]
excitation = "force"
dof = "x1"
signal = "burst"
omega0 = 99.98
cycles = 8
amplitude = 1.0
omega_i = [0.0, "optimal"]
duration = 4.0
dt = 1.0e-3
output = "x1"
target_mode = 1

[measurement]
record_length = 4.0

[measurement.response]
quantity = "velocity"
at = "x1"
noise_rms = 1.0e-4

[measurement.force]
noise_rms = 1.0e-4
"""


@pytest.fixture(scope="module")
def sdof_path(tmp_path_factory):
    p = tmp_path_factory.mktemp("design") / "sdof_design.toml"
    p.write_text(SDOF)
    return p


@pytest.fixture(scope="module")
def sdof(sdof_path):
    return febeam.load_model(sdof_path)


# ------------------------------------------------------------------- the laws
def test_burst_half_width_is_the_half_power_width_of_a_sampled_sinusoid():
    """Independent reference: the |DTFT| of a constant-amplitude cosine over T, read on a fine grid."""
    T, wd, dt = 10.0, 300.0, 4e-3
    t = np.arange(0, T, dt)
    w = np.linspace(wd - 1.0, wd + 1.0, 1001)
    Z = np.abs(np.exp(-1j * np.outer(w, t)) @ np.cos(wd * t)) * dt
    level, k = Z.max() / math.sqrt(2), int(np.argmax(Z))
    lo = k - int(np.argmax(Z[k::-1] < level))  # first sample below the level on either side
    hi = k + int(np.argmax(Z[k:] < level))
    w_lo = np.interp(level, [Z[lo], Z[lo + 1]], [w[lo], w[lo + 1]])
    w_hi = np.interp(level, [Z[hi], Z[hi - 1]], [w[hi], w[hi - 1]])
    width = w_hi - w_lo
    assert width * T == pytest.approx(4 * BURST_HALF_WIDTH, rel=2e-3)
    assert 4 * BURST_HALF_WIDTH == pytest.approx(5.566, abs=1e-3)
    assert float(record_limit(wd, T, "burst")) == pytest.approx(wd / width, rel=2e-3)
    # the lobe's shape is even in s = (omega_i - omega_i*) T and narrowest at s = 0
    assert lobe_half_width(burst_window, 0.0) == pytest.approx(2 * BURST_HALF_WIDTH, rel=1e-10)
    for s in (0.5, 2.0):
        assert lobe_half_width(burst_window, s) == pytest.approx(lobe_half_width(burst_window, -s), rel=1e-10)
        assert lobe_half_width(burst_window, s) > lobe_half_width(burst_window, 0.0)


def test_usable_record_of_a_pure_decay_is_ln_a_over_sigma_over_rate():
    A, rate, wd, sigma = 2.5, 3.0, 200.0, 1e-4
    t = np.arange(0.0, 3.0, 1e-4)
    y = A * np.exp(-rate * t) * np.cos(wd * t + 0.3)
    a = D.envelope_fit(t, y, 0.0, rate, 2 * math.pi / wd)
    assert a == pytest.approx(A, rel=1e-3)
    assert usable_record(a, sigma, rate) == pytest.approx(math.log(A / sigma) / rate, abs=1e-3)


# ------------------------------------------------------------------ the design
@pytest.fixture(scope="module")
def sdof_design(sdof):
    return febeam.design(sdof, n_mc=40, n_grid=3, seed=3)


def test_design_reports_the_pole_usable_record_and_burst_laws(sdof_design):
    m = sdof_design.mode(1)
    assert m.omega_i_star == pytest.approx(2.0, rel=1e-9)  # c / (2 m)
    assert m.omega_r_star == pytest.approx(math.sqrt(1e4 - 4.0), rel=1e-9)
    assert m.omega_i_star_sd == pytest.approx(100.0 * np.std([0.019, 0.02, 0.021], ddof=1), rel=1e-9)
    # usable record: ln(A/sigma)/(zeta omega_n) of the fitted envelope, inside the 4 s record
    assert m.noise_rms == pytest.approx(1e-4)
    assert m.usable_record == pytest.approx(math.log(m.envelope_amplitude / 1e-4) / 2.0, rel=1e-12)
    assert m.stop == pytest.approx(m.usable_record) and m.stop < 4.0
    # Q_eff over the whole record and over T_u against omega_d T' / 5.566, T' = T - t_b / 2
    t_b = 8 * math.pi / 99.98
    assert m.chosen.q_ideal == pytest.approx(float(record_limit(m.omega_r_star, 4.0 - t_b / 2, "burst")), rel=5e-3)
    assert m.chosen.q_ideal_usable == pytest.approx(float(record_limit(m.omega_r_star, m.stop - t_b / 2, "burst")),
                                                    rel=5e-3)
    # as measured: the median sits within the band, close to the noise-free value at T_u
    c = m.chosen
    assert c.q_low <= c.q_median <= c.q_high
    assert c.q_median == pytest.approx(c.q_ideal_usable, rel=0.05)
    assert c.q.shape == (40,) and not c.q.flags.writeable
    text = sdof_design.report()
    assert "usable record T_u" in text and "omega_i*" in text and "sdof_design" in repr(sdof_design)
    d = json.loads(json.dumps(sdof_design.as_dict()))
    assert d["modes"][0]["chosen"]["q_median"] == pytest.approx(c.q_median)


def test_a_fixed_seed_is_deterministic(sdof, sdof_design):
    again = febeam.design(sdof, n_mc=40, n_grid=3, seed=3)
    np.testing.assert_array_equal(again.mode(1).chosen.q, sdof_design.mode(1).chosen.q)
    other = febeam.design(sdof, n_mc=40, n_grid=3, seed=4)
    assert not np.array_equal(other.mode(1).chosen.q, sdof_design.mode(1).chosen.q)


def test_a_realisation_is_what_measure_records(sdof):
    """The Monte Carlo's additive noise is the chain's own: realisation k equals measure() with its generator."""
    plan = D._run._plan(sdof, (), None, None, 1, False, 1, 16)
    chain = sdof.measurement
    sensor = D._response_sensor(chain)
    wi = float(plan.poles.omega_i[0])
    node, _ = D._simulate_node(sdof.system, plan, wi, sensor, chain.noise_free().with_force())
    got, clipped = D._realisation(chain, {wi: node}, np.array([wi]), wi, 1.0, 1.0 / plan.dt,
                                  np.random.default_rng((0, 1, 5)))
    ref = measure(plan.t, {"velocity": node.motion["velocity"], "force": node.motion["force"]}, chain,
                  np.random.default_rng((0, 1, 5)))
    for name in ("response", "force"):
        np.testing.assert_array_equal(got[name], ref[name])
    assert clipped == 0


def test_the_noise_free_limit_is_febeam_run():
    """sigma -> 0: Q_eff of the design is febeam run's 17.602 / 31.974 / 980.55 for models/acrylic.toml."""
    model = febeam.load_model("models/acrylic.toml")
    quiet = MeasurementChain(tuple(dataclasses.replace(s, noise=WhiteNoise(rms=0.0), full_scale=None)
                                   for s in model.measurement.sensors),  # no noise, no quantisation
                             model.measurement.acquisition, model.measurement.processing)
    r = febeam.design(model, drive="file", chain=quiet, n_mc=1, n_grid=1, zeta_sd=0.0)
    m = r.mode(1)
    assert math.isinf(m.usable_record) and m.stop == pytest.approx(m.record_length)
    by_wi = {round(p.omega_i, 3): p for p in m.curve}
    for wi, q in ((0.0, 17.602), (7.0, 31.974), (round(m.omega_i_star, 3), 980.55)):
        p = by_wi[wi]
        assert p.q_ideal == pytest.approx(q, abs=0.6e-3 * q)
        # through the chain (velocity at 2560 Hz) without noise: displacement and velocity FRFs of a finite
        # record differ by the boundary term of the integration by parts, relative O(2 / (omega_d T))
        assert p.q_median == pytest.approx(p.q_ideal, rel=2 / (m.omega_r_star * m.stop) + 1e-3)
        assert p.q_low == p.q_median == p.q_high == p.q_clean


def test_the_monte_carlo_median_converges_as_one_over_sqrt_n(sdof):
    """The spread of the median of n realisations against n: a fitted slope of -1/2, and the asymptotic
    sd of a sample median of a normal population, sqrt(pi/2) sd / sqrt(n)."""
    r = febeam.design(sdof, n_mc=512, n_grid=1, seed=1, zeta_sd=0.0)
    q = np.asarray(r.mode(1).chosen.q)
    assert np.all(np.isfinite(q))
    ns = np.array([4, 8, 16, 32])
    sds = np.array([np.std(np.median(q.reshape(-1, n), axis=1), ddof=1) for n in ns])
    slope = np.polyfit(np.log(ns), np.log(sds), 1)[0]
    assert -0.7 < slope < -0.3
    assert sds[-1] == pytest.approx(math.sqrt(math.pi / 2) * np.std(q, ddof=1) / math.sqrt(32), rel=0.4)


def test_zeta_spread_mis_sets_omega_i(sdof):
    """Drawn zeta widens the band compared with noise alone, and only through the mis-set omega_i."""
    exact = febeam.design(sdof, n_mc=60, n_grid=1, seed=2, zeta_sd=0.0).mode(1).chosen
    spread = febeam.design(sdof, n_mc=60, n_grid=1, seed=2, zeta_sd=0.004).mode(1).chosen
    assert spread.q_high - spread.q_low > exact.q_high - exact.q_low
    assert spread.q_median <= exact.q_median * 1.01  # a mis-set omega_i never sharpens the peak


# ------------------------------------------------------------------ errors, CLI
def test_bad_input_is_named(sdof):
    with pytest.raises(AnalysisError, match="drive"):
        febeam.design(sdof, drive="best")
    with pytest.raises(AnalysisError, match="n_mc"):
        febeam.design(sdof, n_mc=0)
    with pytest.raises(AnalysisError, match="mode must be in"):
        febeam.design(sdof, modes=[3], n_mc=1)
    bare = dataclasses.replace(sdof, measurement=None)
    with pytest.raises(AnalysisError, match=r"\[measurement\]"):
        febeam.design(bare)


def test_model_files_carry_the_measurement_table(tmp_path):
    for name in ("acrylic", "aluminium"):
        m = febeam.load_model(f"models/{name}.toml")
        assert isinstance(m.measurement, MeasurementChain)
        assert m.measurement.sensor("response").noise.asd == pytest.approx(1e-6)
        assert m.measurement.sensor("force").full_scale == pytest.approx(44.5)
    assert febeam.load_model("models/sdof.toml").measurement is None
    bad = tmp_path / "bad.toml"
    bad.write_text(SDOF.replace("record_length = 4.0", "record_length = 4.0\nrate = 3"))
    with pytest.raises(ModelError, match=r"bad.toml.*\[measurement\].*'rate'"):
        febeam.load_model(bad)


def test_cli_design_json_and_errors(sdof_path, capsys):
    assert main(["design", str(sdof_path), "--n-mc", "4", "--grid", "1", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    m = d["modes"][0]
    for key in ("omega_i_star", "omega_i_star_sd", "usable_record", "peaks", "chosen", "curve", "q_law_usable"):
        assert key in m
    assert set(m["peaks"]) == {"displacement", "velocity", "acceleration", "force"}
    assert main(["design", str(sdof_path), "--zeta-sd", "-1", "--n-mc", "2"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "zeta_sd" in err
    assert main(["design", "models/sdof.toml"]) == 2
    assert "[measurement]" in capsys.readouterr().err
