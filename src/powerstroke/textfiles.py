"""Reading the JSON and TOML that users write (protocols, sweep specs, parameter files), with the limits
every such file shares: a key appears once (JSON's last-wins is refused, as TOML refuses it), tables and
lists nest at most ``MAX_DEPTH`` levels (a file nested 100,000 deep is refused, not a RecursionError), and
an integer is at most ``MAX_INT`` (an integer of 400 digits cannot become a float). Every error is an
InputError naming the file (and the key where there is one)."""

from __future__ import annotations

import json
import tomllib

from .errors import InputError

MAX_DEPTH = 32  #: levels of tables and lists; powerstroke's deepest file (a protocol's pca_steps) has 4
MAX_INT = 10**308  #: larger integers are not finite as floats


class _Duplicate(ValueError):
    def __init__(self, key: str):
        super().__init__(key)
        self.key = key


def _unique(pairs):
    table = {}
    for key, value in pairs:
        if key in table:
            raise _Duplicate(key)
        table[key] = value
    return table


def read_json(text: str, origin: str):
    """``text`` as JSON: duplicate keys, deep nesting and huge integers refused in one line naming ``origin``."""
    try:
        data = json.loads(text, object_pairs_hook=_unique)
    except _Duplicate as err:
        raise InputError(f"{origin}: {err.key}: duplicate key; each key may appear once in a table") from None
    except RecursionError:
        raise _too_deep(origin) from None
    except json.JSONDecodeError as err:
        raise InputError(f"{origin}: not valid JSON ({err})") from None
    except ValueError as err:  # an integer of more than 4300 digits
        raise InputError(f"{origin}: not valid JSON ({err})"[:300]) from None
    check_limits(data, origin)
    return data


def read_toml(text: str, origin: str):
    """``text`` as TOML (tomllib refuses duplicate keys), with read_json's limits on nesting and integers."""
    try:
        data = tomllib.loads(text)
    except RecursionError:
        raise _too_deep(origin) from None
    except tomllib.TOMLDecodeError as err:
        raise InputError(f"{origin}: not valid TOML ({err})") from None
    except ValueError as err:  # an integer of more than 4300 digits
        raise InputError(f"{origin}: not valid TOML ({err})"[:300]) from None
    check_limits(data, origin)
    return data


def _too_deep(origin: str) -> InputError:
    return InputError(f"{origin}: nested too deeply; tables and lists nest at most {MAX_DEPTH} levels")


def check_limits(data, origin: str) -> None:
    """Refuse nesting deeper than MAX_DEPTH and integers beyond MAX_INT (walked without recursion)."""
    stack = [(data, "", 0)]
    while stack:
        value, where, depth = stack.pop()
        if isinstance(value, dict):
            items = value.items()
        elif isinstance(value, list):
            items = ((f"[{i + 1}]", v) for i, v in enumerate(value))
        else:
            if isinstance(value, int) and not isinstance(value, bool) and abs(value) > MAX_INT:
                raise InputError(f"{origin}: {where.lstrip('.') or 'value'}: an integer of {len(str(abs(value)))} "
                                 f"digits is too large; numbers must be finite (at most about 1e308)")
            continue
        if depth >= MAX_DEPTH:
            raise _too_deep(origin)
        for key, v in items:
            stack.append((v, f"{where}{key}" if key.startswith("[") else f"{where}.{key}", depth + 1))
