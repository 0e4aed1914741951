"""Shared numerical kernels of febeam.

Each computation that several analyses need is written once here and called
from everywhere else:

* :mod:`.phi` — the functions :math:`\\varphi_k(z)` of exponential integrals;
* :mod:`.exponential` — a record times :math:`e^{\\pm\\Omega t}` with one
  overflow and underflow policy;
* :mod:`.timegrid` — checks of uniform time grids and record lengths, and the
  grid described without its samples (:class:`~.timegrid.UniformGrid`);
* :mod:`.analytic` — the analytic signal of a real record and its modulus,
  the Hilbert envelope (on :mod:`numpy.fft`);
* :mod:`.block_response` — outputs of a diagonal linear recurrence (exact modal
  coordinates) a block of steps at a time, as matrix products.

The kernels depend on numpy and on :mod:`febeam.errors` / ``febeam._checks``
only (no other febeam module), so any layer of the package may import them.
"""

from .exponential import EXP_LIMIT, UNDERFLOW_RATIO, exp_on_grid, exp_scaled, underflow_time
from .phi import phi, phi1, phi2
from .timegrid import GRID_TOL, RECORD_TOL, ROUNDOFF, UniformGrid, as_grid, uniform_spacing, whole_steps

__all__ = [
    "phi", "phi1", "phi2",
    "EXP_LIMIT", "UNDERFLOW_RATIO", "exp_on_grid", "exp_scaled", "underflow_time",
    "GRID_TOL", "RECORD_TOL", "ROUNDOFF", "UniformGrid", "as_grid", "uniform_spacing", "whole_steps",
]
