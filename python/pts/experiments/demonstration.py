"""Demonstration and representation phases of the sit-up (paper Sec. II-A/B, III-A).

N_dm teacher-supported sit-ups from the simulator, their PTS under the Table I specs
(simulation column), the reference by eq. (1), and the sub-goals g^E, g^T, g^P of eqs.
(9)–(11) built on the reference, with c^E, c^T calibrated on the demonstrations. With another
PTS variant (:mod:`pts.variants`), the PTS, the reference rule and g^P are that variant's.
"""

from __future__ import annotations

import functools
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..encoding import Encoding, encode
from ..learn import EuclideanSubGoal, MlcsSubGoal, PTSSubGoal, SubGoal, TimeWarpSubGoal, calibrate_scales
from ..sequences import select_reference, similarity_pts
from ..spec import SensorSpec


def situp_specs() -> list[SensorSpec]:
    """Paper Table I (sit-up, simulation column) as specs whose channels are simulator names
    (:func:`pts.presets.table_i`); RSST options other than n_r, n_c at their defaults."""
    from ..presets import table_i

    return list(table_i("situp", "sim"))


@dataclass(frozen=True)
class DemoPhase:
    """The demonstrations and what the reproduction phase takes from them.

    Attributes:
        specs: the Table I specs (channels by simulator name).
        channels: the spec channels, in spec order (the ED/TW sub-goal channels too).
        demos: each demonstration's spec channels, float64 (N_j, 11), sensor units, 200 Hz.
        encodings: each demonstration's PTS.
        reference: i^r of eq. (1) (another variant: that variant's rule); lcs_scores: the
            per-demo scores of the rule (eq. 1: LCS sums), (N_dm,).
        c_e, c_t: the calibrated scales; calibration: the distances behind them.
        seconds: wall time of the simulation and of the encoding.
        variant: the PTS variant of ``encodings``, the reference and g^P (``paper``: the paper's).
    """

    specs: tuple[SensorSpec, ...]
    channels: tuple[str, ...]
    demos: tuple[np.ndarray, ...]
    encodings: tuple[Encoding, ...]
    reference: int
    lcs_scores: np.ndarray
    c_e: float
    c_t: float
    calibration: dict[str, Any]
    seconds: dict[str, float]
    variant: str = "paper"

    @property
    def reference_codes(self) -> np.ndarray:
        """o_r, the reference PTS codes."""
        return self.encodings[self.reference].codes

    @functools.cached_property
    def shared_subgoals(self) -> np.ndarray:
        """The MLCS of the demonstrations' PTSs (their variant's codes), int64 (L,): the sub-goals
        of g^M (:class:`pts.learn.MlcsSubGoal`)."""
        from ..subgoals import mlcs

        return mlcs([e.codes for e in self.encodings]).codes

    def subgoal(self, kind: str) -> SubGoal | None:
        """g of eq. (8) for ``kind`` in {"none", "PTS", "ED", "TW"} (None for "none"), or g^M for
        "MLCS" (beyond the paper: the demonstrations' shared sub-goals reached in order)."""
        ref = self.demos[self.reference]
        if kind == "none":
            return None
        if kind == "MLCS":
            return MlcsSubGoal(self.shared_subgoals, self.specs, variant=self.variant)
        if kind == "ED":
            return EuclideanSubGoal(ref, self.c_e, self.channels)
        if kind == "TW":
            return TimeWarpSubGoal(ref, self.c_t, self.channels)
        if kind == "PTS":
            if self.variant == "paper":
                return PTSSubGoal(self.reference_codes, self.specs)
            return PTSSubGoal(self.encodings[self.reference], self.specs, variant=self.variant)
        raise ValueError(f"reward must be one of none, PTS, ED, TW, MLCS; got {kind!r}")

    def encode(self, motion: np.ndarray) -> Encoding:
        """The PTS of a motion (samples × the spec channels, in spec order) in this phase's variant."""
        return encode(motion, self.specs, channel_names=self.channels, variant=self.variant)

    def similarity(self, enc: Encoding) -> float:
        """The PTS similarity of ``enc`` (an encoding of this phase's variant) to the reference."""
        if self.variant == "paper":
            return float(similarity_pts(self.reference_codes, enc.codes))
        from ..variants import similarity

        return similarity(self.encodings[self.reference], enc, variant=self.variant)

    def summary(self) -> dict[str, Any]:
        """JSON-ready description (no raw samples); ``variant`` only when it is not ``paper``."""
        return ({} if self.variant == "paper" else {"variant": self.variant}) | {
            "n_demos": len(self.demos),
            "reference": self.reference,
            "lcs_scores": self.lcs_scores.tolist(),
            "samples": [int(d.shape[0]) for d in self.demos],
            "pts": [e.string for e in self.encodings],
            "pts_lengths": [len(e) for e in self.encodings],
            "c_e": self.c_e,
            "c_t": self.c_t,
            "calibration": {k: [float(v) for v in vs] for k, vs in self.calibration.items()},
            "specs": [{"symbol": s.symbol, "channel": s.channel, "name": s.name, "n_r": s.n_r, "n_c": s.n_c}
                      for s in self.specs],
            "seconds": self.seconds,
        }


def demonstration_phase(
    n_demos: int, seed: int, *, c_e: float | None = None, c_t: float | None = None, variant: str = "paper"
) -> DemoPhase:
    """Run N_dm TS sit-ups (``pts.sim.demonstrate``), encode them, select the reference (eq. 1).

    Args:
        c_e, c_t: override the calibrated scales of g^E, g^T.
        variant: the PTS variant (:mod:`pts.variants`) of the encodings, the reference rule and g^P.

    Raises:
        RuntimeError: if a demonstration did not sit the robot up.
    """
    from .. import sim  # the simulator is imported only by the experiments that need it

    specs = tuple(situp_specs())
    channels = tuple(str(s.channel) for s in specs)
    t0 = time.perf_counter()
    recs = sim.demonstrate("situp", n=n_demos, seed=seed)
    t_sim = time.perf_counter() - t0
    failed = [i for i, r in enumerate(recs) if not r.success]
    if failed:
        raise RuntimeError(f"TS demonstrations {failed} did not sit up; the simulator is not ready")
    demos = [r.columns(list(channels)) for r in recs]
    phase = from_recordings(demos, specs, c_e=c_e, c_t=c_t, variant=variant)
    phase.seconds["simulate"] = t_sim
    return phase


def from_recordings(
    demos: Sequence[np.ndarray], specs: Sequence[SensorSpec], *, c_e: float | None = None, c_t: float | None = None,
    variant: str = "paper",
) -> DemoPhase:
    """Representation phase on given demonstrations (each (N_j, len(specs)): the spec channels in
    spec order, sensor units): encode, select the reference by eq. (1) (another ``variant``: by
    its rule, :func:`pts.variants.select_reference`), calibrate c^E, c^T."""
    from ..variants import resolve

    variant = resolve(variant)
    specs = tuple(specs)
    channels = tuple(str(s.channel) for s in specs)
    t0 = time.perf_counter()
    arrays = tuple(np.ascontiguousarray(d, dtype=np.float64) for d in demos)
    for d in arrays:
        if d.ndim != 2 or d.shape[1] != len(specs):
            raise ValueError(f"each demonstration must be (samples, {len(specs)}), got {d.shape}")
    if variant == "paper":
        encodings = tuple(encode(d, specs, channel_names=channels) for d in arrays)
        ref, scores = select_reference([e.codes for e in encodings])
    else:
        from ..variants import select_reference as select_variant

        encodings = tuple(encode(d, specs, channel_names=channels, variant=variant) for d in arrays)
        ref, scores = select_variant(encodings, variant=variant)
    t_enc = time.perf_counter() - t0
    t0 = time.perf_counter()
    if len(arrays) > 1:
        cal = calibrate_scales(list(arrays), ref)
    else:  # one demonstration: nothing to calibrate on
        cal = {"c_e": 1.0, "c_t": 1.0, "ed_distances": [], "tw_distances": []}
    t_cal = time.perf_counter() - t0
    return DemoPhase(
        specs=specs, channels=channels, demos=arrays, encodings=encodings, reference=int(ref),
        lcs_scores=np.asarray(scores), c_e=float(cal["c_e"] if c_e is None else c_e),
        c_t=float(cal["c_t"] if c_t is None else c_t),
        calibration={"ed_distances": cal["ed_distances"], "tw_distances": cal["tw_distances"]},
        seconds={"simulate": 0.0, "encode": t_enc, "calibrate": t_cal}, variant=variant,
    )
