"""pyproject.toml describes the package that is built and installed by CMake: its version is the
project's (CMakeLists.txt project(), CITATION.cff, the newest release of CHANGELOG.md), its
package is python/granmd with its subpackages, and every dependency it names is a third-party
module that the package imports (scripts/check_imports.py checks that install_deps.sh installs
them)."""
from __future__ import annotations

import ast
import re
import sys
import tomllib
from pathlib import Path

SOURCE = Path(__file__).resolve().parents[2]


def pyproject():
    return tomllib.loads((SOURCE / "pyproject.toml").read_text(encoding="utf-8"))


def test_version_is_the_projects():
    version = pyproject()["project"]["version"]
    cmake = re.search(r"project\(granmd VERSION (\S+)", (SOURCE / "CMakeLists.txt").read_text()).group(1)
    citation = re.search(r'^version: "([^"]+)"', (SOURCE / "CITATION.cff").read_text(), re.M).group(1)
    released = re.search(r"^## \[(\d[^\]]*)\]", (SOURCE / "CHANGELOG.md").read_text(), re.M).group(1)
    assert version == cmake == citation == released, (version, cmake, citation, released)


def test_packages_are_python_granmd():
    setup = pyproject()["tool"]["setuptools"]
    assert setup["package-dir"] == {"": "python"}
    where = SOURCE / setup["packages"]["find"]["where"][0]
    # every folder of the package with an __init__.py is found by the include pattern
    packages = sorted(".".join(p.parent.relative_to(where).parts) for p in (where / "granmd").rglob("__init__.py"))
    assert packages == ["granmd", "granmd.figures"], packages
    assert all(re.fullmatch(setup["packages"]["find"]["include"][0].replace("*", ".*"), p) for p in packages)


def test_dependencies_are_what_the_package_imports():
    declared = {re.match(r"[A-Za-z0-9_.-]+", d).group(0).lower() for d in pyproject()["project"]["dependencies"]}
    imported = set()
    for f in (SOURCE / "python" / "granmd").rglob("*.py"):
        for node in ast.walk(ast.parse(f.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                imported.update(a.name.split(".")[0] for a in node.names)
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                imported.add(node.module.split(".")[0])
    third_party = {m.lower() for m in imported - set(sys.stdlib_module_names) - {"granmd", "__future__"}}
    assert declared == third_party, f"pyproject.toml names {sorted(declared)}, python/granmd imports {sorted(third_party)}"
    assert pyproject()["project"]["requires-python"] == ">=3.11"
