"""The measurement chain against independent references: noise statistics, ADC bounds, the
anti-alias specification, closed-form integrals and transfer functions, the usable-record time."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
import scipy.optimize
import scipy.signal

from febeam.errors import AnalysisError, ModelError
from febeam.measurement import (Acquisition, BandPass, GateForce, IntegrateVelocity, MeasurementChain, Processed,
                                Processing, SelectBand, Sensor, TargetTransform, Truncate, WhiteNoise, best_processing,
                                design_resampler, digitise, force_sensor, measure, measurement_from_dict,
                                paper_processing, transfer_function, usable_record, vibrometer)
from febeam.measurement.antialias import frequency_response
from febeam.measurement.sensors import QUANTITIES
from febeam.transient import Output

DT = 1e-4  # simulation step [s]
N_SIGMA = 5.0  # tolerance of a statistical check, in standard errors


def _quiet(n=200_001, dt=DT):
    t = np.arange(n) * dt
    return t, {"velocity": np.zeros(n), "force": np.zeros(n)}


# ----------------------------------------------------------------- noise
@pytest.mark.parametrize("rate", [None, 2000.0])
def test_noise_rms_matches_asd_times_root_band(rate):
    """White noise given as an ASD has rms asd * sqrt(fs/2); given as an rms, that rms."""
    t, sig = _quiet()
    asd, rms = 2e-6, 3e-4
    chain = MeasurementChain((vibrometer(noise=WhiteNoise(asd=asd)), force_sensor(noise=WhiteNoise(rms=rms))),
                             Acquisition(sample_rate_hz=rate))
    rec = measure(t, sig, chain, 7)
    fs = rate or 1 / DT
    n = rec.t.size
    for name, expected in (("velocity", asd * math.sqrt(fs / 2)), ("force", rms)):
        got = np.std(rec[name])
        assert rec.channel(name).noise_rms == pytest.approx(expected, rel=1e-12)
        assert abs(got / expected - 1) < N_SIGMA / math.sqrt(2 * n), (name, got, expected)


def test_band_limited_noise_keeps_the_asd_in_its_passband():
    """Below a sensor's band limit the one-sided PSD (Welch) is asd^2; the rms is asd * sqrt(noise band)."""
    t, sig = _quiet(400_001)
    asd, band = 1e-6, 500.0
    chain = MeasurementChain((Sensor("velocity", noise=WhiteNoise(asd=asd), band_hz=band), force_sensor()))
    rec = measure(t, sig, chain, 3)
    ch = rec.channel("velocity")
    assert ch.noise_band_hz < 0.5 / DT  # the band limit narrowed the noise band
    f, psd = scipy.signal.welch(rec["velocity"], fs=1 / DT, nperseg=4096)
    low = (f > 5) & (f < 0.1 * band)
    assert np.mean(psd[low]) == pytest.approx(asd**2, rel=0.03)
    assert np.std(rec["velocity"]) == pytest.approx(asd * math.sqrt(ch.noise_band_hz), rel=0.01)


def test_same_seed_same_record_other_seed_differs():
    t, sig = _quiet(5001)
    chain = MeasurementChain((vibrometer(noise=WhiteNoise(rms=1e-3)), force_sensor(noise=WhiteNoise(rms=1e-3))))
    a, b, c = (measure(t, sig, chain, s) for s in (11, 11, 12))
    for name in ("velocity", "force"):
        np.testing.assert_array_equal(a[name], b[name])
        assert not np.allclose(a[name], c[name])
    g = np.random.default_rng(11)
    first, second = measure(t, sig, chain, g), measure(t, sig, chain, g)
    np.testing.assert_array_equal(first["velocity"], a["velocity"])  # a Generator seeded alike
    assert not np.allclose(first["velocity"], second["velocity"])  # ... is advanced by each call


# ----------------------------------------------------------------- ADC
def test_quantisation_error_within_half_an_lsb_and_clipping_counted():
    fs_, bits = 2.0, 10
    x = 2.5 * np.sin(np.linspace(0, 20 * np.pi, 100_001))
    d = digitise(x, fs_, bits)
    lsb = 2 * fs_ / 2**bits
    assert d.lsb == lsb
    inside = np.abs(x) < fs_ - lsb
    assert np.max(np.abs(d.values[inside] - x[inside])) <= lsb / 2 * (1 + 1e-12)
    np.testing.assert_allclose(d.values / lsb, np.round(d.values / lsb), atol=1e-9)  # on the code grid
    # a sine of amplitude 2.5 FS/2 is beyond FS for a fraction 1 - (2/pi) asin(FS/2.5) of the time
    expected = 1 - 2 / np.pi * np.arcsin(fs_ / 2.5)
    assert d.n_clipped / x.size == pytest.approx(expected, abs=2e-3)
    assert d.values.max() <= fs_ and d.values.min() >= -fs_


def test_record_reports_clipping_and_lsb():
    t = np.arange(20001) * DT
    v = 0.3 * np.sin(2 * np.pi * 40 * t)
    chain = MeasurementChain((vibrometer(full_scale=0.2), force_sensor(full_scale=10.0)), Acquisition(bits=16))
    rec = measure(t, {"velocity": v, "force": 0 * t}, chain, 0)
    assert rec.channel("velocity").n_clipped == np.count_nonzero(np.abs(v) > 0.2 + 0.2 / 2**15)
    assert rec.channel("force").n_clipped == 0
    assert rec.channel("force").lsb == 20.0 / 2**16
    assert any("CLIPPED" in line for line in rec.report())


# ----------------------------------------------------------------- exactness
def test_no_noise_no_adc_at_the_simulation_step_is_the_input():
    t = np.arange(3001) * DT
    x = np.exp(-3 * t) * np.sin(400 * t)
    F = np.cos(5 * t)
    chain = MeasurementChain((Sensor("displacement"), force_sensor()), Acquisition(pre_trigger=10 * DT))
    rec = measure(t, {"displacement": x, "force": F}, chain, 0)
    np.testing.assert_array_equal(rec["displacement"][10:], x)
    np.testing.assert_array_equal(rec["displacement"][:10], 0.0)
    np.testing.assert_allclose(rec.t[10:], t, rtol=0, atol=1e-15)
    assert rec.t[0] == pytest.approx(-10 * DT)
    # a vanishing noise converges to the input
    small = MeasurementChain((Sensor("displacement", noise=WhiteNoise(rms=1e-15)), force_sensor()))
    np.testing.assert_allclose(measure(t, {"displacement": x, "force": F}, small, 1)["displacement"], x,
                               rtol=0, atol=1e-13)


def test_velocity_derived_from_displacement_converges_at_second_order():
    """Central differences of a closed-form x approach its exact derivative as dt^2."""
    w, a = 300.0, 2.0
    errs = []
    steps = [2e-4, 1e-4, 5e-5]
    for dt in steps:
        t = np.arange(int(0.2 / dt) + 1) * dt
        x = np.exp(-a * t) * np.sin(w * t)
        v = np.exp(-a * t) * (w * np.cos(w * t) - a * np.sin(w * t))
        rec = measure(t, {"displacement": x, "force": 0 * t}, MeasurementChain((vibrometer(), force_sensor())), 0)
        assert rec.channel("velocity").derived_from == "displacement"
        errs.append(np.max(np.abs(rec["velocity"] - v)) / w)
    slope = np.polyfit(np.log(steps), np.log(errs), 1)[0]
    assert slope == pytest.approx(2.0, abs=0.15)


# ----------------------------------------------------------------- anti-alias resampling
def _amplitude(t, y, f):
    """Least-squares amplitude of a sinusoid of frequency f [Hz] in y."""
    A = np.column_stack([np.sin(2 * np.pi * f * t), np.cos(2 * np.pi * f * t)])
    c, *_ = np.linalg.lstsq(A, y, rcond=None)
    return float(np.hypot(*c))


@pytest.mark.parametrize("fs", [2000.0, 2560.0])
def test_resampling_keeps_in_band_sines_and_rejects_above_nyquist(fs):
    acq = Acquisition(sample_rate_hz=fs)
    res = design_resampler(fs, DT, acq.passband, acq.attenuation_db)
    t = np.arange(40001) * DT
    keep = slice(int(0.05 * fs), -int(0.05 * fs) - 1)  # away from both ends of the history
    for f, expected in ((0.1 * fs, 1.0), (0.75 * 0.5 * fs, 1.0), (0.75 * fs, 0.0), (1.6 * fs, 0.0)):
        x = np.sin(2 * np.pi * f * t + 0.3)
        rec = measure(t, {"velocity": x, "force": 0 * t}, MeasurementChain((vibrometer(), force_sensor()), acq), 0)
        tr, y = rec.t[keep], rec["velocity"][keep]
        if expected:
            assert abs(_amplitude(tr, y, f) - 1) <= 1.5 * acq.ripple, f
        else:
            alias = abs(f - fs * round(f / fs))
            assert _amplitude(tr, y, alias) <= 1.5 * acq.ripple, f
    assert res.passband_hz == pytest.approx(0.8 * fs / 2)
    assert res.stopband_hz == pytest.approx(fs / 2)


def test_anti_alias_gain_meets_its_specification():
    res = design_resampler(2000.0, DT)
    f_pass = np.linspace(0, res.passband_hz, 200)
    f_stop = np.linspace(res.stopband_hz, 0.5 / DT, 2000)
    assert np.max(np.abs(frequency_response(res, f_pass) - 1)) <= res.ripple * 1.01
    assert np.max(frequency_response(res, f_stop)) <= res.ripple * 1.01


def test_sensor_band_limit_is_a_butterworth_with_its_half_power_point_at_band_hz():
    t = np.arange(40001) * DT
    f = 200.0
    chain = MeasurementChain((Sensor("velocity", band_hz=f), force_sensor()))
    rec = measure(t, {"velocity": np.sin(2 * np.pi * f * t), "force": 0 * t}, chain, 0)
    late = t > 0.5  # the causal filter's start-up transient has died out
    assert _amplitude(t[late], rec["velocity"][late], f) == pytest.approx(1 / math.sqrt(2), rel=1e-3)


def test_incommensurate_rate_and_too_long_record_are_refused():
    t, sig = _quiet(1001)
    with pytest.raises(AnalysisError, match="commensurate"):
        measure(t, sig, MeasurementChain((vibrometer(), force_sensor()), Acquisition(sample_rate_hz=math.pi * 1000)), 0)
    with pytest.raises(AnalysisError, match="record_length"):
        measure(t, sig, MeasurementChain((vibrometer(), force_sensor()), Acquisition(record_length=1.0)), 0)
    with pytest.raises(AnalysisError, match="acceleration"):
        measure(t, {"force": sig["force"]}, MeasurementChain((Sensor("acceleration"), force_sensor())), 0)


# ----------------------------------------------------------------- processing
def test_integration_of_velocity_converges_at_second_order():
    """Trapezoidal integration of a damped sine's velocity reproduces its displacement as dt^2."""
    w, a = 200.0, 3.0
    steps = [4e-4, 2e-4, 1e-4]
    errs = []
    for dt in steps:
        t = np.arange(int(0.5 / dt) + 1) * dt
        x = np.exp(-a * t) * np.sin(w * t)
        v = np.exp(-a * t) * (w * np.cos(w * t) - a * np.sin(w * t))
        p = IntegrateVelocity("none")(Processed(t, v, 0 * t, "velocity", 0.0))
        assert p.quantity == "displacement"
        errs.append(np.max(np.abs(p.response - x)))
    slope = np.polyfit(np.log(steps), np.log(errs), 1)[0]
    assert slope == pytest.approx(2.0, abs=0.1)
    assert errs[-1] < (w * steps[-1]) ** 2  # the trapezoid's (w dt)^2 / 12 per unit amplitude, with margin


def test_linear_detrend_removes_the_ramp_of_a_velocity_offset():
    t = np.arange(10001) * 1e-4
    x = np.sin(300 * t) * np.exp(-t)
    v = np.exp(-t) * (300 * np.cos(300 * t) - np.sin(300 * t)) + 0.01  # a 10 mm/s offset: a ramp in x
    raw = IntegrateVelocity("none")(Processed(t, v, 0 * t, "velocity", 0.0)).response
    fixed = IntegrateVelocity("linear")(Processed(t, v, 0 * t, "velocity", 0.0)).response
    assert np.max(np.abs(raw - x)) > 0.009
    assert np.max(np.abs(fixed - scipy.signal.detrend(x))) < 2 * (300 * 1e-4) ** 2 / 12  # the trapezoid's error


def test_gate_transform_truncate_band_pass():
    t = np.arange(20001) * 1e-4
    F = np.sin(50 * t) + 1e-3
    p = Processed(t, np.sin(300 * t) + np.sin(30 * t), F, "velocity", 2.0)
    g = GateForce(0.5)(p)
    assert np.all(g.force[t > 0.5] == 0) and np.array_equal(g.force[t <= 0.5], F[t <= 0.5])
    z = TargetTransform()(g)
    np.testing.assert_allclose(z.response, np.exp(2 * t) * p.response, rtol=1e-14)
    with pytest.raises(AnalysisError, match="before TargetTransform"):
        GateForce(0.5)(z)
    cut = Truncate(1.0)(z)
    assert cut.t[-1] <= 1.0 < cut.t[-1] + 1e-4
    bp = BandPass(200.0, 450.0)(Processed(t, p.response, F, "velocity", 0.0))
    assert bp.t[0] < t[0] and bp.t[-1] > t[-1]  # the record grows by the filter's spread both ways
    mid = (bp.t > 0.2) & (bp.t < 1.8)
    # zero phase: the in-band sine comes through in place; the lower one is removed
    np.testing.assert_allclose(bp.response[mid], np.sin(300 * bp.t[mid]), atol=5e-3)
    assert Processing((GateForce(0.5), TargetTransform()), "x")(p).steps == ("gate force after 0.5 s", "T^-1")


def _sdof_record(omega_i, dt=1e-3, duration=12.0):
    """SDOF (m = 1, k = 1e4, c = 10: Table 1 with the misprint corrected) driven by a decayed 10-cycle burst."""
    m, k, c = 1.0, 1e4, 10.0
    w0, cycles = 100.0, 10
    t = np.arange(int(round(duration / dt)) + 1) * dt
    end = cycles * np.pi / w0
    F = np.where(t <= end, np.exp(-omega_i * t) * np.sin(w0 * t / cycles) * np.sin(w0 * t), 0.0)
    sys = scipy.signal.lti([[0, 1], [-k / m, -c / m]], [[0], [1 / m]], [[0, 1]], [[0]])
    _, v, _ = scipy.signal.lsim(sys, F, t)
    return t, v, F, end, (m, k, c)


def test_best_processing_gives_the_closed_form_mobility_at_complex_frequency():
    """H of the target velocity is i s / (k - m s^2 + i c s) at s = omega + i omega_i (shifted mobility)."""
    omega_i = 2.5  # below zeta omega_n = 5, so z still decays within the record
    t, v, F, end, (m, k, c) = _sdof_record(omega_i)
    chain = MeasurementChain((vibrometer(), force_sensor()), Acquisition(sample_rate_hz=500.0, record_length=11.0))
    rec = measure(t, {"velocity": v, "force": F}, chain, 0)
    proc = best_processing(gate=end, band=(80.0, 120.0), points=81)
    H = transfer_function(proc(Processed.from_record(rec, omega_i)))
    s = H.omega + 1j * omega_i
    exact = 1j * s / (k - m * s**2 + 1j * c * s)
    assert np.max(np.abs(H.H / exact - 1)) < 0.01


def test_band_pass_of_both_channels_leaves_the_in_band_frf_unchanged():
    omega_i = 2.5
    t, v, F, end, (m, k, c) = _sdof_record(omega_i)
    plain = Processing((TargetTransform(), SelectBand(90.0, 110.0, 41)), "plain")
    proc = Processing((TargetTransform(), BandPass(60.0, 140.0)), "band-passed").then(SelectBand(90.0, 110.0, 41))
    H = transfer_function(proc(Processed(t, v, F, "velocity", omega_i)))
    s = H.omega + 1j * omega_i
    assert np.max(np.abs(H.H / (1j * s / (k - m * s**2 + 1j * c * s)) - 1)) < 0.01
    np.testing.assert_allclose(H.H, transfer_function(plain(Processed(t, v, F, "velocity", omega_i))).H, rtol=1e-6)


def test_paper_processing_integrates_then_transforms():
    t, v, F, end, (m, k, c) = _sdof_record(0.0)
    p = paper_processing()(Processed(t, v, F, "velocity", 0.0))
    assert p.quantity == "displacement" and p.target and p.band is None
    H = transfer_function(p)
    assert np.allclose(np.diff(H.omega), 2 * np.pi / (t.size * (t[1] - t[0])))  # the FFT grid, df = 1/T
    i = np.argmin(np.abs(H.omega - 100.0))
    w = H.omega[i]
    assert abs(H.H[i] * (k - m * w**2 + 1j * c * w) - 1) < 0.02


# ----------------------------------------------------------------- usable record
def test_usable_record_closed_form():
    """A e^(-wi t) meets the noise rms, and the amplified noise sigma e^(wi t) meets the steady z = A, at
    ln(A/sigma)/wi (both found by root finding)."""
    A, sigma, wi = 2e-3, 1e-6, 1.9
    Tu = usable_record(A, sigma, wi)
    physical = scipy.optimize.brentq(lambda s: A * math.exp(-wi * s) - sigma, 0, 100)
    target = scipy.optimize.brentq(lambda s: sigma * math.exp(wi * s) - A, 0, 100)
    assert Tu == pytest.approx(physical, rel=1e-10) and Tu == pytest.approx(target, rel=1e-10)
    assert Tu == pytest.approx(math.log(A / sigma) / wi, rel=1e-15)
    assert usable_record(sigma, A, wi) == 0.0
    assert usable_record(A, 0.0, wi) == math.inf and usable_record(A, sigma, 0.0) == math.inf
    with pytest.raises(AnalysisError, match="noise_rms"):
        usable_record(A, -1.0, wi)


# ----------------------------------------------------------------- objects and config
def test_sensor_asks_the_simulation_for_its_quantity():
    assert vibrometer(at=0.1).output() == Output(at=0.1, quantity="velocity")
    with pytest.raises(ModelError, match="force sensor"):
        force_sensor().output()
    with pytest.raises(ModelError, match="quantity"):
        Sensor("jerk")
    with pytest.raises(ModelError, match="exactly one"):
        WhiteNoise(rms=1.0, asd=1.0)
    assert set(QUANTITIES) == {"displacement", "velocity", "acceleration", "force"}


def _readme_table():
    import tomllib
    from pathlib import Path

    text = (Path(__file__).resolve().parents[1] / "models" / "README.md").read_text()
    block = re.search(r"```toml\n(\[measurement\].*?)```", text, flags=re.S).group(1)
    return tomllib.loads(block)["measurement"]


def test_readme_measurement_example_parses():
    chain = measurement_from_dict(_readme_table(), "README")
    assert [s.quantity for s in chain.sensors] == ["velocity", "force"]
    assert chain.acquisition.sample_rate_hz > 0 and chain.processing == "best"
    assert chain.sensors[0].noise.asd is not None and chain.sensors[1].noise.rms is not None


@pytest.mark.parametrize("change, message", [
    ({"sample_rate_hz": -1.0}, r"\[measurement\] sample_rate_hz must be > 0, got -1.0"),
    ({"processing": "fast"}, r"\[measurement\] processing must be one of 'paper', 'best', got 'fast'"),
    ({"bogus": 1}, r"\[measurement\] has unknown key 'bogus'"),
    ({"response": {"quantity": "velocity", "noise_rms": 1.0, "noise_asd": 1.0}}, r"\[measurement.response\] noise_rms"),
    ({"response": {"quantity": "jerk"}}, r"\[measurement.response\] quantity must be one of"),
    ({"force": {"full_scale": 0}}, r"\[measurement.force\] full_scale must be > 0, got 0"),
    ({"passband": 1.5}, r"m.toml: \[measurement\] passband must satisfy 0 < passband < 1"),
])
def test_measurement_table_errors_name_table_key_and_value(change, message):
    d = _readme_table()
    d.update(change)
    with pytest.raises(ModelError, match=message):
        measurement_from_dict(d, "m.toml")
    d = _readme_table()
    del d["response"]
    with pytest.raises(ModelError, match=r"needs a \[measurement.response\]"):
        measurement_from_dict(d, "m.toml")


def test_a_measured_record_is_a_febeam_record_that_qeff_reads(tmp_path, capsys):
    """simulate -> measure (noise, ADC) -> io.records -> `febeam qeff`: the mobility's half-power Q of an
    SDOF is exactly 1/(2 zeta), and the chain's account of each channel travels in the file."""
    import febeam as fb
    from febeam.cli.main import main
    from febeam.io.records import read_record, write_record

    m, k, c = 1.0, 1.0e4, 4.0  # omega_n = 100 rad/s, zeta = 0.02: Q = 25
    system = fb.sdof(m, k, c)
    t = fb.time_grid(8.0, 2e-4)
    burst = fb.ToneBurst(1.0, 100.0, 10)
    res = fb.simulate(system, fb.PointForce(burst, at="x1"), t, method="exact",
                      outputs=[fb.Output("x1", quantity="velocity", name="v")])
    chain = MeasurementChain((Sensor("velocity", noise=WhiteNoise(rms=1e-7), full_scale=0.1),
                              Sensor("force", at="drive", noise=WhiteNoise(rms=1e-6), full_scale=2.0)),
                             Acquisition(bits=24))
    rec = measure(t, {"velocity": res["v"], "force": res.load}, chain, np.random.default_rng(3))
    record = rec.to_record(omega_i=0.0, signal="burst", excitation="force", where="x1")
    path = write_record(tmp_path / "measured.npz", record)
    back = read_record(path)
    assert set(back.channels) == {"velocity", "load"} and back.units["velocity"] == "m/s"
    assert back.meta["noise_rms.velocity"] == pytest.approx(rec.channel("velocity").noise_rms)
    assert back.meta["lsb.load"] == pytest.approx(rec.channel("force").lsb) and back.meta["lsb.load"] > 0
    assert main(["qeff", str(path), "--response", "velocity", "--json"]) == 0
    q = __import__("json").loads(capsys.readouterr().out)["q_eff"]
    assert q == pytest.approx(1 / (2 * 0.02), rel=0.02)


def test_noise_free_and_with_force_chains():
    """noise_free keeps band limits and acquisition, drops noise and range; with_force adds an ideal force
    sensor only when there is none; measure() through them records the histories unchanged."""
    vib = Sensor("velocity", noise=WhiteNoise(rms=1e-3), band_hz=500.0, full_scale=1.0)
    chain = MeasurementChain((vib,), Acquisition(bits=16))
    clean = chain.noise_free().with_force()
    assert [s.name for s in clean.sensors] == ["velocity", "force"]
    assert clean.sensors[0].noise.is_zero and clean.sensors[0].full_scale is None and clean.sensors[0].band_hz == 500.0
    assert clean.acquisition == chain.acquisition
    both = MeasurementChain((vib, Sensor("force", "drive", noise=WhiteNoise(rms=1.0))))
    assert both.with_force() is both
    t = np.arange(1000) * 1e-4
    f = np.sin(2 * np.pi * 30 * t)
    rec = measure(t, {"velocity": f, "force": 2 * f}, MeasurementChain((Sensor("velocity"),)).noise_free().with_force(), 0)
    assert np.array_equal(rec["force"], 2 * f) and np.array_equal(rec["velocity"], f)
