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


def write_report(report, out, module="granmd.plot", extra=("--report-only",)):
    """The committed report.json of `report` and the one written again by `python3 -m module`."""
    committed = json.loads((SOURCE / report / "report.json").read_text(encoding="utf-8"))
    dirs = [str(SOURCE / s["dir"]) for s in committed["sets"]]
    for d in dirs:
        assert (Path(d) / "summary.json").is_file(), f"{report}/report.json names {d}, which is not committed"
    cmd = [sys.executable, "-m", module, *dirs, "--out", str(out), *extra,
           "--title", committed["title"]] + (["--preset", committed["preset"]] if committed.get("preset") else [])
    r = subprocess.run(cmd, capture_output=True, text=True, cwd=SOURCE,
                       env={"PYTHONPATH": str(SOURCE / "python"), "PATH": "/usr/bin:/bin", "MPLBACKEND": "Agg"})
    assert r.returncode == 0, r.stdout + r.stderr
    return committed, json.loads((out / "report.json").read_text(encoding="utf-8"))


def assert_same_verdicts(report, committed, fresh):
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


@pytest.mark.parametrize("report", REPORTS)
def test_committed_report_follows_the_rules(report, tmp_path):
    committed, fresh = write_report(report, tmp_path / "report")
    assert_same_verdicts(report, committed, fresh)


def test_report_only_module_is_plot_report_only(tmp_path):
    """`python3 -m granmd.report_only DIRS` (docs/reproduce.md) writes the report alone, as
    `granmd plot DIRS --report-only` does: the same verdicts and values, and no figure."""
    report = "docs/figures/paper-small"
    committed, fresh = write_report(report, tmp_path / "report", module="granmd.report_only", extra=())
    assert_same_verdicts(report, committed, fresh)
    assert (tmp_path / "report" / "report.md").is_file()
    assert not list((tmp_path / "report").rglob("*.png")), "report_only drew figures"
