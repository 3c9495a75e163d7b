"""The Hill-type muscle's parameter set, per half-sarcomere of one thick filament (docs/models/hill.md).

Thelen DG (2003) J Biomech Eng 125:70-77 ("Adjustment of muscle mechanics model parameters to
simulate dynamic contractions in older adults"), as OpenSim implements it (Thelen2003Muscle), on the
thesis's scale: T0 and V_m are the thesis's (Sec. 4.5.2), so that this model and the thesis's are
compared on the same axes. Internal units: nm, ms, pN.
"""

from __future__ import annotations

from collections.abc import Mapping

from ...errors import ParameterError
from ...parameters import Parameter as P
from ...parameters import ParameterSet

THELEN = "Thelen 2003"
OPENSIM = "OpenSim Thelen2003Muscle (opensim-core, Thelen2003Muscle.cpp defaults)"

SPECS: tuple[P, ...] = (
    # --- the thesis's scale (Sec. 4.5.2) ---
    P("T0", "449.7 pN", "pN", "thesis Sec. 4.5.2 (22.5 N/cm^2, 500 thick filaments/um^2)", (1, 1e5),
      "isometric tension per thick filament at full overlap (a = 1, plateau of Gordon et al. 1966)"),
    P("V_m", "2.1 um/s", "nm/ms", "thesis Sec. 4.5.2 (Edman 1979)", (0.01, 100),
      "maximum shortening velocity per half-sarcomere at a = 1 (V_max of Thelen's Eq. 6)"),
    # --- force-velocity, Thelen 2003 Eqs. 6-7 ---
    P("Af", "0.25", "", f"{THELEN} Eq. 7 and {OPENSIM}; Hill 1938's a/P0 = b/V_m", (0.01, 10),
      "curvature of the shortening branch: Hill's a/P0 = b/V_m"),
    P("Flen", "1.8", "", "OpenSim's Thelen2003Muscle default before 4.x (OpenSim 4.6 constructs 1.4, its source "
      "commented 'was 1.8'); kept, not OpenSim 4.6's 1.4, for the frog fibre these half-sarcomeres describe: its "
      "yield at 1.6-1.8 T0 (Katz 1939; Granzier et al. 1989, the data the thesis's lengthening was fitted to)",
      (1.05, 5),
      "tension plateau of the lengthening branch [T0 at a = 1]"),
    P("fv_extrap", "0.95", "", f"{OPENSIM} (fv_linear_extrap_threshold)", (0.5, 0.999),
      "share of the plateau a Flen above which the inverse force-velocity is extrapolated linearly"),
    # --- activation dynamics, Thelen 2003 Eqs. 1-2 ---
    P("tau_act", "15 ms", "ms", f"{THELEN} (young adults, 37 C) and {OPENSIM}", (0.01, 1e3),
      "activation time constant (tau = tau_act (0.5 + 1.5 a) while u > a)"),
    P("tau_deact", "50 ms", "ms", f"{THELEN} (young adults, 37 C) and {OPENSIM}", (0.01, 1e3),
      "deactivation time constant (tau = tau_deact / (0.5 + 1.5 a) while u <= a; no protocol deactivates)"),
    P("a_min", "0.01", "", f"{OPENSIM} (minimum activation; the guard of the a -> 0 singularity)", (1e-4, 0.5),
      "lower bound of the activation (the resting state of an Activate step)"),
    # --- series elasticity: filaments and cross-bridges of the half-sarcomere, linear ---
    P("y0", "4 nm", "nm", "Ford, Huxley & Simmons 1977 abstract (instantaneous release to zero tension)", (1e-3, 100),
      "release per half-sarcomere that unloads the SEE from T0 (SEE stiffness T0 / y0)"),
)

#: SPECS' readings in internal units, converted once (pint at import costs 0.4 s); the tests compare
#: each with what pint makes of its reading
INTERNAL: dict[str, float] = {"T0": 449.7, "V_m": 2.1, "Af": 0.25, "Flen": 1.8, "fv_extrap": 0.95,
                              "tau_act": 15.0, "tau_deact": 50.0, "a_min": 0.01, "y0": 4.0}


def check_combination(v: Mapping[str, float]) -> None:
    """The linear extrapolation must start on the lengthening branch (above the isometric tension)."""
    if v["fv_extrap"] * v["Flen"] <= 1.0:
        raise ParameterError(f"fv_extrap x Flen = {v['fv_extrap']:g} x {v['Flen']:g} must exceed 1: the inverse "
                             "force-velocity is extrapolated only above the isometric tension")


HILL = ParameterSet(SPECS, INTERNAL, name="hill (Thelen 2003 on the thesis's scale)", check=check_combination)
