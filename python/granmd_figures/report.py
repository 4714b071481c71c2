"""report.md and report.html: the paper's claims, our numbers, verdicts (docs/reproduce.md).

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
import re
from dataclasses import dataclass, field
from pathlib import Path

from . import atomic
from .data import DataError, lookup, num

AGREES, DISAGREES, UNRESOLVED = "agrees", "disagrees", "not resolved at this size"

# Tolerances: the resolution of the paper's own claims (exponents read off log-log plots against
# a guide line, distributions compared by eye). Agreement within 2 standard errors *or* within the
# tolerance counts as agreement; a deviation beyond both is a disagreement.
TOLERANCE = {"alpha": 0.10, "theta": 0.03, "porod": 0.30, "kurtosis": 0.10}
# Largest standard error with which a claim can still be decided.
MAX_STDERR = {"alpha": 0.15, "theta": 0.08, "porod": 0.6, "kurtosis": 0.3}
# Windows: the paper's own late window (t0 ~ 180 to 500 at sigma = 0.30, mu = 0.10) spans a factor
# ~2.8 in t, so a window of a factor 2.5 is taken as the least that tests its claims.
MIN_GROWTH_POINTS, MIN_GROWTH_RATIO = 6, 2.5     # growth window: >= 6 times, t_end / t_start >= 2.5
MIN_POROD_POINTS, MIN_POROD_RATIO = 5, 2.0       # Porod window: >= 5 k shells, k_max / k_min >= 2
MAX_UNRESOLVED_FRACTION = 0.25                   # of the fitted lengths below one box side
MAX_LENGTH_FRACTION = 0.25                       # L at the end over the box side L_box
LATE_ALPHA_MIN_RATIO = 2.5                       # t_last / t0 for the late exponent
HAFF_MAX_RMS = 0.03                              # rms residual of ln T for "Haff describes the HCS"

VERDICT_RULES = f"""\
- A measured number x with standard error s is compared with the paper's value c.
  **agrees** if |x - c| <= max(2 s, tol); **disagrees** if |x - c| > 2 s and |x - c| > tol;
  **not resolved at this size** if x is missing (the fit failed, or the window is empty), if
  s > s_max, or if the window the number comes from is too short (below). The tolerances tol are
  the resolution of the paper's own claims (exponents read off log-log plots against a guide
  line): tol = {TOLERANCE['alpha']} for alpha, {TOLERANCE['theta']} for the growth exponent theta,
  {TOLERANCE['porod']} for the Porod exponent p, {TOLERANCE['kurtosis']} for the kurtosis;
  s_max = {MAX_STDERR['alpha']}, {MAX_STDERR['theta']}, {MAX_STDERR['porod']}, {MAX_STDERR['kurtosis']}.
- s is the jackknife (or run-to-run) standard error over the runs when there are several runs.
  With one run, the fits' own standard errors are used (theta, p, tau); where one run has no
  error (alpha, kurtosis) the verdict is decided on the tolerance alone and says so.
- Growth exponents (L ~ t^theta): not resolved if the fit window has fewer than
  {MIN_GROWTH_POINTS} analysis times or spans less than a factor {MIN_GROWTH_RATIO:g} in t (the paper's own late
  window, t0 ~ 180 to 500 at sigma = 0.30, mu = 0.10, is a factor 2.8), if more than
  {int(MAX_UNRESOLVED_FRACTION * 100)}% of the fitted lengths are below one coarse-graining box
  (summary.json's warning), or if L at the end exceeds {MAX_LENGTH_FRACTION} of the box side (finite size).
- Porod exponents: not resolved if the k window holds fewer than {MIN_POROD_POINTS} shells or spans less
  than a factor {MIN_POROD_RATIO:g} in k.
- alpha = 3/2 early: x = the maximum of the local exponent alpha(t) (a plateau at 3/2 would make the
  maximum 3/2). alpha = 1 late: x = alpha at the end of the run; not resolved unless t0 was found and
  the run lasts at least {LATE_ALPHA_MIN_RATIO:g} t0.
- MB early: x = kurtosis of the velocity components at the first distribution time, c = 3.
  Non-MB late: at the last distribution time; agrees if |x - 3| > max(2 s, tol), disagrees if
  |x - 3| <= tol with 2 s < tol, otherwise not resolved; not resolved if the run never reaches t0.
- t0 larger for smaller sigma and mu: every pair of sets that differ in one of sigma, mu only
  must be ordered that way; agrees if every difference exceeds 2 combined standard errors,
  disagrees if one is reversed by more than 2, otherwise not resolved.
- Haff's law in the HCS (not a claim of the paper; physics-notes): agrees if the fit converged and the
  rms residual of ln T in its window is below {HAFF_MAX_RMS}.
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
    verdict: str = UNRESOLVED
    why: str = ""
    extra: list = field(default_factory=list)   # further Numbers shown in the sources table


# ------------------------------------------------------------------- formatting --
def fmt(v, digits=4):
    if v is None or not math.isfinite(v):
        return "n/a"
    if v != 0 and (abs(v) >= 1e5 or abs(v) < 1e-3):
        return f"{v:.{digits - 1}e}"
    return f"{v:.{digits}g}"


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


# ------------------------------------------------------------------------ rules --
def compare(x: Number | None, c: float, kind: str, extra_unresolved: str = ""):
    """(verdict, why) for a number against the paper's value c (rules in VERDICT_RULES)."""
    if x is None or not math.isfinite(x.value):
        return UNRESOLVED, extra_unresolved or "no measured value"
    if extra_unresolved:
        return UNRESOLVED, extra_unresolved
    tol, smax = TOLERANCE[kind], MAX_STDERR[kind]
    d = abs(x.value - c)
    s = x.stderr
    if math.isfinite(s):
        if s > smax:
            return UNRESOLVED, f"standard error {fmt(s, 2)} > {smax}"
        if d <= max(2 * s, tol):
            how = "within 2 s.e." if d <= 2 * s else f"within the tolerance {tol}"
            return AGREES, f"|x - {c:g}| = {fmt(d, 2)}, {how}"
        return DISAGREES, f"|x - {c:g}| = {fmt(d, 2)} > 2 s.e. = {fmt(2 * s, 2)} and > tol = {tol}"
    if d <= tol:
        return AGREES, f"|x - {c:g}| = {fmt(d, 2)} <= tol = {tol} (no error estimate: decided on the tolerance alone)"
    return DISAGREES, f"|x - {c:g}| = {fmt(d, 2)} > tol = {tol} (no error estimate: decided on the tolerance alone)"


class SetReport:
    """The claims of one (sigma, mu) set, read from its summary.json."""

    def __init__(self, red, name=None):
        self.red = red
        self.s = red.summary
        self.name = name or red.short_label
        self.claims = self._claims()

    # -- access with provenance
    def n(self, key, err_key=None) -> Number:
        v = num(lookup(self.s, key))
        e = num(lookup(self.s, err_key)) if err_key else math.nan
        return Number(v, e, f"summary.json: {key}", f"summary.json: {err_key}" if err_key else "")

    def g(self, key, default=None):
        return lookup(self.s, key, default)

    def _alpha_row(self, t):
        """The local_exponent.csv row nearest to t: (t_row, alpha, alpha_stderr) - read, not computed."""
        try:
            la = self.red.table("local_exponent.csv")
        except DataError:
            return None
        if not len(la) or not math.isfinite(t):
            return None
        import numpy as np

        j = int(np.argmin(np.abs(la["t"] - t)))
        return float(la["t"][j]), float(la["alpha"][j]), float(la["alpha_stderr"][j]), j

    # -- the claims
    def _claims(self):
        out = []
        K = int(num(self.g("run_count", 1)) or 1)
        t0 = self.n("crossover.t0", "crossover.t0_stderr")
        t_end = num(self.g("system.duration"))

        # Haff (physics-notes, not the paper)
        haff = self.n("haff.tau", "haff.tau_stderr")
        rms = self.n("haff.residual_rms_lnT")
        win = self.g("haff.window") or []
        if self.g("haff.ok"):
            v = (AGREES, f"rms residual of ln T = {fmt(rms.value, 2)} < {HAFF_MAX_RMS}") if rms.value < HAFF_MAX_RMS \
                else (DISAGREES, f"rms residual of ln T = {fmt(rms.value, 2)} >= {HAFF_MAX_RMS}")
        else:
            v = (UNRESOLVED, self.g("haff.reason", "fit failed"))
        out.append(Claim("haff", "HCS: Haff's law T0/(1+t/tau)^2 (physics-notes; the paper writes t^-1)",
                         "tau (fit)", haff, self._window(win, "t"), *v, extra=[rms, self.n("haff.T0", "haff.T0_stderr")]))

        # alpha = 3/2 early
        am = self.n("crossover.alpha_max", "crossover.alpha_max_stderr")
        tam = num(self.g("crossover.t_alpha_max"))
        if not math.isfinite(am.stderr) and K > 1:
            row = self._alpha_row(tam)
            if row:
                am.stderr = row[2]
                am.stderr_source = f"local_exponent.csv: alpha_stderr, row {row[3]} (t = {row[0]:.4g})"
        v = compare(am, 1.5, "alpha")
        out.append(Claim("alpha_early", "early: T ~ t^-3/2 (alpha = 3/2, HCS)", "3/2", am,
                         f"maximum of alpha(t), at t = {fmt(tam)}", *v,
                         extra=[self.n("crossover.t_alpha_max")]))

        # alpha = 1 late
        ae = self.n("crossover.alpha_end", "crossover.alpha_end_stderr")
        t_ae = num(self.g("crossover.t_alpha_end"))
        if not math.isfinite(ae.value):
            try:
                la = self.red.table("local_exponent.csv")
                if len(la):
                    j = len(la) - 1
                    ae = Number(float(la["alpha"][j]), float(la["alpha_stderr"][j]),
                                f"local_exponent.csv: alpha, last row (t = {float(la['t'][j]):.4g})",
                                "local_exponent.csv: alpha_stderr, last row")
                    t_ae = float(la["t"][j])
            except DataError:
                pass
        why = ""
        if not self.g("crossover.found"):
            why = "t0 not reached: " + str(self.g("crossover.reason", ""))
        elif math.isfinite(t_end) and t_end < LATE_ALPHA_MIN_RATIO * t0.value:
            why = f"the run ends at t = {fmt(t_end)} < {LATE_ALPHA_MIN_RATIO:g} t0 = {fmt(LATE_ALPHA_MIN_RATIO * t0.value)}"
        v = compare(ae, 1.0, "alpha", why)
        out.append(Claim("alpha_late", "late: T ~ t^-1 (alpha = 1, ICS)", "1", ae,
                         f"alpha at t = {fmt(t_ae)}; t0 = {fmt_number(t0)}", *v, extra=[t0]))

        # growth
        gw = self.g("growth.window") or [math.nan, math.nan]
        for field_, label in (("psi", "density clusters: L_psi ~ t^1/3"), ("u", "velocity domains: L_u ~ t^1/3")):
            key = f"growth.{field_}_0.25"
            th = self.n(f"{key}.theta", f"{key}.theta_stderr")
            pts = int(num(self.g(f"{key}.points")) or 0)
            why = ""
            if not self.g(f"{key}.ok"):
                why = str(self.g(f"{key}.reason", "fit failed"))
            else:
                a, b = num(gw[0]), num(gw[1])
                warn = str(self.g(f"{key}.warning", "") or "")
                m = re.search(r"(\d+) of the (\d+) fitted lengths are below one box side", warn)
                if pts < MIN_GROWTH_POINTS:
                    why = f"{pts} analysis times in the window (< {MIN_GROWTH_POINTS})"
                elif not (a > 0 and b / a >= MIN_GROWTH_RATIO):
                    why = f"the window [{fmt(a)}, {fmt(b)}] spans less than a factor {MIN_GROWTH_RATIO:g}"
                elif m and int(m.group(1)) > MAX_UNRESOLVED_FRACTION * int(m.group(2)):
                    why = f"{m.group(1)} of {m.group(2)} fitted lengths are below one box side (unresolved domains)"
                elif warn and not m:
                    why = "summary.json warns: " + warn
                else:
                    Lend = num(self.g(f"end.L_{field_}"))
                    Lbox = num(self.g("system.box_length"))
                    if Lend > MAX_LENGTH_FRACTION * Lbox:
                        why = f"L at the end = {fmt(Lend)} > {MAX_LENGTH_FRACTION} L_box = {fmt(MAX_LENGTH_FRACTION * Lbox)} (finite size)"
            v = compare(th, 1 / 3, "theta", why)
            out.append(Claim(f"theta_{field_}", label, "1/3", th,
                             f"t in [{fmt(num(gw[0]))}, {fmt(num(gw[1]))}], {pts} times", *v,
                             extra=[self.n(f"end.L_{field_}", f"end.L_{field_}_stderr"), self.n(f"{key}.amplitude")]))

        # Porod
        for field_, c, label in (("psi", 3, "Porod tail S_psi ~ k^-3"), ("u", 4, "generalised Porod tail S_u ~ k^-4")):
            key = f"porod.{field_}"
            p = self.n(f"{key}.p", f"{key}.p_stderr")
            kw = self.g(f"{key}.k_window") or [math.nan, math.nan]
            pts = int(num(self.g(f"{key}.points")) or 0)
            why = ""
            if not self.g(f"{key}.ok"):
                why = str(self.g(f"{key}.reason", "fit failed"))
            elif pts < MIN_POROD_POINTS:
                why = f"{pts} k shells in the window (< {MIN_POROD_POINTS})"
            elif not (num(kw[0]) > 0 and num(kw[1]) / num(kw[0]) >= MIN_POROD_RATIO):
                why = f"the k window spans less than a factor {MIN_POROD_RATIO:g}"
            v = compare(p, c, "porod", why)
            out.append(Claim(f"porod_{field_}", label, str(c), p,
                             f"t = {fmt(num(self.g(f'{key}.time')))}, k in [{fmt(num(kw[0]))}, {fmt(num(kw[1]))}] 1/R1, {pts} shells",
                             *v, extra=[self.n(f"{key}.late_window_mean", f"{key}.late_window_stderr")]))

        # velocity distributions
        at = self.g("velocity.at") or []
        if at:
            k0 = self.n("velocity.at.0.kurtosis", "velocity.at.0.kurtosis_stderr")
            tk0 = num(self.g("velocity.at.0.time"))
            v = compare(k0, 3.0, "kurtosis")
            out.append(Claim("mb_early", "early: Maxwell-Boltzmann velocities", "kurtosis 3", k0,
                             f"t = {fmt(tk0)}", *v, extra=[self.n("velocity.at.0.tail_weight")]))
            last = len(at) - 1
            kl = self.n(f"velocity.at.{last}.kurtosis", f"velocity.at.{last}.kurtosis_stderr")
            tkl = num(self.g(f"velocity.at.{last}.time"))
            v = self._non_mb(kl, t0, tkl)
            out.append(Claim("mb_late", "late: deviations from MB in the tails", "kurtosis != 3", kl,
                             f"t = {fmt(tkl)}", *v, extra=[self.n(f"velocity.at.{last}.tail_weight")]))
        else:
            out.append(Claim("mb_early", "early: Maxwell-Boltzmann velocities", "kurtosis 3", None, "",
                             UNRESOLVED, "no distribution times in summary.json"))
            out.append(Claim("mb_late", "late: deviations from MB in the tails", "kurtosis != 3", None, "",
                             UNRESOLVED, "no distribution times in summary.json"))

        out.append(Claim("scaling", "dynamical scaling: C(r/L) collapses", "collapse", None,
                         "Figs. 6a and 8a", UNRESOLVED, "no quantitative test in summary.json: judge the figures"))
        return out

    def _non_mb(self, x, t0, t_last):
        if x is None or not math.isfinite(x.value):
            return UNRESOLVED, "no measured value"
        if not self.g("crossover.found"):
            return UNRESOLVED, "the run does not reach the clustered state (t0 not found)"
        if math.isfinite(t_last) and math.isfinite(t0.value) and t_last < t0.value:
            return UNRESOLVED, f"the last distribution time {fmt(t_last)} is before t0 = {fmt(t0.value)}"
        tol = TOLERANCE["kurtosis"]
        d = abs(x.value - 3.0)
        s = x.stderr
        side = "heavier" if x.value > 3 else "lighter"
        if math.isfinite(s):
            if d > max(2 * s, tol):
                return AGREES, f"|kurtosis - 3| = {fmt(d, 2)} > max(2 s.e., {tol}): {side} tails than MB"
            if d <= tol and 2 * s < tol:
                return DISAGREES, f"|kurtosis - 3| = {fmt(d, 2)} <= {tol}: still MB within the tolerance"
            return UNRESOLVED, f"|kurtosis - 3| = {fmt(d, 2)} is not beyond 2 s.e. = {fmt(2 * s, 2)}"
        if d > tol:
            return AGREES, f"|kurtosis - 3| = {fmt(d, 2)} > {tol}: {side} tails (no error estimate: tolerance alone)"
        return DISAGREES, f"|kurtosis - 3| = {fmt(d, 2)} <= {tol}: still MB (no error estimate: tolerance alone)"

    @staticmethod
    def _window(w, var):
        if not w or len(w) < 2:
            return ""
        return f"{var} in [{fmt(num(w[0]))}, {fmt(num(w[1]))}]"


def t0_ordering(sets):
    """The cross-set claim: t0 is larger for smaller sigma and smaller mu."""
    pairs = []
    for i, a in enumerate(sets):
        for b in sets[i + 1:]:
            sa, sb, ma, mb = a.red.sigma, b.red.sigma, a.red.mu, b.red.mu
            same_s, same_m = abs(sa - sb) < 1e-9, abs(ma - mb) < 1e-9
            if same_s == same_m:
                continue
            # order so that `lo` has the smaller sigma (or mu): it should have the larger t0
            lo, hi = (a, b) if (sa < sb if same_m else ma < mb) else (b, a)
            pairs.append((lo, hi, "sigma" if same_m else "mu"))
    if not pairs:
        return Claim("t0_order", "t0 larger for smaller sigma and mu", "ordering", None,
                     "needs two sets that differ in sigma or mu only", UNRESOLVED, "only one set")
    worst = AGREES
    lines = []
    for lo, hi, what in pairs:
        a = lo.n("crossover.t0", "crossover.t0_stderr")
        b = hi.n("crossover.t0", "crossover.t0_stderr")
        tag = f"t0({lo.red.short_label}) = {fmt_number(a)} vs t0({hi.red.short_label}) = {fmt_number(b)}"
        if not (math.isfinite(a.value) and math.isfinite(b.value)):
            worst = UNRESOLVED if worst != DISAGREES else worst
            lines.append(tag + ": t0 missing")
            continue
        d = a.value - b.value
        s = math.hypot(a.stderr, b.stderr) if math.isfinite(a.stderr) and math.isfinite(b.stderr) else math.nan
        if math.isfinite(s):
            if d > 2 * s:
                lines.append(tag + ": ordered as claimed")
            elif d < -2 * s:
                worst = DISAGREES
                lines.append(tag + f": reversed ({what})")
            else:
                worst = UNRESOLVED if worst != DISAGREES else worst
                lines.append(tag + ": difference within 2 s.e.")
        else:
            if d > 0:
                lines.append(tag + ": ordered as claimed (no error estimate)")
            else:
                worst = DISAGREES
                lines.append(tag + f": reversed ({what}; no error estimate)")
    return Claim("t0_order", "t0 larger for smaller sigma and mu", "ordering", None,
                 f"{len(pairs)} pairs", worst, "; ".join(lines))


# ------------------------------------------------------------------------ output --
def cell(text):
    """Table-cell text: no line breaks, no bare pipes."""
    return str(text).replace("\n", " ").replace("|", "\\|")


def _cell(c: Claim):
    return f"{fmt_number(c.measured)}: **{c.verdict}**" if c.measured else f"**{c.verdict}**"


def build(sets, out_dir, figures, title, preset=None, set_figure_dirs=None):
    """Writes report.md, report.html and report.json into out_dir; returns the path of report.md.

    sets: [SetReport], the first is the primary set; figures: [(file stem, caption)] present in
    out_dir (PNG and PDF); set_figure_dirs: {set name: relative dir} for the other sets' figures."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    primary = sets[0]
    order = t0_ordering(sets)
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
                  f"{int(num(s.g('system.lattice_M')) or 0)}^2 (box side {fmt(num(s.g('system.cell_side')))} R1), "
                  f"t up to {fmt(num(s.g('system.duration')))}; `{s.red.dir}`")
    md.append("")

    # at a glance
    md.append("## Verdicts at a glance\n")
    md.append("| claim of the paper | paper | " + " | ".join(s.red.short_label for s in sets) + " |")
    md.append("|---|---|" + "---|" * len(sets))
    for i, c in enumerate(primary.claims):
        md.append(f"| {c.paper} | {c.expected} | " + " | ".join(_cell(s.claims[i]) for s in sets) + " |")
    cells = [f"**{order.verdict}** (across the sets)"] + ["—"] * (len(sets) - 1)
    md.append(f"| {order.paper} | {order.expected} | " + " | ".join(cells) + " |")
    md.append("")
    md.append(f"t0 ordering: {order.why}\n")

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
    if set_figure_dirs:
        md.append("Figures of the other sets:\n")
        for name, d in set_figure_dirs.items():
            md.append(f"- {name}: " + ", ".join(f"[{stem}]({d}/{stem}.png)" for stem, _ in figures))
        md.append("")

    md.append("## Where the paper is mistaken or ambiguous\n")
    md.append(PAPER_SLIPS)
    md.append("## Verdict rules\n")
    md.append(VERDICT_RULES)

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
    for s in sets:
        js["sets"].append({"label": s.red.short_label, "dir": str(s.red.dir), "claims": [
            {"key": c.key, "paper": c.paper, "expected": c.expected,
             "value": None if not c.measured or not math.isfinite(c.measured.value) else c.measured.value,
             "stderr": None if not c.measured or not math.isfinite(c.measured.stderr) else c.measured.stderr,
             "source": c.measured.source if c.measured else "", "window": c.window,
             "verdict": c.verdict, "why": c.why} for c in s.claims]})
    js["t0_ordering"] = {"verdict": order.verdict, "why": order.why}
    atomic.write_text(out_dir / "report.json", json.dumps(js, indent=1))
    return out_dir / "report.md"


# ------------------------------------------------------------- markdown -> HTML --
def _inline(s):
    s = html.escape(s, quote=False)
    s = re.sub(r"!\[([^\]]*)\]\(([^)]+)\)", r'<img alt="\1" src="\2">', s)
    s = re.sub(r"\[([^\]]*)\]\(([^)]+)\)", r'<a href="\2">\1</a>', s)
    s = re.sub(r"\*\*([^*]+)\*\*", r"<b>\1</b>", s)
    s = re.sub(r"\*([^*]+)\*", r"<i>\1</i>", s)
    s = re.sub(r"`([^`]+)`", r"<code>\1</code>", s)
    for word, cls in ((AGREES, "agree"), (DISAGREES, "disagree"), (UNRESOLVED, "unres")):
        s = s.replace(f"<b>{word}</b>", f'<b class="{cls}">{word}</b>')
    return s


def _cells(line):
    body = line.strip()
    body = body[1:] if body.startswith("|") else body
    body = body[:-1] if body.endswith("|") and not body.endswith("\\|") else body
    return [c.strip().replace("\\|", "|") for c in re.split(r"(?<!\\)\|", body)]


def _html(title, md):
    out = ["<!DOCTYPE html>", "<html><head><meta charset=\"utf-8\">", f"<title>{html.escape(title)}</title>",
           "<style>body{font-family:sans-serif;max-width:1150px;margin:2em auto;line-height:1.4;color:#222}"
           "table{border-collapse:collapse;margin:0.5em 0;font-size:0.9em}td,th{border:1px solid #bbb;"
           "padding:3px 6px;vertical-align:top}th{background:#eee}img{max-width:100%;border:1px solid #ddd}"
           "code{background:#f3f3f3;padding:0 3px}.agree{color:#17702a}.disagree{color:#b01c1c}"
           ".unres{color:#8a6d00}</style>", "</head><body>"]
    lines = md.split("\n")
    i = 0
    in_list = False
    while i < len(lines):
        ln = lines[i]
        if ln.startswith("|") and i + 1 < len(lines) and re.match(r"^\|(-+\|)+$", lines[i + 1].replace(" ", "")):
            if in_list:
                out.append("</ul>")
                in_list = False
            head = _cells(ln)
            out.append("<table><tr>" + "".join(f"<th>{_inline(h)}</th>" for h in head) + "</tr>")
            i += 2
            while i < len(lines) and lines[i].startswith("|"):
                cells = _cells(lines[i])
                out.append("<tr>" + "".join(f"<td>{_inline(c)}</td>" for c in cells) + "</tr>")
                i += 1
            out.append("</table>")
            continue
        m = re.match(r"^(#+) (.*)", ln)
        if m:
            if in_list:
                out.append("</ul>")
                in_list = False
            lvl = len(m.group(1))
            out.append(f"<h{lvl}>{_inline(m.group(2))}</h{lvl}>")
        elif ln.startswith("- "):
            if not in_list:
                out.append("<ul>")
                in_list = True
            item = ln[2:]
            while i + 1 < len(lines) and lines[i + 1].startswith("  ") and lines[i + 1].strip():
                i += 1
                item += " " + lines[i].strip()
            out.append(f"<li>{_inline(item)}</li>")
        elif ln.strip():
            if in_list:
                out.append("</ul>")
                in_list = False
            para = ln
            while i + 1 < len(lines) and lines[i + 1].strip() and not re.match(r"^(#|- |\||!\[)", lines[i + 1]):
                i += 1
                para += " " + lines[i].strip()
            out.append(f"<p>{_inline(para)}</p>")
        else:
            if in_list:
                out.append("</ul>")
                in_list = False
        i += 1
    if in_list:
        out.append("</ul>")
    out.append("</body></html>")
    return "\n".join(out) + "\n"
