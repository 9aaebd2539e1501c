"""``Recording``: a 200 Hz multi-channel sensor log of one episode or demonstration.

Everything the PTS / ED / TW code needs: ``values`` (samples x channels,
float64), ``channel_names``, ``rate``, time stamps, and paper Table I's
symbol -> channel map. ``np.asarray(recording)`` gives ``values``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np


@dataclass(frozen=True)
class Recording:
    """A sensor log.

    Attributes:
        values: float64 (n_samples, n_channels), channel units (N, deg, deg/s).
        channel_names: column names, e.g. ``"l_hip_pitch_enc"``.
        times: (n_samples,) time stamps in s (episode time; a TS demo's first pull is at ``lead_s``).
        rate: sampling rate in Hz (200).
        symbols: paper Table I, ``{symbol: channel name}`` (sit-up set).
        kind: ``"ts"`` (teacher-supported) or ``"ss"`` (self-sustained).
        success: whether the robot was sitting at the end.
        meta: seed, actions, teacher pulls, torso lean trace, ...
    """

    values: np.ndarray
    channel_names: tuple[str, ...]
    times: np.ndarray
    rate: float
    symbols: dict[str, str]
    kind: str
    success: bool
    meta: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.values.ndim != 2 or self.values.shape[1] != len(self.channel_names):
            raise ValueError(
                f"values must be (n_samples, {len(self.channel_names)}), got {self.values.shape}"
            )
        if self.times.shape != (self.values.shape[0],):
            raise ValueError(f"times must be ({self.values.shape[0]},), got {self.times.shape}")

    def __len__(self) -> int:
        return int(self.values.shape[0])

    def __array__(self, dtype: Any = None, copy: Any = None) -> np.ndarray:
        return self.values if dtype is None else self.values.astype(dtype)

    def index(self, name: str) -> int:
        """Column index of channel ``name`` (ValueError naming the known channels if absent)."""
        try:
            return self.channel_names.index(name)
        except ValueError:
            raise ValueError(f"no channel {name!r}; channels: {list(self.channel_names)}") from None

    def channel(self, name: str) -> np.ndarray:
        """One channel's samples, shape (n_samples,)."""
        return self.values[:, self.index(name)]

    def select(self, names: list[str] | tuple[str, ...]) -> np.ndarray:
        """The named channels as (n_samples, len(names)), in that order."""
        return self.values[:, [self.index(n) for n in names]]

    def table_i(self) -> tuple[np.ndarray, tuple[str, ...]]:
        """The Table I channels (samples x 11) and their symbols, in table order."""
        syms = tuple(self.symbols)
        return self.select([self.symbols[s] for s in syms]), syms

    def save(self, path: str) -> None:
        """Write an ``.npz`` file that :meth:`load` reads back."""
        np.savez_compressed(
            path, values=self.values, times=self.times, rate=self.rate, kind=self.kind,
            success=self.success, channel_names=np.array(self.channel_names),
            symbols=np.array([list(kv) for kv in self.symbols.items()]),
        )

    @classmethod
    def load(cls, path: str) -> "Recording":
        """Read a file written by :meth:`save` (``meta`` is not stored)."""
        with np.load(path, allow_pickle=False) as z:
            return cls(
                values=z["values"].astype(np.float64), channel_names=tuple(str(s) for s in z["channel_names"]),
                times=z["times"], rate=float(z["rate"]), symbols={str(k): str(v) for k, v in z["symbols"]},
                kind=str(z["kind"]), success=bool(z["success"]),
            )
