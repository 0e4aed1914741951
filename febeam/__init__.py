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

__version__ = "0.1.0"

__all__ = [
    "Beam", "PointMass", "BeamMesh", "LinearSystem", "RayleighDamping", "ModalDamping",
    "chain", "sdof", "modes", "poles", "ModalResult", "PoleResult",
    "fit_rayleigh", "rayleigh_for_modes", "with_modal_damping", "RayleighFit",
    "calibrate_modulus", "check_mismatch", "CalibrationResult", "CalibrationWarning",
    "FebeamError", "ModelError", "AnalysisError", "ConvergenceError", "StabilityError",
]
