"""Replay a recording's joint trajectories as servo references, without a teacher.

The paper's premise: "SS motions cannot be directly achieved from TS motions".
:func:`replay` takes the encoder channels of a (teacher-supported) recording,
interpolates them to the 1 kHz servo loop and tracks them with the SS servos
on the bare robot, then lets it settle and applies the same signed upright test.
"""

from __future__ import annotations

import mujoco
import numpy as np

from . import sensors
from .recording import Recording
from .scene import STEPS_PER_SAMPLE, DivergedError, Scene


def replay(
    scene: Scene,
    source: Recording,
    seed: int | np.random.Generator | None,
    *,
    settle_s: float = 0.5,
    duration_s: float | None = None,
    noise: bool = True,
) -> Recording:
    """Track ``source``'s joint-encoder trajectories on ``scene`` with the SS servos.

    Args:
        scene: the scene (reset here, from ``seed``).
        source: a recording with ``<joint>_enc`` channels for every actuated joint (deg).
        settle_s: time the last posture is held after the trajectory ends (s).
        duration_s: if given, the source is time-scaled so that it lasts this long (s);
            default: replay at the source's own pace.
    Returns:
        A Recording (kind ``"replay"``) whose ``success`` is the upright test at the end.
    """
    rng = np.random.default_rng(seed)
    scene.reset(rng)
    cols = [source.index(f"{j}_enc") for j in scene.robot.joints]
    ref = np.deg2rad(source.values[:, cols])  # (n_samples, n_joints)
    t_src = source.times - source.times[0]
    if duration_s is not None:
        if not duration_s > 0:
            raise ValueError(f"duration_s must be > 0 s, got {duration_s}")
        t_src = t_src * (duration_s / t_src[-1])
    dt = scene.model.opt.timestep
    rec = sensors.Recorder(scene.robot, rng, capacity=512, noise=noise)
    rec.sample(scene.data)
    scene.traj = None  # the servo references come from the source, not from a min-jerk move
    n_total = int(round((t_src[-1] + settle_s) * sensors.RATE_HZ))
    # servo reference at every physics step: linear interpolation of the 200 Hz source
    t_steps = np.arange(n_total * STEPS_PER_SAMPLE) * dt
    idx = np.clip(np.searchsorted(t_src, t_steps, side="right") - 1, 0, len(t_src) - 2)
    w = np.clip((t_steps - t_src[idx]) / (t_src[idx + 1] - t_src[idx]), 0.0, 1.0)[:, None]
    refs = (1.0 - w) * ref[idx] + w * ref[idx + 1]
    d = scene.data
    diverged = False
    lean_at = float("nan")
    try:
        for k in range(n_total):
            for i in range(STEPS_PER_SAMPLE):
                d.ctrl[:] = refs[k * STEPS_PER_SAMPLE + i]
                mujoco.mj_step(scene.model, d)
            if scene.diverged():
                raise DivergedError(f"replay diverged at t = {d.time:.3f} s")
            rec.sample(d)
            if abs(d.time - 1.2) < 1e-6:
                lean_at = scene.torso_lean_deg()
    except DivergedError:
        diverged = True
    success = (not diverged) and scene.is_sitting()
    return Recording(
        data=rec.values, channel_names=rec.names, time=rec.times, rate_hz=sensors.RATE_HZ,
        symbols=sensors.table_i_channels("situp"), kind="replay", success=bool(success),
        meta=dict(source_kind=source.kind, diverged=diverged, lean_deg=scene.torso_lean_deg(),
                  lean_at_1_2_s=lean_at, duration_s=float(t_src[-1])),
    )
