"""``febeam simulate`` in-process: summary JSON, file contract, errors."""

import json
import math

import numpy as np
import pytest

from febeam.cli.main import main


def test_json_summary_at_the_pole_matches_the_paper(capsys):
    # sdof.toml: F0 e^{-5 t} sin(99.87 t), omega_i "optimal" = 5 rad/s; X_max = 0.368 mm near t_max.
    assert main(["simulate", "models/sdof.toml", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    s = out["outputs"]["x1_displacement"]
    assert s["peak"] == pytest.approx(1 / (2 * math.e * 99.87 * 5.0), rel=2e-3)
    assert 0.17 < s["t_peak"] < 0.23
    assert out["meta"]["omega_i"] == pytest.approx(5.0)


@pytest.mark.parametrize("ext", ["csv", "npz"])
def test_out_file_contract(tmp_path, capsys, ext):
    path = tmp_path / f"run.{ext}"
    assert main(["simulate", "models/two_dof.toml", "--signal", "burst", "--omega0", "15.4", "--cycles", "6",
                 "--omega-i", "0.7869", "--amplitude", "1", "--force-at", "x2", "--output", "x2",
                 "--duration", "2", "--dt", "1e-3", "--method", "newmark", "--out", str(path)]) == 0
    if ext == "npz":
        with np.load(path) as d:
            cols = {k: d[k] for k in d.files}
        assert str(cols["method"]) == "newmark" and float(cols["omega_i"]) == pytest.approx(0.7869)
    else:
        lines = path.read_text().splitlines()
        meta = dict(line[2:].split(" = ") for line in lines if line.startswith("# "))
        assert meta["excitation"] == "force" and meta["method"] == "newmark"
        header = next(line for line in lines if not line.startswith("#")).split(",")
        data = np.loadtxt(path, delimiter=",", comments="#", skiprows=len(meta) + 1)
        cols = dict(zip(header, data.T))
    t = cols["t"]
    assert list(cols)[:3] == ["t", "load", "x2_displacement"] or "x2_displacement" in cols
    assert t[1] - t[0] == pytest.approx(1e-3)
    ref = np.exp(-0.7869 * t) * np.sin(15.4 * t / 6) * np.sin(15.4 * t) * (t <= 6 * np.pi / 15.4)
    assert np.allclose(cols["load"], ref, atol=1e-12)


def test_bad_options_exit_2_with_one_line(capsys):
    assert main(["simulate", "models/sdof.toml", "--omega-i", "fast"]) == 2
    err = capsys.readouterr().err
    assert "omega-i" in err and err.count("\n") == 1
    assert main(["simulate", "models/sdof.toml", "--out", "x.txt", "--duration", "0.01"]) == 2
    assert ".npz or .csv" in capsys.readouterr().err
