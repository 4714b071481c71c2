"""The rules that turn measured numbers into verdicts on the paper's claims (docs/reproduce.md).

Three outcomes, each stated with its reason:
  agrees        the measurement and its 2-sigma interval lie inside the claim's resolution band,
  disagrees     the 2-sigma interval lies entirely outside that band,
  inconclusive  the interval straddles the edge of the band (the errors cannot decide), there is
                no error estimate, or a resolution rule fails (the data cannot test the claim).

A claim "x = c" is given a resolution tol: half the distance to the nearest alternative the claim
is meant to exclude (theta = 1/3 against 1/4 and 1/2; alpha = 3/2 against 2 and 1; Porod p = 3
against 4). A claim about a regime is tested as a plateau (an interval of times over which the
local exponent stays in the band), a claim of collapse as the spread of the scaled curves
against their errors. These functions only compare numbers that the C++ analysis measured;
nothing here fits or transforms data.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

AGREES, DISAGREES, INCONCLUSIVE = "agrees", "disagrees", "inconclusive"
Z = 2.0  # the intervals are x +- Z s (about 95 %)


def fmt(v, digits=4):
    """A number for a table or a reason: `digits` significant digits, "n/a" if missing."""
    if v is None or not math.isfinite(v):
        return "n/a"
    if v != 0 and (abs(v) >= 1e5 or abs(v) < 1e-3):
        return f"{v:.{digits - 1}e}"
    return f"{v:.{digits}g}"


def _f(v, digits=3):
    return fmt(v, digits)


def porod_exponent(field: str, dimension: int = 2) -> int:
    """The (generalised) Porod exponent of S(k) ~ k^-(d + n) at large k for domains of an
    n-component field in d dimensions (sharp walls, or point defects of a unit vector field):
    psi = +-1 has n = 1, the velocity direction u = V/|V| has n = d components. 2D: 3 and 4
    (the paper's); 3D: 4 and 6."""
    n = 1 if field == "psi" else dimension
    return dimension + n


@dataclass
class Verdict:
    verdict: str
    why: str


def against(x: float, s: float, c: float, tol: float) -> Verdict:
    """x +- s against the claim x = c with resolution tol."""
    if x is None or not math.isfinite(x):
        return Verdict(INCONCLUSIVE, "no measured value")
    if s is None or not math.isfinite(s):
        return Verdict(INCONCLUSIVE, f"|x - {_f(c)}| = {_f(abs(x - c))} but no error estimate "
                                     "(one run: no run-to-run error)")
    d = abs(x - c)
    if d + Z * s <= tol:
        return Verdict(AGREES, f"|x - {_f(c)}| + 2 s = {_f(d + Z * s)} <= tol = {_f(tol)}")
    if d - Z * s > tol:
        return Verdict(DISAGREES, f"|x - {_f(c)}| - 2 s = {_f(d - Z * s)} > tol = {_f(tol)}")
    return Verdict(INCONCLUSIVE, f"|x - {_f(c)}| = {_f(d)}, 2 s = {_f(Z * s)}: the interval "
                                 f"straddles the edge of the band +-{_f(tol)}")


def differs(x: float, s: float, c: float, tol: float) -> Verdict:
    """The claim "x != c" (a deviation beyond the resolution tol): the mirror of against()."""
    v = against(x, s, c, tol)
    if v.verdict == AGREES:
        return Verdict(DISAGREES, "no deviation: " + v.why)
    if v.verdict == DISAGREES:
        return Verdict(AGREES, "deviation: " + v.why)
    return v


def collapse(values, errors, tol: float, what="curves") -> Verdict:
    """Values of several curves at one abscissa (or of one quantity at several times) that a
    scaling claim says are equal. The spread D = max - min, with error s_D from the two extreme
    values' errors, against the resolution tol."""
    pts = [(v, e) for v, e in zip(values, errors) if v is not None and math.isfinite(v)]
    if len(pts) < 2:
        return Verdict(INCONCLUSIVE, f"fewer than two {what} to compare")
    hi = max(pts, key=lambda p: p[0])
    lo = min(pts, key=lambda p: p[0])
    D = hi[0] - lo[0]
    if not (math.isfinite(hi[1]) and math.isfinite(lo[1])):
        return Verdict(INCONCLUSIVE, f"spread {_f(D)} of {len(pts)} {what}, but no error estimate")
    sD = math.hypot(hi[1], lo[1])
    if D + Z * sD <= tol:
        return Verdict(AGREES, f"spread {_f(D)} + 2 s = {_f(D + Z * sD)} <= tol = {_f(tol)} ({len(pts)} {what})")
    if D - Z * sD > tol:
        return Verdict(DISAGREES, f"spread {_f(D)} - 2 s = {_f(D - Z * sD)} > tol = {_f(tol)} ({len(pts)} {what})")
    return Verdict(INCONCLUSIVE, f"spread {_f(D)}, 2 s = {_f(Z * sD)}: straddles tol = {_f(tol)} ({len(pts)} {what})")


def worst(verdicts) -> Verdict:
    """Several tests of one claim (a collapse at several abscissae): disagrees if any disagrees,
    agrees if all agree, else inconclusive; the reason is the deciding test's."""
    vs = list(verdicts)
    if not vs:
        return Verdict(INCONCLUSIVE, "nothing to test")
    for v in vs:
        if v.verdict == DISAGREES:
            return v
    for v in vs:
        if v.verdict == INCONCLUSIVE:
            return v
    return Verdict(AGREES, vs[0].why if len(vs) == 1 else f"all {len(vs)} agree; e.g. {vs[-1].why}")


def plateau(t, a, s, c: float, tol: float, min_ratio: float, t_from=0.0, t_to=math.inf,
            what="the local exponent", *, flat_tol: float) -> Verdict:
    """The regime claim "a(t) = c" (a local exponent): an interval of times in [t_from, t_to]
    spanning at least a factor min_ratio over which a(t) stays in the band c +- tol and is flat:
    its spread D (largest minus smallest value over the interval, error s_D from those two)
    is at most flat_tol, so that a maximum or a sweep through the band (a
    crossover) is not taken for a regime.
    agrees: such an interval exists with every point's 2-sigma interval inside the band and
            D + 2 s_D <= flat_tol;
    disagrees: no interval of that span has its points' 2-sigma intervals touching the band
            with D - 2 s_D <= flat_tol;
    inconclusive: otherwise, without errors, or (not resolved) when the data in [t_from, t_to]
            span less than min_ratio: a rule that the data cannot satisfy cannot disagree.
    The longest spans are reported."""
    pts = [(ti, ai, si) for ti, ai, si in zip(t, a, s)
           if math.isfinite(ti) and ti > 0 and t_from <= ti <= t_to and math.isfinite(ai)]
    if len(pts) < 2:
        return Verdict(INCONCLUSIVE, f"fewer than two values of {what} in [{_f(t_from)}, {_f(t_to)}]")
    available = pts[-1][0] / pts[0][0]
    if available < min_ratio:
        return Verdict(INCONCLUSIVE, f"not resolved: {what} is known from t = {_f(pts[0][0])} to "
                                     f"{_f(pts[-1][0])} in this window, a factor {_f(available)} < "
                                     f"{_f(min_ratio)}: no span of the required length exists")
    if not all(math.isfinite(p[2]) for p in pts):
        return Verdict(INCONCLUSIVE, f"no error estimate of {what} (one run)")

    def longest(in_band, flat):
        """The longest (ratio, t_a, t_b, spread) over intervals whose points are all in_band and
        whose spread passes flat(D, s_D)."""
        best = (1.0, None, None, math.nan)
        n = len(pts)
        for i in range(n):
            if not in_band(pts[i]):
                continue
            hi = lo = pts[i]
            for j in range(i, n):
                p = pts[j]
                if not in_band(p):
                    break
                hi = p if p[1] > hi[1] else hi
                lo = p if p[1] < lo[1] else lo
                D, sD = hi[1] - lo[1], math.hypot(hi[2], lo[2]) if hi is not lo else 0.0
                if not flat(D, sD):
                    break
                ratio = p[0] / pts[i][0]
                if ratio > best[0]:
                    best = (ratio, pts[i][0], p[0], D)
        return best

    inside = longest(lambda p: abs(p[1] - c) + Z * p[2] <= tol, lambda D, sD: D + Z * sD <= flat_tol)
    touching = longest(lambda p: abs(p[1] - c) - Z * p[2] <= tol, lambda D, sD: D - Z * sD <= flat_tol)
    in_band_only = longest(lambda p: abs(p[1] - c) + Z * p[2] <= tol, lambda D, sD: True)
    peak = max(pts, key=lambda p: -abs(p[1] - c))

    def factor(b):
        return f"a factor {_f(b[0])}" + (f" (t = {_f(b[1])} to {_f(b[2])}, spread {_f(b[3])})"
                                         if b[1] is not None else "")
    span = (f"longest flat span (spread <= {_f(flat_tol)}) inside the band {_f(c)} +- {_f(tol)}: "
            + factor(inside)
            + "; compatible with it: " + factor(touching)
            + "; inside the band, flat or not: " + factor(in_band_only)
            + f"; closest value {_f(peak[1])} +- {_f(peak[2], 2)} at t = {_f(peak[0])}")
    if inside[0] >= min_ratio:
        return Verdict(AGREES, f"a plateau: {span} >= {_f(min_ratio)}")
    if touching[0] < min_ratio:
        hump = " (in the band but not flat: a crossover, not a regime)" if in_band_only[0] >= min_ratio else ""
        return Verdict(DISAGREES, f"no flat plateau of a factor {_f(min_ratio)}{hump}: {span}")
    return Verdict(INCONCLUSIVE, f"the errors cannot decide a plateau of a factor {_f(min_ratio)}: {span}")


def order(pairs) -> Verdict:
    """Ordering claims "a > b" given as (a, s_a, b, s_b, label) tuples, or (a, s_a, a_is_bound,
    b, s_b, b_is_bound, label) where a bound means "the value is above this" (a crossover not
    reached by the end of the run): the difference a - b with its combined error; agrees if every
    difference is > 2 s, disagrees if one is < -2 s, otherwise (or without errors) inconclusive.
    With a bound only one side can be decided: a > A > b + 2 s_b agrees, a < B - 2 s_a < b
    disagrees."""
    if not pairs:
        return Verdict(INCONCLUSIVE, "no pair to compare")
    lines, worst_v = [], AGREES

    def undecided(text):
        nonlocal worst_v
        lines.append(text)
        worst_v = worst_v if worst_v == DISAGREES else INCONCLUSIVE

    for p in pairs:
        a, sa, a_lb, b, sb, b_lb, label = p if len(p) == 7 else (p[0], p[1], False, p[2], p[3], False, p[4])
        if not (math.isfinite(a) and math.isfinite(b)):
            undecided(f"{label}: a value is missing")
            continue
        if a_lb and b_lb:
            undecided(f"{label}: both only bounded from below")
            continue
        if a_lb or b_lb:
            known_s = sb if a_lb else sa
            if not math.isfinite(known_s):
                undecided(f"{label}: one value bounded from below, the other without an error estimate")
            elif a_lb and a - b > Z * known_s:
                lines.append(f"{label}: ordered as claimed (bound {_f(a)} > {_f(b)} + 2 s)")
            elif b_lb and b - a > Z * known_s:
                lines.append(f"{label}: reversed ({_f(a)} + 2 s < bound {_f(b)})")
                worst_v = DISAGREES
            else:
                undecided(f"{label}: the bound does not decide")
            continue
        d = a - b
        s = math.hypot(sa, sb) if math.isfinite(sa) and math.isfinite(sb) else math.nan
        if not math.isfinite(s):
            undecided(f"{label}: difference {_f(d)}, no error estimate")
        elif d > Z * s:
            lines.append(f"{label}: ordered as claimed ({_f(d)} > 2 s = {_f(Z * s)})")
        elif d < -Z * s:
            lines.append(f"{label}: reversed ({_f(d)} < -2 s = {_f(-Z * s)})")
            worst_v = DISAGREES
        else:
            undecided(f"{label}: difference {_f(d)} within 2 s = {_f(Z * s)}")
    return Verdict(worst_v, "; ".join(lines))
