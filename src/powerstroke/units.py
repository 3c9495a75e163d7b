"""Units at the edges.

powerstroke computes in one internal system chosen so that every number is of order one:

    length nm, time ms, force pN, angle rad
    => velocity nm/ms (= um/s), energy pN*nm (= zJ), power pN*nm/ms, rate 1/ms

Everything a user types carries a unit and is converted here, once, on the way in; every
table column names its unit on the way out. Nothing inside the model converts units.
"""

from __future__ import annotations

from functools import lru_cache

import pint

from .errors import ParameterError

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
def registry() -> pint.UnitRegistry:
    return pint.UnitRegistry()


def to_internal(text: str | float | int, unit: str, name: str) -> float:
    """Convert a user-written quantity such as ``"2.1 um/s"`` to the internal ``unit``.

    A bare number is accepted only for dimensionless parameters (``unit`` of "" or "1").
    Raises ParameterError naming the parameter and the allowed dimension.
    """
    ureg = registry()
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
    try:
        quantity = _parse(ureg, str(text).strip())
    except Exception:
        raise ParameterError(f"{name}: cannot read {text!r} as a quantity; write it like \"2.1 um/s\"") from None
    if not isinstance(quantity, pint.Quantity):  # pint returns a plain number for "3"
        quantity = ureg.Quantity(float(quantity), "")
    if quantity.dimensionless and not dimensionless:
        raise ParameterError(
            f"{name}: {text!r} has no unit; a unit is required (for example \"{text} {unit}\")"
        )
    try:
        return float(quantity.to(unit or "").magnitude)
    except pint.DimensionalityError:
        raise ParameterError(
            f"{name}: {text!r} has the wrong dimension; expected a quantity convertible to {unit}"
        ) from None


def _parse(ureg: pint.UnitRegistry, text: str):
    try:
        return ureg.Quantity(text)
    except pint.errors.OffsetUnitCalculusError:  # "8.1 degC": number and offset unit, not a product
        number, _, unit = text.partition(" ")
        return ureg.Quantity(float(number), unit.strip())
