"""How length-step results depend on the D_MIN regularisation (docs/thesis-decoding.md section 13).

Run from the repository root: ``python docs/investigations/d_min_sensitivity.py`` (a few
minutes: small D_MIN makes the recovery after a stretch stiff for LSODA). Eq. 5.6 is solved as
x_bar_dot (1 - phi theta') = v_a - v*(x_bar), and powerstroke bounds D = 1 - phi theta' below by
``model.transient.D_MIN`` (0.05). The compiled engine freezes D_MIN when it compiles, so this
script integrates the plain-Python right-hand side with LSODA and sets D_MIN before each run.
The 0.2 ms steps here never reach the floor, so no slack handling is needed.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

import powerstroke.model.transient as transient
from powerstroke._jit import python_function
from powerstroke.analysis.transients import t1_t2
from powerstroke.parameters import THESIS, THESIS_PRINTED
from powerstroke.protocols.profiles import quintic_velocity
from powerstroke.simulation.run import initial_state

SETS = {
    "adopted": THESIS,
    "previous (A92 -1.089e4, A94 168.1, A95_low 2.521e5)": THESIS.replace(A92=-1.089e4, A94=168.1, A95_low=2.521e5),
    "printed": THESIS_PRINTED,
}


def step(p, amplitude_nm: float, duration_ms: float = 0.2, recovery_ms: float = 40.0) -> dict:
    """T1, T2, phase 2 of one length step from the isometric state (no floor: small steps only)."""
    derivatives = python_function(transient.derivatives)  # reads transient.D_MIN at every call
    c = transient.build_constants(p, 4.5, p.atp_ref, 2.1, None)

    def f(t, y):
        r = derivatives(max(y[1], 0.0), y[0], quintic_velocity(t, amplitude_nm, duration_ms), c)
        return [r.N_dot, r.x_dot]

    y0 = initial_state(c)[:2]
    ramp = solve_ivp(f, (0, duration_ms), y0, method="LSODA", rtol=1e-8, atol=1e-10, max_step=duration_ms / 100)
    hold = solve_ivp(f, (duration_ms, duration_ms + recovery_ms), ramp.y[:, -1], method="LSODA", rtol=1e-8,
                     atol=1e-10, max_step=0.02)
    t = np.r_[ramp.t, hold.t[1:]]
    N = np.r_[ramp.y[0], hold.y[0][1:]]
    x = np.r_[ramp.y[1], hold.y[1][1:]]
    v = np.array([quintic_velocity(ti, amplitude_nm, duration_ms) for ti in t])
    tension = (c.k * N * x + c.A46 * v) / (c.k * y0[0] * y0[1])
    return t1_t2(t, tension, x, 0.0, duration_ms, c.x_0, amplitude_nm)


if __name__ == "__main__":
    default = transient.D_MIN
    print("D_MIN  set: phase 2 after +1, +2, -2 nm [ms]; T1, T2 after +2 nm [T0]")
    try:
        for d_min in (0.1, 0.05, 0.02):
            transient.D_MIN = d_min
            for name, p in SETS.items():
                up1, up2, down2 = step(p, 1.0), step(p, 2.0), step(p, -2.0)
                print(f"{d_min:5.2f}  {name}: {up1['phase2_duration']:.2f}, {up2['phase2_duration']:.2f}, "
                      f"{down2['phase2_duration']:.2f} ms; T1 {up2['T1']:.3f}, T2 {up2['T2']:.3f}", flush=True)
    finally:
        transient.D_MIN = default
