"""granmd.report_only: the report alone (report.md, report.html, report.json), no figures.

    python3 -m granmd.report_only RUN_OR_ENSEMBLE_DIR [MORE_DIRS ...] [--out DIR] [--title TEXT] [--preset NAME]

The same as `granmd plot ... --report-only`: the numbers come from each directory's
summary.json, the verdicts follow docs/reproduce.md; figures already in DIR are embedded.
The report itself is written by granmd.figures.report; this is only its command line.
"""
import sys

from granmd import plot

if __name__ == "__main__":
    sys.exit(plot.main(sys.argv[1:] + ["--report-only"]))
