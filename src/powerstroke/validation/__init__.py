"""Quantitative checks against the thesis and the data: one list, used by the tests and reports."""

from .check import Check, CheckResult, on_figure, run_checks
from .checks import STEADY_CHECKS
from .dynamic import DYNAMIC_CHECKS

ALL_CHECKS = STEADY_CHECKS + DYNAMIC_CHECKS

__all__ = ["ALL_CHECKS", "DYNAMIC_CHECKS", "STEADY_CHECKS", "Check", "CheckResult", "on_figure", "run_checks"]
