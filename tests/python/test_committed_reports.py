"""The committed reports (docs/figures/paper, paper-small, paper-3d) are what the present rules give
on the committed tables: each is written again from the reductions it names (report.json "dir",
paths relative to the source tree) into a temporary directory, and every verdict and every
measured value must equal the committed report.json's. A change of a rule or of a reduction that
leaves a committed report stale fails here; regenerate it (docs/reproduce.md, "The committed
reports").
"""
from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

SOURCE = Path(__file__).resolve().parents[2]
REPORTS = ["docs/figures/paper", "docs/figures/paper-small", "docs/figures/paper-3d"]


@pytest.mark.parametrize("report", REPORTS)
def test_committed_report_follows_the_rules(report, tmp_path):
    committed = json.loads((SOURCE / report / "report.json").read_text(encoding="utf-8"))
    dirs = [str(SOURCE / s["dir"]) for s in committed["sets"]]
    for d in dirs:
        assert (Path(d) / "summary.json").is_file(), f"{report}/report.json names {d}, which is not committed"
    out = tmp_path / "report"
    cmd = [sys.executable, "-m", "granmd.plot", *dirs, "--out", str(out), "--report-only",
           "--title", committed["title"]] + (["--preset", committed["preset"]] if committed.get("preset") else [])
    r = subprocess.run(cmd, capture_output=True, text=True, cwd=SOURCE,
                       env={"PYTHONPATH": str(SOURCE / "python"), "PATH": "/usr/bin:/bin", "MPLBACKEND": "Agg"})
    assert r.returncode == 0, r.stdout + r.stderr
    fresh = json.loads((out / "report.json").read_text(encoding="utf-8"))
    assert len(fresh["sets"]) == len(committed["sets"])
    for a, b in zip(committed["sets"], fresh["sets"]):
        assert [c["key"] for c in a["claims"]] == [c["key"] for c in b["claims"]], a["label"]
        for ca, cb in zip(a["claims"], b["claims"]):
            where = f"{report}: {a['label']}: {ca['key']}"
            assert ca["verdict"] == cb["verdict"], f"{where}: committed {ca['verdict']}, the rules give {cb['verdict']} ({cb['why']})"
            for k in ("value", "stderr"):
                x, y = ca[k], cb[k]
                assert (x is None) == (y is None), f"{where}: {k} {x} against {y}"
                if x is not None:
                    assert math.isclose(x, y, rel_tol=1e-12, abs_tol=0.0), f"{where}: {k} {x} against {y}"
    for cross in ("t0_ordering", "collapse_T"):
        assert committed[cross]["verdict"] == fresh[cross]["verdict"], f"{report}: {cross}"
