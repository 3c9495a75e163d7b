"""Chapter 4 against the thesis and the data: the checks of powerstroke.validation, one test each.

Tolerances and their reasons live with the checks (src/powerstroke/validation/checks.py), so
that the reproduction report and this suite cannot disagree.
"""

import pytest

from powerstroke.validation import STEADY_CHECKS, run_checks

from helpers import assert_check_passes, check_param


@pytest.mark.parametrize("check", [check_param(c) for c in STEADY_CHECKS])
def test_steady_check(check):
    assert_check_passes(check)


def test_checks_can_fail():
    """A check is not a tautology: a deliberately wrong expectation fails."""
    from dataclasses import replace

    wrong = replace(STEADY_CHECKS[0], expected=STEADY_CHECKS[0].expected * 1.5)
    (result,) = run_checks(checks=[wrong])
    assert not result.passed
