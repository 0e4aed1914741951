"""Tick work of the figures: log-axis labels as plain Unicode text (10⁻⁹) and tick locations in view only."""

import io

import numpy as np
import pytest
from matplotlib.figure import Figure
from matplotlib.ticker import FixedFormatter, ScalarFormatter

from febeam.viz import figures
from febeam.viz.figures import plain_log_labels, plain_power, ticks_in_view


@pytest.mark.parametrize("math, plain", [
    (r"$\mathdefault{10^{-9}}$", "10⁻⁹"),
    (r"$\mathdefault{10^{0}}$", "10⁰"),
    (r"$\mathdefault{10^{12}}$", "10¹²"),
    (r"$\mathdefault{10^{-10}}$", "10⁻¹⁰"),
    (r"$\mathdefault{2\times10^{3}}$", "2×10³"),
    (r"$\mathdefault{2.5\times10^{-1}}$", "2.5×10⁻¹"),
    (r"$\mathdefault{-10^{-2}}$", "−10⁻²"),
    (r"$\mathdefault{2^{5}}$", "2⁵"),
    (r"$\mathdefault{0}$", "0"),
    (r"$\mathdefault{-1}$", "−1"),
    (r"$\mathdefault{0.01}$", "0.01"),
])
def test_plain_power_of_matplotlibs_labels(math, plain):
    assert plain_power(math) == plain


@pytest.mark.parametrize("text", ["", "10", "$x^{2}$", r"$\mathdefault{10^{-9}}$ m", r"$10^{3}$"])
def test_plain_power_leaves_other_text_alone(text):
    assert plain_power(text) == text


def _shown_labels(ax, lim, minor=False):
    ax.figure.savefig(io.BytesIO(), format="rgba")  # a draw sets the formatter's locations
    locs = ax.get_yticks(minor=minor)
    labels = [t.get_text() for t in ax.get_yticklabels(minor=minor)]
    return [s for v, s in zip(locs, labels) if lim[0] <= v <= lim[1] and s]


@pytest.mark.parametrize("lim, major, minor", [
    ((1e-9, 1e-3), ["10⁻⁹", "10⁻⁸", "10⁻⁷", "10⁻⁶", "10⁻⁵", "10⁻⁴", "10⁻³"], []),
    # under 0.4 decades matplotlib labels every minor tick (LogFormatter's minor_thresholds)
    ((15.0, 45.0), [], ["2×10¹", "3×10¹", "4×10¹"]),
])
def test_log_axis_labels_its_ticks_in_plain_text(lim, major, minor):
    fig = Figure()
    ax = fig.add_subplot()
    ax.set_yscale("log")
    ax.set_ylim(*lim)
    plain_log_labels(ax)
    assert _shown_labels(ax, lim) == major
    assert _shown_labels(ax, lim, minor=True) == minor


def test_linear_axes_and_callers_formatters_are_left_alone():
    fig = Figure()
    ax = fig.add_subplot()
    ax.set_yscale("log")
    fixed = FixedFormatter(["a", "b"])
    ax.yaxis.set_major_formatter(fixed)
    plain_log_labels(ax)
    assert ax.yaxis.get_major_formatter() is fixed
    assert isinstance(ax.xaxis.get_major_formatter(), ScalarFormatter)


def _two_panels(yscale, invert):
    fig = Figure(figsize=(4, 3))
    top, low = fig.subplots(2, 1, sharex=True)
    x = np.linspace(0.3, 17.0, 200)
    top.plot(x, np.exp(-x / 4) + 1e-6)
    low.plot(x, np.sin(x) + 1.5)
    for ax in (top, low):
        ax.set_yscale(yscale)
        ax.grid(alpha=0.3, which="both")
    if invert:
        low.invert_xaxis()
    return fig


def _pixels(fig):
    buf = io.BytesIO()
    fig.savefig(buf, format="rgba", dpi=80)
    return np.frombuffer(buf.getvalue(), np.uint8)


@pytest.mark.parametrize("yscale", ["linear", "log"])
@pytest.mark.parametrize("invert", [False, True])
def test_ticks_in_view_draw_the_same_picture_from_fewer_ticks(yscale, invert):
    plain = _two_panels(yscale, invert)
    lean = _two_panels(yscale, invert)
    for ax in lean.axes:
        ticks_in_view(ax)
    np.testing.assert_array_equal(_pixels(lean), _pixels(plain))
    for ax in lean.axes:
        for axis in (ax.xaxis, ax.yaxis):
            lo, hi = sorted(axis.get_view_interval())
            locs = np.concatenate([axis.get_majorticklocs(), axis.get_minorticklocs()])
            assert np.all((locs >= lo - 1e-9 * (hi - lo)) & (locs <= hi + 1e-9 * (hi - lo)))
    x_plain = plain.axes[0].xaxis.get_majorticklocs()
    assert len(lean.axes[0].xaxis.get_majorticklocs()) < len(x_plain)  # MaxNLocator's two beyond the ends


def test_ticks_in_view_wraps_a_shared_locator_once():
    fig = _two_panels("linear", False)
    for ax in fig.axes:
        ticks_in_view(ax)
    ticks_in_view(fig.axes[0])
    loc = fig.axes[1].xaxis.get_major_locator()
    assert loc is fig.axes[0].xaxis.get_major_locator()
    assert not isinstance(loc.inner, type(loc))


@pytest.mark.parametrize("height, minor", [(1.5, 0), (8.0, 48)])
def test_log_minor_ticks_only_where_a_decade_is_long_enough(height, minor):
    # 10^-9 .. 10^-3: six decades; 2..9 x 10^k for k = -9 .. -4 are 48 minor ticks
    fig = Figure(figsize=(4, height))
    fig.subplots_adjust(bottom=0.1 / height, top=1 - 0.1 / height)  # axes 0.2 in shorter than the figure
    ax = fig.add_subplot()
    ax.set_yscale("log")
    ax.set_ylim(1e-9, 1e-3)
    ticks_in_view(ax)
    fig.savefig(io.BytesIO(), format="rgba", dpi=72)
    decade = (height - 0.2) / 6  # [in]
    assert (decade >= figures.LOG_MINOR_MIN_DECADE) == (minor > 0)
    assert len(ax.yaxis.get_minorticklocs()) == minor
