"""Parameter identification (Levenberg-Marquardt and criteria-based, as the thesis did).

- ``core``: the generic estimator (``fit_model``) and its ``FitResult``.
- ``groups``: the thesis's identification groups of Sec. 4.5 (``GROUPS``, ``fit_force_length``, ...).
- ``userdata``: a user's measurement CSV (``read_user_csv``).
- ``command``: ``powerstroke fit`` (``add_fit_parser``, ``run_fit``).
- ``lengthening``: Delta-d from the Sec. 4.5.3 criteria (``identify_delta_d``).
"""

from .core import FitNotConverged, FitResult, fit_model
from .groups import (
    GROUPS, Group, fit_energy, fit_force_atp, fit_force_length, fit_force_pca, fit_lengthening, fit_rates,
)
from .lengthening import identify_delta_d
from .userdata import UserData, from_arrays, read_user_csv

__all__ = [
    "GROUPS", "FitNotConverged", "FitResult", "Group", "UserData", "fit_energy", "fit_force_atp", "fit_force_length",
    "fit_force_pca", "fit_lengthening", "fit_model", "fit_rates", "from_arrays", "identify_delta_d", "read_user_csv",
]
