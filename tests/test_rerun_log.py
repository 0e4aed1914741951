"""Rerun recordings read back: entity paths, row counts, values, blueprint, headless spawn."""

import time

import numpy as np
import pytest
import rerun as rr

import febeam
from febeam.errors import AnalysisError
from febeam.viz import rrd_read
from febeam.viz.rerun_log import (BEAM_LANE, MAX_BARS, MODE_LANE, FrfCurve, Trace, event_window, omega_i_key,
                                  viewer_can_spawn, write_recording)
from febeam.viz.shapes import smooth_deflection

OMEGA_I = (0.0, 15.6)


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    rr.set_strict_mode(True)
    beam = febeam.Beam.rectangular(0.13, 0.02, 4.76e-3, 4.35e9, 1180, n_elements=20)
    system = beam.system()
    modal = febeam.modes(system, 3)
    t = np.arange(30_000) * 1e-4
    tip = system.dof("w20")
    traces, frfs = [], []
    for k, wi in enumerate(OMEGA_I):
        q = (k + 1) * 1e-4 * np.exp(-wi * t) * np.sin(540.0 * t)
        u = np.outer(q, modal.shapes[:, 0])
        traces.append(Trace(omega_i=wi, t=t, x=u[:, tip], F=20 * np.exp(-wi * t) * np.sin(534.1 * t), u=u,
                            output="tip", load_at=0.013, output_at=0.13))
        w = np.linspace(450.0, 650.0, 2001)
        zeta = 0.028 if wi == 0 else 0.002
        # single-mode closed form: peak at wn sqrt(1 - 2 zeta^2), half-power width 2 zeta wn (light damping)
        frfs.append(FrfCurve(wi, w, 1 / np.abs(549.2**2 - w**2 + 2j * zeta * 549.2 * w), q_eff=1 / (2 * zeta),
                             omega_peak=549.2 * np.sqrt(1 - 2 * zeta**2), bandwidth=2 * zeta * 549.2))
    path = tmp_path_factory.mktemp("rrd") / "run.rrd"
    t0 = time.perf_counter()
    info = write_recording(path, system=system, modal=modal, traces=traces, frfs=frfs,
                           summary="# acrylic\nmodel text", qeff_table="| ωi | Q |", recording_id="test-run",
                           frame_dt=2 * np.pi / 534.1 / 12, max_frames=500)
    elapsed = time.perf_counter() - t0
    return dict(path=path, info=info, system=system, modal=modal, traces=traces, frfs=frfs, elapsed=elapsed)


def test_entity_paths_and_timelines(recorded):
    paths = set(rrd_read.entity_paths(recorded["path"]))
    for wi in OMEGA_I:
        key = omega_i_key(wi)
        for ent in (f"/response/x/{key}", f"/response/z/{key}", f"/excitation/F/{key}", f"/excitation/f/{key}",
                    f"/beam/deflection/{key}", f"/beam/undeformed/{key}", f"/beam/markers/{key}",
                    f"/beam/labels/{key}", f"/frf/normalised/{key}", f"/frf/magnitude/{key}",
                    f"/frf_bars/{key}/half_power_band", f"/frf_bars/{key}/outside"):
            assert ent in paths, ent
    for j in (1, 2, 3):
        assert f"/modes/mode_{j}" in paths
    assert {"/info/model", "/info/qeff", "/beam/deflection"} <= paths
    assert set(rrd_read.timelines(recorded["path"])) == {"time", "frame", "omega_mrad_s"}
    assert rrd_read.n_blueprints(recorded["path"]) == 1
    assert omega_i_key(15.6) == "omega_i_15_6" and omega_i_key(0) == "omega_i_0"


def test_time_series_values_are_exact(recorded):
    for tr in recorded["traces"]:
        t, x = rrd_read.scalars(recorded["path"], f"/response/x/{tr.key}")
        assert len(x) == 30_000
        np.testing.assert_array_equal(x, tr.x)
        np.testing.assert_allclose(t, tr.t, atol=1e-9)
        _, z = rrd_read.scalars(recorded["path"], f"/response/z/{tr.key}")
        # z = e^(omega_i t) x computed independently here
        np.testing.assert_allclose(z, np.exp(tr.omega_i * tr.t) * tr.x, rtol=1e-13, atol=0)
        _, f = rrd_read.scalars(recorded["path"], f"/excitation/f/{tr.key}")
        np.testing.assert_allclose(f, 20 * np.sin(534.1 * tr.t), rtol=1e-12, atol=1e-12)


def test_animated_beam_is_scaled_and_the_scale_is_recorded(recorded):
    system, traces = recorded["system"], recorded["traces"]
    scale = rrd_read.static_values(recorded["path"], "/beam/deflection", "deflection_scale")[0]
    peak = max(np.abs(t.u).max() for t in traces)
    assert scale == pytest.approx(0.15 * 0.13 / peak)
    assert recorded["info"].deflection_scale == pytest.approx(scale)
    stride = round(2 * np.pi / 534.1 / 12 / 1e-4)
    for i, tr in enumerate(traces):
        frames, x, w = rrd_read.deflection(recorded["path"], tr.key)
        assert w.shape[0] == 500 and recorded["info"].n_frames == 500
        np.testing.assert_array_equal(frames, np.arange(500))
        t_time, _, _ = rrd_read.deflection(recorded["path"], tr.key, timeline="time")
        np.testing.assert_allclose(t_time, tr.t[::stride][:500], atol=1e-9)
        k = 123
        xs, ws = smooth_deflection(system, tr.u[k * stride], per_element=4)
        np.testing.assert_allclose(x, xs, rtol=1e-6)
        np.testing.assert_allclose(w[k], scale * ws, rtol=1e-5, atol=1e-7)  # float32 in the file
        # each simulation in its own lane of the 2-D view (y points down: y = lane - w)
        _, rest = rrd_read.line_strips(recorded["path"], f"/beam/undeformed/{tr.key}", timeline=None)
        assert rest.shape[2] == 2 and np.allclose(rest[0, :, 1], BEAM_LANE * 0.13 * i)
        _, pts = rrd_read.line_strips(recorded["path"], f"/beam/deflection/{tr.key}")
        np.testing.assert_allclose(pts[k, :, 1], BEAM_LANE * 0.13 * i - scale * ws, rtol=1e-5, atol=1e-7)


def test_the_load_marker_states_its_value(recorded):
    tr = recorded["traces"][1]
    labels = rrd_read.static_values(recorded["path"], f"/beam/markers/{tr.key}", "Points2D:labels")
    peak = np.abs(20 * np.exp(-15.6 * tr.t) * np.sin(534.1 * tr.t)).max()
    assert labels[0] == f"F: peak {peak:.3g} N" and labels[1] == "x: tip"


def test_mode_shapes_are_in_lanes_at_the_vtu_display_scale(recorded):
    system, modal = recorded["system"], recorded["modal"]
    for j in range(3):
        _, pts = rrd_read.line_strips(recorded["path"], f"/modes/mode_{j + 1}", timeline=None)
        lane = MODE_LANE * 0.13 * j
        x, w = smooth_deflection(system, modal.shapes[:, j])
        drawn = lane - pts[0, :, 1]
        # the peak nodal |w| is 10 % of the length L = 0.13 m, as modes.vtu's mode_j
        nodes = np.interp(system.mesh.node_x, pts[0, :, 0], drawn)
        assert np.abs(nodes).max() == pytest.approx(0.1 * 0.13, rel=1e-5)
        s = rrd_read.static_values(recorded["path"], f"/modes/mode_{j + 1}", "display_scale")[0]
        w_dofs = system.mesh.node_dofs("w")
        assert s == pytest.approx(0.1 * 0.13 / np.abs(modal.shapes[w_dofs[w_dofs >= 0], j]).max())
        np.testing.assert_allclose(drawn, s * w, rtol=1e-5, atol=1e-7)
        label = rrd_read.static_values(recorded["path"], f"/modes/label_{j + 1}", "Points2D:labels")[0]
        assert f"{modal.omega[j]:.5g} rad/s" in label


def test_frf_curves(recorded):
    for c in recorded["frfs"]:
        seq, y = rrd_read.scalars(recorded["path"], f"/frf/normalised/{c.key}", timeline="omega_mrad_s")
        np.testing.assert_array_equal(seq, np.round(c.omega * 1000).astype(int))
        np.testing.assert_allclose(y, c.magnitude / c.magnitude.max(), rtol=1e-15)
        assert y.max() == 1.0
        w_in, b_in = rrd_read.bar_chart(recorded["path"], f"/frf_bars/{c.key}/half_power_band")
        w_out, b_out = rrd_read.bar_chart(recorded["path"], f"/frf_bars/{c.key}/outside")
        w = np.concatenate([w_in, w_out])
        # the bars open on the peak +- 4 half-power widths, on at most MAX_BARS bars of the curve's grid
        lo, hi = max(450.0, c.omega_peak - 4 * c.bandwidth), min(650.0, c.omega_peak + 4 * c.bandwidth)
        assert c.window() == pytest.approx((lo, hi))
        assert w.min() >= lo - 1e-9 and w.max() <= hi + 1e-9
        assert w.max() - w.min() > 0.98 * (hi - lo) and len(w) <= MAX_BARS
        assert np.all(b_in >= 1 / np.sqrt(2)) and np.all(b_out < 1 / np.sqrt(2))
        # the half-power band of the closed form: |w - wn| <~ zeta wn
        assert w_in.max() - w_in.min() == pytest.approx(c.bandwidth, rel=0.1)
        np.testing.assert_allclose(np.sort(np.concatenate([b_in, b_out])),
                                   np.sort(np.interp(w, c.omega, c.magnitude / c.magnitude.max())), rtol=1e-12)


def test_series_keep_their_envelope_at_any_zoom(recorded):
    """Every time series is drawn with min/max aggregation (the default averages an oscillation away)."""
    from rerun.components import AggregationPolicy

    for tr in recorded["traces"]:
        for ent in (f"/response/x/{tr.key}", f"/response/z/{tr.key}", f"/excitation/F/{tr.key}",
                    f"/excitation/f/{tr.key}", f"/frf/normalised/{tr.key}"):
            policy = rrd_read.static_values(recorded["path"], ent, "SeriesLines:aggregation_policy")[0]
            assert policy == AggregationPolicy.MinMax.value, ent


def test_the_blueprint_opens_where_things_happen(recorded):
    views = rrd_read.blueprint_views(recorded["path"])
    by_origin = {v["origin"]: v for v in views}
    assert by_origin["/beam"]["kind"] == "2D" and by_origin["/modes"]["kind"] == "2D"
    # x decays as e^(-15.6 t) at the slower trace... both traces decay: at omega_i = 0 the 1 % time is the record
    window = event_window(recorded["traces"])
    t_end_frames = recorded["traces"][0].t[::round(2 * np.pi / 534.1 / 12 / 1e-4)][:500][-1]
    shown = min(window, t_end_frames)
    for origin in ("/response/x", "/excitation/F", "/excitation/f"):
        assert by_origin[origin]["TimeAxis:view_range"] == {"start": 0, "end": round(shown * 1e9)}
    # z opens on the same time (on the whole record z at omega_i* covers the others); its y axis on what is shown
    assert by_origin["/response/z"]["TimeAxis:view_range"] == {"start": 0, "end": round(shown * 1e9)}
    z_peak = max(np.abs(np.exp(tr.omega_i * tr.t) * tr.x)[tr.t <= shown].max() for tr in recorded["traces"])
    assert by_origin["/response/z"]["ScalarAxis:range"] == pytest.approx([-1.15 * z_peak, 1.15 * z_peak])
    panel = rrd_read.blueprint(recorded["path"])["/time_panel"]
    assert panel["TimePanelBlueprint:timeline"] == "time"
    assert panel["TimePanelBlueprint:time_selection"] == {"min": 0, "max": round(shown * 1e9)}
    assert panel["TimePanelBlueprint:loop_mode"] == 2  # loop over the selection
    step = round(2 * np.pi / 534.1 / 12 / 1e-4) * 1e-4
    assert panel["TimePanelBlueprint:playback_speed"] == pytest.approx(30 * step, rel=1e-6)
    # the FRF line plot opens on the sharpest peak +- 4 half-power widths (mrad/s)
    sharp = recorded["frfs"][1]
    lo, hi = sharp.omega_peak - 4 * sharp.bandwidth, sharp.omega_peak + 4 * sharp.bandwidth
    assert by_origin["/frf/normalised"]["TimeAxis:view_range"] == {"start": int(lo * 1000), "end": int(hi * 1000)}
    for v in views:  # every plot and picture says its units
        if v["kind"] != "TextDocument":
            assert "[" in v["name"], v["name"]


def test_event_window_of_a_decaying_oscillation():
    """|x| of e^(-a t) sin(w t) last reaches 1 % of its peak near ln(100) / a."""
    a, w = 15.6, 534.1
    t = np.arange(0, 3.0, 1e-4)
    tr = Trace(0.0, t, np.exp(-a * t) * np.sin(w * t), np.zeros_like(t))
    peak = np.abs(tr.x).max()
    expected = np.log(peak / 0.01) / a  # |x| <= e^(-a t); it touches the bound within a period
    assert event_window([tr], margin=1.0) == pytest.approx(expected, abs=2 * np.pi / w)
    assert event_window([tr]) == pytest.approx(1.15 * expected, abs=1.15 * 2 * np.pi / w)
    assert event_window([tr], floor=1e-30) == t[-1]  # never decays that far: the whole record


def test_text_panels(recorded):
    assert rrd_read.static_text(recorded["path"], "/info/model").startswith("# acrylic")
    assert rrd_read.static_text(recorded["path"], "/info/qeff") == "| ωi | Q |"


def test_recording_is_fast_and_leaves_no_temporary_file(recorded):
    assert recorded["elapsed"] < 10.0
    assert [p.name for p in recorded["path"].parent.iterdir()] == ["run.rrd"]


def test_spawn_on_a_headless_machine_writes_the_file_and_says_why(tmp_path, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    ok, why = viewer_can_spawn()
    assert not ok and why
    t = np.linspace(0, 1, 11)
    t0 = time.perf_counter()
    info = write_recording(tmp_path / "s.rrd", traces=[Trace(0.0, t, np.sin(t), np.cos(t))], spawn=True)
    assert time.perf_counter() - t0 < 5.0
    assert not info.spawned and "not starting a Rerun viewer" in info.message
    _, x = rrd_read.scalars(tmp_path / "s.rrd", "/response/x/omega_i_0")
    np.testing.assert_array_equal(x, np.sin(t))


def test_no_viewer_without_the_executable(monkeypatch):
    monkeypatch.setenv("PATH", "/nonexistent")
    monkeypatch.setenv("DISPLAY", ":0")
    ok, why = viewer_can_spawn()
    assert not ok and "not on PATH" in why


def test_bad_input(tmp_path):
    t = np.linspace(0, 1, 11)
    with pytest.raises(AnalysisError, match="x must have the shape of t"):
        Trace(0.0, t, np.zeros(5), np.zeros(11))
    with pytest.raises(AnalysisError, match="distinct decay exponents"):
        write_recording(tmp_path / "d.rrd", traces=[Trace(1.0, t, t, t), Trace(1.0, t, t, t)])
    with pytest.raises(AnalysisError, match="strictly increasing"):
        FrfCurve(0.0, np.array([2.0, 1.0]), np.array([1.0, 1.0]))
    assert not list(tmp_path.iterdir())


def test_record_transient_from_a_result_object(tmp_path):
    from types import SimpleNamespace

    from febeam.viz.rerun_log import record_transient

    s = febeam.Beam.rectangular(0.13, 0.02, 4.76e-3, 4.35e9, 1180, n_elements=4).system()
    t = np.linspace(0, 0.1, 101)
    z = np.sin(500 * t)
    res = SimpleNamespace(t=t, outputs={"tip_displacement": z}, loads=np.sin(500 * t)[:, None] * np.exp(-2 * t)[:, None],
                          shift=2.0, displacement=np.outer(z, np.ones(s.n_dof)), system_name="beam")
    info = record_transient(res, tmp_path / "sim.rrd", system=s)
    _, x = rrd_read.scalars(info.path, "/response/x/omega_i_2")
    np.testing.assert_allclose(x, np.exp(-2 * t) * z, rtol=1e-14)
    _, zz = rrd_read.scalars(info.path, "/response/z/omega_i_2")
    np.testing.assert_array_equal(zz, z)
    assert "/beam/deflection/omega_i_2" in rrd_read.entity_paths(info.path)


def test_trace_refuses_derivatives_of_z():
    """x' = e^(-W t)(z' - W z): a velocity output of a shifted run cannot be turned into x' alone."""
    import febeam as fb
    from febeam.errors import AnalysisError
    from febeam.viz.rerun_log import trace_from_transient

    sys_ = fb.sdof(1.0, 1e4, 10.0)
    load = fb.PointForce(fb.ComplexFrequency(1.0, 99.87, 5.0), at="x1")
    t = fb.time_grid(0.05, 1e-3)
    res = fb.simulate(sys_, load, t, outputs=[fb.Output("x1", quantity="velocity")], shift=5.0)
    with pytest.raises(AnalysisError, match="cannot be rebuilt"):
        trace_from_transient(res)
    res = fb.simulate(sys_, load, t, outputs=["x1"], shift=5.0)
    tr = trace_from_transient(res)
    np.testing.assert_allclose(tr.x * np.exp(5.0 * t), tr.z, rtol=1e-12)


def test_a_series_longer_than_max_samples_keeps_every_peak(tmp_path):
    # 1e5 samples at 5.7 per period: a stride of 20 would leave about one sample per period and miss the peaks
    t = np.arange(100_000) * 1e-4
    x = np.exp(-0.3 * t) * np.sin(2 * np.pi * 1750.0 * t + 0.1)
    path = tmp_path / "long.rrd"
    write_recording(path, traces=[Trace(0.0, t, x, np.cos(t))], max_samples=5000)
    tt, v = rrd_read.scalars(path, f"/response/x/{omega_i_key(0.0)}")
    assert len(v) <= 5000 and tt[0] == 0.0 and tt[-1] == pytest.approx(t[-1], abs=1e-9)
    assert v.max() == x.max() and v.min() == x.min()
    # each of the 1250 spans of 80 samples keeps its own maximum: the upper envelope of the file is e^(-0.3 t)
    span = np.minimum((tt / t[-1] * 1250).astype(int), 1249)
    top = np.array([v[span == k].max() for k in range(1250)])
    np.testing.assert_allclose(top, np.exp(-0.3 * (np.arange(1250) + 0.5) * t[-1] / 1250), rtol=2e-3)


@pytest.mark.parametrize("shape", [(1, 2), (3, 41), (3000, 5)])
def test_strips_are_the_arrays_rerun_builds(shape):
    # the animated deflection's strips built in one piece are the rows rr.LineStrips2D.columns builds from numpy
    from febeam.viz.rerun_log import _strips_data

    strips = np.random.default_rng(shape[0]).normal(size=(*shape, 2))
    ours = rr.LineStrips2D.columns(strips=_strips_data(strips))
    theirs = rr.LineStrips2D.columns(strips=strips)
    assert len(ours) == len(theirs) == 1
    (a,), (b,) = [c.as_arrow_array() for c in ours], [c.as_arrow_array() for c in theirs]
    assert a.type == b.type and a.equals(b) and len(a) == shape[0]  # one row per frame


@pytest.mark.parametrize("n", [1, 2, 7, 400])
def test_bar_values_are_the_arrays_rerun_builds(n):
    # the bar charts' TensorData built without pyarrow casts is the array rr.BarChart builds from numpy itself
    from febeam.viz.rerun_log import _tensor_data

    v = np.random.default_rng(n).random(n)
    w = np.linspace(500.0, 600.0, n)
    ours = rr.BarChart(_tensor_data(v), abscissa=_tensor_data(w), color=(10, 20, 30), widths=np.full(n, 0.5))
    theirs = rr.BarChart(v, abscissa=w, color=(10, 20, 30), widths=np.full(n, 0.5))
    for part in ("values", "abscissa", "color", "widths"):
        a, b = getattr(ours, part).as_arrow_array(), getattr(theirs, part).as_arrow_array()
        assert a.type == b.type and a.equals(b), part
