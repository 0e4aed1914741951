"""`febeam run`'s figures drawn by a process forked as the command starts, which computes the run again:
the same PNGs as a run drawn in one process, nothing written after a failure, large runs drawn after."""

import time
from pathlib import Path

import pytest

from febeam.cli import _figure_process
from febeam.cli.main import main
from febeam.experiment.run import run_experiment
from febeam.model.modelfile import load_model
from febeam.threads import can_fork
from febeam.viz import run_report

MODELS = Path(__file__).resolve().parents[1] / "models"
ARGS = ["--duration", "1.0", "--dt", "2e-4"]
FIGURES = ("frf.png", "qeff_vs_omega_i.png", "modes.png", "poles.png", "response_optimal.png",
           "response_omega_i_0.png", "envelope.png")

pytestmark = pytest.mark.skipif(not can_fork(), reason="the figure process is forked on Linux with two cores")


@pytest.fixture(scope="module")
def serial_figures(tmp_path_factory):
    """The figures of the same run, computed and drawn in this process alone."""
    folder = tmp_path_factory.mktemp("serial")
    run = run_experiment(load_model(MODELS / "acrylic.toml"), duration=1.0, dt=2e-4, progress=False)
    run_report.run_figures(run, folder, processes=1)
    return folder


def _spy(monkeypatch):
    calls = []
    for name in ("accepted", "paths", "stop"):
        method = getattr(_figure_process.FigureProcess, name)

        def spy(self, _method=method, _name=name):
            out = _method(self)
            calls.append((_name, out if _name == "accepted" else self if _name == "stop" else None))
            return out
        monkeypatch.setattr(_figure_process.FigureProcess, name, spy)
    return calls


def test_the_figures_drawn_while_the_run_is_computed_are_those_of_one_process(tmp_path, capsys, monkeypatch,
                                                                               serial_figures):
    calls = _spy(monkeypatch)
    out = tmp_path / "out"
    assert main(["run", str(MODELS / "acrylic.toml"), "--out", str(out), *ARGS]) == 0, capsys.readouterr().err
    assert ("accepted", True) in calls and ("paths", None) in calls  # the figure process drew them
    for name in FIGURES:  # the copy's own run gives the same numbers, so the same pixels, byte for byte
        assert (out / name).read_bytes() == (serial_figures / name).read_bytes(), name


def test_a_run_too_large_to_compute_twice_has_its_figures_drawn_after_it(tmp_path, capsys, monkeypatch,
                                                                          serial_figures):
    calls = _spy(monkeypatch)
    monkeypatch.setattr(_figure_process, "TWICE_BYTES", 0)  # read by the copy, forked with this setting
    out = tmp_path / "out"
    assert main(["run", str(MODELS / "acrylic.toml"), "--out", str(out), *ARGS]) == 0, capsys.readouterr().err
    assert ("accepted", False) in calls and ("paths", None) not in calls
    for name in FIGURES:
        assert (out / name).read_bytes() == (serial_figures / name).read_bytes(), name


def test_a_failure_here_ends_the_figure_process_and_leaves_no_file(tmp_path, capsys, monkeypatch):
    calls = _spy(monkeypatch)

    def broken(*args, **kwargs):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(run_report, "record_run", broken)
    out = tmp_path / "out"
    assert main(["run", str(MODELS / "acrylic.toml"), "--out", str(out), *ARGS]) != 0
    assert "No space left on device" in capsys.readouterr().err
    stopped = [value for name, value in calls if name == "stop"]
    assert len(stopped) == 1 and stopped[0]._proc.exitcode == -9  # killed, not left to finish its figures
    time.sleep(1.5)  # time enough for an orphaned figure process to write
    assert not out.exists() or list(out.iterdir()) == []


def test_a_refused_folder_gets_no_figure(tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    (out / "mine.txt").write_text("keep")
    assert main(["run", str(MODELS / "acrylic.toml"), "--out", str(out), *ARGS]) == 2
    assert "already exists" in capsys.readouterr().err
    time.sleep(1.5)
    assert [p.name for p in out.iterdir()] == ["mine.txt"]


def test_the_figure_process_declines_or_reports_its_failure():
    declined = _figure_process.FigureProcess(lambda: None)
    declined.go()
    assert declined.accepted() is False

    def broken():
        raise ZeroDivisionError("in the copy")

    failed = _figure_process.FigureProcess(broken)
    failed.go()
    with pytest.raises(ZeroDivisionError, match="in the copy"):
        failed.accepted()


def test_only_small_runs_are_computed_twice():
    # the acrylic model's run with a ten times longer record: 80 DOFs, 1,000,001 samples, 3 decay exponents: 120 MB
    assert _figure_process.worth_computing_twice(81, 1_000_001, 3)
    assert not _figure_process.worth_computing_twice(81, 1_000_001, 7)  # 280 MB
    assert not _figure_process.worth_computing_twice(20_002, 1001, 3)


def test_run_size_counts_the_record_and_the_runs_without_running():
    from febeam.experiment.run import run_size

    model = load_model(MODELS / "acrylic.toml")
    # 1 s at 0.2 ms: 5001 samples; omega_i = 0, the file's 7 rad/s and omega_i*, and one more asked for
    assert run_size(model, duration=1.0, dt=2e-4) == (5001, 3)
    assert run_size(model, omega_i=[3.0], duration=1.0, dt=2e-4) == (5001, 4)
    run = run_experiment(model, omega_i=[3.0], duration=1.0, dt=2e-4, animate=False, progress=False)
    assert len(run.simulations) == 4 and all(len(s.t) == 5001 for s in run.simulations)
    with pytest.raises(Exception, match="dt must be smaller than duration"):
        run_size(model, duration=1.0, dt=2.0)


def test_the_figure_process_is_ended_before_the_folder_is_cleaned(tmp_path, capsys, monkeypatch):
    # the copy writes a new file into the folder every millisecond from the moment it may; this process fails
    # once the copy has started writing: its clean-up must come after the copy has ended, or it races the copy
    out = tmp_path / "out"

    def scribbling(run, folder):
        for k in range(100_000):
            (Path(folder) / f"late_{k}.png").write_bytes(b"late")
            time.sleep(0.001)
        return {}

    def broken(*args, **kwargs):
        deadline = time.monotonic() + 30.0
        while not any(out.glob("late_*.png")) and time.monotonic() < deadline:
            time.sleep(0.01)
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(run_report, "run_figures", scribbling)
    monkeypatch.setattr(run_report, "record_run", broken)
    assert main(["run", str(MODELS / "acrylic.toml"), "--out", str(out), *ARGS]) == 2
    assert "No space left on device" in capsys.readouterr().err
    time.sleep(0.2)
    assert not out.exists(), sorted(p.name for p in out.iterdir())[:5]


def test_stop_signals_no_process_once_the_copy_has_ended(monkeypatch):
    # once the copy has been waited for, its pid (the number of its process group) is free for another
    killed = []
    monkeypatch.setattr(_figure_process.os, "killpg", lambda pgid, sig: killed.append(pgid))
    declined = _figure_process.FigureProcess(lambda: None)
    assert declined.accepted() is False
    declined.stop()

    def broken():
        raise ZeroDivisionError("in the copy")

    failed = _figure_process.FigureProcess(broken)
    with pytest.raises(ZeroDivisionError):
        failed.accepted()
    failed.stop()
    assert killed == []


def test_the_copy_ends_when_this_process_ends_before_the_folder_is_its(tmp_path):
    # this process killed (SIGKILL) before go(): the kernel closes its end of the go pipe, and the copy, which
    # must not hold that end itself, reads EOF and ends without writing (closed here by hand)
    early = _figure_process.FigureProcess(lambda: (None, tmp_path))
    assert early.accepted() is True
    early._go.close()
    early._proc.join(timeout=10)
    try:
        assert early._proc.exitcode == 0
        assert list(tmp_path.iterdir()) == []
    finally:
        early.stop()


def test_a_failure_in_the_copy_says_where_it_was_raised():
    def broken_in_the_copy():
        raise ZeroDivisionError("in the copy")

    failed = _figure_process.FigureProcess(broken_in_the_copy)
    with pytest.raises(ZeroDivisionError) as info:
        failed.accepted()
    notes = "\n".join(getattr(info.value, "__notes__", []))
    assert "raised in the process drawing the figures" in notes and "in broken_in_the_copy" in notes
    assert str(info.value) == "in the copy"


def test_a_fork_that_fails_leaves_the_figures_to_this_process(tmp_path, capsys, monkeypatch, serial_figures):
    # out of processes (a container's pids limit) or of memory: the figures are drawn here, the same ones
    import errno
    import multiprocessing.context

    def no_fork(self):
        raise BlockingIOError(errno.EAGAIN, "Resource temporarily unavailable")

    monkeypatch.setattr(multiprocessing.context.ForkProcess, "start", no_fork)
    out = tmp_path / "out"
    assert main(["run", str(MODELS / "acrylic.toml"), "--out", str(out), *ARGS]) == 0, capsys.readouterr().err
    for name in FIGURES:
        assert (out / name).read_bytes() == (serial_figures / name).read_bytes(), name


def _killed_in_the_copy(original):
    """``original``, except in a process other than this one: there it kills that process (SIGKILL), as the
    out-of-memory killer would."""
    import os
    import signal

    here = os.getpid()

    def call(*args, **kwargs):
        if os.getpid() != here:
            os.kill(os.getpid(), signal.SIGKILL)
        return original(*args, **kwargs)
    return call


@pytest.mark.parametrize("where", ["computing the run", "drawing the figures"])
def test_a_copy_that_dies_leaves_the_figures_to_this_process(where, tmp_path, capsys, monkeypatch, serial_figures):
    # the copy computes what this process has computed already: its death is not the run's failure
    import febeam.experiment.run as experiment_run

    calls = _spy(monkeypatch)
    if where == "computing the run":
        monkeypatch.setattr(experiment_run, "run_size", _killed_in_the_copy(experiment_run.run_size))
    else:
        monkeypatch.setattr(run_report, "run_figures", _killed_in_the_copy(run_report.run_figures))
    out = tmp_path / "out"
    assert main(["run", str(MODELS / "acrylic.toml"), "--out", str(out), *ARGS]) == 0, capsys.readouterr().err
    assert ("accepted", True) in calls if where == "drawing the figures" else ("accepted", True) not in calls
    for name in FIGURES:
        assert (out / name).read_bytes() == (serial_figures / name).read_bytes(), name
