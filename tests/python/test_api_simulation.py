"""granmd.Simulation as a class: runs by time or steps with the run's trajectory writers (their
files equal `granmd run`'s bit for bit), positions and velocities set (validated, copied, and
then stepped from), int64-safe step counts, Ctrl-C during a long advance, and the errors Python
users expect (FileNotFoundError, FileExistsError, ValueError, OverflowError).
Run by ctest (python.test_api_simulation) with PYTHONPATH=python and GRANMD_BINARY set.
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np
import pytest

import granmd

SOURCE = Path(__file__).resolve().parents[2]
BINARY = os.environ.get("GRANMD_BINARY", str(SOURCE / "build" / "granmd"))
DEMO = SOURCE / "configs" / "demo.toml"
SMALL = ["system.n_particles=500", "initial.relax_time=0", "output.progress=never", "run.threads=1"]


def test_run_by_time_with_writers_gives_granmd_runs_trajectories(tmp_path):
    sets = ["system.n_particles=2000", "initial.relax_time=2", "run.duration=20",
            "output.trajectory_times=[0,10,20]", "output.formats=[\"h5md\",\"gsd\",\"xyz\"]",
            "analysis.enabled=false", "output.progress=never", "run.threads=1"]
    run = tmp_path / "run"
    cmd = [BINARY, "run", str(DEMO), "--out", str(run)]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, capture_output=True)
    writers = [granmd.TrajectoryWriter(tmp_path / name, times=[0, 10, 20])
               for name in ("mine.h5", "mine.gsd", "mine.xyz")]
    with granmd.Simulation(DEMO, set=sets, writers=writers) as sim:
        assert sim.run(t=10) is sim and sim.step == round(10 / sim.dt)
        assert isinstance(sim.step, int)
        assert not (tmp_path / "mine.h5").exists()  # a .partial until closed
        sim.run(duration=10)
        assert sim.time == pytest.approx(20) and [w.frames for w in sim.writers] == [3, 3, 3]
    with h5py.File(run / "trajectory.h5") as a, h5py.File(tmp_path / "mine.h5") as b:
        for name in ("position/value", "velocity/value", "image/value", "position/step", "position/time",
                     "box/edges"):
            np.testing.assert_array_equal(b["particles/all/" + name][()], a["particles/all/" + name][()],
                                          err_msg=name)
    assert (tmp_path / "mine.gsd").read_bytes() == (run / "trajectory.gsd").read_bytes()
    assert (tmp_path / "mine.xyz").read_bytes() == (run / "trajectory.xyz").read_bytes()


def test_writer_errors_are_the_python_ones(tmp_path):
    (tmp_path / "old.h5").write_text("x")
    with pytest.raises(FileExistsError, match="old.h5"):
        granmd.TrajectoryWriter(tmp_path / "old.h5", every=10)
    granmd.TrajectoryWriter(tmp_path / "old.h5", every=10, overwrite=True)
    with pytest.raises(FileNotFoundError, match="no such directory"):
        granmd.TrajectoryWriter(tmp_path / "nope" / "t.h5", every=10)
    with pytest.raises(ValueError, match="format="):
        granmd.TrajectoryWriter(tmp_path / "t.dcd", every=10)
    with pytest.raises(ValueError, match="every= .* or times="):
        granmd.TrajectoryWriter(tmp_path / "t.h5", every=10, times=[1])
    with pytest.raises(ValueError, match="times: -1"):
        granmd.TrajectoryWriter(tmp_path / "t.h5", times=[-1])
    with pytest.raises(ValueError, match="every = 2.5"):
        granmd.TrajectoryWriter(tmp_path / "t.h5", every=2.5)


def test_configuration_errors_are_the_python_ones(tmp_path):
    with pytest.raises(FileNotFoundError) as e:
        granmd.Simulation(tmp_path / "nope.toml")
    assert e.value.filename == str(tmp_path / "nope.toml")
    with pytest.raises(FileNotFoundError, match="initial.file"):
        granmd.Simulation(DEMO, set=[f"initial.file=\"{tmp_path / 'missing.gsd'}\""])
    with pytest.raises(ValueError, match="friction.mu"):
        granmd.Simulation(DEMO, set=["friction.mu=-1"])


def test_step_counts_are_int64_safe_and_integers():
    elastic = granmd.Simulation(DEMO, set=[*SMALL, "initial.relax_time=1"])
    assert elastic.step < 0
    with pytest.raises(OverflowError):  # fits step + steps, but not int64 itself
        elastic.advance(2**63 + 10)
    sim = granmd.Simulation(DEMO, set=SMALL)
    sim.advance(10)
    started = time.monotonic()
    with pytest.raises(OverflowError, match="int64"):
        sim.advance(2**63 - 5)
    with pytest.raises(OverflowError):
        sim.advance(2**64)
    assert time.monotonic() - started < 5 and sim.step == 10
    with pytest.raises(OverflowError):  # the compiled class checks too
        sim._sim.advance(2**63 - 5)
    for bad in (2.5, -1, True, "3"):
        with pytest.raises(ValueError, match="steps"):
            sim.advance(bad)
    for bad in (float("nan"), float("inf")):
        with pytest.raises(ValueError, match="t = "):
            sim.run(t=bad)
        with pytest.raises(ValueError, match="duration = "):
            sim.run(duration=bad)
    with pytest.raises(ValueError, match="before the simulation's time"):
        sim.run(t=0)
    assert sim.step == 10


INTERRUPTED = """
import sys, granmd
sim = granmd.Simulation(sys.argv[1], set=sys.argv[2:])
try:  # "ready" inside the try: a signal landing right after it is caught too
    print("ready", flush=True)
    sim.advance(10**15)
except KeyboardInterrupt:
    print("interrupted at step", sim.step, flush=True)
"""


def test_ctrl_c_stops_a_long_advance_with_keyboard_interrupt():
    p = subprocess.Popen([sys.executable, "-c", INTERRUPTED, str(DEMO), *SMALL], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, env=os.environ)
    try:
        assert p.stdout.readline().strip() == "ready"
        time.sleep(1.0)
        sent = time.monotonic()
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=30)
    finally:
        if p.poll() is None:
            p.kill()
    assert time.monotonic() - sent < 10
    assert p.returncode == 0, err
    assert out.startswith("interrupted at step ") and int(out.split()[-1]) > 0, out


def test_positions_and_velocities_are_set_checked_and_copied():
    sim = granmd.Simulation(DEMO, set=SMALL)
    L, n, dt = sim.box_length, sim.n_particles, sim.dt
    x0 = sim.positions
    x0[0, 0] = -1.0  # the returned array is a copy
    assert sim.positions[0, 0] != -1.0
    # Unwrapped positions: wrapped into [0, L), the box lengths kept as images.
    shifted = sim.positions + np.array([3 * L, -2 * L])
    sim.positions = shifted
    np.testing.assert_allclose(sim.positions, shifted - np.array([3 * L, -2 * L]), atol=1e-9)
    np.testing.assert_array_equal(sim.images, np.tile([3, -2], (n, 1)))
    np.testing.assert_allclose(sim.unwrapped_positions, shifted, rtol=1e-15)
    # Every disk at the same velocity: the gas translates rigidly (no contact can start), so the
    # engine steps from the velocities set.
    before = sim.unwrapped_positions
    mine = np.tile([0.7, -0.2], (n, 1))
    sim.velocities = mine
    mine[:] = 0  # the simulation keeps its own copy
    np.testing.assert_array_equal(sim.velocities, np.tile([0.7, -0.2], (n, 1)))
    sim.advance(400)
    np.testing.assert_allclose(sim.unwrapped_positions - before, np.tile([0.7, -0.2], (n, 1)) * 400 * dt,
                               atol=1e-9)
    assert sim.thermo()["contacts"] == 0
    # Refused, naming what is wrong, the state unchanged.
    kept = sim.positions
    bad = kept.copy()
    bad[7, 1] = 1e300
    with pytest.raises(ValueError, match="positions: row 7 column 1 is 1e\\+300"):
        sim.positions = bad
    bad[7, 1] = np.nan
    with pytest.raises(ValueError, match="positions: row 7"):
        sim.positions = bad
    overlap = kept.copy()
    overlap[1] = overlap[0] + [0.1, 0]
    with pytest.raises(ValueError, match="positions: the new state cannot be stepped"):
        sim.positions = overlap
    with pytest.raises(ValueError, match="shape"):
        sim.positions = kept[:, :1]
    with pytest.raises(ValueError, match="velocities: row 3 column 0 is inf"):
        v = sim.velocities
        v[3, 0] = np.inf
        sim.velocities = v
    np.testing.assert_array_equal(sim.positions, kept)


def test_a_simulation_is_a_system_for_the_analysis_classes():
    sim = granmd.Simulation(DEMO, set=["system.n_particles=2000", "initial.relax_time=0",
                                       "output.progress=never", "run.threads=1"])
    sim.advance(50)
    by_sim = granmd.Lengths().compute(sim)
    by_arrays = granmd.Lengths().compute((sim.box_length, sim.positions), velocities=sim.velocities,
                                         time=sim.time)
    np.testing.assert_array_equal(by_sim.u_correlation, by_arrays.u_correlation)
    assert by_sim.time == sim.time
    assert granmd.VelocityDistribution().compute(sim).T == pytest.approx(sim.thermo()["temperature"], rel=1e-12)
