"""febeam: finite-element modal and transient analysis of beams under complex-frequency excitation.

Units are SI throughout (m, kg, s, N, Pa) and angular frequencies in rad/s.
"""

from .beam import Beam, PointMass
from .calibration import CalibrationResult, CalibrationWarning, calibrate_modulus, check_mismatch
from .damping import RayleighFit, fit_rayleigh, rayleigh_for_modes, with_modal_damping
from .errors import AnalysisError, ConvergenceError, FebeamError, ModelError, StabilityError
from .lumped import chain, sdof
from .modal import ModalResult, PoleResult, modes, poles
from .system import BeamMesh, LinearSystem, ModalDamping, RayleighDamping
from .modelfile import Model, load_model
from .signals import ComplexFrequency, ExpSignal, Harmonic, Sampled, Signal, ToneBurst, T, T_inverse
from .transient import (
    BaseExcitation, CentralDifference, ExactModal, GeneralizedAlpha, HHT, NodalLoad, Newmark, Output,
    PointForce, TransientResult, simulate, time_grid,
)
from .spectral import FRF, NarrowbandLoadError, Spectrum, frf, spectrum, target_signal
from .qeff import BandEdgeError, FitWarning, QeffResult, ResolutionWarning
from .sweep import RecordSweepResult, SweepResult, record_length_sweep
# The functions febeam.qeff.qeff and febeam.sweep.sweep are not lifted here: their
# names would hide the modules febeam.qeff and febeam.sweep.
from .experiment import RunResult, run_experiment

__version__ = "0.1.0"

__all__ = [
    "Beam", "PointMass", "BeamMesh", "LinearSystem", "RayleighDamping", "ModalDamping",
    "chain", "sdof", "modes", "poles", "ModalResult", "PoleResult",
    "fit_rayleigh", "rayleigh_for_modes", "with_modal_damping", "RayleighFit",
    "calibrate_modulus", "check_mismatch", "CalibrationResult", "CalibrationWarning",
    "FebeamError", "ModelError", "AnalysisError", "ConvergenceError", "StabilityError",
    "Model", "load_model",
    "Signal", "Harmonic", "ComplexFrequency", "ToneBurst", "Sampled", "ExpSignal", "T", "T_inverse",
    "simulate", "time_grid", "TransientResult", "PointForce", "NodalLoad", "BaseExcitation", "Output",
    "ExactModal", "Newmark", "HHT", "GeneralizedAlpha", "CentralDifference",
    "FRF", "Spectrum", "frf", "spectrum", "target_signal",
    "QeffResult", "BandEdgeError", "ResolutionWarning", "FitWarning", "NarrowbandLoadError",
    "SweepResult", "RecordSweepResult", "record_length_sweep",
    "RunResult", "run_experiment",
]
