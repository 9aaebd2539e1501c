"""Tables (CSV + Markdown), ``results.json`` and ``report.md`` of the sit-up experiment."""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any

from . import paper
from .store import write_json


def _f(v: Any, nd: int = 1) -> str:
    return "-" if v is None else (f"{v:.{nd}f}" if isinstance(v, float) else str(v))


def _range(x: list[int]) -> str:
    return f"{min(x)}–{max(x)}" if x else "no"


def _bound(x: list[int], n_ref: int) -> str:
    return f"{max(x) / n_ref:.2f}" if x else "-"


def table_iii_markdown(rows: list[dict[str, Any]]) -> str:
    """Table III, ours next to the paper's."""
    head = ("| sub-goal reward | runs | avg speed | (paper) | avg speed, converged runs | successful runs | (paper) "
            "| under 14 episodes | (paper) | same-seed run vs none: faster/same/slower |\n"
            "|---|---|---|---|---|---|---|---|---|---|\n")
    body = "".join(
        f"| {r['label']} | {r['runs']} | {_f(r['avg_speed'])} | {_p(r['paper_avg_speed'])} | {_f(r['avg_speed_converged'])} "
        f"| {r['successful']} | {_p(r['paper_successful'])} | {r['under_14']} | {_p(r['paper_under_14'])} | {_paired(r)} |\n"
        for r in rows
    )
    return head + body


def _p(v: object) -> str:
    """A paper column's cell: ``-`` where the paper has no number (the fine sit-up, MLCS)."""
    return "-" if v is None else str(v)


def _paired(row: dict[str, Any]) -> str:
    v = row.get("vs_none")
    return "-" if v is None else f"{v['faster']}/{v['same']}/{v['slower']}"


def table_iv_markdown(t4: dict[str, Any]) -> str:
    """Table IV (sit-up columns), ours next to the paper's."""
    head = "| sit-up | n | mean PTS length | (paper) | variance | std | (paper \"variance\") |\n|---|---|---|---|---|---|---|\n"
    return head + "".join(
        f"| {k} | {v['n']} | {_f(v['mean'], 2)} | {v['paper_mean']} | {_f(v['var'], 2)} | {_f(v['std'], 2)} | {v['paper_variance']} |\n"
        for k, v in t4.items()
    )


def fig12a_markdown(rob: dict[str, Any]) -> str:
    """Fig. 12(a)'s boundaries and the fraction of SS sit-ups inside them."""
    head = ("| measure | TS boundary | TS range | SS range | SS inside boundary | paper: SS inside |\n"
            "|---|---|---|---|---|---|\n")
    rows = []
    for m, d in rob["measures"].items():
        ss = d["ss"]
        ss_rng = f"{min(ss):.3f}–{max(ss):.3f}" if ss else "-"
        inside = "-" if d["ss_inside"] is None else f"{100 * d['ss_inside']:.0f} %"
        rows.append(f"| {m} | {d['boundary']:.3f} | {min(d['ts']):.3f}–{max(d['ts']):.3f} | {ss_rng} | {inside} "
                    f"| {'yes' if d['paper_ss_inside'] else 'no'} |\n")
    return head + "".join(rows)


def shaping_markdown(usage: dict[str, Any]) -> str:
    """How many transitions had a non-zero sub-goal term f, and where."""
    head = ("| sub-goal reward | transitions | f ≠ 0 | of which on the last transition of a success "
            "| mean f there | Σ f before the last transition: episodes that succeed | that fail |\n"
            "|---|---|---|---|---|---|---|\n")
    return head + "".join(
        f"| {paper.LABELS.get(k, k)} | {u['transitions']} | {u['nonzero_f']} | {u['nonzero_f_on_final_success']} "
        f"| {_f(u['mean_f_on_final_success'], 3)} | {_f(u.get('mean_early_f_success'), 3)} "
        f"| {_f(u.get('mean_early_f_failure'), 3)} |\n"
        for k, u in usage.items() if k != "none"
    )


def shaping_note(usage: dict[str, Any]) -> str:
    """One sentence on what the sub-goal terms could do, read off :func:`shaping_markdown`'s numbers."""
    used = [u for k, u in usage.items() if k != "none" and u["nonzero_f"]]
    if not used:
        return "No sub-goal term was ever non-zero."
    if all(u["nonzero_f"] == u["nonzero_f_on_final_success"] for u in used):
        return ("Every non-zero sub-goal term fell on the last transition of a successful episode (eq. 7 gives 0 out "
                "of the start state, eq. 6 gives −1 without f on a failure): the sub-goal rewards could only rescale "
                "the value of a success already found, never guide a decision before the first success.")
    return "Sub-goal terms also entered intermediate or failed transitions."


def write_table_iv_csv(path: Path, t4: dict[str, Any]) -> None:
    """Table IV (one row per motion kind: n, mean, var, std and the paper's numbers) as CSV."""
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["motion", "n", "mean", "var", "std", "paper_mean", "paper_variance"])
        for k, v in t4.items():
            w.writerow([k, v["n"], v["mean"], v["var"], v["std"], v["paper_mean"], v["paper_variance"]])


def write_speed_table_csv(path: Path, rows: list[dict[str, Any]]) -> None:
    """A learning-speed table (Table III, III(b)) as CSV, the paired comparison as three columns."""
    flat = [{k: v for k, v in r.items() if k != "vs_none"}
            | {f"vs_none_{k}": (r["vs_none"] or {}).get(k) for k in ("faster", "same", "slower")} for r in rows]
    with path.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(flat[0]) if flat else ["reward"])
        w.writeheader()
        w.writerows(flat)


def _timing_cell(key: str, value: float) -> str:
    """A timing value as the report shows it: counts whole, small times to 3 significant digits."""
    if key.startswith("episodes"):
        return f"{int(value):,}"
    return f"{value:.3g}" if abs(value) < 10 else f"{value:.1f}"


def report_tail(results: dict[str, Any], figures: list[str]) -> list[str]:
    """The closing sections every experiment report shares: time, reference PTS, figures."""
    d = results["demonstrations"]
    ref = d["reference"]
    lines = ["", "## Time", "", "| part (… _s: seconds) | value |", "|---|---|"]
    lines += [f"| {k} | {_timing_cell(k, v)} |" for k, v in results["timing"].items()]
    lines += ["", "## Reference PTS", "", f"`{d['pts'][ref]}` ({d['pts_lengths'][ref]} symbols); "
              f"c^E = {d['c_e']:.3g}, c^T = {d['c_t']:.3g} (1 / median distance of the other demonstrations).", ""]
    if figures:
        lines += ["## Figures", ""] + [f"![{f}]({f})" for f in figures]
    else:
        lines += ["Figures skipped: matplotlib is not installed (`pip install matplotlib`)."]
    return lines


def write_tables(out: Path, rows: list[dict[str, Any]], t4: dict[str, Any], rob: dict[str, Any]) -> None:
    """table_iii.csv/.md, table_iv.csv/.md, fig12a.csv/.md in ``out``."""
    write_speed_table_csv(out / "table_iii.csv", rows)
    (out / "table_iii.md").write_text(table_iii_markdown(rows))
    write_table_iv_csv(out / "table_iv.csv", t4)
    (out / "table_iv.md").write_text(table_iv_markdown(t4))
    with (out / "fig12a.csv").open("w", newline="") as fh:
        w3 = csv.writer(fh)
        w3.writerow(["measure", "motion", "similarity"])
        for m, d in rob["measures"].items():
            w3.writerows([m, "TS", v] for v in d["ts"])
            w3.writerows([m, "SS", v] for v in d["ss"])
    (out / "fig12a.md").write_text(fig12a_markdown(rob))


def disagreements(rows: list[dict[str, Any]], rob: dict[str, Any], t4: dict[str, Any]) -> list[str]:
    """Plain statements of where the measured results differ from the paper's claims."""
    notes = []
    by = {r["reward"]: r for r in rows if r["reward"] in paper.TABLE_III and r["paper_avg_speed"] is not None}
    order = sorted(by, key=lambda k: by[k]["avg_speed"])
    paper_order = sorted(by, key=lambda k: paper.TABLE_III[k][0])
    if order != paper_order:
        notes.append(f"Ranking by average speed (fastest first): measured {order}, paper {paper_order}.")
    if "PTS" in by and "none" in by and by["PTS"]["avg_speed"] >= by["none"]["avg_speed"]:
        notes.append(f"PTS sub-goals did not speed learning up: {by['PTS']['avg_speed']:.1f} episodes vs "
                     f"{by['none']['avg_speed']:.1f} without sub-goals (paper: 14.3 vs 18.0).")
    for m, d in rob["measures"].items():
        if d["ss_inside"] is None:
            continue
        claim = d["paper_ss_inside"]
        if claim and d["ss_inside"] < 1.0:
            notes.append(f"{m}: only {100 * d['ss_inside']:.0f} % of SS sit-ups lie inside the TS boundary "
                         f"({d['boundary']:.3f}); the paper has all of them inside.")
        if not claim and d["ss_inside"] > 0.0:
            notes.append(f"{m}: {100 * d['ss_inside']:.0f} % of SS sit-ups lie inside the TS boundary "
                         f"({d['boundary']:.3f}); the paper has them outside.")
    ts, ss = t4["TS"], t4["SS"]
    if ts["mean"] is not None and ss["mean"] is not None and ss["mean"] >= ts["mean"]:
        notes.append(f"SS PTS are not shorter than TS PTS ({ss['mean']:.1f} vs {ts['mean']:.1f}; paper 29.0 vs 35.4).")
    return notes


def subgoals_markdown(res: dict[str, Any]) -> str:
    """The sub-goal (MLCS) section; see :mod:`pts.experiments.subgoal_section`."""
    from .subgoal_section import subgoals_markdown as md

    return md(res)


def variant_line(results: dict[str, Any]) -> str:
    """The report's statement of the PTS variant its PTS numbers use (:mod:`pts.variants`)."""
    v = results.get("variant", "paper")
    if v == "paper":
        return ("PTS variant: `paper` (the paper's PTS: Table I RSST peaks, reference by eq. (1), "
                "g^P = |LCS(o_r, o_c)| / |o_r|).")
    return (f"PTS variant: `{v}` (pts.variants): the PTS of every motion, the reference rule, g^P of the PTS "
            f"learning runs, Fig. 12's PTS similarities and Table IV's lengths are the `{v}` variant's; ED and TW "
            "are measured on the reference it selects.")


def pts_bound_note(variant: str, ss_lengths: list[int], n_ref: int) -> str:
    """Under ``paper``, the bound |o_c| / |o_r| on g^P; under ``robust``, the symmetric form's bound."""
    if variant == "paper":
        return (f"g^P = |LCS(o_r, o_c)| / |o_r| is at most |o_c| / |o_r|: with |o_r| = {n_ref} and SS "
                f"PTS of {_range(ss_lengths)} symbols, an SS sit-up can score at most {_bound(ss_lengths, n_ref)}.")
    return (f"g^P = 2·|LCS_τ(o_r, o_c)| / (|o_r| + |o_c|) is at most 2·min(|o_r|, |o_c|) / (|o_r| + |o_c|): "
            f"|o_r| = {n_ref}, SS PTS of {_range(ss_lengths)} symbols.")


def statistics_markdown(stats: dict[str, dict[str, Any]]) -> str:
    """The statistics of :func:`pts.experiments.statistics.reward_statistics` as a Markdown table."""
    lines = ["| reward | runs | mean | median | 95 % CI median | success | fast | Δmedian vs none | Wilcoxon p |",
             "|---|---|---|---|---|---|---|---|---|"]
    for reward, st in stats.items():
        lo, hi = st["ci95_median"]
        dm, p = st.get("median_paired_diff_vs_none"), st.get("wilcoxon_p_vs_none")
        lines.append(f"| {reward} | {st['n']} | {st['mean']:.1f} | {st['median']:.1f} | [{lo:.1f}, {hi:.1f}] | "
                     f"{st['success_rate']:.2f} | {st['fraction_under']:.2f} | "
                     f"{'-' if dm is None else f'{dm:+.1f}'} | {'-' if p is None else f'{p:.3g}'} |")
    return "\n".join(lines) + "\n"


def write_report(out: Path, results: dict[str, Any], figures: list[str]) -> None:
    """``results.json`` and ``report.md`` (tables, figures, disagreements with the paper)."""
    write_json(out / "results.json", results)
    rows, rob, t4 = results["table_iii"], results["fig12a"], results["table_iv"]
    d = results["demonstrations"]
    lines = [
        "# Sit-up experiment (paper Sec. III-A1, III-B1)", "",
        f"pts {results['version']}, seed {results['params']['seed']}, {results['params']['runs']} runs per reward, "
        f"{d['n_demos']} TS demonstrations, reference i^r = {d['reference']}. "
        f"Wall time {results['timing']['wall_s']:.1f} s.", "",
        "The simulated robot is not the paper's: numbers are measured here, not copied.", "",
        variant_line(results), "",
        "## Table III: learning the SS sit-up", "", table_iii_markdown(rows),
        "avg speed counts a failed run as the episode limit; the paper does not say how it counted them.", "",
        "## Statistics: episodes to convergence", "", statistics_markdown(results["statistics"]),
        "Median with a percentile bootstrap 95 % CI (10,000 resamples); success rate; fraction of runs "
        "converged within the fast limit; paired with none by seed: the median of (reward − none) "
        "and the two-sided Wilcoxon signed-rank p.", "",
        "## Fig. 12(a): similarity to the reference, TS boundary", "", fig12a_markdown(rob),
        f"{rob['n_ts']} TS demonstrations (reference excluded), {rob['n_ss']} distinct SS sit-ups (the successful "
        "streaks that ended the converged runs).", "",
        pts_bound_note(results.get("variant", "paper"), rob["ss_lengths"], d["pts_lengths"][d["reference"]]), "",
        "## Table IV: PTS lengths", "", table_iv_markdown(t4), "",
        "## Where the results disagree with the paper", "",
    ]
    notes = disagreements(rows, rob, t4)
    lines += [f"- {n}" for n in notes] or ["- Nowhere measured here."]
    lines += ["", "## Where the sub-goal rewards entered", "", shaping_markdown(results["shaping_usage"]),
              shaping_note(results["shaping_usage"]), ""]
    if "subgoals" in results:
        lines += ["", subgoals_markdown(results["subgoals"])]
    lines += report_tail(results, figures)
    (out / "report.md").write_text("\n".join(lines) + "\n")
