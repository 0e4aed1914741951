"""Exact integration by modal superposition (no time-discretisation error).

The system is written in first-order modal coordinates
:math:`\\dot\\eta_j = \\lambda_j \\eta_j + c_j^T f(t)` — from the undamped modes
when damping is proportional (Rayleigh, modal or none), from the complex
(state-space) modes otherwise — and every coordinate is advanced by its exact
discrete-time solution,

.. math:: \\eta_{n+1} = e^{\\lambda h}\\eta_n + \\int_0^h e^{\\lambda(h-u)} c^T f(t_n + u)\\,du .

The integral is evaluated

* in closed form when the load signal has one (sums of ``A e^{s t}`` on
  windows, :mod:`febeam.signals`): :math:`A e^{s t_n} e^{\\lambda h} h\\,\\varphi_1((s-\\lambda)h)`,
  with windows that start or stop inside a step integrated over the part
  inside — exact at any step;
* under a first-order hold of the samples otherwise:
  :math:`h[(\\varphi_1 - \\varphi_2) g_n + \\varphi_2 g_{n+1}]`, :math:`z = \\lambda h` —
  exact to round-off for piecewise-linear loads.

The recurrence is taken over the steps that carry a load only; before and after them the motion
is free, :math:`\\eta(t) = e^{\\lambda(t - t_e)}\\eta(t_e)`, evaluated in closed form at the
returned samples.  Under the load, with a few outputs, the outputs themselves are formed block by
block of steps as matrix products (:mod:`febeam.numerics.block_response`: the initial state of each
block times the powers :math:`e^{\\lambda h k}`, and the block's inputs times the outputs' own
impulse responses); with many outputs (the full fields) each coordinate is stepped by
``scipy.signal.lfilter`` and the histories are multiplied by the output rows.  Both give the same
samples to round-off (``ExactModal(kernel=...)``).  The loads are sampled from their description
a chunk at a time, so that memory is that of the returned outputs plus a fixed working set.
Modes left out (by count, maximum frequency or a frequency band) are represented by a static
(residual-flexibility) correction of the displacement,
:math:`(K^{-1} - \\sum_{kept} \\phi_j\\phi_j^T/\\omega_j^2) f(t)`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .. import _checks
from ..errors import AnalysisError
from ..modal.modes import ModalResult
from ..modal.modes import modes as compute_modes
from ..progress import Progress
from ..excitation.signals import phi1, phi2
from ..modal.state_space import complex_modes
from ..model.system import LinearSystem
from ..numerics.block_response import BlockInputs, block_length, forced_outputs
from ..numerics.exponential import exp_on_grid
from ..numerics.timegrid import UniformGrid
from ..threads import blas_threads
from .base import Integrator, Problem, Solution, Timer

HOLDS = ("auto", "foh")
KERNELS = ("auto", "block", "recurrence")  # how the forced span is stepped (ExactModal.kernel)
STATE_SPACE_LIMIT = 1500  # DOFs up to which the complex-mode (dense) path is allowed
DEFAULT_ALL_MODES = 400  # systems up to this size keep every mode by default
DEFAULT_CUTOFF = 200.0  # otherwise keep modes up to this multiple of the highest load frequency
# (the static correction leaves an error ~ (omega_load / omega_cut)^2 of the truncated modes' static share:
# ~1e-9 of the peak on the paper's aluminium beam)


@dataclass(frozen=True, eq=False)
class FirstOrderModes:
    """First-order modal form of a system.

    Attributes
    ----------
    lam : ndarray, complex, shape (m,)
        Eigenvalues lambda_j [1/s] of the coordinates.
    weight : ndarray, shape (m,)
        2 for a coordinate standing for a complex-conjugate pair (the
        physical value is ``2 Re``), 1 for a real one.
    Xo : ndarray, complex, shape (n_dof, m)
        Displacement of each coordinate (velocity ``lam Xo``, acceleration
        ``lam^2 Xo`` plus the feedthrough).
    Cin : ndarray, complex, shape (m, n_dof)
        Input rows: ``d eta / dt = lam eta + Cin f``.
    x_from_state : callable
        Maps physical ``(x0, v0)`` to the initial coordinates.
    feed : callable
        ``feed(B)``: the direct acceleration term ``D B`` (D = Phi Phi^T or M^{-1}).
    static : callable or None
        ``static(B)``: residual flexibility times B for truncated modes.
    n_modes : int
        Number of structural modes represented.
    kind : str
        ``"proportional"`` or ``"state-space"``.
    omega_kept : float
        Highest natural frequency kept [rad/s].
    feed_v : callable or None
        ``feed_v(B)``: the direct velocity term ``sum_kept x_k c_k^T B`` where it
        does not vanish (kept poles of a general C without all their partners);
        it also enters the acceleration through the load's derivative.
    """

    lam: np.ndarray
    weight: np.ndarray
    Xo: np.ndarray
    Cin: np.ndarray
    x_from_state: object
    feed: object
    static: object
    n_modes: int
    kind: str
    omega_kept: float
    feed_v: object = None


def _select_modes(system: LinearSystem, n_modes: int | None, omega_max: float | None, load_omega: float | None,
                  band: tuple[float, float] | None = None, given: ModalResult | None = None):
    """The kept modes and the 0-based elastic mode number of each (-1 for a rigid-body mode)."""
    if band is None:
        res = _lowest_modes(system, n_modes, omega_max, load_omega, given)
        return res, np.arange(res.n_modes) - res.n_rigid
    lo, hi = band
    res = _lowest_modes(system, None, hi, load_omega, given)
    numbers = np.arange(res.n_modes) - res.n_rigid
    keep = np.flatnonzero((res.omega >= lo) & (res.omega <= hi))
    if keep.size == 0:
        raise AnalysisError(f"band = ({lo:g}, {hi:g}) rad/s holds no natural frequency of {system.name!r} "
                            f"(lowest {res.omega[0]:.6g}, highest found {res.omega[-1]:.6g} rad/s)")
    return _take(res, keep), numbers[keep]


def _solve_modes(system: LinearSystem, n: int, given: ModalResult | None, method: str = "auto"):
    """The ``n`` lowest modes: the first ``n`` of ``given`` when it holds them, else solved."""
    if given is None:
        return compute_modes(system, n, method=method)
    if given.n_modes < n:
        raise AnalysisError(f"modes holds {given.n_modes} modes of {system.name!r} (up to {given.omega[-1]:.6g} "
                            f"rad/s) but the integrator keeps {n}; pass more modes, or fewer with n_modes/omega_max")
    return given if given.n_modes == n else _take(given, np.arange(n))


def _small_lumped(system: LinearSystem) -> bool:
    """Systems that keep every mode by default (dense solve)."""
    return system.n_dof <= DEFAULT_ALL_MODES and system.mesh is None


def _mode_limit(system: LinearSystem) -> int:
    """Most modes the iterative beam solver can return (every mode of other systems)."""
    return system.n_dof - 3 if system.mesh is not None else system.n_dof


def _solve_up_to(system: LinearSystem, omega_max: float) -> ModalResult:
    """The lowest modes up to the first one above ``omega_max`` [rad/s] (or as many as there are)."""
    limit = _mode_limit(system)
    n = min(12, limit)
    while True:
        res = compute_modes(system, n)
        if res.omega[-1] > omega_max or n >= limit:
            return res
        n = min(2 * n, limit)


def _lowest_modes(system: LinearSystem, n_modes: int | None, omega_max: float | None, load_omega: float | None,
                  given: ModalResult | None = None):
    n_dof = system.n_dof
    if n_modes is not None:
        return _solve_modes(system, min(n_modes, n_dof), given)
    if omega_max is None:
        if _small_lumped(system):
            return _solve_modes(system, n_dof, given, method="dense")
        omega_max = max(DEFAULT_CUTOFF * (load_omega or 0.0), 1.0)
    if given is None:
        res = _solve_up_to(system, omega_max)
    elif given.omega[-1] > omega_max or given.n_modes >= _mode_limit(system):
        res = given
    else:
        raise AnalysisError(f"modes holds {given.n_modes} modes of {system.name!r} up to {given.omega[-1]:.6g} "
                            f"rad/s, short of the cutoff {omega_max:.6g} rad/s of the kept modes; pass more "
                            "modes (see modal_basis) or set n_modes/omega_max")
    keep = max(int(np.searchsorted(res.omega, omega_max, side="right")), 1)
    return res if keep == res.n_modes else _take(res, np.arange(keep))


def modal_basis(system: LinearSystem, load_omega: float) -> ModalResult:
    """The undamped modes :class:`ExactModal` selects from by default, solved once.

    Pass the result as ``ExactModal(modes=...)`` to simulate several loads of
    the system without solving the eigenproblem again.

    Parameters
    ----------
    system : LinearSystem
        The system.
    load_omega : float
        Highest angular frequency of the loads [rad/s] (``Signal.omega_max``).

    Returns
    -------
    ModalResult
        Every mode of a lumped system of up to 400 DOFs; otherwise the
        lowest modes up to and including the first one above the default
        cutoff of 200 times ``load_omega``.
    """
    load_omega = _checks.non_negative("load_omega", load_omega, AnalysisError)
    if _small_lumped(system):
        return compute_modes(system, system.n_dof, method="dense")
    return _solve_up_to(system, max(DEFAULT_CUTOFF * load_omega, 1.0))


def _take(res, idx: np.ndarray):
    """The modes ``idx`` (increasing indices) of a ModalResult."""
    from dataclasses import replace

    return replace(res, omega=res.omega[idx], shapes=res.shapes[:, idx], participation=res.participation[idx],
                   effective_mass=res.effective_mass[idx], n_rigid=int(np.count_nonzero(idx < res.n_rigid)))


def _static_solver(system: LinearSystem):
    """``b -> K^{-1} b``: the beam's well-conditioned solver while K is the mesh's own, else a factorisation of K."""
    from ..modal.beam_flexibility import BeamFlexibility, accepts

    if accepts(system):
        flex = BeamFlexibility(system)
        if flex.rigid.shape[1]:
            return None
        return flex.solve
    from .base import factorize

    return factorize(system.K)


def proportional_modes(system: LinearSystem, n_modes=None, omega_max=None, load_omega=None,
                       static_correction=True, band=None, modes=None) -> FirstOrderModes:
    """First-order modal form from the undamped modes (classical damping); ``modes``: precomputed ones to select from."""
    res, numbers = _select_modes(system, n_modes, omega_max, load_omega, band, modes)
    w = res.omega
    Phi = res.shapes
    z = system.damping_ratios(w, numbers)
    lam, weight, cols, cin = [], [], [], []
    pairs = []  # (index into lam of a, index of b or None, mode)
    for j in range(len(w)):
        a = -z[j] * w[j]
        if z[j] < 1:
            wd = w[j] * math.sqrt(1 - z[j] ** 2)
            la, lb = complex(a, wd), complex(a, -wd)
            if abs(la - lb) <= 1e-10 * max(abs(la), 1e-300) or (w[j] == 0):
                raise AnalysisError(
                    f"mode {j + 1} (omega = {w[j]:.4g} rad/s, zeta = {z[j]:.4g}) is an undamped rigid-body or "
                    "critically damped mode, which the exact modal integrator does not represent; "
                    "use method='newmark' (or add a little damping)"
                )
            lam.append(la)
            weight.append(2.0)
            cols.append(Phi[:, j])
            cin.append(Phi[:, j] / (la - lb))
            pairs.append((len(lam) - 1, None, j, la, lb))
        else:
            r = w[j] * math.sqrt(z[j] ** 2 - 1)
            la, lb = complex(a + r), complex(a - r)
            if abs(la - lb) <= 1e-10 * max(abs(la), abs(lb)):
                raise AnalysisError(f"mode {j + 1} is critically damped (zeta = {z[j]:.6g}); use method='newmark'")
            for l1, l2 in ((la, lb), (lb, la)):
                lam.append(l1)
                weight.append(1.0)
                cols.append(Phi[:, j])
                cin.append(Phi[:, j] / (l1 - l2))
            pairs.append((len(lam) - 2, len(lam) - 1, j, la, lb))
    lam = np.array(lam, dtype=complex)
    Xo = np.array(cols, dtype=complex).T
    Cin = np.array(cin, dtype=complex)
    M = system.M

    def x_from_state(x0, v0):
        q0 = Phi.T @ (M @ x0)
        qd0 = Phi.T @ (M @ v0)
        eta = np.zeros(len(lam), dtype=complex)
        for ia, ib, j, la, lb in pairs:
            eta[ia] = (qd0[j] - lb * q0[j]) / (la - lb)
            if ib is not None:
                eta[ib] = (qd0[j] - la * q0[j]) / (lb - la)
        return eta

    def feed(B):
        return Phi @ (Phi.T @ B)

    static = None
    truncated = res.n_modes < system.n_dof
    if static_correction and truncated:
        solver = _static_solver(system)
        if solver is None:
            raise AnalysisError("a static correction needs a system without rigid-body modes; "
                                "pass static_correction=False")
        wk = w

        def static(B):
            cols_ = [solver(B[:, l]) for l in range(B.shape[1])]
            S = np.column_stack(cols_) if cols_ else np.zeros_like(B)
            return S - Phi @ ((Phi.T @ B) / (wk**2)[:, None])

    return FirstOrderModes(lam, np.array(weight), Xo, Cin, x_from_state, feed, static, res.n_modes,
                           "proportional", float(w[-1]))


def state_space_modes(system: LinearSystem) -> FirstOrderModes:
    """First-order modal form from every complex mode of the state-space matrix (any C; dense)."""
    n = system.n_dof
    if n > STATE_SPACE_LIMIT:
        raise AnalysisError(f"the complex-mode path is dense; the system has {n} DOFs (at most "
                            f"{STATE_SPACE_LIMIT}); keep the lowest modes (reduced_state_space_modes) or use "
                            "a proportional damping model or method='newmark'")
    cm = complex_modes(system)
    cm.require_complete("use method='newmark'")
    Minv = np.linalg.inv(system.dense("M"))
    lam = cm.s
    scale = max(np.abs(lam).max(), 1.0)
    tol = 1e-10 * scale
    pos = lam.imag > tol
    real = np.abs(lam.imag) <= tol
    keep = pos | real
    weight = np.where(pos[keep], 2.0, 1.0)
    Xo = cm.shapes[:, keep]
    Cin = cm.input_rows[keep]
    lam_k = lam[keep]
    Dx, Dv = cm.displacement_rows[keep], cm.velocity_rows[keep]

    def x_from_state(x0, v0):
        return Dx @ x0 + Dv @ v0

    def feed(B):
        return Minv @ B

    return FirstOrderModes(lam_k, weight, Xo, Cin, x_from_state, feed, None, n, "state-space",
                           float(np.abs(lam).max()))


def _lowest_poles(system: LinearSystem, n_modes: int | None, omega_max: float):
    """The lowest complex modes and the indices of those kept: ``n_modes``, else those with |s| <= ``omega_max``."""
    from ..modal.poles import STATE_SPACE_DENSE_LIMIT, poles

    if system.n_dof <= STATE_SPACE_DENSE_LIMIT:
        res = poles(system, method="state-space")  # one dense solve gives every pole
        n = res.n_modes
    else:
        limit = system.n_dof - 1  # the sparse solver returns at most 2 n_dof - 2 poles
        n = min(n_modes or 12, limit)
        while True:
            res = poles(system, n, method="state-space")
            if n_modes is not None or res.omega_n[-1] > omega_max or n >= limit:
                break
            n = min(2 * n, limit)
    if n_modes is not None:
        return res, np.arange(min(n_modes, res.n_modes))
    keep = np.flatnonzero(res.omega_n <= omega_max)
    return res, keep if keep.size else np.argmin(res.omega_n)[None]


def reduced_state_space_modes(system: LinearSystem, n_modes: int | None = None, omega_max: float | None = None,
                              load_omega: float | None = None, static_correction: bool = True) -> FirstOrderModes:
    """First-order modal form from the lowest complex modes (any symmetric C), plus a static correction.

    Parameters
    ----------
    system : LinearSystem
        A system with a general (non-proportional) symmetric damping matrix C.
    n_modes : int, optional
        Number of lowest modes kept (one per conjugate pair, or the slower
        real pole of an overdamped mode).
    omega_max : float, optional
        Keep the modes with ``|s| <= omega_max`` [rad/s] (default: 200 times
        ``load_omega``).
    load_omega : float, optional
        Highest load frequency [rad/s].
    static_correction : bool
        Add the residual flexibility of the left-out poles to the displacement.

    Returns
    -------
    FirstOrderModes
        ``kind == "state-space (reduced)"``.

    Notes
    -----
    For symmetric M, C, K the left eigenvectors of the quadratic problem are the right ones, so
    with :math:`a_k = x_k^T (2 s_k M + C) x_k` every kept pole gives the coordinate
    :math:`\\dot\\eta_k = s_k\\eta_k + x_k^T f / a_k`, :math:`x = \\sum_k x_k \\eta_k`, started at
    :math:`\\eta_k(0) = x_k^T[(s_k M + C) x_0 + M v_0] / a_k`.  From
    :math:`(s^2 M + s C + K)^{-1} = \\sum_{all} x_k x_k^T / (a_k (s - s_k))` at :math:`s = 0`,
    the left-out poles' share of the static flexibility is
    :math:`R = K^{-1} + \\sum_{kept} x_k x_k^T / (a_k s_k)` (sums over both poles of a pair),
    and the displacement gets :math:`R f(t)`.
    """
    from ..model.system import _is_symmetric

    C = system.damping_matrix()
    if not _is_symmetric(C):
        raise AnalysisError(f"the reduced complex-mode path needs a symmetric damping matrix; {system.name!r} has an "
                            "unsymmetric C: use method='newmark'")
    if omega_max is None:
        omega_max = max(DEFAULT_CUTOFF * (load_omega or 0.0), 1.0)
    res, keep = _lowest_poles(system, n_modes, omega_max)
    lam = res.s[keep]
    X = np.array(res.shapes[:, keep], dtype=complex)
    M = system.M
    a = np.einsum("ik,ik->k", X, 2.0 * lam * (M @ X) + C @ X)
    if np.any(np.abs(a) == 0):
        raise AnalysisError(f"a complex mode of {system.name!r} is defective (critically damped); use method='newmark'")
    Cin = X.T / a[:, None]
    real = np.abs(lam.imag) <= 1e-10 * max(np.abs(lam).max(), 1.0)
    weight = np.where(real, 1.0, 2.0)
    lam = np.where(real, lam.real, lam)

    def x_from_state(x0, v0):
        return Cin @ (C @ x0 + M @ v0) + lam * (Cin @ (M @ x0))

    def pair_sum(D, B):
        """sum over every kept pole of x_k D_k (c_k^T B), both poles of a pair: 2 Re for a pair."""
        return np.real((X * (weight * D)) @ (Cin @ B))

    def feed(B):
        return pair_sum(lam, B)

    def feed_v(B):
        return pair_sum(1.0, B)

    static = None
    if static_correction:
        solver = _static_solver(system)
        if solver is None:
            raise AnalysisError("a static correction needs a system without rigid-body modes; "
                                "pass static_correction=False")

        def static(B):
            S = np.column_stack([solver(B[:, l]) for l in range(B.shape[1])])
            return S + pair_sum(1.0 / lam, B)

    return FirstOrderModes(lam.astype(complex), weight, X, Cin, x_from_state, feed, static, len(keep),
                           "state-space (reduced)", float(np.abs(lam).max()), feed_v)


@dataclass(frozen=True)
class ExactModal(Integrator):
    r"""Exact modal superposition (see the module docstring).

    Parameters
    ----------
    n_modes : int, optional
        Number of lowest modes kept.
    omega_max : float, optional
        Keep the modes with natural frequency <= omega_max [rad/s].
        Default (neither given): every mode for lumped systems up to 400
        DOFs; for beams and larger systems the modes up to 200 times the
        highest load frequency (Nyquist for sampled loads), from the
        well-conditioned beam eigensolver, plus the static correction.  (A
        dense eigensolution of a fine beam mesh loses accuracy like
        ``eps (omega_max / omega_1)^2``, about 1e-7 at 40 elements.)
        With a general (non-proportional) C, ``n_modes`` or ``omega_max``
        keep the lowest complex modes (by ``|s|``) and the static correction
        stands for the others; by default every complex mode is kept (dense)
        up to 1500 DOFs and the modes up to 200 times the highest load
        frequency beyond.
    band : (float, float), optional
        Keep the modes with ``band[0] <= omega <= band[1]`` [rad/s]
        (0 <= band[0] < band[1]); exclusive of ``n_modes`` and ``omega_max``.
        The modes below the band are left out as well as those above it:
        the static correction then stands for both (exact for modes the
        load does not excite; a quasi-static approximation for excited ones).
    static_correction : bool
        Add the residual flexibility of the truncated modes to the displacement.
    modes : ModalResult, optional
        Undamped modes of the system, already solved (e.g. by
        :func:`modal_basis`), from which the modes are selected as above
        instead of solving the eigenproblem again; they must reach the
        selection's cutoff.  Proportional damping only.
    hold : {"auto", "foh"}
        ``"auto"``: closed form for signals that have one, first-order hold
        of the samples otherwise; ``"foh"``: first-order hold for every load.
    decimate : int
        Return the outputs at every ``decimate``-th sample of the grid only
        (``t[::decimate]``), as exact as the others: the recurrence still steps
        at the grid's dt and the free motion is evaluated in closed form at the
        returned samples.  The outputs' memory shrinks by the same factor.
    kernel : {"auto", "block", "recurrence"}
        How the steps under the load are taken (the results agree to round-off):
        ``"block"`` forms the outputs as matrix products over blocks of steps
        (:mod:`febeam.numerics.block_response`; fast for a few outputs),
        ``"recurrence"`` steps every coordinate and sums them into the outputs
        (fast for many outputs or the full fields); ``"auto"`` takes the cheaper.
        A decimation above 4096 always takes the recurrence (the blocks would
        be as long as the decimation).

    Notes
    -----
    With kept modes :math:`\mathcal{K}` the displacement is
    :math:`x = \sum_{j\in\mathcal{K}} \phi_j q_j(t) + (K^{-1} - \sum_{j\in\mathcal{K}}
    \phi_j\phi_j^T/\omega_j^2) f(t)`, whatever modes (low, high or both) are left out.
    """

    n_modes: int | None = None
    omega_max: float | None = None
    static_correction: bool = True
    hold: str = "auto"
    band: tuple[float, float] | None = None
    modes: ModalResult | None = None
    decimate: int = 1
    kernel: str = "auto"
    name = "exact"

    def __post_init__(self) -> None:
        if self.n_modes is not None:
            _checks.count("n_modes", self.n_modes, 1, AnalysisError)
        if self.omega_max is not None:
            _checks.positive("omega_max", self.omega_max, AnalysisError)
        _checks.one_of("hold", self.hold, HOLDS, AnalysisError)
        _checks.count("decimate", self.decimate, 1, AnalysisError)
        _checks.one_of("kernel", self.kernel, KERNELS, AnalysisError)
        if self.band is not None:
            try:
                lo, hi = self.band
            except (TypeError, ValueError):
                raise AnalysisError(f"band must be a pair (omega_lo, omega_hi) [rad/s], got {self.band!r}") from None
            lo = _checks.non_negative("band[0]", lo, AnalysisError)
            hi = _checks.positive("band[1]", hi, AnalysisError)
            if not lo < hi:
                raise AnalysisError(f"band must satisfy band[0] < band[1], got {self.band!r}")
            if self.n_modes is not None or self.omega_max is not None:
                raise AnalysisError("give band or n_modes/omega_max, not both "
                                    f"(band={self.band!r}, n_modes={self.n_modes!r}, omega_max={self.omega_max!r})")
            object.__setattr__(self, "band", (lo, hi))
        if self.modes is not None and not isinstance(self.modes, ModalResult):
            raise AnalysisError(f"modes must be a ModalResult (febeam.modes), got {type(self.modes).__name__}")

    def parameters(self) -> dict:
        """The integrator's settings (precomputed modes as their count)."""
        out = super().parameters()
        out["modes"] = None if self.modes is None else self.modes.n_modes
        return out

    def first_order_modes(self, problem: Problem) -> FirstOrderModes:
        """The modal form this integrator uses for ``problem``."""
        system = problem.system
        proportional = system.C is None or system.damping is not None
        freqs = [s.omega_max for s in problem.signals]
        load_omega = None if any(f is None for f in freqs) else max(freqs, default=0.0)
        if load_omega is None:
            load_omega = math.pi / problem.dt  # Nyquist of the sampled loads
        if proportional:
            if self.modes is not None and (self.modes.n_modes and self.modes.shapes.shape[0] != system.n_dof):
                raise AnalysisError(f"modes has shapes of {self.modes.shapes.shape[0]} DOFs; {system.name!r} has "
                                    f"{system.n_dof}")
            return proportional_modes(system, self.n_modes, self.omega_max, load_omega, self.static_correction,
                                      self.band, self.modes)
        if self.modes is not None:
            raise AnalysisError("modes (precomputed undamped modes) needs proportional damping; this system has a "
                                "general C and keeps every complex mode")
        if self.band is not None:
            raise AnalysisError("band needs proportional damping; this system has a general C (keep the lowest "
                                "complex modes with n_modes or omega_max)")
        if self.n_modes is None and self.omega_max is None and system.n_dof <= STATE_SPACE_LIMIT:
            return state_space_modes(system)
        return reduced_state_space_modes(system, self.n_modes, self.omega_max, load_omega, self.static_correction)

    def solve(self, problem: Problem) -> Solution:
        with Timer() as timer:
            fm = self.first_order_modes(problem)
            sol = _run(fm, problem, self.hold, self.decimate, self.kernel)
        counters = dict(sol.counters)
        counters["wall_time"] = timer.elapsed
        return Solution(sol.Y, sol.X, sol.V, sol.A, counters)


def _kernel(lam, s, tau) -> np.ndarray:
    """:math:`\\int_0^\\tau e^{\\lambda(\\tau-u)} e^{s u} du = \\tau e^{\\lambda\\tau}\\varphi_1((s-\\lambda)\\tau)`, overflow-free.

    ``lam``, ``s`` and ``tau`` broadcast; written as :math:`\\tau e^{s\\tau}\\varphi_1((\\lambda-s)\\tau)`
    where Re(s - lambda) > 0 (a heavily damped mode under a slow load).
    """
    lam, s, tau = np.broadcast_arrays(np.asarray(lam, dtype=complex), np.asarray(s, dtype=complex),
                                      np.asarray(tau, dtype=float))
    d = s - lam
    grow = d.real > 0
    keep = ~grow
    out = np.empty(d.shape, dtype=complex)
    out[keep] = tau[keep] * np.exp(lam[keep] * tau[keep]) * phi1(d[keep] * tau[keep])
    out[grow] = tau[grow] * np.exp(s[grow] * tau[grow]) * phi1(-d[grow] * tau[grow])
    return out


@dataclass(frozen=True, eq=False)
class _Window:
    """The steps ``k0 <= k < k1`` touched by one window of a closed-form load.

    Only the first and the last of them can be partial (the window starts or stops inside
    the step); every other one is a full step ``A e^{s t_n} e^{\\lambda h} h \\varphi_1((s-\\lambda)h)``.
    """

    load: int
    k0: int
    k1: int
    full: tuple[int, int]  # the full steps [a, b)
    partial: tuple[int, ...]  # the partial steps
    lo: float  # the window clipped to the grid [s]
    hi: float
    amp: np.ndarray  # (n_terms,) complex amplitudes of the real signal (conjugates included)
    s: np.ndarray  # (n_terms,)


def _count_before(problem: Problem, x: float, side: str) -> int:
    """``searchsorted(t[:-1], x, side)``: the step starts ``t_k`` (k < n_t - 1) below ``x`` (or at it: ``"right"``)."""
    if isinstance(problem.t, UniformGrid):
        return problem.t.count_before(x, side, 0, problem.n_t - 1)
    return int(np.searchsorted(problem.t[:-1], x, side=side))


def _t(problem: Problem, k: int) -> float:
    """Time [s] of sample ``k`` of the grid (negative: from the end)."""
    return float(problem.t[k])


def _windows(problem: Problem, hold: str) -> tuple[list[_Window], list[int]]:
    """Closed-form windows of every load, and the indices of loads taken under first-order hold."""
    n_steps = problem.n_t - 1
    t_first, t_last = _t(problem, 0), _t(problem, -1)
    out, foh = [], []
    for l, sig in enumerate(problem.signals):
        pieces = sig.pieces if hold == "auto" else None
        if pieces is None:
            foh.append(l)
            continue
        for pc in pieces:
            lo = max(pc.start, t_first)
            hi = min(pc.stop, t_last)
            if not hi > lo:
                continue
            k0 = max(_count_before(problem, lo, "right") - 1, 0)
            k1 = min(_count_before(problem, hi, "left"), n_steps)  # steps that start before hi
            if k1 <= k0:
                continue
            partial = tuple(k for k in sorted({k0, k1 - 1}) if _t(problem, k) < lo or _t(problem, k + 1) > hi)
            a = k0 + 1 if k0 in partial else k0
            b = k1 - 1 if (k1 - 1) in partial and k1 - 1 >= a else k1
            # The load is Re(sum A e^{st}) = sum (A e^{st} + conj(A) e^{conj(s) t}) / 2.
            s_ = np.concatenate([pc.s, pc.s.conj()])
            amp = np.concatenate([pc.amp, pc.amp.conj()]) / 2
            out.append(_Window(l, k0, k1, (a, max(a, b)), partial, float(lo), float(hi), amp, s_))
    return out, foh


SCAN_CHUNK = 1 << 18  # samples of a sampled load inspected at a time for its span


def _sampled_span(problem: Problem, foh: list[int]) -> tuple[int, int] | None:
    """First and last sample at which a first-order-hold load is nonzero (None: none), in chunks."""
    if problem.G is not None:
        nz = np.flatnonzero(np.any(problem.G[:, foh] != 0, axis=1))
        return (int(nz[0]), int(nz[-1])) if nz.size else None
    first = last = None
    for lo in range(0, problem.n_t, SCAN_CHUNK):
        nz = np.flatnonzero(np.any(problem.samples(lo, min(lo + SCAN_CHUNK, problem.n_t))[:, foh] != 0, axis=1))
        if nz.size:
            first = lo + int(nz[0]) if first is None else first
            last = lo + int(nz[-1])
    return None if first is None else (first, last)


def _load_span(problem: Problem, windows: list[_Window], foh: list[int]) -> tuple[int, int]:
    """Steps ``[k_s, k_e)`` outside which every load is zero (``k_s == k_e``: no load on the grid)."""
    starts = [w.k0 for w in windows]
    ends = [w.k1 for w in windows]
    if foh:
        span = _sampled_span(problem, foh)
        if span is not None:  # step n holds the samples n and n + 1
            starts.append(max(span[0] - 1, 0))
            ends.append(min(span[1] + 1, problem.n_t - 1))
    if not starts:
        return 0, 0
    return min(starts), max(ends)


def _partial_increment(lam: np.ndarray, w: np.ndarray, win: _Window, k: int, problem: Problem) -> np.ndarray:
    """Exact increment (m,) of the coordinates over step ``k``, which the window covers in part."""
    h = problem.dt
    tk, tk1 = _t(problem, k), _t(problem, k + 1)
    sigma = max(win.lo - tk, 0.0)  # where the window starts inside the step [s]
    tau = min(tk1, win.hi) - max(tk, win.lo)  # how long it lasts there [s]
    kern = _kernel(lam[None, :], win.s[:, None], tau) * np.exp(lam * (h - sigma - tau))
    return w * ((win.amp * np.exp(win.s * (tk + sigma))) @ kern)


def _increments(lam: np.ndarray, P: np.ndarray, problem: Problem, windows: list[_Window], foh: list[int],
                a: int, b: int, kernels: list[np.ndarray]) -> np.ndarray:
    """Exact forced increments U[j, n - a] of the coordinates ``lam`` (m,) over the steps a <= n < b.

    ``P`` (m, n_loads): input weights; ``kernels[i]`` (n_terms, m): the full-step kernels of ``windows[i]``.
    """
    h = problem.dt
    U = np.zeros((len(lam), b - a), dtype=complex)
    if foh:
        z = lam * h
        p1, p2 = phi1(z), phi2(z)
        Gm = P[:, foh] @ problem.samples(a, b + 1)[:, foh].T  # (m, b - a + 1) modal load of the sampled loads
        U += h * ((p1 - p2)[:, None] * Gm[:, :-1] + p2[:, None] * Gm[:, 1:])
    for win, Kh in zip(windows, kernels):
        w = P[:, win.load]  # (m,)
        lo, hi = max(win.full[0], a), min(win.full[1], b)
        if hi > lo:
            # Full steps: A e^{s t_n} * kernel(h); one matrix product for every coordinate.
            half = len(win.s) // 2  # the second half of the terms are the conjugates of the first
            E = np.exp(np.multiply.outer(win.s[:half], problem.times(lo, hi)))  # (n_terms / 2, k)
            AK = w[:, None] * (win.amp[:, None] * Kh).T  # (m, n_terms)
            U[:, lo - a : hi - a] += AK[:, :half] @ E + AK[:, half:] @ E.conj()
        for k in win.partial:
            if a <= k < b:
                U[:, k - a] += _partial_increment(lam, w, win, k, problem)
    return U


def _block_inputs(lam: np.ndarray, P: np.ndarray, problem: Problem, windows: list[_Window], foh: list[int],
                  kernels: list[np.ndarray]) -> BlockInputs:
    """The same increments as :func:`_increments`, as real input sequences with per-coordinate weights.

    A sampled load l gives two sequences, :math:`g_l[n]` and :math:`g_l[n + 1]`, weighted by
    :math:`h(\\varphi_1 - \\varphi_2)P_l` and :math:`h\\varphi_2 P_l`; each term :math:`A e^{st}` of a window
    (with its conjugate) gives :math:`\\mathrm{Re}\\,e^{s t_n}` and :math:`\\mathrm{Im}\\,e^{s t_n}` on the
    window's full steps, weighted by :math:`w_1 + w_2` and :math:`i(w_1 - w_2)`, :math:`w_1, w_2` the
    weights of the term and of its conjugate; the partial steps are impulses.
    """
    h = problem.dt
    cols = []
    if foh:
        z = lam * h
        p1, p2 = phi1(z), phi2(z)
        for l in foh:
            cols += [h * (p1 - p2) * P[:, l], h * p2 * P[:, l]]
    terms = []  # (window, exponent) of every sequence pair
    impulses = []
    for win, Kh in zip(windows, kernels):
        w = P[:, win.load]
        half = len(win.s) // 2
        for k in range(half):
            w1, w2 = w * win.amp[k] * Kh[k], w * win.amp[k + half] * Kh[k + half]
            cols += [w1 + w2, 1j * (w1 - w2)]
            terms.append((win, win.s[k]))
        impulses += [(k, _partial_increment(lam, w, win, k, problem)) for k in win.partial]
    n_foh = len(foh)
    grid = problem.t if isinstance(problem.t, UniformGrid) else None

    def samples(lo: int, hi: int) -> np.ndarray:
        X = np.zeros((len(cols), hi - lo))
        if foh:
            g = problem.samples(lo, hi + 1)[:, foh]
            X[0 : 2 * n_foh : 2] = g[:-1].T
            X[1 : 2 * n_foh : 2] = g[1:].T
        for i, (win, s) in enumerate(terms):
            a, b = max(win.full[0], lo), min(win.full[1], hi)
            if b > a:
                e = exp_on_grid(s, grid.t0, grid.dt, a, b)[0] if grid else np.exp(s * problem.times(a, b))
                X[2 * n_foh + 2 * i, a - lo : b - lo] = e.real
                X[2 * n_foh + 2 * i + 1, a - lo : b - lo] = e.imag
        if not np.isfinite(X).all():
            k = lo + int(np.flatnonzero(~np.isfinite(X).all(axis=0))[0])
            raise AnalysisError(f"a load overflows double precision at t = {_t(problem, k):.6g} s of the time grid "
                                "(exp(shift t) on a long record?); shorten the record or lower the shift")
        return X

    W = np.column_stack(cols) if cols else np.zeros((len(lam), 0), dtype=complex)
    return BlockInputs(W, samples, tuple(impulses))


CHUNK_BYTES = 1 << 25  # complex working set of one time chunk (32 MiB)
FREE_ROWS = 256  # output samples per row of the free motion's matrix product
FREE_CHUNK = 1 << 16  # output samples of the free motion evaluated per matrix product
_NEGLIGIBLE = 1e-280  # |weight| below which a decayed coordinate is dropped (avoids subnormal arithmetic)
#: The block kernel replaces the per-coordinate recurrence when its multiply-adds per step are below this
#: many per coordinate: the recurrence (increments, lfilter, output product) costs ~40 ns per coordinate and
#: step, several hundred BLAS multiply-adds; measured on the aluminium beam, 1-60 modes and 1-4 outputs, the
#: block kernel was 1.0-5.5x faster (the full fields, hundreds of columns, stay with the recurrence).
BLOCK_COST = 400
#: Longest block (steps) of the block kernel; coarser decimations take the per-coordinate recurrence.
MAX_BLOCK = 4096


def _block(width: int, least: int) -> int:
    """Rows of a time chunk whose complex working set of ``width`` columns fits in :data:`CHUNK_BYTES`."""
    return int(min(max(CHUNK_BYTES // (16 * max(width, 1)), least), 1 << 20))


def _rows(lo: int, hi: int, every: int) -> tuple[int, int]:
    """Output rows ``[r0, r1)`` of the samples ``lo <= n < hi`` that are multiples of ``every``."""
    return -(-lo // every), -(-hi // every)


def _free(out: np.ndarray, lam: np.ndarray, W: np.ndarray, eta: np.ndarray, n0: int, lo: int, hi: int,
          h: float, every: int) -> None:
    """Add the free motion ``eta_j e^{lam_j (n - n0) h}`` (from sample n0) at the output samples lo <= n < hi.

    Closed form at the asked-for samples only, in rows of :data:`FREE_ROWS` samples: one matrix
    product of the coordinates at each row's first sample, ``eta_j e^{lam_j (n_r - n0) h}``, with the
    table ``W_jc e^{lam_j h every i}`` per chunk.
    """
    r0, r1 = _rows(lo, hi, every)
    if r1 <= r0:
        return
    m, n_cols = W.shape
    L = min(FREE_ROWS, r1 - r0)
    T = W[:, :, None] * np.exp(np.multiply.outer(lam * (every * h), np.arange(L)))[:, None, :]  # (m, cols, L)
    Tf = np.empty((2 * m, n_cols * L))  # Re(F T) = [Re F, Im F] @ [Re T; -Im T], interleaved as F.view(float)
    Tf[0::2], Tf[1::2] = T.real.reshape(m, -1), -T.imag.reshape(m, -1)
    wmax = np.abs(W).max(axis=1)
    per = max(1, min(FREE_CHUNK // L, _block(n_cols * L, 1)))  # rows of L samples per product
    for c in range(r0, r1, per * L):
        nb = -(-min(per * L, r1 - c) // L)
        starts = c + L * np.arange(nb)
        F = eta * np.exp(np.multiply.outer((starts * every - n0) * h, lam))  # (nb, m)
        F[np.abs(F) * wmax < _NEGLIGIBLE] = 0.0
        if not F.any():
            return  # decayed to nothing representable
        Y = (F.view(np.float64) @ Tf).reshape(nb, n_cols, L).transpose(0, 2, 1).reshape(nb * L, n_cols)
        n = min(nb * L, r1 - c)
        out[c : c + n] += Y[:n]


LOAD_ROWS = 1 << 16  # rows of the direct load terms added per pass (a fixed working set)


def _add_load_terms(Y: np.ndarray, G: np.ndarray, D: np.ndarray) -> None:
    """``Y += G @ D.T`` for a few loads: ``G`` (n_rows, n_loads), ``D`` (n_cols, n_loads), in row chunks.

    One broadcast pass per load (a matrix product with an inner dimension of one or two runs ~25x
    slower), a chunk of rows at a time so that no temporary of the outputs' size is made.
    """
    for r in range(0, len(Y), LOAD_ROWS):
        block = Y[r : r + LOAD_ROWS]
        for l in range(G.shape[1]):
            block += np.multiply.outer(G[r : r + LOAD_ROWS, l], D[:, l])


def _load_rates(problem: Problem, every: int) -> np.ndarray:
    """Time derivatives of the load signals at the returned samples, shape (n_rows, n_loads)."""
    try:
        t_out = problem.times(0, None, every)
        return np.column_stack([sig.derivative()(t_out) for sig in problem.signals])
    except AnalysisError as exc:
        raise AnalysisError(f"accelerations on the reduced complex-mode path need the loads' time derivative: "
                            f"{exc}; record displacements and velocities, or keep every mode") from None



def _use_blocks(kernel: str, m: int, n_cols: int, n_seq: int, every: int) -> bool:
    """Whether the block kernel is the cheaper way through the forced span (``kernel="auto"``)."""
    L = block_length(every)
    if L > MAX_BLOCK:  # a coarse decimation: blocks this long would make a large working set (P L x m)
        return False
    if kernel != "auto":
        return kernel == "block"
    cost = n_seq * n_cols * (L // every) + 2 * m * (n_seq + n_cols)  # multiply-adds per step
    return cost <= BLOCK_COST * m


def _recurrence(out, lam, W, P, problem, windows, foh, kernels, eta, k_s, k_e, every, bar) -> np.ndarray:
    """The forced span by the per-coordinate recurrence (``lfilter``, in time chunks); the state at ``k_e``."""
    from ..numerics.lazy import scipy_signal

    lfilter = scipy_signal().lfilter
    m = len(lam)
    mu = np.exp(lam * problem.dt)
    zi = (mu * eta)[:, None]
    chunk = _block(m + W.shape[1], 1024)  # steps per chunk: increments (m) and their outputs (n_cols)
    U = None
    for a in range(k_s, k_e, chunk):
        b = min(a + chunk, k_e)
        U = _increments(lam, P, problem, windows, foh, a, b, kernels)
        for j in range(m):
            U[j], zi[j] = lfilter([1.0], [1.0, -mu[j]], U[j], zi=zi[j])
        bar.update(b - a)
        r0, r1 = _rows(a + 1, b + 1, every)  # U[:, i] is the sample a + 1 + i
        if r1 > r0:
            out[r0:r1] += (U[:, r0 * every - a - 1 :: every].T @ W).real
    return U[:, -1]


def _run(fm: FirstOrderModes, problem: Problem, hold: str, every: int = 1, kernel: str = "auto",
         weights: np.ndarray | None = None) -> Solution:
    """Modal histories and outputs at the samples ``0, every, 2 every, ...`` of ``problem.t``.

    ``weights`` (m, n_cols), complex: the outputs are ``Y = Re(eta @ weights)`` instead of those of
    ``problem``'s output maps (which are not read), with no direct or static term (see
    :func:`dof_displacement`).

    The forced span is stepped exactly, by the block kernel (:mod:`febeam.numerics.block_response`:
    the outputs as matrix products per block of steps) when few outputs are asked for, else by the
    per-coordinate recurrence (``lfilter``, one contiguous row per coordinate, in time chunks); the
    motion before and after it is free, evaluated in closed form at the output samples.  Memory:
    the outputs plus a fixed working set; the loads are sampled a chunk at a time.
    """
    lam = fm.lam + problem.shift
    h = problem.dt
    n_t = problem.n_t
    m = len(lam)
    B = problem.B
    P = fm.Cin @ B  # (m, n_loads)
    eta0 = fm.x_from_state(problem.x0, problem.v0)
    n_out, n = problem.n_out, problem.system.n_dof
    fields = problem.field
    if weights is not None:
        W = np.asarray(weights, dtype=complex)
    else:
        coef = problem.Cd @ fm.Xo + lam * (problem.Cv @ fm.Xo) + lam * lam * (problem.Ca @ fm.Xo)  # (n_out, m)
        W = [coef.T]
        if fields:
            W += [fm.Xo.T, (lam * fm.Xo).T, (lam * lam * fm.Xo).T]
        W = fm.weight[:, None] * np.concatenate(W, axis=1)  # (m, n_cols): sample value = Re(eta @ W)
    n_rows = (n_t - 1) // every + 1
    out = np.zeros((n_rows, W.shape[1]), order="F")  # columns contiguous: one output, one array
    windows, foh = _windows(problem, hold)
    k_s, k_e = _load_span(problem, windows, foh)
    kernels = [_kernel(lam[None, :], w.s[:, None], h) for w in windows]
    n_seq = 2 * len(foh) + sum(len(w.s) for w in windows)
    blocks = _use_blocks(kernel, m, W.shape[1], n_seq, every)
    with blas_threads(), Progress(max(k_e - k_s, 1), problem.progress_desc) as bar:
        _free(out, lam, W, eta0, 0, 0, k_s + 1 if k_e > k_s else n_t, h, every)  # before the load (all of it without one)
        if k_e > k_s:
            eta = eta0 * np.exp(lam * (k_s * h))
            if blocks:
                end, eta = forced_outputs(out, W, lam, h, eta, k_s, k_e, n_t - 1, every,
                                          _block_inputs(lam, P, problem, windows, foh, kernels))
                bar.update(k_e - k_s)
            else:
                end, eta = k_e, _recurrence(out, lam, W, P, problem, windows, foh, kernels, eta, k_s, k_e, every,
                                            bar)
            if eta is not None:
                _free(out, lam, W, eta, end, end + 1, n_t, h, every)  # after the load
    counters = {"steps": n_t - 1, "factorizations": 0, "modes": fm.n_modes, "coordinates": m,
                "modal_path": fm.kind, "omega_kept": fm.omega_kept, "static_solves": 0,
                "forced_steps": k_e - k_s, "decimate": every, "kernel": "block" if blocks else "recurrence"}
    if weights is not None:
        return Solution(out, counters=counters)
    Y = out[:, :n_out].copy(order="F") if fields else out
    DB = fm.feed(B)  # direct acceleration per unit load
    direct = np.any(problem.Ca) or fields or fm.feed_v is not None or (fm.static is not None and np.any(problem.Cd))
    G = problem.samples(0, n_t, every) if direct else None
    if np.any(problem.Ca):
        _add_load_terms(Y, G, problem.Ca @ DB)
    if fields:
        X, V, A = (np.ascontiguousarray(out[:, n_out + i * n : n_out + (i + 1) * n]) for i in range(3))
        _add_load_terms(A, G, DB)
    if fm.feed_v is not None:
        DvB = fm.feed_v(B)  # direct velocity per unit load
        _add_load_terms(Y, G, problem.Cv @ DvB)
        if fields or np.any(problem.Ca):
            Gdot = _load_rates(problem, every)
            _add_load_terms(Y, Gdot, problem.Ca @ DvB)
            if fields:
                _add_load_terms(V, G, DvB)
                _add_load_terms(A, Gdot, DvB)
    n_static = 0
    if fm.static is not None:
        RB = fm.static(B)
        if np.any(problem.Cd):
            _add_load_terms(Y, G, problem.Cd @ RB)
        if fields:
            _add_load_terms(X, G, RB)
        n_static = B.shape[1]
    counters["static_solves"] = n_static
    if fields:
        return Solution(Y, X, V, A, counters)
    return Solution(Y, counters=counters)


#: Most output columns :func:`dof_displacement` takes through the block kernel (its Toeplitz working set is
#: ~130 kB per column); wider reads take the integrator's own kernel choice.
BLOCK_COLUMNS = 256


def dof_displacement(integrator: ExactModal, problem: Problem, dofs: np.ndarray) -> tuple[np.ndarray, dict]:
    r"""Displacement of a few DOFs at the returned samples, from the modal coordinates and the shapes' rows.

    Parameters
    ----------
    integrator : ExactModal
        The integrator (its modes, hold and decimation are used).
    problem : Problem
        The problem; its output maps are not read (they may have no rows).
    dofs : ndarray of int, shape (k,)
        DOF indices.

    Returns
    -------
    Y : ndarray, shape (n_rows, k)
        :math:`u_d(t) = \mathrm{Re}\sum_j w_j X_{dj}\eta_j(t) + R_d B g(t)` [m] at the samples
        ``0, every, ...`` (R the static correction of the truncated modes, when kept).
    counters : dict
        Cost counters of the run.

    Notes
    -----
    The same sum as an output row selecting DOF d (``Cd = e_d``), without forming dense rows: the
    recurrence is read through the narrower of the k rows of the shapes ``w_j X_dj`` and the 2 m
    coordinates themselves (``[Re eta, Im eta]``, then multiplied by those rows), by the block kernel
    (matrix products, no ``lfilter``) up to :data:`BLOCK_COLUMNS` columns.
    """
    dofs = np.asarray(dofs, dtype=np.int64)
    fm = integrator.first_order_modes(problem)
    m = len(fm.lam)
    Wd = fm.weight[:, None] * fm.Xo[dofs].T  # (m, k)
    by_rows = len(dofs) <= 2 * m
    eye = np.eye(m)
    weights = Wd if by_rows else np.concatenate([eye, -1j * eye], axis=1)  # Re(eta @ [I, -iI]) = [Re eta, Im eta]
    kernel = "block" if weights.shape[1] <= BLOCK_COLUMNS else integrator.kernel
    sol = _run(fm, problem, integrator.hold, integrator.decimate, kernel=kernel, weights=weights)
    Q = np.asarray(sol.Y)
    Y = Q if by_rows else Q[:, :m] @ Wd.real - Q[:, m:] @ Wd.imag
    counters = dict(sol.counters)
    if fm.static is not None:
        RB = fm.static(problem.B)[dofs]  # (k, n_loads)
        _add_load_terms(Y, problem.samples(0, problem.n_t, integrator.decimate), RB)
        counters["static_solves"] = problem.B.shape[1]
    return Y, counters
