"""The experiments a muscle lab runs (issue 27), one module each: k_tr (ktr.py), force-pCa (force_pca.py),
power-load (power_load.py), sinusoidal analysis (sinusoid.py), stiffness during
shortening (stiffness.py), history dependence (history.py), calcium over time
(calcium.py). Each has ``run(model, params, **options)``, which
returns an ``Outcome`` (common.py): the data table (units in its headers), the analysis (JSON-ready) and a figure;
a model that cannot do an experiment raises ``ModelCannot`` with its reason. Their analyses (analysis.py) are
tested against closed forms (tests/test_lab_analysis.py). ``powerstroke experiment NAME`` runs them (command.py).
"""

from __future__ import annotations

from importlib import import_module

#: experiment name -> its module (imported when run: ``powerstroke --help`` imports none)
EXPERIMENTS = {"ktr": "ktr", "force-pca": "force_pca", "power-load": "power_load", "sinusoid": "sinusoid",
               "stiffness": "stiffness", "history": "history", "calcium": "calcium"}


def experiment(name: str):
    """The module of experiment ``name``."""
    from ..errors import InputError

    if name not in EXPERIMENTS:
        raise InputError(f"unknown experiment {name!r}; the experiments are {', '.join(EXPERIMENTS)}")
    return import_module(f"{__name__}.{EXPERIMENTS[name]}")


def run(name: str, model=None, params=None, **options):
    """Run experiment ``name`` on ``model`` (default: the experiment's DEFAULT_MODEL, else the thesis's, as the
    CLI chooses): an Outcome (common.Outcome)."""
    module = experiment(name)
    return module.run(model or getattr(module, "DEFAULT_MODEL", "thesis"), params, **options)
