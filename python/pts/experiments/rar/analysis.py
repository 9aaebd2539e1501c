"""The numbers of Fig. 12(c), Table IV's RAR column and the random-sequence test (Sec. IV-3).

Fig. 12(c): the ED, TW and PTS similarity of each roll-and-rise (RAR) trial, each TS sit-up
and each SS sit-up to the TS sit-up reference; the TS boundary is the least similar TS
demonstration (reference excluded), as in :func:`pts.experiments.analysis.robustness`.

The paper explains RAR's high PTS similarity by its longer PTS (45.67 vs 35.39 symbols):
g^P = |LCS(o_r, o_c)| / |o_r| grows with |o_c|, and "a noisy motion that randomly generates
phase transitions at each sensor over a long period may yield a similarity close to 1".
:func:`random_sequence_similarity` measures that: the similarity to the reference of random
symbol strings of growing length.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from ...sequences import lcs_many
from ..analysis import similarities
from ..demonstration import DemoPhase

#: The paper's Table IV: PTS length (average, "variance" as printed).
PAPER_TABLE_IV: dict[str, tuple[float, float]] = {"TS": (35.39, 6.63), "SS": (29.0, 7.4), "RAR": (45.67, 12.22)}
#: Fig. 12(c) as the text reads it: RAR inside the TS boundary under PTS (minimum 0.7; boundary
#: 0.35), outside under ED and TW (TW ~ 0).
PAPER_FIG_12C: dict[str, dict[str, Any]] = {
    "ED": {"rar_inside": False},
    "TW": {"rar_inside": False, "rar_approx": 0.0},
    "PTS": {"rar_inside": True, "rar_min": 0.7, "boundary": 0.35},
}
MEASURES: tuple[str, ...] = ("ED", "TW", "PTS")


def fig12c(demo: DemoPhase, groups: Mapping[str, Sequence[np.ndarray]]) -> dict[str, Any]:
    """Similarity of every motion to the reference, per group, and each group's share inside.

    Args:
        demo: the TS sit-up demonstration phase (reference, specs, c^E, c^T).
        groups: name -> motions, each (samples, 11) Table I channels in spec order, sensor
            units, 200 Hz (e.g. ``{"SS": [...], "RAR": [...]}``). "TS" is added: the
            demonstrations without the reference.

    Returns:
        ``{"groups": {name: {"ED": [...], "TW": [...], "PTS": [...], "length": [...]}},
        "boundary": {measure: float}, "inside": {name: {measure: fraction}}, "paper": ...}``.
    """
    ts = [d for j, d in enumerate(demo.demos) if j != demo.reference]
    out_groups: dict[str, dict[str, list[float]]] = {}
    for name, motions in {"TS": ts, **groups}.items():
        rows = [similarities(demo, m) for m in motions]
        out_groups[name] = {k: [float(r[k]) for r in rows] for k in (*MEASURES, "length")}
    boundary = {m: (min(out_groups["TS"][m]) if out_groups["TS"][m] else float("nan")) for m in MEASURES}
    inside = {
        name: {m: (float(np.mean([v >= boundary[m] for v in g[m]])) if g[m] else None) for m in MEASURES}
        for name, g in out_groups.items() if name != "TS"
    }
    return {"groups": out_groups, "boundary": boundary, "inside": inside, "paper": PAPER_FIG_12C,
            "reference_length": int(demo.reference_codes.size)}


def length_stats(lengths: Sequence[int]) -> dict[str, float | int | None]:
    """n, mean, variance (ddof 1), standard deviation of PTS lengths (symbols)."""
    a = np.asarray(lengths, dtype=np.float64)
    if a.size == 0:
        return {"n": 0, "mean": None, "var": None, "std": None}
    var = float(a.var(ddof=1)) if a.size > 1 else 0.0
    return {"n": int(a.size), "mean": float(a.mean()), "var": var, "std": float(np.sqrt(var))}


def table_iv(lengths: Mapping[str, Sequence[int]]) -> dict[str, dict[str, Any]]:
    """Table IV's TS / SS / RAR columns: our length statistics next to the paper's."""
    out = {}
    for name, x in lengths.items():
        mean, var = PAPER_TABLE_IV.get(name, (None, None))
        out[name] = length_stats(x) | {"paper_mean": mean, "paper_variance": var}
    return out


def random_sequence_similarity(
    reference: np.ndarray,
    lengths: Sequence[int],
    *,
    n_symbols: int,
    per_length: int = 200,
    seed: int = 0,
    weights: np.ndarray | None = None,
) -> dict[str, Any]:
    """g^P of random PTS strings of each length against ``reference`` (eq. 11).

    A random string of length L has L phase transitions, each at a sensor drawn independently
    (uniformly, or by ``weights``): the paper's "noisy motion that randomly generates phase
    transitions at each sensor".

    Args:
        reference: o_r, int64 codes (n_ref,) in ``range(n_symbols)``.
        lengths: the string lengths L to try (each >= 0).
        n_symbols: alphabet size (11 for Table I).
        per_length: random strings per length.
        seed: the generator's seed (same seed, same numbers).
        weights: optional symbol probabilities, (n_symbols,), summing to 1.

    Returns:
        ``{"lengths": [...], "mean": [...], "std": [...], "min": [...], "max": [...],
        "per_length": int, "reference_length": int}`` (similarities in [0, 1]).
    """
    ref = np.asarray(reference, dtype=np.int64)
    if ref.size == 0:
        raise ValueError("the reference PTS is empty")
    if per_length < 1:
        raise ValueError(f"per_length must be >= 1, got {per_length}")
    rng = np.random.default_rng(seed)
    p = None if weights is None else np.asarray(weights, dtype=np.float64)
    out: dict[str, Any] = {"lengths": [], "mean": [], "std": [], "min": [], "max": [],
                           "per_length": int(per_length), "reference_length": int(ref.size)}
    for L in lengths:
        if L < 0:
            raise ValueError(f"lengths must be >= 0, got {L}")
        seqs = [rng.choice(n_symbols, size=int(L), p=p).astype(np.int64) for _ in range(per_length)]
        sim = lcs_many(ref, seqs).astype(np.float64) / ref.size
        out["lengths"].append(int(L))
        for k, f in (("mean", np.mean), ("std", np.std), ("min", np.min), ("max", np.max)):
            out[k].append(float(f(sim)))
    return out


def symbol_frequencies(codes: Sequence[np.ndarray], n_symbols: int) -> np.ndarray:
    """Relative frequency of each symbol over ``codes`` (n_symbols,), uniform if there are none."""
    counts = np.zeros(n_symbols)
    for c in codes:
        counts += np.bincount(np.asarray(c, dtype=np.int64), minlength=n_symbols)[:n_symbols]
    return counts / counts.sum() if counts.sum() > 0 else np.full(n_symbols, 1.0 / n_symbols)


def length_matched(
    f: dict[str, Any],
    reference: np.ndarray,
    mixes: dict[str, np.ndarray],
    *,
    n_symbols: int,
    per_length: int = 200,
    seed: int = 0,
) -> list[dict[str, Any]]:
    """Each motion of :func:`fig12c`'s groups next to random strings of its own PTS length.

    Args:
        f: the result of :func:`fig12c`.
        reference: o_r, int64 codes.
        mixes: group name -> symbol probabilities (n_symbols,) of that group's motions.

    Returns:
        One row per motion: group, index, length, pts (its similarity), random_uniform and
        random_mix (mean similarity of ``per_length`` random strings of that length).
    """
    rows = []
    for k, (name, g) in enumerate(f["groups"].items()):
        for i, (L, s) in enumerate(zip(g["length"], g["PTS"])):
            uni = random_sequence_similarity(reference, [int(L)], n_symbols=n_symbols, per_length=per_length,
                                             seed=seed + 7919 * k + i)
            mix = random_sequence_similarity(reference, [int(L)], n_symbols=n_symbols, per_length=per_length,
                                             seed=seed + 7919 * k + i, weights=mixes.get(name))
            rows.append({"group": name, "index": i, "length": int(L), "pts": float(s),
                         "random_uniform": uni["mean"][0], "random_mix": mix["mean"][0]})
    return rows


def length_only_model(
    n_ref: int,
    lengths: Sequence[int],
    *,
    n_symbols: int,
    n_refs: int = 30,
    per_length: int = 40,
    seed: int = 0,
) -> dict[str, Any]:
    """Expected g^P when both the reference and the motion are random strings (uniform symbols).

    What the paper's explanation predicts from the PTS lengths alone: e.g. a 46-symbol motion
    against a 35-symbol reference (Table IV's RAR and TS means). ``n_refs`` random references
    of length ``n_ref``, ``per_length`` random motions per length each.

    Returns:
        ``{"n_ref": int, "lengths": [...], "mean": [...]}``.
    """
    if n_ref < 1:
        raise ValueError(f"n_ref must be >= 1, got {n_ref}")
    rng = np.random.default_rng(seed)
    means = []
    for k in range(n_refs):
        ref = rng.integers(0, n_symbols, int(n_ref)).astype(np.int64)
        means.append(random_sequence_similarity(ref, lengths, n_symbols=n_symbols, per_length=per_length,
                                                seed=seed + 1 + k)["mean"])
    return {"n_ref": int(n_ref), "lengths": [int(x) for x in lengths], "mean": np.mean(means, axis=0).tolist()}
