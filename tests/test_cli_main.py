"""The command-line shell: user errors in one line, bugs with their traceback, a closed pipe quietly."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

from febeam.cli import main as main_mod
from febeam.cli import modes as modes_cli
from febeam.cli.main import BROKEN_PIPE, main
from febeam.errors import AnalysisError

ROOT = Path(__file__).resolve().parents[1]


def _env():
    return {**os.environ, "PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg", "FEBEAM_PROGRESS": "0"}


def test_a_febeam_error_is_one_line_and_exit_2(monkeypatch, capsys):
    def refuse(args):
        raise AnalysisError("n must be >= 1, got 0")

    monkeypatch.setattr(modes_cli, "run", refuse)
    assert main(["modes", str(ROOT / "models" / "sdof.toml")]) == 2
    assert capsys.readouterr().err == "febeam modes: error: n must be >= 1, got 0\n"


@pytest.mark.parametrize("exc", [ZeroDivisionError("division by zero"), ValueError("a bug, not a user error"),
                                 KeyError("x"), TypeError("bad call")])
def test_any_other_exception_is_a_bug_and_surfaces(monkeypatch, exc):
    def broken(args):
        raise exc

    monkeypatch.setattr(modes_cli, "run", broken)
    with pytest.raises(type(exc)) as info:  # main re-raises: the interpreter prints the traceback
        main(["modes", str(ROOT / "models" / "sdof.toml")])
    assert info.value is exc


def test_a_damaged_zip_archive_is_a_user_error(monkeypatch, capsys, tmp_path):
    # the shell recognises zipfile's error without importing zipfile itself: raised here by zipfile for real
    import zipfile

    damaged = tmp_path / "damaged.zip"
    damaged.write_bytes(b"PK\x03\x04 not a zip archive")

    def read_it(args):
        zipfile.ZipFile(damaged)

    monkeypatch.setattr(modes_cli, "run", read_it)
    assert main(["modes", str(ROOT / "models" / "sdof.toml")]) == 2
    assert capsys.readouterr().err == "febeam modes: error: File is not a zip file\n"


def test_argparse_errors_are_one_line(capsys):
    assert main(["modes"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("febeam modes: ") and err.count("\n") == 1


def test_a_closed_stdout_ends_quietly():
    # The reader is gone before febeam writes a byte: every write to stdout fails with EPIPE.
    cmd = [sys.executable, "-m", "febeam", "poles", str(ROOT / "models" / "sdof.toml"), "--json"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=_env(), cwd=ROOT)
    proc.stdout.close()
    err = proc.stderr.read()
    proc.stderr.close()
    assert proc.wait(timeout=120) == BROKEN_PIPE
    assert err == b""


def test_head_of_the_json_through_a_shell_pipe():
    cmd = f"{sys.executable} -m febeam poles models/acrylic.toml --json | head -c 10"
    proc = subprocess.run(["bash", "-c", f"set -o pipefail; {cmd}"], capture_output=True, env=_env(), cwd=ROOT,
                          timeout=120)
    assert proc.stdout == b'{\n  "model"'[:10] and proc.stderr == b""
    assert proc.returncode in (0, BROKEN_PIPE)  # 0 when the whole output fitted in the pipe before head left


def test_silence_stdout_without_a_descriptor_is_harmless(monkeypatch):
    import io

    monkeypatch.setattr(sys, "stdout", io.StringIO())
    main_mod._silence_stdout()  # a test's capture has no file descriptor: nothing to redirect
