"""What every lab experiment shares: its outcome (table, analysis, figure), the models it runs, one-line checks."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from ..errors import InputError
from ..models import get_model, registry
from ..models.base import ModelCannot


@dataclass
class Outcome:
    """An experiment's result on one model: the data (``columns`` with units in brackets, ``rows``), the analysis
    (a JSON-ready dict) and ``figure(path)``, which draws it to a PNG."""

    experiment: str
    model: str
    columns: list[str]
    rows: np.ndarray
    analysis: dict
    figure: Callable = field(repr=False)
    notes: list[str] = field(default_factory=list)


def refuse(option: str, value, allowed: str) -> None:
    """The one line of a bad option: what was given and what is allowed."""
    raise InputError(f"{option} {value}: {allowed}")


def needs_condition(model, condition: str, experiment: str) -> None:
    """ModelCannot, one line, for a model that does not respond to ``condition`` (a Protocol field)."""
    m = get_model(model)
    if condition not in m.conditions:
        raise ModelCannot(f"{experiment}: the {m.name} model does not respond to {condition} (it responds to "
                          f"{', '.join(sorted(m.conditions)) or 'no condition'})")


def json_ready(value):
    """numpy scalars and arrays as plain Python, non-finite floats as None (JSON has no NaN)."""
    if isinstance(value, dict):
        return {str(k): json_ready(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [json_ready(v) for v in value]
    if isinstance(value, (np.bool_, bool)):
        return bool(value)
    if isinstance(value, (np.integer, int)):
        return int(value)
    if isinstance(value, (np.floating, float)):
        return float(value) if np.isfinite(value) else None
    return value


def model_names() -> list[str]:
    return list(registry())


def new_figure(rows: int = 1, cols: int = 1, size=(6.4, 4.6)):
    from matplotlib.figure import Figure

    fig = Figure(figsize=(size[0] * cols, size[1] * rows))
    axes = fig.subplots(rows, cols, squeeze=False)
    return fig, axes


def start_step(model, duration_ms: float):
    """The protocol's first step: an activation from rest where the model has one, else a hold (a model whose calcium
    follows stimuli starts at rest at the bath's pCa and activates under it, thesis_twitch; a model without an
    activation from rest starts in its isometric state, hs1971)."""
    from ..models.base import Model
    from ..protocols.schema import Activate, Hold

    m = get_model(model)
    if m.stimulated or type(m).rest_state is Model.rest_state:
        return Hold(duration=duration_ms)
    return Activate(duration=duration_ms)
