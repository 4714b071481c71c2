"""The resolution rules of the report's verdicts: the tolerances and limits (TOLERANCE, MIN_*),
their text as printed in a report (VERDICT_RULES, verdict_rules), the claims that are the paper's
2D ones, and the fixed texts on the paper's readings and slips (READINGS, PAPER_SLIPS).
"""
from __future__ import annotations

from . import verdicts as V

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
