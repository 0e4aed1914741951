"""``febeam identify`` and ``febeam qeff`` of several records, in-process, on files febeam writes itself."""

import json
import shutil

import numpy as np
import pytest

pytest.importorskip("pyuff")

import febeam as fb  # noqa: E402
from febeam.cli.main import main  # noqa: E402
from febeam.experiment.hammer import hammer_test  # noqa: E402
from febeam.frequency.estimators import frf_estimate  # noqa: E402
from febeam.io import uff  # noqa: E402


@pytest.fixture(scope="module")
def hits(tmp_path_factory):
    """Two tests of the aluminium beam, 2 hits each, as UFF58 time records; and one as an FRF."""
    d = tmp_path_factory.mktemp("hammer")
    system = fb.load_model("models/aluminium.toml").system
    paths = []
    for k in range(2):
        ht = hammer_test(system, "tip", duration=4.0, dt=2e-4, n_hits=2, snr_db=30.0, seed=k)
        funcs = []
        for j in range(2):
            funcs += uff.series_functions(ht.t, ht.forces[j], {"tip": ht.responses[j]}, ref_node=41)
        paths.append(uff.write_uff(d / f"test{k}.uff", funcs))
    est = frf_estimate(ht.t, ht.forces, ht.responses)
    frf_path = uff.write_uff(d / "frf.uff", [uff.UffFunction("frf", est.omega, est.H1, "displacement", name="H1")])
    return d, paths, frf_path, fb.poles(system, 1)


def test_identify_writes_the_model(hits, tmp_path, capsys):
    _, paths, _, ref = hits
    model = shutil.copy("models/aluminium.toml", tmp_path / "al.toml")
    assert main(["identify", *map(str, paths), "--band", "300:900", "--write-model", str(model), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert len(out["tests"]) == 2 and out["written"]["mode"] == 1
    m = fb.load_model(model).measured
    assert len(m.omega_n) == 2
    for w, z in zip(m.omega_n, m.zeta):
        assert abs(w / ref.omega_n[0] - 1) < 1e-3 and abs(z / ref.zeta[0] - 1) < 0.05


def test_identify_frf_file_text_and_plot(hits, tmp_path, capsys):
    _, _, frf_path, ref = hits
    png = tmp_path / "stab.png"
    assert main(["identify", str(frf_path), "--band", "300:900", "--stabilisation", "--plot", str(png)]) == 0
    out = capsys.readouterr().out
    assert "stabilisation" in out and "FRF 'H1' [m/N]" in out
    assert png.stat().st_size > 1000


def test_identify_csv(tmp_path, capsys):
    system = fb.load_model("models/aluminium.toml").system
    ht = hammer_test(system, "tip", duration=2.0, dt=2e-4, snr_db=40.0)
    path = tmp_path / "hit.csv"
    np.savetxt(path, np.column_stack([ht.t, ht.forces[0], ht.responses[0]]), delimiter=",",
               header="t,load,tip", comments="")
    assert main(["identify", str(path), "--band", "300:900", "--json"]) == 0
    (mode,) = json.loads(capsys.readouterr().out)["tests"][0]
    assert mode["omega_n"] == pytest.approx(581.2, rel=1e-3)


def test_identify_errors(hits, tmp_path, capsys):
    _, paths, _, _ = hits
    assert main(["identify", str(tmp_path / "none.uff")]) == 2
    assert "no such file" in capsys.readouterr().err
    assert main(["identify", str(paths[0]), "--mode", "2"]) == 2
    assert "--mode applies to --write-model" in capsys.readouterr().err
    assert main(["identify", str(paths[0]), "--band", "900:300"]) == 2


def test_qeff_of_several_records(tmp_path, capsys):
    """Two noisy bursts of the SDOF: averaged H1 gives Q_eff ~ 10 (Table 1)."""
    sys_ = fb.sdof(1.0, 1.0e4, 10.0)
    t = fb.time_grid(4.0, 1e-3)
    res = fb.simulate(sys_, fb.PointForce(fb.ToneBurst(1.0, 100.0, 3), at="x1"), t)
    x = res.outputs[res.names[0]]
    rng = np.random.default_rng(0)
    paths = []
    for k in range(3):
        p = tmp_path / f"b{k}.csv"
        with open(p, "w") as fh:
            fh.write("# omega_i = 0.0\n")
            np.savetxt(fh, np.column_stack([t, res.load, x + 1e-3 * np.abs(x).max() * rng.normal(size=t.size)]),
                       delimiter=",", header="t,load,x1", comments="")
        paths.append(str(p))
    assert main(["qeff", *paths, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["records"] == 3 and out["q_eff"] == pytest.approx(10.0, rel=0.05)
    funcs = [f for k in range(2) for f in uff.series_functions(t[:-1], res.load[:-1], {"x1": x[:-1]})]
    uff.write_uff(tmp_path / "b.uff", funcs)
    assert main(["qeff", str(tmp_path / "b.uff")]) == 2
    assert "give --omega-i" in capsys.readouterr().err
    assert main(["qeff", str(tmp_path / "b.uff"), "--omega-i", "0", "--estimator", "H2"]) == 0
    assert "2 records" in capsys.readouterr().out


def test_identify_picks_the_response_as_qeff_does(tmp_path, capsys):
    """One picker for both commands: the target signal target_<name> is not a second response."""
    from febeam.io.records import Record, write_record

    system = fb.load_model("models/aluminium.toml").system
    ht = hammer_test(system, "tip", duration=2.0, dt=2e-4, snr_db=40.0)
    x = ht.responses[0]
    path = write_record(tmp_path / "hit.npz", Record(t=ht.t, channels={"load": ht.forces[0], "tip": x,
                                                                     "target_tip": x}, omega_i=0.0))
    assert main(["identify", str(path), "--band", "300:900", "--json"]) == 0
    (mode,) = json.loads(capsys.readouterr().out)["tests"][0]
    assert mode["omega_n"] == pytest.approx(581.2, rel=1e-3)
