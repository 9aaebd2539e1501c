"""Per-sensor configuration of the PTS encoding (the rows of paper Table I)."""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from . import _core
from ._validate import check_int
from .scores import RsstOptions, rsst_options


@dataclass(frozen=True)
class SensorSpec:
    """How one sensor channel becomes phase transitions.

    Attributes:
        symbol: the sensor's symbol in the PTS string (paper Table I uses ``"0"``…``"8"``,
            ``"a"``, ``"b"``); any non-empty string, unique within a spec list.
        n_r, n_c: RSST window length and number of windows (samples).
        channel: which column of the recording: an index, a channel name, or ``None`` for the
            spec's position in the list.
        name: a human label ("left arm force x").
        g, l_rule, l_fixed, l_max, score, weights, noise_filter, e_mu, e_sigma, spread, normalize, method, fast_rank: the RSST options, see :func:`pts.rsst`.
        threshold: minimum peak height relative to the channel's maximum score, in [0, 1].
        peak_window: peak neighbourhood half width in samples; ``None`` means ``n_r``.
    """

    symbol: str
    n_r: int
    n_c: int
    channel: int | str | None = None
    name: str = ""
    g: int = 0
    l_rule: str = "tangent"
    l_fixed: int | None = None
    l_max: int | None = None
    score: str = "cos"
    weights: str = "eig"
    noise_filter: str = "signal"
    e_mu: float | None = None
    e_sigma: float | None = None
    spread: str = "std"
    normalize: str = "global"
    method: str = "exact"
    fast_rank: int | None = None
    threshold: float = 0.1
    peak_window: int | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.symbol, str):
            raise TypeError(f"symbol must be a str, got {type(self.symbol).__name__}")
        if not self.symbol:
            raise ValueError("symbol must be a non-empty str")
        check_int(self.n_r, "n_r")
        check_int(self.n_c, "n_c")
        check_int(self.g, "g")
        if self.channel is not None and not isinstance(self.channel, (int, np.integer, str)):
            raise TypeError(f"channel must be an int, a str or None, got {type(self.channel).__name__}")
        if isinstance(self.channel, bool):
            raise TypeError("channel must be an int, a str or None, got bool")

    def core_options(self) -> dict[str, Any]:
        """The mapping the Rust core reads (windows, RSST options, peak options; no labels)."""
        # Built once per spec (the spec is frozen): a learning loop encodes with the same specs
        # thousands of times, and building it (option checks included) cost ~20 % of an episode's PTS.
        cached = self.__dict__.get("_core_options")
        if cached is None:
            rsst = {k: getattr(self, k) for k in RsstOptions.__annotations__}
            cached = {
                "n_r": self.n_r,
                "n_c": self.n_c,
                "rsst": rsst_options(**rsst),
                "threshold": float(self.threshold),
                "peak_window": self.peak_window,
            }
            object.__setattr__(self, "_core_options", cached)
        return cached | {"rsst": dict(cached["rsst"])}

    def core_spec(self) -> _core.ChannelSpec:
        """The spec converted and checked by the Rust core, once (the spec is frozen): what
        :func:`pts.encode` passes, so that repeated encodings read no mappings.

        Raises:
            ValueError: an option the core rejects (a range check the dataclass leaves to it).
        """
        cached = self.__dict__.get("_core_spec")
        if cached is None:
            cached = _core.ChannelSpec(self.core_options())
            object.__setattr__(self, "_core_spec", cached)
        return cached

    def __getstate__(self) -> dict[str, Any]:
        # The native spec does not pickle (Ray and process pools pickle specs); it is rebuilt.
        return {k: v for k, v in self.__dict__.items() if k != "_core_spec"}

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> SensorSpec:
        """Builds a spec from a mapping (e.g. a TOML table); unknown keys are an error."""
        known = {f.name for f in fields(cls)}
        unknown = set(d) - known
        if unknown:
            raise ValueError(f"unknown sensor spec keys {sorted(unknown)}; allowed: {sorted(known)}")
        return cls(**d)
