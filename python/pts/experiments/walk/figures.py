"""Figures 8(b) and 12(b) for the walk report (matplotlib, Agg)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from . import paper as walk_paper
from ..analysis import mean_convergence, smooth
from ..figures import AXIS_LABELS, _plt
from .analysis import REWARD_LABELS


def fig8b(runs: dict[str, list[dict[str, Any]]], path: Path) -> None:
    """Episode return of each run, 80-episode low-pass, one panel per reward, mean convergence dotted.

    As in the paper, runs that converged in fewer than 80 episodes and runs that did not converge are
    left out of the curves (each panel's title counts them); the dotted line averages all converged runs.
    """
    plt = _plt()
    kinds = [k for k in ("none", "PTS", "ED", "TW") if runs.get(k)]
    w = walk_paper.SMOOTH_EPISODES
    fig, axes = plt.subplots(len(kinds), 1, figsize=(6, 2.0 * len(kinds)), sharex=True, squeeze=False)
    for ax, kind in zip(axes[:, 0], kinds):
        shown = [r for r in runs[kind] if r["converged"] and r["speed"] >= w]
        for r in shown:
            ret = r["returns"]
            ax.plot(np.arange(1, len(ret) + 1), smooth(ret, w), lw=0.9)
        m = mean_convergence(runs[kind])
        if m is not None:
            ax.axvline(m, color="tab:blue", ls=":", lw=1.5)
        fast = sum(r["converged"] and r["speed"] < w for r in runs[kind])
        failed = sum(not r["converged"] for r in runs[kind])
        ax.set_ylabel("reward")
        ax.set_title(f"sub-goal reward: {REWARD_LABELS[kind]} ({len(shown)} shown; {fast} converged in < {w} "
                     f"episodes, {failed} not converged)", fontsize=8)
    axes[-1, 0].set_xlabel("episode")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def fig12b(rob: dict[str, Any], path: Path) -> None:
    """Similarity of the four walk groups to the reference under ED, TW and PTS; TS boundary dotted."""
    plt = _plt()
    groups = list(walk_paper.GROUPS)
    fig, axes = plt.subplots(3, 1, figsize=(6.5, 6.5))
    rng = np.random.default_rng(0)  # vertical jitter, for visibility only
    markers = {"good": "o", "bad": "s", "ss": "x", "failure": "v"}
    for ax, m in zip(axes, ("ED", "TW", "PTS")):
        d = rob["measures"][m]
        for y, g in enumerate(reversed(groups)):
            v = d["values"][g]
            ax.scatter(v, y + 0.12 * rng.standard_normal(len(v)), s=14, marker=markers[g], label=walk_paper.GROUPS[g])
        ax.axvline(d["boundary"], color="green", ls=":", lw=1.5)
        ax.set_yticks(range(len(groups)), [walk_paper.GROUPS[g].split(" (")[0] for g in reversed(groups)], fontsize=7)
        ax.set_ylim(-0.7, len(groups) - 0.3)
        ax.set_xlim(0, 1.02)
        ax.set_xlabel(AXIS_LABELS[m], fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
