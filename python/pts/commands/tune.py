"""``pts tune``: choose (n_r, n_c) per sensor from the demonstrations, write a specs TOML."""

from __future__ import annotations

import argparse
from typing import Any

from ._common import EXIT_OK, add_file_command, choose_specs, data_errors, load_trials, refuse_input_as_output


def _ints(text: str) -> tuple[int, ...]:
    try:
        vals = tuple(int(v) for v in text.split(",") if v.strip())
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated integers, got {text!r}") from None
    if not vals:
        raise argparse.ArgumentTypeError("expected at least one integer")
    return vals


def format_tuning(result: Any) -> str:
    """The tuned specs in Table I's form, with each sensor's consistency and mean transitions."""
    from ..presets import format_table

    extra = {
        "consistency": [f"{s.score:.3f}" for s in result.sensors],
        "transitions": [f"{s.mean_events:.1f}" + ("" if s.in_range else " (!)") for s in result.sensors],
    }
    text = format_table(result.specs, extra)
    if not all(s.in_range for s in result.sensors):
        text += "\n(!) no grid point gave a mean number of transitions in the allowed range"
    return text + "\n"


@data_errors("tune")
def run(args: argparse.Namespace) -> int:
    refuse_input_as_output("tune", args, args.output)
    from ..specs_toml import save_specs
    from ..tune import tune

    demos = load_trials(args.files, args)
    specs = choose_specs(args, demos[0])
    if args.channels:
        names = [c for c in args.channels.split(",") if c]
        specs = [s for s in specs if s.channel in names or s.name in names or s.symbol in names]
        if not specs:
            raise ValueError(f"--channels {args.channels!r} matches no sensor")
    result = tune(demos, specs, n_r=args.n_r, n_c=args.n_c, tolerance=None if args.tolerance == 0 else args.tolerance,
                  min_events=args.min_events, max_events=args.max_events, chance=not args.no_chance, workers=args.jobs)
    print(format_tuning(result), end="")
    if args.output:
        save_specs(result.specs, args.output, header=(
            f"pts tune on {len(demos)} demonstrations (only the demonstrations were used)\n"
            f"grid n_r {list(result.n_r)}, n_c {list(result.n_c)}; tolerance {args.tolerance}"
        ))
        print(f"wrote {args.output}")
    return EXIT_OK


def register(sub: Any) -> None:
    """Add ``pts tune`` to the sub-command parsers."""
    from ..tune import DEFAULT_N_C, DEFAULT_N_R

    p = add_file_command(
        sub, "tune", help="choose RSST n_r, n_c per sensor from demonstrations",
        description="For each sensor, try every (n_r, n_c) of the grid and keep the one whose "
        "transitions recur most consistently across the given demonstrations: the mean over "
        "pairs of r = matched/max(|a|, |b|), matching transitions in order within --tolerance of "
        "each other in normalised time (fraction of the demo's duration), corrected for chance "
        "as (r - e)/(1 - e) with e the mean r of circularly shifted copies (1 = perfect, 0 = chance), among the grid points "
        "with a mean number of transitions in [--min-events, --max-events]. It uses ONLY the "
        "demonstrations given here (no trials of a learner, no labels). Prints the table in the "
        "form of paper Table I and writes it as a specs TOML (-o).",
        inputs=[("files", "+", "DEMO", "demonstration recordings (at least 2)")],
        output="write the tuned specs there", output_metavar="TOML",
    )
    p.add_argument("--channels", metavar="A,B,...", help="tune only these sensors (channel, name or symbol)")
    p.add_argument("--n-r", type=_ints, default=DEFAULT_N_R, metavar="LIST",
                   help=f"n_r candidates, samples (default {','.join(map(str, DEFAULT_N_R))})")
    p.add_argument("--n-c", type=_ints, default=DEFAULT_N_C, metavar="LIST",
                   help=f"n_c candidates (default {','.join(map(str, DEFAULT_N_C))})")
    p.add_argument("--tolerance", type=float, default=0.1, metavar="FRACTION",
                   help="max normalised-time distance of matched transitions (default 0.1; 0 = counts only)")
    p.add_argument("--min-events", type=float, default=1.0, help="least mean transitions per demo (default 1)")
    p.add_argument("--max-events", type=float, default=12.0, help="most mean transitions per demo (default 12)")
    p.add_argument("--no-chance", action="store_true",
                   help="do not correct the pair ratios for chance matches (default: corrected, 0 = chance)")
    p.set_defaults(func=run)
