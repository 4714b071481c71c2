"""granmd.reproduce's plan: what a preset asks for, and where each of its runs stands on disk.

A preset (configs/presets/<name>.toml, docs/reproduce.md "Preset files") names sets of runs, each a
configuration, seeds and overrides. `Preset` reads and checks it; `Run` is one (set, seed): its
directory DIR/<preset>/<set>/seed<seed>, the configuration the preset gives it, its state on disk
(`Run.state()`: missing, finished, restart or rerun, refusing a directory that holds a different
run) and the `granmd run` command that (re)does it. Nothing here starts a process but
`granmd keys --json`, which gives the key table's defaults and restart rules.
"""
from __future__ import annotations

import json
import math
import os
import subprocess
import tomllib
from pathlib import Path

from granmd import paths
from granmd.figures.tables import DataError, read_csv


class ReproduceError(RuntimeError):
    """A user's error (a preset, an option, a run directory); reproduce prints it and exits 2."""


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
