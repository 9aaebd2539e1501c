"""What the file-reading sub-commands share: input options, loading with progress, spec
choice, output, and the exit-code contract (0 ok, 1 data error, 2 usage error)."""

from __future__ import annotations

import argparse
import functools
import os
import sys
from collections.abc import Callable, Sequence
from typing import Any, TextIO

from ..recording import Recording
from ..spec import SensorSpec

EXIT_OK, EXIT_DATA, EXIT_USAGE = 0, 1, 2

EPILOG = """\
input files: .csv/.tsv (header of channel names, a time column 'time'/'t'/'timestamp' in s,
  units as 'name [unit]' or in a second row), .npz, .parquet/.pq (pip install 'pts[io]'),
  YARP dump folders, ROS 2 bags (a rosbag2 folder, .mcap, .db3; pip install 'pts[ros]').
units: time in seconds, rates in Hz; n_r, n_c and peak windows count samples; channel values
  stay in the file's units.
specs: --specs FILE.toml ([[sensor]] tables: symbol, channel, n_r, n_c, ...) or --preset
  (paper Table I: situp-sim, situp-real, walk-sim, walk-real). Default: one sensor per channel,
  symbols 0-9 a-z in column order, n_r = n_c = 10, peaks >= 0.1 x the channel's maximum score.
clock: trials must be evenly sampled at one rate, or give --rate HZ to resample them all.
exit status: 0 ok, 1 data error (unreadable file, missing channel, NaN, bad specs),
  2 usage error (bad options).
"""


def seed(text: str) -> int:
    """``--seed``: an integer >= 0 (numpy's seeds cannot be negative); argparse makes the error."""
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"invalid int value: {text!r}") from None
    if v < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {v}")
    return v


def output_folder(command: str, out: str) -> None:
    """Create the output folder ``out`` now, or stop with ``pts COMMAND: error: ...`` (exit 2)."""
    from pathlib import Path

    try:
        Path(out).mkdir(parents=True, exist_ok=True)
    except OSError as e:
        _fail(command, f"--out {out}: cannot create the output folder ({e.strerror or e})", EXIT_USAGE)


class HelpFormatter(argparse.HelpFormatter):
    """Wraps one-paragraph texts (descriptions) to the terminal; keeps multi-line texts (the
    epilog's aligned notes) as written."""

    def _fill_text(self, text: str, width: int, indent: str) -> str:
        if "\n" in text.strip():
            return "".join(indent + line for line in text.splitlines(keepends=True))
        return super()._fill_text(text, width, indent)


class Progress:
    """``[i/n] file`` on stderr: one line rewritten in place on a terminal, else every ~10 %."""

    def __init__(self, total: int, enabled: bool, stream: TextIO | None = None):
        self.total, self.enabled = total, enabled and total > 1
        self.stream = stream or sys.stderr
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self._step = max(1, total // 10)

    def __call__(self, i: int, n: int, label: str = "") -> None:
        if not self.enabled:
            return
        if self.tty:
            end = "\n" if i == n else ""
            self.stream.write(f"\r\033[K[{i}/{n}] {label}{end}")
        elif i % self._step == 0 or i == n:
            self.stream.write(f"[{i}/{n}] {label}\n")
        self.stream.flush()


def add_input_options(p: argparse.ArgumentParser, *, specs: bool = True) -> None:
    """--rate, --nan, --time-column, --quiet (and --specs/--preset)."""
    from .. import presets

    if specs:
        g = p.add_mutually_exclusive_group()
        g.add_argument("--specs", metavar="TOML", help="sensor specs file ([[sensor]] tables)")
        g.add_argument("--preset", choices=presets.names(), help="paper Table I specs (simulator channel names)")
    p.add_argument("--rate", type=float, metavar="HZ",
                   help="resample every trial to HZ (linear interpolation; low-passed first "
                   "where HZ is below the trial's rate, against aliasing)")
    p.add_argument("--nan", choices=("reject", "interpolate"), default="reject",
                   help="missing/NaN samples: reject the file (default) or interpolate linearly in time")
    p.add_argument("--time-column", metavar="NAME", help="name of the time column (default: time, t or timestamp)")
    p.add_argument("--input-rate", type=float, metavar="HZ",
                   help="sampling rate of files that have no time column")
    p.add_argument("-j", "--jobs", type=int, default=os.cpu_count() or 1, metavar="N",
                   help="encode N trials at once on threads (default: all cores)")
    add_quiet_argument(p)


def add_file_command(
    sub: Any, name: str, *, help: str, description: str, inputs: Sequence[tuple[str, str | None, str, str]],
    output: str | None = "write there instead of stdout", output_metavar: str = "FILE",
    output_required: bool = False,
) -> argparse.ArgumentParser:
    """The parser of a command that reads recordings: ``pts NAME INPUTS… [input options] [-o OUT]``.

    ``inputs``: the positional arguments, ``(dest, nargs, metavar, help)`` each (nargs None: one
    file); :func:`add_input_options` reads them; ``output``: the help of ``-o/--out`` (dest
    ``output``), or None for a command without one. The caller adds its own options and
    ``set_defaults(func=...)``.
    """
    p = sub.add_parser(name, help=help, description=description, epilog=EPILOG, formatter_class=HelpFormatter)
    for dest, nargs, metavar, text in inputs:
        p.add_argument(dest, nargs=nargs, metavar=metavar, help=text)
    add_input_options(p)
    if output is not None:
        p.add_argument("-o", "--out", "--output", dest="output", metavar=output_metavar, required=output_required,
                       help=output)
    return p


def add_quiet_argument(p: argparse.ArgumentParser) -> None:
    """``-q/--quiet``: no progress lines on stderr (errors and results still show). ``pts -q
    COMMAND`` sets it for any command."""
    p.add_argument("-q", "--quiet", action="store_true", help="no progress lines on stderr")


def progress_of(args: argparse.Namespace) -> Callable[[str], None]:
    """Where a long command's progress lines go: stderr, or nowhere under ``-q``."""
    if getattr(args, "quiet", False):
        return lambda line: None
    return lambda line: print(line, file=sys.stderr, flush=True)


def add_backend_arguments(p: argparse.ArgumentParser, *, workers_help: str | None = None) -> None:
    """``--backend {local,ray}``, ``--address``, ``--workers``: where the command's units run
    (:mod:`pts.execution`); read them back with :func:`backend_from_args`."""
    from ..execution import BACKENDS

    g = p.add_argument_group("where it runs")
    g.add_argument("--backend", choices=BACKENDS, default="local",
                   help="local: processes on this machine (default); ray: a Ray cluster, or a Ray "
                   "instance started here (pip install 'pts[ray]')")
    g.add_argument("--address", metavar="ADDR", default=None,
                   help="with --backend ray: the cluster to join ('auto', HOST:6379, ray://HOST:10001); "
                   "default $RAY_ADDRESS, else a local Ray instance")
    g.add_argument("--workers", type=int, default=None, metavar="N",
                   help=workers_help or "local: worker processes (default: both cores); "
                   "ray: at most N actors (default: one per CPU of the cluster)")


def backend_from_args(args: argparse.Namespace, command: str, *, default_workers: int | None = None) -> Any:
    """The :class:`pts.execution.Backend` that ``--backend/--address/--workers`` ask for.

    Bad combinations are usage errors (``pts COMMAND: error: ...``, exit 2); ``--backend ray``
    without Ray installed says how to install it (exit 1). Use the backend as a context
    manager (``with backend_from_args(args, "sweep situp") as b:``): it stops a Ray it started.
    """
    from ..execution import get_backend

    name, address, workers = args.backend, args.address, args.workers
    if workers is not None and workers < 1:
        _fail(command, f"--workers must be >= 1, got {workers}", EXIT_USAGE)
    if address is not None and name != "ray":
        _fail(command, "--address needs --backend ray", EXIT_USAGE)
    if name == "local" and workers is None:
        workers = default_workers
    try:
        return get_backend(name, workers=workers, address=address)
    except ImportError as e:
        _fail(command, str(e), EXIT_DATA)
    except ValueError as e:
        _fail(command, str(e), EXIT_USAGE)


def _fail(command: str, msg: str, code: int) -> None:
    print(f"pts {command}: error: {msg}", file=sys.stderr)
    raise SystemExit(code)


def data_errors(name: str) -> Callable[[Callable[[argparse.Namespace], int]], Callable[[argparse.Namespace], int]]:
    """Turn the data errors of a command into ``pts NAME: error: ...`` on stderr and exit 1."""

    def wrap(func: Callable[[argparse.Namespace], int]) -> Callable[[argparse.Namespace], int]:
        @functools.wraps(func)
        def run(args: argparse.Namespace) -> int:
            from ..execution.ray_safety import RayStartError

            try:
                return func(args)
            except RayStartError as e:
                print(f"pts {name}: error: {e}", file=sys.stderr)
                return EXIT_DATA
            except MemoryError:
                print(f"pts {name}: error: out of memory (a file, or --rate, too large for this machine)",
                      file=sys.stderr)
                return EXIT_DATA
            except (ValueError, OSError, ImportError) as e:
                msg = f"{e.filename}: {e.strerror}" if isinstance(e, OSError) and e.filename else str(e)
                print(f"pts {name}: error: {msg}", file=sys.stderr)
                return EXIT_DATA

        return run

    return wrap


def load_trials(paths: Sequence[str], args: argparse.Namespace, *, progress: bool = True) -> list[Recording]:
    """The files as Recordings on one clock (``--rate``), with progress on stderr."""
    from .. import batch

    options: dict[str, Any] = {"nan": args.nan, "input_rate_hz": args.input_rate}
    if args.time_column:
        options["time_column"] = args.time_column
    from ..io import UnknownOptionError

    show = Progress(len(paths), progress and not args.quiet)
    try:
        return batch.load_trials(paths, rate_hz=args.rate, progress=lambda i, n, p: show(i, n, f"read {p}"),
                                 **options)
    except UnknownOptionError as e:  # name the flag, not the keyword
        raise ValueError(f"{e.path}: --{e.option.replace('_', '-')} does not apply to this kind of file") from None
    except ValueError as e:  # the readers' advice names their keywords; a command's user has flags
        raise ValueError(_as_flags(str(e))) from None


#: The readers' keywords that a file command sets by a flag, as their messages spell them.
_FLAGS = {"time_column=": "--time-column", "rate_hz=": "--input-rate"}


def _as_flags(message: str) -> str:
    for keyword, flag in _FLAGS.items():
        message = message.replace(keyword, flag)
    return message


def encode_all(recs: Sequence[Recording], specs: Sequence[SensorSpec], paths: Sequence[str],
               args: argparse.Namespace) -> list[Any]:
    """:func:`pts.batch.encode_many` with ``--jobs`` threads and progress on stderr."""
    from ..batch import encode_many

    show = Progress(len(recs), not args.quiet)
    return encode_many(recs, specs, progress=lambda i, n: show(i, n, f"encode {paths[i - 1]}"),
                       workers=max(1, args.jobs))


def choose_specs(args: argparse.Namespace, first: Recording) -> list[SensorSpec]:
    """``--specs`` file, ``--preset``, or one default spec per channel of the first trial."""
    from .. import presets
    from ..specs_toml import load_specs

    if getattr(args, "specs", None):
        return load_specs(args.specs)
    if getattr(args, "preset", None):
        return presets.get(args.preset)
    return presets.per_channel(first.channel_names)


def refuse_input_as_output(command: str, args: argparse.Namespace, output: str | None) -> None:
    """``pts COMMAND: error: ...`` (exit 2) when ``output`` is one of the inputs (a trial file or
    ``--specs``): writing it would destroy the input. Compares the files themselves
    (``os.path.samefile``: links, ``./a`` vs ``a``), not their names."""
    if not output or output == "-" or not os.path.exists(output):
        return
    inputs = [*getattr(args, "files", []), *([args.specs] if getattr(args, "specs", None) else [])]
    for path in inputs:
        try:
            same = os.path.samefile(path, output)
        except OSError:  # an input that does not exist is reported when it is read
            continue
        if same:
            _fail(command, f"the output {output} is also an input ({path}); refusing to overwrite it "
                  "(write to another file)", EXIT_USAGE)


def write_output(text: str, out: str | None) -> None:
    """``text`` to the file ``out`` (atomically: a write cut short by a full disk, Ctrl-C or a
    crash leaves the previous ``out`` whole, and no temporary file), or to stdout.

    Raises:
        OSError: naming ``out`` (the data error ``pts NAME: error: OUT: ...``).
    """
    if out and out != "-":
        from pathlib import Path

        from .._atomic import atomic

        try:
            with atomic(Path(out)) as fh:
                fh.write(text.encode("utf-8"))
        except OSError as e:
            if e.filename is None:
                e.filename = out
            raise
    else:
        sys.stdout.write(text)


def run_experiment(command: str, kept: str, backend: Any, job: Callable[[Any], object]) -> int:
    """Run ``job(backend)`` inside ``with backend``; failed units and Ctrl-C become exit codes.

    The jobs save each finished unit at once (``kept`` says where), so both messages say that
    running the same command again resumes (and retries the failed units).
    """
    from ..execution import UnitsFailed
    from ..execution.ray_safety import RayStartError
    from ..experiments.folder import FolderBusy, ParamsMismatch

    try:
        with backend:
            job(backend)
    except (ParamsMismatch, FolderBusy) as e:
        print(f"pts {command}: error: {e}", file=sys.stderr)
        return EXIT_USAGE
    except RayStartError as e:
        print(f"pts {command}: error: {e}", file=sys.stderr)
        return EXIT_DATA
    except UnitsFailed as e:
        print(f"pts {command}: error: {e}\nthe finished runs are kept in {kept}; "
              "run the same command again to retry the failed ones", file=sys.stderr)
        return EXIT_DATA
    except KeyboardInterrupt:
        print(f"\ninterrupted: finished runs are kept in {kept}; run the same command again to resume",
              file=sys.stderr)
        return 130
    return 0


VARIANT_CHOICES = ("paper", "robust", "recommended")


def add_variant_argument(p: argparse.ArgumentParser) -> None:
    """``--variant NAME``: the PTS variant of an experiment (:mod:`pts.variants`; default paper)."""
    p.add_argument("--variant", choices=VARIANT_CHOICES, default="paper", metavar="NAME",
                   help="PTS variant (pts.variants): paper (default: the paper's PTS), robust, or "
                   "recommended (an alias of robust). It picks the reference, the PTS sub-goal reward, "
                   "and the PTS similarities and lengths of Fig. 12 and Table IV")


def add_force_argument(p: argparse.ArgumentParser) -> None:
    """``--force``: replace results of other parameters in ``--out`` (else a usage error)."""
    p.add_argument("--force", action="store_true",
                   help="--out holds results of other parameters: delete them and start afresh "
                   "(without it such a rerun is refused; the same parameters resume)")


def experiment_subparsers(subparsers: Any) -> Any:
    """The sub-parsers of ``pts experiment`` (registered by :mod:`pts.commands.experiment`), to add one to."""
    exp = subparsers.choices.get("experiment")
    if exp is None:
        raise RuntimeError("register pts.commands.experiment before the commands that add experiments to it")
    for action in exp._actions:  # argparse keeps a command's sub-parsers as one of its actions
        if isinstance(action, argparse._SubParsersAction):
            return action
    raise RuntimeError("pts experiment has no sub-commands to add to")


def add_learning_arguments(p: argparse.ArgumentParser, default_max_episodes: str) -> None:
    """The learning runs' options shared by ``pts experiment situp`` and ``walk``: ``--rewards``,
    ``--shaping``, ``--max-episodes``, ``--epsilon``, ``--alpha`` (defaults: the paper's)."""
    g = p.add_argument_group("learning runs")
    g.add_argument("--rewards", default=None, metavar="LIST",
                   help="comma list of sub-goal rewards: none, PTS, ED, TW, and MLCS (the demonstrations' "
                   "shared sub-goals reached in order; beyond the paper). Default none,PTS,ED,TW")
    g.add_argument("--shaping", choices=("paper", "potential"), default="paper",
                   help="how a sub-goal value g becomes a reward: paper (eq. 7: g(s') - g(s); default) or "
                   "potential (gamma*g(s') - g(s), potential-based shaping; beyond the paper)")
    g.add_argument("--max-episodes", type=int, default=None, metavar="N",
                   help=f"episodes after which a run has failed (default {default_max_episodes})")
    g.add_argument("--epsilon", type=float, default=None, metavar="E",
                   help="exploration rate of the epsilon-greedy policy, in [0, 1] (default 0.5, the paper's)")
    g.add_argument("--alpha", type=float, default=None, metavar="A",
                   help="learning rate of eq. (4), in [0, 1] (default 0.25, the paper's)")


def learning_overrides(args: argparse.Namespace, command: str, base: Any) -> dict[str, Any]:
    """The parameters :func:`add_learning_arguments` set, as ``dataclasses.replace`` keywords on the
    experiment parameters ``base``; SystemExit with the reason for a bad value."""
    import dataclasses

    from ..experiments.paper import ALL_REWARDS
    from ..learn import QConfig, RunConfig

    kw: dict[str, Any] = {"shaping": args.shaping}
    if args.rewards is not None:
        rewards = tuple(r.strip() for r in args.rewards.split(",") if r.strip())
        if not rewards or any(r not in ALL_REWARDS for r in rewards) or len(set(rewards)) != len(rewards):
            _usage(command, f"--rewards takes a comma list of {', '.join(ALL_REWARDS)} without repeats; "
                   f"got {args.rewards!r}")
        kw["rewards"] = rewards
    if args.max_episodes is not None:
        if args.max_episodes < base.run.n_consecutive:
            _usage(command, f"--max-episodes must be >= {base.run.n_consecutive}, got {args.max_episodes}")
        kw["run"] = RunConfig(max_episodes=args.max_episodes, n_consecutive=base.run.n_consecutive)
    q = {k: getattr(args, k) for k in ("epsilon", "alpha") if getattr(args, k) is not None}
    for k, v in q.items():
        if not 0.0 <= v <= 1.0:
            _usage(command, f"--{k} must be in [0, 1], got {v}")
    if q:
        kw["q"] = dataclasses.replace(base.q if isinstance(base.q, QConfig) else QConfig(), **q)
    return kw


def _usage(command: str, message: str) -> None:
    raise SystemExit(f"pts {command}: {message}")
