"""The paper's walk experiment (Sec. III-B, Figs. 8(b) and 12(b), Tables III and IV):
``pts experiment walk``. :mod:`.experiment` runs it; :mod:`.demonstration` (TS walks with good
and bad support), :mod:`.noise` (the noisy SS walks), :mod:`.analysis`, :mod:`.figures`,
:mod:`.report` and :mod:`.paper` (the paper's numbers) serve it."""

from __future__ import annotations

from .experiment import WalkParams, run_walk

__all__ = ["WalkParams", "run_walk"]
