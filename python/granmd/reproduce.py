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
"""
from __future__ import annotations

import argparse
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import time
import tomllib
from pathlib import Path

from granmd import paths, run_status, slurm
from granmd.figures.tables import DataError, read_csv


def key_defaults(granmd):
    """{key: default value} of every configuration key, from `granmd keys --json` (the values a
    run gets for the keys its configuration does not set)."""
    try:
        out = subprocess.run([granmd, "keys", "--json"], capture_output=True, text=True, check=True).stdout
        return {k["key"]: parse_value(k["default"]) for k in json.loads(out) if k.get("default") not in (None, "")}
    except (OSError, subprocess.CalledProcessError, ValueError, KeyError) as e:
        raise ReproduceError(f"{granmd} keys --json failed ({e}); is the binary from this source tree?") from e


def keys_with_fact(granmd, fact):
    """The configuration keys with `fact` in the key table, as `granmd keys --json` lists them.

    Run.state() compares the configuration the preset asks of a run with the config.toml of the
    run directory already on disk and refuses the directory as a different run if the two differ
    in any key but those `granmd run --restart` may change ("may_change_on_restart": how long the
    run goes, threads, progress output, checkpoint interval); a shorter run is then continued with
    --restart to the preset's duration. The table in src/granmd/config/config_keys.hpp is the
    only list of them.
    """
    try:
        out = subprocess.run([granmd, "keys", "--json"], capture_output=True, text=True, check=True).stdout
        return {k["key"] for k in json.loads(out) if fact in k["facts"]}
    except (OSError, subprocess.CalledProcessError, ValueError, KeyError) as e:
        raise ReproduceError(f"{granmd} keys --json failed ({e}); is the binary from this source tree?") from e


class ReproduceError(RuntimeError):
    pass


def run_progress(run_dir):
    """(fraction done, t now, t at the end) of a run in progress, from the last row of its
    thermo.csv.partial and its config.toml; None before the first row. Reads ~4 kB."""
    try:
        cfg = tomllib.loads((Path(run_dir) / "config.toml").read_text())
        dt = float(cfg["integrator"]["dt"])
        relax, duration = float(cfg["initial"]["relax_time"]), float(cfg["run"]["duration"])
        with open(Path(run_dir) / "thermo.csv.partial", "rb") as f:
            f.seek(0, os.SEEK_END)
            f.seek(max(0, f.tell() - 4096))
            last = f.read().decode("utf-8", "replace").rstrip("\n").rsplit("\n", 1)[-1]
        step = int(last.split(",", 1)[0])
    except (OSError, KeyError, ValueError, tomllib.TOMLDecodeError):
        return None
    first, end = -round(relax / dt), round(duration / dt)
    return (step - first) / max(1, end - first), step * dt, duration



# ------------------------------------------------------------------------------ preset --
def find_preset(name):
    p = Path(name)
    if p.suffix == ".toml" or p.is_file():
        if not p.is_file():
            raise ReproduceError(f"{p}: preset file not found")
        return p.resolve()
    cand = paths.presets_dir() / f"{name}.toml"
    if cand.is_file():
        return cand
    known = sorted(q.stem for q in paths.presets_dir().glob("*.toml"))
    raise ReproduceError(f"unknown preset '{name}' (known: {', '.join(known)}; or give the path of a preset file)")


def parse_value(text):
    """A --set value as TOML (bare words that are not TOML are strings), as granmd does."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def parse_override(o, where):
    if "=" not in o or "." not in o.split("=", 1)[0]:
        raise ReproduceError(f"{where}: '{o}': expected section.key=value")
    k, v = o.split("=", 1)
    return k.strip(), parse_value(v.strip())


class Preset:
    def __init__(self, path):
        self.path = Path(path)
        try:
            with open(self.path, "rb") as f:
                d = tomllib.load(f)
        except tomllib.TOMLDecodeError as e:
            raise ReproduceError(f"{self.path}: not valid TOML ({e})") from None
        self.name = str(d.get("name") or self.path.stem)
        self.description = str(d.get("description", ""))
        self.overrides = [str(o) for o in d.get("overrides", [])]
        plot = d.get("plot", {})
        self.times = [float(t) for t in plot.get("times", [])]
        self.corner = float(plot.get("corner", 600.0))
        self.velocity_corner = int(plot.get("velocity_corner", 48))
        sets = d.get("sets", [])
        if not sets:
            raise ReproduceError(f"{self.path}: no [[sets]]: a preset needs at least one set "
                                 "(name, config, seeds)")
        self.sets = []
        names = set()
        for i, s in enumerate(sets):
            for key in ("name", "config", "seeds"):
                if key not in s:
                    raise ReproduceError(f"{self.path}: sets[{i}] has no '{key}'")
            name = str(s["name"])
            if name in names or "/" in name or name in ("report", "logs"):
                raise ReproduceError(f"{self.path}: sets[{i}]: bad or repeated name '{name}'")
            names.add(name)
            cfg = Path(s["config"])
            if not cfg.is_absolute():
                data = paths.data_dir()
                cfg = (data / cfg) if (data / cfg).is_file() else (self.path.parent / cfg)
            if not cfg.is_file():
                raise ReproduceError(f"{self.path}: sets[{i}] ('{name}'): config {s['config']} not found")
            seeds = [int(x) for x in s["seeds"]]
            if not seeds or len(set(seeds)) != len(seeds):
                raise ReproduceError(f"{self.path}: sets[{i}] ('{name}'): seeds must be distinct and non-empty")
            self.sets.append({"name": name, "config": cfg.resolve(), "seeds": seeds,
                              "overrides": [str(o) for o in s.get("overrides", [])]})
        primary = d.get("primary", self.sets[0]["name"])
        if primary not in names:
            raise ReproduceError(f"{self.path}: primary = '{primary}' is not one of the sets ({', '.join(names)})")
        self.primary = primary


# ---------------------------------------------------------------------- run directories --
def flatten(d, prefix=""):
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(flatten(v, f"{prefix}{k}."))
        else:
            out[f"{prefix}{k}"] = v
    return out


def same_value(a, b):
    if isinstance(a, bool) or isinstance(b, bool):
        return a == b
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return math.isclose(float(a), float(b), rel_tol=1e-12, abs_tol=0.0)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(same_value(x, y) for x, y in zip(a, b))
    return a == b


class Run:
    restart_keys = set()  # keys a restart may change, from the binary (Reproduce sets it)
    defaults = {}  # every key's default, from the binary (Reproduce sets it)

    def __init__(self, preset, pset, seed, runs_dir, extra):
        self.set = pset["name"]
        self.seed = seed
        self.config = pset["config"]
        self.dir = runs_dir / preset.name / self.set / f"seed{seed}"
        self.overrides = list(preset.overrides) + list(pset["overrides"]) + list(extra) + [f"initial.seed={seed}"]
        with open(self.config, "rb") as f:
            self.expected = flatten(tomllib.load(f))
        for o in self.overrides:
            k, v = parse_override(o, f"preset {preset.path.name}, set {self.set}")
            self.expected[k] = v
            # the box is one of number_density / box_length: an override of one drops the other
            other = {"system.number_density": "system.box_length",
                     "system.box_length": "system.number_density"}.get(k)
            if other:
                self.expected.pop(other, None)
        self.expected.setdefault("run.duration", 500.0)
        self.duration = float(self.expected["run.duration"])

    def value(self, key):
        """The value the preset gives `key` in this run (its configuration, overrides, else the
        key's default)."""
        return self.expected.get(key, self.defaults.get(key))

    @property
    def label(self):
        return f"{self.set}/seed{self.seed}"

    def state(self):
        """('missing' | 'finished' | 'restart' | 'rerun', reason)."""
        d = self.dir
        if not d.exists() or (d.is_dir() and not any(d.iterdir())):
            return "missing", "no run directory yet"
        cfg = d / "config.toml"
        if not cfg.is_file():
            if (d / "checkpoint.h5").is_file():
                raise ReproduceError(f"{d}: a checkpoint but no config.toml: not a granmd run directory?")
            return "rerun", "no config.toml (the run died at its start)"
        with open(cfg, "rb") as f:
            have = flatten(tomllib.load(f))
        for k, v in self.expected.items():
            if k in self.restart_keys:
                continue
            if k not in have:
                raise ReproduceError(f"{cfg}: no key {k}; not a run of this granmd (remove {d} to start it again)")
            if not same_value(have[k], v):
                raise ReproduceError(
                    f"{d} is a different run: {k} = {have[k]!r} there but the preset asks for {v!r}; "
                    f"remove the directory (or give another --runs-dir) to start it again")
        finished = (d / "timing.json").is_file() and (d / "thermo.csv").is_file()
        last = last_thermo_time(d / "thermo.csv") if (d / "thermo.csv").is_file() else math.nan
        if finished and last >= self.duration - 1e-9 * max(1.0, self.duration):
            return "finished", f"finished (thermo.csv to t = {last:g})"
        if (d / "checkpoint.h5").is_file():
            if finished:
                return "restart", f"finished at t = {last:g}; the preset asks for t = {self.duration:g}"
            return "restart", "unfinished, continuing from checkpoint.h5"
        return "rerun", "unfinished and no checkpoint.h5 (killed before its first checkpoint)"

    def command(self, granmd, kind, threads):
        if kind == "restart":
            cmd = [granmd, "run", "--restart", str(self.dir), "--set", f"run.duration={self.duration!r}"]
        else:
            cmd = [granmd, "run", str(self.config), "--out", str(self.dir)]
            for o in self.overrides:
                cmd += ["--set", o]
            if kind == "rerun":
                cmd.append("--force")
        if threads:
            cmd += ["--threads", str(threads)]
        return cmd


def last_thermo_time(path):
    """The time column of the last row of thermo.csv (read, not computed); NaN if it has none."""
    try:
        times = read_csv(path)["time"]
    except (OSError, DataError):
        return math.nan
    return float(times[-1]) if len(times) else math.nan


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
        self.children = []
        self.log_path = self.base / "reproduce.log"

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

    def terminate(self, signum, frame):
        for p in self.children:
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
        for p in self.children:
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()
        self.log(f"stopped by signal {signum}: the runs in progress continue from their last "
                 "checkpoint when you run this again")
        sys.exit(128 + signum)

    def run_cmd(self, cmd, log_file=None, echo=True):
        """Runs a command; its output goes to log_file (and to stdout when echo). Returns rc."""
        if log_file:
            Path(log_file).parent.mkdir(parents=True, exist_ok=True)
        out = open(log_file, "a", encoding="utf-8") if log_file else None
        try:
            if out:
                out.write("$ " + " ".join(cmd) + "\n")
                out.flush()
            p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                 errors="replace")
            self.children.append(p)
            for line in p.stdout:
                if out:
                    out.write(line)
                if echo:
                    sys.stdout.write("    " + line)
                    sys.stdout.flush()
            return p.wait()
        finally:
            if out:
                out.close()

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
        signal.signal(signal.SIGTERM, self.terminate)
        signal.signal(signal.SIGINT, self.terminate)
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
        failed = self.run_all(todo)
        if failed:
            for r, rc in failed:
                self.log(f"[failed]  {r.label}: granmd exited with {rc} (log: {self.run_log(r)})")
            self.log("some runs failed; no ensemble analysis, figures or report. Fix and run again "
                     "(finished runs are kept)")
            return 1
        if a.only and waiting:
            self.log(f"--only: the runs asked for are done; {len(waiting)} other run(s) of the preset are "
                     "not finished, so no ensemble analysis, figures or report yet: "
                     + ", ".join(r.label for r, _, _ in waiting))
            return 0
        # 2. analysis of each run, then of each set
        ensembles = {}
        for s in p.sets:
            set_runs = [r for r in runs if r.set == s["name"]]
            for r in set_runs:
                if a.reanalyze or self.stale(r.dir):
                    self.log(f"[analyze] {r.label}")
                    rc = self.run_cmd([self.granmd, "analyze", str(r.dir)], self.run_log(r), echo=False)
                    if rc != 0:
                        self.log(f"[failed]  granmd analyze {r.dir} exited with {rc} (log: {self.run_log(r)})")
                        return 1
                else:
                    self.log(f"[skip]    analysis of {r.label}: summary.json is up to date")
            ens = self.base / s["name"] / ("ensemble-partial" if a.finished_only else "ensemble")
            self.log(f"[analyze] ensemble {s['name']} ({len(set_runs)} run(s)) -> {ens}")
            cmd = [self.granmd, "analyze"] + [str(r.dir) for r in set_runs] + ["--out", str(ens)]
            rc = self.run_cmd(cmd, self.base / "logs" / f"{s['name']}-ensemble.log", echo=True)
            if rc != 0:
                self.log(f"[failed]  ensemble analysis of {s['name']} exited with {rc}")
                return 1
            ensembles[s["name"]] = ens
        # 3. figures and report
        order = [p.primary] + [s["name"] for s in p.sets if s["name"] != p.primary]
        out = self.base / ("report-partial" if a.finished_only else "report")
        argv = [str(ensembles[n]) for n in order] + ["--out", str(out), "--preset", p.name,
                                                     "--corner", str(p.corner),
                                                     "--velocity-corner", str(p.velocity_corner),
                                                     "--title", f"granmd reproduction report: preset {p.name}"
                                                     + (f" (partial: the {len(runs)} finished runs)" if a.finished_only else "")]
        if p.times:
            argv += ["--times", ",".join(f"{t:g}" for t in p.times)]
        if a.no_figures:
            argv.append("--report-only")
        self.log("[plot]    " + " ".join(["granmd plot"] + argv))
        from granmd import plot

        rc = plot.main(argv)
        report = out / "report.md"
        if rc == 2:  # an input error (named above): a report.md left by an earlier plot is stale
            self.log("[failed]  the report could not be written (see above)")
            return 1
        if not report.is_file():
            self.log("[failed]  no report was written")
            return 1
        if rc != 0:
            self.log("some figures could not be drawn (see above); the report lists those that were")
        self.log(f"done: {report}")
        print(report)
        return 0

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

    def run_log(self, r):
        d = self.base / "logs"
        d.mkdir(parents=True, exist_ok=True)
        return d / f"{r.set}-seed{r.seed}.log"

    @staticmethod
    def stale(d):
        s = d / "summary.json"
        if not s.is_file():
            return True
        # the run reduces itself after closing thermo.csv (before writing timing.json)
        t = d / "thermo.csv"
        return not t.is_file() or s.stat().st_mtime < t.stat().st_mtime

    def run_all(self, todo):
        """Runs the pending runs, --jobs at a time; returns [(run, rc)] of the failures."""
        a = self.args
        failed = []
        pending = list(todo)
        active = []  # (run, popen, start, logfile handle)
        n_total = len(todo)
        done = 0
        last_report = time.time()
        started_at = {}  # run label -> (wall time, fraction) when first seen running
        while pending or active:
            while pending and len(active) < max(1, a.jobs):
                r, kind, why = pending.pop(0)
                if kind == "rerun" and r.dir.exists():
                    # granmd --force replaces its own files; the reason is logged
                    pass
                cmd = r.command(self.granmd, kind, a.threads)
                self.log(f"[{kind:7s}] {r.label}: {why}")
                self.log("          " + " ".join(cmd))
                r.dir.parent.mkdir(parents=True, exist_ok=True)
                lf = open(self.run_log(r), "a", encoding="utf-8")
                lf.write("$ " + " ".join(cmd) + "\n")
                lf.flush()
                proc = subprocess.Popen(cmd, stdout=lf, stderr=subprocess.STDOUT)
                self.children.append(proc)
                active.append((r, proc, time.time(), lf))
            time.sleep(0.2)
            if a.progress_every > 0 and time.time() - last_report >= a.progress_every:
                self.report_progress(active, started_at)
                last_report = time.time()
            still = []
            for r, proc, t0, lf in active:
                rc = proc.poll()
                if rc is None:
                    still.append((r, proc, t0, lf))
                    continue
                lf.close()
                done += 1
                if rc == 0:
                    self.log(f"[done]    {r.label} in {time.time() - t0:.0f} s ({done}/{n_total})")
                else:
                    failed.append((r, rc))
                    self.log(f"[failed]  {r.label}: exit code {rc} ({done}/{n_total})")
            active = still
        return failed


    def report_progress(self, active, started_at):
        """One line per report: each run in progress with its fraction, t and an ETA from its
        own rate since this reproduce first saw it running (a restarted run starts part way)."""
        parts = []
        for r, _proc, _t0, _lf in active:
            p = run_progress(r.dir)
            if p is None:
                parts.append(f"{r.label} starting")
                continue
            fraction, t, t_end = p
            now = time.time()
            t_first, f_first = started_at.setdefault(r.label, (now, fraction))
            eta = ""
            if fraction > f_first and now > t_first:
                left = (1 - fraction) * (now - t_first) / (fraction - f_first)
                eta = f", ETA {format_seconds(left)}"
            parts.append(f"{r.label} {100 * fraction:.0f}% (t = {t:.4g} of {t_end:.4g}{eta})")
        if parts:
            self.log("[running] " + " | ".join(parts))


def format_seconds(s):
    s = max(0, int(round(s)))
    return f"{s // 3600} h {s % 3600 // 60:02d} min" if s >= 3600 else (f"{s // 60} min {s % 60:02d} s" if s >= 60 else f"{s} s")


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
