"""scripts/check_imports.py: every third-party import of python/, tests/ and scripts/ comes from a
package that scripts/install_deps.sh installs (a fresh clone once failed `make test` on a pandas
import that only a hand-installed machine had)."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

SOURCE = Path(__file__).resolve().parents[2]
CHECK = SOURCE / "scripts" / "check_imports.py"


def test_the_tree_imports_only_what_the_install_script_installs():
    r = subprocess.run([sys.executable, str(CHECK), str(SOURCE)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "numpy" in r.stdout and "h5py" in r.stdout


def test_a_missing_or_unlisted_module_fails_naming_it(tmp_path):
    (tmp_path / "scripts").mkdir()
    (tmp_path / "tests").mkdir()
    (tmp_path / "python").mkdir()
    text = (SOURCE / "scripts" / "install_deps.sh").read_text()
    assert " python3-markdown " in text
    (tmp_path / "scripts" / "install_deps.sh").write_text(text.replace(" python3-markdown ", " "))
    (tmp_path / "python" / "uses.py").write_text("import os\n\ndef f():\n    import markdown\n    import freud_is_not_here\n")
    r = subprocess.run([sys.executable, str(CHECK), str(tmp_path)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 1, r.stdout
    assert "freud_is_not_here: not installed (imported by python/uses.py)" in r.stdout, r.stdout
    assert "markdown: from Debian package(s) python3-markdown, which scripts/install_deps.sh does not list" in r.stdout, r.stdout


def test_interop_modules_are_checked_against_the_pinned_requirements(tmp_path):
    """tests/interop/ runs in the PyPI virtual environment: its modules must be pinned in
    scripts/test-requirements.txt (not installed by dpkg), and every line there pinned."""
    for folder in ("scripts", "python", "tests/interop"):
        (tmp_path / folder).mkdir(parents=True)
    (tmp_path / "scripts" / "install_deps.sh").write_text((SOURCE / "scripts" / "install_deps.sh").read_text())
    requirements = tmp_path / "scripts" / "test-requirements.txt"
    requirements.write_text("# comment\nfreud-analysis==3.4.0  # import freud\nMDAnalysis==2.11.0\n")
    (tmp_path / "tests" / "interop" / "test_x.py").write_text(
        "import freud\nimport MDAnalysis as mda\nfrom helper import thing\n\ndef f():\n    import not_pinned_anywhere\n")
    (tmp_path / "tests" / "interop" / "helper.py").write_text("thing = 1\n")
    r = subprocess.run([sys.executable, str(CHECK), str(tmp_path)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 1, r.stdout
    assert ("not_pinned_anywhere: imported by tests/interop/test_x.py, but no line of "
            "scripts/test-requirements.txt provides it") in r.stdout, r.stdout
    # freud (not a Debian module here) and MDAnalysis (the name's case differs) are pinned: no
    # complaint, and none from dpkg either
    assert "freud" not in r.stdout and "MDAnalysis" not in r.stdout, r.stdout

    (tmp_path / "tests" / "interop" / "test_x.py").write_text("import freud\nimport MDAnalysis\n")
    r = subprocess.run([sys.executable, str(CHECK), str(tmp_path)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout
    assert "2 module(s) of tests/interop/, each pinned in scripts/test-requirements.txt: MDAnalysis, freud" in r.stdout

    requirements.write_text("freud-analysis>=3  # import freud\nMDAnalysis==2.11.0\n")
    r = subprocess.run([sys.executable, str(CHECK), str(tmp_path)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 1, r.stdout
    assert "scripts/test-requirements.txt:1: 'freud-analysis>=3' is not pinned as name==version" in r.stdout, r.stdout
