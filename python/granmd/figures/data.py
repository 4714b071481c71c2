"""Readers for granmd's analysis outputs (docs/analysis.md, docs/file-formats.md).

Everything here *reads*: summary.json, the reduction's tables and thermo.csv (through tables.py:
analysis.h5, or the CSV files where there is none), config.toml and, for the snapshots only, the
particle frames of trajectory.h5. No physics is computed in this package: the correlation
functions, lengths, exponents, fits and verdict inputs all come from the C++ reduction
(`granmd analyze`).
"""
from __future__ import annotations

import json
import math
import os
import tomllib
from pathlib import Path

import numpy as np

from .tables import DataError, Table, Tables, frame_name, read_csv  # noqa: F401 (re-exported)

# ------------------------------------------------------------------------------ tables --
# Every table (the reduction's, thermo.csv) is read by tables.py: analysis.h5, else the CSV files.


def read_thermo(run_dir):
    """thermo.csv of a run, or thermo.csv.partial of an unfinished one (a plain CSV: no units);
    None if neither is there."""
    for name in ("thermo.csv", "thermo.csv.partial"):
        p = Path(run_dir) / name
        if p.is_file():
            return read_csv(p)
    return None


# ---------------------------------------------------------------------------- summary --
def read_json(path):
    path = Path(path)
    if not path.is_file():
        raise DataError(f"{path}: not found")
    with open(path, encoding="utf-8") as f:
        try:
            return json.load(f)
        except json.JSONDecodeError as e:
            raise DataError(f"{path}: not valid JSON ({e})") from None


def lookup(obj, dotted: str, default=None):
    """summary['a']['b'] for 'a.b'; list indices as numbers ('velocity.at.0.kurtosis')."""
    # Keys may contain dots themselves ("growth.psi_0.25.theta"): at each level the longest
    # run of parts that is a key of the object wins.
    parts = dotted.split(".")
    cur = obj
    i = 0
    while i < len(parts):
        if isinstance(cur, dict):
            for j in range(len(parts), i, -1):
                key = ".".join(parts[i:j])
                if key in cur:
                    cur = cur[key]
                    i = j
                    break
            else:
                return default
        elif isinstance(cur, list) and parts[i].lstrip("-").isdigit() and -len(cur) <= int(parts[i]) < len(cur):
            cur = cur[int(parts[i])]
            i += 1
        else:
            return default
    return cur


def num(v) -> float:
    """A summary value as a float (JSON null -> NaN)."""
    if v is None or isinstance(v, (dict, list, str)):
        return math.nan
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


def dimension(summary) -> int:
    """The dimension of a reduction from its summary.json (a dict): system.dimension, 2 where the
    key is absent (files written before 3D existed) or not a number."""
    d = num(lookup(summary, "system.dimension"))
    return 3 if d == 3 else 2


def vortices_not_measured(summary):
    """Why a reduction has no vortex counts, "not measured in 3D: <summary.json
    end.vortices.reason>" (vortices are defects of a planar direction field), or None where it
    has them (2D)."""
    if dimension(summary) != 3:
        return None
    reason = lookup(summary, "end.vortices.reason")
    reason = str(reason) if reason else "vortices are defects of a planar (2D) direction field"
    return "not measured in 3D: " + reason.removeprefix("not measured: ")


def read_config(path) -> dict:
    path = Path(path)
    if not path.is_file():
        raise DataError(f"{path}: not found")
    with open(path, "rb") as f:
        return tomllib.load(f)


# ------------------------------------------------------------------ a reduced directory --
class Reduced:
    """A directory reduced by `granmd analyze`: a run (reduced into itself) or an ensemble."""

    def __init__(self, directory):
        self.dir = Path(directory)
        if not self.dir.is_dir():
            raise DataError(f"{self.dir}: not a directory")
        sj = self.dir / "summary.json"
        if not sj.is_file():
            raise DataError(f"{sj}: not found: run `granmd analyze {self.dir}` first "
                            "(a run or ensemble directory reduced by granmd analyze is expected)")
        self.summary = read_json(sj)
        self.tables = Tables(self.dir)

    # -- identity
    def get(self, dotted, default=None):
        return lookup(self.summary, dotted, default)

    @property
    def dimension(self) -> int:
        """2 or 3: summary.json system.dimension (reductions written before the key existed are 2D)."""
        return dimension(self.summary)

    @property
    def sigma(self) -> float:
        """The number density: the paper's sigma (disks per R1^2) in 2D, n (spheres per R1^3) in 3D."""
        return num(self.get("system.number_density"))

    @property
    def mu(self) -> float:
        return num(self.get("system.mu"))

    def _mu_text(self) -> str:
        """μ = 0.10, or what a bare trajectory (another program's file) cannot say."""
        return f"μ = {self.mu:.2f}" if math.isfinite(self.mu) else "μ unknown (a trajectory file)"

    @property
    def label(self) -> str:
        s = self.sigma
        k = self.get("run_count", 1)
        n = self.get("system.N", "?")
        if self.dimension == 3:
            return f"n = {s:.2f} R1^-3, {self._mu_text()} (3D, N = {n}, {k} run{'s' if k != 1 else ''})"
        return f"σ = {s:.2f}, {self._mu_text()} (N = {n}, {k} run{'s' if k != 1 else ''})"

    @property
    def short_label(self) -> str:
        if self.dimension == 3:
            return f"n = {self.sigma:.2f} R1^-3, {self._mu_text()} (3D)"
        return f"σ = {self.sigma:.2f}, {self._mu_text()}"

    # -- tables (tables.py: from analysis.h5, or the CSV files where there is none)
    def table(self, name) -> Table:
        """The table `name` ("lengths", "temperature", frame_name(step, "psi/correlation"), ...)."""
        return self.tables.table(name)

    def has(self, name) -> bool:
        return self.tables.has(name)

    def frame_steps(self, kind):
        """The steps with the per-time table `kind` ("psi/correlation", "velocity", ...), sorted."""
        return self.tables.frame_steps(kind)

    def frame(self, step, kind) -> Table:
        """The per-time table `kind` at `step` (frame_name)."""
        return self.table(frame_name(step, kind))

    # -- the runs behind it
    def run_dirs(self):
        """The run directories of the reduction (summary.json 'runs'), resolved as paths.

        Relative paths are taken relative to the current directory, then relative to the
        parent of this directory, then relative to this directory."""
        out = []
        for r in self.get("runs", []) or []:
            d = Path(r.get("dir", ""))
            cands = [d] if d.is_absolute() else [Path.cwd() / d, self.dir.parent / d, self.dir / d]
            for c in cands:
                if c.is_dir():
                    out.append(c.resolve())
                    break
        if not out and (self.dir / "config.toml").is_file():
            out.append(self.dir.resolve())
        return out

    def first_run(self):
        runs = self.run_dirs()
        return runs[0] if runs else None


# -------------------------------------------------------------------------- trajectory --
def trajectory_path(run_dir):
    """trajectory.h5, or trajectory.h5.partial of an unfinished run; None if neither."""
    for name in ("trajectory.h5", "trajectory.h5.partial"):
        p = Path(run_dir) / name
        if p.is_file():
            return p
    return None


class Trajectory:
    """The H5MD frames of a run (positions and velocities in id order, [N, d] per frame)."""

    def __init__(self, path):
        import h5py  # only needed for snapshots

        self.path = Path(path)
        os.environ.setdefault("HDF5_USE_FILE_LOCKING", "FALSE")
        try:
            self._f = h5py.File(self.path, "r")
        except OSError as e:
            raise DataError(f"{self.path}: cannot open ({e})") from None
        try:
            self.box = float(self._f["particles/all/box/edges"][0])
            self.times = np.asarray(self._f["particles/all/position/time"][:], dtype=float)
            # positions are [frames, N, d]: d = 2 (disks) or 3 (spheres, box edges [L, L, L])
            shape = self._f["particles/all/position/value"].shape
            self.dimension = int(shape[2]) if len(shape) == 3 else 2
        except KeyError as e:
            raise DataError(f"{self.path}: not an H5MD trajectory ({e})") from None

    def close(self):
        self._f.close()

    def __enter__(self):
        return self

    def __exit__(self, *a):
        self.close()

    def frame(self, index):
        pos = np.asarray(self._f["particles/all/position/value"][index], dtype=float)
        vel = np.asarray(self._f["particles/all/velocity/value"][index], dtype=float)
        return float(self.times[index]), pos, vel

    def pick(self, wanted_times):
        """Indices of the frames nearest to each wanted time (t >= 0 frames), duplicates removed."""
        ok = np.flatnonzero(self.times >= 0)
        if ok.size == 0:
            return []
        if not wanted_times:
            return [int(i) for i in ok]
        picked = []
        for t in wanted_times:
            i = int(ok[np.argmin(np.abs(self.times[ok] - t))])
            if i not in picked:
                picked.append(i)
        return picked
