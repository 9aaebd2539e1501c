"""pts.sim - the simulated iCub (MuJoCo, official ``icub-models`` URDF) and its tasks.

Knows nothing of learning or PTS. Main entry points::

    import gymnasium, pts.sim
    env = gymnasium.make("pts/SitUp-v0")           # registered on import (and pts/RollAndRise-v0)
    demos = pts.sim.demonstrate("situp", n=10, seed=0)   # teacher-supported recordings
    rec = pts.sim.episode((1, 1), seed=0)           # a self-sustained episode
    rar = pts.sim.roll_and_rise(n=6, seed=0)        # scripted roll-and-rise trials
    rec.values, rec.channel_names, rec.symbols      # (samples x channels) at 200 Hz
    env = gymnasium.make("pts/Walk-v0")             # the self-sustained walk (grid cell of the head)
    walks = pts.sim.demonstrate("walk", n=10, seed=0, support="good")   # teacher-supported walks
    ss = pts.sim.walk_episode((0, 1, 2), seed=0)    # a self-sustained walk

See ``docs/sim.md``.
"""

from __future__ import annotations

import os as _os

# Headless machines: MuJoCo picks its GL backend at import; EGL works without a display.
if "MUJOCO_GL" not in _os.environ and not _os.environ.get("DISPLAY"):
    _os.environ["MUJOCO_GL"] = "egl"

from .registration import (  # noqa: E402
    RAR_ENTRY_POINT,
    RAR_ID,
    SITUP_ENTRY_POINT,
    SITUP_ID,
    WALK_ENTRY_POINT,
    WALK_ID,
    register_envs,
)
from .walk_grid import GOAL_STATE, START_STATE, WALK_GRID, cell_coords, cell_index  # noqa: E402  (no MuJoCo)

from typing import TYPE_CHECKING  # noqa: E402

if TYPE_CHECKING:  # the real names, for type checkers; at run time they load on first use
    from .api import demonstrate, episode, replay_demonstration
    from .env_rar import RollAndRiseEnv
    from .rar import RAR_ACTIONS, RarSchedule, rar_config, rar_scene, roll_and_rise
    from .recording import Recording
    from .scene import DivergedError, Scene, SitUpConfig
    from .sensors import RATE_HZ, channel_names, table_i_channels
    from .situp import ACTIONS, STATE_CHANNELS, SitUpTask
    from .api import walk_episode
    from .env_walk import WalkEnv
    from .walk import WALK_ACTIONS, WalkTask
    from .walk_scene import WalkConfig, WalkScene

# Everything else loads MuJoCo: import it on first use (PEP 562), so that `import pts` — which
# reads the Table I presets from this package's data — stays light for users of robot logs.
_LAZY = {
    "demonstrate": ".api",
    "episode": ".api",
    "replay_demonstration": ".api",
    "Recording": ".recording",
    "DivergedError": ".scene",
    "Scene": ".scene",
    "SitUpConfig": ".scene",
    "RATE_HZ": ".sensors",
    "channel_names": ".sensors",
    "table_i_channels": ".sensors",
    "ACTIONS": ".situp",
    "STATE_CHANNELS": ".situp",
    "SitUpTask": ".situp",
    "RAR_ACTIONS": ".rar",
    "RarSchedule": ".rar",
    "rar_config": ".rar",
    "rar_scene": ".rar",
    "roll_and_rise": ".rar",
    "RollAndRiseEnv": ".env_rar",
    "walk_episode": ".api",
    "WalkEnv": ".env_walk",
    "WALK_ACTIONS": ".walk",
    "WalkTask": ".walk",
    "WalkConfig": ".walk_scene",
    "WalkScene": ".walk_scene",
}


def __getattr__(name: str) -> object:
    if name in _LAZY:
        import importlib

        value = getattr(importlib.import_module(_LAZY[name], __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'pts.sim' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))


register_envs()

__all__ = [
    "ACTIONS",
    "DivergedError",
    "RAR_ACTIONS",
    "RAR_ENTRY_POINT",
    "RAR_ID",
    "RarSchedule",
    "RATE_HZ",
    "Recording",
    "RollAndRiseEnv",
    "SITUP_ENTRY_POINT",
    "SITUP_ID",
    "STATE_CHANNELS",
    "Scene",
    "SitUpConfig",
    "SitUpTask",
    "channel_names",
    "demonstrate",
    "episode",
    "rar_config",
    "rar_scene",
    "register_envs",
    "replay_demonstration",
    "roll_and_rise",
    "table_i_channels",
    "GOAL_STATE",
    "START_STATE",
    "WALK_ACTIONS",
    "WALK_ENTRY_POINT",
    "WALK_GRID",
    "WALK_ID",
    "WalkConfig",
    "WalkEnv",
    "WalkScene",
    "WalkTask",
    "cell_coords",
    "cell_index",
    "walk_episode",
]
