"""The roll-and-rise analysis (Sec. III-C, Fig. 12(c), Table IV): ``pts experiment rar``.
:mod:`.experiment` runs it; :mod:`.analysis`, :mod:`.figures` and :mod:`.report` serve it."""

from __future__ import annotations

from .experiment import RarParams, run_rar

__all__ = ["RarParams", "run_rar"]
