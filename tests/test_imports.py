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

#: What `febeam poles` and `febeam modes` must not run: the presentation and signal libraries, scipy's
#: optimisers, febeam's transient, frequency-domain and measurement-processing code, and numpy's test
#: and Fortran-wrapping tools (named by a module their code imports: scipy's copy of the numpy namespace
#: may hold `numpy.testing` as a module not yet loaded).
UNUSED_BY_MODAL_COMMANDS = (*HEAVY, "scipy.optimize", "febeam.transient", "febeam.frequency", "febeam.viz",
                            "febeam.io", "febeam.experiment", "febeam.excitation", "febeam.measurement.processing",
                            "febeam.measurement.measure", "febeam.measurement.antialias", "numpy.testing._private.utils",
                            "unittest", "numpy.f2py.crackfortran", "numpy.polynomial.polynomial")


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


@pytest.mark.parametrize("command", ["poles", "modes"])
@pytest.mark.parametrize("model", ["acrylic", "aluminium"])
def test_modal_commands_run_only_what_they_use(command, model):
    # both shipped models have a [measurement] table: it is read and checked, but not processed
    code = ("import sys\nfrom febeam.cli.main import main\n"
            "import io, contextlib\nwith contextlib.redirect_stdout(io.StringIO()):\n"
            f"    assert main([{command!r}, {str(MODELS / (model + '.toml'))!r}]) == 0")
    assert _loaded_after(code, UNUSED_BY_MODAL_COMMANDS) == []


def test_numpy_submodules_deferred_by_the_command_still_work():
    code = ("import io, contextlib\nfrom febeam.cli.main import main\n"
            "with contextlib.redirect_stdout(io.StringIO()):\n"
            f"    assert main(['poles', {str(MODELS / 'acrylic.toml')!r}]) == 0\n"
            "import numpy as np\n"
            "np.testing.assert_allclose(np.polynomial.Polynomial([1.0, 2.0])(3.0), 7.0)\n"
            "from numpy.testing import assert_array_equal\n"
            "import numpy.polynomial.chebyshev as cheb\n"
            "assert cheb.chebval(0.5, [0.0, 1.0]) == 0.5\n"
            "import numpy.f2py\nassert callable(numpy.f2py.run_main)")
    assert "numpy.testing._private.utils" in _loaded_after(code, ("numpy.testing._private.utils",))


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


def test_run_frames_do_not_load_scipy_signal():
    # the frames of the bundled run (41 nodes, 3000 frames per omega_i) come from the block kernel and
    # the modal coordinates: no lfilter
    code = ("from febeam.model.modelfile import load_model\nfrom febeam.experiment.run import run_experiment\n"
            f"run = run_experiment(load_model({str(MODELS / 'acrylic.toml')!r}), progress=False)\n"
            "assert all(s.w_frames.shape == (3000, 41) for s in run.simulations)")
    assert "scipy.signal" not in _loaded_after(code, ("scipy.signal",))


def test_sweep_q_eff_and_its_record_bound_load_no_optimizer():
    # the closed-form sweep of a run's Q_eff figure reads record-limited curves near omega_i*, whose warning
    # compares them with the sweep's bound (a root of the record window) and its excess (a minimum over the
    # growth rate): both come from febeam's own bracketing search, not from scipy.optimize (~0.1 s to import)
    code = ("import warnings\nimport numpy as np\nfrom febeam import sdof\n"
            "from febeam.frequency.qeff import RecordLimitWarning\nfrom febeam.frequency.sweep import sweep\n"
            "system = sdof(1.0, 100.0**2, 2 * 0.01 * 100.0)\n"
            "with warnings.catch_warnings(record=True) as seen:\n"
            "    warnings.simplefilter('always')\n"
            "    res = sweep(system, [0.0, 1.0], np.linspace(90.0, 110.0, 61), duration=20.0, dt=1e-3,\n"
            "                force='x1', output='x1', windows=None, progress=False)\n"
            "assert any(issubclass(w.category, RecordLimitWarning) for w in seen), [str(w.message) for w in seen]\n"
            "assert np.all(np.isfinite(res.q_eff)), res.q_eff")
    assert _loaded_after(code, ("scipy.optimize",)) == []


#: What `febeam run` must not have loaded when its experiment is computed, before it writes anything: the
#: presentation libraries and the file writers' libraries (meshio for modes.vtu, h5py for the XDMF heavy
#: data, zipfile for timeseries.npz) load where their files are written; scipy.optimize, scipy.signal and
#: scipy.fft (with scipy.special: the transforms run on numpy.fft) are needed by no part of the computation.
UNUSED_BEFORE_THE_RUN_WRITES = (*HEAVY, "scipy.optimize", "scipy.fft", "scipy.special", "zipfile")


def test_run_computes_its_experiment_before_loading_any_writer_or_presentation_library():
    # the command's own steps: the parser of `run` alone, the model, the experiment
    code = ("from febeam.cli import main as m\n"
            "m.short_idle_spin()\nm.defer_numpy_submodules()\n"
            f"argv = ['run', {str(MODELS / 'acrylic.toml')!r}]\n"
            "args = m.build_parser(argv).parse_args(argv)\n"
            "from febeam.cli._common import load\nfrom febeam.experiment.run import run_experiment\n"
            "run = run_experiment(load(args), progress=False)\n"
            "assert [round(s.q_eff, 3) for s in run.simulations] == [17.602, 31.974, 980.551], run")
    assert _loaded_after(code, UNUSED_BEFORE_THE_RUN_WRITES) == []


@pytest.mark.parametrize("command", ["run", "design", "export", "identify", "qeff", "validate"])
def test_declaring_a_subcommands_options_loads_no_solver(command):
    # `febeam <command> --help` and the parser of a command whose module needs no model at import: the model
    # reader (scipy's linear algebra, the modal solvers) and scipy.optimize load when the command runs
    code = f"from febeam.cli.main import build_parser\nbuild_parser([{command!r}])"
    names = ("febeam.model.modelfile", "scipy.sparse", "scipy.linalg", "scipy.optimize", *HEAVY)
    assert _loaded_after(code, names) == []


def test_top_level_help_loads_no_optimizer_or_presentation_library():
    code = "from febeam.cli.main import build_parser\nbuild_parser([]).format_help()"
    assert _loaded_after(code, HEAVY + ("scipy.optimize",)) == []


def test_xdmf_deflection_is_written_without_meshio(tmp_path):
    # meshio writes modes.vtu only; the XDMF series are febeam's own XML (and h5py's HDF5)
    code = ("import numpy as np\nimport febeam\nfrom febeam.viz.export import write_deflection_xdmf\n"
            "system = febeam.Beam.rectangular(0.13, 0.02, 4.76e-3, 4.35e9, 1180, n_elements=4).system()\n"
            "t = np.linspace(0.0, 1.0, 5)\n"
            f"path = write_deflection_xdmf(system, t, np.ones((5, system.n_dof)), {str(tmp_path / 'u.xdmf')!r}, "
            "heavy='xml')\n"
            "assert path.stat().st_size > 0")
    assert _loaded_after(code, ("meshio",)) == []
