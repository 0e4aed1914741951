"""Fast Q_eff sweeps over the decay exponent, the drive frequency and the record length.

The paper's sweep (section 2.3) drives a system with
``F0 e^{-omega_i t} sin(omega0 t)`` from rest for each pair (omega_i, omega0),
integrates for T = 20 s at dt = 1e-4 s, forms ``z = e^{omega_i t} x`` and reads
the amplitude of z at omega0: 51 x 1901 runs of 2e5 steps, ~2e10 steps.  Here
every run is evaluated in closed form instead, exactly (to round-off) for the
sampled response of the continuous system:

1. the state-space eigenvalues ``lambda_k`` and residues ``r_k`` (output row
   times right eigenvector times left eigenvector times input) give the
   zero-state response to an exponential load as a sum of exponentials;
2. the samples of an exponential are a geometric sequence, so the DTFT of the
   record is a geometric series in closed form;
3. both are vectorised over the omega0 grid.

The cost is O(n_omega0 x n_modes) per omega_i, independent of T and dt.  Near
each peak the curve is re-evaluated on a fine grid (``refine``) so that the
half-power edges are not interpolated across coarse steps.

Valid for any :class:`~febeam.system.LinearSystem` of modest size (dense
state-space eigendecomposition) with a force on a DOF (or any load vector)
and the displacement of a DOF (or any output row) as the response; the
eigenvectors must be complete (no defective eigenvalues: rigid-body modes are
rejected).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np

from .. import _checks, budget
from ..errors import AnalysisError
from ..numerics.exponential import EXP_LIMIT
from ..numerics.phi import phi1
from ..numerics.timegrid import whole_steps
from ..progress import track
from .qeff import METHODS as QEFF_METHODS
from .qeff import QeffResult, ResolutionWarning, estimate
from .theory import outgrown
from ..modal.state_space import complex_modes
from ..model.location import Location, locate
from ..model.system import LinearSystem

_DEGENERATE = 1e-3  # |sigma - lambda| T below which the divided difference is summed over the samples
_EPS = float(np.finfo(float).eps)
_DENSE_LIMIT = 400  # DOFs
#: Time of a sweep: a fixed cost per omega_i curve (its Q_eff reading) [s] plus one per (omega_i, omega0,
#: eigenvalue) term [s] (measured on one core, 80-DOF acrylic beam, 160 eigenvalues and the refined windows,
#: after its 0.03 s eigendecomposition and 2e-3 s a curve: 25 x 61 drives, 3.45e6 terms, 0.12 s, 1.1e-8 s a
#: term; 25 x 601 and 10 x 2001 drives, 2.5e-8 and 3.2e-8 s a term; the 1-DOF sweeps are dominated by the
#: per-curve cost).
SECONDS_PER_CURVE = 2e-3
SECONDS_PER_TERM = 3e-8
REDUCTIONS = ("auto", "dense", "modal")
DEFAULT_REDUCED_MODES = 20  # modes kept by the modal reduction when neither n_modes nor omega_max is given
REDUCED_CUTOFF = 200.0  # sweep(): keep the modes up to this multiple of the highest drive frequency


# ------------------------------------------------------------------ model
@dataclass(frozen=True, eq=False)
class ExponentialModel:
    """Zero-state response of one output to one load as a sum of exponentials.

    Attributes
    ----------
    lam : ndarray, complex, shape (n_poles,)
        State-space eigenvalues s_k = -omega_i*_k +- i omega_r*_k [rad/s]
        (2 n_dof when every mode is kept, fewer after a modal reduction).
    residue : ndarray, complex, shape (n_poles,)
        Residues r_k [m/(N s)]: the impulse response is ``sum_k r_k e^{s_k t}``.
    force_dof, output_dof : str
        Load and output description.
    system_name : str
        Name of the system.
    static : float
        Residual flexibility D [m/N] of the modes left out by a modal
        reduction (0 when every mode is kept): ``H(s) = sum_k r_k/(s - s_k) + D``.
    """

    lam: np.ndarray
    residue: np.ndarray
    force_dof: str
    output_dof: str
    system_name: str
    static: float = 0.0

    @property
    def poles(self) -> np.ndarray:
        """Oscillating poles ``omega_r* + i omega_i*`` (paper convention), ascending omega_r* [rad/s]."""
        s = self.lam[self.lam.imag > 0]
        s = s[np.argsort(s.imag)]
        return s.imag - 1j * s.real

    def mode(self, number: int) -> "ExponentialModel":
        """The model of one oscillating mode alone: its conjugate pair of poles and residues (a modal filter).

        Parameters
        ----------
        number : int
            1-based mode, ascending omega_r* (the order of :attr:`poles`).

        Returns
        -------
        ExponentialModel
            ``sum`` over the pair only: exactly that mode's contribution to the response.
        """
        up = np.flatnonzero(self.lam.imag > 0)
        up = up[np.argsort(self.lam.imag[up])]
        number = _checks.count("number", number, 1, AnalysisError)
        if number > up.size:
            raise AnalysisError(f"mode number must be in 1..{up.size} (oscillating modes), got {number}")
        k = int(up[number - 1])
        pair = [k, int(np.argmin(np.abs(self.lam - np.conj(self.lam[k]))))]
        lam, residue = self.lam[pair].copy(), self.residue[pair].copy()
        lam.setflags(write=False)
        residue.setflags(write=False)
        return ExponentialModel(lam, residue, self.force_dof, self.output_dof, f"{self.system_name} mode {number}")

    def transfer(self, s) -> np.ndarray:
        """Transfer function ``H(s) = sum_k r_k / (s - s_k)`` [m/N] at Laplace variable s [rad/s]."""
        s = np.asarray(s, dtype=complex)
        return np.sum(self.residue / (s[..., None] - self.lam), axis=-1) + self.static

    def __repr__(self) -> str:
        p = ", ".join(f"{v.real:.6g}+{v.imag:.4g}i" for v in self.poles[:4])
        return f"ExponentialModel({self.system_name!r}, force {self.force_dof}, output {self.output_dof}, poles [{p}])"


def _vector(system: LinearSystem, spec, what: str) -> tuple[np.ndarray, str]:
    """Row (or load vector) and name of ``spec``: a location (:func:`~febeam.model.location.locate`) or a vector."""
    if isinstance(spec, (Location, str)) or np.ndim(spec) == 0:
        where = locate(system, spec, argument=what)
        return where.vector, where.name
    v = np.asarray(spec, dtype=float)
    n = system.n_dof
    if v.shape != (n,) or not np.all(np.isfinite(v)):
        raise AnalysisError(f"{what} must be 'tip', a DOF label, a position [m] or a finite vector of shape ({n},), "
                            f"got {spec!r}")
    return v, f"vector {what}"


def exponential_model(system: LinearSystem, force, output, *, reduction: str = "auto", n_modes: int | None = None,
                      omega_max: float | None = None) -> ExponentialModel:
    """Eigenvalues and residues of the load-to-output response of ``system``.

    Parameters
    ----------
    system : LinearSystem
        Any damped (or undamped) system without rigid-body modes.
    force : str, float, Location or array_like, shape (n_dof,)
        Where a unit force acts — ``"tip"``, a DOF label or a position along
        a beam [m], as :func:`febeam.model.location.locate` reads them — or a
        load vector [-].
    output : str, float, Location or array_like, shape (n_dof,)
        Where the displacement is the response (as ``force``), or an output row.
    reduction : {"auto", "dense", "modal"}
        ``"dense"``: every state-space mode (a dense eigendecomposition, at most
        400 DOFs).  ``"modal"``: the lowest modes and a static correction for the
        others (any size).  ``"auto"``: dense up to 400 DOFs, modal beyond.
    n_modes : int, optional
        Modes kept by the modal reduction (default: those up to ``omega_max``,
        or the 20 lowest when neither is given).
    omega_max : float, optional
        Keep the modes with undamped natural frequency <= omega_max [rad/s]
        (:func:`sweep` passes 200 times its highest drive frequency).

    Returns
    -------
    ExponentialModel

    Raises
    ------
    AnalysisError
        Too many DOFs for the dense path, or an (almost) defective
        eigenproblem, e.g. rigid-body modes (a double eigenvalue at 0).

    Notes
    -----
    From the complex modes :func:`febeam.modal.state_space.complex_modes`
    (eigenvalues :math:`s_k`, displacement shapes :math:`x_k`, input rows
    :math:`c_k^T`): :math:`r_k = (c\\, x_k)(c_k^T b)`, so that
    :math:`c (K + sC + s^2M)^{-1} b = \\sum_k r_k / (s - s_k)`.

    The modal reduction keeps the poles of the lowest modes and adds the
    residual flexibility of the others as a constant (static correction),

    .. math:: H(s) \\approx \\sum_{k\\,\\mathrm{kept}} \\frac{r_k}{s - s_k} + D, \\qquad
              D = c K^{-1} b + \\sum_{k\\,\\mathrm{kept}} \\frac{r_k}{s_k},

    exact at :math:`s = 0` and in error by the left-out modes' static share times about
    :math:`2\\zeta_{cut}|s|/\\omega_{cut} + (|s|/\\omega_{cut})^2` (with Rayleigh damping
    :math:`2\\zeta_j/\\omega_j \\to \\beta`: the first term is :math:`\\beta|s|`).  That share falls
    like :math:`n^{-3}` on a beam, so a few more modes buy a digit.  With proportional damping the kept modes are
    the undamped ones (:func:`febeam.transient.modal.proportional_modes`, the
    exact integrator's own reduction, and :math:`D = c (K^{-1} - \\sum \\phi_j\\phi_j^T/\\omega_j^2) b`);
    otherwise the lowest complex poles (:func:`febeam.modal.poles`, sparse shift-invert
    on large systems) with the residues of a symmetric quadratic eigenproblem,
    :math:`r_k = (c\\,x_k)(x_k^T b) / (x_k^T (2 s_k M + C) x_k)`.
    """
    if not isinstance(system, LinearSystem):
        raise AnalysisError(f"system must be a LinearSystem, got {type(system).__name__}")
    _checks.one_of("reduction", reduction, REDUCTIONS, AnalysisError)
    n = system.n_dof
    if reduction == "auto":
        reduction = "dense" if n <= _DENSE_LIMIT else "modal"
    if reduction == "dense" and n > _DENSE_LIMIT:
        raise AnalysisError(f"the dense closed-form sweep needs a state-space eigendecomposition: at most "
                            f"{_DENSE_LIMIT} DOFs, got {n}; use reduction='modal' (or 'auto')")
    b, fname = _vector(system, force, "force")
    c, oname = _vector(system, output, "output")
    if reduction == "modal":
        lam, residue, static = _reduced_modes(system, b, c, n_modes, omega_max)
    else:
        cm = complex_modes(system)
        cm.require_complete("the closed-form sweep needs distinct poles (no rigid-body modes)")
        lam = np.array(cm.s)
        residue = cm.residues(b, c)
        static = 0.0
    lam.setflags(write=False)
    residue.setflags(write=False)
    return ExponentialModel(lam, residue, fname, oname, system.name, static)


def _reduced_modes(system: LinearSystem, b: np.ndarray, c: np.ndarray, n_modes: int | None,
                   omega_max: float | None) -> tuple[np.ndarray, np.ndarray, float]:
    """Kept eigenvalues (conjugates included), their residues and the static correction D [m/N]."""
    from ..transient.modal import _select_modes, _static_solver, proportional_modes

    if n_modes is None and omega_max is None:
        n_modes = min(DEFAULT_REDUCED_MODES, system.n_dof)
    if n_modes is not None:
        n_modes = _checks.count("n_modes", n_modes, 1, AnalysisError)
    if omega_max is not None:
        omega_max = _checks.positive("omega_max", omega_max, AnalysisError)
    if system.C is None or system.damping is not None:  # proportional: the exact integrator's modal form
        fm = proportional_modes(system, n_modes, omega_max, None, static_correction=True)
        r = (c @ fm.Xo) * (fm.Cin @ b)
        pair = fm.weight == 2.0  # a coordinate standing for a conjugate pair
        lam = np.concatenate([fm.lam, np.conj(fm.lam[pair])])
        residue = np.concatenate([r, np.conj(r[pair])])
        static = 0.0 if fm.static is None else float(c @ fm.static(b[:, None])[:, 0])
        return lam, residue, static
    from ..modal.poles import poles

    if n_modes is None:
        n_modes = _select_modes(system, None, omega_max, None)[0].n_modes
    pol = poles(system, min(n_modes, system.n_dof), method="state-space")
    s = -pol.omega_i + 1j * pol.omega_r  # one per mode: Im s > 0, or the slower real pole of an overdamped mode
    X = pol.shapes
    M, C = system.M, system.damping_matrix()
    norm = np.einsum("ik,ik->k", X, M @ (X * (2 * s)) + C @ X)  # x_k^T (2 s_k M + C) x_k (no conjugation)
    r = (c @ X) * (b @ X) / norm
    osc = s.imag > 0
    lam = np.concatenate([s, np.conj(s[osc])])
    residue = np.concatenate([r, np.conj(r[osc])])
    solve = _static_solver(system)
    if solve is None:
        raise AnalysisError("the modal reduction of the sweep needs a system without rigid-body modes")
    static = float(c @ solve(b)) + float(np.sum(residue / lam).real)
    return lam, residue, static


# ------------------------------------------------------------- closed forms
def _geometric(q: np.ndarray, n: int) -> np.ndarray:
    """sum_{m=0}^{n-1} e^{q m}, with Im q wrapped to (-pi, pi] (exact for the samples)."""
    q = q.real + 1j * (np.angle(np.exp(1j * q.imag)))
    out = np.full(q.shape, float(n), dtype=complex)
    nz = q != 0
    out[nz] = np.expm1(n * q[nz]) / np.expm1(q[nz])
    return out


def _divided_geometric(a: complex, delta: complex, n: int) -> complex:
    """``(G(a + delta) - G(a)) / delta`` with ``G(q) = sum_{m<n} e^{q m}``, for ``|n delta| < _DEGENERATE``.

    Parameters
    ----------
    a : complex
        ``(s_k + omega_i - i nu) dt``, a pole's exponent per sample [-].
    delta : complex
        ``(sigma - s_k) dt``, the drive's offset from the pole per sample [-], ``n |delta| < 1e-3``.
    n : int
        Samples in the record.

    Returns
    -------
    complex
        :math:`\\sum_{m<n} m\\,e^{a m}\\,\\varphi_1(m\\delta)` [-] (``drive_response`` multiplies it by dt).

    Notes
    -----
    With :math:`\\varphi_1(x) = \\sum_{j \\ge 0} x^j/(j+1)!` the sum is the series of moments

    .. math:: \\sum_{j \\ge 0} \\frac{\\delta^j}{(j+1)!} S_{j+1}, \\qquad S_p = \\sum_{m<n} m^p e^{a m},

    each moment one pass over the samples of :math:`e^{a m}`, formed as the products
    :math:`e^{a b i} e^{a j}` (m = b i + j, b ~ sqrt n: 2 sqrt n exponentials, each product within
    2 eps).  Term j is at most
    :math:`(n|\\delta|)^j/(j+1)!` times :math:`\\sum_m m |e^{am}|`, the scale of the sum's own round-off,
    so the series stops at the first term below eps / 16 of that: 2 terms for a drive on the pole to
    round-off, 5 at :math:`n|\\delta| = 10^{-3}`.
    """
    m = np.arange(n, dtype=float)
    block = math.isqrt(n - 1) + 1  # e^{a m} = e^{a block i} e^{a j}, m = block i + j: 2 sqrt(n) exponentials
    w = (np.exp((a * block) * np.arange(block))[:, None] * np.exp(a * np.arange(block))[None, :]).ravel()[:n]
    reach = abs(delta) * n  # < _DEGENERATE
    total = 0j
    coef = 1.0 + 0j  # delta^(j - 1) / j!
    for j in range(1, 40):
        w *= m  # m^j e^{a m}: the terms of S_j
        total += coef * w.sum()
        if reach**j / math.factorial(j + 1) < _EPS / 16:
            return complex(total)
        coef *= delta / (j + 1)
    raise AssertionError(f"the moment series did not converge at n |delta| = {reach:g}")  # pragma: no cover


#: |e^q - 1| below which :func:`_geometric_grid` evaluates G(q) by :func:`_geometric` (expm1: no cancellation)
_CLOSE = 0.5


def _geometric_grid(a: np.ndarray, nu: np.ndarray, dt: float, n: int) -> np.ndarray:
    """``_geometric((a[None, :] - 1j * nu[:, None]) * dt, n)``, shape (n_freq, n_poles), with one complex exponential
    per pole and per frequency instead of two complex expm1 per entry.

    ``e^{q} = e^{a_k dt} e^{-i nu_j dt}`` and ``e^{nq}`` likewise are products of per-pole and per-frequency factors
    (a few eps relative error each), and ``G = (e^{nq} - 1) / (e^q - 1)`` is formed from them wherever
    ``|e^q - 1| >= 1/2``, where the denominator has no cancellation.  The entries closer to a pole (a drive within
    ~1/(2 dt) of a damped frequency: a few percent of them) are evaluated by :func:`_geometric` from the same q, so
    that the divided differences near a pole keep expm1's accuracy.
    """
    with np.errstate(under="ignore", over="ignore", invalid="ignore"):
        step = np.exp(a * dt)
        e = step[None, :] * np.exp(-1j * dt * nu)[:, None]
        big = np.exp(a * (n * dt))[None, :] * np.exp(-1j * (n * dt) * nu)[:, None]
        big -= 1.0
        e -= 1.0
        out = big
        out /= e
        # |e^q - 1| >= ||e^{a dt}| - 1|: only the poles with |e^{a dt}| within 1 -+ 0.6 can have entries near them
        cols = np.flatnonzero(np.abs(np.abs(step) - 1.0) < _CLOSE + 0.1)
    j, k = np.nonzero(np.abs(e[:, cols]) < _CLOSE)
    if j.size:
        k = cols[k]  # cols ascending: the entries in the row-major order of the whole grid
        out[j, k] = _geometric((a[k] - 1j * nu[j]) * dt, n)
    return out


def _record(duration, dt) -> tuple[float, float, int]:
    n = whole_steps(duration, dt)
    return float(duration), float(dt), n


def _omega_grid(name: str, values, *, minimum: float | None = None) -> np.ndarray:
    w = np.atleast_1d(np.asarray(values, dtype=float))
    if w.ndim != 1 or w.size == 0 or not np.all(np.isfinite(w)):
        raise AnalysisError(f"{name} must be a non-empty 1-D array of finite values [rad/s], got {values!r}")
    if minimum is not None and np.any(w < minimum):
        raise AnalysisError(f"{name} must be >= {minimum} rad/s, got min {w.min():g}")
    return w


def drive_response(model: ExponentialModel, omega_i: float, omega0, *, duration: float, dt: float,
                   bin: str = "exact") -> np.ndarray:
    """Complex amplitude of ``z = e^{omega_i t} x`` at each drive frequency, per unit force.

    Parameters
    ----------
    model : ExponentialModel
        From :func:`exponential_model`.
    omega_i : float
        Decay exponent of the load ``e^{-omega_i t} sin(omega0 t)`` [rad/s].
    omega0 : array_like, shape (n_freq,)
        Drive frequencies [rad/s], 0 < omega0 < pi/dt.
    duration : float
        Record length T [s], a whole number of steps.
    dt : float
        Sampling interval [s]; samples at t = 0, dt, ..., T - dt.
    bin : {"exact", "nearest"}
        Read the DTFT at omega0 itself, or at the nearest FFT bin 2 pi k / T.

    Returns
    -------
    ndarray, complex, shape (n_freq,)
        ``2 Z(omega0) / N`` [m/N]: its modulus is the magnification factor
        beta = Z / F0 of eq. 3-3 for the sampled record.

    Notes
    -----
    With :math:`\\sigma_\\pm = -\\omega_i \\pm i\\omega_0` the load is
    :math:`(e^{\\sigma_+ t} - e^{\\sigma_- t})/(2i)`, the response
    :math:`x(t) = \\sum_k r_k \\sum_\\pm \\pm\\frac{e^{\\sigma_\\pm t} - e^{s_k t}}{2i(\\sigma_\\pm - s_k)}`,
    and with :math:`G(q) = \\sum_{n=0}^{N-1} e^{q n \\Delta t} = \\frac{e^{qN\\Delta t}-1}{e^{q\\Delta t}-1}`

    .. math:: Z(\\nu) = \\sum_n z_n e^{-i\\nu t_n} = \\sum_k \\sum_\\pm \\frac{\\pm r_k}{2i}
              \\frac{G(\\sigma_\\pm + \\omega_i - i\\nu) - G(s_k + \\omega_i - i\\nu)}{\\sigma_\\pm - s_k}.

    When :math:`|\\sigma_\\pm - s_k|\\,T < 10^{-3}` (drive at a pole) the
    divided difference is summed over the samples (:func:`_divided_geometric`).
    """
    omega_i = _checks.finite("omega_i", omega_i, AnalysisError)
    duration, dt, n = _record(duration, dt)
    _checks.one_of("bin", bin, ("exact", "nearest"), AnalysisError)
    w0 = _omega_grid("omega0", omega0, minimum=0.0)
    if w0.max() >= math.pi / dt:
        raise AnalysisError(f"omega0 must stay below the Nyquist frequency pi/dt = {math.pi / dt:.6g} rad/s, "
                            f"got {w0.max():.6g}")
    growth = float(np.max(model.lam.real)) + omega_i
    if growth * duration > EXP_LIMIT:
        raise AnalysisError(
            f"z = e^(omega_i t) x grows as e^({growth:.4g} t) and overflows within T = {duration:g} s; "
            f"use omega_i <= {(EXP_LIMIT / duration) - float(np.max(model.lam.real)):.4g} rad/s or a shorter record"
        )
    return _response(model, omega_i, w0, _read_at(w0, n, dt, bin), duration, dt, n)


def _read_at(w0: np.ndarray, n: int, dt: float, bin: str) -> np.ndarray:
    """The frequencies [rad/s] at which the DTFT of each drive's record is read: omega0, or its nearest FFT bin."""
    return w0 if bin == "exact" else np.round(w0 * n * dt / (2 * math.pi)) * (2 * math.pi / (n * dt))


def _response(model: ExponentialModel, omega_i: float, w0: np.ndarray, nu: np.ndarray, duration: float, dt: float,
              n: int) -> np.ndarray:
    """:func:`drive_response` for arguments it has checked (``nu`` from :func:`_read_at`, ``n = duration / dt``)."""
    lam = model.lam[None, :]
    Gk = _geometric_grid(model.lam + omega_i, nu, dt, n)  # (n_freq, n_modes)
    total = np.zeros(w0.size, dtype=complex)
    # |sigma - s_k| >= |Re(sigma - s_k)| = |omega_i + Re s_k|: only these poles can have a drive on them
    near = np.flatnonzero(np.abs(-omega_i - model.lam.real) * duration < 2 * _DEGENERATE)
    d = np.empty_like(Gk)  # sigma - s_k and the divided differences, one buffer each for both signs
    dd = np.empty_like(Gk)
    for sign in (1.0, -1.0):
        sig = (-omega_i + sign * 1j * w0)[:, None]
        Gs = _geometric((sign * 1j * w0 - 1j * nu)[:, None] * dt, n)
        np.subtract(sig, lam, out=d)
        np.subtract(Gs, Gk, out=dd)
        with np.errstate(divide="ignore", invalid="ignore"):
            dd /= d
        rows, cols = np.nonzero(np.abs(d[:, near]) * duration < _DEGENERATE)
        for i, k in zip(rows, near[cols]):
            dd[i, k] = dt * _divided_geometric((model.lam[k] + omega_i - 1j * nu[i]) * dt, d[i, k] * dt, n)
        total += sign * (dd @ model.residue + model.static * Gs[:, 0]) / 2j  # static part: D sin(omega0 t_n)
    return 2.0 * total / n


def complex_frequency_response(model: ExponentialModel, omega_i: float, omega0: float, t) -> np.ndarray:
    """Exact response ``x(t)`` to a unit load ``e^{-omega_i t} sin(omega0 t)`` from rest.

    Parameters
    ----------
    model : ExponentialModel
        From :func:`exponential_model`.
    omega_i : float
        Decay exponent [rad/s].
    omega0 : float
        Oscillating part of the complex frequency [rad/s].
    t : array_like, shape (n,)
        Times [s], >= 0.

    Returns
    -------
    ndarray, shape (n,)
        Displacement of the output [m per N of load amplitude].

    Notes
    -----
    :math:`x(t) = \\sum_k r_k \\sum_\\pm \\frac{\\pm 1}{2i}\\, t\\, e^{s_k t}
    \\varphi_1((\\sigma_\\pm - s_k)t)`, :math:`\\varphi_1(y) = (e^y - 1)/y`,
    which stays exact when the drive sits on a pole.
    """
    omega_i = _checks.finite("omega_i", omega_i, AnalysisError)
    omega0 = _checks.non_negative("omega0", omega0, AnalysisError)
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or not np.all(np.isfinite(t)) or np.any(t < 0):
        raise AnalysisError("t must be a 1-D array of finite times >= 0 [s]")
    x = np.zeros(t.size, dtype=complex)
    for sign in (1.0, -1.0):
        sig = -omega_i + sign * 1j * omega0
        d = sig - model.lam  # (n_modes,)
        dt_ = np.outer(t, d)
        near = np.abs(dt_) <= 1.0  # phi1 form; beyond, the difference of exponentials (no 0 * inf for stiff poles)
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            far = (np.exp(sig * t)[:, None] - np.exp(np.outer(t, model.lam))) / d
            close = t[:, None] * np.exp(np.outer(t, model.lam)) * phi1(np.where(near, dt_, 0.0))
        x += sign * (np.where(near, close, far) @ model.residue) / 2j
    return x.real + model.static * np.exp(-omega_i * t) * np.sin(omega0 * t)


# ------------------------------------------------------------------ sweeps
@dataclass(frozen=True, eq=False)
class SweepResult:
    """Amplitude curves and Q_eff over a grid of decay exponents and drive frequencies.

    Attributes
    ----------
    omega_i : ndarray, shape (n_i,)
        Decay exponents [rad/s].
    omega0 : ndarray, shape (n_0,)
        Drive frequencies [rad/s].
    response : ndarray, complex, shape (n_i, n_0)
        Complex amplitude of z at omega0 per unit force [m/N]; ``|response|``
        is beta of eq. 3-3.
    windows : tuple of (float, float)
        omega0 window of each mode analysed [rad/s].
    modes : tuple of int or None
        Mode number (1-based, ascending omega_r*) of each window.
    poles : ndarray, complex, shape (n_windows,)
        Pole omega_r* + i omega_i* of each window's mode (nan if none) [rad/s].
    qeff : tuple of tuple of QeffResult or None, shape (n_i, n_windows)
        Q_eff of each curve and window; None where it failed (see ``errors``).
    errors : tuple of str
        One message per failed (omega_i, window).
    duration, dt : float
        Record length and sampling interval [s].
    method : str
        Q_eff estimator.
    refined : bool
        Whether Q_eff was read from a fine grid around each peak.
    bin : str
        ``"exact"`` or ``"nearest"`` (FFT bin) reading of the DTFT.
    force_dof, output_dof, system_name : str
        What was driven and observed.
    isolated : tuple of tuple of bool, shape (n_i, n_windows)
        Whether each Q_eff was read from the window's mode alone (modal
        filter, see :func:`sweep` ``isolate``) rather than from ``response``.
    """

    omega_i: np.ndarray
    omega0: np.ndarray
    response: np.ndarray
    windows: tuple
    modes: tuple
    poles: np.ndarray
    qeff: tuple
    errors: tuple
    duration: float
    dt: float
    method: str
    refined: bool
    bin: str
    force_dof: str
    output_dof: str
    system_name: str
    meta: dict = field(default_factory=dict, compare=False)
    isolated: tuple = ()

    @property
    def amplitude(self) -> np.ndarray:
        """beta = |Z| / F0 [m/N], shape (n_i, n_0)."""
        return np.abs(self.response)

    @property
    def normalized(self) -> np.ndarray:
        """Each curve divided by its maximum, shape (n_i, n_0) (the paper's figures)."""
        a = self.amplitude
        return a / a.max(axis=1, keepdims=True)

    def _field(self, name: str) -> np.ndarray:
        return np.array([[getattr(r, name) if r is not None else np.nan for r in row] for row in self.qeff], dtype=float)

    @property
    def q_eff(self) -> np.ndarray:
        """Q_eff, shape (n_i, n_windows); nan where it failed."""
        return self._field("q_eff")

    @property
    def omega_peak(self) -> np.ndarray:
        """Peak frequencies [rad/s], shape (n_i, n_windows)."""
        return self._field("omega_peak")

    @property
    def bandwidth(self) -> np.ndarray:
        """Half-power bandwidths [rad/s], shape (n_i, n_windows)."""
        return self._field("bandwidth")

    def best(self, window: int = 0) -> tuple[float, float]:
        """``(omega_i, Q_eff)`` at the largest Q_eff of ``window`` on the omega_i grid.

        Check ``qeff[i][window].resolved`` (or :meth:`best_result`): near omega_i*
        the largest value is record-limited, set by the record length.
        """
        j = self._best_index(window)
        return float(self.omega_i[j]), float(self.qeff[j][window].q_eff)

    def best_result(self, window: int = 0) -> QeffResult:
        """The :class:`~febeam.frequency.qeff.QeffResult` of the largest Q_eff of ``window``."""
        return self.qeff[self._best_index(window)][window]

    def _best_index(self, window: int) -> int:
        q = self.q_eff[:, window]
        if np.all(np.isnan(q)):
            raise AnalysisError(f"no Q_eff was obtained in window {window}")
        return int(np.nanargmax(q))

    def rows(self) -> list[dict]:
        """One dict per (omega_i, window): omega_i, mode, q_eff, omega_peak, bandwidth, band edges, resolved,
        record_limit (the record's bound on Q_eff), isolated (read from the mode alone)."""
        out = []
        for i, wi in enumerate(self.omega_i):
            for j, mode in enumerate(self.modes):
                r = self.qeff[i][j]
                out.append({
                    "omega_i": float(wi), "mode": mode,
                    "q_eff": None if r is None else r.q_eff,
                    "omega_peak": None if r is None else r.omega_peak,
                    "bandwidth": None if r is None else r.bandwidth,
                    "omega_low": None if r is None else r.omega_low,
                    "omega_high": None if r is None else r.omega_high,
                    "resolved": None if r is None else r.resolved,
                    "record_limit": None if r is None else r.record_limit,
                    "isolated": bool(self.isolated[i][j]) if self.isolated else False,
                })
        return out

    def __repr__(self) -> str:
        q = self.q_eff
        best = []
        for j, m in enumerate(self.modes):
            if np.all(np.isnan(q[:, j])):
                continue
            k = int(np.nanargmax(q[:, j]))
            best.append(f"mode {m}: max Q_eff {q[k, j]:.4g} at omega_i={self.omega_i[k]:.4g}")
        fail = f", {len(self.errors)} failed" if self.errors else ""
        return (f"SweepResult({self.system_name!r}, {self.omega_i.size} omega_i x {self.omega0.size} omega0, "
                f"T={self.duration:g} s, dt={self.dt:g} s; {'; '.join(best)}{fail})")


def _windows(model: ExponentialModel, w0: np.ndarray, windows):
    poles = model.poles
    if windows is None:
        k = int(np.argmin(np.abs(poles.real - 0.5 * (w0[0] + w0[-1])))) if poles.size else -1
        return ((float(w0[0]), float(w0[-1])),), ((k + 1) if k >= 0 else None,), np.array([poles[k] if k >= 0 else np.nan])
    if isinstance(windows, str):
        _checks.one_of("windows", windows, ("auto",), AnalysisError)
        inside = [j for j, p in enumerate(poles) if w0[0] < p.real < w0[-1]]
        if not inside:
            return _windows(model, w0, None)
        edges = [float(w0[0])]
        edges += [0.5 * (poles[a].real + poles[b].real) for a, b in zip(inside[:-1], inside[1:])]
        edges.append(float(w0[-1]))
        return (tuple(zip(edges[:-1], edges[1:])), tuple(j + 1 for j in inside), poles[inside])
    out = []
    for wdw in windows:
        lo, hi = float(wdw[0]), float(wdw[1])
        if not lo < hi:
            raise AnalysisError(f"each window must be (low, high) with low < high [rad/s], got {wdw!r}")
        out.append((lo, hi))
    modes_, pls = [], []
    for lo, hi in out:
        mid = [j for j, p in enumerate(poles) if lo < p.real < hi]
        j = mid[0] if mid else None
        modes_.append(None if j is None else j + 1)
        pls.append(poles[j] if j is not None else np.nan)
    return tuple(out), tuple(modes_), np.array(pls, dtype=complex)


def _window_qeff(model, wi, w0, resp, window, *, duration, dt, n, method, refine, n_refine, bin):
    """Q_eff of one window's curve (``resp`` on ``w0``; ``model`` re-evaluates it on the fine grid; n = T / dt)."""
    lo, hi = window
    keep = (w0 >= lo) & (w0 <= hi)
    w, a = w0[keep], np.abs(resp[keep])
    kw = dict(record_length=duration, record_kind="sweep")
    with warnings.catch_warnings():
        if refine:
            warnings.simplefilter("ignore", ResolutionWarning)
        coarse = estimate(w, a, "half-power", **kw)
    if not refine:
        return coarse if method == "half-power" else estimate(w, a, method, **kw)
    left = w[w <= coarse.omega_low]
    right = w[w >= coarse.omega_high]
    wl = left[-1] if left.size else w[0]
    wh = right[0] if right.size else w[-1]
    # two coarse steps beyond the bracketing samples keep the fine grid's own edges inside the data
    step = coarse.grid_step
    fine = np.linspace(max(wl - 2 * step, w[0]), min(wh + 2 * step, w[-1]), n_refine)
    # inside the window of the omega0 grid whose curve drive_response has just checked at this omega_i
    af = np.abs(_response(model, wi, fine, _read_at(fine, n, dt, bin), duration, dt, n))
    return estimate(fine, af, method, **kw)


ISOLATE = ("auto", "modal", "none")


def _isolates(model: ExponentialModel, mode: int | None, wi: float, isolate: str) -> bool:
    """Whether the window of ``mode`` is read from that mode alone at decay exponent ``wi``."""
    if mode is None or isolate == "none":
        return False
    return isolate == "modal" or outgrown(model.poles.imag, mode, wi)


def sweep(system: LinearSystem, omega_i, omega0, *, duration: float, dt: float, force, output,
          windows="auto", method: str = "half-power", refine: bool = True, n_refine: int = 401,
          bin: str = "exact", isolate: str = "auto", on_error: str = "warn",
          progress: bool | None = None) -> SweepResult:
    """Q_eff as a function of the decay exponent over a grid of drive frequencies.

    Parameters
    ----------
    system : LinearSystem
        The structure (at most 400 DOFs, no rigid-body modes).
    omega_i : array_like, shape (n_i,)
        Decay exponents [rad/s] (the paper: 0 to 10 in steps of 0.2).
    omega0 : array_like, shape (n_0,)
        Increasing drive frequencies [rad/s] (the paper: 10 to 200 in steps of 0.1).
    duration : float
        Record length T [s], a whole number of steps (the paper: 20 s).
    dt : float
        Sampling interval [s] (the paper: 1e-4 s).
    force, output : str, float, Location or array_like
        Where the unit force acts and where the displacement is read:
        ``"tip"``, a DOF label, a position along a beam [m], or a vector (see
        :func:`exponential_model`).
    windows : "auto", None or sequence of (float, float)
        omega0 windows in which one Q_eff each is measured [rad/s]: ``"auto"``
        splits the grid half-way between the damped frequencies of the modes
        inside it (one window per mode, as Figs. 2-4 and 2-5); ``None`` takes
        the whole grid as one window.
    method : {"half-power", "parametric"}
        Q_eff estimator (:mod:`febeam.qeff`).
    refine : bool
        Re-evaluate each curve on ``n_refine`` points between the coarse samples
        that bracket its half-power band (the closed form makes this cheap), so
        that Q_eff is not limited by the omega0 step.  False: read Q_eff off
        the omega0 grid as given (as the paper did).
    n_refine : int
        Points of the fine grid.
    bin : {"exact", "nearest"}
        DTFT at omega0 itself or at the nearest FFT bin (the paper's FFT reading).
    isolate : {"auto", "modal", "none"}
        Isolation of each window's mode before its Q_eff is read.  A mode j
        with ``omega_i*_j < omega_i`` grows in z as
        ``e^{(omega_i - omega_i*_j) t}``, and its free oscillation, not the
        window's resonance, then dominates the curve.  ``"modal"``: every
        window's curve is that of its own mode alone (a modal filter: the
        mode's conjugate pair of poles and residues,
        :meth:`ExponentialModel.mode`, exact in simulation, where a
        measurement would band-pass x); ``"auto"``: only where another mode
        grows in z faster than the window's (``omega_i*_j`` below both the
        window mode's and omega_i); ``"none"``: every curve from the whole
        response (as the paper).  ``response`` is always the whole response.
    on_error : {"warn", "raise"}
        A curve whose Q_eff cannot be measured (band edge off the grid, ...):
        warn and record the message in ``errors`` (Q_eff nan), or raise.
    progress : bool, optional
        Show a progress bar (default: when stderr is a terminal).

    Returns
    -------
    SweepResult

    Notes
    -----
    Each curve is :math:`\\beta(\\omega_0) = |Z(\\omega_0)| / F_0` (eq. 3-3) of the
    sampled record of :math:`z = e^{\\omega_i t} x` (eq. 2-9), evaluated in
    closed form by :func:`drive_response`.

    Every Q_eff is checked against the bound of a sweep's records,
    :func:`febeam.frequency.theory.record_limit` (``kind="sweep"``,
    :math:`\\omega_d T / 6.953`): near omega_i* (and up to 9.4 % above the
    bound, just above omega_i*) the curve is record-limited, and those
    estimates carry ``resolved=False`` with a
    :class:`~febeam.frequency.qeff.RecordLimitWarning`.
    """
    _checks.one_of("method", method, QEFF_METHODS, AnalysisError)
    _checks.one_of("on_error", on_error, ("warn", "raise"), AnalysisError)
    _checks.one_of("isolate", isolate, ISOLATE, AnalysisError)
    n_refine = _checks.count("n_refine", n_refine, 11, AnalysisError)
    wi_grid = _omega_grid("omega_i", omega_i)
    w0 = _omega_grid("omega0", omega0, minimum=0.0)
    if w0.size < 3 or np.any(np.diff(w0) <= 0):
        raise AnalysisError("omega0 must be a strictly increasing grid of at least 3 frequencies [rad/s]")
    duration, dt, n = _record(duration, dt)
    model = exponential_model(system, force, output, omega_max=REDUCED_CUTOFF * float(w0.max()))
    budget.require_memory("omega_i x omega0", f"{wi_grid.size} x {w0.size}",
                          16 * (wi_grid.size * w0.size + 4 * w0.size * model.lam.size), "the complex responses")
    budget.announce(f"Q_eff sweep of {wi_grid.size} x {w0.size} drives",
                    wi_grid.size * (SECONDS_PER_CURVE + SECONDS_PER_TERM * (w0.size + 2 * n_refine) * model.lam.size))
    wins, mode_ids, pls = _windows(model, w0, windows)
    alone = {m: model.mode(m) for m in mode_ids if m is not None}
    responses, results, errors, isolated = [], [], [], []
    for wi in track(wi_grid, desc="Q_eff sweep", show=progress):
        resp = drive_response(model, float(wi), w0, duration=duration, dt=dt, bin=bin)
        responses.append(resp)
        row, iso = [], []
        for win, mode in zip(wins, mode_ids):
            own = _isolates(model, mode, float(wi), isolate)
            iso.append(own)
            used = alone[mode] if own else model
            curve = drive_response(used, float(wi), w0, duration=duration, dt=dt, bin=bin) if own else resp
            try:
                row.append(_window_qeff(used, float(wi), w0, curve, win, duration=duration, dt=dt, n=n, method=method,
                                        refine=refine, n_refine=n_refine, bin=bin))
            except AnalysisError as exc:
                if on_error == "raise":
                    raise
                msg = f"omega_i = {wi:g} rad/s, mode {mode}: {exc}"
                warnings.warn(msg, RuntimeWarning, stacklevel=2)
                errors.append(msg)
                row.append(None)
        results.append(tuple(row))
        isolated.append(tuple(iso))
    response = np.array(responses)
    response.setflags(write=False)
    wi_grid.setflags(write=False)
    w0.setflags(write=False)
    return SweepResult(wi_grid, w0, response, wins, mode_ids, pls, tuple(results), tuple(errors), duration, dt,
                       method, bool(refine), bin, model.force_dof, model.output_dof, system.name,
                       isolated=tuple(isolated))


@dataclass(frozen=True, eq=False)
class RecordSweepResult:
    """Q_eff against the record length at fixed decay exponents.

    Attributes
    ----------
    durations : ndarray, shape (n_T,)
        Record lengths T [s].
    omega_i : ndarray, shape (n_i,)
        Decay exponents [rad/s].
    sweeps : tuple of SweepResult, length n_T
        The sweep at each record length.
    """

    durations: np.ndarray
    omega_i: np.ndarray
    sweeps: tuple

    @property
    def q_eff(self) -> np.ndarray:
        """Q_eff, shape (n_T, n_i, n_windows)."""
        return np.array([s.q_eff for s in self.sweeps])

    @property
    def omega_peak(self) -> np.ndarray:
        """Peak frequencies [rad/s], shape (n_T, n_i, n_windows)."""
        return np.array([s.omega_peak for s in self.sweeps])

    def __repr__(self) -> str:
        return (f"RecordSweepResult(T={self.durations.min():g}..{self.durations.max():g} s ({self.durations.size}), "
                f"omega_i={list(np.round(self.omega_i, 6))} rad/s)")


def record_length_sweep(system: LinearSystem, omega_i, durations, omega0, *, dt: float, force, output,
                        progress: bool | None = None, **kwargs) -> RecordSweepResult:
    """Q_eff as a function of the record length T (Fig. 2-7).

    Parameters
    ----------
    system : LinearSystem
        The structure.
    omega_i : float or array_like, shape (n_i,)
        Decay exponents [rad/s], typically the optimal omega_i*.
    durations : array_like, shape (n_T,)
        Record lengths [s] (the paper: 10 to 100 s), each a whole number of steps.
    omega0 : array_like, shape (n_0,)
        Drive frequencies [rad/s].
    dt : float
        Sampling interval [s].
    force, output
        As in :func:`sweep`.
    progress : bool, optional
        Progress bar over the record lengths.
    **kwargs
        Passed to :func:`sweep` (``windows``, ``method``, ``refine``, ...).

    Returns
    -------
    RecordSweepResult
    """
    Ts = np.atleast_1d(np.asarray(durations, dtype=float))
    if Ts.ndim != 1 or Ts.size == 0:
        raise AnalysisError(f"durations must be a non-empty 1-D array of record lengths [s], got {durations!r}")
    wi = _omega_grid("omega_i", omega_i)
    sweeps = tuple(sweep(system, wi, omega0, duration=float(T), dt=dt, force=force, output=output,
                         progress=False, **kwargs)
                   for T in track(Ts, desc="record-length sweep", show=progress))
    Ts.setflags(write=False)
    return RecordSweepResult(Ts, wi, sweeps)


def grid(start: float, stop: float, step: float, *, name: str = "grid") -> np.ndarray:
    """``start, start + step, ..., stop`` inclusive (rounded to the step) [rad/s].

    Parameters
    ----------
    start, stop : float
        First and last values.
    step : float
        Spacing, > 0.
    name : str
        The grid's name in the caller's interface, for the error messages.

    Returns
    -------
    ndarray
    """
    start = _checks.finite("start", start, AnalysisError)
    stop = _checks.finite("stop", stop, AnalysisError)
    step = _checks.positive("step", step, AnalysisError)
    if stop < start:
        raise AnalysisError(f"stop must be >= start, got start={start:g}, stop={stop:g}")
    count = math.floor((stop - start) / step + 1e-9) + 1
    budget.require_memory(name, f"{start:g}:{stop:g}:{step:g}", 8 * count, f"{count:.3g} grid points")
    return start + step * np.arange(int(count))
