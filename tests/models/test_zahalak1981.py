"""Zahalak's (1981) distribution-moment (DM) model: its closed forms against quadrature, Huxley's (1957) exact
closed forms against his equation solved independently, the model through the engine against its own steady
states and exact limits, and the DM against Huxley where an exact agreement is expected
(docs/models/zahalak1981.md has every number measured)."""

import math

import numpy as np
import pytest
from scipy.integrate import quad, solve_ivp

from powerstroke._jit import python_function
from powerstroke.models import get_model, registry
from powerstroke.models.zahalak1981 import huxley
from powerstroke.models.zahalak1981.equations import moment_rates
from powerstroke.protocols.schema import Activate, Hold, LengthStep, LoadClamp, Protocol, Ramp
from powerstroke.simulation import simulate

MODEL = get_model("zahalak1981")
P = MODEL.parameters
C = MODEL.constants(P)
F1, G1, G2, H = C.f1, C.g1, C.g2, C.h
RATES = python_function(moment_rates)
ENGINE_RTOL = 1e-8  #: the runner's rtol: what a state integrated by the engine is good to (times a few)
#: [ms] the slowest relaxation time of the moment equations linearised at the steady states these tests reach
#: (eigenvalues of their Jacobian: 48 ms isometric, 54 ms at +0.4 nm/ms, 15 ms or less shortening)
TAU_MAX = 55.0


def huxley_f(xi):
    return F1 * xi if 0.0 <= xi <= 1.0 else 0.0  # Huxley 1957: f = f1 x/h on [0, h]


def huxley_g(xi):
    return G2 if xi < 0.0 else G1 * xi  # Huxley 1957: g = g2 below 0, g1 x/h above


def gaussian(Q):
    p = Q[1] / Q[0]
    q = math.sqrt(Q[2] / Q[0] - p * p)
    return lambda xi: Q[0] / (q * math.sqrt(2 * math.pi)) * math.exp(-0.5 * ((xi - p) / q) ** 2)


def integral(fn):
    """Over the real line, split where f and g change form."""
    return sum(quad(fn, lo, hi, limit=200, epsabs=1e-14, epsrel=1e-12)[0]
               for lo, hi in ((-np.inf, 0.0), (0.0, 1.0), (1.0, np.inf)))


# --- the closed forms of the Gaussian closure --------------------------------------------------------
@pytest.mark.parametrize("Q", [(0.68, 0.44, 0.32), (0.3, -0.2, 0.5), (1.0, 1.5, 2.5), (0.5, 0.25, 0.1251)])
def test_moment_rates_are_the_integrals_of_huxley_rates_over_the_gaussian(Q):
    """beta_lam - phi_lam, A and D of equations.moment_rates equal the integrals that define them (module
    docstring), by quadrature (rtol 1e-9: quad's own accuracy, the forms being exact)."""
    n = gaussian(Q)
    d0, d1, d2, attach, detach, clipped = RATES(*Q, 0.0, F1, G1, G2)
    assert clipped == 0
    for lam, d in enumerate((d0, d1, d2)):
        beta = integral(lambda x: x ** lam * huxley_f(x))
        phi = integral(lambda x: x ** lam * (huxley_f(x) + huxley_g(x)) * n(x))
        assert d == pytest.approx(beta - phi, rel=1e-9, abs=1e-15)
    assert attach == pytest.approx(integral(lambda x: huxley_f(x) * (1.0 - n(x))), rel=1e-9)
    assert detach == pytest.approx(integral(lambda x: huxley_g(x) * n(x)), rel=1e-9)


def test_transport_terms_and_rest():
    """The velocity enters as lam u Q_(lam-1) (exact: integration by parts), and at rest (Q = 0) every moment
    grows at its full attachment rate beta_lam = f1/(lam + 2)."""
    Q, u = (0.6, 0.35, 0.25), 0.07
    still, moving = np.array(RATES(*Q, 0.0, F1, G1, G2)[:3]), np.array(RATES(*Q, u, F1, G1, G2)[:3])
    np.testing.assert_allclose(moving - still, [0.0, u * Q[0], 2 * u * Q[1]], rtol=1e-13, atol=1e-18)
    np.testing.assert_allclose(RATES(0.0, 0.0, 0.0, 0.0, F1, G1, G2)[:3], [F1 / 2, F1 / 3, F1 / 4], rtol=1e-15)


# --- Huxley's exact model, the reference -------------------------------------------------------------
def huxley_steady_moments(u):
    """(integral of xi n, integral of g n) of Huxley's steady n at u [1/ms], n integrated along the
    characteristics from where the bonds enter (n = 0 at xi = 1 shortening, at xi = 0 stretching), piece by
    piece between the points where f and g change form: an independent solution of his rate equation in steady
    state."""
    if u < 0:
        pieces = (1.0, 0.0, -40.0 * abs(u) / G2)  # down to e^-40 of n(0)
    else:
        pieces = (0.0, 1.0, math.sqrt(1.0 + 80.0 * u / G1))  # up to e^-40 of n(1)
    y = [0.0, 0.0, 0.0]  # n, then the two moments accumulated along the way
    for a, b in zip(pieces, pieces[1:]):
        mid = 0.5 * (a + b)  # f and g in their form on this piece (they jump at its ends)
        fx = (lambda xi: F1 * xi) if huxley_f(mid) > 0 else (lambda xi: 0.0)
        gx = (lambda xi: G2) if mid < 0 else (lambda xi: G1 * xi)
        rhs = lambda xi, y: [(fx(xi) * (1 - y[0]) - gx(xi) * y[0]) / u, xi * y[0], gx(xi) * y[0]]
        y = solve_ivp(rhs, (a, b), y, method="DOP853", rtol=1e-12, atol=1e-15).y[:, -1]
    sign = -1.0 if u < 0 else 1.0  # the moments were accumulated in the direction of travel
    return sign * y[1], sign * y[2]


@pytest.mark.parametrize("fraction", [-0.9, -0.5, -0.1, 0.3, 2.0])
def test_huxley_steady_closed_forms(fraction):
    """huxley.steady_tension_ratio and steady_detachment_ratio equal the moments of Huxley's steady n solved by
    characteristics (rtol 1e-8: the ODE solver's accuracy)."""
    u = fraction * huxley.unloaded_speed(F1, G1, G2)
    first, detachment = huxley_steady_moments(u)
    Fr = F1 / (F1 + G1)
    assert first / (Fr / 2) == pytest.approx(huxley.steady_tension_ratio(u, F1, G1, G2), rel=1e-8, abs=1e-12)
    assert detachment / (G1 * Fr / 2) == pytest.approx(huxley.steady_detachment_ratio(u, F1, G1), rel=1e-8)


@pytest.mark.parametrize("delta", [-0.3, -1.4, 0.2])
def test_huxley_step_closed_form(delta):
    """huxley.step_moments equals the quadrature of n(xi, t) = n_iso + (n_iso(xi - delta) - n_iso) e^(-(f+g) t)
    (each xi relaxes alone while the length is held; rtol 1e-9)."""
    Fr = F1 / (F1 + G1)
    top = lambda xi: Fr if 0.0 < xi < 1.0 else 0.0
    for t in (0.0, 3.0, 40.0):
        n = lambda xi: top(xi) + (top(xi - delta) - top(xi)) * math.exp(-(huxley_f(xi) + huxley_g(xi)) * t)
        pts = sorted({-5.0, delta, 0.0, 1.0, 1.0 + delta, 6.0})
        moments = [sum(quad(lambda x: x ** m * n(x), a, b, epsabs=1e-14)[0] for a, b in zip(pts, pts[1:]))
                   for m in (0, 1)]
        np.testing.assert_allclose(huxley.step_moments(delta, t, F1, G1, G2), moments, rtol=1e-9, atol=1e-14)


# --- the DM model through the engine ---------------------------------------------------------------------
def test_registered():
    assert registry()["zahalak1981"] is MODEL


def test_activation_from_rest_reaches_the_steady_state():
    """From Q = 0 the moments rise to the algebraic fixed point (steady.isometric_moments): after 40 times the
    slowest relaxation time (TAU_MAX), to the engine's accuracy."""
    r = simulate(Protocol(steps=(Activate(40 * TAU_MAX),)), model=MODEL)
    assert r.Q0[0] == 0.0 and r.tension[0] == 0.0
    end = np.array([r.Q0[-1], r.Q1[-1], r.Q2[-1]])
    np.testing.assert_allclose(end, [C.Q0_iso, C.Q1_iso, C.Q2_iso], rtol=100 * ENGINE_RTOL)
    assert r.tension[-1] / r.T0 == pytest.approx(1.0, rel=100 * ENGINE_RTOL)


@pytest.mark.parametrize("velocity", [-1.2, -0.3, 0.4])
def test_ramp_reaches_the_steady_force_velocity(velocity):
    """A constant-velocity ramp ends at the steady state of Model.steady_force_velocity (18 relaxation times
    TAU_MAX, leaving e^-18 of the isometric start; tolerance 1e-4 T0). A steady-state device: at -1.2 nm/ms it slides
    1.2 um per half-sarcomere, read at the protocol's overlap throughout (fixed_overlap), as the steady state is."""
    r = simulate(Protocol(steps=(Ramp(velocity=velocity, duration=18 * TAU_MAX),)), model=MODEL, fixed_overlap=True)
    steady = MODEL.steady_force_velocity([velocity])["tension"][0]
    assert r.tension[-1] / r.T0 == pytest.approx(steady, abs=1e-4)


@pytest.mark.parametrize("amplitude", [-3.0, 1.5, -20.0])
def test_T1_is_the_exact_translation_converging_at_first_order(amplitude):
    """During a length step the moments translate exactly (Q1 += d Q0, d = amplitude/h) plus what attachment and
    detachment do meanwhile, O(duration): T1 of steps of 0.16, 0.08, 0.04 ms (the fastest the 20 nm step may be
    commanded) converges to k (Q1 + d Q0) at first order (error ratios 2 +- 0.2 on halving), within D R at
    D = 0.04 ms, R the tension's kinetic rate of change k (beta_1 - phi_1)/T0 at the translated state (the
    error is about D R/2: it is 0 at the step's start). Without a floor the big release's T1 is below zero."""
    d = amplitude / H
    expected = C.k * (C.Q1_iso + d * C.Q0_iso) / C.T0
    moved = (C.Q0_iso, C.Q1_iso + d * C.Q0_iso, C.Q2_iso + 2 * d * C.Q1_iso + d * d * C.Q0_iso)
    R = C.k * RATES(*moved, 0.0, F1, G1, G2)[1] / C.T0
    errors = []
    for duration in (0.16, 0.08, 0.04):
        r = simulate(Protocol(steps=(Hold(1.0), LengthStep(amplitude, duration, recovery=1.0))), model=MODEL)
        at = np.flatnonzero(r.t <= 1.0 + duration + 1e-12)[-1]
        errors.append(r.tension[at] / r.T0 - expected)
    ratios = errors[0] / errors[1], errors[1] / errors[2]
    assert all(1.8 < q < 2.2 for q in ratios), (errors, ratios)
    assert abs(errors[-1]) < 0.04 * abs(R)
    if amplitude == -20.0:
        assert expected < 0.0 and r.tension.min() < 0.0


def test_massless_load_clamp_holds_its_load_and_reaches_the_steady_velocity():
    """A load step without mass or viscosity: the tension equals the load at once (the distribution translated,
    the length jumping by (load T0/k - Q1)/Q0 h) and throughout; the fibre then shortens at the steady velocity
    whose steady tension is the load (9 relaxation times TAU_MAX: tolerance 1e-3 T0)."""
    load = 0.3
    clamp_step = LoadClamp(load=load, ramp=0.0, duration=9 * TAU_MAX, mass=0.0)
    r = simulate(Protocol(steps=(Hold(1.0), clamp_step)), model=MODEL)
    clamp = r.segment == 1
    np.testing.assert_allclose(r.tension[clamp] / r.T0, load, rtol=1e-9)
    jump = (load * C.T0 / C.k - C.Q1_iso) / C.Q0_iso * H
    first = np.flatnonzero(clamp)[0]  # the clamp's sample at t = 1 ms is the hold's (one sample per time)
    at_start = r.length[first] - r.velocity[first] * (r.t[first] - 1.0)
    assert at_start == pytest.approx(jump, rel=1e-4)  # the linear extrapolation's O(dt^2) error
    assert MODEL.steady_force_velocity([r.velocity[-1]])["tension"][0] == pytest.approx(load, abs=1e-3)


# --- the DM approximation against Huxley's exact model ------------------------------------------------------
@pytest.mark.xfail(strict=True, reason="the DM isometric state is not Huxley's: the top hat n = F on [0, h] is not a "
                   "Gaussian, and the Gaussian that stands still in the moment equations has Q0 15.8% below, Q1 "
                   "7.7% above and Q2 18.8% above Huxley's (measured; docs/models/zahalak1981.md)")
def test_isometric_state_is_huxleys_exactly():
    """The brief's expectation: the DM isometric moments equal Huxley's closed form (F, F/2, F/3) exactly."""
    np.testing.assert_allclose([C.Q0_iso, C.Q1_iso, C.Q2_iso], huxley.isometric_moments(F1, G1), rtol=1e-9)


@pytest.mark.xfail(strict=True, reason="T1/T0 - 1 = (d) Q0/Q1 of the isometric state: 1.563 d in the DM, 2 d in "
                   "Huxley's top hat (measured); the translation itself is exact in both, the states differ")
def test_T1_is_huxleys():
    """Huxley's T1 after an instantaneous step d = amplitude/h: 1 + 2 d (the top hat translated)."""
    d = -3.0 / H
    assert C.k * (C.Q1_iso + d * C.Q0_iso) / C.T0 == pytest.approx(1 + 2 * d, rel=1e-9)


def test_viscous_load_clamp_balances_load_and_viscosity():
    """Massless with an external viscosity c: T/T0 + c v = load at every sample (the velocity is that balance;
    rtol 1e-9), and the end is the steady state at that velocity (11 relaxation times TAU_MAX; 1e-3 T0)."""
    viscosity, load = 0.05, 0.3
    r = simulate(Protocol(steps=(Hold(1.0), LoadClamp(load=load, ramp=0.0, duration=11 * TAU_MAX, mass=0.0,
                                                       viscosity=viscosity))), model=MODEL)
    clamp = r.segment == 1
    c = viscosity / MODEL.velocity_scale(P)  # the protocol gives it in T0 per V_m
    np.testing.assert_allclose(r.tension[clamp] / r.T0 + c * r.velocity[clamp], load, rtol=1e-9)
    steady = MODEL.steady_force_velocity([r.velocity[-1]])["tension"][0]
    assert r.tension[-1] / r.T0 == pytest.approx(steady, abs=1e-3)
