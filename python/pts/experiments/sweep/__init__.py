"""Learning runs over a grid of parameters × seeds: ``pts sweep situp``. :mod:`.params` reads
the grid (``--param name=values``), :mod:`.units` is one learning run, :mod:`.experiment` runs
the grid (resumable, any backend), :mod:`.table` and :mod:`.figure` write its results."""

from __future__ import annotations

from .experiment import run_sweep
from .params import make_grid

__all__ = ["run_sweep", "make_grid"]
