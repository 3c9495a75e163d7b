"""Why T2 after a 13.5 nm release stays above 0.1 T0 (docs/thesis-decoding.md section 12).

Run from the repository root: ``python docs/investigations/t2_large_releases.py`` (about a
minute). It prints the three tables of section 12:

1. the lower bound on T2 set by activation from rest, for several readings of "x_bar had
   approximately reached its isometric steady-state value";
2. T2 under the examined alternative reading of the 1% floor (the fibre follows the command,
   x_bar may go negative, the floor only bounds the reported tension), integrated here with
   LSODA on the package's own right-hand side, since the package does not implement it;
3. T2 and the climb of x_bar for a few values of A85 (Eq. 5.9's negative-extension term) with
   theta_dot in rad/ms in its exponent.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from powerstroke._jit import python_function
from powerstroke.analysis.transients import X_BAR_RETURN_NM, t1_t2, x_bar_return_time
from powerstroke.experiments import length_step, tetanus
from powerstroke.model.transient import build_constants, derivatives
from powerstroke.parameters import THESIS
from powerstroke.protocols.profiles import quintic_velocity
from powerstroke.simulation.run import initial_state


def tension_at_return(r, tol_nm: float) -> tuple[float, float]:
    """(tension, time [ms]) when x_bar first comes within tol_nm of x_bar_0 (interpolated).

    The tension is relative to the isometric steady state of the same constants, as T1 and T2
    are in ``experiments.length_step``.
    """
    y_iso = initial_state(r.constants)
    back = x_bar_return_time(r.t, r.x_bar, r.x_bar_0, r.t[0], tol_nm)
    return float(np.interp(back, r.t, r.tension)) / (r.constants.k * y_iso[0] * y_iso[1]), back


def bound_table():
    r = tetanus(800.0, THESIS)
    print("1. Activation from rest (N_s = 0, x_bar = 0): tension when x_bar returns")
    print("   tol [nm]  time [ms]  tension [T0]")
    for tol in (0.05, X_BAR_RETURN_NM, 0.3, 0.4, 0.8, 1.6):
        T, t = tension_at_return(r, tol)
        print(f"   {tol:8.2f}  {t:9.2f}  {T:12.3f}")
    d, _ = length_step(-13.5, 0.2)
    print(f"   package: T2 after a 13.5 nm release (0.2 ms) = {d['T2']:.3f} T0\n")


def follow_command(a_nm: float, duration_ms: float, p=THESIS, hold_ms: float = 60.0):
    """A length step with no slack and no pinning of x_bar at 0 (the alternative floor reading)."""
    der = python_function(derivatives)
    c = build_constants(p, 4.5, p.atp_ref, 2.1, None)

    def f(t, y):
        r = der(y[1], y[0], quintic_velocity(t, a_nm, duration_ms), c)
        return [r.N_dot, r.x_dot]

    y0 = initial_state(c)[:2]
    ramp = solve_ivp(f, (0, duration_ms), y0, method="LSODA", rtol=1e-8, atol=1e-10, max_step=duration_ms / 200)
    hold = solve_ivp(f, (duration_ms, duration_ms + hold_ms), ramp.y[:, -1], method="LSODA", rtol=1e-8,
                     atol=1e-10, max_step=0.05)
    t = np.r_[ramp.t, hold.t[1:]]
    N = np.r_[ramp.y[0], hold.y[0][1:]]
    x = np.r_[ramp.y[1], hold.y[1][1:]]
    v = np.array([quintic_velocity(ti, a_nm, duration_ms) for ti in t])
    T_iso = c.k * N[0] * x[0]  # relative to the run's own isometric tension, as experiments.length_step
    T = np.maximum((c.k * N * x + c.A46 * v) / T_iso, 0.01)  # the floor bounds the reported tension only
    d = t1_t2(t, T, x, 0.0, duration_ms, c.x_0, a_nm)
    return d, float(x.min()), float(np.interp(d["t_T2"], t, N) / y0[0])


def alternative_floor_table():
    print("2. Alternative floor reading (fibre follows the command; x_bar may go negative)")
    print("   release [nm]  T2 alt [T0]  T2 package [T0]  min x_bar alt [nm]  N_s/N_s0 at T2 alt")
    for a in (-4.0, -6.0, -7.0, -8.0, -10.0, -13.5, -15.0):
        d, x_min, n = follow_command(a, 0.2)
        pkg, _ = length_step(a, 0.2)
        print(f"   {a:13.1f}  {d['T2']:11.3f}  {pkg['T2']:15.3f}  {x_min:18.2f}  {n:18.3f}")
    print()


def a85_table():
    print("3. Eq. 5.9's A85 term with theta_dot in rad/ms in its exponent (A86 = 0.47e-3 in the package's reading)")
    print("   A85 [nm ms]  x_bar climb [ms]  T2(-13.5) [T0]  phase 2 (-2 nm) [ms]")
    for a85 in (THESIS.A85, -0.5, -1.0):
        p = THESIS if a85 == THESIS.A85 else THESIS.replace(A85=a85, A86=0.47e-3)
        r = tetanus(800.0, p)
        climb = tension_at_return(r, 0.05)[1]
        big, _ = length_step(-13.5, 0.2, params=p)
        small, _ = length_step(-2.0, 0.2, params=p)
        print(f"   {a85:11.3g}  {climb:16.2f}  {big['T2']:14.3f}  {small['phase2_duration']:20.2f}")


if __name__ == "__main__":
    bound_table()
    alternative_floor_table()
    a85_table()
