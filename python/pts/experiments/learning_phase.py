"""The learning phase shared by the experiments: resume finished runs, run the rest, save each as it ends.

Run k of every reward uses the seed ``run_seed(seed, k)``; a run file is reused only if it was
written under the same parameters ``key`` (see :mod:`pts.experiments.store`).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

from .. import __version__
from .demonstration import DemoPhase
from .runs import Job, execute, run_seed
from .store import RunStore, params_key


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


def timing(t_start: float, demo_seconds: dict[str, float], t_runs: float, runs: dict[str, list[dict[str, Any]]],
           *, per_episode: bool = False, **stages: float) -> dict[str, float]:
    """results.json's ``timing``: the wall time since ``t_start`` (s), the demonstrations', the
    learning runs' wall time, the runs' physics, sub-goal and Q-update seconds summed over runs
    (with ``per_episode``, also the episode count and physics per episode), then ``stages``
    (e.g. ``analysis_s``) in the order given."""
    def summed(part: str) -> float:
        return sum(r["seconds"][part] for rs in runs.values() for r in rs)

    out = {"wall_s": time.perf_counter() - t_start, "demonstrations_s": sum(demo_seconds.values()),
           "runs_wall_s": t_runs}
    episodes = sum(r["episodes"] for rs in runs.values() for r in rs)
    physics = summed("env")
    if per_episode:
        out["episodes (all runs)"] = float(episodes)
    out["physics_s (summed over runs)"] = physics
    if per_episode:
        out["physics_s per episode"] = physics / episodes if episodes else 0.0
    out["subgoal_rewards_s (summed over runs)"] = summed("subgoal")
    out["q_updates_s (summed over runs)"] = summed("learn")
    return out | stages


def resumable_runs(
    out: Any, p: Any, demo: DemoPhase, key_fields: dict[str, Any], *, workers: int, env_id: str,
    progress: Callable[[str], None], backend: Any = None,
) -> tuple[RunStore, str, dict[tuple[str, int], dict[str, Any]], float]:
    """The learning phase of an experiment in folder ``out``: its run store, its resume key, every
    finished run by (reward, run index), and the phase's wall time (s).

    A finished run is reused only under the same parameters ``p.to_dict()``, code version and
    demonstrations (their summary, timings left out); ``key_fields`` (e.g. the results format)
    enter the key too."""
    key = params_key(key_fields | {"params": p.to_dict(), "version": __version__,
                                   "demo": demo.summary() | {"seconds": None}})
    store = RunStore(out)
    done, t_runs = learning_phase(store, key, p, demo, workers=workers, env_id=env_id, progress=progress,
                                  backend=backend)
    return store, key, done, t_runs
