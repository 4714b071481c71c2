"""A number of the report with where it was read (Number), a claim with its verdict (Claim), and
how both are printed; small readers of summary.json values and table columns that the claims share.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from . import verdicts as V
from .data import num
from .report_rules import INCONCLUSIVE


@dataclass
class Number:
    value: float
    stderr: float = math.nan
    source: str = ""           # "summary.json: growth.psi_0.25.theta"
    stderr_source: str = ""


@dataclass
class Claim:
    key: str
    paper: str                  # the paper's claim, in words
    expected: str               # the paper's value
    measured: Number | None
    window: str = ""
    verdict: str = INCONCLUSIVE
    why: str = ""
    extra: list = field(default_factory=list)   # further Numbers shown in the sources table


# ------------------------------------------------------------------- formatting --
fmt = V.fmt


def fmt_number(n: Number | None):
    if n is None or not math.isfinite(n.value):
        return "n/a"
    if math.isfinite(n.stderr):
        return f"{fmt(n.value)} ± {fmt(n.stderr, 2)}"
    return fmt(n.value)


def exact(v):
    """The number as printed in the sources table: enough digits to compare with summary.json."""
    if v is None or not math.isfinite(v):
        return "n/a"
    return f"{v:.10g}"


def not_resolved(why):
    return V.Verdict(INCONCLUSIVE, "not resolved: " + why)


def _count(v):
    """A count read from summary.json (run_count, N); 0 if missing."""
    x = num(v)
    return int(x) if math.isfinite(x) else 0


def _column(table, name):
    return [float(v) for v in table[name]]


def _interp(x, xs, ys):
    """ys at x by linear interpolation between the neighbours (xs increasing), NaN outside."""
    import numpy as np

    xs = np.asarray(xs, dtype=float)
    ys = np.asarray(ys, dtype=float)
    ok = np.isfinite(xs) & np.isfinite(ys)
    xs, ys = xs[ok], ys[ok]
    if len(xs) < 2 or x < xs[0] or x > xs[-1]:
        return math.nan
    return float(np.interp(x, xs, ys))
