"""Modal analysis: undamped modes and complex poles."""

from .modes import ModalResult, modes
from .poles import PoleResult, poles

__all__ = ["ModalResult", "PoleResult", "modes", "poles"]
