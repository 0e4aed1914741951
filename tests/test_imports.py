"""`import febeam` stays light: heavy libraries load only when a command or function needs them."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

import febeam

HEAVY = ("matplotlib", "rerun", "scipy.signal", "scipy.stats", "meshio", "h5py", "pyuff")

MODELS = Path(__file__).resolve().parents[1] / "models"

def _loaded_after(code: str, names: tuple[str, ...] = HEAVY) -> list[str]:
    """The modules among ``names`` imported by a fresh interpreter that runs ``code``."""
    probe = f"{code}\nimport json, sys\nprint(json.dumps([m for m in {names!r} if m in sys.modules]))"
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
    return json.loads(done.stdout.splitlines()[-1])


def test_import_febeam_loads_no_heavy_library():
    assert _loaded_after("import febeam") == []


def test_poles_command_loads_no_presentation_or_signal_library():
    code = ("import sys\nfrom febeam.cli.main import main\n"
            "import io, contextlib\nwith contextlib.redirect_stdout(io.StringIO()):\n"
            "    assert main(['poles', 'models/acrylic.toml']) == 0")
    assert _loaded_after(code) == []


def test_measurement_chain_is_read_without_the_processing():
    code = "from febeam.measurement.config import measurement_from_dict"
    names = ("febeam.measurement.processing", "febeam.measurement.measure", "febeam.measurement.antialias",
             "febeam.frequency", "scipy.signal")
    assert _loaded_after(code, names) == []


@pytest.mark.parametrize("first", ["import febeam.measurement.measure", "from febeam.measurement.measure import _noise",
                                   "import febeam.measurement"])
def test_measure_is_the_function_whatever_is_imported_first(first):
    code = (f"{first}\nimport types\nfrom febeam.measurement import measure\nimport febeam.measurement as m\n"
            "assert isinstance(measure, types.FunctionType) and m.measure is measure, (measure, m.measure)")
    subprocess.run([sys.executable, "-c", code], check=True)


def test_every_measurement_name_resolves():
    import febeam.measurement as m

    for name in m.__all__:
        assert getattr(m, name) is not None, name
    assert set(m.__all__) <= set(dir(m))
    assert m.processing.Processing is m.Processing and m.presets.best_processing is m.best_processing
    with pytest.raises(AttributeError, match="no_such_name"):
        m.no_such_name  # noqa: B018


def test_every_public_name_and_subpackage_resolves():
    for name in febeam.__all__:
        assert getattr(febeam, name) is not None, name
    assert set(febeam.__all__) <= set(dir(febeam))
    assert febeam.modal.poles is febeam.poles and febeam.transient.simulate is febeam.simulate
    from febeam import Beam, study  # noqa: F401  (from-imports go through the same lazy path)


def test_unknown_attribute_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no_such_name"):
        febeam.no_such_name  # noqa: B018
