"""Videos of the pts environments at their frame rate: :class:`RecordVideo`."""

from __future__ import annotations

import numpy as np
from gymnasium.wrappers import RecordVideo as _GymRecordVideo


class RecordVideo(_GymRecordVideo):
    """Gymnasium's ``RecordVideo``, keeping every frame an ``rgb_array_list`` env hands over.

    Gymnasium 1.4's wrapper calls ``render()`` once per step and keeps only the last frame of a
    list, so a sit-up (two steps) becomes a three-frame slide show. With this wrapper, an env made
    with ``render_mode="rgb_array_list", render_fps=F`` gives a real-time video at F frames per
    second (``metadata["render_fps"]``): every frame drawn during ``reset`` and the steps. With
    ``render_mode="rgb_array"`` it is Gymnasium's wrapper unchanged. Same arguments; moviepy
    writes the files (``pip install moviepy``). ``video_length`` counts frames.
    """

    def _capture_frame(self) -> None:
        frames = self.env.render()
        if isinstance(frames, list):
            self.render_history += frames  # what the wrapper's render() still hands the caller, as Gymnasium's does
        else:
            frames = [frames]
        if not all(isinstance(f, np.ndarray) for f in frames):
            self.stop_recording()
            raise TypeError(f"render() must give numpy frames to record, got {type(frames[0]).__name__}")
        self.recorded_frames.extend(frames)
