"""``python -m pts.sim ...`` - see :mod:`pts.sim.cli`."""

from .cli import main

raise SystemExit(main())
