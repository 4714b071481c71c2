#!/usr/bin/env python3
"""Runs one interop test file with pytest in the interop tests' virtual environment.

    /usr/bin/python3 tests/interop/venv_pytest.py VENV TEST_FILE

ctest calls this (CMakeLists.txt, label `interop`): the tests need OVITO, freud, MDAnalysis, gsd
and ASE from PyPI, installed into VENV (.venv-tests/) by `scripts/install_deps.sh --test-venv`
(make test runs it). A missing or outdated environment fails here naming that command: a machine
without it must not pass these tests by skipping them.
"""
from __future__ import annotations

import hashlib
import os
import sys
from pathlib import Path


def main(argv):
    if len(argv) != 2:
        print("usage: venv_pytest.py VENV TEST_FILE", file=sys.stderr)
        return 2
    venv, test = Path(argv[0]), Path(argv[1])
    requirements = Path(__file__).resolve().parents[2] / "scripts" / "test-requirements.txt"
    python = venv / "bin" / "python"
    marker = venv / "requirements.sha256"
    want = hashlib.sha256(requirements.read_bytes()).hexdigest()
    if not python.exists() or not marker.exists():
        why = f"the interop tests' virtual environment {venv} is missing"
    elif marker.read_text().strip() != want:
        why = f"the interop tests' virtual environment {venv} was made for another scripts/test-requirements.txt"
    else:
        why = None
    if why:
        print(f"venv_pytest: {why}; run scripts/install_deps.sh --test-venv (make test does)", file=sys.stderr)
        return 1
    os.execv(str(python), [str(python), "-m", "pytest", "-q", "-p", "no:cacheprovider", str(test)])


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
