"""The sweep's summary figure: learning speed against each swept parameter, spread across seeds.

One column per swept parameter (the reward alone when nothing else is swept), one line per
reward: the median of the episodes used over the seeds (a failed run counts its max_episodes),
the 25-75 % band, every seed as a faint dot; below, the fraction of runs that converged. With
several parameters swept, each column pools the other parameters' values (``summary.csv`` and
``sweep.csv`` have every point separately).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..figures import _plt
from .table import episodes_used

COLORS = {"none": "0.35", "PTS": "tab:red", "ED": "tab:blue", "TW": "tab:green"}


def figure(names: Sequence[str], rows: Sequence[dict[str, Any]], path: Path, *, title: str = "") -> None:
    """Write the figure to ``path`` (PNG)."""
    plt = _plt()
    # Parameters held at one value are not axes of the figure (they are in the table).
    axes_names = [n for n in names if len({r[n] for r in rows}) > 1] or ["reward"]
    rewards = list(dict.fromkeys(r["reward"] for r in rows))
    fig, axs = plt.subplots(2, len(axes_names), figsize=(4.2 * len(axes_names), 5.6), squeeze=False,
                            sharex="col", gridspec_kw={"height_ratios": [3, 1.3]})
    for j, name in enumerate(axes_names):
        top, bottom = axs[0][j], axs[1][j]
        xs = list(dict.fromkeys(r[name] for r in rows))
        numeric = name != "reward" and all(isinstance(x, (int, float)) for x in xs)
        xs = sorted(xs) if numeric else xs
        pos = {x: (float(x) if numeric else float(i)) for i, x in enumerate(xs)}
        for k, reward in enumerate(rewards if name != "reward" else [None]):
            sel = [r for r in rows if reward is None or r["reward"] == reward]
            shift = 0.0 if numeric or reward is None else (k - (len(rewards) - 1) / 2) * 0.08
            med, lo, hi, conv, at = [], [], [], [], []
            for x in xs:
                used = np.array([episodes_used(r) for r in sel if r[name] == x], dtype=float)
                if used.size == 0:
                    continue
                at.append(pos[x] + shift)
                q = np.percentile(used, [25, 50, 75])
                lo.append(q[0])
                med.append(q[1])
                hi.append(q[2])
                conv.append(np.mean([r["converged"] for r in sel if r[name] == x]))
                top.scatter(np.full(used.size, pos[x] + shift), used, s=8, alpha=0.25,
                            color=COLORS.get(reward or "", "0.3"), linewidths=0)
            color = COLORS.get(reward or "", "0.2")
            lbl = reward if reward is not None else "median, 25-75 %"
            top.plot(at, med, "o-" if numeric else "o", color=color, label=lbl, lw=1.6, ms=4)
            if numeric:
                top.fill_between(at, lo, hi, color=color, alpha=0.15, lw=0)
            else:  # categories: no band between them, a bar at each
                top.errorbar(at, med, yerr=[np.subtract(med, lo), np.subtract(hi, med)], fmt="none",
                             ecolor=color, elinewidth=6, alpha=0.3)
            bottom.plot(at, conv, "o-" if numeric else "o", color=color, lw=1.2, ms=3)
        top.set_ylabel("episodes used (median, 25-75 %)" if j == 0 else "")
        top.set_title(f"vs {name}" + (" (other parameters pooled)" if len(axes_names) > 1 else ""), fontsize=9)
        bottom.set_ylim(-0.05, 1.05)
        bottom.set_ylabel("converged" if j == 0 else "")
        bottom.set_xlabel(name)
        if not numeric:
            bottom.set_xticks([pos[x] for x in xs], [str(x) for x in xs])
        if j == 0:
            top.legend(fontsize=8, title="reward" if name != "reward" else None, title_fontsize=8)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
