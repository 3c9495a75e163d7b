"""Reading protocol files (TOML). Every error names the file, the key and what is allowed.

    [protocol]
    name = "0.2 ms release of 4 nm"
    pca = 4.5
    atp = "5 mM"
    temperature = "1 degC"

    [[step]]
    kind = "activate"
    duration = "400 ms"

    [[step]]
    kind = "length_step"
    amplitude = "-4 nm"        # per half-sarcomere
    duration = "0.2 ms"
    recovery = "50 ms"
"""

from __future__ import annotations

import csv
import math
import tomllib
from pathlib import Path

from ..errors import InputError, ParameterError
from ..units import to_internal
from .limits import LENGTH_STEP_DURATION_MS, MAX_SPEED_NM_MS, MAX_STEP_AMPLITUDE_NM, length_step_problem, speed_problem
from .profiles import QUINTIC_PEAK
from .schema import Activate, Hold, LengthStep, LengthTrace, LoadClamp, Protocol, Ramp

HALF_SARCOMERE_NM = 1050.0  #: at the 2.1 um optimum, for muscle_length -> half-sarcomeres

_PROTOCOL_KEYS = {"name", "pca", "atp", "temperature", "sarcomere_length", "tension_floor"}
_STEP_KEYS = {
    "activate": {"duration"},
    "hold": {"duration"},
    "ramp": {"velocity", "duration"},
    "length_step": {"amplitude", "duration", "recovery"},
    "length_trace": {"file"},
    "load_clamp": {"load", "ramp", "duration", "mass", "viscosity", "muscle_length"},
}


class _Reader:
    def __init__(self, origin: str):
        self.origin = origin

    def fail(self, key: str, message: str):
        raise InputError(f"{self.origin}: {key}: {message}")

    def quantity(self, table: dict, key: str, where: str, unit: str, default=None, positive=False, bounds=None):
        label = f"{where}.{key}" if where else key
        if key not in table:
            if default is None:
                self.fail(label, f"required (a quantity in {unit or 'dimensionless'})")
            return default
        try:
            value = to_internal(table[key], unit, label)
        except ParameterError as err:
            raise InputError(f"{self.origin}: {err}") from None
        if not math.isfinite(value):
            self.fail(label, "must be finite")
        if positive and value <= 0:
            self.fail(label, f"must be positive, got {_show(table[key])}")
        if bounds is not None and not bounds[0] <= value <= bounds[1]:
            self.fail(label, f"{_show(table[key])} is outside the allowed range [{bounds[0]:g}, {bounds[1]:g}] {unit}".rstrip())
        return value

    def no_unknown(self, table: dict, allowed: set[str], where: str):
        for key in table:
            if key not in allowed:
                self.fail(f"{where}.{key}" if where else key,
                          f"unknown key; allowed: {', '.join(sorted(allowed))}")


def _show(value) -> str:
    return repr(value) if isinstance(value, str) else f"{value:g}"


def load_protocol(path: str | Path) -> Protocol:
    """Read and validate a protocol file."""
    path = Path(path)
    origin = str(path)
    try:
        data = tomllib.loads(path.read_text())
    except FileNotFoundError:
        raise InputError(f"{origin}: no such protocol file") from None
    except OSError as err:
        raise InputError(f"{origin}: cannot read the protocol file ({err.strerror})") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as err:
        raise InputError(f"{origin}: not valid TOML ({err})") from None
    return protocol_from_dict(data, origin=origin, base_dir=path.parent)


def protocol_from_dict(data: dict, origin: str = "<protocol>", base_dir: Path | None = None) -> Protocol:
    r = _Reader(origin)
    r.no_unknown(data, {"protocol", "step"}, "")
    head = data.get("protocol", {})
    if not isinstance(head, dict):
        r.fail("protocol", "must be a table")
    r.no_unknown(head, _PROTOCOL_KEYS, "protocol")
    steps_data = data.get("step")
    if not isinstance(steps_data, list) or not steps_data:
        r.fail("step", "at least one [[step]] table is required")
    sarcomere_um = r.quantity(head, "sarcomere_length", "protocol", "um", default=2.1, bounds=(0.5, 5.0))
    steps = tuple(_step(r, s, f"step[{i + 1}]", base_dir, sarcomere_um * 500.0) for i, s in enumerate(steps_data))
    name = head.get("name", "")
    if not isinstance(name, str):
        r.fail("protocol.name", "must be a string")
    return Protocol(
        steps=steps,
        name=name,
        pca=r.quantity(head, "pca", "protocol", "", default=4.5, bounds=(0.0, 14.0)),
        atp_mM=r.quantity(head, "atp", "protocol", "mM", default=5.0, bounds=(0.0, 100.0)),
        sarcomere_length_um=sarcomere_um,
        temperature_C=r.quantity(head, "temperature", "protocol", "degC", default=1.0, bounds=(-5.0, 40.0)),
        tension_floor=r.quantity(head, "tension_floor", "protocol", "", default=0.01, bounds=(0.0, 0.5)),
        source=origin,
    )


def _step(r: _Reader, table, where: str, base_dir: Path | None, half_sarcomere_nm: float | None = None):
    if not isinstance(table, dict):
        r.fail(where, "must be a table")
    kind = table.get("kind")
    if not isinstance(kind, str) or kind not in _STEP_KEYS:
        r.fail(f"{where}.kind", f"{kind!r} is not a step kind; allowed: {', '.join(_STEP_KEYS)}")
    r.no_unknown(table, _STEP_KEYS[kind] | {"kind"}, where)
    q = lambda key, unit, **kw: r.quantity(table, key, where, unit, **kw)  # noqa: E731
    if kind == "activate":
        return Activate(duration=q("duration", "ms", positive=True))
    if kind == "hold":
        return Hold(duration=q("duration", "ms", positive=True))
    if kind == "ramp":
        return Ramp(velocity=q("velocity", "nm/ms", bounds=(-MAX_SPEED_NM_MS, MAX_SPEED_NM_MS)),
                    duration=q("duration", "ms", positive=True))
    if kind == "length_step":
        amplitude = q("amplitude", "nm", bounds=(-MAX_STEP_AMPLITUDE_NM, MAX_STEP_AMPLITUDE_NM))
        if amplitude == 0:
            r.fail(f"{where}.amplitude", "must be non-zero (use a hold)")
        duration = q("duration", "ms", bounds=LENGTH_STEP_DURATION_MS)
        if speed_problem(QUINTIC_PEAK * amplitude / duration):
            r.fail(where, length_step_problem(amplitude, duration))
        return LengthStep(amplitude=amplitude, duration=duration,
                          recovery=q("recovery", "ms", default=50.0, positive=True))
    if kind == "length_trace":
        return _trace(r, table, where, base_dir)
    mass = table.get("mass", "proportional")
    duration = q("duration", "ms", positive=True)
    ramp = q("ramp", "ms", default=0.0, bounds=(0.0, 1e4))
    if ramp > duration:
        r.fail(f"{where}.ramp", f"{table['ramp']!r} is longer than the clamp's duration {table['duration']!r}")
    return LoadClamp(
        load=q("load", "", bounds=(0.0, 2.0)),
        ramp=ramp,
        duration=duration,
        mass=None if mass == "proportional" else q("mass", "", bounds=(0.0, 10.0)),
        viscosity=q("viscosity", "", default=0.0, bounds=(0.0, 100.0)),
        half_sarcomeres=q("muscle_length", "nm", default=10e6, bounds=(1e3, 1e9)) / (half_sarcomere_nm or HALF_SARCOMERE_NM),
    )


def _trace(r: _Reader, table: dict, where: str, base_dir: Path | None) -> LengthTrace:
    name = table.get("file")
    if not isinstance(name, str):
        r.fail(f"{where}.file", "required: a CSV with columns 'time [ms]' and 'length [nm]'")
    path = Path(name) if base_dir is None else base_dir / name
    try:
        rows = list(csv.DictReader(line for line in path.read_text().splitlines() if not line.startswith("#")))
    except FileNotFoundError:
        r.fail(f"{where}.file", f"no such file {str(path)!r}")
    except (OSError, UnicodeDecodeError) as err:
        r.fail(f"{where}.file", f"cannot read {str(path)!r} ({getattr(err, 'strerror', None) or err})")
    if rows == [] and path.read_text().strip():
        r.fail(f"{where}.file", f"{path}: has a header but no data rows")
    if not rows or not {"time [ms]", "length [nm]"} <= set(rows[0]):
        r.fail(f"{where}.file", f"{path}: needs columns 'time [ms]' and 'length [nm]'")
    try:
        time = tuple(float(row["time [ms]"]) for row in rows)
        length = tuple(float(row["length [nm]"]) for row in rows)
    except (TypeError, ValueError):
        r.fail(f"{where}.file", f"{path}: every time and length must be a number")
    if not all(math.isfinite(x) for x in time + length):
        r.fail(f"{where}.file", f"{path}: every time and length must be a finite number")
    if len(time) < 2 or time[0] != 0 or any(b <= a for a, b in zip(time, time[1:])):
        r.fail(f"{where}.file", f"{path}: times must start at 0 ms and increase")
    if length[0] != 0:
        r.fail(f"{where}.file", f"{path}: the length change must start at 0 nm")
    if any(abs(x) > 10 * MAX_STEP_AMPLITUDE_NM for x in length):
        r.fail(f"{where}.file", f"{path}: length changes beyond +/-{10 * MAX_STEP_AMPLITUDE_NM:g} nm are not supported")
    slopes = [(b - a) / (tb - ta) for a, b, ta, tb in zip(length, length[1:], time, time[1:])]
    fastest = max(range(len(slopes)), key=lambda i: abs(slopes[i]))
    problem = speed_problem(slopes[fastest])
    if problem:
        r.fail(f"{where}.file", f"{path}: from {time[fastest]:g} to {time[fastest + 1]:g} ms the trace moves at {problem}")
    return LengthTrace(time=time, length=length, source=str(path))
