"""Figures and report of a granmd reproduction (docs/reproduce.md).

tables   the one reader of the reduction's tables: analysis.h5, or the CSV files without it
data     readers of the analysis outputs (summary.json, tables, config.toml, trajectory frames)
figures  the registry of the figures (draw); one function per figure, in snapshots, cooling,
         velocity_clusters and domains, styled by figure_style; reads, never fits
report   report.md / report.html: the paper's claims (report_set, report_cross, by the rules of
         report_rules), our numbers from summary.json (report_numbers), verdicts
"""

__all__ = ["tables", "data", "figures", "report"]
