"""febeam sweep, in-process."""

import json

import pytest

from febeam.cli.main import main


def test_sweep_json_rows_per_omega_i(capsys):
    assert main(["sweep", "models/sdof.toml", "--omega-i", "4:6:1", "--omega0", "80:120:0.1", "--duration", "20",
                 "--dt", "1e-3", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert [r["omega_i"] for r in rows] == [4.0, 5.0, 6.0]
    assert all({"omega_i", "q_eff", "omega_peak"} <= set(r) for r in rows)
    assert max(rows, key=lambda r: r["q_eff"])["omega_i"] == 5.0
    assert rows[1]["omega_peak"] == pytest.approx(99.875, abs=0.01)


def test_sweep_two_dof_reports_both_modes(capsys, tmp_path):
    out = tmp_path / "q.csv"
    assert main(["sweep", "models/two_dof.toml", "--omega-i", "0.7:0.8:0.1", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "mode 1: pole 15.4089 + 0.786935i" in text and "mode 2" in text
    assert out.read_text().count("\n") == 6 + 4


def test_sweep_bad_range_is_a_usage_error(capsys):
    assert main(["sweep", "models/sdof.toml", "--omega-i", "0:10"]) == 2
    assert "start:stop:step" in capsys.readouterr().err
    assert main(["sweep", "models/sdof.toml", "--duration", "1.00005", "--dt", "1e-3", "--omega-i", "0:0:1"]) == 2
    assert "whole number" in capsys.readouterr().err
