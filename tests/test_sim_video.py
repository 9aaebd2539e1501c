"""Rendering of the pts environments: ``rgb_array`` on all three, frames at ``render_fps`` during
the steps (``rgb_array_list``), videos through Gymnasium's ``save_video`` and ``RecordVideo``.

Tests that draw need an offscreen GL backend (EGL or OSMesa) and are skipped without one; the
frame-collection tests replace the camera by a clock, so they run anywhere (a real frame costs
≈ 80 ms with software EGL, too slow for 200 frames per second of simulation).
"""

from __future__ import annotations

import conftest_sim  # noqa: F401  (loads pts.sim even without the Rust core)
import gymnasium as gym
import numpy as np
import pts.sim
import pytest

ENVS = [pts.sim.SITUP_ID, pts.sim.WALK_ID, pts.sim.RAR_ID]
#: one frame per step: steps / simulated seconds of the nominal schedule
STEP_RATE = {pts.sim.SITUP_ID: 2 / 1.2, pts.sim.WALK_ID: 3 / 1.6, pts.sim.RAR_ID: 6 / 7.0}
ACTIONS = {pts.sim.SITUP_ID: [1, 1], pts.sim.WALK_ID: [2, 1, 1], pts.sim.RAR_ID: [1, 2, 3, 4, 5, 6]}


@pytest.fixture(scope="module")
def gl() -> None:
    """Skip the module's drawing tests where no offscreen GL backend works."""
    try:
        e = gym.make(pts.sim.SITUP_ID, render_mode="rgb_array", width=32, height=24)
        e.reset(seed=0)
        e.render()
        e.close()
    except Exception as exc:  # noqa: BLE001  (no OpenGL backend on this machine)
        pytest.skip(f"offscreen rendering unavailable: {exc}")


class FrameClock:
    """Stands in for the offscreen camera: each "frame" (1 × 1 RGB) encodes the sample it was taken at."""

    def __init__(self, scene: object) -> None:
        self.scene = scene

    def frame(self) -> np.ndarray:
        k = round(self.scene.data.time * 200)  # type: ignore[attr-defined]
        return np.array([[[k & 255, (k >> 8) & 255, k >> 16]]], np.uint8)

    def close(self) -> None:
        pass


def _clocked(env_id: str, **kw: object) -> gym.Env:
    env = gym.make(env_id, render_mode="rgb_array_list", record="none", **kw)
    env.unwrapped._renderer = FrameClock(env.unwrapped.scene)
    return env


def _times(frames: list[np.ndarray]) -> np.ndarray:
    """The simulated time (s) of each FrameClock frame."""
    return np.array([int(f[0, 0, 0]) + 256 * int(f[0, 0, 1]) + 65536 * int(f[0, 0, 2]) for f in frames]) / 200


@pytest.mark.parametrize("env_id", ENVS)
def test_rgb_array(gl: None, env_id: str) -> None:
    """``render_mode="rgb_array"`` on every env (RollAndRise raised TypeError before); one frame per call."""
    e = gym.make(env_id, render_mode="rgb_array", width=64, height=48)
    assert e.metadata["render_fps"] == pytest.approx(STEP_RATE[env_id])
    e.reset(seed=0)
    first = e.render()
    e.step(ACTIONS[env_id][0])
    img = e.render()
    for im in (first, img):
        assert im.shape == (48, 64, 3) and im.dtype == np.uint8 and im.std() > 5
    assert not np.array_equal(first, img)  # the robot moved
    e.close()


@pytest.mark.parametrize("env_id, fps", [(pts.sim.SITUP_ID, 200), (pts.sim.WALK_ID, 25), (pts.sim.RAR_ID, 20)])
def test_list_mode_frames_every_sample(env_id: str, fps: int) -> None:
    """``rgb_array_list``: frames every 200 / fps samples from t = 0 (the RAR start run by reset
    included), handed over once by ``render()``; ``metadata["render_fps"]`` is their rate."""
    e = _clocked(env_id, render_fps=fps)
    assert e.metadata["render_fps"] == fps
    _, info = e.reset(seed=1)
    times = [_times(e.render())]
    for a in ACTIONS[env_id]:
        *_, term, _, info = e.step(a)
        times.append(_times(e.render()))
        assert e.render() == []  # handed over
        if term:
            break
    t = np.concatenate(times)
    assert t[0] == 0.0 and times[0][-1] == pytest.approx(np.floor(times[0][-1] * fps + 1e-6) / fps)
    np.testing.assert_allclose(np.diff(t), 1 / fps, atol=1e-9)  # evenly spaced, none missing or doubled
    assert info["t"] - t[-1] < 1 / fps - 1e-9  # up to the end of the trial
    e.reset(seed=1)  # a reset starts a new list
    assert _times(e.render()).tolist() == [0.0] or env_id == pts.sim.RAR_ID
    e.close()


def test_list_mode_default_fps_and_cost() -> None:
    e = _clocked(pts.sim.SITUP_ID)
    assert e.metadata["render_fps"] == 50  # the default of rgb_array_list
    e.reset(seed=0)
    e.step(1)
    assert len(e.render()) == 1 + 30
    e.close()
    plain = gym.make(pts.sim.SITUP_ID, render_mode="rgb_array", width=8, height=8)
    assert plain.unwrapped.task.on_sample is None  # nothing is drawn during the steps of "rgb_array"
    plain.close()


@pytest.mark.parametrize("bad", [0, 3, 7, 400, -50, True, 2.5, "50"])
def test_render_fps_validated(bad: object) -> None:
    with pytest.raises(ValueError, match="render_fps must be an int that divides the 200 Hz"):
        gym.make(pts.sim.SITUP_ID, render_mode="rgb_array_list", render_fps=bad)


@pytest.mark.parametrize("env_id", ENVS)
@pytest.mark.parametrize("mode", [None, "rgb_array"])
def test_render_fps_needs_list_mode(env_id: str, mode: str | None) -> None:
    with pytest.raises(ValueError, match="render_mode='rgb_array_list'"):
        gym.make(env_id, render_mode=mode, render_fps=50)


@pytest.mark.parametrize("env_id", ENVS)
def test_bad_render_mode(env_id: str) -> None:
    env_class = gym.envs.registration.load_env_creator(gym.spec(env_id).entry_point)
    with pytest.raises(ValueError, match="render_mode must be None, 'rgb_array' or 'rgb_array_list'"):
        env_class(render_mode="human")  # (gym.make would wrap "rgb_array" in HumanRendering)


def test_save_video_of_a_situp(gl: None, tmp_path) -> None:
    """A real-time sit-up video: ``rgb_array_list`` frames through Gymnasium's ``save_video``."""
    pytest.importorskip("moviepy")
    imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg")
    from gymnasium.utils.save_video import save_video

    e = gym.make(pts.sim.SITUP_ID, render_mode="rgb_array_list", render_fps=10, width=64, height=48)
    e.reset(seed=0)
    term = False
    while not term:
        *_, term, _, info = e.step(1)
    frames = e.render()
    assert info["success"] and len(frames) == 13  # 0.0, 0.1, …, 1.2 s
    assert all(f.shape == (48, 64, 3) and f.dtype == np.uint8 for f in frames)
    assert not np.array_equal(frames[0], frames[-1])
    save_video(frames, str(tmp_path / "videos"), fps=e.metadata["render_fps"], name_prefix="situp")
    e.close()
    n, secs = imageio_ffmpeg.count_frames_and_secs(str(tmp_path / "videos" / "situp-episode-0.mp4"))
    assert n == 13 and secs == pytest.approx(1.3, abs=0.05)


def test_record_video_one_frame_per_step(gl: None, tmp_path) -> None:
    """``RecordVideo`` captures one frame per reset and step (Gymnasium 1.4 keeps only the last
    frame of a list), at ``metadata["render_fps"]`` = the decision rate: a real-time slide show."""
    pytest.importorskip("moviepy")
    imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg")
    from gymnasium.wrappers import RecordVideo

    folder = tmp_path / "videos"
    e = RecordVideo(gym.make(pts.sim.SITUP_ID, render_mode="rgb_array", width=64, height=48), str(folder),
                    episode_trigger=lambda k: True, name_prefix="situp")
    e.reset(seed=0)
    e.step(1)
    e.step(1)
    e.close()
    n, secs = imageio_ffmpeg.count_frames_and_secs(str(folder / "situp-episode-0.mp4"))
    assert n == 3 and secs == pytest.approx(3 * 0.6, abs=0.05)


def test_pts_record_video_keeps_every_frame_of_a_situp(gl: None, tmp_path) -> None:
    """``pts.sim.RecordVideo`` on an ``rgb_array_list`` env: every frame of reset and the steps,
    a real-time video at ``render_fps`` (Gymnasium's own wrapper keeps one per step, above)."""
    pytest.importorskip("moviepy")
    imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg")

    folder = tmp_path / "videos"
    env = gym.make(pts.sim.SITUP_ID, render_mode="rgb_array_list", render_fps=10, width=64, height=48, record="none")
    e = pts.sim.RecordVideo(env, str(folder), episode_trigger=lambda k: True, name_prefix="situp")
    assert e.metadata["render_fps"] == 10
    e.reset(seed=0)
    e.step(1)
    *_, term, _, info = e.step(1)
    assert term and info["success"]
    e.close()
    n, secs = imageio_ffmpeg.count_frames_and_secs(str(folder / "situp-episode-0.mp4"))
    assert n == 13 and secs == pytest.approx(1.3, abs=0.05)  # 0.0, 0.1, …, 1.2 s of the sit-up
