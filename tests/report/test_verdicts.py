"""Every verdict of the report can come out agrees, disagrees and inconclusive.

A synthetic reduction (summary.json and the tables the claims read) on which every claim of the
paper agrees is perturbed, claim by claim, so that the claim disagrees, and then so that its
errors cannot decide: the verdict must follow. The same for a 3D reduction (system.dimension = 3:
Porod d + n = 4 and 6, S/L^3, no vortices), whose expectations differ
from the 2D ones. Run by tests/report/test_report.cpp (Report.EveryVerdictFlips) with Debian's
python3:  python3 tests/report/test_verdicts.py
"""
import copy
import json
import math
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "python"))
from granmd.figures import report as R  # noqa: E402
from granmd.figures import verdicts as V  # noqa: E402
from granmd.figures.data import DataError, frame_name  # noqa: E402


class Table:
    def __init__(self, columns):
        self.columns = {k: list(v) for k, v in columns.items()}

    def __getitem__(self, k):
        return self.columns[k]

    def __contains__(self, k):
        return k in self.columns

    def __len__(self):
        return len(next(iter(self.columns.values())))


class Red:
    def __init__(self, summary, tables, sigma=0.30, mu=0.10):
        self.summary, self.tables, self.sigma, self.mu = summary, tables, sigma, mu
        self.short_label = self.label = f"sigma {sigma}, mu {mu}"
        self.dir = Path("/nonexistent")

    def table(self, name):
        if name not in self.tables:
            raise DataError(name)
        return self.tables[name]

    def first_run(self):
        return None


BOX = 7.125
STEPS = [340000 + 80000 * i for i in range(10)]      # t = 170 ... 530 (dt = 5e-4)
TIMES = [s * 5e-4 for s in STEPS]


def base(sigma=0.30, mu=0.10, t0=170.0):
    """A reduction on which every claim agrees."""
    L = [20.0 * (t / TIMES[0]) ** (1 / 3) for t in TIMES]
    summary = {
        "run_count": 10,
        "system": {"box_length": 912.87, "cell_side": BOX, "duration": 530.0, "mu": mu, "lattice_M": 128},
        "haff": {"ok": True, "tau": 11.0, "tau_stderr": 0.1, "residual_rms_lnT": 0.01, "window": [0, 20],
                 "exponent": {"ok": True, "p": 2.0, "p_stderr": 0.005, "p_systematic": 0.01,
                              "p_total_stderr": math.hypot(0.005, 0.01)}},
        "crossover": {"found": True, "t0": t0, "t0_stderr": 3.0, "alpha_max": 1.5, "t_alpha_max": 50,
                      "alpha_end": 1.0, "alpha_end_stderr": 0.01},
        "growth": {"window": [TIMES[0], TIMES[-1]]},
        "porod": {f: {"ok": True, "p": c, "p_stderr": 0.05, "points": 8, "k_window": [0.1, 0.5], "time": 530}
                  for f, c in (("psi", 3.0), ("u", 4.0))},
        "end": {"L_psi": L[-1], "L_u": L[-1]},
        "velocity": {"at": [{"time": 50.0, "kurtosis": 3.0, "kurtosis_stderr": 0.002},
                            {"time": 500.0, "kurtosis": 3.5, "kurtosis_stderr": 0.02}]},
    }
    for f in ("psi", "u"):
        for tag in ("0.25", "0.5", "zero"):
            summary["growth"][f"{f}_{tag}"] = {"ok": True, "theta": 1 / 3, "theta_stderr": 0.005, "points": 10}
    # alpha(t): 3/2 on [10, 100], 1 from 170 on
    ts = [1.0 * 1.05 ** i for i in range(130)]
    alpha = [1.5 if 10 <= t <= 100 else (1.0 if t >= 170 else 1.25) for t in ts]
    tables = {"local_exponent": Table({"t": ts, "alpha": alpha, "alpha_stderr": [0.01] * len(ts)})}
    cols = {"step": STEPS, "t": TIMES, "growth_fit": [1] * len(STEPS)}
    for f in ("psi", "u"):
        for tag in ("0.25", "0.5", "zero"):
            cols[f"L_{f}_{tag}"] = L
            cols[f"L_{f}_{tag}_stderr"] = [0.1] * len(L)
    cols["vortex_density"] = [0.3 / l ** 2 for l in L]
    cols["vortex_density_stderr"] = [0.003 / l ** 2 for l in L]
    tables["lengths"] = Table(cols)
    # the HCS kurtosis (reported, no verdict)
    tv = [0.5 * 1.2 ** i for i in range(30)]
    tables["velocity_stats"] = Table({"t": tv, "kurtosis": [2.93] * len(tv),
                                          "kurtosis_stderr": [0.002] * len(tv)})
    x = [0.1 * i for i in range(1, 40)]
    for f in ("psi", "u"):
        for st, Lst in zip(STEPS, L):
            tables[frame_name(st, f"{f}/correlation")] = Table(
                {"r_over_L": x, "C": [math.exp(-v) for v in x], "C_stderr": [0.004] * len(x)})
            kl = [3 * v for v in x]
            tables[frame_name(st, f"{f}/structure_factor")] = Table(
                {"kL": kl, "k": [v / Lst for v in kl], "S_over_L2": [1 / (1 + v ** 4) for v in kl], "S": [1.0] * len(kl),
                 "S_stderr": [0.02] * len(kl)})
    tables["temperature"] = Table({"t_over_t0": [t / t0 for t in ts], "T_over_T0": [1 / (1 + t / t0) for t in ts],
                                       "T_over_T0_stderr": [0.002 / (1 + t / t0) for t in ts]})
    return summary, tables


def claim(summary, tables, key):
    s = R.SetReport(Red(summary, tables))
    found = [c for c in s.claims if c.key == key]
    assert found, f"no claim {key}: {[c.key for c in s.claims]}"
    return found[0]


def setp(d, path, value):
    keys = path.split(".")
    for k in keys[:-1]:
        d = d[int(k)] if isinstance(d, list) else d[k]
    if isinstance(d, list):
        d[int(keys[-1])] = value
    else:
        d[keys[-1]] = value


def scale_curves(tables, kind, column, factor_of_index):
    for i, st in enumerate(STEPS):
        t = tables[frame_name(st, kind)]
        t.columns[column] = [v * factor_of_index(i) for v in t.columns[column]]


# claim -> (disagree perturbation, inconclusive perturbation); each takes (summary, tables)
def _alpha_tables(value_early, err):
    def f(summary, tables):
        t = tables["local_exponent"]
        t.columns["alpha"] = [value_early if 10 <= x <= 100 else a for x, a in zip(t["t"], t["alpha"])]
        t.columns["alpha_stderr"] = [err] * len(t)
    return f


def _late_alpha(value, err):
    def f(summary, tables):
        t = tables["local_exponent"]
        t.columns["alpha"] = [value if x >= 170 else a for x, a in zip(t["t"], t["alpha"])]
        t.columns["alpha_stderr"] = [err] * len(t)
    return f


def _theta(field, tag, theta, err):
    def f(summary, tables):
        summary["growth"][f"{field}_{tag}"].update(theta=theta, theta_stderr=err)
    return f


def _porod(field, p, err):
    def f(summary, tables):
        summary["porod"][field].update(p=p, p_stderr=err)
    return f


def _kurt(index, k, err):
    def f(summary, tables):
        summary["velocity"]["at"][index].update(kurtosis=k, kurtosis_stderr=err)
    return f


def _vortex(growth, err):
    def f(summary, tables):
        L = tables["lengths"]
        L.columns["vortex_density"] = [v * (1 + growth * i) for i, v in enumerate(L["vortex_density"])]
        L.columns["vortex_density_stderr"] = [v * err for v in L["vortex_density"]]
    return f


def _scaling_C(field, shift, err):
    def f(summary, tables):
        scale_curves(tables, f"{field}/correlation", "C", lambda i: 1 + shift * i / len(STEPS))
        for st in STEPS:
            t = tables[frame_name(st, f"{field}/correlation")]
            t.columns["C_stderr"] = [err] * len(t)
    return f


def _scaling_S(field, growth, err, column="S_over_L2"):
    def f(summary, tables):
        scale_curves(tables, f"{field}/structure_factor", column, lambda i: (1 + growth) ** (i / len(STEPS)))
        for st in STEPS:
            t = tables[frame_name(st, f"{field}/structure_factor")]
            t.columns["S_stderr"] = [err] * len(t)
    return f


def _haff_p(p, err):
    def f(summary, tables):
        summary["haff"]["exponent"].update(p=p, p_total_stderr=err)
    return f


CASES = {
    # T ~ (1 + t/tau)^(-5/3) (whose p = 2 fit has rms 0.017 < 0.03, what the old rule accepted);
    # p = 1.85 with the window's systematic error: between the two laws
    "haff": (_haff_p(5 / 3, 0.01), _haff_p(1.85, 0.03)),
    "alpha_early": (_alpha_tables(1.30, 0.01), _alpha_tables(1.42, 0.02)),
    "alpha_late": (_late_alpha(1.3, 0.01), _late_alpha(1.08, 0.02)),
    "porod_psi": (_porod("psi", 4.0, 0.05), _porod("psi", 3.25, 0.1)),
    "porod_u": (_porod("u", 3.0, 0.05), _porod("u", 3.75, 0.1)),
    "vortices": (_vortex(0.2, 0.01), _vortex(0.055, 0.1)),
    "mb_early": (_kurt(0, 2.7, 0.01), _kurt(0, 2.92, 0.03)),
    "mb_early_exact": (_kurt(0, 2.95, 0.002), _kurt(0, 2.992, 0.004)),
    "mb_late": (_kurt(1, 3.02, 0.01), _kurt(1, 3.12, 0.03)),
}
for f in ("psi", "u"):
    for tag in ("0.25", "0.5", "zero"):
        key = f"theta_{f}" + ("" if tag == "0.25" else f"@{tag}")
        CASES[key] = (_theta(f, tag, 0.48, 0.02), _theta(f, tag, 0.36, 0.01))
    CASES[f"scaling_C_{f}"] = (_scaling_C(f, 0.5, 0.004), _scaling_C(f, 0.12, 0.02))
    CASES[f"scaling_S_{f}"] = (_scaling_S(f, 2.0, 0.02), _scaling_S(f, 0.45, 0.1))


def check_claims():
    failures = []
    summary, tables = base()
    for key, (to_disagree, to_inconclusive) in CASES.items():
        c = claim(copy.deepcopy(summary), copy.deepcopy(tables), key)
        if c.verdict != V.AGREES:
            failures.append(f"{key}: base should agree, got {c.verdict} ({c.why})")
        for want, perturb in ((V.DISAGREES, to_disagree), (V.INCONCLUSIVE, to_inconclusive)):
            s2, t2 = copy.deepcopy(summary), copy.deepcopy(tables)
            perturb(s2, t2)
            c = claim(s2, t2, key)
            if c.verdict != want:
                failures.append(f"{key}: should {want}, got {c.verdict} ({c.why})")
    return failures


def check_resolution_rules():
    """The growth claims say "not resolved" (inconclusive) when the data cannot test them."""
    failures = []
    summary, tables = base()
    cases = {
        "window before t0": lambda s, t: setp(s, "growth.window", [50.0, TIMES[-1]]),
        "L below 2 boxes": lambda s, t: t["lengths"].columns.update(
            {"L_psi_0.25": [v / 3 for v in t["lengths"]["L_psi_0.25"]]}),
        "L range too small": lambda s, t: t["lengths"].columns.update({"L_psi_0.25": [20.0] * len(STEPS)}),
        "finite size": lambda s, t: setp(s, "end.L_psi", 400.0),
        "few points": lambda s, t: t["lengths"].columns.update(
            {"growth_fit": [1, 1, 1] + [0] * (len(STEPS) - 3)}),
        # the nominal window [170, 530] spans 3.1, the fitted times 210 to 450 only 2.14
        "fitted span short of the nominal one": lambda s, t: t["lengths"].columns.update(
            {"growth_fit": [0] + [1] * 7 + [0, 0]}),
        "no t0": lambda s, t: setp(s, "crossover.found", False) or setp(s, "crossover.t0", math.nan),
    }
    for name, perturb in cases.items():
        s2, t2 = copy.deepcopy(summary), copy.deepcopy(tables)
        perturb(s2, t2)
        c = claim(s2, t2, "theta_psi")
        if c.verdict != V.INCONCLUSIVE or "not resolved" not in c.why:
            failures.append(f"theta_psi, {name}: should be inconclusive (not resolved), got {c.verdict} ({c.why})")
    # the nominal window passes the span rule; the fitted times (2.14) do not
    s2, t2 = copy.deepcopy(summary), copy.deepcopy(tables)
    t2["lengths"].columns["growth_fit"] = [0] + [1] * 7 + [0, 0]
    c = claim(s2, t2, "theta_u")
    if "a factor 2.143 < 2.5" not in c.why:
        failures.append(f"theta_u with fitted times 210-450: the reason should name the fitted span ({c.why})")
    # the late alpha series ends at 2.43 t0: a plateau of 2.5 cannot exist, so not "disagrees"
    for value in (1.0, 1.3):
        s2, t2 = copy.deepcopy(summary), copy.deepcopy(tables)
        _late_alpha(value, 0.001)(s2, t2)
        le = t2["local_exponent"]
        keep = [i for i, x in enumerate(le["t"]) if x <= 2.43 * 170]
        for k in list(le.columns):
            le.columns[k] = [le.columns[k][i] for i in keep]
        c = claim(s2, t2, "alpha_late")
        if c.verdict != V.INCONCLUSIVE or "not resolved" not in c.why or "no span of the required length" not in c.why:
            failures.append(f"alpha_late = {value} on a series of 2.43 t0: should be not resolved, got {c.verdict} ({c.why})")
    # a hump through the band (alpha rises to 1.478 and falls, inside 1.5 +- 0.1 over a factor
    # 3.3, tiny errors): a crossover, not a regime
    s2, t2 = copy.deepcopy(summary), copy.deepcopy(tables)
    le = t2["local_exponent"]
    le.columns["alpha"] = [1.478 - 0.078 * (math.log(x / 60.0) / math.log(1.82)) ** 2 if x < 170 else a
                           for x, a in zip(le["t"], le["alpha"])]
    le.columns["alpha_stderr"] = [0.0014] * len(le)
    c = claim(s2, t2, "alpha_early")
    if c.verdict != V.DISAGREES or "crossover" not in c.why:
        failures.append(f"alpha_early on a hump: should disagree (a crossover), got {c.verdict} ({c.why})")
    # one run: a fit's own error (6x too small) must not decide; neither may two runs
    for runs in (1, 2):
        s2, t2 = copy.deepcopy(summary), copy.deepcopy(tables)
        s2["run_count"] = runs
        s2["growth"]["psi_zero"].update(theta=0.199, theta_stderr=0.0085)
        c = claim(s2, t2, "theta_psi@zero")
        if c.verdict != V.INCONCLUSIVE or "would give disagrees" not in c.why:
            failures.append(f"{runs} run(s), theta 0.199 +- 0.0085: should be inconclusive, got {c.verdict} ({c.why})")
    s2, t2 = copy.deepcopy(summary), copy.deepcopy(tables)
    s2["growth"]["psi_zero"].update(theta=0.199, theta_stderr=0.0085)
    if claim(s2, t2, "theta_psi@zero").verdict != V.DISAGREES:
        failures.append("10 runs, theta 0.199 +- 0.0085: should disagree")
    # an older summary.json without the free-exponent fit: Haff cannot be judged
    s2, t2 = copy.deepcopy(summary), copy.deepcopy(tables)
    del s2["haff"]["exponent"]
    c = claim(s2, t2, "haff")
    if c.verdict != V.INCONCLUSIVE or "haff.exponent" not in c.why:
        failures.append(f"haff without haff.exponent: should be inconclusive, got {c.verdict} ({c.why})")
    # with one run and no errors, regimes and distributions cannot be decided
    s2, t2 = copy.deepcopy(summary), copy.deepcopy(tables)
    t2["local_exponent"].columns["alpha_stderr"] = [math.nan] * len(t2["local_exponent"])
    if claim(s2, t2, "alpha_early").verdict != V.INCONCLUSIVE:
        failures.append("alpha_early without errors should be inconclusive")
    return failures


def check_cross_set():
    failures = []

    def sets(t0s, t0_err=3.0, collapse_shift=0.0, err_scale=1.0):
        out = []
        for i, ((sigma, mu), t0) in enumerate(zip(((0.30, 0.10), (0.30, 0.20), (0.20, 0.10)), t0s)):
            s, t = base(sigma, mu, t0)
            s["crossover"]["t0_stderr"] = t0_err
            tab = t["temperature"]
            tab.columns["T_over_T0"] = [v * (1 + collapse_shift * i) for v in tab["T_over_T0"]]
            tab.columns["T_over_T0_stderr"] = [v * err_scale for v in tab["T_over_T0_stderr"]]
            out.append(R.SetReport(Red(s, t, sigma, mu)))
        return out

    # t0 larger for smaller sigma and smaller mu: (0.30, 0.10) > (0.30, 0.20); (0.20, 0.10) > (0.30, 0.10)
    for t0s, err, want in (((170, 60, 430), 3.0, V.AGREES), ((170, 200, 430), 3.0, V.DISAGREES),
                           ((170, 165, 430), 5.0, V.INCONCLUSIVE)):
        got = R.t0_ordering(sets(t0s, err)).verdict
        if got != want:
            failures.append(f"t0 ordering {t0s} +- {err}: should {want}, got {got}")
    # a t0 not reached by the end of a run (t_end = 530) is a lower bound
    for _found_lo, t0s, want in ((False, (170, 60, 430), V.AGREES), ):
        ss = sets(t0s, 3.0)
        ss[2].s["crossover"].update(found=False, t0=math.nan)   # (0.20, 0.10): t0 > 530 > 170 + 2 s
        ss[2].claims = ss[2]._claims()
        got = R.t0_ordering(ss).verdict
        if got != want:
            failures.append(f"t0 ordering with a lower bound: should {want}, got {got}")
    ss = sets((600, 60, 430), 3.0)
    ss[2].s["crossover"].update(found=False, t0=math.nan)        # t0(0.20, 0.10) > 530 but t0(0.30, 0.10) = 600
    if R.t0_ordering(ss).verdict != V.INCONCLUSIVE:
        failures.append("a lower bound below the other value must not decide")
    ss = sets((170, 60, 430), 3.0)
    ss[0].s["crossover"].update(found=False, t0=math.nan)        # t0(0.30, 0.10) > 530 > t0(0.20, 0.10)?
    ss[2].s["crossover"].update(t0=300.0)                        # (0.20, 0.10) at 300 < 530: reversed
    if R.t0_ordering(ss).verdict != V.DISAGREES:
        failures.append("t0(0.20, 0.10) = 300 below the bound 530 of t0(0.30, 0.10) must disagree")
    # errors from fewer than 3 runs do not decide across the sets either
    ss = sets((170, 60, 430), 3.0)
    ss[1].s["run_count"] = 2
    if R.t0_ordering(ss).verdict != V.INCONCLUSIVE:
        failures.append("t0 ordering with a 2-run set's error must be inconclusive")
    ss = sets((170, 60, 430), collapse_shift=0.3)
    for s_ in ss:
        s_.s["run_count"] = 1
    if R.temperature_collapse(ss).verdict != V.INCONCLUSIVE:
        failures.append("T collapse of one-run sets must be inconclusive")
    for shift, err_scale, want in ((0.0, 1.0, V.AGREES), (0.3, 1.0, V.DISAGREES), (0.05, 20.0, V.INCONCLUSIVE)):
        c = R.temperature_collapse(sets((170, 60, 430), collapse_shift=shift, err_scale=err_scale))
        if c.verdict != want:
            failures.append(f"T collapse shift {shift}: should {want}, got {c.verdict} ({c.why})")
    return failures


# ------------------------------------------------------------------------------ 3D --
VORTEX_REASON = ("not measured: vortices are winding-number defects of a planar (2D) direction field; "
                 "a three-dimensional frame has none")


def base3d(mu=0.10):
    """A 3D reduction (spheres) on which every claim agrees: p = d + n = 4 (psi) and 6 (u),
    S/L^3 curves, no vortex columns."""
    summary, tables = base(mu=mu)
    summary["system"].update(dimension=3, number_density=0.45, lattice_M=15)
    summary["porod"]["psi"]["p"] = 4.0
    summary["porod"]["u"]["p"] = 6.0
    summary["end"]["vortices"] = {"measured": False, "reason": VORTEX_REASON}
    cols = tables["lengths"].columns
    del cols["vortex_density"], cols["vortex_density_stderr"]
    for name, t in tables.items():
        if name.endswith("structure_factor"):
            t.columns["S_over_L3"] = t.columns.pop("S_over_L2")
    return summary, tables


CASES_3D = {k: v for k, v in CASES.items() if k != "vortices"}
CASES_3D.update({
    "porod_psi": (_porod("psi", 3.0, 0.05), _porod("psi", 4.25, 0.1)),    # 3 (the 2D value) disagrees in 3D
    "porod_u": (_porod("u", 4.0, 0.05), _porod("u", 5.75, 0.1)),          # 4 (the 2D value) disagrees in 3D
})
for f in ("psi", "u"):
    CASES_3D[f"scaling_S_{f}"] = (_scaling_S(f, 2.0, 0.02, "S_over_L3"), _scaling_S(f, 0.45, 0.1, "S_over_L3"))


def check_3d():
    failures = []
    summary, tables = base3d()
    for key, (to_disagree, to_inconclusive) in CASES_3D.items():
        c = claim(copy.deepcopy(summary), copy.deepcopy(tables), key)
        if c.verdict != V.AGREES:
            failures.append(f"3D {key}: base should agree, got {c.verdict} ({c.why})")
        for want, perturb in ((V.DISAGREES, to_disagree), (V.INCONCLUSIVE, to_inconclusive)):
            s2, t2 = copy.deepcopy(summary), copy.deepcopy(tables)
            perturb(s2, t2)
            c = claim(s2, t2, key)
            if c.verdict != want:
                failures.append(f"3D {key}: should {want}, got {c.verdict} ({c.why})")
    # Porod: p_psi near 4 agrees and near 3 disagrees in 3D; the reverse in 2D
    s2d, t2d = base()
    for dim, (summ, tabs) in ((3, (summary, tables)), (2, (s2d, t2d))):
        for p, want in ((4.0, V.AGREES if dim == 3 else V.DISAGREES), (3.0, V.DISAGREES if dim == 3 else V.AGREES)):
            s2, t2 = copy.deepcopy(summ), copy.deepcopy(tabs)
            s2["porod"]["psi"].update(p=p, p_stderr=0.05)
            c = claim(s2, t2, "porod_psi")
            if c.verdict != want:
                failures.append(f"{dim}D porod_psi p = {p}: should {want}, got {c.verdict} ({c.why})")
        c = claim(copy.deepcopy(summ), copy.deepcopy(tabs), "porod_u")
        if c.expected != ("6" if dim == 3 else "4"):
            failures.append(f"{dim}D porod_u expects {c.expected}")
    # the vortex row: not measured in 3D, with the reason of summary.json (and without one)
    for reason in (VORTEX_REASON, None):
        s2 = copy.deepcopy(summary)
        if reason is None:
            del s2["end"]["vortices"]
        c = claim(s2, copy.deepcopy(tables), "vortices")
        if c.verdict != V.INCONCLUSIVE or not c.why.startswith("not measured in 3D") or "lengths.csv" in c.why:
            failures.append(f"3D vortices: should be inconclusive 'not measured in 3D', got {c.verdict} ({c.why})")
        if reason and "winding-number defects" not in c.why:
            failures.append(f"3D vortices: the reason of summary.json is not given ({c.why})")
    # no verdict against smooth-particle kinetic theory (another collision rule), in 2D or 3D
    for summ, tabs in (base3d(), base()):
        if any(c.key == "hcs_sonine" for c in R.SetReport(Red(summ, tabs)).claims):
            failures.append("the HCS kurtosis must not be judged against 3(1 + a2) of smooth particles")
    # labels: the paper's 2D claims are marked in 3D only; the d-dimensional expectations never
    s3 = R.SetReport(Red(*base3d()))
    s2 = R.SetReport(Red(*base()))
    for c in s3.claims:
        marked = c.paper.endswith("(2D claim)")
        if marked != (c.key in R.TWO_D_CLAIMS):
            failures.append(f"3D {c.key}: label {c.paper!r}")
    for c in s2.claims:
        if "2D claim" in c.paper:
            failures.append(f"2D {c.key}: label {c.paper!r}")
    if "S_psi(kL)/L^3" not in next(c.paper for c in s3.claims if c.key == "scaling_S_psi"):
        failures.append("3D scaling_S_psi does not say S/L^3")
    # a summary with system.dimension = 2 reads as one without the key (older files)
    s_explicit, t_explicit = base()
    s_explicit["system"]["dimension"] = 2
    a = [(c.key, c.paper, c.expected, c.verdict, c.why) for c in R.SetReport(Red(s_explicit, t_explicit)).claims]
    b = [(c.key, c.paper, c.expected, c.verdict, c.why) for c in s2.claims]
    if a != b:
        failures.append("system.dimension = 2 gives other claims than no dimension key")
    # the report: 3D header, lattice M^3, the note under the table, report.json dimension
    for sets, dim in (([s3], 3), ([s2], 2)):
        with tempfile.TemporaryDirectory() as d:
            # with a second set's figure folder (its name must not stand in for the dimension)
            R.build(sets, d, [("fig1_density", "Fig. 1")], "t", set_figure_dirs={"other": "other_dir"},
                    not_drawn=[("vortices", "Vortex density", "not measured in 3D: x")] if dim == 3 else None)
            md = (Path(d) / "report.md").read_text(encoding="utf-8")
            js = json.loads((Path(d) / "report.json").read_text(encoding="utf-8"))
        if (R.THREE_D_NOTE in md) != (dim == 3) or (js.get("dimension") == 3) != (dim == 3):
            failures.append(f"{dim}D report: note or report.json dimension wrong ({js.get('dimension')})")
        lattice = "lattice 15^3 (box side" if dim == 3 else "lattice 128^2 (box side"
        if lattice not in md:
            failures.append(f"{dim}D report does not say '{lattice}'")
        if dim == 3 and ("not drawn, not measured in 3D" not in md or "ln(S/L^3)" not in md or "t0 larger for smaller n and mu (2D claim)" not in md):
            failures.append("3D report: the not-drawn figure, S/L^3, spheres or the t0 row are missing")
        if dim == 2 and (md.count("ln(S/L^2)") < 1 or "(2D claim)" in md or "spheres" in md):
            failures.append("2D report: 3D wording leaked into it")
    return failures


def check_rules():
    f = []
    if V.against(0.48, 0.03, 1 / 3, 0.04).verdict != V.DISAGREES:
        f.append("theta 0.48 +- 0.03 against 1/3 must disagree")
    if V.against(0.50, 0.08, 1 / 3, 0.04).verdict != V.INCONCLUSIVE:
        f.append("a large error must not let 1/2 agree with 1/3")
    if V.against(1 / 3, 0.08, 0.5, 0.04).verdict == V.AGREES:
        f.append("1/3 +- 0.08 must not agree with 1/2")
    if V.against(0.34, 0.01, 1 / 3, 0.04).verdict != V.AGREES:
        f.append("0.34 +- 0.01 must agree with 1/3")
    return f


if __name__ == "__main__":
    problems = check_rules() + check_claims() + check_resolution_rules() + check_cross_set() + check_3d()
    for p in problems:
        print("FAIL:", p)
    n = len(CASES) * 3
    print(f"test_verdicts: {n} claim verdicts (and {len(CASES_3D) * 3} in 3D), the resolution rules, the "
          f"cross-set claims and the 3D expectations checked; {len(problems)} failure(s)")
    sys.exit(1 if problems else 0)
