"""Model equations, grouped as the thesis groups them (chapter 3-4 equation numbers in each docstring)."""

from .isometric import IsometricConstants, isometric_constants
from .steady import Conditions, SteadyState, steady_state

__all__ = ["Conditions", "IsometricConstants", "SteadyState", "isometric_constants", "steady_state"]
