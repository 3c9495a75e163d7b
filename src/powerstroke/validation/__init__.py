"""Quantitative checks against the thesis and the data: one list, used by the tests and reports."""

from .checks import STEADY_CHECKS, Check, CheckResult, run_checks

__all__ = ["STEADY_CHECKS", "Check", "CheckResult", "run_checks"]
