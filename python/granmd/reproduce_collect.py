"""granmd.reproduce's collect step: once every run is finished, `granmd analyze` on each run whose
summary.json is missing or older than its thermo.csv, then on each set into
DIR/<preset>/<set>/ensemble, then granmd.plot's figures and report into DIR/<preset>/report/.

With partial (--finished-only) the ensembles and the report go to ensemble-partial/ and
report-partial/ instead, so a full report is never replaced by a partial one.
"""
from __future__ import annotations


def stale(d):
    """Whether the run directory d needs `granmd analyze`: no summary.json, or one older than
    thermo.csv (the run reduces itself after closing thermo.csv, before writing timing.json)."""
    s = d / "summary.json"
    if not s.is_file():
        return True
    t = d / "thermo.csv"
    return not t.is_file() or s.stat().st_mtime < t.stat().st_mtime


def collect(preset, runs, base, local, log, *, reanalyze, partial, no_figures):
    """The ensembles, figures and report of `runs` (all finished) of `preset`, in base =
    DIR/<preset>; local: the LocalRuns that runs granmd analyze (its logs, its children for the
    signal handler); log: the reproduce log's writer. Prints report.md's path last; returns the
    exit status (0, or 1 when an analysis failed or no report was written)."""
    p = preset
    granmd = local.granmd
    # 1. analysis of each run, then of each set
    ensembles = {}
    for s in p.sets:
        set_runs = [r for r in runs if r.set == s["name"]]
        for r in set_runs:
            if reanalyze or stale(r.dir):
                log(f"[analyze] {r.label}")
                rc = local.run_cmd([granmd, "analyze", str(r.dir)], local.run_log(r), echo=False)
                if rc != 0:
                    log(f"[failed]  granmd analyze {r.dir} exited with {rc} (log: {local.run_log(r)})")
                    return 1
            else:
                log(f"[skip]    analysis of {r.label}: summary.json is up to date")
        ens = base / s["name"] / ("ensemble-partial" if partial else "ensemble")
        log(f"[analyze] ensemble {s['name']} ({len(set_runs)} run(s)) -> {ens}")
        cmd = [granmd, "analyze"] + [str(r.dir) for r in set_runs] + ["--out", str(ens)]
        rc = local.run_cmd(cmd, base / "logs" / f"{s['name']}-ensemble.log", echo=True)
        if rc != 0:
            log(f"[failed]  ensemble analysis of {s['name']} exited with {rc}")
            return 1
        ensembles[s["name"]] = ens
    # 2. figures and report
    order = [p.primary] + [s["name"] for s in p.sets if s["name"] != p.primary]
    out = base / ("report-partial" if partial else "report")
    argv = [str(ensembles[n]) for n in order] + ["--out", str(out), "--preset", p.name,
                                                 "--corner", str(p.corner),
                                                 "--velocity-corner", str(p.velocity_corner),
                                                 "--title", f"granmd reproduction report: preset {p.name}"
                                                 + (f" (partial: the {len(runs)} finished runs)" if partial else "")]
    if p.times:
        argv += ["--times", ",".join(f"{t:g}" for t in p.times)]
    if no_figures:
        argv.append("--report-only")
    log("[plot]    " + " ".join(["granmd plot"] + argv))
    # imported here: matplotlib is loaded only by a reproduce that draws
    from granmd import plot

    rc = plot.main(argv)
    report = out / "report.md"
    if rc == 2:  # an input error (named above): a report.md left by an earlier plot is stale
        log("[failed]  the report could not be written (see above)")
        return 1
    if not report.is_file():
        log("[failed]  no report was written")
        return 1
    if rc != 0:
        log("some figures could not be drawn (see above); the report lists those that were")
    log(f"done: {report}")
    print(report)
    return 0
