"""Identification of chapter 5's phi constants (Eqs. 5.9-5.10) from the length-step facts.

The thesis fitted phi to Ford, Huxley & Simmons's (1977) T1/T2 curves, which are not
available as data (shared/data/README.md). What is known of them is a set of features
(`data/ford1977_features.csv`): where T1 reaches zero for 0.2 ms and 0.1 ms steps, that T2
is near zero after a 13.5 nm release, and that phase 2 lasts 2-5 ms. The residual is
therefore a feature residual: each feature's model value minus the fact, divided by the
fact's tolerance (for a range, its midpoint and half-width).

Features are smooth in the parameters so that a finite-difference Jacobian means something:
the release at which T1 reaches the floor is a root found to 1e-6 nm
(``experiments.floor_intercept``), not a bisection to a grid.
"""

from __future__ import annotations

from ..data import fhs_feature
from ..errors import InputError
from ..experiments import floor_intercept, length_step
from ..parameters import THESIS, THESIS_PRINTED, ParameterSet
from .core import FitResult, fit_model

SHORTENING = ("A83", "A84")  #: Eq. 5.9
LENGTHENING = ("A92", "A94", "A95_low")  #: Eq. 5.10
#: relative finite-difference step: simulated features are smooth only down to the solver tolerance (1e-8)
DIFF_STEP = 1e-3
PHASE2_STEPS_NM = (-4.0, -3.0, -2.0, 1.0, 2.0)  #: 'small steps' of FHS 1977: phase 2 lasts 2-5 ms
#: T2 of small steps stays near T0: the issue's 0.85-1.2 T0 as midpoint and half-width
T2_SMALL = (1.025, 0.175)


def _features(p: ParameterSet):
    """(label, model value, fact, scale) for each feature of data/ford1977_features.csv used here."""
    t1_02, tol_02, _ = fhs_feature("t1_zero_release", 0.2)
    t1_01, tol_01, _ = fhs_feature("t1_zero_release", 0.1)
    release = fhs_feature("t2_zero_release", 0.2)[0]
    lo, hi = fhs_feature("phase2_min")[0], fhs_feature("phase2_max")[0]
    mid, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
    def phase2(a):
        d, r = length_step(a, 0.2, params=p)
        # x_bar not back within the 40 ms record: censored at the record's length, a large but finite misfit
        return d["phase2_duration"] if d["returned"] else float(r.t[-1] - r.segments[-1].t0)
    T2 = lambda a: length_step(a, 0.2, params=p)[0]["T2"]  # noqa: E731
    return [
        ("T1 = floor, 0.2 ms steps [nm]", lambda: floor_intercept(0.2, p), t1_02, tol_02),
        ("T1 = floor, 0.1 ms steps [nm]", lambda: floor_intercept(0.1, p), t1_01, tol_01),
        (f"T2 after {release:g} nm [T0]", lambda: T2(-release), 0.0, 0.1),
        *((f"phase 2 after a {a:+g} nm step [ms]", (lambda a=a: phase2(a)), mid, half) for a in PHASE2_STEPS_NM),
        *((f"T2 after a {a:+g} nm step [T0]", (lambda a=a: T2(a)), T2_SMALL[0], T2_SMALL[1]) for a in (-2.0, 2.0)),
    ]


def fit_phi(params: ParameterSet = THESIS, names=LENGTHENING, start=None, **kw) -> FitResult:
    """Feature fit of the phi constants ``names`` to the length-step facts (see the module docstring).

    Starts from the printed readings (``THESIS_PRINTED``) unless ``start`` says otherwise, so
    that the default run repeats the re-identification recorded in the decoding record.
    """
    names = tuple(names)
    if start is None:
        start = {n: THESIS_PRINTED.values()[n] for n in names if n in THESIS_PRINTED.specs}
    template = _features(params)

    def predict(p: ParameterSet):
        return [value() for _, value, _, _ in _features(p)]

    return fit_model(predict, [f[2] for f in template], params, names, sigma=[f[3] for f in template],
                     labels=[f[0] for f in template], x_label="feature", y_label="value", start=start,
                     group="length-steps", data="data/ford1977_features.csv (Ford, Huxley & Simmons 1977)",
                     notes=("feature residual: (model - fact) / tolerance; the SEs scale with the tolerances",),
                     diff_step=DIFF_STEP, **kw)


def fit_length_steps(data=None, *, params: ParameterSet = THESIS, names=None, start=None, bounds=None,
                     **options) -> FitResult:
    """The ``length-steps`` group of ``powerstroke fit``: phi's lengthening constants by default."""
    if data is not None:
        raise InputError("length-steps: fitting a user's tension time course is not supported yet; "
                         "the group fits the Ford-Huxley-Simmons features of data/ford1977_features.csv")
    return fit_phi(params, names or LENGTHENING, start=start, bounds=bounds, **options)
