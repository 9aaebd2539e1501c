"""``pts plot``: a Fig. 3-style picture of one trial (signals, change scores, transitions, PTS)."""

from __future__ import annotations

import argparse
from typing import Any

from ._common import EXIT_OK, add_file_command, choose_specs, data_errors, load_trials


@data_errors("plot")
def run(args: argparse.Namespace) -> int:
    from ..plot import plot_recording

    (rec,) = load_trials([args.file], args)
    specs = choose_specs(args, rec)
    plot_recording(rec, specs, path=args.output, title=args.title)
    print(args.output)
    return EXIT_OK


def register(sub: Any) -> None:
    """Add ``pts plot`` to the sub-command parsers."""
    p = add_file_command(
        sub, "plot", help="Fig. 3-style figure of one trial",
        description="Draw, for each sensor, its signal (channel units), its normalised RSST change "
        "score (0..1, shaded; dotted: the peak threshold) and its detected transitions (dashed), "
        "and the PTS symbols along the time axis (s). Needs matplotlib (pip install 'pts[plot]').",
        inputs=[("file", None, "FILE", "trial recording")],
        output="image file (.png, .pdf, .svg)", output_metavar="IMAGE", output_required=True,
    )
    p.add_argument("--title", help="figure title (default: the PTS string)")
    p.set_defaults(func=run)
