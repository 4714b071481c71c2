"""tests/interop/venv_pytest.py, which ctest runs for every interop test: a missing or outdated
virtual environment fails (exit 1) naming the command that makes it, never skips."""
from __future__ import annotations

import hashlib
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
LAUNCHER = HERE / "venv_pytest.py"
REQUIREMENTS = HERE.parents[1] / "scripts" / "test-requirements.txt"


def launch(venv):
    return subprocess.run(["/usr/bin/python3", str(LAUNCHER), str(venv), str(HERE / "test_freud.py")],
                          capture_output=True, text=True, timeout=60)


def test_a_missing_environment_fails_naming_install_deps(tmp_path):
    r = launch(tmp_path / "no-venv")
    assert r.returncode == 1
    assert "virtual environment" in r.stderr and "is missing" in r.stderr
    assert "run scripts/install_deps.sh --test-venv" in r.stderr


def test_an_environment_of_other_requirements_fails(tmp_path):
    venv = tmp_path / "venv"
    (venv / "bin").mkdir(parents=True)
    (venv / "bin" / "python").symlink_to(sys.executable)
    (venv / "requirements.sha256").write_text("0" * 64 + "\n")
    r = launch(venv)
    assert r.returncode == 1
    assert "made for another scripts/test-requirements.txt" in r.stderr
    assert "run scripts/install_deps.sh --test-venv" in r.stderr


def test_the_environment_in_use_is_the_one_of_these_requirements():
    """This test runs inside it: its marker is the hash of the requirements file."""
    marker = Path(sys.prefix) / "requirements.sha256"
    assert marker.read_text().strip() == hashlib.sha256(REQUIREMENTS.read_bytes()).hexdigest()
