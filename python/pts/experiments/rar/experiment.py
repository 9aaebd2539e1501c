"""The roll-and-rise analysis of the paper (Sec. IV-3, Fig. 12c, Table IV), end to end.

TS sit-up demonstrations (the sit-up experiment's demonstration phase, same seed, same
reference), ``n_ss`` SS {a1, a1} sit-ups, ``n_trials`` scripted RAR trials; their ED / TW / PTS
similarity to the reference, their PTS lengths, and the similarity of random transition
strings of growing length to the reference (the paper's explanation of RAR's high PTS
similarity). Written to ``out`` (rar.md, rar_*.csv/.md, figures, rar_results.json; a section
of report.md when the sit-up report is there).
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ... import __version__
from ...encoding import encode
from .. import figures
from . import analysis as rar_analysis
from . import figures as rar_figures
from . import report as rar_report
from ..demonstration import DemoPhase, demonstration_phase

#: PTS lengths of the random strings (symbols).
RANDOM_LENGTHS: tuple[int, ...] = (0, 5, 10, 15, 20, 25, 30, 35, 40, 45, 50, 60, 80, 100, 150, 200, 300)


@dataclass(frozen=True)
class RarParams:
    """Parameters of the analysis (all go into rar_results.json)."""

    n_trials: int = 6          # the paper's six RAR trials
    seed: int = 0
    n_demos: int = 10          # TS sit-ups for the reference (eq. 1)
    n_ss: int = 10             # SS {a1, a1} sit-ups, for the SS rows
    random_lengths: tuple[int, ...] = RANDOM_LENGTHS
    random_per_length: int = 200
    variant: str = "paper"     # the PTS variant (pts.variants): encodings, reference rule, Fig. 12c, Table IV

    def __post_init__(self) -> None:
        from ...variants import resolve

        object.__setattr__(self, "variant", resolve(self.variant))

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready parameters; ``variant`` only when it is not ``paper``."""
        from ..situp.experiment import variant_dict

        return variant_dict(asdict(self) | {"random_lengths": list(self.random_lengths)})

    @classmethod
    def quick(cls, seed: int = 0) -> RarParams:
        """The smoke version: 3 demonstrations, 2 SS, 2 RAR trials, 50 random strings per length."""
        return cls(n_trials=2, seed=seed, n_demos=3, n_ss=2, random_per_length=50)


def _print(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def ss_situps(n: int, seed: int, channels: tuple[str, ...]) -> list[np.ndarray]:
    """``n`` SS {a1, a1} sit-ups (Table I channels, (241, 11) each); episode i from child i of
    ``SeedSequence([seed, 1])`` (a stream apart from the demonstrations' and the RAR trials')."""
    from ...sim.tasks.situp.situp import SitUpTask, run_episode

    task = SitUpTask()
    out = []
    for child in np.random.SeedSequence([seed, 1]).spawn(n):
        rec = run_episode(task, (1, 1), np.random.default_rng(child))
        if not rec.success:
            raise RuntimeError("an SS {a1, a1} sit-up failed; the simulator is not ready")
        out.append(rec.columns(list(channels)))
    return out


def _codes(demo: DemoPhase, motions: list[np.ndarray]) -> list[np.ndarray]:
    return [encode(m, demo.specs, channel_names=demo.channels).codes for m in motions]


def _string(demo: DemoPhase, motion: np.ndarray) -> str:
    if demo.variant == "paper":
        return encode(motion, demo.specs, channel_names=demo.channels).string
    return demo.encode(motion).string


def run_rar(
    out: Path | str, params: RarParams | None = None, *, progress: Callable[[str], None] = _print,
    force: bool = False,
) -> dict[str, Any]:
    """Run the RAR analysis into ``out``; returns the dict written to rar_results.json.

    ``out`` may hold RAR results of other parameters only with ``force`` (else
    :class:`~pts.experiments.folder.ParamsMismatch`); they are replaced.
    """
    from ..folder import claim, locked

    p = params or RarParams()
    out = Path(out)
    with locked(out):
        claim(out, "rar", p.to_dict(), force=force)
        return _run(out, p, progress)


def _run(out: Path, p: RarParams, progress: Callable[[str], None]) -> dict[str, Any]:
    from ...sim.tasks.rar.rar import roll_and_rise

    t0 = time.perf_counter()
    progress(f"demonstration phase: {p.n_demos} TS sit-ups ..."
             + ("" if p.variant == "paper" else f" (PTS variant {p.variant})"))
    demo = demonstration_phase(p.n_demos, p.seed, variant=p.variant)
    progress(f"{p.n_ss} SS sit-ups, {p.n_trials} roll-and-rise trials ...")
    ss = ss_situps(p.n_ss, p.seed, demo.channels)
    recs = roll_and_rise(p.n_trials, p.seed)
    rar = [r.columns(list(demo.channels)) for r in recs]
    t_sim = time.perf_counter() - t0
    f = rar_analysis.fig12c(demo, {"SS": ss, "RAR": rar})
    lengths = {"TS": [len(e) for e in demo.encodings], "SS": [int(x) for x in f["groups"]["SS"]["length"]],
               "RAR": [int(x) for x in f["groups"]["RAR"]["length"]]}
    t4 = rar_analysis.table_iv(lengths)
    if demo.variant == "paper":
        mixes, random, matched, paper_model = _random_strings(demo, f, ss, rar, p)
    else:  # the random-string test is of eq. (11)'s |LCS| / |o_r|, the paper variant's similarity
        mixes, random, matched, paper_model = {}, {}, [], None
    t_an = time.perf_counter() - t0 - t_sim
    figs: list[str] = []
    if figures.available():
        rar_figures.fig12c(f, out / "rar_fig12c.png")
        figs = ["rar_fig12c.png"]
        if random:
            rar_figures.similarity_vs_length(f, random, out / "rar_similarity_vs_length.png")
            figs.append("rar_similarity_vs_length.png")
    else:
        progress("matplotlib is not installed: figures skipped (pip install matplotlib)")
    results: dict[str, Any] = {
        "version": __version__, "variant": p.variant, "params": p.to_dict(),
        "trials": {"n": len(recs), "successful": sum(r.success for r in recs),
                   "lean_deg": [float(r.meta["lean_deg"]) for r in recs],
                   "switch_times": [r.meta["switch_times"] for r in recs],
                   "samples": [len(r) for r in recs],
                   "pts": [_string(demo, m) for m in rar]},
        "reference": {"index": demo.reference, "pts": demo.encodings[demo.reference].string},
        "fig12c": f, "table_iv": t4, "random": random, "length_matched": matched,
        "paper_length_model": paper_model,
        "symbol_mix": {k: v.tolist() for k, v in mixes.items()},
        "timing": {"simulate_s": t_sim, "analysis_s": t_an, "wall_s": time.perf_counter() - t0},
    }
    results["notes"] = notes(results)
    rar_report.write_tables(out, f, t4, random)
    rar_report.write_report(out, results, figs)
    progress(rar_report.fig12c_markdown(f))
    progress(rar_report.table_iv_markdown(t4))
    progress(f"report: {out / 'rar.md'}")
    return results


def _random_strings(
    demo: DemoPhase, f: dict[str, Any], ss: list[np.ndarray], rar: list[np.ndarray], p: RarParams,
) -> tuple[dict[str, np.ndarray], dict[str, Any], list[dict[str, Any]], dict[str, Any]]:
    """The paper's explanation of RAR's PTS similarity, measured (eq. 11): symbol mixes, random
    strings of growing length, each motion next to random strings of its length, a length-only model."""
    n_sym = len(demo.specs)
    ts_codes = [e.codes for j, e in enumerate(demo.encodings) if j != demo.reference]
    mixes = {"TS": rar_analysis.symbol_frequencies(ts_codes, n_sym),
             "SS": rar_analysis.symbol_frequencies(_codes(demo, ss), n_sym),
             "RAR": rar_analysis.symbol_frequencies(_codes(demo, rar), n_sym)}
    ref = demo.reference_codes
    random = {
        "uniform": rar_analysis.random_sequence_similarity(ref, p.random_lengths, n_symbols=n_sym,
                                                           per_length=p.random_per_length, seed=p.seed),
        "RAR mix": rar_analysis.random_sequence_similarity(ref, p.random_lengths, n_symbols=n_sym,
                                                           per_length=p.random_per_length, seed=p.seed + 1,
                                                           weights=mixes["RAR"]),
    }
    matched = rar_analysis.length_matched(f, ref, mixes, n_symbols=n_sym, per_length=p.random_per_length,
                                          seed=p.seed)
    # The paper's lengths under a length-only model: TS reference 35, SS 29, RAR 46 symbols
    paper_model = rar_analysis.length_only_model(35, (29, 35, 46, 60, 80, 100, 120, 150), n_symbols=n_sym,
                                                 seed=p.seed)
    return mixes, random, matched, paper_model


def notes(results: dict[str, Any]) -> list[str]:
    """Plain statements of what the measurements say about the paper's claims."""
    f, t4 = results["fig12c"], results["table_iv"]
    out = ["", "### Against the paper", ""]
    for m in rar_analysis.MEASURES:
        inside = f["inside"]["RAR"][m]
        claim = rar_analysis.PAPER_FIG_12C[m]["rar_inside"]
        verdict = "agrees" if inside == (1.0 if claim else 0.0) else ("differs" if inside == (0.0 if claim else 1.0)
                                                                     else "partly")
        out.append(f"- {m}: {100 * inside:.0f} % of RAR trials inside the TS boundary ({f['boundary'][m]:.3f}); "
                   f"paper: {'inside' if claim else 'outside'} — {verdict}.")
    rar_m, ts_m = t4["RAR"]["mean"], t4["TS"]["mean"]
    if rar_m is not None and ts_m is not None:
        out.append(f"- Table IV: RAR PTS {rar_m:.2f} vs TS {ts_m:.2f} symbols (paper 45.67 vs 35.39): RAR is "
                   f"{'longer' if rar_m > ts_m else 'not longer'}; the reference has {f['reference_length']}.")
    rnd = results["random"].get("uniform", {"mean": []})
    if len(rnd["mean"]) > 1:
        inc = all(b >= a - 0.02 for a, b in zip(rnd["mean"], rnd["mean"][1:]))
        out.append(f"- Random strings: mean similarity {rnd['mean'][0]:.2f} at length {rnd['lengths'][0]} to "
                   f"{rnd['mean'][-1]:.2f} at {rnd['lengths'][-1]} ({'increasing' if inc else 'not monotone'}): "
                   "a longer PTS scores higher by length alone, as the paper argues.")
    rows = [r for r in results["length_matched"] if r["group"] == "RAR"]
    if rows:
        excess = float(np.mean([r["pts"] - r["random_uniform"] for r in rows]))
        out.append(f"- RAR similarity minus that of uniform random strings of the same length: {excess:+.3f} on "
                   "average.")
    return out
