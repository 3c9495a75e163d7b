"""Names a package imports on first use (PEP 562), so that importing it costs nothing heavy."""

from __future__ import annotations

from importlib import import_module


def lazy_names(package: str, namespace: dict, names: dict[str, str]):
    """(``__getattr__``, ``__dir__``) for ``package``: ``names`` maps a public name to the module (relative
    to the package) that defines it; each is imported when first used, then kept in ``namespace``."""
    def __getattr__(name: str):
        if name not in names:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(import_module(names[name], package), name)
        namespace[name] = value  # the next access is a plain lookup
        return value

    def __dir__():
        return sorted(set(namespace) | set(names))

    return __getattr__, __dir__
