"""Figures and report of a granmd reproduction (docs/reproduce.md).

tables   the one reader of the reduction's tables: analysis.h5, or the CSV files without it
data     readers of the analysis outputs (summary.json, tables, config.toml, trajectory frames)
figures  one function per figure; reads, never fits
report   report.md / report.html: the paper's claims, our numbers from summary.json, verdicts
"""

__all__ = ["tables", "data", "figures", "report"]
