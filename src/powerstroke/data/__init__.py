"""Reference data files with their provenance (see README.md beside this file)."""

from __future__ import annotations

import csv
import io
from importlib import resources


def load_reference(name: str) -> list[dict[str, str]]:
    """Rows of a bundled CSV as dictionaries; '#' comment lines (provenance) are skipped."""
    text = resources.files(__name__).joinpath(name).read_text()
    lines = [line for line in text.splitlines() if line.strip() and not line.startswith("#")]
    return list(csv.DictReader(io.StringIO("\n".join(lines))))
