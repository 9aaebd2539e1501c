"""Learning runs of an SS task (sit-up, walk), one process per core (paper Sec. III-A1).

Run k of every reward uses the same seed (common random numbers: the reward is the only
difference at the start); each run's result depends only on its seed, so the number of
worker processes does not change any number.
"""

from __future__ import annotations

import signal
import time
from collections.abc import Iterator
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass
from multiprocessing import get_context
from typing import Any

import numpy as np

from ..learn import Episode, QConfig, RunConfig, learn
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


_WORKER: dict[str, Any] = {}


def _init(demo: DemoPhase, q: QConfig, rc: RunConfig, online: bool = False, env_id: str = ENV_ID) -> None:
    import gymnasium as gym

    from .. import sim

    sim.register_envs()
    _WORKER.update(env=gym.make(env_id).unwrapped, demo=demo, q=q, rc=rc, online=online)


def _init_worker(demo: DemoPhase, q: QConfig, rc: RunConfig, online: bool, env_id: str) -> None:
    # Ctrl-C is the parent's to handle: it stops submitting, saves what finished, and exits.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _init(demo, q, rc, online, env_id)


def _keep_successes(i: int, ep: Episode) -> bool:
    return ep.success


def _run(job: Job) -> tuple[Job, dict[str, Any], list[np.ndarray]]:
    demo: DemoPhase = _WORKER["demo"]
    t0 = time.perf_counter()
    res = learn(_WORKER["env"], subgoal=demo.subgoal(job.reward), seed=job.seed, q_config=_WORKER["q"],
                run_config=_WORKER["rc"], keep=_keep_successes, online=_WORKER["online"])
    wall = time.perf_counter() - t0
    summary = res.to_dict() | {"reward": job.reward, "run": job.run, "seed": job.seed, "wall_s": wall}
    # The SS sit-ups a converged run ended with (its streak), Table I channels only.
    streak = res.kept[-_WORKER["rc"].n_consecutive:] if res.converged else []
    recs = []
    for ep in streak:
        assert ep.recording is not None and ep.channel_names is not None
        cols = [ep.channel_names.index(c) for c in demo.channels]
        recs.append(np.ascontiguousarray(ep.recording[:, cols]))
    return job, summary, recs


def execute(
    jobs: list[Job], demo: DemoPhase, q: QConfig, rc: RunConfig, workers: int, online: bool = False,
    env_id: str = ENV_ID,
) -> Iterator[tuple[Job, dict[str, Any], list[np.ndarray]]]:
    """Run ``jobs``; yields each (job, summary, SS recordings) as it finishes (any order).

    ``workers`` = 1 runs in this process; more use spawned processes (MuJoCo and EGL are
    not fork-safe). ``env_id`` is the Gymnasium id of the task (sit-up by default).
    Interrupting the generator cancels the runs not yet started.
    """
    if workers <= 1 or len(jobs) <= 1:
        _init(demo, q, rc, online, env_id)
        for job in jobs:
            yield _run(job)
        return
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=get_context("spawn"),
                               initializer=_init_worker, initargs=(demo, q, rc, online, env_id))
    try:
        pending = {pool.submit(_run, j) for j in jobs}
        while pending:
            done, pending = wait(pending, return_when=FIRST_COMPLETED)
            for f in done:
                yield f.result()
    finally:
        pool.shutdown(wait=True, cancel_futures=True)

