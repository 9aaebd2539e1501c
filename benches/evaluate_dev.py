"""``pts evaluate`` on the development data: BasicMotions (official TRAIN/TEST split) and HuGaDB
(stand-up vs sit-down segments, leave one sit → stand → sit cycle out).

The data lie outside the project, in ``../shared/data/`` next to the repository root (see its
README), or wherever ``$PTS_DEV_DATA`` or ``--data`` points.

Run:  python benches/evaluate_dev.py [--methods pts,pts_paper,ed,dtw] [--json OUT] [--jobs N]
Prints one table per data set (methods side by side) on stdout; ``--json`` writes
``{"BasicMotions": result, "HuGaDB": result}`` (each as :func:`pts.evaluation.evaluate` returns).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path
from typing import Any

from pts.evaluation import datasets, evaluate, format_table

REPO = Path(__file__).resolve().parents[1]
HUGADB_FILE = "HuGaDB/HuGaDB_v2_various_01_00.txt"


def dev_data(explicit: str | None = None) -> Path:
    """The development data folder: ``explicit``, else ``$PTS_DEV_DATA``, else ``../shared/data``."""
    for cand in (explicit, os.environ.get("PTS_DEV_DATA"), REPO.parent / "shared" / "data"):
        if cand and Path(cand).is_dir():
            return Path(cand)
    raise SystemExit("evaluate_dev: no development data (give --data DIR or set PTS_DEV_DATA)")


def run(data: Path, methods: list[str], jobs: int) -> dict[str, Any]:
    """Both evaluations; each table is printed as soon as it is done."""
    out: dict[str, Any] = {}
    bm = datasets.basic_motions(data / "BasicMotions")
    hg = datasets.hugadb_sit_stand(data / HUGADB_FILE)
    for name, col, protocol in (("BasicMotions", bm, "split"), ("HuGaDB", hg, "logo")):
        res = evaluate(col.recordings, col.labels, col.groups, methods=methods, protocol=protocol,
                       splits=col.splits, jobs=jobs)
        out[name] = res
        print(f"{name}\n{format_table(res)}", flush=True)
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--methods", default="pts,pts_paper,ed,dtw", help="comma-separated (default %(default)s)")
    p.add_argument("--json", metavar="OUT", help="write the results as JSON")
    p.add_argument("--jobs", type=int, default=1, help="processes (default 1)")
    p.add_argument("--data", metavar="DIR", help="development data folder (default ../shared/data)")
    args = p.parse_args(argv)
    try:
        out = run(dev_data(args.data), [m for m in args.methods.split(",") if m], args.jobs)
    except (ValueError, LookupError) as e:
        print(f"evaluate_dev: error: {e}", file=sys.stderr)
        return 2
    if args.json:
        Path(args.json).write_text(json.dumps(out, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
