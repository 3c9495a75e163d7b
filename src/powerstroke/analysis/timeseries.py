"""Time-series tables of a dynamic run, with unit-named columns."""

from __future__ import annotations

import numpy as np

PER_MS_TO_PER_S = 1e3


def run_table(result) -> tuple[list[str], np.ndarray]:
    columns = {
        "time [ms]": result.t,
        "tension [pN]": result.tension,
        "tension [T0]": result.tension / result.T0,
        "N_s [bridges]": result.N_s,  # per half thick filament, as in analysis.table
        "x_bar [nm]": result.x_bar,
        "length change [nm/half-sarcomere]": result.length,
        "commanded length change [nm/half-sarcomere]": result.commanded_length,
        "velocity [um/s]": result.velocity,
        "theta_dot [rad/s]": result.theta_dot * PER_MS_TO_PER_S,
        "F [1/s]": result.F * PER_MS_TO_PER_S,
        "G [1/s]": result.G * PER_MS_TO_PER_S,
        "slack": result.slack.astype(float),
        "D at bound": result.at_D_bound.astype(float),
        "step": result.segment.astype(float) + 1,
    }
    return list(columns), np.column_stack(list(columns.values()))
