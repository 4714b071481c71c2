"""Figures and report of a granmd reproduction (docs/reproduce.md).

data     readers of the analysis outputs (summary.json, CSV tables, trajectory frames)
figures  one function per figure; reads, never fits
report   report.md / report.html: the paper's claims, our numbers from summary.json, verdicts
"""

__all__ = ["data", "figures", "report"]
