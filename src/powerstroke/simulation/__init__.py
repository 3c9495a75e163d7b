"""Running protocols through the dynamic model."""

from .run import SimulationResult, simulate

__all__ = ["SimulationResult", "simulate"]
