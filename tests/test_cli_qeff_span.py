"""febeam qeff --gate / --stop: a measured record processed as febeam design processes it.

References: the finite-record law of a free oscillation (febeam.frequency.theory.record_limit, closed form
omega_d T / 5.566) for a record cut at T; the usable record T_u = ln(A / sigma) / (zeta omega_n) of a decay
whose amplitude A is fitted in the test by linear least squares (not by the code's envelope fit); and the
chain's own processing (febeam.measurement.best_processing + H1, as validation/workflow_impact.py reads its
shaker files) on the same UFF file.
"""

import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from febeam.cli.main import main
from febeam.frequency import qeff as Q
from febeam.frequency.estimators import frf_estimate
from febeam.frequency.theory import record_limit
from febeam.measurement import Processed, best_processing

OMEGA_N, ZETA = 100.0, 0.01
WI = ZETA * OMEGA_N  # omega_i* = zeta omega_n: z has no net damping after the load
OMEGA_D = OMEGA_N * math.sqrt(1 - ZETA**2)
DT = 1e-3
PRE = 1.0  # s of pre-trigger samples (the structure at rest: noise only)


def _grid(duration):
    return DT * np.arange(-round(PRE / DT), round(duration / DT) + 1)


def _impulse_record(sigma_x=1e-4, sigma_f=1e-3, duration=30.0, seed=1):
    """Unit-impulse response of the SDOF, e^(-zeta omega_n t) sin(omega_d t) (amplitude 1), and the impulse (one
    sample of 1/dt at t = 0, flat spectrum), each with white noise over the whole record."""
    t = _grid(duration)
    rng = np.random.default_rng(seed)
    x = np.where(t >= 0, np.exp(-WI * t) * np.sin(OMEGA_D * t), 0.0)
    f = np.where(np.abs(t) < DT / 2, 1 / DT, 0.0)
    return t, f + sigma_f * rng.standard_normal(t.size), x + sigma_x * rng.standard_normal(t.size)


def _untrusted(capsys, *argv) -> bool:
    """Whether ``febeam qeff`` refuses the record or flags its Q_eff unresolved."""
    if main(["qeff", *map(str, argv), "--json"]) != 0:
        return "load spectrum" in capsys.readouterr().err
    return not json.loads(capsys.readouterr().out)["resolved"]


def _qeff_json(capsys, *argv):
    assert main(["qeff", *map(str, argv), "--json"]) == 0, capsys.readouterr().err
    return json.loads(capsys.readouterr().out)


@pytest.fixture
def impulse_npz(tmp_path):
    t, f, x = _impulse_record()
    path = tmp_path / "impulse.npz"
    np.savez(path, t=t, load=f, x=x, omega_i=np.array(WI))
    return path, t, x


def test_whole_record_is_noise_and_a_cut_record_gives_the_finite_record_law(impulse_npz, capsys):
    path, t, _ = impulse_npz
    band = ("--omega", "90:110", "--points", "8001")
    assert _untrusted(capsys, path, *band)  # the load's noise e^(omega_i t) x amplified, up to e^30
    for stop in (4.0, 8.0):
        out = _qeff_json(capsys, path, *band, "--gate", "auto", "--stop", stop)
        assert out["gate"] == pytest.approx(0.0, abs=DT / 2) and out["stop"] == stop  # the impulse's sample
        # z = sin(omega_d t) over 0..stop: the sinusoid's transform, |H| = |Z| (flat load spectrum)
        assert out["q_eff"] == pytest.approx(float(record_limit(OMEGA_D, stop + DT)), rel=3e-3)


def test_stop_auto_is_where_the_decay_meets_the_noise_floor(impulse_npz, capsys):
    path, t, x = impulse_npz
    out = _qeff_json(capsys, path, "--omega", "90:110", "--points", "8001", "--gate", "auto", "--stop", "auto")
    sigma = float(np.sqrt(np.mean(x[t < 0] ** 2)))  # the noise rms before the trigger
    t_u = math.log(1.0 / sigma) / WI  # amplitude 1 at t = 0, decay rate zeta omega_n
    assert out["usable_record"] == pytest.approx(t_u, abs=0.01) and out["stop"] == out["usable_record"]
    assert out["q_eff"] == pytest.approx(float(record_limit(OMEGA_D, out["stop"])), rel=0.01)


def _burst_uff(path, n_records=3, sigma=1e-7, seed=2):
    """Records of the SDOF driven by the paper's burst e^(-omega_i t) sin(omega0 t / N) sin(omega0 t), 8 cycles at
    omega_n, with pre-trigger samples and noise on both channels, as a UFF58 file; also the noise-free response."""
    from febeam.io import uff

    t = _grid(12.0)
    n_cyc = 8
    t_b = n_cyc * math.pi / OMEGA_N
    on = (t >= 0) & (t <= t_b)
    f = np.where(on, np.exp(-WI * t) * np.sin(OMEGA_N * t / n_cyc) * np.sin(OMEGA_N * t), 0.0)
    h = np.where(t >= 0, np.exp(-WI * t) * np.sin(OMEGA_D * t) / OMEGA_D, 0.0)
    k0 = int(np.argmin(np.abs(t)))
    x = DT * np.convolve(f[k0:], h[k0:])[: t.size - k0]  # the response from rest (sampled convolution)
    x = np.concatenate([np.zeros(k0), x])
    rng = np.random.default_rng(seed)
    funcs = []
    for _ in range(n_records):
        fr = f + 1e-3 * rng.standard_normal(t.size)
        xr = x + sigma * rng.standard_normal(t.size)
        funcs += uff.series_functions(t, fr, {"tip": xr}, response_quantity="displacement")
    uff.write_uff(path, funcs)
    return t, x, t_b


def test_a_uff_file_gives_what_the_chain_processing_gives(tmp_path, capsys):
    from febeam.io import uff

    path = tmp_path / "shaker.uff"
    t, clean, t_b = _burst_uff(path)
    tt, forces, responses = uff.time_pairs(uff.read_uff(path))
    # the design chain's processing of each record ("best": gate, T^-1, cut), then H1 over the records
    stop = 6.0
    steps = best_processing(gate=t_b, stop=stop)
    done = [steps(Processed(tt, x, f, "displacement", WI)) for f, x in zip(forces, responses)]
    omega = np.linspace(90.0, 110.0, 4001)
    ref = Q.qeff(frf_estimate(done[0].t, [d.force for d in done], [d.response for d in done], 0.0, omega))
    out = _qeff_json(capsys, path, "--omega-i", WI, "--gate", t_b, "--stop", stop, "--omega", "90:110",
                     "--points", 4001)
    assert out["q_eff"] == pytest.approx(ref.q_eff, rel=1e-9) and out["records"] == 3
    assert out["record_length"] == pytest.approx(done[0].t.size * DT, rel=1e-12)
    # auto: the gate at the burst's end, T_u where the free decay A e^(-zeta omega_n t) meets the noise rms; A by
    # least squares of the noise-free response after the burst on e^(-zeta omega_n t) (sin, cos)(omega_d t)
    free = t > t_b + 0.5
    basis = np.exp(-WI * t[free])[:, None] * np.column_stack([np.sin(OMEGA_D * t[free]), np.cos(OMEGA_D * t[free])])
    amplitude = math.hypot(*np.linalg.lstsq(basis, clean[free], rcond=None)[0])
    sigma = np.median([np.sqrt(np.mean(x[tt < 0] ** 2)) for x in responses])
    auto = _qeff_json(capsys, path, "--omega-i", WI, "--gate", "auto", "--stop", "auto", "--omega", "90:110",
                      "--points", 4001)
    # the last sample above 6 x the noise rms 1e-3: |F| ~ (pi omega0 / t_b) (t_b - t)^2 near the end, 3 ms before it
    assert t_b - 0.004 <= auto["gate"] <= t_b
    assert auto["usable_record"] == pytest.approx(math.log(amplitude / sigma) / WI, abs=0.05)
    assert auto["q_eff"] == pytest.approx(float(record_limit(OMEGA_D, auto["stop"] - t_b / 2)), rel=0.02)
    # without the gate and the cut: e^(omega_i t) x the noise of 12 s, flagged
    assert _untrusted(capsys, path, "--omega-i", WI, "--omega", "90:110")


@pytest.mark.parametrize("argv, words", [
    (["--gate", "nan"], ["--gate", "'nan'", ">= 0", "auto"]),
    (["--stop", "-1"], ["--stop", "'-1'", ">= 0", "auto"]),
    (["--gate", "0.05"], ["--gate 0.05 s", "before the end of the burst", "allowed: 0.24", "..12 s"]),
    (["--gate", "13"], ["--gate 13 s", "beyond the record", "allowed: 0.24"]),
    (["--stop", "0.2"], ["--stop 0.2 s", "not after the end of the burst", "allowed: 0.24"]),
    (["--stop", "12.5"], ["--stop 12.5 s", "beyond the record", "..12 s"]),
])
def test_bad_gate_and_stop_are_refused_in_one_line(tmp_path, capsys, argv, words):
    path = tmp_path / "shaker.uff"
    _burst_uff(path, n_records=1)
    assert main(["qeff", str(path), "--omega-i", str(WI), *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and all(w in err for w in words), err


def test_stop_auto_needs_pre_trigger_samples(tmp_path, capsys):
    t, f, x = _impulse_record()
    keep = t >= 0
    path = tmp_path / "no_pre.npz"
    np.savez(path, t=t[keep], load=f[keep], x=x[keep], omega_i=np.array(WI))
    assert main(["qeff", str(path), "--stop", "auto"]) == 2
    err = capsys.readouterr().err
    assert "--stop auto" in err and "t < 0" in err and "--stop SECONDS" in err


def test_run_target_columns_are_gated_and_cut(tmp_path, capsys):
    """A record holding the target signals (febeam run's layout) is gated and cut on them too."""
    t, f, x = _impulse_record(sigma_x=0.0, sigma_f=0.0, duration=10.0)
    t, f, x = t[t >= 0], f[t >= 0], x[t >= 0]
    path = tmp_path / "run.npz"
    np.savez(path, t=t, load=f, x=x, target_load=np.exp(WI * t) * f, target_x=np.exp(WI * t) * x,
             omega_i=np.array(WI))
    out = _qeff_json(capsys, path, "--response", "x", "--omega", "90:110", "--points", "8001", "--gate", "auto",
                     "--stop", 5.0)
    assert out["gate"] == 0.0 and out["q_eff"] == pytest.approx(float(record_limit(OMEGA_D, 5.0 + DT)), rel=3e-3)


@pytest.mark.slow
def test_the_workflow_shaker_file_gives_the_design_chain_value(tmp_path, capsys):
    pytest.importorskip("pyuff")
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
    from febeam.frequency import spectral
    from febeam.io import uff
    from validation import workflow_impact as W

    v = W.run(tmp_path, quick=True)
    plan, star = v["plan"], v["qeff"]["star"]
    path = tmp_path / "shaker_omega_i_star.uff"
    tt, forces, _ = uff.time_pairs(uff.read_uff(path))
    steps = best_processing(gate=plan.burst_duration, stop=plan.stop)
    first = steps(Processed(tt, forces[0], forces[0], "velocity", plan.omega_i_star))
    band = spectral.load_band(first.t, first.force, 0.0)  # the workflow's band
    window = ("--omega", f"{band.omega_low!r}:{band.omega_high!r}", "--points", W.BAND_POINTS)
    out = _qeff_json(capsys, path, "--omega-i", plan.omega_i_star, "--gate", plan.burst_duration, "--stop",
                     plan.stop, *window)
    assert out["q_eff"] == pytest.approx(star["averaged"], rel=1e-9)
    auto = _qeff_json(capsys, path, "--omega-i", plan.omega_i_star, "--gate", "auto", "--stop", "auto")
    assert auto["usable_record"] == pytest.approx(plan.usable_record, rel=0.02)
    # record-limited at omega_i*: Q_eff scales with the free record, stop - t_b / 2 (febeam.frequency.burst_record)
    free = (auto["stop"] - plan.burst_duration / 2) / (plan.stop - plan.burst_duration / 2)
    assert auto["q_eff"] == pytest.approx(star["averaged"] * free, rel=3e-3)
