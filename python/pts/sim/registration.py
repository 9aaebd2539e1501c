"""Gymnasium registration of the pts environments (idempotent)."""

from __future__ import annotations

import gymnasium as gym

SITUP_ID = "pts/SitUp-v0"
SITUP_ENTRY_POINT = "pts.sim.env:SitUpEnv"


def register_envs() -> None:
    """Register ``pts/SitUp-v0`` unless it is registered already (safe to call repeatedly)."""
    if SITUP_ID not in gym.registry:
        # No TimeLimit: the episode ends by itself after its two decisions.
        gym.register(id=SITUP_ID, entry_point=SITUP_ENTRY_POINT)
