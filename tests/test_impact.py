"""Impact-test identification: LSCF poles, local fit, synthetic hammer tests, the paper's Tables 3 and 6."""

import math

import numpy as np
import pytest

import febeam as fb
from febeam.errors import AnalysisError
from febeam.experiment.hammer import hammer_test
from febeam.frequency.estimators import frf_estimate
from febeam.identify import impact

OMEGA_TOL = 1e-3  # the 0.1 %
ZETA_TOL = 0.05  # and 5 %


def _two_modes(w):
    """Receptance of two modes in closed form (poles known exactly)."""
    out = 0
    for wn, z, a in ((500.0, 0.01, 1.0), (1300.0, 0.02, 0.5)):
        out = out + a / (wn**2 - w**2 + 2j * z * wn * w)
    return out


def test_identify_recovers_the_poles_of_a_closed_form_frf():
    w = np.linspace(200, 2000, 900)
    res = impact.identify(w, _two_modes(w), max_order=24)
    assert len(res.modes) == 2
    # the local fit models the other mode by residual terms only: a small, known bias
    for m, (wn, z) in zip(res.modes, ((500.0, 0.01), (1300.0, 0.02))):
        assert m.omega_n == pytest.approx(wn, rel=1e-6)
        assert m.zeta == pytest.approx(z, rel=1e-4)
        assert m.fit_residual < 1e-3


def test_stabilisation_marks_the_physical_poles():
    w = np.linspace(200, 2000, 900)
    stab = impact.stabilisation(w, _two_modes(w), max_order=12)
    assert stab.orders == (2, 4, 6, 8, 10, 12)
    top = stab.omega_n[-1][stab.stable[-1]]
    assert np.any(np.isclose(top, 500.0, rtol=1e-6)) and np.any(np.isclose(top, 1300.0, rtol=1e-6))
    text = stab.text()
    assert text.count("\n") == len(stab.orders) and "s" in text.splitlines()[-1]


@pytest.fixture(scope="module")
def aluminium():
    return fb.load_model("models/aluminium.toml").system


def test_synthetic_hammer_test_within_tolerances(aluminium):
    """Known poles (the FE model's), 3 hits with 20 dB response SNR and 30 dB force SNR."""
    ref = fb.poles(aluminium, 2)
    ht = hammer_test(aluminium, "tip", duration=4.0, dt=2e-4, n_hits=3, snr_db=20.0, force_snr_db=30.0, seed=7)
    est = frf_estimate(ht.t, ht.forces, ht.responses)
    res = impact.identify(est.omega, est.H1, band=(200, 5000))
    assert len(res.modes) == 2
    for m, wn, z in zip(res.modes, ref.omega_n, ref.zeta):
        assert abs(m.omega_n / wn - 1) < OMEGA_TOL
        assert abs(m.zeta / z - 1) < ZETA_TOL
        # the stated standard errors cover the actual error (3 sigma)
        assert abs(m.omega_n - wn) < 3 * m.omega_n_se + 1e-6 * wn


def test_three_tests_give_the_papers_mean_and_spread(aluminium):
    """Table 3's three damping ratios as three simulated tests: the printed mean and sd come back."""
    zetas = (0.0034, 0.0038, 0.0035)
    w_id, z_id = [], []
    for k, z in enumerate(zetas):
        sys = fb.with_modal_damping(aluminium, [z])
        ht = hammer_test(sys, "tip", duration=4.0, dt=2e-4, n_hits=2, snr_db=30.0, seed=k)
        est = frf_estimate(ht.t, ht.forces, ht.responses)
        (m,) = impact.identify(est.omega, est.H1, band=(300, 900)).modes
        w_id.append(m.omega_n)
        z_id.append(m.zeta)
    s = impact.summarise(w_id, z_id)
    assert s.zeta_mean == pytest.approx(0.003567, rel=2e-3)  # "mean of the tests: 0.003567"
    assert s.zeta_sd == pytest.approx(2.0817e-4, rel=0.02)  # Table 3, as printed
    assert s.omega_n_mean == pytest.approx(581.2, rel=1e-4)


def test_summarise_reproduces_the_printed_tables():
    t3 = impact.summarise([581.2] * 3, [0.0034, 0.0038, 0.0035])
    assert (t3.omega_n_mean, t3.omega_n_sd) == (pytest.approx(581.2), pytest.approx(0.0, abs=1e-12))
    assert t3.zeta_sd == pytest.approx(2.0817e-4, rel=1e-4)
    t6 = impact.summarise([549.2] * 3, [0.02830, 0.02807, 0.02875])
    assert t6.zeta_mean == pytest.approx(0.02837, rel=1e-3)
    assert t6.zeta_sd == pytest.approx(3.4588e-4, rel=1e-4)
    with pytest.raises(AnalysisError, match="one value per test"):
        impact.summarise([1.0, 2.0], [0.1])


def test_no_stable_pole_is_an_error():
    w = np.linspace(100, 200, 200)
    rng = np.random.default_rng(0)
    with pytest.raises(AnalysisError, match="no pole is stable"):
        impact.identify(w, rng.normal(size=w.size) + 1j * rng.normal(size=w.size), max_order=10)
    with pytest.raises(AnalysisError, match="band"):
        impact.identify(w, _two_modes(w), band=(300, 100))


def test_hammer_test_records(aluminium):
    ht = hammer_test(aluminium, "tip", duration=0.1, dt=1e-4, pulse=1e-3, amplitude=50.0, n_hits=2)
    assert ht.t.size == 1000 and ht.forces.shape == (2, 1000)
    # half-sine: peak F0, impulse 2 F0 tau / pi
    assert ht.forces.max() == pytest.approx(50.0, rel=1e-3)
    # sampled at 10 steps per pulse: sum_k sin(pi k / 10) = cot(pi / 20)
    assert ht.forces[0].sum() == pytest.approx(50.0 / math.tan(math.pi / 20), rel=1e-9)
    with pytest.raises(AnalysisError, match="pulse"):
        hammer_test(aluminium, "tip", duration=0.1, dt=1e-3, pulse=1e-3)


# ------------------------------------------------------------------ the hammer test through a measurement chain
from febeam.measurement import Acquisition, MeasurementChain, Sensor, WhiteNoise, force_sensor, vibrometer  # noqa: E402


def test_hammer_test_through_an_ideal_chain_records_the_simulation(aluminium):
    """No noise, no resampling: the force is the sampled half-sine and the response the simulation's velocity."""
    chain = MeasurementChain((vibrometer("tip"), force_sensor()))
    ht = hammer_test(aluminium, "tip", duration=0.05, dt=1e-4, pulse=1e-3, amplitude=50.0, n_hits=2, chain=chain)
    assert ht.quantity == "velocity" and ht.t.size == 500 and ht.responses.shape == (2, 500)
    k = np.arange(11)
    assert np.allclose(ht.forces[0, :11], 50.0 * np.sin(np.pi * k / 10), rtol=0, atol=1e-12)
    t = fb.time_grid(0.05, 1e-4)[:-1]
    tp = np.linspace(0.0, 1e-3, 41)
    res = fb.simulate(aluminium, fb.PointForce(fb.Sampled(tp, 50.0 * np.sin(np.pi * tp / 1e-3)), at="tip"), t,
                      outputs=[fb.Output("tip", quantity="velocity")], progress="")
    assert np.array_equal(ht.responses[1], res.outputs[res.names[0]])
    assert np.array_equal(ht.clean_response, ht.responses[0])
    assert ht.records[0].to_record().names == ("velocity", "load")


def test_hammer_test_noise_is_the_chains(aluminium):
    """The sensors' noise, not a fraction of the signal: pre-trigger rms = ASD sqrt(fs/2), force rms as given,
    independent hits; the record is resampled to fs with the impulse of the sampled half-sine kept."""
    fs, asd, f_rms = 2560.0, 1e-4, 1e-3
    chain = MeasurementChain((vibrometer("tip", noise=WhiteNoise(asd=asd)), force_sensor(noise=WhiteNoise(rms=f_rms))),
                             Acquisition(sample_rate_hz=fs, pre_trigger=0.5))
    ht = hammer_test(aluminium, "tip", duration=1.0, dt=2e-4, amplitude=20.0, n_hits=3, chain=chain, seed=4)
    n_pre = int(0.5 * fs)
    assert ht.t.size == n_pre + int(1.0 * fs) and ht.t[0] == pytest.approx(-0.5)
    assert np.allclose(np.diff(ht.t), 1 / fs, rtol=1e-12)
    assert ht.records[0].edge_time > ht.t[-1]  # no recorded sample feels the end of the simulation
    noise = ht.responses - ht.clean_response
    pre = noise[:, : n_pre - 200]  # away from the anti-alias filter's reach before the hit
    sigma = asd * np.sqrt(fs / 2)
    assert np.std(pre) == pytest.approx(sigma, rel=0.05)  # 3 x 1080 samples: 2 % standard error
    assert abs(np.corrcoef(noise[0], noise[1])[0, 1]) < 0.05
    assert np.std(ht.forces[0, :n_pre - 200]) == pytest.approx(f_rms, rel=0.1)
    # the anti-alias filter keeps the sum of the simulated samples (DC gain 1): 5 steps per pulse give
    # F0 dt sum_k sin(pi k / 5) = F0 dt cot(pi / 10); the noise adds f_rms sqrt(n) / fs = 2.4e-5 N s (sd)
    impulse = ht.forces.sum(axis=1) / fs
    assert impulse == pytest.approx(20.0 * 2e-4 / math.tan(math.pi / 10), abs=4 * f_rms * np.sqrt(ht.t.size) / fs)
    # the same seed gives the same records, another seed other noise
    again = hammer_test(aluminium, "tip", duration=1.0, dt=2e-4, amplitude=20.0, n_hits=3, chain=chain, seed=4)
    assert np.array_equal(again.responses, ht.responses)


def test_hammer_test_snr_shorthand_is_white_noise_of_the_stated_rms(aluminium):
    ht = hammer_test(aluminium, "tip", duration=1.0, dt=2e-4, n_hits=2, snr_db=20.0, force_snr_db=30.0, seed=1)
    x = ht.clean_response
    sigma = np.sqrt(np.mean(x**2)) * 10 ** (-20 / 20)
    assert np.std(ht.responses - x) == pytest.approx(sigma, rel=0.03)
    assert ht.chain.sensor("response").noise.rms == pytest.approx(sigma, rel=1e-12)
    assert ht.snr_db == 20.0 and ht.quantity == "displacement"


def test_hammer_test_identified_through_the_model_files_instruments():
    """models/aluminium.toml's [measurement] (velocity vibrometer, force sensor, 2560 Hz, 24 bits, 10 s record):
    the FE pole comes back within the tolerances."""
    model = fb.load_model("models/aluminium.toml")
    ref = fb.poles(model.system, 1)
    ht = hammer_test(model.system, "tip", dt=2e-4, amplitude=20.0, n_hits=2, chain=model.measurement, seed=0)
    assert ht.t[-1] == pytest.approx(10.0, abs=1 / 2560) and ht.records[0].n_clipped == 0
    est = frf_estimate(ht.t, ht.forces, ht.responses)
    (m,) = impact.identify(est.omega, est.H1, band=(300, 900)).modes
    assert abs(m.omega_n / ref.omega_n[0] - 1) < OMEGA_TOL and abs(m.zeta / ref.zeta[0] - 1) < ZETA_TOL


@pytest.mark.parametrize("kwargs,words", [
    ({"snr_db": 30.0}, "snr_db"),
    ({"output": "tip"}, "output"),
    ({"duration": 2.0}, "record_length"),
    ({"chain": "vibrometer"}, "MeasurementChain"),
])
def test_hammer_test_chain_errors(aluminium, kwargs, words):
    chain = MeasurementChain((vibrometer("tip"), force_sensor()), Acquisition(record_length=1.0))
    kw = {"chain": chain, **kwargs}
    with pytest.raises(AnalysisError, match=words):
        hammer_test(aluminium, "tip", dt=2e-4, **kw)


def test_hammer_test_needs_one_response_sensor(aluminium):
    chain = MeasurementChain((vibrometer("tip"), Sensor("acceleration", "tip", name="acc"), force_sensor()))
    with pytest.raises(AnalysisError, match="one motion sensor"):
        hammer_test(aluminium, "tip", duration=0.1, dt=2e-4, chain=chain)
    with pytest.raises(AnalysisError, match="duration"):
        hammer_test(aluminium, "tip", dt=2e-4)
