"""febeam.threads: the BLAS thread cap is set inside the block and restored after it (read back with
threadpoolctl.threadpool_info, which asks each loaded BLAS library)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from threadpoolctl import threadpool_info, threadpool_limits

from febeam import threads
from febeam.errors import AnalysisError
from febeam.threads import ENV, blas_threads, thread_limit


def blas_counts() -> list[int]:
    return [lib["num_threads"] for lib in threadpool_info() if lib["user_api"] == "blas"]


@pytest.fixture
def two_threads():
    """BLAS at 2 threads for the test (whatever OPENBLAS_NUM_THREADS the run was started with)."""
    np.dot(np.ones((2, 2)), np.ones(2))  # numpy's BLAS is loaded
    if not blas_counts():
        pytest.skip("no BLAS library visible to threadpoolctl")
    with threadpool_limits(2, user_api="blas"):
        if min(blas_counts()) != 2:
            pytest.skip("this BLAS build cannot run 2 threads")
        yield


def test_caps_to_one_and_restores(two_threads, monkeypatch):
    monkeypatch.delenv(ENV, raising=False)
    with blas_threads() as n:
        assert n == 1
        assert set(blas_counts()) == {1}
        with blas_threads() as inner:  # nested blocks keep the cap and give it back in order
            assert inner == 1 and set(blas_counts()) == {1}
        assert set(blas_counts()) == {1}
    assert set(blas_counts()) == {2}


def test_restores_after_an_exception(two_threads, monkeypatch):
    monkeypatch.delenv(ENV, raising=False)
    with pytest.raises(ZeroDivisionError):
        with blas_threads():
            assert set(blas_counts()) == {1}
            1 / 0
    assert set(blas_counts()) == {2}


def test_user_cap_never_raises_the_threads(two_threads, monkeypatch):
    monkeypatch.setenv(ENV, "5")
    with blas_threads() as n:
        assert n == 2 and set(blas_counts()) == {2}
    monkeypatch.setenv(ENV, "1")
    with blas_threads(10_000) as n:
        assert n == 1 and set(blas_counts()) == {1}
    assert set(blas_counts()) == {2}


def test_off_leaves_blas_alone(two_threads, monkeypatch):
    monkeypatch.setenv(ENV, "off")
    with blas_threads() as n:
        assert n is None and set(blas_counts()) == {2}


def test_auto_rule_uses_idle_cores_for_large_dense_work_only(monkeypatch):
    monkeypatch.delenv(ENV, raising=False)
    monkeypatch.setattr(threads, "usable_cores", lambda: 8)
    monkeypatch.setattr(os, "getloadavg", lambda: (3.0, 3.0, 3.0))  # this process + 2 others
    assert thread_limit(threads.DENSE_PARALLEL) == 6
    assert thread_limit(threads.DENSE_PARALLEL - 1) == 1
    assert thread_limit(0) == 1
    monkeypatch.setattr(os, "getloadavg", lambda: (12.0, 12.0, 12.0))  # busier than the cores
    assert thread_limit(threads.DENSE_PARALLEL) == 1


@pytest.mark.parametrize("value", ["0", "-2", "two", "1.5"])
def test_bad_setting_is_named(monkeypatch, value):
    monkeypatch.setenv(ENV, value)
    with pytest.raises(AnalysisError, match=f"{ENV} must be 'auto', 'off' or a positive integer, got '{value}'"):
        thread_limit()


# ----------------------------------------------------------------- idle threads of the command line
_PROBE = """
import contextlib, io, json, os, sys
from threadpoolctl import threadpool_info
from febeam.cli.main import main
with contextlib.redirect_stdout(io.StringIO()):
    assert main(["poles", sys.argv[1]]) == 0
print(json.dumps([os.environ.get("OPENBLAS_THREAD_TIMEOUT"),
                  sorted(lib["num_threads"] for lib in threadpool_info() if lib["user_api"] == "blas")]))
"""


def _command_blas(env: dict) -> tuple[str | None, list[int]]:
    """OPENBLAS_THREAD_TIMEOUT and the BLAS thread counts after ``febeam poles`` in a fresh interpreter."""
    model = Path(__file__).resolve().parents[1] / "models" / "acrylic.toml"
    done = subprocess.run([sys.executable, "-c", _PROBE, str(model)], capture_output=True, text=True, env=env,
                          check=True)
    return tuple(json.loads(done.stdout.splitlines()[-1]))


def _clean_env(**extra) -> dict:
    env = {k: v for k, v in os.environ.items() if k not in (threads.IDLE_SPIN_ENV, ENV)}
    return {**env, **extra}


def test_the_command_lets_idle_blas_threads_sleep_and_keeps_their_number():
    plain = subprocess.run([sys.executable, "-c", "import json, scipy.linalg\nfrom threadpoolctl import threadpool_info\n"
                            "print(json.dumps(sorted(lib['num_threads'] for lib in threadpool_info() "
                            "if lib['user_api'] == 'blas')))"],
                           capture_output=True, text=True, env=_clean_env(), check=True)
    timeout, counts = _command_blas(_clean_env())
    assert timeout == threads.IDLE_SPIN
    assert counts == json.loads(plain.stdout)  # as many threads as without the setting


def test_the_users_setting_and_off_are_respected():
    assert _command_blas(_clean_env(OPENBLAS_THREAD_TIMEOUT="12"))[0] == "12"
    assert _command_blas(_clean_env(FEBEAM_BLAS_THREADS="off"))[0] is None


def test_short_idle_spin_does_nothing_once_numpy_is_loaded(monkeypatch):
    monkeypatch.delenv(threads.IDLE_SPIN_ENV, raising=False)
    assert not threads.short_idle_spin()  # this process has loaded numpy: its OpenBLAS read the environment
    assert threads.IDLE_SPIN_ENV not in os.environ
