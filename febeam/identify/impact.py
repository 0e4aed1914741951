"""Natural frequencies and damping ratios from an impact (hammer) test.

Two established steps, as in modal-test software:

1. **Least-squares complex frequency (LSCF)** poles: a rational fraction
   in the discrete-time variable :math:`\\Omega_k = e^{i\\omega_k \\Delta t}`, :math:`\\Delta t = \\pi/\\omega_{max}`,

   .. math:: H(\\omega_k) \\approx \\frac{\\sum_{j=0}^{n} \\beta_j\\Omega_k^j}
                                        {\\sum_{j=0}^{n} \\alpha_j \\Omega_k^j},

   linearised (:math:`\\sum \\beta_j\\Omega_k^j - H \\sum \\alpha_j\\Omega_k^j = 0`),
   the numerator eliminated from the normal equations and the denominator
   solved with :math:`\\alpha_n = 1` (Guillaume et al., IMAC 2003).  Its roots
   :math:`z_r` give the poles :math:`s_r = \\ln(z_r)/\\Delta t`, and
   :math:`\\omega_n = |s_r|`, :math:`\\zeta = -\\mathrm{Re}(s_r)/|s_r|`.  Fitted for
   model orders 2, 4, ..., the poles form the **stabilisation diagram**: a
   physical pole returns at every order; a noise pole moves.

2. **Local modal fit** of each chosen pole: a nonlinear least-squares fit of

   .. math:: H(\\omega) = \\frac{A}{i\\omega - s} + \\frac{\\bar A}{i\\omega - \\bar s}
             + U + \\frac{L}{\\omega^2}

   (residue A, pole s, upper and lower residual terms U, L, all complex) to
   the FRF within a few half-power bandwidths of the pole, started at the
   LSCF pole; with several modes, each is then fitted once more to the FRF
   less the other modes' fitted pole terms.  Its parameter covariance :math:`\\hat\\sigma^2 (J^T J)^{-1}` gives
   the standard errors of :math:`\\omega_n` and :math:`\\zeta` (valid for noise
   independent from one frequency line to the next, as on an FFT grid).

Several tests give the mean and sample standard deviation that the paper
prints (Tables 3 and 6): :func:`summarise`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .. import _checks
from ..errors import AnalysisError

FREQ_TOL = 0.01  # a pole is stable in frequency if it moves less than 1 % between orders
DAMP_TOL = 0.05  # ... and in damping if zeta moves less than 5 %
MIN_STABLE = 3  # a physical pole is stable at this many consecutive orders
FIT_HALF_WIDTHS = 8.0  # local fit band: omega_n (1 +- FIT_HALF_WIDTHS zeta) ...
FIT_MIN_LINES = 12  # ... widened to hold at least this many lines


@dataclass(frozen=True, eq=False)
class Stabilisation:
    """LSCF poles at increasing model order.

    Attributes
    ----------
    orders : tuple of int
        Model orders fitted.
    omega_n : tuple of ndarray
        Natural frequencies of the physical (stable, underdamped, in-band) poles at each order [rad/s].
    zeta : tuple of ndarray
        Their damping ratios.
    stable : tuple of ndarray of bool
        Whether each pole is within FREQ_TOL in frequency and DAMP_TOL in damping of a pole of the previous order.
    band : tuple of float
        The frequency band fitted [rad/s].
    """

    orders: tuple[int, ...]
    omega_n: tuple[np.ndarray, ...]
    zeta: tuple[np.ndarray, ...]
    stable: tuple[np.ndarray, ...]
    band: tuple[float, float]

    def text(self, width: int = 64) -> str:
        """The diagram as text: one row per order, ``s`` stable pole, ``o`` other pole, across the band."""
        lo, hi = self.band
        lines = [f"stabilisation ({lo:.6g}..{hi:.6g} rad/s; s = stable in omega and zeta, o = new or moving)"]
        for n, w, st in zip(self.orders, self.omega_n, self.stable):
            row = [" "] * width
            for wj, sj in zip(w, st):
                k = min(width - 1, int((wj - lo) / (hi - lo) * width))
                if row[k] != "s":
                    row[k] = "s" if sj else "o"
            lines.append(f"{n:4d} |{''.join(row)}|")
        return "\n".join(lines)


@dataclass(frozen=True)
class ModeEstimate:
    """One identified mode.

    Attributes
    ----------
    omega_n : float
        Natural frequency [rad/s].
    zeta : float
        Damping ratio.
    omega_n_se, zeta_se : float
        Standard errors from the local fit's covariance [rad/s, -].
    residue : complex
        Residue A of the local fit (FRF units x rad/s).
    n_stable : int
        Orders at which LSCF returned this pole stably.
    fit_residual : float
        RMS misfit of the local fit over its band, as a fraction of the peak |H|.
    """

    omega_n: float
    zeta: float
    omega_n_se: float
    zeta_se: float
    residue: complex
    n_stable: int
    fit_residual: float

    def as_dict(self) -> dict:
        """The fields as a JSON-ready dict (residue as [re, im])."""
        return {"omega_n": self.omega_n, "zeta": self.zeta, "omega_n_se": self.omega_n_se, "zeta_se": self.zeta_se,
                "residue": [self.residue.real, self.residue.imag], "n_stable": self.n_stable,
                "fit_residual": self.fit_residual}


@dataclass(frozen=True, eq=False)
class ImpactResult:
    """Modes identified from one test.

    Attributes
    ----------
    modes : tuple of ModeEstimate
        In increasing frequency.
    stabilisation : Stabilisation
        The LSCF poles the modes were chosen from.
    """

    modes: tuple[ModeEstimate, ...]
    stabilisation: Stabilisation

    def __repr__(self) -> str:
        body = ", ".join(f"{m.omega_n:.6g} rad/s zeta={m.zeta:.4g}" for m in self.modes)
        return f"ImpactResult({len(self.modes)} modes: {body})"


@dataclass(frozen=True)
class TestSummary:
    """Mean and spread of one mode over repeated tests (Tables 3 and 6).

    Attributes
    ----------
    omega_n, zeta : tuple of float
        Per test [rad/s, -].
    omega_n_mean, zeta_mean : float
        Means.
    omega_n_sd, zeta_sd : float
        Sample standard deviations (ddof = 1; 0 for one test).
    """

    omega_n: tuple[float, ...]
    zeta: tuple[float, ...]
    omega_n_mean: float
    zeta_mean: float
    omega_n_sd: float
    zeta_sd: float


# ------------------------------------------------------------------ LSCF
def _frf_matrix(omega, H) -> tuple[np.ndarray, np.ndarray]:
    w = np.asarray(omega, dtype=float)
    h = np.asarray(H, dtype=complex)
    if h.ndim == 1:
        h = h[None, :]
    if w.ndim != 1 or h.ndim != 2 or h.shape[1] != w.size:
        raise AnalysisError(f"H must have shape (n_freq,) or (n_frf, n_freq) with n_freq = {w.size}, got {np.shape(H)}")
    if not np.all(np.isfinite(w)):
        raise AnalysisError("omega must be finite")
    if np.any(np.diff(w) <= 0):
        raise AnalysisError("omega must be strictly increasing")
    defined = np.all(np.isfinite(h), axis=0)  # NaN lines: zeros of the load spectrum (estimators.frf_estimate)
    if defined.sum() < 3:
        raise AnalysisError(f"H is finite at {int(defined.sum())} of {w.size} frequencies; at least 3 needed")
    return w[defined], h[:, defined]


def _band(w: np.ndarray, band) -> np.ndarray:
    if band is None:
        return w > 0
    lo, hi = (_checks.finite("band[0]", band[0], AnalysisError), _checks.finite("band[1]", band[1], AnalysisError))
    if not 0 <= lo < hi:
        raise AnalysisError(f"band must be (low, high) with 0 <= low < high [rad/s], got {band!r}")
    keep = (w >= lo) & (w <= hi) & (w > 0)
    if keep.sum() < 8:
        raise AnalysisError(f"band {lo:.6g}..{hi:.6g} rad/s holds {int(keep.sum())} frequency lines; at least 8 needed")
    return keep


def _lag_sums(w: np.ndarray, h: np.ndarray, n_max: int, dt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The Toeplitz generators of R (lags 0..n), S (lags -n..n, index p + n) and T (lags 0..n) of one FRF."""
    E = np.exp(1j * np.outer(w * dt, np.arange(n_max + 1)))  # Omega_k^p, p = 0..n_max
    r = E.real.sum(axis=0)  # Re sum Omega^p, even in p
    t = (np.abs(h) ** 2) @ E.real  # Re sum |H|^2 Omega^p, even in p
    s_pos = -(h @ E).real  # -Re sum H Omega^p, p >= 0
    s_neg = -(h @ E.conj()).real  # p <= 0
    return r, np.concatenate([s_neg[:0:-1], s_pos]), t


def _lscf_from_sums(r: np.ndarray, s: np.ndarray, t: np.ndarray, order: int, dt: float) -> np.ndarray:
    lag = np.arange(order + 1)[None, :] - np.arange(order + 1)[:, None]  # k - j
    R, T, S = r[np.abs(lag)], t[np.abs(lag)], s[lag + order]
    M = T - S.T @ np.linalg.pinv(R) @ S
    alpha = np.append(np.linalg.solve(M[:order, :order], -M[:order, order]), 1.0)
    z = np.roots(alpha[::-1])
    with np.errstate(divide="ignore", invalid="ignore"):  # a root at 0 or inf: not a physical pole (_physical)
        return np.log(z) / dt


def lscf_poles(omega, H, order: int) -> np.ndarray:
    """Poles of the LSCF common-denominator fit of one model order.

    Parameters
    ----------
    omega : array_like, shape (n_freq,)
        Frequencies [rad/s], positive and increasing (the band to fit).
    H : array_like, shape (n_freq,)
        The FRF; frequencies where it is NaN are left out.
    order : int
        Denominator order n >= 2 (up to n/2 modes).

    Returns
    -------
    ndarray, complex, shape (n,)
        All poles ``s_r = ln(z_r) / dt`` [rad/s], ``dt = pi / max(omega)``.

    Notes
    -----
    See the module docstring.  With :math:`X_{kj} = \\Omega_k^j`,
    :math:`Y_{kj} = -H(\\omega_k)\\Omega_k^j`, :math:`R = \\mathrm{Re}(X^H X)`,
    :math:`S = \\mathrm{Re}(X^H Y)`, :math:`T = \\mathrm{Re}(Y^H Y)`, the reduced
    normal matrix is :math:`M = T - S^T R^{-1} S`, and
    :math:`\\alpha_{0..n-1} = -M_{[:n,:n]}^{-1} M_{[:n,n]}`.  All three matrices
    are Toeplitz (their entries depend on k - j only), so they are built from
    the 2n + 1 lag sums :math:`\\sum_k w_k \\Omega_k^p` in O(n_freq n) operations.
    """
    order = _checks.count("order", order, 2, AnalysisError)
    w, h = _frf_matrix(omega, H)
    if h.shape[0] != 1:
        raise AnalysisError(f"lscf_poles takes one FRF, got {h.shape[0]}")
    if w.size <= order:
        raise AnalysisError(f"order {order} needs more than {order} frequency lines, got {w.size}")
    dt = math.pi / w[-1]
    return _lscf_from_sums(*_lag_sums(w, h[0], order, dt), order, dt)


def _physical(s: np.ndarray, lo: float, hi: float) -> tuple[np.ndarray, np.ndarray]:
    wn = np.abs(s)
    with np.errstate(divide="ignore", invalid="ignore"):
        zeta = -s.real / wn
    keep = np.isfinite(wn) & (s.imag > 0) & (zeta > 0) & (zeta < 1) & (wn >= lo) & (wn <= hi)
    order = np.argsort(wn[keep])
    return wn[keep][order], zeta[keep][order]


def stabilisation(omega, H, *, band=None, max_order: int = 40) -> Stabilisation:
    """LSCF poles at model orders 2, 4, ..., ``max_order`` with their stability flags.

    Parameters
    ----------
    omega : array_like, shape (n_freq,)
        Frequencies [rad/s].
    H : array_like, shape (n_freq,)
        The FRF.
    band : (float, float), optional
        Frequencies to fit [rad/s]; default all positive ones.
    max_order : int
        Highest model order (even, >= 4).

    Returns
    -------
    Stabilisation
    """
    max_order = _checks.count("max_order", max_order, 4, AnalysisError)
    w, h = _frf_matrix(omega, H)
    keep = _band(w, band)
    wb, hb = w[keep], h[:, keep]
    lo, hi = float(wb[0]), float(wb[-1])
    if h.shape[0] != 1:
        raise AnalysisError(f"stabilisation takes one FRF, got {h.shape[0]}")
    if wb.size <= max_order:
        raise AnalysisError(f"max_order {max_order} needs more than {max_order} frequency lines, got {wb.size}")
    orders = tuple(range(2, max_order + 1, 2))
    dt = math.pi / hi
    m = orders[-1]
    r, s_, t_ = _lag_sums(wb, hb[0], m, dt)
    wns, zs, st = [], [], []
    prev_w = prev_z = np.empty(0)
    for n in orders:
        wn, z = _physical(_lscf_from_sums(r[:n + 1], s_[m - n:m + n + 1], t_[:n + 1], n, dt), lo, hi)
        flags = np.zeros(wn.size, dtype=bool)
        for j in range(wn.size):
            if prev_w.size:
                k = int(np.argmin(np.abs(prev_w - wn[j])))
                flags[j] = (abs(prev_w[k] - wn[j]) <= FREQ_TOL * wn[j]) and (abs(prev_z[k] - z[j]) <= DAMP_TOL * z[j])
        for a in (wn, z, flags):
            a.setflags(write=False)
        wns.append(wn)
        zs.append(z)
        st.append(flags)
        prev_w, prev_z = wn, z
    return Stabilisation(orders, tuple(wns), tuple(zs), tuple(st), (lo, hi))


def _stable_columns(stab: Stabilisation) -> list[tuple[float, float, int]]:
    """Columns of the diagram: stable poles grouped by frequency (within FREQ_TOL), kept when stable at
    MIN_STABLE or more orders; each as (omega_n, zeta) of its highest-order stable pole and the count."""
    pts = sorted((float(w), float(z), n) for n, ws, zs, ss in zip(stab.orders, stab.omega_n, stab.zeta, stab.stable)
                 for w, z, st in zip(ws, zs, ss) if st)
    groups: list[list[tuple[float, float, int]]] = []
    for p in pts:
        if groups and p[0] - groups[-1][-1][0] <= FREQ_TOL * p[0]:
            groups[-1].append(p)
        else:
            groups.append([p])
    out = []
    for g in groups:
        orders = {n for _, _, n in g}
        if len(orders) >= MIN_STABLE:
            w, z, _ = max(g, key=lambda p: p[2])
            out.append((w, z, len(orders)))
    return out


# ------------------------------------------------------------------ local fit
def _model(p: np.ndarray, w: np.ndarray) -> np.ndarray:
    wn, zeta, ar, ai, ur, ui, lr, li = p
    s = complex(-zeta * wn, wn * math.sqrt(max(1 - zeta**2, 0.0)))
    A = complex(ar, ai)
    iw = 1j * w
    return A / (iw - s) + np.conj(A) / (iw - np.conj(s)) + complex(ur, ui) + complex(lr, li) / w**2


def _mode_term(m: ModeEstimate, w: np.ndarray) -> np.ndarray:
    """The pole pair's own term A/(i w - s) + conj(A)/(i w - conj(s)) of a fitted mode (no residuals)."""
    return _model(np.array([m.omega_n, m.zeta, m.residue.real, m.residue.imag, 0, 0, 0, 0]), w)


def local_fit(omega, H, omega_n: float, zeta: float, *, n_stable: int = 0) -> ModeEstimate:
    """Refine one pole by a single-mode fit with residual terms near it.

    Parameters
    ----------
    omega : array_like, shape (n_freq,)
        Frequencies [rad/s].
    H : array_like, shape (n_freq,)
        One FRF.
    omega_n : float
        Starting natural frequency [rad/s] (from LSCF).
    zeta : float
        Starting damping ratio.
    n_stable : int
        Carried into the result.

    Returns
    -------
    ModeEstimate

    Notes
    -----
    Fits the model of the module docstring on
    :math:`|\\omega - \\omega_n| \\le 8\\zeta\\omega_n` (at least 12 lines), and
    returns the standard errors :math:`\\sqrt{\\mathrm{diag}(\\hat\\sigma^2(J^TJ)^{-1})}`
    with :math:`\\hat\\sigma^2 = \\mathrm{RSS}/(2m - 8)`.
    """
    w, h = _frf_matrix(omega, H)
    h = h[0]
    half = max(FIT_HALF_WIDTHS * zeta * omega_n, 1e-12)
    keep = np.abs(w - omega_n) <= half
    while keep.sum() < FIT_MIN_LINES and half < omega_n:
        half *= 1.5
        keep = (np.abs(w - omega_n) <= half) & (w > 0)
    if keep.sum() < FIT_MIN_LINES:
        raise AnalysisError(f"too few frequency lines near {omega_n:.6g} rad/s for a modal fit")
    wb, hb = w[keep], h[keep]
    s0 = complex(-zeta * omega_n, omega_n * math.sqrt(1 - zeta**2))
    # residue from the peak line: H ~ A / (i w - s) near the pole
    k = int(np.argmax(np.abs(hb)))
    A0 = hb[k] * (1j * wb[k] - s0)
    scale = float(np.abs(hb).max())
    p0 = np.array([omega_n, zeta, A0.real, A0.imag, 0.0, 0.0, 0.0, 0.0])
    x_scale = np.array([omega_n * zeta, zeta, abs(A0), abs(A0), scale, scale, scale * omega_n**2, scale * omega_n**2])

    def resid(p):
        r = (_model(p, wb) - hb) / scale
        return np.concatenate([r.real, r.imag])

    lower = [0.5 * omega_n, 1e-8] + [-np.inf] * 6
    upper = [2.0 * omega_n, 0.999] + [np.inf] * 6
    import scipy.optimize  # here: scipy.optimize takes a tenth of a second or more to import, and only the fit needs it

    sol = scipy.optimize.least_squares(resid, p0, x_scale=x_scale, bounds=(lower, upper), method="trf",
                                       xtol=1e-12, ftol=1e-12, gtol=1e-12, max_nfev=400)
    r = sol.fun
    dof = max(r.size - p0.size, 1)
    sigma2 = float(r @ r) / dof
    J = sol.jac
    try:
        cov = np.linalg.pinv(J.T @ J) * sigma2
        se = np.sqrt(np.clip(np.diag(cov), 0, None))
    except np.linalg.LinAlgError:  # pragma: no cover - pinv converges for any finite J
        se = np.full(p0.size, np.nan)
    return ModeEstimate(float(sol.x[0]), float(sol.x[1]), float(se[0]), float(se[1]), complex(sol.x[2], sol.x[3]),
                        int(n_stable), float(math.sqrt(float(r @ r) / r.size)))


def identify(omega, H, *, band=None, max_order: int = 40, n_modes: int | None = None) -> ImpactResult:
    """Natural frequencies and damping ratios of the modes in a band of an FRF.

    Parameters
    ----------
    omega : array_like, shape (n_freq,)
        Frequencies [rad/s] (an FFT grid, say).
    H : array_like, shape (n_freq,)
        FRF (any response quantity per force).
    band : (float, float), optional
        Band to fit [rad/s]; default all positive frequencies.  A band around
        the modes of interest, clear of the record's ends, fits best.
    max_order : int
        Highest LSCF model order of the stabilisation diagram.
    n_modes : int, optional
        Keep the ``n_modes`` stable poles with the largest peaks (default: all stable poles).

    Returns
    -------
    ImpactResult

    Raises
    ------
    AnalysisError
        If no pole is stable over MIN_STABLE consecutive orders.
    """
    w, h = _frf_matrix(omega, H)
    if h.shape[0] != 1:
        raise AnalysisError(f"identify takes one FRF, got {h.shape[0]}")
    stab = stabilisation(w, h, band=band, max_order=max_order)
    keep = _band(w, band)
    w, h = w[keep], h[:, keep]
    cols = _stable_columns(stab)
    if not cols:
        raise AnalysisError(
            f"no pole is stable over {MIN_STABLE} consecutive model orders in {stab.band[0]:.6g}..{stab.band[1]:.6g} "
            f"rad/s (orders up to {max_order}): narrow the band around a resonance, or raise max_order")
    modes: list[ModeEstimate] = []
    for wn, z, c in cols:
        m = local_fit(w, h[0], wn, z, n_stable=c)
        twin = next((j for j, o in enumerate(modes) if abs(o.omega_n - m.omega_n) <= 2 * o.zeta * o.omega_n), None)
        if twin is None:
            modes.append(m)
        elif m.fit_residual < modes[twin].fit_residual:  # two columns, one resonance: keep the better fit
            modes[twin] = m
    if len(modes) > 1:  # second pass: each mode refitted with the other modes' fitted terms taken out
        others = [_mode_term(m, w) for m in modes]
        total = sum(others)
        modes = [local_fit(w, h[0] - (total - own), m.omega_n, m.zeta, n_stable=m.n_stable)
                 for m, own in zip(modes, others)]
    if n_modes is not None:
        n_modes = _checks.count("n_modes", n_modes, 1, AnalysisError)
        peaks = [abs(m.residue) / (m.zeta * m.omega_n) for m in modes]
        keep = sorted(np.argsort(peaks)[::-1][:n_modes])
        modes = [modes[j] for j in keep]
    return ImpactResult(tuple(sorted(modes, key=lambda m: m.omega_n)), stab)


def summarise(omega_n, zeta) -> TestSummary:
    """Mean and sample standard deviation of repeated tests of one mode.

    Parameters
    ----------
    omega_n : array_like, shape (n_tests,)
        Natural frequency of each test [rad/s].
    zeta : array_like, shape (n_tests,)
        Damping ratio of each test.

    Returns
    -------
    TestSummary
        Sample standard deviations with ddof = 1, as the paper's Tables 3 and 6.
    """
    w = tuple(float(v) for v in np.atleast_1d(omega_n))
    z = tuple(float(v) for v in np.atleast_1d(zeta))
    if not w or len(w) != len(z):
        raise AnalysisError(f"omega_n and zeta need one value per test, got {len(w)} and {len(z)}")
    sd = (lambda v: float(np.std(v, ddof=1)) if len(v) > 1 else 0.0)
    return TestSummary(w, z, float(np.mean(w)), float(np.mean(z)), sd(w), sd(z))
