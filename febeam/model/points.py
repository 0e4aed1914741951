"""The points of a structure that pictures and animations read: nodes, their DOFs, and a thinned set.

A beam's points are its nodes (supported ones included); a system without a mesh (a lumped
chain) has one point per DOF, placed at x = 1, 2, ... [m].  The analyses that record deflections
for a viewer (the animation frames of :func:`febeam.experiment.run.run_experiment`) and the
presentation modules both read them here, so that a model never depends on a viewer.
"""

from __future__ import annotations

import numpy as np

from ..errors import AnalysisError
from .system import LinearSystem


def node_positions(system: LinearSystem) -> np.ndarray:
    """Positions along the structure of the points :func:`nodal_deflection` returns [m].

    Returns
    -------
    ndarray, shape (n_points,)
        The beam's node positions, or ``1, 2, ..., n_dof`` for a system without a mesh.
    """
    if system.mesh is not None:
        return np.asarray(system.mesh.node_x, dtype=float)
    return np.arange(1.0, system.n_dof + 1.0)


#: Most points an animation of the deflection shows: a line of ~1000 pixels cannot show more.
MAX_DISPLAY_POINTS = 1000


def node_dofs(system: LinearSystem) -> np.ndarray:
    """DOF holding the deflection at each point of :func:`node_positions` (-1: held by a support).

    Returns
    -------
    ndarray of int, shape (n_points,)
        ``w`` DOF of each beam node, or ``0, 1, ..., n_dof - 1`` for a system without a mesh.
    """
    if system.mesh is None:
        return np.arange(system.n_dof)
    return np.asarray(system.mesh.node_dofs("w"), dtype=np.int64)


def display_points(n_points: int, most: int = MAX_DISPLAY_POINTS) -> np.ndarray:
    """Indices of the points an animation shows: all of them, or every k-th with both ends kept.

    Parameters
    ----------
    n_points : int
        Points of :func:`node_positions`.
    most : int
        Most points shown (>= 2).

    Returns
    -------
    ndarray of int, increasing
        ``0, 1, ..., n_points - 1`` when ``n_points <= most``; else ``0, k, 2k, ...`` with
        ``k = ceil((n_points - 1) / (most - 1))`` and the last point appended when the stride
        misses it (at most ``most`` indices).
    """
    if isinstance(most, bool) or not isinstance(most, (int, np.integer)) or most < 2:
        raise AnalysisError(f"most must be an integer >= 2, got {most!r}")
    if n_points <= most:
        return np.arange(n_points)
    k = -(-(n_points - 1) // (most - 1))
    idx = np.arange(0, n_points, k)
    return idx if idx[-1] == n_points - 1 else np.append(idx, n_points - 1)
