"""The progress bar: silent for quick work, drawn for long work, never in pipes unless asked."""

import io
import sys

from febeam.progress import Progress, track


def test_quick_work_draws_nothing(monkeypatch):
    err = io.StringIO()
    monkeypatch.setattr(sys, "stderr", err)
    assert list(track(range(5), desc="quick", show=True)) == [0, 1, 2, 3, 4]
    assert err.getvalue() == ""


def test_long_work_draws_a_bar_and_ends_the_line(monkeypatch):
    err = io.StringIO()
    monkeypatch.setattr(sys, "stderr", err)
    with Progress(4, "long", show=True, delay=0.0, min_interval=0.0) as bar:
        for _ in range(4):
            bar.update()
    out = err.getvalue()
    assert "long [" in out and "100.0%" in out and out.endswith("\n")


def test_hidden_when_disabled(monkeypatch):
    err = io.StringIO()
    monkeypatch.setattr(sys, "stderr", err)
    monkeypatch.setenv("FEBEAM_PROGRESS", "0")
    with Progress(3, "off", delay=0.0, min_interval=0.0) as bar:
        bar.update(3)
    assert err.getvalue() == ""
