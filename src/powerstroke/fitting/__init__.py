"""Parameter identification (Levenberg-Marquardt and criteria-based, as the thesis did).

- ``core``: the generic estimator (``fit_model``) and its ``FitResult``.
- ``groups``: the thesis's identification groups of Sec. 4.5 (``GROUPS``, ``fit_force_length``, ...).
- ``userdata``: a user's measurement CSV (``read_user_csv``).
- ``command``: ``powerstroke fit`` (``add_fit_parser``, ``run_fit``).
- ``lengthening``: Delta-d from the Sec. 4.5.3 criteria (``identify_delta_d``).
"""

from .._lazy import lazy_names

# Imported on first use (PEP 562): scipy.optimize, pint and numba cost about a second, and building
# the command line's parser (``powerstroke --help``) needs none of them.
_LAZY = {
    "FitNotConverged": ".core", "FitResult": ".core", "fit_model": ".core",
    "GROUPS": ".groups", "Group": ".groups", "fit_energy": ".groups", "fit_force_atp": ".groups",
    "fit_force_length": ".groups", "fit_force_pca": ".groups", "fit_lengthening": ".groups", "fit_rates": ".groups",
    "identify_delta_d": ".lengthening",
    "UserData": ".userdata", "from_arrays": ".userdata", "read_user_csv": ".userdata",
}

__all__ = [
    "GROUPS", "FitNotConverged", "FitResult", "Group", "UserData", "fit_energy", "fit_force_atp", "fit_force_length",
    "fit_force_pca", "fit_lengthening", "fit_model", "fit_rates", "from_arrays", "identify_delta_d", "read_user_csv",
]


__getattr__, __dir__ = lazy_names(__name__, globals(), _LAZY)
