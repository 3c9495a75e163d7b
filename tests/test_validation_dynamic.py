"""Chapter 5 against the thesis and Ford, Huxley & Simmons: the checks of
powerstroke.validation.dynamic, one test each (tolerances and reasons live with the checks).

Checks the model does not reproduce are strict xfails carrying the measured value and the
cause, so they fail the day they start to pass.
"""

import pytest

from powerstroke.validation import DYNAMIC_CHECKS, run_checks


def _param(check):
    marks = [pytest.mark.xfail(strict=True, reason=check.known_failure)] if check.known_failure else []
    return pytest.param(check, id=check.name, marks=marks)


@pytest.mark.parametrize("check", [_param(c) for c in DYNAMIC_CHECKS])
def test_dynamic_check(check):
    (result,) = run_checks(checks=[check])
    assert result.passed, (
        f"{check.name}: powerstroke {result.value:.5g}, expected {check.kind} {check.expected:g} "
        f"(tol {check.tolerance:g}); {check.reason}"
    )
