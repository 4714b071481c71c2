"""`cmake --install` gives a granmd that works outside the source tree.

Installs the build into a temporary prefix and uses it from a directory that is not the
checkout, with the checkout's paths hidden: the program (keys, a run, plot through the installed
Python package), the presets (reproduce --dry-run), and `import granmd` with the analysis.
"""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

SOURCE = Path(__file__).resolve().parents[2]
BUILD = Path(os.environ.get("GRANMD_BUILD_DIR", SOURCE / "build"))


@pytest.fixture(scope="module")
def prefix(tmp_path_factory):
    p = tmp_path_factory.mktemp("granmd_install") / "prefix"
    r = subprocess.run(["cmake", "--install", str(BUILD), "--prefix", str(p)], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    return p


def clean_env(prefix, site=None):
    """No variable pointing back at the checkout."""
    env = {k: v for k, v in os.environ.items()
           if k not in ("PYTHONPATH", "GRANMD_BINARY", "GRANMD_PYTHON_DIR", "GRANMD_DATA_DIR")}
    env["PATH"] = f"{prefix / 'bin'}:{env.get('PATH', '')}"
    if site is not None:
        env["PYTHONPATH"] = str(site)
    return env


def site_dir(prefix):
    found = list(prefix.glob("lib/python3*/site-packages/granmd/__init__.py"))
    assert len(found) == 1, list(prefix.rglob("__init__.py"))
    return found[0].parent.parent


def test_layout(prefix):
    assert (prefix / "bin" / "granmd").is_file()
    assert (prefix / "share" / "granmd" / "configs" / "presets" / "demo.toml").is_file()
    pkg = site_dir(prefix) / "granmd"
    assert list(pkg.glob("_granmd*.so")), list(pkg.iterdir())
    assert (pkg / "figures" / "report.py").is_file()
    installed = (pkg / "_installed.py").read_text()
    assert str(prefix / "share" / "granmd") in installed and str(prefix / "bin" / "granmd") in installed


def test_program_plot_and_reproduce_outside_the_source_tree(prefix, tmp_path):
    env = clean_env(prefix)
    keys = subprocess.run(["granmd", "keys"], cwd=tmp_path, env=env, capture_output=True, text=True)
    assert keys.returncode == 0 and "friction.mu" in keys.stdout, keys.stderr
    run = subprocess.run(
        ["granmd", "run", str(prefix / "share/granmd/configs/demo.toml"), "--out", "r",
         "--set", "system.n_particles=800", "--set", "initial.relax_time=1", "--set", "run.duration=10",
         "--set", "output.trajectory_times=[5,10]", "--set", "analysis.distribution_times=[5,10]",
         "--set", "output.progress=never"], cwd=tmp_path, env=env, capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
    plot = subprocess.run(["granmd", "plot", "r", "--out", "figs", "--report-only"], cwd=tmp_path, env=env,
                          capture_output=True, text=True)
    assert plot.returncode == 0, plot.stdout + plot.stderr
    assert (tmp_path / "figs" / "report.md").is_file()
    dry = subprocess.run(["granmd", "reproduce", "demo", "--runs-dir", "runs", "--dry-run"], cwd=tmp_path,
                         env=env, capture_output=True, text=True)
    assert dry.returncode == 0, dry.stdout + dry.stderr
    assert "[missing]" in dry.stdout and str(prefix / "bin" / "granmd") in dry.stdout


def test_import_and_analysis_from_the_installed_package(prefix, tmp_path):
    env = clean_env(prefix, site_dir(prefix))
    code = ("import granmd, numpy as np\n"  # noqa: UP031 (a %r in a code template)
            "assert granmd.__file__.startswith(%r), granmd.__file__\n"
            "rng = np.random.default_rng(1)\n"
            "x = rng.uniform(0, 50, (1000, 2)); v = rng.normal(size=(1000, 2))\n"
            "r = granmd.analyze_frame(x, v, 50.0, lattice=7)\n"
            "print(r.lattice, r.table('frame')['N'])\n" % str(prefix))
    r = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == ["7", "1000.0"]
