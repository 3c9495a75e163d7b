"""powerstroke: a two-state cross-bridge model of skeletal muscle, from its thesis to your data.

    >>> import powerstroke as ps
    >>> s = ps.steady_state([-1.0, 0.0, 0.5])   # um/s per half-sarcomere, + = stretch
    >>> s.tension / ps.THESIS.T0                 # relative tension
"""

from .errors import InputError, NumericalError, ParameterError, PowerstrokeError
from .model import Conditions, SteadyState, isometric_constants, steady_state
from .parameters import THESIS, ParameterSet, thesis_parameters
from .protocols import load_protocol
from .simulation import SimulationResult, simulate

__version__ = "0.1.0"

__all__ = [
    "THESIS", "Conditions", "InputError", "NumericalError", "ParameterError", "ParameterSet",
    "PowerstrokeError", "SimulationResult", "SteadyState", "isometric_constants", "load_protocol", "simulate",
    "steady_state", "thesis_parameters",
]
