"""Helpers shared by the ``test_sim_*`` tests (imported by them, not a pytest conftest).

``pts.sim`` knows nothing of the Rust core; when ``pts._core`` is not built
(``pts/__init__`` fails to import) the tests load ``pts.sim`` alone from the
source tree, so the simulator can be tested before / without the core.
"""

from __future__ import annotations

import pathlib
import sys
import types

try:
    import pts  # noqa: F401
except ImportError:
    _pkg = types.ModuleType("pts")
    _pkg.__path__ = [str(pathlib.Path(__file__).resolve().parents[1] / "python" / "pts")]
    sys.modules["pts"] = _pkg

import pts.sim  # noqa: E402,F401
