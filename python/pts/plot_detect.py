"""The figure of ``pts detect --plot``: each channel, its multi-scale score, the change points."""

from __future__ import annotations

from typing import Any


def plot_detection(rec: Any, res: Any, path: str, *, max_channels: int = 12) -> None:
    """Draws up to ``max_channels`` channels (signal above, RSST score below, change points as
    vertical lines; time in s) into ``path`` (PNG/PDF/SVG by suffix).

    Raises:
        ImportError: matplotlib is missing (``pip install 'pts[plot]'``).
    """
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        raise ImportError("pts detect --plot needs matplotlib: pip install 'pts[plot]'") from e
    k = min(rec.n_channels, max_channels)
    t = rec.times
    fig, axes = plt.subplots(2 * k, 1, figsize=(10, 1.6 * 2 * k), sharex=True, squeeze=False)
    for j in range(k):
        ax, ay = axes[2 * j, 0], axes[2 * j + 1, 0]
        ax.plot(t, rec.data[:, j], lw=0.8)
        ax.set_ylabel(rec.channel_names[j], fontsize=8)
        ay.plot(t, res.scores[:, j], lw=0.8, color="tab:orange")
        ay.set_ylabel("score", fontsize=8)
        ay.set_ylim(0, 1.05)
        for c in res.change_points.tolist():
            ax.axvline(t[c], color="k", lw=0.8, ls="--")
            ay.axvline(t[c], color="k", lw=0.8, ls="--")
    axes[-1, 0].set_xlabel("time [s]")
    fig.suptitle(f"change points ({res.change_points.size}, dashed) and multi-scale RSST score")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
