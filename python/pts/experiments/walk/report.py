"""Tables (CSV + Markdown), ``results.json`` and ``report.md`` of the walk experiment."""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any

from . import paper as walk_paper
from ..report import statistics_markdown, report_tail, variant_line, write_speed_table_csv, write_table_iv_csv
from ..store import write_json


def _f(v: Any, nd: int = 1) -> str:
    return "-" if v is None else (f"{v:.{nd}f}" if isinstance(v, float) else str(v))


def _pct(v: float | None) -> str:
    return "-" if v is None else f"{100 * v:.0f} %"


def _yes(v: object) -> str:
    return "-" if v is None else ("inside" if v else "outside")


def table_iii_walk_markdown(rows: list[dict[str, Any]]) -> str:
    """Table III(b), ours next to the paper's (the paper ran none and PTS only)."""
    head = ("| sub-goal reward | runs | avg speed | avg speed, converged runs | (paper) | median | successful runs | "
            "(paper) | within 200 episodes | (paper) | same-seed run vs none: faster/same/slower |\n"
            "|---|---|---|---|---|---|---|---|---|---|---|\n")
    body = ""
    for r in rows:
        v = r.get("vs_none")
        paired = "-" if v is None else f"{v['faster']}/{v['same']}/{v['slower']}"
        body += (f"| {r['label']} | {r['runs']} | {_f(r['avg_speed'])} | {_f(r['avg_speed_converged'])} "
                 f"| {_f(r['paper_avg_speed'], 0)} | {_f(r['median_speed'])} | {r['successful']} | {_f(r['paper_successful'])} "
                 f"| {r['within_200']} | {_f(r['paper_within_200'])} | {paired} |\n")
    return head + body


def fig12b_markdown(rob: dict[str, Any]) -> str:
    """Fig. 12(b): per measure the TS boundary and each group's range and share inside it."""
    head = ("| measure | TS boundary | (paper) | group | n | range | inside boundary | paper |\n"
            "|---|---|---|---|---|---|---|---|\n")
    rows = []
    for m, d in rob["measures"].items():
        for g, label in walk_paper.GROUPS.items():
            v = d["values"][g]
            rng = f"{min(v):.3f}–{max(v):.3f}" if v else "-"
            rows.append(f"| {m} | {d['boundary']:.3f} | {_f(d['paper_boundary'], 2)} | {label} | {len(v)} | {rng} "
                        f"| {_pct(d['inside'][g])} | {_yes(d['paper_inside'][g])} |\n")
    return head + "".join(rows)


def table_iv_walk_markdown(t4: dict[str, Any]) -> str:
    """Table IV (walk columns), ours next to the paper's."""
    head = "| walk | n | mean PTS length | (paper) | variance | std | (paper \"variance\") |\n|---|---|---|---|---|---|---|\n"
    return head + "".join(
        f"| {k} | {v['n']} | {_f(v['mean'], 2)} | {v['paper_mean']} | {_f(v['var'], 2)} | {_f(v['std'], 2)} "
        f"| {v['paper_variance']} |\n" for k, v in t4.items()
    )


def disagreements(rows: list[dict[str, Any]], rob: dict[str, Any], t4: dict[str, Any]) -> list[str]:
    """Plain statements of where the measured walk results differ from the paper's claims."""
    notes = []
    by = {r["reward"]: r for r in rows}
    if "PTS" in by and "none" in by:
        p, n = by["PTS"], by["none"]
        if p["avg_speed"] >= n["avg_speed"]:
            notes.append(f"PTS sub-goals did not speed learning up: {p['avg_speed']:.1f} episodes on average vs "
                         f"{n['avg_speed']:.1f} without (paper: 390 vs 477).")
        if p["within_200"] <= n["within_200"]:
            notes.append(f"Runs converged within 200 episodes: PTS {p['within_200']} vs none {n['within_200']} "
                         "(paper: 4 vs 1).")
    for m, d in rob["measures"].items():
        for g, claim in d["paper_inside"].items():
            got = d["inside"][g]
            if claim is None or got is None:
                continue
            if claim and got < 1.0:
                notes.append(f"{m}: {_pct(got)} of '{walk_paper.GROUPS[g]}' lie inside the TS boundary "
                             f"({d['boundary']:.3f}); the paper has them inside.")
            if not claim and got > 0.0:
                notes.append(f"{m}: {_pct(got)} of '{walk_paper.GROUPS[g]}' lie inside the TS boundary "
                             f"({d['boundary']:.3f}); the paper has them outside.")
    ts, ss = t4["TS"], t4["SS"]
    if ts["mean"] is not None and ss["mean"] is not None and ss["mean"] > ts["mean"]:
        notes.append(f"SS walks have longer PTS than TS walks ({ss['mean']:.1f} vs {ts['mean']:.1f}; paper 49.0 vs 50.7).")
    return notes


def write_tables(out: Path, rows: list[dict[str, Any]], t4: dict[str, Any], rob: dict[str, Any]) -> None:
    """table_iii_walk.csv/.md, table_iv_walk.csv/.md, fig12b.csv/.md in ``out``."""
    write_speed_table_csv(out / "table_iii_walk.csv", rows)
    (out / "table_iii_walk.md").write_text(table_iii_walk_markdown(rows))
    write_table_iv_csv(out / "table_iv_walk.csv", t4)
    (out / "table_iv_walk.md").write_text(table_iv_walk_markdown(t4))
    with (out / "fig12b.csv").open("w", newline="") as fh:
        w3 = csv.writer(fh)
        w3.writerow(["measure", "group", "similarity"])
        for m, d in rob["measures"].items():
            for g, vals in d["values"].items():
                w3.writerows([m, g, v] for v in vals)
    (out / "fig12b.md").write_text(fig12b_markdown(rob))


def write_report(out: Path, results: dict[str, Any], figures: list[str]) -> None:
    """``results.json`` and ``report.md`` (tables, figures, disagreements with the paper)."""
    write_json(out / "results.json", results)
    rows, rob, t4 = results["table_iii_walk"], results["fig12b"], results["table_iv_walk"]
    d, p = results["demonstrations"], results["params"]
    nw = results["noisy_walks"]
    ref_len = d["pts_lengths"][d["reference"]]
    lines = [
        "# Walk experiment (paper Sec. III-A2, III-B2)", "",
        f"pts {results['version']}, seed {p['seed']}, {p['runs']} runs per reward (limit {p['run']['max_episodes']} "
        f"episodes, {p['run']['n_consecutive']} successes in a row converge), {d['n_demos']} TS walks with good support "
        f"(reference i^r = {d['reference']}), {d['n_bad']} with bad support. Wall time {results['timing']['wall_s']:.1f} s.", "",
        "The simulated robot is not the paper's: numbers are measured here, not copied.", "",
        variant_line(results), "",
        "## Table III(b): learning the SS walk", "", table_iii_walk_markdown(rows),
        "avg speed counts a failed run as the episode limit; the paper's 390 / 477 are most likely averages over "
        "the converged runs. The paper ran no ED or TW walk learning.", "",
        "## Statistics: episodes to convergence", "", statistics_markdown(results["statistics"]),
        "Median with a percentile bootstrap 95 % CI; paired with none by seed: the median of "
        "(reward − none) and the two-sided Wilcoxon signed-rank p.", "",
        "## Fig. 12(b): similarity to the reference TS walk", "", fig12b_markdown(rob),
        f"SS walks: the learned sequence {nw['actions']} with N(0, {p['noise_sigma_deg']}°) added to every commanded "
        f"joint angle; {nw['tries']} walks simulated for {nw['n_success']} successes and {nw['n_failure']} failures.", "",
        (f"g^P is at most |o_c| / |o_r| with |o_r| = {ref_len}." if results.get("variant", "paper") == "paper" else
         f"g^P = 2·|LCS_τ(o_r, o_c)| / (|o_r| + |o_c|), |o_r| = {ref_len}."), "",
        "## Table IV: PTS lengths (walk columns)", "", table_iv_walk_markdown(t4), "",
        "## Where the results disagree with the paper", "",
    ]
    notes = disagreements(rows, rob, t4)
    lines += [f"- {n}" for n in notes] or ["- Nowhere measured here."]
    lines += report_tail(results, figures)
    (out / "report.md").write_text("\n".join(lines) + "\n")
