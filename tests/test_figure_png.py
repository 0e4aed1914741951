"""save_figure's PNG: the pixels matplotlib draws, read back by an independent decoder (PIL)."""

import io

import matplotlib as mpl
import numpy as np
import pytest
from matplotlib.figure import Figure
from PIL import Image

from febeam.errors import AnalysisError
from febeam.viz import figures


def _decoded(data: bytes):
    im = Image.open(io.BytesIO(data))
    im.load()
    return im


def test_png_bytes_decodes_to_the_same_pixels():
    rng = np.random.default_rng(3)
    rgba = rng.integers(0, 256, size=(37, 53, 4), dtype=np.uint8)
    rgba[5] = 255  # a row of 255 under a random row and over one: the Up filter wraps modulo 256 both ways
    rgba[6] = 0
    im = _decoded(figures.png_bytes(rgba, dpi=150, software="febeam test"))
    assert im.mode == "RGBA" and im.size == (53, 37)
    np.testing.assert_array_equal(np.asarray(im), rgba)
    assert im.info["Software"] == "febeam test"
    assert im.info["dpi"] == pytest.approx((150, 150), abs=0.02)  # 5906 pixels per metre


@pytest.mark.parametrize("shape", [(1, 1, 4), (1, 7, 4), (9, 1, 4)])
def test_png_bytes_of_one_row_or_column(shape):
    rgba = np.arange(np.prod(shape), dtype=np.uint8).reshape(shape)
    np.testing.assert_array_equal(np.asarray(_decoded(figures.png_bytes(rgba))), rgba)


@pytest.mark.parametrize("bad", [np.zeros((4, 4, 3), np.uint8), np.zeros((4, 4, 4), np.float64),
                                 np.zeros((0, 4, 4), np.uint8), np.zeros((4, 4), np.uint8)])
def test_png_bytes_refuses_what_is_not_rgba_uint8(bad):
    with pytest.raises(AnalysisError, match="rgba must be uint8 of shape"):
        figures.png_bytes(bad)


def test_png_bytes_refuses_a_bad_level():
    with pytest.raises(AnalysisError, match="level must be a whole number 0-9, got 12"):
        figures.png_bytes(np.zeros((2, 2, 4), np.uint8), level=12)


@pytest.mark.parametrize("size", [(6.4, 4.2), (7.5, 9.0), (3.33, 2.01)])
def test_save_figure_writes_matplotlibs_pixels(tmp_path, size):
    fig = Figure(figsize=size)
    ax = fig.add_subplot()
    ax.plot([0, 1, 2], [0, 1, 0.5], label="ωi = 0 rad/s")
    ax.set_yscale("log")
    ax.legend()
    ax.set_title("a title")
    ref = io.BytesIO()
    with mpl.rc_context(figures.SAVE_RC):
        fig.savefig(ref, format="png", dpi=150)  # matplotlib's own writer (PIL)
    hinting = mpl.rcParams["text.hinting"]
    path = figures.save_figure(fig, tmp_path / "f.png")
    assert mpl.rcParams["text.hinting"] == hinting  # the draw's settings stay local to it
    got = Image.open(path)
    assert got.size == (int(size[0] * 150), int(size[1] * 150))
    np.testing.assert_array_equal(np.asarray(got), np.asarray(_decoded(ref.getvalue())))
    assert [p.name for p in tmp_path.iterdir()] == ["f.png"]


def test_save_figure_other_formats_go_through_matplotlib(tmp_path):
    fig = Figure(figsize=(2, 2))
    fig.add_subplot().plot([0, 1])
    path = figures.save_figure(fig, tmp_path / "f.svg")
    assert path.read_text().lstrip().startswith("<?xml")


def test_save_figure_crops_as_the_callers_rcparams_ask(tmp_path):
    fig = Figure(figsize=(4.0, 3.0))
    fig.add_subplot().plot([0, 1])
    with mpl.rc_context({"savefig.bbox": "tight"}):
        path = figures.save_figure(fig, tmp_path / "f.png")
    w, h = Image.open(path).size
    assert w < 4.0 * 150 and h < 3.0 * 150  # cropped to the drawn artists by matplotlib's writer
