"""Analysis of model outputs: tables with unit-named columns, and reference curves."""

from .hill import hill_energy_rate, hill_tension
from .table import steady_table, write_csv

__all__ = ["hill_energy_rate", "hill_tension", "steady_table", "write_csv"]
