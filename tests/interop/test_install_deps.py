"""scripts/install_deps.sh --test-venv is idempotent: an environment whose marker matches the
requirements' hash is kept as it is (no PyPI, no rebuild), and an unknown argument is refused.
Run on a copy of the script and the requirements in a scratch tree, so that the real
.venv-tests/ (in use by these tests) is never touched."""
from __future__ import annotations

import hashlib
import shutil
import subprocess
from pathlib import Path

SOURCE = Path(__file__).resolve().parents[2]


def scratch_tree(tmp_path):
    (tmp_path / "scripts").mkdir()
    for name in ("install_deps.sh", "test-requirements.txt"):
        shutil.copy(SOURCE / "scripts" / name, tmp_path / "scripts" / name)
    return tmp_path


def install(root, *args):
    return subprocess.run(["bash", str(root / "scripts" / "install_deps.sh"), *args],
                          capture_output=True, text=True, timeout=300)


def test_a_matching_environment_is_kept(tmp_path):
    root = scratch_tree(tmp_path)
    venv = root / ".venv-tests"
    (venv / "bin").mkdir(parents=True)
    (venv / "bin" / "python").write_text("#!/bin/sh\nexit 1\n")  # would fail if it were used
    (venv / "bin" / "python").chmod(0o755)
    (venv / "keep").write_text("untouched")
    digest = hashlib.sha256((root / "scripts" / "test-requirements.txt").read_bytes()).hexdigest()
    (venv / "requirements.sha256").write_text(digest + "\n")
    r = install(root, "--test-venv")
    assert r.returncode == 0, r.stdout + r.stderr
    assert "up to date with scripts/test-requirements.txt" in r.stdout
    assert (venv / "keep").read_text() == "untouched"


def test_without_the_flag_no_environment_is_made(tmp_path):
    root = scratch_tree(tmp_path)
    r = install(root)
    assert r.returncode == 0, r.stdout + r.stderr
    assert not (root / ".venv-tests").exists()


def test_an_unknown_argument_is_refused(tmp_path):
    r = install(scratch_tree(tmp_path), "--venv")
    assert r.returncode == 2
    assert "unknown argument '--venv'" in r.stderr
