"""Roll-and-rise (RAR, paper Sec. IV-3): the seven Table II postures, switched at given times.

The scene is the sit-up bed with a step under the upper back and pelvis
(``situp.toml [rar.scene]``), the feet untied. The robot starts lying in a0 and is
commanded a1 ... a6 at the switch times (``[rar.task]``; the paper's experimenter chose
them by hand), each a minimum-jerk move at Table II's 60 deg/s peak joint velocity,
started from wherever the previous one had got to. A trial succeeds when the physics did
not diverge and the robot ends sitting (the sit-up's signed upright test). Times in s,
angles in deg.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from ... import presets, sensors
from ...recording import Recording
from ...scene import DivergedError, Scene, SitUpConfig

#: The RAR actions of Table II, by index.
RAR_ACTIONS: tuple[str, ...] = ("a0", "a1", "a2", "a3", "a4", "a5", "a6")


@dataclass(frozen=True)
class RarSchedule:
    """When each posture is commanded.

    Attributes:
        actions: posture names after a0, e.g. ``("a1", ..., "a6")``.
        switch_times: nominal command time of each (s, increasing, >= 0), same length.
        jitter_s: std of the seeded per-switch shift (s), the experimenter's hand.
        end_s: end of the trial (s), after the last switch.
    """

    actions: tuple[str, ...]
    switch_times: tuple[float, ...]
    jitter_s: float
    end_s: float

    def __post_init__(self) -> None:
        if len(self.actions) != len(self.switch_times) or not self.actions:
            raise ValueError(f"one switch time per action: {len(self.actions)} actions, "
                             f"{len(self.switch_times)} times")
        for a in self.actions:
            if a not in RAR_ACTIONS:
                raise ValueError(f"unknown RAR action {a!r}; known: {RAR_ACTIONS}")
        t = np.asarray(self.switch_times, dtype=float)
        if t[0] < 0 or np.any(np.diff(t) <= 0) or self.end_s <= t[-1]:
            raise ValueError(f"switch times must be >= 0, increasing and before end_s = {self.end_s}, "
                             f"got {list(self.switch_times)}")
        if self.jitter_s < 0:
            raise ValueError(f"jitter_s must be >= 0, got {self.jitter_s}")

    @classmethod
    def default(cls, **overrides: Any) -> RarSchedule:
        """``situp.toml [rar.task]``, with keyword overrides (``switch_times=...``, ...)."""
        t = presets.load("situp.toml")["rar"]["task"]
        kw: dict[str, Any] = {"actions": tuple(t["actions"]), "switch_times": tuple(float(x) for x in t["switch_times"]),
                              "jitter_s": float(t["switch_jitter_s"]), "end_s": float(t["end_s"])}
        kw.update(overrides)
        kw["actions"], kw["switch_times"] = tuple(kw["actions"]), tuple(float(x) for x in kw["switch_times"])
        return cls(**kw)

    def drawn(self, rng: np.random.Generator | None) -> np.ndarray:
        """The switch times of one trial (s, (n_actions,)), on the 5 ms grid, kept in order."""
        t = np.asarray(self.switch_times, dtype=float)
        if rng is not None and self.jitter_s > 0:
            t = t + self.jitter_s * rng.standard_normal(t.size)
        t = np.round(np.clip(t, 0.0, self.end_s - 0.05) * sensors.RATE_HZ) / sensors.RATE_HZ
        for k in range(1, t.size):  # a shift never swaps two switches
            t[k] = max(t[k], t[k - 1] + 1.0 / sensors.RATE_HZ)
        return t


def rar_config(overrides: dict[str, Any] | None = None) -> SitUpConfig:
    """The sit-up configuration with the RAR postures, step scene and trajectory speed.

    ``overrides`` are applied on top, as in :meth:`SitUpConfig.from_toml`.
    """
    rar = presets.load("situp.toml")["rar"]
    base = presets.load("situp.toml")
    scene = base["scene"] | rar["scene"]
    ov: dict[str, Any] = {"postures": rar["postures"], "scene": scene, "trajectory": rar["trajectory"]}
    for key, value in (overrides or {}).items():
        ov[key] = (ov[key] | value) if isinstance(value, dict) and key in ov else value
    return SitUpConfig.from_toml(ov)


def rar_scene(*, visual: bool = False, config: SitUpConfig | None = None) -> Scene:
    """A scene for RAR trials (compiled and settled once; reset per trial)."""
    return Scene(config or rar_config(), visual=visual)


class RarRun:
    """One RAR trial on ``scene``, one switch at a time (the scripted trials and the Gymnasium env).

    :meth:`begin` resets the scene and runs a0 until the first switch; each :meth:`act` commands
    a posture at the current switch time and runs to the next switch (the last to ``end_s``).
    """

    def __init__(self, scene: Scene, schedule: RarSchedule | None = None, *, noise: bool = True):
        if "step" not in scene.config.scene:
            raise ValueError("the scene has no step: build it with rar_scene() / rar_config()")
        self.scene, self.schedule, self.noise = scene, schedule or RarSchedule.default(), noise
        self.recorder: sensors.Recorder | None = None
        self.times = np.asarray(self.schedule.switch_times)
        self.k = 0  # switches made
        self.diverged = False
        self.actions: list[str] = []
        #: called with MjData after every 5 ms sample, the one at t = 0 included (e.g. to render frames)
        self.on_sample: Callable[[mujoco.MjData], None] | None = None

    @property
    def done(self) -> bool:
        """All switches made (or the physics diverged)."""
        return self.diverged or self.k >= len(self.times)

    def begin(self, seed: int | np.random.SeedSequence | np.random.Generator | None) -> None:
        """Reset (perturbation, friction, switch-time jitter and noise from ``seed``; None: nominal)."""
        rng = None if seed is None else np.random.default_rng(seed)
        self.scene.reset(rng)
        self.times = self.schedule.drawn(rng)
        self.recorder = sensors.Recorder(
            self.scene.robot, rng if rng is not None else np.random.default_rng(0),
            capacity=int(self.schedule.end_s * sensors.RATE_HZ) + 8, noise=self.noise and rng is not None)
        self.recorder.sample(self.scene.data)  # t = 0
        self.k, self.diverged, self.actions = 0, False, []
        if self.on_sample is not None:  # the t = 0 sample too: begin runs on to the first switch
            self.on_sample(self.scene.data)
        self._run(float(self.times[0]))  # a0: lying still until the first switch

    def act(self, name: str) -> None:
        """Command posture ``name`` (one of :data:`RAR_ACTIONS`) now and run to the next switch."""
        if self.recorder is None or self.done:
            raise RuntimeError("the trial is over or has not begun: call begin()")
        if name not in RAR_ACTIONS:
            raise ValueError(f"unknown RAR action {name!r}; known: {RAR_ACTIONS}")
        edges = [*self.times, self.schedule.end_s]
        self.scene.command(self.scene.postures[name])
        self.actions.append(name)
        self._run(round(float(edges[self.k + 1] - edges[self.k]) * sensors.RATE_HZ) / sensors.RATE_HZ)
        self.k += 1

    def _run(self, duration: float) -> None:
        if self.diverged:
            return
        try:
            self.scene.run(duration, self.recorder, on_sample=self.on_sample)
        except DivergedError:
            self.diverged = True

    def success(self) -> bool:
        """All switches made, not diverged, and sitting (the signed upright test)."""
        return bool(self.done and not self.diverged and self.scene.is_sitting())

    def recording(self) -> Recording:
        """The trial so far (kind "rar"); ``meta``: switch_times, actions, lean_deg, diverged."""
        assert self.recorder is not None
        return Recording(
            data=self.recorder.values, channel_names=self.recorder.names, time=self.recorder.times,
            rate_hz=sensors.RATE_HZ, symbols=sensors.table_i_channels("situp"), kind="rar", success=self.success(),
            meta={"switch_times": self.times.tolist(), "actions": list(self.actions),
                  "lean_deg": self.scene.torso_lean_deg(), "diverged": self.diverged},
        )


def run_trial(
    scene: Scene,
    seed: int | np.random.SeedSequence | np.random.Generator | None,
    *,
    schedule: RarSchedule | None = None,
    noise: bool = True,
) -> Recording:
    """One scripted RAR trial from ``seed`` (None: the nominal, noise-free start and switch times).

    Randomness (all from ``seed``): initial posture and bed friction (:meth:`Scene.reset`),
    the switch times (``schedule.jitter_s``), sensor noise.

    Returns:
        A Recording (kind "rar", 200 Hz, all channels) from t = 0 to ``end_s``; ``meta`` has
        ``switch_times``, ``actions``, ``lean_deg`` (final signed lean), ``diverged``.
    """
    run = RarRun(scene, schedule, noise=noise)
    run.begin(seed)
    for name in run.schedule.actions:
        if run.diverged:
            break
        run.act(name)
    return run.recording()


def roll_and_rise(
    n: int = 6,
    seed: int = 0,
    *,
    noise: bool = True,
    schedule: RarSchedule | None = None,
    scene: Scene | None = None,
) -> list[Recording]:
    """``n`` scripted RAR trials (paper: six), reproducible from ``seed``.

    Trial i uses child i of ``SeedSequence(seed)``, so the first k of ``n`` trials equal
    ``roll_and_rise(k, seed)``. Each Recording is (samples × 50 channels) at 200 Hz, the
    sit-up's channels and Table I symbols; ``success`` says whether it ended sitting.
    """
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise ValueError(f"n must be an int >= 1, got {n!r}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed must be an int >= 0, got {seed!r}")
    scene = scene or rar_scene()
    out = []
    for i, child in enumerate(np.random.SeedSequence(int(seed)).spawn(int(n))):
        rec = run_trial(scene, child, schedule=schedule, noise=noise)
        rec.meta["seed"] = (int(seed), i)
        out.append(rec)
    return out


def success_rate(recordings: Sequence[Recording]) -> float:
    """Fraction of successful trials."""
    return float(np.mean([r.success for r in recordings])) if recordings else float("nan")
