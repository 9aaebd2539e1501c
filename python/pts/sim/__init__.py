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
from .tasks.walk.grid import GOAL_STATE, START_STATE, WALK_GRID, cell_coords, cell_index  # noqa: E402  (no MuJoCo)

from typing import TYPE_CHECKING  # noqa: E402

if TYPE_CHECKING:  # the real names, for type checkers; at run time they load on first use
    from .api import demonstrate, episode, replay_demonstration, walk_episode
    from .recording import Recording
    from .scene import DivergedError, Scene, SitUpConfig
    from .sensors import RATE_HZ, channel_names, table_i_channels
    from .tasks.rar.env import RollAndRiseEnv
    from .tasks.rar.rar import RAR_ACTIONS, RarSchedule, rar_config, rar_scene, roll_and_rise
    from .tasks.situp.situp import ACTIONS, STATE_CHANNELS, SitUpTask
    from .tasks.walk.env import WalkEnv
    from .tasks.walk.scene import WalkConfig, WalkScene
    from .tasks.walk.walk import WALK_ACTIONS, WalkTask
    from .video import RecordVideo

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
    "ACTIONS": ".tasks.situp.situp",
    "STATE_CHANNELS": ".tasks.situp.situp",
    "SitUpTask": ".tasks.situp.situp",
    "RAR_ACTIONS": ".tasks.rar.rar",
    "RarSchedule": ".tasks.rar.rar",
    "rar_config": ".tasks.rar.rar",
    "rar_scene": ".tasks.rar.rar",
    "roll_and_rise": ".tasks.rar.rar",
    "RollAndRiseEnv": ".tasks.rar.env",
    "walk_episode": ".api",
    "WalkEnv": ".tasks.walk.env",
    "WALK_ACTIONS": ".tasks.walk.walk",
    "WalkTask": ".tasks.walk.walk",
    "WalkConfig": ".tasks.walk.scene",
    "WalkScene": ".tasks.walk.scene",
    "RecordVideo": ".video",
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
    "RecordVideo",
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
