"""Deflected shapes of a system, from vectors over its DOFs.

A beam system stores only its unconstrained DOFs; a picture needs the
transverse deflection at every node (0 where a support holds it) and, for a
smooth curve, between nodes.  A system without a mesh (a lumped chain) is
drawn as its masses placed at x = 1, 2, ... [m], each displaced by its DOF.
"""

from __future__ import annotations

import numpy as np

from ..errors import AnalysisError
from ..model.location import locate
from ..model.points import MAX_DISPLAY_POINTS, display_points, node_dofs, node_positions  # noqa: F401 -- names of this module too
from ..model.system import LinearSystem


def _check_vectors(system: LinearSystem, u: np.ndarray, name: str) -> np.ndarray:
    u = np.asarray(u)
    if u.shape[-1] != system.n_dof:
        raise AnalysisError(f"{name} must have {system.n_dof} entries on its last axis "
                            f"(the DOFs of {system.name!r}), got shape {u.shape}")
    return u


def nodal_deflection(system: LinearSystem, u: np.ndarray) -> np.ndarray:
    """Transverse deflection at every node (supported DOFs as 0).

    Parameters
    ----------
    system : LinearSystem
        The system the vectors belong to.
    u : array_like, shape (..., n_dof)
        DOF vectors [m, rad]; real or complex. Leading axes (time, modes) are kept.

    Returns
    -------
    ndarray, shape (..., n_points)
        Deflection w at the points of :func:`node_positions` [m]; for a
        system without a mesh, ``u`` itself.
    """
    u = _check_vectors(system, u, "u")
    if system.mesh is None:
        return np.array(u)
    idx = node_dofs(system)
    out = np.zeros(u.shape[:-1] + (len(idx),), dtype=u.dtype)
    held = idx >= 0
    out[..., held] = u[..., idx[held]]
    return out


def nodal_rotation(system: LinearSystem, u: np.ndarray) -> np.ndarray:
    """Rotation theta at every node of a beam (supported DOFs as 0) [rad], shape (..., n_nodes)."""
    u = _check_vectors(system, u, "u")
    if system.mesh is None:
        raise AnalysisError(f"system {system.name!r} has no beam mesh, so it has no rotations")
    idx = system.mesh.node_dofs("theta")
    out = np.zeros(u.shape[:-1] + (len(idx),), dtype=u.dtype)
    held = idx >= 0
    out[..., held] = u[..., idx[held]]
    return out


def smooth_deflection(system: LinearSystem, u: np.ndarray, per_element: int = 8) -> tuple[np.ndarray, np.ndarray]:
    """Deflection along a beam from its element's shape functions.

    Parameters
    ----------
    system : LinearSystem
        A beam system (``system.mesh`` set); other systems return the nodal values.
    u : array_like, shape (..., n_dof)
        DOF vectors [m, rad].
    per_element : int
        Number of intervals drawn per element (>= 1).

    Returns
    -------
    x : ndarray, shape (n_points,)
        Positions [m]: ``n_elements * per_element + 1`` points.
    w : ndarray, shape (..., n_points)
        Deflection [m].

    Notes
    -----
    In element e of length :math:`h_e`, with local coordinate
    :math:`\\xi \\in [0, 1]`, :math:`w(\\xi) = N(\\xi) \\cdot u_e` with the shape functions
    of the mesh's element (Euler–Bernoulli: the cubic Hermite functions of
    :func:`febeam.model.beam.euler_bernoulli.shape_functions` on :math:`(w_1, \\theta_1, w_2, \\theta_2)`);
    the curve is exact for the element's own field.
    """
    u = _check_vectors(system, u, "u")
    if system.mesh is None:
        return node_positions(system), nodal_deflection(system, u)
    if isinstance(per_element, bool) or not isinstance(per_element, (int, np.integer)) or per_element < 1:
        raise AnalysisError(f"per_element must be an integer >= 1, got {per_element!r}")
    mesh = system.mesh
    w = nodal_deflection(system, u)
    xi = np.linspace(0.0, 1.0, per_element + 1)[:-1]
    n_el = mesh.n_elements
    h = mesh.h
    xs, ws = [], []
    for e in range(n_el):
        N = mesh.element.shape_functions(xi, h[e])  # (p, element DOFs)
        idx = mesh.element_dofs(e)
        free = idx >= 0
        ws.append(u[..., idx[free]] @ N[:, free].T)
        xs.append(mesh.node_x[e] + xi * h[e])
    xs.append(mesh.node_x[-1:])
    ws.append(w[..., -1:])
    return np.concatenate(xs), np.concatenate(ws, axis=-1)


def point_deflection_matrix(system: LinearSystem, x: float) -> np.ndarray:
    """Row vector c with ``w(x) = c @ u`` for a point x along a beam.

    Parameters
    ----------
    system : LinearSystem
        A beam system.
    x : float
        Position [m], 0 <= x <= length.

    Returns
    -------
    ndarray, shape (n_dof,)
        Interpolation weights of the mesh's element on the system's DOFs (the ``vector`` of
        :func:`febeam.model.location.locate`).
    """
    return locate(system, x, argument="x").vector
