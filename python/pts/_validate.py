"""Input checks shared by the public functions: numpy in, clear exceptions out.

Everything the Rust core receives has passed through here: float64, C-contiguous, finite,
of the right dimensionality. The core re-checks parameter ranges (it is the authority on them).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

_REAL_KINDS = "biuf"


def _numeric(x: Any, name: str) -> np.ndarray:
    if isinstance(x, (str, bytes)):
        raise TypeError(f"{name} must be a numeric array, got {type(x).__name__}")
    try:
        a = np.asarray(x)
    except ValueError as e:  # ragged nested sequences
        raise ValueError(f"{name} could not be read as an array: {e}") from None
    if a.dtype.kind not in _REAL_KINDS:
        raise TypeError(f"{name} must hold real numbers, got dtype {a.dtype}")
    return a


def _finite(a: FloatArray, name: str) -> FloatArray:
    if not np.isfinite(a).all():
        bad = int(np.flatnonzero(~np.isfinite(a.ravel()))[0])
        raise ValueError(f"{name} must be finite (no NaN or inf); first bad value at flat index {bad}")
    return a


def as_series(x: Any, name: str = "x") -> FloatArray:
    """A non-empty finite 1-D float64 C-contiguous copy/view of ``x``."""
    a = _numeric(x, name)
    if a.ndim != 1:
        raise ValueError(f"{name} must be 1-D (one channel), got shape {a.shape}")
    if a.size == 0:
        raise ValueError(f"{name} is empty")
    return _finite(np.ascontiguousarray(a, dtype=np.float64), name)


def as_recording(x: Any, name: str = "recording") -> FloatArray:
    """A samples × channels float64 array from a 2-D array, a 1-D array (one channel) or a
    sequence of equal-length 1-D arrays (one per channel). Finite; may have zero samples."""
    if hasattr(x, "data") and hasattr(x, "channel_names") and not isinstance(x, np.ndarray):
        x = x.data  # a Recording-like object
    if isinstance(x, Sequence) and not isinstance(x, (str, bytes)) and len(x) > 0 and all(
        np.ndim(c) == 1 for c in x
    ):
        lengths = {len(c) for c in x}
        if len(lengths) != 1:
            raise ValueError(f"{name}: channels have different lengths {sorted(lengths)}")
        a = np.column_stack([_numeric(c, f"{name} channel {i}") for i, c in enumerate(x)])
    else:
        a = _numeric(x, name)
    if a.ndim == 1:
        a = a[:, None]
    if a.ndim != 2:
        raise ValueError(f"{name} must be 2-D (samples × channels), got shape {a.shape}")
    if a.shape[1] == 0:
        raise ValueError(f"{name} has no channels")
    return _finite(np.ascontiguousarray(a, dtype=np.float64), name)


def as_symbols(s: Any, name: str = "sequence") -> IntArray:
    """A 1-D int64 symbol array from a str (code points), an ``Encoding`` (its codes),
    or an integer array-like. Empty is allowed; negative symbols are rejected."""
    codes = getattr(s, "codes", None)
    if codes is not None and not isinstance(s, np.ndarray):
        s = codes
    if isinstance(s, str):
        return np.fromiter((ord(c) for c in s), dtype=np.int64, count=len(s))
    if isinstance(s, bytes):
        return np.frombuffer(s, dtype=np.uint8).astype(np.int64)
    a = np.asarray(s)
    if a.size == 0:
        a = a.astype(np.int64)
    if a.dtype.kind not in "iu":
        raise TypeError(f"{name} must be a str or an integer array, got dtype {a.dtype}")
    if a.ndim != 1:
        raise ValueError(f"{name} must be 1-D, got shape {a.shape}")
    if a.size and a.min() < 0:
        raise ValueError(f"{name}: symbols must be >= 0, got {a.min()}")
    if a.dtype == np.uint64 and a.size and a.max() > np.iinfo(np.int64).max:
        raise ValueError(f"{name}: symbols must be < 2**32")
    return np.ascontiguousarray(a, dtype=np.int64)


def as_symbol_list(seqs: Any, name: str = "seqs") -> list[IntArray]:
    """A list of symbol arrays (see :func:`as_symbols`)."""
    if isinstance(seqs, (str, bytes, np.ndarray)) and np.ndim(seqs) < 2:
        raise TypeError(f"{name} must be a sequence of sequences, got {type(seqs).__name__}")
    try:
        items = list(seqs)
    except TypeError:
        raise TypeError(f"{name} must be a sequence of sequences, got {type(seqs).__name__}") from None
    fast = _int64_vectors(items)
    if fast is not None:
        return fast
    return [as_symbols(s, f"{name}[{i}]") for i, s in enumerate(items)]


def as_sequence_list(seqs: Any, name: str = "seqs") -> list[Any] | tuple[Any, ...]:
    """``seqs`` as a list or tuple of sequences, unconverted (the native LCS functions read
    each item; see :func:`as_symbols` for the forms). Refuses a single sequence."""
    if type(seqs) is list or type(seqs) is tuple:
        return seqs
    if isinstance(seqs, (str, bytes, np.ndarray)) and np.ndim(seqs) < 2:
        raise TypeError(f"{name} must be a sequence of sequences, got {type(seqs).__name__}")
    try:
        return list(seqs)
    except TypeError:
        raise TypeError(f"{name} must be a sequence of sequences, got {type(seqs).__name__}") from None


def _int64_vectors(items: list[Any]) -> list[IntArray] | None:
    """``items`` as they are when every one is (or is an Encoding of) a 1-D int64 array with no
    negative symbol — the common case (codes of encodings), checked in one vectorised pass
    instead of one numpy round trip per array. None: take the general path (it names the culprit)."""
    out = []
    for s in items:
        if type(s) is not np.ndarray:
            s = getattr(s, "codes", None)
            if type(s) is not np.ndarray:
                return None
        if s.dtype != np.int64 or s.ndim != 1:
            return None
        out.append(s if s.flags.c_contiguous else np.ascontiguousarray(s))
    if out and np.concatenate(out).min(initial=0) < 0:
        return None
    return out


def check_int(v: Any, name: str, minimum: int | None = None) -> int:
    """An ``int`` (not bool, not float) at least ``minimum``."""
    if isinstance(v, bool) or not isinstance(v, (int, np.integer)):
        raise TypeError(f"{name} must be an integer, got {type(v).__name__}")
    v = int(v)
    if minimum is not None and v < minimum:
        raise ValueError(f"{name} must be >= {minimum}, got {v}")
    if abs(v) >= 2**62:  # beyond any meaningful sample count; keeps the native conversion exact
        raise ValueError(f"{name} is out of range (|{name}| < 2**62), got {v}")
    return v


def check_scale(v: Any, name: str) -> float:
    """A finite, non-negative float."""
    if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)):
        raise TypeError(f"{name} must be a number, got {type(v).__name__}")
    v = float(v)
    if not (np.isfinite(v) and v >= 0):
        raise ValueError(f"{name} must be finite and >= 0, got {v}")
    return v
