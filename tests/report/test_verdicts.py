"""Every verdict of the report can come out agrees, disagrees and inconclusive.

A synthetic reduction (summary.json and the tables the claims read) on which every claim of the
paper agrees is perturbed, claim by claim, so that the claim disagrees, and then so that its
errors cannot decide: the verdict must follow. Run by tests/report/test_report.cpp
(Report.EveryVerdictFlips) with Debian's python3:  python3 tests/report/test_verdicts.py
"""
import copy
import math
import sys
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
        "haff": {"ok": True, "tau": 11.0, "tau_stderr": 0.1, "residual_rms_lnT": 0.01, "window": [0, 20]},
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
    # the HCS kurtosis at kinetic theory's 3 (1 + a2) over the Haff window [0, 20]
    ref = 3 * (1 + R.sonine_a2(math.sqrt((1 - mu) / (1 + mu))))
    tv = [0.5 * 1.2 ** i for i in range(30)]
    tables["velocity_stats"] = Table({"t": tv, "kurtosis": [ref] * len(tv),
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


def _scaling_S(field, growth, err):
    def f(summary, tables):
        scale_curves(tables, f"{field}/structure_factor", "S_over_L2", lambda i: (1 + growth) ** (i / len(STEPS)))
        for st in STEPS:
            t = tables[frame_name(st, f"{field}/structure_factor")]
            t.columns["S_stderr"] = [err] * len(t)
    return f


def _sonine(offset, err):
    def f(summary, tables):
        t = tables["velocity_stats"]
        t.columns["kurtosis"] = [k + offset for k in t["kurtosis"]]
        t.columns["kurtosis_stderr"] = [err] * len(t)
    return f


CASES = {
    "hcs_sonine": (_sonine(0.08, 0.002), _sonine(0.008, 0.004)),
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
        "few points": lambda s, t: s["growth"]["psi_0.25"].update(points=3),
        "no t0": lambda s, t: setp(s, "crossover.found", False) or setp(s, "crossover.t0", math.nan),
    }
    for name, perturb in cases.items():
        s2, t2 = copy.deepcopy(summary), copy.deepcopy(tables)
        perturb(s2, t2)
        c = claim(s2, t2, "theta_psi")
        if c.verdict != V.INCONCLUSIVE or "not resolved" not in c.why:
            failures.append(f"theta_psi, {name}: should be inconclusive (not resolved), got {c.verdict} ({c.why})")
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
    for found_lo, t0s, want in ((False, (170, 60, 430), V.AGREES), ):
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
    for shift, err_scale, want in ((0.0, 1.0, V.AGREES), (0.3, 1.0, V.DISAGREES), (0.05, 20.0, V.INCONCLUSIVE)):
        c = R.temperature_collapse(sets((170, 60, 430), collapse_shift=shift, err_scale=err_scale))
        if c.verdict != want:
            failures.append(f"T collapse shift {shift}: should {want}, got {c.verdict} ({c.why})")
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
    problems = check_rules() + check_claims() + check_resolution_rules() + check_cross_set()
    for p in problems:
        print("FAIL:", p)
    n = len(CASES) * 3
    print(f"test_verdicts: {n} claim verdicts, the resolution rules and the cross-set claims checked; "
          f"{len(problems)} failure(s)")
    sys.exit(1 if problems else 0)
