"""Spectra and frequency-response functions of target signals.

A complex-frequency test applies ``F(t) = e^{-Omega t} f(t)`` and records
``x(t)``; the quantities of interest are the *target* signals (section 2.2)

.. math:: z(t) = T^{-1}[x](t) = e^{\\Omega t} x(t), \\qquad
          f(t) = T^{-1}[F](t) = e^{\\Omega t} F(t),

and the transfer function :math:`H(\\omega) = Z(\\omega) / F(\\omega)` of their
discrete-time Fourier transforms (eqs. 4-11, 4-3; eq. 4-4 printed upside down,
see REFERENCES.md).  Three ways to evaluate a transform of the samples
``x[n] = x(t0 + n dt)``:

* ``"fft"`` — the FFT on its own grid ``2 pi k / (n_fft dt)`` (full band);
* ``"czt"`` — the chirp-z transform on any uniform grid (a zoom FFT), exact;
* ``"dtft"`` — the sum :math:`\\sum_n w[n] x[n] e^{-i\\omega t_n}` evaluated
  directly at arbitrary frequencies.

The DTFT is defined at every frequency, so the grid may be far finer than
the FFT spacing ``2 pi / T`` (the resolution limit the paper ran into for the
acrylic beam).  A finer grid does not add information, but it samples the
transform of the finite record exactly and lets the half-power band edges be
located without interpolating across a coarse bin.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from .. import _checks
from ..errors import AnalysisError
from ..numerics.lazy import scipy_signal
from ..numerics.exponential import exp_scaled
from ..numerics.timegrid import RECORD_TOL, uniform_spacing

METHODS = ("auto", "fft", "czt", "dtft")
_DTFT_BLOCK = 2**22  # samples x frequencies per block of the direct DTFT
_RECTANGULAR = ("rectangular", "boxcar", "none")
LOAD_BAND_LEVEL = 0.1  # the load band: where |F| >= 10 % of its peak
LOAD_BAND_MIN_BINS = 8  # a single tone spans at most ~5.5 bins 2 pi/T at that level (sinc side lobes)
_LOAD_BAND_PADDING = 4


class NarrowbandLoadError(AnalysisError):
    """The load has energy in too few frequency bins for H = Z / F to exist away from them."""


# --------------------------------------------------------------------- helpers
def grid_spacing(t) -> tuple[float, float, int]:
    """Check that ``t`` is a uniform, increasing time grid; return ``(t0, dt, n)``.

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times [s], n >= 2.

    Returns
    -------
    t0 : float
        First sample time [s].
    dt : float
        Sampling interval [s].
    n : int
        Number of samples.

    Raises
    ------
    AnalysisError
        If ``t`` is not one-dimensional, not finite, not increasing, or its
        spacing deviates from uniform by more than 1e-3 dt anywhere
        (:data:`febeam.numerics.timegrid.RECORD_TOL`).
    """
    return uniform_spacing(t, tol=RECORD_TOL)


def _signal(name: str, x, n: int) -> np.ndarray:
    x = np.asarray(x)
    if x.shape != (n,):
        raise AnalysisError(f"{name} must have shape ({n},) like t, got {x.shape}")
    if not np.issubdtype(x.dtype, np.number):
        raise AnalysisError(f"{name} must be numeric, got dtype {x.dtype}")
    x = x.astype(complex if np.iscomplexobj(x) else float)
    if not np.all(np.isfinite(x)):
        raise AnalysisError(f"{name} contains NaN or inf samples")
    return x


def _window(window, n: int) -> tuple[np.ndarray, str]:
    if window is None or (isinstance(window, str) and window in _RECTANGULAR):
        return np.ones(n), "rectangular"
    if isinstance(window, (str, tuple)):
        try:
            w = scipy_signal().get_window(window, n, fftbins=False)
        except (ValueError, TypeError) as exc:
            raise AnalysisError(f"window {window!r} is not a scipy.signal window name: {exc}") from None
        return np.asarray(w, dtype=float), str(window)
    w = np.asarray(window, dtype=float)
    if w.shape != (n,):
        raise AnalysisError(f"window must be a name or an array of shape ({n},), got shape {w.shape}")
    if not np.all(np.isfinite(w)) or w.sum() <= 0:
        raise AnalysisError("window array must be finite with a positive sum")
    return w, "custom"


def _frf_window(window, n: int) -> None:
    if window is None or (isinstance(window, str) and window in _RECTANGULAR):
        return
    w, name = _window(window, n)
    if np.all(w == w[0]):
        return
    raise AnalysisError(
        f"window {name if name != 'custom' else 'array'!r} tapers both z and f: the ratio of the windowed spectra "
        "of a transient record is not its FRF (a symmetric taper is ~0 at t = 0, where a burst is, and Q_eff "
        "comes out wrong); H = Z / F needs window=None (rectangular): lengthen the record instead of tapering it"
    )


def _frequencies(omega, dt: float) -> np.ndarray:
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    if w.ndim != 1 or w.size == 0:
        raise AnalysisError(f"omega must be a non-empty 1-D array of frequencies [rad/s], got shape {w.shape}")
    if not np.all(np.isfinite(w)):
        raise AnalysisError("omega must be finite")
    nyquist = np.pi / dt
    if np.abs(w).max() > nyquist * (1 + 1e-12):
        raise AnalysisError(
            f"omega must lie within the Nyquist frequency pi/dt = {nyquist:.6g} rad/s, "
            f"got {np.abs(w).max():.6g} rad/s"
        )
    return w


def _is_uniform(w: np.ndarray) -> bool:
    if w.size < 3:
        return False
    d = np.diff(w)
    return bool(d[0] > 0 and np.all(np.abs(d - d.mean()) <= 1e-9 * abs(d.mean())))


def _dtft_direct(xw: np.ndarray, dt: float, w: np.ndarray) -> np.ndarray:
    n = xw.size
    out = np.empty(w.size, dtype=complex)
    k = np.arange(n)
    block = max(1, _DTFT_BLOCK // n)
    for s in range(0, w.size, block):
        ws = w[s:s + block]
        out[s:s + block] = np.exp(-1j * dt * np.outer(ws, k)) @ xw
    return out


def _fast_length(n: int) -> int:
    """The smallest 11-smooth integer >= n (a product of powers of 2, 3, 5, 7 and 11): an FFT length
    pocketfft transforms fast (the choice of :func:`scipy.fft.next_fast_len` for complex data)."""
    best = 1 << (n - 1).bit_length()  # the power of two
    p11 = 1
    while p11 < best:
        p7 = p11
        while p7 < best:
            p5 = p7
            while p5 < best:
                p3 = p5
                while p3 < best:
                    q = -(-n // p3)  # p3 times the smallest power of two >= n / p3
                    best = min(best, p3 << (q - 1).bit_length())
                    p3 *= 3
                p5 *= 5
            p7 *= 7
        p11 *= 11
    return best


class _ChirpZ:
    """The chirp z-transform :math:`X_k = \\sum_{n<N} x_n a^{-n} w^{nk}`, k < m, by Bluestein's FFT convolution.

    The arithmetic of :class:`scipy.signal.CZT` (scipy 1.17), step for step, on :mod:`numpy.fft` (the
    pocketfft scipy.fft also runs): without importing scipy.signal, which takes about a second (it pulls
    in scipy.stats), nor scipy.fft, which pulls in scipy.special (0.07 s), neither of which anything else
    of a run needs.
    """

    def __init__(self, n: int, m: int, w: complex, a: complex) -> None:
        k = np.arange(max(m, n), dtype=np.min_scalar_type(-max(m, n) ** 2))
        wk2 = w ** (k**2 / 2.0)
        a = 1.0 * a
        self._nfft = _fast_length(n + m - 1)
        self._awk2 = a ** -k[:n] * wk2[:n]
        self._fwk2 = np.fft.fft(1 / np.hstack((wk2[n - 1:0:-1], wk2[:m])), self._nfft)
        self._wk2 = wk2[:m]
        self._yidx = slice(n - 1, n + m - 1)

    def __call__(self, x: np.ndarray) -> np.ndarray:
        y = np.fft.ifft(self._fwk2 * np.fft.fft(x * self._awk2, self._nfft))
        return y[..., self._yidx] * self._wk2


@functools.lru_cache(maxsize=16)
def _czt_plan(n: int, m: int, w: complex, a: complex) -> _ChirpZ:
    """The chirp z-transform plan (its chirp and FFT kernel) for repeated transforms on one grid."""
    return _ChirpZ(n, m, w, a)


def _dtft_czt(xw: np.ndarray, dt: float, w: np.ndarray) -> np.ndarray:
    step = (w[-1] - w[0]) / (w.size - 1)
    return _czt_plan(xw.size, w.size, complex(np.exp(-1j * step * dt)), complex(np.exp(1j * w[0] * dt)))(xw)


# --------------------------------------------------------------------- results
@dataclass(frozen=True, eq=False)
class Spectrum:
    """Discrete-time Fourier transform of one sampled signal.

    Attributes
    ----------
    omega : ndarray, shape (n_freq,)
        Frequencies [rad/s].
    dft : ndarray, complex, shape (n_freq,)
        :math:`\\sum_n w[n] x[n] e^{-i\\omega t_n}` (signal units).
    window_sum : float
        :math:`\\sum_n w[n]` (the number of samples for a rectangular window).
    dt : float
        Sampling interval [s].
    record_length : float
        ``n dt`` [s].
    method : str
        ``"fft"``, ``"czt"`` or ``"dtft"``.
    window : str
        Window name.
    """

    omega: np.ndarray
    dft: np.ndarray
    window_sum: float
    dt: float
    record_length: float
    method: str
    window: str

    @property
    def transform(self) -> np.ndarray:
        """``dft * dt``: the continuous Fourier transform of the record [signal s]."""
        return self.dft * self.dt

    @property
    def amplitude(self) -> np.ndarray:
        """``2 |dft| / window_sum``: the amplitude of a sinusoid at each frequency (signal units)."""
        return 2.0 * np.abs(self.dft) / self.window_sum

    @property
    def resolution(self) -> float:
        """FFT bin spacing ``2 pi / record_length`` [rad/s]."""
        return 2.0 * np.pi / self.record_length

    def __repr__(self) -> str:
        return (f"Spectrum({self.omega.size} frequencies {self.omega[0]:.6g}..{self.omega[-1]:.6g} rad/s, "
                f"T={self.record_length:.6g} s, method={self.method!r}, window={self.window!r})")


@dataclass(frozen=True, eq=False)
class FRF:
    """Frequency-response function ``H = Z / F`` of target signals.

    Attributes
    ----------
    omega : ndarray, shape (n_freq,)
        Frequencies [rad/s].
    H : ndarray, complex, shape (n_freq,)
        Transfer function, response units per load unit (m/N for a force).
    response : Spectrum
        Spectrum ``Z`` of the target response ``z = e^{omega_i t} x``.
    load : Spectrum
        Spectrum ``F`` of the target load ``f = e^{omega_i t} F``.
    omega_i : float
        Decay exponent removed from both signals [rad/s].
    record_length : float
        Record length [s].
    method, window : str
        How the spectra were evaluated.
    """

    omega: np.ndarray
    H: np.ndarray
    response: Spectrum
    load: Spectrum
    omega_i: float
    record_length: float
    method: str
    window: str

    @property
    def magnitude(self) -> np.ndarray:
        """``|H|`` (the amplitude magnification factor beta of eq. 4-4, read as |Z/F|)."""
        return np.abs(self.H)

    @property
    def load_level(self) -> np.ndarray:
        """``|F| / max|F|``: where this is small, ``H`` is the ratio of two small numbers."""
        a = np.abs(self.load.dft)
        return a / a.max()

    def __repr__(self) -> str:
        return (f"FRF({self.omega.size} frequencies {self.omega[0]:.6g}..{self.omega[-1]:.6g} rad/s, "
                f"omega_i={self.omega_i:.6g} rad/s, T={self.record_length:.6g} s, method={self.method!r})")


@dataclass(frozen=True, eq=False)
class LoadBand:
    """Frequency band in which a target load has energy.

    Attributes
    ----------
    omega_low, omega_high : float
        Lowest and highest frequency of the 4x zero-padded FFT with
        ``|F| >= level * max|F|`` [rad/s].
    resolution : float
        FFT bin spacing ``2 pi / T`` of the record [rad/s].
    level : float
        Fraction of the peak that defines the band.
    omega_i : float
        Decay exponent removed from the load [rad/s].
    """

    omega_low: float
    omega_high: float
    resolution: float
    level: float
    omega_i: float

    @property
    def width(self) -> float:
        """``omega_high - omega_low`` [rad/s]."""
        return self.omega_high - self.omega_low

    @property
    def n_bins(self) -> float:
        """``width / resolution``: the band's span in FFT bins."""
        return self.width / self.resolution

    def __repr__(self) -> str:
        return (f"LoadBand({self.omega_low:.6g}..{self.omega_high:.6g} rad/s, {self.n_bins:.4g} bins of "
                f"{self.resolution:.4g} rad/s, level={self.level:g}, omega_i={self.omega_i:g} rad/s)")


# --------------------------------------------------------------------- analyses
def target_signal(t, x, omega_i: float) -> np.ndarray:
    """The target signal ``T^{-1}[x] = e^{omega_i t} x(t)``.

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times [s] (the excitation starts at t = 0).
    x : array_like, shape (n,)
        Recorded signal (displacement [m] or load [N]).
    omega_i : float
        Decay exponent of the excitation [rad/s].

    Returns
    -------
    ndarray, shape (n,)
        ``e^{omega_i t} x``.

    Notes
    -----
    Section 2.2: :math:`z(t) = T_\\Omega^{-1}[x(t)] = e^{\\Omega t} x(t)`.
    """
    t = np.asarray(t, dtype=float)
    omega_i = _checks.finite("omega_i", omega_i, AnalysisError)
    x = _signal("x", x, t.size)
    return exp_scaled(t, x, omega_i)


def spectrum(t, x, omega=None, *, method: str = "auto", window=None, n_fft: int | None = None) -> Spectrum:
    """Discrete-time Fourier transform of a uniformly sampled signal.

    Parameters
    ----------
    t : array_like, shape (n,)
        Uniform sample times [s].
    x : array_like, shape (n,)
        Samples.
    omega : array_like, shape (n_freq,), optional
        Frequencies [rad/s], within the Nyquist frequency ``pi/dt``.
        Omitted: the FFT grid ``2 pi k / (n_fft dt)``, k = 0 .. n_fft/2.
    method : {"auto", "fft", "czt", "dtft"}
        ``"auto"``: FFT without ``omega``; chirp-z on a uniform grid of 16 or
        more points; direct DTFT otherwise.  ``"fft"`` needs ``omega=None``;
        ``"czt"`` needs a uniform ``omega``.
    window : str, tuple or array_like, optional
        A scipy.signal window name (``"hann"``, ``("tukey", 0.1)``) or an
        array of shape (n,).  Default: rectangular.
    n_fft : int, optional
        FFT length (>= n, zero padding) for ``method="fft"``.

    Returns
    -------
    Spectrum

    Notes
    -----
    Eq. 4-11: :math:`X(\\omega) = \\sum_{n=0}^{N-1} w[n]\\, x[n]\\, e^{-i\\omega t_n}`
    with :math:`t_n = t_0 + n\\,\\Delta t`; the chirp-z transform evaluates the
    same sum on :math:`\\omega_k = \\omega_0 + k\\,\\delta\\omega`.
    """
    _checks.one_of("method", method, METHODS, AnalysisError)
    t0, dt, n = grid_spacing(t)
    x = _signal("x", x, n)
    w, wname = _window(window, n)
    xw = x * w
    if method == "auto":
        if omega is None:
            method = "fft"
        else:
            grid = _frequencies(omega, dt)
            method = "czt" if grid.size >= 16 and _is_uniform(grid) else "dtft"
    if method == "fft":
        if omega is not None:
            raise AnalysisError("method='fft' evaluates the FFT grid: leave omega unset, or use method='czt'/'dtft'")
        n_fft = n if n_fft is None else _checks.count("n_fft", n_fft, n, AnalysisError)
        grid = 2.0 * np.pi * np.fft.rfftfreq(n_fft, dt)
        dft = np.fft.rfft(xw, n_fft) if not np.iscomplexobj(xw) else np.fft.fft(xw, n_fft)[: grid.size]
    else:
        if omega is None:
            raise AnalysisError(f"method={method!r} needs omega, the frequencies to evaluate [rad/s]")
        if n_fft is not None:
            raise AnalysisError(f"n_fft applies to method='fft' only, got n_fft={n_fft!r} with method={method!r}")
        grid = _frequencies(omega, dt)
        if method == "czt":
            if grid.size == 1 or not _is_uniform(grid) and grid.size > 2:
                raise AnalysisError("method='czt' needs a uniform, increasing omega grid of >= 2 points; use 'dtft'")
            dft = _dtft_czt(xw, dt, grid) if grid.size > 2 else _dtft_direct(xw, dt, grid)
        else:
            dft = _dtft_direct(xw, dt, grid)
    if t0 != 0.0:
        dft = dft * np.exp(-1j * grid * t0)
    grid.setflags(write=False)
    dft.setflags(write=False)
    return Spectrum(grid, dft, float(w.sum()), dt, n * dt, method, wname)


def load_band(t, load, omega_i: float = 0.0, *, level: float = LOAD_BAND_LEVEL,
              min_bins: float = LOAD_BAND_MIN_BINS) -> LoadBand:
    """Band of the target load's spectrum, refusing loads too narrow to give an FRF.

    Parameters
    ----------
    t : array_like, shape (n,)
        Uniform sample times [s]; the excitation starts at t = 0.
    load : array_like, shape (n,)
        Applied excitation ``F(t)`` as recorded [N] (or base acceleration [m/s^2]).
    omega_i : float
        Decay exponent [rad/s]: the band is that of ``f = e^{omega_i t} F``.
    level : float
        The band holds the frequencies with ``|F| >= level * max|F|``, 0 < level < 1,
        read off the FFT zero-padded to 4 n samples (spacing ``2 pi / 4T``).
    min_bins : float
        Least span of the band in FFT bins ``2 pi / T``; 0 accepts any band.

    Returns
    -------
    LoadBand

    Raises
    ------
    NarrowbandLoadError
        If the band spans fewer than ``min_bins`` bins: a single-frequency
        (continuous) drive, whose record has no transfer function away from
        the drive frequency.  Measure Q_eff with one record per drive
        frequency instead (:func:`febeam.sweep.sweep`).

    Notes
    -----
    :math:`H(\\omega) = Z(\\omega)/F(\\omega)` is the transfer function only where
    :math:`F(\\omega)` carries the load; elsewhere it is the ratio of two leakage
    side lobes.  A sinusoid :math:`\\sin\\omega_0 t` of length T has
    :math:`|F| \\propto |\\mathrm{sinc}((\\omega-\\omega_0)T/2)|`, which exceeds 10 % of
    its peak only within about 2.5 bins either side of :math:`\\omega_0`
    (side lobes :math:`2/(3\\pi)`, :math:`2/(5\\pi)`, then :math:`2/(7\\pi) < 0.1`).
    On the unpadded grid a peak between two bins reads 2/pi low and lets two
    more side lobes over the level; the zero-padded grid reads it within 2.6 %.
    A tone then spans at most about 5.5 bins, so the default ``min_bins = 8``
    separates it from a burst or broadband load (a 10-cycle burst spans ~150).
    """
    level = _checks.finite("level", level, AnalysisError)
    if not 0 < level < 1:
        raise AnalysisError(f"level must satisfy 0 < level < 1, got {level}")
    min_bins = _checks.non_negative("min_bins", min_bins, AnalysisError)
    omega_i = _checks.finite("omega_i", omega_i, AnalysisError)
    f = target_signal(t, load, omega_i)
    # 4x zero padding samples every peak within 1/8 bin (scalloping <= 2.6 %), so the band is measured
    # against the true peak, not against a peak that fell between two bins
    F = spectrum(t, f, n_fft=_LOAD_BAND_PADDING * f.size)
    a = np.abs(F.dft)
    if not a.max() > 0:
        raise AnalysisError("the load is zero throughout the record: no transfer function to measure")
    band = F.omega[a >= level * a.max()]
    out = LoadBand(float(band.min()), float(band.max()), F.resolution, level, omega_i)
    if out.n_bins < min_bins:
        raise NarrowbandLoadError(
            f"the load spectrum above {level:g} of its peak spans {out.omega_low:.6g}..{out.omega_high:.6g} rad/s, "
            f"{out.n_bins:.3g} bins of 2 pi/T = {out.resolution:.4g} rad/s (fewer than min_bins = {min_bins:g}): "
            "a single-frequency (continuous) drive has no FRF away from its frequency, so no Q_eff can be read "
            "from this record; measure one record per drive frequency (a sweep) instead"
        )
    return out


def frf(t, load, response, omega_i: float = 0.0, omega=None, *, method: str = "auto", window=None,
        n_fft: int | None = None) -> FRF:
    """Transfer function of the target signals, ``H(omega) = Z(omega) / F(omega)``.

    Parameters
    ----------
    t : array_like, shape (n,)
        Uniform sample times [s]; the excitation starts at t = 0.
    load : array_like, shape (n,)
        Applied excitation ``F(t)`` as recorded [N] (or base acceleration [m/s^2]).
    response : array_like, shape (n,)
        Recorded response ``x(t)`` [m].
    omega_i : float
        Decay exponent of the excitation [rad/s]; both signals are multiplied
        by ``e^{omega_i t}``.  0 gives the ordinary FRF.
    omega : array_like, shape (n_freq,), optional
        Frequencies [rad/s]; default the FFT grid.
    method, n_fft
        As in :func:`spectrum`.
    window : None or "rectangular"
        Only the rectangular window (none) is accepted; see Notes.

    Returns
    -------
    FRF

    Raises
    ------
    AnalysisError
        If the load spectrum vanishes at a requested frequency, or ``window``
        is a taper.

    Notes
    -----
    Eqs. 4-2 to 4-4 (with eq. 4-4 read as :math:`\\beta = |Z/F_a|`):

    .. math:: H(\\omega) = \\frac{\\sum_n e^{\\Omega t_n} x_n e^{-i\\omega t_n}}
                               {\\sum_n e^{\\Omega t_n} F_n e^{-i\\omega t_n}}.

    No taper: the ratio of two windowed spectra :math:`\\mathcal{F}[w z] / \\mathcal{F}[w f]`
    is the FRF only if :math:`w z` were the response to :math:`w f`, which it
    is not for a transient record.  A symmetric taper (Hann, Hamming, Tukey,
    ...) is near 0 at t = 0, where a burst load lives, and near its peak where
    the free decay is: the ratio then describes a slower decay, and Q_eff
    comes out wrong (about doubled for a 10-cycle burst on the SDOF of
    Table 1).  Tapers belong to :func:`spectrum` of steady signals.
    """
    omega_i = _checks.finite("omega_i", omega_i, AnalysisError)
    _, _, n = grid_spacing(t)
    _frf_window(window, n)
    z = target_signal(t, response, omega_i)
    f = target_signal(t, load, omega_i)
    Z = spectrum(t, z, omega, method=method, window=window, n_fft=n_fft)
    F = spectrum(t, f, omega, method=method, window=window, n_fft=n_fft)
    if np.any(F.dft == 0):
        bad = Z.omega[np.argmax(F.dft == 0)]
        raise AnalysisError(f"the load spectrum is exactly zero at omega = {bad:.6g} rad/s: H is undefined there")
    H = Z.dft / F.dft
    H.setflags(write=False)
    return FRF(Z.omega, H, Z, F, omega_i, Z.record_length, Z.method, Z.window)


def drive_amplitude(t, signal, omega0, *, window=None, bin: str = "exact") -> np.ndarray:
    """Amplitude of ``signal`` at the driving frequency (the paper's per-omega0 sweep value).

    Parameters
    ----------
    t : array_like, shape (n,)
        Uniform sample times [s].
    signal : array_like, shape (n,)
        A target signal ``z(t)`` [m].
    omega0 : float or array_like, shape (n_freq,)
        Driving frequencies [rad/s].
    window : optional
        As in :func:`spectrum`.
    bin : {"exact", "nearest"}
        ``"exact"`` evaluates the DTFT at ``omega0`` itself; ``"nearest"``
        reads the nearest FFT bin ``2 pi k / T`` (what an FFT of the record
        gives; off-bin frequencies lose up to 36 % to scalloping).

    Returns
    -------
    ndarray, shape (n_freq,)
        ``2 |X(omega0)| / sum(w)`` (signal units).  Divided by the force
        amplitude F0 this is the magnification factor beta of eq. 3-3.
    """
    _checks.one_of("bin", bin, ("exact", "nearest"), AnalysisError)
    _, dt, n = grid_spacing(t)
    w0 = _frequencies(omega0, dt)
    if bin == "nearest":
        df = 2 * np.pi / (n * dt)
        w0 = np.round(w0 / df) * df
    return spectrum(t, signal, w0, method="dtft", window=window).amplitude
