"""report.md, report.html and report.json: the paper's claims, our numbers, verdicts
(docs/reproduce.md). report.html is report.md through python3-markdown (its tables extension).

Every number in the report is read from a reduction's summary.json (the key is printed next to
it, in the table "Numbers and where they come from"); the few that summary.json does not hold
are read, not computed, from one row of the reduction's local_exponent.csv, and the report names
that row. The verdicts follow the rules in VERDICT_RULES (also printed in the report).
"""
from __future__ import annotations

import datetime as _dt
import html
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import markdown
import markdown.treeprocessors

from . import atomic
from . import verdicts as V
from .data import DataError, dimension, frame_name, lookup, num, read_config, vortices_not_measured

AGREES, DISAGREES, INCONCLUSIVE = V.AGREES, V.DISAGREES, V.INCONCLUSIVE

# Resolution of each claim: half the distance to the nearest alternative it is meant to exclude.
TOLERANCE = {
    "alpha": 0.10,       # 3/2 against 2 (Haff) and 1 (late); 1 against 3/2
    "theta": 0.04,       # 1/3 against 1/4 (interface-limited) and 1/2 (diffusive in the strict sense)
    "porod": 0.30,       # 3 against 4 (and 2)
    "kurtosis": 0.10,    # MB "by eye" on the paper's linear plots of f(v)
    "kurtosis_exact": 0.01,  # MB exactly: a 0.3 % deviation of the kurtosis is resolved
    "lnT": 0.10,         # the collapse of T(t)/T(0) against t/t0: 10 % in T
    "C": 0.05,           # the collapse of C(r/L)
    "lnS": 0.40,         # the collapse of S(kL)/L^2: a factor 1.5
    "ln_vortex": 0.40,   # vortex density x L_u^2 constant: within a factor 1.5
    "haff_p": 1 / 6,     # Haff's p = 2 against 5/3 (viscoelastic cooling) and 3/2
}
FLAT_FRACTION = 0.2      # a regime of alpha is flat: it changes by at most FLAT_FRACTION * tol (0.02) over its span
MIN_RUNS_FOR_ERRORS = 3  # an error that decides a verdict comes from at least this many runs
PLATEAU_RATIO = 2.5      # a regime of alpha spans at least this factor in t (the paper's late window: 2.8)
MIN_GROWTH_POINTS, MIN_GROWTH_RATIO = 6, 2.5     # growth window: >= 6 times, t_end / t_start >= 2.5
MIN_L_BOXES = 2.0        # every fitted L at least 2 coarse-graining boxes
MIN_L_RANGE = 1.3        # L_end / L_start over the fit window (1/3 over a factor 2.5 in t: 1.36)
MAX_LENGTH_FRACTION = 0.25                       # L at the end over the box side L_box
MIN_POROD_POINTS, MIN_POROD_RATIO = 5, 2.0       # Porod window: >= 5 k shells, k_max / k_min >= 2
SCALING_R = (0.5, 1.0, 1.5, 2.0)                 # r / L where the C(r/L) collapse is tested
SCALING_KL = (2.0, 4.0, 8.0)                     # k L where the S(kL)/L^2 collapse is tested
COLLAPSE_X = (0.5, 1.0, 2.0)                     # t / t0 where the T(t)/T(0) collapse is tested

VERDICT_RULES = f"""\
- Every verdict is **agrees**, **disagrees** or **inconclusive**, with its reason. A claim
  "x = c" has a resolution tol, half the distance to the nearest alternative the claim is meant
  to exclude. With x +- s (s the standard error): **agrees** if |x - c| + 2 s <= tol (the 2-sigma
  interval lies inside the band c +- tol); **disagrees** if |x - c| - 2 s > tol (it lies outside);
  **inconclusive** if it straddles the edge, if there is no error estimate, or if a resolution
  rule below fails (then the reason starts with "not resolved"). tol = {TOLERANCE['alpha']} for alpha
  (3/2 against 2 and 1), {TOLERANCE['theta']} for the growth exponent theta (1/3 against 1/4 and 1/2),
  {TOLERANCE['porod']} for the Porod exponent p, {TOLERANCE['kurtosis']} for the kurtosis read as the
  paper does (MB by eye), {TOLERANCE['kurtosis_exact']} for "exactly MB", {TOLERANCE['haff_p']:.3g} for Haff's exponent.
- Every rule is applied to the data actually used: the times a fit used (not the nominal window),
  the span of times a series actually covers. A rule that the data cannot satisfy (a required
  span longer than the series) gives "not resolved", never **disagrees**.
- s is the jackknife (or run-to-run) standard error over the runs of an ensemble. An error
  decides a verdict only if it comes from at least {MIN_RUNS_FOR_ERRORS} runs: a fit's own error from one run
  understates the run-to-run scatter (up to 6x for the growth exponents, docs/figures/paper/examination.md),
  and a jackknife over two runs is itself uncertain by a factor of order 1. With fewer runs every verdict
  is **inconclusive**, and the reason says what the numbers alone would give; across the sets (t0
  ordering, the collapse of T(t)/T(0)) such a set's errors count as none.
- A regime of the local exponent alpha(t) = -dlnT/dlnt (the paper's "T ~ t^-3/2 early" and
  "T ~ t^-1 late") is a **plateau**: an interval spanning at least a factor {PLATEAU_RATIO:g} in t over
  which alpha stays in c +- {TOLERANCE['alpha']} and is flat: its spread D (largest minus smallest alpha over
  the interval, error s_D from those two) is at most {FLAT_FRACTION:g} tol = {FLAT_FRACTION * TOLERANCE['alpha']:g}. agrees if every point of
  such an interval has its 2-sigma interval inside the band and D + 2 s_D <= {FLAT_FRACTION * TOLERANCE['alpha']:g}; disagrees if no
  interval of that span even touches the band with D - 2 s_D <= {FLAT_FRACTION * TOLERANCE['alpha']:g} (a maximum or a sweep through the
  band is a crossover, not a regime); not resolved if the series covers less than a factor
  {PLATEAU_RATIO:g} of the window; inconclusive otherwise. Early means t <= t0, late t >= t0.
- Growth exponents (L ~ t^theta), resolution rules: the fit window starts at or after t0 (the
  clustered regime the claim is about); the times the fit used (lengths.csv growth_fit = 1) are
  >= {MIN_GROWTH_POINTS} and span a factor >= {MIN_GROWTH_RATIO:g} in t; every fitted L is >= {MIN_L_BOXES:g} coarse-graining boxes; L grows
  by a factor >= {MIN_L_RANGE:g} over the fitted times; L at the end is <= {MAX_LENGTH_FRACTION} of the box side (finite size).
  The claim is reported for the three readings of L: C/C(0) = 0.25 (the paper's), 0.5 and the
  first zero.
- Porod exponents: the k window holds >= {MIN_POROD_POINTS} shells and spans a factor >= {MIN_POROD_RATIO:g}.
- Collapses (dynamical scaling): values a scaling claim says are equal are compared at fixed
  abscissae: T(t)/T(0) at t/t0 = {", ".join(f"{x:g}" for x in COLLAPSE_X)} across the sets (ln T, tol {TOLERANCE['lnT']});
  C(r/L) at r/L = {", ".join(f"{x:g}" for x in SCALING_R)} (tol {TOLERANCE['C']}) and ln(S/L^2) at kL = {", ".join(f"{x:g}" for x in SCALING_KL)}
  (tol {TOLERANCE['lnS']}; only where k <= the Porod window's upper end, kmax_fraction k_max: beyond
  it the lattice shapes S) across the times after t0 of the growth window at which that field's
  L is >= {MIN_L_BOXES:g} boxes. The
  spread D (largest minus smallest value, error s_D from those two) agrees if D + 2 s_D <= tol,
  disagrees if D - 2 s_D > tol, else inconclusive; the worst abscissa decides.
- The vortex origin of the k^-4 tail of S_u (point defects of the direction field): the number of
  vortices per area times L_u^2 is constant in the growth window (ln, tol {TOLERANCE['ln_vortex']}).
- Velocity distributions: MB early = the kurtosis of the components at the first distribution time
  before t0 against 3, read by eye (tol {TOLERANCE['kurtosis']}) and exactly (tol {TOLERANCE['kurtosis_exact']}). Non-MB late = the
  kurtosis at the last distribution time, which must be after t0, differs from 3 by more than tol
  {TOLERANCE['kurtosis']}: agrees if |x - 3| - 2 s > tol, disagrees if |x - 3| + 2 s <= tol. The kurtosis of the
  homogeneous stage is reported without a verdict: kinetic theory's 3 (1 + a2(e)) holds for smooth
  particles with a constant normal restitution e, and this model's friction acts along the whole
  relative velocity (it damps the tangential part too), a collision rule for which no reference is
  derived here.
- t0 larger for smaller sigma and mu: every pair of sets that differ in sigma only or mu only;
  agrees if every difference exceeds 2 combined standard errors, disagrees if one is reversed by
  more than 2, otherwise (or without errors) inconclusive. A t0 not reached by the end of a run
  is a lower bound (t0 > t_end): it can decide one side only.
- Haff's law in the HCS (not a claim of the paper), judged by its exponent: T0/(1 + t/tau)^p is
  fitted with p free on Haff's window; p against 2 with tol {TOLERANCE['haff_p']:.3g} (half the distance to 5/3, the
  cooling of viscoelastic particles), the error being the run-to-run error and the window's
  systematic error (the largest change of p when the window's start moves by 10 % and 20 % of its
  length and its end back by 20 %) combined. A small rms residual of the p = 2 fit is not a test:
  p = 5/3 and 3/2 curves also pass rms < 0.03 on such a window.
"""

# The claims of the paper, all made for disks in 2D; in a 3D report their rows are marked TWO_D_MARK.
# Haff's law, Porod's d + n and dynamical scaling are d-dimensional expectations.
TWO_D_CLAIMS = ("alpha_early", "alpha_late", "alpha_early@elastic", "alpha_late@elastic", "theta_psi", "theta_psi@0.5",
                "theta_psi@zero", "theta_u", "theta_u@0.5", "theta_u@zero", "vortices", "mb_early",
                "mb_early_exact", "mb_late", "t0_order", "collapse_T")
TWO_D_MARK = " (2D claim)"
THREE_D_NOTE = ("The runs are in 3D (spheres in a periodic cube). The paper makes no claim about 3D; rows marked "
                "(2D claim) apply the paper's 2D statements to the 3D run. Haff's law, the Porod exponents d + n "
                "(4 for psi, 6 for u in 3D) and dynamical scaling are "
                "d-dimensional expectations; vortices are 2D defects and are not measured in 3D.")


def verdict_rules(d=2):
    """The verdict rules as printed in a report of dimension d (VERDICT_RULES in 2D)."""
    if d != 3:
        return VERDICT_RULES
    text = VERDICT_RULES
    for old, new in (
            ("ln(S/L^2)", "ln(S/L^3)"),
            (f"shells and spans a factor >= {MIN_POROD_RATIO:g}.",
             f"shells and spans a factor >= {MIN_POROD_RATIO:g}. The expected\n  exponent is d + n (n = 1 for "
             "psi, n = d for the direction u): 4 and 6 in 3D (3 and 4 in 2D, the paper's),\n  with the same tol."),
            ("- The vortex origin of the k^-4 tail", "- (2D only; not measured in 3D) The vortex origin of the k^-4 tail")):
        assert old in text, old
        text = text.replace(old, new)
    return text


READINGS = """\
- **L**: the paper's L is where C/C(0) falls to 0.25 ("decays from 1 to 0.25"); C/C(0) = 0.5 and
  the first zero are reported too (rows "reading: ...").
- **The time origin**: t is counted from the end of the elastic stage (friction on at t = 0). The
  paper does not say whether its t includes the elastic stage. Counted from its start
  (t' = t + initial.relax_time) the local exponent is alpha' = alpha t'/t (an exact transformation
  of the measured alpha and its error): the regimes of alpha are also reported under that reading
  (rows "reading: t from the start of the elastic stage"). The growth exponents under it would
  need new fits and are not yet computed.
- **The friction law**: the paper configs run the capped law (`friction.regularization = "cap"`,
  docs/friction.md); the paper's law exactly is `"none"`. Temperatures differ by ~2 % at
  mu = 0.2, dt = 5e-4 (an O(dt) effect). The claims under the paper's law need runs with
  `--set friction.regularization=none`; this report states which law its runs used.
- **Units**: see docs/analysis.md, "Units".
"""

PAPER_SLIPS = """\
- **"Haff's law T ~ t^-1"** (the paper, after Fig. 3) is wrong: Haff is t^-2. Haff's law for a homogeneous gas of
  inelastic particles with a constant restitution is T(t) = T0/(1 + t/tau)^2, i.e. T ~ t^-2 at
  t >> tau. Solid friction in this model removes a fixed fraction of the relative kinetic energy per
  collision (head-on: e = sqrt((1-mu)/(1+mu))), so Haff's law is the expected HCS behaviour, and the
  local exponent alpha = 2t/(t + tau) passes 3/2 on its way to 2. The paper's "alpha = 3/2 early"
  is probably this crossover, not a regime. Fig. 3 shows Haff's curve from our fit.
- **The t0 rule** ("the time when alpha equals 1.25") is ambiguous: alpha crosses 1.25 on the way up
  too. We take the crossing on the way down, after the maximum of alpha (summary.json crossover.rule).
- **"The frictional force becomes tangential"** as R2 -> R1 is a slip: the friction acts along the
  full relative velocity v_i - v_j (there is no rotation), which has a normal component during the
  shell overlap; it is not purely tangential.
- **The second friction coefficient** is not named in the text (only mu = 0.10); Fig. 3 shows four
  (sigma, mu) sets, so we use mu = 0.10 and 0.20.
- **"No core overlap"** at placement is not enough: pairs left inside the shell (r < R2) carry
  potential energies ~100x the kinetic energy; we place with no pair closer than R2.
- **The initial speed** v0 is not given; we use v0 = 1 (T(0) ~ 0.5 after the elastic stage).
- **"Diffusive" growth** L ~ t^1/3 is Lifshitz-Slyozov-like (diffusive growth would be t^1/2); we
  measure the exponent and report it with its error.
- **C(0) is not 1**: C_psipsi(0) = 1 - <psi>^2 (and lower for u with empty boxes); our L is read off
  C/C(0) = 1/4, the paper's "decays from 1 to 0.25".
- **Units**: the paper states its units in terms of V0 and also sets V0 = 10, which cannot both
  hold; the simulation's numbers are in the energy unit eps in which V0 = 10 eps (the paper's
  sentence and the reading taken: docs/analysis.md, "Units").
- **Figs. 6 and 8** show the scaling collapse at t = 50 and 150, before t0 (the clustered regime the
  growth law is about); we test the collapse over the times of the growth window, after t0.
"""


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


class SetReport:
    """The claims of one (sigma, mu) set, read from its summary.json and its tables."""

    def __init__(self, red, name=None):
        self.red = red
        self.s = red.summary
        self.d = dimension(self.s)      # 2, or 3 (spheres): the expectations and labels follow it
        self.name = name or red.short_label
        self.claims = self._claims()
        self.hcs_note = self.hcs_kurtosis_note()   # read here: a missing column is an error before any output

    # -- access with provenance
    def n(self, key, err_key=None) -> Number:
        v = num(lookup(self.s, key))
        e = num(lookup(self.s, err_key)) if err_key else math.nan
        return Number(v, e, f"summary.json: {key}", f"summary.json: {err_key}" if err_key else "")

    def g(self, key, default=None):
        return lookup(self.s, key, default)

    def table(self, name):
        try:
            return self.red.table(name)
        except DataError:
            return None

    def t0(self) -> Number:
        return self.n("crossover.t0", "crossover.t0_stderr")

    def t0_or_bound(self):
        """(t0, False), or (the run's end, True) when alpha has not fallen back through 1.25
        by the end of the run: then t0 is only known to be later than that."""
        t0 = self.t0()
        if math.isfinite(t0.value) or self.g("crossover.found"):
            if not self.errors_calibrated():   # the same rule as for a set's own claims
                t0 = Number(t0.value, math.nan, t0.source, t0.stderr_source)
            return t0, False
        return Number(num(self.g("system.duration")), 0.0, "summary.json: system.duration"), True

    def errors_calibrated(self):
        """Whether this set's errors may decide a verdict: they come from >= MIN_RUNS_FOR_ERRORS runs."""
        return _count(self.g("run_count")) >= MIN_RUNS_FOR_ERRORS

    # -- the claims
    def _claims(self):
        out = [self._haff()]
        out += self._alpha()
        out += self._growth()
        out += self._porod()
        out.append(self._vortices())
        out += self._scaling()
        out += self._velocity()
        skipped_t0 = self.g("skipped.crossover")
        if skipped_t0 and not self.g("crossover.found"):
            # a trajectory file: t0 and alpha are not measured at all (not "not reached")
            for c in out:
                if c.verdict == INCONCLUSIVE and ("t0" in c.why or "alpha" in c.why or "local exponent" in c.why
                                                  or "Haff" in c.why or "thermo" in c.why):
                    what = (self.g("skipped.haff") if c.key == "haff" else
                            self.g("skipped.local_exponent") if c.key.startswith("alpha") else
                            f"the claim is tested after t0; {skipped_t0}")
                    c.why = f"not measured: {what}"
        if not self.errors_calibrated():
            runs = _count(self.g("run_count"))
            for c in out:
                if c.verdict in (AGREES, DISAGREES):
                    c.why = (f"{runs} run{'s' if runs != 1 else ''}: an error from fewer than {MIN_RUNS_FOR_ERRORS} runs is not "
                             f"calibrated (one run's fit error understates the run-to-run scatter); the numbers alone "
                             f"would give {c.verdict}: {c.why}")
                    c.verdict = INCONCLUSIVE
        if self.d == 3:
            for c in out:
                if c.key in TWO_D_CLAIMS:
                    c.paper += TWO_D_MARK
        return out

    def _haff(self):
        """Haff's law judged by its exponent: T0/(1 + t/tau)^p fitted with p free on Haff's
        window (summary.json haff.exponent), against p = 2, with the window's systematic error
        (the largest change of p when the window moves) added to the run-to-run error."""
        p = self.n("haff.exponent.p", "haff.exponent.p_total_stderr")
        win = self.g("haff.window") or []
        extra = [self.n("haff.exponent.p_stderr"), self.n("haff.exponent.p_systematic"),
                 self.n("haff.tau", "haff.tau_stderr"), self.n("haff.exponent.tau_p2_systematic"),
                 self.n("haff.residual_rms_lnT"), self.n("haff.T0", "haff.T0_stderr")]
        if not self.g("haff.ok"):
            v = not_resolved(str(self.g("haff.reason", "fit failed")))
        elif self.g("haff.exponent") is None:
            v = not_resolved("summary.json has no free-exponent fit (haff.exponent: reduced by an older "
                             "granmd; run granmd analyze again)")
        elif not self.g("haff.exponent.ok"):
            v = not_resolved(str(self.g("haff.exponent.reason", "the free-exponent fit failed")))
        else:
            v = V.against(p.value, p.stderr, 2.0, TOLERANCE["haff_p"])
            v = V.Verdict(v.verdict, v.why + f" (error: run-to-run {fmt(extra[0].value, 2)} and the window's "
                                              f"systematic {fmt(extra[1].value, 2)} combined)")
        return Claim("haff", "HCS: Haff's law T0/(1+t/tau)^2, judged by p of T0/(1+t/tau)^p "
                     "(not the paper's claim; it writes t^-1)", "p = 2", p, self._window(win, "t"),
                     v.verdict, v.why, extra=extra)

    def _alpha(self):
        t0 = self.t0()
        la = self.table("local_exponent")
        am = self.n("crossover.alpha_max", "crossover.alpha_max_stderr")
        tam = num(self.g("crossover.t_alpha_max"))
        out = []
        for key, label, c, lo, hi in (
                ("alpha_early", "early: T ~ t^-3/2 (alpha = 3/2, a regime)", 1.5, 0.0,
                 t0.value if math.isfinite(t0.value) else math.inf),
                ("alpha_late", "late: T ~ t^-1 (alpha = 1, ICS)", 1.0,
                 t0.value if math.isfinite(t0.value) else math.inf, math.inf)):
            if la is None or not len(la):
                v = V.Verdict(INCONCLUSIVE, "no local_exponent.csv")
                t, a, s = [], [], []
            elif key == "alpha_late" and not self.g("crossover.found"):
                v = not_resolved("t0 not reached: " + str(self.g("crossover.reason", "")))
                t, a, s = [], [], []
            else:
                t, a, s = _column(la, "t"), _column(la, "alpha"), _column(la, "alpha_stderr")
                v = V.plateau(t, a, s, c, TOLERANCE["alpha"], PLATEAU_RATIO, lo, hi,
                              flat_tol=FLAT_FRACTION * TOLERANCE["alpha"])
            window = (f"alpha(t) for t in [{fmt(lo)}, {fmt(hi) if math.isfinite(hi) else 'the end'}] "
                      "(local_exponent.csv)")
            shown = am if key == "alpha_early" else self.n("crossover.alpha_end", "crossover.alpha_end_stderr")
            out.append(Claim(key, label, fmt(c), shown, window, v.verdict, v.why,
                             extra=[self.n("crossover.t_alpha_max"), t0] if key == "alpha_early" else [t0]))
        out[0].window += f"; shown: the maximum of alpha, at t = {fmt(tam)}"
        out[1].window += "; shown: alpha at the end"
        out += self._alpha_from_elastic_start(la)
        return out

    def _alpha_from_elastic_start(self, la):
        """The regimes under the other reading of the time origin: t' = t + t_e, counted from the
        start of the elastic stage (t_e = initial.relax_time). The measured local exponent
        transforms exactly: alpha' = -dlnT/dln t' = alpha t'/t, and so does its error; t0' is
        where alpha' falls through 1.25 after its maximum (the same rule as t0)."""
        t_e = relax_time(self)
        rows = (("alpha_early@elastic", "early: alpha = 3/2 (reading: t from the start of the elastic stage)", 1.5),
                ("alpha_late@elastic", "late: alpha = 1 (reading: t from the start of the elastic stage)", 1.0))
        if la is None or not len(la) or not math.isfinite(t_e) or t_e <= 0:
            # the rows are there whatever the data, so that every set has the same claims
            why = ("no local_exponent.csv" if la is None or not len(la) else
                   "initial.relax_time unknown (no config.toml of the runs next to this reduction)"
                   if not math.isfinite(t_e) else f"no elastic stage (initial.relax_time = {fmt(t_e)})")
            return [Claim(key, label, fmt(c), None, "", *vars(not_resolved(why)).values()) for key, label, c in rows]
        t = _column(la, "t")
        a = [ai * (ti + t_e) / ti for ti, ai in zip(t, _column(la, "alpha"))]
        s = [si * (ti + t_e) / ti for ti, si in zip(t, _column(la, "alpha_stderr"))]
        tp = [ti + t_e for ti in t]
        finite = [i for i, v in enumerate(a) if math.isfinite(v)]
        t0p = math.nan
        if finite:
            imax = max(finite, key=lambda i: a[i])
            for i in range(imax, len(a) - 1):
                if a[i] >= 1.25 > a[i + 1]:
                    t0p = tp[i] + (tp[i + 1] - tp[i]) * (a[i] - 1.25) / (a[i] - a[i + 1])
                    break
        out = []
        for key, label, c, lo, hi in (
                ("alpha_early@elastic", "early: alpha = 3/2 (reading: t from the start of the elastic stage)",
                 1.5, 0.0, t0p if math.isfinite(t0p) else math.inf),
                ("alpha_late@elastic", "late: alpha = 1 (reading: t from the start of the elastic stage)",
                 1.0, t0p, math.inf)):
            if key.startswith("alpha_late") and not math.isfinite(t0p):
                v = not_resolved("t0' not reached (alpha' does not fall through 1.25 after its maximum)")
            else:
                v = V.plateau(tp, a, s, c, TOLERANCE["alpha"], PLATEAU_RATIO, lo, hi,
                              flat_tol=FLAT_FRACTION * TOLERANCE["alpha"])
            out.append(Claim(key, label, fmt(c), None,
                             f"alpha' = alpha (t + {fmt(t_e)})/t against t' = t + {fmt(t_e)}; t0' = {fmt(t0p)}",
                             v.verdict, v.why))
        return out

    def _growth_rules(self, field_, tag):
        """(verdict or None, window text): the growth-fit resolution rules for L_<field>_<tag>."""
        key = f"growth.{field_}_{tag}"
        gw = self.g("growth.window") or [math.nan, math.nan]
        a, b = num(gw[0]), num(gw[1])
        pts = int(num(self.g(f"{key}.points")) or 0)
        window = f"t in [{fmt(a)}, {fmt(b)}], {pts} times"
        if not self.g(f"{key}.ok"):
            return not_resolved(str(self.g(f"{key}.reason", "fit failed"))), window
        t0 = self.t0().value
        if not math.isfinite(t0):
            return not_resolved("t0 not found: the clustered regime is not reached"), window
        if a < 0.99 * t0:
            return not_resolved(f"the fit window starts at t = {fmt(a)}, before t0 = {fmt(t0)}"), window
        lengths = self.table("lengths")
        col = f"L_{field_}_{tag}"
        box = num(self.g("system.cell_side"))
        if lengths is None or col not in lengths or "growth_fit" not in lengths or "t" not in lengths:
            return not_resolved(f"no {col} and growth_fit columns in lengths.csv: the times the fit used "
                                "are unknown"), window
        used = [(t, l) for t, l, f in zip(_column(lengths, "t"), _column(lengths, col), _column(lengths, "growth_fit"))
                if f == 1 and math.isfinite(l) and l > 0 and math.isfinite(t) and t > 0]
        if len(used) < MIN_GROWTH_POINTS:
            return not_resolved(f"the fit used {len(used)} analysis times (< {MIN_GROWTH_POINTS})"), window
        ta, tb = used[0][0], used[-1][0]
        L = [l for _, l in used]
        window += (f"; fitted: t = {fmt(ta)} to {fmt(tb)} (a factor {fmt(tb / ta)}), L from {fmt(L[0])} to "
                   f"{fmt(L[-1])} R1 ({fmt(L[0] / box)} to {fmt(L[-1] / box)} boxes)")
        if tb / ta < MIN_GROWTH_RATIO:
            return not_resolved(f"the fitted times span a factor {fmt(tb / ta)} < {MIN_GROWTH_RATIO:g} (t = {fmt(ta)} "
                                f"to {fmt(tb)}; the nominal window [{fmt(a)}, {fmt(b)}] is wider than the analysis "
                                "times in it)"), window
        if min(L) < MIN_L_BOXES * box:
            return not_resolved(f"L down to {fmt(min(L) / box)} boxes (< {MIN_L_BOXES:g}): the domains are not resolved"), window
        if L[-1] / L[0] < MIN_L_RANGE:
            return not_resolved(f"L grows by a factor {fmt(L[-1] / L[0])} (< {MIN_L_RANGE:g}) over the fitted times"), window
        Lend = num(self.g(f"end.L_{field_}"))
        Lbox = num(self.g("system.box_length"))
        if Lend > MAX_LENGTH_FRACTION * Lbox:
            return not_resolved(f"L at the end = {fmt(Lend)} > {MAX_LENGTH_FRACTION} L_box (finite size)"), window
        return None, window

    def _growth(self):
        out = []
        for field_, label in (("psi", "density clusters: L_psi ~ t^1/3"), ("u", "velocity domains: L_u ~ t^1/3")):
            for tag, reading in (("0.25", ""), ("0.5", " (reading: L at C/C(0) = 0.5)"),
                                 ("zero", " (reading: L at the first zero of C)")):
                key = f"growth.{field_}_{tag}"
                th = self.n(f"{key}.theta", f"{key}.theta_stderr")
                rule, window = self._growth_rules(field_, tag)
                v = rule or V.against(th.value, th.stderr, 1 / 3, TOLERANCE["theta"])
                suffix = "" if tag == "0.25" else f"@{tag}"
                out.append(Claim(f"theta_{field_}{suffix}", label + reading, "1/3", th, window, v.verdict,
                                 v.why, extra=[self.n(f"end.L_{field_}", f"end.L_{field_}_stderr"),
                                               self.n(f"{key}.amplitude")] if not suffix else []))
        return out

    def _porod(self):
        out = []
        if self.d == 3:
            rows = (("psi", V.porod_exponent("psi", 3), "Porod tail S_psi ~ k^-(d+1) = k^-4 in 3D"),
                    ("u", V.porod_exponent("u", 3), "generalised Porod tail S_u ~ k^-(d+n) = k^-6 in 3D (n = 3)"))
        else:
            rows = (("psi", 3, "Porod tail S_psi ~ k^-3"), ("u", 4, "generalised Porod tail S_u ~ k^-4"))
        for field_, c, label in rows:
            key = f"porod.{field_}"
            p = self.n(f"{key}.p", f"{key}.p_stderr")
            kw = self.g(f"{key}.k_window") or [math.nan, math.nan]
            pts = int(num(self.g(f"{key}.points")) or 0)
            if not self.g(f"{key}.ok"):
                v = not_resolved(str(self.g(f"{key}.reason", "fit failed")))
            elif pts < MIN_POROD_POINTS:
                v = not_resolved(f"{pts} k shells in the window (< {MIN_POROD_POINTS})")
            elif not (num(kw[0]) > 0 and num(kw[1]) / num(kw[0]) >= MIN_POROD_RATIO):
                v = not_resolved(f"the k window spans less than a factor {MIN_POROD_RATIO:g}")
            else:
                v = V.against(p.value, p.stderr, c, TOLERANCE["porod"])
            out.append(Claim(f"porod_{field_}", label, str(c), p,
                             f"t = {fmt(num(self.g(f'{key}.time')))}, k in [{fmt(num(kw[0]))}, {fmt(num(kw[1]))}] 1/R1, {pts} shells",
                             v.verdict, v.why, extra=[self.n(f"{key}.late_window_mean", f"{key}.late_window_stderr")]))
        return out

    def _window_rows(self, field_):
        """Rows of lengths.csv in the growth window, after t0, where L_<field>_0.25 passes the
        resolution rule (>= MIN_L_BOXES boxes): (index, step, t)."""
        lengths = self.table("lengths")
        if lengths is None or "growth_fit" not in lengths:
            return []
        t0 = self.t0().value
        box = num(self.g("system.cell_side"))
        rows = []
        for i, (step, t, f) in enumerate(zip(_column(lengths, "step"), _column(lengths, "t"),
                                             _column(lengths, "growth_fit"))):
            if f != 1 or not (math.isfinite(t0) and t >= 0.99 * t0):
                continue
            L = float(lengths[f"L_{field_}_0.25"][i])
            if math.isfinite(L) and L >= MIN_L_BOXES * box:
                rows.append((i, int(step), t))
        return rows

    def _vortices(self):
        label = "k^-4 from vortices: vortex density ~ L_u^-2"
        why_not = vortices_not_measured(self.s)
        if why_not:
            return Claim("vortices", label, "n_v L_u^2 const", None, "", INCONCLUSIVE, why_not)
        lengths = self.table("lengths")
        rows = self._window_rows("u")
        if lengths is None or "vortex_density" not in lengths:
            return Claim("vortices", label, "n_v L_u^2 const", None, "", INCONCLUSIVE, "no vortex counts in lengths.csv")
        if len(rows) < 2:
            return Claim("vortices", label, "n_v L_u^2 const", None, "growth window after t0",
                         *vars(not_resolved("fewer than two resolved times after t0 in the growth window")).values())
        vals, errs = [], []
        for i, _, _ in rows:
            nv, snv = float(lengths["vortex_density"][i]), float(lengths["vortex_density_stderr"][i])
            L, sL = float(lengths["L_u_0.25"][i]), float(lengths["L_u_0.25_stderr"][i])
            if nv > 0 and L > 0:
                vals.append(math.log(nv * L * L))
                errs.append(math.hypot(snv / nv, 2 * sL / L))
        v = V.collapse(vals, errs, TOLERANCE["ln_vortex"], "times")
        t_a, t_b = rows[0][2], rows[-1][2]
        return Claim("vortices", label, "n_v L_u^2 const", None,
                     f"ln(n_v L_u^2) at {len(vals)} times, t in [{fmt(t_a)}, {fmt(t_b)}]", v.verdict, v.why)

    def _scaling(self):
        out = []
        for field_, fig in (("psi", "6"), ("u", "8")):
            rows = self._window_rows(field_)
            tests_c, tests_s = [], []
            if len(rows) >= 2:
                curves_c = [self.table(frame_name(step, f"{field_}/correlation")) for _, step, _ in rows]
                curves_s = [self.table(frame_name(step, f"{field_}/structure_factor")) for _, step, _ in rows]
                for x in SCALING_R:
                    vals, errs = [], []
                    for c in curves_c:
                        if c is None:
                            continue
                        vals.append(_interp(x, _column(c, "r_over_L"), _column(c, "C")))
                        errs.append(_interp(x, _column(c, "r_over_L"), _column(c, "C_stderr")))
                    tests_c.append(V.collapse(vals, errs, TOLERANCE["C"], f"times at r/L = {x:g}"))
                # Only k below the Porod window's upper end (kmax_fraction * k_max): beyond it the
                # lattice, not the domains, shapes S(k).
                k_cap = num((self.g(f"porod.{field_}.k_window") or [math.nan, math.nan])[1])
                for x in SCALING_KL:
                    vals, errs = [], []
                    for c in curves_s:
                        if c is None:
                            continue
                        kl, k = _column(c, "kL"), _column(c, "k")
                        L_here = next((a / b for a, b in zip(kl, k) if b > 0 and math.isfinite(a / b)), math.nan)
                        if math.isfinite(k_cap) and not (x / L_here <= k_cap):
                            continue
                        sl = _column(c, f"S_over_L{self.d}")
                        rel = [se / s if s > 0 else math.nan for s, se in zip(_column(c, "S"), _column(c, "S_stderr"))]
                        y = _interp(x, kl, [math.log(v) if v > 0 else math.nan for v in sl])
                        vals.append(y)
                        errs.append(_interp(x, kl, rel))
                    if len([v for v in vals if math.isfinite(v)]) >= 2:  # else kL is beyond the resolved k
                        tests_s.append(V.collapse(vals, errs, TOLERANCE["lnS"], f"times at kL = {x:g}"))
            if len(rows) < 2:
                vc = vs = not_resolved("fewer than two resolved times after t0 in the growth window")
            elif all(c is None for c in curves_c) and all(c is None for c in curves_s):
                vc = vs = not_resolved(f"the reduction directory holds no per-time curves ({field_}/correlation, "
                                       f"{field_}/structure_factor: analysis.h5 or curves/*.csv)")
            else:
                vc = V.worst(tests_c)
                vs = V.worst(tests_s) if tests_s else not_resolved(
                    "no kL of the test inside the resolved k range at two or more times")
            window = (f"{len(rows)} times in [{fmt(rows[0][2])}, {fmt(rows[-1][2])}]" if rows else "growth window after t0")
            out.append(Claim(f"scaling_C_{field_}", f"dynamical scaling: C_{field_}(r/L) collapses (Fig. {fig}a)",
                             "collapse", None, window, vc.verdict, vc.why))
            out.append(Claim(f"scaling_S_{field_}", f"dynamical scaling: S_{field_}(kL)/L^{self.d} collapses (Fig. {fig}b)",
                             "collapse", None, window, vs.verdict, vs.why))
        return out

    def _velocity(self):
        at = self.g("velocity.at") or []
        t0 = self.t0().value
        out = []
        if not at:
            for key, label in (("mb_early", "early: Maxwell-Boltzmann velocities"),
                               ("mb_early_exact", "early: Maxwell-Boltzmann velocities (reading: exactly)"),
                               ("mb_late", "late: deviations from MB in the tails")):
                out.append(Claim(key, label, "kurtosis 3", None, "", INCONCLUSIVE, "no distribution times in summary.json"))
            return out
        k0 = self.n("velocity.at.0.kurtosis", "velocity.at.0.kurtosis_stderr")
        tk0 = num(self.g("velocity.at.0.time"))
        early_ok = not (math.isfinite(t0) and tk0 >= t0)
        for key, label, tol in (("mb_early", "early: Maxwell-Boltzmann velocities", TOLERANCE["kurtosis"]),
                                ("mb_early_exact", "early: Maxwell-Boltzmann velocities (reading: exactly)",
                                 TOLERANCE["kurtosis_exact"])):
            v = V.against(k0.value, k0.stderr, 3.0, tol) if early_ok else \
                not_resolved(f"the first distribution time {fmt(tk0)} is after t0 = {fmt(t0)}")
            out.append(Claim(key, label, "kurtosis 3", k0, f"t = {fmt(tk0)}", v.verdict, v.why,
                             extra=[self.n("velocity.at.0.tail_weight")] if key == "mb_early" else []))
        last = len(at) - 1
        kl = self.n(f"velocity.at.{last}.kurtosis", f"velocity.at.{last}.kurtosis_stderr")
        tkl = num(self.g(f"velocity.at.{last}.time"))
        if not self.g("crossover.found"):
            v = not_resolved("the run does not reach the clustered state (t0 not found)")
        elif math.isfinite(tkl) and tkl < t0:
            v = not_resolved(f"the last distribution time {fmt(tkl)} is before t0 = {fmt(t0)}")
        else:
            v = V.differs(kl.value, kl.stderr, 3.0, TOLERANCE["kurtosis"])
        out.append(Claim("mb_late", "late: deviations from MB in the tails", "kurtosis != 3", kl,
                         f"t = {fmt(tkl)}", v.verdict, v.why, extra=[self.n(f"velocity.at.{last}.tail_weight")]))
        return out

    def hcs_kurtosis_note(self):
        """The kurtosis in the homogeneous stage, measured, with no verdict: the kinetic-theory
        value 3 (1 + a2(e)) is for smooth particles with a constant normal restitution, and this
        collision rule is another (docs/analysis.md, "The homogeneous cooling state")."""
        vs = self.table("velocity_stats")
        hw = self.g("haff.window") or [math.nan, math.nan]
        if vs is None or not len(vs) or not self.g("haff.ok"):
            return ""
        t_end = num(hw[1])
        kurt, kurt_se = _column(vs, "kurtosis"), _column(vs, "kurtosis_stderr")  # a missing column is an error
        rows = [i for i, t in enumerate(_column(vs, "t")) if math.isfinite(t) and num(hw[0]) <= t <= t_end]
        if not rows:
            return ""
        i = rows[-1]
        k, sk = kurt[i], kurt_se[i]
        return (f"{self.red.label}: kurtosis {fmt_number(Number(k, sk))} at t = {fmt(float(vs['t'][i]))}, the end of "
                f"Haff's window (velocity_stats.csv).")

    @staticmethod
    def _window(w, var):
        if not w or len(w) < 2:
            return ""
        return f"{var} in [{fmt(num(w[0]))}, {fmt(num(w[1]))}]"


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


def relax_time(s):
    """initial.relax_time of the runs: summary.json system.relax_time, else the set's first run's
    config.toml; NaN if unknown."""
    known = num(s.g("system.relax_time"))
    if math.isfinite(known):
        return known
    run = s.red.first_run()
    try:
        return float(read_config(run / "config.toml")["initial"]["relax_time"]) if run else math.nan
    except (DataError, KeyError, TypeError, ValueError):
        return math.nan


def friction_law(s):
    """friction.regularization of the set's first run (config.toml), or why it is unknown."""
    run = s.red.first_run()
    try:
        return str(read_config(run / "config.toml")["friction"]["regularization"]) if run else "unknown (runs not found)"
    except (DataError, KeyError):
        return "unknown (no config.toml)"


def temperature_collapse(sets):
    """Fig. 3: T(t)/T(0) against t/t0 is one curve for every (sigma, mu) set."""
    label = _cross_label(sets, "T(t)/T(0) against t/t0 collapses for all sets (Fig. 3)")
    curves = []
    for s in sets:
        tab = s.table("temperature")
        if tab is None or not s.g("crossover.found") or "t_over_t0" not in tab:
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
        runs = _count(s.g("run_count"))
        n = _count(s.g("system.N"))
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


# ------------------------------------------------------------------------ output --
def cell(text):
    """Table-cell text: no line breaks, no bare pipes."""
    return str(text).replace("\n", " ").replace("|", "\\|")


def _cell(c: Claim):
    return f"{fmt_number(c.measured)}: **{c.verdict}**" if c.measured else f"**{c.verdict}**"


def build(sets, out_dir, figures, title, preset=None, set_figure_dirs=None, not_drawn=None):
    """Writes report.md, report.html and report.json into out_dir; returns the path of report.md.

    sets: [SetReport], the first is the primary set; figures: [(file stem, caption)] present in
    out_dir (PNG and PDF); set_figure_dirs: {set name: relative dir} for the other sets' figures;
    not_drawn: [(file stem, caption, reason)] of the figures that do not apply (vortices in 3D)."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    primary = sets[0]
    dim = primary.d   # 3: the 3D note, verdict rules and report.json key
    order = t0_ordering(sets)
    collapse_T = temperature_collapse(sets)
    now = _dt.datetime.now().strftime("%Y-%m-%d %H:%M")
    md = []
    md.append(f"# {title}\n")
    md.append("Reproduction of Das, Puri & Schwartz, *Clustering and velocity distributions in granular "
              "gases cooling by solid friction* (arXiv:1609.01114), by granmd. Every number below is read "
              "from the summary.json of a `granmd analyze` reduction (see \"Numbers and where they come "
              "from\"); the verdicts follow the rules at the end.\n")
    md.append(f"- generated {now}" + (f", preset `{preset}`" if preset else ""))
    md.append(f"- granmd {primary.g('granmd_version', '?')} (git {primary.g('git_revision', '?')})")
    for s in sets:
        md.append(f"- {s.red.label}: box {fmt(num(s.g('system.box_length')))} R1, lattice "
                  f"{int(num(s.g('system.lattice_M')) or 0)}^{s.d} (box side {fmt(num(s.g('system.cell_side')))} R1), "
                  + (f"t up to {fmt(num(s.g('system.duration')))}" if math.isfinite(num(s.g('system.duration')))
                     else f"t up to {fmt(num(s.g('end.time')))} (the last frame)") + f"; `{s.red.dir}`")
    md.append("")

    md.append("## What this report can decide\n")
    for line in decidable(sets, (order, collapse_T)):
        md.append(f"- {line}")
    md.append("")

    # at a glance
    md.append("## Verdicts at a glance\n")
    md.append("| claim of the paper | paper | " + " | ".join(s.red.short_label for s in sets) + " |")
    md.append("|---|---|" + "---|" * len(sets))
    for i, c in enumerate(primary.claims):
        md.append(f"| {c.paper} | {c.expected} | " + " | ".join(_cell(s.claims[i]) for s in sets) + " |")
    for cross in (order, collapse_T):
        cells = [f"**{cross.verdict}** (across the sets)"] + ["—"] * (len(sets) - 1)
        md.append(f"| {cross.paper} | {cross.expected} | " + " | ".join(cells) + " |")
    md.append("")
    if dim == 3:
        md.append(THREE_D_NOTE + "\n")
    md.append(f"t0 ordering: {order.why}\n")
    md.append(f"Collapse of T(t)/T(0) against t/t0: "
              f"{collapse_T.window + ': ' if collapse_T.window else ''}{collapse_T.why}\n")
    notes = [s_.hcs_note for s_ in sets if s_.hcs_note]
    if notes:
        md.append("The kurtosis of the homogeneous stage, measured and not judged (kinetic theory's 3 (1 + a2(e)) "
                  "is for smooth particles with a constant normal restitution; this model's friction acts along the "
                  "whole relative velocity, a collision rule for which no reference is derived here): "
                  + " ".join(notes) + "\n")

    # details
    for s in sets:
        md.append(f"## {s.red.label}\n")
        md.append("| claim | paper | measured | window | verdict | why |")
        md.append("|---|---|---|---|---|---|")
        for c in s.claims:
            md.append(f"| {cell(c.paper)} | {cell(c.expected)} | {fmt_number(c.measured)} | {cell(c.window)} | "
                      f"**{c.verdict}** | {cell(c.why)} |")
        md.append("")
        other = [("growth window rule", s.g("growth.window_rule", "")),
                 ("Haff window rule", s.g("haff.window_rule", "")),
                 ("errors", s.g("errors", ""))]
        for k, v in other:
            if v:
                md.append(f"- {k}: {v}")
        md.append("")

    # figures
    md.append("## Figures\n")
    md.append(f"Figures of {primary.red.label} (PNG; PDF next to each).\n")
    for stem, caption in figures:
        md.append(f"### {stem}\n\n{caption}.\n\n![{stem}]({stem}.png)\n")
    for stem, caption, why in not_drawn or []:
        md.append(f"### {stem}\n\n{caption}: not drawn, {why}.\n")
    if set_figure_dirs:
        md.append("Figures of the other sets:\n")
        for name, d in set_figure_dirs.items():
            md.append(f"- {name}: " + ", ".join(f"[{stem}]({d}/{stem}.png)" for stem, _ in figures))
        md.append("")

    md.append("## Where the paper is mistaken or ambiguous\n")
    md.append(PAPER_SLIPS)
    md.append("## Readings of the paper\n")
    md.append("Where a reasonable reading of the paper differs, the claim is reported under each reading "
              "that this report computes (rows marked \"reading\"):\n")
    md.append(READINGS)
    laws = sorted({friction_law(s_) for s_ in sets})
    md.append(f"The runs of this report use the friction law(s): {', '.join(laws)}.\n")
    md.append("## Verdict rules\n")
    md.append(verdict_rules(dim))

    # sources
    md.append("## Numbers and where they come from\n")
    md.append("Values to 10 significant digits; `file: key` is where each was read (summary.json keys "
              "are paths into its objects; `velocity.at.0` is the first distribution time).\n")
    md.append("| set | claim | value | read from | standard error | read from |")
    md.append("|---|---|---|---|---|---|")
    for s in sets:
        for c in s.claims:
            for n_ in ([c.measured] if c.measured else []) + list(c.extra):
                if n_ is None or not n_.source:
                    continue
                md.append(f"| {s.red.short_label} | {c.key} | {exact(n_.value)} | `{n_.source}` | "
                          f"{exact(n_.stderr)} | " + (f"`{n_.stderr_source}`" if n_.stderr_source else "") + " |")
    md.append("")
    md.append("Summary files: " + ", ".join(f"`{s.red.dir / 'summary.json'}`" for s in sets) + "\n")

    text = "\n".join(md) + "\n"
    atomic.write_text(out_dir / "report.md", text)
    atomic.write_text(out_dir / "report.html", _html(title, text))
    js = {"title": title, "preset": preset, "generated": now, "sets": []}
    if dim == 3:  # (absent: 2D, as summary.json system.dimension; 2D report.json is unchanged)
        js["dimension"] = dim
    for s in sets:
        js["sets"].append({"label": s.red.short_label, "dir": str(s.red.dir),
                           **({"dimension": s.d} if s.d == 3 else {}), "claims": [
            {"key": c.key, "paper": c.paper, "expected": c.expected,
             "value": None if not c.measured or not math.isfinite(c.measured.value) else c.measured.value,
             "stderr": None if not c.measured or not math.isfinite(c.measured.stderr) else c.measured.stderr,
             "source": c.measured.source if c.measured else "", "window": c.window,
             "verdict": c.verdict, "why": c.why} for c in s.claims]})
    js["t0_ordering"] = {"verdict": order.verdict, "why": order.why}
    js["collapse_T"] = {"verdict": collapse_T.verdict, "why": collapse_T.why}
    if not_drawn:
        js["not_drawn"] = {stem: why for stem, _, why in not_drawn}
    atomic.write_text(out_dir / "report.json", json.dumps(js, indent=1))
    return out_dir / "report.md"


# ------------------------------------------------------------- markdown -> HTML --
STYLE = ("body{font-family:sans-serif;max-width:1150px;margin:2em auto;line-height:1.4;color:#222}"
         "table{border-collapse:collapse;margin:0.5em 0;font-size:0.9em}td,th{border:1px solid #bbb;"
         "padding:3px 6px;vertical-align:top}th{background:#eee}img{max-width:100%;border:1px solid #ddd}"
         "code{background:#f3f3f3;padding:0 3px}.agree{color:#17702a}.disagree{color:#b01c1c}"
         ".unres{color:#8a6d00}")
VERDICT_CLASS = {AGREES: "agree", DISAGREES: "disagree", INCONCLUSIVE: "unres"}


class _ReportHtml(markdown.Extension):
    """report.md is text, not HTML: '<psi>' is shown, not passed through as a tag, and a wrapped
    line that begins with '>=' stays text, not a block quote (the report has none); a bold
    verdict word gets its colour (VERDICT_CLASS)."""

    class _Verdicts(markdown.treeprocessors.Treeprocessor):
        def run(self, root):
            for el in root.iter("strong"):
                if el.text in VERDICT_CLASS and not len(el):
                    el.set("class", VERDICT_CLASS[el.text])

    def extendMarkdown(self, md):
        md.preprocessors.deregister("html_block")
        md.inlinePatterns.deregister("html")
        md.parser.blockprocessors.deregister("quote")
        md.treeprocessors.register(self._Verdicts(md), "verdicts", 0)


def _html(title, md):
    """report.md as a complete HTML page (python3-markdown, with its tables extension)."""
    body = markdown.markdown(md, extensions=["tables", _ReportHtml()])
    return ("<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\">\n"
            f"<title>{html.escape(title)}</title>\n<style>{STYLE}</style>\n</head><body>\n"
            f"{body}\n</body></html>\n")
