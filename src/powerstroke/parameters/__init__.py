"""Parameter sets: immutable, each value with its unit, source and bounds."""

from ._spec import Parameter, ParameterSet, parameter_table, unknown_parameter_message
from .overrides import load_parameter_file
from .thesis import SPECS, THESIS, THESIS_PRINTED, thesis_parameters

__all__ = ["Parameter", "ParameterSet", "SPECS", "THESIS", "THESIS_PRINTED", "thesis_parameters", "load_parameter_file",
           "parameter_table", "unknown_parameter_message"]
