"""LCS of phase transfer sequences: lengths, the subsequence, batches, eqs. (1) and (11).

A sequence is a ``str`` (one symbol per character), an integer array-like (symbols >= 0), or an
:class:`pts.Encoding` (its ``codes``).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from . import _core
from ._validate import IntArray, as_sequence_list, as_symbol_list, as_symbols, check_int


# |LCS(a, b)|: the native function itself (a Python wrapper would double the cost of the
# common single comparison of two strs). It reads strs, bytes, numpy integer arrays, lists and
# tuples of ints and Encodings natively; other input goes through _validate.as_symbols.
lcs_len = _core.lcs_len_any


def lcs(a: Any, b: Any) -> IntArray | str:
    """One longest common subsequence of ``a`` and ``b``: a ``str`` if both are ``str``,
    else an int64 array."""
    sub = _core.lcs(as_symbols(a, "a"), as_symbols(b, "b"))
    if isinstance(a, str) and isinstance(b, str):
        return "".join(chr(int(c)) for c in sub)
    return sub


def lcs_many(a: Any, seqs: Any) -> IntArray:
    """|LCS(a, s)| for every ``s`` in ``seqs``: int64 ``(len(seqs),)``."""
    return _core.lcs_many(as_symbols(a, "a"), as_symbol_list(seqs, "seqs"))


def lcs_matrix(seqs_a: Any, seqs_b: Any = None, *, threads: int | None = None) -> IntArray:
    """LCS lengths of every pair: int64 ``(len(seqs_a), len(seqs_b))``; ``seqs_b=None`` pairs
    ``seqs_a`` with itself. Rows are split over ``threads`` threads (``None``: all cores;
    matrices under 10,000 pairs or about 0.3 ms of work run on one). The sequences are read natively (strs, bytes,
    numpy integer arrays, lists of ints, Encodings); other forms go through
    _validate.as_symbols, item by item."""
    a = as_sequence_list(seqs_a, "seqs_a")
    b = None if seqs_b is None else as_sequence_list(seqs_b, "seqs_b")
    t = None if threads is None else check_int(threads, "threads", 1)
    return _core.lcs_matrix_any(a, b, threads=t)


def similarity_pts(reference: Any, current: Any) -> float:
    """g^P of paper eq. (11): |LCS(reference, current)| / |reference|, in [0, 1].

    Raises:
        ValueError: the reference is empty (the ratio is undefined).
    """
    return float(_core.similarity_pts(as_symbols(reference, "reference"), as_symbols(current, "current")))


def select_reference(seqs: Any) -> tuple[int, IntArray]:
    """Paper eq. (1): the demonstration with the largest Σ_{j≠i} |LCS(o_i, o_j)|.

    Returns:
        ``(index, scores)``: ties go to the lowest index; ``scores`` int64 ``(len(seqs),)``.
    """
    seqs_list = as_symbol_list(seqs, "seqs")
    if not seqs_list:
        raise ValueError("select_reference needs at least one sequence")
    i, scores = _core.select_reference(seqs_list)
    return int(i), np.asarray(scores)
