"""The paper's experiments: simulator + PTS encoding + learning → tables, figures, report.

``run_situp(out)`` is the sit-up experiment (Table III, Fig. 8a, Fig. 12a, Table IV; the command
``pts experiment situp``), ``run_walk(out)`` the walk experiment (Table III(b), Fig. 8b, Fig. 12b,
Table IV walk columns; ``pts experiment walk``).
"""

from __future__ import annotations

from .situp.experiment import SitUpParams, run_situp
from .walk.experiment import WalkParams, run_walk

__all__ = ["SitUpParams", "WalkParams", "run_situp", "run_walk"]
