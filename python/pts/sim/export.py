"""Simulated demonstrations written as files: ``pts sim export situp --format yarp``."""

from __future__ import annotations

from pathlib import Path


def export(task: str, out: str | Path, *, fmt: str = "yarp", n: int = 1, seed: int = 0) -> list[Path]:
    """Write ``n`` teacher-supported demonstrations of ``task`` (:func:`pts.sim.demonstrate`).

    ``fmt="yarp"``: each demonstration as a real iCub's ``yarpdatadumper`` dump, one folder per
    port under ``out`` (:func:`pts.io.yarp.save_icub`), read back by
    :func:`pts.io.yarp.load_icub`; ``"npz"``/``"csv"``/``"parquet"``: one file ``out.<fmt>``.
    With ``n > 1`` the names get ``_00``, ``_01``, …

    Returns:
        the folders (yarp) or files written.
    """
    from .. import io
    from .api import demonstrate

    recs = demonstrate(task, n=n, seed=seed)
    out = Path(out)
    paths = []
    for i, rec in enumerate(recs):
        base = out if n == 1 else out.with_name(f"{out.name}_{i:02d}")
        if fmt == "yarp":
            io.yarp.save_icub(rec, base)
            paths.append(base)
        else:
            path = base.with_name(base.name + "." + fmt)
            io.save(rec, path)
            paths.append(path)
    return paths
