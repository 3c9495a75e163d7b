"""numba when it is installed; plain Python otherwise (same results, slower)."""

from __future__ import annotations

try:
    from numba import njit as _numba_njit
except ImportError:  # pragma: no cover - numba is a dependency; this keeps the code importable
    _numba_njit = None


def njit(fn):
    """Compile ``fn`` in nopython mode (cached on disk), or return it unchanged without numba."""
    if _numba_njit is None:
        return fn
    return _numba_njit(cache=True)(fn)
