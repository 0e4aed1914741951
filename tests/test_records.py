"""The time-series record format: round trips of every writer, clear refusals, qeff on run's file."""

import json
import zipfile
from pathlib import Path

import numpy as np
import pytest

from febeam.cli.main import main
from febeam.errors import RecordError
from febeam.frequency import spectral
from febeam.frequency import qeff as qeff_mod
from febeam.io.records import FORMAT, Record, read_record, read_records, write_record, write_records

MODELS = Path(__file__).resolve().parents[1] / "models"


def _record(wi=2.5, **kw):
    t = np.linspace(0.0, 1.0, 101)
    chans = {"load": np.exp(-wi * t) * np.sin(40 * t), "tip_displacement": 1e-3 * np.cos(40 * t),
             "w_0.066_velocity": np.arange(101.0)}
    args = dict(t=t, channels=chans, units={"load": "N", "tip_displacement": "m", "w_0.066_velocity": "m/s"},
                omega_i=wi, signal="burst", excitation="force", where="tip",
                meta={"model": "acrylic", "cycles": 24, "omega0": 534.1, "exact": True, "tag": "1.5",
                      "note": " padded, with = and \"quotes\" "})
    args.update(kw)
    return Record(**args)


def _same(a: Record, b: Record):
    np.testing.assert_array_equal(a.t, b.t)
    assert a.names == b.names
    for name in a.names:
        np.testing.assert_array_equal(a[name], b[name])  # %.17g text and binary npz are both exact
    assert dict(a.units) == dict(b.units)
    assert (a.omega_i, a.signal, a.excitation, a.where) == (b.omega_i, b.signal, b.excitation, b.where)
    assert dict(a.meta) == dict(b.meta)
    assert {k: type(v) for k, v in a.meta.items()} == {k: type(v) for k, v in b.meta.items()}


# --------------------------------------------------------------- the type
def test_record_is_immutable_and_readable():
    r = _record()
    with pytest.raises(ValueError):
        r["load"][0] = 1.0
    with pytest.raises(ValueError):
        r.t[0] = 1.0
    with pytest.raises(TypeError):
        r.channels["x"] = r.t
    with pytest.raises(AttributeError):
        r.omega_i = 0.0
    assert r.dt == pytest.approx(0.01) and r.duration == 1.0
    assert r.unit("t") == "s" and r.unit("load") == "N"
    assert "101 samples" in repr(r) and "omega_i=2.5 rad/s" in repr(r)
    with pytest.raises(KeyError, match="channels are load"):
        r["nope"]


@pytest.mark.parametrize("change, match", [
    ({"channels": {"load": np.zeros((101, 2))}}, "column 'load' must be 1-D"),
    ({"channels": {"load": np.zeros(100)}}, "column 'load' has 100 values for 101 times"),
    ({"channels": {"load": np.r_[np.zeros(100), np.nan]}}, "column 'load' holds 1 non-finite"),
    ({"channels": {"load": np.zeros(101, complex)}}, "column 'load' is complex"),
    ({"channels": {"omega_i": np.zeros(101)}}, "reserved"),
    ({"channels": {"a/b": np.zeros(101)}}, "channel name"),
    ({"channels": {}}, "at least one channel"),
    ({"t": np.zeros(101)}, "strictly increasing"),
    ({"meta": {"x": float("inf")}}, "metadata 'x' must be finite"),
    ({"meta": {"x": [1, 2]}}, "metadata 'x' must be a string"),
    ({"omega_i": "fast"}, "omega_i must be a number"),
])
def test_bad_records_are_refused_naming_the_column(change, match):
    kw = {"units": {}} if "channels" in change else {}
    with pytest.raises(RecordError, match=match):
        _record(**{**kw, **change})


# --------------------------------------------------------------- round trips
@pytest.mark.parametrize("ext", ["npz", "csv"])
def test_round_trip(tmp_path, ext):
    r = _record()
    path = write_record(tmp_path / f"r.{ext}", r)
    _same(read_record(path), r)
    assert not [p for p in tmp_path.iterdir() if ".part" in p.name]


def test_several_records_in_one_npz_and_choice_by_omega_i(tmp_path):
    recs = [_record(w) for w in (0.0, 7.0, 15.5826)]
    path = write_records(tmp_path / "runs.npz", recs)
    for a, b in zip(read_records(path), recs):
        _same(a, b)
    with np.load(path, allow_pickle=False) as d:  # the documented key scheme
        assert str(d["format"]) == FORMAT and float(d["run2/omega_i"]) == 15.5826
        assert str(d["run1/unit.load"]) == "N" and d["run0/t"].shape == (101,)
    assert read_record(path, omega_i=15.58).omega_i == 15.5826  # within 0.1 %
    assert read_record(path, omega_i=0).omega_i == 0.0
    with pytest.raises(RecordError, match="no record at omega_i = 8 rad/s; it holds omega_i = 0, 7, 15.5826"):
        read_record(path, omega_i=8.0)
    with pytest.raises(RecordError, match="holds 3 records"):
        read_record(path)
    with pytest.raises(RecordError, match="one record"):
        write_records(tmp_path / "runs.csv", recs)


def test_npz_deflates_only_the_columns_that_pay_and_reads_as_numpy_and_old_files_do(tmp_path):
    rng = np.random.default_rng(7)
    n = 50_000
    t = np.linspace(0.0, 5.0, n)
    load = np.where(t < 0.2, np.sin(300 * t), 0.0)  # a burst, then zeros
    noise = rng.normal(size=n)  # float64 mantissas: incompressible
    recs = [Record(t=t, channels={"load": load * k, "response": noise * k}, units={"load": "N", "response": "m"},
                   omega_i=float(k), meta={"model": "m"}) for k in (1, 2)]
    path = write_records(tmp_path / "r.npz", recs)
    with zipfile.ZipFile(path) as zf:  # the archive itself, read without febeam
        kind = {zi.filename: zi.compress_type for zi in zf.infolist()}
        assert zf.testzip() is None
    for k in (0, 1):
        assert kind[f"run{k}/response.npy"] == zipfile.ZIP_STORED
        assert kind[f"run{k}/load.npy"] == zipfile.ZIP_DEFLATED and kind[f"run{k}/t.npy"] == zipfile.ZIP_DEFLATED
    with np.load(path, allow_pickle=False) as data:  # numpy's own reader: every array as written
        np.testing.assert_array_equal(data["run1/response"], 2 * noise)
        np.testing.assert_array_equal(data["run0/load"], load)
        assert data["run1/omega_i"].item() == 2.0 and str(data["format"]) == FORMAT
        arrays = {key: data[key] for key in data.files}
    old = tmp_path / "old.npz"  # as febeam wrote records before: every member deflated
    np.savez_compressed(old, **arrays)
    for a, b in zip(read_records(path), read_records(old)):
        _same(a, b)
    for a, b in zip(read_records(path), recs):
        _same(a, b)


def test_simulate_out_round_trips(tmp_path, capsys):
    paths = [tmp_path / "s.npz", tmp_path / "s.csv"]
    for path in paths:
        assert main(["simulate", str(MODELS / "two_dof.toml"), "--signal", "burst", "--omega0", "15.4", "--cycles",
                     "6", "--omega-i", "0.7869", "--force-at", "x2", "--output", "x2", "--output", "x1",
                     "--quantity", "velocity", "--duration", "2", "--dt", "1e-3", "--out", str(path)]) == 0
    capsys.readouterr()
    a, b = (read_record(p) for p in paths)
    _same(a, b)
    assert a.names == ("load", "x2_velocity", "x1_velocity")
    assert dict(a.units) == {"load": "N", "x2_velocity": "m/s", "x1_velocity": "m/s"}
    assert (a.omega_i, a.signal, a.excitation, a.where) == (0.7869, "burst", "force", "x2")
    assert a.meta["cycles"] == 6 and a.meta["method"] == "exact"
    # the applied load is the paper's decayed burst (closed form)
    t = a.t
    burst = np.exp(-0.7869 * t) * np.sin(15.4 * t / 6) * np.sin(15.4 * t) * (t <= 6 * np.pi / 15.4)
    np.testing.assert_allclose(a["load"], burst, atol=1e-12)


# --------------------------------------------------------------- damaged and foreign files
def test_damaged_files_are_refused_naming_the_file(tmp_path):
    good = write_record(tmp_path / "good.npz", _record())
    cut = tmp_path / "cut.npz"
    cut.write_bytes(good.read_bytes()[: good.stat().st_size // 2])
    with pytest.raises(RecordError, match="cut.npz"):
        read_records(cut)
    pickled = tmp_path / "pickled.npz"
    np.savez(pickled, t=np.arange(3.0), load=np.array([{"a": 1}, 2, 3], dtype=object))
    with pytest.raises(RecordError, match="pickled.npz: 'load' holds pickled Python objects"):
        read_records(pickled)
    flat = tmp_path / "flat.npz"
    np.savez(flat, t=np.arange(3.0), load=np.ones((3, 2)))
    with pytest.raises(RecordError, match="flat.npz: column 'load' must be 1-D"):
        read_records(flat)
    nan = tmp_path / "nan.csv"
    nan.write_text("t,load,x\n0,1,2\n0.1,nan,2\n")
    with pytest.raises(RecordError, match="nan.csv: column 'load' holds 1 non-finite"):
        read_records(nan)
    no_t = tmp_path / "no_t.npz"
    np.savez(no_t, load=np.arange(3.0))
    with pytest.raises(RecordError, match="no_t.npz: no column 't'"):
        read_records(no_t)
    newer = tmp_path / "newer.npz"
    np.savez(newer, format=np.array("febeam.record/9"), t=np.arange(3.0), load=np.arange(3.0))
    with pytest.raises(RecordError, match="febeam.record/9"):
        read_records(newer)
    with pytest.raises(FileNotFoundError):
        read_records(tmp_path / "missing.npz")
    assert zipfile.is_zipfile(good)


def test_a_plain_npz_and_csv_are_read(tmp_path):
    t = np.arange(5.0)
    np.savez(tmp_path / "p.npz", t=t, load=t**2, x=-t, omega_i=np.array(3.0), signal=np.array("burst"))
    r = read_record(tmp_path / "p.npz")
    assert r.names == ("load", "x") and r.omega_i == 3.0 and r.signal == "burst" and r.units == {}
    (tmp_path / "p.csv").write_text("# omega_i = 3\n# units = SI\nt,load,x\n0,0,0\n1,1,-1\n")
    r = read_record(tmp_path / "p.csv")
    assert r.omega_i == 3.0 and r.meta["units"] == "SI"


# --------------------------------------------------------------- febeam run -> febeam qeff
def test_qeff_reads_the_file_febeam_run_writes(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["run", str(MODELS / "acrylic.toml"), "--out", str(out), "--duration", "1.0", "--dt", "2e-4",
                 "--no-figures", "--no-rerun"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    capsys.readouterr()
    recs = read_records(out / "timeseries.npz")
    assert [r.omega_i for r in recs] == [row["omega_i"] for row in summary["qeff"]]
    star = recs[-1]
    # the written channels are consistent: x = e^(-omega_i t) z and F = e^(-omega_i t) f
    wi = star.omega_i
    np.testing.assert_allclose(star["response"], np.exp(-wi * star.t) * star["target_response"], rtol=1e-12)
    np.testing.assert_allclose(star["load"], np.exp(-wi * star.t) * star["target_load"], rtol=1e-12, atol=1e-300)
    for row in summary["qeff"]:
        assert main(["qeff", str(out / "timeseries.npz"), "--omega-i", f"{row['omega_i']:.4g}", "--json"]) == 0
        cap = capsys.readouterr()
        assert "Casting" not in cap.err and "warning" not in cap.err, cap.err
        got = json.loads(cap.out)
        assert got["omega_i"] == row["omega_i"] and got["response"] == "response"
        # a different frequency grid (qeff's window and 4001 points): the half-power edges move by a fraction
        # of a grid step, ~0.03 rad/s against bandwidths >= 0.56 rad/s
        assert got["q_eff"] == pytest.approx(row["q_eff"], rel=0.01)
    # the physical channels give the same FRF as the target ones while nothing underflows
    H_phys = spectral.frf(star.t, star["load"], star["response"], wi, np.linspace(530, 570, 401))
    H_target = spectral.frf(star.t, star["target_load"], star["target_response"], 0.0, np.linspace(530, 570, 401))
    np.testing.assert_allclose(H_phys.H, H_target.H, rtol=1e-9)
    assert qeff_mod.qeff(H_phys).q_eff == pytest.approx(qeff_mod.qeff(H_target).q_eff, rel=1e-9)
