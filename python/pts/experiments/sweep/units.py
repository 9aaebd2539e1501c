"""One unit of a sweep (a point and a seed: one learning run), as a worker runs it.

The worker builds the env once (:func:`init`); a unit resolves its point into the learning
constants, the sub-goal (with its c^E, c^T, or per-sensor RSST windows, for which the
demonstrations are re-encoded once per worker and kept) and runs :func:`pts.learn.learn`.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass
from typing import Any

from ...learn import QConfig, RunConfig, learn
from .. import worker
from ..demonstration import DemoPhase, from_recordings
from .params import RSST_FIELDS

_Q_FIELDS = ("alpha", "discount", "epsilon", "q_init")
_RUN_FIELDS = ("max_episodes", "n_consecutive")


@dataclass(frozen=True)
class SweepUnit:
    """A point of the grid (``(name, value)`` pairs, reward included) and the run's seed."""

    point: tuple[tuple[str, Any], ...]
    seed: int

    def __repr__(self) -> str:
        from .params import label

        return f"SweepUnit({label(self.point, self.seed)})"


@dataclass(frozen=True)
class Resolved:
    """Everything a unit's run depends on besides the demonstrations (its resume key)."""

    reward: str
    q: QConfig
    run: RunConfig
    c_e: float | None  # None: the demonstrations' calibrated value
    c_t: float | None
    rsst: tuple[tuple[str, str, int], ...]  # (symbol, field, value) overrides, sorted
    seed: int

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready (the resume key is a hash of this)."""
        return {"reward": self.reward, "q": self.q.to_dict(), "run": dataclasses.asdict(self.run),
                "c_e": self.c_e, "c_t": self.c_t, "rsst": [list(r) for r in self.rsst], "seed": self.seed}


@dataclass(frozen=True)
class SweepTask:
    """What every unit of a sweep shares: the update mode and, beyond the paper, the fine sit-up
    (``decisions``), the shaping kind and the PTS variant.

    Attributes:
        online: reward and update after every step (the paper: at the end of each episode).
        decisions: None for the paper's sit-up; K for the fine sit-up (:mod:`pts.sim.tasks.situp.fine`).
        shaping: ``"paper"`` (eq. 7) or ``"potential"`` (:mod:`pts.learn.rewards`).
        variant: the PTS variant of the demonstrations and of g^P (:mod:`pts.variants`).
    """

    online: bool = False
    decisions: int | None = None
    shaping: str = "paper"
    variant: str = "paper"

    def __post_init__(self) -> None:
        from ...learn.rewards import check_shaping
        from ...variants import resolve as resolve_variant

        object.__setattr__(self, "variant", resolve_variant(self.variant))
        check_shaping(self.shaping)
        if self.decisions is not None:
            from ...sim.tasks.situp.fine import check_decisions

            check_decisions(self.decisions)

    def extras(self) -> dict[str, Any]:
        """The settings that differ from the paper's (``online`` aside): part of the resume key."""
        from ..situp.experiment import variant_dict

        return variant_dict({"decisions": self.decisions, "shaping": self.shaping, "variant": self.variant})

    def env_kwargs(self) -> dict[str, Any]:
        """Keyword arguments of ``gym.make("pts/SitUp-v0", ...)``."""
        return {} if self.decisions is None else {"decisions": self.decisions}

    def base_run(self) -> RunConfig:
        """The run limits a point does not set: the paper's, or the fine sit-up's 200 episodes."""
        if self.decisions is None:
            return RunConfig()
        from ...sim.tasks.situp.fine import fine_table

        return RunConfig(max_episodes=int(fine_table()["max_episodes"]))


def resolve(unit: SweepUnit, base_q: QConfig = QConfig(), base_run: RunConfig = RunConfig()) -> Resolved:
    """The unit's learning constants: its point over the defaults ``base_q``, ``base_run``."""
    d = dict(unit.point)
    q = dataclasses.replace(base_q, **{k: d[k] for k in _Q_FIELDS if k in d})
    rc = dataclasses.replace(base_run, **{k: int(d[k]) for k in _RUN_FIELDS if k in d})
    rsst = tuple(sorted((k.split(".", 1)[1], k.split(".", 1)[0], int(v)) for k, v in d.items()
                        if k.split(".", 1)[0] in RSST_FIELDS and "." in k))
    return Resolved(reward=str(d.get("reward", "PTS")), q=q, run=rc, c_e=d.get("c_e"), c_t=d.get("c_t"),
                    rsst=rsst, seed=int(unit.seed))


def with_rsst(demo: DemoPhase, rsst: tuple[tuple[str, str, int], ...]) -> DemoPhase:
    """The representation phase again with some sensors' n_r / n_c changed (reference by eq. 1
    and c^E, c^T recalibrated, as they depend on the PTS).

    Raises:
        ValueError: a symbol that is not one of the demonstrations' sensors.
    """
    if not rsst:
        return demo
    by_symbol = {s.symbol: s for s in demo.specs}
    changes: dict[str, dict[str, Any]] = {}
    for symbol, field, value in rsst:
        if symbol not in by_symbol:
            raise ValueError(f"{field}.{symbol}: no sensor has symbol {symbol!r}; symbols: {''.join(by_symbol)}")
        changes.setdefault(symbol, {})[field] = value
    specs = [dataclasses.replace(s, **changes.get(s.symbol, {})) for s in demo.specs]
    return from_recordings(demo.demos, specs, variant=demo.variant)


def init(demo: DemoPhase, task: SweepTask, env_id: str) -> None:
    """Per worker: the env and the demonstrations (:mod:`pts.experiments.worker`)."""
    worker.install(worker.LearningWorker(env=worker.make_env(env_id, task.env_kwargs()), demo=demo,
                                         online=task.online, shaping=task.shaping, task=task, phases={(): demo}))


def _phase(w: worker.LearningWorker, rsst: tuple[tuple[str, str, int], ...]) -> DemoPhase:
    if rsst not in w.phases:
        w.phases[rsst] = with_rsst(w.demo, rsst)
    return w.phases[rsst]


def run_unit(unit: SweepUnit) -> dict[str, Any]:
    """One learning run; returns its row (point, seed, converged, speed, episodes, wall_s, returns)."""
    w = worker.current()
    task: SweepTask = w.task
    r = resolve(unit, base_run=task.base_run())
    demo = _phase(w, r.rsst)
    demo = dataclasses.replace(demo, c_e=demo.c_e if r.c_e is None else r.c_e,
                               c_t=demo.c_t if r.c_t is None else r.c_t)
    t0 = time.perf_counter()
    res = learn(w.env, subgoal=demo.subgoal(r.reward), seed=r.seed, q_config=r.q, run_config=r.run,
                online=task.online, shaping=task.shaping)
    wall = time.perf_counter() - t0
    return {
        **dict(unit.point), "seed": unit.seed, "converged": res.converged, "speed": res.speed,
        "episodes": res.episodes, "wall_s": wall, "returns": [float(x) for x in res.returns],
        "reference": demo.reference, "c_e": demo.c_e, "c_t": demo.c_t,
    }
