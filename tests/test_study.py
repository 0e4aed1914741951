"""Parameter studies: cases against closed forms, reproducible seeds, executors equal bit for bit."""

from __future__ import annotations

import csv
import math
import sys
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

from febeam import AnalysisError, load_model
from febeam.cli.main import main
from febeam.experiment.study import Normal, Uniform, plan, study

MODEL = "models/acrylic.toml"
CHEAP = ("omega_n", "mode_zeta", "omega_i_star")  # no sweep: a few ms per case


@pytest.fixture(scope="module")
def acrylic():
    return load_model(MODEL)


def _same(a, b):
    assert a.columns == b.columns
    for name in a.columns:
        x, y = a.table[name], b.table[name]
        if x.dtype == object:
            assert list(x) == list(y), name
        else:
            assert x.tobytes() == y.tobytes(), name  # bit for bit


def test_modulus_grid_scales_omega_n_like_sqrt_e(acrylic):
    E = [3.5e9, 4.0e9, 4.5e9]
    res = study(MODEL, {"E": E}, CHEAP)
    w = res.table["omega_n"]
    # Euler-Bernoulli: omega ~ sqrt(E I / (rho A)) L^-2 at fixed mesh, exactly
    np.testing.assert_allclose(w / w[0], np.sqrt(np.array(E) / E[0]), rtol=1e-12)
    # the file's damping law is fitted to zeta at modes 1 and 2 for every E: the pole has the file's zeta and
    # omega_i* = zeta omega_n (eq. 2-8)
    np.testing.assert_allclose(res.table["mode_zeta"], acrylic.measured.zeta_mean, rtol=1e-9)
    np.testing.assert_allclose(res.table["omega_i_star"], res.table["mode_zeta"] * w, rtol=1e-12)
    assert list(res.table["error"]) == ["", "", ""]


def test_default_case_keeps_the_calibrated_modulus(acrylic):
    res = study(MODEL, {}, ("omega_n",))
    # the file's [calibration] sets omega_1 to the measured 549.2 rad/s; the study keeps that modulus
    assert res.n_cases == 1
    assert res.table["omega_n"][0] == pytest.approx(acrylic.measured.omega_n_mean, rel=1e-9)


def test_tip_mass_against_rayleighs_cantilever_estimate(acrylic):
    beam = acrylic.beam
    m_beam = beam.rho * beam.A * beam.length
    m_tip = 0.5 * m_beam
    res = study(MODEL, {"tip_mass": [m_tip]}, ("omega_n",))
    k = 3 * beam.E * beam.I / beam.length**3
    estimate = math.sqrt(k / (m_tip + 33 / 140 * m_beam))  # static deflection shape: ~1 % high at this ratio
    assert res.table["omega_n"][0] == pytest.approx(estimate, rel=0.015)
    assert res.table["omega_n"][0] < estimate


def test_q_eff_at_zero_decay_is_one_over_two_zeta(acrylic):
    res = study(MODEL, {"omega_i": [0.0]}, ("mode_zeta", "q_eff", "q_eff_0"))
    z = res.table["mode_zeta"][0]
    # half-power Q of a lightly damped mode, 1/(2 zeta) to O(zeta), and the record (10 s) is long
    assert res.table["q_eff"][0] == pytest.approx(1 / (2 * z), rel=0.02)
    assert res.table["q_eff"][0] == res.table["q_eff_0"][0]


def test_monte_carlo_draws_are_seeded_and_follow_the_spread(acrylic):
    cases, seeds = plan(acrylic, {"zeta": "spread", "E": [4e9, 4.4e9]}, n=200, seed=3)
    assert len(cases) == 400 and len(set(seeds)) == 400
    assert [c["E"] for c in cases[:2]] == [4e9, 4e9] and cases[200]["E"] == 4.4e9  # grid point, then its draws
    z = np.array([c["zeta"] for c in cases])
    m = acrylic.measured
    assert abs(z.mean() - m.zeta_mean) < 5 * m.zeta_sd / math.sqrt(z.size)
    assert z.std(ddof=1) == pytest.approx(m.zeta_sd, rel=0.15)
    again, seeds2 = plan(acrylic, {"zeta": "spread", "E": [4e9, 4.4e9]}, n=200, seed=3)
    assert again == cases and seeds2 == seeds
    other, _ = plan(acrylic, {"zeta": "spread", "E": [4e9, 4.4e9]}, n=200, seed=4)
    assert other != cases
    u, _ = plan(acrylic, {"width": Uniform(0.019, 0.021), "length": Normal(0.13, 0.0)}, n=50)
    assert all(0.019 <= c["width"] < 0.021 and c["length"] == 0.13 for c in u)


def test_process_pool_equals_serial_bit_for_bit():
    params = {"E": [4.0e9, 4.5e9], "zeta": "spread"}
    serial = study(MODEL, params, CHEAP + ("q_eff",), n=3, seed=7)
    with ProcessPoolExecutor(2) as ex:
        pooled = study(MODEL, params, CHEAP + ("q_eff",), n=3, seed=7, executor=ex)
    _same(serial, pooled)


@pytest.fixture(scope="module")
def dask_cluster():
    """A Dask LocalCluster of two worker processes, one thread each (Dask is a test dependency).

    The workers are forked on Linux: spawned ones (Dask's default, and what ``dask worker`` starts)
    import Dask, SciPy and febeam afresh, 5 s of CPU that a loaded 2-core machine stretches to 20-30 s;
    the tasks still travel to them pickled, over TCP, as on a cluster.
    """
    import dask
    import distributed

    method = "fork" if sys.platform == "linux" else "spawn"
    with dask.config.set({"distributed.worker.multiprocessing-method": method}):
        with distributed.LocalCluster(n_workers=2, processes=True, threads_per_worker=1,
                                      dashboard_address=None) as cluster:
            yield cluster


DASK_PARAMS = {"E": [4.0e9, 4.5e9], "zeta": "spread"}


def test_dask_local_cluster_equals_serial_bit_for_bit(dask_cluster):
    import distributed

    serial = study(MODEL, DASK_PARAMS, CHEAP + ("q_eff",), n=2, seed=11)
    with distributed.Client(dask_cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        done = []
        on_dask = study(MODEL, DASK_PARAMS, CHEAP + ("q_eff",), n=2, seed=11, executor=client.get_executor(),
                        progress=lambda k, n: done.append((k, n)))
    _same(serial, on_dask)
    assert done[-1] == (4, 4) and len(done) == 4


def test_cli_runs_the_cases_on_a_scheduler(dask_cluster, tmp_path, capsys):
    serial = study(MODEL, DASK_PARAMS, CHEAP, n=2, seed=5)
    out = tmp_path / "dask.csv"
    code = main(["study", MODEL, "--grid", "E=4e9,4.5e9", "--mc", "zeta=spread", "--n", "2", "--seed", "5",
                 "--outputs", ",".join(CHEAP), "--scheduler", dask_cluster.scheduler_address, "--out", str(out)])
    assert code == 0
    assert f"4 cases on {dask_cluster.scheduler_address}" in capsys.readouterr().out
    assert out.read_text() == serial.csv_text()  # floats written with repr: equal text is equal bits


def test_table_reads_back_bit_for_bit(tmp_path):
    res = study(MODEL, {"E": [4.0e9, 4.3e9]}, CHEAP)
    path = res.write(tmp_path / "t.csv")
    with open(path) as fh:
        rows = list(csv.DictReader(fh))
    assert [float(r["omega_n"]) for r in rows] == list(res.table["omega_n"])
    assert [int(r["seed"]) for r in rows] == [int(s) for s in res.table["seed"]]
    pq = pytest.importorskip("pyarrow.parquet")
    back = pq.read_table(res.write(tmp_path / "t.parquet")).to_pydict()
    assert back["omega_n"] == list(res.table["omega_n"])
    with pytest.raises(AnalysisError, match=r"\.csv or \.parquet"):
        res.write(tmp_path / "t.txt")


def test_bad_study_input_is_named(acrylic):
    with pytest.raises(AnalysisError, match="unknown study parameter 'Young'"):
        study(MODEL, {"Young": [1.0]})
    with pytest.raises(AnalysisError, match="unknown study output 'Q'"):
        study(MODEL, {}, ("Q",))
    with pytest.raises(AnalysisError, match="known only for zeta"):
        study(MODEL, {"E": "spread"})
    with pytest.raises(AnalysisError, match="finite numbers"):
        study(MODEL, {"E": []})
    with pytest.raises(AnalysisError, match="seed must be an integer"):
        study(MODEL, {}, seed=1.5)
    big, _ = plan(MODEL, {"zeta": "spread"}, n=1, seed=2**62 + 1)  # exact: no float on the way
    assert big != plan(MODEL, {"zeta": "spread"}, n=1, seed=2**62)[0]


def test_a_failing_case_is_recorded_not_raised():
    res = study(MODEL, {"zeta": [0.02, 1.5]}, ("omega_n",))
    assert res.table["error"][0] == "" and "zeta" in res.table["error"][1]
    assert math.isfinite(res.table["omega_n"][0]) and math.isnan(res.table["omega_n"][1])


def test_cli_writes_the_table(tmp_path, capsys):
    out = tmp_path / "table.csv"
    code = main(["study", MODEL, "--grid", "E=4e9:4.5e9:3", "--mc", "zeta=spread", "--n", "2", "--seed", "1",
                 "--outputs", "omega_n,mode_zeta", "--out", str(out)])
    assert code == 0
    text = capsys.readouterr().out
    assert "6 cases" in text and "omega_n" in text
    rows = list(csv.DictReader(open(out)))
    assert len(rows) == 6 and [float(r["E"]) for r in rows[::2]] == [4e9, 4.25e9, 4.5e9]
    assert main(["study", MODEL, "--grid", "E=4e9:4.5e9:x"]) == 2
    assert main(["study", MODEL, "--mc", "zeta=lognormal:1:2"]) == 2
    assert main(["study", MODEL, "--grid", "E=4e9", "--mc", "E=normal:4e9:1e8"]) == 2
    assert main(["study", MODEL, "--out", str(tmp_path / "t.json")]) == 2
    err = capsys.readouterr().err
    assert "--out must end in .csv or .parquet" in err and "given twice" in err
