"""The compiled engine (numba): one integrator for every segment, length- or load-controlled,
for the same system as ``system.rhs`` (state N_s, x_bar, slack, v_a, length).

* **Methods.** Dormand-Prince 5(4) (FSAL, PI step control) while the segment is not stiff. When
  DP's steps are held by stiffness (Hairer's estimate of h |lambda| from its last two stages
  above DP_STABILITY on STIFF_DETECT steps), the integrator switches to the L-stable,
  stiffly accurate Rosenbrock method Rodas5P (8 stages, order 5(4)) with a finite-difference
  Jacobian of N_s, x_bar and v_a, and back once DP would be cheaper at the current step.
  Stiff stretches are the slack phases (v_a = (floor - k N_s x_bar)/A46 reacts within
  0.01 ms), massless load clamps (the same, through the viscosity) and light apparatus masses
  (v_a slaved to the load within m / (A46/T0 + viscosity)). No Rosenbrock step is taken across
  a kink of the steady curve (at x_bar_0, A66's x_bar and the highest steady x_bar, where
  theta' and so dx_bar/dt jump): such a step is redone with DP. The finite-difference Jacobian
  is taken on x_bar's own side of a kink, so a state resting on one still gets Rosenbrock steps.
* **Samples.** Steps are as long as the tolerances allow; between step ends the solution is
  sampled on the method's dense output (DP's quartic, Rodas5P's own) at least every
  ``sample_dt`` (the segment's ``max_step``), and the events are checked at every sample. So
  the time series is at least as dense as before, whatever the step.
* **Events.** Slack entry/exit (length control), x_bar pinned at 0 / free to rise, and the
  overload runaway (load control, ``run._overloaded``): each is a downward crossing of zero of
  one function. The crossing is bisected on the dense output and the step is then redone to
  that time, so the state at the event is a full-accuracy step. The runaway ends the
  integration with a status, which the runner turns into its NumericalError.
* **Failures** are returned as a status (too many steps, step size underflow, events without
  end); the runner raises NumericalError. A non-finite error estimate rejects the step, so a
  non-finite state is never accepted.

A segment is described by a float array (``spec``, filled by ``run._spec``), so that one
compiled function serves every kind of segment.
"""

from __future__ import annotations

import math

import numpy as np

from .._jit import njit, njit_cached
from ..model.transient import derivatives

# --- segment specification ---------------------------------------------------------------
T_START, T_END, KIND, VELOCITY, AMPLITUDE, DURATION, LOAD_START, LOAD_END, LOAD_RAMP, MASS, VISCOSITY, FLOOR, \
    RUNAWAY, STEP_INDEX, GRID_DT = range(15)
SPEC_SIZE = 15
#: GRID_DT > 0: samples on the fixed grid T_START + k GRID_DT (and at events and the segment's end)
#: instead of at the solver's steps, so that a sampled extreme (T1) does not move with the step
#: sequence when a parameter changes by a rounding error (a fit differentiates it)
KIND_VELOCITY, KIND_QUINTIC, KIND_LOAD = 0.0, 1.0, 2.0  #: constant velocity, quintic step, load clamp

# --- the samples: one column per sample, one row per quantity (internal units) -------------------
ROW_T, ROW_N_S, ROW_X_BAR, ROW_SLACK_STATE, ROW_V_A, ROW_LENGTH, ROW_SLACK, ROW_VELOCITY, ROW_TENSION, ROW_THETA_DOT, \
    ROW_F, ROW_G, ROW_SEGMENT, ROW_D_BOUND = range(14)
AUX = 6  #: entries of the aux arrays that _rhs fills
ROWS = 14  #: t, the state (5), slack flag, v_a, tension, theta_dot, F, G, the protocol step, D at its bound

# --- statuses and counters returned by integrate ----------------------------------------------
OK, TOO_MANY_STEPS, STEP_UNDERFLOW, RUNAWAY_STATUS, CHATTER = 0, 1, 2, 3, 4
I_STATUS, I_STEPS, I_NFEV, I_EVENTS, I_CLIPPED, I_ENTRIES, I_STIFF_STEPS, I_SLACK, I_PINNED, I_SWITCHES, \
    I_REJECTED = range(11)
AUTO, DP, ROSENBROCK = 0, 1, 2  #: method: switch on stiffness, or one method throughout
MAX_EVENTS = 10000  #: per segment; more means the fibre switches between regimes without end

# --- Dormand-Prince 5(4) ------------------------------------------------------------------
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
_E = np.array([71 / 57600, 0, -71 / 16695, 71 / 1920, -17253 / 339200, 22 / 525, -1 / 40])
# Quartic dense output (Shampine 1986; as in scipy's RK45): y(t + s h) = y + h sum_k K_k P_k . (s, s^2, s^3, s^4)
_P = np.array([
    [1, -8048581381 / 2820520608, 8663915743 / 2820520608, -12715105075 / 11282082432],
    [0, 0, 0, 0],
    [0, 131558114200 / 32700410799, -68118460800 / 10900136933, 87487479700 / 32700410799],
    [0, -1754552775 / 470086768, 14199869525 / 1410260304, -10690763975 / 1880347072],
    [0, 127303824393 / 49829197408, -318862633887 / 49829197408, 701980252875 / 199316789632],
    [0, -282668133 / 205662961, 2019193451 / 616988883, -1453857185 / 822651844],
    [0, 40617522 / 29380423, -110615467 / 29380423, 69997945 / 29380423],
])
DP_STABILITY = 1.0  #: h |lambda| (Hairer's estimate) above which a DP step counts as limited by stiffness

# --- Rodas5P (Steinebach 2023; coefficients as in OrdinaryDiffEq.jl) ------------------------------
# Transformed form (Hairer & Wanner IV.7): (I/(h gamma) - J) U_i = f(t + alpha_i h, y + sum_j a_ij U_j)
# + sum_j (c_ij / h) U_j + h gamma_i f_t; stiffly accurate: y_new = (last stage's argument) + U_last,
# and U_last is the error estimate. Chosen over RODAS4 because it has no order reduction on
# Prothero-Robinson-type problems (here: v_a slaved to the load through a light mass), where
# RODAS4's error estimate is O(h) and held its steps to 3e-4 ms at rtol 1e-8.
_RGAMMA = 0.21193756319429014
_RALPHA = np.array([0.0, 0.6358126895828704, 0.4095798393397535, 0.9769306725060716, 0.4288403609558664, 1.0, 1.0,
                    1.0])
_RGAM = np.array([0.21193756319429014, -0.42387512638858027, -0.3384627126235924, 1.8046452872882734,
                  2.325825639765069, 0.0, 0.0, 0.0])  #: gamma_i, the weights of the time derivative
_RA = np.zeros((8, 8))
_RA[1, :1] = 3.0
_RA[2, :2] = 2.849394379747939, 0.45842242204463923
_RA[3, :3] = -6.954028509809101, 2.489845061869568, -10.358996098473584
_RA[4, :4] = 2.8029986275628964, 0.5072464736228206, -0.3988312541770524, -0.04721187230404641
_RA[5, :5] = -7.502846399306121, 2.561846144803919, -11.627539656261098, -0.18268767659942256, 0.030198172008377946
_RA[6, :6] = *_RA[5, :5], 1.0
_RA[7, :7] = *_RA[5, :5], 1.0, 1.0
_RC = np.zeros((8, 8))
_RC[1, :1] = -14.155112264123755
_RC[2, :2] = -17.97296035885952, -2.859693295451294
_RC[3, :3] = 147.12150275711716, -1.41221402718213, 71.68940251302358
_RC[4, :4] = 165.43517024871676, -0.4592823456491126, 42.90938336958603, -5.961986721573306
_RC[5, :5] = 24.854864614690072, -3.0009227002832186, 47.4931110020768, 5.5814197821558125, -0.6610691825249471
_RC[6, :6] = 30.91273214028599, -3.1208243349937974, 77.79954646070892, 34.28646028294783, -19.097331116725623, \
    -28.087943162872662
_RC[7, :7] = 37.80277123390563, -3.2571969029072276, 112.26918849496327, 66.9347231244047, -40.06618937091002, \
    -54.66780262877968, -9.48861652309627
# Dense output: y(s) = (1 - s) y + s (y_new + (1 - s) (D_0 + s (D_1 + s D_2))), D_r = sum_j H_rj U_j
_RH = np.array([
    [25.948786856663858, -2.5579724845846235, 10.433815404888879, -2.3679251022685204, 0.524948541321073,
     1.1241088310450404, 0.4272876194431874, -0.17202221070155493],
    [-9.91568850695171, -0.9689944594115154, 3.0438037242978453, -24.495224566215796, 20.176138334709044,
     15.98066361424651, -6.789040303419874, -6.710236069923372],
    [11.419903575922262, 2.8879645146136994, 72.92137995996029, 80.12511834622643, -52.072871366152654,
     -59.78993625266729, -0.15582684282751913, 4.883087185713722],
])
_RSTAGES = 8
_RORDER = 5.0  #: the error estimate is O(h^5) (the embedded solution is of order 4)
# The states that feed back into the equations: N_s, x_bar, v_a. Slack and length are outputs of
# the dynamics (their Jacobian columns are zero), so the linear systems are 3 x 3.
_ACTIVE = np.array([0, 1, 3])

#: DP steps at the stability limit before switching to Rosenbrock (never inside a quintic step:
#: its own time scale, 0.01-5 ms, bounds the steps of either method, and a DP step is cheaper)
STIFF_DETECT = 15
NONSTIFF_RETURN = 10  #: Rosenbrock steps at which DP would be cheaper before switching back
DP_RETURN = 1.5  #: ... that is, h |lambda| below this: a Rodas5P step costs about 2 DP steps
FD_REL = 1.5e-8  #: relative finite-difference increment of the Jacobian (about sqrt(eps))
PI_BETA = 0.04  #: the integral part of the step-size controller
FD_TIME = 6e-6  #: central-difference increment of the time derivative, relative (about eps^(1/3))


# --- the system -----------------------------------------------------------------------------

@njit
def _command(t, spec):
    """Commanded velocity under length control (the quintic of Sec. 5.2, or a constant)."""
    if spec[KIND] == KIND_QUINTIC:
        tau = t - spec[T_START]
        D = spec[DURATION]
        if tau <= 0.0 or tau >= D:
            return 0.0
        s = tau / D
        return spec[AMPLITUDE] * 30.0 * s * s * (1.0 - s) ** 2 / D
    return spec[VELOCITY]


@njit
def _load(t, spec):
    """External load [T0]: a ramp from the starting tension, then constant."""
    ramp = spec[LOAD_RAMP]
    if ramp <= 0.0 or t - spec[T_START] >= ramp:
        return spec[LOAD_END]
    return spec[LOAD_START] + (spec[LOAD_END] - spec[LOAD_START]) * (t - spec[T_START]) / ramp


@njit
def _velocity(t, y, spec, c, slack):
    """v_a, as ``system.sliding_velocity``."""
    if spec[KIND] == KIND_LOAD:
        if spec[MASS] > 0.0:
            return y[3]
        return (_load(t, spec) - c.k * y[0] * y[1] / c.T0) / (c.A46 / c.T0 + spec[VISCOSITY])
    if slack:
        return (spec[FLOOR] - c.k * y[0] * y[1]) / c.A46
    return _command(t, spec)


@njit
def _rhs(t, y, spec, c, slack, pinned, dy, aux):
    """dy/dt as ``system.rhs``; aux = (v_a, theta_dot, F, G, free x_dot, 1 if D is at its bound). Returns
    1 if D was clipped."""
    v = _velocity(t, y, spec, c, slack)
    r = derivatives(max(y[1], 0.0), y[0], v, c)
    dy[0] = r.N_dot
    dy[1] = 0.0 if pinned else r.x_dot
    dy[2] = 0.0
    dy[3] = 0.0
    if spec[KIND] == KIND_LOAD:
        if spec[MASS] > 0.0:
            net = _load(t, spec) - (c.k * y[0] * y[1] + c.A46 * v) / c.T0 - spec[VISCOSITY] * v
            dy[3] = net / spec[MASS]
    elif slack:
        dy[2] = v - _command(t, spec)
    dy[4] = v
    aux[0] = v
    aux[1] = r.theta_dot
    aux[2] = r.F
    aux[3] = r.G
    aux[4] = r.x_dot
    aux[5] = 1.0 if r.clipped else 0.0
    return 1 if r.clipped else 0


@njit
def _events(t, y, aux, spec, c, slack, pinned):
    """(pin event, second event); each triggers on a downward crossing of zero.

    Pin: x_bar reaching 0, or (pinned) x_dot turning positive. Second: under length control the
    tension reaching the floor during a commanded shortening, or (slack) the slack taken up;
    under load control minus the runaway test of ``run._overloaded``."""
    g_pin = -aux[4] if pinned else y[1]
    if spec[KIND] == KIND_LOAD:
        g2 = -min(aux[0] - spec[RUNAWAY], y[1] - c.x_peak * c.x_scale)
    elif slack:
        g2 = y[2]
    else:
        cmd = _command(t, spec)
        g2 = c.k * y[0] * y[1] + c.A46 * cmd - spec[FLOOR] if cmd < 0.0 else 1.0
    return g_pin, g2


@njit
def _starts_slack(spec, slack, g):
    """Under length control, is the fibre slack from this instant on? It is when a shortening
    command begins (a ramp or trace piece, or a restart) with the tension it would give already at
    or below the floor: no downward crossing of the floor is left to detect."""
    return spec[KIND] != KIND_LOAD and not slack and g[1] <= 0.0


@njit
def _taut_at_start(spec, slack, y, dy):
    """Is a fibre that enters this segment slack already taut? It is when its slack is 0 (or below, by
    rounding) and would shrink further (dy[2] = v_a - command <= 0): the take-up event needs a value
    above 0 to cross from."""
    return spec[KIND] != KIND_LOAD and slack and y[2] <= 0.0 and dy[2] <= 0.0


@njit
def _crossed(ga, gb):
    """Which event (0, 1) crosses between event values ga and gb (pin first), or -1."""
    if ga[0] > 0.0 and gb[0] <= 0.0:
        return 0
    if ga[1] > 0.0 and gb[1] <= 0.0:
        return 1
    return -1


@njit
def _time_dependent(t, spec, t_stop):
    """Does the right-hand side depend on t explicitly (quintic command, load ramp)?"""
    if spec[KIND] == KIND_QUINTIC:
        return True
    return spec[KIND] == KIND_LOAD and spec[LOAD_RAMP] > 0.0 and t < t_stop


@njit
def _kinks(c, pinned):
    """The x_bar [nm] of the steady curve's kinks: x_bar_0, the x_bar of A66 and the highest steady x_bar,
    where theta' (hence D and dx_bar/dt) jumps, and 0, where v* stops (NaN, no kink, while x_bar is pinned)."""
    a = c.x_scale
    return c.x_0 * a, c.x_a66 * a, c.x_peak * a, math.nan if pinned else 0.0


@njit
def _kink_side(x, x_dot, step, c, pinned):
    """+1 or -1: the side of x_bar on which to take the Jacobian's difference in x_bar, so that it does not
    straddle a kink of the steady curve: away from a kink just above, or, within one step of a kink, the
    side x_bar is moving to (theta', hence D and dx_bar/dt, differs on each side)."""
    for k in _kinks(c, pinned):
        if abs(x - k) <= step:
            return -1.0 if x_dot < 0.0 else 1.0
        if x < k <= x + step:
            return -1.0
    return 1.0


@njit
def _crosses_kink(x_a, x_b, c, pinned):
    """Does x_bar pass a kink of the steady curve strictly between x_a and x_b? (A step that starts or
    ends on a kink does not cross it.)"""
    for k in _kinks(c, pinned):
        if (x_a - k) * (x_b - k) < 0.0:
            return True
    return False


@njit
def _growth(err, err_old, order, after_reject):
    """Step-size factor after an accepted step: PI control (Gustafsson; beta = 0.04 as in Hairer's
    dopri5), within [0.2, 5], and no growth right after a rejection."""
    factor = 0.9 * max(err, 1e-10) ** (-(1.0 / order - 0.75 * PI_BETA)) * err_old ** PI_BETA
    factor = min(5.0, max(0.2, factor))
    return min(factor, 1.0) if after_reject else factor


@njit
def _copy(src, dst):
    """dst[:] = src for the 5-vectors (an explicit loop: numba's slice assignment costs ~0.15 us)."""
    for j in range(src.size):
        dst[j] = src[j]


@njit
def _norm(y, y_new, e, rtol, atol):
    total = 0.0
    for j in range(5):
        scale = atol + rtol * max(abs(y[j]), abs(y_new[j]))
        total += (e[j] / scale) ** 2
    return math.sqrt(total / 5.0)


# --- Dormand-Prince ---------------------------------------------------------------------------

@njit
def _dp_step(t, y, h, spec, c, slack, pinned, K, y_new, y6, aux):
    """One DP step from (t, y) with K[0] = f(t, y) (FSAL). Fills K[1:], y_new, the stage-6
    argument y6 and aux at y_new. Returns the number of clipped evaluations."""
    clipped = 0
    for i in range(1, 7):
        for j in range(5):
            acc = y[j]
            for m in range(i):
                acc += h * _A[i, m] * K[m, j]
            y_new[j] = acc
        if i == 5:
            _copy(y_new, y6)
        clipped += _rhs(t + _C[i] * h, y_new, spec, c, slack, pinned, K[i], aux)
    return clipped


@njit
def _dp_error(y, y_new, h, K, rtol, atol, e):
    for j in range(5):
        acc = 0.0
        for i in range(7):
            acc += _E[i] * K[i, j]
        e[j] = h * acc
    return _norm(y, y_new, e, rtol, atol)


@njit
def _dp_dense(y, h, K, s, out, b):
    """The quartic dense output at t + s h; b is a work array of 7."""
    for k in range(7):
        b[k] = s * (_P[k, 0] + s * (_P[k, 1] + s * (_P[k, 2] + s * _P[k, 3])))
    for j in range(5):
        acc = 0.0
        for k in range(7):
            acc += K[k, j] * b[k]
        out[j] = y[j] + h * acc


@njit
def _dp_stiffness(h, K, y_new, y6):
    """h |lambda| estimated from the last two stages (both at t + h), as in Hairer's dopri5."""
    num = 0.0
    den = 0.0
    for j in range(5):
        num += (K[6, j] - K[5, j]) ** 2
        den += (y_new[j] - y6[j]) ** 2
    return h * math.sqrt(num / den) if den > 0.0 else 0.0


# --- Rosenbrock ------------------------------------------------------------------------------------

@njit
def _jacobian(t, y, f0, spec, c, slack, pinned, t_stop, J, ft, tmp, fj, aux):
    """Finite-difference Jacobian columns of the active states and the time derivative.
    Returns the number of evaluations."""
    n = 0
    massive = spec[KIND] == KIND_LOAD and spec[MASS] > 0.0
    for a in range(3):
        j = _ACTIVE[a]
        if j == 3 and not massive:
            for i in range(5):
                J[i, j] = 0.0
            continue
        _copy(y, tmp)
        step = FD_REL * max(abs(y[j]), 1.0)
        if j == 1:
            step *= _kink_side(y[1], f0[1], step, c, pinned)
        tmp[j] = y[j] + step
        d = tmp[j] - y[j]  # the increment actually represented
        _rhs(t, tmp, spec, c, slack, pinned, fj, aux)
        n += 1
        for i in range(5):
            J[i, j] = (fj[i] - f0[i]) / d
    if _time_dependent(t, spec, t_stop):
        # Central difference over a millionth of the profile's own time scale; divided by the
        # increment actually represented (t can be hundreds of ms, the profile 0.01 ms).
        scale = spec[DURATION] if spec[KIND] == KIND_QUINTIC else spec[LOAD_RAMP]
        t_plus = t + FD_TIME * scale
        t_minus = t - FD_TIME * scale
        _rhs(t_plus, y, spec, c, slack, pinned, fj, aux)
        _rhs(t_minus, y, spec, c, slack, pinned, tmp, aux)
        n += 2
        for i in range(5):
            ft[i] = (fj[i] - tmp[i]) / (t_plus - t_minus)
    else:
        for i in range(5):
            ft[i] = 0.0
    return n


@njit
def _lu3(M, piv):
    """In-place LU with partial pivoting of a 3 x 3 matrix. False if singular."""
    for k in range(3):
        p = k
        for i in range(k + 1, 3):
            if abs(M[i, k]) > abs(M[p, k]):
                p = i
        piv[k] = p
        if not (abs(M[p, k]) > 0.0):
            return False
        if p != k:
            for j in range(3):
                M[k, j], M[p, j] = M[p, j], M[k, j]
        for i in range(k + 1, 3):
            M[i, k] /= M[k, k]
            for j in range(k + 1, 3):
                M[i, j] -= M[i, k] * M[k, j]
    return True


@njit
def _solve3(M, piv, b):
    for k in range(3):
        p = piv[k]
        if p != k:
            b[k], b[p] = b[p], b[k]
    for i in range(1, 3):
        for j in range(i):
            b[i] -= M[i, j] * b[j]
    for i in range(2, -1, -1):
        for j in range(i + 1, 3):
            b[i] -= M[i, j] * b[j]
        b[i] /= M[i, i]


@njit
def _ros_step(t, y, h, spec, c, slack, pinned, J, ft, f0, U, y_new, tmp, fs, aux, M, piv, rhs3, rhs5):
    """One Rosenbrock step; U[-1] is the error estimate. Returns (clipped evaluations, evaluations, ok).
    rhs3 and rhs5 are work arrays."""
    hg = h * _RGAMMA
    for a in range(3):
        for b in range(3):
            M[a, b] = -J[_ACTIVE[a], _ACTIVE[b]]
        M[a, a] += 1.0 / hg
    if not _lu3(M, piv):
        return 0, 0, False
    clipped = 0
    nfev = 0
    for s in range(_RSTAGES):
        for i in range(5):
            acc = y[i]
            for j in range(s):
                acc += _RA[s, j] * U[j, i]
            tmp[i] = acc
        if s == 0:
            _copy(f0, fs)
        else:
            clipped += _rhs(t + _RALPHA[s] * h, tmp, spec, c, slack, pinned, fs, aux)
            nfev += 1
        for i in range(5):
            acc = fs[i] + h * _RGAM[s] * ft[i]
            for j in range(s):
                acc += _RC[s, j] / h * U[j, i]
            rhs5[i] = acc
        for a in range(3):
            rhs3[a] = rhs5[_ACTIVE[a]]
        _solve3(M, piv, rhs3)
        for a in range(3):
            U[s, _ACTIVE[a]] = rhs3[a]
        for i in (2, 4):
            U[s, i] = hg * (rhs5[i] + J[i, 0] * rhs3[0] + J[i, 1] * rhs3[1] + J[i, 3] * rhs3[2])
    for i in range(5):
        y_new[i] = tmp[i] + U[_RSTAGES - 1, i]  # stiffly accurate: the last stage's argument plus its increment
    return clipped, nfev, True


@njit
def _ros_dense_prepare(U, Dd):
    for r in range(3):
        for i in range(5):
            acc = 0.0
            for j in range(_RSTAGES):
                acc += _RH[r, j] * U[j, i]
            Dd[r, i] = acc


@njit
def _ros_dense(y, y_new, Dd, s, out):
    for i in range(5):
        out[i] = (1.0 - s) * y[i] + s * (y_new[i] + (1.0 - s) * (Dd[0, i] + s * (Dd[1, i] + s * Dd[2, i])))


@njit
def _spectral_radius(J, B, B2):
    """Estimate of the spectral radius of the active block: ||B^8||^(1/8) (Gelfand), which for
    these small non-normal matrices is much closer to it than ||B||. B, B2: 3 x 3 work arrays."""
    for a in range(3):
        for b in range(3):
            B[a, b] = J[_ACTIVE[a], _ACTIVE[b]]
    for _ in range(3):
        for a in range(3):
            for b in range(3):
                B2[a, b] = B[a, 0] * B[0, b] + B[a, 1] * B[1, b] + B[a, 2] * B[2, b]
        for a in range(3):
            for b in range(3):
                B[a, b] = B2[a, b]
    best = 0.0
    for a in range(3):
        best = max(best, abs(B[a, 0]) + abs(B[a, 1]) + abs(B[a, 2]))
    return best ** 0.125


# --- output buffers -----------------------------------------------------------------------------

@njit
def _grow(B):
    out = np.empty((ROWS, 2 * B.shape[1]))
    for i in range(ROWS):  # explicit loops: numba takes seconds to compile a 2-d slice assignment
        for j in range(B.shape[1]):
            out[i, j] = B[i, j]
    return out


@njit
def _record(B, n, t, y, aux, slack, spec, c):
    """Sample n (column n of B; the caller grows B when it is full)."""
    B[ROW_T, n] = t
    for j in range(5):
        B[ROW_N_S + j, n] = y[j]
    B[ROW_SLACK, n] = 1.0 if slack else 0.0
    B[ROW_VELOCITY, n] = aux[0]
    B[ROW_TENSION, n] = spec[FLOOR] if slack else c.k * y[0] * y[1] + c.A46 * aux[0]
    B[ROW_THETA_DOT, n] = aux[1]
    B[ROW_F, n] = aux[2]
    B[ROW_G, n] = aux[3]
    B[ROW_SEGMENT, n] = spec[STEP_INDEX]
    B[ROW_D_BOUND, n] = aux[5]


# --- the integrator -------------------------------------------------------------------------------

@njit_cached
def integrate(spec, y0, c, rtol, atol, sample_dt, slack0, pinned0, max_steps, method):
    """Integrate one segment. Returns (B, y, info, t_info): the samples (ROWS x n, ROW_* order),
    the final state, counters (I_* indices; I_STATUS is OK or the failure) and the time of a
    failure or runaway. ``method``: AUTO, or DP / ROSENBROCK throughout (for tests)."""
    t, t_end = spec[T_START], spec[T_END]
    t_stop = t_end  # the load ramp's end is a step boundary (the load has a kink there)
    if spec[KIND] == KIND_LOAD and 0.0 < spec[LOAD_RAMP] < t_end - t:
        t_stop = t + spec[LOAD_RAMP]
    info = np.zeros(11, dtype=np.int64)
    y = y0.copy()
    slack, pinned = slack0, pinned0

    K = np.empty((7, 5))
    y_new = np.empty(5)
    y6 = np.empty(5)
    e = np.empty(5)
    ys = np.empty(5)
    dys = np.empty(5)
    aux = np.empty(AUX)
    aux0 = np.empty(AUX)
    aux1 = np.empty(AUX)
    auxs = np.empty(AUX)
    f1 = np.empty(5)
    J = np.zeros((5, 5))
    ft = np.zeros(5)
    U = np.zeros((_RSTAGES, 5))
    Dd = np.zeros((3, 5))
    tmp = np.empty(5)
    fs = np.empty(5)
    M = np.empty((3, 3))
    piv = np.empty(3, dtype=np.int64)
    rhs3 = np.empty(3)
    rhs5 = np.empty(5)
    work7 = np.empty(7)
    B3 = np.empty((3, 3))
    B3b = np.empty((3, 3))

    B = np.empty((ROWS, int(min((t_end - t) / max(sample_dt, 1e-9), 1e6)) + 64))

    nfev = 1
    _rhs(t, y, spec, c, slack, pinned, K[0], aux0)
    if pinned and _events(t, y, aux0, spec, c, slack, pinned)[0] <= 0.0:
        pinned = np.bool_(False)  # x_bar is at 0 but free to rise
        _rhs(t, y, spec, c, slack, pinned, K[0], aux0)
        nfev += 1
    if _taut_at_start(spec, slack, y, K[0]):
        slack = np.bool_(False)  # the slack is exactly taken up here: no crossing of zero is left to detect
        y[2] = 0.0
        _rhs(t, y, spec, c, slack, pinned, K[0], aux0)
        nfev += 1
    g_prev = _events(t, y, aux0, spec, c, slack, pinned)
    entries = 0
    if _starts_slack(spec, slack, g_prev):
        slack = np.bool_(True)
        y[2] = 0.0
        entries = 1
        _rhs(t, y, spec, c, slack, pinned, K[0], aux0)
        nfev += 1
        g_prev = _events(t, y, aux0, spec, c, slack, pinned)
    # Constants passed to compiled functions are wrapped (np.int64, np.bool_): numba compiles the
    # callee once more for every literal argument value.
    n = np.int64(0)
    _record(B, n, t, y, aux0, slack, spec, c)
    n += 1
    if spec[KIND] == KIND_LOAD and g_prev[1] < 0.0:  # overloaded at the start
        info[I_STATUS] = RUNAWAY_STATUS
        return B[:, :n].copy(), y, info, t

    stiff = method == ROSENBROCK  # Rosenbrock (True) or DP (False)
    n_limit = 0  # DP: steps at the stability limit; Rosenbrock: steps at which DP would be cheaper
    n_clear = 0
    jac_fresh = False
    h = min(1e-3, t_end - t)
    err_old = 1e-4  # the previous accepted step's error (PI control)
    after_reject = np.bool_(False)
    steps = events = clipped = stiff_steps = switches = rejected = 0
    while t < t_end - 1e-12:
        if steps >= max_steps:
            info[I_STATUS] = TOO_MANY_STEPS
            break
        t_b = t_stop if t < t_stop - 1e-12 else t_end
        last = h >= t_b - t - 1e-12
        if last:
            h = t_b - t
        if h < 1e-14 * max(1.0, abs(t)):
            info[I_STATUS] = STEP_UNDERFLOW
            break
        steps += 1
        # Rosenbrock in stiff stretches, except across the steady curve's kinks (f jumps there, so
        # the finite-difference Jacobian is meaningless): those steps are DP steps.
        ros = stiff
        if ros:
            if not jac_fresh:
                nfev += _jacobian(t, y, K[0], spec, c, slack, pinned, t_stop, J, ft, tmp, fs, aux)
                jac_fresh = True
            cl, nf, ok = _ros_step(t, y, h, spec, c, slack, pinned, J, ft, K[0], U, y_new, tmp, fs, aux, M, piv, rhs3,
                                   rhs5)
            nfev += nf
            if ok and _crosses_kink(y[1], y_new[1], c, pinned):
                ros = False
            else:
                err = _norm(y, y_new, U[_RSTAGES - 1], rtol, atol) if ok else np.inf
                order = _RORDER
                stiff_steps += 1
        if not ros:
            cl = _dp_step(t, y, h, spec, c, slack, pinned, K, y_new, y6, aux1)
            nfev += 6
            err = _dp_error(y, y_new, h, K, rtol, atol, e)
            order = 5.0
        if not err <= 1.0:  # also rejects a non-finite estimate
            rejected += 1
            h *= max(0.2, 0.9 * err ** (-1.0 / order)) if np.isfinite(err) else 0.2
            after_reject = np.bool_(True)
            continue
        clipped += cl
        if ros:
            _rhs(t + h, y_new, spec, c, slack, pinned, f1, aux1)
            nfev += 1
            _ros_dense_prepare(U, Dd)
        else:
            for j in range(5):
                f1[j] = K[6, j]

        # Samples inside the step, on the dense output, with the events checked at each.
        grid = spec[GRID_DT]
        record_end = True
        if grid > 0.0:
            k_first = math.floor((t - spec[T_START]) / grid + 1e-9) + 1  # first grid point after t
            inside = max(0, math.ceil((t + h - spec[T_START]) / grid - 1e-9) - k_first)  # grid points in (t, t+h)
            n_sub = inside + 1
            record_end = last or abs(spec[T_START] + (k_first + inside) * grid - (t + h)) < 1e-9 * grid
        else:
            k_first = 0
            n_sub = max(1, int(math.ceil(h / sample_dt - 1e-9)))
        which = -1
        s_lo = 0.0
        s_hi = 1.0
        for i in range(1, n_sub + 1):
            if i < n_sub:
                s = (spec[T_START] + (k_first + i - 1) * grid - t) / h if grid > 0.0 else i / n_sub
                if ros:
                    _ros_dense(y, y_new, Dd, s, ys)
                else:
                    _dp_dense(y, h, K, s, ys, work7)
                _rhs(t + s * h, ys, spec, c, slack, pinned, dys, auxs)
                nfev += 1
                g = _events(t + s * h, ys, auxs, spec, c, slack, pinned)
            else:
                s = 1.0
                _copy(y_new, ys)
                _copy(aux1, auxs)
                g = _events(t + h, y_new, aux1, spec, c, slack, pinned)
            which = _crossed(g_prev, g)
            if which >= 0:
                s_hi = s
                break
            if i < n_sub or record_end:
                if n >= B.shape[1]:
                    B = _grow(B)
                _record(B, n, t + s * h if i < n_sub else (t_b if last else t + h), ys, auxs, slack, spec, c)
                n += 1
            s_lo = s
            g_prev = g

        if which < 0:  # no event: accept the whole step
            t = t_b if last else t + h
            _copy(y_new, y)
            for j in range(5):
                K[0, j] = f1[j]
            _copy(aux1, aux0)
            jac_fresh = False
            if ros:
                rho = _spectral_radius(J, B3, B3b)
                h *= _growth(err, err_old, _RORDER, after_reject)
                n_clear = n_clear + 1 if h * rho < DP_RETURN else 0
                if n_clear >= NONSTIFF_RETURN and method == AUTO:
                    stiff = False
                    switches += 1
                    n_limit = n_clear = 0
            elif stiff:  # a DP step at a kink, inside a stiff stretch
                h *= _growth(err, err_old, 5.0, after_reject)
            else:
                if _dp_stiffness(h, K, y_new, y6) > DP_STABILITY:
                    n_limit += 1
                    n_clear = 0
                    if n_limit >= STIFF_DETECT and method == AUTO and spec[KIND] != KIND_QUINTIC:
                        stiff = True
                        switches += 1
                        n_limit = n_clear = 0
                else:
                    n_clear += 1
                    if n_clear >= 6:
                        n_limit = 0
                h *= _growth(err, err_old, 5.0, after_reject)
            err_old = max(err, 1e-4)
            after_reject = np.bool_(False)
            continue

        # An event inside (s_lo, s_hi]: bisect on the dense output, then redo the step to it.
        g_lo = g_prev
        for _ in range(60):
            if (s_hi - s_lo) * h < 1e-12:
                break
            s = 0.5 * (s_lo + s_hi)
            if ros:
                _ros_dense(y, y_new, Dd, s, ys)
            else:
                _dp_dense(y, h, K, s, ys, work7)
            _rhs(t + s * h, ys, spec, c, slack, pinned, dys, auxs)
            nfev += 1
            g = _events(t + s * h, ys, auxs, spec, c, slack, pinned)
            w = _crossed(g_lo, g)
            if w >= 0:
                s_hi = s
                which = w
            else:
                s_lo = s
                g_lo = g
        h_e = s_hi * h
        ok = False
        if ros:
            cl, nf, ok = _ros_step(t, y, h_e, spec, c, slack, pinned, J, ft, K[0], U, y_new, tmp, fs, aux, M, piv, rhs3,
                                   rhs5)
            nfev += nf + 1
            _rhs(t + h_e, y_new, spec, c, slack, pinned, f1, aux1)
        if not ok:
            cl = _dp_step(t, y, h_e, spec, c, slack, pinned, K, y_new, y6, aux1)
            nfev += 6
        clipped += cl
        t = t + h_e
        _copy(y_new, y)
        if n >= B.shape[1]:
            B = _grow(B)
        _record(B, n, t, y, aux1, slack, spec, c)
        n += 1
        events += 1
        if spec[KIND] == KIND_LOAD and which == 1:
            info[I_STATUS] = RUNAWAY_STATUS
            break
        if events > MAX_EVENTS:
            info[I_STATUS] = CHATTER
            break
        if which == 0:
            pinned = not pinned
            if pinned:
                y[1] = 0.0
        else:
            slack = not slack
            y[2] = 0.0
            entries += 1 if slack else 0
        _rhs(t, y, spec, c, slack, pinned, K[0], aux0)
        nfev += 1
        g_prev = _events(t, y, aux0, spec, c, slack, pinned)
        if _starts_slack(spec, slack, g_prev):  # taut again, but the command already pulls below the floor
            slack = np.bool_(True)
            y[2] = 0.0
            entries += 1
            _rhs(t, y, spec, c, slack, pinned, K[0], aux0)
            nfev += 1
            g_prev = _events(t, y, aux0, spec, c, slack, pinned)
        if spec[KIND] == KIND_LOAD and g_prev[1] < 0.0:  # overloaded at the restart
            info[I_STATUS] = RUNAWAY_STATUS
            break
        stiff = method == ROSENBROCK
        jac_fresh = False
        n_limit = n_clear = 0
        h = min(1e-4, t_end - t)
        err_old = 1e-4
        after_reject = np.bool_(False)

    info[I_STEPS] = steps
    info[I_NFEV] = nfev
    info[I_EVENTS] = events
    info[I_CLIPPED] = clipped
    info[I_ENTRIES] = entries
    info[I_STIFF_STEPS] = stiff_steps
    info[I_SLACK] = slack
    info[I_PINNED] = pinned
    info[I_SWITCHES] = switches
    info[I_REJECTED] = rejected
    return B[:, :n].copy(), y, info, t


@njit_cached
def sample_block(T, Y, spec, c, slack, pinned):
    """The samples of an LSODA solution (times T, states Y: 5 x n) in one mode, as integrate's."""
    n = T.size
    B = np.empty((ROWS, n))
    y = np.empty(5)
    dy = np.empty(5)
    aux = np.empty(AUX)
    for i in range(n):
        for j in range(5):
            y[j] = Y[j, i]
        _rhs(T[i], y, spec, c, slack, pinned, dy, aux)
        _record(B, i, T[i], y, aux, slack, spec, c)
    return B
