"""Paper Table I as data: ``table_i.toml`` beside this module, read without the simulator."""

from __future__ import annotations

import functools
import tomllib
from dataclasses import dataclass
from importlib import resources
from typing import Any

TASKS = ("situp", "walk")


@dataclass(frozen=True)
class SensorSpecRow:
    """One row of paper Table I."""

    symbol: str
    part: str
    sensor: str
    channel: str  # column name in a pts.sim recording
    n_r: int  # RSST past/future window (simulation column), samples
    n_c: int  # RSST number of columns (simulation column)
    n_r_real: int
    n_c_real: int


@functools.lru_cache(maxsize=1)
def _load() -> dict[str, Any]:
    with resources.files("pts.presets").joinpath("table_i.toml").open("rb") as fh:
        return tomllib.load(fh)


def table_i_rows(task: str) -> tuple[SensorSpecRow, ...]:
    """Rows of paper Table I for ``task`` in ``{"situp", "walk"}``, in table order.

    Raises:
        ValueError: for another task name.
    """
    if task not in TASKS:
        raise ValueError(f"task must be 'situp' or 'walk', got {task!r}")
    return tuple(
        SensorSpecRow(
            r["symbol"], r["part"], r["sensor"], r["channel"],
            r["n_r"]["sim"], r["n_c"]["sim"], r["n_r"]["real"], r["n_c"]["real"],
        )
        for r in _load()[task]
    )
