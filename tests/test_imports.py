"""`import febeam` stays light: heavy libraries load only when a command or function needs them."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

import febeam

HEAVY = ("matplotlib", "rerun", "scipy.signal", "scipy.stats", "meshio", "h5py", "pyuff")


def _loaded_after(code: str, heavy: tuple[str, ...] = HEAVY) -> list[str]:
    """The ``heavy`` modules imported by a fresh interpreter that runs ``code``."""
    probe = f"{code}\nimport json, sys\nprint(json.dumps([m for m in {heavy!r} if m in sys.modules]))"
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
    return json.loads(done.stdout.splitlines()[-1])


def test_import_febeam_loads_no_heavy_library():
    assert _loaded_after("import febeam") == []


def test_poles_command_loads_no_presentation_or_signal_library():
    code = ("import sys\nfrom febeam.cli.main import main\n"
            "import io, contextlib\nwith contextlib.redirect_stdout(io.StringIO()):\n"
            "    assert main(['poles', 'models/acrylic.toml']) == 0")
    assert _loaded_after(code) == []


def test_run_path_writers_frf_and_q_eff_load_no_optimizer_signal_or_presentation_library():
    # scipy.optimize and scipy.signal take most of a second each: a run's FRF (chirp z) and Q_eff (half-power,
    # checked against the burst's record bound, whose constant is found by root finding) must need neither, nor
    # must the modules that write its files
    code = ("import numpy as np\n"
            "import febeam.cli.run, febeam.io.records, febeam.viz.export, febeam.viz.xdmf\n"
            "from febeam.frequency.qeff import half_power\n"
            "from febeam.frequency.spectral import spectrum\n"
            "t = 1e-3 * np.arange(4000)\n"
            "assert spectrum(t, np.sin(100 * t), np.linspace(90.0, 110.0, 201), method='czt').method == 'czt'\n"
            "w = np.linspace(90.0, 110.0, 2001)\n"
            "q = half_power(w, 1 / np.abs(100.0**2 - w**2 + 2j * 0.01 * 100.0 * w), record_length=10.0)\n"
            "assert abs(q.q_eff - 50.0) < 0.1 and q.resolved, q")
    assert _loaded_after(code, HEAVY + ("scipy.optimize",)) == []


def test_every_public_name_and_subpackage_resolves():
    for name in febeam.__all__:
        assert getattr(febeam, name) is not None, name
    assert set(febeam.__all__) <= set(dir(febeam))
    assert febeam.modal.poles is febeam.poles and febeam.transient.simulate is febeam.simulate
    from febeam import Beam, study  # noqa: F401  (from-imports go through the same lazy path)


def test_unknown_attribute_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no_such_name"):
        febeam.no_such_name  # noqa: B018
