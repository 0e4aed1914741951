"""A note is wrapped by matplotlib only when a line of it does not fit: one that fits is drawn the same unwrapped."""

import io

import numpy as np
import pytest
from matplotlib.figure import Figure

from febeam.viz import figures


def _note_figure(note, ha, x):
    fig = Figure(figsize=(6.0, 3.0))
    ax = fig.add_subplot()
    ax.plot([0, 1], [0, 1])
    text = ax.text(x, 0.02, note, transform=ax.transAxes, ha=ha, va="bottom", fontsize=7.5, wrap=True)
    return fig, text


def _pixels(fig):
    buf = io.BytesIO()
    fig.savefig(buf, format="rgba", dpi=100)
    return np.frombuffer(buf.getvalue(), np.uint8)


@pytest.mark.parametrize("ha, x", [("right", 0.99), ("left", 0.01), ("center", 0.5)])
def test_a_note_that_fits_is_drawn_as_matplotlib_wraps_it(ha, x):
    note = "a short note of a few words\nand a second line"
    wrapped, _ = _note_figure(note, ha, x)
    lean, text = _note_figure(note, ha, x)
    assert figures._wrap_if_needed(text) is text and not text.get_wrap()
    np.testing.assert_array_equal(_pixels(lean), _pixels(wrapped))


@pytest.mark.parametrize("ha, x", [("right", 0.99), ("left", 0.01), ("center", 0.5)])
def test_a_long_note_is_left_to_matplotlib_to_wrap(ha, x):
    # 7.5 pt DejaVu Sans is about 4.5 pt per character: 300 characters are ~19 in, the figure 6 in wide
    _, text = _note_figure("word " * 60, ha, x)
    assert figures._wrap_if_needed(text).get_wrap()


def test_a_line_just_longer_than_the_room_is_wrapped():
    # a left-aligned note from x = 0.5 in has 5.5 in of room; 6.0 in of text does not fit, 5.0 in does
    fig = Figure(figsize=(6.0, 3.0))
    prop_text = fig.text(0.5 / 6.0, 0.5, "x", fontsize=10, ha="left")
    from matplotlib.textpath import text_to_path

    per_char = text_to_path.get_text_width_height_descent("n" * 100, prop_text.get_fontproperties(), False)[0] / 100
    for inches, wraps in ((5.0, False), (6.0, True)):
        prop_text.set_text("n" * int(inches * 72 / per_char))
        assert figures._wrap_if_needed(prop_text).get_wrap() == wraps
