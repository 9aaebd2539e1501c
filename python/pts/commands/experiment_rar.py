"""``pts experiment rar``: the roll-and-rise analysis (paper Sec. IV-3, Fig. 12c, Table IV).

Registered as one more sub-command of ``pts experiment`` (:mod:`pts.commands.experiment`
owns that command; this module only adds to its sub-parsers).
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

from ._common import (
    EXIT_USAGE, add_force_argument, add_quiet_argument, add_variant_argument, experiment_subparsers, output_folder,
    progress_of, seed,
)


def _rar(args: argparse.Namespace) -> int:
    import dataclasses

    from ..experiments.rar.experiment import RarParams, run_rar

    for name in ("trials", "random_per_length"):
        v = getattr(args, name)
        if v is not None and v < 1:
            raise SystemExit(f"pts experiment rar: --{name.replace('_', '-')} must be >= 1, got {v}")
    p = RarParams.quick(args.seed) if args.quick else RarParams(seed=args.seed)
    kw: dict[str, Any] = {k: v for k, v in (("n_trials", args.trials), ("random_per_length", args.random_per_length))
                          if v is not None}
    kw["variant"] = args.variant
    from ..experiments.folder import FolderBusy, ParamsMismatch

    output_folder("experiment rar", args.out)
    try:
        run_rar(args.out, dataclasses.replace(p, **kw), force=args.force, progress=progress_of(args))
    except (ParamsMismatch, FolderBusy) as e:
        print(f"pts experiment rar: error: {e}", file=sys.stderr)
        return EXIT_USAGE
    return 0


def register(subparsers: Any) -> None:
    """Add ``rar`` to the ``experiment`` command among ``subparsers`` (the ``pts`` sub-parsers)."""
    s = experiment_subparsers(subparsers).add_parser(
        "rar", help="Fig. 12c, Table IV (RAR): roll-and-rise trials vs the TS sit-up reference, random-length test",
        description="Six scripted roll-and-rise trials on the simulated iCub, compared with the TS sit-up "
        "reference under ED, TW and PTS (Fig. 12c), their PTS lengths next to TS/SS sit-ups (Table IV), and "
        "the similarity of random transition strings of growing length to the reference. Writes rar.md, "
        "rar_*.csv/.md/.png and rar_results.json to --out, and a section of report.md if the sit-up "
        "experiment's report is there.",
    )
    s.add_argument("-o", "--out", default="situp-results", help="output folder (default ./situp-results, next to "
                   "the sit-up experiment's report)")
    s.add_argument("--seed", type=seed, default=0, help="seed of the demonstrations and the trials (default 0)")
    s.add_argument("--trials", type=int, default=None, help="RAR trials (default 6; 2 with --quick)")
    s.add_argument("--random-per-length", type=int, default=None,
                   help="random strings per length (default 200; 50 with --quick)")
    s.add_argument("--quick", action="store_true", help="smoke version: 3 demonstrations, 2 SS, 2 RAR trials")
    add_variant_argument(s)
    add_force_argument(s)
    add_quiet_argument(s)
    s.set_defaults(func=_rar)
