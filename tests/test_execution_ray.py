"""The ray backend against a local Ray instance with 2 CPUs: the same results as the local
backend (units, a tiny sweep's table, the sit-up runs, pts encode), retries of dead actors,
failures named, cancellation. One Ray instance for the module (start-up: ~5 s)."""

from __future__ import annotations

import csv
import functools
import json
import os
import time
from pathlib import Path

import numpy as np
import pytest

ray = pytest.importorskip("ray", reason="the ray backend needs Ray: pip install '.[ray]' (in '.[test]')")

import test_execution as units  # noqa: E402  (the unit functions of the local tests)

from pts.cli import main  # noqa: E402
from pts.execution import LocalBackend, RayBackend, UnitsFailed, WorkerInitError  # noqa: E402

pytestmark = pytest.mark.ray


@pytest.fixture(scope="module")
def backend() -> RayBackend:
    # Ray pickles module functions by reference: its workers must import the test module too.
    path = os.pathsep.join(p for p in (str(Path(__file__).parent), os.environ.get("PYTHONPATH")) if p)
    b = RayBackend(num_cpus=2, init_options={"runtime_env": {"env_vars": {"PYTHONPATH": path}}})
    yield b
    b.close()
    assert not ray.is_initialized()  # the backend stops the Ray it started


def test_results_equal_the_local_backend(backend: RayBackend) -> None:
    init = functools.partial(units.setup, 3)
    remote = dict(backend.map_unordered(units.times_k, range(8), init=init))
    local = dict(LocalBackend(1).map_unordered(units.times_k, range(8), init=init))
    assert {u: r[0] for u, r in remote.items()} == {u: r[0] for u, r in local.items()} == {u: 3 * u for u in range(8)}
    assert len({r[1] for r in remote.values()}) == 2  # two actors, init once in each


def test_a_unit_whose_actor_died_is_retried(backend: RayBackend, tmp_path: Path) -> None:
    got = dict(backend.map_unordered(functools.partial(units.die_once, str(tmp_path)), range(6)))
    assert got == {u: u * u for u in range(6)} and (tmp_path / "died-3").exists()


def test_a_unit_that_always_kills_its_actor_is_reported(backend: RayBackend) -> None:
    b = RayBackend(max_attempts=2)  # joins the running instance; does not own it
    got = {}
    with pytest.raises(UnitsFailed) as info:
        for u, r in b.map_unordered(units.always_die, range(4)):
            got[u] = r
    assert got == {0: 0, 2: 2, 3: 3}
    (f,) = info.value.failures
    assert (f.unit, f.attempts, f.reason) == (1, 2, "worker died")
    b.close()
    assert ray.is_initialized()


def test_a_unit_that_raises_and_a_failing_init_are_reported(backend: RayBackend) -> None:
    with pytest.raises(UnitsFailed) as info:
        list(backend.map_unordered(units.raise_on_two, range(4)))
    (f,) = info.value.failures
    assert f.unit == 2 and isinstance(f.error, ArithmeticError) and "unit 2 is bad" in str(info.value)
    with pytest.raises(WorkerInitError, match="no simulator here"):
        list(backend.map_unordered(units.times_k, range(3), init=units.bad_setup))


def test_stopping_the_consumer_cancels_units_not_started(backend: RayBackend, tmp_path: Path) -> None:
    gen = backend.map_unordered(functools.partial(units.slow_marked, str(tmp_path)), range(8))
    assert next(gen)[0] == 0
    t0 = time.perf_counter()
    gen.close()
    assert time.perf_counter() - t0 < 3.0  # the actors were killed, not waited for
    started = sorted(p.name for p in tmp_path.iterdir())
    time.sleep(0.5)
    assert len(started) <= 3 and sorted(p.name for p in tmp_path.iterdir()) == started


def _table(out: Path) -> list[dict[str, str]]:
    with open(out / "sweep.csv", newline="") as fh:
        return [{k: v for k, v in row.items() if k != "wall_s"} for row in csv.DictReader(fh)]


def test_a_tiny_sweep_gives_the_local_table(backend: RayBackend, tmp_path: Path,
                                            monkeypatch: pytest.MonkeyPatch) -> None:
    from pts.experiments.sweep import experiment as sweep
    from pts.experiments.sweep.experiment import run_sweep
    from pts.experiments.sweep.params import make_grid

    monkeypatch.setattr(sweep, "figures_available", lambda: False)  # the figure is tested locally

    grid = make_grid(["epsilon=0.3,0.6", "n_consecutive=1", "max_episodes=4", "seed=0..1"])  # 2 points x 2 seeds
    run_sweep(tmp_path / "ray", grid, n_demos=2, backend=backend, progress=lambda m: None)
    run_sweep(tmp_path / "local", grid, n_demos=2, backend=LocalBackend(1), progress=lambda m: None)
    assert len(_table(tmp_path / "ray")) == 4
    assert _table(tmp_path / "ray") == _table(tmp_path / "local")
    msgs: list[str] = []  # what ray finished, the local backend resumes (the keys name no backend)
    run_sweep(tmp_path / "ray", grid, n_demos=2, backend=LocalBackend(1), progress=msgs.append)
    assert any("resuming: 4 already finished" in m for m in msgs) and not any(m.startswith("[") for m in msgs)


def test_the_situp_experiment_on_ray_gives_the_local_runs(backend: RayBackend, tmp_path: Path,
                                                          monkeypatch: pytest.MonkeyPatch) -> None:
    from pts.experiments import figures, run_situp

    monkeypatch.setattr(figures, "available", lambda: False)  # figures are the local tests' business
    from pts.experiments.situp.experiment import SitUpParams
    from pts.learn import RunConfig

    p = SitUpParams(runs=1, seed=0, n_demos=2, run=RunConfig(max_episodes=4, n_consecutive=1))
    on_ray = run_situp(tmp_path / "ray", p, backend=backend, progress=lambda m: None)
    local = run_situp(tmp_path / "local", p, workers=1, progress=lambda m: None)
    assert on_ray["runs"].keys() == local["runs"].keys()
    for reward in local["runs"]:
        a, b = on_ray["runs"][reward][0], local["runs"][reward][0]
        assert (a["returns"], a["actions"], a["speed"], a["q"]) == (b["returns"], b["actions"], b["speed"], b["q"])
    assert on_ray["table_iii"] == local["table_iii"] and on_ray["fig12a"] == local["fig12a"]


def test_pts_encode_on_ray_prints_what_the_local_path_prints(backend: RayBackend, tmp_path: Path,
                                                             capsys: pytest.CaptureFixture[str]) -> None:
    rng = np.random.default_rng(0)
    files = []
    for i in range(5):
        t = np.arange(300) / 100.0
        x = np.column_stack([np.sin(t * (1 + i)) + 0.01 * rng.standard_normal(300), np.cumsum(rng.standard_normal(300))])
        path = tmp_path / f"trial{i}.csv"
        np.savetxt(path, np.column_stack([t, x]), delimiter=",", header="time,a,b", comments="")
        files.append(str(path))
    assert main(["encode", *files, "-q"]) == 0
    local = capsys.readouterr().out
    assert main(["encode", *files, "-q", "--backend", "ray"]) == 0
    remote = capsys.readouterr().out
    assert remote == local and len(json.loads(local)["trials"]) == 5
    assert ray.is_initialized()  # the command joined the module's instance and left it running
    # A data error in one file is reported as on the local path (exit 1, the file named).
    bad = tmp_path / "bad.csv"
    bad.write_text("time,a,b\n0,1,2\n0.01,1\n")
    assert main(["encode", *files, str(bad), "-q", "--backend", "ray"]) == 1
    assert "bad.csv" in capsys.readouterr().err
