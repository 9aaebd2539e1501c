"""Parameter sweeps of the sit-up learning runs: every point of a grid × every seed, one unit each.

The demonstrations are made once (``demo_seed``); each unit is one learning run
(:mod:`.sweep_units`) on the chosen backend (:mod:`pts.execution`: this machine or a Ray
cluster). Each finished unit is appended to ``out/units.jsonl`` at once, so a rerun with the
same folder skips it (also when the grid grew); the table (``sweep.csv``/``.parquet``: one row
per unit), ``summary.csv`` (one row per point) and ``sweep.png`` are written at the end.
"""

from __future__ import annotations

import dataclasses
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from ... import __version__
from ...execution import Backend, LocalBackend, UnitsFailed
from . import table as sweep_table
from ..demonstration import demonstration_phase
from ..figures import available as figures_available
from ..folder import claim, locked, remove
from ..runs import ENV_ID
from ..store import params_key
from .params import Grid, ParamError, label
from .units import SweepTask, SweepUnit, init, resolve, run_unit

#: Bumped when a unit's row changes meaning, so that old rows are not resumed.
SWEEP_FORMAT = 1


def _print(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def units_of(grid: Grid) -> list[SweepUnit]:
    """Every unit of ``grid``, in grid order (points, then seeds)."""
    return [SweepUnit(point, seed) for point in grid.points() for seed in grid.seeds]


def run_sweep(
    out: Path | str,
    grid: Grid,
    *,
    n_demos: int = 10,
    demo_seed: int = 0,
    online: bool = False,
    backend: Backend | None = None,
    workers: int = 1,
    progress: Callable[[str], None] = _print,
    force: bool = False,
    task: SweepTask | None = None,
) -> dict[str, Any]:
    """Run (or resume) the sweep ``grid`` into ``out``; returns what ``sweep.json`` holds.

    Args:
        n_demos, demo_seed: the demonstration phase, made once for the whole sweep.
        online: reward and update after every step (the paper: at the end of each episode).
        task: the settings every unit shares beyond the paper's (:class:`~pts.experiments.sweep.units.SweepTask`:
            the fine sit-up, the shaping kind, the PTS variant); its ``online`` is or-ed with ``online``.
        backend: where the units run; None = the local backend with ``workers`` processes.
        force: replace a sweep of another demonstration phase (or ``online``) in ``out``; the
            grid itself may grow or change without it (units are resumed one by one).

    Raises:
        pts.experiments.folder.ParamsMismatch: ``out`` holds a sweep of other demonstrations.
        ParamError: a point that names a sensor symbol the specs do not have.
        UnitsFailed: after writing the table of the others, if some units failed.
    """
    if not isinstance(grid, Grid):
        raise TypeError(f"grid must be a Grid (pts.experiments.sweep.make_grid), got {type(grid).__name__}")
    if n_demos < 1:
        raise ValueError(f"n_demos must be >= 1, got {n_demos}")
    t = task or SweepTask()
    if online and not t.online:
        t = dataclasses.replace(t, online=True)
    out = Path(out)
    with locked(out):
        claim(out, "sweep", {"format": SWEEP_FORMAT, "n_demos": n_demos, "demo_seed": demo_seed, "online": t.online}
              | t.extras(), force=force, clear=lambda: remove([out / f for f in _FILES]))
        return _sweep(out, grid, n_demos, demo_seed, t, backend or LocalBackend(workers), progress)


#: The files a sweep writes (what ``force`` clears).
_FILES = ("units.jsonl", "sweep.csv", "sweep.parquet", "summary.csv", "sweep.png", "sweep.json")


def _sweep(out: Path, grid: Grid, n_demos: int, demo_seed: int, task: SweepTask, backend: Backend,
           progress: Callable[[str], None]) -> dict[str, Any]:
    t_start = time.perf_counter()
    online = task.online
    progress(f"demonstration phase: {n_demos} TS sit-ups (seed {demo_seed}) ...")
    demo = demonstration_phase(n_demos, demo_seed, variant=task.variant)
    symbols = {s.symbol for s in demo.specs}
    for name in grid.names:
        if "." in name and name.split(".", 1)[1] not in symbols:
            raise ParamError(f"{name}: no sensor has symbol {name.split('.', 1)[1]!r}; symbols: "
                             f"{''.join(s.symbol for s in demo.specs)}")
    base = {"format": SWEEP_FORMAT, "version": __version__, "env": ENV_ID, "online": online,
            "demo": demo.summary() | {"seconds": None}} | task.extras()
    units = units_of(grid)
    keys = {u: params_key(base | {"unit": resolve(u, base_run=task.base_run()).to_dict()}) for u in units}
    log = sweep_table.UnitLog(out)
    previous = log.load()
    rows = {u: previous[keys[u]] for u in units if keys[u] in previous}
    todo = [u for u in units if u not in rows]
    total = len(units)
    progress(f"sweep: {len(grid.points())} points × {len(grid.seeds)} seeds = {total} runs on {backend!r}"
             + (f"; resuming: {len(rows)} already finished in {log.path}" if rows else ""))
    t_runs = time.perf_counter()
    failed: UnitsFailed | None = None
    try:
        for unit, row in backend.map_unordered(run_unit, todo, init=_init_for(demo, task)):
            row["key"] = keys[unit]
            log.append(row)
            rows[unit] = row
            _report(progress, unit, row, len(rows), total, total - len(todo), t_runs)
    except UnitsFailed as e:
        failed = e
    t_runs = time.perf_counter() - t_runs
    table_rows = [rows[u] for u in units if u in rows]
    files = sweep_table.write_table(out, grid.names, table_rows)
    summary = sweep_table.summarise(grid.names, table_rows)
    sweep_table.write_summary(out, summary)
    if figures_available() and table_rows:
        from .figure import figure

        what = "sit-up" if task.decisions is None else f"fine sit-up (K = {task.decisions})"
        figure(grid.names, table_rows, out / "sweep.png",
               title=f"{what} sweep: {len(grid.seeds)} seeds per point, demonstrations seed {demo_seed}")
        files.append("sweep.png")
    meta = {
        "version": __version__, "format": SWEEP_FORMAT, "env": ENV_ID, "online": online, **task.extras(),
        "grid": {"axes": {n: list(v) for n, v in grid.axes}, "rewards": list(grid.rewards),
                 "seeds": list(grid.seeds)},
        "units": total, "finished": len(table_rows), "failed": [repr(f.unit) for f in failed.failures] if failed else [],
        "demonstrations": demo.summary(), "backend": repr(backend),
        "timing": {"wall_s": time.perf_counter() - t_start, "runs_wall_s": t_runs,
                   "runs_done_now": len(todo) - (len(failed.failures) if failed else 0),
                   "demonstrations_s": sum(demo.seconds.values())},
        "files": files + ["summary.csv", "units.jsonl", "sweep.json"],
    }
    sweep_table.write_meta(out, meta)
    progress(f"table: {out / 'sweep.csv'} ({len(table_rows)} rows); summary: {out / 'summary.csv'}")
    if failed is not None:
        raise failed
    return meta


def _init_for(demo: Any, task: SweepTask) -> Callable[[], None]:
    import functools

    return functools.partial(init, demo, task, ENV_ID)


def _report(progress: Callable[[str], None], unit: SweepUnit, row: dict[str, Any], n: int, total: int,
            before: int, t0: float) -> None:
    el = time.perf_counter() - t0
    fresh = n - before
    eta = el / fresh * (total - n) if fresh else 0.0
    state = f"converged in {row['speed']}" if row["converged"] else f"failed after {row['episodes']}"
    progress(f"[{n:>4}/{total}] {label(unit.point, unit.seed)}: {state} episodes "
             f"({row['wall_s']:.1f} s; elapsed {el:.0f} s, ~{eta:.0f} s left)")
