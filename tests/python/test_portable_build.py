"""A build of the program alone, for this machine's own instruction set, gives the same bits.

Configures a second build with -DGRANMD_BUILD_TESTS=OFF -DGRANMD_BUILD_PYTHON=OFF
-DGRANMD_ARCH=native, and with GoogleTest and pybind11 made unfindable
(CMAKE_DISABLE_FIND_PACKAGE_*): the program must configure and build without them. Then the same
run (same seed, 2 threads) with the suite's portable binary and with the native one must write
the same thermo.csv and the same trajectory, bit for bit: -ffp-contract=off keeps FMA (which the
native ISA has here) out of the arithmetic, and nothing is reassociated.
"""
from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import h5py
import numpy as np

SOURCE = Path(__file__).resolve().parents[2]
BUILD = Path(os.environ.get("GRANMD_BUILD_DIR", SOURCE / "build"))
GRANMD = os.environ.get("GRANMD_BINARY", str(BUILD / "granmd"))


def run(binary, out):
    cmd = [binary, "run", str(SOURCE / "configs" / "demo.toml"), "--out", str(out), "--threads", "2",
           "--set", "system.n_particles=4000", "--set", "initial.relax_time=1", "--set", "run.duration=5",
           "--set", "output.trajectory_times=[2.5,5]", "--set", "analysis.enabled=false",
           "--set", "output.progress=never", "--set", "initial.seed=7"]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr


def test_native_program_alone_builds_without_gtest_or_pybind11_and_gives_the_same_bits(tmp_path):
    # the options README's cluster section gives
    readme = (SOURCE / "README.md").read_text()
    for option in ("-DGRANMD_BUILD_TESTS=OFF", "-DGRANMD_BUILD_PYTHON=OFF", "-DGRANMD_ARCH=native"):
        assert option in readme[readme.index("## On a cluster (Slurm)"):], option
    build = tmp_path / "native"
    conf = subprocess.run(
        ["cmake", "-S", str(SOURCE), "-B", str(build), "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
         "-DGRANMD_BUILD_TESTS=OFF", "-DGRANMD_BUILD_PYTHON=OFF", "-DGRANMD_ARCH=native",
         "-DCMAKE_DISABLE_FIND_PACKAGE_GTest=ON", "-DCMAKE_DISABLE_FIND_PACKAGE_pybind11=ON"],
        capture_output=True, text=True, timeout=600)
    assert conf.returncode == 0, conf.stdout + conf.stderr
    assert "GRANMD_ARCH=native (-march=native)" in conf.stdout, conf.stdout
    jobs = str(max(1, min(2, os.cpu_count() or 1)))
    b = subprocess.run(["cmake", "--build", str(build), "-j", jobs, "--target", "granmd"],
                       capture_output=True, text=True, timeout=1500)
    assert b.returncode == 0, b.stdout[-4000:] + b.stderr[-4000:]
    commands = json.loads((build / "compile_commands.json").read_text())
    assert commands and all("-march=native" in c["command"] and "-ffp-contract=off" in c["command"]
                            for c in commands), commands[0]["command"]
    assert not list(build.glob("test_*")) and not list(build.rglob("_granmd*.so"))
    # and the suite's own binary is the portable one
    portable = json.loads((BUILD / "compile_commands.json").read_text())
    assert all("-march=native" not in c["command"] for c in portable)

    run(GRANMD, tmp_path / "portable-run")
    run(str(build / "granmd"), tmp_path / "native-run")
    a, b = tmp_path / "portable-run", tmp_path / "native-run"
    assert (a / "thermo.csv").read_bytes() == (b / "thermo.csv").read_bytes()
    with h5py.File(a / "trajectory.h5") as fa, h5py.File(b / "trajectory.h5") as fb:
        for name in ("position", "velocity"):
            xa = fa[f"particles/all/{name}/value"][()]
            xb = fb[f"particles/all/{name}/value"][()]
            assert xa.shape == xb.shape and xa.shape[0] == 2
            assert np.array_equal(xa.view(np.uint64), xb.view(np.uint64)), name
