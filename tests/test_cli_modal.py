"""`febeam modes` and `febeam poles`: tables, JSON and bad input."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from febeam.cli.main import main

MODELS = Path(__file__).resolve().parents[1] / "models"


@pytest.mark.parametrize("command", ["modes", "poles"])
def test_json_has_the_documented_keys(command, capsys):
    assert main([command, str(MODELS / "two_dof.toml"), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert [m["mode"] for m in out["modes"]] == [1, 2]
    for entry in out["modes"]:
        assert {"omega_n", "zeta", "omega_r", "omega_i"} <= set(entry)
    # Table 8's poles.
    assert out["modes"][0]["omega_r"] == pytest.approx(15.4089, abs=5e-5)
    assert out["modes"][1]["omega_i"] == pytest.approx(0.7131, abs=5e-5)


def test_poles_table_of_the_acrylic_beam(capsys):
    assert main(["poles", str(MODELS / "acrylic.toml"), "--n", "3"]) == 0
    out = capsys.readouterr().out
    assert "omega_i* [rad/s]" in out and "f_n [Hz]" in out
    assert "549.2" in out and "15.58" in out  # calibrated omega_1 and omega_i* = zeta * omega_n
    assert "-19.82 %" in out  # the table modulus' mismatch is shown, not hidden


def test_n_limits_the_modes(capsys):
    assert main(["modes", str(MODELS / "aluminium.toml"), "--n", "4", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert len(out["modes"]) == 4
    w = [m["omega_n"] for m in out["modes"]]
    assert w == sorted(w)
    assert out["calibration"]["omega_before"] == pytest.approx(593.4, abs=0.05)


def test_state_space_method_agrees_with_proportional(capsys):
    main(["poles", str(MODELS / "acrylic.toml"), "--n", "3", "--json"])
    a = json.loads(capsys.readouterr().out)["modes"]
    main(["poles", str(MODELS / "acrylic.toml"), "--n", "3", "--json", "--method", "state-space"])
    b = json.loads(capsys.readouterr().out)["modes"]
    for x, y in zip(a, b):
        assert y["omega_r"] == pytest.approx(x["omega_r"], rel=1e-8)
        assert y["omega_i"] == pytest.approx(x["omega_i"], rel=1e-6)


@pytest.mark.parametrize(
    "argv, fragment",
    [
        (["poles", "no/such/model.toml"], "no such file: no/such/model.toml"),
        (["poles", str(MODELS / "acrylic.toml"), "--n", "0"], "--n: must be an integer >= 1, got '0'"),
        (["poles", str(MODELS / "acrylic.toml"), "--n", "x"], "--n: must be an integer >= 1, got 'x'"),
        (["modes", str(MODELS / "acrylic.toml"), "--bogus"], "unrecognized arguments: --bogus"),
        (["poles", str(MODELS / "acrylic.toml"), "--method", "qz"], "invalid choice: 'qz'"),
        (["frobnicate"], "invalid choice: 'frobnicate'"),
    ],
)
def test_bad_input_exit_2_one_line(argv, fragment, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert fragment in err
    assert err.count("\n") == 1 and "Traceback" not in err


def test_bad_model_file_exit_2(tmp_path, capsys):
    p = tmp_path / "bad.toml"
    p.write_text("[model]\nname = 'x'\n[beam]\nlength = -1.0\nwidth = 0.02\nthickness = 0.002\nE = 1e9\nrho = 1000\n")
    assert main(["modes", str(p)]) == 2
    err = capsys.readouterr().err
    assert "[beam] length must be > 0, got -1.0" in err and err.count("\n") == 1


def test_console_script_runs_as_a_process():
    r = subprocess.run([sys.executable, "-m", "febeam", "poles", str(MODELS / "sdof.toml"), "--json"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["modes"][0]["omega_i"] == pytest.approx(5.0, rel=1e-12)
    r = subprocess.run([sys.executable, "-m", "febeam", "poles", "missing.toml"], capture_output=True, text=True)
    assert r.returncode == 2 and "Traceback" not in r.stderr


def test_omega_n_is_the_undamped_frequency_in_both_commands(capsys):
    """Table 8: omega_1 = 15.4283, omega_2 = 86.9596 (undamped); |s| is reported separately."""
    main(["poles", str(MODELS / "two_dof.toml"), "--json"])
    p = json.loads(capsys.readouterr().out)["modes"]
    main(["modes", str(MODELS / "two_dof.toml"), "--json"])
    m = json.loads(capsys.readouterr().out)["modes"]
    for a, b, ref in zip(p, m, (15.4283, 86.9596)):
        assert a["omega_n"] == b["omega_n"] == pytest.approx(ref, abs=5e-5)
        assert a["pole_modulus"] == pytest.approx(abs(complex(-a["omega_i"], a["omega_r"])), rel=1e-12)
