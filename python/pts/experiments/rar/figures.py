"""Figures of the roll-and-rise analysis: Fig. 12(c) and similarity vs PTS length (matplotlib, Agg)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from ..figures import AXIS_LABELS, _plt

#: Row of each group in Fig. 12(c), bottom to top, with its label.
ROWS: dict[str, tuple[int, str]] = {"RAR": (0, "RAR"), "SS": (1, "without support (SS)"),
                                    "TS": (2, "with support (TS)")}


def fig12c(f: dict[str, Any], path: Path) -> None:
    """ED / TW / PTS similarity of TS, SS and RAR motions to the TS sit-up reference, TS boundary dotted."""
    plt = _plt()
    fig, axes = plt.subplots(3, 1, figsize=(6, 6))
    rng = np.random.default_rng(0)  # vertical jitter, for visibility only
    markers = {"TS": "o", "SS": "x", "RAR": "^"}
    for ax, m in zip(axes, ("ED", "TW", "PTS")):
        for name, g in f["groups"].items():
            row, label = ROWS.get(name, (len(ROWS), name))
            ax.scatter(g[m], row + 0.12 * rng.standard_normal(len(g[m])), s=16, marker=markers.get(name, "s"),
                       label=label)
        ax.axvline(f["boundary"][m], color="green", ls=":", lw=1.5)
        ax.set_yticks([r for r, _ in ROWS.values()], list(ROWS))
        ax.set_ylim(-0.7, 2.7)
        ax.set_xlim(0, 1.02)
        ax.set_xlabel(AXIS_LABELS[m], fontsize=9)
    axes[0].legend(fontsize=7, loc="upper right")
    fig.suptitle("Fig. 12(c): similarity to the TS sit-up reference", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def similarity_vs_length(f: dict[str, Any], random: dict[str, dict[str, Any]], path: Path) -> None:
    """Mean (± sd) PTS similarity of random strings vs their length, the real motions on top."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 4))
    for name, r in random.items():
        x, mu, sd = np.asarray(r["lengths"]), np.asarray(r["mean"]), np.asarray(r["std"])
        ax.plot(x, mu, lw=1.2, label=f"random transitions ({name})")
        ax.fill_between(x, mu - sd, mu + sd, alpha=0.2)
    markers = {"TS": "o", "SS": "x", "RAR": "^"}
    for name, g in f["groups"].items():
        ax.scatter(g["length"], g["PTS"], s=18, marker=markers.get(name, "s"), label=name, zorder=3)
    ax.axvline(f["reference_length"], color="0.5", ls="--", lw=1, label="|o_r|")
    ax.axhline(f["boundary"]["PTS"], color="green", ls=":", lw=1.5, label="TS boundary")
    ax.set_xlabel("PTS length |o_c| (symbols)")
    ax.set_ylabel("PTS similarity, eq. (11)")
    ax.set_ylim(0, 1.02)
    ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
