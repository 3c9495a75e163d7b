"""Parameter sets: immutable, each value with its unit, source and bounds."""

from ._spec import Parameter, ParameterSet, parameter_table, unknown_parameter_message
from .overrides import load_parameter_file
from .thesis import PARAMETER_SETS, REIDENTIFIED, REIDENTIFIED_AGAINST, SPECS, THESIS, THESIS_PRINTED, thesis_parameters

__all__ = ["PARAMETER_SETS", "Parameter", "ParameterSet", "REIDENTIFIED", "REIDENTIFIED_AGAINST", "SPECS", "THESIS", "THESIS_PRINTED", "thesis_parameters", "load_parameter_file",
           "parameter_table", "unknown_parameter_message"]
