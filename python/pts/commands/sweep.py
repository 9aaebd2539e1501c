"""``pts sweep situp``: learning runs of the sit-up over a grid of parameters and seeds, one table."""

from __future__ import annotations

import argparse
from typing import Any

from ._common import (
    HelpFormatter, add_backend_arguments, add_force_argument, add_quiet_argument, add_variant_argument,
    backend_from_args, output_folder, progress_of, run_experiment, seed,
)

EPILOG = """\
parameters (--param NAME=VALUES; values: a comma list, integers also A..B inclusive or A..B:STEP):
  alpha, discount (gamma, lambda), epsilon, q_init   Q-learning constants of eq. (4)
  max_episodes, n_consecutive                        a run fails after max_episodes, converges
                                                     after n_consecutive successes in a row
  reward                                             none, PTS, ED, TW, MLCS (or --reward)
  c_e, c_t                                           scales of eqs. (9), (10) (default: calibrated)
  n_r.SYMBOL, n_c.SYMBOL                             RSST windows of one Table I sensor (the
                                                     demonstrations are re-encoded; eq. 1 again)
  seed                                               the runs' seeds (default 0..9)
example: pts sweep situp --param epsilon=0.3,0.5 --param seed=0..99 --reward PTS,none --backend ray
output: sweep.csv (+ sweep.parquet with pyarrow): one row per run; summary.csv: one row per point;
  sweep.png: episodes used vs each parameter (median, 25-75 %, every seed); units.jsonl: finished
  runs, so that the same command resumes; sweep.json: grid, demonstrations, timing.
exit status: 0 ok, 1 some runs failed (the rest is kept), 2 usage error, 130 interrupted.
"""


def _param(text: str) -> str:
    from ..experiments.sweep.params import ParamError, parse_spec

    try:
        parse_spec(text)
    except ParamError as e:
        raise argparse.ArgumentTypeError(str(e)) from None
    return text


def _situp(args: argparse.Namespace) -> int:
    from ..experiments.situp.experiment import default_workers
    from ..experiments.sweep.experiment import run_sweep
    from ..experiments.sweep.params import ParamError, make_grid
    from ..experiments.sweep.units import SweepTask

    parser: argparse.ArgumentParser = args.parser
    if args.n_demos < 1:
        parser.error(f"--n-demos must be >= 1, got {args.n_demos}")
    try:
        rewards = None if args.reward is None else [r for r in args.reward.split(",")]
        grid = make_grid(args.param or [], rewards=rewards)
    except ParamError as e:
        parser.error(str(e))
    if args.decisions is not None and not 2 <= args.decisions <= 24:
        parser.error(f"--decisions must be in 2 … 24, got {args.decisions}")
    task = SweepTask(online=args.online, decisions=args.decisions, shaping=args.shaping, variant=args.variant)
    backend = backend_from_args(args, "sweep situp", default_workers=default_workers())
    output_folder("sweep situp", args.out)
    try:
        return run_experiment(
            "sweep situp", f"{args.out}/units.jsonl (and the table)", backend,
            lambda b: run_sweep(args.out, grid, n_demos=args.n_demos, demo_seed=args.demo_seed, task=task,
                                backend=b, force=args.force, progress=progress_of(args)),
        )
    except ParamError as e:
        parser.error(str(e))  # exits (2)


def register(subparsers: Any) -> None:
    """Add ``sweep`` (with its ``situp`` sub-command) to the ``pts`` command's sub-parsers."""
    e = subparsers.add_parser(
        "sweep", help="learning runs over a grid of parameters x seeds, one table and a figure",
        description="Run one learning run per point of a parameter grid and per seed; the results land "
        "in one table and a summary figure.",
    )
    sub = e.add_subparsers(dest="sweep", metavar="TASK", required=True)
    s = sub.add_parser(
        "situp", help="sweep the sit-up's learning runs (demonstrations made once)",
        description="Demonstration phase once (--n-demos TS sit-ups, --demo-seed), then one Q-learning run "
        "of the SS sit-up per point of the grid and per seed, on this machine or on Ray. Each finished "
        "run is saved at once; the same command again resumes (also after adding values or seeds).",
        epilog=EPILOG, formatter_class=HelpFormatter,
    )
    s.add_argument("--param", action="append", type=_param, metavar="NAME=VALUES",
                   help="a swept parameter and its values (repeatable); see below")
    s.add_argument("--reward", default=None, metavar="LIST",
                   help="comma list of sub-goal rewards: none, PTS, ED, TW, MLCS (default PTS)")
    s.add_argument("-o", "--out", default="sweep-results", help="output folder (default ./sweep-results)")
    s.add_argument("--demo-seed", type=seed, default=0, help="seed of the demonstration phase (default 0)")
    s.add_argument("--n-demos", type=int, default=10, help="TS demonstrations (default 10)")
    s.add_argument("--online", action="store_true",
                   help="reward and update after every step (the paper: offline, at the end of each episode)")
    s.add_argument("--decisions", type=int, default=None, metavar="K",
                   help="sweep the fine sit-up with K decisions (beyond the paper; see pts experiment situp)")
    s.add_argument("--shaping", choices=("paper", "potential"), default="paper",
                   help="how a sub-goal value becomes a reward: paper (eq. 7, default) or potential")
    add_variant_argument(s)
    add_force_argument(s)
    add_quiet_argument(s)
    add_backend_arguments(s)
    s.set_defaults(func=_situp, parser=s)
