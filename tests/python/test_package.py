"""The granmd Python package (python/granmd): per-frame analysis on numpy arrays and the engine.

References: the CLI's own outputs for the same state (the in-situ frame files of a tiny run and
its trajectory, bit for bit), and brute-force numpy computations of what the analysis states it
computes (box counts, hardened fields, C(r) by direct sums over lattice pairs, velocity moments).
Run by ctest (python.test_package) with PYTHONPATH=python and GRANMD_BINARY set.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest

import granmd

SOURCE = Path(__file__).resolve().parents[2]
BINARY = os.environ.get("GRANMD_BINARY", str(SOURCE / "build" / "granmd"))
TINY = ["system.n_particles=2000", "initial.relax_time=2", "run.duration=20",
        "output.trajectory_times=[10,20]", "analysis.distribution_times=[10,20]",
        "output.progress=never", "run.threads=1"]


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("granmd_py") / "run"
    cmd = [BINARY, "run", str(SOURCE / "configs" / "demo.toml"), "--out", str(out)]
    for s in TINY:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    return out


def trajectory_frame(run, k):
    with h5py.File(run / "trajectory.h5") as f:
        p = f["particles/all"]
        return (p["position/value"][k], p["velocity/value"][k], float(p["box/edges"][0]),
                float(p["position/time"][k]), int(p["position/step"][k]))


def trajectory_images(run, k):
    with h5py.File(run / "trajectory.h5") as f:
        return f["particles/all/image/value"][k]


def frame_file(run, step):
    """{table: {name: value}} of analysis/frame_<step>.h5 (datasets of every group)."""
    out = {}
    with h5py.File(run / "analysis" / f"frame_{step:012d}.h5") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                table, _, key = name.rpartition("/")
                out.setdefault(table, {})[key] = obj[()]
        f.visititems(visit)
    return out


def equal_tables(cli, mine):
    """Asserts that every dataset of a frame file (frame_file) equals the same name in a
    FrameResult, exactly; returns how many were compared."""
    compared = 0
    for table, values in cli.items():
        got = mine.table(table)
        assert set(values) == set(got), table
        for name, value in values.items():
            np.testing.assert_array_equal(np.asarray(got[name], dtype=float),
                                          np.asarray(value, dtype=float), err_msg=f"{table}/{name}")
            compared += 1
    return compared


def test_import_needs_neither_numpy_nor_the_extension(tmp_path):
    # a copy of the package without the compiled part: import works, the analysis explains
    pkg = tmp_path / "granmd"
    shutil.copytree(SOURCE / "python" / "granmd", pkg,
                    ignore=shutil.ignore_patterns("_granmd*", "__pycache__"))
    code = ("import sys, granmd; assert 'numpy' not in sys.modules\n"
            "try:\n    granmd.analyze_frame([[0, 0]], [[0, 0]], 10)\n"
            "except ImportError as e:\n    print(e)\n")
    r = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True,
                       env={**os.environ, "PYTHONPATH": str(tmp_path)})
    assert r.returncode == 0, r.stderr
    assert "granmd._granmd" in r.stdout and "cmake --build build --target granmd_python" in r.stdout


def test_analysis_equals_the_cli_frame_files(run_dir):
    for k in (0, 1):
        x, v, L, t, step = trajectory_frame(run_dir, k)
        assert x.dtype == np.float64  # the trajectory keeps the state's bits
        mine = granmd.analyze_frame(x, v, L, time=t)
        cli = frame_file(run_dir, step)
        assert set(cli) == set(mine.tables)
        assert equal_tables(cli, mine) > 60


def test_fields_and_correlation_against_brute_force(run_dir):
    x, v, L, t, _ = trajectory_frame(run_dir, 1)
    M = 9
    r = granmd.analyze_frame(x, v, L, lattice=M, fields=True)
    assert r.lattice == M and r.fields["psi"].shape == (M, M)
    # counts: box (ix, iy) = floor(x / a); fields are indexed [y, x]
    a = L / M
    ix = np.minimum((x[:, 0] / a).astype(int), M - 1)
    iy = np.minimum((x[:, 1] / a).astype(int), M - 1)
    count = np.zeros((M, M), int)
    np.add.at(count, (iy, ix), 1)
    np.testing.assert_array_equal(r.fields["count"], count)
    psi = np.where(count > len(x) / M**2, 1.0, -1.0)
    np.testing.assert_array_equal(r.fields["psi"], psi)
    vx = np.zeros((M, M))
    np.add.at(vx, (iy, ix), v[:, 0])
    np.testing.assert_allclose(r.fields["vx"], np.where(count > 0, vx / np.maximum(count, 1), 0), atol=1e-13)
    # C(r) of psi by direct sums over all pairs of lattice sites, shells n - 1/2 <= |d| < n + 1/2
    d = psi - psi.mean()
    n_max = (M - 1) // 2
    sums, counts = np.zeros(n_max + 1), np.zeros(n_max + 1)
    for dy in range(M):
        for dx in range(M):
            ddx, ddy = (dx + M // 2) % M - M // 2, (dy + M // 2) % M - M // 2
            n = int(np.floor(np.hypot(ddx, ddy) + 0.5))
            if n <= n_max:
                sums[n] += np.mean(d * np.roll(np.roll(d, -dy, axis=0), -dx, axis=1))
                counts[n] += 1
    c_brute = (sums / counts) / (sums[0] / counts[0])
    r_lat, c = r.correlation("psi")
    np.testing.assert_allclose(r_lat, a * np.arange(n_max + 1), rtol=1e-12)
    np.testing.assert_allclose(c, c_brute, atol=1e-12)
    # velocity moments: T = <|v|^2>/2, kurtosis = <c^4>/<c^2>^2 pooled over x and y, about zero
    stats = r.table("velocity/stats")
    comps = v.ravel()
    np.testing.assert_allclose(stats["T"], np.mean(np.sum(v**2, axis=1)) / 2, rtol=1e-12)
    np.testing.assert_allclose(stats["kurtosis"], np.mean(comps**4) / np.mean(comps**2) ** 2, rtol=1e-12)


def test_other_box_conventions_give_the_same_analysis(run_dir):
    x, v, L, t, _ = trajectory_frame(run_dir, 1)
    ref = granmd.analyze_frame(x, v, L, lattice=11, fields=True)
    # HOOMD / freud: positions in [-L/2, L/2), box as [Lx, Ly, Lz, xy, xz, yz], z column = 0
    centred = np.column_stack([x - L / 2, np.zeros(len(x))])
    hoomd = granmd.analyze_frame(centred, np.column_stack([v, np.zeros(len(v))]), [L, L, 0, 0, 0, 0],
                                 lattice=11, fields=True)
    np.testing.assert_array_equal(hoomd.fields["count"], ref.fields["count"])
    for field in ("psi", "u"):
        for which in ("0.25", "0.5", "zero"):
            assert hoomd.length(field, which) == pytest.approx(ref.length(field, which), rel=1e-12)


def test_three_dimensional_frames_equal_the_cli_frame_files(tmp_path):
    """A 3D run's trajectory frames analysed from Python give its in-situ frame files' numbers,
    and the 3D fields are the box counts and hardened density of the positions."""
    out = tmp_path / "run3d"
    sets = ["system.dimension=3", "system.n_particles=3000", "system.number_density=0.1",
            "initial.relax_time=0.1", "run.duration=2", "output.trajectory_times=[0,2]",
            "analysis.cell_side=2.6", "analysis.distribution_times=[2]", "output.progress=never",
            "run.threads=1"]
    cmd = [BINARY, "run", str(SOURCE / "configs" / "demo.toml"), "--out", str(out)]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    for k in (0, 1):
        x, v, L, t, step = trajectory_frame(out, k)
        assert x.shape == (3000, 3)
        mine = granmd.analyze_frame(x, v, L, time=t, cell_side=2.6)
        assert mine.dimension == 3 and mine.lattice == 12
        cli = frame_file(out, step)
        # the file's vortices group holds no dataset, only measured = "no" and the reason
        assert set(mine.tables) - set(cli) == {"vortices"} and set(cli) < set(mine.tables)
        with h5py.File(out / "analysis" / f"frame_{step:012d}.h5") as f:
            assert "measured" in f["vortices"].attrs
        assert equal_tables(cli, mine) > 60
    # fields [z, y, x]: counts from floor(x / a), psi hardened at the mean count N / M^3
    M = 12
    r = granmd.analyze_frame(x, v, L, lattice=M, fields=True)
    a = L / M
    idx = [np.minimum((x[:, d] / a).astype(int), M - 1) for d in range(3)]
    count = np.zeros((M, M, M), int)
    np.add.at(count, (idx[2], idx[1], idx[0]), 1)
    np.testing.assert_array_equal(r.fields["count"], count)
    np.testing.assert_array_equal(r.fields["psi"], np.where(count > len(x) / M**3, 1.0, -1.0))
    vz = np.zeros((M, M, M))
    np.add.at(vz, (idx[2], idx[1], idx[0]), v[:, 2])
    np.testing.assert_allclose(r.fields["vz"], np.where(count > 0, vz / np.maximum(count, 1), 0), atol=1e-13)
    stats = r.table("velocity/stats")
    np.testing.assert_allclose(stats["T"], np.mean(np.sum(v**2, axis=1)) / 3, rtol=1e-12)
    assert r.table("vortices") == {}  # not measured in 3D


@pytest.mark.parametrize("call, message", [
    (lambda x, v, L: granmd.analyze_frame(x, v, (L, L / 2)), "square box"),
    (lambda x, v, L: granmd.analyze_frame(x, v, [L, L, 1, 0.1, 0, 0]), "tilted"),
    (lambda x, v, L: granmd.analyze_frame(x[:, :1], v, L), "positions: expected an array of shape"),
    (lambda x, v, L: granmd.analyze_frame(x, v[:-1], L), "velocities: 1999 rows"),
    (lambda x, v, L: granmd.analyze_frame(np.column_stack([x, np.arange(len(x))]), v, L),
     "positions are 3D .* velocities are needed"),
    (lambda x, v, L: granmd.analyze_frame(np.column_stack([x, np.arange(len(x))]),
                                          np.column_stack([v, v[:, 0]]), (L, L)), "cube box"),
    (lambda x, v, L: granmd.analyze_frame(np.column_stack([x, np.arange(len(x))]),
                                          np.column_stack([v, v[:, 0]]), [L, L, L / 2, 0, 0, 0]), "cube box"),
    (lambda x, v, L: granmd.analyze_frame(x, np.column_stack([v, np.arange(len(v))]), L),
     "velocities: the third column varies but the positions are 2D"),
    (lambda x, v, L: granmd.analyze_frame(np.where(np.arange(len(x))[:, None] == 3, np.nan, x), v, L),
     "not all finite"),
    (lambda x, v, L: granmd.analyze_frame(x, v, -1.0), "side must be finite and > 0"),
    (lambda x, v, L: granmd.analyze_frame(x, v, L, lattice=1), "lattice = 1"),
])
def test_bad_input_is_a_value_error_naming_it(run_dir, call, message):
    x, v, L, _, _ = trajectory_frame(run_dir, 0)
    with pytest.raises(ValueError, match=message):
        call(x, v, L)


def test_simulation_steps_as_granmd_run_does(run_dir):
    sim = granmd.Simulation(SOURCE / "configs" / "demo.toml", set=TINY)
    assert sim.step == -round(2 / sim.dt) and sim.time == pytest.approx(-2)
    for k in (0, 1):
        x, v, L, t, step = trajectory_frame(run_dir, k)
        sim.advance(step - sim.step)
        assert sim.step == step and sim.box_length == L
        np.testing.assert_array_equal(sim.positions, x)  # bit for bit, id order
        np.testing.assert_array_equal(sim.velocities, v)
        # The box crossings: as the run's particles/all/image, and the unwrapped positions.
        images = trajectory_images(run_dir, k)
        assert sim.images.dtype == np.int32
        np.testing.assert_array_equal(sim.images, images)
        np.testing.assert_array_equal(sim.unwrapped_positions, x + images * L)
    assert (sim.images != 0).any()  # disks near the edges crossed them by t = 20
    thermo = np.genfromtxt(run_dir / "thermo.csv", delimiter=",", names=True)
    last = thermo[-1]
    mine = sim.thermo()
    assert int(last["step"]) == sim.step
    for name in thermo.dtype.names:
        assert mine[name] == pytest.approx(float(last[name]), rel=1e-12, abs=1e-15), name


def test_simulation_in_three_dimensions_steps_as_granmd_run_does(tmp_path):
    overrides = ["system.dimension=3", "system.n_particles=1500", "system.number_density=0.2",
                 "initial.relax_time=0.5", "run.duration=1.0", "analysis.enabled=false",
                 "output.trajectory_times=[1.0]", "output.progress=never"]
    run = tmp_path / "run3d"
    cmd = [os.environ["GRANMD_BINARY"], "run", str(SOURCE / "configs" / "demo.toml"), "--out", str(run)]
    for o in overrides:
        cmd += ["--set", o]
    subprocess.run(cmd, check=True, capture_output=True)
    sim = granmd.Simulation(SOURCE / "configs" / "demo.toml", set=overrides)
    assert sim.dimension == 3
    with h5py.File(run / "trajectory.h5") as f:
        p = f["particles/all"]
        x, v, im = p["position/value"][-1], p["velocity/value"][-1], p["image/value"][-1]
        step = int(p["position/step"][-1])
    sim.advance(step - sim.step)
    assert sim.positions.shape == (1500, 3)
    np.testing.assert_array_equal(sim.positions, x)  # bit for bit, id order
    np.testing.assert_array_equal(sim.velocities, v)
    np.testing.assert_array_equal(sim.images, im)
    np.testing.assert_array_equal(sim.unwrapped_positions, x + im * sim.box_length)


def test_simulation_from_toml_text_and_its_errors(tmp_path):
    text = (SOURCE / "configs" / "demo.toml").read_text()
    sim = granmd.Simulation(None, toml=text, set=["system.n_particles=500", "initial.relax_time=0"])
    assert sim.positions.shape == (500, 2) and sim.step == 0
    e0 = sim.thermo()["energy_budget"]
    sim.advance(200)
    # friction on from t = 0: the budget KE + PE + W stays constant up to the integrator error
    assert sim.thermo()["energy_budget"] == pytest.approx(e0, rel=1e-4)
    assert sim.thermo()["etotal"] < sim.thermo()["energy_budget"]  # KE + PE has lost W
    assert sim.dissipated_energy > 0
    with pytest.raises(ValueError, match="friction.mu"):
        granmd.Simulation(SOURCE / "configs" / "demo.toml", set=["friction.mu=-1"])
    with pytest.raises(FileNotFoundError, match="nope.toml"):
        granmd.Simulation(tmp_path / "nope.toml")
    with pytest.raises(ValueError, match="steps = -1: expected >= 0"):
        sim.advance(-1)


def test_importing_the_figures_changes_no_matplotlib_state(tmp_path):
    """`import granmd.figures.figures` (and granmd.plot, granmd.figures.report) leaves matplotlib's
    rcParams and backend as they were: the report's style and the Agg backend are set by
    figures.draw when a figure is drawn (figure_style.use_figure_style), not on import."""
    # (reading rcParams["backend"] would itself resolve the backend: it is left out of the copy)
    code = ("import matplotlib; rc = matplotlib.rcParams\n"
            "before = {k: rc[k] for k in rc if k != 'backend'}\n"
            "import granmd.figures.figures, granmd.figures.report, granmd.plot\n"
            "changed = sorted(k for k in before if before[k] != rc[k])\n"
            "print(changed, rc._get_backend_or_none())\n")
    env = {"PYTHONPATH": str(SOURCE / "python"), "PATH": os.environ.get("PATH", "/usr/bin:/bin")}
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path, env=env)
    assert r.returncode == 0, r.stderr
    changed, backend = r.stdout.rsplit(" ", 1)
    assert changed == "[]", f"rcParams set on import: {changed}"
    assert backend.strip().lower() != "agg", "matplotlib.use('Agg') on import"
