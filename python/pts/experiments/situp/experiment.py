"""The sit-up experiment of the paper, end to end (Sec. III-A1, III-B1).

Demonstration phase (N_dm TS sit-ups, reference by eq. 1), then ``runs`` learning runs of
the SS sit-up for each reward (none, PTS, ED, TW), then Table III, Fig. 8(a), Fig. 12(a),
Table IV and a Fig. 3-style figure, written to ``out``. Each finished run is saved at once;
running again with the same folder and parameters skips the finished runs.
"""

from __future__ import annotations

import hashlib
import os
import sys
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ... import __version__
from ...execution import Backend
from ...learn import QConfig, RunConfig
from .. import analysis, curves, figures, paper, report, statistics
from ..demonstration import DemoPhase, demonstration_phase
from ..learning_phase import resumable_runs, timing
from ..runs import ENV_ID, run_seed
from ..folder import claim, locked, remove
from ..store import RunStore
from ..subgoal_section import subgoal_results


#: Bumped when a run file's content changes, so that old run files are not resumed.
RESULTS_FORMAT = 2


@dataclass(frozen=True)
class SitUpParams:
    """The experiment's parameters (all of them go into results.json and the resume key)."""

    runs: int = 10
    seed: int = 0
    n_demos: int = 10
    rewards: tuple[str, ...] = paper.REWARDS
    q: QConfig = QConfig()
    run: RunConfig = RunConfig()
    online: bool = False  # the paper updates offline, at the end of each episode
    variant: str = "paper"  # the PTS variant (pts.variants): encodings, reference rule, g^P, Fig. 12a, Table IV
    shaping: str = "paper"  # how g becomes a reward: eq. (7), or "potential" (pts.learn.rewards)
    decisions: int | None = None  # None: the paper's task; K: the fine sit-up (pts.sim.tasks.situp.fine)

    def __post_init__(self) -> None:
        from ...variants import resolve

        object.__setattr__(self, "variant", resolve(self.variant))
        check_learning_params(self.runs, self.rewards, self.shaping)
        if self.decisions is not None:
            from ...sim.tasks.situp.fine import check_decisions

            check_decisions(self.decisions)

    def env_kwargs(self) -> dict[str, Any]:
        """Keyword arguments of ``gym.make("pts/SitUp-v0", ...)``: ``decisions`` for the fine sit-up."""
        return {} if self.decisions is None else {"decisions": self.decisions}

    @classmethod
    def quick(cls, seed: int = 0) -> SitUpParams:
        """The CI smoke version: 2 runs per reward, 3 demonstrations."""
        return cls(runs=2, seed=seed, n_demos=3)

    @classmethod
    def fine(cls, decisions: int | None = None, **kw: Any) -> SitUpParams:
        """The fine sit-up (K = ``decisions``, default ``[fine].decisions`` = 4) with its run limit
        (``[fine].max_episodes``); ``kw`` sets the other parameters."""
        from ...sim.tasks.situp.fine import default_decisions, fine_table

        run = RunConfig(max_episodes=int(fine_table()["max_episodes"]))
        return cls(**({"run": run} | kw | {"decisions": default_decisions() if decisions is None else decisions}))

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready parameters; ``variant`` only when it is not ``paper`` (so the paper's
        parameters, and the folders holding its runs, stay as they were)."""
        return variant_dict(asdict(self) | {"rewards": list(self.rewards)})


#: Parameters written into results.json (and the resume key) only where they differ from the paper's
#: setting, so that the folders holding the paper's runs keep their keys.
_PAPER_SETTING: dict[str, Any] = {"variant": "paper", "shaping": "paper", "decisions": None}


def variant_dict(d: dict[str, Any]) -> dict[str, Any]:
    """Parameters ``d`` without ``variant``, ``shaping`` and ``decisions`` where they are the paper's."""
    return {k: v for k, v in d.items() if not (k in _PAPER_SETTING and v == _PAPER_SETTING[k])}


def check_learning_params(runs: int, rewards: tuple[str, ...], shaping: str) -> None:
    """ValueError unless ``runs`` >= 1, ``rewards`` a non-empty list of known rewards without repeats
    (:data:`pts.experiments.paper.ALL_REWARDS`) and ``shaping`` one of :data:`pts.learn.SHAPINGS`."""
    from ...learn.rewards import check_shaping

    if isinstance(runs, bool) or not isinstance(runs, int) or runs < 1:
        raise ValueError(f"runs must be an int >= 1, got {runs!r}")
    bad = [r for r in rewards if r not in paper.ALL_REWARDS]
    if bad or not rewards or len(set(rewards)) != len(rewards):
        raise ValueError(f"rewards must be a non-empty list without repeats of {', '.join(paper.ALL_REWARDS)}; "
                         f"got {list(rewards)}")
    check_shaping(shaping)


def unique(recordings: list[np.ndarray]) -> list[np.ndarray]:
    """``recordings`` without repeats: run k of every reward shares its episode seeds, so the same
    action sequence in the same episode gives the same recording, which must count once."""
    seen: set[bytes] = set()
    out = []
    for r in recordings:
        h = hashlib.sha256(r.tobytes()).digest()
        if h not in seen:
            seen.add(h)
            out.append(r)
    return out


def default_workers() -> int:
    """Both cores (at most 2: the machine is shared), 1 on a single-core machine."""
    return max(1, min(2, os.cpu_count() or 1))


def _print(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def run_situp(
    out: Path | str,
    params: SitUpParams | None = None,
    *,
    workers: int | None = None,
    backend: Backend | None = None,
    progress: Callable[[str], None] = _print,
    force: bool = False,
) -> dict[str, Any]:
    """Run (or resume) the sit-up experiment into ``out``; returns the results dict of results.json.

    ``backend`` runs the learning runs (:mod:`pts.execution`; e.g. ``get_backend("ray")``);
    None = the local backend with ``workers`` processes (default: both cores). The results do not
    depend on either.

    Raises:
        pts.experiments.folder.ParamsMismatch: ``out`` holds runs of other parameters (``force``
            clears them instead).
        pts.experiments.folder.FolderBusy: another process is writing to ``out``.
    """
    p = params or SitUpParams()
    out = Path(out)
    with locked(out):
        claim_runs(out, {"task": "situp", "format": RESULTS_FORMAT, "params": p.to_dict()}, force)
        return _run(out, p, workers, backend, progress)


def claim_runs(out: Path, params: dict[str, Any], force: bool) -> None:
    """Claim ``out``'s learning runs for ``params`` (:func:`~pts.experiments.folder.claim`); with
    ``force``, runs of other parameters are deleted."""
    def clear() -> None:
        if (out / "runs").is_dir():
            remove(sorted((out / "runs").iterdir()))

    claim(out, "learning runs", params, force=force, clear=clear)


def _run(out: Path, p: SitUpParams, workers: int | None, backend: Backend | None,
         progress: Callable[[str], None]) -> dict[str, Any]:
    t_start = time.perf_counter()
    progress(f"demonstration phase: {p.n_demos} TS sit-ups ..."
             + ("" if p.variant == "paper" else f" (PTS variant {p.variant})"))
    demo = demonstration_phase(p.n_demos, p.seed, variant=p.variant)
    progress(f"  reference i^r = {demo.reference}, PTS lengths {[len(e) for e in demo.encodings]}, "
             f"c^E = {demo.c_e:.3g}, c^T = {demo.c_t:.3g}")
    store, key, done, t_runs = resumable_runs(out, p, demo, {"format": RESULTS_FORMAT}, env_id=ENV_ID,
                                              workers=workers or default_workers(), progress=progress, backend=backend)
    return _finish(out, p, demo, done, store, key, t_start, t_runs, progress)


def _finish(
    out: Path, p: SitUpParams, demo: DemoPhase, done: dict[tuple[str, int], dict[str, Any]], store: RunStore,
    key: str, t_start: float, t_runs: float, progress: Callable[[str], None],
) -> dict[str, Any]:
    t0 = time.perf_counter()
    runs = {r: [done[(r, k)] for k in range(p.runs)] for r in p.rewards}
    ss = unique([rec for r in p.rewards for k in range(p.runs) for rec in store.recordings(r, k)])
    rows = analysis.table_iii(runs, p.run.max_episodes, paper_task=p.decisions is None)
    stats = statistics.reward_statistics(runs, p.run.max_episodes, analysis.FAST_EPISODES)
    rob = analysis.robustness(demo, ss)
    t4 = analysis.table_iv(demo, rob["ss_lengths"])
    usage = analysis.shaping_usage(runs)
    goals = subgoal_results(demo.demos, ss, demo.specs, demo.channels)
    t_analysis = time.perf_counter() - t0
    figs: list[str] = []
    t0 = time.perf_counter()
    if figures.available():
        figures.fig8a(runs, out / "fig8a.png")
        task = "sit-up" if p.decisions is None else f"fine sit-up, K = {p.decisions}"
        curves.fig_convergence(runs, p.run.max_episodes, out / "fig8a_bands.png",
                               f"{task}: runs converged by episode, 95 % bands ({p.runs} runs per reward)")
        figures.fig12a(rob, out / "fig12a.png")
        figures.fig3(demo, out / "fig3.png")
        figs = ["fig8a.png", "fig8a_bands.png", "fig12a.png", "fig3.png"]
    else:
        progress("matplotlib is not installed: figures skipped (pip install matplotlib)")
    t_fig = time.perf_counter() - t0
    results = {
        "version": __version__, "variant": p.variant, "params": p.to_dict(), "key": key,
        "run_seeds": [run_seed(p.seed, k) for k in range(p.runs)],
        "demonstrations": demo.summary(),
        "table_iii": rows, "statistics": stats, "fig12a": rob, "table_iv": t4, "shaping_usage": usage, "subgoals": goals,
        "runs": {r: rs for r, rs in runs.items()},
        "timing": timing(t_start, demo.seconds, t_runs, runs, analysis_s=t_analysis, figures_s=t_fig),
    }
    report.write_tables(out, rows, t4, rob)
    report.write_report(out, results, figs)
    progress("\n" + report.table_iii_markdown(rows))
    progress(report.fig12a_markdown(rob))
    progress(f"report: {out / 'report.md'}")
    print(statistics.format_statistics(stats), end="", flush=True)  # the result, on stdout
    return results
