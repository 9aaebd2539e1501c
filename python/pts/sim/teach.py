"""Interactive teaching of the sit-up in MuJoCo's viewer (the paper's GUI teacher).

The robot is in TS mode (shoulder/hip pitch free, torso compliant). Double-click
a lower arm to select it, then Ctrl + right-drag to pull it: the viewer writes
the mouse force into ``data.xfrc_applied``, the simulation runs in real time and
the sensors are recorded at 200 Hz. The demonstration ends 0.1 s after the
robot first sits (signed upright test) or when the window is closed, and is
saved with :meth:`Recording.save` (load it with ``Recording.load``).
Needs a display (or Xvfb).
"""

from __future__ import annotations

import threading
import time

import numpy as np

from . import sensors
from .recording import Recording
from .scene import STEPS_PER_SAMPLE, Scene
from .tasks.situp.teacher import set_ts_mode


def teach_situp(path: str, *, max_s: float = 20.0, seed: int = 0) -> Recording:
    """Open the viewer, record a hand-made TS sit-up, save it to ``path`` (.npz) and return it."""
    import mujoco.viewer

    scene = Scene(visual=True)
    rng = np.random.default_rng(seed)
    scene.reset(rng)
    set_ts_mode(scene)
    rec = sensors.Recorder(scene.robot, rng, capacity=4096)
    rec.sample(scene.data)
    dt = STEPS_PER_SAMPLE * scene.model.opt.timestep
    sat_at = None
    before = set(threading.enumerate())
    with mujoco.viewer.launch_passive(scene.model, scene.data) as viewer:
        wall0 = time.perf_counter()
        while viewer.is_running() and scene.data.time < max_s:
            with viewer.lock():
                scene.run(dt, rec)  # the viewer's perturbation lives in data.xfrc_applied
            viewer.sync()
            if sat_at is None and scene.is_sitting():
                sat_at = scene.data.time
            if sat_at is not None and scene.data.time >= sat_at + 0.1:
                break
            lag = scene.data.time - (time.perf_counter() - wall0)
            if lag > 0:
                time.sleep(lag)
    # The viewer renders on a daemon thread: let it finish before returning, or the
    # interpreter may tear GL down under it at exit (segfault).
    for th in set(threading.enumerate()) - before:
        th.join(timeout=5.0)
    out = Recording(
        data=rec.values, channel_names=rec.names, time=rec.times, rate_hz=sensors.RATE_HZ,
        symbols=sensors.table_i_channels("situp"), kind="ts", success=sat_at is not None,
        meta=dict(interactive=True),
    )
    out.save(path)
    return out
