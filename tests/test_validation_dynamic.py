"""Chapter 5 against the thesis and Ford, Huxley & Simmons: the checks of
powerstroke.validation.dynamic, one test each (tolerances and reasons live with the checks).

Checks the model does not reproduce are strict xfails carrying the measured value and the
cause, so they fail the day they start to pass.
"""

import pytest

from powerstroke.validation import DYNAMIC_CHECKS

from helpers import assert_check_passes, check_param


@pytest.mark.parametrize("check", [check_param(c) for c in DYNAMIC_CHECKS])
def test_dynamic_check(check):
    assert_check_passes(check)


def test_t2_of_large_releases_is_bounded_by_activation_from_rest():
    """Why the 13.5 nm check is a known failure (docs/thesis-decoding.md section 12).

    A release that drives x_bar to 0 can at best detach every bridge. What follows is then an
    activation from rest (N_s = 0, x_bar = 0, fixed length): while x_bar climbs back to x_bar_0,
    F re-attaches bridges. The tetanus from rest gives that tension when x_bar returns, a lower
    bound on T2 whatever phi is (at v_a = 0 Eq. 5.9 leaves D = 1). The bound is 0.112 T0, above the
    fact's 0.1; this test fails, and tells whoever changes the model to revisit the xfail, if it drops.
    """
    import numpy as np

    from powerstroke.analysis.transients import x_bar_return_time
    from powerstroke.experiments import length_step, tetanus
    from powerstroke.simulation.run import initial_state

    r = tetanus(800.0)
    N_iso, x_iso = initial_state(r.constants)[:2]
    back = x_bar_return_time(r.t, r.x_bar, r.x_bar_0, r.t[0])
    bound = np.interp(back, r.t, r.tension) / (r.constants.k * N_iso * x_iso)
    # 0.005: the bound moves by less than 1e-3 with the solver tolerance; more means the model changed
    assert bound == pytest.approx(0.112, abs=0.005)
    assert bound > 0.1
    d, _ = length_step(-13.5, 0.2)
    assert d["T2"] >= bound  # the floor keeps N_s higher than the all-detached bound, never lower


def test_the_eq_5_5_check_can_see_eq_5_5():
    """The check "load ramps of Fig. 5.9 the fibre holds" fails without Eq. 5.5's reduction of G.

    A90 = A91 = 0 leaves the factor 1 + [bracket]^2 in G's denominator instead of 1 + e^17
    [bracket]^2, with the bracket (rad/ms^2 * rad/ms) far below 1: the reduction is gone. The
    tetanus rise time cannot tell the two apart (231 against 233.5 ms), this check can.
    """
    from powerstroke import THESIS
    from powerstroke.validation.dynamic import FIG_5_9_LOADS, _held_fig_5_9_loads

    assert _held_fig_5_9_loads(THESIS) == len(FIG_5_9_LOADS)
    assert _held_fig_5_9_loads(THESIS.replace(A90=0.0, A91=0.0)) < len(FIG_5_9_LOADS)
