"""The execution layer's local backend: same results for 1 and 2 workers, retries of dead
workers, failures named, cancellation when the consumer stops, clear errors."""

from __future__ import annotations

import functools
import os
import time
from pathlib import Path

import pytest

from pts.execution import LocalBackend, UnitsFailed, WorkerInitError, get_backend
from pts.execution import registry

# Unit functions live at module level: spawned workers import them from this module.
STATE: dict[str, int] = {}


def setup(k: int = 10) -> None:
    STATE["k"] = k
    STATE["pid"] = os.getpid()


def times_k(u: int) -> tuple[int, int]:
    return u * STATE["k"], STATE["pid"]


def die_once(marker_dir: str, u: int) -> int:
    """Kills its worker the first time unit 3 runs (a marker file remembers), then succeeds."""
    marker = Path(marker_dir) / f"died-{u}"
    if u == 3 and not marker.exists():
        marker.touch()
        os._exit(1)
    return u * u


def always_die(u: int) -> int:
    if u == 1:
        os._exit(3)
    return u


def raise_on_two(u: int) -> int:
    if u == 2:
        raise ArithmeticError(f"unit {u} is bad")
    return u


def bad_setup() -> None:
    raise RuntimeError("no simulator here")


def slow_marked(marker_dir: str, u: int) -> int:
    (Path(marker_dir) / f"started-{u}").touch()
    time.sleep(0.3 if u == 0 else 5.0)
    return u


@pytest.mark.parametrize("workers", [1, 2])
def test_local_backend_runs_every_unit_after_init(workers: int) -> None:
    got = dict(LocalBackend(workers).map_unordered(times_k, range(6), init=functools.partial(setup, 7)))
    assert {u: r[0] for u, r in got.items()} == {u: 7 * u for u in range(6)}
    pids = {r[1] for r in got.values()}
    if workers == 1:
        assert pids == {os.getpid()}  # in process, as pts always ran with one worker
    else:
        assert os.getpid() not in pids and 1 <= len(pids) <= 2


def test_one_and_two_workers_give_identical_results() -> None:
    one = sorted((u, r[0]) for u, r in LocalBackend(1).map_unordered(times_k, range(8), init=setup))
    two = sorted((u, r[0]) for u, r in LocalBackend(2).map_unordered(times_k, range(8), init=setup))
    assert one == two == [(u, 10 * u) for u in range(8)]


def test_a_unit_whose_worker_died_is_retried_and_its_result_arrives(tmp_path: Path) -> None:
    got = dict(LocalBackend(2).map_unordered(functools.partial(die_once, str(tmp_path)), range(6)))
    assert got == {u: u * u for u in range(6)}
    assert (tmp_path / "died-3").exists()  # it did die once


def test_a_unit_that_always_kills_its_worker_is_reported_by_id_and_the_others_arrive() -> None:
    got = {}
    with pytest.raises(UnitsFailed) as info:
        for u, r in LocalBackend(2, max_attempts=2).map_unordered(always_die, range(4)):
            got[u] = r
    assert got == {0: 0, 2: 2, 3: 3}
    (f,) = info.value.failures
    assert f.unit == 1 and f.attempts == 2 and f.reason == "worker died"
    assert "1: its worker died on each of 2 attempts" in str(info.value)


@pytest.mark.parametrize("workers", [1, 2])
def test_a_unit_that_raises_is_reported_with_its_exception(workers: int) -> None:
    got = {}
    with pytest.raises(UnitsFailed) as info:
        for u, r in LocalBackend(workers).map_unordered(raise_on_two, range(5)):
            got[u] = r
    assert got == {0: 0, 1: 1, 3: 3, 4: 4}
    (f,) = info.value.failures
    assert f.unit == 2 and f.attempts == 1 and f.reason == "raised" and isinstance(f.error, ArithmeticError)
    assert "ArithmeticError: unit 2 is bad" in str(info.value)
    assert isinstance(info.value.__cause__, ArithmeticError)


def test_fail_fast_stops_at_the_first_failure() -> None:
    got = []
    with pytest.raises(UnitsFailed):
        for u, _ in LocalBackend(1).map_unordered(raise_on_two, range(5), fail_fast=True):
            got.append(u)
    assert got == [0, 1]


@pytest.mark.parametrize("workers", [1, 2])
def test_a_failing_init_stops_the_map_with_its_message(workers: int) -> None:
    with pytest.raises(WorkerInitError, match="worker initialisation failed: RuntimeError: no simulator here"):
        list(LocalBackend(workers).map_unordered(times_k, range(4), init=bad_setup))


def test_stopping_the_consumer_cancels_units_not_started(tmp_path: Path) -> None:
    gen = LocalBackend(2).map_unordered(functools.partial(slow_marked, str(tmp_path)), range(10))
    first, _ = next(gen)
    t0 = time.perf_counter()
    gen.close()  # what a KeyboardInterrupt or break in the caller's loop does
    assert time.perf_counter() - t0 < 3.0  # the running 5 s unit was stopped, not waited for
    started = sorted(p.name for p in tmp_path.iterdir())
    assert first == 0 and len(started) <= 3  # units 0, 1 and at most the one that replaced 0
    time.sleep(0.5)
    assert sorted(p.name for p in tmp_path.iterdir()) == started  # nothing runs after close


def test_keyboard_interrupt_in_the_consumer_keeps_what_finished() -> None:
    kept = []
    with pytest.raises(KeyboardInterrupt):
        for u, r in LocalBackend(1).map_unordered(times_k, range(5), init=setup):
            kept.append((u, r[0]))
            if len(kept) == 2:
                raise KeyboardInterrupt
    assert kept == [(0, 0), (1, 10)]


def test_an_empty_list_of_units_yields_nothing() -> None:
    assert list(LocalBackend(2).map_unordered(times_k, [])) == []


def test_bad_arguments_are_clear_errors() -> None:
    with pytest.raises(ValueError, match="workers must be an int >= 1"):
        LocalBackend(0)
    with pytest.raises(ValueError, match="max_attempts must be an int >= 1"):
        LocalBackend(1, max_attempts=0)
    with pytest.raises(TypeError, match="fn must be callable"):
        LocalBackend(1).map_unordered(42, [1])  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="init must be callable"):
        LocalBackend(1).map_unordered(times_k, [1], init="setup")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="backend must be one of local, ray; got 'spark'"):
        get_backend("spark")
    with pytest.raises(ValueError, match="address is for the ray backend"):
        get_backend("local", address="auto")
    assert isinstance(get_backend("local", workers=2), LocalBackend)


def test_without_ray_the_ray_backend_says_how_to_install_it(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(registry, "ray_available", lambda: False)
    with pytest.raises(ImportError, match=r'pip install "pts\[ray\]".*pip install "\.\[ray\]"'):
        get_backend("ray")
    assert isinstance(get_backend("local"), LocalBackend)  # the local backend needs nothing more


def test_backend_options_reject_bad_combinations(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    from pts.cli import main

    for argv, code, msg in [
        (["--address", "auto"], 2, "--address needs --backend ray"),
        (["--workers", "0"], 2, "--workers must be >= 1"),
    ]:
        with pytest.raises(SystemExit) as info:
            main(["experiment", "situp", "--out", str(tmp_path), *argv])
        assert info.value.code == code and msg in capsys.readouterr().err
    monkeypatch.setattr(registry, "ray_available", lambda: False)
    with pytest.raises(SystemExit) as info:
        main(["experiment", "situp", "--out", str(tmp_path), "--backend", "ray"])
    assert info.value.code == 1 and 'pip install "pts[ray]"' in capsys.readouterr().err
    assert not list(tmp_path.iterdir())  # nothing started


class PickyError(ValueError):
    """An exception that pickles but cannot be rebuilt (its __init__ wants two arguments)."""

    def __init__(self, path: str, message: str) -> None:
        super().__init__(f"{path}: {message}")


def raise_picky(u: int) -> int:
    raise PickyError(f"trial{u}.csv", "line 3: ragged row")


def test_an_exception_that_cannot_cross_processes_arrives_as_its_builtin_base() -> None:
    with pytest.raises(UnitsFailed) as info:
        list(LocalBackend(2).map_unordered(raise_picky, [0, 1]))
    errors = sorted((f.unit, type(f.error), str(f.error)) for f in info.value.failures)
    assert errors == [(u, ValueError, f"trial{u}.csv: line 3: ragged row") for u in (0, 1)]
    assert all(f.reason == "raised" for f in info.value.failures)


def _trials(tmp_path: Path, n: int) -> list[str]:
    import numpy as np

    rng = np.random.default_rng(1)
    files = []
    for i in range(n):
        t = np.arange(250) / 50.0
        x = np.column_stack([np.sin(t * (2 + i)), np.cumsum(rng.standard_normal(250))])
        path = tmp_path / f"t{i}.csv"
        np.savetxt(path, np.column_stack([t, x]), delimiter=",", header="time,a,b", comments="")
        files.append(str(path))
    return files


def test_encoding_files_in_chunks_on_a_backend_equals_the_local_path(tmp_path: Path) -> None:
    from pts import batch, presets

    files = _trials(tmp_path, 5)
    specs = presets.per_channel(("a", "b"))
    recs = batch.load_trials(files)
    expected = [batch.summary(e, r, p) for e, r, p in zip(batch.encode_many(recs, specs), recs, files)]
    seen: list[int] = []
    got = batch.summarize_files(files, specs, backend=LocalBackend(2), chunk_size=2,
                                progress=lambda i, n, p: seen.append(i))
    assert got == expected and sorted(seen)[-1] == 5
    with pytest.raises(ValueError, match="chunk_size must be an int >= 1"):
        batch.summarize_files(files, specs, backend=LocalBackend(1), chunk_size=0)
    # Different rates are refused as on the local path (n_r, n_c count samples).
    import numpy as np

    slow = tmp_path / "slow.csv"
    np.savetxt(slow, np.column_stack([np.arange(100) / 10.0, np.ones((100, 2))]), delimiter=",",
               header="time,a,b", comments="")
    with pytest.raises(ValueError, match="trials have different rates"):
        batch.summarize_files([*files, str(slow)], specs, backend=LocalBackend(1))


def test_pts_encode_workers_is_for_the_ray_backend(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from pts.cli import main

    files = _trials(tmp_path, 2)
    assert main(["encode", *files, "-q", "--workers", "2"]) == 2
    assert "--workers is for --backend ray" in capsys.readouterr().err
