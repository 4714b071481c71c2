"""The claims across the sets (t0 ordering, the collapse of T(t)/T(0)) and the summary of what a
report can decide.
"""
from __future__ import annotations

import math

from . import verdicts as V
from .report_numbers import Claim, _column, _count, _interp, fmt, fmt_number
from .report_rules import COLLAPSE_X, INCONCLUSIVE, MIN_RUNS_FOR_ERRORS, TOLERANCE, TWO_D_MARK


def _cross_label(sets, label):
    """A cross-set claim's label; marked as the paper's 2D claim when the primary set is 3D."""
    return label + TWO_D_MARK if sets and sets[0].d == 3 else label


def t0_ordering(sets):
    """The cross-set claim: t0 is larger for smaller sigma and smaller mu."""
    three = bool(sets) and sets[0].d == 3
    density = "n" if three else "sigma"   # the number density: n (R1^-3) of spheres, the paper's sigma of disks
    label = _cross_label(sets, f"t0 larger for smaller {density} and mu")
    pairs = []
    for i, a in enumerate(sets):
        for b in sets[i + 1:]:
            sa, sb, ma, mb = a.red.sigma, b.red.sigma, a.red.mu, b.red.mu
            same_s, same_m = abs(sa - sb) < 1e-9, abs(ma - mb) < 1e-9
            if same_s == same_m:
                continue
            # `lo` has the smaller sigma (or mu): it should have the larger t0
            lo, hi = (a, b) if (sa < sb if same_m else ma < mb) else (b, a)
            (x, xb), (y, yb) = lo.t0_or_bound(), hi.t0_or_bound()
            show = lambda n, bound: f"> {fmt(n.value)} (not reached)" if bound else fmt_number(n)  # noqa: E731
            pairs.append((x.value, x.stderr, xb, y.value, y.stderr, yb,
                          f"t0({lo.red.short_label}) = {show(x, xb)} vs t0({hi.red.short_label}) = {show(y, yb)}"))
    if not pairs:
        return Claim("t0_order", label, "ordering", None,
                     f"needs two sets that differ in {density} or mu only", INCONCLUSIVE, "only one set")
    v = V.order(pairs)
    return Claim("t0_order", label, "ordering", None,
                 f"{len(pairs)} pairs", v.verdict, v.why)


def temperature_collapse(sets):
    """Fig. 3: T(t)/T(0) against t/t0 is one curve for every (sigma, mu) set."""
    label = _cross_label(sets, "T(t)/T(0) against t/t0 collapses for all sets (Fig. 3)")
    curves = []
    for s in sets:
        tab = s.table("temperature")
        if tab is None or not s.value("crossover.found") or "t_over_t0" not in tab:
            continue
        errors = _column(tab, "T_over_T0_stderr") if s.errors_calibrated() else [math.nan] * len(tab)
        curves.append((s, _column(tab, "t_over_t0"), _column(tab, "T_over_T0"), errors))
    if len(curves) < 2:
        return Claim("collapse_T", label, "collapse", None, "", INCONCLUSIVE,
                     "fewer than two sets with t0 found")
    tests = []
    for x in COLLAPSE_X:
        vals, errs = [], []
        for _s, xs, ys, es in curves:
            y = _interp(x, xs, ys)
            e = _interp(x, xs, es)
            vals.append(math.log(y) if y > 0 else math.nan)
            errs.append(e / y if y > 0 else math.nan)
        tests.append(V.collapse(vals, errs, TOLERANCE["lnT"], f"sets at t/t0 = {x:g}"))
    v = V.worst(tests)
    return Claim("collapse_T", label, "collapse", None,
                 f"ln(T/T0) at t/t0 = {', '.join(f'{x:g}' for x in COLLAPSE_X)}, {len(curves)} sets", v.verdict, v.why)


def _reason_class(why):
    """The kind of reason a verdict is inconclusive, for the summary of what a report decides."""
    if " run: an error from fewer than" in why or " runs: an error from fewer than" in why:
        return f"errors from fewer than {MIN_RUNS_FOR_ERRORS} runs"
    if why.startswith("not measured"):
        return "not measured on this data (a trajectory file has no thermo series)" \
            if "thermo" in why else "not measured on this data"
    if "no error estimate" in why:
        return "no error estimate (one run)"
    if why.startswith("not resolved"):
        rest = why[len("not resolved: "):]
        for key, label in (("boxes (<", "domains smaller than the resolution rule's 2 boxes"),
                           ("span", "spans of time or k shorter than the rules ask"),
                           ("factor", "spans of time or k shorter than the rules ask"),
                           ("t0", "t0 not reached or a window before it"),
                           ("shells", "too few k shells for a Porod fit"),
                           ("curves", "no per-time curves in the reduction")):
            if key in rest:
                return label
        return "data that cannot test the claim (not resolved)"
    return "errors that straddle the edge of the band"


def decidable(sets, cross):
    """Lines saying, for each set, how many claims its data decide and why the others are not:
    the first thing a reader of a small run needs to know."""
    from collections import Counter
    out = []
    for s in sets:
        decided = [c for c in s.claims if c.verdict != INCONCLUSIVE]
        why = Counter(_reason_class(c.why) for c in s.claims if c.verdict == INCONCLUSIVE)
        runs = _count(s.value("run_count"))
        n = _count(s.value("system.N"))
        line = (f"{s.red.short_label}: N = {n}, {runs} run{'s' if runs != 1 else ''}: {len(decided)} of {len(s.claims)} "
                "claims decided")
        if decided:
            line += " (" + ", ".join(f"{c.key} {c.verdict}" for c in decided) + ")"
        if why:
            line += "; the rest inconclusive: " + ", ".join(f"{k} ({v})" for k, v in why.most_common())
        out.append(line + ".")
    cross_decided = [c for c in cross if c.verdict != INCONCLUSIVE]
    out.append(f"Across the sets: {len(cross_decided)} of {len(cross)} claims decided"
               + (" (" + ", ".join(f"{c.key} {c.verdict}" for c in cross_decided) + ")" if cross_decided else "")
               + ".")
    if all(c.verdict == INCONCLUSIVE for s in sets for c in s.claims):
        out.append("At this size nothing is decided: the paper's claims need the paper's N = 250 000 (domains of "
                   f"several boxes), t up to 500 and at least {MIN_RUNS_FOR_ERRORS} runs per set for errors "
                   "(`granmd reproduce paper-core`, docs/reproduce.md); the figures still show the behaviour.")
    return out
