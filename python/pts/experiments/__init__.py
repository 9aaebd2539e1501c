"""The paper's experiments: simulator + PTS encoding + learning → tables, figures, report.

``run_situp(out)`` is the sit-up experiment (Table III, Fig. 8a, Fig. 12a, Table IV);
the command is ``pts experiment situp``.
"""

from __future__ import annotations

from .situp import SitUpParams, run_situp

__all__ = ["SitUpParams", "run_situp"]
