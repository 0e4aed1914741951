"""What the Rerun viewer shows as it opens a febeam recording: z(t) of every run, labelled axes, thinned mode lines.

The viewer's own sizes (rerun 0.46 at the 1920 x 1080 window of a screenshot): its top bar takes 38 px, the time
panel 30 px collapsed to its playback bar (252 px expanded), a view's title bar 26 px and a plot's time labels
22 px; a plot labels its y axis at powers of ten whose ticks lie more than 20 px apart (egui_plot's label
spacing for a y axis, fully opaque from 30 px).  Measured on screenshots of `febeam run models/acrylic.toml`.
"""

import math

import numpy as np
import pytest
import rerun as rr

import febeam
from febeam.model.points import MAX_DISPLAY_POINTS
from febeam.viz import rrd_read
from febeam.viz.rerun_log import MODE_LANE, omega_i_key, Z_RANGE, Trace, event_window, write_recording, z_peak
from febeam.viz.shapes import nodal_deflection, nodal_rotation, smooth_deflection

WINDOW, TOP, COLLAPSED, TITLE, TIME_LABELS, LABEL_GAP = (1920, 1080), 38, 30, 26, 22, 20.0


def _labelled(half_range: float, plot_px: float) -> bool:
    """Whether a y axis over +- half_range on plot_px pixels shows a tick label other than 0."""
    step = 10.0 ** math.floor(math.log10(half_range))  # the largest power of ten with a label inside the range
    return step * plot_px / (2 * half_range) > LABEL_GAP


@pytest.fixture(scope="module")
def three_runs(tmp_path_factory):
    """x = A e^(-a t) sin(w t) after a ramp: z = e^(omega_i t) x decays (0), is steady (a) and grows (2 a)."""
    rr.set_strict_mode(True)
    a, w = 15.6, 540.0
    t = np.arange(40_000) * 1e-4
    ramp = np.minimum(t / 0.1, 1.0)
    runs = [Trace(omega_i=wi, t=t, x=3e-3 * ramp * np.exp(-a * t) * np.sin(w * t),
                  F=20 * np.exp(-wi * t) * np.sin(w * t) * (t < 0.1), output="tip") for wi in (0.0, a, 2 * a)]
    path = tmp_path_factory.mktemp("view") / "run.rrd"
    write_recording(path, traces=runs)
    return path, runs


def test_z_opens_on_the_burst_scaled_to_the_runs_that_do_not_grow(three_runs):
    path, runs = three_runs
    views = {v["origin"]: v for v in rrd_read.blueprint_views(path)}
    window = event_window(runs)
    z = views["/response/z"]
    assert z["TimeAxis:view_range"] == {"start": 0, "end": round(window * 1e9)}
    assert views["/response/x"]["TimeAxis:view_range"] == z["TimeAxis:view_range"]
    shown = runs[0].t <= window
    peaks = [np.abs(np.exp(tr.omega_i * tr.t) * tr.x)[shown].max() for tr in runs]
    # the steady run sets the scale; the growing one (e^(15.6 t) over the window: ~200x) would flatten both others
    assert peaks[2] > 50 * peaks[1]
    half = z["ScalarAxis:range"][1]
    assert z["ScalarAxis:range"] == pytest.approx([-Z_RANGE * peaks[1], Z_RANGE * peaks[1]])
    # every run is seen: the steady one fills the half-range, the decaying one (peak 3 mm e^(-1.56) at the ramp's
    # end) a fifth of it, and the growing one leaves it
    assert peaks[1] / half > 0.85 and peaks[0] / half > 0.15 and peaks[2] > half
    assert z_peak(runs[2:], window) == pytest.approx(peaks[2])  # all grow: the largest of them
    assert z_peak(runs, None) == pytest.approx(max(np.abs(tr.z[np.isfinite(tr.z)]).max() for tr in runs[:2]))


def test_every_plot_is_tall_enough_for_its_y_labels_at_the_screenshot_size(tmp_path):
    """In the acrylic run's recording (40 elements) every time plot keeps labels at 1920 x 1080."""
    from febeam.experiment.run import run_experiment
    from febeam.model.modelfile import load_model
    from febeam.viz.run_report import record_run

    run = run_experiment(load_model("models/acrylic.toml"), progress=False, animate=False)
    path = tmp_path / "run.rrd"
    record_run(run, path)
    panel = rrd_read.blueprint(path)["/time_panel"]
    assert panel["TimePanelBlueprint:state"] == 2  # collapsed: the playback bar alone
    rects = {v["origin"]: v for v in rrd_read.view_rects(path, *WINDOW, top=TOP, bottom=COLLAPSED)}
    for origin in ("/response/x", "/response/z", "/excitation/F", "/excitation/f"):
        x, y, w, h = rects[origin]["rect"]
        plot = h - TITLE - TIME_LABELS
        # a plot without a range fits every run's series (the viewer's automatic range)
        top = max(np.abs(rrd_read.scalars(path, f"{origin}/{omega_i_key(s.omega_i)}")[1]).max() for s in run.simulations)
        lo, hi = rects[origin].get("ScalarAxis:range") or (-top, top)
        assert _labelled(0.5 * (hi - lo), plot), (origin, plot, hi)
        assert w >= 6 * 60  # room for five time labels at egui_plot's 60 px spacing of an x axis
    # the z range (+- 7.8 mm: 1 mm ticks) had 150 px of plot in the stack of four of before: no label but 0
    half = rects["/response/z"]["ScalarAxis:range"][1]
    assert not _labelled(half, (WINDOW[1] - TOP - 252) / 4 - TITLE - TIME_LABELS)


@pytest.fixture(scope="module")
def fine_modes(tmp_path_factory):
    beam = febeam.Beam.rectangular(0.13, 0.02, 4.76e-3, 4.35e9, 1180, n_elements=10_000)
    system = beam.system()
    modal = febeam.modes(system, 6)
    path = tmp_path_factory.mktemp("modes") / "modes.rrd"
    write_recording(path, system=system, modal=modal)
    return path, system, modal


def _hermite(system, shape, x):
    """w(x) of a beam's cubic Hermite interpolant, written here from the nodal w and theta of ``shape``."""
    nodes = np.asarray(system.mesh.node_x)
    wn, tn = nodal_deflection(system, shape), nodal_rotation(system, shape)
    e = np.clip(np.searchsorted(nodes, x, side="right") - 1, 0, len(nodes) - 2)
    h = nodes[e + 1] - nodes[e]
    s = (x - nodes[e]) / h
    return ((1 - 3 * s**2 + 2 * s**3) * wn[e] + h * (s - 2 * s**2 + s**3) * tn[e]
            + (3 * s**2 - 2 * s**3) * wn[e + 1] + h * (s**3 - s**2) * tn[e + 1])


def test_fine_mesh_mode_lines_are_thinned_and_exact_where_shown(fine_modes):
    path, system, modal = fine_modes
    for j in range(6):
        _, pts = rrd_read.line_strips(path, f"/modes/mode_{j + 1}", timeline=None)
        x, drawn = pts[0, :, 0], MODE_LANE * 0.13 * j - pts[0, :, 1]
        assert len(x) <= MAX_DISPLAY_POINTS and x[0] == 0.0 and x[-1] == pytest.approx(0.13, rel=1e-6)
        assert len(x) > MAX_DISPLAY_POINTS // 2  # not thinner than needed
        s = rrd_read.static_values(path, f"/modes/mode_{j + 1}", "display_scale")[0]
        exact = s * _hermite(system, modal.shapes[:, j], x.astype(float))
        peak = np.abs(exact).max()
        np.testing.assert_allclose(drawn, exact, rtol=0, atol=2e-6 * peak)  # float32 in the file
        # the straight line through them against the whole interpolant (8 points per element: 80,001)
        xf, wf = smooth_deflection(system, modal.shapes[:, j])
        dev = np.abs(np.interp(xf, x, drawn) - s * wf).max() / np.abs(s * wf).max()
        assert dev < 2e-4, (j, dev)
        _, rest = rrd_read.line_strips(path, f"/modes/undeformed_{j + 1}", timeline=None)
        np.testing.assert_allclose(rest[0], [[0.0, MODE_LANE * 0.13 * j], [0.13, MODE_LANE * 0.13 * j]], atol=1e-6)


def test_mode_lines_between_coarse_and_fine_meshes_are_exact():
    """200 elements: as many interpolant points per element as fit (4 here), each on the curve."""
    from febeam.viz.rerun_log import mode_points

    system = febeam.Beam.rectangular(0.13, 0.02, 4.76e-3, 4.35e9, 1180, n_elements=200).system()
    modal = febeam.modes(system, 3)
    x, w = mode_points(system, modal.shapes.T)
    assert len(x) == 801 <= MAX_DISPLAY_POINTS
    for j in range(3):
        np.testing.assert_allclose(w[j], _hermite(system, modal.shapes[:, j], x), rtol=0,
                                   atol=1e-12 * np.abs(w[j]).max())
    coarse = febeam.Beam.rectangular(0.13, 0.02, 4.76e-3, 4.35e9, 1180, n_elements=40).system()
    assert len(mode_points(coarse, febeam.modes(coarse, 2).shapes.T)[0]) == 40 * 8 + 1  # as before: 8 per element


def test_a_growing_z_is_translucent_and_named_so(three_runs):
    """The run that runs off the z plot is drawn over the others (last, by omega_i): they show through it."""
    from febeam.viz.rerun_log import GROWING_Z

    path, runs = three_runs
    for tr, grows in zip(runs, (False, False, True)):
        rgba = rrd_read.static_values(path, f"/response/z/{tr.key}", "SeriesLines:colors")[0]
        name = rrd_read.static_values(path, f"/response/z/{tr.key}", "SeriesLines:names")[0]
        width = rrd_read.static_values(path, f"/response/z/{tr.key}", "SeriesLines:widths")[0]
        assert (rgba & 0xFF) == (GROWING_Z[0] if grows else 255), tr.omega_i
        assert name.endswith(", grows") == grows and width == (GROWING_Z[1] if grows else 1.5)
        x_rgba = rrd_read.static_values(path, f"/response/x/{tr.key}", "SeriesLines:colors")[0]
        assert x_rgba >> 8 == rgba >> 8 and (x_rgba & 0xFF) == 255  # same hue as its x; x is never translucent
