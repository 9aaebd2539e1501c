"""The ``pts`` command."""

from __future__ import annotations

import argparse
import os
import signal
import sys
from collections.abc import Sequence


#: The optional packages a command may need, and the extra that installs each.
EXTRAS = {"gymnasium": "sim", "mujoco": "sim", "icub_models": "sim", "matplotlib": "plot", "pyarrow": "io",
          "ray": "ray", "rosbags": "ros"}


def missing_extra(e: ModuleNotFoundError) -> str | None:
    """The extra that installs the missing module of ``e``, or None if it is not an optional one."""
    return EXTRAS.get((e.name or "").split(".")[0])


def _demo(args: argparse.Namespace) -> int:
    from .demo import format_demo, run_demo

    print(format_demo(run_demo(seed=args.seed)))
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``pts`` command (one sub-command per job)."""
    from . import __version__

    p = argparse.ArgumentParser(
        prog="pts",
        description="Phase transfer sequences: RSST change points, PTS strings and LCS similarity.",
    )
    p.add_argument("--version", action="version", version=f"pts {__version__}")
    p.add_argument("-q", "--quiet", action="store_true", dest="global_quiet",
                   help="no progress lines on stderr from any command (errors and results still show)")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    d = sub.add_parser(
        "demo",
        help="encode a built-in 4-sensor example and compare it with a warped, rescaled copy",
        description="Encode a built-in multi-sensor example; print its change points, its PTS "
        "and its PTS/ED/TW similarity to a time-warped, rescaled copy of itself.",
    )
    from .commands._common import seed

    d.add_argument("--seed", type=seed, default=0, help="noise seed (default 0)")
    d.set_defaults(func=_demo)
    __import__("pts.commands.experiment", fromlist=["register"]).register(sub)
    __import__("pts.commands.experiment_rar", fromlist=["register"]).register(sub)
    __import__("pts.commands.sweep", fromlist=["register"]).register(sub)
    __import__("pts.commands.experiment_walk", fromlist=["register"]).register(sub)
    __import__("pts.commands.encode", fromlist=["register"]).register(sub)
    __import__("pts.commands.compare", fromlist=["register"]).register(sub)
    __import__("pts.commands.detect", fromlist=["register"]).register(sub)
    __import__("pts.commands.reference", fromlist=["register"]).register(sub)
    __import__("pts.commands.plot", fromlist=["register"]).register(sub)
    __import__("pts.commands.plot_matrix", fromlist=["register"]).register(sub)
    __import__("pts.commands.tune", fromlist=["register"]).register(sub)
    __import__("pts.commands.subgoals", fromlist=["register"]).register(sub)
    __import__("pts.commands.evaluate", fromlist=["register"]).register(sub)
    __import__("pts.commands.sim", fromlist=["register"]).register(sub)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit status (0 ok, 1 data error, 2 usage error, 130 interrupted)."""
    parser = build_parser()
    args, extra = parser.parse_known_args(argv)
    if args.global_quiet:
        args.quiet = True  # pts -q COMMAND: as the command's own -q
    if getattr(args, "command", None) == "sim":
        args.rest = [*extra, *args.rest]  # 'pts sim -h' and options go to the simulator's parser
    elif extra:
        parser.parse_args(argv)  # argparse's own "unrecognized arguments" error (exit 2)
    if not hasattr(args, "func"):
        parser.print_help()
        return 2
    try:
        status = int(args.func(args))
        sys.stdout.flush()  # a closed pipe shows here, not at interpreter exit
        return status
    except ModuleNotFoundError as e:
        extra = missing_extra(e)
        if extra is None:
            raise
        print(f"pts {args.command}: needs {e.name}, which is not installed; "
              f"install it with: pip install 'pts[{extra}]'", file=sys.stderr)
        return 1
    except KeyboardInterrupt:  # the commands that keep partial results say so themselves
        print(f"\npts {args.command}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # The reader went away (`pts demo | head -1`): as Python's docs on SIGPIPE advise, point
        # stdout at devnull so the final flush cannot fail again, and exit 1.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 1


def run() -> None:
    """The installed ``pts`` command: :func:`main`, then exit with its status.

    Once :func:`main` has returned, the command has finished or has reported its interruption and
    chosen its status; SIGINT is ignored from there on. Otherwise a Ctrl-C during the
    interpreter's teardown (≈ 0.3 s with the simulator loaded, when Python has put SIGINT back
    to its default action) would kill the process by SIGINT after the fact."""
    status = main()
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    sys.exit(status)


if __name__ == "__main__":
    run()
