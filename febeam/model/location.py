"""Where on a structure: the tip, a DOF or a point along a beam, as one immutable value.

:func:`locate` turns what a user writes — ``"tip"``, a DOF label such as
``"x2"`` or ``"w40"``, or a position along a beam [m] — into a
:class:`Location`: its name, its coordinate along the structure (for
pictures) and the row vector ``c`` that maps the system's DOFs to the
transverse deflection there, ``w = c @ u``.  By virtual work the same vector
is the consistent load vector of a unit point force at that point, so loads,
outputs, sweeps and figures all read it from here.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .. import _checks
from ..errors import AnalysisError
from .system import LinearSystem

TIP = "tip"


@dataclass(frozen=True, eq=False)
class Location:
    """A point of a structure and the vector that reads the deflection there.

    Attributes
    ----------
    name : str
        Short key: ``"tip"``, the DOF label, or ``"at_<x>m"`` for a position
        (output names such as ``"at_0.066m_displacement"`` start with it).
    at : float or str
        What was asked for: ``"tip"``, a DOF label, or a position [m].
    coordinate : float or None
        Position along the structure [m] (a beam's DOF label: its node's
        position), or on a system without a mesh the DOF number 1, 2, ...
        (the abscissa of :func:`febeam.model.points.node_positions`).
    vector : ndarray, shape (n_dof,)
        Read-only row ``c`` with ``w = c @ u`` [-]; also the load vector of a
        unit point force (or moment, on a rotation DOF) at the point.
    dof : int or None
        Index of the DOF when the location is one DOF, else None.
    translation : float
        Displacement of the point under a unit rigid translation of the
        supports [-]: 1 for any point of a beam, the DOF's entry of
        ``base_influence`` for a DOF label on a system without a mesh.
    n_dof : int
        Number of DOFs of the system the vector belongs to.
    description : str
        Name for people: ``"tip"`` of a beam, a DOF label (a chain's tip is
        its last DOF), or ``"w at x = 0.013 m"``.
    """

    name: str
    at: float | str
    coordinate: float | None
    vector: np.ndarray
    dof: int | None
    translation: float
    n_dof: int
    description: str

    def __repr__(self) -> str:
        where = "" if self.coordinate is None else f", coordinate={self.coordinate:g}"
        return f"Location({self.name!r}{where}, {np.count_nonzero(self.vector)} nonzero of {self.n_dof} DOFs)"


def _position_vector(system: LinearSystem, x: float, argument: str) -> np.ndarray:
    """Interpolation row of the deflection at ``x`` [m]: the mesh's element's shape functions (their single call)."""
    mesh = system.mesh
    nx = mesh.node_x
    L0, L1 = float(nx[0]), float(nx[-1])
    tol = 1e-12 * (L1 - L0)
    if not (L0 - tol <= x <= L1 + tol):
        raise AnalysisError(f"{argument} must lie on the beam, {L0:g} <= x <= {L1:g} m, got {x!r}")
    x = min(max(x, L0), L1)
    e = int(np.clip(np.searchsorted(nx, x, side="right") - 1, 0, len(nx) - 2))
    le = float(nx[e + 1] - nx[e])
    N = mesh.element.shape_functions(np.array([(x - nx[e]) / le]), le)[0]
    idx = mesh.element_dofs(e)
    c = np.zeros(system.n_dof)
    keep = idx >= 0
    np.add.at(c, idx[keep], N[keep])
    return c


def _frozen(c: np.ndarray) -> np.ndarray:
    c.setflags(write=False)
    return c


def locate(system: LinearSystem, at: Any, *, argument: str = "at") -> Location:
    """The :class:`Location` of ``at`` on ``system``.

    Parameters
    ----------
    system : LinearSystem
        The structure.
    at : str, float or Location
        ``"tip"`` (x = L of a beam, the last DOF of a system without a mesh),
        a DOF label (``"x2"``, ``"w40"``, ``"theta3"``), a position along a
        beam [m] (any point, not only nodes), or a Location of this system
        (returned as it is).
    argument : str
        Name of the argument in error messages (``"force"``, ``"output"``, ...).

    Returns
    -------
    Location

    Raises
    ------
    ModelError
        ``at`` is a label the system does not have.
    AnalysisError
        A position off the beam, a position on a system without a mesh, a
        Location of another system, or a value of another type.

    Notes
    -----
    In element e of length :math:`h_e` holding ``x``, with
    :math:`\\xi = (x - x_e)/h_e`, :math:`w(x) = N(\\xi)\\cdot(w_e, \\theta_e, w_{e+1}, \\theta_{e+1})`
    with the shape functions of the mesh's element (:class:`febeam.model.beam.elements.Element`);
    supported DOFs drop out.
    """
    n = system.n_dof
    mesh = system.mesh
    if isinstance(at, Location):
        if at.n_dof != n:
            raise AnalysisError(f"{argument} is a Location of a system with {at.n_dof} DOFs; "
                                f"{system.name!r} has {n}")
        return at
    if isinstance(at, str):
        if at == TIP and mesh is not None:
            x = float(mesh.node_x[-1])
            return Location(TIP, TIP, x, _frozen(_position_vector(system, x, argument)), None, 1.0, n, TIP)
        k = n - 1 if at == TIP else system.dof(at)
        if mesh is None:
            coordinate = float(k + 1)
        else:
            coordinate = float(mesh.node_x[np.flatnonzero(mesh.dof_map == k)[0] // mesh.dof_map.shape[1]])
        c = np.zeros(n)
        c[k] = 1.0
        return Location(at, at, coordinate, _frozen(c), k, float(system.base_influence[k]), n, system.dof_labels[k])
    if isinstance(at, bool) or not isinstance(at, (int, float, np.integer, np.floating)):
        raise AnalysisError(f"{argument} must be 'tip', a DOF label or a position along the beam [m], "
                            f"got {at!r} ({type(at).__name__})")
    x = _checks.finite(argument, at, AnalysisError)
    if mesh is None:
        raise AnalysisError(f"{argument} = {x:g} is a position along a beam, but {system.name!r} has no mesh; "
                            f"name a DOF label instead ({', '.join(system.dof_labels[:6])}"
                            f"{', ...' if n > 6 else ''}) or 'tip'")
    return Location(f"at_{x:g}m", x, x, _frozen(_position_vector(system, x, argument)), None, 1.0, n,
                    f"w at x = {x:g} m")
