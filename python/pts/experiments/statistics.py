"""Statistics of learning runs a reviewer accepts: bootstrap confidence intervals and paired
Wilcoxon signed-rank tests against the runs without sub-goals (same seeds).

::

    stats = reward_statistics(runs, max_episodes=40, fast_episodes=14)
    stats["PTS"]["median"], stats["PTS"]["ci95_median"], stats["PTS"]["wilcoxon_p_vs_none"]
    print(format_statistics(stats))

A run's *episodes to convergence* is its ``speed`` when it converged and ``max_episodes`` (what
it used) when it did not, as in Table III. Rewards are paired with ``none`` run by run: run k of
every reward uses the same seed (common random numbers).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

#: Bootstrap resamples and their seed (fixed: the same runs give the same intervals).
N_BOOT = 10_000
BOOT_SEED = 0


def bootstrap_ci(values: Sequence[float], stat: Callable[[np.ndarray], Any] = np.median,
                 level: float = 0.95, n_boot: int = N_BOOT, seed: int = BOOT_SEED) -> list[float]:
    """Percentile bootstrap interval ``[lo, hi]`` of ``stat`` over ``values`` (≥ 1 value)."""
    x = np.asarray(values, dtype=float)
    if x.size == 0:
        raise ValueError("bootstrap_ci needs at least one value")
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, x.size, size=(n_boot, x.size))
    boots = np.asarray(stat(x[idx], axis=1), dtype=float)
    a = (1 - level) / 2
    return [float(np.quantile(boots, a)), float(np.quantile(boots, 1 - a))]


def _exact_wilcoxon_p(w_plus: float, n: int) -> float:
    """Two-sided exact p of the signed-rank statistic W+ for n untied non-zero differences."""
    counts = np.zeros(n * (n + 1) // 2 + 1)
    counts[0] = 1.0
    for r in range(1, n + 1):  # distribution of the sum of a random subset of ranks 1..n
        counts[r:] = counts[r:] + counts[:-r].copy()
    probs = counts / counts.sum()
    w = int(round(w_plus))
    lower = probs[: w + 1].sum()
    upper = probs[w:].sum()
    return float(min(1.0, 2 * min(lower, upper)))


def wilcoxon_signed_rank(x: Sequence[float], y: Sequence[float]) -> float:
    """Two-sided p-value of the Wilcoxon signed-rank test of paired ``x`` and ``y``.

    Zero differences are dropped (Wilcoxon's convention); exact distribution for up to 25
    untied differences, else the normal approximation with the tie correction. 1.0 when no
    difference is non-zero.
    """
    d = np.asarray(x, float) - np.asarray(y, float)
    if d.shape != np.asarray(y, float).shape:
        raise ValueError("x and y must have the same length")
    d = d[d != 0]
    n = d.size
    if n == 0:
        return 1.0
    a = np.abs(d)
    order = np.argsort(a, kind="mergesort")
    ranks = np.empty(n)
    sorted_a = a[order]
    i = 0
    tie_term = 0.0
    while i < n:  # average ranks of ties
        j = i
        while j + 1 < n and sorted_a[j + 1] == sorted_a[i]:
            j += 1
        ranks[order[i:j + 1]] = (i + j) / 2 + 1
        t = j - i + 1
        tie_term += t ** 3 - t
        i = j + 1
    w_plus = float(ranks[d > 0].sum())
    if n <= 25 and tie_term == 0:
        return _exact_wilcoxon_p(w_plus, n)
    mean = n * (n + 1) / 4
    var = n * (n + 1) * (2 * n + 1) / 24 - tie_term / 48
    if var <= 0:
        return 1.0
    z = (w_plus - mean) / math.sqrt(var)
    return float(min(1.0, math.erfc(abs(z) / math.sqrt(2))))


def episodes_used(runs: Sequence[dict[str, Any]], max_episodes: int) -> list[int]:
    """Episodes each run used: its ``speed`` if it converged, else ``max_episodes``."""
    return [int(r["speed"]) if r["converged"] else int(max_episodes) for r in runs]


def first_success(run: dict[str, Any], max_episodes: int) -> int:
    """The 1-based episode of ``run``'s first success; ``max_episodes`` + 1 if it had none."""
    for i, ok in enumerate(run.get("successes", [])):
        if ok:
            return i + 1
    return int(max_episodes) + 1


def reward_statistics(runs: dict[str, list[dict[str, Any]]], max_episodes: int,
                      fast_episodes: int) -> dict[str, dict[str, Any]]:
    """Per reward: ``n``, ``mean``, ``median``, ``ci95_mean``, ``ci95_median`` ([lo, hi]),
    ``success_rate``, ``fraction_under`` (converged within ``fast_episodes``) and, for every
    reward but ``none`` when the runs pair up: ``wilcoxon_p_vs_none``,
    ``median_paired_diff_vs_none`` (reward − none, episodes; negative = faster) and its
    ``ci95_median_paired_diff_vs_none``. Also ``median_first_success``: the median episode of a
    run's first success (runs without one count as ``max_episodes`` + 1), the part of learning a
    sub-goal reward must shorten before any success exists to rescale."""
    out: dict[str, dict[str, Any]] = {}
    base = episodes_used(runs.get("none", []), max_episodes)
    for reward, rs in runs.items():
        if not rs:
            continue
        used = episodes_used(rs, max_episodes)
        conv = [r for r in rs if r["converged"]]
        s: dict[str, Any] = {
            "n": len(used), "mean": float(np.mean(used)), "median": float(np.median(used)),
            "ci95_mean": bootstrap_ci(used, np.mean), "ci95_median": bootstrap_ci(used, np.median),
            "success_rate": len(conv) / len(rs),
            "fraction_under": sum(int(r["speed"]) <= fast_episodes for r in conv) / len(rs),
            "fast_episodes": fast_episodes,
            "median_first_success": float(np.median([first_success(r, max_episodes) for r in rs])),
        }
        if reward != "none" and base and len(base) == len(used):
            diff = np.asarray(used, float) - np.asarray(base, float)
            s["wilcoxon_p_vs_none"] = wilcoxon_signed_rank(used, base)
            s["median_paired_diff_vs_none"] = float(np.median(diff))
            s["ci95_median_paired_diff_vs_none"] = bootstrap_ci(diff, np.median)
        out[reward] = s
    return out


def format_statistics(stats: dict[str, dict[str, Any]]) -> str:
    """A compact text table of :func:`reward_statistics`."""
    head = (f"{'reward':<8}{'n':>5}{'mean':>8}{'median':>8}{'95% CI median':>17}{'success':>9}"
            f"{'fast':>7}{'Δmedian vs none':>17}{'Wilcoxon p':>12}")
    lines = [head]
    for reward, s in stats.items():
        lo, hi = s["ci95_median"]
        p = s.get("wilcoxon_p_vs_none")
        dm = s.get("median_paired_diff_vs_none")
        lines.append(
            f"{reward:<8}{s['n']:>5}{s['mean']:>8.1f}{s['median']:>8.1f}{f'[{lo:.1f}, {hi:.1f}]':>17}"
            f"{s['success_rate']:>9.2f}{s['fraction_under']:>7.2f}"
            f"{('' if dm is None else f'{dm:+.1f}'):>17}{('' if p is None else f'{p:.3g}'):>12}")
    return "\n".join(lines) + "\n"
