"""Every CSV granmd writes opens with the usual calls of numpy and pandas, and its sidecar
<name>.csv-metadata.json describes it: the same values as analysis.h5 holds for the table.
"""
from __future__ import annotations

import json
import math
import os
import subprocess
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from granmd.figures.tables import Tables, read_csv

SOURCE = Path(__file__).resolve().parents[2]
BINARY = os.environ.get("GRANMD_BINARY", str(SOURCE / "build" / "granmd"))


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("granmd_csv") / "run"
    cmd = [BINARY, "run", str(SOURCE / "configs" / "demo.toml"), "--out", str(out)]
    for s in ["system.n_particles=1500", "initial.relax_time=2", "run.duration=20",
              "output.trajectory_times=[10,20]", "analysis.distribution_times=[10,20]",
              "output.progress=never", "run.threads=1"]:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    return out


def csv_files(run):
    files = sorted(p for p in run.rglob("*.csv") if p.parent.name != "analysis")
    assert len(files) > 20 and (run / "thermo.csv") in files
    return files


def test_numpy_and_pandas_read_every_csv(run_dir):
    for f in csv_files(run_dir):
        header = f.read_text().splitlines()[0].split(",")
        frame = pd.read_csv(f)
        assert list(frame.columns) == header, f
        data = np.genfromtxt(f, delimiter=",", names=True)
        assert len(data.dtype.names) == len(header), f
        ours = read_csv(f)
        for j, name in enumerate(header):
            # pandas' default parser is fast, not exact (a few ulp); float_precision="round_trip" is
            np.testing.assert_allclose(frame[name].to_numpy(dtype=float), ours.columns[name], rtol=1e-12,
                                       atol=0, err_msg=f"{f} {name}")
            exact = pd.read_csv(f, float_precision="round_trip")[name].to_numpy(dtype=float)
            np.testing.assert_array_equal(exact, ours.columns[name], err_msg=f"{f} {name}")
            np.testing.assert_array_equal(np.atleast_1d(data[data.dtype.names[j]]), ours.columns[name],
                                          err_msg=f"{f} {name}")


def test_the_metadata_describes_the_table_as_analysis_h5_does(run_dir):
    h5 = Tables(run_dir)  # analysis.h5
    checked = 0
    for f in csv_files(run_dir):
        meta_path = f.with_name(f.name + "-metadata.json")
        if f.name == "thermo.csv":
            assert not meta_path.exists()  # thermo.csv is documented column by column instead
            continue
        meta = json.loads(meta_path.read_text())
        assert meta["csv"] == f.name
        assert [c["name"] for c in meta["columns"]] == f.read_text().splitlines()[0].split(",")
        table = h5.table(meta["table"])
        assert meta["definition"] == table.definition
        for c in meta["columns"]:
            assert c["units"] == table.units[c["name"]], (f, c["name"])
        for s in meta["scalars"]:
            ref = table.scalars[s["name"]]
            assert (s["value"] is None and math.isnan(ref)) or s["value"] == ref, (f, s["name"])
            assert s["units"] == table.units[s["name"]]
        checked += 1
    assert checked > 20
