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
        np.testing.assert_array_equal(mesh.point_data[f"mode_{j}_mass_normalised"][:, 2], w)
        shown = mesh.point_data[f"mode_{j}"][:, 2]  # display-scaled: peak 10 % of the length, same shape
        assert np.abs(shown).max() == pytest.approx(0.1 * 0.13, rel=1e-12)
        np.testing.assert_allclose(shown * (np.abs(w).max() / np.abs(shown).max()), w, rtol=1e-12, atol=0)
        ref = _cantilever_mode(mesh.points[:, 0], 0.13, bl)
        corr = abs(w @ ref) / (np.linalg.norm(w) * np.linalg.norm(ref))
        assert corr > 1 - 1e-8, f"mode {j} differs from the closed form (correlation {corr})"
    assert "mode_4_w" not in mesh.point_data
    assert not list(tmp_path.glob(".*part*")), "temporary file left behind"


def test_xdmf_time_series_round_trips_through_meshio_reader(tmp_path, cantilever):
    """Inline XML: meshio's own XDMF reader (no febeam code) reads the steps back."""
    system, modal = cantilever
    t = np.linspace(0.0, 0.05, 101)
    q = np.sin(modal.omega[0] * t)
    u = np.outer(q, modal.shapes[:, 0])
    path = write_deflection_xdmf(system, t, u, tmp_path / "deflection.xdmf", max_steps=None, heavy="xml")
    assert not (tmp_path / "deflection.h5").exists()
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


def _check_xdmf3_rules(path):
    """The rules ParaView's Xdmf3 reader needs, checked on the XML."""
    import xml.etree.ElementTree as ET

    root = ET.parse(path).getroot()
    assert root.tag == "Xdmf" and root.get("Version").startswith("3")
    domain = root.find("Domain")
    assert not [g for g in domain.findall("Grid") if g.get("GridType") != "Collection"], "stray top-level grid"
    include = "{http://www.w3.org/2001/XInclude}include"
    for coll in domain.findall("Grid"):
        steps = coll.findall("Grid")
        first = steps[0]
        for g in steps:
            assert g.get("GridType") == "Uniform" and len(g.findall("Time")) == 1
            topo, geo, inc = g.findall("Topology"), g.findall("Geometry"), g.findall(include)
            if g is first:  # one topology and one geometry per grid: its own ...
                assert len(topo) == 1 and len(geo) == 1 and not inc
                assert topo[0].get("TopologyType") == "Polyline" and topo[0].get("NodesPerElement") == "2"
                n_el = int(topo[0].get("NumberOfElements"))
                assert topo[0].find("DataItem").get("Dimensions") == f"{n_el} 2"
            else:  # ... or the first step's, included
                assert not topo and not geo and len(inc) == 1
                assert "/Grid[1]/*[self::Topology or self::Geometry]" in inc[0].get("xpointer")
    return domain


def test_xdmf_hdf5_heavy_data_match_the_inline_file(tmp_path, cantilever):
    h5py = pytest.importorskip("h5py")
    from febeam.viz.xdmf import read_xdmf_series

    system, modal = cantilever
    t = np.linspace(0.0, 0.05, 51)
    u = np.outer(np.sin(modal.omega[1] * t), modal.shapes[:, 1])
    xml = write_deflection_xdmf(system, t, u, tmp_path / "a.xdmf", max_steps=None, heavy="xml",
                                name="omega_i = 0 rad/s", info={"omega_i": "0.0 rad/s"})
    h5 = write_deflection_xdmf(system, t, u, tmp_path / "b.xdmf", max_steps=None, heavy="hdf5",
                               name="omega_i = 0 rad/s", info={"omega_i": "0.0 rad/s"})
    assert (tmp_path / "b.h5").exists() and (tmp_path / "b.xdmf").stat().st_size < (tmp_path / "a.xdmf").stat().st_size
    for p in (xml, h5):
        _check_xdmf3_rules(p)
    with h5py.File(tmp_path / "b.h5") as f:  # the heavy data themselves, read without febeam
        np.testing.assert_array_equal(f["/geometry"][:, 0], system.mesh.node_x)
        w_h5 = f["/series_0/w"][()]
    with meshio.xdmf.TimeSeriesReader(xml) as reader:
        reader.read_points_cells()
        w_xml = np.array([reader.read_data(k)[1]["w"] for k in range(reader.num_steps)])
    np.testing.assert_array_equal(w_h5, w_xml)
    points, lines, series, info = read_xdmf_series(h5)
    assert [s.name for s in series] == ["omega_i = 0 rad/s"] and series[0].info == {"omega_i": "0.0 rad/s"}
    np.testing.assert_array_equal(series[0].point_data["w"], w_xml)
    np.testing.assert_allclose(series[0].t, t)


def test_xdmf_holds_one_named_series_per_run(tmp_path, cantilever):
    from febeam.viz.export import write_nodal_deflection_xdmf
    from febeam.viz.xdmf import read_xdmf_series

    system, _ = cantilever
    x = system.mesh.node_x
    runs = [(f"omega_i = {wi:g} rad/s", np.linspace(0, 1, 5 + k), np.outer(np.linspace(0, 1, 5 + k), x) * wi,
             {"omega_i": repr(wi)}) for k, wi in enumerate((0.0, 7.0, 15.58))]
    path = write_nodal_deflection_xdmf(system, runs, tmp_path / "d.xdmf", max_steps=None)
    domain = _check_xdmf3_rules(path)
    assert [g.get("Name") for g in domain.findall("Grid")] == [r[0] for r in runs]
    _, _, series, _ = read_xdmf_series(path)
    for (name, t, w, info), s in zip(runs, series):
        assert s.name == name and s.info == info
        np.testing.assert_allclose(s.t, t)
        np.testing.assert_allclose(s.point_data["w"], w)


def test_xdmf_strides_to_max_steps(tmp_path, cantilever):
    system, modal = cantilever
    t = np.linspace(0.0, 1.0, 1001)
    u = np.zeros((1001, system.n_dof))
    path = write_deflection_xdmf(system, t, u, tmp_path / "d.xdmf", max_steps=100, heavy="xml")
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
    path = write_nodal_deflection_xdmf(system, [("run", t, w, {})], tmp_path / "w.xdmf", max_steps=None,
                                       heavy="xml")
    with meshio.xdmf.TimeSeriesReader(path) as reader:
        points, cells = reader.read_points_cells()
        got = [reader.read_data(k) for k in range(reader.num_steps)]
    assert len(points) == n_points and len(cells[0].data) == n_points - 1
    np.testing.assert_allclose([g[0] for g in got], t)
    np.testing.assert_allclose(np.array([g[1]["w"] for g in got]), w)
    with pytest.raises(AnalysisError, match="w of .run. must have shape"):
        write_nodal_deflection_xdmf(system, [("run", t, w[:, :-1], {})], tmp_path / "bad.xdmf")
    with pytest.raises(AnalysisError, match="must end in .xdmf"):
        write_nodal_deflection_xdmf(system, [("run", t, w, {})], tmp_path / "bad.txt")
    with pytest.raises(AnalysisError, match="increasing"):
        write_nodal_deflection_xdmf(system, [("run", t[::-1], w, {})], tmp_path / "bad.xdmf")
    assert not (tmp_path / "bad.xdmf").exists() and not (tmp_path / "bad.txt").exists()


@pytest.mark.parametrize("heavy", ["xml", "hdf5"])
def test_xdmf_steps_hold_their_own_index_time_and_data_whatever_the_names(tmp_path, heavy):
    """Every step of every series, parsed back: its name, its exact time, its slice or inline values.

    Names and keys hold XML's special characters and printf/format directives (the steps are
    written from one template); a one-step series has no later steps.
    """
    import xml.etree.ElementTree as ET

    from febeam.viz.xdmf import XdmfSeries, read_xdmf_series, write_xdmf_series

    if heavy == "hdf5":
        pytest.importorskip("h5py")
    rng = np.random.default_rng(3)
    points = np.column_stack([np.linspace(0.0, 1.0, 4), np.zeros(4), np.zeros(4)])
    lines = np.array([[0, 1], [1, 2], [2, 3]])
    names = ['a & b <"c"> 100% %s %(k)s {0}', "one step", "third"]
    runs = [XdmfSeries(names[0], np.cumsum(rng.uniform(0.1, 1.0, 7)) / 3, {"w%d": rng.normal(size=(7, 4)),
                                                                           "v&<": rng.normal(size=(7, 4, 3))},
                       {"omega_i": "1 & 2"}),
            XdmfSeries(names[1], np.array([0.1]), {"w": rng.normal(size=(1, 4))}),
            XdmfSeries(names[2], np.array([0.0, 1e-300, 0.1 + 0.2]), {"w": rng.normal(size=(3, 4))})]
    path = write_xdmf_series(tmp_path / "s.xdmf", points, lines, runs, heavy=heavy)
    domain = ET.parse(path).getroot().find("Domain")
    for j, (coll, run) in enumerate(zip(domain.findall("Grid"), runs)):
        assert coll.get("Name") == run.name
        steps = coll.findall("Grid")
        assert len(steps) == len(run.t)
        for k, g in enumerate(steps):
            assert g.get("Name") == (f"series_{j}_mesh" if k == 0 else f"series_{j}_step_{k}")
            assert float(g.find("Time").get("Value")) == run.t[k]  # exact: written as repr
            for att, (key, a) in zip(g.findall("Attribute"), run.point_data.items()):
                item = att.find("DataItem")
                assert att.get("Name") == key and item.get("Dimensions") == " ".join(map(str, a.shape[1:]))
                if heavy == "hdf5":
                    ref, _, sel = item.text.partition("|")
                    assert ref == f"s.h5:/series_{j}/{key}" and sel.split(":")[0].split()[0] == str(k)
                else:
                    np.testing.assert_array_equal(np.array(item.text.split(), dtype=float), a[k].ravel())
    _, _, back, _ = read_xdmf_series(path)
    for run, s in zip(runs, back):
        assert s.name == run.name and s.info == dict(run.info)
        np.testing.assert_array_equal(s.t, run.t)
        for key, a in run.point_data.items():
            np.testing.assert_array_equal(s.point_data[key], a)


def test_xdmf_refuses_names_xml_cannot_hold(tmp_path):
    from febeam.viz.xdmf import XdmfSeries, write_xdmf_series

    points, lines = np.zeros((2, 3)), np.array([[0, 1]])
    for name, key in (("bad\x01name", "w"), ("ok", "w\x00")):
        with pytest.raises(AnalysisError, match="control characters"):
            write_xdmf_series(tmp_path / "x.xdmf", points, lines,
                              [XdmfSeries(name, np.array([0.0, 1.0]), {key: np.zeros((2, 2))})], heavy="xml")
    assert not list(tmp_path.iterdir())
