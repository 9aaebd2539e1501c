"""Sub-goal values g(s) of paper eqs. (9)–(11), measured on an episode's recording.

Each sub-goal maps a recording (samples × channels, at the environment's rate) and the
sample counts ``ends[k]`` at which the agent reached its states to g(s_k): the similarity
of the recording's prefix ``recording[:ends[k]]`` to a reference demonstration. A prefix
with no samples has g = NaN (eq. 7 never reads g of the start state).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Protocol

import numpy as np

from ..baselines import similarity_ed, similarity_tw
from ..encoding import encode_prefixes
from ..sequences import lcs_many
from ..spec import SensorSpec

Channels = Sequence[int | str] | None


class SubGoal(Protocol):
    """What the episode runner needs from a sub-goal: a name and g at given prefix ends."""

    name: str

    def values(self, recording: Any, ends: Sequence[int], channel_names: Sequence[str] | None = None) -> np.ndarray:
        """g at each prefix end, float64 ``(len(ends),)``."""
        ...


def select_channels(recording: Any, channels: Channels, channel_names: Sequence[str] | None) -> np.ndarray:
    """Columns ``channels`` (indices, or names looked up in ``channel_names``) of a
    samples × channels recording, as float64 (N, len(channels)); all columns for None."""
    x = np.asarray(recording, dtype=np.float64)
    if x.ndim != 2:
        raise ValueError(f"recording must be 2-D (samples × channels), got shape {x.shape}")
    if channels is None:
        return x
    cols = []
    for c in channels:
        if isinstance(c, str):
            if channel_names is None:
                raise ValueError(f"channel {c!r} is a name, but the recording has no channel names")
            names = list(channel_names)
            if c not in names:
                raise ValueError(f"no channel {c!r}; channels: {names}")
            cols.append(names.index(c))
        else:
            cols.append(int(c))
    return x[:, cols]


class _Distance:
    """Shared part of g^E and g^T: a reference, a scale and a channel selection."""

    name = ""

    def __init__(self, reference: Any, scale: float, channels: Channels = None) -> None:
        self.reference = np.asarray(reference, dtype=np.float64)
        if self.reference.ndim != 2 or self.reference.shape[0] == 0:
            raise ValueError(f"reference must be 2-D (samples × channels) with samples, got {self.reference.shape}")
        if not scale >= 0 or not np.isfinite(scale):
            raise ValueError(f"scale must be finite and >= 0, got {scale!r}")
        self.scale = float(scale)
        self.channels = None if channels is None else tuple(channels)

    def _similarity(self, prefix: np.ndarray) -> float:
        raise NotImplementedError

    def values(self, recording: Any, ends: Sequence[int], channel_names: Sequence[str] | None = None) -> np.ndarray:
        """g at each prefix end, float64 ``(len(ends),)``; NaN for an empty prefix."""
        x = select_channels(recording, self.channels, channel_names)
        return np.array([self._similarity(x[: int(e)]) if int(e) > 0 else np.nan for e in ends])


class EuclideanSubGoal(_Distance):
    """g^E, eq. (9): 1 / (1 + c^E Σ_i ‖x_i^c(t) − x_i^r(t)‖) over the common span [t_s, t].

    Args:
        reference: the reference demonstration's channels, (N_r, C), sensor units.
        scale: c^E, in 1 / (sensor units).
        channels: the C columns of an episode's recording to compare (names or indices).
    """

    name = "ED"

    def _similarity(self, prefix: np.ndarray) -> float:
        return similarity_ed(self.reference, prefix, c_e=self.scale)


class TimeWarpSubGoal(_Distance):
    """g^T, eq. (10): 1 / (1 + c^T Σ_i DTW(x_i^c(t), x_i^r(t_e^r))), the prefix against the whole reference.

    Args:
        reference, scale (c^T), channels: as :class:`EuclideanSubGoal`.
        window: Sakoe–Chiba half width in samples (None: unconstrained), see :func:`pts.dtw`.
    """

    name = "TW"

    def __init__(self, reference: Any, scale: float, channels: Channels = None, *, window: int | None = None) -> None:
        super().__init__(reference, scale, channels)
        self.window = window

    def _similarity(self, prefix: np.ndarray) -> float:
        return similarity_tw(self.reference, prefix, c_t=self.scale, window=self.window)


class PTSSubGoal:
    """g^P, eq. (11): |LCS(o_r, o_c(t))| / |o_r|, o_c(t) the PTS of the recording's prefix.

    One RSST per channel per episode (:func:`pts.encode_prefixes`), whatever the number of ends.
    With another PTS variant (:mod:`pts.variants`), g^P = ``variants.similarity(o_r, o_c(t))``,
    each prefix encoded with that variant.

    Args:
        reference: o_r: for ``variant="paper"`` the reference PTS codes (int, non-empty), encoded
            with ``specs``; for another variant the reference :class:`~pts.Encoding` of that variant.
        specs: the sensor specs (their ``channel`` names or indices refer to the episode's recording).
        variant: the PTS variant (``paper``, ``robust``, ``recommended``).
    """

    name = "PTS"

    def __init__(self, reference: Any, specs: Sequence[SensorSpec], *, variant: str = "paper") -> None:
        from ..variants import resolve

        self.variant = resolve(variant)
        self.specs = tuple(specs)
        if self.variant != "paper":
            if not hasattr(reference, "codes") or not hasattr(reference, "event_times"):
                raise TypeError(f"variant {self.variant!r} needs the reference Encoding, "
                                f"got {type(reference).__name__}")
            self.encoding = reference
            self.reference = np.asarray(reference.codes, dtype=np.int64)
            return
        self.reference = np.asarray(reference, dtype=np.int64)
        if self.reference.ndim != 1 or self.reference.size == 0:
            raise ValueError(f"the reference PTS must be a non-empty 1-D code array, got shape {self.reference.shape}")

    def values(self, recording: Any, ends: Sequence[int], channel_names: Sequence[str] | None = None) -> np.ndarray:
        """g at each prefix end, float64 ``(len(ends),)``; NaN for an empty prefix."""
        ends = [int(e) for e in ends]
        x = np.asarray(recording, dtype=np.float64)
        names = None if channel_names is None else list(channel_names)
        if self.variant != "paper":
            return self._variant_values(x, ends, names)
        codes = encode_prefixes(x, self.specs, ends, channel_names=names)
        g = lcs_many(self.reference, codes).astype(np.float64) / self.reference.size
        g[np.asarray(ends) == 0] = np.nan
        return g

    def _variant_values(self, x: np.ndarray, ends: list[int], names: list[str] | None) -> np.ndarray:
        from ..encoding import encode
        from ..variants import similarity

        g = np.full(len(ends), np.nan)
        for i, e in enumerate(ends):
            if e > 0:
                enc = encode(x[:e], self.specs, channel_names=names, variant=self.variant)
                g[i] = similarity(self.encoding, enc, variant=self.variant)
        return g
