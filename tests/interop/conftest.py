"""The run the interop tests share, its exports, and granmd's own record of it.

One small run (3000 disks, mu = 0.3, 12 time units of cooling: about a second) with trajectory
frames at t = 0, 1, 10, 12 that are also in-situ analysis times (analysis/frame_<step>.h5: the
clusters), exported by `granmd export` to every format other programs open. The reference is the
run's own trajectory.h5, read with h5py: float64 positions in [0, L) in id order.
"""
from __future__ import annotations

import os
import subprocess
from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np
import pytest

SOURCE = Path(__file__).resolve().parents[2]
BUILD = Path(os.environ.get("GRANMD_BUILD_DIR", SOURCE / "build"))
GRANMD = os.environ.get("GRANMD_BINARY", str(BUILD / "granmd"))

CONFIG = """[system]
n_particles = 3000
[friction]
mu = 0.3
[initial]
relax_time = 2.0
seed = 7
[run]
duration = 12.0
[output]
thermo_every = 0.25
trajectory_times = [0.0, 1.0, 10.0, 12.0]
checkpoint_every = 0.0
progress = "never"
[analysis]
times_per_decade = 5
distribution_times = [10.0]
"""


def granmd(*args, cwd=None):
    r = subprocess.run([GRANMD, *map(str, args)], capture_output=True, text=True, timeout=600, cwd=cwd)
    assert r.returncode == 0, f"granmd {' '.join(map(str, args))}: {r.returncode}\n{r.stdout}\n{r.stderr}"
    return r


@dataclass
class Reference:
    """trajectory.h5 as granmd wrote it: [frames, N, 2] float64, id order."""
    L: float
    step: np.ndarray
    time: np.ndarray
    position: np.ndarray
    velocity: np.ndarray
    image: np.ndarray


@pytest.fixture(scope="session")
def run_dir(tmp_path_factory):
    base = tmp_path_factory.mktemp("interop")
    config = base / "config.toml"
    config.write_text(CONFIG)
    run = base / "run"
    granmd("run", config, "--out", run)
    return run


@pytest.fixture(scope="session")
def reference(run_dir):
    with h5py.File(run_dir / "trajectory.h5", "r") as f:
        edges = f["particles/all/box/edges"][()]
        assert edges[0] == edges[1]
        return Reference(float(edges[0]), f["particles/all/position/step"][()], f["particles/all/position/time"][()],
                         f["particles/all/position/value"][()], f["particles/all/velocity/value"][()],
                         f["particles/all/image/value"][()])


@pytest.fixture(scope="session")
def exports(run_dir):
    """Every export of the run, by format: gsd, xyz, h5md (3D box), lammps-data (frame 2)."""
    out = {}
    for fmt, extra, name in [("gsd", [], "trajectory.gsd"), ("xyz", [], "trajectory.xyz"),
                             ("h5md", ["--h5md-box", "3d"], "trajectory_3d.h5"),
                             ("lammps-data", ["--frame", "2"], "frame2.data")]:
        granmd("export", run_dir, "--format", fmt, "--out", run_dir / name, *extra)
        out[fmt] = run_dir / name
    return out
