"""pts.sim - the simulated iCub (MuJoCo, official ``icub-models`` URDF) and its tasks.

Knows nothing of learning or PTS. Main entry points::

    import gymnasium, pts.sim
    env = gymnasium.make("pts/SitUp-v0")           # registered on import
    demos = pts.sim.demonstrate("situp", n=10, seed=0)   # teacher-supported recordings
    rec = pts.sim.episode((1, 1), seed=0)           # a self-sustained episode
    rec.values, rec.channel_names, rec.symbols      # (samples x channels) at 200 Hz

See ``docs/sim.md``.
"""

from __future__ import annotations

import os as _os

# Headless machines: MuJoCo picks its GL backend at import; EGL works without a display.
if "MUJOCO_GL" not in _os.environ and not _os.environ.get("DISPLAY"):
    _os.environ["MUJOCO_GL"] = "egl"

from .api import demonstrate, episode, replay_demonstration  # noqa: E402
from .recording import Recording  # noqa: E402
from .registration import SITUP_ENTRY_POINT, SITUP_ID, register_envs  # noqa: E402
from .scene import DivergedError, Scene, SitUpConfig  # noqa: E402
from .sensors import RATE_HZ, channel_names, table_i_channels  # noqa: E402
from .situp import ACTIONS, STATE_CHANNELS, SitUpTask  # noqa: E402

register_envs()

__all__ = [
    "ACTIONS",
    "DivergedError",
    "RATE_HZ",
    "Recording",
    "SITUP_ENTRY_POINT",
    "SITUP_ID",
    "STATE_CHANNELS",
    "Scene",
    "SitUpConfig",
    "SitUpTask",
    "channel_names",
    "demonstrate",
    "episode",
    "register_envs",
    "replay_demonstration",
    "table_i_channels",
]
