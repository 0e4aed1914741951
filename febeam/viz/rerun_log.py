"""Rerun recordings (.rrd) of febeam results, written without a viewer.

A recording holds, on a ``time`` timeline (a duration, in seconds):

* ``/response/x/<key>`` -- the measured response x(t) [m] of each simulation;
* ``/response/z/<key>`` -- the target response z(t) = e^(omega_i t) x(t) [m];
* ``/excitation/F/<key>`` -- the applied load F(t) = e^(-omega_i t) f(t);
* ``/excitation/f/<key>`` -- the target excitation f(t);
* ``/beam/deflection/<key>`` -- the deflected structure as an animated 2-D
  line strip (also on a ``frame`` sequence timeline), one lane per
  simulation, scaled for visibility; the scale is in the lane's label and in
  the static ``deflection_scale`` value of ``/beam/deflection``;
  ``/beam/undeformed/<key>`` is the structure at rest, ``/beam/markers/<key>``
  marks where the load acts (with its peak) and where the response is read,
  ``/beam/labels/<key>`` names the lane;

and, as static data shown on every timeline:

* ``/modes/mode_<j>`` -- every computed mode shape in its own lane
  (``/modes/undeformed_<j>``, ``/modes/label_<j>`` with omega_n, zeta and
  omega_i*), each scaled to a peak of :data:`~febeam.viz.export.DISPLAY_FRACTION`
  of the structure's length, the same display scale as ``mode_j`` of
  ``modes.vtu`` (the factor is the static ``display_scale`` of the mode's entity),
  each a line of at most :data:`~febeam.model.points.MAX_DISPLAY_POINTS` exact
  points (:func:`mode_points`);
* ``/frf/normalised/<key>`` and ``/frf/magnitude/<key>`` -- |H(omega)| of each
  simulation on an ``omega_mrad_s`` sequence timeline (omega in mrad/s), and
  ``/frf_bars/<key>/half_power_band``, ``/frf_bars/<key>/outside`` -- the
  normalised curve near its peak as a bar chart against omega [rad/s];
* ``/info/model`` and ``/info/qeff`` -- Markdown panels with the model summary
  and the Q_eff table.

``<key>`` names the decay exponent, e.g. ``omega_i_15_6`` for 15.6 rad/s.

2-D views draw their y axis downwards, so a deflection w is stored as the
point ``(x, lane - scale * w)``: upward deflection is drawn upward.

Every time series is drawn with the viewer's min/max aggregation: where more
samples fall on a pixel than it can show, the pixel spans their minimum and
maximum, so a series keeps its true envelope at any zoom (the viewer's
default, the average, shrinks an oscillation to nearly nothing).  With
``max_samples`` (:func:`write_recording`), a run of equal values (a load at
rest after its burst) is stored by its two ends, which draw the same line,
and a series still longer keeps the extremes of each span of time
(:func:`_decimate`).

The default blueprint (:func:`default_blueprint`) opens the time series on
:func:`event_window` (the burst and its decay, where every simulation's z(t)
can be told apart; z at omega_i* is steady there already) and loops playback
over that window, in which the animated beam has frames, at a speed that
shows the oscillation.
Long series go through the columnar ``send_columns``; nothing is logged
sample by sample.  Written and read with rerun-sdk 0.46 (see the README for
the versions supported).

The file is written under a temporary name and renamed when complete
(:func:`febeam.atomic.atomic_path`).  A viewer is spawned only when asked and
when one can start (:func:`viewer_can_spawn`); otherwise the recording is
still written and the reason is reported.
"""

from __future__ import annotations

import contextlib
import math
import os
import shutil
import sys
import uuid
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..io.atomic import atomic_path
from ..errors import AnalysisError
from ..numerics.exponential import exp_scaled
from ..model.system import LinearSystem
from .export import DISPLAY_FRACTION, display_scale
from ..model.points import MAX_DISPLAY_POINTS, display_points
from .shapes import nodal_deflection, node_positions, smooth_deflection

APPLICATION_ID = "febeam"
PALETTE = (
    (31, 119, 180), (214, 39, 40), (44, 160, 44), (255, 127, 14),
    (148, 103, 189), (140, 86, 75), (227, 119, 194), (23, 190, 207),
)
GREY = (150, 150, 150)


# ------------------------------------------------------------------ inputs
def omega_i_key(omega_i: float) -> str:
    """Entity-path-safe name of a decay exponent: 15.6 -> ``"omega_i_15_6"``."""
    text = f"{float(omega_i):.6g}".replace("-", "m").replace(".", "_").replace("+", "")
    return f"omega_i_{text}"


@dataclass(frozen=True, eq=False)
class Trace:
    """One simulated experiment at one decay exponent, as plain arrays.

    Parameters
    ----------
    omega_i : float
        Decay exponent of the excitation [rad/s].
    t : ndarray, shape (n_t,)
        Times [s].
    x : ndarray, shape (n_t,)
        Response at the output point [m].
    F : ndarray, shape (n_t,)
        Applied load [N] (or base acceleration [m/s^2]).
    z, f : ndarray, shape (n_t,), optional
        Target response and target excitation; default ``e^(omega_i t) x`` and
        ``e^(omega_i t) F`` (eq. 2-10 and eq. 4-2 of the paper).
    u : ndarray, shape (n_t, n_dof), optional
        Displacement of every DOF [m, rad], for the animated structure.
    w_nodes : ndarray, shape (n_t, n_points) or (n_frames, n_points), optional
        Instead of ``u``: the deflection at the points ``x_nodes`` [m] (drawn
        straight between them), at every time or at the times ``t[frame_index]``.
    x_nodes : ndarray, shape (n_points,), optional
        Positions of the columns of ``w_nodes`` [m], increasing; default the
        points of :func:`~febeam.viz.shapes.node_positions` (every node).
    frame_index : ndarray of int, shape (n_frames,), optional
        Time indices of the rows of ``w_nodes``.
    output : str
        What ``x`` is (e.g. ``"tip"`` or ``"w at x = 0.12 m"``), for legends.
    load_at, output_at : float, optional
        Positions along the structure of the load and the output [m], for markers.
    load_unit : str
        Unit of ``F``: ``"N"`` for a force, ``"m/s^2"`` for a base acceleration.
    """

    omega_i: float
    t: np.ndarray
    x: np.ndarray
    F: np.ndarray
    z: np.ndarray | None = None
    f: np.ndarray | None = None
    u: np.ndarray | None = None
    w_nodes: np.ndarray | None = None
    frame_index: np.ndarray | None = None
    output: str = "output"
    load_at: float | None = None
    output_at: float | None = None
    load_unit: str = "N"
    x_nodes: np.ndarray | None = None

    def __post_init__(self) -> None:
        t = np.asarray(self.t, dtype=float)
        if t.ndim != 1 or len(t) < 2:
            raise AnalysisError(f"t must be a 1-D array of at least 2 times, got shape {t.shape}")
        if not np.all(np.isfinite(t)):
            raise AnalysisError(f"t must hold finite times [s], got {t[~np.isfinite(t)][0]!r} at index "
                                f"{int(np.flatnonzero(~np.isfinite(t))[0])}")
        object.__setattr__(self, "t", t)
        for name in ("x", "F", "z", "f"):
            v = getattr(self, name)
            if v is None:
                continue
            v = np.asarray(v, dtype=float)
            if v.shape != t.shape:
                raise AnalysisError(f"{name} must have the shape of t {t.shape}, got {v.shape}")
            object.__setattr__(self, name, v)
        if self.z is None or self.f is None:  # only then is e^(omega_i t) needed (it overflows on long records)
            if self.z is None:
                object.__setattr__(self, "z", exp_scaled(t, self.x, float(self.omega_i), origin=t[0]))
            if self.f is None:
                object.__setattr__(self, "f", exp_scaled(t, self.F, float(self.omega_i), origin=t[0]))
        if self.u is not None:
            u = np.asarray(self.u, dtype=float)
            if u.ndim != 2 or u.shape[0] != len(t):
                raise AnalysisError(f"u must have shape (n_t, n_dof) with n_t = {len(t)}, got {u.shape}")
            object.__setattr__(self, "u", u)
        if self.w_nodes is not None:
            w = np.asarray(self.w_nodes, dtype=float)
            rows = len(t) if self.frame_index is None else len(self.frame_index)
            if w.ndim != 2 or w.shape[0] != rows:
                raise AnalysisError(f"w_nodes must have shape ({rows}, n_points), got {w.shape}")
            object.__setattr__(self, "w_nodes", w)
        if self.x_nodes is not None:
            xn = np.asarray(self.x_nodes, dtype=float)
            if self.w_nodes is None or xn.shape != (self.w_nodes.shape[1],) or np.any(np.diff(xn) <= 0):
                raise AnalysisError("x_nodes must be increasing positions [m], one per column of w_nodes, got "
                                    f"shape {xn.shape}")
            object.__setattr__(self, "x_nodes", xn)
        if self.frame_index is not None:
            fi = np.asarray(self.frame_index, dtype=np.int64)
            if fi.ndim != 1 or (fi.size and (fi.min() < 0 or fi.max() >= len(t) or np.any(np.diff(fi) <= 0))):
                raise AnalysisError("frame_index must be increasing time indices into t")
            object.__setattr__(self, "frame_index", fi)

    @property
    def animated(self) -> bool:
        """Whether the trace holds the deflection of the whole structure."""
        return self.u is not None or self.w_nodes is not None

    def deflection(self, system: LinearSystem, rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Positions [m] and deflection [m] of the structure at time indices ``rows``."""
        if self.u is not None:
            n_el = system.mesh.n_elements if system.mesh is not None else 1
            return smooth_deflection(system, self.u[rows], per_element=max(1, math.ceil(80 / n_el)))
        x = self.points(system)
        if self.w_nodes is None or self.w_nodes.shape[1] != len(x):
            raise AnalysisError(f"w_nodes must have {len(x)} columns (the structure's nodes)")
        if self.frame_index is not None:
            rows = np.searchsorted(self.frame_index, rows)
        return x, self.w_nodes[rows]

    def points(self, system: LinearSystem) -> np.ndarray:
        """Positions [m] of the drawn points: ``x_nodes``, else those of :func:`~febeam.viz.shapes.node_positions`."""
        return node_positions(system) if self.x_nodes is None else self.x_nodes

    @property
    def key(self) -> str:
        """Entity-path name of this trace (see :func:`omega_i_key`)."""
        return omega_i_key(self.omega_i)

    @property
    def label(self) -> str:
        """Legend text, e.g. ``"ωi = 15.6 rad/s"``."""
        return f"ωi = {self.omega_i:.4g} rad/s"


@dataclass(frozen=True, eq=False)
class FrfCurve:
    """An amplitude-frequency curve |H(omega)| at one decay exponent.

    Parameters
    ----------
    omega_i : float
        Decay exponent [rad/s].
    omega : ndarray, shape (n,)
        Frequencies [rad/s], increasing.
    magnitude : ndarray, shape (n,)
        |H(omega)| = |Z(omega) / F(omega)| [m/N] (or [m/(m/s^2)] for base excitation).
    q_eff : float, optional
        Effective quality factor of the curve, for the legend.
    omega_peak, bandwidth : float, optional
        Peak frequency and half-power width of the curve [rad/s] (from the
        Q_eff estimate); the views open on ``omega_peak +- 4 bandwidth``.
    """

    omega_i: float
    omega: np.ndarray
    magnitude: np.ndarray
    q_eff: float | None = None
    omega_peak: float | None = None
    bandwidth: float | None = None

    def __post_init__(self) -> None:
        w = np.asarray(self.omega, dtype=float)
        m = np.asarray(self.magnitude, dtype=float)
        if w.ndim != 1 or m.shape != w.shape or len(w) < 2:
            raise AnalysisError(f"omega and magnitude must be 1-D of equal length >= 2, got {w.shape} and {m.shape}")
        if np.any(np.diff(w) <= 0):
            raise AnalysisError("omega must be strictly increasing")
        object.__setattr__(self, "omega", w)
        object.__setattr__(self, "magnitude", m)

    def window(self, widths: float = 4.0) -> tuple[float, float]:
        """Frequencies [rad/s] around the peak, ``omega_peak +- widths * bandwidth``, inside the curve's range.

        Without a peak estimate: the whole range.
        """
        lo, hi = float(self.omega[0]), float(self.omega[-1])
        if self.omega_peak is None or not self.bandwidth or not self.bandwidth > 0:
            return lo, hi
        return max(lo, self.omega_peak - widths * self.bandwidth), min(hi, self.omega_peak + widths * self.bandwidth)

    @property
    def key(self) -> str:
        """Entity-path name of this curve (see :func:`omega_i_key`)."""
        return omega_i_key(self.omega_i)

    @property
    def label(self) -> str:
        """Legend text, with Q_eff when known."""
        q = "" if self.q_eff is None else f", Q_eff = {self.q_eff:.4g}"
        return f"ωi = {self.omega_i:.4g} rad/s{q}"


@dataclass(frozen=True)
class RecordingInfo:
    """What :func:`write_recording` did.

    Attributes
    ----------
    path : Path
        The .rrd file written.
    recording_id : str
        Rerun recording id.
    deflection_scale : float or None
        Factor applied to deflections drawn in ``/beam/deflection`` (None: no animation).
    n_frames : int
        Number of animation frames per trace.
    spawned : bool
        Whether a viewer was started.
    message : str
        Why no viewer was started, when one was asked for ("" otherwise).
    entities : tuple of str
        Entity paths logged.
    """

    path: Path
    recording_id: str
    deflection_scale: float | None
    n_frames: int
    spawned: bool
    message: str
    entities: tuple[str, ...] = field(default=(), repr=False)


# ------------------------------------------------------------ the viewer
def viewer_can_spawn() -> tuple[bool, str]:
    """Whether a Rerun viewer can start here, and if not, why.

    A viewer needs the ``rerun`` executable on PATH and, on Linux, a display
    (``DISPLAY`` or ``WAYLAND_DISPLAY``).  Without a display ``rr.spawn``
    does not fail but blocks for ~15 s and drops the data, so this check is
    made first.

    Returns
    -------
    ok : bool
    reason : str
        Empty when ``ok``; otherwise a sentence for the user.
    """
    if shutil.which("rerun") is None:
        return False, "the 'rerun' viewer executable is not on PATH"
    if sys.platform.startswith("linux") and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        return False, "no display (neither DISPLAY nor WAYLAND_DISPLAY is set)"
    return True, ""


@contextlib.contextmanager
def open_recording(path: str | os.PathLike, *, blueprint=None, recording_id: str | None = None,
                   spawn: bool = False) -> Iterator[tuple[object, dict]]:
    """Open a Rerun recording stream that writes ``path`` atomically.

    Yields ``(rec, status)``: the ``rerun.RecordingStream`` and a dict with
    ``recording_id``, ``spawned`` and ``message``.  On exit the stream is
    disconnected (the file gets its footer) and renamed to ``path``; on an
    exception nothing is left under ``path``.

    Parameters
    ----------
    path : str or path-like
        Output .rrd file.
    blueprint : rerun.blueprint.Blueprint, optional
        Default layout stored in the file.
    recording_id : str, optional
        Default: a fresh UUID.
    spawn : bool
        Also stream to a viewer, when :func:`viewer_can_spawn` allows it.
    """
    import rerun as rr

    rid = recording_id or str(uuid.uuid4())
    status = {"recording_id": rid, "spawned": False, "message": ""}
    with atomic_path(path, suffix=".rrd") as tmp:
        rec = rr.RecordingStream(APPLICATION_ID, recording_id=rid, send_properties=False)
        try:
            if spawn:
                ok, why = viewer_can_spawn()
                if ok:
                    try:
                        rec.spawn(connect=False, default_blueprint=blueprint)
                        rec.set_sinks(rr.FileSink(str(tmp)), rr.GrpcSink(), default_blueprint=blueprint)
                        status["spawned"] = True
                    except Exception as exc:  # the viewer is a convenience: never fail the run for it
                        status["message"] = f"could not start the Rerun viewer ({exc})"
                else:
                    status["message"] = f"not starting a Rerun viewer: {why}"
            if not status["spawned"]:
                # in memory, written below by Python: a full disk raises at once (a file sink logs it and hangs)
                memory = rec.memory_recording()
                if blueprint is not None:  # default and active: each file opens in its own layout, not the last one's
                    rec.send_blueprint(blueprint, make_active=True, make_default=True)
            yield rec, status
            if not status["spawned"]:
                rec.flush()
                tmp.write_bytes(memory.drain_as_bytes())
        finally:
            rec.disconnect()
        from .rrd_read import verify

        # publish a complete recording or none.  A file sink only logs its write errors, so what it wrote is
        # decoded whole; bytes drained from memory were written by one call that raises on a short write, so
        # their footer and manifest suffice (decoding them again took 0.02 s of the acrylic run's 6 MB).
        verify(tmp, path, decode=status["spawned"])


# ------------------------------------------------------------- logging
def _time_column(t: np.ndarray):
    import rerun as rr

    ns = np.round(np.asarray(t, dtype=float) * 1e9).astype(np.int64).astype("timedelta64[ns]")
    return rr.TimeColumn("time", duration=ns)


def log_series(rec, entity: str, t: np.ndarray, values: np.ndarray, *, name: str,
               color: Sequence[int] = PALETTE[0], width: float = 1.5) -> None:
    """Log one scalar series on the ``time`` timeline in one columnar call, drawn with min/max aggregation.

    Parameters
    ----------
    rec : rerun.RecordingStream
    entity : str
        Entity path.
    t : ndarray, shape (n,)
        Times [s] (stored to the nearest ns).
    values : ndarray, shape (n,)
        Values (float64, stored exactly).
    name : str
        Series name shown in the legend (with its unit).
    color : sequence of int
        RGB (or RGBA) colour of the line, 0-255.
    width : float
        Line width [UI points].

    Notes
    -----
    The series' ``aggregation_policy`` is ``MinMax``: when several samples
    fall on one pixel the viewer draws their range, so an oscillation keeps
    its true amplitude at every zoom level.
    """
    import rerun as rr

    values = np.asarray(values, dtype=float)
    rec.log(entity, rr.SeriesLines(names=name, colors=list(color), widths=width, aggregation_policy="MinMax"),
            static=True, strict=True)
    rec.send_columns(entity, indexes=[_time_column(t)], columns=rr.Scalars.columns(scalars=values), strict=True)


def _span(system: LinearSystem) -> float:
    x = node_positions(system)
    return float(x[-1] - x[0]) if len(x) > 1 else 1.0


def _strip2d(x: np.ndarray, lane: float, w: np.ndarray) -> np.ndarray:
    """2-D points of a deflected line in a lane: (x, lane - w) (the 2-D view's y axis points down)."""
    return np.stack(np.broadcast_arrays(x, lane - np.asarray(w)), axis=-1)


#: Lane pitch of the mode shapes and of the animated simulations, as fractions of the span.
MODE_LANE = 0.45
BEAM_LANE = 0.5


def mode_label(modal, poles, j: int) -> str:
    """Label of mode j (0-based): omega_n [rad/s] and [Hz], and zeta and omega_i* [rad/s] when known."""
    label = f"mode {j + 1}: ωn = {modal.omega[j]:.5g} rad/s ({modal.omega[j] / (2 * np.pi):.5g} Hz)"
    k = j - modal.n_rigid
    if poles is not None and 0 <= k < poles.n_modes:
        label += f", ζ = {poles.zeta[k]:.4g}, ωi* = {poles.omega_i[k]:.4g} rad/s"
    return label


def mode_points(system: LinearSystem, shapes: np.ndarray, nodal: np.ndarray | None = None
                ) -> tuple[np.ndarray, np.ndarray]:
    """Points of the drawn mode-shape lines: at most :data:`~febeam.model.points.MAX_DISPLAY_POINTS`, each exact.

    The line through them is drawn straight, so the points are values of the
    element's own interpolant (:func:`~febeam.viz.shapes.smooth_deflection`)
    at the positions shown: 8 per element when that fits on the screen's
    points, else as many per element as fit, else (a mesh of more elements
    than points) the nodal values at the nodes of
    :func:`~febeam.model.points.display_points` (every k-th node and both
    ends) -- the same rule as the animated deflection of a fine mesh.

    Parameters
    ----------
    system : LinearSystem
        The structure.
    shapes : ndarray, shape (n_modes, n_dof)
        Mode shapes, one per row [m per unit of the shape].
    nodal : ndarray, shape (n_modes, n_points), optional
        ``nodal_deflection(system, shapes)``, when already computed.

    Returns
    -------
    x : ndarray, shape (n_shown,)
        Positions [m], increasing, n_shown <= ``MAX_DISPLAY_POINTS`` for a beam.
    w : ndarray, shape (n_modes, n_shown)
        Deflection of each shape at ``x``.
    """
    n_el = system.mesh.n_elements if system.mesh is not None else 0
    per = min(8, (MAX_DISPLAY_POINTS - 1) // n_el) if n_el else 8
    if system.mesh is None or per >= 1:
        return smooth_deflection(system, shapes, per_element=per)
    nodal = nodal_deflection(system, shapes) if nodal is None else nodal
    keep = display_points(nodal.shape[-1])
    return node_positions(system)[keep], nodal[..., keep]


def log_modes(rec, system: LinearSystem, modal, poles=None, *, origin: str = "/modes") -> list[str]:
    """Log every mode shape as a static 2-D line strip ``<origin>/mode_<j>``, each in its own lane.

    Each shape is a line through the points of :func:`mode_points` (at most
    :data:`~febeam.model.points.MAX_DISPLAY_POINTS`, exact), scaled so that its peak nodal |w| is
    :data:`~febeam.viz.export.DISPLAY_FRACTION` (10 %) of the structure's
    length -- the display scale of ``mode_j`` in ``modes.vtu``, by the same
    function (:func:`~febeam.viz.export.display_scale`); the factor [m per
    unit of the mass-normalised shape] is stored as ``display_scale``.  Lane j
    lies at y = j * MODE_LANE * span with its undeformed line
    (``<origin>/undeformed_<j>``) and, above it, a label point
    (``<origin>/label_<j>``) giving omega_n [rad/s], and, when ``poles`` is
    given, zeta and omega_i*.

    Parameters
    ----------
    rec : rerun.RecordingStream
        Recording to log into.
    system : LinearSystem
        The structure.
    modal : ModalResult
        Its (mass-normalised) modes.
    poles : PoleResult, optional
        Complex poles, for zeta and omega_i* in the labels.
    origin : str
        Entity path under which the modes are logged.

    Returns
    -------
    list of str
        The entity paths logged.
    """
    import rerun as rr

    span = _span(system)
    shapes = np.asarray(modal.shapes).T
    nodal = nodal_deflection(system, shapes)
    x, w = mode_points(system, shapes, nodal)
    scale = display_scale(system, nodal)
    paths = []
    for j in range(w.shape[0]):
        lane = MODE_LANE * span * j
        color = PALETTE[j % len(PALETTE)]
        ent = f"{origin}/mode_{j + 1}"
        rec.log(ent, rr.LineStrips2D([_strip2d(x, lane, scale[j] * w[j])], colors=[color], radii=0.004 * span,
                                     draw_order=20.0), static=True, strict=True)
        rec.log(ent, rr.AnyValues(display_scale=float(scale[j])), static=True, strict=True)
        rec.log(f"{origin}/undeformed_{j + 1}", rr.LineStrips2D([_strip2d(x[[0, -1]], lane, np.zeros(2))], colors=[GREY],
                                                               radii=0.0015 * span, draw_order=10.0),
                static=True, strict=True)
        rec.log(f"{origin}/label_{j + 1}", rr.Points2D([(0.5 * (x[0] + x[-1]), lane - 0.2 * span)], radii=0.0, colors=[color],
                                                      labels=[mode_label(modal, poles, j)], show_labels=True),
                static=True, strict=True)
        paths += [ent, f"{origin}/undeformed_{j + 1}", f"{origin}/label_{j + 1}"]
    return paths


def _frames(trace: Trace, max_frames: int, frame_dt: float | None) -> np.ndarray:
    if trace.u is None and trace.frame_index is not None:
        return trace.frame_index[:max_frames]
    n = len(trace.t)
    dt = float(np.median(np.diff(trace.t)))
    if frame_dt is not None and frame_dt > 0:
        stride = max(1, int(round(frame_dt / dt)))
    else:
        stride = max(1, math.ceil(n / max_frames))
    return np.arange(0, n, stride)[:max_frames]


def deflection_scale(system: LinearSystem, traces: Sequence[Trace], fraction: float = 0.15) -> float | None:
    """Scale that draws the largest deflection of any trace at ``fraction`` of the span.

    Returns None when no trace holds DOF displacements (or all are zero).
    """
    peaks = [np.max(np.abs(tr.u if tr.u is not None else tr.w_nodes)) for tr in traces if tr.animated]
    peak = max(peaks, default=0.0)
    if not peak > 0:
        return None
    return fraction * _span(system) / peak


def log_deflection(rec, system: LinearSystem, trace: Trace, *, index: int, scale: float,
                   max_frames: int = 3000, frame_dt: float | None = None, origin: str = "/beam") -> tuple[list[str], int]:
    """Log the structure of one trace in its own 2-D lane, at rest and deflected (animated).

    The deflected shape ``scale * w(x, t)`` [m] is one line strip per frame on
    the ``time`` and ``frame`` timelines, sent in one columnar call; lane
    ``index`` lies at y = index * BEAM_LANE * span.

    Parameters
    ----------
    index : int
        Position of the trace (its lane and colour).
    scale : float
        Deflection magnification (dimensionless).
    max_frames : int
        Most frames written.
    frame_dt : float, optional
        Time between frames [s] (rounded to a multiple of the time step);
        default: frames spread evenly over the record.
    rec : rerun.RecordingStream
        Recording to log into.
    system : LinearSystem
        The beam system (its mesh gives the node positions).
    trace : Trace
        Simulated response carrying the deflection frames.
    origin : str
        Entity path under which the beam is logged.

    Returns
    -------
    (list of str, int)
        Entity paths logged and number of frames.
    """
    import rerun as rr

    span = _span(system)
    lane = BEAM_LANE * span * index
    color = PALETTE[index % len(PALETTE)]
    key = trace.key
    xs = trace.points(system) if trace.u is None else node_positions(system)
    paths = []
    ent_rest = f"{origin}/undeformed/{key}"
    rec.log(ent_rest, rr.LineStrips2D([_strip2d(xs, lane, np.zeros_like(xs))], colors=[GREY], radii=0.002 * span,
                                      draw_order=10.0), static=True, strict=True)
    paths.append(ent_rest)
    ent_l = f"{origin}/labels/{key}"
    text = trace.label + (f", deflection ×{scale:.3g}" if trace.animated else "")
    rec.log(ent_l, rr.Points2D([(0.5 * (xs[0] + xs[-1]), lane - 0.27 * span)], radii=0.0, colors=[color], labels=[text],
                               show_labels=True), static=True, strict=True)
    paths.append(ent_l)
    marks, labels, mcolors = [], [], []
    if trace.load_at is not None:
        marks.append((trace.load_at, lane))
        labels.append(f"F: peak {np.max(np.abs(trace.F)):.3g} {trace.load_unit}")
        mcolors.append((230, 80, 40))
    if trace.output_at is not None:
        marks.append((trace.output_at, lane))
        labels.append(f"x: {trace.output}")
        mcolors.append((30, 144, 255))
    if marks:
        ent_m = f"{origin}/markers/{key}"
        rec.log(ent_m, rr.Points2D(marks, colors=mcolors, labels=labels, radii=0.012 * span, show_labels=True,
                                   draw_order=30.0), static=True, strict=True)
        paths.append(ent_m)
    if not trace.animated:
        return paths, 0
    keep = _frames(trace, max_frames, frame_dt)
    ent = f"{origin}/deflection/{key}"
    rec.log(ent, rr.LineStrips2D.from_fields(colors=[color], radii=0.004 * span, draw_order=20.0),
            static=True, strict=True)
    # a bounded number of points per columnar call: a fine mesh's frames are not copied whole at once
    per = max(1, FRAME_POINTS // max(trace.points(system).size if trace.u is None else 1, 1))
    for a in range(0, len(keep), per):
        part = keep[a : a + per]
        xq, w = trace.deflection(system, part)
        strips = _strip2d(xq, lane, scale * w)
        rec.send_columns(ent, indexes=[_time_column(trace.t[part]),
                                       rr.TimeColumn("frame", sequence=np.arange(a, a + len(part)))],
                         columns=rr.LineStrips2D.columns(strips=_strips_data(strips)), strict=True)
    paths.append(ent)
    return paths, len(keep)


#: Points of the animated deflection sent per columnar call (frames x points per frame).
FRAME_POINTS = 1 << 18


#: Most bars of one FRF bar chart.
MAX_BARS = 400


def log_frf(rec, curve: FrfCurve, *, index: int = 0) -> list[str]:
    """Log |H(omega)| of one curve: normalised and raw on the ``omega_mrad_s`` timeline, and as a bar chart.

    The bar chart (static, against omega [rad/s]) holds the normalised curve
    on :meth:`FrfCurve.window` (the peak and four half-power widths either
    side), at most :data:`MAX_BARS` bars, each as wide as its grid step; the
    bars at or above 1/sqrt(2) of the peak (the half-power band) are a
    separate entity in a brighter colour.

    Parameters
    ----------
    rec : rerun.RecordingStream
        Recording to log into.
    curve : FrfCurve
        The curve.
    index : int
        Its position, which picks its colour.

    Returns
    -------
    list of str
        The entity paths logged.
    """
    import rerun as rr

    color = list(PALETTE[index % len(PALETTE)])
    seq = np.round(curve.omega * 1000.0).astype(np.int64)
    if np.any(np.diff(seq) <= 0):
        raise AnalysisError("FRF frequencies must be at least 1 mrad/s apart to be logged")
    peak = float(np.max(curve.magnitude)) or 1.0
    norm = curve.magnitude / peak
    paths = []
    for kind, values, unit in (("normalised", norm, "|H|/max|H| [–]"), ("magnitude", curve.magnitude, "|H| [m/N]")):
        ent = f"/frf/{kind}/{curve.key}"
        rec.log(ent, rr.SeriesLines(names=f"{unit}, {curve.label}", colors=color, widths=1.5,
                                    aggregation_policy="MinMax"), static=True, strict=True)
        rec.send_columns(ent, indexes=[rr.TimeColumn("omega_mrad_s", sequence=seq)],
                         columns=rr.Scalars.columns(scalars=values), strict=True)
        paths.append(ent)
    lo, hi = curve.window()
    inside = np.flatnonzero((curve.omega >= lo) & (curve.omega <= hi))
    keep = inside[::max(1, math.ceil(len(inside) / MAX_BARS))]
    w = curve.omega[keep]
    width = 0.8 * float(np.median(np.diff(w))) if len(w) > 1 else 1.0
    band = norm[keep] >= 1 / math.sqrt(2)
    bright = [min(255, int(c * 0.5 + 128)) for c in color]
    for part, mask, col in (("half_power_band", band, bright), ("outside", ~band, color)):
        if not mask.any():
            continue
        ent = f"/frf_bars/{curve.key}/{part}"
        rec.log(ent, rr.BarChart(_tensor_data(norm[keep][mask]), abscissa=_tensor_data(w[mask]), color=col,
                                 widths=np.full(mask.sum(), width)),
                static=True, strict=True)
        paths.append(ent)
    return paths


def _strips_data(strips: np.ndarray):
    """``strips`` (F frames x P points x 2) as the Arrow array of F ``rerun.components.LineStrip2D``, one per row.

    The array rerun builds from the same numpy array (tests/test_rerun_log.py compares them), in three
    vectorised calls instead of one Python step per frame (~1 ms per 3000 frames).
    """
    import pyarrow as pa
    from rerun.components import LineStrip2DBatch

    kind = LineStrip2DBatch._ARROW_DATATYPE
    frames, points, _ = strips.shape
    flat = pa.array(np.ascontiguousarray(strips, dtype=np.float32).ravel())
    return pa.ListArray.from_arrays(pa.array(np.arange(frames + 1, dtype=np.int32) * points),
                                    pa.FixedSizeListArray.from_arrays(flat, type=kind.value_type), type=kind)


def _tensor_data(values: np.ndarray):
    """``values`` (1-D, float64) as the Arrow array of one ``rerun.components.TensorData``, built with its exact types.

    The same array as ``rr.BarChart(values)`` builds (tests/test_rerun_log.py compares them), without the
    casts by which rerun builds it: pyarrow's ``Array.cast`` imports ``pyarrow.compute`` (0.04-0.2 s), which
    nothing else in a recording needs.
    """
    import pyarrow as pa
    from rerun.components import TensorDataBatch

    v = np.ascontiguousarray(values, dtype=np.float64).ravel()
    kind = TensorDataBatch._ARROW_DATATYPE
    union = kind.field("buffer").type
    f64 = [f.name for f in union].index("F64")
    children = [pa.nulls(0, type=f.type) for f in union]
    children[f64] = pa.ListArray.from_arrays(pa.array([0, v.size], type=pa.int32()), pa.array(v),
                                             type=union[f64].type)
    buffer = pa.Array.from_buffers(type=union, length=1, children=children,
                                   buffers=[None, pa.array([f64], type=pa.int8()).buffers()[1],
                                            pa.array([0], type=pa.int32()).buffers()[1]])
    shape = pa.array([[v.size]], type=kind.field("shape").type)
    names = pa.array([None], type=kind.field("names").type)
    return pa.StructArray.from_arrays([shape, names, buffer], fields=list(kind))


def log_text(rec, entity: str, markdown: str) -> str:
    """Log a static Markdown panel; return its entity path."""
    import rerun as rr

    rec.log(entity, rr.TextDocument(markdown, media_type=rr.MediaType.MARKDOWN), static=True, strict=True)
    return entity


# ------------------------------------------------------------ layout
#: Half-height of the z(t) plot's y axis, in units of :func:`z_peak`.
Z_RANGE = 1.15
#: Opacity (0-255) and width [UI points] of a growing z(t) (:func:`z_grows`): drawn over the runs it crosses,
#: the others show through it.
GROWING_Z = (110, 1.0)


def z_grows(traces: Sequence[Trace], window: float | None, *, growth: float = 2.0) -> list[tuple[float, bool]]:
    """For each trace: its largest |z| [m] shown, and whether its z grows there.

    The z(t) plot opens on ``[0, window]`` after each trace's first sample
    (all of it: None).  A z grows there when omega_i exceeds omega_i* (z is
    the response of the structure with its damping lowered by omega_i): its
    largest |z| in the window's second half is more than ``growth`` times that
    in its first half.

    Parameters
    ----------
    traces : sequence of Trace
        The simulations.
    window : float or None
        Time shown [s] from each trace's first sample; None: the whole record.
    growth : float
        Ratio of the second half's peak to the first half's above which a z grows [–].

    Returns
    -------
    list of (float, bool)
        Peak |z| shown (non-finite values left out) and whether z grows, per trace.
    """
    out = []
    for tr in traces:
        t = tr.t - tr.t[0]
        end = float(t[-1]) if window is None else float(window)
        z = np.where(np.isfinite(tr.z), np.abs(tr.z), 0.0)
        first, second = z[t <= 0.5 * end], z[(t > 0.5 * end) & (t <= end)]
        p1 = float(first.max()) if first.size else 0.0
        p2 = float(second.max()) if second.size else 0.0
        out.append((max(p1, p2), p2 > growth * p1))
    return out


def z_peak(traces: Sequence[Trace], window: float | None) -> float | None:
    """Largest |z| [m] shown of the simulations whose z does not grow (:func:`z_grows`): the z(t) plot's y scale.

    A growing z peaks at the window's end and would flatten every other z to
    a line; it runs off the plot instead, which shows that it grows (and is
    drawn thinner and translucent, :data:`GROWING_Z`).  When every z grows,
    the largest of them.  None without traces or when every z shown is zero.
    """
    rows = z_grows(traces, window)
    peak = max([p for p, grows in rows if not grows] or [p for p, _ in rows], default=0.0)
    return peak if peak > 0 else None


def event_window(traces: Sequence[Trace], *, floor: float = 0.01, margin: float = 1.15) -> float | None:
    """End of the time in which things happen [s]: the burst and the decay of x.

    The latest time at which any trace's |x| still reaches ``floor`` of its
    own peak, times ``margin``, at most the record's end.

    Parameters
    ----------
    traces : sequence of Trace
        The simulations.
    floor : float
        Fraction of the peak below which x counts as decayed [–].
    margin : float
        Factor on that time [–].

    Returns
    -------
    float or None
        Seconds from the first sample; None without traces.
    """
    ends = []
    for tr in traces:
        a = np.abs(tr.x)
        peak = float(a.max())
        last = int(np.flatnonzero(a >= floor * peak)[-1]) if peak > 0 else len(tr.t) - 1
        ends.append(min(float(tr.t[-1]), float(tr.t[0]) + margin * float(tr.t[last] - tr.t[0])))
    return max(ends) if ends else None


def _seconds(t: float):
    import rerun.blueprint as rrb

    return rrb.TimeRangeBoundary.absolute(seconds=float(t))


def default_blueprint(frfs: Sequence[FrfCurve] = (), *, modes: bool = True, beam: bool = True, lanes: int = 1,
                      n_modes: int = 0, span: float = 1.0, window: float | None = None,
                      frame_step: float | None = None,
                      output: str = "output", load_unit: str = "N", z_peak: float | None = None):
    """The layout stored in a febeam recording.

    Left: the animated structure (one lane per simulation) and the mode
    shapes (one lane each), both 2-D.  Middle: two rows of two plots, x(t)
    beside z(t) and F(t) beside f(t), each titled with its unit, all opening
    on ``[0, window]`` (the burst and its decay, :func:`event_window`).  On
    the whole record z at omega_i* is a steady band that covers the other
    simulations' z, which have decayed within the window's first part; on the
    window each is seen, with z's y axis at +- :data:`Z_RANGE` times
    ``z_peak``.  Two rows, not a stack of four, and the time panel collapsed
    to its playback bar give each plot the height (~460 px of a 1080 px
    window) that its y tick labels need: the viewer labels powers of ten at
    least 20 px apart, and a range of +- 7.8 mm has 1 mm steps.  Right: the FRF of each decay
    exponent as a bar chart against omega [rad/s] around its peak, a line
    plot of all of them on the ``omega_mrad_s`` timeline opening on the
    sharpest peak, the Q_eff table and the model summary.  The ``time``
    timeline is active; playback loops over ``[0, window]`` at a speed that
    plays 30 animation frames per second.  The blueprint and selection panels
    start collapsed, and the time panel shows its playback bar alone.

    Parameters
    ----------
    frfs : sequence of FrfCurve
        One FRF tab each.
    modes, beam : bool
        Include the mode-shape view, the view of the animated beam.
    lanes, n_modes : int
        Number of simulation lanes and of mode lanes (for the views' bounds).
    span : float
        Length of the structure [m].
    window : float, optional
        End of the time range the views open on [s] (default: all).
    frame_step : float, optional
        Time between animation frames [s]; sets the playback speed.
    output : str
        What x is, for the titles.
    load_unit : str
        Unit of F and f.
    z_peak : float, optional
        Largest |z| [m] in the window (:func:`z_peak`): the z plot's y axis
        opens on +- :data:`Z_RANGE` times it.
    """
    import rerun.blueprint as rrb
    from rerun.blueprint.components import AbsoluteTimeRange

    def opening(t_end):
        if t_end is None:
            return None
        return rrb.TimeAxis(view_range=rrb.TimeRange(start=_seconds(0.0), end=_seconds(t_end)))

    left = []
    if beam:
        left.append(rrb.Spatial2DView(
            name="Beam: deflection w(x, t) (scaled, see lane labels) along x [m]", origin="/beam",
            visual_bounds=rrb.VisualBounds2D(x_range=(-0.05 * span, 1.05 * span),
                                             y_range=(-0.35 * span, BEAM_LANE * span * (lanes - 1) + 0.25 * span))))
    if modes:
        left.append(rrb.Spatial2DView(
            name=f"Mode shapes along x [m], each scaled to peak |w| = {DISPLAY_FRACTION:.0%} of L (as modes.vtu mode_j)",
            origin="/modes",
            visual_bounds=rrb.VisualBounds2D(x_range=(-0.05 * span, 1.05 * span),
                                             y_range=(-0.3 * span, MODE_LANE * span * (max(n_modes, 1) - 1) + 0.15 * span))))
    legend = rrb.PlotLegend(corner="RightTop", visible=True)  # the burst is on the left
    # short titles: a plot is half a column wide.  The time axis states its unit (ms, s) itself.
    shown = "" if window is None else f", first {window:.3g} s"
    middle = [
        rrb.TimeSeriesView(name=f"x(t) at {output} [m]{shown}", origin="/response/x", axis_x=opening(window),
                           plot_legend=legend),
        rrb.TimeSeriesView(name=f"z(t) = e^(ωi t) x(t) [m]{shown}", origin="/response/z", axis_x=opening(window),
                           plot_legend=legend,
                           axis_y=None if not z_peak else rrb.ScalarAxis(range=(-Z_RANGE * z_peak, Z_RANGE * z_peak))),
        rrb.TimeSeriesView(name=f"Load F(t) = e^(−ωi t) f(t) [{load_unit}]", origin="/excitation/F",
                           axis_x=opening(window), plot_legend=legend),
        rrb.TimeSeriesView(name=f"Target excitation f(t) [{load_unit}]", origin="/excitation/f",
                           axis_x=opening(window), plot_legend=legend),
    ]
    right = []
    if frfs:
        tabs = [rrb.BarChartView(name=f"|H|/max|H| [–] against ω [rad/s], ωi = {c.omega_i:.4g} rad/s",
                                 origin=f"/frf_bars/{c.key}", plot_legend=rrb.PlotLegend(visible=True))
                for c in sorted(frfs, key=lambda c: -(c.q_eff or 0.0))]
        sharpest = max(frfs, key=lambda c: c.q_eff or 0.0)
        lo, hi = sharpest.window()
        tabs.append(rrb.TimeSeriesView(
            name="|H(ω)|/max|H| [–] against ω [mrad/s]: select the timeline omega_mrad_s", origin="/frf/normalised",
            axis_x=rrb.TimeAxis(view_range=rrb.TimeRange(start=rrb.TimeRangeBoundary.absolute(seq=int(lo * 1000)),
                                                         end=rrb.TimeRangeBoundary.absolute(seq=int(hi * 1000)))),
            plot_legend=rrb.PlotLegend(visible=True)))
        right.append(rrb.Tabs(*tabs, name="FRF"))
    right.append(rrb.TextDocumentView(name="Q_eff of each ωi", origin="/info/qeff"))
    right.append(rrb.TextDocumentView(name="Model, modes and poles", origin="/info/model"))
    columns, shares = [], []
    if left:
        columns.append(rrb.Vertical(*left))
        shares.append(3)
    # two rows of two plots (x beside z, F beside f), not a stack of four: a plot's y labels need height
    columns += [rrb.Grid(*middle, grid_columns=2), rrb.Vertical(*right, row_shares=[5, 2, 3][-len(right):])]
    shares += [5, 3]
    panel = {"timeline": "time", "state": "collapsed"}  # the playback bar alone: the plots get the height
    if window is not None:
        panel.update(time_selection=AbsoluteTimeRange(0, int(round(window * 1e9))), loop_mode="selection")
    if frame_step is not None and frame_step > 0:
        panel["playback_speed"] = 30.0 * frame_step
    return rrb.Blueprint(rrb.Horizontal(*columns, column_shares=shares), rrb.TimePanel(**panel),
                         rrb.BlueprintPanel(state="collapsed"), rrb.SelectionPanel(state="collapsed"),
                         collapse_panels=False)


# ------------------------------------------------------------ whole files
def _turns(y: np.ndarray) -> np.ndarray:
    """Indices of the samples of ``y`` that are not inside a run of equal values: the line through them is
    the line through all (nan != nan, so a gap is never dropped)."""
    turns = np.ones(len(y), dtype=bool)
    turns[1:-1] = (y[1:-1] != y[:-2]) | (y[1:-1] != y[2:])
    return np.flatnonzero(turns)


def _decimate(t: np.ndarray, values: np.ndarray, max_samples: int | None) -> np.ndarray:
    """Indices, in time order, of at most ``max_samples`` samples of a series that draw the same line.

    First a sample whose two neighbours hold the same value as itself is
    dropped: the line through the rest is the same (a record that rests at
    zero after a burst needs two samples for the rest).  If more than
    ``max_samples`` remain, every extreme is kept: the time axis is cut into
    ``max_samples // 4`` equal spans, each keeping its first, last, lowest and
    highest sample (:func:`~febeam.viz.line_extremes.column_extremes`; a
    stride would miss the peaks), and the runs that this leaves are dropped
    again.  When some values are not finite, the spans are
    ``max_samples // 5``, laid over the finite samples, and each also keeps
    its first non-finite sample, so that the gap it makes in the line stays.

    Parameters
    ----------
    t : ndarray, shape (n,)
        Times [s], finite (in any order; the series is taken in time order).
    values : ndarray, shape (n,)
        The series (any unit).
    max_samples : int or None
        Most samples kept, >= 5; None keeps all.

    Returns
    -------
    ndarray of int, shape (m,)
        Indices into ``t`` and ``values``, m <= ``max_samples``.
    """
    from .line_extremes import column_extremes

    if max_samples is None:
        return np.arange(len(t))
    order = None if np.all(t[1:] >= t[:-1]) else np.argsort(t, kind="stable")
    if order is not None:
        t, values = t[order], values[order]
    keep = _turns(values)
    if len(keep) > max_samples:
        tk, yk = (t, values) if len(keep) == len(t) else (t[keep], values[keep])  # no copies when no run
        finite = np.isfinite(yk)
        if finite.all():
            keep = keep[column_extremes(tk, yk, max_samples // 4)]
        else:
            columns = max_samples // 5
            good, marks = np.flatnonzero(finite), np.flatnonzero(~finite)
            kept = np.zeros(len(keep), dtype=bool)
            if len(good):
                kept[good[column_extremes(tk[good], yk[good], columns)]] = True
            lo, hi = (tk[good[0]], tk[good[-1]]) if len(good) else (tk[0], tk[-1])
            col = (np.zeros(len(marks), dtype=np.intp) if not hi > lo else
                   np.clip(((tk[marks] - lo) / (hi - lo) * columns).astype(np.intp), 0, columns - 1))
            kept[marks[np.diff(col, prepend=-1) != 0]] = True  # the first non-finite sample of each span
            keep = keep[kept]
        keep = keep[_turns(values[keep])]
    return keep if order is None else order[keep]


def write_recording(
    path: str | os.PathLike,
    *,
    system: LinearSystem | None = None,
    modal=None,
    poles=None,
    traces: Sequence[Trace] = (),
    frfs: Sequence[FrfCurve] = (),
    summary: str = "",
    qeff_table: str = "",
    recording_id: str | None = None,
    spawn: bool = False,
    max_frames: int = 3000,
    frame_dt: float | None = None,
    max_samples: int | None = None,
) -> RecordingInfo:
    """Write a complete recording of a model, its modes and its simulations.

    Parameters
    ----------
    path : str or path-like
        Output .rrd file (written atomically).
    system : LinearSystem, optional
        The structure (needed for modes and the animated deflection).
    modal : ModalResult, optional
        Modes to draw (:func:`febeam.modes`).
    poles : PoleResult, optional
        Complex poles, for the mode labels.
    traces : sequence of Trace
        Simulations, one per decay exponent.
    frfs : sequence of FrfCurve
        Amplitude-frequency curves, one per decay exponent.
    summary, qeff_table : str
        Markdown for the ``/info/model`` and ``/info/qeff`` panels.
    recording_id : str, optional
        Default: a fresh UUID.
    spawn : bool
        Also open a viewer when one can start (never blocks when not).
    max_frames : int
        Most animation frames per trace.
    frame_dt : float, optional
        Time between animation frames [s]; default: spread over the record.
    max_samples : int, optional
        Most samples per time series, >= 5.  Samples inside a run of equal
        values are left out (the line drawn is the same); a series still
        longer keeps the first, last, lowest and highest sample of each of
        ``max_samples // 4`` equal spans of time
        (:func:`~febeam.viz.line_extremes.column_extremes`), so that every
        peak is in the file (see :func:`_decimate`).  Default: all.

    Returns
    -------
    RecordingInfo
    """
    if max_samples is not None and (isinstance(max_samples, bool) or not isinstance(max_samples, (int, np.integer))
                                    or max_samples < 5):
        raise AnalysisError(f"max_samples must be a whole number >= 5 or None (all samples), got {max_samples!r}")
    if len({tr.key for tr in traces}) != len(traces):
        raise AnalysisError("traces must have distinct decay exponents")
    if any(tr.animated for tr in traces) and system is None:
        raise AnalysisError("system is needed to draw the deflection of traces that hold u")
    if modal is not None and system is None:
        raise AnalysisError("system is needed to draw the mode shapes")
    window = event_window(traces)
    frame_step = None
    if system is not None:
        for tr in traces:
            if tr.animated:
                tf = tr.t[_frames(tr, max_frames, frame_dt)]
                if len(tf) > 1:  # play only where the beam has frames
                    frame_step = float(np.median(np.diff(tf)))
                    window = min(window, float(tf[-1]))
                break
    blueprint = default_blueprint(frfs, modes=modal is not None, beam=system is not None and bool(traces),
                                  lanes=len(traces), n_modes=0 if modal is None else modal.n_modes,
                                  span=_span(system) if system is not None else 1.0, window=window,
                                  frame_step=frame_step, output=traces[0].output if traces else "output",
                                  load_unit=traces[0].load_unit if traces else "N",
                                  z_peak=z_peak(traces, window))
    growing = z_grows(traces, window)
    entities: list[str] = []
    scale = deflection_scale(system, traces) if system is not None else None
    n_frames = 0
    with open_recording(path, blueprint=blueprint, recording_id=recording_id, spawn=spawn) as (rec, status):
        import rerun as rr

        entities.append(log_text(rec, "/info/model", summary or "(no model summary)"))
        entities.append(log_text(rec, "/info/qeff", qeff_table or "(no Q_eff computed)"))
        if modal is not None:
            entities += log_modes(rec, system, modal, poles)
        if scale is not None:
            rec.log("/beam/deflection", rr.AnyValues(deflection_scale=scale), static=True, strict=True)
        for i, (tr, (_, grows)) in enumerate(zip(traces, growing)):
            color = PALETTE[i % len(PALETTE)]
            z_look = dict(color=(*color, GROWING_Z[0]), width=GROWING_Z[1]) if grows else dict(color=color)
            z_name = f"z [m] ({tr.output}), {tr.label}" + (", grows" if grows else "")
            for ent, values, name, look in (
                (f"/response/x/{tr.key}", tr.x, f"x [m] ({tr.output}), {tr.label}", dict(color=color)),
                (f"/response/z/{tr.key}", tr.z, z_name, z_look),
                (f"/excitation/F/{tr.key}", tr.F, f"F [{tr.load_unit}], {tr.label}", dict(color=color)),
                (f"/excitation/f/{tr.key}", tr.f, f"f [{tr.load_unit}], {tr.label}", dict(color=color)),
            ):
                keep = _decimate(tr.t, values, max_samples)
                log_series(rec, ent, tr.t[keep], values[keep], name=name, **look)
                entities.append(ent)
            if system is not None:
                paths, n = log_deflection(rec, system, tr, index=i, scale=scale or 1.0,
                                          max_frames=max_frames, frame_dt=frame_dt)
                entities += paths
                n_frames = max(n_frames, n)
        for i, curve in enumerate(frfs):
            entities += log_frf(rec, curve, index=i)
    return RecordingInfo(path=Path(path), recording_id=status["recording_id"], deflection_scale=scale,
                         n_frames=n_frames, spawned=status["spawned"], message=status["message"],
                         entities=tuple(entities))


def modes_summary(system: LinearSystem, modal, poles=None) -> str:
    """Markdown table of the modes (and poles) of a system."""
    lines = [f"### {system.name}", "", f"{system.n_dof} DOFs", "",
             "| mode | ωn [rad/s] | f [Hz] | ζ | ωr* [rad/s] | ωi* [rad/s] |", "|---|---|---|---|---|---|"]
    for j in range(modal.n_modes):
        k = j - modal.n_rigid
        if poles is not None and 0 <= k < poles.n_modes:
            extra = f"{poles.zeta[k]:.4g} | {poles.omega_r[k]:.6g} | {poles.omega_i[k]:.4g}"
        else:
            extra = "– | – | –"
        lines.append(f"| {j + 1} | {modal.omega[j]:.6g} | {modal.omega[j] / (2 * np.pi):.5g} | {extra} |")
    return "\n".join(lines)


def record_modes(system: LinearSystem, modal, path: str | os.PathLike, *, poles=None, spawn: bool = False,
                 recording_id: str | None = None) -> RecordingInfo:
    """Write a recording of the mode shapes of ``system`` alone.

    Parameters
    ----------
    system : LinearSystem
    modal : ModalResult
    path : str or path-like
        Output .rrd file.
    poles : PoleResult, optional
        For ζ and ωi* in the labels and summary.
    spawn : bool
        Also open a viewer when one can start (never blocks on a headless machine).
    recording_id : str, optional
        Rerun recording id (default: a fresh one).
    """
    return write_recording(path, system=system, modal=modal, poles=poles,
                           summary=modes_summary(system, modal, poles), spawn=spawn, recording_id=recording_id)


def trace_from_transient(result, *, output: str | None = None, omega_i: float | None = None,
                         load_unit: str = "N") -> Trace:
    """A :class:`Trace` from a :class:`febeam.transient.TransientResult` (duck-typed).

    Parameters
    ----------
    result : TransientResult
        Uses ``t``, ``outputs``, ``loads``, ``shift`` and, when present, ``displacement``.
    output : str, optional
        Output name (default: the first).
    omega_i : float, optional
        Decay exponent of the excitation [rad/s] (default: ``result.shift``).
        When ``result.shift`` is nonzero its outputs hold z; x = e^(-shift t) z,
        which holds for displacements only (velocity and acceleration outputs
        of such a run are refused).
    load_unit : str
        Unit of the applied excitation, for labels ("N" or "m/s^2").
    """
    t = np.asarray(result.t, dtype=float)
    names = list(result.outputs)
    if not names:
        raise AnalysisError("the transient result has no outputs to record")
    name = names[0] if output is None else output
    if name not in result.outputs:
        raise AnalysisError(f"output must be one of {', '.join(names)}, got {name!r}")
    shift = float(getattr(result, "shift", 0.0) or 0.0)
    wi = shift if omega_i is None else float(omega_i)
    y = np.asarray(result.outputs[name], dtype=float)
    loads = np.asarray(result.loads, dtype=float)
    F = loads[:, 0] if loads.ndim == 2 else loads
    u = getattr(result, "displacement", None)
    if shift and name.endswith(("_velocity", "_acceleration")):
        # z' is not e^(shift t) x': x' = e^(-shift t) (z' - shift z) needs z as well.
        raise AnalysisError(
            f"output {name!r} of a transformed-system run (shift = {shift} rad/s) holds a derivative of z, "
            "from which x cannot be rebuilt; record a displacement output instead"
        )
    if shift:
        x, z = exp_scaled(t, y, shift, sign=-1, origin=t[0], name="shift"), (y if wi == shift else None)
        u = None if u is None else exp_scaled(t, u, shift, sign=-1, origin=t[0], name="shift")
    else:
        x, z = y, None
    return Trace(omega_i=wi, t=t, x=x, F=F, z=z, u=u, output=name, load_unit=load_unit)


def record_transient(result, path: str | os.PathLike, *, system: LinearSystem | None = None,
                     output: str | None = None, omega_i: float | None = None, spawn: bool = False,
                     load_unit: str = "N") -> RecordingInfo:
    """Write the .rrd of one transient simulation (for ``febeam simulate --rerun PATH``).

    Parameters
    ----------
    result : TransientResult
        From :func:`febeam.transient.simulate`.
    path : str or path-like
        Output .rrd file.
    system : LinearSystem, optional
        The simulated system: draws the animated structure when ``result``
        holds the displacement field (``field=True``).
    output, omega_i, load_unit
        As in :func:`trace_from_transient`.
    spawn : bool
        Also open a viewer when one can start.
    """
    trace = trace_from_transient(result, output=output, omega_i=omega_i, load_unit=load_unit)
    if system is not None and trace.u is not None and trace.u.shape[1] != system.n_dof:
        raise AnalysisError(f"the result's field has {trace.u.shape[1]} DOFs, the system {system.n_dof}")
    summary = f"### {getattr(result, 'system_name', '') or 'simulation'}\n\n`{result!r}`"
    return write_recording(path, system=system if trace.u is not None else None, traces=[trace],
                           summary=summary, spawn=spawn)
