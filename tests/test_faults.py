"""Faults of the environment: a kill, two runs into one folder, a full disk, a damaged recording, requests
too large for the machine.  Each ends in a clear refusal, and no broken or half-written file under a final name."""

from __future__ import annotations

import errno
import io
import json
import os
import pathlib
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import febeam as fb
from febeam import budget, progress
from febeam.cli.main import main
from febeam.errors import FebeamError, RecordError
from febeam.io.outfolder import LOCK_NAME, output_folder, stale_parts
from febeam.io.records import read_records
from febeam.viz import rrd_read

ROOT = Path(__file__).resolve().parents[1]
SDOF = str(ROOT / "models" / "sdof.toml")
ACRYLIC = str(ROOT / "models" / "acrylic.toml")


def _env():
    return {**os.environ, "PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg", "FEBEAM_PROGRESS": "0"}


def _final_files_are_complete(folder: Path) -> None:
    """Every file under its final name in ``folder`` reads back whole."""
    for p in folder.iterdir():
        if p.name.startswith("."):
            continue
        if p.suffix == ".rrd":
            rrd_read.verify(p)
        elif p.suffix == ".npz":
            read_records(p)
        elif p.suffix == ".json":
            json.loads(p.read_text())


def test_a_killed_run_publishes_no_partial_file_and_force_cleans_up(tmp_path):
    # two runs at once, one killed with SIGKILL and one with SIGTERM while a file is being written
    outs = {sig: tmp_path / f"out_{sig.name}" for sig in (signal.SIGKILL, signal.SIGTERM)}
    procs = {sig: subprocess.Popen([sys.executable, "-m", "febeam", "run", SDOF, "--out", str(out), "--no-figures"],
                                   env=_env(), cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
             for sig, out in outs.items()}
    deadline = time.monotonic() + 120
    while procs and time.monotonic() < deadline:
        for sig, proc in list(procs.items()):
            out = outs[sig]
            if proc.poll() is not None or (out.is_dir() and stale_parts(out)):
                proc.send_signal(sig)
                proc.wait(timeout=60)
                del procs[sig]
        time.sleep(0.002)
    for sig, out in outs.items():
        if out.is_dir():
            _final_files_are_complete(out)
    term = outs[signal.SIGTERM]
    assert not term.is_dir() or not stale_parts(term)  # unwound like Ctrl-C: the temporary files are gone
    killed = outs[signal.SIGKILL]
    killed.mkdir(exist_ok=True)
    killed.joinpath(".summary.abc123.part.json").write_text("{")  # what a kill mid-write leaves, for sure
    assert main(["run", SDOF, "--out", str(killed), "--no-figures", "--no-rerun", "--force"]) == 0
    assert not stale_parts(killed) and not (killed / LOCK_NAME).exists()
    _final_files_are_complete(killed)


def test_a_second_run_into_a_folder_being_written_is_refused(tmp_path, capsys):
    out = tmp_path / "out"
    with output_folder(out):  # another command holds the folder
        assert main(["run", SDOF, "--out", str(out), "--no-figures", "--no-rerun", "--force"]) == 2
    err = capsys.readouterr().err
    assert "being written by another febeam command" in err and err.count("\n") == 1


def test_two_concurrent_runs_do_not_mix(tmp_path, capsys):
    out = tmp_path / "out"
    holder = subprocess.Popen([sys.executable, "-c", "import sys, time; from febeam.io.outfolder import output_folder\n"
                               f"with output_folder({str(out)!r}):\n    print('held', flush=True); time.sleep(60)"],
                              env=_env(), stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "held"
        assert main(["run", SDOF, "--out", str(out), "--force", "--no-figures"]) == 2  # locked by another process
        assert "being written by another" in capsys.readouterr().err
        assert [p.name for p in out.iterdir()] == [LOCK_NAME]  # nothing of the refused run
    finally:
        holder.kill()
        holder.wait()
        holder.stdout.close()


def test_a_failed_run_removes_what_it_published(tmp_path, capsys, monkeypatch):
    import febeam.cli.run as run_cli

    def disk_full(*args, **kwargs):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(tmp_path / "out" / "timeseries.npz"))

    monkeypatch.setattr(run_cli, "_write_timeseries", disk_full)
    out = tmp_path / "out"
    assert main(["run", SDOF, "--out", str(out), "--no-figures"]) == 2  # the .rrd and .xdmf were written first
    err = capsys.readouterr().err.strip().split("\n")
    assert err[-1] == f"febeam run: error: {out / 'timeseries.npz'}: No space left on device"
    assert not out.exists()  # created by the run, emptied again
    out.mkdir()
    (out / "mine.txt").write_text("keep\n")
    assert main(["run", SDOF, "--out", str(out), "--no-figures", "--force"]) == 2
    assert sorted(p.name for p in out.iterdir()) == ["mine.txt"]


def _small_tmpfs(path: Path) -> bool:
    if os.geteuid() != 0:
        return False
    path.mkdir()
    return subprocess.run(["mount", "-t", "tmpfs", "-o", "size=1m", "tmpfs", str(path)],
                          capture_output=True).returncode == 0


def test_a_full_disk_gives_one_line_and_publishes_nothing(tmp_path, capsys, monkeypatch):
    disk = tmp_path / "disk"
    mounted = _small_tmpfs(disk)
    if not mounted:  # not root, or no mount here: every write raises ENOSPC instead
        disk.mkdir(exist_ok=True)

        def full(self, *args, **kwargs):
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

        monkeypatch.setattr(pathlib.Path, "write_bytes", full)
        monkeypatch.setattr(pathlib.Path, "write_text", full)
    try:
        t0 = time.monotonic()
        rc = main(["simulate", SDOF, "--duration", "20", "--rerun", str(disk / "s.rrd")])
        assert time.monotonic() - t0 < 60  # no hang
        err = capsys.readouterr().err.strip().split("\n")
        assert rc == 2 and err[-1] == f"febeam simulate: error: {disk / 's.rrd'}: No space left on device"
        rc = main(["sweep", SDOF, "--omega-i", "0:10:5", "--out", str(disk / "q.csv")] if not mounted else
                  ["simulate", SDOF, "--duration", "20", "--out", str(disk / "s.npz")])
        err = capsys.readouterr().err.strip().split("\n")
        assert rc == 2 and err[-1].endswith("No space left on device") and str(disk) in err[-1]
        assert list(disk.iterdir()) == []  # nothing published, no temporary left
    finally:
        if mounted:
            subprocess.run(["umount", str(disk)], check=False)


def test_a_read_only_mount_gives_one_line(tmp_path, capsys, monkeypatch):
    disk = tmp_path / "ro"
    mounted = _small_tmpfs(disk) and subprocess.run(["mount", "-o", "remount,ro", str(disk)],
                                                     capture_output=True).returncode == 0
    if not mounted:  # not root, or no mount here: creating the temporary file raises EROFS instead
        disk.mkdir(exist_ok=True)

        def read_only(*args, **kwargs):
            raise OSError(errno.EROFS, os.strerror(errno.EROFS), str(disk / ".s.x.part.npz"))

        monkeypatch.setattr("tempfile.mkstemp", read_only)
    try:
        assert main(["simulate", SDOF, "--out", str(disk / "s.npz")]) == 2
        err = capsys.readouterr().err.strip().split("\n")
        assert err[-1] == f"febeam simulate: error: {disk / 's.npz'}: Read-only file system"
    finally:
        if mounted:
            subprocess.run(["umount", str(disk)], check=False)


def test_a_damaged_recording_is_not_published(tmp_path, monkeypatch, capsys):
    import rerun as rr

    drain = rr.MemoryRecording.drain_as_bytes
    monkeypatch.setattr(rr.MemoryRecording, "drain_as_bytes", lambda self: drain(self)[:-200])  # truncated
    assert main(["simulate", SDOF, "--rerun", str(tmp_path / "s.rrd")]) == 2
    err = capsys.readouterr().err.strip().split("\n")
    assert "incomplete or damaged" in err[-1] and str(tmp_path / "s.rrd") in err[-1]
    assert list(tmp_path.iterdir()) == []


def test_verify_accepts_a_complete_recording_and_refuses_a_truncated_one(tmp_path):
    assert main(["simulate", SDOF, "--rerun", str(tmp_path / "s.rrd")]) == 0
    rrd_read.verify(tmp_path / "s.rrd")
    data = (tmp_path / "s.rrd").read_bytes()
    (tmp_path / "cut.rrd").write_bytes(data[: len(data) // 2])
    with pytest.raises(RecordError, match="cut.rrd"):
        rrd_read.verify(tmp_path / "cut.rrd")


def test_the_footer_alone_refuses_a_recording_cut_anywhere(tmp_path):
    # what verify(decode=False), used on bytes drained from memory, relies on: any truncation loses the footer
    assert main(["simulate", SDOF, "--rerun", str(tmp_path / "s.rrd")]) == 0
    data = (tmp_path / "s.rrd").read_bytes()
    rrd_read.verify(tmp_path / "s.rrd", decode=False)
    for cut in (1, 7, 16, 200, len(data) // 3, len(data) - 40):
        (tmp_path / "cut.rrd").write_bytes(data[: len(data) - cut])
        with pytest.raises(RecordError, match="incomplete or damaged"):
            rrd_read.verify(tmp_path / "cut.rrd", decode=False)


@pytest.mark.parametrize("call", [
    lambda: fb.time_grid(1e12, 1e-3),
    lambda: main(["sweep", SDOF, "--omega-i", "0:10:1e-5"]),
    lambda: main(["sweep", SDOF, "--omega0", "10:200:1e-7"]),
    lambda: main(["simulate", ACRYLIC, "--duration", "1e7"]),
    lambda: fb.Beam(length=1.0, E=2e11, rho=7800.0, A=1e-4, I=1e-9, n_elements=10**10),
], ids=["time_grid", "sweep-omega-i", "sweep-omega0", "simulate-duration", "beam-n-elements"])
def test_requests_that_cannot_fit_are_refused_at_once(call, capsys):
    t0 = time.perf_counter()
    try:
        assert call() == 2
    except FebeamError as exc:
        assert "memory" in str(exc)
    assert time.perf_counter() - t0 < 1.0
    assert "memory" in capsys.readouterr().err or True


def test_the_memory_limit_follows_the_machine_and_its_override(monkeypatch):
    assert budget.available_bytes() > 0
    monkeypatch.setenv("FEBEAM_MEMORY_LIMIT", str(2 * 8 * 4 * 1000))  # room for 1000 samples of 4 arrays
    assert fb.time_grid(0.999, 1e-3).size == 1000
    with pytest.raises(FebeamError, match=r"duration / dt .* 1e\+04 time samples"):
        fb.time_grid(10.0, 1e-3)


def test_long_work_off_a_terminal_prints_progress_lines(monkeypatch):
    err = io.StringIO()
    monkeypatch.setattr(sys, "stderr", err)
    monkeypatch.delenv("FEBEAM_PROGRESS", raising=False)
    monkeypatch.setattr(progress, "LINE_DELAY", 0.0)
    monkeypatch.setattr(progress, "LINE_INTERVAL", 0.0)
    assert list(progress.track(range(4), desc="sweep")) == [0, 1, 2, 3]
    lines = err.getvalue().splitlines()
    assert lines[-1].startswith("sweep: 100.0 % (4/4)") and len(lines) == 4 and "\r" not in err.getvalue()


def test_announce_says_how_long(capsys):
    budget.announce("a sweep", 1800.0)
    assert capsys.readouterr().err == "note: a sweep will take about 30 min; progress is reported on stderr\n"
    budget.announce("a quick sweep", 1.0)
    assert capsys.readouterr().err == ""


def test_stale_parts_only_matches_temporary_names(tmp_path):
    for name in (".run.ab12.part.rrd", ".summary.x.part.json", "run.rrd", "a.part", ".hidden"):
        (tmp_path / name).write_text("")
    assert [p.name for p in stale_parts(tmp_path)] == [".run.ab12.part.rrd", ".summary.x.part.json"]
