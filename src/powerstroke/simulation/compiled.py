"""A compiled integrator for length-controlled segments (numba): Dormand-Prince 5(4) with
event location by bisection, for the same system as ``system.rhs``.

Load-controlled segments stay with LSODA (runner.py): the apparatus mass can make them stiff.
"""

from __future__ import annotations

import numpy as np

from .._jit import njit, njit_cached
from ..model.transient import derivatives

# Dormand-Prince 5(4) coefficients
_C = np.array([0.0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0, 1.0])
_A = np.array([
    [0, 0, 0, 0, 0, 0],
    [1 / 5, 0, 0, 0, 0, 0],
    [3 / 40, 9 / 40, 0, 0, 0, 0],
    [44 / 45, -56 / 15, 32 / 9, 0, 0, 0],
    [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729, 0, 0],
    [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656, 0],
    [35 / 384, 0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84],
])
_B = np.array([35 / 384, 0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84, 0])
_E = np.array([71 / 57600, 0, -71 / 16695, 71 / 1920, -17253 / 339200, 22 / 525, -1 / 40])


@njit
def _command(t, seg):
    """Commanded velocity: seg = (t0, t1, kind, velocity, amplitude, duration); kind 1 = quintic."""
    if seg[2] == 1.0:
        tau = t - seg[0]
        D = seg[5]
        if tau <= 0.0 or tau >= D:
            return 0.0
        s = tau / D
        return seg[4] * 30.0 * s * s * (1.0 - s) ** 2 / D
    return seg[3]


@njit
def _velocity(cmd, N, x, c, slack, floor, A46):
    """v_a: the command while taut; while slack, the velocity that holds the tension at the floor."""
    return (floor - c.k * N * x) / A46 if slack else cmd


@njit
def _rhs(t, y, seg, c, slack, pinned, floor, A46, dy):
    cmd = _command(t, seg)
    v = _velocity(cmd, y[0], y[1], c, slack, floor, A46)
    r = derivatives(max(y[1], 0.0), y[0], v, c)
    dy[0] = r.N_dot
    dy[1] = 0.0 if pinned else r.x_dot
    dy[2] = v - cmd if slack else 0.0
    dy[3] = 0.0
    dy[4] = v
    return r.clipped


@njit
def _events(t, y, seg, c, slack, pinned, floor, A46):
    """(pin event, slack event) values; each triggers on a downward crossing of zero."""
    cmd = _command(t, seg)
    v = _velocity(cmd, y[0], y[1], c, slack, floor, A46)
    if pinned:
        g_pin = -derivatives(0.0, y[0], v, c).x_dot  # free to rise when x_dot turns positive
    else:
        g_pin = y[1]
    if slack:
        g_slack = y[2]
    elif cmd < 0.0:
        g_slack = c.k * y[0] * y[1] + A46 * cmd - floor
    else:
        g_slack = 1.0
    return g_pin, g_slack


@njit
def _step(t, y, h, seg, c, slack, pinned, floor, A46, K, y_new):
    clipped = 0
    tmp = np.empty(5)
    for i in range(7):
        for j in range(5):
            acc = y[j]
            for m in range(i):
                acc += h * _A[i, m] * K[m, j]
            tmp[j] = acc
        clipped += _rhs(t + _C[i] * h, tmp, seg, c, slack, pinned, floor, A46, K[i])
    for j in range(5):
        y_new[j] = tmp[j]  # stage 7 is evaluated at the 5th-order solution (FSAL)
    return clipped


@njit
def _error(y, y_new, h, K, rtol, atol):
    total = 0.0
    for j in range(5):
        e = 0.0
        for i in range(7):
            e += _E[i] * K[i, j]
        scale = atol + rtol * max(abs(y[j]), abs(y_new[j]))
        total += (h * e / scale) ** 2
    return np.sqrt(total / 5.0)


@njit_cached
def integrate_length(seg, y0, c, floor, A46, rtol, atol, hmax, slack0, pinned0, max_steps):
    """Integrate one length-controlled segment. Returns (t, Y, slack flags, n_steps, n_events, n_clipped,
    slack entries, final slack, final pinned)."""
    t, t1 = seg[0], seg[1]
    y = y0.copy()
    slack, pinned = slack0, pinned0
    if pinned and _events(t, y, seg, c, slack, True, floor, A46)[0] <= 0.0:
        pinned = False  # x_bar is at 0 but free to rise
    cap = 1024
    T = np.empty(cap)
    Y = np.empty((cap, 5))
    S = np.empty(cap, dtype=np.bool_)
    T[0] = t
    Y[0] = y
    S[0] = slack
    n = 1
    K = np.empty((7, 5))
    y_new = np.empty(5)
    h = min(hmax, (t1 - t), 1e-3)
    steps = events = clipped = entries = 0
    while t < t1 - 1e-12:
        if steps > max_steps:
            raise RuntimeError("compiled integrator: too many steps")
        h = min(h, t1 - t, hmax)
        cl = _step(t, y, h, seg, c, slack, pinned, floor, A46, K, y_new)
        err = _error(y, y_new, h, K, rtol, atol)
        steps += 1
        if err > 1.0:
            h *= max(0.2, 0.9 * err ** -0.2)
            continue
        clipped += cl
        g0 = _events(t, y, seg, c, slack, pinned, floor, A46)
        g1 = _events(t + h, y_new, seg, c, slack, pinned, floor, A46)
        which = -1
        if g0[0] > 0.0 and g1[0] <= 0.0:
            which = 0
        elif g0[1] > 0.0 and g1[1] <= 0.0:
            which = 1
        if which >= 0:  # bisect for the crossing inside [t, t + h]
            lo, hi = 0.0, h
            for _ in range(60):
                mid = 0.5 * (lo + hi)
                _step(t, y, mid, seg, c, slack, pinned, floor, A46, K, y_new)
                g = _events(t + mid, y_new, seg, c, slack, pinned, floor, A46)
                if g[which] <= 0.0:
                    hi = mid
                else:
                    lo = mid
                if hi - lo < 1e-12:
                    break
            _step(t, y, hi, seg, c, slack, pinned, floor, A46, K, y_new)
            h_done = hi
        else:
            h_done = h
        t += h_done
        y[:] = y_new
        if n >= cap:
            cap *= 2
            T2 = np.empty(cap)
            Y2 = np.empty((cap, 5))
            S2 = np.empty(cap, dtype=np.bool_)
            T2[:n] = T[:n]
            Y2[:n] = Y[:n]
            S2[:n] = S[:n]
            T, Y, S = T2, Y2, S2
        T[n] = t
        Y[n] = y
        S[n] = slack
        n += 1
        if which == 0:
            pinned = not pinned
            if pinned:
                y[1] = 0.0
            events += 1
        elif which == 1:
            slack = not slack
            y[2] = 0.0
            entries += 1 if slack else 0
            events += 1
        if which < 0:
            h = h * min(5.0, max(0.2, 0.9 * max(err, 1e-10) ** -0.2))
        else:
            h = min(hmax, 1e-4)
    return T[:n], Y[:n], S[:n], steps, events, clipped, entries, slack, pinned


@njit_cached
def outputs(T, Y, S, seg, c, floor, A46):
    """Per sample: velocity, tension, theta_dot, F, G (internal units)."""
    n = T.size
    out = np.empty((n, 5))
    for i in range(n):
        cmd = _command(T[i], seg)
        v = _velocity(cmd, Y[i, 0], Y[i, 1], c, S[i], floor, A46)
        r = derivatives(max(Y[i, 1], 0.0), Y[i, 0], v, c)
        out[i, 0] = v
        out[i, 1] = floor if S[i] else c.k * Y[i, 0] * Y[i, 1] + A46 * v
        out[i, 2] = r.theta_dot
        out[i, 3] = r.F
        out[i, 4] = r.G
    return out
