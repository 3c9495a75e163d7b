"""``simulate(protocol, params)``: one entry point for a dynamic run (chapter 5)."""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp

from ..errors import NumericalError
from ..model.transient import Constants, build_constants, derivatives, reference_F_G, tension
from ..parameters import THESIS, ParameterSet
from ..protocols.schema import Protocol
from .segments import Segment, build_segments
from .system import LENGTH, MASSLESS, N_S, SLACK, V_A, X_BAR, Mode, rhs, sliding_velocity

RTOL, ATOL = 1e-8, 1e-10
RUNAWAY_SPEED = 50.0  #: [nm/ms] stretch faster than this in a load clamp: the fibre is lost (no passive element)


@dataclass(frozen=True)
class SimulationResult:
    """States and outputs of a run, with everything needed to reproduce it. Internal units."""

    t: np.ndarray  #: [ms]
    N_s: np.ndarray
    x_bar: np.ndarray  #: [nm]
    length: np.ndarray  #: half-sarcomere length change [nm]
    velocity: np.ndarray  #: v_a [nm/ms], + = stretch
    tension: np.ndarray  #: external tension [pN]
    theta_dot: np.ndarray  #: [rad/ms]
    F: np.ndarray  #: [1/ms]
    G: np.ndarray  #: [1/ms]
    slack: np.ndarray  #: True while the fibre is held at the tension floor
    segment: np.ndarray  #: index of the protocol step each sample belongs to
    segments: tuple[Segment, ...]
    constants: Constants
    params: ParameterSet = field(repr=False)
    protocol: Protocol = field(repr=False)
    stats: dict = field(default_factory=dict)

    @property
    def T0(self) -> float:
        return self.params.T0

    @property
    def x_bar_0(self) -> float:
        return self.constants.x_0 * self.constants.x_scale


def initial_state(c: Constants) -> np.ndarray:
    """Isometric steady state at these conditions."""
    F, G = reference_F_G(0.0, c)
    y = np.zeros(5)
    y[N_S] = c.Z * F / (F + G) * c.n_scale
    y[X_BAR] = c.x_0 * c.x_scale
    return y


def simulate(protocol: Protocol, params: ParameterSet = THESIS, rtol: float = RTOL, atol: float = ATOL,
             progress=None, engine: str = "compiled") -> SimulationResult:
    """Integrate ``protocol`` step by step; returns states, outputs and solver statistics.

    ``engine``: "compiled" integrates length-controlled segments with the numba Dormand-Prince
    integrator (load clamps always use LSODA); "lsoda" uses scipy's LSODA throughout.
    ``progress(done_ms, total_ms)``, if given, is called after every segment.
    """
    if engine not in ("compiled", "lsoda"):
        raise ValueError(f"engine must be 'compiled' or 'lsoda', got {engine!r}")
    started = time.perf_counter()
    c = build_constants(params, protocol.pca, protocol.atp_mM, protocol.sarcomere_length_um, protocol.temperature_C)
    floor = protocol.tension_floor * c.T0
    y = initial_state(c)
    segments = build_segments(protocol, params.V_m)
    chunks, stats = [], {"nfev": 0, "events": 0, "slack_entries": 0, "D_clipped": 0, "segments": len(segments)}
    counter = [0, 0]  # clipped D, right-hand-side evaluations
    for k, seg in enumerate(segments):
        if seg.reset:
            y = np.zeros(5)
        if seg.load_controlled:
            # The load starts from the tension the fibre holds when the clamp begins.
            seg = segments[k] = _with_start_load(seg, float(tension(y[X_BAR], y[N_S], y[V_A], c) / c.T0))
            if seg.mass <= MASSLESS:
                y[V_A] = sliding_velocity(seg.t0, y, Mode(seg, False, floor), c)
        if engine == "compiled" and not seg.load_controlled:
            y = _integrate_compiled(seg, y, c, floor, (rtol, atol), counter, stats, chunks)
        else:
            y = _integrate_segment(seg, y, c, floor, (rtol, atol), counter, stats, chunks, protocol)
        if progress is not None:
            progress(seg.t1, segments[-1].t1)
    stats["D_clipped"] = counter[0]
    stats["wall_time_s"] = time.perf_counter() - started
    columns = {key: np.concatenate([ch[key] for ch in chunks]) for key in chunks[0]}
    # Segments and events restart the solver at the point where the last piece ended: keep one sample per time.
    t_all = columns["t"]
    keep = np.concatenate([[True], t_all[1:] > np.maximum.accumulate(t_all)[:-1]])
    columns = {key: values[keep] for key, values in columns.items()}
    for key in ("tension", "N_s", "x_bar"):
        if not np.all(np.isfinite(columns[key])):
            raise NumericalError(f"the run produced a non-finite {key}; please report the protocol")
    return SimulationResult(**columns, segments=tuple(segments), constants=c, params=params,
                            protocol=protocol, stats=stats)


def _integrate_compiled(seg, y, c, floor, tolerances, counter, stats, chunks):
    """One length-controlled segment with the compiled integrator (simulation/compiled.py)."""
    from .compiled import integrate_length, outputs

    kind, amplitude, duration = (1.0, *seg.quintic) if seg.quintic is not None else (0.0, 0.0, 1.0)
    spec = np.array([seg.t0, seg.t1, kind, seg.velocity, amplitude, duration])
    y = y.copy()
    y[SLACK] = 0.0
    pinned = bool(y[X_BAR] <= 0.0)  # released inside if x_bar is free to rise
    try:
        T, Y, S, steps, events, clipped, entries, _, _ = integrate_length(
            spec, y, c, floor, c.A46, tolerances[0], tolerances[1], seg.max_step, False, pinned, 2_000_000)
    except RuntimeError:
        raise NumericalError(f"{seg.label}: the compiled integrator is not advancing; please report the protocol") from None
    out = outputs(T, Y, S, spec, c, floor, c.A46)
    stats["nfev"] += 7 * steps
    stats["events"] += events
    stats["slack_entries"] += entries
    counter[0] += clipped
    chunks.append({
        "t": T, "N_s": Y[:, N_S].copy(), "x_bar": Y[:, X_BAR].copy(), "length": Y[:, LENGTH].copy(),
        "velocity": out[:, 0], "tension": out[:, 1], "theta_dot": out[:, 2], "F": out[:, 3], "G": out[:, 4],
        "slack": S.copy(), "segment": np.full(T.size, seg.step_index),
    })
    return Y[-1].copy()


def _integrate_segment(seg, y, c, floor, tolerances, counter, stats, chunks, protocol):
    """One segment, restarted at every event (slack entry/exit, x_bar pinned/freed). Returns the end state."""
    rtol, atol = tolerances
    y = y.copy()
    y[SLACK] = 0.0
    t, slack = seg.t0, False
    pinned = y[X_BAR] <= 0.0 and _free_x_dot(t, y, Mode(seg, False, floor), c) <= 0.0
    while t < seg.t1 - 1e-12:
        mode = Mode(seg, slack, floor, pinned)
        if seg.load_controlled and _overloaded(t, y, mode, c) > 0.0:
            raise _runaway(seg, t)
        second = _runaway_event(mode, c) if seg.load_controlled else _slack_event(mode, c, floor)
        sol = solve_ivp(rhs, (t, seg.t1), y, method="LSODA", args=(mode, c, counter),
                        events=[_pin_event(mode, c), second], rtol=rtol, atol=atol, max_step=seg.max_step)
        stats["nfev"] += sol.nfev
        if sol.status < 0:
            raise NumericalError(f"{seg.label}: the solver failed at t = {sol.t[-1]:.6g} ms ({sol.message})")
        chunks.append(_outputs(sol.t, sol.y, mode, c, protocol))
        t, y = sol.t[-1], sol.y[:, -1].copy()
        if sol.status != 1:
            continue
        stats["events"] += 1
        if stats["events"] > 10000:
            raise NumericalError(f"{seg.label}: the fibre switches between slack and taut without end")
        if sol.t_events[0].size:  # x_bar reached 0, or is free to rise again
            pinned = not pinned
            y[X_BAR] = 0.0 if pinned else y[X_BAR]
        elif seg.load_controlled:
            raise _runaway(seg, t)
        else:  # slack entry or exit
            slack = not slack
            stats["slack_entries"] += slack
            y[SLACK] = 0.0
        t = np.nextafter(t, np.inf)
    return y


def _with_start_load(seg: Segment, start: float) -> Segment:
    from dataclasses import replace

    return replace(seg, load=(start, seg.load[1], seg.load[2]))


def _free_x_dot(t, y, mode: Mode, c: Constants) -> float:
    v = sliding_velocity(t, y, mode, c)
    return derivatives(max(y[X_BAR], 0.0), y[N_S], v, c).x_dot


def _runaway(seg: Segment, t: float) -> NumericalError:
    return NumericalError(
        f"{seg.label}: at t = {t:.6g} ms the fibre is stretched faster than {RUNAWAY_SPEED:g} um/s per "
        f"half-sarcomere beyond its yield; the load ({seg.load[1]:g} T0) exceeds what it can hold at this activation"
    )


def _overloaded(t, y, mode: Mode, c: Constants) -> float:
    """Positive once the fibre is stretched fast (stretch only: fast shortening is the elastic recoil
    of a quick release) with its elements beyond the highest steady extension, where no steady
    state can hold the load."""
    speed = sliding_velocity(t, y, mode, c) - RUNAWAY_SPEED
    beyond = y[X_BAR] - c.x_peak * c.x_scale
    return min(speed, beyond)


def _runaway_event(mode: Mode, c: Constants):
    def overloaded(t, y, *args):
        return _overloaded(t, y, mode, c)
    overloaded.terminal, overloaded.direction = True, 1
    return overloaded


def _pin_event(mode: Mode, c: Constants):
    if mode.pinned:
        def free_to_rise(t, y, *args):
            return _free_x_dot(t, y, mode, c)
        free_to_rise.terminal, free_to_rise.direction = True, 1
        return free_to_rise

    def reaches_zero(t, y, *args):
        return y[X_BAR]
    reaches_zero.terminal, reaches_zero.direction = True, -1
    return reaches_zero


def _slack_event(mode: Mode, c: Constants, floor: float):
    if mode.slack:
        def back_to_taut(t, y, *args):
            return y[SLACK]
        back_to_taut.terminal, back_to_taut.direction = True, -1
        return back_to_taut

    def reaches_floor(t, y, *args):
        v = mode.segment.commanded_velocity(t)
        return tension(y[X_BAR], y[N_S], v, c) - floor if v < 0.0 else 1.0
    reaches_floor.terminal, reaches_floor.direction = True, -1
    return reaches_floor


def _outputs(t, Y, mode: Mode, c: Constants, protocol: Protocol) -> dict:
    n = t.size
    v = np.array([sliding_velocity(t[i], Y[:, i], mode, c) for i in range(n)])
    rates = [derivatives(max(Y[X_BAR, i], 0.0), Y[N_S, i], v[i], c) for i in range(n)]
    T = c.k * Y[N_S] * Y[X_BAR] + c.A46 * v
    if mode.slack:
        T = np.full(n, protocol.tension_floor * c.T0)
    return {
        "t": t, "N_s": Y[N_S].copy(), "x_bar": Y[X_BAR].copy(), "length": Y[LENGTH].copy(), "velocity": v,
        "tension": T, "theta_dot": np.array([r.theta_dot for r in rates]),
        "F": np.array([r.F for r in rates]), "G": np.array([r.G for r in rates]),
        "slack": np.full(n, mode.slack), "segment": np.full(n, mode.segment.step_index),
    }
