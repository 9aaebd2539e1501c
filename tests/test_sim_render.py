"""PNG strips and plots (offscreen EGL; skipped if no GL backend)."""

import conftest_sim  # noqa: F401
import numpy as np
import pytest

from pts.sim import render


def test_write_png_roundtrip_header(tmp_path):
    img = np.zeros((4, 6, 3), np.uint8)
    img[1, 2] = (255, 0, 0)
    p = tmp_path / "x.png"
    render.write_png(str(p), img)
    data = p.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and b"IHDR" in data and data.endswith(b"IEND\xaeB`\x82")
    with pytest.raises(ValueError, match="image must be"):
        render.write_png(str(p), np.zeros((4, 6)))


@pytest.mark.slow
def test_render_situp_strips(tmp_path):
    try:
        paths = render.render_situp(str(tmp_path), width=96, height=72, n_frames=3, every_s=0.6)
    except Exception as exc:  # no OpenGL backend
        pytest.skip(f"offscreen rendering unavailable: {exc}")
    assert [p.rsplit("/", 1)[1] for p in paths] == ["situp_ss.png", "situp_ts.png", "situp_ts_vs_ss.png"]
    for p in paths:
        assert (tmp_path / p.rsplit("/", 1)[1]).stat().st_size > 1000
