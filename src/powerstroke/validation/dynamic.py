"""The dynamic checks of chapter 5 (sections 5.2-5.3) and of Ford, Huxley & Simmons (1977).

Same contract as the steady checks: each names a quantity, the value the thesis or the data
gives, a tolerance and its reason, and computes its value from simulations. Facts the model
does not reproduce carry ``known_failure`` with the measured value and the cause; the tests
mark them strict xfails and the report shows them as known failures.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import brentq

from ..analysis.transients import oscillation, rise_time, x_bar_return_time
from ..data import fhs_feature
from ..experiments import (HOLD_BEFORE_MS, LINEAR_STEPS_NM, floor_intercept, isovelocity, length_step, load_clamp,
                           t1_chord_ratio, tetanus)
from ..model.steady import steady_state
from ..parameters import ParameterSet
from .checks import Check, on_figure

FHS = "Ford, Huxley & Simmons 1977"
SMALL_STEPS_NM = (-2.0, -1.0, 1.0, 2.0)
RELEASES_NM = (-2.0, -3.0, -4.0)  #: the "small releases" whose phase 2 is checked
FIG_5_9_LOADS = (1.3, 1.2, 1.1, 0.4, 0.3, 0.2, 0.1)
LOAD_STEP_LOADS = (0.4, 0.8, 1.2, 1.4)
ISOVELOCITY_SPEEDS = (-0.95, -0.5, -0.1, 0.1, 0.5, 1.0)  #: [V_m], + = stretch


def _step(amplitude, duration=0.2, key="T2", **kw):
    return lambda p: float(length_step(amplitude, duration, params=p, **kw)[0][key])


def _extreme(which, key, amplitudes):
    """min or max of ``key`` over 0.2 ms steps of the given amplitudes."""
    def compute(p):
        values = [length_step(a, 0.2, params=p)[0][key] for a in amplitudes]
        return float(min(values) if which == "min" else max(values))
    return compute


def _slope_T1(duration, p):
    """T1 per nm between the -2 and +2 nm steps."""
    return (length_step(2.0, duration, params=p)[0]["T1"] - length_step(-2.0, duration, params=p)[0]["T1"]) / 4.0


def _T1_slope_difference(p):
    return float(_slope_T1(1.0, p) - _slope_T1(0.2, p))


def _T2_versus_T1_change(p):
    """max over the small steps of |dT2| - |dT1| between 1 ms and 0.2 ms steps (< 0: T2 changes less)."""
    gaps = []
    for a in SMALL_STEPS_NM:
        slow, fast = length_step(a, 1.0, params=p)[0], length_step(a, 0.2, params=p)[0]
        gaps.append(abs(slow["T2"] - fast["T2"]) - abs(slow["T1"] - fast["T1"]))
    return float(max(gaps))


def _N_s_settle_time(p):
    """Time after a 3 nm release (0.2 ms) until N_s stays within 2% of its isometric value."""
    _, r = length_step(-3.0, 0.2, recovery_ms=600.0, params=p)
    outside = np.nonzero(np.abs(r.N_s / r.N_s[0] - 1) > 0.02)[0]
    return float(r.t[outside[-1]] - (HOLD_BEFORE_MS + 0.2))


def _unreturned_fast_steps(p):
    return float(sum(not length_step(a, 0.01, params=p)[0]["returned"] for a in FAST_LADDER_NM))


def _tetanus_rise(p):
    r = tetanus(800.0, p)
    return rise_time(r.t, r.tension / r.T0, 0.9)


def _tetanus_x_bar_time(p):
    """Time from rest until x_bar first comes within X_BAR_RETURN_NM of x_bar_0 (as T2 reads it)."""
    r = tetanus(800.0, p)
    t = x_bar_return_time(r.t, r.x_bar, r.x_bar_0, r.t[0])
    return float("inf") if np.isnan(t) else t  # never back: the check fails rather than the computation


def load_step_run(load, p):
    """Figs. 5.7, 5.8 and 5.10: a load step, 50 mm muscle, mass proportional to the load, 400 ms."""
    return load_clamp(load, 400.0, 50.0, params=p)


def load_step_velocity_ratio(load):
    """Final velocity after a load step (50 mm, mass proportional to load) / chapter 4's at that tension."""
    def compute(p: ParameterSet):
        r = load_step_run(load, p)
        late = r.t > 300.0
        v = float(np.mean(r.velocity[late]))
        u = np.linspace(-2.2, 2.1, 4301) * p.V_m / 2.1
        s = steady_state(u, params=p)
        branch = u < 0 if load < 1.0 else u > 0
        v_steady = float(np.interp(load, s.tension_external[branch] / p.T0, u[branch]))
        return v / v_steady
    return compute


def fig_5_9_run(load, p):
    """Fig. 5.9: a 4.5 ms load ramp, 10 mm muscle, mass 0.05 T0, 300 ms."""
    return load_clamp(load, 300.0, 10.0, ramp_ms=4.5, mass=0.05, params=p)


def _persistent_count(p):
    return float(sum(oscillation(r.t, r.tension / r.T0, 6.0)["persistent"]
                     for r in (fig_5_9_run(load, p) for load in FIG_5_9_LOADS)))


def _isovelocity_ratio(u):
    def compute(p):
        r = isovelocity(u * p.V_m, 1500.0, p, tension_floor=0.0)
        return float(r.tension[-1] / steady_state([u * p.V_m], params=p).tension_external[0])
    return compute


def _warm_minus_cold(key):
    def compute(p):
        cold = length_step(-4.0, 0.2, temperature_C=p.temperature_ref, params=p)[0][key]
        warm = length_step(-4.0, 0.2, temperature_C=p.temperature_warm, params=p)[0][key]
        return float(warm - cold)
    return compute


T1_ZERO = "an intercept found to 1e-6 nm; +/-1 nm is the issue's bound on a feature read off FHS Fig. 13"
T1_ZERO_02, T1_TOL_02, _ = fhs_feature("t1_zero_release", 0.2)
T1_ZERO_01, T1_TOL_01, _ = fhs_feature("t1_zero_release", 0.1)
T2_ZERO_RELEASE, T2_ZERO_TOL, _ = fhs_feature("t2_zero_release", 0.2)
PHASE2 = (fhs_feature("phase2_min")[0], fhs_feature("phase2_max")[0])
T1_LINEAR = fhs_feature("t1_chord_ratio", 0.2)[:2]  #: (1, tolerance)
FAST_LADDER_NM = tuple(float(a) for a in np.arange(-5.0, 3.01, 0.25) if a != 0.0)  #: Fig. 5.6: "3 nm to -5 nm"
FHS_DATA = "data/ford1977_features.csv"
T2_ABOUT_ZERO = 0.1  #: [T0] "T2 ... near zero" (seed line 1306) read as below 0.1 T0
T2_FLOOR_STATE = ("every release that reaches the floor ends in isotonic shortening at the floor (N_s 2% of N_s0, "
                  "x_bar 4.87 nm); x_bar's return from there gives T2 = 0.098 T0 whatever the release "
                  "(docs/thesis-decoding.md section 12)")
T2_ZERO_EARLY = ("T2 is down to 0.1 T0 after a 7.76 nm release, not 13-14: beyond the floor every release ends in the "
                 "same isotonic state at the floor, from which T2 is 0.098 T0 (docs/thesis-decoding.md section 12)")


def _N_s_at_T2(amplitude):
    def compute(p):
        d, r = length_step(amplitude, 0.2, params=p)
        return float(np.interp(d["t_T2"], r.t, r.N_s) / r.N_s[0])
    return compute


def _first_release_with_T2_about_zero(p):
    """The smallest release (0.2 ms) after which T2 <= T2_ABOUT_ZERO [nm]: 0.5 nm scan from 4 nm, then Brent."""
    T2 = lambda a: length_step(-a, 0.2, params=p)[0]["T2"] - T2_ABOUT_ZERO  # noqa: E731
    grid = np.arange(4.0, 20.01, 0.5)
    for lo, hi in zip(grid, grid[1:]):
        if T2(hi) <= 0.0 < T2(lo):
            return float(brentq(T2, lo, hi, xtol=1e-3))
    return float("inf")  # never as low: the check fails


STRETCH_RECOVERY = ("2-5 ms; set by the bound on D as much as by phi: 6.6 ms with D_MIN = 0.1, 2.1 ms with 0.02 "
                    "(decoding record section 13)")
CLIMB = ("x_bar takes 5.1 ms, not about 3: at v_a = 0, D = 1 and x_bar climbs at -v*(x_bar), set by chapter 4's "
         "V_m; A85's term, the only one that could speed it, hardly does (docs/thesis-decoding.md section 12)")

DYNAMIC_CHECKS: tuple[Check, ...] = (
    # --- Sec. 5.1-5.2 without a figure: isovelocity steady states and the tetanus ---
    *on_figure("",
        *(Check(f"isovelocity tension at {u:+g} V_m / chapter 4's", 1.0, _isovelocity_ratio(u), 0.01, "rel",
                "thesis Sec. 5.1 (the same F and G as chapter 4)", "the issue's 1%; 1500 ms ramps settle to 1e-4")
          for u in ISOVELOCITY_SPEEDS),
        Check("tetanus rise time to 90% [ms]", 200.0, _tetanus_rise, 0.3, "rel", "thesis Sec. 5.2",
              "'a 200 ms rise time' without saying which fraction counts as risen; 30% covers t80-t95"),
        Check("x_bar goes from 0 to x_bar_0 after activation [ms]", 3.0, _tetanus_x_bar_time, 1.0, "abs",
              "thesis Sec. 5.3.1", "'about 3 ms' while N_s takes about 200 ms; 'about' read as +/- 1 ms",
              known_failure=CLIMB),
        Check("N_s settles after a 3 nm release [ms] >=", 100.0, _N_s_settle_time, 0, "min", "thesis Sec. 5.3.1",
              "'about 200 ms'; 100-400 ms"),
        Check("N_s settles after a 3 nm release [ms] <=", 400.0, _N_s_settle_time, 0, "max", "thesis Sec. 5.3.1",
              "'about 200 ms'; 100-400 ms"),
    ),
    # --- Fig. 5.1: T1 and T2 for 0.2 ms steps ---
    *on_figure("5.1",
        Check("release at which T1 reaches zero, 0.2 ms steps [nm]", T1_ZERO_02, lambda p: floor_intercept(0.2, p),
              T1_TOL_02, "abs", FHS_DATA, T1_ZERO),
        Check("min T2 for |step| <= 2 nm, 0.2 ms [T0] >=", 0.85, _extreme("min", "T2", SMALL_STEPS_NM), 0, "min",
              FHS, "T2 stays near T0 for small steps; the issue allows 0.85-1.2"),
        Check("max T2 for |step| <= 2 nm, 0.2 ms [T0] <=", 1.2, _extreme("max", "T2", SMALL_STEPS_NM), 0, "max",
              FHS, "T2 stays near T0 for small steps; the issue allows 0.85-1.2"),
        *(Check(f"T1 chord slope, +{a:g} nm over -{a:g} nm steps, 0.2 ms", T1_LINEAR[0],
                (lambda p, a=a: t1_chord_ratio(a, 0.2, p)), T1_LINEAR[1], "abs", FHS_DATA,
                "'T1 nearly linear for small steps'; 25% is powerstroke's reading of 'nearly'")
          for a in LINEAR_STEPS_NM),
        Check(f"T2 after a {T2_ZERO_RELEASE:g} nm release, 0.2 ms [T0] <", T2_ABOUT_ZERO, _step(-T2_ZERO_RELEASE), 0,
              "max", FHS_DATA, "'T2 and N_s are near zero' (line 1306), read as below 0.1 T0; " + T2_FLOOR_STATE,
              kind="data", where="line 1306; data/ford1977_features.csv t2_zero_release"),
        Check(f"N_s when T2 is read, {T2_ZERO_RELEASE:g} nm release, 0.2 ms [N_s0] <", T2_ABOUT_ZERO,
              _N_s_at_T2(-T2_ZERO_RELEASE), 0, "max", "thesis Sec. 5.3.1",
              "'T2 and N_s are near zero' (line 1306), 'near zero' read as for T2: below 0.1 of its isometric value",
              where="line 1306"),
        Check("smallest release after which T2 is about zero, 0.2 ms steps [nm]", T2_ZERO_RELEASE,
              _first_release_with_T2_about_zero, T2_ZERO_TOL, "abs", FHS_DATA,
              "FHS's T2 falls to about zero near 13-14 nm (the feature's +/-0.5 nm); 'about zero' read as 0.1 T0",
              known_failure=T2_ZERO_EARLY, kind="data", where="line 1306; data/ford1977_features.csv t2_zero_release"),
    ),
    # --- Fig. 5.2: time courses of 0.2 ms steps ---
    *on_figure("5.2",
        Check("phase 2 after 2-4 nm releases [ms] >=", PHASE2[0], _extreme("min", "phase2_duration", RELEASES_NM), 0,
              "min", FHS_DATA, "2-5 ms"),
        Check("phase 2 after 2-4 nm releases [ms] <=", PHASE2[1], _extreme("max", "phase2_duration", RELEASES_NM), 0,
              "max", FHS_DATA, "2-5 ms"),
        Check("phase 2 after a 2 nm stretch [ms] >=", PHASE2[0], _step(2.0, key="phase2_duration"), 0, "min", FHS_DATA,
              STRETCH_RECOVERY),
        Check("phase 2 after a 2 nm stretch [ms] <=", PHASE2[1], _step(2.0, key="phase2_duration"), 0, "max", FHS_DATA,
              STRETCH_RECOVERY + "; with the printed A92, A94, A95_low it is 7.2 ms (decoding record section 11)"),
    ),
    # --- Fig. 5.3: 1 ms and 0.1 ms steps ---
    *on_figure("5.3",
        Check("release at which T1 reaches zero, 0.1 ms steps [nm]", T1_ZERO_01, lambda p: floor_intercept(0.1, p),
              T1_TOL_01, "abs", FHS_DATA, T1_ZERO),
        Check("T1 slope, 1 ms minus 0.2 ms steps [T0/nm] <", 0.0, _T1_slope_difference, 0, "max", FHS,
              "T1 is flatter for slower steps"),
        Check("max over |step| <= 2 nm of |dT2| - |dT1|, 1 vs 0.2 ms [T0] <", 0.0, _T2_versus_T1_change, 0, "max",
              FHS, "T2 is nearly independent of step speed; T1 is not"),
    ),
    # --- Fig. 5.6: 0.01 ms steps ---
    *on_figure("5.6",
        Check("0.01 ms steps of Fig. 5.6 after which x_bar does not return <=", 0.0, _unreturned_fast_steps, 0, "max",
              "thesis Fig. 5.6", "the thesis plots T2 for every step from +3 to -5 nm, so x_bar came back after each"),
    ),
    # --- Fig. 5.9: 4.5 ms load ramps ---
    *on_figure("5.9",
        Check("loads of Fig. 5.9 that oscillate without settling >=", 1.0, _persistent_count, 0, "min",
              "thesis Sec. 5.3.2", "'oscillate without settling' for at least one load"),
        Check("loads of Fig. 5.9 that oscillate without settling <=", 6.0, _persistent_count, 0, "max",
              "thesis Sec. 5.3.2", "and not for all: the others settle"),
    ),
    # --- Fig. 5.10: load steps settle on the force-velocity relation ---
    *on_figure("5.10",
        *(Check(f"velocity after a load step to {load:g} T0 / chapter 4's", 1.0, load_step_velocity_ratio(load), 0.05,
                "rel", "thesis Sec. 5.3.2, Fig. 5.10", "the issue's 5%")
          for load in LOAD_STEP_LOADS),
    ),
    # --- Fig. 5.12: temperature ---
    *on_figure("5.12",
        Check("T2 at 8.1 C minus T2 at 1 C, 4 nm release [T0] >", 0.0, _warm_minus_cold("T2"), 0, "min",
              "thesis Sec. 5.3.3", "a warmer fibre gives a larger T2"),
        Check("phase 2 at 8.1 C minus at 1 C, 4 nm release [ms] <", 0.0, _warm_minus_cold("phase2_duration"), 0,
              "max", "thesis Sec. 5.3.3", "and recovers faster"),
    ),
)
