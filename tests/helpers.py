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
