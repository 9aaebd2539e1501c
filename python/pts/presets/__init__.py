"""Sensor spec presets: the paper's Table I (sit-up and walk; real-robot and simulation columns).

The table itself is data, kept once in the package: ``pts/presets/table_i.toml`` (its channel
names are the simulator's, e.g. ``l_arm_ft_force_x``, ``head_gyro_y``). This module only turns its
rows into :class:`pts.SensorSpec` lists (reading it does not import the simulator)::

    specs = pts.presets.table_i("situp", "sim")     # 11 specs, symbols "0".."8", "a", "b"
    pts.encode(recording, specs)
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from ..spec import SensorSpec
from .table import TASKS, table_i_rows
ROBOTS = ("sim", "real")


def table_i(task: str = "situp", robot: str = "sim") -> list[SensorSpec]:
    """Paper Table I as specs, in table order.

    Args:
        task: ``"situp"`` (also used for roll-and-rise) or ``"walk"``.
        robot: ``"sim"`` (simulation column of n_r / n_c) or ``"real"`` (real-robot column).

    Returns:
        one spec per row: ``symbol``, ``channel`` (simulator channel name), ``name``
        (part and sensor), ``n_r``, ``n_c``; every other option at its SensorSpec default.
    """
    if task not in TASKS:
        raise ValueError(f"task must be one of {TASKS}, got {task!r}")
    if robot not in ROBOTS:
        raise ValueError(f"robot must be one of {ROBOTS}, got {robot!r}")
    real = robot == "real"
    return [
        SensorSpec(
            symbol=r.symbol, channel=r.channel, name=f"{r.part} {r.sensor}",
            n_r=r.n_r_real if real else r.n_r, n_c=r.n_c_real if real else r.n_c,
        )
        for r in table_i_rows(task)
    ]


def per_channel(channel_names: Sequence[str], *, n_r: int = 10, n_c: int = 10) -> list[SensorSpec]:
    """One spec per channel (the CLI's default without ``--specs``): symbols ``0``-``9``, ``a``-``z``
    in column order (``c36``, ``c37``, … beyond 36 channels), ``n_r``/``n_c`` in samples."""
    alphabet = "0123456789abcdefghijklmnopqrstuvwxyz"
    return [
        SensorSpec(symbol=alphabet[i] if i < len(alphabet) else f"c{i}", channel=name, name=name, n_r=n_r, n_c=n_c)
        for i, name in enumerate(channel_names)
    ]


def names() -> tuple[str, ...]:
    """Preset names for :func:`get` and the CLI's ``--preset``: ``"situp-sim"``, …"""
    return tuple(f"{t}-{r}" for t in TASKS for r in ROBOTS)


def get(name: str) -> list[SensorSpec]:
    """A preset by name, ``"<task>-<robot>"`` (see :func:`names`)."""
    task, _, robot = name.partition("-")
    if name not in names():
        raise ValueError(f"unknown preset {name!r}; known: {list(names())}")
    return table_i(task, robot)


def format_table(specs: Sequence[SensorSpec], extra: Mapping[str, Sequence[str]] | None = None) -> str:
    """``specs`` as a plain-text table in the form of paper Table I (symbol, name, channel,
    n_r, n_c), with optional ``extra`` columns (header → one cell per spec)."""
    extra = extra or {}
    head = ["symbol", "name", "channel", "n_r", "n_c", *extra]
    rows = [
        [s.symbol, s.name or "-", "-" if s.channel is None else str(s.channel), str(s.n_r), str(s.n_c),
         *(cells[i] for cells in extra.values())]
        for i, s in enumerate(specs)
    ]
    widths = [max(len(h), *(len(r[k]) for r in rows)) if rows else len(h) for k, h in enumerate(head)]

    def fmt(cells: Sequence[str]) -> str:
        return "  ".join(c.ljust(w) for c, w in zip(cells, widths)).rstrip()

    return "\n".join([fmt(head), fmt(["-" * w for w in widths]), *(fmt(r) for r in rows)])
