"""``simulate(protocol, params)``: one entry point for a dynamic run (chapter 5)."""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from .._jit import python_function
from ..errors import NumericalError, OutsideModelError
from ..model.transient import (Constants, build_constants, derivatives, eq_5_10_pole, eq_5_10_pole_speed,
                               steady_bridges, tension)
from ..parameters import THESIS, ParameterSet
from ..protocols.schema import Protocol
from . import compiled as cc
from .budget import check_sample_ms, estimate_run, refuse_too_large, sample_dt, thin, thinnable
from .segments import STEP_SAMPLES, Segment, build_segments
from .system import MASSLESS, N_S, SLACK, V_A, X_BAR, Mode, rhs, sliding_velocity

RTOL, ATOL = 1e-8, 1e-10
RUNAWAY_SPEED = 50.0  #: [nm/ms] stretch faster than this in a load clamp: the fibre is lost (no passive element)
MAX_STEPS = 2_000_000  #: per segment in the compiled engine; a segment that needs more is stuck, not slow
_COMPILED_METHOD = cc.AUTO  #: tests set compiled.DP or compiled.ROSENBROCK to check each method alone
_COMPILED_STATS = (("steps", cc.I_STEPS), ("rejected", cc.I_REJECTED), ("stiff_steps", cc.I_STIFF_STEPS),
                   ("method_switches", cc.I_SWITCHES))
_COLUMNS = (("t", cc.ROW_T), ("N_s", cc.ROW_N_S), ("x_bar", cc.ROW_X_BAR), ("length", cc.ROW_LENGTH),
            ("velocity", cc.ROW_VELOCITY), ("tension", cc.ROW_TENSION), ("theta_dot", cc.ROW_THETA_DOT),
            ("F", cc.ROW_F), ("G", cc.ROW_G))


@dataclass(frozen=True)
class SimulationResult:
    """States and outputs of a run, with everything needed to reproduce it. Internal units."""

    t: np.ndarray  #: [ms]
    N_s: np.ndarray
    x_bar: np.ndarray  #: [nm]
    length: np.ndarray  #: half-sarcomere length change [nm]
    commanded_length: np.ndarray  #: the length the command asks for [nm]: length minus the slack (= length when taut)
    velocity: np.ndarray  #: v_a [nm/ms], + = stretch
    tension: np.ndarray  #: external tension [pN]
    theta_dot: np.ndarray  #: [rad/ms]
    F: np.ndarray  #: [1/ms]
    G: np.ndarray  #: [1/ms]
    slack: np.ndarray  #: True while the fibre is held at the tension floor
    at_D_bound: np.ndarray  #: True where D = 1 - phi theta' is held at D_MIN (docs/thesis-decoding.md section 13)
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
    y = np.zeros(5)
    y[N_S] = steady_bridges(0.0, c)  # plain Python: nothing to compile for one call
    y[X_BAR] = c.x_0 * c.x_scale
    return y


def simulate(protocol: Protocol, params: ParameterSet = THESIS, rtol: float = RTOL, atol: float = ATOL,
             progress=None, engine: str = "compiled", sample_ms: float | None = None) -> SimulationResult:
    """Integrate ``protocol`` step by step; returns states, outputs and solver statistics.

    ``engine``: "compiled" integrates every segment with the numba engine (simulation/compiled.py:
    Dormand-Prince, switching to Rodas5P where the segment is stiff); "lsoda" uses scipy's LSODA
    throughout, driven from Python (the reference the compiled engine is tested against).
    ``progress(done_ms, total_ms)``, if given, is called after every segment.

    ``sample_ms``: keep at most one output sample per ``sample_ms`` ms outside length steps (their ramps
    and recoveries keep every sample, for T1 and T2), and every event and segment boundary; thinned as
    each segment's block comes back, so that memory falls too. The solver's steps do not depend on the
    sampling; events are looked for at every step's end and at each sample on the dense output, so that
    only an event and its reversal inside one solver step could be missed. A run of more than MAX_SAMPLES
    samples is refused.
    """
    if engine not in ("compiled", "lsoda"):
        raise ValueError(f"engine must be 'compiled' or 'lsoda', got {engine!r}")
    check_sample_ms(sample_ms)
    refuse_too_large(estimate_run(protocol, params, sample_ms))
    started = time.perf_counter()
    c = build_constants(params, protocol.pca, protocol.atp_mM, protocol.sarcomere_length_um, protocol.temperature_C)
    floor = protocol.tension_floor * c.T0
    y = initial_state(c)
    segments = build_segments(protocol, params.V_m)
    chunks, stats = [], {"nfev": 0, "events": 0, "slack_entries": 0, "D_clipped": 0, "segments": len(segments)}
    counter = [0, 0]  # clipped D, right-hand-side evaluations
    slack = False  # the fibre longer than commanded, held at the floor: carried from segment to segment
    for k, seg in enumerate(segments):
        if seg.reset:
            y = np.zeros(5)
        if seg.reset or seg.load_controlled:
            # Activation from rest starts taut; a load clamp has no commanded length to fall behind.
            slack, y[SLACK] = False, 0.0
        if seg.load_controlled:
            # The load starts from the tension the fibre holds when the clamp begins.
            start = python_function(tension)(y[X_BAR], y[N_S], y[V_A], c) / c.T0  # plain Python: no compile
            seg = segments[k] = _with_start_load(seg, float(start))
            if seg.mass <= MASSLESS:
                y[V_A] = sliding_velocity(seg.t0, y, Mode(seg, False, floor), c)
        first = len(chunks)
        if engine == "compiled":
            y, slack = _integrate_compiled(seg, y, slack, c, floor, (rtol, atol), counter, stats, chunks,
                                           sample_dt(seg, protocol, sample_ms))
        else:
            y, slack = _integrate_segment(seg, y, slack, c, floor, (rtol, atol), counter, stats, chunks, protocol)
        if not seg.load_controlled and chunks:
            y[V_A] = chunks[-1][cc.ROW_VELOCITY, -1]  # v_a is an output under length control: carry its last value
        if sample_ms is not None and thinnable(seg, protocol):
            chunks[first:] = [thin(block, sample_ms) for block in chunks[first:]]
        if progress is not None:
            progress(seg.t1, segments[-1].t1)
    stats["D_clipped"] = counter[0]
    stats["sample_ms"] = sample_ms
    stats["wall_time_s"] = time.perf_counter() - started
    data = np.concatenate(chunks, axis=1) if len(chunks) > 1 else chunks[0]
    # Segments and events restart the solver at the point where the last piece ended: keep one sample per time.
    t_all = data[cc.ROW_T]
    keep = np.empty(t_all.size, dtype=bool)
    keep[0] = True
    keep[1:] = t_all[1:] > np.maximum.accumulate(t_all)[:-1]
    if not keep.all():
        data = data[:, keep]
    for key, row in (("tension", cc.ROW_TENSION), ("N_s", cc.ROW_N_S), ("x_bar", cc.ROW_X_BAR)):
        if not np.isfinite(data[row]).all():
            raise NumericalError(f"the run produced a non-finite {key}; please report the protocol")
    _refuse_trapped_beyond_pole(data, segments, c)
    columns = {key: data[row] for key, row in _COLUMNS}  # rows of one C-ordered array: contiguous
    at_bound = data[cc.ROW_D_BOUND] > 0.5
    # how long the regularisation governed x_bar: the intervals that start at a sample where D is at its bound
    stats["time_at_D_bound_ms"] = float(np.sum(np.diff(data[cc.ROW_T])[at_bound[:-1]]))
    return SimulationResult(**columns, commanded_length=data[cc.ROW_LENGTH] - data[cc.ROW_SLACK_STATE],
                            slack=data[cc.ROW_SLACK] > 0.5, at_D_bound=at_bound,
                            segment=data[cc.ROW_SEGMENT].astype(np.int64),
                            segments=tuple(segments), constants=c, params=params, protocol=protocol, stats=stats)


def _spec(seg: Segment, floor: float) -> np.ndarray:
    """The segment as the compiled engine's float array (simulation/compiled.py)."""
    spec = np.zeros(cc.SPEC_SIZE)
    spec[cc.T_START], spec[cc.T_END] = seg.t0, seg.t1
    spec[cc.FLOOR], spec[cc.RUNAWAY], spec[cc.STEP_INDEX] = floor, RUNAWAY_SPEED, seg.step_index
    if seg.load_controlled:
        spec[cc.KIND] = cc.KIND_LOAD
        spec[cc.LOAD_START], spec[cc.LOAD_END], spec[cc.LOAD_RAMP] = seg.load
        spec[cc.MASS] = seg.mass if seg.mass > MASSLESS else 0.0  # 0: massless, v_a follows the load
        spec[cc.VISCOSITY] = seg.viscosity
    elif seg.quintic is not None:
        spec[cc.KIND] = cc.KIND_QUINTIC
        spec[cc.AMPLITUDE], spec[cc.DURATION] = seg.quintic
        spec[cc.GRID_DT] = seg.quintic[1] / STEP_SAMPLES  # T1 is read from these samples
    else:
        spec[cc.KIND] = cc.KIND_VELOCITY
        spec[cc.VELOCITY] = seg.velocity
    return spec


def _integrate_compiled(seg, y, slack, c, floor, tolerances, counter, stats, chunks, sample_dt):
    """One segment with the compiled engine (simulation/compiled.py), from state ``y`` and slack
    flag ``slack``, sampled every ``sample_dt`` ms on the dense output (and at every step's end).
    Returns the end state and whether the fibre is slack at the end."""
    y = y.copy()
    pinned = bool(y[X_BAR] <= 0.0)  # released inside if x_bar is free to rise
    block, y, info, t_info = cc.integrate(_spec(seg, floor), y, c, tolerances[0], tolerances[1], sample_dt,
                                          bool(slack), pinned, MAX_STEPS, _COMPILED_METHOD)
    status = info[cc.I_STATUS]
    if status != cc.OK:
        if status == cc.RUNAWAY_STATUS:
            raise _runaway(seg, t_info, c, [block])
        if status == cc.CHATTER:
            raise NumericalError(f"{seg.label}: the fibre switches between slack and taut without end")
        what = f"needs more than {MAX_STEPS} steps" if status == cc.TOO_MANY_STEPS else "is not advancing"
        _refuse_stalled_beyond_pole(seg, t_info, y, c)
        raise NumericalError(f"{seg.label}: the compiled integrator {what} near t = {t_info:.6g} ms; "
                             f"please report the protocol")
    stats["nfev"] += int(info[cc.I_NFEV])
    stats["events"] += int(info[cc.I_EVENTS])
    stats["slack_entries"] += int(info[cc.I_ENTRIES])
    for key, index in _COMPILED_STATS:
        stats[key] = stats.get(key, 0) + int(info[index])
    counter[0] += int(info[cc.I_CLIPPED])
    chunks.append(block)
    return y, bool(info[cc.I_SLACK])


def _integrate_segment(seg, y, slack, c, floor, tolerances, counter, stats, chunks, protocol):
    """One segment, restarted at every event (slack entry/exit, x_bar pinned/freed), from state ``y``
    and slack flag ``slack``. Returns the end state and the slack flag at the end."""
    from scipy.integrate import solve_ivp  # imported here: 0.3 s that the compiled engine does not need
    rtol, atol = tolerances
    y = y.copy()
    t = seg.t0
    if not seg.load_controlled and slack and y[SLACK] <= 0.0 \
            and sliding_velocity(t, y, Mode(seg, True, floor), c) - seg.commanded_velocity(t) <= 0.0:
        slack, y[SLACK] = False, 0.0  # the slack is exactly taken up here (as compiled._taut_at_start)
    pinned = y[X_BAR] <= 0.0 and _free_x_dot(t, y, Mode(seg, slack, floor), c) <= 0.0
    slack = _slack_at_once(seg, t, y, slack, c, floor, stats)
    while t < seg.t1 - 1e-12:
        mode = Mode(seg, slack, floor, pinned)
        if seg.load_controlled and _overloaded(t, y, mode, c) > 0.0:
            raise _runaway(seg, t, c, chunks)
        second = _runaway_event(mode, c) if seg.load_controlled else _slack_event(mode, c, floor)
        sol = solve_ivp(rhs, (t, seg.t1), y, method="LSODA", args=(mode, c, counter),
                        events=[_pin_event(mode, c), second], rtol=rtol, atol=atol, max_step=seg.max_step)
        stats["nfev"] += sol.nfev
        if sol.status < 0:
            _refuse_stalled_beyond_pole(seg, sol.t[-1], sol.y[:, -1], c)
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
            raise _runaway(seg, t, c, chunks)
        else:  # slack entry or exit
            slack = not slack
            stats["slack_entries"] += slack
            y[SLACK] = 0.0
        t = np.nextafter(t, np.inf)
        slack = _slack_at_once(seg, t, y, slack, c, floor, stats)
    return y, slack


def _slack_at_once(seg, t, y, slack, c, floor, stats) -> bool:
    """A shortening command that starts (or restarts) with the tension already at the floor is slack at
    once: there is no crossing of the floor left to detect (as compiled._starts_slack). Returns the flag."""
    if not seg.load_controlled and not slack and _slack_event(Mode(seg, False, floor), c, floor)(t, y) <= 0.0:
        y[SLACK] = 0.0
        stats["slack_entries"] += 1
        return True
    return slack


TRAP_MS = 1.0  #: [ms] x_bar held beyond Eq. 5.10's pole this long is trapped (it passes through in ~0.01 ms)


def _refuse_stalled_beyond_pole(seg: Segment, t: float, y, c: Constants) -> None:
    """A solver that stalls with x_bar beyond Eq. 5.10's pole stalls because of it (D passes through
    infinity there): that is the model leaving its domain, said as such, not a solver failure to report."""
    if y[X_BAR] >= eq_5_10_pole(c):
        raise OutsideModelError(
            f"{seg.label}: at t = {t:.6g} ms x_bar is beyond {eq_5_10_pole(c):.4g} nm, past the highest steady "
            f"extension ({c.x_peak * c.x_scale:.4g} nm), where Eq. 5.10 is singular and the solver cannot go on; "
            f"the model does not describe this stretch (make it slower or smaller, or the load lighter)")


def _refuse_trapped_beyond_pole(data, segments, c: Constants) -> None:
    """A fibre held beyond Eq. 5.10's pole has left the model (model.transient.eq_5_10_pole): x_bar freezes
    there with every bridge detached for good (docs/investigations/length_control_findings.md). Stretched
    faster than eq_5_10_pole_speed, x_bar sits there legitimately; slower, it falls back through the pole
    within about 0.01 ms unless Eq. 5.10 holds it. So: beyond the pole, slower than that speed, for TRAP_MS
    (100 times the passage, 1/600 of the trap's own time constant) or until the run ends. Refused, never
    returned as a result."""
    held = (data[cc.ROW_X_BAR] >= eq_5_10_pole(c)) & (np.abs(data[cc.ROW_VELOCITY]) < eq_5_10_pole_speed(c))
    if not held.any():
        return
    t = data[cc.ROW_T]
    edges = np.diff(np.r_[0, held.astype(np.int8), 0])
    for start, stop in zip(np.nonzero(edges == 1)[0], np.nonzero(edges == -1)[0]):
        if t[stop - 1] - t[start] >= TRAP_MS or stop == t.size:
            label = next((s.label for s in segments if s.t0 <= t[start] <= s.t1), "the run")
            raise OutsideModelError(
                f"{label}: from t = {t[start]:.6g} ms x_bar is held beyond {eq_5_10_pole(c):.4g} nm, past the highest "
                f"steady extension ({c.x_peak * c.x_scale:.4g} nm), where Eq. 5.10 is singular and no bridge "
                f"re-attaches; the model does not describe the recovery from a stretch this fast and far "
                f"(make it slower or smaller)")


def _with_start_load(seg: Segment, start: float) -> Segment:
    from dataclasses import replace

    return replace(seg, load=(start, seg.load[1], seg.load[2]))


def _free_x_dot(t, y, mode: Mode, c: Constants) -> float:
    v = sliding_velocity(t, y, mode, c)
    return derivatives(max(y[X_BAR], 0.0), y[N_S], v, c).x_dot


def _runaway(seg: Segment, t: float, c: Constants, blocks=()) -> NumericalError:
    """The one-line error of a load clamp that pulls the fibre apart, saying why: the load exceeds
    the most any steady state holds (or what the fibre bore when the clamp began), or it does not
    and the moving mass swung the fibre into a stretch past the highest steady extension. ``blocks``:
    sample blocks (compiled.ROW_* rows) that hold this segment's samples up to ``t``."""
    from ..model.transient import x_ss  # only a refusal needs the steady curve (docs/thesis-decoding.md)

    x_steady = python_function(x_ss)  # x_ss's callees compile once: 0.3 s

    def steady_tension(v_ref):  # [T0] on the steady curve at reference velocity v_ref (Eqs. 4.23, 4.43-4.46)
        return (c.k * steady_bridges(v_ref, c) * x_steady(v_ref, c) * c.x_scale + c.A46 * v_ref * c.sc1) / c.T0

    held = [steady_tension(v) for v in np.linspace(0.0, c.v_peak, 200)]
    iso, most, load, start = held[0], max(held), seg.load[1], seg.load[0]
    head = f"{seg.label}: at t = {t:.6g} ms the fibre is pulled apart (stretched faster than {RUNAWAY_SPEED:g} um/s)"
    capacity = f"isometric {iso:.3g} T0, at most {most:.3g} T0 while lengthening steadily"
    if load > most:
        return NumericalError(f"{head}; the load ({load:g} T0) exceeds what it can hold at this activation "
                              f"({capacity})")
    if load > start and start < 0.9 * iso:  # still activating, or just released: it bears less than it will
        return NumericalError(f"{head}; the load ({load:g} T0) exceeds what it can hold at this moment: it bore "
                              f"{start:.3g} T0 when the clamp began ({capacity} once activated)")
    samples = [b[:, (b[cc.ROW_SEGMENT] == seg.step_index) & (b[cc.ROW_T] >= seg.t0)] for b in blocks]
    samples = np.concatenate(samples, axis=1) if samples else np.zeros((cc.ROWS, 0))
    x_peak = c.x_peak * c.x_scale
    beyond = np.nonzero(samples[cc.ROW_X_BAR] >= x_peak)[0]
    speed = samples[cc.ROW_VELOCITY, beyond[0]] if beyond.size else RUNAWAY_SPEED
    change = "a load step" if seg.load[2] <= 0.0 else f"a {seg.load[2]:g} ms load ramp"
    if seg.mass > MASSLESS:
        cause = (f"after {change} the moving mass ({seg.mass:.3g} T0 ms^2/nm per half-sarcomere: it grows with "
                 f"the mass and the muscle length) swings the fibre, which")
        remedy = "a lighter mass, a shorter muscle, a slower ramp or viscosity damps the swing"
    else:
        cause = f"with no moving mass {change} makes the fibre bear the load before its bridges can attach: it"
        remedy = "a slower ramp or viscosity lets the bridges follow"
    return NumericalError(
        f"{head}; the load ({load:g} T0) is within what it can hold ({capacity}), but {cause} overshoots into a "
        f"stretch past yield: at {speed:.3g} um/s, beyond the fastest steady stretch ({c.v_peak * c.sc1:.3g} um/s), "
        f"it passed the highest steady extension ({x_peak:.4g} nm); {remedy}")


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


def _outputs(t, Y, mode: Mode, c: Constants, protocol: Protocol) -> np.ndarray:
    """LSODA's samples in the compiled engine's layout (compiled.ROWS x n), the outputs computed in
    one compiled loop rather than one Python call of ``derivatives`` per sample."""
    spec = _spec(mode.segment, protocol.tension_floor * c.T0)
    return cc.sample_block(np.ascontiguousarray(t, dtype=float), np.ascontiguousarray(Y, dtype=float), spec, c,
                           bool(mode.slack), bool(mode.pinned))
