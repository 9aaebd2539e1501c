"""The simulator's recording: a :class:`pts.Recording` with the episode's labels.

A 200 Hz multi-channel sensor log of one episode or demonstration, the same type every pts
function reads (``pts.encode``, ``pts.io.save``, the commands), plus what the simulator
knows about it: paper Table I's symbol -> channel map, the kind of motion and whether the
robot sat up. ``values``/``times``/``rate`` are kept as aliases of ``data``/``time``/``rate_hz``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..recording import Recording as BaseRecording


@dataclass(frozen=True, eq=False)
class Recording(BaseRecording):
    """A sensor log of the simulated iCub.

    Attributes (beyond :class:`pts.Recording`'s ``data`` (n_samples, n_channels) float64 in
    channel units (N, deg, deg/s), ``time`` (s; a TS demo's first pull is at ``lead_s``),
    ``rate_hz`` (200), ``channel_names`` and ``meta``):
        symbols: paper Table I, ``{symbol: channel name}`` (sit-up set).
        kind: ``"ts"`` (teacher-supported), ``"ss"`` (self-sustained), ``"rar"``, ``"replay"``.
        success: whether the robot was sitting at the end.
    """

    symbols: dict[str, str] = field(default_factory=dict)
    kind: str = ""
    success: bool = False

    @property
    def values(self) -> np.ndarray:
        """Alias of ``data``: (n_samples, n_channels) float64, read-only."""
        return self.data

    @property
    def rate(self) -> float:
        """Alias of ``rate_hz`` (Hz)."""
        return float(self.sample_rate_hz)

    def columns(self, names: list[str] | tuple[str, ...]) -> np.ndarray:
        """The named channels as a (n_samples, len(names)) array, in that order."""
        return self.data[:, [self.index(n) for n in names]]

    def table_i(self) -> tuple[np.ndarray, tuple[str, ...]]:
        """The Table I channels (samples x 11) and their symbols, in table order."""
        syms = tuple(self.symbols)
        return self.columns([self.symbols[s] for s in syms]), syms

    def save(self, path: str) -> None:
        """Write an ``.npz`` file that :meth:`load` (and ``pts.io.load``) reads back."""
        np.savez_compressed(
            path, values=self.data, times=self.times, rate=self.rate, kind=self.kind,
            success=self.success, channel_names=np.array(self.channel_names),
            symbols=np.array([list(kv) for kv in self.symbols.items()]),
        )

    @classmethod
    def load(cls, path: str) -> Recording:
        """Read a file written by :meth:`save` (``meta`` is not stored)."""
        with np.load(path, allow_pickle=False) as z:
            return cls(
                data=z["values"].astype(np.float64), channel_names=tuple(str(s) for s in z["channel_names"]),
                time=z["times"], rate_hz=float(z["rate"]), symbols={str(k): str(v) for k, v in z["symbols"]},
                kind=str(z["kind"]), success=bool(z["success"]),
            )
