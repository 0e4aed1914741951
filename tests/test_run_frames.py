"""The animation frames of `febeam run`: node deflections from the modal coordinates, thinned display points."""

from __future__ import annotations

import json
import re
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from febeam.cli.main import main
from febeam.errors import AnalysisError
from febeam.excitation.signals import T
from febeam.experiment.run import frame_deflection, run_experiment
from febeam.model.location import locate
from febeam.model.modelfile import load_model
from febeam.numerics.exponential import exp_scaled
from febeam.transient import ExactModal, Output, PointForce, modal_basis, simulate
from febeam.transient.loads import BaseExcitation
from febeam.viz import rrd_read
from febeam.viz.shapes import display_points, node_positions
from febeam.viz.xdmf import read_xdmf_series

MODELS = Path(__file__).resolve().parents[1] / "models"


def _per_node(system, load, tf, xs, integrator, wi):
    """The old route: one displacement output per node (a dense Location each), the lfilter recurrence."""
    outs = [Output(locate(system, float(x)), name=f"n{i}") for i, x in enumerate(xs)]
    res = simulate(system, load, tf, method=replace(integrator, kernel="recurrence"), outputs=outs, shift=wi)
    return exp_scaled(tf, np.column_stack([res[o.name] for o in outs]), wi, sign=-1)


@pytest.fixture(scope="module")
def acrylic():
    return load_model(MODELS / "acrylic.toml")


def test_run_frames_match_per_node_simulations(acrylic):
    run = run_experiment(acrylic, duration=0.6, progress=False)
    system = acrylic.system
    xs = node_positions(system)
    integrator = ExactModal(modes=modal_basis(system, run.signal.omega_max))
    for s in run.simulations:
        assert s.w_frames.shape == (len(s.frame_index), len(xs))  # 41 nodes: every one drawn
        np.testing.assert_array_equal(s.frame_x, xs)
        np.testing.assert_array_equal(s.frame_points, np.arange(len(xs)))
        load = replace(run.load, signal=T(run.signal, s.omega_i))
        ref = _per_node(system, load, s.t[s.frame_index], xs, integrator, s.omega_i)
        peak = np.abs(ref).max()
        assert peak > 0
        assert np.abs(s.w_frames - ref).max() <= 1e-12 * peak
        assert not np.any(s.w_frames[:, 0])  # the clamp


def test_frames_under_general_damping():
    from febeam.excitation.signals import ToneBurst

    chain = load_model(MODELS / "two_dof.toml").system  # a general C: the complex modes
    tf = np.linspace(0.0, 2.0, 401)
    wi = 0.5
    load = PointForce(ToneBurst(3.0, 15.0, 4, wi), at="x2")
    got = frame_deflection(chain, load, tf, np.arange(2), ExactModal(), wi)
    outs = [Output("x1", name="a"), Output("x2", name="b")]
    res = simulate(chain, load, tf, method=ExactModal(kernel="recurrence"), outputs=outs, shift=wi)
    ref = exp_scaled(tf, np.column_stack([res["a"], res["b"]]), wi, sign=-1)
    assert np.abs(got - ref).max() <= 1e-12 * np.abs(ref).max()


def test_frames_under_base_excitation(acrylic):
    from febeam.excitation.signals import ToneBurst

    system = acrylic.system
    load = BaseExcitation(ToneBurst(5.0, 534.1, 8))
    tf = np.arange(0, 400) * 2e-4
    xs = node_positions(system)
    integrator = ExactModal(modes=modal_basis(system, load.signal.omega_max))
    got = frame_deflection(system, load, tf, np.arange(len(xs)), integrator)  # 41 points: through the coordinates
    ref = _per_node(system, load, tf, xs, integrator, 0.0)
    assert np.abs(got - ref).max() <= 1e-12 * np.abs(ref).max()
    few = frame_deflection(system, load, tf, np.array([0, 20, 40]), integrator)  # 3 points: through their rows
    assert np.abs(few - ref[:, [0, 20, 40]]).max() <= 1e-12 * np.abs(ref).max()


@pytest.mark.parametrize("n, most", [(2, 2), (41, 1000), (1000, 1000), (1001, 1000), (10001, 1000), (7, 3),
                                     (12, 5)])
def test_display_points_keep_both_ends_and_at_most_most(n, most):
    idx = display_points(n, most)
    assert idx[0] == 0 and idx[-1] == n - 1
    assert len(idx) <= most and np.all(np.diff(idx) > 0)
    if n <= most:
        np.testing.assert_array_equal(idx, np.arange(n))
    else:
        k = int(np.ceil((n - 1) / (most - 1)))
        np.testing.assert_array_equal(idx[:-1], np.arange(0, n - 1, k)[: len(idx) - 1])


def test_display_points_refuses_a_bad_count():
    with pytest.raises(AnalysisError, match="most must be an integer >= 2"):
        display_points(10, 1)


def _mesh_model(tmp_path, n_elements, duration):
    text = (MODELS / "acrylic.toml").read_text()
    text = re.sub(r"(?m)^n_elements = 40", f"n_elements = {n_elements}", text)
    text = re.sub(r"(?m)^duration = 10.0", f"duration = {duration}", text)
    path = tmp_path / f"acrylic_{n_elements}.toml"
    path.write_text(text)
    return path


def test_thinned_frames_are_exact_at_their_nodes(tmp_path):
    model = load_model(_mesh_model(tmp_path, 1200, 0.2))  # 1201 nodes: every 2nd one is drawn
    run = run_experiment(model, progress=False)
    system = model.system
    xs = node_positions(system)
    s = run.simulations[-1]
    assert len(s.frame_points) == 601 and s.frame_points[-1] == 1200
    np.testing.assert_array_equal(s.frame_x, xs[s.frame_points])
    assert any("601 of the 1201 nodes" in n for n in run.notes)
    pick = np.array([0, 1, 250, 599, 600])  # columns, the ends among them
    integrator = ExactModal(modes=modal_basis(system, run.signal.omega_max))
    load = replace(run.load, signal=T(run.signal, s.omega_i))
    ref = _per_node(system, load, s.t[s.frame_index], s.frame_x[pick], integrator, s.omega_i)
    assert np.abs(s.w_frames[:, pick] - ref).max() <= 1e-11 * np.abs(ref).max()


def test_run_on_a_large_mesh_writes_the_thinned_points(tmp_path, capsys):
    out = tmp_path / "big"
    rc = main(["run", str(_mesh_model(tmp_path, 3000, 0.3)), "--out", str(out), "--no-figures"])
    cap = capsys.readouterr()
    assert rc == 0, cap.err
    summary = json.loads((out / "summary.json").read_text())
    anim = summary["animation"]
    assert anim == {"frames": anim["frames"], "points": 751, "nodes": 3001, "thinned": True}
    note = next(n for n in summary["notes"] if "the animation shows" in n)
    assert "751 of the 3001 nodes" in note and "751 of the 3001 nodes" in cap.err
    points, lines, series, _ = read_xdmf_series(out / "deflection_omega_i_0.xdmf")
    assert points.shape == (751, 3) and lines.shape == (750, 2)
    assert series[0].point_data["w"].shape == (anim["frames"], 751)
    np.testing.assert_allclose(points[[0, -1], 0], [0.0, 0.130], rtol=0, atol=1e-15)
    _, x, w = rrd_read.deflection(out / "run.rrd", "omega_i_0")
    assert w.shape == (anim["frames"], 751)
    np.testing.assert_allclose(x, points[:, 0], rtol=0, atol=1e-6)  # the recording stores float32


def test_recording_draws_the_thinned_points_sent_in_parts(tmp_path, monkeypatch):
    from febeam.viz import rerun_log
    from febeam.viz.rerun_log import Trace, write_recording

    system = load_model(MODELS / "acrylic.toml").system
    xs = node_positions(system)
    pts = np.array([0, 3, 17, 40])
    t = np.arange(200) * 1e-3
    fi = np.arange(0, 200, 2)
    w = np.sin(np.outer(300.0 * t[fi], 1.0 + np.arange(4))) * 1e-3  # (100 frames, 4 points)
    tr = Trace(omega_i=0.0, t=t, x=np.sin(t), F=np.cos(t), w_nodes=w, frame_index=fi, x_nodes=xs[pts])
    monkeypatch.setattr(rerun_log, "FRAME_POINTS", 4 * 7)  # 7 frames per columnar call
    info = write_recording(tmp_path / "r.rrd", system=system, traces=[tr])
    frames, x, drawn = rrd_read.deflection(tmp_path / "r.rrd", tr.key)
    np.testing.assert_array_equal(frames, np.arange(100))
    np.testing.assert_allclose(x, xs[pts], rtol=1e-6)
    np.testing.assert_allclose(drawn, info.deflection_scale * w, rtol=1e-5, atol=1e-7 * info.deflection_scale)
    with pytest.raises(AnalysisError, match="x_nodes must be increasing"):
        Trace(omega_i=0.0, t=t, x=np.sin(t), F=np.cos(t), w_nodes=w, frame_index=fi, x_nodes=xs[:3])
