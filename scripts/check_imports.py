#!/usr/bin/env python3
"""Every module that the Python package, the tests and the scripts import is installed by
scripts/install_deps.sh: a missing install step fails here (in CI), not on a user's machine.

    /usr/bin/python3 scripts/check_imports.py [ROOT]

The interop tests (tests/interop/) run in the virtual environment that `install_deps.sh
--test-venv` makes from scripts/test-requirements.txt (PyPI): a module imported there must be
provided by a line of that file, pinned as name==version (the module is the distribution's name,
lower case with - as _, or the line's "# import NAME" comment: freud-analysis provides freud).

Reads every .py file under python/, tests/ and scripts/ with `ast` (imports inside functions
included), keeps the top-level names that are neither the standard library nor the project's own
(granmd, and modules that live beside the importing file), finds each with this interpreter and
asks dpkg which Debian package holds it; that package must be one install_deps.sh lists. A module
that is missing, or that was installed some other way (pip by hand), is reported with the files
that import it; exit 1 then, 0 when all are accounted for.
"""
from __future__ import annotations

import ast
import importlib.util
import re
import subprocess
import sys
from pathlib import Path


def imports_of(path):
    try:
        tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    except SyntaxError as e:
        raise SystemExit(f"check_imports: {path}: {e}") from None
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield alias.name.split(".")[0]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            yield node.module.split(".")[0]


def listed_packages(install_script):
    text = install_script.read_text()
    m = re.search(r"pkgs=\((.*?)\)", text, re.S)
    if not m:
        raise SystemExit(f"check_imports: {install_script}: no pkgs=(...) list")
    return set(m.group(1).split())


def with_dependencies(packages):
    """The listed packages and what they depend on directly (python3-h5py is a metapackage for
    python3-h5py-serial, which holds the module)."""
    out = set(packages)
    for p in packages:
        r = subprocess.run(["dpkg-query", "-W", "-f=${Depends}", p], capture_output=True, text=True)
        for alternative in r.stdout.split(","):
            for name in alternative.split("|"):
                name = name.strip().split(" ")[0].split(":")[0]
                if name:
                    out.add(name)
    return out


INTEROP = Path("tests") / "interop"
REQUIREMENTS = Path("scripts") / "test-requirements.txt"


def pinned_modules(requirements):
    """module (lower case) -> the requirement line that provides it; lines that are not name==version are
    returned as problems."""
    modules, problems = {}, []
    for number, line in enumerate(requirements.read_text().splitlines(), 1):
        spec, _, comment = line.partition("#")
        spec = spec.strip()
        if not spec:
            continue
        m = re.fullmatch(r"([A-Za-z0-9][A-Za-z0-9._-]*)==([A-Za-z0-9.+!-]+)", spec)
        if not m:
            problems.append(f"{REQUIREMENTS}:{number}: '{spec}' is not pinned as name==version")
            continue
        named = re.fullmatch(r"\s*import\s+([A-Za-z_][A-Za-z0-9_]*)\s*", comment)
        module = named.group(1) if named else m.group(1).replace("-", "_")
        modules[module.lower()] = spec  # distribution names are case-insensitive (MDAnalysis)
    return modules, problems


def owner(path):
    r = subprocess.run(["dpkg-query", "-S", str(path)], capture_output=True, text=True)
    if r.returncode != 0:
        return None
    return {line.split(":", 1)[0].split(",")[0].strip() for line in r.stdout.splitlines() if ":" in line}


def main(argv):
    root = Path(argv[0] if argv else Path(__file__).resolve().parents[1])
    packages = with_dependencies(listed_packages(root / "scripts" / "install_deps.sh"))
    used, used_by_interop = {}, {}
    for folder in ("python", "tests", "scripts"):
        for path in sorted((root / folder).rglob("*.py")):
            local = {p.stem for p in path.parent.glob("*.py")} | {p.name for p in path.parent.iterdir() if p.is_dir()}
            relative = path.relative_to(root)
            into = used_by_interop if INTEROP in relative.parents else used
            for name in imports_of(path):
                if name in sys.stdlib_module_names or name in ("granmd", "__future__") or name in local:
                    continue
                into.setdefault(name, set()).add(str(relative))
    problems = []
    if used_by_interop:
        pinned, problems = pinned_modules(root / REQUIREMENTS)
        for name in sorted(used_by_interop):
            if name.lower() not in pinned:
                where = ", ".join(sorted(used_by_interop[name])[:3])
                problems.append(f"{name}: imported by {where}, but no line of {REQUIREMENTS} provides it; pin "
                                "its distribution there (name==version, '# import NAME' where the names differ)")
    for name in sorted(used):
        where = ", ".join(sorted(used[name])[:3]) + (" ..." if len(used[name]) > 3 else "")
        spec = importlib.util.find_spec(name)
        if spec is None:
            problems.append(f"{name}: not installed (imported by {where}); add its Debian package to "
                            "scripts/install_deps.sh")
            continue
        origin = spec.origin if spec.origin not in (None, "namespace") else next(iter(spec.submodule_search_locations or []), None)
        pkgs = owner(origin) if origin else None
        if not pkgs:
            problems.append(f"{name}: {origin} belongs to no Debian package (installed by hand?); imported by "
                            f"{where}; scripts/install_deps.sh must install it")
        elif not pkgs & packages:
            problems.append(f"{name}: from Debian package(s) {', '.join(sorted(pkgs))}, which "
                            f"scripts/install_deps.sh does not list (imported by {where})")
    for p in problems:
        print(f"check_imports: {p}")
    if not problems:
        print(f"check_imports: {len(used)} third-party module(s), each from a package of scripts/install_deps.sh: "
              + ", ".join(sorted(used)))
        if used_by_interop:
            print(f"check_imports: {len(used_by_interop)} module(s) of {INTEROP}/, each pinned in {REQUIREMENTS}: "
                  + ", ".join(sorted(used_by_interop)))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
