"""report.md, report.html and report.json: the paper's claims, our numbers, verdicts
(docs/reproduce.md). report.html is report.md through python3-markdown (its tables extension).

Every number in the report is read from a reduction's summary.json (the key is printed next to
it, in the table "Numbers and where they come from"); the few that summary.json does not hold
are read, not computed, from one row of the reduction's local_exponent.csv, and the report names
that row. The verdicts follow the rules in VERDICT_RULES (also printed in the report).

This module writes the files (build, and the HTML through python3-markdown); the rules are in
report_rules.py, the numbers and claims in report_numbers.py, the claims of a set in report_set.py
and those across the sets in report_cross.py. Their public names are importable from here too.
"""
from __future__ import annotations

import datetime as _dt
import html
import json
import math
from pathlib import Path

import markdown
import markdown.treeprocessors

from . import atomic
from .data import num
from .report_cross import decidable, t0_ordering, temperature_collapse
from .report_numbers import Claim, exact, fmt, fmt_number
from .report_numbers import Number as Number  # re-exported: these names were defined in this module
from .report_numbers import not_resolved as not_resolved
from .report_rules import *  # noqa: F403  (re-exported: the rules were defined in this module)
from .report_rules import (
    AGREES,
    DISAGREES,
    INCONCLUSIVE,
    PAPER_SLIPS,
    READINGS,
    THREE_D_NOTE,
    verdict_rules,
)
from .report_set import SetReport as SetReport
from .report_set import friction_law
from .report_set import relax_time as relax_time


# ------------------------------------------------------------------------ output --
def cell(text):
    """Table-cell text: no line breaks, no bare pipes."""
    return str(text).replace("\n", " ").replace("|", "\\|")


def _cell(c: Claim):
    return f"{fmt_number(c.measured)}: **{c.verdict}**" if c.measured else f"**{c.verdict}**"


def build(sets, out_dir, figures, title, preset=None, set_figure_dirs=None, not_drawn=None):
    """Writes report.md, report.html and report.json into out_dir; returns the path of report.md.

    sets: [SetReport], the first is the primary set; figures: [(file stem, caption)] present in
    out_dir (PNG and PDF); set_figure_dirs: {set name: relative dir} for the other sets' figures;
    not_drawn: [(file stem, caption, reason)] of the figures that do not apply (vortices in 3D)."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    primary = sets[0]
    dim = primary.d   # 3: the 3D note, verdict rules and report.json key
    order = t0_ordering(sets)
    collapse_T = temperature_collapse(sets)
    now = _dt.datetime.now().strftime("%Y-%m-%d %H:%M")
    md = []
    md.append(f"# {title}\n")
    md.append("Reproduction of Das, Puri & Schwartz, *Clustering and velocity distributions in granular "
              "gases cooling by solid friction* (arXiv:1609.01114), by granmd. Every number below is read "
              "from the summary.json of a `granmd analyze` reduction (see \"Numbers and where they come "
              "from\"); the verdicts follow the rules at the end.\n")
    md.append(f"- generated {now}" + (f", preset `{preset}`" if preset else ""))
    md.append(f"- granmd {primary.value('granmd_version', '?')} (git {primary.value('git_revision', '?')})")
    for s in sets:
        md.append(f"- {s.red.label}: box {fmt(num(s.value('system.box_length')))} R1, lattice "
                  f"{int(num(s.value('system.lattice_M')) or 0)}^{s.d} (box side {fmt(num(s.value('system.cell_side')))} R1), "
                  + (f"t up to {fmt(num(s.value('system.duration')))}" if math.isfinite(num(s.value('system.duration')))
                     else f"t up to {fmt(num(s.value('end.time')))} (the last frame)") + f"; `{s.red.dir}`")
    md.append("")

    md.append("## What this report can decide\n")
    for line in decidable(sets, (order, collapse_T)):
        md.append(f"- {line}")
    md.append("")

    # at a glance
    md.append("## Verdicts at a glance\n")
    md.append("| claim of the paper | paper | " + " | ".join(s.red.short_label for s in sets) + " |")
    md.append("|---|---|" + "---|" * len(sets))
    for i, c in enumerate(primary.claims):
        md.append(f"| {c.paper} | {c.expected} | " + " | ".join(_cell(s.claims[i]) for s in sets) + " |")
    for cross in (order, collapse_T):
        cells = [f"**{cross.verdict}** (across the sets)"] + ["—"] * (len(sets) - 1)
        md.append(f"| {cross.paper} | {cross.expected} | " + " | ".join(cells) + " |")
    md.append("")
    if dim == 3:
        md.append(THREE_D_NOTE + "\n")
    md.append(f"t0 ordering: {order.why}\n")
    md.append(f"Collapse of T(t)/T(0) against t/t0: "
              f"{collapse_T.window + ': ' if collapse_T.window else ''}{collapse_T.why}\n")
    notes = [s_.hcs_note for s_ in sets if s_.hcs_note]
    if notes:
        md.append("The kurtosis of the homogeneous stage, measured and not judged (kinetic theory's 3 (1 + a2(e)) "
                  "is for smooth particles with a constant normal restitution; this model's friction acts along the "
                  "whole relative velocity, a collision rule for which no reference is derived here): "
                  + " ".join(notes) + "\n")

    # details
    for s in sets:
        md.append(f"## {s.red.label}\n")
        md.append("| claim | paper | measured | window | verdict | why |")
        md.append("|---|---|---|---|---|---|")
        for c in s.claims:
            md.append(f"| {cell(c.paper)} | {cell(c.expected)} | {fmt_number(c.measured)} | {cell(c.window)} | "
                      f"**{c.verdict}** | {cell(c.why)} |")
        md.append("")
        other = [("growth window rule", s.value("growth.window_rule", "")),
                 ("Haff window rule", s.value("haff.window_rule", "")),
                 ("errors", s.value("errors", ""))]
        for k, v in other:
            if v:
                md.append(f"- {k}: {v}")
        md.append("")

    # figures
    md.append("## Figures\n")
    md.append(f"Figures of {primary.red.label} (PNG; PDF next to each).\n")
    for stem, caption in figures:
        md.append(f"### {stem}\n\n{caption}.\n\n![{stem}]({stem}.png)\n")
    for stem, caption, why in not_drawn or []:
        md.append(f"### {stem}\n\n{caption}: not drawn, {why}.\n")
    if set_figure_dirs:
        md.append("Figures of the other sets:\n")
        for name, d in set_figure_dirs.items():
            md.append(f"- {name}: " + ", ".join(f"[{stem}]({d}/{stem}.png)" for stem, _ in figures))
        md.append("")

    md.append("## Where the paper is mistaken or ambiguous\n")
    md.append(PAPER_SLIPS)
    md.append("## Readings of the paper\n")
    md.append("Where a reasonable reading of the paper differs, the claim is reported under each reading "
              "that this report computes (rows marked \"reading\"):\n")
    md.append(READINGS)
    laws = sorted({friction_law(s_) for s_ in sets})
    md.append(f"The runs of this report use the friction law(s): {', '.join(laws)}.\n")
    md.append("## Verdict rules\n")
    md.append(verdict_rules(dim))

    # sources
    md.append("## Numbers and where they come from\n")
    md.append("Values to 10 significant digits; `file: key` is where each was read (summary.json keys "
              "are paths into its objects; `velocity.at.0` is the first distribution time).\n")
    md.append("| set | claim | value | read from | standard error | read from |")
    md.append("|---|---|---|---|---|---|")
    for s in sets:
        for c in s.claims:
            for n_ in ([c.measured] if c.measured else []) + list(c.extra):
                if n_ is None or not n_.source:
                    continue
                md.append(f"| {s.red.short_label} | {c.key} | {exact(n_.value)} | `{n_.source}` | "
                          f"{exact(n_.stderr)} | " + (f"`{n_.stderr_source}`" if n_.stderr_source else "") + " |")
    md.append("")
    md.append("Summary files: " + ", ".join(f"`{s.red.dir / 'summary.json'}`" for s in sets) + "\n")

    text = "\n".join(md) + "\n"
    atomic.write_text(out_dir / "report.md", text)
    atomic.write_text(out_dir / "report.html", _html(title, text))
    js = {"title": title, "preset": preset, "generated": now, "sets": []}
    if dim == 3:  # (absent: 2D, as summary.json system.dimension; 2D report.json is unchanged)
        js["dimension"] = dim
    for s in sets:
        js["sets"].append({"label": s.red.short_label, "dir": str(s.red.dir),
                           **({"dimension": s.d} if s.d == 3 else {}), "claims": [
            {"key": c.key, "paper": c.paper, "expected": c.expected,
             "value": None if not c.measured or not math.isfinite(c.measured.value) else c.measured.value,
             "stderr": None if not c.measured or not math.isfinite(c.measured.stderr) else c.measured.stderr,
             "source": c.measured.source if c.measured else "", "window": c.window,
             "verdict": c.verdict, "why": c.why} for c in s.claims]})
    js["t0_ordering"] = {"verdict": order.verdict, "why": order.why}
    js["collapse_T"] = {"verdict": collapse_T.verdict, "why": collapse_T.why}
    if not_drawn:
        js["not_drawn"] = {stem: why for stem, _, why in not_drawn}
    atomic.write_text(out_dir / "report.json", json.dumps(js, indent=1))
    return out_dir / "report.md"


# ------------------------------------------------------------- markdown -> HTML --
STYLE = ("body{font-family:sans-serif;max-width:1150px;margin:2em auto;line-height:1.4;color:#222}"
         "table{border-collapse:collapse;margin:0.5em 0;font-size:0.9em}td,th{border:1px solid #bbb;"
         "padding:3px 6px;vertical-align:top}th{background:#eee}img{max-width:100%;border:1px solid #ddd}"
         "code{background:#f3f3f3;padding:0 3px}.agree{color:#17702a}.disagree{color:#b01c1c}"
         ".unres{color:#8a6d00}")
VERDICT_CLASS = {AGREES: "agree", DISAGREES: "disagree", INCONCLUSIVE: "unres"}


class _ReportHtml(markdown.Extension):
    """report.md is text, not HTML: '<psi>' is shown, not passed through as a tag, and a wrapped
    line that begins with '>=' stays text, not a block quote (the report has none); a bold
    verdict word gets its colour (VERDICT_CLASS)."""

    class _Verdicts(markdown.treeprocessors.Treeprocessor):
        def run(self, root):
            for el in root.iter("strong"):
                if el.text in VERDICT_CLASS and not len(el):
                    el.set("class", VERDICT_CLASS[el.text])

    def extendMarkdown(self, md):
        md.preprocessors.deregister("html_block")
        md.inlinePatterns.deregister("html")
        md.parser.blockprocessors.deregister("quote")
        md.treeprocessors.register(self._Verdicts(md), "verdicts", 0)


def _html(title, md):
    """report.md as a complete HTML page (python3-markdown, with its tables extension)."""
    body = markdown.markdown(md, extensions=["tables", _ReportHtml()])
    return ("<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\">\n"
            f"<title>{html.escape(title)}</title>\n<style>{STYLE}</style>\n</head><body>\n"
            f"{body}\n</body></html>\n")
