"""The Hill-type muscle (models/hill, docs/models/hill.md) against its closed forms.

Every expected value is derived here from the model's equations as published (Hill 1938's hyperbola,
Thelen 2003's activation and lengthening branch, Gordon et al. 1966's corners, a linear SEE), never
read from a run. Tolerances: RTOL, ATOL = 1e-8, 1e-10 are the runner's integrator tolerances.
"""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from powerstroke.data import load_reference
from powerstroke.errors import InputError
from powerstroke.models import registry
from powerstroke.models.hill.equations import ce_velocity
from powerstroke.models.hill.parameters import HILL, INTERNAL, SPECS
from powerstroke.protocols.schema import Activate, Hold, LengthStep, LoadClamp, Protocol, Ramp
from powerstroke.simulation import simulate
from powerstroke.units import to_internal

MODEL = registry()["hill"]
P = HILL
T0, V_m, Af, Flen, K = P.T0, P.V_m, P.Af, P.Flen, P.T0 / P.y0  # pN, nm/ms, -, -, pN/nm
RUN_TOL = 1e-6  #: [T0 or V_m] the runner's rtol 1e-8 accumulated over the ~1e3 steps of a run, with margin


def run(*steps, params=None, **conditions):
    return simulate(Protocol(steps=steps, **conditions), params=params, model="hill")


def hill_tension(speed):
    """Hill 1938: (P + a)(v + b) = (P0 + a) b solved for P/P0 at shortening speed v [V_m], a/P0 = b/V_m = Af."""
    return (1 + Af) * Af / (speed + Af) - Af


def hill_speed(load):
    """The same hyperbola solved for the shortening speed [V_m] at load P/P0."""
    return Af * (1 - load) / (load + Af)


def lengthening_speed(f):
    """Thelen 2003 Eqs. 6-7 at a = 1, f > 1: v = V_m (f - 1)(Flen - 1) / ((2 + 2/Af)(Flen - f)), in V_m."""
    return (f - 1) * (Flen - 1) / ((2 + 2 / Af) * (Flen - f))


def slope(f):
    """du/df of the inverse force-velocity at a = 1 (derivatives of the two expressions above) [V_m / T0]."""
    if f <= 1:
        return (1 + 1 / Af) / (1 + f / Af) ** 2
    C = (2 + 2 / Af) / (Flen - 1)
    return (Flen - 1) / (C * (Flen - f) ** 2)


def test_parameter_values_are_their_readings_and_cited():
    assert INTERNAL.keys() == {s.name for s in SPECS}
    for spec in SPECS:
        assert INTERNAL[spec.name] == pytest.approx(to_internal(spec.reading, spec.unit, spec.name), rel=1e-12)
        assert spec.source


def test_slope_is_the_derivative_of_the_branches():
    """The helper `slope` (used for time constants below) against a central difference of the branches."""
    for f in (0.3, 0.9, 1.2, 1.6):
        h = 1e-6
        speed = (lambda x: -hill_speed(x)) if f <= 1 else lengthening_speed
        assert slope(f) == pytest.approx((speed(f + h) - speed(f - h)) / (2 * h), rel=1e-6)


# --- steady isovelocity: the relation itself ------------------------------------------------------

def relaxation_ms(f):
    """Time constant of the SEE-CE loop near a steady tension f at a = 1: with the length moving at a constant
    speed, d(delta f)/dt = -(K V_m / T0) u'(f) delta f, so tau = y0 / (V_m u'(f)) [ms]."""
    return P.y0 / (V_m * slope(f))


# the slowest loop of any ramp: u' is smallest at the isometric point, from the lengthening side
TAU_MAX = max(relaxation_ms(1.0 + 1e-12), relaxation_ms(1.0))


@pytest.mark.parametrize("speed", [0.9, 0.5, 0.2, 0.05])
def test_steady_shortening_is_hills_hyperbola(speed):
    """After 25 of the loop's slowest time constants the transient is e^-25 of its start: the tension is
    Hill's at that speed to the integrator's accuracy. A steady-state device (0.9 V_m slides 860 nm per
    half-sarcomere): read at the protocol's overlap throughout (fixed_overlap), as Hill's relation is."""
    r = simulate(Protocol(steps=(Ramp(-speed * V_m, 25 * TAU_MAX),)), model="hill", fixed_overlap=True)
    assert r.tension[-1] / T0 == pytest.approx(hill_tension(speed), abs=RUN_TOL)
    assert MODEL.steady_force_velocity([-speed * V_m])["tension"][0] == pytest.approx(hill_tension(speed), rel=1e-12)


@pytest.mark.parametrize("speed", [0.05, 0.3])
def test_steady_lengthening_is_thelens_branch(speed):
    """Stretch: the tension f where Thelen's lengthening branch gives this speed (root of a monotone function)."""
    from scipy.optimize import brentq

    f = brentq(lambda x: lengthening_speed(x) - speed, 1.0, P.fv_extrap * Flen)
    r = simulate(Protocol(steps=(Ramp(speed * V_m, 25 * TAU_MAX),)), model="hill", fixed_overlap=True)  # as above
    assert r.tension[-1] / T0 == pytest.approx(f, abs=RUN_TOL)
    assert MODEL.steady_force_velocity([speed * V_m])["tension"][0] == pytest.approx(f, rel=1e-10)


def test_lengthening_plateau_and_its_linear_extension():
    """The branch reaches fv_extrap Flen at the speed Eq. 7 gives there, then rises linearly with the slope
    it has there (OpenSim's extension): no speed is refused, and the tension passes Flen only beyond it."""
    top = P.fv_extrap * Flen
    u_top = lengthening_speed(top)
    for u in (u_top, 2 * u_top, 5 * u_top):
        expected = top + (u - u_top) / slope(top)
        assert MODEL.steady_force_velocity([u * V_m])["tension"][0] == pytest.approx(expected, rel=1e-12)


# --- isometric: Gordon, Huxley & Julian 1966 -------------------------------------------------------

CORNERS = [(float(r["sarcomere_length_um"]), float(r["relative_tension"]))
           for r in load_reference("gordon1966_corners.csv")]


def activation_time(a, a0):
    """Thelen 2003 Eqs. 1-2 with u = 1: da/dt = (1 - a) / (tau_act (0.5 + 1.5 a)); separating,
    t(a) = tau_act [1.5 (a0 - a) + 2 ln((1 - a0) / (1 - a))] (since (0.5 + 1.5 a)/(1 - a) = 2/(1 - a) - 1.5)."""
    return P.tau_act * (1.5 * (a0 - a) + 2 * np.log((1 - a0) / (1 - a)))


def activation_at(t, a0):
    """a(t): the closed form inverted by bisection (t(a) increases with a), to 1e-14."""
    lo, hi = np.full_like(t, a0), np.full_like(t, 1 - 1e-16)
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        late = activation_time(mid, a0) > t
        hi, lo = np.where(late, mid, hi), np.where(late, lo, mid)
    return 0.5 * (lo + hi)


@pytest.mark.parametrize("sl, relative", [c for c in CORNERS if c[1] > 0] + [(1.47, 0.4)])
def test_tetanus_reaches_gordons_diagram(sl, relative):
    """At each interior corner (and halfway up the steep limb, 1.27-1.67 um, where the diagram is linear) a
    400 ms tetanus holds Gordon's tension. At 400 ms, 1 - a is (closed form) below 1e-6 and the SEE lags a by
    tau ȧ < 1e-6 more: the tolerance is 1e-5 of the plateau."""
    assert 1 - activation_at(np.array([400.0]), P.a_min)[0] < 1e-6
    r = run(Activate(400.0), sarcomere_length_um=sl)
    assert r.tension[-1] / T0 == pytest.approx(relative, abs=1e-5)
    assert MODEL.tension_scale(P, r.protocol) == T0  # loads are in the plateau's T0 at every length, as the thesis's


@pytest.mark.parametrize("sl", [CORNERS[0][0], CORNERS[-1][0], 1.0, 4.0])
def test_no_overlap_is_refused(sl):
    with pytest.raises(InputError, match="zero outside"):
        run(Hold(1.0), sarcomere_length_um=sl)


def test_conditions_it_does_not_describe_are_refused():
    with pytest.raises(InputError, match="pca"):
        run(Hold(1.0), pca=6.0)


# --- activation ------------------------------------------------------------------------------------

def test_activation_follows_thelens_first_order_closed_form():
    """a(t) from a_min with u = 1 against the separated ODE (activation_time): to the integrator's accuracy.
    Its initial rate is (1 - a_min) / (tau_act (0.5 + 1.5 a_min)): the time constant at rest is 0.5 tau_act,
    at full activation 2 tau_act."""
    r = run(Activate(200.0))
    assert np.max(np.abs(r.activation - activation_at(r.t, P.a_min))) < RUN_TOL


def lag_residual(y0):
    """max |F/T0 - (a - tau_m(a) ȧ)| over a tetanus with a stiff SEE (T0 / y0), after its initial layer.

    Isometric, F = K (L - x_ce) falls behind a T0 because the CE must shorten to stretch the SEE:
    dF/dt = -K V_m u(F/T0, a). With f = a - delta, delta small: u = -u'(a) delta and df/dt = ȧ to leading
    order, so delta = tau_m ȧ with tau_m(a) = y0 / (V_m u'(a)) and u'(a) = (0.25 + 0.75 a) / (a (1 + 1/Af))
    at f = a (shortening side, Thelen's Eq. 6 with V_max = (0.25 + 0.75 a) V_m). The next terms are
    O(tau_m^2): halving y0 must quarter the residual."""
    r = run(Activate(100.0), params=P.replace(y0=y0))
    a = activation_at(r.t, P.a_min)
    a_dot = (1 - a) / (P.tau_act * (0.5 + 1.5 * a))
    tau_m = y0 * a * (1 + 1 / Af) / (V_m * (0.25 + 0.75 * a))
    lag = tau_m * a_dot
    late = r.t > 1.0  # the initial layer decays as exp(-t / tau_m), tau_m(a_min) < 1e-3 ms
    return np.max(np.abs(r.tension[late] / T0 - (a[late] - lag[late]))), np.max(lag[late])


def test_tension_rise_with_a_stiff_see_lags_activation_by_tau_m_a_dot():
    coarse, lag = lag_residual(0.008)
    fine, _ = lag_residual(0.004)
    assert coarse < 0.05 * lag  # the leading-order lag accounts for the difference between F / T0 and a
    assert math.log2(coarse / fine) == pytest.approx(2.0, abs=0.3)  # second order measured on refinement


# --- length steps: T1 is the SEE's -------------------------------------------------------------------

def quintic(s):
    """Normalised displacement of Sec. 5.2's fifth-order step: the integral of 30 s^2 (1 - s)^2."""
    return 10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5


@pytest.mark.parametrize("amplitude", [-2.0, 1.0])
def test_t1_is_the_see_closed_form_as_the_step_gets_fast(amplitude):
    """T1 -> T0 + K amplitude as the step's duration D -> 0. The CE moves during the step: to first order
    T1 - (T0 + K amplitude) = -K V_m D int_0^1 u(1 + K amplitude q(s) / T0) ds (the tension follows the
    SEE, q the quintic's displacement), with a next term O(D / tau), tau = y0 / (V_m u'(T1)) = 3.4 ms at
    T1 = 0.5 T0: 0.3% at D = 0.01 ms, checked to 1%. The bound |T1 - (T0 + K amplitude)| <= K V_m D max|u|
    holds at every D."""
    c = MODEL.constants(P, Protocol(steps=()))
    closed = T0 + K * amplitude
    integral = quad(lambda s: ce_velocity.py_func(1 + K * amplitude * quintic(s) / T0, 1.0, c)[0], 0, 1)[0]
    fastest = abs(ce_velocity.py_func(closed / T0, 1.0, c)[0])  # |u| grows away from T0: largest at T1
    errors = {}
    for D in (0.02, 0.01):
        r = run(Hold(1.0), LengthStep(amplitude, D, 2.0))
        T1 = r.tension.min() if amplitude < 0 else r.tension.max()
        errors[D] = T1 - closed
        assert abs(errors[D]) <= K * V_m * D * fastest
    assert errors[0.01] == pytest.approx(-K * V_m * 0.01 * integral, rel=0.01)
    assert errors[0.02] / errors[0.01] == pytest.approx(2.0, rel=0.02)  # first order in D


# --- load clamps ---------------------------------------------------------------------------------------

@pytest.mark.parametrize("load", [0.2, 0.5, 0.8])
def test_massless_load_clamp_moves_at_hills_speed_at_once(load):
    """Without mass or viscosity the SEE bears the load itself: F = load T0 at once, and the CE (so the
    fibre, the SEE's length being fixed) moves at the hyperbola's speed for that load."""
    r = run(Hold(1.0), LoadClamp(load=load, ramp=0.0, duration=20.0, mass=0.0))
    clamp = r.segment == 1
    assert np.allclose(r.tension[clamp] / T0, load, rtol=1e-12, atol=0)
    assert np.allclose(r.velocity[clamp] / V_m, -hill_speed(load), rtol=1e-9, atol=0)


@pytest.mark.parametrize("load", [0.5, 1.4])
def test_load_clamp_with_mass_settles_at_the_force_velocity_speed(load):
    """With the apparatus mass (the default, proportional to the load) the fibre rings and settles. Linearised
    about the steady state, m v' = -K' e, e' = v - V_m u'(load) K' e (K' = K / T0): the oscillation decays
    at the rate V_m u' K' / 2 (underdamped here). After 30 / rate the residue is e^-30: the velocity is the
    force-velocity's for the load (Hill's shortening, Thelen's lengthening) to the integrator's accuracy."""
    rate = V_m * slope(load) * (K / T0) / 2
    r = run(Hold(1.0), LoadClamp(load=load, ramp=0.0, duration=30 / rate))
    expected = -hill_speed(load) if load < 1 else lengthening_speed(load)
    assert r.velocity[-1] / V_m == pytest.approx(expected, abs=RUN_TOL)
    assert r.tension[-1] / T0 == pytest.approx(load, abs=RUN_TOL)


def test_scipy_engine_agrees_through_every_control():
    """LSODA on the same compiled equations (run's engine="lsoda", an independent integrator) through a
    tetanus, a ramp, a step and clamps with and without mass and a load ramp: the kernels' start (the
    massless clamp's jump of the SEE, v from the command) is followed the same way by both."""
    protocol = Protocol(steps=(Activate(60.0), Ramp(-0.5, 20.0), LengthStep(-1.5, 0.5, 10.0),
                               LoadClamp(load=0.4, ramp=0.0, duration=20.0, mass=0.0),
                               LoadClamp(load=0.7, ramp=5.0, duration=30.0)))
    ours = simulate(protocol, model="hill")
    theirs = simulate(protocol, model="hill", engine="lsoda")
    for seg in ours.segments:  # at each segment's end, where both have a sample (not between LSODA's steps)
        at = [(r.tension[r.t == seg.t1][-1] / T0, r.length[r.t == seg.t1][-1]) for r in (ours, theirs)]
        assert at[0] == pytest.approx(at[1], abs=RUN_TOL)  # [T0, nm]


def test_steady_force_velocity_at_another_sarcomere_length_is_gordons_factor_of_the_hyperbola(capsys):
    """Thelen's F = a f_L f_V F0 at a = 1: at 3.0 um (on Gordon's descending limb, (3.65 - 3.0)/(3.65 - 2.25)
    of the plateau, linear between the corners) the steady tension is that factor times Hill's hyperbola,
    in the plateau's T0; `steady --model hill --sarcomere-length` prints the same."""
    from powerstroke.cli import main

    factor = (3.65 - 3.0) / (3.65 - 2.25)
    u = np.array([-0.5, -0.1])
    got = MODEL.steady_force_velocity(u * V_m, P, sarcomere_length_um=3.0)["tension"]
    assert got == pytest.approx(factor * hill_tension(-u), rel=1e-12)
    assert main(["steady", "--model", "hill", "--sarcomere-length", "3.0", "--velocity", str(-0.5 * V_m)]) == 0
    printed = float(capsys.readouterr().out.split()[-1])
    assert printed == pytest.approx(factor * hill_tension(0.5), rel=1e-4)  # 5 significant digits on screen
