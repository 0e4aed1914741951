"""The dense Q_eff curve of a run's figure against the finite-record theory (the figure set: test_cli_run)."""

import numpy as np
import pytest

from febeam.errors import AnalysisError
from febeam.experiment.run import run_experiment
from febeam.frequency.theory import qeff_finite
from febeam.model.modelfile import load_model
from febeam.viz import run_report

MODEL = "models/acrylic.toml"


@pytest.fixture(scope="module")
def short_run():
    from pathlib import Path

    return run_experiment(load_model(Path(__file__).resolve().parents[1] / MODEL), duration=2.0, dt=2e-4,
                          animate=False)


def test_qeff_curve_follows_the_finite_record_theory_through_its_peak(short_run):
    run = short_run
    wi, q = run_report.qeff_curve(run)
    assert wi[0] == 0.0 and wi[-1] == pytest.approx(2 * run.omega_i_star)  # past omega_i*: the peak shows
    assert np.all(np.isfinite(q))
    # one lightly damped mode over a T = 2 s record: Q_eff = omega_r* T / (2 u_h((omega_i - omega_i*) T))
    theory = qeff_finite(run.omega_r_star, run.duration, wi - run.omega_i_star)
    np.testing.assert_allclose(q, theory, rtol=0.03)
    k = int(np.argmax(q))
    assert abs(wi[k] - wi[np.argmax(theory)]) <= np.max(np.diff(wi))


def test_figures_drawn_in_a_forked_process_are_those_drawn_here(short_run, tmp_path):
    serial, forked = tmp_path / "serial", tmp_path / "forked"
    serial.mkdir()
    forked.mkdir()
    a = run_report.run_figures(short_run, serial, processes=1)
    b = run_report.run_figures(short_run, forked, processes=2)
    assert list(a) == list(b) == ["frf", "qeff", "modes", "poles", "response", "response_reference", "envelope"]
    for name in a:  # the same drawing, byte for byte
        assert a[name].parent == serial and b[name].parent == forked
        assert a[name].read_bytes() == b[name].read_bytes(), name
    assert sorted(p.name for p in forked.iterdir()) == sorted(p.name for p in serial.iterdir())


def test_a_failure_in_the_forked_process_is_raised_here():
    import time

    def broken():
        raise ZeroDivisionError("in the child")

    # this process is busy meanwhile, so the child takes the broken writer first
    with pytest.raises(ZeroDivisionError, match="in the child"):
        run_report._written_in_fork({"broken": broken, "fine": lambda: "here"}, lambda: time.sleep(0.3))
    with pytest.raises(AnalysisError, match="processes must be 1 or 2, got 3"):
        run_report.run_figures(None, ".", processes=3)


@pytest.mark.skipif(not run_report.can_fork(), reason="the figure process is forked on Linux only")
def test_meanwhile_runs_here_first_while_the_child_draws(tmp_path):
    # the caller's other work runs once, in this process (its pid), before the child's figures are collected
    import os
    import time

    events = []

    def slow_child():
        time.sleep(0.5)
        return tmp_path / "child"

    def meanwhile():
        events.append((os.getpid(), time.monotonic()))
        time.sleep(0.1)  # the child takes the first writer meanwhile

    t0 = time.monotonic()
    done = run_report._written_in_fork({"child": slow_child, "here": lambda: tmp_path / "here"}, meanwhile)
    assert done == {"child": tmp_path / "child", "here": tmp_path / "here"}
    assert len(events) == 1 and events[0][0] == os.getpid()
    assert events[0][1] - t0 < 0.4  # not after the child's half second


@pytest.mark.skipif(not run_report.can_fork(), reason="the figure process is forked on Linux only")
def test_both_processes_draw_and_every_figure_is_drawn_once(tmp_path):
    # each writer leaves a file named after itself holding the pid that drew it: the two processes share the
    # list, each taking the next writer not taken, so with equal writers both draw and none is drawn twice
    import os
    import time

    def writer(name):
        def write():
            path = tmp_path / name
            with open(path, "x") as f:  # "x": a second write of the same figure fails
                f.write(str(os.getpid()))
            time.sleep(0.15)
            return path
        return write

    names = [f"w{k}" for k in range(8)]
    done = run_report._written_in_fork({n: writer(n) for n in names})
    assert sorted(done) == names and all(done[n] == tmp_path / n for n in names)
    pids = {(tmp_path / n).read_text() for n in names}
    assert str(os.getpid()) in pids and len(pids) == 2


def test_a_failure_meanwhile_stops_the_figures_and_is_raised(short_run, tmp_path):
    def broken():
        raise OSError("disk full while writing the recording")

    for processes in (1, 2):
        with pytest.raises(OSError, match="disk full"):
            run_report.run_figures(short_run, tmp_path, processes=processes, meanwhile=broken)


def test_the_callers_files_are_written_once_after_the_figures(short_run, tmp_path):
    def writer(name):
        def write():
            path = tmp_path / name
            with open(path, "x") as f:  # a second write of the same file fails
                f.write(name)
            return path
        return write

    for processes in (1, 2):
        folder = tmp_path / str(processes)
        folder.mkdir()
        also = {f"{processes}_a": writer(f"{processes}_a"), f"{processes}_b": writer(f"{processes}_b")}
        done = run_report.run_figures(short_run, folder, processes=processes, also=also)
        assert list(done)[-2:] == list(also) and len(done) == 9
        assert all(done[n] == tmp_path / n and done[n].read_text() == n for n in also)
    with pytest.raises(AnalysisError, match=r"also has the names of figures: \['frf'\]"):
        run_report.run_figures(short_run, tmp_path, also={"frf": writer("x")})


def test_a_failure_in_the_forked_process_says_where_it_was_raised():
    # the frames stay in the child: the exception raised here carries them as a note, which a traceback prints
    import time

    def broken_in_the_child():
        raise ZeroDivisionError("in the child")

    with pytest.raises(ZeroDivisionError) as info:
        run_report._written_in_fork({"broken": broken_in_the_child, "fine": lambda: "here"}, lambda: time.sleep(0.3))
    notes = "\n".join(getattr(info.value, "__notes__", []))
    assert "raised in the process drawing figures" in notes and "in broken_in_the_child" in notes
    assert str(info.value) == "in the child"  # the one-line message is unchanged
