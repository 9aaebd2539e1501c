"""The learning phase shared by the experiments: resume finished runs, run the rest, save each as it ends.

Run k of every reward uses the seed ``run_seed(seed, k)``; a run file is reused only if it was
written under the same parameters ``key`` (see :mod:`pts.experiments.store`).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

from .demonstration import DemoPhase
from .runs import Job, execute, run_seed
from .store import RunStore


def learning_phase(
    store: RunStore,
    key: str,
    p: Any,
    demo: DemoPhase,
    *,
    workers: int,
    env_id: str,
    progress: Callable[[str], None],
    backend: Any = None,
) -> tuple[dict[tuple[str, int], dict[str, Any]], float]:
    """Every (reward, run) of the experiment, loaded if finished under ``key`` or run now.

    ``p`` is the experiment's parameters (:class:`~pts.experiments.situp.SitUpParams`,
    :class:`~pts.experiments.walk.WalkParams`): its ``rewards``, ``runs``, ``seed``, ``q``, ``run``,
    ``online``, ``shaping`` and ``env_kwargs()`` are read.

    Returns:
        the run summaries by (reward, run index), and the wall time of the runs done now (s).
    """
    done: dict[tuple[str, int], dict[str, Any]] = {}
    jobs = []
    for k in range(p.runs):
        for reward in p.rewards:
            prev = store.load(reward, k, key)
            if prev is not None:
                done[(reward, k)] = prev
            else:
                jobs.append(Job(reward, k, run_seed(p.seed, k)))
    total = len(done) + len(jobs)
    if done:
        progress(f"resuming: {len(done)} of {total} runs already finished in {store.dir}")
    t0 = time.perf_counter()
    kw: dict[str, Any] = {"env_id": env_id, "env_kwargs": p.env_kwargs(), "shaping": p.shaping}
    if backend is not None:
        kw["backend"] = backend
    for job, summary, recs in execute(jobs, demo, p.q, p.run, workers, p.online, **kw):
        summary["key"] = key
        store.save(job.reward, job.run, summary, recs)
        done[(job.reward, job.run)] = summary
        n = len(done)
        el = time.perf_counter() - t0
        fresh = n - (total - len(jobs))
        eta = el / fresh * (total - n) if fresh else 0.0
        state = f"converged in {summary['speed']}" if summary["converged"] else f"failed after {summary['episodes']}"
        progress(f"[{n:>3}/{total}] {job.reward:>4} run {job.run}: {state} episodes  "
                 f"({summary['wall_s']:.1f} s; elapsed {el:.0f} s, ~{eta:.0f} s left)")
    return done, time.perf_counter() - t0
