"""Two recordings compared three ways: PTS (|LCS| / |o_r|, eq. 11), ED (eq. 9) and TW (eq. 10)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .baselines import similarity_ed, similarity_tw
from .encoding import Encoding, encode, render, resolve_channels
from .sequences import lcs, similarity_pts
from .spec import SensorSpec


@dataclass(frozen=True)
class Comparison:
    """What :func:`compare_recordings` found. Similarities are in (0, 1], 1 = identical.

    Attributes:
        reference, current: the two encodings.
        lcs: a longest common subsequence of the two PTS strings.
        lcs_len: its length in symbols.
        pts: ``|LCS| / |o_r|``; 0 when the reference has no events.
        ed, tw: eqs. (9) and (10) over the specs' channels, scaled by ``c_e`` / ``c_t``.
        c_e, c_t: the scales used (1 / channel units).
    """

    reference: Encoding
    current: Encoding
    lcs: str
    lcs_len: int
    pts: float
    ed: float
    tw: float
    c_e: float
    c_t: float


def compare_recordings(
    reference: object,
    current: object,
    specs: Sequence[SensorSpec],
    *,
    c_e: float | None = None,
    c_t: float | None = None,
    window: int | None = None,
) -> Comparison:
    """Compare ``current`` with ``reference`` (both samples × channels on one clock).

    ED and TW use the channels the specs read, in the recordings' own units; their scales
    default to ``1 / Σ_i ‖reference channel i‖₂`` (as ``pts demo`` does), so that a copy of the
    reference scores 1 and a signal of the reference's size apart scores about 1/2.

    Args:
        window: TW's Sakoe–Chiba band (samples); None = unconstrained.
    """
    ref_x, specs = resolve_channels(reference, specs, None)
    cur_x, _ = resolve_channels(current, specs, None)
    e_r, e_c = encode(reference, specs), encode(current, specs)
    default_c = 1.0 / max(float(np.linalg.norm(ref_x, axis=0).sum()), np.finfo(float).tiny)
    ce = default_c if c_e is None else float(c_e)
    ct = default_c if c_t is None else float(c_t)
    common = np.asarray(lcs(e_r.codes, e_c.codes), dtype=np.int64)  # codes in, codes out
    return Comparison(
        reference=e_r, current=e_c, lcs=render(common, e_r.symbols), lcs_len=len(common),
        pts=similarity_pts(e_r.codes, e_c.codes) if len(e_r) else 0.0,
        ed=similarity_ed(ref_x, cur_x, c_e=ce), tw=similarity_tw(ref_x, cur_x, c_t=ct, window=window),
        c_e=ce, c_t=ct,
    )
