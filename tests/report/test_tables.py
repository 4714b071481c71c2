"""The table reader (python/granmd/figures/tables.py) gives the same tables from analysis.h5 and
from the CSV files of the same reduction, and names the directory and the table it cannot find.

    test_tables.py RUN_DIR     a directory reduced by granmd (with analysis.h5, the CSVs, curves/)
    test_tables.py             makes a tiny run with <source>/build/granmd (or $GRANMD_BINARY)

A copy of RUN_DIR without analysis.h5 is read through the CSV fallback; every table (the
top-level ones and every per-time table) must have the same columns, scalars, units, definitions,
definition and attributes, and equal numbers (NaN where NaN). Run by tests/report/test_report.cpp
(Report.TablesReadTheSameFromAnalysisH5AndCsv) with Debian's python3; prints "N failure(s)".
"""
import math
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

SOURCE = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(SOURCE / "python"))
from granmd.figures import data  # noqa: E402
from granmd.figures.tables import DataError, Tables, frame_name, read_csv  # noqa: E402

TOP = ["temperature", "local_exponent", "lengths", "porod", "velocity_stats", "clusters", "cluster_sizes", "runs"]
KINDS = ["psi/correlation", "psi/structure_factor", "u/correlation", "u/structure_factor", "velocity"]

failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL:", what)


def same_numbers(a, b):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return a.shape == b.shape and bool(np.all((a == b) | (np.isnan(a) & np.isnan(b))))


def compare(name, h, c):
    """Table h (from analysis.h5) against table c (from its CSV file)."""
    check(h.name == c.name == name, f"{name}: names {h.name!r} / {c.name!r}")
    check(h.definition == c.definition and h.definition, f"{name}: definitions {h.definition!r} / {c.definition!r}")
    check(h.attributes == c.attributes, f"{name}: attributes {h.attributes} / {c.attributes}")
    check(sorted(h.columns) == sorted(c.columns), f"{name}: columns {sorted(h.columns)} / {sorted(c.columns)}")
    check(sorted(h.scalars) == sorted(c.scalars), f"{name}: scalars {sorted(h.scalars)} / {sorted(c.scalars)}")
    check(len(h) == len(c), f"{name}: {len(h)} / {len(c)} rows")
    for k in h.columns:
        if k in c:
            check(same_numbers(h[k], c[k]), f"{name}: column {k} differs")
    for k, v in h.scalars.items():
        w = c.scalar(k)
        check(v == w or (math.isnan(v) and math.isnan(w)), f"{name}: scalar {k} = {v} / {w}")
    check(h.units == c.units, f"{name}: units {h.units} / {c.units}")
    check(h.definitions == c.definitions, f"{name}: per-column definitions differ")
    check(all(h.units.get(k) for k in list(h.columns) + list(h.scalars)), f"{name}: a column or scalar without units")


def expect_error(call, *words):
    try:
        call()
    except DataError as e:
        check(all(w in str(e) for w in words), f"the error '{e}' does not name {words}")
        return
    check(False, f"no DataError (expected one naming {words})")


def tiny_run(root):
    granmd = os.environ.get("GRANMD_BINARY") or str(SOURCE / "build" / "granmd")
    run = root / "run"
    subprocess.run([granmd, "run", str(SOURCE / "configs" / "demo.toml"), "--out", str(run), "--threads", "1",
                    "--set", "system.n_particles=1500", "--set", "initial.relax_time=2", "--set", "run.duration=10",
                    "--set", "output.trajectory_times=[5,10]", "--set", "analysis.distribution_times=[5,10]",
                    "--set", "output.progress=never"], check=True, stdout=subprocess.DEVNULL)
    return run


def main():
    with tempfile.TemporaryDirectory(prefix="granmd_tables_") as tmp:
        tmp = Path(tmp)
        run = Path(sys.argv[1]) if len(sys.argv) > 1 else tiny_run(tmp)
        csv_dir = tmp / "csv_only"
        shutil.copytree(run, csv_dir, ignore=shutil.ignore_patterns("*.h5", "analysis"))
        h5, csv = Tables(run), Tables(csv_dir)
        check(h5.source == "analysis.h5", f"{run}: read from {h5.source}, expected analysis.h5")
        check(csv.source == "csv", f"{csv_dir}: read from {csv.source}, expected the CSV files")
        compared = 0
        for name in TOP:
            compare(name, h5.table(name), csv.table(name))
            compared += 1
        for kind in KINDS:
            steps = h5.frame_steps(kind)
            check(steps and steps == csv.frame_steps(kind), f"frame steps of {kind}: {steps} / {csv.frame_steps(kind)}")
            for step in steps:
                name = frame_name(step, kind)
                compare(name, h5.table(name), csv.table(name))
                compared += 1
        # the fits are tables of scalars in analysis.h5 only (summary.json has them for the CSV side)
        haff = h5.table("fits/haff")
        check(not haff.columns and "tau" in haff.scalars and haff.unit("tau") == "tau", "fits/haff: scalars")
        check(h5.attributes().get("kind") in ("run", "ensemble") and csv.attributes() == {}, "root attributes")
        # Reduced reads through the same reader
        check(same_numbers(data.Reduced(run).table("lengths")["t"], data.Reduced(csv_dir).table("lengths")["t"]),
              "Reduced.table differs between the sources")
        # a missing table or column names the directory and the table
        for tables, d in ((h5, run), (csv, csv_dir)):
            expect_error(lambda: tables.table("no_such_table"), str(d), "no_such_table")
            expect_error(lambda: tables.table(frame_name(1, "psi/correlation")), str(d), "frames/000000000001/psi/correlation")
            expect_error(lambda: tables.table("lengths")["no_such_column"], "lengths", "no_such_column")
            check(not tables.has("no_such_table") and tables.has("lengths"), f"{d}: has()")
        expect_error(lambda: read_csv(tmp / "missing.csv"), "missing.csv")
        # a plain CSV (a run's thermo.csv) reads through the same parser
        if (run / "thermo.csv").is_file():
            thermo = read_csv(run / "thermo.csv")
            check("time" in thermo and len(thermo) > 2 and not thermo.units, "thermo.csv")
        # a malformed CSV is refused with its line
        bad = tmp / "bad.csv"
        bad.write_text("a,b\n1,2\n3\n")
        expect_error(lambda: read_csv(bad), "bad.csv:3")
        print(f"test_tables: {compared} tables compared between analysis.h5 and the CSV files of {run}; "
              f"{len(failures)} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
