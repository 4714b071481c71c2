"""A state exported with `granmd export RUN --format lammps-data` continues in LAMMPS itself
(Debian's `lmp`, installed by scripts/install_deps.sh).

LAMMPS reads the data file (lj units, atom_style atomic, 2D), writes its state back at step 0,
then moves the disks for 200 steps with no forces (pair_style zero, fix nve, fix enforce2d). The
checks, against the run's own trajectory.h5 read with h5py:
- step 0: the same ids, box, positions (unwrapped with the image flags: x + i L) and velocities,
  to the last bit (the data file holds shortest round-trip digits; LAMMPS parses them with strtod);
- step 200: every disk moved by v * 200 dt exactly as free flight predicts (relative 1e-12; a
  wrong id order, velocity unit, image flag or box would move them elsewhere), and LAMMPS's own
  image flags say the same wrapped position.
"""
from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import h5py
import numpy as np

SOURCE = Path(__file__).resolve().parents[2]
BUILD = Path(os.environ.get("GRANMD_BUILD_DIR", SOURCE / "build"))
GRANMD = os.environ.get("GRANMD_BINARY", str(BUILD / "granmd"))
LMP = shutil.which("lmp")

CONFIG = """[system]
n_particles = 400
[friction]
mu = 0.2
[initial]
seed = 5
relax_time = 1.0
[run]
duration = 6.0
[output]
thermo_every = 1.0
trajectory_times = [0.0, 6.0]
checkpoint_every = 0.0
progress = "never"
[analysis]
enabled = false
"""

STEPS, DT = 200, 1e-3

LAMMPS_INPUT = f"""units lj
dimension 2
atom_style atomic
boundary p p p
read_data state.data
pair_style zero 1.0
pair_coeff * *
neighbor 0.3 bin
timestep {DT}
fix move all nve
fix flat all enforce2d
write_dump all custom step0.dump id x y z vx vy vz ix iy modify sort id format float %.17g
run {STEPS}
write_dump all custom end.dump id x y z vx vy vz ix iy modify sort id format float %.17g
"""


def read_dump(path: Path):
    lines = path.read_text().splitlines()
    n = int(lines[lines.index("ITEM: NUMBER OF ATOMS") + 1])
    b = lines.index(next(x for x in lines if x.startswith("ITEM: BOX BOUNDS")))
    box = np.array([[float(v) for v in lines[b + 1 + k].split()] for k in range(3)])
    cols = lines[b + 4].split()[2:]
    table = np.array([[float(v) for v in x.split()] for x in lines[b + 5 : b + 5 + n]])
    return box, {c: table[:, k] for k, c in enumerate(cols)}


def test_exported_state_continues_in_lammps(tmp_path):
    assert LMP is not None, "no lmp on PATH: run scripts/install_deps.sh (Debian's lammps)"
    run = tmp_path / "run"
    (tmp_path / "run.toml").write_text(CONFIG)
    subprocess.run([GRANMD, "run", str(tmp_path / "run.toml"), "--out", str(run)], check=True,
                   capture_output=True)
    data = tmp_path / "state.data"
    subprocess.run([GRANMD, "export", str(run), "--format", "lammps-data", "--out", str(data)],
                   check=True, capture_output=True)
    with h5py.File(run / "trajectory.h5", "r") as f:
        p = f["particles/all"]
        L = float(p["box/edges"][0])
        x = p["position/value"][-1]
        v = p["velocity/value"][-1]
        image = p["image/value"][-1]
        ids = p["id"][:] if "id" in p and p["id"].ndim == 1 else np.arange(len(x))
    (tmp_path / "in.continue").write_text(LAMMPS_INPUT)
    done = subprocess.run([LMP, "-in", "in.continue", "-log", "none", "-screen", "none"],
                          cwd=tmp_path, capture_output=True, text=True)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]

    box, s0 = read_dump(tmp_path / "step0.dump")
    np.testing.assert_array_equal(box[:2, 1] - box[:2, 0], [L, L])
    np.testing.assert_array_equal(s0["id"], ids + 1)  # LAMMPS ids are granmd's + 1
    unwrapped = x + image * L
    lammps_unwrapped = np.c_[s0["x"] + s0["ix"] * L, s0["y"] + s0["iy"] * L]
    np.testing.assert_array_equal(lammps_unwrapped - box[:2, 0], unwrapped)
    np.testing.assert_array_equal(np.c_[s0["vx"], s0["vy"]], v)
    assert np.all(s0["z"] == 0) and np.all(s0["vz"] == 0)

    _, s1 = read_dump(tmp_path / "end.dump")
    moved = np.c_[s1["x"] + s1["ix"] * L, s1["y"] + s1["iy"] * L] - box[:2, 0]
    np.testing.assert_allclose(moved, unwrapped + v * STEPS * DT, rtol=1e-12, atol=1e-9 * L)
    np.testing.assert_array_equal(np.c_[s1["vx"], s1["vy"]], v)  # no force: velocities kept
    # the free-flight displacement is not negligible: a test that cannot tell v from 0 proves nothing
    assert np.abs(v * STEPS * DT).max() > 1e-3
