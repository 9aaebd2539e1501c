"""Learning runs of an SS task (sit-up, walk), one unit of :mod:`pts.execution` each (paper Sec. III-A1).

Run k of every reward uses the same seed (common random numbers: the reward is the only
difference at the start); each run's result depends only on its seed, so neither the backend
nor the number of workers changes any number.
"""

from __future__ import annotations

import functools
import time
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..execution import Backend, LocalBackend
from ..learn import Episode, QConfig, RunConfig, learn
from . import worker
from .demonstration import DemoPhase

ENV_ID = "pts/SitUp-v0"


@dataclass(frozen=True)
class Job:
    """One run: reward kind, run index and its seed."""

    reward: str
    run: int
    seed: int


def run_seed(seed: int, run: int) -> int:
    """The seed of run ``run`` (shared by the four rewards), from the experiment seed."""
    return int(np.random.SeedSequence([seed, run]).generate_state(1)[0])


def _init(demo: DemoPhase, q: QConfig, rc: RunConfig, online: bool = False, env_id: str = ENV_ID,
          env_kwargs: dict[str, Any] | None = None, shaping: str = "paper") -> None:
    worker.install(worker.LearningWorker(env=worker.make_env(env_id, env_kwargs), demo=demo, q=q, run=rc,
                                         online=online, shaping=shaping))


def _keep_successes(i: int, ep: Episode) -> bool:
    return ep.success


def _run(job: Job) -> tuple[Job, dict[str, Any], list[np.ndarray]]:
    w = worker.current()
    demo = w.demo
    t0 = time.perf_counter()
    res = learn(w.env, subgoal=demo.subgoal(job.reward), seed=job.seed, q_config=w.q, run_config=w.run,
                keep=_keep_successes, online=w.online, shaping=w.shaping)
    wall = time.perf_counter() - t0
    summary = res.to_dict() | {"reward": job.reward, "run": job.run, "seed": job.seed, "wall_s": wall}
    # The SS sit-ups a converged run ended with (its streak), Table I channels only.
    streak = res.kept[-w.run.n_consecutive:] if res.converged else []
    recs = []
    for ep in streak:
        assert ep.recording is not None and ep.channel_names is not None
        cols = [ep.channel_names.index(c) for c in demo.channels]
        recs.append(np.ascontiguousarray(ep.recording[:, cols]))
    return job, summary, recs


def execute(
    jobs: list[Job], demo: DemoPhase, q: QConfig, rc: RunConfig, workers: int, online: bool = False,
    env_id: str = ENV_ID, backend: Backend | None = None, env_kwargs: dict[str, Any] | None = None,
    shaping: str = "paper",
) -> Iterator[tuple[Job, dict[str, Any], list[np.ndarray]]]:
    """Run ``jobs``; yields each (job, summary, SS recordings) as it finishes (any order).

    ``backend`` runs them (:mod:`pts.execution`); None = the local backend with ``workers``
    (1: in this process; more: spawned processes, MuJoCo and EGL are not fork-safe). Each worker
    builds the env ``env_id`` (the Gymnasium id of the task, sit-up by default; ``env_kwargs`` go to
    ``gym.make``, e.g. ``decisions`` of the fine sit-up) once; ``shaping`` is :func:`pts.learn.learn`'s. A run whose
    worker died is retried; one that cannot finish raises :class:`pts.execution.UnitsFailed`
    after the others. Interrupting the generator cancels the runs not yet started.
    """
    if backend is None:
        backend = LocalBackend(max(1, workers))
    init = functools.partial(_init, demo, q, rc, online, env_id, env_kwargs, shaping)
    for _, result in backend.map_unordered(_run, jobs, init=init):
        yield result
