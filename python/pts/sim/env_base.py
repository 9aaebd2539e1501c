"""What the environments share (``pts/SitUp-v0``, ``pts/Walk-v0``, ``pts/RollAndRise-v0``).

A task object runs the physics one decision at a time (``begin(rng) -> state``,
``act(action) -> state``, ``done``, ``success()``, ``recorder``, ``recording()``); the
environment adds the Gymnasium contract on top: seeding, the end-of-trial reward of eq. (5)
(+1 success, −1 failure, 0 before the end), the info dict (what it holds of the recording is
chosen by ``record=``), offscreen rendering (one frame per ``render()``, or frames at
``render_fps`` during the steps).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import gymnasium as gym
import numpy as np

from .sensors import RATE_HZ

if TYPE_CHECKING:
    import mujoco

#: What ``info`` holds of the episode's recording (the ``record=`` option).
RECORD_MODES = ("array", "recording", "none")
#: The render modes of every pts environment.
RENDER_MODES = ["rgb_array", "rgb_array_list"]
#: Frame rate of ``render_mode="rgb_array_list"`` when ``render_fps`` is not given (every 4th sample).
DEFAULT_LIST_FPS = 50


def check_seed(seed: object) -> int | None:
    """``seed`` as an int >= 0 or None; TypeError / ValueError otherwise."""
    if seed is None:
        return None
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise TypeError(f"seed must be an int or None, got {type(seed).__name__} {seed!r}")
    if seed < 0:
        raise ValueError(f"seed must be >= 0, got {seed}")
    return int(seed)


def check_record(record: object) -> str:
    """``record`` if it is one of :data:`RECORD_MODES`; ValueError otherwise."""
    if not isinstance(record, str) or record not in RECORD_MODES:
        raise ValueError(f"record must be one of {', '.join(map(repr, RECORD_MODES))}, got {record!r}")
    return record


def check_render_fps(render_fps: object, render_mode: str | None) -> int | None:
    """The frame rate of the frames rendered during the steps, or None for none.

    ``render_fps`` must divide the 200 Hz sample rate (frames fall on samples, evenly spaced)
    and is only meaningful with ``render_mode="rgb_array_list"`` (default
    :data:`DEFAULT_LIST_FPS` there): ``"rgb_array"`` returns one frame per ``render()`` call.
    """
    if render_fps is None:
        return DEFAULT_LIST_FPS if render_mode == "rgb_array_list" else None
    rate = int(RATE_HZ)
    if isinstance(render_fps, bool) or not isinstance(render_fps, (int, np.integer)) \
            or render_fps <= 0 or rate % int(render_fps):
        divisors = [k for k in range(1, rate + 1) if rate % k == 0]
        raise ValueError(f"render_fps must be an int that divides the {rate} Hz sample rate ({divisors}), "
                         f"got {render_fps!r}")
    if render_mode != "rgb_array_list":
        raise ValueError(
            f"render_fps={render_fps} renders frames during the steps, which render_mode='rgb_array_list' "
            f"returns; with render_mode={render_mode!r} there is no frame to collect "
            "('rgb_array' renders one frame per render() call)")
    return int(render_fps)


class DecisionEnv(gym.Env[np.int64, np.int64]):
    """Base of the environments whose ``step`` runs one decision interval of ``self.task``.

    Subclasses call :meth:`_init_render` first, then set ``self.scene`` (built with
    ``visual=self.render_mode is not None``), ``self.task``, the spaces and ``self._symbols``,
    and implement :meth:`_check_action`, :meth:`_task_info` (the task's own info keys) and
    :meth:`_step_rate` (steps per simulated second). Tasks whose ``begin``/``act`` differ
    override :meth:`_begin` and :meth:`_act`.
    """

    metadata = {"render_modes": RENDER_MODES, "render_fps": DEFAULT_LIST_FPS}
    scene: Any
    task: Any
    _symbols: dict[str, str]

    def _init_render(self, render_mode: str | None, width: int, height: int, record: str = "array",
                     render_fps: int | None = None) -> None:
        """Check and store the options shared by every environment (before the scene is built)."""
        if render_mode is not None and render_mode not in RENDER_MODES:
            raise ValueError(f"render_mode must be None, 'rgb_array' or 'rgb_array_list', got {render_mode!r}")
        self._record = check_record(record)
        self._render_fps = check_render_fps(render_fps, render_mode)
        self.render_mode = render_mode
        self._width, self._height = int(width), int(height)
        self._renderer: Any = None
        self._frames: list[np.ndarray] = []
        self._started = False

    def _init_metadata(self) -> None:
        """Instance metadata: ``render_fps`` = the rate of the frames ``render`` gives (after the task exists).

        ``"rgb_array_list"``: the frames rendered during the steps (``render_fps``).
        ``"rgb_array"`` (or no rendering): one frame per step, what ``RecordVideo`` takes, so
        the mean step rate of the nominal schedule (float, e.g. 2 / 1.2 s for the sit-up).
        """
        fps = self._render_fps if self._render_fps is not None else self._step_rate()
        self.metadata = {**type(self).metadata, "render_fps": fps}
        if self._render_fps is not None:
            self.task.on_sample = self._on_sample

    @property
    def record(self) -> str:
        """What ``info`` holds of the recording: ``"array"``, ``"recording"`` or ``"none"``."""
        return self._record

    # -- task hooks ------------------------------------------------------------------------
    def _check_action(self, action: Any) -> int:
        raise NotImplementedError

    def _task_info(self) -> dict[str, Any]:
        raise NotImplementedError

    def _step_rate(self) -> float:
        raise NotImplementedError

    def _begin(self) -> int:
        return self.task.begin(self.np_random)

    def _act(self, action: Any) -> int:
        return self.task.act(self._check_action(action))

    # -- Gymnasium API -----------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """Start an episode; returns ``(state index, info)``. ``seed`` makes it reproducible."""
        super().reset(seed=check_seed(seed))
        return self._reset()

    def _reset(self) -> tuple[np.int64, dict[str, Any]]:
        self._frames = []
        obs = self._begin()
        if self._render_fps is not None and not self._frames:  # the t = 0 frame, before any sample hook
            self._frames.append(self._camera().frame())
        self._started = True
        return np.int64(obs), self._info()

    def step(self, action: Any):
        """Take ``action`` at the current decision time; returns the Gymnasium 5-tuple."""
        if not self._started or self.task.done:
            raise RuntimeError("the episode is over or has not started: call reset() first")
        obs = self._act(action)
        terminated = self.task.done
        reward = (1.0 if self.task.success() else -1.0) if terminated else 0.0
        return np.int64(obs), reward, terminated, False, self._info()

    def _info(self) -> dict[str, Any]:
        rec = self.task.recorder
        assert rec is not None
        info: dict[str, Any] = {"success": self.task.success()}
        if self._record == "array":
            info |= {"recording": rec.values, "channel_names": rec.names, "times": rec.times}
        elif self._record == "recording":
            info |= {"recording": self.task.recording(), "channel_names": rec.names}
        else:
            info["channel_names"] = rec.names
        info |= {
            "rate": RATE_HZ, "symbols": dict(self._symbols), "t": float(self.scene.data.time),
            "actions": list(self.task.actions), "n_samples": int(rec.n),
        }
        return info | self._task_info()

    # -- rendering -----------------------------------------------------------------------------
    def _camera(self) -> Any:
        if self._renderer is None:
            from .render import Camera

            self._renderer = Camera(self.scene, self._width, self._height)
        return self._renderer

    def _on_sample(self, data: mujoco.MjData) -> None:
        """After every 5 ms sample: a frame every ``RATE_HZ / render_fps`` samples (t = 0 included)."""
        assert self._render_fps is not None
        if round(data.time * RATE_HZ) % (int(RATE_HZ) // self._render_fps) == 0:
            self._frames.append(self._camera().frame())

    def render(self) -> np.ndarray | list[np.ndarray] | None:
        """``"rgb_array"``: the scene now, (height, width, 3) uint8. ``"rgb_array_list"``: the
        frames rendered since the last ``render()`` or ``reset()`` (every ``200 / render_fps``
        samples, from t = 0), which this call hands over (the next call returns only newer ones).
        None without a render mode."""
        if self.render_mode is None:
            return None
        if self.render_mode == "rgb_array_list":
            frames, self._frames = self._frames, []
            return frames
        return self._camera().frame()

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
