"""febeam: finite-element modal and transient analysis of beams under complex-frequency excitation.

Units are SI throughout (m, kg, s, N, Pa) and angular frequencies in rad/s.

The public names below are loaded on first use (PEP 562 ``__getattr__``), so that
``import febeam`` costs only what is used: a command that computes poles does not
pay for scipy.signal, matplotlib, Rerun, meshio, h5py or pyuff.  Every name in
``__all__`` and every subpackage (``febeam.modal``, ``febeam.transient``, ...) is
reachable as an attribute as before.
"""

from __future__ import annotations

from ._lazy import lazy_names
from .errors import AnalysisError, ConvergenceError, FebeamError, ModelError, StabilityError

__version__ = "0.1.0"

# public name -> the module that defines it (relative to this package)
_LAZY = {
    **dict.fromkeys(("Beam", "Dashpot", "PointMass", "Spring"), ".model.beam"),
    **dict.fromkeys(("CalibrationResult", "CalibrationWarning", "calibrate_modulus", "check_mismatch"),
                    ".identify.calibration"),
    **dict.fromkeys(("RayleighFit", "fit_rayleigh", "rayleigh_for_modes", "with_modal_damping"), ".identify.damping"),
    **dict.fromkeys(("chain", "sdof"), ".model.lumped"),
    **dict.fromkeys(("ModalResult", "PoleResult", "modes", "poles"), ".modal"),
    **dict.fromkeys(("BeamMesh", "LinearSystem", "ModalDamping", "RayleighDamping"), ".model.system"),
    **dict.fromkeys(("Location", "locate"), ".model.location"),
    **dict.fromkeys(("Model", "load_model"), ".model.modelfile"),
    **dict.fromkeys(("ComplexFrequency", "ExpSignal", "Harmonic", "Sampled", "Signal", "ToneBurst", "T", "T_inverse"),
                    ".excitation.signals"),
    **dict.fromkeys(("BaseExcitation", "CentralDifference", "ExactModal", "GeneralizedAlpha", "HHT", "NodalLoad",
                     "Newmark", "Output", "PointForce", "TransientResult", "simulate", "time_grid"), ".transient"),
    **dict.fromkeys(("FRF", "NarrowbandLoadError", "Spectrum", "frf", "spectrum", "target_signal"),
                    ".frequency.spectral"),
    **dict.fromkeys(("BandEdgeError", "FitWarning", "QeffResult", "ResolutionWarning"), ".frequency.qeff"),
    **dict.fromkeys(("RecordSweepResult", "SweepResult", "record_length_sweep"), ".frequency.sweep"),
    # The functions febeam.frequency.qeff.qeff and febeam.frequency.sweep.sweep are not lifted here: their
    # names would hide the modules of those names.
    **dict.fromkeys(("RunResult", "run_experiment"), ".experiment.run"),
    **dict.fromkeys(("DesignResult", "design"), ".experiment.design"),
    **dict.fromkeys(("StudyResult", "study"), ".experiment.study"),
}

#: Subpackages and modules reachable as attributes (``febeam.modal``) without an explicit import.
_SUBMODULES = ("cli", "errors", "excitation", "experiment", "frequency", "identify", "io", "measurement", "modal",
               "model", "numerics", "progress", "threads", "transient", "viz")

#: Every public name: the errors (imported above) and the lazily loaded names, listed once in ``_LAZY``.
__all__ = ["FebeamError", "ModelError", "AnalysisError", "ConvergenceError", "StabilityError", *_LAZY]


__getattr__, __dir__ = lazy_names(globals(), _LAZY, _SUBMODULES)
