#!/usr/bin/env python3
"""Examination of the homogeneous cooling stage (docs/figures/paper/examination.md, "Haff's
exponent"): why the free exponent p of T0/(1 + t/tau)^p comes out below Haff's 2.

    /usr/bin/python3 scripts/examine_hcs.py RUN_DIR [RUN_DIR ...] --out OUT_DIR
                     [--ensemble docs/figures/paper/ensembles/s030-mu010]

RUN_DIRs are runs of one (sigma, mu) set to t ~ 30 with trajectory frames in the homogeneous
stage (`output.trajectory_times`). The script

1. checks that the runs' mean T(t) is the one of the committed ensemble (--ensemble), value for
   value, for t in the Haff window (the same seeds, run by the same deterministic engine);
2. computes the kinetic-theory cooling rate of a *homogeneous* gas with this model's collision
   rule, from first principles and measured inputs only:
       zeta(T) = -dlnT/dt = (3/2) sqrt(pi) n chi R2 F(T) sqrt(T)           (2D, m = 1, k_B = 1)
   where n chi is the rate at which pairs enter the shell r = R2 (chi = g(R2+), measured on each
   frame from the pair counts in R2 <= r < R2 + 0.02), and F(T) the fraction of the relative
   kinetic energy a collision removes, averaged over Maxwellian collisions (weight g^5
   exp(-g^2/4T) over the relative speed g, uniform over the impact parameter b in [0, R2)); the
   loss of one collision comes from integrating the two-disk equations of motion (RK4) in the
   potential V0 (r - R2)^2 / (r - R1)^2 with the friction mu |F_n| along the relative velocity.
   Derivation: collisions per particle and unit time (n chi / 2) * 2 R2 <g>, each removing F
   (1/4) g^2 on average over collisions, <g^3>/<g> = 6 T for 2D Maxwellian relative velocities
   (variance 2T per component), and the energy per particle is T;
3. measures, on the same frames, what a homogeneous theory leaves out: the kinetic energy of the
   coarse-grained flow (box means on the analysis lattice; excess over the 1/n_b noise of
   uncorrelated velocities) and the density variance of the boxes over Poisson's (below 1 in a
   fluid of hard cores; its growth is the onset of clustering); and the cooling rate the
   homogeneous theory gives if the flow's energy does not cool, zeta (1 - x)^(3/2) (only the
   thermal part (1 - x) T is dissipated by collisions, at the rate of its own temperature);
4. compares zeta measured (centred differences of the mean ln T) with zeta predicted, integrates
   the predicted law dT/dt = -zeta(T) T into T_kt(t) and fits it, like the data, with
   T0/(1 + t/tau)^p (its own least-squares code, independent of the C++ one, so the measured p
   of the data is also a check of haff_exponent_fit).

Writes OUT_DIR/hcs.json, OUT_DIR/hcs.png and prints Markdown tables. An examination, not part of
the package: it fits and integrates, which the report never does.
"""
import argparse
import csv
import json
import math
import sys
from pathlib import Path

import h5py
import numpy as np
from scipy.spatial import cKDTree

R1, R2, V0 = 1.0, 1.1, 10.0
SHELL = 0.02          # pair counts in R2 <= r < R2 + SHELL give g(R2+)


# ------------------------------------------------------------------ collision rule --
def loss_fraction(E, mu, nb=96, steps_per_contact=100):
    """Mean over b in [0, R2) of the fraction of the relative kinetic energy E = g^2/4 (reduced
    mass 1/2) that one collision removes; RK4 on the relative coordinate, all b at once."""
    g0 = math.sqrt(4 * E)
    b = (np.arange(nb) + 0.5) / nb * R2
    r = np.stack([-np.sqrt(R2 ** 2 - b ** 2) * (1 + 1e-12), b], 1)
    g = np.stack([np.full(nb, g0), np.zeros(nb)], 1)
    # a contact lasts ~ pi sqrt(m_red / k) = 0.05 at the shell edge (k = 2 V0 / (R2 - R1)^2),
    # less for deep impacts
    h = 0.05 / (1 + E) / steps_per_contact

    def acc(r, g):
        d = np.sqrt((r * r).sum(1))
        inside = d < R2
        dd = np.where(inside, d, R2 + 1)
        f = np.where(inside, 2 * V0 * (R2 - R1) * (R2 - dd) / (dd - R1) ** 3, 0.0)
        gn = np.maximum(np.sqrt((g * g).sum(1)), 1e-300)
        return 2 * (f[:, None] * r / dd[:, None] - mu * f[:, None] * g / gn[:, None])

    done = np.zeros(nb, bool)
    out = np.zeros(nb)
    for _ in range(10 ** 7):
        k1v = acc(r, g); k1x = g
        k2v = acc(r + 0.5 * h * k1x, g + 0.5 * h * k1v); k2x = g + 0.5 * h * k1v
        k3v = acc(r + 0.5 * h * k2x, g + 0.5 * h * k2v); k3x = g + 0.5 * h * k2v
        k4v = acc(r + h * k3x, g + h * k3v); k4x = g + h * k3v
        r = r + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x)
        g = g + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
        leaving = (np.sqrt((r * r).sum(1)) >= R2) & ((r * g).sum(1) > 0) & ~done
        out[leaving] = 1 - (g[leaving] ** 2).sum(1) / g0 ** 2
        done |= leaving
        if done.all():
            return float(out.mean())
    raise RuntimeError("a collision did not end")


def collision_average(mu):
    """F(T) on a grid of T: the loss fraction averaged over Maxwellian collisions."""
    E = np.geomspace(1e-3, 20.0, 28)
    f = np.array([loss_fraction(e, mu) for e in E])
    g = np.sqrt(4 * E)
    Ts = np.geomspace(0.02, 0.6, 40)
    F = []
    for T in Ts:
        gg = np.linspace(1e-4, 12 * math.sqrt(T), 4000)
        w = gg ** 5 * np.exp(-gg ** 2 / (4 * T))
        F.append(np.trapz(w * np.interp(gg, g, f), gg) / np.trapz(w, gg))
    return E, f, Ts, np.array(F)


# --------------------------------------------------------------------- the frames --
def frame_measures(traj, M):
    """Per frame: t, g(R2+), the flow-energy excess and the density-variance excess."""
    out = []
    with h5py.File(traj, "r") as h:
        pos = h["particles/all/position/value"]
        vel = h["particles/all/velocity/value"]
        times = h["particles/all/position/time"][:]
        L = float(h["particles/all/box/edges"][0])
        for k, t in enumerate(times):
            x = np.mod(pos[k][:, :2], L)
            v = vel[k][:, :2]
            N = len(x)
            tree = cKDTree(x, boxsize=L)
            inner = tree.count_neighbors(tree, R2) - N
            outer = tree.count_neighbors(tree, R2 + SHELL) - N
            pairs_ideal = N * (N - 1) * math.pi * ((R2 + SHELL) ** 2 - R2 ** 2) / L ** 2
            chi = (outer - inner) / pairs_ideal
            cell = np.minimum((x / (L / M)).astype(int), M - 1)
            idx = cell[:, 0] * M + cell[:, 1]
            n = np.bincount(idx, minlength=M * M).astype(float)
            vx = np.bincount(idx, weights=v[:, 0], minlength=M * M)
            vy = np.bincount(idx, weights=v[:, 1], minlength=M * M)
            full = n > 0
            flow = ((vx[full] ** 2 + vy[full] ** 2) / n[full]).sum() / (v ** 2).sum()
            flow_excess = flow - full.sum() / N   # uncorrelated velocities: one v^2 per box
            nbar = N / M ** 2
            density_excess = n.var() / nbar - 1.0  # 0 for Poisson placement
            out.append((float(t), chi, flow_excess, density_excess, N, L))
    return out


# --------------------------------------------------------------------------- fits --
def haff_p_fit(t, T):
    """T0/(1 + t/tau)^p by least squares on ln T: for fixed tau linear in (ln T0, p); ln tau by
    a scan and golden section. (The examination's own code, not the C++ haff_exponent_fit.)"""
    y = np.log(T)

    def solve(b):
        x = np.log1p(t * math.exp(-b))
        A = np.stack([np.ones_like(x), -x], 1)
        c, *_ = np.linalg.lstsq(A, y, rcond=None)
        return ((A @ c - y) ** 2).sum(), c

    bs = np.linspace(math.log(t[t > 0].min()) - 5, math.log(t.max()) + 5, 400)
    ss = [solve(b)[0] for b in bs]
    i = int(np.argmin(ss))
    lo, hi = bs[max(i - 1, 0)], bs[min(i + 1, len(bs) - 1)]
    gr = (math.sqrt(5) - 1) / 2
    for _ in range(200):
        c, d = hi - gr * (hi - lo), lo + gr * (hi - lo)
        if solve(c)[0] < solve(d)[0]:
            hi = d
        else:
            lo = c
    b = 0.5 * (lo + hi)
    _, (a, p) = solve(b)
    return float(p), float(math.exp(b)), float(math.exp(a))


def read_thermo(run):
    with open(run / "thermo.csv") as fh:
        rows = [r for r in csv.DictReader(fh)]
    return np.array([float(r["time"]) for r in rows]), np.array([float(r["temperature"]) for r in rows])


def read_table(path):
    with open(path) as fh:
        lines = [l for l in fh if not l.startswith("#")]
    rows = list(csv.DictReader(lines))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", type=Path)
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--ensemble", type=Path)
    ap.add_argument("--window-end", type=float, default=29.78, help="Haff window end (summary.json haff.window)")
    args = ap.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    cfg_text = (args.runs[0] / "config.toml").read_text()
    import tomllib
    cfg = tomllib.loads(cfg_text)
    mu = float(cfg["friction"]["mu"])
    sigma = float(cfg["system"]["number_density"])
    M = int(round(math.sqrt(int(cfg["system"]["n_particles"]) / sigma) / float(cfg["analysis"]["cell_side"])))
    result = {"runs": [str(r) for r in args.runs], "mu": mu, "number_density": sigma, "lattice_M": M}

    # 1. the mean T(t) against the committed ensemble's
    ts, Ts = zip(*(read_thermo(r) for r in args.runs))
    t = ts[0]
    Tm = np.mean(np.stack(Ts), 0)
    keep = (t >= 0) & (t <= args.window_end + 1e-9)
    if args.ensemble:
        ens = read_table(args.ensemble / "temperature.csv")
        common = np.intersect1d(np.round(t[keep], 9), np.round(ens["t"], 9))
        a = np.interp(common, t, Tm)
        b = np.interp(common, ens["t"], ens["T"])
        result["identity"] = {"times": int(len(common)), "max_relative_difference": float(np.max(np.abs(a / b - 1)))}
        print(f"mean T(t) of the {len(Ts)} runs against {args.ensemble / 'temperature.csv'}: {len(common)} times "
              f"in [0, {args.window_end}], largest relative difference {result['identity']['max_relative_difference']:.3g}")

    # the data's own p (independent code)
    p, tau, T0 = haff_p_fit(t[keep], Tm[keep])
    result["data_fit"] = {"p": p, "tau": tau, "T0": T0}
    print(f"data, T0/(1+t/tau)^p on [0, {args.window_end}]: p = {p:.4f}, tau = {tau:.4f}, T0 = {T0:.5f}")

    # 2. kinetic theory
    E, f, Tg, F = collision_average(mu)
    result["loss_fraction"] = {"E": E.tolist(), "f": f.tolist()}
    print("\n| E = g^2/4 | loss fraction (mean over b) |\n|---|---|")
    for e, x in zip(E[::3], f[::3]):
        print(f"| {e:.3g} | {x:.5f} |")
    frames = [m for r in args.runs for m in frame_measures(r / "trajectory.h5", M)]
    ft = sorted({m[0] for m in frames})
    per_t = {x: [m for m in frames if m[0] == x] for x in ft}
    chi = np.array([np.mean([m[1] for m in per_t[x]]) for x in ft])
    flow = np.array([np.mean([m[2] for m in per_t[x]]) for x in ft])
    flow_se = np.array([np.std([m[2] for m in per_t[x]], ddof=1) / math.sqrt(len(per_t[x])) for x in ft])
    dens = np.array([np.mean([m[3] for m in per_t[x]]) for x in ft])
    n = sigma
    lnT = np.log(Tm)
    dt = t[1] - t[0]
    rows = []
    for i, x in enumerate(ft):
        j = int(np.argmin(np.abs(t - x)))
        if j + 1 >= len(t):       # the last row: backward difference
            zeta_meas = -(lnT[j] - lnT[j - 1]) / dt
        elif j == 0 or t[j - 1] < 0:  # t = 0: the row before is still the elastic stage
            zeta_meas = -(lnT[j + 1] - lnT[j]) / dt
        else:
            zeta_meas = -(lnT[j + 1] - lnT[j - 1]) / (2 * dt)
        Fi = float(np.interp(Tm[j], Tg, F))
        zeta_kt = 1.5 * math.sqrt(math.pi) * n * chi[i] * R2 * Fi * math.sqrt(Tm[j])
        # if the energy of the coarse-grained flow (a fraction x) is not dissipated by collisions,
        # only the thermal part (1 - x) T cools, at the homogeneous rate of its own temperature:
        # -dlnT/dt = zeta_kt(T) (1 - x)^(3/2)
        x_flow = max(float(flow[i]), 0.0)
        rows.append({"t": x, "T": float(Tm[j]), "chi": float(chi[i]), "F": Fi, "zeta_measured": zeta_meas,
                     "zeta_kinetic_theory": zeta_kt, "ratio": zeta_meas / zeta_kt,
                     "ratio_flow_excluded": zeta_meas / (zeta_kt * (1 - x_flow) ** 1.5),
                     "flow_energy_excess": float(flow[i]), "flow_energy_excess_stderr": float(flow_se[i]),
                     "density_variance_excess": float(dens[i])})
    result["frames"] = rows
    print("\n| t | T | g(R2+) | F(T) | zeta measured | zeta kinetic theory | ratio | ratio, flow not cooling | "
          "flow energy excess | density variance / Poisson - 1 |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r_ in rows:
        print(f"| {r_['t']:g} | {r_['T']:.4f} | {r_['chi']:.4f} | {r_['F']:.5f} | {r_['zeta_measured']:.5f} | "
              f"{r_['zeta_kinetic_theory']:.5f} | {r_['ratio']:.4f} | {r_['ratio_flow_excluded']:.4f} | "
              f"{r_['flow_energy_excess']:.5f} ± "
              f"{r_['flow_energy_excess_stderr']:.5f} | {r_['density_variance_excess']:.4f} |")

    # 4. the homogeneous prediction integrated: chi from the frames (linear in t), F(T)
    tt = t[keep]
    Tk = [Tm[0]]
    for k in range(1, len(tt)):
        h = tt[k] - tt[k - 1]
        Tc = Tk[-1]
        for _ in range(50):   # 50 Euler-Heun substeps per thermo interval
            hh = h / 50
            tc = tt[k - 1] + (_ * hh)

            def rate(T_, t_):
                return 1.5 * math.sqrt(math.pi) * n * float(np.interp(t_, ft, chi)) * R2 * \
                    float(np.interp(T_, Tg, F)) * math.sqrt(T_) * T_
            k1 = rate(Tc, tc)
            k2 = rate(Tc - hh * k1, tc + hh)
            Tc = Tc - hh * 0.5 * (k1 + k2)
        Tk.append(Tc)
    Tk = np.array(Tk)
    pk, tauk, T0k = haff_p_fit(tt, Tk)
    result["kinetic_theory_fit"] = {"p": pk, "tau": tauk, "T0": T0k,
                                    "T_ratio_at_end": float(Tm[keep][-1] / Tk[-1])}
    print(f"\nhomogeneous kinetic theory integrated: T0/(1+t/tau)^p fit gives p = {pk:.4f}, tau = {tauk:.4f}; "
          f"T measured / predicted at t = {tt[-1]:g}: {Tm[keep][-1] / Tk[-1]:.4f}")
    (args.out / "hcs.json").write_text(json.dumps(result, indent=1))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(12, 3.8), constrained_layout=True)
    a1.semilogy(tt, Tm[keep], "k-", label="measured (mean of the runs)")
    a1.semilogy(tt, Tk, "C0--", label=f"homogeneous kinetic theory (fit p = {pk:.3f})")
    a1.semilogy(tt, T0 / (1 + tt / tau) ** p, "C3:", label=f"fit of the data, p = {p:.3f}")
    a1.set_xlabel("t [tau]"); a1.set_ylabel("T [eps/k_B]"); a1.legend(fontsize=7)
    a1.set_title("(a) T(t) in the homogeneous stage")
    a2.plot([r_["t"] for r_ in rows], [r_["ratio"] for r_ in rows], "o-", label="homogeneous")
    a2.plot([r_["t"] for r_ in rows], [r_["ratio_flow_excluded"] for r_ in rows], "s--",
            label="the flow's energy not cooling")
    a2.legend(fontsize=7)
    a2.axhline(1.0, color="0.5", lw=0.8)
    a2.set_xlabel("t [tau]"); a2.set_ylabel("zeta measured / zeta kinetic theory")
    a2.set_title("(b) cooling rate against homogeneous theory")
    a3.errorbar([r_["t"] for r_ in rows], [r_["flow_energy_excess"] for r_ in rows],
                [2 * r_["flow_energy_excess_stderr"] for r_ in rows], fmt="o-", label="flow energy excess")
    a3.plot([r_["t"] for r_ in rows], [r_["density_variance_excess"] - rows[0]["density_variance_excess"] for r_ in rows],
            "s--", label="density variance / Poisson, change since t = 0")
    a3.set_xlabel("t [tau]"); a3.set_ylabel("fraction"); a3.legend(fontsize=7)
    a3.set_title(f"(c) inhomogeneity on the {M}^2 lattice")
    fig.savefig(args.out / "hcs.png", dpi=130)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
