"""Pictures of what PTS sees (needs matplotlib: ``pip install 'pts[plot]'``).

* :func:`plot_recording` — paper Fig. 3 style: per sensor its signal, its change score, the
  detected transitions, and underneath the PTS string laid along the time axis.
* :func:`plot_similarity_matrix` — the PTS similarity of many trials to each other.

Figures are drawn with the Agg canvas on a bare ``matplotlib.figure.Figure`` (no pyplot, no
global backend change), so this works without a display and leaves a user's pyplot alone.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ._validate import FloatArray
from .encoding import Encoding, encode, resolve_channels
from .recording import Recording
from .spec import SensorSpec


def _figure(width: float, height: float) -> Any:
    try:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
    except ImportError:
        raise ImportError("plotting needs matplotlib: pip install 'pts[plot]'") from None
    fig = Figure(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _save(fig: Any, path: str | Path | None) -> None:
    if path is not None:
        fig.savefig(path, dpi=120)


def plot_recording(
    rec: Recording,
    specs: Sequence[SensorSpec],
    *,
    encoding: Encoding | None = None,
    path: str | Path | None = None,
    title: str | None = None,
) -> Any:
    """Fig. 3-style figure of one recording: one panel per spec and a PTS strip.

    Each panel shows the channel's signal (left axis, channel units), its normalised RSST change
    score (right axis, 0..1, shaded), the peak threshold (dotted) and the transitions (dashed
    verticals); the bottom strip writes each symbol at its transition time (s).

    Args:
        encoding: ``pts.encode(rec, specs)`` if already computed.
        path: write the figure there (format from the suffix: .png, .pdf, .svg).

    Returns:
        the ``matplotlib.figure.Figure``.
    """
    x, specs = resolve_channels(rec, specs, None)
    enc = encoding if encoding is not None else encode(rec, specs)
    t = rec.times
    n = len(specs)
    fig = _figure(9.0, 1.25 * n + 1.2)
    axes = fig.subplots(n + 1, 1, sharex=True, gridspec_kw={"height_ratios": [1.0] * n + [0.6]})
    for k, (spec, ax) in enumerate(zip(specs, axes[:-1])):
        ax.plot(t, x[:, k], color="C0", lw=0.9)
        label = spec.name or (str(spec.channel) if spec.channel is not None else "")
        ax.set_ylabel(spec.symbol, rotation=0, ha="right", va="center", fontsize=11, fontweight="bold")
        ax.text(0.005, 0.95, label, transform=ax.transAxes, ha="left", va="top", fontsize=7, color="0.3")
        sx = ax.twinx()
        sx.fill_between(t, enc.scores[:, k], color="C1", alpha=0.3, lw=0)
        sx.plot(t, enc.scores[:, k], color="C1", lw=0.7)
        sx.axhline(spec.threshold, color="C1", ls=":", lw=0.7)
        sx.set_ylim(0, 1.05)
        sx.tick_params(labelsize=6)
        ax.set_zorder(sx.get_zorder() + 1)  # the signal over the shaded score
        ax.patch.set_visible(False)
        for tt in enc.times[k]:
            ax.axvline(t[tt], color="C3", ls="--", lw=0.9)
        ax.tick_params(labelsize=7)
    strip = axes[-1]
    strip.set_yticks([])
    strip.set_ylim(0, 1)
    strip.set_ylabel("PTS", rotation=0, ha="right", va="center", fontsize=9)
    # Symbols of near-simultaneous events are stacked on three rows so they stay legible.
    gap = 0.015 * (float(t[-1] - t[0]) if len(t) > 1 else 1.0)
    level, last = 0, -np.inf
    for c, k in zip(enc.codes, enc.event_times):
        level = (level + 1) % 3 if t[k] - last < gap else 0
        last = t[k]
        strip.axvline(t[k], color="0.85", lw=0.6)
        strip.text(t[k], 0.78 - 0.28 * level, enc.symbols[int(c)], ha="center", va="center",
                   fontsize=9, fontweight="bold")
    strip.set_xlabel("time (s)")
    if len(t) > 1:
        strip.set_xlim(t[0], t[-1])
    fig.suptitle(title or f"PTS {enc.string or '(no transitions)'}", fontsize=10)
    _save(fig, path)
    return fig


def plot_similarity_matrix(
    matrix: FloatArray,
    labels: Sequence[str],
    *,
    reference: int | None = None,
    path: str | Path | None = None,
    title: str = "PTS similarity |LCS| / |o_row|",
) -> Any:
    """A heat map of an ``(n, n)`` similarity matrix (row = reference, column = compared trial),
    values written in the cells when n <= 20; the ``reference`` row/column is outlined."""
    m = np.asarray(matrix, dtype=np.float64)
    if m.ndim != 2 or m.shape[0] != m.shape[1] or m.shape[0] != len(labels):
        raise ValueError(f"matrix must be (n, n) with n = {len(labels)} labels, got {m.shape}")
    n = m.shape[0]
    size = min(3.0 + 0.45 * n, 16.0)
    fig = _figure(size + 1.2, size)
    ax = fig.subplots()
    im = ax.imshow(m, vmin=0.0, vmax=1.0, cmap="viridis")
    fig.colorbar(im, ax=ax, shrink=0.8)
    ticks = np.arange(n)
    ax.set_xticks(ticks, labels=list(labels), rotation=90, fontsize=7)
    ax.set_yticks(ticks, labels=list(labels), fontsize=7)
    if n <= 20:
        for i in range(n):
            for j in range(n):
                ax.text(j, i, f"{m[i, j]:.2f}", ha="center", va="center", fontsize=6,
                        color="white" if m[i, j] < 0.6 else "black")
    if reference is not None:
        ax.axhspan(reference - 0.5, reference + 0.5, fill=False, ec="red", lw=1.2)
        ax.axvspan(reference - 0.5, reference + 0.5, fill=False, ec="red", lw=1.2)
    ax.set_xlabel("compared trial")
    ax.set_ylabel("reference trial")
    ax.set_title(title, fontsize=10)
    _save(fig, path)
    return fig
