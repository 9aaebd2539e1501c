"""Tables (CSV + Markdown) and the report section of the roll-and-rise analysis."""

from __future__ import annotations

import csv
import re
from pathlib import Path
from typing import Any

from .analysis import MEASURES, PAPER_FIG_12C
from ..store import write_json

#: Markers of the RAR section inside the sit-up experiment's report.md.
BEGIN, END = "<!-- rar: begin -->", "<!-- rar: end -->"


def _f(v: Any, nd: int = 2) -> str:
    return "-" if v is None else f"{v:.{nd}f}"


def _rng(x: list[float]) -> str:
    return f"{min(x):.3f}–{max(x):.3f}" if x else "-"


def fig12c_markdown(f: dict[str, Any]) -> str:
    """Fig. 12(c) as a table: per measure the TS boundary, each group's range and share inside."""
    groups = [g for g in f["groups"] if g != "TS"]
    head = ("| measure | TS boundary | TS range | " + " | ".join(f"{g} range | {g} inside" for g in groups)
            + " | paper: RAR |\n|---|---|---|" + "---|---|" * len(groups) + "---|\n")
    rows = []
    for m in MEASURES:
        p = PAPER_FIG_12C[m]
        paper = "inside" if p["rar_inside"] else "outside"
        if "rar_min" in p:
            paper += f" (min {p['rar_min']}, boundary {p['boundary']})"
        if "rar_approx" in p:
            paper += f" (≈ {p['rar_approx']:.0f})"
        cells = [f"{_rng(f['groups'][g][m])} | {100 * f['inside'][g][m]:.0f} %" for g in groups]
        rows.append(f"| {m} | {f['boundary'][m]:.3f} | {_rng(f['groups']['TS'][m])} | " + " | ".join(cells)
                    + f" | {paper} |\n")
    return head + "".join(rows)


def table_iv_markdown(t4: dict[str, Any]) -> str:
    """Table IV (sit-up TS/SS and RAR columns), ours next to the paper's."""
    head = ("| motion | n | mean PTS length | (paper) | variance | std | (paper \"variance\") |\n"
            "|---|---|---|---|---|---|---|\n")
    return head + "".join(
        f"| {k} | {v['n']} | {_f(v['mean'])} | {_f(v['paper_mean'])} | {_f(v['var'])} | {_f(v['std'])} "
        f"| {_f(v['paper_variance'])} |\n"
        for k, v in t4.items()
    )


def random_markdown(random: dict[str, dict[str, Any]]) -> str:
    """Mean (sd) PTS similarity of random strings to the reference, one row per length."""
    names = list(random)
    first = random[names[0]]
    head = ("| length | " + " | ".join(f"{n}: mean (sd)" for n in names) + " |\n|---|"
            + "---|" * len(names) + "\n")
    rows = []
    for i, L in enumerate(first["lengths"]):
        rows.append(f"| {L} | " + " | ".join(f"{random[n]['mean'][i]:.3f} ({random[n]['std'][i]:.3f})" for n in names)
                    + " |\n")
    return head + "".join(rows)


def length_matched_markdown(matched: list[dict[str, Any]]) -> str:
    """Each motion's PTS similarity next to random strings of its own length."""
    head = ("| motion | length | PTS similarity | random, same length: uniform | random, same length: motion's "
            "symbol mix |\n|---|---|---|---|---|\n")
    return head + "".join(
        f"| {r['group']} {r['index']} | {r['length']} | {r['pts']:.3f} | {r['random_uniform']:.3f} "
        f"| {r['random_mix']:.3f} |\n" for r in matched
    )


def write_tables(out: Path, f: dict[str, Any], t4: dict[str, Any], random: dict[str, dict[str, Any]]) -> None:
    """rar_fig12c.csv/.md, rar_table_iv.csv/.md, rar_random.csv/.md in ``out``."""
    with (out / "rar_fig12c.csv").open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["measure", "motion", "index", "similarity", "pts_length"])
        for name, g in f["groups"].items():
            for m in MEASURES:
                w.writerows([m, name, i, v, int(L)] for i, (v, L) in enumerate(zip(g[m], g["length"])))
    (out / "rar_fig12c.md").write_text(fig12c_markdown(f))
    with (out / "rar_table_iv.csv").open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["motion", "n", "mean", "var", "std", "paper_mean", "paper_variance"])
        for k, v in t4.items():
            w.writerow([k, v["n"], v["mean"], v["var"], v["std"], v["paper_mean"], v["paper_variance"]])
    (out / "rar_table_iv.md").write_text(table_iv_markdown(t4))
    with (out / "rar_random.csv").open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["symbols", "length", "mean", "std", "min", "max", "per_length"])
        for name, r in random.items():
            for i, L in enumerate(r["lengths"]):
                w.writerow([name, L, r["mean"][i], r["std"][i], r["min"][i], r["max"][i], r["per_length"]])
    (out / "rar_random.md").write_text(random_markdown(random) if random else RANDOM_NOT_RUN + "\n")


def section(results: dict[str, Any], figures: list[str]) -> str:
    """The RAR section (Markdown) of the report."""
    f, t4, rnd = results["fig12c"], results["table_iv"], results["random"]
    rar = results["trials"]
    lines = [
        "## Roll-and-rise (paper Sec. IV-3, Fig. 12c, Table IV)", "",
        _variant_line(results) + f"{rar['n']} scripted RAR trials (seed {results['params']['seed']}), "
        f"{rar['successful']} ended sitting "
        f"(final lean {_rng(rar['lean_deg'])} deg; sitting is −20 … +30). Compared with the TS sit-up reference "
        f"(|o_r| = {f['reference_length']} symbols) together with {len(f['groups']['TS']['PTS'])} TS demonstrations and "
        f"{len(f['groups'].get('SS', {}).get('PTS', []))} SS {{a1, a1}} sit-ups.", "",
        "### Fig. 12(c): similarity to the TS sit-up reference", "", fig12c_markdown(f),
        "### Table IV: PTS lengths", "", table_iv_markdown(t4),
    ]
    if not rnd:
        lines += [RANDOM_NOT_RUN, ""]
    else:
        lines += _random_section(results, rnd)
    lines += results.get("notes", [])
    if figures:
        lines += [""] + [f"![{x}]({x})" for x in figures]
    return "\n".join(lines) + "\n"


RANDOM_NOT_RUN = ("The random-string test (the paper's explanation of RAR's high g^P = |LCS(o_r, o_c)| / |o_r|) "
                  "measures eq. (11), the `paper` variant's similarity; it is not run under another variant.")


def _variant_line(results: dict[str, Any]) -> str:
    v = results.get("variant", "paper")
    return "" if v == "paper" else (f"PTS variant `{v}` (pts.variants): the reference, the PTS similarities and "
                                    "the PTS lengths are that variant's. ")


def _random_section(results: dict[str, Any], rnd: dict[str, Any]) -> list[str]:
    lines = [
        "### The paper's explanation: random transition strings of growing length", "",
        f"Mean PTS similarity (eq. 11) to the reference of {rnd[next(iter(rnd))]['per_length']} random strings per "
        "length (uniform: each transition at any of the 11 Table I sensors; RAR mix: sensors drawn with the RAR "
        "trials' symbol frequencies).", "", random_markdown(rnd),
        "Each motion next to random strings of its own length:", "", length_matched_markdown(results["length_matched"]),
    ]
    pm = results.get("paper_length_model")
    if pm:
        lines += ["The paper's lengths under a length-only model (random reference of "
                  f"{pm['n_ref']} symbols ≈ Table IV's TS mean, random motions; mean g^P):", "",
                  "| motion length | " + " | ".join(str(x) for x in pm["lengths"]) + " |",
                  "|---|" + "---|" * len(pm["lengths"]),
                  "| g^P | " + " | ".join(f"{v:.3f}" for v in pm["mean"]) + " |", ""]
    return lines


def write_report(out: Path, results: dict[str, Any], figures: list[str]) -> None:
    """``rar_results.json``, ``rar.md``; the same section replaces (or is appended to) report.md's RAR
    section when the sit-up experiment's report.md is in ``out``."""
    write_json(out / "rar_results.json", results)
    text = section(results, figures)
    (out / "rar.md").write_text("# " + text.lstrip("#").lstrip() if text.startswith("## ") else text)
    rep = out / "report.md"
    if rep.exists():
        old = rep.read_text()
        block = f"{BEGIN}\n{text}{END}\n"
        pat = re.compile(re.escape(BEGIN) + r".*?" + re.escape(END) + r"\n?", re.S)
        rep.write_text(pat.sub(lambda _m: block, old) if pat.search(old) else old.rstrip("\n") + "\n\n" + block)
