"""Gymnasium registration of the pts environments (idempotent)."""

from __future__ import annotations

import gymnasium as gym

SITUP_ID = "pts/SitUp-v0"
SITUP_ENTRY_POINT = "pts.sim.tasks.situp.env:SitUpEnv"
RAR_ID = "pts/RollAndRise-v0"
RAR_ENTRY_POINT = "pts.sim.tasks.rar.env:RollAndRiseEnv"
WALK_ID = "pts/Walk-v0"
WALK_ENTRY_POINT = "pts.sim.tasks.walk.env:WalkEnv"


def register_envs() -> None:
    """Register ``pts/SitUp-v0``, ``pts/RollAndRise-v0``, ``pts/Walk-v0`` unless registered already (idempotent)."""
    if SITUP_ID not in gym.registry:
        # No TimeLimit: the episode ends by itself after its two decisions.
        gym.register(id=SITUP_ID, entry_point=SITUP_ENTRY_POINT)
    if RAR_ID not in gym.registry:  # ends by itself after its last posture switch
        gym.register(id=RAR_ID, entry_point=RAR_ENTRY_POINT)
    if WALK_ID not in gym.registry:  # ends by itself: goal, fall, leaving the area or 1.6 s
        gym.register(id=WALK_ID, entry_point=WALK_ENTRY_POINT)
