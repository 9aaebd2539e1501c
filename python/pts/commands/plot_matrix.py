"""``pts plot-matrix``: the PTS similarity matrix of many trials as a heat map."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from ._common import EXIT_OK, add_file_command, choose_specs, data_errors, encode_all, load_trials


@data_errors("plot-matrix")
def run(args: argparse.Namespace) -> int:
    from ..plot import plot_similarity_matrix
    from ..ranking import choose_reference, similarity_matrix

    recs = load_trials(args.files, args)
    specs = choose_specs(args, recs[0])
    encs = encode_all(recs, specs, args.files, args)
    m = similarity_matrix(encs)
    ref = choose_reference(encs).index if len(encs) > 0 else None
    names = [Path(f).name for f in args.files]
    labels = names if len(set(names)) == len(names) else list(args.files)  # short, if unambiguous
    plot_similarity_matrix(m, labels, reference=ref, path=args.output)
    print(args.output)
    return EXIT_OK


def register(sub: Any) -> None:
    """Add ``pts plot-matrix`` to the sub-command parsers."""
    p = add_file_command(
        sub, "plot-matrix", help="heat map of the PTS similarity of many trials",
        description="Encode every trial and draw S[i, j] = |LCS(o_i, o_j)| / |o_i| (row i as the "
        "reference), with the eq. (1) reference outlined. Needs matplotlib (pip install 'pts[plot]').",
        inputs=[("files", "+", "FILE", "trial recordings")],
        output="image file (.png, .pdf, .svg)", output_metavar="IMAGE", output_required=True,
    )
    p.set_defaults(func=run)
