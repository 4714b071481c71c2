"""SetReport: the claims of one (sigma, mu) set, each with its verdict, read from the set's
summary.json and tables; the set's runs' config (relax_time, friction_law).

One class of ~400 lines: every claim of the paper is one method, and they share the set's access
with provenance (`number`, `value`) and its resolution rules (report_rules.py).
"""
from __future__ import annotations

import math

from . import verdicts as V
from .data import DataError, dimension, frame_name, lookup, num, read_config, vortices_not_measured
from .report_numbers import Claim, Number, _column, _count, _interp, fmt, fmt_number, not_resolved
from .report_rules import (
    AGREES,
    DISAGREES,
    FLAT_FRACTION,
    INCONCLUSIVE,
    MAX_LENGTH_FRACTION,
    MIN_GROWTH_POINTS,
    MIN_GROWTH_RATIO,
    MIN_L_BOXES,
    MIN_L_RANGE,
    MIN_POROD_POINTS,
    MIN_POROD_RATIO,
    MIN_RUNS_FOR_ERRORS,
    PLATEAU_RATIO,
    SCALING_KL,
    SCALING_R,
    TOLERANCE,
    TWO_D_CLAIMS,
    TWO_D_MARK,
)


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
    def number(self, key, err_key=None) -> Number:
        """summary.json `key` (and its error `err_key`) as a Number that names where it was read."""
        v = num(lookup(self.s, key))
        e = num(lookup(self.s, err_key)) if err_key else math.nan
        return Number(v, e, f"summary.json: {key}", f"summary.json: {err_key}" if err_key else "")

    def value(self, key, default=None):
        """The raw summary.json value at the dotted `key` (an object, list, bool or number)."""
        return lookup(self.s, key, default)

    def table(self, name):
        try:
            return self.red.table(name)
        except DataError:
            return None

    def t0(self) -> Number:
        return self.number("crossover.t0", "crossover.t0_stderr")

    def t0_or_bound(self):
        """(t0, False), or (the run's end, True) when alpha has not fallen back through 1.25
        by the end of the run: then t0 is only known to be later than that."""
        t0 = self.t0()
        if math.isfinite(t0.value) or self.value("crossover.found"):
            if not self.errors_calibrated():   # the same rule as for a set's own claims
                t0 = Number(t0.value, math.nan, t0.source, t0.stderr_source)
            return t0, False
        return Number(num(self.value("system.duration")), 0.0, "summary.json: system.duration"), True

    def errors_calibrated(self):
        """Whether this set's errors may decide a verdict: they come from >= MIN_RUNS_FOR_ERRORS runs."""
        return _count(self.value("run_count")) >= MIN_RUNS_FOR_ERRORS

    # -- the claims
    def _claims(self):
        out = [self._haff()]
        out += self._alpha()
        out += self._growth()
        out += self._porod()
        out.append(self._vortices())
        out += self._scaling()
        out += self._velocity()
        skipped_t0 = self.value("skipped.crossover")
        if skipped_t0 and not self.value("crossover.found"):
            # a trajectory file: t0 and alpha are not measured at all (not "not reached")
            for c in out:
                if c.verdict == INCONCLUSIVE and ("t0" in c.why or "alpha" in c.why or "local exponent" in c.why
                                                  or "Haff" in c.why or "thermo" in c.why):
                    what = (self.value("skipped.haff") if c.key == "haff" else
                            self.value("skipped.local_exponent") if c.key.startswith("alpha") else
                            f"the claim is tested after t0; {skipped_t0}")
                    c.why = f"not measured: {what}"
        if not self.errors_calibrated():
            runs = _count(self.value("run_count"))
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
        p = self.number("haff.exponent.p", "haff.exponent.p_total_stderr")
        win = self.value("haff.window") or []
        extra = [self.number("haff.exponent.p_stderr"), self.number("haff.exponent.p_systematic"),
                 self.number("haff.tau", "haff.tau_stderr"), self.number("haff.exponent.tau_p2_systematic"),
                 self.number("haff.residual_rms_lnT"), self.number("haff.T0", "haff.T0_stderr")]
        if not self.value("haff.ok"):
            v = not_resolved(str(self.value("haff.reason", "fit failed")))
        elif self.value("haff.exponent") is None:
            v = not_resolved("summary.json has no free-exponent fit (haff.exponent: reduced by an older "
                             "granmd; run granmd analyze again)")
        elif not self.value("haff.exponent.ok"):
            v = not_resolved(str(self.value("haff.exponent.reason", "the free-exponent fit failed")))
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
        am = self.number("crossover.alpha_max", "crossover.alpha_max_stderr")
        tam = num(self.value("crossover.t_alpha_max"))
        out = []
        for key, label, c, lo, hi in (
                ("alpha_early", "early: T ~ t^-3/2 (alpha = 3/2, a regime)", 1.5, 0.0,
                 t0.value if math.isfinite(t0.value) else math.inf),
                ("alpha_late", "late: T ~ t^-1 (alpha = 1, ICS)", 1.0,
                 t0.value if math.isfinite(t0.value) else math.inf, math.inf)):
            if la is None or not len(la):
                v = V.Verdict(INCONCLUSIVE, "no local_exponent.csv")
                t, a, s = [], [], []
            elif key == "alpha_late" and not self.value("crossover.found"):
                v = not_resolved("t0 not reached: " + str(self.value("crossover.reason", "")))
                t, a, s = [], [], []
            else:
                t, a, s = _column(la, "t"), _column(la, "alpha"), _column(la, "alpha_stderr")
                v = V.plateau(t, a, s, c, TOLERANCE["alpha"], PLATEAU_RATIO, lo, hi,
                              flat_tol=FLAT_FRACTION * TOLERANCE["alpha"])
            window = (f"alpha(t) for t in [{fmt(lo)}, {fmt(hi) if math.isfinite(hi) else 'the end'}] "
                      "(local_exponent.csv)")
            shown = am if key == "alpha_early" else self.number("crossover.alpha_end", "crossover.alpha_end_stderr")
            out.append(Claim(key, label, fmt(c), shown, window, v.verdict, v.why,
                             extra=[self.number("crossover.t_alpha_max"), t0] if key == "alpha_early" else [t0]))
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
        gw = self.value("growth.window") or [math.nan, math.nan]
        a, b = num(gw[0]), num(gw[1])
        pts = int(num(self.value(f"{key}.points")) or 0)
        window = f"t in [{fmt(a)}, {fmt(b)}], {pts} times"
        if not self.value(f"{key}.ok"):
            return not_resolved(str(self.value(f"{key}.reason", "fit failed"))), window
        t0 = self.t0().value
        if not math.isfinite(t0):
            return not_resolved("t0 not found: the clustered regime is not reached"), window
        if a < 0.99 * t0:
            return not_resolved(f"the fit window starts at t = {fmt(a)}, before t0 = {fmt(t0)}"), window
        lengths = self.table("lengths")
        col = f"L_{field_}_{tag}"
        box = num(self.value("system.cell_side"))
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
        Lend = num(self.value(f"end.L_{field_}"))
        Lbox = num(self.value("system.box_length"))
        if Lend > MAX_LENGTH_FRACTION * Lbox:
            return not_resolved(f"L at the end = {fmt(Lend)} > {MAX_LENGTH_FRACTION} L_box (finite size)"), window
        return None, window

    def _growth(self):
        out = []
        for field_, label in (("psi", "density clusters: L_psi ~ t^1/3"), ("u", "velocity domains: L_u ~ t^1/3")):
            for tag, reading in (("0.25", ""), ("0.5", " (reading: L at C/C(0) = 0.5)"),
                                 ("zero", " (reading: L at the first zero of C)")):
                key = f"growth.{field_}_{tag}"
                th = self.number(f"{key}.theta", f"{key}.theta_stderr")
                rule, window = self._growth_rules(field_, tag)
                v = rule or V.against(th.value, th.stderr, 1 / 3, TOLERANCE["theta"])
                suffix = "" if tag == "0.25" else f"@{tag}"
                out.append(Claim(f"theta_{field_}{suffix}", label + reading, "1/3", th, window, v.verdict,
                                 v.why, extra=[self.number(f"end.L_{field_}", f"end.L_{field_}_stderr"),
                                               self.number(f"{key}.amplitude")] if not suffix else []))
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
            p = self.number(f"{key}.p", f"{key}.p_stderr")
            kw = self.value(f"{key}.k_window") or [math.nan, math.nan]
            pts = int(num(self.value(f"{key}.points")) or 0)
            if not self.value(f"{key}.ok"):
                v = not_resolved(str(self.value(f"{key}.reason", "fit failed")))
            elif pts < MIN_POROD_POINTS:
                v = not_resolved(f"{pts} k shells in the window (< {MIN_POROD_POINTS})")
            elif not (num(kw[0]) > 0 and num(kw[1]) / num(kw[0]) >= MIN_POROD_RATIO):
                v = not_resolved(f"the k window spans less than a factor {MIN_POROD_RATIO:g}")
            else:
                v = V.against(p.value, p.stderr, c, TOLERANCE["porod"])
            out.append(Claim(f"porod_{field_}", label, str(c), p,
                             f"t = {fmt(num(self.value(f'{key}.time')))}, k in [{fmt(num(kw[0]))}, {fmt(num(kw[1]))}] 1/R1, {pts} shells",
                             v.verdict, v.why, extra=[self.number(f"{key}.late_window_mean", f"{key}.late_window_stderr")]))
        return out

    def _window_rows(self, field_):
        """Rows of lengths.csv in the growth window, after t0, where L_<field>_0.25 passes the
        resolution rule (>= MIN_L_BOXES boxes): (index, step, t)."""
        lengths = self.table("lengths")
        if lengths is None or "growth_fit" not in lengths:
            return []
        t0 = self.t0().value
        box = num(self.value("system.cell_side"))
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
                k_cap = num((self.value(f"porod.{field_}.k_window") or [math.nan, math.nan])[1])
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
        at = self.value("velocity.at") or []
        t0 = self.t0().value
        out = []
        if not at:
            for key, label in (("mb_early", "early: Maxwell-Boltzmann velocities"),
                               ("mb_early_exact", "early: Maxwell-Boltzmann velocities (reading: exactly)"),
                               ("mb_late", "late: deviations from MB in the tails")):
                out.append(Claim(key, label, "kurtosis 3", None, "", INCONCLUSIVE, "no distribution times in summary.json"))
            return out
        k0 = self.number("velocity.at.0.kurtosis", "velocity.at.0.kurtosis_stderr")
        tk0 = num(self.value("velocity.at.0.time"))
        early_ok = not (math.isfinite(t0) and tk0 >= t0)
        for key, label, tol in (("mb_early", "early: Maxwell-Boltzmann velocities", TOLERANCE["kurtosis"]),
                                ("mb_early_exact", "early: Maxwell-Boltzmann velocities (reading: exactly)",
                                 TOLERANCE["kurtosis_exact"])):
            v = V.against(k0.value, k0.stderr, 3.0, tol) if early_ok else \
                not_resolved(f"the first distribution time {fmt(tk0)} is after t0 = {fmt(t0)}")
            out.append(Claim(key, label, "kurtosis 3", k0, f"t = {fmt(tk0)}", v.verdict, v.why,
                             extra=[self.number("velocity.at.0.tail_weight")] if key == "mb_early" else []))
        last = len(at) - 1
        kl = self.number(f"velocity.at.{last}.kurtosis", f"velocity.at.{last}.kurtosis_stderr")
        tkl = num(self.value(f"velocity.at.{last}.time"))
        if not self.value("crossover.found"):
            v = not_resolved("the run does not reach the clustered state (t0 not found)")
        elif math.isfinite(tkl) and tkl < t0:
            v = not_resolved(f"the last distribution time {fmt(tkl)} is before t0 = {fmt(t0)}")
        else:
            v = V.differs(kl.value, kl.stderr, 3.0, TOLERANCE["kurtosis"])
        out.append(Claim("mb_late", "late: deviations from MB in the tails", "kurtosis != 3", kl,
                         f"t = {fmt(tkl)}", v.verdict, v.why, extra=[self.number(f"velocity.at.{last}.tail_weight")]))
        return out

    def hcs_kurtosis_note(self):
        """The kurtosis in the homogeneous stage, measured, with no verdict: the kinetic-theory
        value 3 (1 + a2(e)) is for smooth particles with a constant normal restitution, and this
        collision rule is another (docs/analysis.md, "The homogeneous cooling state")."""
        vs = self.table("velocity_stats")
        hw = self.value("haff.window") or [math.nan, math.nan]
        if vs is None or not len(vs) or not self.value("haff.ok"):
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


def relax_time(s):
    """initial.relax_time of the runs: summary.json system.relax_time, else the set's first run's
    config.toml; NaN if unknown."""
    known = num(s.value("system.relax_time"))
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
