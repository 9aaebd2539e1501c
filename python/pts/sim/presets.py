"""Read the TOML presets in ``pts/sim/data`` (paper Table II, actuators, task, sensor noise);
Table I comes from :mod:`pts.presets`.

Everything tunable lives in the data files, not in code; these helpers only
parse and validate them. Results are cached and returned as read-only copies.
"""

from __future__ import annotations

import copy
import functools
import tomllib
from dataclasses import dataclass
from importlib import resources
from typing import Any

from ..presets.table import SensorSpecRow, table_i_rows


@functools.lru_cache(maxsize=8)
def _load(name: str) -> dict[str, Any]:
    with resources.files("pts.sim").joinpath("data", name).open("rb") as fh:
        return tomllib.load(fh)


def load(name: str) -> dict[str, Any]:
    """The parsed TOML file ``pts/sim/data/<name>`` (a deep copy, safe to modify)."""
    return copy.deepcopy(_load(name))


def load_with_overrides(name: str, overrides: dict[str, Any] | None = None) -> dict[str, Any]:
    """:func:`load` with ``overrides`` applied: a dict updates that top-level table, anything else
    replaces the key (for experiments and tests).

    Raises:
        ValueError: for a top-level key the file does not have.
    """
    cfg = load(name)
    for key, value in (overrides or {}).items():
        if key not in cfg:
            raise ValueError(f"unknown config table {key!r}; known: {sorted(cfg)}")
        if isinstance(value, dict) and isinstance(cfg[key], dict):
            cfg[key].update(value)
        else:
            cfg[key] = value
    return cfg


@dataclass(frozen=True)
class ServoGains:
    """Position servo of one joint: tau = kp (q_ref - q) - kv dq, |tau| <= limit."""

    kp: float  # Nm/rad
    kv: float  # Nm s/rad
    limit: float  # Nm
    armature: float  # kg m^2, reflected rotor inertia
    damping: float = 0.2  # Nm s/rad, passive joint damping (gearbox losses; acts also when freed)


def servo_gains(joints: list[str], table: dict[str, Any] | None = None) -> dict[str, ServoGains]:
    """Gains for each of ``joints`` from the ``[actuators]`` table of ``situp.toml``.

    Raises:
        ValueError: if a group names a joint that is not in ``joints``, or a gain is negative.
    """
    act = table if table is not None else load("situp.toml")["actuators"]
    out = {j: ServoGains(**act["default"]) for j in joints}
    for group in act.get("group", []):
        params = {k: group[k] for k in ("kp", "kv", "limit", "armature", "damping") if k in group}
        for j in group["joints"]:
            if j not in out:
                raise ValueError(f"actuator group names unknown joint {j!r}; known: {sorted(out)}")
            out[j] = ServoGains(**params)
    for j, g in out.items():
        if min(g.kp, g.kv, g.limit, g.armature, g.damping) < 0:
            raise ValueError(f"gains of {j!r} must be >= 0, got {g}")
    return out


def table_i(task: str) -> tuple[SensorSpecRow, ...]:
    """Rows of paper Table I for ``task`` (:func:`pts.presets.table.table_i_rows`)."""
    return table_i_rows(task)
