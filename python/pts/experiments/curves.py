"""Learning curves with confidence bands: the fraction of runs converged by each episode.

For N runs of one reward, the curve at episode e is the fraction of runs that had converged
within e episodes, with a 95 % Wilson score interval (a binomial proportion over the runs); the
curves of two rewards separate where their bands do. The figure is Fig. 8's question — how
fast does each reward learn — asked of many runs at once.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from . import paper

#: z of the two-sided 95 % interval.
Z95 = 1.959963984540054


def wilson_interval(k: np.ndarray, n: int, z: float = Z95) -> tuple[np.ndarray, np.ndarray]:
    """Wilson score interval of the proportions k/n (k an array of counts, n >= 1 trials): (lo, hi)."""
    if n < 1:
        raise ValueError(f"n must be >= 1, got {n}")
    p = np.asarray(k, dtype=float) / n
    denom = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    # Exactly 0 (1) at k = 0 (k = n), where centre ∓ half is so only up to rounding.
    lo = np.where(p == 0.0, 0.0, np.clip(centre - half, 0.0, 1.0))
    hi = np.where(p == 1.0, 1.0, np.clip(centre + half, 0.0, 1.0))
    return lo, hi


def convergence_curve(runs: Sequence[Mapping[str, Any]], max_episodes: int) -> dict[str, np.ndarray]:
    """Fraction of ``runs`` converged within e = 1 … ``max_episodes`` episodes, with its 95 % band.

    Returns:
        ``episode`` (1 … max_episodes), ``fraction``, ``lo``, ``hi``: float arrays (max_episodes,).
    """
    if not runs:
        raise ValueError("convergence_curve needs at least one run")
    e = np.arange(1, int(max_episodes) + 1)
    speeds = np.array([r["speed"] if r["converged"] else math.inf for r in runs], dtype=float)
    k = (speeds[None, :] <= e[:, None]).sum(axis=1)
    lo, hi = wilson_interval(k, len(runs))
    return {"episode": e.astype(float), "fraction": k / len(runs), "lo": lo, "hi": hi}


def fig_convergence(runs: Mapping[str, Sequence[Mapping[str, Any]]], max_episodes: int, path: Path,
                    title: str = "") -> None:
    """One curve per reward (:func:`convergence_curve`), its 95 % band shaded; written to ``path``."""
    from .figures import _plt

    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 3.6))
    for kind in [k for k in paper.ALL_REWARDS if runs.get(k)]:
        c = convergence_curve(runs[kind], max_episodes)
        line, = ax.step(c["episode"], c["fraction"], where="post", lw=1.4,
                        label=f"{paper.LABELS.get(kind, kind)} ({len(runs[kind])} runs)")
        ax.fill_between(c["episode"], c["lo"], c["hi"], step="post", alpha=0.18, color=line.get_color())
    ax.set_xlabel("episodes")
    ax.set_ylabel("runs converged")
    ax.set_ylim(0, 1.02)
    ax.set_xlim(1, max_episodes)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    if title:
        ax.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
