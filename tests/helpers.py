"""Helpers shared by the test modules (pytest puts this folder on sys.path)."""

import pytest

from powerstroke import InputError


def one_line_input_error(call, *fragments):
    """``call()`` raises an InputError whose message is one line holding every fragment."""
    with pytest.raises(InputError) as err:
        call()
    message = str(err.value)
    assert "\n" not in message, message
    for fragment in fragments:
        assert fragment in message, message
    return message


def check_param(check):
    """A validation check as a pytest parameter; a known failure is a strict xfail, so that it
    fails the day it starts to pass."""
    marks = [pytest.mark.xfail(strict=True, reason=check.known_failure)] if check.known_failure else []
    return pytest.param(check, id=check.name, marks=marks)


def assert_check_passes(check):
    """Run one validation check and fail with its measured value, expectation and reason."""
    from powerstroke.validation import run_checks

    (result,) = run_checks(checks=[check])
    assert result.passed, (
        f"{check.name}: powerstroke {result.value:.5g}, expected {check.compare} {check.expected:g} "
        f"(tol {check.tolerance:g}); {check.reason}"
    )
