#!/usr/bin/python3
"""Helpers for bench/compare_lammps.sh and bench/scaling.sh (Debian python3: numpy, h5py).

Subcommands
  h5md2data STATE.h5 OUT.data       last frame of an H5MD file -> LAMMPS data file (atomic, 2D)
  table OUT.txt [--n 20000 --rlo 1.001 --rhi 1.1 --r1 1 --r2 1.1 --v0 10]
                                    shell potential as a LAMMPS pair_style table file (keyword SHELL)
  kurtosis STATE.h5                 print N, L, T = <v^2>/2 and the x-velocity kurtosis
  lammps-log LOG                    parse a LAMMPS log: JSON with the last run's performance, the
                                    first and last thermo rows, neighbour statistics, warnings
  granmd-run DIR                    JSON with DIR/timing.json and the first/last rows of thermo.csv
  summarize CSV RUN_ID              markdown tables of medians for one invocation of compare_lammps.sh
"""
import argparse
import csv
import json
import re
import statistics
import sys


def cmd_h5md2data(a):
    import h5py
    import numpy as np
    with h5py.File(a.state, "r") as f:
        pos = f["particles/all/position/value"]
        vel = f["particles/all/velocity/value"]
        x = np.asarray(pos[-1] if pos.ndim == 3 else pos[...], dtype=np.float64)
        v = np.asarray(vel[-1] if vel.ndim == 3 else vel[...], dtype=np.float64)
        edges = np.asarray(f["particles/all/box/edges"][...], dtype=np.float64)
    d = edges.shape[0] if edges.ndim == 1 else 0
    if d not in (2, 3) or (edges != edges[0]).any():
        sys.exit(f"bench_tools: {a.state}: box edges {edges} are not a square (2D) or cube (3D)")
    n, box = x.shape[0], float(edges[0])
    if x.shape != (n, d) or v.shape != (n, d):
        sys.exit(f"bench_tools: {a.state}: unexpected shapes {x.shape} {v.shape}")
    x = np.mod(x, box)  # granmd writes [0, L); be safe against x == L after rounding
    if d == 2:  # LAMMPS's 2D systems have z = 0 in a thin slab
        x = np.column_stack([x, np.zeros(n)])
        v = np.column_stack([v, np.zeros(n)])
    zlo, zhi = ("-0.5", "0.5") if d == 2 else ("0.0", repr(box))
    ids = np.arange(1, n + 1)
    with open(a.out, "w") as out:
        out.write(f"LAMMPS data file from {a.state} (granmd H5MD, last frame; id k+1 = granmd id k)\n\n")
        out.write(f"{n} atoms\n1 atom types\n\n")
        out.write(f"0.0 {box!r} xlo xhi\n0.0 {box!r} ylo yhi\n{zlo} {zhi} zlo zhi\n\n")
        out.write("Masses\n\n1 1.0\n\nAtoms # atomic\n\n")
        np.savetxt(out, np.column_stack([ids, np.ones(n), x]), fmt=["%d", "%d", "%.17g", "%.17g", "%.17g"])
        out.write("\nVelocities\n\n")
        np.savetxt(out, np.column_stack([ids, v]), fmt=["%d", "%.17g", "%.17g", "%.17g"])
    print(f"{n} {box!r}")


def cmd_table(a):
    import numpy as np
    r = a.rlo + (a.rhi - a.rlo) * np.arange(a.n) / (a.n - 1)
    r[-1] = a.rhi
    e = a.v0 * (r - a.r2) ** 2 / (r - a.r1) ** 2
    f = 2.0 * a.v0 * (a.r2 - a.r1) * (a.r2 - r) / (r - a.r1) ** 3
    with open(a.out, "w") as out:
        out.write(f"# granmd shell potential V(r) = V0 (r-R2)^2/(r-R1)^2, F = -dV/dr = "
                  f"2 V0 (R2-R1)(R2-r)/(r-R1)^3\n# R1 = {a.r1}, R2 = {a.r2}, V0 = {a.v0}; "
                  f"written by bench/bench_tools.py\n\nSHELL\nN {a.n} R {a.rlo!r} {a.rhi!r}\n\n")
        np.savetxt(out, np.column_stack([np.arange(1, a.n + 1), r, e, f]),
                   fmt=["%d", "%.17g", "%.17g", "%.17g"])


def cmd_kurtosis(a):
    import h5py
    import numpy as np
    with h5py.File(a.state, "r") as f:
        vel = f["particles/all/velocity/value"]
        v = np.asarray(vel[-1] if vel.ndim == 3 else vel[...], dtype=np.float64)
        box = float(f["particles/all/box/edges"][0])
    vx = v[:, 0] - v[:, 0].mean()
    kurt = float(np.mean(vx ** 4) / np.mean(vx ** 2) ** 2)
    print(json.dumps({"n": int(v.shape[0]), "box": box, "temperature": float(np.mean(v ** 2)),
                      "kurtosis_vx": kurt}))


def _float(s):
    try:
        return float(s)
    except ValueError:
        return None


def cmd_lammps_log(a):
    text = open(a.log, errors="replace").read()
    lines = text.splitlines()
    res = {"warnings": sorted({l.strip() for l in lines if "WARNING" in l})}
    perf = re.findall(r"^Performance:.*?([0-9.eE+-]+) timesteps/s", text, re.M)
    loops = re.findall(r"^Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms",
                       text, re.M)
    if not perf or not loops:
        sys.exit(f"bench_tools: {a.log}: no 'Performance:' / 'Loop time' line (did LAMMPS fail?)")
    res["timesteps_per_s"] = float(perf[-1])
    cpu = re.findall(r"^([0-9.]+)% CPU use with", text, re.M)
    res["cpu_use_percent"] = float(cpu[-1]) if cpu else 0.0
    lt, procs, steps, atoms = loops[-1]
    res.update(loop_time=float(lt), procs=int(procs), steps=int(steps), atoms=int(atoms))
    res["runs"] = len(loops)
    for key, pat in [("neighbor_builds", r"^Neighbor list builds = (\d+)"),
                     ("dangerous_builds", r"^Dangerous builds = (\d+)"),
                     ("ave_neighs_per_atom", r"^Ave neighs/atom = ([0-9.eE+-]+)")]:
        m = re.findall(pat, text, re.M)
        if m:
            res[key] = float(m[-1])
    # Thermo blocks: a header line starting with "Step", rows until "Loop time".
    rows, header = [], None
    for l in lines:
        w = l.split()
        if w and w[0] == "Step":
            header = w
            continue
        if header and l.startswith("Loop time"):
            header = None
            continue
        if header and len(w) == len(header) and all(_float(x) is not None for x in w):
            rows.append(dict(zip(header, map(float, w))))
    if rows:
        res["thermo_first"], res["thermo_last"] = rows[0], rows[-1]
    print(json.dumps(res))


def _thermo_rows(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: float(v) for k, v in rows[0].items()}, {k: float(v) for k, v in rows[-1].items()}


def cmd_granmd_run(a):
    t = json.load(open(f"{a.dir}/timing.json"))
    first, last = _thermo_rows(f"{a.dir}/thermo.csv")
    t["thermo_first"], t["thermo_last"] = first, last
    print(json.dumps(t))


def cmd_summarize(a):
    with open(a.csv) as f:
        rows = [r for r in csv.DictReader(f) if r["run_id"] == a.run_id]
    if not rows:
        sys.exit(f"bench_tools: no rows with run_id {a.run_id} in {a.csv}")
    n, steps = rows[0]["n"], rows[0]["steps"]
    mu_f = sorted({float(r["mu"]) for r in rows if r["code"] == "granmd" and float(r["mu"]) > 0})
    mu = mu_f[0] if mu_f else None
    cores = sorted({int(r["cores"]) for r in rows})

    def table(column, title):
        groups = {}
        for r in rows:
            groups.setdefault((r["code"], float(r["mu"]), int(r["cores"])), []).append(float(r[column]))

        def med(key):
            v = groups.get(key)
            return (statistics.median(v), min(v), max(v), len(v)) if v else None

        def fmt(m):
            return "–" if m is None else f"{m[0]:.3e} ({m[1]:.2e}–{m[2]:.2e}, n={m[3]})"

        print(f"\n{title}, median (min–max, n runs); N = {n}, {steps} timed steps\n")
        head = "| cores | LAMMPS (pair table, mu=0) | granmd mu=0 | granmd / LAMMPS |"
        sep = "|---|---|---|---|"
        if mu is not None:
            head += f" granmd mu={mu:g} | granmd mu={mu:g} / LAMMPS | cost mu={mu:g} / mu=0 |"
            sep += "---|---|---|"
        print(head)
        print(sep)
        for c in cores:
            lmp, g0 = med(("lammps", 0.0, c)), med(("granmd", 0.0, c))
            ratio = f"{g0[0] / lmp[0]:.2f}" if lmp and g0 else "–"
            line = f"| {c} | {fmt(lmp)} | {fmt(g0)} | {ratio} |"
            if mu is not None:
                g1 = med(("granmd", mu, c))
                r1 = f"{g1[0] / lmp[0]:.2f}" if lmp and g1 else "–"
                cost = f"{g0[0] / g1[0]:.2f}" if g0 and g1 else "–"
                line += f" {fmt(g1)} | {r1} | {cost} |"
            print(line)
        # Ratio within each pair (same repeat, same core count, run back to back): less
        # sensitive to slow drifts of the machine's load than the ratio of the medians.
        pairs = {}
        for r in rows:
            if float(r["mu"]) == 0.0:
                pairs.setdefault((int(r["cores"]), r["repeat"]), {})[r["code"]] = float(r[column])
        out = []
        for c in cores:
            rs = [p["granmd"] / p["lammps"] for (cc, _), p in pairs.items() if cc == c and len(p) == 2]
            if rs:
                out.append(f"{c} core(s): {statistics.median(rs):.2f} ({min(rs):.2f}–{max(rs):.2f})")
        print("\nRatio granmd(mu=0) / LAMMPS within each back-to-back pair, median (min–max): "
              + "; ".join(out))
        for c in cores[1:]:
            sp = []
            for code, m in [("lammps", 0.0), ("granmd", 0.0)] + ([("granmd", mu)] if mu is not None else []):
                a1, ac = med((code, m, cores[0])), med((code, m, c))
                if a1 and ac:
                    sp.append(f"{code} mu={m:g} {ac[0] / a1[0]:.2f}")
            print(f"Speed-up {cores[0]} -> {c} cores (ratio of medians): " + ", ".join(sp))
        return groups

    table("particle_steps_per_s", "Particle-steps per second of wall-clock time")
    if "particle_steps_per_cpu_s" in rows[0]:
        table("particle_steps_per_cpu_s", "Particle-steps per CPU-second (process CPU time: "
              "insensitive to the share of the cores the run got, not to cache or memory contention)")
        share = {}
        for r in rows:
            share.setdefault((r["code"], r["mu"], r["cores"]), []).append(float(r["cpu_share"]))
        print("\nCPU share (CPU time / (wall time x cores)), median: " + "; ".join(
            f"{k[0]} mu={k[1]} {k[2]} core(s) {statistics.median(v):.2f}" for k, v in sorted(share.items())))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)
    s = sub.add_parser("h5md2data"); s.add_argument("state"); s.add_argument("out")
    s.set_defaults(fn=cmd_h5md2data)
    s = sub.add_parser("table"); s.add_argument("out")
    for k, d in [("rlo", 1.001), ("rhi", 1.1), ("r1", 1.0), ("r2", 1.1), ("v0", 10.0)]:
        s.add_argument(f"--{k}", type=float, default=d)
    s.add_argument("--n", type=int, default=20000)
    s.set_defaults(fn=cmd_table)
    s = sub.add_parser("kurtosis"); s.add_argument("state"); s.set_defaults(fn=cmd_kurtosis)
    s = sub.add_parser("lammps-log"); s.add_argument("log"); s.set_defaults(fn=cmd_lammps_log)
    s = sub.add_parser("granmd-run"); s.add_argument("dir"); s.set_defaults(fn=cmd_granmd_run)
    s = sub.add_parser("summarize"); s.add_argument("csv"); s.add_argument("run_id")
    s.set_defaults(fn=cmd_summarize)
    a = p.parse_args()
    a.fn(a)


if __name__ == "__main__":
    main()
