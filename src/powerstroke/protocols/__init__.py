"""Experiment protocols as validated data (TOML files)."""

from .loader import load_protocol, protocol_from_dict
from .schema import Activate, Hold, LengthStep, LengthTrace, LoadClamp, Protocol, Ramp

__all__ = ["Activate", "Hold", "LengthStep", "LengthTrace", "LoadClamp", "Protocol", "Ramp",
           "load_protocol", "protocol_from_dict"]
