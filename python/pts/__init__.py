"""pts: phase transfer sequences for humanoid learning from demonstration.

The numeric core (RSST, peaks, PTS, LCS, DTW) is Rust (``pts._core``); this package is its
numpy face, plus the simulated iCub (``pts.sim``, the ``sim`` extra), learning and experiments.
``import pts`` loads neither the simulator nor Gymnasium nor matplotlib; ``import pts.sim``
registers the Gymnasium environments (or ``gymnasium.make("pts.sim:pts/SitUp-v0")``).

Quick tour::

    import numpy as np, pts
    y = pts.rsst(x, n_r=10, n_c=10)                   # change score, (N,) in [0, 1]
    t = pts.find_transitions(y, w=10)                  # sample indices of phase transitions
    enc = pts.encode(recording, specs)                 # recording: (N, channels); specs: SensorSpec
    enc.string, enc.codes, enc.event_times
    pts.similarity_pts(ref.codes, enc.codes)           # |LCS| / |o_r|  (eq. 11)
    pts.select_reference([e.codes for e in demos])     # eq. (1)
"""

from __future__ import annotations

from ._core import __version__
from .baselines import dtw, dtw_matrix, similarity_ed, similarity_tw
from .encoding import Encoding, encode, encode_prefixes, render
from .scores import find_transitions, rsst
from .sequences import lcs, lcs_len, lcs_many, lcs_matrix, select_reference, similarity_pts
from .spec import SensorSpec
from .stream import PtsStream, RsstStream
from .subgoals import Mlcs, SubGoals, mlcs, subgoals
from .recording import Recording, combine
from .specs_toml import load_specs, save_specs
from .comparison import compare_recordings
from .changepoints import DetectResult, Rsst, detect
from . import io, presets, variants
from .variants import similarity
from .cpu import simd_path, _warn_on_bad_setting

_warn_on_bad_setting()

#: Submodules loaded on first use (``pts.batch.encode_many(...)`` after a plain ``import pts``):
#: each pulls in more than ``import pts`` should (thread pools, matplotlib, the evaluation's
#: methods), so none is imported until it is named.
_LAZY_SUBMODULES = ("batch", "evaluation", "plot", "ranking", "tune")


def __getattr__(name: str) -> object:
    if name in _LAZY_SUBMODULES:
        import importlib

        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *_LAZY_SUBMODULES})


__all__ = [
    "simd_path",
    "similarity",
    "variants",
    "DetectResult",
    "Rsst",
    "detect",
    "Encoding",
    "Mlcs",
    "SubGoals",
    "mlcs",
    "subgoals",
    "PtsStream",
    "Recording",
    "RsstStream",
    "SensorSpec",
    "__version__",
    "combine",
    "compare_recordings",
    "dtw",
    "dtw_matrix",
    "encode",
    "encode_prefixes",
    "io",
    "presets",
    "find_transitions",
    "lcs",
    "lcs_len",
    "lcs_many",
    "lcs_matrix",
    "load_specs",
    "render",
    "rsst",
    "save_specs",
    "select_reference",
    "similarity_ed",
    "similarity_pts",
    "similarity_tw",
]
