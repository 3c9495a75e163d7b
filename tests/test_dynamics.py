"""The dynamic model of chapter 5 against chapter 4, the thesis's transients and the FHS facts.

Each test names the fact it checks and where it comes from; tolerances are the issue's unless
stated. Facts the model does not reproduce are strict xfails with the measured value, so they
turn into failures the day they start to pass (and the marker must go).
"""

import numpy as np
import pytest

from powerstroke import THESIS, steady_state
from powerstroke.analysis.transients import oscillation, rise_time, t1_t2
from powerstroke.experiments import step_ladder
from powerstroke.protocols import protocol_from_dict
from powerstroke.simulation import simulate

V_M = THESIS.V_m


def run(steps, **head):
    return simulate(protocol_from_dict({"protocol": head, "step": steps}))


def step_response(amplitude, duration=0.2, **head):
    r = run([{"kind": "hold", "duration": "1 ms"},
             {"kind": "length_step", "amplitude": f"{amplitude} nm", "duration": f"{duration} ms", "recovery": "40 ms"}],
            **head)
    d = t1_t2(r.t, r.tension / r.tension[0], r.x_bar, 1.0, 1.0 + duration, r.x_bar_0, amplitude)
    return d, r


@pytest.mark.parametrize("u", [-0.95, -0.5, -0.1, 0.1, 0.5, 1.0])
def test_isovelocity_steady_state_equals_chapter_4(u):
    """Under isovelocity the dynamic model settles on chapter 4's steady state (issue: within 1%).
    Floor off: at -V_m the steady external tension is below the 1% floor and the fibre would go slack."""
    r = run([{"kind": "ramp", "velocity": f"{u * V_M} um/s", "duration": "1500 ms"}], tension_floor=0.0)
    s = steady_state([u * V_M])
    assert r.tension[-1] == pytest.approx(s.tension_external[0], rel=0.01)
    assert r.N_s[-1] == pytest.approx(s.N_s[0], rel=0.01)


def test_results_do_not_depend_on_solver_tolerance():
    """Tightening rtol and atol tenfold changes T1, T2 and the tetanus by < 0.5% (issue)."""
    protocol = protocol_from_dict({"step": [{"kind": "activate", "duration": "300 ms"},
                                            {"kind": "length_step", "amplitude": "-4 nm", "duration": "0.2 ms"}]})
    outs = []
    for rtol, atol in ((1e-8, 1e-10), (1e-9, 1e-11)):
        r = simulate(protocol, rtol=rtol, atol=atol)
        d = t1_t2(r.t, r.tension / r.T0, r.x_bar, 300.0, 300.2, r.x_bar_0, -4.0)
        outs.append(np.array([d["T1"], d["T2"], d["phase2_duration"], r.tension[np.searchsorted(r.t, 299.0)] / r.T0]))
    assert np.all(np.abs(outs[1] / outs[0] - 1) < 0.005)


def test_tetanus_rises_in_about_200_ms():
    """Sec. 5.2: A90, A91 'gave a 200 ms rise time'. Measured t90 = 217 ms; +/-30% allows for the
    thesis not saying which fraction it called 'risen'. x_bar reaches x_bar_0 within ~5 ms (about 3 ms)."""
    r = run([{"kind": "activate", "duration": "800 ms"}])
    T = r.tension / r.T0
    assert 140.0 <= rise_time(r.t, T, 0.9) <= 260.0
    t_x = r.t[np.argmax(r.x_bar >= r.x_bar_0 - 0.05)]
    assert 1.0 <= t_x <= 8.0
    assert 0.0 <= r.N_s.min() and r.N_s.max() <= r.constants.Z


def test_x_bar_recovers_in_ms_while_N_s_takes_about_200_ms():
    """Sec. 5.3.1: x_bar returns to x_bar_0 within 2-5 ms; N_s takes about 200 ms to settle."""
    r = run([{"kind": "hold", "duration": "1 ms"},
             {"kind": "length_step", "amplitude": "-3 nm", "duration": "0.2 ms", "recovery": "600 ms"}])
    d = t1_t2(r.t, r.tension / r.T0, r.x_bar, 1.0, 1.2, r.x_bar_0, -3.0)
    assert 2.0 <= d["phase2_duration"] <= 5.0
    N0 = r.N_s[0]
    outside = np.nonzero(np.abs(r.N_s / N0 - 1) > 0.02)[0]
    settle = r.t[outside[-1]] - 1.2
    assert 100.0 <= settle <= 400.0  # measured ~ 260 ms; "about 200 ms"


def _floor_intercept(duration):
    """Release at which T1 first reaches the 1% floor (bisection on the amplitude, 0.05 nm)."""
    lo, hi = 1.0, 12.0  # T1 above the floor at lo, at the floor at hi
    while hi - lo > 0.05:
        mid = 0.5 * (lo + hi)
        d, _ = step_response(-mid, duration)
        lo, hi = (lo, mid) if d["T1"] <= 0.0101 else (mid, hi)
    return 0.5 * (lo + hi)


@pytest.mark.parametrize("duration, expected", [(0.2, 6.0), (0.1, 4.0)])
def test_T1_reaches_zero_near_the_ford_huxley_simmons_release(duration, expected):
    """FHS 1977 / Sec. 5.1.2, 5.3.1: T1 reaches zero at about 6 nm (0.2 ms) and 4 nm (0.1 ms); +/-1 nm.
    Measured 6.4 and 4.3 nm with the provisional phi constants."""
    assert _floor_intercept(duration) == pytest.approx(expected, abs=1.0)


def test_small_steps_T2_near_T0_and_T1_flatter_for_slower_steps():
    """T2 within 0.85-1.2 T0 for |step| <= 2 nm; T1 against step size is flatter for 1 ms than for
    0.2 ms steps, and T2 changes less than T1 between the two (FHS 1977 Fig. 19, Sec. 5.3.1)."""
    amplitudes = [-2.0, -1.0, 1.0, 2.0]
    _, fast = step_ladder(amplitudes, 0.2)
    _, slow = step_ladder(amplitudes, 1.0)
    assert np.all((fast[:, 3] >= 0.85) & (fast[:, 3] <= 1.2))
    slope = lambda rows: (rows[3, 2] - rows[0, 2]) / 4.0  # T1 per nm, -2 to +2 nm  # noqa: E731
    assert slope(slow) < slope(fast)
    assert np.all(np.abs(slow[:, 3] - fast[:, 3]) < np.abs(slow[:, 2] - fast[:, 2]))


@pytest.mark.parametrize("amplitude", [-2.0, -3.0, -4.0])
def test_phase_2_lasts_2_to_5_ms_after_small_releases(amplitude):
    """FHS 1977 abstract: phase 2 lasts 2-5 ms. Measured 2.2, 3.1, 3.7 ms."""
    d, _ = step_response(amplitude)
    assert 2.0 <= d["phase2_duration"] <= 5.0


@pytest.mark.xfail(strict=True, reason="not reproduced: after a 2 nm stretch x_bar takes 7.2 ms to return "
                   "(lengthening phi, Eq. 5.10, with the provisional constants); see docs/thesis-decoding.md")
def test_phase_2_lasts_2_to_5_ms_after_a_small_stretch():
    d, _ = step_response(2.0)
    assert 2.0 <= d["phase2_duration"] <= 5.0


@pytest.mark.xfail(strict=True, reason="not reproduced: T2 after a 13.5 nm release is 0.25 T0, not < 0.1 "
                   "(N_s does not collapse while the fibre is held at the floor); see docs/thesis-decoding.md")
def test_T2_vanishes_for_releases_of_a_working_stroke():
    d, _ = step_response(-13.5)
    assert d["T2"] < 0.1


@pytest.mark.parametrize("load", [0.4, 0.8, 1.2, 1.4])
def test_load_steps_settle_on_the_steady_force_velocity_relation(load):
    """Fig. 5.7 / 5.10: load steps (50 mm muscle, mass proportional to load) settle, and the final
    velocity is chapter 4's at that tension (issue: within 5%; measured within 0.2%)."""
    r = run([{"kind": "hold", "duration": "1 ms"},
             {"kind": "load_clamp", "load": load, "duration": "400 ms", "muscle_length": "50 mm"}])
    late = r.t > 300.0
    v = float(np.mean(r.velocity[late]))
    u = np.linspace(-2.2, 2.1, 4301)
    s = steady_state(u)
    branch = u < 0 if load < 1.0 else u > 0
    v_steady = np.interp(load, s.tension_external[branch] / THESIS.T0, u[branch])
    assert v == pytest.approx(v_steady, rel=0.05)
    assert np.ptp(r.tension[late] / THESIS.T0) < 0.01


def test_fast_load_ramps_can_oscillate_without_settling():
    """Fig. 5.9: 4.5 ms load ramps, 10 mm muscle, mass 0.05 T0: for some loads the oscillation
    persists. Measured: persistent at 0.1 and 0.2 T0, decaying at the others."""
    persistent = []
    for load in (1.3, 1.2, 1.1, 0.4, 0.3, 0.2, 0.1):
        r = run([{"kind": "hold", "duration": "1 ms"},
                 {"kind": "load_clamp", "load": load, "ramp": "4.5 ms", "mass": 0.05, "duration": "300 ms",
                  "muscle_length": "10 mm"}])
        persistent.append(oscillation(r.t, r.tension / r.T0, 6.0)["persistent"])
    assert any(persistent) and not all(persistent)


def test_warmer_fibre_recovers_faster_with_larger_T2():
    """Sec. 5.3.3, Figs. 5.11-5.12: at 8.1 C against 1 C, faster early recovery and a larger T2 for
    the same release (measured at -4 nm: T2 0.89 vs 0.79, phase 2 2.3 vs 3.7 ms)."""
    cold, r_cold = step_response(-4.0, temperature="1 degC")
    warm, r_warm = step_response(-4.0, temperature="8.1 degC")
    assert warm["T2"] > cold["T2"] and warm["phase2_duration"] < cold["phase2_duration"]
    assert r_warm.tension[0] / r_cold.tension[0] == pytest.approx(THESIS.Sc2, rel=1e-6)  # Sc2 = 1.5


def test_length_trace_is_followed_exactly():
    """A length_trace step moves the half-sarcomere along the CSV's piecewise-linear length (to 1e-6 nm,
    the solver's atol on length) while the fibre stays taut."""
    from powerstroke import load_protocol

    protocol = load_protocol("examples/protocols/length_trace.toml")
    r = simulate(protocol)
    trace = protocol.steps[-1]
    start = r.segments[-1].t1 - trace.duration
    inside = (r.t >= start) & ~r.slack
    expected = np.interp(r.t[inside] - start, trace.time, trace.length)
    assert np.max(np.abs((r.length[inside] - r.length[inside][0]) - expected)) < 1e-6


@pytest.mark.parametrize("steps", [
    [{"kind": "activate", "duration": "300 ms"}],
    [{"kind": "hold", "duration": "1 ms"}, {"kind": "length_step", "amplitude": "-10 nm", "duration": "0.2 ms"}],
    [{"kind": "hold", "duration": "1 ms"}, {"kind": "length_step", "amplitude": "3 nm", "duration": "1 ms"}],
    [{"kind": "ramp", "velocity": "-1 um/s", "duration": "50 ms"}],
], ids=["tetanus", "release to the floor", "stretch", "ramp"])
def test_compiled_integrator_agrees_with_lsoda(steps):
    """The numba Dormand-Prince engine and scipy's LSODA integrate the same system: tension agrees
    within 1e-3 T0 at every sample (measured < 1e-4), slack events included."""
    protocol = protocol_from_dict({"step": steps})
    fast, slow = simulate(protocol), simulate(protocol, engine="lsoda")
    assert np.max(np.abs(fast.tension - np.interp(fast.t, slow.t, slow.tension))) / THESIS.T0 < 1e-3
    assert fast.stats["slack_entries"] == slow.stats["slack_entries"]
