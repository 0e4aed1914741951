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


# ------------------------------------------------------------------ --rerun
def _headless(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)


def test_rerun_recording_of_the_z_frame_matches_the_closed_forms(tmp_path, capsys, monkeypatch):
    # sdof.toml at omega_i* = c / 2m = 5 rad/s: the z frame is undamped, z'' + wd^2 z = F0 sin(w t) / m,
    # wd^2 = k/m - omega_i*^2 (section 2.2); x = e^(-5 t) z, F = e^(-5 t) sin(w t), f = sin(w t)
    from febeam.viz import rrd_read

    _headless(monkeypatch)
    path = tmp_path / "sdof.rrd"
    assert main(["simulate", "models/sdof.toml", "--rerun", str(path), "--spawn", "--json"]) == 0
    cap = capsys.readouterr()
    assert "not starting a Rerun viewer" in cap.err
    summary = json.loads(cap.out)
    assert summary["rerun"]["path"] == str(path) and summary["rerun"]["spawned"] is False
    key = "omega_i_5"
    paths = rrd_read.entity_paths(path)
    assert {f"/response/x/{key}", f"/response/z/{key}", f"/excitation/F/{key}", f"/excitation/f/{key}",
            f"/beam/deflection/{key}"} <= set(paths)
    w, wi = 99.87, 5.0
    wd = math.sqrt(1e4 - wi**2)
    t, z = rrd_read.scalars(path, f"/response/z/{key}")
    assert len(t) == 10001 and t[-1] == pytest.approx(1.0)
    z_exact = (np.sin(w * t) - (w / wd) * np.sin(wd * t)) / (wd**2 - w**2)
    assert np.abs(z - z_exact).max() < 1e-9 * np.abs(z_exact).max()
    _, x = rrd_read.scalars(path, f"/response/x/{key}")
    assert np.abs(x - np.exp(-wi * t) * z_exact).max() < 1e-9 * np.abs(z_exact).max()
    _, F = rrd_read.scalars(path, f"/excitation/F/{key}")
    _, f = rrd_read.scalars(path, f"/excitation/f/{key}")
    np.testing.assert_allclose(F, np.exp(-wi * t) * np.sin(w * t), atol=1e-14)
    np.testing.assert_allclose(f, np.sin(w * t), atol=1e-12)
    # the recording's peak of x is the JSON summary's (eq. 2-18 peak of the physical frame)
    assert np.abs(x).max() == pytest.approx(summary["outputs"]["x1_displacement"]["peak"], rel=1e-9)


def test_rerun_animates_the_beam_with_the_recorded_tip(tmp_path, capsys):
    from febeam.viz import rrd_read

    path, npz = tmp_path / "al.rrd", tmp_path / "al.npz"
    assert main(["simulate", "models/aluminium.toml", "--omega-i", "0", "--duration", "0.05", "--dt", "1e-4",
                 "--rerun", str(path), "--out", str(npz)]) == 0
    capsys.readouterr()
    key = "omega_i_0"
    t, x = rrd_read.scalars(path, f"/response/x/{key}")
    with np.load(npz) as d:
        np.testing.assert_array_equal(x, d["tip_displacement"])  # omega_i = 0: the same simulation
        np.testing.assert_allclose(t, d["t"], rtol=0, atol=1e-12)  # the time column is stored in ns
    assert len(t) == 501
    _, z = rrd_read.scalars(path, f"/response/z/{key}")
    np.testing.assert_array_equal(z, x)
    frames, xs, w = rrd_read.deflection(path, key)
    scale = rrd_read.static_values(path, "/beam/deflection", "deflection_scale")[0]
    assert w.shape[0] == len(frames) and len(frames) > 1
    assert xs[0] == 0.0 and xs[-1] == pytest.approx(0.132)  # clamp to tip [m]
    tf, _, _ = rrd_read.deflection(path, key, timeline="time")
    k = np.searchsorted(t, tf - 1e-9)
    np.testing.assert_allclose(w[:, -1] / scale, x[k], rtol=0, atol=1e-6 * np.abs(x).max())
    np.testing.assert_array_equal(w[:, 0], 0.0)  # the clamped end does not move


def test_rerun_without_room_for_the_field_records_the_series_only(tmp_path, capsys, monkeypatch):
    from febeam.cli import simulate as sim_cli
    from febeam.viz import rrd_read

    monkeypatch.setattr(sim_cli, "FIELD_LIMIT", 10)
    path = tmp_path / "acr.rrd"
    assert main(["simulate", "models/acrylic.toml", "--duration", "0.02", "--rerun", str(path)]) == 0
    assert "no animation" in capsys.readouterr().err
    paths = rrd_read.entity_paths(path)
    assert not [p for p in paths if p.startswith("/beam/deflection/")]
    assert any(p.startswith("/response/z/") for p in paths)


def test_spawn_without_rerun_is_refused(capsys):
    assert main(["simulate", "models/sdof.toml", "--spawn"]) == 2
    err = capsys.readouterr().err
    assert "--rerun" in err and err.count("\n") == 1


def test_bad_input_is_refused_not_run(tmp_path, capsys):
    # omega0 = 0 would be an all-zero load
    assert main(["simulate", "models/sdof.toml", "--signal", "cf", "--omega0", "0"]) == 2
    err = capsys.readouterr().err
    assert "omega0 must be > 0" in err and len(err.strip().splitlines()) == 1
    # a Rerun recording only into a .rrd, as --out checks its extension (before any work is done)
    bad = tmp_path / "out.txt"
    assert main(["simulate", "models/sdof.toml", "--rerun", str(bad)]) == 2
    assert "--rerun must end in .rrd, got" in capsys.readouterr().err
    assert not bad.exists()
    assert main(["simulate", "models/sdof.toml", "--out", str(tmp_path / "x.txt")]) == 2
    assert "--out must end in .npz or .csv" in capsys.readouterr().err


def test_xdmf_time_series_of_a_beam(tmp_path, capsys):
    from febeam.viz.xdmf import read_xdmf_series

    xdmf, npz = tmp_path / "d.xdmf", tmp_path / "s.npz"
    assert main(["simulate", "models/aluminium.toml", "--duration", "0.05", "--dt", "1e-5", "--omega-i", "1.9",
                 "--output", "tip", "--output", "0.066", "--xdmf", str(xdmf), "--out", str(npz)]) == 0
    assert f"wrote {xdmf}" in capsys.readouterr().out
    points, lines, (series,), _ = read_xdmf_series(xdmf)
    steps = [(tk, {"w": series.point_data["w"][k]}) for k, tk in enumerate(series.t)]
    assert len(points) == 41 and lines.shape == (40, 2)
    # 5001 samples, at most 2000 steps: stride ceil(5001 / 2000) = 3
    assert len(steps) == len(range(0, 5001, 3))
    with np.load(npz) as d:
        cols = {k: d[k] for k in d.files}
    t, tip = cols["t"], cols["tip_displacement"]
    times = np.array([s[0] for s in steps])
    np.testing.assert_allclose(times, t[::3], rtol=0, atol=1e-12)
    w = np.array([s[1]["w"] for s in steps])
    assert np.all(w[:, 0] == 0)
    np.testing.assert_allclose(w[:, -1], tip[::3], rtol=0, atol=1e-9 * np.abs(tip).max())
    # node 20 sits at x = 20 * 0.132 / 40 = 0.066 m
    mid_key = next(k for k in cols if "0.066" in k)
    np.testing.assert_allclose(w[:, 20], cols[mid_key][::3], rtol=0, atol=1e-9 * np.abs(tip).max())


def test_xdmf_needs_a_beam_and_the_suffix(tmp_path, capsys):
    assert main(["simulate", "models/sdof.toml", "--xdmf", str(tmp_path / "d.xdmf")]) == 2
    assert "--xdmf needs a beam model" in capsys.readouterr().err
    assert main(["simulate", "models/aluminium.toml", "--xdmf", str(tmp_path / "d.vtu")]) == 2
    assert "--xdmf must end in .xdmf" in capsys.readouterr().err
    assert not list(tmp_path.iterdir())


def test_decimate_writes_every_kth_sample_of_the_full_run(tmp_path, capsys):
    args = ["simulate", "models/two_dof.toml", "--signal", "burst", "--omega0", "15.4", "--cycles", "6",
            "--omega-i", "0.7869", "--amplitude", "1", "--force-at", "x2", "--output", "x2", "--duration", "2",
            "--dt", "1e-3"]
    assert main(args + ["--out", str(tmp_path / "full.npz")]) == 0
    assert main(args + ["--decimate", "7", "--out", str(tmp_path / "dec.npz")]) == 0
    capsys.readouterr()
    with np.load(tmp_path / "full.npz") as f, np.load(tmp_path / "dec.npz") as d:
        np.testing.assert_array_equal(d["t"], f["t"][::7])
        np.testing.assert_allclose(d["x2_displacement"], f["x2_displacement"][::7], rtol=0,
                                   atol=1e-12 * np.abs(f["x2_displacement"]).max())
        np.testing.assert_array_equal(d["load"], f["load"][::7])
        assert int(d["decimate"]) == 7 and float(d["dt"]) == pytest.approx(7e-3)
        assert "decimate" not in f.files
