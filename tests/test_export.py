"""ParaView export read back with meshio: cells, point data, time steps."""

import meshio
import numpy as np
import pytest

import febeam
from febeam.errors import AnalysisError
from febeam.viz.export import write_deflection_xdmf, write_modes_vtu

BETA_L = (1.875104068711961, 4.694091132974174, 7.854757438237613)  # clamped-free roots


def _cantilever_mode(x, L, bl):
    """Closed-form Euler-Bernoulli cantilever mode shape (unnormalised)."""
    b = bl / L
    sigma = (np.cosh(bl) + np.cos(bl)) / (np.sinh(bl) + np.sin(bl))
    return np.cosh(b * x) - np.cos(b * x) - sigma * (np.sinh(b * x) - np.sin(b * x))


@pytest.fixture(scope="module")
def cantilever():
    beam = febeam.Beam.rectangular(0.13, 0.02, 4.76e-3, 4.35e9, 1180, n_elements=30)
    system = beam.system()
    return system, febeam.modes(system, 3)


def test_modes_vtu_has_line_cells_and_every_mode(tmp_path, cantilever):
    system, modal = cantilever
    path = write_modes_vtu(system, modal, tmp_path / "modes.vtu")
    mesh = meshio.read(path)
    assert len(mesh.points) == 31
    np.testing.assert_allclose(mesh.points[:, 0], system.mesh.node_x)
    assert [c.type for c in mesh.cells] == ["line"]
    np.testing.assert_array_equal(mesh.cells[0].data, np.column_stack([np.arange(30), np.arange(1, 31)]))
    for j, bl in enumerate(BETA_L, start=1):
        w = mesh.point_data[f"mode_{j}_w"]
        assert w[0] == 0.0  # clamped
        np.testing.assert_array_equal(mesh.point_data[f"mode_{j}"][:, 2], w)
        ref = _cantilever_mode(mesh.points[:, 0], 0.13, bl)
        corr = abs(w @ ref) / (np.linalg.norm(w) * np.linalg.norm(ref))
        assert corr > 1 - 1e-8, f"mode {j} differs from the closed form (correlation {corr})"
    assert "mode_4_w" not in mesh.point_data
    assert not list(tmp_path.glob(".*part*")), "temporary file left behind"


def test_xdmf_time_series_round_trips(tmp_path, cantilever):
    system, modal = cantilever
    t = np.linspace(0.0, 0.05, 101)
    q = np.sin(modal.omega[0] * t)
    u = np.outer(q, modal.shapes[:, 0])
    path = write_deflection_xdmf(system, t, u, tmp_path / "deflection.xdmf", max_steps=None)
    with meshio.xdmf.TimeSeriesReader(path) as reader:
        points, cells = reader.read_points_cells()
        assert len(points) == 31 and cells[0].type == "line" and len(cells[0].data) == 30
        assert reader.num_steps == 101
        tip = system.dof("w30")
        for k in (0, 37, 100):
            tk, pd, _ = reader.read_data(k)
            assert tk == pytest.approx(t[k])
            assert pd["w"][-1] == pytest.approx(u[k, tip], abs=1e-15)
            np.testing.assert_array_equal(pd["deflection"][:, 2], pd["w"])


def test_xdmf_strides_to_max_steps(tmp_path, cantilever):
    system, modal = cantilever
    t = np.linspace(0.0, 1.0, 1001)
    u = np.zeros((1001, system.n_dof))
    path = write_deflection_xdmf(system, t, u, tmp_path / "d.xdmf", max_steps=100)
    with meshio.xdmf.TimeSeriesReader(path) as reader:
        reader.read_points_cells()
        assert reader.num_steps == len(range(0, 1001, 11)) <= 100  # stride ceil(1001/100) = 11
        assert reader.read_data(1)[0] == pytest.approx(t[11])


def test_export_rejects_mismatched_arrays(tmp_path, cantilever):
    system, _ = cantilever
    with pytest.raises(AnalysisError, match="u must have shape"):
        write_deflection_xdmf(system, np.arange(3.0), np.zeros((3, 5)), tmp_path / "x.xdmf")
    assert not (tmp_path / "x.xdmf").exists()


def test_nodal_deflection_xdmf_round_trips_and_rejects_bad_input(tmp_path, cantilever):
    from febeam.viz.export import write_nodal_deflection_xdmf

    system, _ = cantilever
    n_points = len(system.mesh.node_x)
    t = np.linspace(0.0, 1.0, 7)
    w = np.outer(np.sin(t), system.mesh.node_x**2)  # any nodal field
    path = write_nodal_deflection_xdmf(system, t, w, tmp_path / "w.xdmf", max_steps=None)
    with meshio.xdmf.TimeSeriesReader(path) as reader:
        points, cells = reader.read_points_cells()
        got = [reader.read_data(k) for k in range(reader.num_steps)]
    assert len(points) == n_points and len(cells[0].data) == n_points - 1
    np.testing.assert_allclose([g[0] for g in got], t)
    np.testing.assert_allclose(np.array([g[1]["w"] for g in got]), w)
    with pytest.raises(AnalysisError, match="w must have shape"):
        write_nodal_deflection_xdmf(system, t, w[:, :-1], tmp_path / "bad.xdmf")
    with pytest.raises(AnalysisError, match="must end in .xdmf"):
        write_nodal_deflection_xdmf(system, t, w, tmp_path / "bad.txt")
    with pytest.raises(AnalysisError, match="increasing"):
        write_nodal_deflection_xdmf(system, t[::-1], w, tmp_path / "bad.xdmf")
    assert not (tmp_path / "bad.xdmf").exists() and not (tmp_path / "bad.txt").exists()
