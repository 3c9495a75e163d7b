"""powerstroke.analysis.transients on synthetic signals whose answers are known in closed form.

Tolerances: crossings are interpolated linearly between samples, so on a grid of spacing dt an
exponential with time constant tau is located to about dt^2 / (8 tau^2) relative; the grids
below make that below 1e-5, and the tests assert 1e-3 unless stated otherwise.
"""

import math

import numpy as np
import pytest

from powerstroke.analysis.transients import final_value, oscillation, rise_time, t1_t2, x_bar_return_time
from powerstroke.errors import InputError

# --- T1 / T2 ---------------------------------------------------------------------------------

X0 = 8.0  # nm, an isometric x_bar of the order of the thesis's 7.9956 nm
STEP_START, STEP_END = 10.0, 10.2  # a 0.2 ms step


def _release(amplitude=-4.0, tau_x=1.0, tau_T=2.0, dt=0.005, t_end=60.0, returns=True):
    """x_bar drops by |amplitude| linearly during the step and returns exponentially (tau_x);
    tension falls linearly to 0.3 at the step end and recovers towards 0.85 (tau_T)."""
    t = np.arange(0.0, t_end + dt / 2, dt)
    s = np.clip((t - STEP_START) / (STEP_END - STEP_START), 0.0, 1.0)
    after = np.maximum(t - STEP_END, 0.0)
    sign = np.sign(amplitude)
    x = X0 + amplitude * s * (np.exp(-after / tau_x) if returns else 1.0)
    T_end = 1.0 + sign * 0.7  # T1: 0.3 for a release, 1.7 for a stretch
    tension = np.where(t < STEP_END, 1.0 + (T_end - 1.0) * s,
                       0.85 + (T_end - 0.85) * np.exp(-after / tau_T))
    return t, tension, x


def test_release_T1_T2_and_phase2_match_the_exponential_recovery():
    """|x - x0| = 4 e^{-t/tau} reaches 0.15 nm at tau ln(4/0.15) = 3.2834 ms after the step end;
    T2 is the tension there, 0.85 - 0.55 e^{-t_c/2}."""
    t, tension, x = _release()
    r = t1_t2(t, tension, x, STEP_START, STEP_END, X0, amplitude=-4.0)
    t_c = 1.0 * math.log(4.0 / 0.15)
    assert r["returned"] is True
    assert r["T1"] == pytest.approx(0.3, abs=1e-12)  # the sampled minimum, at the step end exactly
    assert r["phase2_duration"] == pytest.approx(t_c, rel=1e-3)
    assert r["t_T2"] == pytest.approx(STEP_END + t_c, rel=1e-3)
    assert r["T2"] == pytest.approx(0.85 - 0.55 * math.exp(-t_c / 2.0), rel=1e-3)


def test_tolerance_changes_the_crossing_as_tau_ln_delta_over_tol():
    """Halving tol adds tau ln 2 to phase 2: the function really uses tol_nm."""
    t, tension, x = _release(tau_x=2.5)
    a = t1_t2(t, tension, x, STEP_START, STEP_END, X0, -4.0, tol_nm=0.2)["phase2_duration"]
    b = t1_t2(t, tension, x, STEP_START, STEP_END, X0, -4.0, tol_nm=0.1)["phase2_duration"]
    assert a == pytest.approx(2.5 * math.log(4.0 / 0.2), rel=1e-3)
    assert b - a == pytest.approx(2.5 * math.log(2.0), rel=1e-3)


def test_stretch_takes_the_maximum_as_T1():
    """amplitude > 0: T1 is the maximum (1.7), x returns from above with the same crossing time."""
    t, tension, x = _release(amplitude=+2.0)
    r = t1_t2(t, tension, x, STEP_START, STEP_END, X0, amplitude=+2.0)
    assert r["T1"] == pytest.approx(1.7, abs=1e-12)
    assert r["phase2_duration"] == pytest.approx(math.log(2.0 / 0.15), rel=1e-3)


def test_T1_margin_is_five_percent_of_the_step_duration():
    """A dip 0.005 ms after a 0.2 ms step (inside the 0.01 ms margin) is T1; a deeper one at
    0.05 ms after (outside it) is not."""
    t = np.round(np.arange(0.0, 30.0, 0.001), 9)
    tension = np.ones_like(t)
    tension[np.isclose(t, STEP_END + 0.005)] = 0.2
    tension[np.isclose(t, STEP_END + 0.05)] = 0.1
    x = np.where(t < STEP_END, X0, X0 - 1.0)
    r = t1_t2(t, tension, x, STEP_START, STEP_END, X0, amplitude=-1.0)
    assert r["T1"] == pytest.approx(0.2, abs=1e-12)


def test_crossing_between_coarse_samples_is_interpolated_on_x_bar():
    """Samples 1 ms apart, x jumps from x0 + 1 to x0 - 1 (over the band) between 2 and 3 ms: the
    interpolant enters the band at x0 + 0.15, i.e. (1 - 0.15)/2 = 0.425 ms into that interval."""
    t = np.array([0.0, 1.0, 2.0, 3.0, 4.0, 5.0])
    x = np.array([X0, X0 + 2.0, X0 + 1.0, X0 - 1.0, X0, X0])
    tension = np.array([1.0, 1.0, 1.5, 0.5, 1.0, 1.0])
    r = t1_t2(t, tension, x, 0.5, 1.0, X0, amplitude=1.0)
    assert r["t_T2"] == pytest.approx(2.425, rel=1e-12)
    assert r["T2"] == pytest.approx(1.5 - 0.425, rel=1e-12)  # tension interpolated at t_T2


def test_already_back_at_the_step_end_gives_zero_phase2():
    """|x - x0| = 0.1 nm <= 0.15 nm at the end of the step: phase 2 lasts 0 ms."""
    t = np.linspace(0.0, 20.0, 2001)
    x = np.full_like(t, X0 - 0.1)
    r = t1_t2(t, np.ones_like(t), x, 5.0, 5.2, X0, amplitude=-0.1)
    assert r["phase2_duration"] == pytest.approx(0.0, abs=1e-12)


def test_no_return_gives_nan_and_the_flag():
    t, tension, x = _release(returns=False)
    r = t1_t2(t, tension, x, STEP_START, STEP_END, X0, amplitude=-4.0)
    assert r["returned"] is False
    assert math.isnan(r["T2"]) and math.isnan(r["phase2_duration"]) and math.isnan(r["t_T2"])
    assert r["T1"] == pytest.approx(0.3, abs=1e-12)  # T1 is still defined


# --- rise_time / final_value -------------------------------------------------------------------

def test_rise_time_of_a_first_order_rise_is_tau_ln10_for_90_percent():
    """1 - e^{-t/tau}, tau = 105 ms (the thesis's 1/(F+G)); record of 20 tau, so the final value
    (mean of the last 2 %) is 1 - O(e^{-19.6}) and does not bias the level."""
    tau = 105.0
    t = np.linspace(0.0, 20 * tau, 40001)
    y = 1.0 - np.exp(-t / tau)
    assert rise_time(t, y) == pytest.approx(tau * math.log(10.0), rel=1e-3)
    assert rise_time(t, y, fraction=0.5) == pytest.approx(tau * math.log(2.0), rel=1e-3)


def test_rise_time_is_measured_from_t_start_and_scales_with_the_final_value():
    """A delayed rise 3 (1 - e^{-(t-50)/tau}): 90 % of 3 is reached tau ln 10 after t_start = 50."""
    tau = 20.0
    t = np.linspace(0.0, 50 + 20 * tau, 20001)
    y = 3.0 * (1.0 - np.exp(-np.maximum(t - 50.0, 0.0) / tau))
    assert rise_time(t, y, 0.9, t_start=50.0) == pytest.approx(tau * math.log(10.0), rel=1e-3)


def test_rise_time_final_value_is_the_mean_of_the_last_2_percent_of_samples():
    """y = t on 1001 samples over 100 ms: the last 2 % are the 21 samples from 98 to 100 ms, mean
    99, so the 90 % level 89.1 is reached at t = 89.1 ms (exact for a straight line)."""
    t = np.linspace(0.0, 100.0, 1001)
    assert rise_time(t, t.copy(), 0.9) == pytest.approx(89.1, rel=1e-12)


def test_rise_time_of_a_falling_signal():
    """Negative final value -2 (1 - e^{-t/tau}): 'reaching' 90 % means falling to -1.8."""
    tau = 5.0
    t = np.linspace(0.0, 100.0, 10001)
    y = -2.0 * (1.0 - np.exp(-t / tau))
    assert rise_time(t, y, 0.9) == pytest.approx(tau * math.log(10.0), rel=1e-3)


def test_final_value_is_the_time_weighted_mean_of_the_last_window():
    """Linear signal 1 + 0.01 t on an uneven grid: the mean over the last W ms is the value at
    t_end - W/2 exactly (trapezoids are exact for a straight line)."""
    t = np.concatenate((np.linspace(0, 90, 10), np.linspace(90.5, 100, 200)))
    y = 1.0 + 0.01 * t
    assert final_value(t, y, 20.0) == pytest.approx(1.0 + 0.01 * 90.0, rel=1e-12)


# --- oscillation -------------------------------------------------------------------------------

def _damped(tau, period=10.0, t_end=80.0, c=1.0, a=0.1, dt=0.01):
    """c + a e^{-t/tau} sin(2 pi t/P). With t_end = 80 and P = 10, the last quarter starts 6
    periods after the first, so its deviation from c is the first quarter's times e^{-60/tau}:
    the peak-to-peak ratio is exactly e^{-60/tau}."""
    t = np.linspace(0.0, t_end, round(t_end / dt) + 1)
    return t, c + a * np.exp(-t / tau) * np.sin(2 * np.pi * t / period)


def test_undamped_sinusoid_is_persistent_with_its_period():
    t, y = _damped(tau=np.inf)
    r = oscillation(t, y, 0.0)
    assert r["persistent"] is True
    assert r["amplitude"] == pytest.approx(1.0, rel=1e-6)  # the same 2 periods in both quarters
    assert r["period"] == pytest.approx(10.0, rel=1e-3)
    assert math.isnan(r["settling_time"])  # +/-0.1 never fits in a 2 % band about 1


def test_weakly_damped_sinusoid_is_persistent_strongly_damped_is_not():
    """Ratio e^{-60/tau}: 0.741 for tau = 200 ms (>= 0.5, persistent), 0.223 for 40 ms."""
    weak = oscillation(*_damped(tau=200.0), 0.0)
    strong = oscillation(*_damped(tau=40.0), 0.0)
    assert weak["amplitude"] == pytest.approx(math.exp(-60 / 200.0), rel=1e-6)
    assert strong["amplitude"] == pytest.approx(math.exp(-60 / 40.0), rel=1e-6)
    assert weak["persistent"] is True and strong["persistent"] is False
    # zeros of a damped sine are those of the sine; the detrending line (fitted with a sinusoid
    # of constant amplitude to the second half) shifts them slightly: 1.3e-5 rel for tau = 200 ms,
    # 1.3e-3 for tau = 40 ms, hence 2e-3
    assert weak["period"] == pytest.approx(10.0, rel=2e-3)
    assert strong["period"] == pytest.approx(10.0, rel=2e-3)


def test_settling_time_of_an_exponential_approach():
    """1 + 0.5 e^{-(t - 10)/tau} after t_from = 10 ms: within 2 % of 1 from tau ln(0.5/0.02) =
    16.09 ms on (tau = 5). The record is 18 tau, so the final value is 1 + O(e^{-13.5})."""
    tau = 5.0
    t = np.linspace(0.0, 100.0, 20001)
    y = np.where(t < 10.0, 2.0, 1.0 + 0.5 * np.exp(-(t - 10.0) / tau))
    r = oscillation(t, y, 10.0)
    assert r["settling_time"] == pytest.approx(tau * math.log(0.5 / 0.02), rel=1e-3)
    assert r["persistent"] is False
    assert math.isnan(r["period"])  # a monotonic approach has no zero crossings
    assert r["final"] == pytest.approx(1.0, rel=1e-5)


def test_period_is_found_on_a_drifting_signal():
    """A load-clamped length shortens at constant speed while ringing: the linear detrend
    removes the drift, period 4 ms."""
    t = np.linspace(0.0, 100.0, 10001)
    y = 50.0 - 0.3 * t + 0.2 * np.sin(2 * np.pi * t / 4.0)
    assert oscillation(t, y, 0.0)["period"] == pytest.approx(4.0, rel=1e-3)


def test_noise_about_a_settled_value_is_not_an_oscillation():
    """A step to 1 with 1e-9 jitter after the first 10 % of the record: the jitter is far below
    the 1 % hysteresis, so no period, settled at once after the decay."""
    t = np.linspace(0.0, 100.0, 10001)
    y = 1.0 + 0.5 * np.exp(-t / 2.0) + 1e-9 * np.sin(37.0 * t)
    r = oscillation(t, y, 0.0)
    assert math.isnan(r["period"])
    assert r["settling_time"] == pytest.approx(2.0 * math.log(0.5 / 0.02), rel=1e-3)


# --- bad input ----------------------------------------------------------------------------------

T = np.linspace(0.0, 10.0, 101)
Y = np.ones_like(T)


@pytest.mark.parametrize(
    "call, fragment",
    [
        (lambda: rise_time(T, Y[:-1]), "signal has 100 samples but t has 101"),
        (lambda: rise_time(T[::-1], Y), "t must increase strictly"),
        (lambda: rise_time(np.r_[T[:5], T[4:]], np.r_[Y, 1.0]), "t must increase strictly"),
        (lambda: rise_time(T, np.r_[Y[:-1], np.nan]), "NaN or infinite value (first at index 100)"),
        (lambda: rise_time(T, Y, fraction=1.5), "fraction = 1.5 must be in (0, 1]"),
        (lambda: rise_time(T, 0 * Y), "final value is 0"),
        (lambda: rise_time(T, Y, t_start=12.0), "t_start = 12 ms is outside the record"),
        (lambda: rise_time([0.0], [1.0]), "at least 2 samples"),
        (lambda: rise_time(T, np.ones((101, 2))), "one-dimensional"),
        (lambda: final_value(T, Y, 11.0), "longer than the record"),
        (lambda: final_value(T, Y, 0.0), "window_ms must be positive"),
        (lambda: final_value(T, ["a"] * 101, 1.0), "signal must be a sequence of numbers"),
        (lambda: oscillation(T, Y, -1.0), "t_from = -1 ms is outside the record"),
        (lambda: oscillation(T, Y, 9.95), "fewer than 2 samples in a quarter"),
        (lambda: t1_t2(T, Y, Y, 2.0, 2.2, X0, 0.0), "amplitude must be non-zero"),
        (lambda: t1_t2(T, Y, Y, 2.2, 2.0, X0, -1.0), "must be after step_start"),
        (lambda: t1_t2(T, Y, Y, 2.0, 12.0, X0, -1.0), "step_end = 12 ms is outside the record"),
        (lambda: t1_t2(T, Y, Y, 2.01, 2.05, X0, -1.0), "no sample between step_start"),
        (lambda: t1_t2(T, Y, Y, 2.0, 3.0, X0, -1.0, tol_nm=0.0), "tol_nm must be positive"),
        (lambda: t1_t2(T, Y, Y[:50], 2.0, 3.0, X0, -1.0), "x_bar has 50 samples"),
        (lambda: t1_t2(T, Y, Y, 2.0, 3.0, float("nan"), -1.0), "x_bar_0 must be finite"),
    ],
)
def test_bad_input_is_refused_in_one_line(call, fragment):
    with pytest.raises(InputError) as err:
        call()
    assert fragment in str(err.value) and "\n" not in str(err.value)


def test_x_bar_return_time_from_below_and_never():
    """A climb from 0 to 8 nm in 8 ms: within 0.15 nm of 8 at 7.85 ms exactly (linear data, so
    interpolation is exact to rounding); a record that never comes back gives NaN."""
    t = np.linspace(0.0, 10.0, 11)
    x = np.minimum(t, 8.0)
    assert x_bar_return_time(t, x, 8.0, 0.0, 0.15) == pytest.approx(7.85, abs=1e-12)
    assert math.isnan(x_bar_return_time(t, 0.5 * x, 8.0, 0.0, 0.15))
    with pytest.raises(InputError, match="tol_nm must be positive"):
        x_bar_return_time(t, x, 8.0, 0.0, 0.0)
