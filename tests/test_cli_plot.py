"""`pts plot` / `pts plot-matrix` and pts.plot: the pictures hold what they promise."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

import pts
from pts import io
from pts.cli import main
from pts.demo import example_recordings, example_specs
from pts.plot import plot_recording, plot_similarity_matrix
from pts.ranking import choose_reference, similarity_matrix
from pts.recording import Recording

pytest.importorskip("matplotlib")
PNG = b"\x89PNG\r\n\x1a\n"


def _rec(seed: int = 0) -> Recording:
    return Recording(example_recordings(seed)[0], rate_hz=200.0, channel_names=("A", "B", "C", "D"))


def _specs() -> list[pts.SensorSpec]:
    return [pts.SensorSpec(s.symbol, 10, 10, channel=s.symbol, name=s.name) for s in example_specs()]


def test_fig3_panels_hold_signal_score_transitions_and_pts(tmp_path: Path) -> None:
    rec, specs = _rec(), _specs()
    enc = pts.encode(rec, specs)
    fig = plot_recording(rec, specs, path=tmp_path / "f.png")
    assert (tmp_path / "f.png").read_bytes()[:8] == PNG
    signal_axes = [ax for ax in fig.axes if ax.get_ylabel() in "ABCD" and ax.get_ylabel()]
    assert [ax.get_ylabel() for ax in signal_axes] == ["A", "B", "C", "D"]
    for k, ax in enumerate(signal_axes):
        np.testing.assert_array_equal(ax.lines[0].get_ydata(), rec.data[:, k])  # the signal
        xs = sorted(line.get_xdata()[0] for line in ax.lines[1:])  # dashed verticals
        np.testing.assert_allclose(xs, rec.times[enc.times[k]])
    strip = fig.axes[len(specs)]
    assert strip.get_xlabel() == "time (s)"
    assert "".join(t.get_text() for t in strip.texts) == enc.string
    np.testing.assert_allclose([t.get_position()[0] for t in strip.texts], rec.times[enc.event_times])
    score_axes = [ax for ax in fig.axes if ax.get_ylim() == (0.0, 1.05)]
    assert len(score_axes) == 4
    np.testing.assert_array_equal(score_axes[2].lines[0].get_ydata(), enc.scores[:, 2])
    assert fig.get_suptitle() == f"PTS {enc.string}"


def test_similarity_matrix_plot(tmp_path: Path) -> None:
    encs = [pts.encode(_rec(s), _specs()) for s in range(3)]
    m = similarity_matrix(encs)
    assert m.shape == (3, 3) and np.all(np.diag(m) == 1.0)
    assert m[0, 1] == pts.lcs_len(encs[0].codes, encs[1].codes) / len(encs[0])
    fig = plot_similarity_matrix(m, ["a", "b", "c"], reference=choose_reference(encs).index, path=tmp_path / "m.svg")
    assert (tmp_path / "m.svg").read_text().lstrip().startswith("<?xml")
    np.testing.assert_array_equal(fig.axes[0].images[0].get_array(), m)
    assert [t.get_text() for t in fig.axes[0].get_xticklabels()] == ["a", "b", "c"]
    with pytest.raises(ValueError, match="labels"):
        plot_similarity_matrix(m, ["a", "b"])


def test_empty_pts_rows_are_zero() -> None:
    flat = pts.encode(np.zeros((100, 1)), [pts.SensorSpec("A", 10, 10)])
    busy = pts.encode(_rec(), _specs())
    m = similarity_matrix([flat, busy])
    assert m[0].tolist() == [0.0, 0.0] and m[1, 1] == 1.0
    choice = choose_reference([flat, flat])
    assert choice.index == 0 and choice.similarity.tolist() == [0.0, 0.0]


def test_plot_commands_write_images(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    paths = []
    for s in range(3):
        p = tmp_path / f"t{s}.npz"
        io.save(_rec(s), p)
        paths.append(str(p))
    assert main(["plot", paths[0], "-o", str(tmp_path / "fig.png")]) == 0
    assert (tmp_path / "fig.png").read_bytes()[:8] == PNG
    assert main(["plot-matrix", *paths, "-o", str(tmp_path / "mat.png"), "-q"]) == 0
    assert (tmp_path / "mat.png").read_bytes()[:8] == PNG
    assert capsys.readouterr().out.split() == [str(tmp_path / "fig.png"), str(tmp_path / "mat.png")]
    assert main(["plot", paths[0], "-o", str(tmp_path / "fig.nope")]) == 1  # unknown image format
    assert "pts plot: error:" in capsys.readouterr().err
    with pytest.raises(SystemExit) as e:
        main(["plot", paths[0]])  # -o is required
    assert e.value.code == 2


def test_without_matplotlib_the_error_says_how_to_install(monkeypatch: pytest.MonkeyPatch, tmp_path: Path,
                                                          capsys: pytest.CaptureFixture[str]) -> None:
    for mod in ("matplotlib", "matplotlib.figure", "matplotlib.backends.backend_agg"):
        monkeypatch.setitem(sys.modules, mod, None)
    with pytest.raises(ImportError, match=r"pip install 'pts\[plot\]'"):
        plot_recording(_rec(), _specs())
    p = tmp_path / "t.npz"
    io.save(_rec(), p)
    assert main(["plot", str(p), "-o", str(tmp_path / "x.png")]) == 1
    assert "pts[plot]" in capsys.readouterr().err
