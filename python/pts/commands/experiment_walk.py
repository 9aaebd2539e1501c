"""``pts experiment walk``: the paper's walk experiment (Sec. III-A2, III-B2, Fig. 8b, Fig. 12b, Table IV).

Registered as one more sub-command of ``pts experiment`` (:mod:`pts.commands.experiment` owns
that command; this module only adds to its sub-parsers).
"""

from __future__ import annotations

import argparse
import dataclasses
from typing import Any

from ._common import (
    add_backend_arguments, add_force_argument, add_learning_arguments, add_quiet_argument, add_variant_argument,
    backend_from_args, experiment_subparsers, learning_overrides, output_folder, progress_of, run_experiment, seed,
)


def _walk(args: argparse.Namespace) -> int:
    from ..experiments.situp.experiment import default_workers
    from ..experiments.walk.experiment import WalkParams, run_walk

    if args.runs is not None and args.runs < 1:
        raise SystemExit(f"pts experiment walk: --runs must be >= 1, got {args.runs}")
    p = WalkParams.quick(args.seed) if args.quick else WalkParams(seed=args.seed)
    kw: dict[str, Any] = {"online": args.online, "variant": args.variant}
    if args.runs is not None:
        kw["runs"] = args.runs
    p = dataclasses.replace(p, **kw, **learning_overrides(args, "experiment walk", p))
    backend = backend_from_args(args, "experiment walk", default_workers=default_workers())
    output_folder("experiment walk", args.out)
    def job(b: Any) -> object:
        return run_walk(args.out, p, backend=b, force=args.force, progress=progress_of(args))

    return run_experiment("experiment walk", f"{args.out}/runs", backend, job)


def register(subparsers: Any) -> None:
    """Add ``walk`` to the ``experiment`` command among ``subparsers`` (the ``pts`` sub-parsers)."""
    s = experiment_subparsers(subparsers).add_parser(
        "walk", help="Table III(b), Fig. 8b, Fig. 12b, Table IV (walk): learning the SS walk with PTS sub-goals",
        description="Demonstration phase (10 TS walks with good support, 3 with bad support), then Q-learning "
        "runs of the SS walk on the 24-cell grid for each sub-goal reward (none, PTS; ED, TW as an extension), "
        "then noisy SS walks of the learned sequence (Fig. 12b). Finished runs are saved as they finish; "
        "re-running with the same --out and parameters resumes.",
    )
    s.add_argument("-o", "--out", default="walk-results", help="output folder (default ./walk-results)")
    s.add_argument("--runs", type=int, default=None, help="runs per reward (default 10; 1 with --quick)")
    s.add_argument("--seed", type=seed, default=0, help="experiment seed (default 0)")
    s.add_argument("--quick", action="store_true", help="smoke version: 1 run per reward, 3 + 1 demonstrations")
    s.add_argument("--online", action="store_true",
                   help="reward and update after every step (the paper: offline, at the end of each episode)")
    add_learning_arguments(s, "1000; 60 with --quick")
    add_variant_argument(s)
    add_force_argument(s)
    add_quiet_argument(s)
    add_backend_arguments(s)
    s.set_defaults(func=_walk)
