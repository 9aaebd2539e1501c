"""PTS as evaluation methods: the paper's PTS (``pts_paper``) and a named variant (``pts``).

``pts_paper``: one :class:`pts.SensorSpec` per channel (symbol = channel index) with the
paper's defaults — n_r = n_c = 10, peaks >= 0.1 × the channel's maximum score — except that
short recordings get smaller windows: ``n = max(2, min(10, N_min // 8))`` with ``N_min`` the
shortest recording of the collection (so that the shortest still spans 8 windows; 10 from 80
samples up). Similarity eq. (11) ``|LCS(o_r, o_c)| / |o_r|`` (reference first; 0 for an empty
reference), reference by eq. (1) (:func:`pts.select_reference`).

``pts``: the recommended representation variant, looked up in ``pts.variants`` when the method
is asked for; encoding ``pts.encode(rec, specs=None, variant=...)``, similarity
``pts.similarity(a, b, variant=...)``.
"""

from __future__ import annotations

import importlib
import inspect
from collections.abc import Sequence
from typing import Any

import numpy as np

from .._validate import FloatArray, IntArray
from ..recording import Recording
from .methods import Method, MethodUnavailable, medoid

PAPER_N = 10  # the paper's n_r = n_c
PAPER_THRESHOLD = 0.1
WINDOWS_PER_RECORDING = 8  # the shortest recording spans at least this many windows of n samples


def paper_window(n_samples: int) -> int:
    """n_r = n_c for a collection whose shortest recording has ``n_samples`` samples:
    ``max(2, min(10, n_samples // 8))``."""
    return max(2, min(PAPER_N, int(n_samples) // WINDOWS_PER_RECORDING))


class PtsPaper(Method):
    """The paper's PTS with one spec per channel (see the module doc).

    Args:
        n: n_r = n_c in samples; ``None`` = :func:`paper_window` of the shortest recording.
        threshold: relative peak threshold in [0, 1].
    """

    name = "pts_paper"

    def __init__(self, n: int | None = None, threshold: float = PAPER_THRESHOLD) -> None:
        self.n, self.threshold = n, threshold

    def setup(self, recordings: Sequence[Recording]) -> None:
        if self.n is None and recordings:
            self.n = paper_window(min(len(r) for r in recordings))

    def specs(self, n_channels: int) -> list[Any]:
        """The specs for ``n_channels`` channels: symbol ``str(i)`` reads channel ``i``."""
        from ..spec import SensorSpec

        n = self.n if self.n is not None else PAPER_N
        return [SensorSpec(symbol=str(i), channel=i, n_r=n, n_c=n, threshold=self.threshold)
                for i in range(n_channels)]

    def prepare(self, recordings: Sequence[Recording]) -> list[IntArray]:
        from ..encoding import encode

        self.setup(recordings)
        out: list[IntArray] = []
        specs: list[Any] | None = None
        for r in recordings:
            if specs is None or len(specs) != r.n_channels:
                specs = self.specs(r.n_channels)
            out.append(np.asarray(encode(r.data, specs).codes, dtype=np.int64))
        return out

    def similarity(self, reference: IntArray, current: IntArray) -> float:
        from ..sequences import similarity_pts

        if len(reference) == 0:
            return 0.0
        return similarity_pts(reference, current)

    def select_reference(self, reps: Sequence[IntArray], similarities: FloatArray | None = None) -> int:
        from ..sequences import select_reference

        return select_reference(list(reps))[0]


class PtsVariant(Method):
    """A PTS representation variant of ``pts.variants``, by name (``"recommended"`` = the
    recommended one). Reference: ``pts.variants.select_reference(reps, variant=...)`` when
    that exists, else the medoid under the variant's similarity."""

    def __init__(self, variant: str = "recommended", name: str = "pts") -> None:
        self.variant, self.name = variant, name

    def prepare(self, recordings: Sequence[Recording]) -> list[Any]:
        import pts

        return [pts.encode(r, specs=None, variant=self.variant) for r in recordings]  # type: ignore[call-arg, arg-type]

    def similarity(self, reference: Any, current: Any) -> float:
        import pts

        return float(pts.similarity(reference, current, variant=self.variant))  # type: ignore[attr-defined]

    def select_reference(self, reps: Sequence[Any], similarities: FloatArray | None = None) -> int:
        select = getattr(importlib.import_module("pts.variants"), "select_reference", None)
        if select is None:
            return medoid(reps, self.similarity, similarities)
        got = select(list(reps), variant=self.variant)
        return int(got[0] if isinstance(got, tuple) else got)


def variants_available() -> str | None:
    """None when ``pts.variants`` (and ``encode(..., variant=)``, ``pts.similarity``) exist,
    else the reason they do not."""
    import pts

    try:
        importlib.import_module("pts.variants")
    except ModuleNotFoundError as e:
        if e.name != "pts.variants":
            raise
        return "pts.variants does not exist in this version of pts"
    if "variant" not in inspect.signature(pts.encode).parameters:
        return "pts.encode takes no variant= in this version of pts"
    if not hasattr(pts, "similarity"):
        return "pts.similarity does not exist in this version of pts"
    return None


def pts_variant(variant: str = "recommended", name: str = "pts") -> PtsVariant:
    """Factory of the ``pts`` method; raises :class:`MethodUnavailable` until the variants exist."""
    why = variants_available()
    if why is not None:
        raise MethodUnavailable(
            f"method {name!r} (the recommended PTS variant) is not available: {why}; "
            "compare the others, e.g. --methods pts_paper,ed,dtw"
        )
    return PtsVariant(variant, name)
