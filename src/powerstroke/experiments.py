"""Ready-made experiments built from protocols: the Ford-Huxley-Simmons length-step ladder."""

from __future__ import annotations

import numpy as np

from .analysis.transients import t1_t2
from .errors import InputError
from .parameters import THESIS, ParameterSet
from .protocols.loader import LENGTH_STEP_DURATION_MS, MAX_STEP_AMPLITUDE_NM
from .protocols.schema import Hold, LengthStep, Protocol
from .simulation import simulate

HOLD_BEFORE_MS = 1.0  #: isometric hold before each step (the run starts in the isometric steady state)


def step_ladder(amplitudes_nm, duration_ms: float, recovery_ms: float = 40.0, temperature_C: float | None = None,
                params: ParameterSet = THESIS, engine: str = "compiled") -> tuple[list[str], np.ndarray]:
    """T1, T2 and phase-2 duration for each step amplitude (Sec. 5.2 definitions), one row per step."""
    lo, hi = LENGTH_STEP_DURATION_MS
    if not lo <= duration_ms <= hi:
        raise InputError(f"--duration {duration_ms:g} ms is outside the allowed range [{lo:g}, {hi:g}] ms")
    if recovery_ms <= 0:
        raise InputError(f"--recovery must be positive, got {recovery_ms:g} ms")
    temperature = params.temperature_ref if temperature_C is None else temperature_C
    if not -5.0 <= temperature <= 40.0:
        raise InputError(f"--temperature {temperature:g} C is outside the allowed range [-5, 40] C")
    rows = []
    for amplitude in amplitudes_nm:
        if amplitude == 0 or abs(amplitude) > MAX_STEP_AMPLITUDE_NM:
            raise InputError(f"--amplitude {amplitude:g} nm: allowed are non-zero steps up to {MAX_STEP_AMPLITUDE_NM:g} nm")
        protocol = Protocol(steps=(Hold(HOLD_BEFORE_MS), LengthStep(amplitude, duration_ms, recovery_ms)),
                            name=f"{amplitude:g} nm in {duration_ms:g} ms", temperature_C=temperature)
        r = simulate(protocol, params, engine=engine)
        T0_here = r.tension[0]  # isometric tension at this temperature
        d = t1_t2(r.t, r.tension / T0_here, r.x_bar, HOLD_BEFORE_MS, HOLD_BEFORE_MS + duration_ms, r.x_bar_0, amplitude)
        rows.append([amplitude, duration_ms, d["T1"], d["T2"], d["phase2_duration"], float(r.stats["slack_entries"] > 0)])
    columns = ["amplitude [nm]", "duration [ms]", "T1/T0", "T2/T0", "phase 2 [ms]", "reached floor"]
    return columns, np.array(rows)
