"""The one reader of granmd's tables (docs/analysis.md, "Outputs"; docs/file-formats.md).

A directory reduced by `granmd analyze` holds every table twice: in analysis.h5 and as a CSV file
with a '#' header. A table is named by its group path in analysis.h5:

    name                                  analysis.h5 group                  CSV file
    "lengths", "temperature", ...         /lengths, /temperature             lengths.csv, ...
    "frames/<step>/psi/correlation"       /frames/<step>/psi/correlation     curves/psi_correlation_<step>.csv
    "frames/<step>/velocity"              /frames/<step>/velocity            curves/velocity_<step>.csv
    "fits/haff", ...                      /fits/haff (scalars only)          (none: summary.json)

(<step> with 12 digits: `frame_name`). In analysis.h5 each column is a 1-D float64 dataset and
each scalar a 0-D one, both with the attributes `units` and `definition`; the group's attributes
are the table's `definition` and its other attributes; the root attributes describe the file.
The CSV file says the same in its header ("# granmd analysis table: NAME", "# definition: ...",
"# KEY: VALUE", "# scalar NAME = VALUE [UNITS]: DEFINITION", "# column NAME [UNITS]: DEFINITION"),
then a header row and the rows; the numbers are written to round trip, so both give the same
values. The committed report inputs (docs/figures/paper/ensembles/) hold the CSV files only.

    tables = Tables(directory)     # reads analysis.h5 if the directory has one, else the CSVs
    t = tables.table("lengths")    # a Table; DataError naming the directory and table if missing
    t["L_psi_0.25"], t.scalar("cell_side"), t.unit("t"), t.definitions["t"], t.attributes
    tables.frame_steps("psi/correlation")         # [step, ...] with that per-time table, sorted
    tables.table(frame_name(step, "psi/correlation"))
    read_csv(path)                 # one CSV file: a table above, or a plain one such as thermo.csv

Only reading: nothing here computes.
"""
from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

ANALYSIS_FILE = "analysis.h5"


class DataError(RuntimeError):
    """An analysis output is missing or malformed; the message names the file (or directory)."""


@dataclass
class Table:
    """One table: columns (float arrays, in the source's order), scalars (floats), the units and
    definitions of both (by name), the table's definition and its other attributes."""

    source: Path                 # the file it was read from (analysis.h5 or the CSV file)
    name: str = ""
    definition: str = ""
    columns: dict = field(default_factory=dict)
    scalars: dict = field(default_factory=dict)
    units: dict = field(default_factory=dict)
    definitions: dict = field(default_factory=dict)
    attributes: dict = field(default_factory=dict)

    def _where(self):
        return f"{self.source}" + (f" (table {self.name})" if self.name else "")

    def __getitem__(self, key):
        try:
            return self.columns[key]
        except KeyError:
            raise DataError(f"{self._where()}: no column '{key}' (columns: {', '.join(self.columns)})") from None

    def __contains__(self, key):
        return key in self.columns

    def __len__(self):
        return len(next(iter(self.columns.values()))) if self.columns else 0

    def scalar(self, key, default=math.nan):
        return self.scalars.get(key, default)

    def unit(self, key, default=""):
        """The unit of a column or scalar (units.py strings); default if it has none (thermo.csv
        carries no units)."""
        return self.units.get(key) or default


def frame_name(step, kind) -> str:
    """The name of a per-time table: frame_name(2000, "psi/correlation") ->
    "frames/000000002000/psi/correlation"; kind is "psi/correlation", "psi/structure_factor",
    the same for u, or "velocity"."""
    return f"frames/{int(step):012d}/{kind}"


def csv_name(name) -> str:
    """The CSV file (relative to the directory) that holds the table `name`."""
    parts = name.split("/")
    if parts[0] == "frames" and len(parts) >= 3:
        return f"curves/{'_'.join(parts[2:])}_{parts[1]}.csv"
    return f"{name}.csv"


# ------------------------------------------------------------------------------- CSV --
def _number(text):
    text = text.strip()
    return math.nan if text in ("nan", "-nan", "") else float(text)


def _header_line(t, body):
    """One '#' line of a granmd CSV header into the Table."""
    if body.startswith("granmd analysis table:"):
        t.name = body.split(":", 1)[1].strip()
    elif body.startswith("definition:"):
        t.definition = body.split(":", 1)[1].strip()
    elif body.startswith("scalar ") or body.startswith("column "):
        kind, rest = body.split(" ", 1)
        if kind == "scalar":          # scalar NAME = VALUE [UNITS]: DEFINITION
            key, _, rest = rest.partition(" = ")
            value, _, rest = rest.partition(" [")
            t.scalars[key.strip()] = _number(value)
        else:                         # column NAME [UNITS]: DEFINITION
            key, _, rest = rest.partition(" [")
        units, _, definition = rest.partition("]")
        t.units[key.strip()] = units
        t.definitions[key.strip()] = definition.removeprefix(":").strip()
    else:
        key, _, value = body.partition(":")
        t.attributes[key.strip()] = value.strip()


def _metadata(t, path):
    """<path>-metadata.json beside a CSV (what granmd writes since the CSVs became plain)."""
    try:
        meta = json.loads(path.read_text(encoding="utf-8"))
        t.name = meta["table"]
        t.definition = meta.get("definition", "")
        t.attributes.update(meta.get("attributes", {}))
        for sc in meta.get("scalars", []):
            value = sc["value"]
            t.scalars[sc["name"]] = math.nan if value is None else float(value)
            t.units[sc["name"]] = sc["units"]
            t.definitions[sc["name"]] = sc["definition"]
        for c in meta.get("columns", []):
            t.units[c["name"]] = c["units"]
            t.definitions[c["name"]] = c["definition"]
    except (OSError, ValueError, KeyError, TypeError) as e:
        raise DataError(f"{path}: not a granmd CSV metadata file ({e})") from None


def read_csv(path) -> Table:
    """A CSV written by granmd: a header row and rows, described by <path>-metadata.json when
    that exists (granmd >= 0.2), or by a '#' header inside the file (older reductions, such as
    the committed ones under docs/figures/)."""
    path = Path(path)
    if not path.is_file():
        raise DataError(f"{path}: not found")
    t = Table(source=path)
    meta = path.with_name(path.name + "-metadata.json")
    if meta.is_file():
        _metadata(t, meta)
    header, rows = None, []
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            line = line.rstrip("\n")
            if line.startswith("#"):
                _header_line(t, line[1:].strip())
            elif not line.strip():
                continue
            elif header is None:
                header = [h.strip() for h in line.split(",")]
            else:
                cells = line.split(",")
                if len(cells) != len(header):
                    raise DataError(f"{path}:{number}: {len(cells)} values, the header row has {len(header)}")
                try:
                    rows.append([_number(c) for c in cells])
                except ValueError:
                    raise DataError(f"{path}:{number}: not a number in '{line}'") from None
    if header is None:
        raise DataError(f"{path}: no header row")
    data = np.array(rows, dtype=float).reshape(len(rows), len(header))
    for j, h in enumerate(header):
        t.columns[h] = data[:, j]
    return t


# ------------------------------------------------------------------------------ HDF5 --
def _text(v):
    return v.decode("utf-8") if isinstance(v, bytes) else str(v)


def _open_h5(path):
    os.environ.setdefault("HDF5_USE_FILE_LOCKING", "FALSE")  # read beside a running granmd
    try:
        import h5py
    except ImportError:
        raise DataError(f"{path}: reading it needs h5py (Debian: python3-h5py)") from None
    try:
        return h5py.File(path, "r")
    except OSError as e:
        raise DataError(f"{path}: cannot open ({e})") from None


def _h5_table(f, path, name):
    """The table at group `name` of the open file f, or None if there is none."""
    import h5py

    g = f.get(name)
    if not isinstance(g, h5py.Group):
        return None
    t = Table(source=path, name=name)
    for key, value in g.attrs.items():
        if key == "definition":
            t.definition = _text(value)
        else:
            t.attributes[key] = _text(value)
    datasets = 0
    for key, ds in g.items():
        if not isinstance(ds, h5py.Dataset):
            continue  # a sub-table (frames/<step>/psi) or a group of tables (fits)
        datasets += 1
        if ds.ndim == 0:
            t.scalars[key] = float(ds[()])
        elif ds.ndim == 1:
            t.columns[key] = np.asarray(ds[()], dtype=float)
        else:
            raise DataError(f"{path}: {name}/{key} has {ds.ndim} dimensions; a table holds 1-D columns and 0-D scalars")
        t.units[key] = _text(ds.attrs.get("units", ""))
        t.definitions[key] = _text(ds.attrs.get("definition", ""))
    return t if datasets else None


# ------------------------------------------------------------------- a directory's tables --
class Tables:
    """The tables of one reduced directory: from its analysis.h5 when it has one, else from its
    CSV files. Tables are read when asked for (and kept)."""

    def __init__(self, directory):
        self.dir = Path(directory)
        h5 = self.dir / ANALYSIS_FILE
        self.h5 = h5 if h5.is_file() else None
        self._cache = {}

    @property
    def source(self) -> str:
        """"analysis.h5" or "csv": where the tables come from."""
        return ANALYSIS_FILE if self.h5 else "csv"

    def table(self, name) -> Table:
        if name not in self._cache:
            self._cache[name] = self._read(name)
        return self._cache[name]

    def _read(self, name):
        if self.h5 is None:
            path = self.dir / csv_name(name)
            if not path.is_file():
                raise DataError(f"{self.dir}: no table '{name}' (no {ANALYSIS_FILE}, and no {csv_name(name)})")
            t = read_csv(path)
            if t.name and t.name != name:
                raise DataError(f"{path}: holds the table '{t.name}', expected '{name}'")
            t.name = name
            return t
        with _open_h5(self.h5) as f:
            t = _h5_table(f, self.h5, name)
        if t is None:
            raise DataError(f"{self.dir}: no table '{name}' in {ANALYSIS_FILE}")
        return t

    def has(self, name) -> bool:
        if name in self._cache:
            return True
        if self.h5 is None:
            return (self.dir / csv_name(name)).is_file()
        try:
            self.table(name)
            return True
        except DataError:
            return False

    def frame_steps(self, kind):
        """The steps that have the per-time table `kind` ("psi/correlation", "velocity", ...),
        sorted."""
        if self.h5 is None:
            prefix = kind.replace("/", "_") + "_"
            cdir = self.dir / "curves"
            tails = [p.stem[len(prefix):] for p in cdir.glob(f"{prefix}*.csv")] if cdir.is_dir() else []
            return sorted(int(s) for s in tails if s.isdigit())
        with _open_h5(self.h5) as f:
            frames = f.get("frames")
            steps = [s for s in frames.keys() if s.isdigit() and kind in frames[s]] if frames is not None else []
        return sorted(int(s) for s in steps)

    def attributes(self) -> dict:
        """The root attributes of analysis.h5 (granmd_version, kind, runs, config_toml, ...);
        empty for a directory of CSV files, whose summary.json says the same."""
        if self.h5 is None:
            return {}
        with _open_h5(self.h5) as f:
            return {k: _text(v) for k, v in f.attrs.items()}
