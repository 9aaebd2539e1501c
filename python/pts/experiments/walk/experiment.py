"""The walk experiment of the paper, end to end (Sec. III-A2, III-B2).

Demonstration phase (N_dm TS walks with good support, a few with bad support, reference by
eq. 1), then ``runs`` learning runs of the SS walk (``pts/Walk-v0``) for each reward (none and
PTS as in the paper; ED and TW as an extension), then noisy SS walks of the learned sequence for
Fig. 12(b), then Table III(b), Fig. 8(b), Fig. 12(b) and Table IV (walk columns), written to
``out``. Each finished run is saved at once; running again with the same folder and parameters
skips the finished runs (same store and resume key rules as :mod:`pts.experiments.situp`).
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from ... import __version__
from ...encoding import encode
from ...learn import QConfig, RunConfig
from .. import curves, statistics
from . import analysis as walk_analysis
from . import paper as walk_paper
from . import report as walk_report
from ..figures import available as figures_available
from ..learning_phase import resumable_runs, timing
from ..runs import run_seed
from ..folder import locked
from ..situp.experiment import check_learning_params, claim_runs, default_workers, unique, variant_dict
from ..store import RunStore
from .demonstration import WalkDemos, walk_demonstration_phase
from .noise import noisy_walks

ENV_ID = "pts/Walk-v0"
#: Bumped when a run file's content changes, so that old run files are not resumed.
RESULTS_FORMAT = 1


@dataclass(frozen=True)
class WalkParams:
    """The walk experiment's parameters (all of them go into results.json and the resume key)."""

    runs: int = 10
    seed: int = 0
    n_demos: int = 10
    n_bad: int = 3
    rewards: tuple[str, ...] = ("none", "PTS", "ED", "TW")
    q: QConfig = QConfig()
    run: RunConfig = RunConfig(max_episodes=1000)
    online: bool = False
    noise_sigma_deg: float = 10.0
    noise_successes: int = 10
    noise_failures: int = 10
    noise_max_tries: int = 400
    variant: str = "paper"  # the PTS variant (pts.variants): encodings, reference rule, g^P, Fig. 12b, Table IV
    shaping: str = "paper"  # how g becomes a reward: eq. (7), or "potential" (pts.learn.rewards)

    def __post_init__(self) -> None:
        from ...variants import resolve

        object.__setattr__(self, "variant", resolve(self.variant))
        if self.runs < 1 or self.n_demos < 2 or self.n_bad < 0:
            raise ValueError(f"need runs >= 1, n_demos >= 2, n_bad >= 0; got {self.runs}, {self.n_demos}, {self.n_bad}")
        check_learning_params(self.runs, self.rewards, self.shaping)

    def env_kwargs(self) -> dict[str, Any]:
        """Keyword arguments of ``gym.make("pts/Walk-v0", ...)``: none."""
        return {}

    @classmethod
    def quick(cls, seed: int = 0) -> WalkParams:
        """The smoke version: 1 run per reward of at most 60 episodes, 3 + 1 demonstrations, 3 + 3 noisy walks."""
        return cls(runs=1, seed=seed, n_demos=3, n_bad=1, run=RunConfig(max_episodes=60),
                   noise_successes=3, noise_failures=3, noise_max_tries=60)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready parameters; ``variant`` only when it is not ``paper``."""
        return variant_dict(asdict(self) | {"rewards": list(self.rewards)})


def _print(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def run_walk(
    out: Path | str,
    params: WalkParams | None = None,
    *,
    workers: int | None = None,
    backend: Any = None,
    progress: Callable[[str], None] = _print,
    force: bool = False,
) -> dict[str, Any]:
    """Run (or resume) the walk experiment into ``out``; returns the results dict of results.json.

    Args:
        workers: worker processes of the local backend (default: both cores).
        backend: a :mod:`pts.execution` backend (e.g. Ray); None = local processes.
        force: replace runs of other parameters in ``out`` (else
            :class:`~pts.experiments.folder.ParamsMismatch`).
    """
    p = params or WalkParams()
    out = Path(out)
    with locked(out):
        claim_runs(out, {"task": "walk", "format": RESULTS_FORMAT, "params": p.to_dict()}, force)
        return _run(out, p, workers, backend, progress)


def _run(out: Path, p: WalkParams, workers: int | None, backend: Any,
         progress: Callable[[str], None]) -> dict[str, Any]:
    t_start = time.perf_counter()
    progress(f"demonstration phase: {p.n_demos} TS walks with good support, {p.n_bad} with bad support ...")
    if p.variant != "paper":
        progress(f"  PTS variant {p.variant}")
    demos = walk_demonstration_phase(p.n_demos, p.n_bad, p.seed, variant=p.variant)
    ph = demos.phase
    progress(f"  reference i^r = {ph.reference}, PTS lengths {[len(e) for e in ph.encodings]}, "
             f"c^E = {ph.c_e:.3g}, c^T = {ph.c_t:.3g}, bad support completed: {list(demos.bad_success)}")
    store, key, done, t_runs = resumable_runs(out, p, ph, {"format": RESULTS_FORMAT, "task": "walk"}, env_id=ENV_ID,
                                              workers=workers or default_workers(), progress=progress, backend=backend)
    return _finish(out, p, demos, done, store, key, t_start, t_runs, progress)


def _finish(
    out: Path, p: WalkParams, demos: WalkDemos, done: dict[tuple[str, int], dict[str, Any]], store: RunStore,
    key: str, t_start: float, t_runs: float, progress: Callable[[str], None],
) -> dict[str, Any]:
    ph = demos.phase
    runs = {r: [done[(r, k)] for k in range(p.runs)] for r in p.rewards}
    rows = walk_analysis.table_iii_walk(runs, p.run.max_episodes)
    stats = statistics.reward_statistics(runs, p.run.max_episodes, walk_paper.FAST_EPISODES)
    seq = walk_analysis.learned_sequence(runs, p.run.n_consecutive)
    t0 = time.perf_counter()
    if seq is None:
        progress("no run converged: the noisy SS walks of Fig. 12(b) use the nominal sequence (1, 2, 1)")
        seq = (1, 2, 1)
    progress(f"noisy SS walks of {list(seq)} (N(0, {p.noise_sigma_deg}°)) for Fig. 12(b) ...")
    nw = noisy_walks(seq, ph.channels, p.seed, n_success=p.noise_successes, n_failure=p.noise_failures,
                     sigma_deg=p.noise_sigma_deg, max_tries=p.noise_max_tries, progress=progress)
    t_noise = time.perf_counter() - t0
    t0 = time.perf_counter()
    rob = walk_analysis.robustness_walk(demos, {"bad": demos.bad, "ss": nw.successes, "failure": nw.failures})
    streaks = unique([rec for r in p.rewards for k in range(p.runs) for rec in store.recordings(r, k)])
    if ph.variant == "paper":
        ss_lengths = [int(encode(m, ph.specs, channel_names=ph.channels).codes.size) for m in streaks]
    else:
        ss_lengths = [len(ph.encode(m).codes) for m in streaks]
    t4 = walk_analysis.table_iv_walk(demos, ss_lengths)
    t_analysis = time.perf_counter() - t0
    figs: list[str] = []
    t0 = time.perf_counter()
    if figures_available():
        from .. import figures
        from . import figures as walk_figures

        walk_figures.fig8b(runs, out / "fig8b.png")
        walk_figures.fig12b(rob, out / "fig12b.png")
        figures.fig3(ph, out / "fig3_walk.png")
        curves.fig_convergence(runs, p.run.max_episodes, out / "fig8b_bands.png",
                               f"walk: runs converged by episode, 95 % bands ({p.runs} runs per reward)")
        figs = ["fig8b.png", "fig8b_bands.png", "fig12b.png", "fig3_walk.png"]
    else:
        progress("matplotlib is not installed: figures skipped (pip install matplotlib)")
    t_fig = time.perf_counter() - t0
    results = {
        "version": __version__, "task": "walk", "variant": p.variant, "params": p.to_dict(), "key": key,
        "run_seeds": [run_seed(p.seed, k) for k in range(p.runs)],
        "demonstrations": demos.summary(),
        "table_iii_walk": rows, "statistics": stats, "fig12b": rob, "table_iv_walk": t4,
        "noisy_walks": {"actions": list(seq), "tries": nw.tries, "n_success": len(nw.successes),
                        "n_failure": len(nw.failures), "seeds": [list(s) for s in nw.seeds]},
        "runs": runs,
        "timing": timing(t_start, ph.seconds, t_runs, runs, per_episode=True, noisy_walks_s=t_noise,
                         analysis_s=t_analysis, figures_s=t_fig),
    }
    walk_report.write_tables(out, rows, t4, rob)
    walk_report.write_report(out, results, figs)
    progress("\n" + walk_report.table_iii_walk_markdown(rows))
    progress(walk_report.fig12b_markdown(rob))
    progress(f"report: {out / 'report.md'}")
    print(statistics.format_statistics(stats), end="", flush=True)  # the result, on stdout
    return results
