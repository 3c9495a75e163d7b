"""Parameter identification (Levenberg-Marquardt and criteria-based, as the thesis did)."""

from .lengthening import identify_delta_d

__all__ = ["identify_delta_d"]
