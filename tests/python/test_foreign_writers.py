"""`granmd analyze FILE` on files as their own writers make them: the gsd package's HOOMD schema
with HOOMD-blue's defaults (no times; velocities in frame 0 only unless asked) and MDAnalysis's
H5MD writer (a [frames, 3, 3] edge matrix, a 2D system stored in 3D). Each is analysed correctly,
with the temperature of every frame equal to <v^2>/2 of the velocities written, or refused with
the reason; none is analysed wrongly in silence.
"""
from __future__ import annotations

import csv
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

SOURCE = Path(__file__).resolve().parents[2]
BUILD = Path(os.environ.get("GRANMD_BUILD_DIR", SOURCE / "build"))
GRANMD = os.environ.get("GRANMD_BINARY", str(BUILD / "granmd"))
N, L = 2000, 80.0
STEPS = [0, 1000, 2000, 3000]


def frames(seed=3):
    rng = np.random.default_rng(seed)
    out = []
    for k, step in enumerate(STEPS):
        pos = np.c_[rng.uniform(-L / 2, L / 2, (N, 2)), np.zeros(N)].astype(np.float32)
        vel = np.c_[rng.normal(scale=1.0 / (1 + k), size=(N, 2)), np.zeros(N)].astype(np.float32)
        out.append((step, pos, vel))
    return out


def analyze(path, out, *sets):
    cmd = [GRANMD, "analyze", str(path), "--out", str(out)]
    for s in sets:
        cmd += ["--set", s]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=600)


def temperatures(out):
    with open(out / "temperature.csv") as f:
        rows = list(csv.DictReader(f))
    return [float(r["t"]) for r in rows], [float(r["T"]) for r in rows]


def expected_T(vel):
    v = vel[:, :2].astype(np.float64)
    return float(np.mean(np.sum(v * v, axis=1)) / 2)


def write_gsd(path, every_frame_velocity):
    import gsd.hoomd

    try:  # gsd >= 3 takes "w"; gsd 2 (Debian 12) "wb"
        handle = gsd.hoomd.open(str(path), "w")
    except ValueError:
        handle = gsd.hoomd.open(str(path), "wb")
    with handle as f:
        for k, (step, pos, vel) in enumerate(frames()):
            s = gsd.hoomd.Frame() if hasattr(gsd.hoomd, "Frame") else gsd.hoomd.Snapshot()
            s.configuration.step = step
            s.configuration.dimensions = 2
            s.configuration.box = [L, L, 0, 0, 0, 0]
            s.particles.N = N
            s.particles.position = pos
            if k == 0 or every_frame_velocity:  # HOOMD's write.GSD: velocities in frame 0 only
                s.particles.velocity = vel
            f.append(s)


def test_hoomd_gsd_with_velocities_in_frame_0_only_is_refused_naming_it(tmp_path):
    path = tmp_path / "hoomd-default.gsd"
    write_gsd(path, every_frame_velocity=False)
    r = analyze(path, tmp_path / "out")
    assert r.returncode == 2, r.stdout + r.stderr
    assert "frame 1 has no chunk 'particles/velocity' of its own" in r.stderr, r.stderr
    assert "momentum" in r.stderr and not (tmp_path / "out" / "summary.json").exists()


def test_hoomd_gsd_without_times_has_t_step_or_step_times_dt(tmp_path):
    path = tmp_path / "hoomd-momentum.gsd"
    write_gsd(path, every_frame_velocity=True)
    r = analyze(path, tmp_path / "steps")
    assert r.returncode == 0, r.stderr
    t, T = temperatures(tmp_path / "steps")
    assert t == [float(s) for s in STEPS]
    assert T == pytest.approx([expected_T(v) for _, _, v in frames()], rel=1e-12)
    r = analyze(path, tmp_path / "dt", "integrator.dt=0.005")
    assert r.returncode == 0, r.stderr
    t, _ = temperatures(tmp_path / "dt")
    assert t == pytest.approx([s * 0.005 for s in STEPS], rel=1e-15)
    assert "t = step x 0.005" in (tmp_path / "dt" / "summary.json").read_text()
    bad = analyze(path, tmp_path / "bad", "integrator.dt=-1")
    assert bad.returncode == 2 and "integrator.dt=DT, DT > 0" in bad.stderr, bad.stderr


MDA_WRITER = """
import sys, warnings
import numpy as np
warnings.simplefilter("ignore")
import MDAnalysis as mda
from MDAnalysis.coordinates.H5MD import H5MDWriter
path, n, L, tilt = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
data = np.load(sys.argv[5])
u = mda.Universe.empty(n, trajectory=True, velocities=True)
with H5MDWriter(path, n, velocities=True, convert_units=False) as w:
    for k, step in enumerate(data["steps"]):
        u.atoms.positions = data["pos"][k] + np.array([L / 2, L / 2, 0], dtype=np.float32)
        u.atoms.velocities = data["vel"][k]
        u.trajectory.ts.dimensions = [L, L, L, 90, 90, 90 - tilt]
        u.trajectory.ts.time = 0.5 * k
        u.trajectory.ts.data["step"] = int(step)
        w.write(u)
"""


def write_mdanalysis_h5md(path, tilt=0.0):
    """MDAnalysis's own H5MD writer, in a process of its own (as a user's script would be: it
    releases the file when it ends)."""
    fr = frames()
    arrays = path.with_suffix(".npz")
    np.savez(arrays, steps=np.array([s for s, _, _ in fr]), pos=np.array([p for _, p, _ in fr]),
             vel=np.array([v for _, _, v in fr]))
    r = subprocess.run([sys.executable, "-c", MDA_WRITER, str(path), str(N), str(L), str(tilt), str(arrays)],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr


def test_mdanalysis_h5md_with_a_3x3_box_is_read(tmp_path):
    path = tmp_path / "mda.h5md"
    write_mdanalysis_h5md(path)
    import h5py

    with h5py.File(path) as f:  # what MDAnalysis writes: an edge matrix per frame
        assert f["particles/trajectory/box/edges/value"].shape == (len(STEPS), 3, 3)
    r = analyze(path, tmp_path / "out")
    assert r.returncode == 0, r.stderr
    t, T = temperatures(tmp_path / "out")
    assert t == [0.0, 0.5, 1.0, 1.5]
    assert T == pytest.approx([expected_T(v) for _, _, v in frames()], rel=1e-6)  # float32 in the file


def test_mdanalysis_h5md_with_a_triclinic_box_is_refused(tmp_path):
    path = tmp_path / "tilted.h5md"
    write_mdanalysis_h5md(path, tilt=10.0)
    r = analyze(path, tmp_path / "out")
    assert r.returncode == 2, r.stderr
    assert "triclinic box" in r.stderr and "box/edges/value" in r.stderr, r.stderr


def test_a_missing_input_says_what_analyze_takes(tmp_path):
    r = analyze(tmp_path / "nonexistent.gsd", tmp_path / "out")
    assert r.returncode == 2
    assert "no such file or directory" in r.stderr and "trajectory file" in r.stderr, r.stderr


def test_compressed_xyz_and_binary_inputs_are_refused_by_name_without_raw_bytes(tmp_path):
    import gzip

    dump = tmp_path / "lj2d.dump"
    dump.write_text("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\n")
    gz = tmp_path / "lj2d.dump.gz"
    gz.write_bytes(gzip.compress(dump.read_bytes()))
    r = analyze(gz, tmp_path / "out")
    assert r.returncode == 2 and "gzip-compressed" in r.stderr and "gzip -dk" in r.stderr, r.stderr
    xyz = tmp_path / "trajectory.xyz"
    xyz.write_text('2\nLattice="10 0 0 0 10 0 0 0 0" Properties=species:S:1:pos:R:2 Time=0\nA 1 1\nA 2 2\n')
    r = analyze(xyz, tmp_path / "out")
    assert r.returncode == 2 and "an extended XYZ file" in r.stderr, r.stderr
    junk = tmp_path / "junk.data"
    junk.write_bytes(b"LAMMPS data\n\n1 atoms\n1 atom types\n0 \x1b[2J\x07\xff xlo xhi\n0 10 ylo yhi\n\n"
                     b"Atoms # atomic\n\n1 1 1 1 0\n")
    r = analyze(junk, tmp_path / "out")
    assert r.returncode == 2, r.stderr
    assert "\x1b" not in r.stderr and "\x07" not in r.stderr and "\\x1b[2J\\x07\\xff xlo xhi" in r.stderr, repr(r.stderr)


def test_an_unknown_command_is_named_with_the_list():
    r = subprocess.run([GRANMD, "frobnicate"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2
    assert "unknown command 'frobnicate'" in r.stderr and "run, analyze" in r.stderr, r.stderr


def test_an_overlapping_lammps_start_names_the_lammps_ids_and_no_impact(tmp_path):
    data = tmp_path / "ov.data"
    data.write_text("LAMMPS data file\n\n4 atoms\n1 atom types\n0 20 xlo xhi\n0 20 ylo yhi\n-0.5 0.5 zlo zhi\n\n"
                    "Atoms # atomic\n\n1 1 1.0 1.0 0.0\n2 1 5.0 5.0 0.0\n3 1 5.5 5.0 0.0\n4 1 10.0 10.0 0.0\n\n"
                    "Velocities\n\n1 0.1 0 0\n2 0 0.1 0\n3 0 0 0\n4 0.1 0.1 0\n")
    for relax in (0, 1):
        cfg = tmp_path / f"ov{relax}.toml"
        cfg.write_text(f'[initial]\nfile = "{data}"\nrelax_time = {relax}\n[run]\nduration = 1\n'
                       '[analysis]\nenabled = false\n')
        r = subprocess.run([GRANMD, "run", str(cfg), "--out", str(tmp_path / f"run{relax}")], capture_output=True,
                           text=True, timeout=120)
        assert r.returncode == 2, r.stderr
        assert "the atoms with LAMMPS ids 2 and 3 overlap: r = 0.500000" in r.stderr, r.stderr
        assert "impact" not in r.stderr, r.stderr


def lammps_dump(units):
    rng = np.random.default_rng(5)
    lines = []
    for step in (0, 100):
        if units:
            lines += ["ITEM: UNITS", units]
        lines += ["ITEM: TIMESTEP", str(step), "ITEM: NUMBER OF ATOMS", str(N), "ITEM: BOX BOUNDS pp pp pp",
                  f"0 {L}", f"0 {L}", "-0.5 0.5", "ITEM: ATOMS id type x y z vx vy vz"]
        for i in range(N):
            x, y = rng.uniform(0, L, 2)
            vx, vy = rng.normal(size=2)
            lines.append(f"{i + 1} 1 {x} {y} 0 {vx} {vy} 0")
    return "\n".join(lines) + "\n"


def test_one_unit_rule_lammps_dumps_in_lj_only_and_gsd_masses_of_one(tmp_path):
    ok = tmp_path / "lj.dump"
    ok.write_text(lammps_dump("lj"))
    r = analyze(ok, tmp_path / "lj")
    assert r.returncode == 0, r.stderr
    real = tmp_path / "real.dump"
    real.write_text(lammps_dump("real"))
    r = analyze(real, tmp_path / "real")
    assert r.returncode == 2, r.stderr
    assert "in LAMMPS units 'real'" in r.stderr and "lj units only" in r.stderr, r.stderr
    import gsd.hoomd

    path = tmp_path / "argon.gsd"
    try:
        handle = gsd.hoomd.open(str(path), "w")
    except ValueError:
        handle = gsd.hoomd.open(str(path), "wb")
    with handle as f:
        s = gsd.hoomd.Frame() if hasattr(gsd.hoomd, "Frame") else gsd.hoomd.Snapshot()
        s.configuration.dimensions = 2
        s.configuration.box = [L, L, 0, 0, 0, 0]
        s.particles.N = N
        _, pos, vel = frames()[0]
        s.particles.position = pos
        s.particles.velocity = vel
        s.particles.mass = np.full(N, 39.9, dtype=np.float32)
        f.append(s)
    r = analyze(path, tmp_path / "argon")
    assert r.returncode == 2 and "has mass 39.9" in r.stderr and "unit mass" in r.stderr, r.stderr
