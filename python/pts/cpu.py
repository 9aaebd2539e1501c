"""Which instruction-set path the Rust core takes (AVX-512, AVX2, NEON or portable).

The environment variable ``PTS_SIMD`` (``avx512``, ``avx2``, ``neon``, ``portable``; unset or
``native`` for the CPU's best) caps the path for the whole process. It is read once, when pts is
imported, so set it before the import. Every path gives the same results to the last
bit; the setting exists to measure the paths against each other (``benches/compare.py``).
"""

from __future__ import annotations

import warnings

from . import _core


def simd_path() -> str:
    """The path the core's kernels take: ``"avx512"``, ``"avx2"``, ``"neon"`` or ``"portable"``."""
    return _core.simd_path()[0]


def simd_detected() -> str:
    """The best path this CPU supports (what ``simd_path`` gives without ``PTS_SIMD``)."""
    return _core.simd_path()[1]


def simd_paths() -> list[str]:
    """Every path this CPU can run, best first (the values ``PTS_SIMD`` may force)."""
    best = simd_detected()
    below = {"avx512": ["avx512", "avx2"], "avx2": ["avx2"], "neon": ["neon"], "portable": []}
    return below[best] + ["portable"]


def _warn_on_bad_setting() -> None:
    """Warns (once, at import) when ``PTS_SIMD`` is not a path name; the core then ignores it."""
    error = _core.simd_path()[2]
    if error is not None:
        warnings.warn(f"{error}; using the CPU's best path", RuntimeWarning, stacklevel=3)
