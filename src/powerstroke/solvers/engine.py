"""The compiled engine (numba), generic over models: one integrator for every segment of every model,
length- or load-controlled, compiled once per model around that model's hooks (``kernels``, the contract in
docs/models.md) and cached on disk per model (``solvers.build``).

* **Methods.** Dormand-Prince 5(4) (FSAL, PI step control) while the segment is not stiff. When
  DP's steps are held by stiffness (Hairer's estimate of h |lambda| from its last two stages
  above DP_STABILITY on STIFF_DETECT steps), the integrator switches to the L-stable,
  stiffly accurate Rosenbrock method Rodas5P (8 stages, order 5(4)) with a finite-difference
  Jacobian of the model's ACTIVE states, and back once DP would be cheaper at the current step.
  No Rosenbrock step is taken across a kink of the model's right-hand side (``crosses_kink``):
  such a step is redone with DP; the Jacobian's difference is taken on the side ``fd_side`` says.
  (In the thesis model the stiff stretches are the slack phases, massless load clamps and light
  apparatus masses; its kinks are those of the steady curve in x_bar.)
* **Samples.** Steps are as long as the tolerances allow; between step ends the solution is
  sampled on the method's dense output (DP's quartic, Rodas5P's own) at least every
  ``sample_dt`` (the segment's ``max_step``), or on the fixed grid of spec[GRID_DT] (control.grid_time), and the events
  are checked at every sample. The model's ``record`` fills each sample's rows.
* **Events** are the model's: each is a downward crossing of zero of one of its functions. The
  crossing is bisected on the dense output and the step is then redone to that time, so the
  state at the event is a full-accuracy step; the model's ``on_event`` then applies it (and may
  stop the segment with a status of its own) and ``restart`` resumes.
* **No reference counting** in the hot inner functions (``_jit.njit_no_refcount``: a step, its samples, the
  dense outputs, the Rosenbrock pieces): numba's atomic increfs of their array arguments were 40% of the
  engine's time. They allocate nothing: a step's samples (``_sample_step``) go into a block grown before it.
* **Failures** are returned as a status (too many steps, step size underflow, events without
  end); the runner raises NumericalError. A non-finite error estimate rejects the step, so a
  non-finite state is never accepted.

A segment is described by a float array (``spec``, solvers/control.py), so that one compiled
function serves every kind of segment.

This file is the template of every model's engine: ``solvers.build`` writes one copy per model with
the MODEL line below naming that model's kernels, so that numba inlines the model into the integrator
and caches each model's machine code apart. Imported as it is, it is the thesis model's engine.
"""

from __future__ import annotations

import math

import numpy as np

from powerstroke._jit import njit, njit_cached, njit_no_refcount
from powerstroke.analysis.readings import extreme_between, interp_at, return_time
from powerstroke.solvers.control import (AMPLITUDE, DURATION, GRID_DT, KIND, KIND_LOAD, KIND_QUINTIC, LOAD_RAMP,
                                         ROW_T, ROW_TENSION, T_END, T_START, grid_position, grid_time)
import powerstroke.models.thesis.kernels as model  # MODEL (solvers.build replaces this line per model)
from powerstroke.solvers.hooks import no_light_sample

N = model.N_STATES
ACTIVE = model.ACTIVE  #: the states whose Jacobian columns may be nonzero
NA = ACTIVE.size
PASSIVE = np.array([i for i in range(N) if i not in set(ACTIVE.tolist())], dtype=np.int64)
NP = PASSIVE.size
N_AUX, N_MODE, N_EVENTS, N_COUNTS, ROWS = model.N_AUX, model.N_MODE, model.N_EVENTS, model.N_COUNTS, model.ROWS
light_sample = getattr(model, "light_sample", no_light_sample)  #: optional hook (docs/models.md)

# --- statuses and counters returned by integrate ----------------------------------------------
OK, TOO_MANY_STEPS, STEP_UNDERFLOW, CHATTER = 0, 1, 2, 4  #: a model's own stop statuses are >= 16
I_STATUS, I_STEPS, I_NFEV, I_EVENTS, I_CLIPPED, I_STIFF_STEPS, I_SWITCHES, I_REJECTED = range(8)
AUTO, DP, ROSENBROCK = 0, 1, 2  #: method: switch on stiffness, or one method throughout
MAX_EVENTS = 10000  #: per segment; more means the model switches between regimes without end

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
# Prothero-Robinson-type problems (in the thesis model: v_a slaved to the load through a light mass), where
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

#: DP steps at the stability limit before switching to Rosenbrock (never inside a quintic step:
#: its own time scale, 0.01-5 ms, bounds the steps of either method, and a DP step is cheaper)
STIFF_DETECT = 15
NONSTIFF_RETURN = 10  #: Rosenbrock steps at which DP would be cheaper before switching back
DP_RETURN = 1.5  #: ... that is, h |lambda| below this: a Rodas5P step costs about 2 DP steps
FD_REL = 1.5e-8  #: relative finite-difference increment of the Jacobian (about sqrt(eps))
PI_BETA = 0.04  #: the integral part of the step-size controller
FD_TIME = 6e-6  #: central-difference increment of the time derivative, relative (about eps^(1/3))




# --- small pieces ---------------------------------------------------------------------------------

@njit_no_refcount
def _crossed(ga, gb):
    """The first event whose value crosses zero downward between ga and gb, or -1."""
    for i in range(N_EVENTS):
        if ga[i] > 0.0 and gb[i] <= 0.0:
            return i
    return -1


@njit
def _time_dependent(t, spec, t_stop):
    """Does the right-hand side depend on t explicitly (quintic command, load ramp)?"""
    if spec[KIND] == KIND_QUINTIC:
        return True
    return spec[KIND] == KIND_LOAD and spec[LOAD_RAMP] > 0.0 and t < t_stop


@njit
def _growth(err, err_old, order, after_reject):
    """Step-size factor after an accepted step: PI control (Gustafsson; beta = 0.04 as in Hairer's
    dopri5), within [0.2, 5], and no growth right after a rejection."""
    factor = 0.9 * max(err, 1e-10) ** (-(1.0 / order - 0.75 * PI_BETA)) * err_old ** PI_BETA
    factor = min(5.0, max(0.2, factor))
    return min(factor, 1.0) if after_reject else factor


@njit_no_refcount
def _copy(src, dst):
    """dst[:] = src (an explicit loop: numba's slice assignment costs ~0.15 us)."""
    for j in range(src.size):
        dst[j] = src[j]


@njit_no_refcount
def _norm(y, y_new, e, rtol, atol):
    total = 0.0
    for j in range(N):
        scale = atol + rtol * max(abs(y[j]), abs(y_new[j]))
        total += (e[j] / scale) ** 2
    return math.sqrt(total / float(N))


# --- Dormand-Prince ---------------------------------------------------------------------------

@njit_no_refcount
def _dp_step(t, y, h, spec, c, mode, K, y_new, y6, aux):
    """One DP step from (t, y) with K[0] = f(t, y) (FSAL). Fills K[1:], y_new, the stage-6
    argument y6 and aux at y_new. Returns the number of clipped evaluations."""
    clipped = 0
    for i in range(1, 7):
        for j in range(N):
            acc = y[j]
            for m in range(i):
                acc += h * _A[i, m] * K[m, j]
            y_new[j] = acc
        if i == 5:
            _copy(y_new, y6)
        clipped += model.rhs(t + _C[i] * h, y_new, spec, c, mode, K[i], aux)
    return clipped


@njit_no_refcount
def _dp_error(y, y_new, h, K, rtol, atol, e):
    for j in range(N):
        acc = 0.0
        for i in range(7):
            acc += _E[i] * K[i, j]
        e[j] = h * acc
    return _norm(y, y_new, e, rtol, atol)


@njit_no_refcount
def _dp_dense(y, h, K, s, out, b):
    """The quartic dense output at t + s h; b is a work array of 7."""
    for k in range(7):
        b[k] = s * (_P[k, 0] + s * (_P[k, 1] + s * (_P[k, 2] + s * _P[k, 3])))
    for j in range(N):
        acc = 0.0
        for k in range(7):
            acc += K[k, j] * b[k]
        out[j] = y[j] + h * acc


@njit_no_refcount
def _dp_stiffness(h, K, y_new, y6):
    """h |lambda| estimated from the last two stages (both at t + h), as in Hairer's dopri5."""
    num = 0.0
    den = 0.0
    for j in range(N):
        num += (K[6, j] - K[5, j]) ** 2
        den += (y_new[j] - y6[j]) ** 2
    return h * math.sqrt(num / den) if den > 0.0 else 0.0


# --- Rosenbrock ------------------------------------------------------------------------------------

@njit_no_refcount
def _jacobian(t, y, f0, spec, c, mode, t_stop, J, ft, tmp, fj, aux):
    """Finite-difference Jacobian columns of the active states and the time derivative.
    Returns the number of evaluations."""
    n = 0
    for a in range(NA):
        j = ACTIVE[a]
        if model.skip_column(j, spec, mode):
            for i in range(N):
                J[i, j] = 0.0
            continue
        _copy(y, tmp)
        step = FD_REL * max(abs(y[j]), 1.0)
        step *= model.fd_side(j, y, f0, step, c, mode)
        tmp[j] = y[j] + step
        d = tmp[j] - y[j]  # the increment actually represented
        model.rhs(t, tmp, spec, c, mode, fj, aux)
        n += 1
        for i in range(N):
            J[i, j] = (fj[i] - f0[i]) / d
    if _time_dependent(t, spec, t_stop):
        # Central difference over a millionth of the profile's own time scale; divided by the
        # increment actually represented (t can be hundreds of ms, the profile 0.01 ms).
        scale = spec[DURATION] if spec[KIND] == KIND_QUINTIC else spec[LOAD_RAMP]
        t_plus = t + FD_TIME * scale
        t_minus = t - FD_TIME * scale
        model.rhs(t_plus, y, spec, c, mode, fj, aux)
        model.rhs(t_minus, y, spec, c, mode, tmp, aux)
        n += 2
        for i in range(N):
            ft[i] = (fj[i] - tmp[i]) / (t_plus - t_minus)
    else:
        for i in range(N):
            ft[i] = 0.0
    return n


@njit_no_refcount
def _lu(M, piv):
    """In-place LU with partial pivoting of the NA x NA matrix M. False if singular."""
    for k in range(NA):
        p = k
        for i in range(k + 1, NA):
            if abs(M[i, k]) > abs(M[p, k]):
                p = i
        piv[k] = p
        if not (abs(M[p, k]) > 0.0):
            return False
        if p != k:
            for j in range(NA):
                M[k, j], M[p, j] = M[p, j], M[k, j]
        for i in range(k + 1, NA):
            M[i, k] /= M[k, k]
            for j in range(k + 1, NA):
                M[i, j] -= M[i, k] * M[k, j]
    return True


@njit_no_refcount
def _solve(M, piv, b):
    for k in range(NA):
        p = piv[k]
        if p != k:
            b[k], b[p] = b[p], b[k]
    for i in range(1, NA):
        for j in range(i):
            b[i] -= M[i, j] * b[j]
    for i in range(NA - 1, -1, -1):
        for j in range(i + 1, NA):
            b[i] -= M[i, j] * b[j]
        b[i] /= M[i, i]


@njit_no_refcount
def _ros_step(t, y, h, spec, c, mode, J, ft, f0, U, y_new, tmp, fs, aux, M, piv, rhs_a, rhs_n):
    """One Rosenbrock step; U[-1] is the error estimate. Returns (clipped evaluations, evaluations, ok).
    rhs_a (NA) and rhs_n (N) are work arrays. The passive states (outputs of the dynamics) follow the
    active ones: their rows of the linear system are solved by substitution."""
    hg = h * _RGAMMA
    for a in range(NA):
        for b in range(NA):
            M[a, b] = -J[ACTIVE[a], ACTIVE[b]]
        M[a, a] += 1.0 / hg
    if not _lu(M, piv):
        return 0, 0, False
    clipped = 0
    nfev = 0
    for s in range(_RSTAGES):
        for i in range(N):
            acc = y[i]
            for j in range(s):
                acc += _RA[s, j] * U[j, i]
            tmp[i] = acc
        if s == 0:
            _copy(f0, fs)
        else:
            clipped += model.rhs(t + _RALPHA[s] * h, tmp, spec, c, mode, fs, aux)
            nfev += 1
        for i in range(N):
            acc = fs[i] + h * _RGAM[s] * ft[i]
            for j in range(s):
                acc += _RC[s, j] / h * U[j, i]
            rhs_n[i] = acc
        for a in range(NA):
            rhs_a[a] = rhs_n[ACTIVE[a]]
        _solve(M, piv, rhs_a)
        for a in range(NA):
            U[s, ACTIVE[a]] = rhs_a[a]
        for p in range(NP):
            i = PASSIVE[p]
            acc = rhs_n[i]
            for a in range(NA):
                acc += J[i, ACTIVE[a]] * rhs_a[a]
            U[s, i] = hg * acc
    for i in range(N):
        y_new[i] = tmp[i] + U[_RSTAGES - 1, i]  # stiffly accurate: the last stage's argument plus its increment
    return clipped, nfev, True


@njit_no_refcount
def _ros_dense_prepare(U, Dd):
    for r in range(3):
        for i in range(N):
            acc = 0.0
            for j in range(_RSTAGES):
                acc += _RH[r, j] * U[j, i]
            Dd[r, i] = acc


@njit_no_refcount
def _ros_dense(y, y_new, Dd, s, out):
    for i in range(N):
        out[i] = (1.0 - s) * y[i] + s * (y_new[i] + (1.0 - s) * (Dd[0, i] + s * (Dd[1, i] + s * Dd[2, i])))


@njit_no_refcount
def _spectral_radius(J, B, B2):
    """Estimate of the spectral radius of the active block: ||B^8||^(1/8) (Gelfand), which for
    small non-normal matrices is much closer to it than ||B||. B, B2: NA x NA work arrays."""
    for a in range(NA):
        for b in range(NA):
            B[a, b] = J[ACTIVE[a], ACTIVE[b]]
    for _ in range(3):
        for a in range(NA):
            for b in range(NA):
                acc = 0.0
                for k in range(NA):
                    acc += B[a, k] * B[k, b]
                B2[a, b] = acc
        for a in range(NA):
            for b in range(NA):
                B[a, b] = B2[a, b]
    best = 0.0
    for a in range(NA):
        acc = 0.0
        for b in range(NA):
            acc += abs(B[a, b])
        best = max(best, acc)
    return best ** 0.125


# --- output buffers -----------------------------------------------------------------------------

@njit
def _widened(A, used, columns):
    """A new array of A's rows and ``columns`` columns, with A's first ``used`` columns copied: how a sample block
    (integrate) and the batch's kept rows (_keep, integrate_runs) grow."""
    out = np.empty((A.shape[0], columns))
    for i in range(A.shape[0]):  # explicit loops: numba takes seconds to compile a 2-d slice assignment
        for j in range(used):
            out[i, j] = A[i, j]
    return out


# --- the integrator -------------------------------------------------------------------------------

@njit_no_refcount
def _sample_step(t, h, t_b, last, y, y_new, K, Dd, ros, spec, c, mode, k_first, n_sub, record_end, light, B, n, ys,
                 dys, auxs, aux1, g_prev, g, work7):
    """The samples of an accepted step from (t, y) to (t + h, y_new), on the dense output (the fixed grid's
    points k_first.. or n_sub - 1 evenly spaced, then the step's end if record_end), with the events checked at
    each; B has room for n_sub more. Returns (n, the first event crossed or -1, the last s without it, the s
    with it, evaluations). g_prev holds the events' values at the last sample without a crossing (at the
    step's end if none), g at the crossing."""
    which = -1
    s_lo = 0.0
    s_hi = 1.0
    nfev = 0
    grid = spec[GRID_DT]
    for i in range(1, n_sub + 1):
        if i < n_sub:
            s = (grid_time(k_first + i - 1, spec) - t) / h if grid > 0.0 else i / n_sub
            if ros:
                _ros_dense(y, y_new, Dd, s, ys)
            else:
                _dp_dense(y, h, K, s, ys, work7)
            if not (light and light_sample(t + s * h, ys, spec, c, mode, auxs)):
                model.rhs(t + s * h, ys, spec, c, mode, dys, auxs)
                nfev += 1
            model.events(t + s * h, ys, auxs, spec, c, mode, g)
        else:
            s = 1.0
            _copy(y_new, ys)
            _copy(aux1, auxs)
            model.events(t + h, y_new, aux1, spec, c, mode, g)
        which = _crossed(g_prev, g)
        if which >= 0:
            s_hi = s
            break
        if i < n_sub or record_end:
            model.record(B, n, t + s * h if i < n_sub else (t_b if last else t + h), ys, auxs, spec, c, mode)
            n += 1
        s_lo = s
        _copy(g, g_prev)
    return n, which, s_lo, s_hi, nfev


@njit_cached
def integrate(spec, y0, mode0, c, rtol, atol, sample_dt, max_steps, method, light):
    """Integrate one segment. Returns (B, y, mode, info, counts, t_info): the samples (ROWS x n, the
    model's rows), the final state and mode flags, counters (I_* indices; I_STATUS is OK, a failure or
    the model's own stop status), the model's own counters and the time of a failure or stop.
    ``method``: AUTO, or DP / ROSENBROCK throughout (for tests). ``light``: at the samples inside a step,
    let the model's light_sample stand in for its right-hand side where it can (simulate_many, which keeps
    only the rows light_sample keeps right); the steps, the events and every step end are as without it."""
    t, t_end = spec[T_START], spec[T_END]
    t_stop = t_end  # the load ramp's end is a step boundary (the load has a kink there)
    if spec[KIND] == KIND_LOAD and 0.0 < spec[LOAD_RAMP] < t_end - t:
        t_stop = t + spec[LOAD_RAMP]
    info = np.zeros(8, dtype=np.int64)
    counts = np.zeros(max(N_COUNTS, 1), dtype=np.int64)
    y = y0.copy()
    mode = mode0.copy()

    K = np.empty((7, N))
    y_new = np.empty(N)
    y6 = np.empty(N)
    e = np.empty(N)
    ys = np.empty(N)
    dys = np.empty(N)
    aux = np.empty(max(N_AUX, 1))
    aux0 = np.empty(max(N_AUX, 1))
    aux1 = np.empty(max(N_AUX, 1))
    auxs = np.empty(max(N_AUX, 1))
    g_prev = np.empty(max(N_EVENTS, 1))
    g = np.empty(max(N_EVENTS, 1))
    g_lo = np.empty(max(N_EVENTS, 1))
    f1 = np.empty(N)
    J = np.zeros((N, N))
    ft = np.zeros(N)
    U = np.zeros((_RSTAGES, N))
    Dd = np.zeros((3, N))
    tmp = np.empty(N)
    fs = np.empty(N)
    M = np.empty((NA, NA))
    piv = np.empty(NA, dtype=np.int64)
    rhs_a = np.empty(NA)
    rhs_n = np.empty(N)
    work7 = np.empty(7)
    BA = np.empty((NA, NA))
    BAb = np.empty((NA, NA))

    # room for the samples (the grid's points, or one per sample_dt) and the steps' ends, with a quarter to
    # spare: a block that grows is copied (_widened), and the steps' ends alone made the 0.5 s tetanus's grow
    samples = grid_position(t_end, spec) if spec[GRID_DT] > 0.0 else (t_end - t) / max(sample_dt, 1e-9)
    B = np.empty((ROWS, int(min(1.25 * samples, 1e6)) + 64))

    status, nfev = model.start(t, y, spec, c, mode, counts, K[0], aux0, g_prev)
    # Constants passed to compiled functions are wrapped (np.int64, np.bool_): numba compiles the
    # callee once more for every literal argument value.
    n = np.int64(0)
    model.record(B, n, t, y, aux0, spec, c, mode)
    n += 1
    if status != OK:  # the model stops at the start (e.g. an overloaded fibre)
        info[I_STATUS] = status
        info[I_NFEV] = nfev
        return B[:, :n].copy(), y, mode, info, counts, t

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
        # Rosenbrock in stiff stretches, except across the model's kinks (f jumps there, so the
        # finite-difference Jacobian is meaningless): those steps are DP steps.
        ros = stiff
        if ros:
            if not jac_fresh:
                nfev += _jacobian(t, y, K[0], spec, c, mode, t_stop, J, ft, tmp, fs, aux)
                jac_fresh = True
            cl, nf, ok = _ros_step(t, y, h, spec, c, mode, J, ft, K[0], U, y_new, tmp, fs, aux, M, piv, rhs_a, rhs_n)
            nfev += nf
            if ok and model.crosses_kink(y, y_new, c, mode):
                ros = False
            else:
                err = _norm(y, y_new, U[_RSTAGES - 1], rtol, atol) if ok else np.inf
                order = _RORDER
                stiff_steps += 1
        if not ros:
            cl = _dp_step(t, y, h, spec, c, mode, K, y_new, y6, aux1)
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
            model.rhs(t + h, y_new, spec, c, mode, f1, aux1)
            nfev += 1
            _ros_dense_prepare(U, Dd)
        else:
            for j in range(N):
                f1[j] = K[6, j]

        # Samples inside the step, on the dense output, with the events checked at each.
        grid = spec[GRID_DT]
        record_end = True
        if grid > 0.0:
            k_first = math.floor(grid_position(t, spec) + 1e-9) + 1  # first grid point after t
            inside = max(0, math.ceil(grid_position(t + h, spec) - 1e-9) - k_first)  # grid points in (t, t+h)
            n_sub = inside + 1
            record_end = last or abs(grid_time(k_first + inside, spec) - (t + h)) < 1e-9 * grid
        else:
            k_first = 0
            n_sub = max(1, int(math.ceil(h / sample_dt - 1e-9)))
        while n + n_sub > B.shape[1]:  # room for every sample of the step: _sample_step allocates nothing
            B = _widened(B, n, 2 * B.shape[1])
        n, which, s_lo, s_hi, nf = _sample_step(t, h, t_b, last, y, y_new, K, Dd, ros, spec, c, mode, k_first, n_sub,
                                                record_end, light, B, n, ys, dys, auxs, aux1, g_prev, g, work7)
        nfev += nf

        if which < 0:  # no event: accept the whole step
            t = t_b if last else t + h
            _copy(y_new, y)
            for j in range(N):
                K[0, j] = f1[j]
            _copy(aux1, aux0)
            jac_fresh = False
            if ros:
                rho = _spectral_radius(J, BA, BAb)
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
        _copy(g_prev, g_lo)
        for _ in range(60):
            if (s_hi - s_lo) * h < 1e-12:
                break
            s = 0.5 * (s_lo + s_hi)
            if ros:
                _ros_dense(y, y_new, Dd, s, ys)
            else:
                _dp_dense(y, h, K, s, ys, work7)
            model.rhs(t + s * h, ys, spec, c, mode, dys, auxs)
            nfev += 1
            model.events(t + s * h, ys, auxs, spec, c, mode, g)
            w = _crossed(g_lo, g)
            if w >= 0:
                s_hi = s
                which = w
            else:
                s_lo = s
                g_lo, g = g, g_lo
        h_e = s_hi * h
        ok = False
        if ros:
            cl, nf, ok = _ros_step(t, y, h_e, spec, c, mode, J, ft, K[0], U, y_new, tmp, fs, aux, M, piv, rhs_a,
                                   rhs_n)
            nfev += nf + 1
            model.rhs(t + h_e, y_new, spec, c, mode, f1, aux1)
        if not ok:
            cl = _dp_step(t, y, h_e, spec, c, mode, K, y_new, y6, aux1)
            nfev += 6
        clipped += cl
        t = t + h_e
        _copy(y_new, y)
        if n >= B.shape[1]:
            B = _widened(B, n, 2 * B.shape[1])
        model.record(B, n, t, y, aux1, spec, c, mode)
        n += 1
        events += 1
        status = model.on_event(which, t, y, spec, c, mode, counts)
        if status != OK:
            info[I_STATUS] = status
            break
        if events > MAX_EVENTS:
            info[I_STATUS] = CHATTER
            break
        status, nf = model.restart(t, y, spec, c, mode, counts, K[0], aux0, g_prev)
        nfev += nf
        if status != OK:
            info[I_STATUS] = status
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
    info[I_STIFF_STEPS] = stiff_steps
    info[I_SWITCHES] = switches
    info[I_REJECTED] = rejected
    return B[:, :n].copy(), y, mode, info, counts, t


# --- the model's equations for an outside solver (scipy's, in the runner's reference path) -------------

@njit_cached
def sample_block(T, Y, spec, c, mode):
    """The samples of an outside solver's solution (times T, states Y: N x n) in one mode, as integrate's."""
    n = T.size
    B = np.empty((ROWS, n))
    y = np.empty(N)
    dy = np.empty(N)
    aux = np.empty(max(N_AUX, 1))
    for i in range(n):
        for j in range(N):
            y[j] = Y[j, i]
        model.rhs(T[i], y, spec, c, mode, dy, aux)
        model.record(B, i, T[i], y, aux, spec, c, mode)
    return B


@njit_cached
def derivative(t, y, spec, c, mode):
    """(dy/dt, the event values) at (t, y): the model's right-hand side and events, for an outside solver."""
    dy = np.empty(N)
    aux = np.empty(max(N_AUX, 1))
    g = np.empty(max(N_EVENTS, 1))
    model.rhs(t, y, spec, c, mode, dy, aux)
    model.events(t, y, aux, spec, c, mode, g)
    return dy, g


@njit_cached
def apply_event(which, t, y, spec, c, mode):
    """The model's on_event then restart at (t, y), for an outside solver: (status, y, mode, g)."""
    y = y.copy()
    mode = mode.copy()
    counts = np.zeros(max(N_COUNTS, 1), dtype=np.int64)
    f0 = np.empty(N)
    aux0 = np.empty(max(N_AUX, 1))
    g = np.empty(max(N_EVENTS, 1))
    status = model.on_event(which, t, y, spec, c, mode, counts)
    if status == OK:
        status, _ = model.restart(t, y, spec, c, mode, counts, f0, aux0, g)
    return status, y, mode, g, counts


@njit_cached
def start_state(t, y, spec, c, mode):
    """The model's start at (t, y), for an outside solver: (status, y, mode, g, counts)."""
    y = y.copy()
    mode = mode.copy()
    counts = np.zeros(max(N_COUNTS, 1), dtype=np.int64)
    f0 = np.empty(N)
    aux0 = np.empty(max(N_AUX, 1))
    g = np.empty(max(N_EVENTS, 1))
    status, _ = model.start(t, y, spec, c, mode, counts, f0, aux0, g)
    return status, y, mode, g, counts


# --- many runs in one call (simulation.batch) -------------------------------------------------------

NONFINITE = 8  #: a batch run whose samples or end state are not finite (the runner raises NumericalError)
#: the columns of integrate_runs's per-step readings: the tension just before the step [pN], T1 and T2 [pN],
#: the time T2 is read at [ms] (NaN: never); per run: the largest and smallest tension [pN] and the largest
#: value of the refusal row
B_BEFORE, B_T1, B_T2, B_T_T2 = range(4)
R_MAX, R_MIN, R_REFUSAL_MAX = range(3)


@njit
def _keep(S, n, B, rows):
    """Append to S (len(rows) x capacity, first n filled) B's samples later than S's last, as the runner keeps
    one sample per time; returns (S, n). S grows once, before the copy: rebound inside the copy's loop it made
    numba count references at every sample (4% of a batch's time)."""
    if n + B.shape[1] > S.shape[1]:
        S = _widened(S, n, max(2 * S.shape[1], n + B.shape[1]))
    return S, _append_later(S, n, B, rows)


@njit_no_refcount
def _append_later(S, n, B, rows):
    """_keep's copy into an S with room for all of B: returns the new n."""
    for j in range(B.shape[1]):
        if n > 0 and not B[ROW_T, j] > S[0, n - 1]:
            continue
        for i in range(rows.size):
            S[i, n] = B[rows[i], j]
        n += 1
    return n


@njit
def _kept_rows(read_row, refusal_row):
    """The rows a batch keeps of every sample: time, tension, the T2 reading's and the refusal's (ROW_T for one < 0)."""
    return np.array([ROW_T, ROW_TENSION, max(read_row, ROW_T), max(refusal_row, ROW_T)], dtype=np.int64)


@njit
def _integrate_kept(specs, first, stop, y, mode, c, rtol, atol, sample_dts, max_steps, method, rows, S, n):
    """Segments specs[first:stop] from (y, mode), each integrated as the runner integrates it (with light samples)
    and its samples appended to the kept rows S[:, :n] (_keep): (S, n, y, mode, OK or the first failure, its time,
    the last segment's block)."""
    B = np.empty((ROWS, 0))
    for k in range(first, stop):
        B, y, mode, info, counts, t_info = integrate(specs[k], y, mode, c, rtol, atol, sample_dts[k], max_steps,
                                                     method, np.bool_(True))
        S, n = _keep(S, n, B, rows)
        if info[I_STATUS] != OK:
            return S, n, y, mode, info[I_STATUS], t_info, B
    return S, n, y, mode, np.int64(OK), 0.0, B


@njit_cached
def integrate_start(specs, y0, mode0, c, rtol, atol, sample_dts, max_steps, method, read_row, refusal_row):
    """The segments specs[0], specs[1], ... from (y0, mode0), integrated and kept as integrate_runs integrates and
    keeps a run's: (S, n, y, mode, status, t_status), S[:, :n] the kept rows (_kept_rows), the state and mode at
    the end, OK or the first failure and its time. The start that the runs of a batch share (simulation.batch),
    integrated once."""
    S, n, y, mode, status, t_status, _ = _integrate_kept(specs, 0, specs.shape[0], y0.copy(), mode0.copy(), c, rtol,
                                                         atol, sample_dts, max_steps, method,
                                                         _kept_rows(read_row, refusal_row), np.empty((4, 1024)), 0)
    return S, n, y, mode, status, t_status


@njit_cached
def integrate_runs(first, last, specs, seg_of_run, y0s, modes0, consts, const_of, rtol, atol, sample_dts,
                   max_steps, method, step_seg, step_of_run, t1_margin, read_row, refs, tol, after_ms, refusal_row,
                   step_out, run_out, last_sample, status, t_status, S0s, n0s):
    """Runs first..last-1 of a batch, each a sequence of segments (run r's are specs[seg_of_run[r]:
    seg_of_run[r + 1]], started from y0s[r], modes0[r] with constants consts[const_of[r]]) integrated as
    ``integrate`` does for the runner (with ``method``, the runner's for the model), and read as analysis.transients reads them (analysis.readings): for each
    length step k of run r (step_of_run[r]..step_of_run[r + 1] - 1; step_seg[k] the index in specs of its
    ramp, the recovery follows) the columns B_* of step_out[k]. T1 is the extreme over the ramp and ``t1_margin``
    of its duration after it; T2 where row ``read_row`` first returns within ``tol`` of refs[r] after the
    ramp, or (read_row < 0) ``after_ms`` after it. Fills run_out[r] (R_*; the refusal row's maximum NaN if
    refusal_row < 0), last_sample[r] (the run's last sample, every row), status[r] (OK, a failure, the model's
    own stop or NONFINITE) and t_status[r]. Writes only rows of its own runs: callers run disjoint ranges side
    by side (compiled without the GIL). S0s[const_of[r]][:, :n0s[const_of[r]]]: the kept rows (time, tension, the
    reading's and the refusal's rows) of segments integrated before y0s[r], shared by the runs of those constants
    (simulation.batch integrates a common start once), or n0s 0."""
    rows = _kept_rows(read_row, refusal_row)
    for r in range(first, last):
        n = n0s[const_of[r]]
        S = _widened(S0s[const_of[r]], n, max(1024, 2 * n))
        S, n, y, mode, status[r], t_info, B = _integrate_kept(specs, seg_of_run[r], seg_of_run[r + 1], y0s[r].copy(),
                                                              modes0[r].copy(), consts[const_of[r]], rtol, atol,
                                                              sample_dts, max_steps, method, rows, S, n)
        if status[r] != OK:
            t_status[r] = t_info
        if B.shape[1]:  # the last segment's last sample, or the failed one's
            for i in range(ROWS):
                last_sample[r, i] = B[i, B.shape[1] - 1]
        finite = True
        for j in range(N):
            finite = finite and np.isfinite(y[j])
        for m in range(n):
            finite = finite and np.isfinite(S[1, m]) and np.isfinite(S[2, m]) and np.isfinite(S[3, m])
        if status[r] == OK and not finite:
            status[r], t_status[r] = NONFINITE, S[0, n - 1]
        t, T, x = S[0, :n], S[1, :n], S[2, :n]
        run_out[r, R_MAX], run_out[r, R_MIN] = T.max(), T.min()
        run_out[r, R_REFUSAL_MAX] = S[3, :n].max() if refusal_row >= 0 else np.nan
        for q in range(step_of_run[r], step_of_run[r + 1]):
            spec = specs[step_seg[q]]
            start, end = spec[T_START], spec[T_END]
            ok = status[r] == OK
            step_out[q, B_BEFORE] = interp_at(t, T, start) if ok else np.nan
            step_out[q, B_T1] = extreme_between(t, T, start, end + t1_margin * (end - start), spec[AMPLITUDE] < 0.0) \
                if ok else np.nan
            if not ok:
                t2 = np.nan
            elif read_row >= 0:
                t2 = return_time(t, x, refs[r], end, tol)
            else:
                t2 = end + after_ms if end + after_ms <= t[n - 1] else np.nan
            step_out[q, B_T_T2] = t2
            step_out[q, B_T2] = interp_at(t, T, t2) if not np.isnan(t2) else np.nan
