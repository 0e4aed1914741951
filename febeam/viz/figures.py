"""Matplotlib figures: the paper's plots and pictures of a model.

Every ``*_plot`` function draws one result on an optional Axes and returns
the Figure (a new one, made without pyplot's global state, when ``ax`` is
None).  Axes carry units; legends say what each curve is.

* :func:`frf_plot` -- normalised amplitude-frequency curves for several
  omega_i (Fig. 3-1a, 2-4a, 4-4, 4-6 of the paper);
* :func:`qeff_omega_i_plot` -- Q_eff against omega_i (Fig. 3-1b);
* :func:`qeff_record_length_plot` -- Q_eff at omega_i* against record length (Fig. 2-7);
* :func:`envelope_plot` -- displacement, its Hilbert envelope and the
  X_max / t_max marks (Fig. 3-3, eq. 2-18);
* :func:`response_plot` -- x, z, F and f of one simulation;
* :func:`mode_shapes_plot`, :func:`pole_map_plot`, :func:`convergence_plot`.

A new Figure has fixed margins (:func:`fixed_figure`), not a layout engine,
so that a save draws it once.  A line with many more samples than its Axes
has columns at :data:`LINE_RESOLUTION` is drawn from the first, last, lowest
and highest sample of each column
(:func:`~febeam.viz.line_extremes.column_extremes`): the same picture, every
extreme kept; ``get_lines()`` then holds those samples.  Each Axes is
finished by :func:`finish_axes`: log tick labels as plain text (10⁻⁹, not
mathtext), tick locations in the view only.  :func:`save_figure` draws
unhinted glyphs and encodes the PNG itself (:func:`png_bytes`).
"""

from __future__ import annotations

import functools
import math
import os
import re
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ..io.atomic import atomic_path, write_bytes
from ..errors import AnalysisError
from ..model.system import LinearSystem
from ..numerics.analytic import hilbert_envelope
from .rerun_log import FrfCurve, Trace
from .shapes import smooth_deflection


#: Long lines are reduced to what this resolution can show (:func:`~febeam.viz.line_extremes.column_extremes`),
#: in columns per inch of the Axes' width [1/in]: twice the 150 dpi of :func:`save_figure`, so the saved
#: line is the one drawn from every sample (every extreme kept), and a zoom of 2x in a viewer still is.
LINE_RESOLUTION = 300

#: Default margins of a one-Axes figure [in]: left, right, bottom, top (room for the y tick labels of up to
#: six characters and the axis label, the x labels, a title).
MARGINS = (0.9, 0.2, 0.55, 0.32)


def fixed_figure(figsize, margins=MARGINS):
    """A Figure with fixed margins [in] (left, right, bottom, top) and no layout engine.

    A layout engine (constrained or tight) measures every text before each
    save, which draws the figure twice and costs more than the drawing
    itself; the margins here are fixed for the labels each figure carries.
    """
    from matplotlib.figure import Figure

    w, h = figsize
    left, right, bottom, top = margins
    fig = Figure(figsize=figsize)
    fig.subplots_adjust(left=left / w, right=1 - right / w, bottom=bottom / h, top=1 - top / h)
    return fig


def _axes(ax=None, figsize=(6.4, 4.2), margins=MARGINS):
    if ax is not None:
        return ax
    return fixed_figure(figsize, margins).add_subplot()


def _title(ax, text: str, **kw):
    """Set the title at its place above the Axes (y = 1): not moved after measuring the tick labels, which costs a
    pass over them at every draw and is needed only for ticks on top."""
    return ax.set_title(text, y=1.0, **kw)


def _below(ax, points: float):
    """Transform of Axes coordinates shifted down by ``points`` [pt]: text under the x axis at a fixed distance."""
    from matplotlib.transforms import ScaledTranslation

    return ax.transAxes + ScaledTranslation(0.0, -points / 72.0, ax.figure.dpi_scale_trans)


_SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")
#: A mathtext label of matplotlib's log formatter: $\mathdefault{[-][c\times]b^{e}}$ or $\mathdefault{[-]v}$.
_MATH_POWER = re.compile(r"\$\\mathdefault\{(-?)(?:([0-9.e+]+)\\times)?([0-9.]+)\^\{(-?[0-9]+)\}\}\$")
_MATH_PLAIN = re.compile(r"\$\\mathdefault\{(-?)([0-9.e+]+)\}\$")


def plain_power(text: str) -> str:
    r"""A tick label of matplotlib's log formatter (mathtext) as plain Unicode text.

    ``$\mathdefault{10^{-9}}$`` is ``10⁻⁹``, ``$\mathdefault{2\times10^{3}}$``
    is ``2×10³``, ``$\mathdefault{-1}$`` is ``−1`` (the minus sign of
    matplotlib's other tick labels); any other text is returned as it is.
    DejaVu Sans draws the superscript digits, and plain text needs no
    mathtext parse at each draw.
    """
    m = _MATH_POWER.fullmatch(text)
    if m is not None:
        sign, coeff, base, exponent = m.groups()
        return ("−" if sign else "") + (f"{coeff}×" if coeff else "") + base + exponent.translate(_SUPERSCRIPT)
    m = _MATH_PLAIN.fullmatch(text)
    if m is not None:
        return ("−" if m[1] else "") + m[2]
    return text


@functools.cache
def _plain_log_formatter():
    from matplotlib.ticker import LogFormatterSciNotation

    class PlainLogFormatter(LogFormatterSciNotation):
        """The labels of :class:`~matplotlib.ticker.LogFormatterSciNotation` as plain text (:func:`plain_power`)."""

        def __call__(self, x, pos=None):
            return plain_power(super().__call__(x, pos))

    return PlainLogFormatter


def plain_log_labels(ax) -> None:
    """Label the log axes of ``ax`` as matplotlib does, in plain Unicode text (10⁻⁹) instead of mathtext.

    The same ticks get the same labels (matplotlib's choice of which to
    label is kept); only the text's source differs.  The mathtext parse of
    the labels (pyparsing) was about 100 ms of the 460 ms of
    ``response_omega_i_0.png`` of ``febeam run`` (measured).  Axes that
    are not logarithmic, or whose formatters were set by the caller, are
    left alone.
    """
    from matplotlib.ticker import LogFormatterSciNotation

    cls = _plain_log_formatter()
    for axis in (ax.xaxis, ax.yaxis):
        if axis.get_scale() != "log":
            continue
        base = axis.get_transform().base
        for get, put in ((axis.get_major_formatter, axis.set_major_formatter),
                         (axis.get_minor_formatter, axis.set_minor_formatter)):
            old = get()
            if type(old) is LogFormatterSciNotation:
                put(cls(base, labelOnlyBase=old.labelOnlyBase, minor_thresholds=old.minor_thresholds,
                        linthresh=old._linthresh))


#: A log axis whose decades are shorter than this [in] gets no minor ticks: its eight minor grid lines in
#: under 10 mm merge into grey bands (the envelope panel of the response figures: 0.22 in a decade); one tick
#: costs about 1 ms to build and draw (measured).
LOG_MINOR_MIN_DECADE = 0.4


@functools.cache
def _in_view_locator():
    from matplotlib.ticker import Locator

    class InViewLocator(Locator):
        """Another locator's ticks inside the view interval only (matplotlib draws no others, but makes an
        object of five artists for every location a locator returns: 2 of 8 on a linear axis are outside);
        none when ``min_decade`` [in] is given and a decade of the (log) axis is shorter."""

        def __init__(self, inner, min_decade=None):
            self.inner = inner
            self.min_decade = min_decade

        def set_axis(self, axis):
            super().set_axis(axis)
            self.inner.set_axis(axis)

        def __call__(self):
            locs = np.asarray(self.inner(), dtype=float)
            if self.axis is None or locs.size == 0:
                return locs
            # the test of Axis._update_ticks, in the scale's coordinates, with a wider tolerance: a tick it
            # draws is never dropped here
            ends = np.sort(self.axis.get_transform().transform(np.asarray(self.axis.get_view_interval(), float)))
            with np.errstate(invalid="ignore", divide="ignore"):
                at = self.axis.get_transform().transform(locs)
            if self.min_decade is not None and self._decade_length(ends[1] - ends[0]) < self.min_decade:
                return locs[:0]
            tol = 1e-6 * (ends[1] - ends[0]) if np.isfinite(ends).all() else 0.0
            keep = ~((at < ends[0] - tol) | (at > ends[1] + tol))  # nan (a masked location) is kept
            return locs[keep]

        def _decade_length(self, decades: float) -> float:
            """Length [in] of one decade (one unit of the log scale's coordinates) of the axis."""
            axes = self.axis.axes
            side = axes.bbox.width if self.axis.axis_name == "x" else axes.bbox.height
            return side / axes.get_figure(root=True).dpi / decades if np.isfinite(decades) and decades > 0 else np.inf

        def tick_values(self, vmin, vmax):
            return self.inner.tick_values(vmin, vmax)

        def view_limits(self, vmin, vmax):
            return self.inner.view_limits(vmin, vmax)

        def nonsingular(self, v0, v1):
            return self.inner.nonsingular(v0, v1)

        def set_params(self, **kwargs):
            self.inner.set_params(**kwargs)

    return InViewLocator


def ticks_in_view(ax) -> None:
    """Give the axes of ``ax`` only the tick locations inside their view: the same ticks are drawn.

    matplotlib builds a tick (its marks, grid line and labels) for every
    location its locator returns and then draws those in the view; building
    them is a seventh of the CPU of ``febeam run``'s figures (sampled), and
    MaxNLocator returns one location beyond each end.  A log axis also loses its minor ticks
    where a decade is shorter than :data:`LOG_MINOR_MIN_DECADE` (checked at
    each draw, on the limits and size then).  Call it after the scales are set.
    """
    from matplotlib.ticker import NullLocator

    cls = _in_view_locator()
    for axis in (ax.xaxis, ax.yaxis):
        for get, put in ((axis.get_major_locator, axis.set_major_locator),
                         (axis.get_minor_locator, axis.set_minor_locator)):
            old = get()
            if not isinstance(old, (NullLocator, cls)):  # shared axes share their locators: wrapped once
                minor_log = get == axis.get_minor_locator and axis.get_scale() == "log"
                put(cls(old, LOG_MINOR_MIN_DECADE if minor_log else None))


def finish_axes(ax) -> None:
    """The last step of every figure on each of its Axes: :func:`plain_log_labels`, then :func:`ticks_in_view`."""
    plain_log_labels(ax)
    ticks_in_view(ax)


def _wrap_if_needed(text, slack: float = 0.98):
    """Let matplotlib wrap ``text`` at the figure's edge only if a line of it is too long to fit; return ``text``.

    A wrapped Text measures its words again at each draw, line by growing
    line (a fifth of the draw of ``envelope.png`` for a one-line note,
    measured); a line that fits in ``slack`` of the room matplotlib's
    wrapping allows it (to the figure's edge on the side away from the
    alignment point) is left as it is, as matplotlib would leave it.
    """
    from matplotlib.textpath import text_to_path

    fig = text.get_figure(root=True)
    x = text.get_transform().transform(text.get_position())[0] / fig.dpi  # [in] from the figure's left edge
    w = fig.get_figwidth()
    room = {"left": w - x, "right": x}.get(text.get_horizontalalignment(), 2 * min(x, w - x))
    prop = text.get_fontproperties()
    longest = max(text_to_path.get_text_width_height_descent(line, prop, ismath=False)[0]
                  for line in text.get_text().split("\n")) / 72.0  # [pt] -> [in]
    text.set_wrap(longest > slack * room)
    return text


def _plot(ax, x, y, *args, **kw):
    """``ax.plot(x, y, ...)`` of a line reduced to its per-column extremes when it has many more samples than
    the Axes has columns at :data:`LINE_RESOLUTION` (the drawing is the same; the Agg time is not)."""
    from .line_extremes import column_extremes

    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    columns = max(1, int(np.ceil(ax.get_position().width * ax.figure.get_figwidth() * LINE_RESOLUTION)))
    if len(x) > 8 * columns:  # at most 4 samples per column are kept: reduce when that at least halves the line
        keep = column_extremes(x, y, columns)
        x, y = x[keep], y[keep]
    return ax.plot(x, y, *args, **kw)


#: Settings of :func:`save_figure`'s draw, local to it (the caller's rcParams are left alone): glyphs drawn
#: without hinting, which costs a fifth less of the draw (measured on the figures of ``febeam run``); at 150 dpi
#: the text reads the same, a shade lighter.
SAVE_RC = {"text.hinting": "no_hinting"}


def save_figure(fig, path: str | os.PathLike, dpi: int = 150) -> Path:
    """Save ``fig`` atomically (temporary name, then rename); the suffix picks the format.

    The figure is drawn with :data:`SAVE_RC`.  A PNG is encoded by
    :func:`png_bytes` (zlib level 1, every row filtered "Up"): a third of
    the time of matplotlib's writer (PIL, which tries five filters on each
    row), for files of about the same size; the pixels are the same.  Where
    the caller's rcParams crop saved figures (``savefig.bbox``), matplotlib
    writes the PNG, cropped, as before.
    """
    import matplotlib as mpl

    path = Path(path)
    fmt = path.suffix.lstrip(".").lower() or "png"
    with mpl.rc_context(SAVE_RC):
        if fmt != "png" or mpl.rcParams["savefig.bbox"] is not None:
            with atomic_path(path) as tmp:
                fig.savefig(tmp, dpi=dpi, format=fmt,
                            **({"pil_kwargs": {"compress_level": 1}} if fmt == "png" else {}))
            return path
        rgba = figure_pixels(fig, dpi)
    return write_bytes(path, png_bytes(rgba, dpi=dpi, software=f"Matplotlib version{mpl.__version__}, "
                                                                 "https://matplotlib.org/"))


def figure_pixels(fig, dpi: float) -> np.ndarray:
    """``fig`` drawn by Agg at ``dpi`` [1/in]: its pixels, shape (height, width, 4), uint8 RGBA, top row first."""
    import io

    buf = io.BytesIO()
    fig.savefig(buf, dpi=dpi, format="rgba")
    data = np.frombuffer(buf.getbuffer(), dtype=np.uint8)
    # Agg's canvas is the figure's size in pixels, truncated (RendererAgg takes int(width), int(height))
    w, h = int(fig.get_figwidth() * dpi), int(fig.get_figheight() * dpi)
    if data.size != 4 * w * h:
        raise AnalysisError(f"the figure drew {data.size} bytes, not the {w} x {h} x 4 of its size at {dpi} dpi")
    return data.reshape(h, w, 4)


def png_bytes(rgba, *, dpi: float | None = None, software: str | None = None, level: int = 1) -> bytes:
    """An image as PNG file contents: 8-bit RGBA, each row filtered "Up" (its difference to the row above).

    Parameters
    ----------
    rgba : array_like of uint8, shape (height, width, 4)
        Pixels, top row first.
    dpi : float, optional
        Resolution [1/in], written to the file (pHYs, in pixels per metre).
    software : str, optional
        The file's "Software" text.
    level : int
        zlib compression level, 0-9.

    Returns
    -------
    bytes

    Notes
    -----
    On figures (large white areas, horizontal and vertical lines) "Up" alone
    compresses about as well as the per-row choice among the five PNG
    filters, at a fraction of the time: the filtering is one vectorised
    subtraction (modulo 256, as PNG defines it).
    """
    import struct
    import zlib

    a = np.asarray(rgba)
    if a.dtype != np.uint8 or a.ndim != 3 or a.shape[2] != 4 or a.shape[0] < 1 or a.shape[1] < 1:
        raise AnalysisError(f"rgba must be uint8 of shape (height, width, 4), got {a.dtype} {a.shape}")
    if int(level) != level or not 0 <= level <= 9:
        raise AnalysisError(f"level must be a whole number 0-9, got {level!r}")
    h, w = a.shape[:2]
    rows = a.reshape(h, 4 * w)
    lines = np.empty((h, 4 * w + 1), dtype=np.uint8)
    lines[:, 0] = 2  # filter type Up; the first row's "above" is zeros, so it is the row itself
    lines[0, 1:] = rows[0]
    np.subtract(rows[1:], rows[:-1], out=lines[1:, 1:])  # uint8: modulo 256

    def chunk(kind: bytes, body: bytes) -> bytes:
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))

    parts = [b"\x89PNG\r\n\x1a\n", chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0))]
    if dpi is not None:
        per_metre = round(dpi / 0.0254)
        parts.append(chunk(b"pHYs", struct.pack(">IIB", per_metre, per_metre, 1)))
    if software:
        parts.append(chunk(b"tEXt", b"Software\0" + software.encode("latin-1", "replace")))
    parts += [chunk(b"IDAT", zlib.compress(lines, level)), chunk(b"IEND", b"")]
    return b"".join(parts)


def _1d(name: str, v, n: int | None = None) -> np.ndarray:
    v = np.asarray(v, dtype=float)
    if v.ndim != 1 or (n is not None and len(v) != n):
        want = f"({n},)" if n is not None else "1-D"
        raise AnalysisError(f"{name} must have shape {want}, got {v.shape}")
    return v


# --------------------------------------------------------- the paper's figures
def frf_plot(curves: Sequence[FrfCurve], ax=None, *, normalise: bool = True, omega_r: float | None = None,
             record_length: float | None = None, inset: bool = True):
    """Amplitude-frequency curves |H(omega)| for several decay exponents.

    Parameters
    ----------
    curves : sequence of FrfCurve
        One curve per omega_i (frequencies [rad/s], |H| [m/N]).
    ax : matplotlib Axes, optional
    normalise : bool
        Divide each curve by its peak (as the paper's figures do).
    omega_r : float, optional
        Damped frequency of the target mode [rad/s], marked by a dotted line.
    record_length : float, optional
        Record length T [s] of the signals the curves come from: the figure
        states T, the record's resolution 2 pi / T [rad/s] and the grid step,
        and that the side lobes of a curve whose z does not decay come from
        the finite record, not from damping.
    inset : bool
        Draw the sharpest curve (highest Q_eff, with ``omega_peak`` and
        ``bandwidth`` known) again, zoomed on its peak +- 4 half-power widths.

    Returns
    -------
    matplotlib.figure.Figure
    """
    noted = record_length is not None
    ax = _axes(ax, figsize=(7.2, 4.8) if noted else (6.4, 4.2), margins=(0.9, 0.2, 0.95 if noted else 0.55, 0.32))

    def draw(a, c):
        y = c.magnitude / (np.max(c.magnitude) or 1.0) if normalise else c.magnitude
        return _plot(a, c.omega, y, lw=1.4, label=c.label)[0]

    lines = [draw(ax, c) for c in curves]
    if omega_r is not None:
        ax.axvline(omega_r, color="0.4", ls=":", lw=1, label=f"ωr* = {omega_r:.5g} rad/s")
    if normalise:
        ax.axhline(1 / np.sqrt(2), color="0.6", ls="--", lw=0.8, label="1/√2 (half-power width)")
        ax.set_ylabel("normalised amplitude |H(ω)| / max |H|  [–]")
        ax.set_ylim(0, 1.05)
    else:
        ax.set_ylabel("amplitude |H(ω)| = |Z(ω)/F(ω)|  [m/N]")
        ax.set_yscale("log")
    ax.set_xlabel("frequency ω  [rad/s]")
    _title(ax, "Amplitude–frequency response of z(t)")
    ax.legend(fontsize=8, loc="upper left")
    ax.grid(alpha=0.3)
    if record_length is not None and curves:
        step = float(np.median(np.diff(curves[0].omega)))
        ax.text(0.5, 0.0, f"record T = {record_length:g} s: resolution 2π/T = {2 * np.pi / record_length:.3g} rad/s; "
                f"FRF evaluated every {step:.3g} rad/s (exact DTFT).\n"
                "The side lobes around a peak whose z does not decay are the finite record's (sinc), not damping.",
                transform=_below(ax, 38), ha="center", va="top", fontsize=7.5)
    known = [(c, ln) for c, ln in zip(curves, lines) if c.q_eff and c.omega_peak and c.bandwidth]
    if inset and normalise and known:
        c, ln = max(known, key=lambda p: p[0].q_eff)
        lo, hi = c.window()
        sub = ax.inset_axes([0.62, 0.2, 0.36, 0.42])
        keep = (c.omega >= lo) & (c.omega <= hi)
        sub.plot(c.omega[keep], c.magnitude[keep] / np.max(c.magnitude), lw=1.2, color=ln.get_color())
        sub.axhline(1 / np.sqrt(2), color="0.6", ls="--", lw=0.8)
        sub.axvspan(c.omega_peak - c.bandwidth / 2, c.omega_peak + c.bandwidth / 2, color=ln.get_color(), alpha=0.15)
        _title(sub, f"ωi = {c.omega_i:.4g} rad/s: Δω = {c.bandwidth:.3g} rad/s", fontsize=7.5)
        sub.set_xlabel("ω  [rad/s]", fontsize=7)
        sub.set_ylabel("|H|/max  [–]", fontsize=7)
        sub.tick_params(labelsize=6.5)
        sub.grid(alpha=0.3)
        finish_axes(sub)
    finish_axes(ax)
    return ax.figure


def qeff_omega_i_plot(omega_i, q_eff, ax=None, *, omega_i_star: float | None = None, label: str = "Q_eff",
                      simulated=None, simulated_label: str = "simulated"):
    """Q_eff against the decay exponent (Fig. 3-1b).

    Parameters
    ----------
    omega_i : array_like, shape (n,)
        Decay exponents [rad/s], increasing: a dense grid draws a curve
        (with its maximum marked as the optimum of this record); up to 5
        points are drawn as markers.
    q_eff : array_like, shape (n,)
        Effective quality factors [–] (nan: not measured, left out).
    omega_i_star : float, optional
        Optimal decay exponent zeta * omega_n [rad/s], marked.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; a new figure is made when omitted.
    label : str
        Legend label of the curve.
    simulated : (array_like, array_like), optional
        (omega_i [rad/s], Q_eff [–]) of simulations, drawn as markers on the curve.
    simulated_label : str
        Their legend label.

    Returns
    -------
    matplotlib.figure.Figure
    """
    w = _1d("omega_i", omega_i)
    q = _1d("q_eff", q_eff, len(w))
    ok = np.isfinite(q)
    w, q = w[ok], q[ok]
    ax = _axes(ax)
    dense = len(w) > 5
    ax.plot(w, q, "-" if dense else "o-", ms=3.5, lw=1.4, label=label)
    if not len(w):  # a record too short for any peak: say so rather than draw an empty frame
        ax.text(0.5, 0.5, "no Q_eff could be read at any ωi of this curve", transform=ax.transAxes,
                ha="center", va="center", color="0.35")
    if dense:
        k = int(np.argmax(q))
        ax.plot(w[k], q[k], "^", ms=8, color="C2",
                label=f"optimum of this record: ωi = {w[k]:.4g} rad/s, Q_eff = {q[k]:.4g}")
    qs = q
    if simulated is not None:
        sw = _1d("simulated omega_i", simulated[0])
        sq = _1d("simulated q_eff", simulated[1], len(sw))
        ax.plot(sw, sq, "o", ms=6, mfc="none", mew=1.5, color="k", label=simulated_label)
        qs = np.concatenate([q, sq[np.isfinite(sq)]])
    if omega_i_star is not None:
        ax.axvline(omega_i_star, color="C3", ls="--", lw=1, label=f"ωi* = ζωn = {omega_i_star:.4g} rad/s")
        if not dense:
            ax.set_xlim(min([0.0, *w]), max([*w, 1.25 * omega_i_star]))
    ax.set_xlabel("decay exponent ωi  [rad/s]")
    ax.set_ylabel("effective quality factor Q_eff  [–]")
    _title(ax, "Q_eff against decay exponent")
    if qs.size and np.all(qs > 0) and qs.max() / qs.min() > 30:
        ax.set_yscale("log")
    ax.legend(fontsize=8, loc="upper left")
    ax.grid(alpha=0.3, which="both")
    finish_axes(ax)
    return ax.figure


def qeff_record_length_plot(record_length, q_eff, ax=None, *, omega_i: float | None = None):
    """Q_eff at the optimal decay exponent against the record length T (Fig. 2-7).

    Parameters
    ----------
    record_length : array_like, shape (n,)
        Record lengths T [s].
    q_eff : array_like, shape (n,)
        Q_eff [–] of each record.
    omega_i : float, optional
        The decay exponent used [rad/s], for the legend.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; a new figure is made when omitted.

    Returns
    -------
    matplotlib.figure.Figure

    Notes
    -----
    At omega_i = omega_i* the curve of z is that of an undamped system, so its
    width is set by the record, Δω ≈ c / T, and Q_eff grows in proportion to T;
    a least-squares line through the origin is drawn for comparison.
    """
    T = _1d("record_length", record_length)
    q = _1d("q_eff", q_eff, len(T))
    ax = _axes(ax)
    lab = "Q_eff" + ("" if omega_i is None else f" at ωi = {omega_i:.4g} rad/s")
    ax.plot(T, q, "o-", ms=4, lw=1.2, label=lab)
    slope = float(T @ q / (T @ T))
    ax.plot(T, slope * T, "--", color="0.5", lw=1, label=f"proportional fit, {slope:.4g} per s")
    ax.set_xlabel("record length T  [s]")
    ax.set_ylabel("effective quality factor Q_eff  [–]")
    _title(ax, "Q_eff at the optimal decay exponent grows with T")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    finish_axes(ax)
    return ax.figure


def peak_envelope(t, x, *, n_blocks: int = 500) -> tuple[np.ndarray, np.ndarray]:
    """Peak |x| per block of the record: an envelope free of the Hilbert transform's edge and leakage errors.

    Parameters
    ----------
    t : array_like, shape (n,)
        Times [s], evenly spaced.
    x : array_like, shape (n,)
        Signal [any unit].
    n_blocks : int
        Most blocks; a block is at least two periods of the signal's mean
        zero-crossing rate long, so that each holds a peak.

    Returns
    -------
    t_mid : ndarray, shape (m,)
        Centre of each block [s].
    peak : ndarray, shape (m,)
        max |x| in each block [unit of x].
    """
    t = _1d("t", t)
    x = _1d("x", x, len(t))
    crossings = int(np.count_nonzero(np.signbit(x[1:]) != np.signbit(x[:-1])))
    per_period = 2 * len(x) / crossings if crossings else len(x)
    size = max(int(np.ceil(len(x) / n_blocks)), int(np.ceil(2 * per_period)), 1)
    m = len(x) // size
    if m == 0:
        return np.array([t.mean()]), np.array([np.abs(x).max()])
    tm = t[:m * size].reshape(m, size).mean(axis=1)
    peak = np.abs(x[:m * size]).reshape(m, size).max(axis=1)
    if m * size < len(x):  # the rest of the record, a shorter block
        tm = np.append(tm, t[m * size:].mean())
        peak = np.append(peak, np.abs(x[m * size:]).max())
    return tm, peak


def envelope_plot(t, x, ax=None, *, x_max_theory: float | None = None, t_max_theory: float | None = None,
                  t_max_shown: float | None = None, unit_scale: float = 1e3, unit: str = "mm",
                  theory=None, theory_label: str = "theory", note: str = ""):
    """Displacement, its Hilbert envelope and the X_max / t_max marks (Fig. 3-3).

    Parameters
    ----------
    t : array_like, shape (n,)
        Times [s].
    x : array_like, shape (n,)
        Displacement [m].
    x_max_theory, t_max_theory : float, optional
        Predicted peak amplitude [m] and time [s], e.g. eq. 2-18,
        X_max = F0 / (2 e m omega_r* omega_i*), t_max = 1 / omega_i*.
    t_max_shown : float, optional
        Plot only t <= this [s].
    unit_scale, unit : float, str
        Display unit of x (default mm).
    theory : (array_like, array_like), optional
        A predicted envelope (times [s], amplitude [m]), drawn dashed.
    theory_label : str
        Its legend label.
    note : str
        A sentence printed in the plot (e.g. how the run differs from the theory's assumptions).
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; a new figure is made when omitted.

    Returns
    -------
    matplotlib.figure.Figure

    Notes
    -----
    The envelope is the modulus of the analytic signal ``x + i H[x]``; its
    maximum gives the measured X_max and t_max.  The ends of a finite record
    distort the envelope over about one period.
    """
    t = _1d("t", t)
    x = _1d("x", x, len(t))
    env = hilbert_envelope(x)
    shown = slice(None) if t_max_shown is None else t <= t_max_shown
    ax = _axes(ax, figsize=(7.2, 4.6))
    _plot(ax, t[shown], unit_scale * x[shown], lw=0.6, color="C0", label="displacement x(t)")
    _plot(ax, t[shown], unit_scale * env[shown], lw=1.4, color="C1", label="Hilbert envelope |x + iH[x]|")
    k = int(np.argmax(env))
    ax.plot(t[k], unit_scale * env[k], "o", color="C3",
            label=f"simulated X_max = {unit_scale * env[k]:.4g} {unit} at t_max = {t[k]:.4g} s")
    if theory is not None:
        tt = _1d("theory times", theory[0])
        xt = _1d("theory envelope", theory[1], len(tt))
        keep = slice(None) if t_max_shown is None else tt <= t_max_shown
        _plot(ax, tt[keep], unit_scale * xt[keep], "--", lw=1.3, color="k", label=theory_label)
    if x_max_theory is not None and t_max_theory is not None:
        ax.plot(t_max_theory, unit_scale * x_max_theory, "x", ms=9, mew=2, color="k",
                label=f"predicted X_max = {unit_scale * x_max_theory:.4g} {unit} at t_max = {t_max_theory:.4g} s")
        ax.axvline(t_max_theory, color="0.5", ls=":", lw=1)
    ax.set_xlabel("time t  [s]")
    ax.set_ylabel(f"displacement x  [{unit}]")
    _title(ax, "Actual displacement and its envelope")
    ax.legend(fontsize=7.5, loc="upper right")
    if note:
        _wrap_if_needed(ax.text(0.99, 0.02, note, transform=ax.transAxes, ha="right", va="bottom", fontsize=7.5,
                                bbox=dict(boxstyle="round", fc="white", ec="0.7", alpha=0.9)))
    ax.grid(alpha=0.3)
    finish_axes(ax)
    return ax.figure


def response_plot(trace: Trace, fig=None, *, load_label: str = "force", t_shown: float | None = None):
    """The signals of one simulation: x(t), z(t), F(t), f(t) stacked, and the envelopes of x and z on a log scale.

    Parameters
    ----------
    trace : Trace
        One simulation (arrays in SI units).
    fig : matplotlib Figure, optional
        Figure to draw in (its axes are added); default a new one.
    load_label : str
        Name of the applied excitation in the legends ("force", "base acceleration").
    t_shown : float, optional
        The four signal panels show t <= this [s] (e.g. the burst and its
        decay, :func:`febeam.viz.rerun_log.event_window`); the envelope panel
        always shows the whole record.

    Returns
    -------
    matplotlib.figure.Figure

    Notes
    -----
    The bottom panel draws the envelopes of x and z [m] (:func:`peak_envelope`)
    on a logarithmic axis over the whole record: x decays as
    e^(-omega_i* t) after the burst, z = e^(omega_i t) x decays, holds or
    grows as omega_i is below, at or above omega_i*.
    """
    if fig is None:
        from matplotlib.figure import Figure

        fig = Figure(figsize=(7.5, 9.0))
    axs = _response_axes(fig)
    u = trace.load_unit
    shown = np.ones(len(trace.t), bool) if t_shown is None else trace.t <= t_shown
    rows = (
        (trace.x, "x  [mm]", 1e3, f"response x(t) at {trace.output}"),
        (trace.z, "z  [mm]", 1e3, "target response z(t) = e^(ωi t) x(t)"),
        (trace.F, f"F  [{u}]", 1.0, f"applied {load_label} F(t) = e^(−ωi t) f(t)"),
        (trace.f, f"f  [{u}]", 1.0, "target excitation f(t)"),
    )
    for ax, (v, ylab, k, lab) in zip(axs, rows):
        _plot(ax, trace.t[shown], k * v[shown], lw=0.7, label=lab)
        ax.set_ylabel(ylab)
        ax.legend(fontsize=8, loc="upper right")
        ax.grid(alpha=0.3)
        ax.set_xlabel("time t  [s]", fontsize=8)
        ax.sharex(axs[0])
    for ax in axs[:3]:
        ax.tick_params(labelbottom=False)
        ax.set_xlabel("")
    ax = axs[4]
    top = 0.0
    for v, name, c in ((trace.x, "x", "C0"), (trace.z, "z", "C3")):
        tm, peak = peak_envelope(trace.t, v)
        step = tm[1] - tm[0] if len(tm) > 1 else trace.t[-1] - trace.t[0]
        with np.errstate(divide="ignore"):
            ax.semilogy(tm, np.where(peak > 0, peak, np.nan), lw=1.2, color=c,
                        label=f"peak |{name}| per {1e3 * step:.3g} ms")
        top = max(top, float(peak.max()))
    if top > 0:
        ax.set_ylim(top * 1e-6, top * 3)
    ax.set_xlabel("time t  [s] (whole record)")
    ax.set_ylabel("envelope  [m]")
    ax.legend(fontsize=8, loc="upper right")
    ax.grid(alpha=0.3, which="both")
    span = "" if t_shown is None else f"; signals for t ≤ {t_shown:.3g} s, envelopes over the whole record"
    for a in axs:
        finish_axes(a)
    fig.suptitle(f"Simulation at {trace.label}{span}", fontsize=10, y=1 - 0.12 / fig.get_figheight(), va="top")
    return fig


def _response_axes(fig) -> list:
    """The five Axes of :func:`response_plot`, at fixed places [in]: four signal panels 1 unit high, close
    together (only the fourth labels its time axis), and the envelope panel 1.3 units high below them."""
    if fig.get_layout_engine() is not None:  # the caller's figure lays itself out: one grid for the engine
        return list(fig.subplots(5, 1, gridspec_kw={"height_ratios": [1, 1, 1, 1, 1.3]}))
    w, h = fig.get_size_inches()
    left, right, top, bottom = 0.95, 0.15, 0.4, 0.55  # margins [in]: y tick labels of up to six characters
    gap, gap_env = 0.12, 0.62  # between the signal panels, above the envelope panel (tick labels, time label) [in]
    unit = (h - top - bottom - 3 * gap - gap_env) / 5.3
    kw = dict(left=left / w, right=1 - right / w)
    signals = fig.add_gridspec(4, 1, top=1 - top / h, bottom=(bottom + 1.3 * unit + gap_env) / h, hspace=gap / unit, **kw)
    envelope = fig.add_gridspec(1, 1, top=(bottom + 1.3 * unit) / h, bottom=bottom / h, **kw)
    return [fig.add_subplot(signals[i]) for i in range(4)] + [fig.add_subplot(envelope[0])]


# ----------------------------------------------------------- the model
def mode_shapes_plot(system: LinearSystem, modal, ax=None, *, n: int | None = None, poles=None):
    """Mode shapes along the structure, at the display scale of ``modes.vtu`` and ``run.rrd``.

    Each shape is scaled so that its peak nodal |w| is
    :data:`~febeam.viz.export.DISPLAY_FRACTION` (10 %) of the structure's
    length, by :func:`~febeam.viz.export.display_scale` -- the scale of
    ``mode_j`` in ``modes.vtu`` and of the modes in the Rerun recording; the
    figure says so.  (The mass-normalised shapes are ``mode_j_mass_normalised``
    in ``modes.vtu``.)

    Parameters
    ----------
    system : LinearSystem
        The system (beam positions from its mesh; a chain is drawn at x = 1, 2, ... m).
    modal : ModalResult
        Its modes.
    n : int, optional
        Draw only the first n modes.
    poles : PoleResult, optional
        Complex poles, for zeta and omega_i* in the legend.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; a new figure is made when omitted.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from .export import DISPLAY_FRACTION, display_scale
    from .rerun_log import mode_label
    from .shapes import nodal_deflection, node_positions

    k = modal.n_modes if n is None else min(int(n), modal.n_modes)
    ncol = 1 if k <= 8 else 2  # one legend row per mode, each as wide as the figure's text allows
    below = 0.55 + 0.17 * math.ceil(k / ncol) + 0.1  # x label, then the legend under the Axes [in]
    ax = _axes(ax, figsize=(7.2 if ncol == 1 else 9.6, 3.9 + below), margins=(0.9, 0.2, below, 0.75))
    shapes = np.asarray(modal.shapes)[:, :k].T
    x, w = smooth_deflection(system, shapes)
    scale = display_scale(system, nodal_deflection(system, shapes))
    xs = node_positions(system)
    span = float(xs[-1] - xs[0]) or 1.0
    marker = "" if system.mesh is not None else "o"
    for j in range(k):
        _plot(ax, x, 1e3 * scale[j] * w[j], marker=marker, lw=1.4, label=mode_label(modal, poles, j))
    ax.axhline(0, color="0.5", lw=0.8)
    ax.set_xlabel("position along the beam x  [m]" if system.mesh is not None else "mass number (placed at x = 1, 2, … m)")
    ax.set_ylabel("display-scaled deflection w  [mm]")
    _title(ax, f"Mode shapes of {system.name}: each scaled to peak |w| = {DISPLAY_FRACTION:.0%} of L "
                 f"= {1e3 * DISPLAY_FRACTION * span:.3g} mm\n(the scale of modes.vtu mode_j and of run.rrd;\n"
                 "mass-normalised shapes: modes.vtu mode_j_mass_normalised)", fontsize=9)
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, 0.0), bbox_transform=_below(ax, 36), ncol=ncol)
    ax.grid(alpha=0.3)
    finish_axes(ax)
    return ax.figure


def pole_map_plot(poles, ax=None, *, highlight: int | None = None):
    """Complex poles omega* = omega_r* + i omega_i*: omega_r* against omega_i* per mode.

    Parameters
    ----------
    poles : PoleResult
        Poles of a damped system (:func:`febeam.poles`).
    highlight : int, optional
        1-based mode to mark as the target.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; a new figure is made when omitted.

    Returns
    -------
    matplotlib.figure.Figure

    Notes
    -----
    For one mode, omega_r* = omega_n sqrt(1 - zeta^2) and omega_i* = zeta omega_n
    (eq. 2-8); with Rayleigh damping, omega_i* = alpha/2 + beta omega_n^2/2.
    """
    ax = _axes(ax)
    ax.plot(poles.omega_r, poles.omega_i, "o", color="C0", label="pole of mode j (ωr*, ωi*)")
    for j, (r, i) in enumerate(zip(poles.omega_r, poles.omega_i)):
        ax.annotate(f"{j + 1}", (r, i), textcoords="offset points", xytext=(4, 4), fontsize=8)
    if highlight is not None and 1 <= highlight <= poles.n_modes:
        k = highlight - 1
        ax.plot(poles.omega_r[k], poles.omega_i[k], "*", ms=14, color="C3",
                label=f"target mode {highlight}: ωi* = {poles.omega_i[k]:.4g} rad/s")
    ax.set_xlabel("real part ωr* (damped frequency)  [rad/s]")
    ax.set_ylabel("imaginary part ωi* (optimal decay exponent)  [rad/s]")
    _title(ax, "Complex poles ω* = ωr* + i ωi*")
    if poles.n_modes > 1 and np.all(poles.omega_r > 0) and poles.omega_r.max() / poles.omega_r.min() > 20:
        ax.set_xscale("log")
    if poles.n_modes > 1 and np.all(poles.omega_i > 0) and poles.omega_i.max() / poles.omega_i.min() > 20:
        ax.set_yscale("log")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, which="both")
    finish_axes(ax)
    return ax.figure


def convergence_plot(n_elements, omega, omega_exact, ax=None, *, expected_rate: float | None = 4.0):
    """FE convergence: relative frequency error against element size, log-log.

    Parameters
    ----------
    n_elements : array_like of int, shape (n_meshes,)
        Mesh sizes.
    omega : array_like, shape (n_meshes, n_modes)
        FE natural frequencies [rad/s] on each mesh.
    omega_exact : array_like, shape (n_modes,)
        Reference (closed-form) frequencies [rad/s].
    expected_rate : float, optional
        Theoretical order to draw as a reference slope (4 for Hermite cubics
        with consistent mass).
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; a new figure is made when omitted.

    Returns
    -------
    matplotlib.figure.Figure

    Notes
    -----
    The fitted slope p of log |ω_FE − ω| / ω against log(1/n) is shown per
    mode: error ∝ h^p.
    """
    n = np.asarray(n_elements, dtype=float)
    W = np.asarray(omega, dtype=float)
    W = W[:, None] if W.ndim == 1 else W
    ref = np.atleast_1d(np.asarray(omega_exact, dtype=float))
    if n.ndim != 1 or W.shape != (len(n), len(ref)):
        raise AnalysisError(f"omega must have shape (n_meshes, n_modes) = ({len(n)}, {len(ref)}), got {W.shape}")
    err = np.abs(W - ref) / ref
    ax = _axes(ax)
    for j in range(len(ref)):
        ok = err[:, j] > 0
        label = f"mode {j + 1}"
        if ok.sum() >= 2:
            p = np.polyfit(np.log(1 / n[ok]), np.log(err[ok, j]), 1)[0]
            label += f" (slope {p:.2f})"
        ax.loglog(n[ok], err[ok, j], "o-", ms=4, label=label)
    if expected_rate is not None and np.any(err > 0):
        j0 = int(np.argmax(err[0])) if err.ndim == 2 else 0
        y0 = err[0, j0] if err[0, j0] > 0 else np.max(err)
        ax.loglog(n, y0 * (n / n[0]) ** (-expected_rate), "k--", lw=0.8, label=f"h^{expected_rate:g} reference")
    ax.set_xlabel("number of elements n  (h = L / n)")
    ax.set_ylabel("relative frequency error |ω_FE − ω| / ω  [–]")
    _title(ax, "Finite-element convergence")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, which="both")
    finish_axes(ax)
    return ax.figure
