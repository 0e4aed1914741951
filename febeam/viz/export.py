"""ParaView files: mode shapes (.vtu, through meshio) and transient deflection (.xdmf, :mod:`febeam.viz.xdmf`).

The structure is written as VTK line cells along the x axis (one cell per
beam element; a lumped chain as its masses at x = 1, 2, ... [m]).  Deflections
are point data; vectors are (0, 0, w) so that ParaView's *Warp By Vector*
bends the beam upwards (z) by w.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from ..io.atomic import atomic_path
from ..errors import AnalysisError
from ..model.system import LinearSystem
from .shapes import nodal_deflection, nodal_rotation, node_positions


def _points_lines(system: LinearSystem, x: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The points (x, 0, 0) [m] (default: :func:`node_positions`), shape (n, 3), and the line cells joining
    them in order, shape (n - 1, 2) (point indices)."""
    x = node_positions(system) if x is None else np.asarray(x, dtype=float)
    points = np.column_stack([x, np.zeros_like(x), np.zeros_like(x)])
    lines = np.column_stack([np.arange(len(x) - 1), np.arange(1, len(x))]).astype(np.int64)
    return points, lines


def _up(w: np.ndarray) -> np.ndarray:
    """(n_points,) deflection -> (n_points, 3) vectors (0, 0, w)."""
    v = np.zeros((len(w), 3))
    v[:, 2] = w
    return v


#: Peak of a displayed mode shape as a fraction of the structure's length (see :func:`write_modes_vtu`).
DISPLAY_FRACTION = 0.1


def display_scale(system: LinearSystem, w: np.ndarray) -> np.ndarray:
    """Factors that bring each shape's peak |w| to :data:`DISPLAY_FRACTION` of the structure's length.

    Parameters
    ----------
    system : LinearSystem
        The structure (a beam's length, or a chain's span of 1 m per mass).
    w : array_like, shape (n_shapes, n_points)
        Deflections at the points of :func:`febeam.viz.shapes.node_positions` [any unit].

    Returns
    -------
    ndarray, shape (n_shapes,)
        Scale factors [m per unit of ``w``]; shapes that are zero everywhere get 1.
    """
    x = node_positions(system)
    span = float(x[-1] - x[0]) or 1.0
    peak = np.max(np.abs(np.atleast_2d(w)), axis=1)
    return np.where(peak > 0, DISPLAY_FRACTION * span / np.where(peak > 0, peak, 1.0), 1.0)


def write_modes_vtu(system: LinearSystem, modal, path: str | os.PathLike) -> Path:
    """Write the structure with every mode shape as point data, for ParaView.

    Parameters
    ----------
    system : LinearSystem
        The analysed system (its mesh gives the geometry).
    modal : ModalResult
        Modes of ``system`` (:func:`febeam.modes`); shapes mass-normalised [m/sqrt(kg)].
    path : str or path-like
        Output file; the name should end in ``.vtu``.

    Returns
    -------
    Path
        The file written.

    Notes
    -----
    Point data per mode j (1-based), the display-scaled vectors first so that ParaView's
    *Warp By Vector* picks one at its default scale factor 1:

    - ``mode_j`` -- vector (0, 0, w_j) scaled so that its peak is
      :data:`DISPLAY_FRACTION` (10 %) of the structure's length [m]: a shape to look at,
      not an amplitude;
    - ``mode_j_mass_normalised`` -- vector (0, 0, w_j) of the mass-normalised shape
      (phi^T M phi = 1) [m/sqrt(kg)], and ``mode_j_w`` its scalar w_j;
    - ``mode_j_theta`` (beams) -- the mass-normalised rotation [rad/sqrt(kg)].

    VTU keeps no field data, so the natural frequencies are not in the file: they are in
    the run's ``summary.json``.
    """
    import meshio

    shapes = np.asarray(modal.shapes)
    if shapes.ndim != 2 or shapes.shape[0] != system.n_dof:
        raise AnalysisError(f"modal.shapes must have shape ({system.n_dof}, n_modes) for {system.name!r}, "
                            f"got {shapes.shape}")
    points, lines = _points_lines(system)
    w = nodal_deflection(system, shapes.T)  # (n_modes, n_points)
    scale = display_scale(system, w)
    point_data = {}
    for j in range(shapes.shape[1]):
        point_data[f"mode_{j + 1}"] = _up(scale[j] * w[j])
    for j in range(shapes.shape[1]):
        point_data[f"mode_{j + 1}_mass_normalised"] = _up(w[j])
        point_data[f"mode_{j + 1}_w"] = w[j].copy()
    if system.mesh is not None:
        th = nodal_rotation(system, shapes.T)
        for j in range(shapes.shape[1]):
            point_data[f"mode_{j + 1}_theta"] = th[j].copy()
    mesh = meshio.Mesh(points, [meshio.CellBlock("line", lines)], point_data=point_data)
    with atomic_path(path, suffix=".vtu") as tmp:
        meshio.write(tmp, mesh, file_format="vtu")
    return Path(path)


def _strided(n: int, max_steps: int | None) -> np.ndarray:
    if max_steps is not None and (isinstance(max_steps, bool) or int(max_steps) < 1):
        raise AnalysisError(f"max_steps must be an integer >= 1 or None, got {max_steps!r}")
    stride = 1 if max_steps is None else max(1, int(np.ceil(n / int(max_steps))))
    return np.arange(0, n, stride)


def write_deflection_xdmf(
    system: LinearSystem,
    t: np.ndarray,
    u: np.ndarray,
    path: str | os.PathLike,
    *,
    max_steps: int | None = 2000,
    name: str = "deflection",
    info: dict | None = None,
    heavy: str = "auto",
) -> Path:
    """Write a transient deflection as an XDMF time series, for ParaView.

    Parameters
    ----------
    system : LinearSystem
        The simulated system.
    t : array_like, shape (n_t,)
        Times [s], increasing.
    u : array_like, shape (n_t, n_dof)
        Displacements over the system's DOFs [m, rad] (time along axis 0).
    path : str or path-like
        Output file, ending in ``.xdmf`` (heavy data in ``<stem>.h5`` beside it, see
        :func:`write_nodal_deflection_xdmf`).
    max_steps : int or None
        Write at most this many steps, evenly strided (None: every step).
    name : str
        Name of the series (the block ParaView shows).
    info : dict, optional
        ``Information`` entries of the series (e.g. ``{"omega_i": "15.58 rad/s"}``).
    heavy : {"auto", "hdf5", "xml"}
        Where the arrays go (see :func:`write_nodal_deflection_xdmf`).

    Returns
    -------
    Path
        The file written.
    """
    t = np.asarray(t, dtype=float)
    u = np.asarray(u, dtype=float)
    if t.ndim != 1 or len(t) < 1:
        raise AnalysisError(f"t must be a 1-D array of times, got shape {t.shape}")
    if u.shape != (len(t), system.n_dof):
        raise AnalysisError(f"u must have shape (n_t, n_dof) = ({len(t)}, {system.n_dof}), got {u.shape}")
    keep = _strided(len(t), max_steps)
    return write_nodal_deflection_xdmf(system, [(name, t[keep], nodal_deflection(system, u[keep]), info or {})],
                                       path, max_steps=None, heavy=heavy)


def write_nodal_deflection_xdmf(
    system: LinearSystem,
    series,
    path: str | os.PathLike,
    *,
    max_steps: int | None = 2000,
    heavy: str = "auto",
    x: np.ndarray | None = None,
) -> Path:
    """Write deflections already sampled at the nodes as XDMF time series, one per run.

    Parameters
    ----------
    system : LinearSystem
        The simulated system (its mesh gives the geometry).
    series : sequence of (name, t, w, info)
        One entry per run: its name (the block ParaView shows, e.g.
        ``"omega_i = 15.58 rad/s"``), times ``t`` [s] (increasing, shape (n_t,)), the
        deflection ``w`` at the points ``x`` [m], shape (n_t, n_points), time along axis 0,
        and a dict of ``Information`` entries.
    path : str or path-like
        Output file, ending in ``.xdmf``.
    max_steps : int or None
        Write at most this many steps of each run, evenly strided (None: every step).
    heavy : {"auto", "hdf5", "xml"}
        Heavy data in ``<stem>.h5`` beside the file (``"hdf5"``; ``"auto"`` when h5py is
        installed) or inline (``"xml"``: one self-contained file).
    x : ndarray, shape (n_points,), optional
        Increasing positions [m] of the columns of ``w`` (e.g. ``Simulation.frame_x``, a
        thinned set of nodes), joined by straight line cells; default the points of
        :func:`febeam.viz.shapes.node_positions` (beam nodes, supported ones included; a
        chain's masses).

    Returns
    -------
    Path
        The file written (atomically, its HDF5 data first).

    Notes
    -----
    Each step holds point data ``deflection`` (vector (0, 0, w) [m], the physical
    deflection at true scale) and ``w`` [m]. The file is valid XDMF 3 for ParaView's
    default (Xdmf3) reader (see :mod:`febeam.viz.xdmf`).
    """
    from .xdmf import XdmfSeries, write_xdmf_series

    if not str(path).endswith(".xdmf"):
        raise AnalysisError(f"path must end in .xdmf, got {str(path)!r}")
    if x is not None:
        x = np.asarray(x, dtype=float)
        if x.ndim != 1 or len(x) < 1 or not np.all(np.isfinite(x)) or np.any(np.diff(x) <= 0):
            raise AnalysisError(f"x must be a 1-D array of increasing, finite positions [m], "
                                f"got shape {x.shape}")
    points, lines = _points_lines(system, x)
    out = []
    for entry in series:
        try:
            name, t, w, info = entry
        except (TypeError, ValueError):
            raise AnalysisError("series must hold (name, t, w, info) tuples, one per run") from None
        t = np.asarray(t, dtype=float)
        w = np.asarray(w, dtype=float)
        if t.ndim != 1 or len(t) < 1 or not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
            raise AnalysisError(f"t of {name!r} must be a 1-D array of increasing, finite times, got shape {t.shape}")
        if w.shape != (len(t), len(points)):
            raise AnalysisError(f"w of {name!r} must have shape (n_t, n_points) = ({len(t)}, {len(points)}), "
                                f"got {w.shape}")
        keep = _strided(len(t), max_steps)
        wk = w[keep]
        vec = np.zeros((len(keep), len(points), 3))
        vec[:, :, 2] = wk
        out.append(XdmfSeries(str(name), t[keep], {"deflection": vec, "w": wk}, dict(info)))
    return write_xdmf_series(path, points, lines, out, heavy=heavy,
                             info={"source": "febeam", "units": "t [s], x and w [m]", "system": system.name})
