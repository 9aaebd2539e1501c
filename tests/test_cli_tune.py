"""pts.tune and `pts tune`: (n_r, n_c) chosen from demonstrations by transition consistency."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import pts
from pts import io
from pts.cli import main
from pts.recording import Recording
from pts.tune import chance_ratio, consistency, matched, tune


def _matched_dp(a: np.ndarray, b: np.ndarray, tol: float) -> int:
    """Reference: the LCS dynamic programme with "equal" meaning within tol."""
    t = np.zeros((len(a) + 1, len(b) + 1), dtype=int)
    for i in range(1, len(a) + 1):
        for j in range(1, len(b) + 1):
            t[i, j] = t[i - 1, j - 1] + 1 if abs(a[i - 1] - b[j - 1]) <= tol else max(t[i - 1, j], t[i, j - 1])
    return int(t[-1, -1])


def test_greedy_matching_equals_the_dp() -> None:
    rng = np.random.default_rng(5)
    for _ in range(300):
        a = np.sort(rng.random(rng.integers(0, 9)))
        b = np.sort(rng.random(rng.integers(0, 9)))
        tol = float(rng.choice([0.02, 0.1, 0.3]))
        assert matched(a, b, tol) == _matched_dp(a, b, tol)


def test_matched_is_an_order_preserving_tolerance_lcs() -> None:
    a, b = np.array([0.1, 0.5, 0.9]), np.array([0.12, 0.3, 0.52, 0.95])
    assert matched(a, b, 0.05) == 3
    assert matched(a, b, 0.01) == 0
    assert matched(np.array([0.1, 0.2]), np.array([0.2, 0.1]), 0.0 + 1e-12) == 1  # order matters
    assert matched(a, b, None) == 3 and matched(a, np.array([]), 0.1) == 0
    # one event may be matched once: two near b's cannot both take a's single event
    assert matched(np.array([0.5]), np.array([0.49, 0.51]), 0.05) == 1


def test_consistency_is_the_mean_pairwise_ratio() -> None:
    ev = [np.array([0.1, 0.5]), np.array([0.1, 0.5]), np.array([0.5])]
    # pairs: 2/2, 1/2, 1/2
    assert consistency(ev, 0.05, chance=False) == pytest.approx((1 + 0.5 + 0.5) / 3)
    assert consistency([np.array([]), np.array([])], 0.1) == 0.0
    # chance correction: (r - e) / (1 - e) per pair
    e = [chance_ratio(ev[0], ev[1], 0.05), chance_ratio(ev[0], ev[2], 0.05), chance_ratio(ev[1], ev[2], 0.05)]
    want = np.mean([(1 - e[0]) / (1 - e[0]), (0.5 - e[1]) / (1 - e[1]), (0.5 - e[2]) / (1 - e[2])])
    assert consistency(ev, 0.05) == pytest.approx(want)
    assert consistency(ev, None) == consistency(ev, None, chance=False)  # counts only: no correction


def test_chance_ratio() -> None:
    one = np.array([0.3])
    # a single event matches a circularly shifted single event for shifts within ±tol: 7 of 32
    assert chance_ratio(one, np.array([0.3]), 0.1) == pytest.approx(7 / 32)
    assert chance_ratio(one, np.array([]), 0.1) == 0.0
    dense = np.linspace(0.0, 1.0, 50, endpoint=False)
    assert chance_ratio(dense, dense, 0.05) == 1.0  # evenly dense lists always match
    assert consistency([dense, dense], 0.05) == 0.0  # ... so agreeing says nothing


def _demos(n: int = 4, seed: int = 0) -> list[Recording]:
    """A step at 40 % of the motion and a ramp-to-plateau at 70 % in 'q'; 'noise' is pure noise;
    the demos differ in duration and noise."""
    rng = np.random.default_rng(seed)
    out = []
    for k in range(n):
        m = 300 + 40 * k
        u = np.linspace(0, 1, m)
        q = np.where(u > 0.4, 5.0, 0.0) + np.clip((u - 0.7) * 40, 0, 4) + 0.05 * rng.standard_normal(m)
        out.append(Recording(np.column_stack([q, rng.standard_normal(m)]), rate_hz=200.0, channel_names=("q", "noise")))
    return out


def test_tune_finds_consistent_windows() -> None:
    demos = _demos()
    template = [pts.SensorSpec("Q", 10, 10, channel="q", threshold=0.2), pts.SensorSpec("N", 10, 10, channel="noise")]
    r = tune(demos, template, n_r=(4, 8, 16), n_c=(4, 8))
    q, noise = r.sensors
    assert q.spec.threshold == 0.2 and q.spec.channel == "q" and q.spec.symbol == "Q"  # template kept
    assert (q.spec.n_r, q.spec.n_c) in {(a, b) for a in (4, 8, 16) for b in (4, 8)}
    assert q.scores.shape == (3, 2) and q.events.shape == (3, 2)
    assert q.score == pytest.approx(np.nanmax(q.scores))
    assert q.score >= 0.9 and 1.0 <= q.mean_events <= 12.0
    assert noise.score < 0.5  # noise peaks line up little better than chance
    # the chosen spec reproduces its score on the demos
    times = [pts.encode(d, [q.spec]).times[0] / (len(d) - 1) for d in demos]
    assert consistency(times, 0.1) == pytest.approx(q.score)
    assert r.specs == [q.spec, noise.spec] and r.n_r == (4, 8, 16)


def test_tune_event_range_and_errors() -> None:
    demos = _demos(3)
    t = [pts.SensorSpec("Q", 10, 10, channel="q")]
    capped = tune(demos, t, n_r=(4, 8), n_c=(4,), min_events=50, max_events=60)
    assert not capped.sensors[0].in_range and np.isnan(capped.sensors[0].scores).all()
    with pytest.raises(ValueError, match="at least 2 demonstrations"):
        tune(demos[:1], t)
    with pytest.raises(ValueError, match="must not be empty"):
        tune(demos, t, n_r=())
    with pytest.raises(ValueError, match="tolerance must be > 0"):
        tune(demos, t, tolerance=0.0)
    with pytest.raises(ValueError, match="not among the channel names"):
        tune(demos, [pts.SensorSpec("X", 4, 4, channel="absent")])


def test_tune_command_prints_table_i_and_writes_specs(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    paths = []
    for i, d in enumerate(_demos(3)):
        p = tmp_path / f"demo{i}.csv"
        io.save(d, p)
        paths.append(str(p))
    out = tmp_path / "tuned.toml"
    assert main(["tune", *paths, "--n-r", "4,8", "--n-c", "4,8", "--channels", "q", "-o", str(out), "-q"]) == 0
    text = capsys.readouterr().out
    header = text.splitlines()[0].split()
    assert header == ["symbol", "name", "channel", "n_r", "n_c", "consistency", "transitions"]
    specs = pts.load_specs(out)
    assert [s.channel for s in specs] == ["q"] and (specs[0].n_r, specs[0].n_c) in {(4, 4), (4, 8), (8, 4), (8, 8)}
    lib = tune([io.load(p) for p in paths], pts.presets.per_channel(["q"]), n_r=(4, 8), n_c=(4, 8))
    assert specs == lib.specs
    assert "only the demonstrations were used" in out.read_text()
    with pytest.raises(SystemExit) as e:
        main(["tune", *paths, "--n-r", "4,x"])
    assert e.value.code == 2
    assert main(["tune", paths[0], "-q"]) == 1
    assert "at least 2 demonstrations" in capsys.readouterr().err
    assert main(["tune", *paths, "--channels", "zzz", "-q"]) == 1
    capsys.readouterr()


def test_tune_help_says_it_uses_only_the_demonstrations(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        main(["tune", "--help"])
    assert "uses ONLY the demonstrations" in " ".join(capsys.readouterr().out.split())
