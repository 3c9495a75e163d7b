"""Units at the edges.

powerstroke computes in one internal system chosen so that every number is of order one:

    length nm, time ms, force pN, angle rad
    => velocity nm/ms (= um/s), energy pN*nm (= zJ), power pN*nm/ms, rate 1/ms

Everything a user types carries a unit and is converted here, once, on the way in; every
table column names its unit on the way out. Nothing inside the model converts units.
"""

from __future__ import annotations

import re
import sys
from functools import lru_cache

from .errors import InputError, ParameterError

# pint is imported on first use (a quantity string to parse): it costs 0.2 s, and most of
# powerstroke's values arrive pre-converted (the thesis parameter set) or as plain numbers.

INTERNAL = {
    "length": "nm",
    "time": "ms",
    "force": "pN",
    "velocity": "nm/ms",
    "rate": "1/ms",
    "energy": "pN*nm",
    "power": "pN*nm/ms",
}


@lru_cache(maxsize=1)
def registry():
    """The one pint.UnitRegistry of powerstroke (pint is imported here, on first use)."""
    import pint

    return pint.UnitRegistry()


def to_internal(text: str | float | int, unit: str, name: str) -> float:
    """Convert a user-written quantity such as ``"2.1 um/s"`` to the internal ``unit``.

    A bare number is accepted only for dimensionless parameters (``unit`` of "" or "1"), and a
    bare unit never (pint reads "um/s" as 1 um/s). Raises ParameterError naming the parameter and
    the allowed dimension.
    """
    dimensionless = unit in ("", "1", "rad")
    if isinstance(text, bool):
        raise ParameterError(f"{name}: expected a quantity in {unit or 'dimensionless'}, got a boolean")
    if isinstance(text, (int, float)):
        if not dimensionless:
            raise ParameterError(
                f"{name}: a unit is required (for example \"{text} {unit}\"); bare numbers are only "
                "accepted for dimensionless parameters"
            )
        return float(text)
    import pint

    ureg = registry()
    try:
        quantity = _parse(ureg, str(text).strip())
    except Exception:
        raise ParameterError(f"{name}: cannot read {text!r} as a quantity; write it like \"2.1 {unit or '1'}\"") from None
    if not _STARTS_WITH_NUMBER.match(str(text)):
        raise ParameterError(f"{name}: {text!r} has no number; write the value and its unit, like \"2.1 {unit or '1'}\"")
    if not isinstance(quantity, pint.Quantity):  # pint returns a plain number for "3"
        quantity = ureg.Quantity(float(quantity), "")
    if quantity.dimensionless and not dimensionless:
        raise ParameterError(
            f"{name}: {text!r} has no unit; a unit is required (for example \"{text} {unit}\")"
        )
    try:
        return float(quantity.to(unit or "").magnitude)
    except pint.DimensionalityError:
        expected = f"a quantity convertible to {unit}" if unit else "a number (dimensionless)"
        raise ParameterError(f"{name}: {text!r} has the wrong dimension; expected {expected}") from None


#: a quantity begins with its number (pint would read a bare "um/s" as 1 um/s): digits, or inf/nan to refuse later
_STARTS_WITH_NUMBER = re.compile(r"\s*[+-]?(\d|\.\d|inf|nan)", re.IGNORECASE)


def _parse(ureg, text: str):
    import pint

    try:
        return ureg.Quantity(text)
    except pint.errors.OffsetUnitCalculusError:  # "8.1 degC": number and offset unit, not a product
        number, _, unit = text.partition(" ")
        return ureg.Quantity(float(number), unit.strip())


def from_quantity(value, unit: str, name: str):
    """``value`` in the internal ``unit`` if it is a pint Quantity (of any registry), else unchanged.

    The library's functions take plain numbers in internal units; a Quantity is converted
    rather than stripped to its magnitude (which would read 1 mm/s as 1 um/s). A Quantity of the
    wrong dimension raises InputError naming ``name``.
    """
    pint = sys.modules.get("pint")  # no pint imported: value cannot be a pint Quantity
    if pint is None or not isinstance(value, pint.Quantity):
        return value
    try:
        return value.to(unit).magnitude
    except pint.DimensionalityError:
        raise InputError(f"{name}: {value:~} has the wrong dimension; expected a quantity convertible to {unit}") from None
