"""Test-session settings.

The first compilation in a new environment prints one line on stderr (powerstroke._jit). Which
test triggers it depends on the order and on the machine's cache, so the tests that assert a
command's stderr exactly would pass or fail by accident: the notice is silenced here, and
tests/test_startup.py checks it in processes of its own, with the variable removed.
"""

import os

os.environ.setdefault("POWERSTROKE_QUIET_COMPILE", "1")
