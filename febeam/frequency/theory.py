"""Closed-form effective quality factors of a mode under complex-frequency excitation.

Two limits, both for one mode of natural frequency ``omega_n`` and damping
ratio ``zeta`` driven by ``F0 e^{-omega_i t} sin(omega0 t)``:

* **infinite record** — the target displacement ``z = e^{omega_i t} x`` obeys
  eq. 2-10, a harmonic oscillator with effective damping and stiffness, whose
  amplitude curve has a closed-form half-power band;
* **finite record** — the amplitude of ``z`` at ``omega0`` measured over a
  record of length T.  Near resonance and for light damping it depends on the
  frequency offset and the net growth rate of z only through ``u = (omega_d -
  omega0) T`` and ``s = (omega_i - omega_i*) T``, so ``Q_eff = omega_d T /
  (2 u_h(s))`` with a universal half-width ``u_h``.  At ``omega_i = omega_i*``
  (s = 0) this is ``Q_eff = omega_d T / (2 u_h(0))``: proportional to the record
  length and to the damped frequency.
"""

from __future__ import annotations

import functools

import numpy as np

from .. import _checks
from ..errors import AnalysisError
from ..numerics.bracketing import EPS, bracketed_minimum, bracketed_root
from ..numerics.phi import phi2

_SQRT2 = np.sqrt(2.0)
ZETA_HALF_POWER_LIMIT = np.sqrt(0.5 - np.sqrt(0.125))  # ~0.3827; above it the lower half-power edge is below 0


def effective_parameters(omega_n, zeta, omega_i):
    """Effective natural frequency and damping ratio of the target displacement.

    Parameters
    ----------
    omega_n : float or array_like
        Natural frequency [rad/s], > 0.
    zeta : float or array_like
        Damping ratio, 0 <= zeta < 1.
    omega_i : float or array_like
        Decay exponent [rad/s] (broadcast against the others).

    Returns
    -------
    omega_eff : ndarray
        :math:`\\sqrt{\\omega_n^2 - 2\\zeta\\omega_n\\omega_i + \\omega_i^2}` [rad/s].
    zeta_eff : ndarray
        :math:`(\\zeta\\omega_n - \\omega_i) / \\omega_{eff}`; negative when
        ``omega_i > zeta omega_n`` (z grows).

    Notes
    -----
    Eq. 2-10: :math:`\\ddot z + 2(\\zeta\\omega_n - \\omega_i)\\dot z
    + (\\omega_i^2 + \\omega_n^2 - 2\\zeta\\omega_n\\omega_i) z = F_0/m \\sin\\omega_r t`.
    At :math:`\\omega_i = \\omega_i^* = \\zeta\\omega_n`, :math:`\\zeta_{eff} = 0` and
    :math:`\\omega_{eff} = \\omega_n\\sqrt{1-\\zeta^2} = \\omega_r^*`.
    """
    omega_n, zeta, omega_i = _arrays(omega_n, zeta, omega_i)
    omega_eff = np.sqrt(omega_n**2 - 2 * zeta * omega_n * omega_i + omega_i**2)
    return omega_eff, (zeta * omega_n - omega_i) / omega_eff


def _arrays(omega_n, zeta, omega_i):
    omega_n = np.asarray(omega_n, dtype=float)
    zeta = np.asarray(zeta, dtype=float)
    omega_i = np.asarray(omega_i, dtype=float)
    if not (np.all(np.isfinite(omega_n)) and np.all(omega_n > 0)):
        raise AnalysisError(f"omega_n must be finite and > 0 [rad/s], got {omega_n}")
    if not (np.all(np.isfinite(zeta)) and np.all((zeta >= 0) & (zeta < 1))):
        raise AnalysisError(f"zeta must satisfy 0 <= zeta < 1 (underdamped), got {zeta}")
    if not np.all(np.isfinite(omega_i)):
        raise AnalysisError(f"omega_i must be finite [rad/s], got {omega_i}")
    return omega_n, zeta, omega_i


def half_power_band(omega_n, zeta):
    """Exact half-power band of the amplitude curve of a damped oscillator.

    Parameters
    ----------
    omega_n : float or array_like
        Natural frequency [rad/s], > 0.
    zeta : float or array_like
        Damping ratio, 0 <= |zeta| < 0.3827 (the curve depends on zeta^2;
        above that limit the lower edge would be below 0 rad/s).

    Returns
    -------
    omega_low, omega_peak, omega_high : ndarray
        Lower edge, peak and upper edge [rad/s].

    Notes
    -----
    :math:`|H|^{-2} \\propto (\\omega_n^2 - \\omega^2)^2 + (2\\zeta\\omega_n\\omega)^2`
    has its minimum at :math:`\\omega_p = \\omega_n\\sqrt{1-2\\zeta^2}` (eq. 2-5);
    it doubles at

    .. math:: \\omega_\\pm^2 = \\omega_n^2\\left(1 - 2\\zeta^2 \\pm 2\\zeta\\sqrt{1-\\zeta^2}\\right).
    """
    omega_n = np.asarray(omega_n, dtype=float)
    z = np.abs(np.asarray(zeta, dtype=float))
    if not (np.all(np.isfinite(omega_n)) and np.all(omega_n > 0)):
        raise AnalysisError(f"omega_n must be finite and > 0 [rad/s], got {omega_n}")
    if not np.all(z < ZETA_HALF_POWER_LIMIT):
        raise AnalysisError(
            f"|zeta| must be < {ZETA_HALF_POWER_LIMIT:.4f} for a half-power band above 0 rad/s, got {zeta}"
        )
    root = 2 * z * np.sqrt(1 - z**2)
    base = 1 - 2 * z**2
    return omega_n * np.sqrt(base - root), omega_n * np.sqrt(base), omega_n * np.sqrt(base + root)


def half_power_q(zeta):
    """Exact Q of a damped oscillator's amplitude curve, ``omega_p / (omega_+ - omega_-)``.

    Parameters
    ----------
    zeta : float or array_like
        Damping ratio, |zeta| < 0.3827; 0 gives ``inf``.

    Returns
    -------
    ndarray
        Quality factor; approximately :math:`\\sqrt{1-2\\zeta^2} / (2\\zeta)`.

    Notes
    -----
    Eq. 2-5 with the band edges of :func:`half_power_band`.
    """
    z = np.abs(np.asarray(zeta, dtype=float))
    lo, p, hi = half_power_band(1.0, np.where(z == 0, 0.1, z))
    return np.where(z == 0, np.inf, p / (hi - lo))


def qeff_infinite(omega_n, zeta, omega_i):
    """Q_eff of the target displacement for an infinitely long record.

    Parameters
    ----------
    omega_n : float or array_like
        Natural frequency [rad/s].
    zeta : float or array_like
        Damping ratio.
    omega_i : float or array_like
        Decay exponent [rad/s].

    Returns
    -------
    ndarray
        ``half_power_q(zeta_eff)``: infinite at omega_i = zeta omega_n.
        For omega_i > zeta omega_n z grows without bound, and the value is that
        of the mirror-image curve (|zeta_eff|), which is what a long finite
        record approaches.

    Notes
    -----
    :math:`Q_{eff} = \\omega_p/\\Delta\\omega` (eq. 2-5) of eq. 2-10, with
    :math:`\\zeta_{eff}` from :func:`effective_parameters`.
    """
    _, zeta_eff = effective_parameters(omega_n, zeta, omega_i)
    return half_power_q(zeta_eff)


# ------------------------------------------------------------ finite record
def record_window(u, s=0.0):
    """Universal finite-record amplitude curve of one lightly damped mode.

    Parameters
    ----------
    u : float or array_like
        Frequency offset times record length, ``(omega_d - omega0) T``.
    s : float
        Net growth rate of z times record length, ``(omega_i - omega_i*) T``
        (negative: decaying, i.e. residual damping).

    Returns
    -------
    ndarray
        ``|phi(s + i u)|`` normalised so that the amplitude of z at omega0 is
        ``F0 T / (2 m omega_d) * record_window(u, s)`` near resonance.

    Notes
    -----
    With :math:`\\sigma = \\omega_i - \\omega_i^*`, :math:`\\delta = \\omega_d - \\omega_0`
    and zero initial conditions, the resonant part of the target displacement is
    :math:`z \\approx \\frac{F_0}{2 m \\omega_d}\\,
    \\frac{e^{i\\omega_0 t} - e^{(\\sigma + i\\omega_d)t}}{\\sigma + i\\delta}\\,(\\ldots)`;
    its Fourier coefficient at :math:`\\omega_0` over :math:`[0, T]` is
    proportional to :math:`T\\,\\phi(x)`,

    .. math:: \\phi(x) = \\frac{e^{x} - 1 - x}{x^2}, \\qquad x = s + i u,

    which tends to 1/2 as x -> 0 (the resonant growth ``t/2`` of an undamped
    oscillator).
    """
    x = np.asarray(s, dtype=float) + 1j * np.asarray(u, dtype=float)
    return np.abs(phi2(x))


def lobe_half_width(window, s: float = 0.0) -> float:
    """Half-power half-width of a finite-record lobe ``window(u, s)`` peaked at u = 0 (units of 1/T).

    Parameters
    ----------
    window : callable
        ``window(u, s)``: the amplitude of the lobe at ``u = (omega - omega_d) T``.
    s : float
        ``(omega_i - omega_i*) T``, |s| <= 600.

    Returns
    -------
    float
        The u > 0 with ``window(u, s) = window(0, s) / sqrt(2)``, to within
        ``2 (1e-14 + 4 eps u)`` (:func:`febeam.numerics.bracketing.bracketed_root`
        on ``[1e-9, hi]``, hi doubled from ``max(4, 2|s| + 4)`` until the lobe is below the level there).
    """
    s = _checks.finite("s", s, AnalysisError)
    if abs(s) > 600:
        raise AnalysisError(f"s = (omega_i - omega_i*) T must satisfy |s| <= 600, got {s}")
    level = window(0.0, s) / _SQRT2
    hi = max(4.0, 2.0 * abs(s) + 4.0)
    while window(hi, s) > level:
        hi *= 2.0
    return bracketed_root(lambda u: float(window(u, s)) - level, 1e-9, hi, xtol=1e-14, rtol=4 * EPS)


@functools.lru_cache(maxsize=512)
def record_half_width(s: float = 0.0) -> float:
    """Half-power half-width ``u_h`` of :func:`record_window` (in units of 1/T).

    Parameters
    ----------
    s : float
        ``(omega_i - omega_i*) T``, |s| <= 600.

    Returns
    -------
    float
        The u > 0 at which ``record_window(u, s) = record_window(0, s) / sqrt(2)``.
        For s -> -inf it tends to |s| (the damping-limited Lorentzian); at
        s = 0 it is about 3.477.
    """
    return lobe_half_width(record_window, s)


def qeff_finite(omega_d, duration, sigma=0.0):
    """Q_eff of one lightly damped mode measured over a finite record.

    Parameters
    ----------
    omega_d : float
        Damped frequency of the mode, the real part omega_r* of its pole [rad/s].
    duration : float or array_like
        Record length T [s] (broadcast against sigma).
    sigma : float or array_like
        ``omega_i - omega_i*`` [rad/s]; 0 at the optimal decay exponent.

    Returns
    -------
    ndarray
        :math:`Q_{eff} = \\omega_d T / (2 u_h(\\sigma T))`.  At sigma = 0,
        ``Q_eff = omega_d T / (2 * 3.477) = omega_d T / 6.953``: proportional to T and omega_d.

    Notes
    -----
    Valid for omega_d T >> 1 and a mode well separated from the others
    (it ignores the counter-rotating term, relative size ~1/(omega_d T)).
    For sigma T -> -inf it tends to omega_d / (2 |sigma|) ~ 1 / (2 zeta_eff),
    the infinite-record value.
    """
    omega_d = _checks.positive("omega_d", omega_d, AnalysisError)
    T = np.asarray(duration, dtype=float)
    if not (np.all(np.isfinite(T)) and np.all(T > 0)):
        raise AnalysisError(f"duration must be finite and > 0 [s], got {duration!r}")
    sig = np.asarray(sigma, dtype=float)
    if not np.all(np.isfinite(sig)):
        raise AnalysisError(f"sigma must be finite [rad/s], got {sigma!r}")
    uh = np.vectorize(lambda v, tt: record_half_width(float(v * tt)))(sig, T)
    return omega_d * T / (2.0 * uh)


# ------------------------------------------------------------ record bound
RECORD_KINDS = ("burst", "sweep")


@functools.lru_cache(maxsize=1)
def _sinc_half_power() -> float:
    """The x in (0, pi) with sin(x) / x = 1/sqrt(2) (about 1.39156).

    Newton's iteration on g(x) = sin x - x / sqrt 2 (the same root, without the division), from
    x = 1.4: g' = cos x - 1/sqrt 2 is about -0.53 there and g'' = -sin x keeps the iteration
    monotone, so it converges quadratically in a handful of steps to the last bit.
    """
    x = 1.4
    for _ in range(60):
        step = (np.sin(x) - x / _SQRT2) / (np.cos(x) - 1 / _SQRT2)
        x -= step
        if abs(step) <= 4 * np.finfo(float).eps * x:
            return float(x)
    raise AssertionError("Newton's iteration for the sinc half-power point did not converge")  # pragma: no cover


def record_limit_divisor(kind: str = "burst") -> float:
    """The c of :func:`record_limit`, ``Q_max = omega_d T / c``.

    Parameters
    ----------
    kind : {"burst", "sweep"}
        The record and its processing (see :func:`record_limit`).

    Returns
    -------
    float
        ``4 x_h = 5.5662`` for ``"burst"`` (``sin x_h / x_h = 1/sqrt 2``);
        ``2 u_h(0) = 6.9533`` for ``"sweep"`` (:func:`record_half_width`).
    """
    _checks.one_of("kind", kind, RECORD_KINDS, AnalysisError)
    return 4.0 * _sinc_half_power() if kind == "burst" else 2.0 * record_half_width(0.0)


@functools.lru_cache(maxsize=2)
def record_limit_excess(kind: str = "burst") -> float:
    """How far above :func:`record_limit` a record-limited Q_eff can go when omega_i moves off omega_i*.

    Parameters
    ----------
    kind : {"burst", "sweep"}
        As in :func:`record_limit`.

    Returns
    -------
    float
        1 for ``"burst"`` (the free record's peak is narrowest at zero net
        growth); ``u_h(0) / min_s u_h(s) = 1.094`` for ``"sweep"`` (the
        narrowest curve is at ``(omega_i - omega_i*) T = 2.147``).
    """
    _checks.one_of("kind", kind, RECORD_KINDS, AnalysisError)
    if kind == "burst":
        return 1.0
    # u_h(s) is unimodal on [0, 6] (minimum at s = 2.147); an error of 1e-8 in s is ~1e-16 in u_h
    _, narrowest = bracketed_minimum(record_half_width, 0.0, 6.0, xtol=1e-8)
    return record_half_width(0.0) / narrowest


def record_limit(omega_d, duration, kind: str = "burst"):
    """Q_eff of an undamped target displacement over a record: the finite-record bound.

    Parameters
    ----------
    omega_d : float or array_like
        Damped frequency of the mode, omega_r* [rad/s], > 0.
    duration : float or array_like
        Record length T [s], > 0 (broadcast against omega_d).
    kind : {"burst", "sweep"}
        How the curve is read. ``"burst"``: one transform of one record (a
        burst or an impact), whose target displacement after the load is a
        free oscillation over the record; ``"sweep"``: a continuous drive
        ``e^{-omega_i t} sin(omega0 t)`` from rest, one record per omega0,
        each read at its own drive frequency (one DTFT bin per run, the
        paper's sweep of section 2.3).

    Returns
    -------
    ndarray
        ``omega_d T / 5.5662`` (burst) or ``omega_d T / 6.9533`` (sweep).

    Notes
    -----
    At :math:`\\omega_i = \\omega_i^*` the target displacement z has no net
    damping, and the width of its peak is set by the record alone.

    *Burst.*  After the load, :math:`z = A\\sin(\\omega_d t + \\theta)`.  Over
    :math:`[0, T]`, near :math:`\\omega_d` and dropping the counter-rotating
    term (relative size :math:`\\sim 1/(\\omega_d T)`),

    .. math:: |Z(\\omega)| = \\frac{A}{2}\\left|\\int_0^T e^{i(\\omega_d - \\omega)t}\\,dt\\right|
              = \\frac{A T}{2}\\left|\\frac{\\sin x}{x}\\right|, \\qquad x = \\frac{(\\omega - \\omega_d) T}{2},

    which falls to :math:`1/\\sqrt2` of its peak at :math:`x_h = 1.39156`:
    the full half-power width is :math:`4 x_h / T = 5.5662/T` and
    :math:`Q_{max} = \\omega_d T / 5.5662`.  A z that decays or grows as
    :math:`e^{\\pm\\sigma t}` has the same peak shape either way (time
    reversal), and a wider one, so for a burst this is the largest Q_eff the
    record can show; the forced part during the burst shortens the free
    record and keeps Q_eff a little below it.

    *Sweep.*  Driven from rest at :math:`\\omega_0`, the undamped z has the
    Fourier coefficient at :math:`\\omega_0` of :func:`record_window`,
    :math:`\\propto T|\\varphi(iu)|`, :math:`u = (\\omega_d - \\omega_0)T`, with
    half-power half-width :math:`u_h(0) = 3.4767` in :math:`\\omega_0`: full
    width :math:`6.9533/T`, :math:`Q = \\omega_d T / 6.9533`
    (:func:`qeff_finite` at sigma = 0).  Unlike the burst's, this curve is
    not symmetric in the net growth rate: a slightly growing z is narrower,
    down to :math:`u_h = 3.177` at :math:`\\sigma T = 2.147` (the optimum
    shift of validation/DISCREPANCIES.md), so a sweep's largest Q_eff over
    omega_i is up to 9.4 % above this bound, at omega_i just above
    omega_i*.  Both are record-limited values: they measure T, not the mode.
    """
    c = record_limit_divisor(kind)
    omega_d = np.asarray(omega_d, dtype=float)
    T = np.asarray(duration, dtype=float)
    if not (np.all(np.isfinite(omega_d)) and np.all(omega_d > 0)):
        raise AnalysisError(f"omega_d must be finite and > 0 [rad/s], got {omega_d}")
    if not (np.all(np.isfinite(T)) and np.all(T > 0)):
        raise AnalysisError(f"duration must be finite and > 0 [s], got {duration!r}")
    return omega_d * T / c


def outgrown(omega_i_star, mode: int, omega_i: float) -> bool:
    """Whether another mode grows in z faster than ``mode`` at decay exponent ``omega_i``.

    Parameters
    ----------
    omega_i_star : array_like, shape (n_modes,)
        Optimal decay exponents omega_i*_j = zeta_j omega_j of the modes [rad/s].
    mode : int
        1-based mode whose Q_eff is measured.
    omega_i : float
        Decay exponent of the test [rad/s].

    Returns
    -------
    bool
        True when some mode j has ``omega_i*_j < omega_i`` and
        ``omega_i*_j < omega_i*_mode``: its free oscillation grows in z as
        ``e^{(omega_i - omega_i*_j) t}``, faster than the measured mode's, and
        dominates the record unless the measured mode is isolated (a modal
        filter or a band-pass of x) before the transform.
    """
    decay = np.asarray(omega_i_star, dtype=float)
    mode = _checks.count("mode", mode, 1, AnalysisError)
    if mode > decay.size:
        raise AnalysisError(f"mode must be in 1..{decay.size}, got {mode}")
    omega_i = _checks.finite("omega_i", omega_i, AnalysisError)
    others = np.delete(decay, mode - 1)
    return bool(np.any((others < decay[mode - 1]) & (others < omega_i)))
