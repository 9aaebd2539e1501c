"""``pts experiment situp``: the paper's sit-up experiment, written to an output folder."""

from __future__ import annotations

import argparse
import dataclasses
from typing import Any

from ._common import (
    add_backend_arguments, add_force_argument, add_learning_arguments, add_quiet_argument, add_variant_argument,
    backend_from_args, learning_overrides, output_folder, progress_of, run_experiment, seed,
)


def _situp(args: argparse.Namespace) -> int:
    from ..experiments.situp.experiment import SitUpParams, default_workers, run_situp

    if args.runs is not None and args.runs < 1:
        raise SystemExit(f"pts experiment situp: --runs must be >= 1, got {args.runs}")
    if args.decisions is not None and not 2 <= args.decisions <= 24:
        raise SystemExit(f"pts experiment situp: --decisions must be in 2 … 24, got {args.decisions}")
    backend = backend_from_args(args, "experiment situp", default_workers=default_workers())
    output_folder("experiment situp", args.out)
    p = SitUpParams.quick(args.seed) if args.quick else SitUpParams(seed=args.seed)
    if args.decisions is not None:
        p = SitUpParams.fine(args.decisions, runs=p.runs, seed=p.seed, n_demos=p.n_demos)
    p = dataclasses.replace(p, online=args.online, variant=args.variant,
                            **({} if args.runs is None else {"runs": args.runs}),
                            **learning_overrides(args, "experiment situp", p))
    def job(b: Any) -> object:
        return run_situp(args.out, p, backend=b, force=args.force, progress=progress_of(args))

    return run_experiment("experiment situp", f"{args.out}/runs", backend, job)


def register(subparsers: Any) -> None:
    """Add ``experiment`` (with its ``situp`` sub-command) to the ``pts`` command's sub-parsers."""
    e = subparsers.add_parser(
        "experiment", help="run one of the paper's experiments on the simulated iCub and write a report",
        description="Run one of the paper's experiments on the simulated iCub; tables, figures, "
        "results.json and report.md go to the output folder.",
    )
    sub = e.add_subparsers(dest="experiment", metavar="EXPERIMENT", required=True)
    s = sub.add_parser(
        "situp", help="Table III, Fig. 8a, Fig. 12a, Table IV: learning the SS sit-up with PTS/ED/TW sub-goals",
        description="Demonstration phase (10 TS sit-ups), then 10 Q-learning runs of the SS sit-up for each "
        "sub-goal reward (none, PTS, ED, TW). Finished runs are saved as they finish; re-running with the "
        "same --out and parameters resumes.",
    )
    s.add_argument("-o", "--out", default="situp-results", help="output folder (default ./situp-results)")
    s.add_argument("--runs", type=int, default=None, help="runs per reward (default 10; 2 with --quick)")
    s.add_argument("--seed", type=seed, default=0, help="experiment seed (default 0)")
    s.add_argument("--quick", action="store_true", help="smoke version: 2 runs per reward, 3 demonstrations")
    s.add_argument("--online", action="store_true",
                   help="reward and update after every step (the paper: offline, at the end of each episode)")
    s.add_argument("--decisions", type=int, default=None, metavar="K",
                   help="the fine sit-up (beyond the paper; docs/experiments.md): K decisions at k*1.2/K s, "
                   "a fourth action a3 (half-way posture), K + 1 states, runs of at most 200 episodes")
    add_learning_arguments(s, "40; 200 with --decisions")
    add_variant_argument(s)
    add_force_argument(s)
    add_quiet_argument(s)
    add_backend_arguments(s)
    s.set_defaults(func=_situp)
