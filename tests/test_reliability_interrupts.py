"""Interrupts (issue 23, reliability suite): Ctrl-C at seeded random points of `pts experiment
situp`, `pts sweep situp` and `pts encode` over 40 files exits 130 within a bound, without a
traceback or a process left behind, and with every finished unit intact; the same command then
resumes and gives what an uninterrupted run gives. kill -9 in the middle of saves (the run store
in a loop, and a whole experiment) leaves no corrupt or half-written run file, and the rerun
completes with the same results. (Ctrl-C during Ray start-up: test_reliability_ray.py.)"""

from __future__ import annotations

import glob
import json
import os
import random
import resource
import signal
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import pts
from pts.experiments.store import RunStore

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")

#: Ctrl-C to exit: a finished unit is saved, the others stop (their processes are terminated).
LATENCY_S = 2.0
#: Ctrl-C to exit of encode: the file being encoded (-j 1), the chunks of files running (-j N).
ENCODE_LATENCY_S = 1.0
EXPERIMENT = ["experiment", "situp", "--quick", "--runs", "1", "--workers", "2"]
SWEEP = ["sweep", "situp", "--param", "seed=0..3", "--param", "max_episodes=12", "--n-demos", "2", "--workers", "2"]
TIMING = ("wall_s", "seconds")  # what differs from one run to the next


def _env() -> dict[str, str]:
    return {**os.environ, "PYTHONPATH": str(Path(pts.__file__).parents[1])}


def _stat(pid: int) -> tuple[int, str, int] | None:
    """(parent, state, start time) of ``pid``, None if it is gone."""
    try:
        text = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    f = text.rsplit(")", 1)[1].split()
    return int(f[1]), f[0], int(f[19])


def _descendants(root: int) -> dict[int, int]:
    """Every live descendant of ``root``: pid -> start time (to tell a reused pid apart)."""
    procs = {}
    for d in glob.glob("/proc/[0-9]*"):
        s = _stat(int(d[6:]))
        if s is not None:
            procs[int(d[6:])] = s
    out: dict[int, int] = {}
    parents, grew = {root}, True
    while grew:
        new = {p for p, s in procs.items() if s[0] in parents and p not in out}
        out.update({p: procs[p][2] for p in new})
        parents |= new
        grew = bool(new)
    return out


def _alive(seen: dict[int, int]) -> list[int]:
    return [p for p, start in seen.items() if (s := _stat(p)) is not None and s[2] == start and s[1] != "Z"]


@dataclass
class Outcome:
    rc: int
    err: str
    signalled: bool  # False: it ended before the signal's time
    latency_s: float  # signal -> exit
    children: dict[int, int] = field(default_factory=dict)  # every descendant seen while it ran
    left: list[int] = field(default_factory=list)  # those still alive 2 s after it exited
    err_at_signal: str = ""  # what its stderr showed when the signal was sent

    def finished_first(self, last_line: str) -> bool:
        """It had printed its last line (starting ``last_line``) when the signal came, so the
        signal fell in the interpreter's teardown: it must exit 0, having done everything."""
        return self.signalled and any(line.startswith(last_line) for line in self.err_at_signal.splitlines())


def _run(argv: list[str], cwd: Path, at: float | None = None, sig: int = signal.SIGINT,
         min_children: int = 0, after: str | None = None) -> Outcome:
    """Run ``pts ARGV`` in a session of its own; ``at`` s after the start (or after its stderr
    shows ``after``), once it has had ``min_children`` processes, send ``sig``: SIGINT to its
    process group, as Ctrl-C at a terminal does, SIGKILL to the command alone. ``at`` None: let
    it finish."""
    log = cwd / f"stderr-{time.monotonic_ns()}.txt"
    with open(log, "w") as err:
        p = subprocess.Popen([sys.executable, "-m", "pts.cli", *argv], cwd=cwd, env=_env(),
                             stdout=subprocess.DEVNULL, stderr=err, start_new_session=True)
    seen: dict[int, int] = {}
    t0 = time.perf_counter()
    signalled = False
    try:
        while after is not None and p.poll() is None and after not in log.read_text():
            seen.update(_descendants(p.pid))
            time.sleep(0.02)
        t0 = time.perf_counter() if after is not None else t0
        while at is not None and p.poll() is None and (time.perf_counter() - t0 < at or len(seen) < min_children):
            seen.update(_descendants(p.pid))
            time.sleep(0.02)
        t_sig = time.perf_counter()
        err_at_signal = log.read_text()
        if at is not None and p.poll() is None:
            if sig == signal.SIGINT:
                os.killpg(p.pid, sig)
            else:
                p.send_signal(sig)
            signalled = True
        while p.poll() is None:
            assert time.perf_counter() - t_sig < 120, f"pts {' '.join(argv)} still runs"
            seen.update(_descendants(p.pid))
            time.sleep(0.005)
        latency = time.perf_counter() - t_sig
    finally:
        if p.poll() is None:
            p.kill()
    deadline = time.perf_counter() + 2.0
    while _alive(seen) and time.perf_counter() < deadline:
        time.sleep(0.02)
    left = _alive(seen)
    for pid in left:  # not to disturb the next tests; the assertion reports them
        os.kill(pid, signal.SIGKILL)
    return Outcome(p.returncode, log.read_text(), signalled, latency, seen, left, err_at_signal)


def _interrupted(o: Outcome, what: str, bound: float = LATENCY_S) -> None:
    assert o.signalled, f"{what}: it ended ({o.rc}) before the signal"
    assert o.rc == 130, (what, o.rc, o.err[-2000:])
    assert "Traceback" not in o.err and "interrupted" in o.err, o.err[-2000:]
    assert o.left == [], f"{what}: processes left after the exit: {o.left}"
    assert o.latency_s < bound, f"{what}: {o.latency_s:.2f} s from Ctrl-C to exit"


def _points(test: str, length: float, n: int = 3) -> list[float]:
    """``n`` random points (seeded by the test's name) between 0.5 s and 70 % of ``length``, the
    uninterrupted run's length (the run must still be going: its speed varies a little): one in
    each n-th of that span, the latest first (a rerun resumes, so it has less left to do)."""
    rng = random.Random(f"issue-23 {test}")
    lo, hi = 0.5, max(0.6, 0.7 * length)
    step = (hi - lo) / n
    return [round(lo + (k + rng.random()) * step, 2) for k in reversed(range(n))]


def _chain(test: str, length: float, first_unit: str) -> list[tuple[float, str | None]]:
    """The points of a chain of interrupts of one command in one folder: the first a random
    0-1 s after the first unit finished (so that there are finished units to keep), the next
    two at random points of the rerun (:func:`_points`)."""
    rng = random.Random(f"issue-23 {test} first")
    return [(round(rng.random(), 2), first_unit)] + [(at, None) for at in _points(test, length, 2)]


def _plain(d: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in d.items() if k not in TIMING}


# -- the experiment -------------------------------------------------------------------------


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, float]:
    """An uninterrupted `pts experiment situp --quick --runs 1`, and how long it took."""
    d = tmp_path_factory.mktemp("reference")
    t0 = time.perf_counter()
    o = _run([*EXPERIMENT, "--out", "out"], d)
    assert o.rc == 0, o.err[-2000:]
    return d / "out", time.perf_counter() - t0


def _finished_runs(out: Path, reference: Path) -> list[str]:
    """The finished runs in ``out`` (their JSON names), each checked whole and equal to the
    uninterrupted run's; a temporary file of an unfinished save may be there."""
    runs = out / "runs"
    names = sorted(p.name for p in runs.iterdir()) if runs.is_dir() else []
    finished = [n for n in names if n.endswith(".json") and not n.startswith(".")]
    others = [n for n in names if n not in finished and not n.endswith(".npz")]
    assert all(n.startswith(".") and n.endswith(".tmp") for n in others), others
    warned: list[str] = []
    store = RunStore(out, warn=warned.append)
    for n in finished:
        reward, run = n[:-5].rsplit("-", 1)
        mine = json.loads((runs / n).read_text())
        theirs = json.loads((reference / "runs" / n).read_text())
        assert store.load(reward, int(run), theirs["key"]) is not None, (n, warned)
        assert _plain(mine) == _plain(theirs), n
        for a, b in zip(store.recordings(reward, int(run)), RunStore(reference).recordings(reward, int(run)),
                        strict=True):
            np.testing.assert_array_equal(a, b)
    assert warned == []
    return finished


def _completes_like(out: Path, reference: Path, cwd: Path, n_finished: int) -> None:
    """The same command again resumes the finished runs and ends as the uninterrupted run did."""
    o = _run([*EXPERIMENT, "--out", str(out)], cwd)
    assert o.rc == 0, o.err[-2000:]
    assert (f"resuming: {n_finished} of 4 runs" in o.err) == (n_finished > 0), o.err[-2000:]
    assert _finished_runs(out, reference) == sorted(p.name for p in (reference / "runs").glob("*.json"))
    mine, theirs = (json.loads((d / "results.json").read_text()) for d in (out, reference))
    for k in ("table_iii", "table_iv", "fig12a", "subgoals", "run_seeds", "key"):
        assert mine[k] == theirs[k], k
    assert {r: [_plain(x) for x in v] for r, v in mine["runs"].items()} == \
        {r: [_plain(x) for x in v] for r, v in theirs["runs"].items()}


def test_ctrl_c_and_kill_9_at_random_points_of_an_experiment(reference: tuple[Path, float], tmp_path: Path) -> None:
    """Ctrl-C (after a run finished), kill -9 (once the workers run), Ctrl-C, each at a random
    point of the same command in the same folder (each run resumes the last), then the command
    once more to the end."""
    ref, length = reference
    out, n = tmp_path / "out", 0
    points = _chain("experiment", length, "[  1/4]")
    for k, (sig, (at, after)) in enumerate(zip((signal.SIGINT, signal.SIGKILL, signal.SIGINT), points)):
        o = _run([*EXPERIMENT, "--out", str(out)], tmp_path, at=at, sig=sig, min_children=2 * (sig == signal.SIGKILL),
                 after=after)
        if not o.signalled or (sig == signal.SIGINT and o.finished_first("report: ")):
            # a rerun with little left ended first (the rerun below resumes all)
            assert k > 0 and o.rc == 0, o.err[-2000:]
            n = len(_finished_runs(out, ref))
            break
        what = f"experiment, {signal.Signals(sig).name} at {at} s" + (f" after {after!r}" if after else "")
        if sig == signal.SIGINT:
            _interrupted(o, what)
        else:
            assert o.rc == -signal.SIGKILL, (what, o.rc)
            assert o.left == [], f"{what}: worker processes outlived their killed parent: {o.left}"
        before, n = n, len(_finished_runs(out, ref))
        assert n >= max(before, k == 0), f"{what}: finished runs lost"  # the first stop follows a finished run
        print(f"experiment: {signal.Signals(sig).name} at {at:.2f} s{f' after {after!r}' if after else ''} "
              f"(reference run {length:.1f} s) -> exit in "
              f"{o.latency_s:.3f} s, {n} of 4 runs finished, {len(o.children)} child processes seen")
    _completes_like(out, ref, tmp_path, n)


# -- the run store, killed while it saves -----------------------------------------------------

SAVER = """
import sys
import numpy as np
from pts.experiments.store import RunStore
store = RunStore(sys.argv[1])
rng = np.random.default_rng(0)
recs = [rng.standard_normal((4000, 4)) for _ in range(4)]  # ~0.5 MB: each save takes a while
print("ready", flush=True)
i = 0
while True:
    store.save("PTS", i % 3, {"key": "k", "i": i, "sum": float(sum(r.sum() for r in recs))}, recs)
    i += 1
"""


def test_kill_9_in_the_middle_of_saves_leaves_no_half_file(tmp_path: Path) -> None:
    rng = np.random.default_rng(0)
    expected_sum = float(sum(r.sum() for r in [rng.standard_normal((4000, 4)) for _ in range(4)]))
    temps = 0
    for at in [round(0.05 + random.Random(f"issue-23 saves {k}").random() * 0.5, 3) for k in range(3)]:
        p = subprocess.Popen([sys.executable, "-c", SAVER, str(tmp_path)], env=_env(), stdout=subprocess.PIPE,
                             text=True)
        try:
            assert p.stdout is not None and p.stdout.readline() == "ready\n"
            time.sleep(at)
            p.kill()
        finally:
            p.wait()
            assert p.stdout is not None
            p.stdout.close()
        warned: list[str] = []
        store = RunStore(tmp_path, warn=warned.append)
        for run in range(3):
            d = store.load("PTS", run, "k")
            if d is not None:
                recs = store.recordings("PTS", run)
                assert len(recs) == 4 and float(sum(r.sum() for r in recs)) == d["sum"] == expected_sum
        assert warned == []
        temps = sum(p.name.endswith(".tmp") for p in store.files())
        assert all(p.name.startswith(".PTS-0") for p in store.files() if p.name.endswith(".tmp"))
    assert store.load("PTS", 0, "k") is not None  # at least one save finished in the three
    print(f"run store: 3 kills during saves, {temps} temporary files left (ignored)")


# -- the sweep -------------------------------------------------------------------------------


def _rows(out: Path) -> dict[str, dict[str, Any]]:
    """units.jsonl: every line whole (a Ctrl-C never tears one), by key."""
    path = out / "units.jsonl"
    lines = path.read_text().splitlines() if path.exists() else []
    rows = [json.loads(line) for line in lines]
    return {r["key"]: _plain(r) for r in rows}


def _table(out: Path) -> list[list[str]]:
    lines = [line.split(",") for line in (out / "sweep.csv").read_text().splitlines()]
    w = lines[0].index("wall_s")
    return [line[:w] + line[w + 1:] for line in lines]


def test_ctrl_c_at_random_points_of_a_sweep(tmp_path: Path) -> None:
    """Ctrl-C three times (the first after a unit finished) at random points of the same sweep
    (each run resumes the last), then the command once more to the end: the table of an
    uninterrupted sweep."""
    t0 = time.perf_counter()
    o = _run([*SWEEP, "--out", "ref"], tmp_path)
    length = time.perf_counter() - t0
    assert o.rc == 0, o.err[-2000:]
    ref = _rows(tmp_path / "ref")
    assert len(ref) == 4
    out, rows = tmp_path / "out", {}
    for k, (at, after) in enumerate(_chain("sweep", length, "[   1/4]")):
        o = _run([*SWEEP, "--out", str(out)], tmp_path, at=at, after=after)
        if not o.signalled or o.finished_first("table: "):
            assert k > 0 and o.rc == 0, o.err[-2000:]
            break
        _interrupted(o, f"sweep, Ctrl-C at {at} s" + (f" after {after!r}" if after else ""))
        before, rows = rows, _rows(out)
        assert before.keys() <= rows.keys() and len(rows) >= (k == 0), "finished units lost"
        assert all(rows[k] == ref[k] for k in rows), "a finished unit differs from the uninterrupted sweep's"
        print(f"sweep: Ctrl-C at {at:.2f} s{f' after {after!r}' if after else ''} (reference run {length:.1f} s) "
              f"-> exit in {o.latency_s:.3f} s, "
              f"{len(rows)} of 4 units finished")
    else:
        o = _run([*SWEEP, "--out", str(out)], tmp_path)
        assert o.rc == 0, o.err[-2000:]
        assert (f"resuming: {len(rows)} already finished" in o.err) == bool(rows), o.err[-2000:]
    assert _rows(out) == ref and _table(out) == _table(tmp_path / "ref")


def test_ctrl_c_while_the_workers_start_is_quiet(tmp_path: Path) -> None:
    """Ctrl-C at the terminal reaches the worker processes too; while they start (unpickling
    their start-up data, importing pts) it must not make them print tracebacks."""
    o = _run([*SWEEP, "--out", "out"], tmp_path, at=0.5, min_children=2)  # the resource tracker and a worker
    _interrupted(o, "sweep, Ctrl-C as its workers start")
    print(f"sweep: Ctrl-C as the workers start -> exit in {o.latency_s:.3f} s")


# -- encode over many files ------------------------------------------------------------------


@pytest.fixture(scope="module")
def trials(tmp_path_factory: pytest.TempPathFactory) -> tuple[list[str], str]:
    """40 small CSV trials (4,000 samples, 3 channels) and specs that make encoding them take seconds."""
    d = tmp_path_factory.mktemp("trials")
    rng = np.random.default_rng(0)
    t = np.arange(4000) / 100.0
    paths = []
    for i in range(40):
        x = np.c_[t, np.sin(t * (1 + i / 40)), (t > 5 + i / 20) * 1.0, np.cos(2 * t)]
        x[:, 1:] += 0.01 * rng.standard_normal((4000, 3))
        paths.append(str(d / f"t{i:02d}.csv"))
        np.savetxt(paths[-1], x, delimiter=",", header="time,a,b,c", comments="")
    specs = d / "specs.toml"
    pts.save_specs([pts.SensorSpec(s, 30, 30, channel=c) for s, c in zip("ABC", "abc")], specs)
    return paths, str(specs)


def test_ctrl_c_at_random_points_of_encode_over_many_files(trials: tuple[list[str], str], tmp_path: Path) -> None:
    paths, specs = trials
    jobs = "2"  # threads encoding chunks of files; Ctrl-C must not wait for all of them
    argv = ["encode", *paths, "--specs", specs, "-j", jobs, "-o", "out.json"]
    t0 = time.perf_counter()
    o = _run(argv, tmp_path)
    length = time.perf_counter() - t0
    assert o.rc == 0, o.err[-2000:]
    done = (tmp_path / "out.json").read_bytes()
    assert len(json.loads(done)["trials"]) == 40
    for at in _points("encode", length):
        o = _run(argv, tmp_path, at=at)
        if o.rc == 0 and f"[40/40] encode {paths[-1]}" in o.err_at_signal:
            # All encoded when the signal came: the output was written (a signal while it is
            # written exits 130, below), or main() had returned and SIGINT is ignored.
            assert "Traceback" not in o.err and o.left == [], o.err[-2000:]
        else:
            _interrupted(o, f"encode -j {jobs}, Ctrl-C at {at} s", ENCODE_LATENCY_S)
        assert (tmp_path / "out.json").read_bytes() == done  # the last output is still whole
        print(f"encode -j {jobs}: Ctrl-C at {at:.2f} s of {length:.1f} s -> exit in {o.latency_s:.3f} s")


def _limit_file_size(limit: int) -> None:
    resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))


def test_an_output_cut_short_leaves_the_previous_one_whole(trials: tuple[list[str], str], tmp_path: Path) -> None:
    """A write that stops half-way (disk full, a file-size limit, a crash) must not leave half of
    the new output in place of the old one."""
    out = tmp_path / "out.json"
    old = json.dumps({"an": "earlier output", "pad": "x" * 5000}).encode()
    out.write_bytes(old)
    r = subprocess.run([sys.executable, "-m", "pts.cli", "encode", *trials[0][:3], "-q", "-o", str(out)], env=_env(),
                       capture_output=True, text=True, preexec_fn=lambda: _limit_file_size(2000))
    assert r.returncode == 1 and "Traceback" not in r.stderr, r.stderr[-2000:]
    assert r.stderr == f"pts encode: error: {out}: File too large\n", r.stderr
    assert out.read_bytes() == old
    assert [p.name for p in tmp_path.iterdir()] == ["out.json"]  # no temporary file left


def test_an_atomic_output_gets_the_permissions_open_would_give(trials: tuple[list[str], str], tmp_path: Path) -> None:
    """Atomic writes go through a private temporary file (0600); the result must not stay private."""
    umask = os.umask(0o022)
    os.umask(umask)
    out = tmp_path / "out.json"
    r = subprocess.run([sys.executable, "-m", "pts.cli", "encode", trials[0][0], "-q", "-o", str(out)], env=_env(),
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert out.stat().st_mode & 0o777 == 0o666 & ~umask
    out.chmod(0o640)  # a file replaced keeps its permissions
    RunStore(tmp_path).save("PTS", 0, {"key": "k"}, [])
    from pts.experiments.store import write_json

    write_json(out, {})
    assert out.stat().st_mode & 0o777 == 0o640
    assert (tmp_path / "runs" / "PTS-00.json").stat().st_mode & 0o777 == 0o666 & ~umask


TABLE_WRITER = """
import sys
from pathlib import Path
from pts.experiments.sweep import table as sweep_table
out = Path(sys.argv[1])
rows = [{"reward": "PTS", "seed": i, "converged": True, "speed": 3, "episodes": 3, "wall_s": 0.5} for i in range(400)]
for write in (lambda: sweep_table.write_table(out, [], rows),
              lambda: sweep_table.write_summary(out, [{"reward": "PTS", "seeds": 400, "note": "x" * 4000}])):
    try:
        write()
    except OSError as e:
        print(e.strerror)
"""


def test_a_sweep_table_cut_short_leaves_the_previous_one_whole(tmp_path: Path) -> None:
    old = {name: f"{name}: an earlier table\n".encode() * 100 for name in ("sweep.csv", "summary.csv")}
    for name, data in old.items():
        (tmp_path / name).write_bytes(data)
    r = subprocess.run([sys.executable, "-c", TABLE_WRITER, str(tmp_path)], env=_env(), capture_output=True,
                       text=True, preexec_fn=lambda: _limit_file_size(3000))
    assert r.stdout == "File too large\n" * 2, (r.stdout, r.stderr[-2000:])
    assert {name: (tmp_path / name).read_bytes() for name in old} == old
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(old)
