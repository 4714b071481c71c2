"""granmd.reproduce: one command from a preset to every figure and a verdict.

    granmd reproduce PRESET [--runs-dir DIR] [--threads N] [--jobs J] [--granmd PATH]
                     [--set section.key=value ...] [--no-figures] [--reanalyze] [--dry-run]
                     [--only SET[/SEED] ...] [--status] [--plan json]
                     [--scheduler slurm [--partition P] [--account A] [--time T]
                      [--cpus-per-run C] [--array-limit K] [--sbatch LINE ...]]

PRESET is a name (configs/presets/<name>.toml: paper, paper-small, demo; an installed granmd has
them under share/granmd/configs/presets) or the path of a preset
file (docs/reproduce.md, "Preset files"). For every (set, seed) of the preset the run lives in
DIR/<preset>/<set>/seed<seed> (DIR defaults to ./runs):

- a finished run (timing.json present, thermo.csv complete up to run.duration) is skipped;
- an unfinished run with a checkpoint.h5 is continued with `granmd run --restart`;
- an unfinished run without a checkpoint is started again (`granmd run --force`);
- a missing run is started.

Then `granmd analyze` reduces each run (when its summary.json is missing or older than the run)
and each set into DIR/<preset>/<set>/ensemble, granmd.plot draws the figures and writes the
report into DIR/<preset>/report/, and the path of report.md is printed as the last line.
A killed reproduce loses at most the runs in progress since their last checkpoint: run it again.
`granmd reproduce ARGS` runs `python3 -m granmd.reproduce --granmd <itself> ARGS`.

--only SET or SET/SEED (repeatable) limits the runs that are (re)done; the ensembles and the
report follow only when every run of the preset is finished. --status prints where every run
stands (done / running / partial / missing, t reached, rate, ETA; granmd.run_status) and runs
nothing. --plan json prints every run, its directory, state, configuration overrides and the
command that would (re)do it, for other workflow tools, and runs nothing.
--scheduler slurm writes the batch scripts into DIR/<preset>/slurm/ and submits them: one job
array with a task per unfinished run, requeued after a SIGTERM before its wall-time limit, and a
dependent job for the reductions, figures and report (granmd.slurm; docs/reproduce.md, "On a
Slurm cluster"). With --dry-run it writes the scripts and submits nothing.

The parts: reproduce_plan (the preset, its runs and their state on disk), reproduce_local (the
runs done here), reproduce_collect (analyses, figures, report), granmd.slurm (the batch scripts)
and granmd.run_status (--status); this module picks what to do from the options.
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import signal
import sys
import time
from pathlib import Path

from granmd import paths, run_status, slurm
from granmd.reproduce_collect import collect
from granmd.reproduce_local import LocalRuns, format_seconds
from granmd.reproduce_plan import (
    Preset,
    ReproduceError,
    Run,
    find_preset,
    key_defaults,
    keys_with_fact,
    last_thermo_time,
    parse_override,
    parse_value,
    run_progress,
)

# The names other code and users' scripts import from granmd.reproduce (it was one module).
__all__ = ["main", "Reproduce", "Preset", "Run", "ReproduceError", "find_preset", "parse_value",
           "parse_override", "run_progress", "last_thermo_time", "format_seconds", "LocalRuns"]


# ------------------------------------------------------------------------------ driver --
class Reproduce:
    def __init__(self, args):
        self.args = args
        self.preset = Preset(find_preset(args.preset))
        self.runs_dir = Path(args.runs_dir).resolve()
        self.base = self.runs_dir / self.preset.name
        self.granmd = self.find_granmd(args.granmd)
        Run.restart_keys = keys_with_fact(self.granmd, "may_change_on_restart")
        Run.defaults = key_defaults(self.granmd)
        self.log_path = self.base / "reproduce.log"
        self.local = LocalRuns(self.granmd, self.base, self.log, args.threads, args.jobs,
                               args.progress_every)

    @staticmethod
    def find_granmd(given):
        for c in [given] + paths.binary_candidates():
            if not c:
                continue
            p = Path(c)
            if p.is_file() and os.access(p, os.X_OK):
                return str(p.resolve())
            w = shutil.which(c)
            if w:
                return w
        raise ReproduceError("granmd binary not found: give --granmd PATH (or set GRANMD_BINARY; "
                             "or build it: cmake -S . -B build && cmake --build build)")

    def log(self, msg):
        line = f"granmd reproduce: {msg}"
        print(line, flush=True)
        if self.args.dry_run:
            return
        try:
            self.base.mkdir(parents=True, exist_ok=True)
            with open(self.log_path, "a", encoding="utf-8") as f:
                f.write(time.strftime("%Y-%m-%d %H:%M:%S ") + msg + "\n")
        except OSError:
            pass

    def select(self, runs):
        """The runs --only names (all without it), in the preset's order."""
        if not self.args.only:
            return list(runs)
        sets = {s["name"] for s in self.preset.sets}
        chosen = set()
        for item in self.args.only:
            name, _, seed = item.partition("/")
            if name not in sets:
                raise ReproduceError(f"--only {item}: no set '{name}' in preset {self.preset.name} "
                                     f"(sets: {', '.join(sorted(sets))})")
            if seed:
                seed = seed[4:] if seed.startswith("seed") else seed
                match = [r for r in runs if r.set == name and str(r.seed) == seed]
                if not match:
                    seeds = [str(r.seed) for r in runs if r.set == name]
                    raise ReproduceError(f"--only {item}: set {name} has no seed {seed} (seeds: {', '.join(seeds)})")
            else:
                match = [r for r in runs if r.set == name]
            chosen.update(r.label for r in match)
        return [r for r in runs if r.label in chosen]

    def main(self):
        a = self.args
        p = self.preset
        runs = [Run(p, s, seed, self.runs_dir, a.set) for s in p.sets for seed in s["seeds"]]
        if a.status:
            return self.status(runs)
        selected = self.select(runs)
        if a.plan:
            return self.plan(runs, selected)
        if a.task:
            return self.task(runs)
        if a.scheduler == "slurm":
            return self.submit_slurm(selected)
        signal.signal(signal.SIGTERM, self.local.terminate)
        signal.signal(signal.SIGINT, self.local.terminate)
        self.log(f"preset {p.name} ({p.path}): {len(p.sets)} set(s), {len(runs)} run(s) in {self.base}")
        self.log(f"granmd: {self.granmd}")
        # 1. runs
        todo = []
        for r in runs:
            kind, why = r.state()
            if kind == "finished":
                self.log(f"[skip]    {r.label}: {why}")
            else:
                todo.append((r, kind, why))
        if a.collect and todo:
            raise ReproduceError(f"--collect: {len(todo)} run(s) of {len(runs)} are not finished: "
                                 + ", ".join(f"{r.label} ({why})" for r, _, why in todo)
                                 + f"; see granmd reproduce {p.name} --status")
        if a.only:
            chosen = {r.label for r in selected}
            waiting = [t for t in todo if t[0].label not in chosen]
            todo = [t for t in todo if t[0].label in chosen]
        if a.dry_run:
            for r, kind, why in todo:
                self.log(f"[{kind}] {r.label}: {why}: " + " ".join(r.command(self.granmd, kind, a.threads)))
            return 0
        if a.finished_only and not todo:
            a.finished_only = False  # every run is finished: the full report, nothing partial
        if a.finished_only:
            # A partial report while the other runs go on (elsewhere): only the finished runs,
            # sets without one left out. The runs in progress are not touched, nor locked.
            pending = {r.label for r, _, _ in todo}
            runs = [r for r in runs if r.label not in pending]
            kept = [s for s in p.sets if any(r.set == s["name"] for r in runs)]
            if not kept:
                raise ReproduceError("--finished-only: no run of the preset has finished yet")
            if p.primary not in [s["name"] for s in kept]:
                raise ReproduceError(f"--finished-only: no run of the primary set {p.primary} has finished yet")
            self.log(f"--finished-only: {len(runs)} finished run(s) of {len(runs) + len(todo)}; "
                     f"{len(todo)} left out: " + ", ".join(sorted(pending)))
            p.sets = kept
            todo = []
        failed = self.local.run_all(todo)
        if failed:
            for r, rc in failed:
                self.log(f"[failed]  {r.label}: granmd exited with {rc} (log: {self.local.run_log(r)})")
            self.log("some runs failed; no ensemble analysis, figures or report. Fix and run again "
                     "(finished runs are kept)")
            return 1
        if a.only and waiting:
            self.log(f"--only: the runs asked for are done; {len(waiting)} other run(s) of the preset are "
                     "not finished, so no ensemble analysis, figures or report yet: "
                     + ", ".join(r.label for r, _, _ in waiting))
            return 0
        return collect(p, runs, self.base, self.local, self.log, reanalyze=a.reanalyze,
                       partial=a.finished_only, no_figures=a.no_figures)

    # --------------------------------------------------------- status, plan, task, slurm --
    def status(self, runs):
        rows = [run_status.status_of(r) for r in runs]
        print(f"granmd reproduce {self.preset.name}: {self.base}")
        print(run_status.table(rows, slurm.queue_states(self.base / "slurm")))
        return 0

    def plan(self, runs, selected):
        a = self.args
        chosen = {r.label for r in selected}
        out = {"preset": self.preset.name, "preset_file": str(self.preset.path), "runs_dir": str(self.base),
               "granmd": self.granmd, "primary": self.preset.primary, "runs": []}
        for r in runs:
            if r.label not in chosen:
                continue
            kind, why = r.state()
            out["runs"].append({"set": r.set, "seed": r.seed, "label": r.label, "dir": str(r.dir),
                                "config": str(r.config), "overrides": r.overrides, "state": kind,
                                "reason": why, "duration": r.duration,
                                "command": None if kind == "finished" else r.command(self.granmd, kind, a.threads)})
        out["collect"] = self.reproduce_argv() + ["--collect"]
        json.dump(out, sys.stdout, indent=1)
        print()
        return 0

    def reproduce_argv(self):
        """`granmd reproduce PRESET` with this invocation's options that every task and the
        collect step share (absolute paths)."""
        a = self.args
        argv = [self.granmd, "reproduce", str(self.preset.path), "--runs-dir", str(self.runs_dir)]
        for o in a.set:
            argv += ["--set", o]
        if a.no_figures:
            argv.append("--no-figures")
        return argv

    def task(self, runs):
        """One run, as a batch task does it: started, continued from its checkpoint, or nothing
        when finished. This process becomes granmd run (exec): its exit code, its signals."""
        item = self.args.task
        name, _, seed = item.partition("/")
        seed = seed[4:] if seed.startswith("seed") else seed
        match = [r for r in runs if r.set == name and str(r.seed) == seed]
        if not match:
            raise ReproduceError(f"--task {item}: no such run in preset {self.preset.name}")
        r = match[0]
        kind, why = r.state()
        if kind == "finished":
            print(f"granmd reproduce: [skip] {r.label}: {why}", flush=True)
            return 0
        cmd = r.command(self.granmd, kind, self.args.threads)
        print(f"granmd reproduce: [{kind}] {r.label}: {why}\n$ " + " ".join(cmd), flush=True)
        r.dir.parent.mkdir(parents=True, exist_ok=True)
        os.execv(cmd[0], cmd)

    def submit_slurm(self, selected):
        a = self.args
        opts = a
        opts.cpus_per_run = a.cpus_per_run or a.threads or 1
        if opts.cpus_per_run < 1:
            raise ReproduceError(f"--cpus-per-run {opts.cpus_per_run}: must be at least 1")
        if a.array_limit is not None and a.array_limit < 1:
            raise ReproduceError(f"--array-limit {a.array_limit}: must be at least 1")
        if a.signal_before < 10:
            raise ReproduceError(f"--signal-before {a.signal_before}: at least 10 s are needed to write a checkpoint")
        try:
            slurm.check_walltime(a.time)
            slurm.check_walltime(a.collect_time)
            if a.time and slurm.walltime_seconds(a.time) <= a.signal_before:
                raise slurm.SlurmError(f"--time {a.time}: not longer than --signal-before {a.signal_before} s: "
                                       "every task would be stopped before it starts stepping")
            tasks = []
            for r in selected:
                kind, why = r.state()
                if kind == "finished":
                    print(f"granmd reproduce: [skip]    {r.label}: {why}")
                else:
                    tasks.append(r.label)
            slurm_dir = self.base / "slurm"
            scripts = slurm.write_scripts(slurm_dir, self.preset.name, self.reproduce_argv(), tasks, opts)
            record = slurm.submit(slurm_dir, scripts, tasks, a.dry_run)
        except slurm.SlurmError as e:
            raise ReproduceError(str(e)) from None
        print(f"granmd reproduce: {len(tasks)} run(s) to do of {len(selected)}; scripts in {slurm_dir}")
        if a.dry_run:
            for c in record["commands"]:
                print(f"granmd reproduce: [dry-run] {c}")
            return 0
        if record.get("array_job"):
            print(f"granmd reproduce: submitted the runs as job array {record['array_job']} "
                  f"({len(tasks)} task(s)), logs in {slurm_dir / 'logs'}")
        print(f"granmd reproduce: submitted the reductions, figures and report as job {record['collect_job']}"
              + (f" (after {record['array_job']})" if record.get("array_job") else ""))
        print(f"granmd reproduce: follow with: granmd reproduce {self.preset.path} --runs-dir {self.runs_dir} --status")
        print(f"{record.get('array_job') or ''} {record['collect_job']}".strip())
        return 0


def main(argv=None):
    ap = argparse.ArgumentParser(prog="granmd reproduce", description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    ap.add_argument("preset", help="paper, paper-small, demo, or the path of a preset .toml")
    ap.add_argument("--runs-dir", default="runs", help="where the runs go: RUNS_DIR/<preset>/... (default ./runs)")
    ap.add_argument("--threads", type=int, default=0, help="OpenMP threads per run (default: granmd's default)")
    ap.add_argument("--jobs", type=int, default=1, help="runs at the same time (default 1)")
    ap.add_argument("--granmd", default=None, help="the granmd binary (default: $GRANMD_BINARY, "
                                                   "<source>/build/granmd, or granmd on PATH)")
    ap.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE",
                    help="extra override for every run (changes the runs: use another --runs-dir)")
    ap.add_argument("--no-figures", action="store_true", help="report only, no figures")
    ap.add_argument("--reanalyze", action="store_true", help="run granmd analyze on every run again")
    ap.add_argument("--dry-run", action="store_true", help="say what would be run, run nothing")
    ap.add_argument("--progress-every", type=float, default=30.0, metavar="SECONDS",
                    help="print the progress of the runs in progress this often (0: never; default 30)")
    ap.add_argument("--finished-only", action="store_true",
                    help="run nothing: analyse, plot and report the finished runs only (a partial "
                         "report into RUNS_DIR/<preset>/report-partial while the others run)")
    ap.add_argument("--only", action="append", default=[], metavar="SET[/SEED]",
                    help="(re)do only these runs (repeatable); the report follows when all are finished")
    ap.add_argument("--status", action="store_true",
                    help="print where every run stands (done/running/partial/missing, t, rate, ETA); run nothing")
    ap.add_argument("--plan", choices=["json"], default=None,
                    help="print every run, its directory, state, overrides and command as JSON; run nothing")
    ap.add_argument("--collect", action="store_true",
                    help="run nothing: the ensembles, figures and report, or an error naming the unfinished runs")
    ap.add_argument("--task", default=None, metavar="SET/SEED", help=argparse.SUPPRESS)
    g = ap.add_argument_group("Slurm (--scheduler slurm)")
    g.add_argument("--scheduler", choices=["local", "slurm"], default="local",
                   help="local: run here (--jobs at a time); slurm: write batch scripts and submit them")
    g.add_argument("--partition", default=None, help="sbatch --partition")
    g.add_argument("--account", default=None, help="sbatch --account")
    g.add_argument("--time", default=None, metavar="WALLTIME",
                   help="wall time per task (sbatch --time, e.g. 12:00:00); a run longer than that "
                        "is checkpointed and requeued")
    g.add_argument("--collect-time", default=None, metavar="WALLTIME",
                   help="wall time of the reductions-and-report job (default: --time)")
    g.add_argument("--cpus-per-run", type=int, default=None,
                   help="CPUs (threads) per run (default: --threads, else 1)")
    g.add_argument("--array-limit", type=int, default=None, metavar="K",
                   help="at most K runs at once (the array's %%K)")
    g.add_argument("--signal-before", type=int, default=300, metavar="SECONDS",
                   help="SIGTERM this long before the wall-time limit (default 300)")
    g.add_argument("--sbatch", action="append", default=[], metavar="OPTION",
                   help="an extra sbatch option for every job, e.g. --sbatch=--qos=short (repeatable)")
    args = ap.parse_args(argv)
    modes = [n for n, on in (("--status", args.status), ("--plan", args.plan), ("--task", args.task),
                             ("--collect", args.collect), ("--finished-only", args.finished_only)) if on]
    if len(modes) > 1:
        ap.error(f"{' and '.join(modes)} do not go together")
    if args.scheduler == "slurm" and modes:
        ap.error(f"--scheduler slurm and {modes[0]} do not go together")
    try:
        for o in args.set:
            parse_override(o, "--set")
        return Reproduce(args).main()
    except ReproduceError as e:
        print(f"granmd reproduce: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())