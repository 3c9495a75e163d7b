"""Plain versions of the kernel hooks (docs/models.md), for a model that has no kinks, no special
start and no stop status of its own: ``from powerstroke.solvers.hooks import crosses_kink, fd_side, ...``.
``start`` and ``restart`` need the model's own rhs and events, so they are made by ``plain_start``."""

from __future__ import annotations

from .._jit import njit


@njit
def crosses_kink(y_a, y_b, c, mode):
    return False


@njit
def fd_side(j, y, f0, step, c, mode):
    return 1.0


@njit
def skip_column(j, spec, mode):
    return False


@njit
def on_event(which, t, y, spec, c, mode, counts):
    return 0


def plain_start(rhs, events):
    """(start, restart): one rhs call and the events at the state as it is."""

    @njit
    def start(t, y, spec, c, mode, counts, f0, aux0, g):
        rhs(t, y, spec, c, mode, f0, aux0)
        events(t, y, aux0, spec, c, mode, g)
        return 0, 1

    return start, start


@njit
def no_light_sample(t, y, spec, c, mode, aux):
    """A model without a light sample: the engine evaluates its right-hand side at every sample."""
    return False


@njit
def no_events(t, y, aux, spec, c, mode, g):
    """For a model without events (N_EVENTS = 0: g has one unused entry)."""
    g[0] = 1.0
