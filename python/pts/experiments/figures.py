"""Figures 3, 8(a) and 12(a) for the sit-up report (matplotlib, Agg, imported lazily).

matplotlib is optional: :func:`available` says whether it is installed; without it the
experiment writes every table and number and skips the figures.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path
from typing import Any

import numpy as np

from . import paper
from .analysis import mean_convergence, smooth
from .demonstration import DemoPhase


AXIS_LABELS = {"ED": "Euclidean, eq. (9)", "TW": "time warping, eq. (10)", "PTS": "PTS, eq. (11)"}


def available() -> bool:
    """Whether matplotlib can be imported."""
    return importlib.util.find_spec("matplotlib") is not None


def _plt() -> Any:
    import matplotlib

    matplotlib.use("Agg")  # no display: render to files only
    import matplotlib.pyplot as plt

    return plt


def fig8a(runs: dict[str, list[dict[str, Any]]], path: Path) -> None:
    """Episode return of each run (3-episode moving average), one panel per reward, mean convergence dotted."""
    plt = _plt()
    kinds = [k for k in paper.ALL_REWARDS if runs.get(k)]
    fig, axes = plt.subplots(len(kinds), 1, figsize=(6, 2.0 * len(kinds)), sharex=True, squeeze=False)
    for ax, kind in zip(axes[:, 0], kinds):
        for r in runs[kind]:
            ret = r["returns"]
            ax.plot(np.arange(1, len(ret) + 1), smooth(ret), lw=0.9)
        m = mean_convergence(runs[kind])
        if m is not None:
            ax.axvline(m, color="tab:blue", ls=":", lw=1.5)
        ax.set_ylabel("reward")
        ax.set_title(f"sub-goal reward: {paper.LABELS[kind]}", fontsize=9)
    axes[-1, 0].set_xlabel("episode")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def fig12a(rob: dict[str, Any], path: Path) -> None:
    """Similarity of TS ("with support") and SS ("without support") sit-ups to the reference, TS boundary dotted."""
    plt = _plt()
    fig, axes = plt.subplots(3, 1, figsize=(6, 5.5))
    rng = np.random.default_rng(0)  # vertical jitter, for visibility only
    for ax, m in zip(axes, ("ED", "TW", "PTS")):
        d = rob["measures"][m]
        ax.scatter(d["ts"], 1 + 0.15 * rng.standard_normal(len(d["ts"])), s=14, label="with support (TS)")
        ax.scatter(d["ss"], 0 + 0.15 * rng.standard_normal(len(d["ss"])), s=14, marker="x",
                   label="without support (SS)")
        ax.axvline(d["boundary"], color="green", ls=":", lw=1.5)
        ax.set_yticks([0, 1], ["SS", "TS"])
        ax.set_ylim(-0.8, 1.8)
        ax.set_xlim(0, 1.02)
        ax.set_xlabel(AXIS_LABELS[m], fontsize=9)
    axes[0].legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def sensor_label(spec: Any) -> str:
    """A row label: the spec's symbol and its sensor (name, else channel), e.g. ``"4  l_hip_pitch_enc"``."""
    what = spec.name or (str(spec.channel) if spec.channel is not None else "")
    return f"{spec.symbol}  {what}" if what else str(spec.symbol)


def wrapped_pts(string: str, n: int, width: int = 110) -> str:
    """``PTS (n): …`` broken into lines of at most ``width`` characters (between symbols)."""
    import textwrap

    return "\n".join(textwrap.wrap(f"PTS ({n}): {string}", width=width, break_long_words=True))


def fig3(demo: DemoPhase, path: Path, index: int | None = None) -> None:
    """Fig. 3-style: one demonstration's sensor signals, change scores, transitions and PTS string."""
    plt = _plt()
    i = demo.reference if index is None else index
    x, enc = demo.demos[i], demo.encodings[i]
    n = len(demo.specs)
    t = np.arange(x.shape[0]) / 200.0
    fig, axes = plt.subplots(n, 1, figsize=(7, 0.8 * n + 1.2), sharex=True)
    for k, (ax, spec) in enumerate(zip(axes, demo.specs)):
        sig = x[:, k]
        span = np.ptp(sig) or 1.0
        ax.plot(t, (sig - sig.min()) / span, color="0.3", lw=0.8)
        ax.plot(t, enc.scores[:, k], color="tab:orange", lw=0.8)
        for tt in enc.times[k]:
            ax.axvline(tt / 200.0, color="tab:red", lw=0.8)
        ax.set_yticks([])
        ax.set_ylabel(sensor_label(spec), rotation=0, ha="right", va="center", fontsize=7)
    axes[-1].set_xlabel("time (s)")
    fig.suptitle(f"TS demonstration {i}: signal (grey, rescaled to [0, 1]), change score (orange, [0, 1]), "
                 f"transitions (red)\n{wrapped_pts(enc.string, len(enc))}", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
