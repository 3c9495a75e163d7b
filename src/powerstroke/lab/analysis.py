"""The analyses of the lab experiments, on plain arrays: each tested against a closed form before it meets a model
(tests/test_lab_analysis.py). Units are the caller's unless named; every fit returns its standard errors from the
least-squares covariance (residual variance times (J^T J)^-1)."""

from __future__ import annotations

import math

import numpy as np

from ..errors import NumericalError


def _curve_fit(f, x, y, p0, bounds=(-np.inf, np.inf)):
    """scipy's least squares with the one-line error of a fit that fails; (parameters, standard errors, rms)."""
    import warnings

    from scipy.optimize import OptimizeWarning, curve_fit

    try:  # a poorly determined parameter shows as an infinite SE (NaN here), not as a warning on the user's screen
        with warnings.catch_warnings(), np.errstate(over="ignore", invalid="ignore"):
            warnings.simplefilter("ignore", OptimizeWarning)
            p, cov = curve_fit(f, x, y, p0=p0, bounds=bounds, maxfev=20000)
    except (RuntimeError, ValueError) as err:
        raise NumericalError(f"the fit did not converge ({str(err).splitlines()[0]})") from None
    residual = y - f(x, *p)
    se = np.sqrt(np.clip(np.diag(cov), 0.0, np.inf)) if np.all(np.isfinite(cov)) else np.full(len(p), np.nan)
    return p, se, float(np.sqrt(np.mean(residual ** 2)))


# --- k_tr: exponential redevelopment ---------------------------------------------------------------------------

def one_exponential(t, plateau, amplitude, rate):
    """T(t) = plateau - amplitude exp(-rate t): single-exponential redevelopment (t [ms], rate [1/ms])."""
    return plateau - amplitude * np.exp(-rate * t)


def two_exponentials(t, plateau, a1, k1, a2, k2):
    """T(t) = plateau - a1 exp(-k1 t) - a2 exp(-k2 t) (t [ms], k1, k2 [1/ms])."""
    return plateau - a1 * np.exp(-k1 * t) - a2 * np.exp(-k2 * t)


def fit_redevelopment(t, tension, exponentials: int = 1) -> dict:
    """Fit tension redevelopment from t[0] (t [ms], tension in any unit) with one or two exponentials.

    Returns rate(s) in 1/s (k_tr), amplitude(s) and plateau in the tension's unit, their SEs, and the rms residual.
    Starting guesses: the plateau is the last sample; the rate from the time the rise crosses 1 - 1/e of its span."""
    t = np.asarray(t, float) - float(t[0])
    y = np.asarray(tension, float)
    plateau, span = y[-1], y[-1] - y[0]
    crossed = np.nonzero(y - y[0] >= (1 - math.exp(-1)) * span)[0] if span > 0 else []
    rate0 = 1.0 / max(t[crossed[0]], t[1]) if len(crossed) else 1.0 / max(t[-1], 1e-9)
    if exponentials == 1:
        p, se, rms = _curve_fit(one_exponential, t, y, (plateau, span, rate0), bounds=([-np.inf, -np.inf, 0.0], np.inf))
        return {"k_tr [1/s]": p[2] * 1e3, "k_tr_se [1/s]": se[2] * 1e3, "amplitude": p[1], "amplitude_se": se[1],
                "plateau": p[0], "plateau_se": se[0], "rms_residual": rms}
    if exponentials != 2:
        raise ValueError(f"exponentials must be 1 or 2, got {exponentials}")
    p, se, rms = _curve_fit(two_exponentials, t, y, (plateau, 0.7 * span, 2 * rate0, 0.3 * span, 0.3 * rate0),
                            bounds=([-np.inf, -np.inf, 0.0, -np.inf, 0.0], np.inf))  # rates >= 0: decays, not growths
    fast, slow = sorted([(p[2], p[1], se[2], se[1]), (p[4], p[3], se[4], se[3])], reverse=True)
    return {"k1 [1/s]": fast[0] * 1e3, "k1_se [1/s]": fast[2] * 1e3, "a1": fast[1], "a1_se": fast[3],
            "k2 [1/s]": slow[0] * 1e3, "k2_se [1/s]": slow[2] * 1e3, "a2": slow[1], "a2_se": slow[3],
            "plateau": p[0], "plateau_se": se[0], "rms_residual": rms}


# --- force-pCa: Hill curve --------------------------------------------------------------------------------------

def hill_pca(pca, fmax, pca50, n):
    """F(pCa) = fmax / (1 + 10^(n (pCa - pCa50))): the Hill curve of force against pCa (n_H dimensionless)."""
    return fmax / (1.0 + 10.0 ** (n * (np.asarray(pca, float) - pca50)))


def fit_hill_pca(pca, force) -> dict:
    """pCa50, n_H and the maximum force of a force-pCa curve, with SEs and the rms residual (force's unit)."""
    x, y = np.asarray(pca, float), np.asarray(force, float)
    if x.size < 4:
        raise ValueError(f"a Hill fit of three parameters needs at least 4 pCa values, got {x.size}")
    half = y.max() / 2
    pca50 = float(x[np.argmin(np.abs(y - half))])
    p, se, rms = _curve_fit(hill_pca, x, y, (y.max(), pca50, 2.0), bounds=([0, 0, 0.05], [np.inf, 14.0, 50.0]))
    return {"pCa50": p[1], "pCa50_se": se[1], "n_H": p[2], "n_H_se": se[2], "F_max": p[0], "F_max_se": se[0],
            "rms_residual": rms}


# --- power-load: Hill's hyperbola -------------------------------------------------------------------------------

def hill_velocity(load, a, b, p0=1.0):
    """Hill 1938's hyperbola (P + a)(v + b) = (P0 + a) b solved for v (shortening positive, b's unit):
    v = b (P0 - P) / (P + a); load P, a and P0 in one force unit."""
    return b * (p0 - np.asarray(load, float)) / (np.asarray(load, float) + a)


def hill_optimum(a_over_p0: float) -> float:
    """The load of maximum power on Hill's hyperbola [P0]: P v ∝ p (1 - p) / (p + α) with α = a/P0, and
    dP/dp = 0 gives p^2 + 2 α p - α = 0, so p_opt = sqrt(α^2 + α) - α (α = 0.25: 0.309)."""
    alpha = a_over_p0
    return math.sqrt(alpha * alpha + alpha) - alpha


def power_load(load, velocity) -> dict:
    """Power over loads (load [T0], shortening velocity > 0 in um/s per half-sarcomere): the measured maximum,
    and Hill's hyperbola fitted to the points (a/P0, b, P0) with its optimum load (hill_optimum) and power."""
    load, v = np.asarray(load, float), np.asarray(velocity, float)
    power = load * v
    best = int(np.argmax(power))
    out = {"measured_optimum_load [T0]": load[best], "measured_max_power [T0*um/s]": power[best]}
    p, se, rms = _curve_fit(lambda P, a, b, p0: hill_velocity(P, a, b, p0), load, v,
                            (0.25, 0.25 * max(v.max(), 1e-9), 1.0), bounds=([1e-4, 1e-9, 0.1], [10.0, np.inf, 3.0]))
    a, b, p0 = p
    p_opt = hill_optimum(a / p0) * p0
    out.update({"hill_a [T0]": a, "hill_a_se [T0]": se[0], "hill_b [um/s]": b, "hill_b_se [um/s]": se[1],
                "hill_P0 [T0]": p0, "hill_P0_se [T0]": se[2], "a_over_P0": a / p0,
                "hill_optimum_load [T0]": p_opt, "hill_max_power [T0*um/s]": p_opt * hill_velocity(p_opt, a, b, p0),
                "hill_V_max [um/s]": b * p0 / a, "hill_rms_residual [um/s]": rms})
    return out


# --- sinusoidal analysis ----------------------------------------------------------------------------------------

def sinusoid_components(t, signal, frequency_hz: float) -> complex:
    """The complex amplitude c of the fundamental, signal ≈ mean + drift t + Re(c e^{iωt}) (ω = 2π f, t [ms]),
    by least squares over whole cycles (a linear drift absorbed, the slow transient a sinusoid rides on)."""
    t = np.asarray(t, float)
    w = 2 * math.pi * frequency_hz * 1e-3  # [rad/ms]
    design = np.column_stack([np.ones_like(t), t - t.mean(), np.cos(w * t), np.sin(w * t)])
    coef, *_ = np.linalg.lstsq(design, np.asarray(signal, float), rcond=None)
    return complex(coef[2], -coef[3])  # Re(c e^{iwt}) = Re(c) cos - Im(c) sin


def complex_modulus(t, length, tension, frequency_hz: float) -> dict:
    """The complex modulus E* = T^ / L^ at one frequency (tension over length change, both complex amplitudes of
    the fundamental): elastic modulus E' = Re E*, viscous modulus E'' = Im E*, phase = arg E* [deg]; in the unit of
    tension per unit of length (a spring k gives E' = k, a dashpot η gives E'' = ω η)."""
    length_hat = sinusoid_components(t, length, frequency_hz)
    tension_hat = sinusoid_components(t, tension, frequency_hz)
    if abs(length_hat) == 0:
        raise ValueError("the length does not oscillate at this frequency")
    e = tension_hat / length_hat
    return {"elastic": e.real, "viscous": e.imag, "magnitude": abs(e), "phase [deg]": math.degrees(math.atan2(e.imag, e.real)),
            "length_amplitude": abs(length_hat)}


def voigt_modulus(k: float, eta: float, omega: float) -> complex:
    """Spring k in parallel with dashpot η (Kelvin-Voigt): T = k x + η dx/dt, so E* = k + i ω η."""
    return complex(k, omega * eta)


def maxwell_modulus(k: float, eta: float, omega: float) -> complex:
    """Spring k in series with dashpot η (Maxwell): 1/E* = 1/k + 1/(i ω η), so
    E* = k (ωη)^2 / (k^2 + (ωη)^2) + i k^2 ωη / (k^2 + (ωη)^2)."""
    return 1.0 / (1.0 / k + 1.0 / (1j * omega * eta))
