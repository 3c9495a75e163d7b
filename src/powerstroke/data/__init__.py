"""Reference data files with their provenance (see README.md beside this file)."""

from __future__ import annotations

import csv
import io
from functools import lru_cache
from importlib import resources


def load_reference(name: str) -> list[dict[str, str]]:
    """Rows of a bundled CSV as dictionaries; '#' comment lines (provenance) are skipped."""
    text = resources.files(__name__).joinpath(name).read_text()
    lines = [line for line in text.splitlines() if line.strip() and not line.startswith("#")]
    return list(csv.DictReader(io.StringIO("\n".join(lines))))


@lru_cache(maxsize=None)  # read on every evaluation of a length-steps fit; the file never changes
def fhs_feature(feature: str, step_duration_ms: float = 0.2) -> tuple[float, float, str]:
    """A characteristic point of Ford, Huxley & Simmons (1977): (value, tolerance, provenance)."""
    for row in load_reference("ford1977_features.csv"):
        if row["feature"] == feature and float(row["step_duration_ms"]) == step_duration_ms:
            return float(row["value"]), float(row["tolerance"]), row["provenance"]
    raise KeyError(f"no FHS feature {feature!r} for {step_duration_ms:g} ms steps in ford1977_features.csv")


def atp_maximum_mM() -> float:
    """[ATP] of Cooke & Bialek's maximum [mM], which their tensions are relative to (40 uM).

    The model's N3 (Eq. 4.15) falls monotonically from [ATP] = 0 and has no maximum of its own,
    so figures and checks take model and data relative to this point (as the force-atp fit does)."""
    rows = load_reference("cooke_bialek1979_points.csv")
    return float(max(rows, key=lambda row: float(row["relative_tension"]))["atp_mM"])
