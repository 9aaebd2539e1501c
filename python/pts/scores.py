"""Change scores (RSST) and their peaks (phase transitions) for one channel."""

from __future__ import annotations

import inspect
from typing import Any, TypedDict, Unpack

import numpy as np

from . import _core
from ._validate import FloatArray, IntArray, as_series, check_int

L_RULES = ("tangent", "energy", "gap", "fixed")
SCORES = ("cos", "cos2", "angle")
WEIGHTS = ("eig", "sv", "uniform")
NOISE_FILTERS = ("signal", "score", "none")
SPREADS = ("std", "var")
NORMALIZATIONS = ("global", "local", "none")
METHODS = ("exact", "fast")


def _opt_int(v: Any, name: str) -> int | None:
    return None if v is None else check_int(v, name)


def _opt_float(v: Any, name: str) -> float | None:
    if v is None:
        return None
    if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)):
        raise TypeError(f"{name} must be a number or None, got {type(v).__name__}")
    return float(v)


def _opt_str(v: Any, name: str, allowed: tuple[str, ...]) -> str:
    if not isinstance(v, str):
        raise TypeError(f"{name} must be a str, one of {allowed}, got {type(v).__name__}")
    return v


class RsstOptions(TypedDict, total=False):
    """The keyword options of :func:`rsst` (and :class:`pts.RsstStream`, :class:`pts.SensorSpec`)."""

    g: int
    l_rule: str
    l_fixed: int | None
    l_max: int | None
    score: str
    weights: str
    noise_filter: str
    e_mu: float | None
    e_sigma: float | None
    spread: str
    normalize: str
    method: str
    fast_rank: int | None


def rsst_options(
    *,
    g: int = 0,
    l_rule: str = "tangent",
    l_fixed: int | None = None,
    l_max: int | None = None,
    score: str = "cos",
    weights: str = "eig",
    noise_filter: str = "signal",
    e_mu: float | None = None,
    e_sigma: float | None = None,
    spread: str = "std",
    normalize: str = "global",
    method: str = "exact",
    fast_rank: int | None = None,
) -> dict[str, Any]:
    """The RSST options (see :func:`rsst`) type-checked, as the mapping the Rust core reads.

    Ranges and option names are checked by the core, which names what is allowed.
    """
    return {
        "g": check_int(g, "g"),
        "l_rule": _opt_str(l_rule, "l_rule", L_RULES),
        "l_fixed": _opt_int(l_fixed, "l_fixed"),
        "l_max": _opt_int(l_max, "l_max"),
        "score": _opt_str(score, "score", SCORES),
        "weights": _opt_str(weights, "weights", WEIGHTS),
        "noise_filter": _opt_str(noise_filter, "noise_filter", NOISE_FILTERS),
        "e_mu": _opt_float(e_mu, "e_mu"),
        "e_sigma": _opt_float(e_sigma, "e_sigma"),
        "spread": _opt_str(spread, "spread", SPREADS),
        "normalize": _opt_str(normalize, "normalize", NORMALIZATIONS),
        "method": _opt_str(method, "method", METHODS),
        "fast_rank": _opt_int(fast_rank, "fast_rank"),
    }


def rsst(x: Any, n_r: int, n_c: int, **options: Unpack[RsstOptions]) -> FloatArray:
    """Robust singular spectrum transformation: a change score for every sample of ``x``.

    Implements ``docs/rsst.md`` exactly (the paper's Algorithm 2 made precise).

    Args:
        x: the series, shape ``(N,)``, any real dtype; converted to float64. Must be finite.
        n_r: window length (rows of each Hankel block), ``>= 2``.
        n_c: number of windows (columns of each block), ``>= 1``.
        g: gap between t and the first future window; ``>= -(n_r + n_c - 2)``. Default ``0``.
        l_rule: how many singular vectors to keep: ``"tangent"`` (σ_k ≥ mean σ, the paper's
            rule, the default), ``"energy"`` (95 % of Σσ), ``"gap"`` (largest drop), ``"fixed"``
            (``l_fixed``).
        l_fixed: the l of ``l_rule="fixed"``. Default ``None``.
        l_max: optional cap on l. Default ``None`` (no cap).
        score: per-vector score: ``"cos"`` (1 − cos θ, the default), ``"cos2"``, ``"angle"``
            (θ/(π/2)).
        weights: ``"eig"`` (σ², eq. 15, the default), ``"sv"`` (σ) or ``"uniform"``.
        noise_filter: eq. (16) on the input (``"signal"``, the default), on the score
            (``"score"``), or ``"none"``.
        e_mu, e_sigma: exponents of |Δmean| and |Δspread|. Default ``None``: 1, 1 under the
            signal filter, 1.5, 0 under the score filter.
        spread: ``"std"`` (the default) or ``"var"`` (ddof 0).
        normalize: ``"global"`` (÷ max, output in [0, 1], the default), ``"local"`` (÷ running max over
            ±(n_r + n_c) samples) or ``"none"``.
        method: ``"exact"`` (an eigendecomposition per block, the definition; the default) or ``"fast"``
            (approximate: within 0.01 of exact up to 40×40, by construction; above, the
            subspace iteration adds ≈ 1e-3, measured). Under the signal filter and global
            normalisation, fast mode skips the t whose filter factor |Δμ|^e_μ·|Δs|^e_σ keeps
            the score at most 0.01 of the maximum (x̂ ≤ 1, and the maximum is bounded from
            below by a first pass at the largest factors): those scores are 0, where the exact
            ones are ≤ 0.01, and only the blocks the other t read are decomposed. Up to
            min(n_r, n_c) = 40 those blocks are decomposed exactly, so every other score is
            exact mode's, bit for bit, and peaks above the 0.01 level are the same; above 40
            by a warm-started subspace iteration (``fast_rank`` vectors, one power and one
            Rayleigh–Ritz step per block, checked per block and solved exactly where the
            check fails; ≈ 1e-3 of exact). docs/speed.md has the measurements.
        fast_rank: basis size of the subspace iteration of ``method="fast"`` above 40×40
            (default ``None``: 4, clamped to min(n_r, n_c)); a block whose l rule keeps fast_rank or
            more vectors is solved exactly.

    Returns:
        float64 array of shape ``(N,)``; 0 outside the scored range
        ``n_r+n_c-1 <= t <= N-n_r-n_c+1-g`` (t is the boundary between x[t-1] and x[t]).

    Raises:
        ValueError: non-finite or empty ``x``, ``len(x) < 2*(n_r+n_c-1)+g``, a parameter out of
            range, an unknown option string, or ``l_fixed`` without ``l_rule="fixed"``.
        TypeError: a non-numeric ``x`` or a parameter of the wrong type.
    """
    xs = as_series(x, "x")
    return _core.rsst(xs, check_int(n_r, "n_r"), check_int(n_c, "n_c"), rsst_options(**options))


def _signature_with_options(fn: Any) -> inspect.Signature:
    """``fn``'s signature with its ``**options`` spelled out as the RSST options and their
    defaults (:func:`rsst_options`), for ``help()``, ``inspect`` and editors; type checkers read
    :class:`RsstOptions` from the annotation."""
    head = [p for p in inspect.signature(fn).parameters.values() if p.kind is not p.VAR_KEYWORD]
    return inspect.signature(fn).replace(parameters=[*head, *inspect.signature(rsst_options).parameters.values()])


rsst.__signature__ = _signature_with_options(rsst)  # type: ignore[attr-defined]


def find_transitions(y: Any, *, w: int, threshold: float = 0.1) -> IntArray:
    """Phase transitions: the peaks of a change score (paper Algorithm 1, binarisation).

    ``t`` is a transition iff ``y[t] > 0``, ``y[t] >= threshold * max(y)``, and ``y[t]`` is the
    maximum of ``y[t-w : t+w+1]`` (clipped), strictly greater than every earlier sample there,
    so a plateau counts once, at its first sample. With a locally normalised score this is the
    paper's "score equals 1"; the threshold removes ripples that global normalisation leaves.

    Args:
        y: change score, shape ``(N,)`` (e.g. from :func:`rsst`), finite.
        w: neighbourhood half width in samples, ``>= 1`` (pts uses the channel's ``n_r``).
        threshold: minimum height relative to ``max(y)``, in ``[0, 1]``.

    Returns:
        int64 sample indices, ascending.
    """
    ys = as_series(y, "y")
    thr = _opt_float(threshold, "threshold")
    assert thr is not None
    return _core.find_transitions(ys, w=check_int(w, "w", 1), threshold=thr)
