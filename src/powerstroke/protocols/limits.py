"""Limits of the length commands: one speed limit for every kind, the step sizes and durations.

One limit for ramps, traces and length steps alike, set by the thesis's own fastest command:
Fig. 5.6's steps of up to 5 nm in 0.01 ms, whose fifth-order profile peaks at
1.875 x 5 nm / 0.01 ms = 937.5 nm/ms. A faster command asks the model for something the thesis
never ran it on. How far a stretch may go is not a fixed limit: a stretch that reaches the pole of
Eq. 5.10 is refused when it happens (model.transient.eq_5_10_pole).
"""

from __future__ import annotations

from .profiles import QUINTIC_PEAK

MAX_SPEED_NM_MS = 1000.0  #: [nm/ms = um/s per half-sarcomere] for every length command
LENGTH_STEP_DURATION_MS = (0.01, 5.0)
MAX_STEP_AMPLITUDE_NM = 20.0


def speed_problem(speed: float) -> str | None:
    """None if a commanded speed [nm/ms] is within the limit, else what is wrong and what is allowed."""
    if abs(speed) <= MAX_SPEED_NM_MS:
        return None
    return (f"{abs(speed):.4g} um/s per half-sarcomere is faster than {MAX_SPEED_NM_MS:g} um/s, the limit of every "
            f"length command (the thesis's fastest, Fig. 5.6, peaks at 937.5 um/s)")


def length_step_problem(amplitude: float, duration: float) -> str | None:
    """None for an allowed length step (amplitude [nm], duration [ms]), else what is wrong and what is allowed."""
    lo, hi = LENGTH_STEP_DURATION_MS
    if amplitude == 0 or abs(amplitude) > MAX_STEP_AMPLITUDE_NM:
        return f"amplitude {amplitude:g} nm: allowed are non-zero steps up to {MAX_STEP_AMPLITUDE_NM:g} nm"
    if not lo <= duration <= hi:
        return f"duration {duration:g} ms is outside the allowed range [{lo:g}, {hi:g}] ms"
    problem = speed_problem(QUINTIC_PEAK * amplitude / duration)
    if problem:
        shortest = QUINTIC_PEAK * abs(amplitude) / MAX_SPEED_NM_MS
        return f"a {amplitude:g} nm step in {duration:g} ms peaks at {problem}; take at least {shortest:.3g} ms"
    return None
