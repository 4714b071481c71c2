#!/usr/bin/python3
"""Checks that the numbers of a granmd report equal those of the summary.json files it names.

    check_report_numbers.py REPORT_DIR [--min-rows N]

Independent of the plotting package on purpose (it must not check the report with the code that
wrote it): parses report.md's table "Numbers and where they come from" and report.json (set
label -> directory), looks every `summary.json: KEY` up in that directory's summary.json and
compares the printed value (10 significant digits) with it. Also checks that each claim value of
report.json equals the summary value of its source, and that the "at a glance" table prints it.
Exit 0 if all agree; 1 with a list of the differences otherwise.
"""
import json
import math
import re
import sys
from pathlib import Path


def lookup(obj, dotted):
    parts = dotted.split(".")
    cur, i = obj, 0
    while i < len(parts):
        if isinstance(cur, dict):
            for j in range(len(parts), i, -1):
                k = ".".join(parts[i:j])
                if k in cur:
                    cur, i = cur[k], j
                    break
            else:
                raise KeyError(dotted)
        elif isinstance(cur, list):
            cur, i = cur[int(parts[i])], i + 1
        else:
            raise KeyError(dotted)
    return cur


def same(printed, value):
    if printed == "n/a":
        return value is None or (isinstance(value, float) and math.isnan(value))
    if value is None:
        return False
    x = float(printed)
    return math.isclose(x, float(value), rel_tol=1e-9, abs_tol=1e-300)


def main():
    d = Path(sys.argv[1])
    min_rows = int(sys.argv[sys.argv.index("--min-rows") + 1]) if "--min-rows" in sys.argv else 10
    md = (d / "report.md").read_text(encoding="utf-8")
    rep = json.loads((d / "report.json").read_text(encoding="utf-8"))
    dirs = {s["label"]: Path(s["dir"]) for s in rep["sets"]}
    summaries = {lab: json.loads((p / "summary.json").read_text(encoding="utf-8")) for lab, p in dirs.items()}
    section = md.split("## Numbers and where they come from", 1)
    if len(section) != 2:
        print("report.md has no section 'Numbers and where they come from'")
        return 1
    bad, checked = [], 0
    for line in section[1].splitlines():
        if not line.startswith("| ") or line.startswith("| set ") or line.startswith("|---"):
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 6:
            continue
        label, claim, value, src, err, err_src = cells[:6]
        for printed, source in ((value, src), (err, err_src)):
            m = re.fullmatch(r"`summary\.json: ([^`]+)`", source)
            if not m:
                continue
            key = m.group(1)
            try:
                truth = lookup(summaries[label], key)
            except (KeyError, IndexError, ValueError):
                truth = None
            checked += 1
            if not same(printed, truth):
                bad.append(f"{label} {claim}: report prints {printed} for {key}, summary.json has {truth}")
    # report.json claim values against their sources
    glance = md.split("## Verdicts at a glance", 1)[1].split("\n## ", 1)[0]
    for s in rep["sets"]:
        for c in s["claims"]:
            m = re.fullmatch(r"summary\.json: (.+)", c.get("source") or "")
            if not m or c["value"] is None:
                continue
            truth = lookup(summaries[s["label"]], m.group(1))
            checked += 1
            if not same(repr(c["value"]), truth):
                bad.append(f"report.json {s['label']} {c['key']}: {c['value']} != summary {truth}")
            v = c["value"]
            shown = f"{v:.3e}" if v != 0 and (abs(v) >= 1e5 or abs(v) < 1e-3) else f"{v:.4g}"
            if shown not in glance:
                bad.append(f"the 'at a glance' table does not show {shown} ({s['label']} {c['key']})")
    if checked < min_rows:
        bad.append(f"only {checked} numbers with a summary.json source were found (expected >= {min_rows})")
    for b in bad:
        print(b)
    print(f"checked {checked} numbers, {len(bad)} problems")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
