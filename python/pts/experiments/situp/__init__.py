"""The paper's sit-up experiment (Sec. III-A, Figs. 8(a) and 12(a), Tables III and IV):
``pts experiment situp``. :mod:`.experiment` holds its parameters and its run, from the
demonstrations to the report."""

from __future__ import annotations

from .experiment import SitUpParams, run_situp

__all__ = ["SitUpParams", "run_situp"]
