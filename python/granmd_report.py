#!/usr/bin/python3
"""granmd_report.py: the report alone (report.md, report.html, report.json), no figures.

    granmd_report.py RUN_OR_ENSEMBLE_DIR [MORE_DIRS ...] [--out DIR] [--title TEXT] [--preset NAME]

The same as `granmd_plot.py ... --report-only`: the numbers come from each directory's
summary.json, the verdicts follow docs/reproduce.md; figures already in DIR are embedded.
"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import granmd_plot  # noqa: E402

if __name__ == "__main__":
    sys.exit(granmd_plot.main(sys.argv[1:] + ["--report-only"]))
