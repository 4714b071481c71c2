"""granmd from Python: the paper's per-frame analysis on anyone's arrays, and the engine.

    import granmd
    r = granmd.analyze_frame(positions, velocities, box)        # numpy arrays, any 2D square box
    r.length("psi", "0.25"), r.table("velocity/stats")["kurtosis"], r.fields["psi"]

    sim = granmd.Simulation("configs/demo.toml", set=["system.n_particles=2000"])
    sim.advance(1000); sim.positions, sim.velocities, sim.thermo()
    sim.images, sim.unwrapped_positions          # box crossings; x + image L (MSD)

A Simulation with set=["system.dimension=3", ...] runs spheres in a
cube; its arrays are then (N, 3) (sim.dimension says which).

Units are the project's (docs/analysis.md, "Units"): lengths in R1 (the hard-core radius),
velocities in R1/tau, energies in eps, times in tau = R1 sqrt(m/eps). Arrays from other codes
are taken in their own length unit; the defaults (coarse-graining side 7.125, cluster cut 1.1)
are in R1, so pass cell_side and cluster_cut in your unit if R1 is not 1 there.

The numbers are the C++ analysis's (the extension granmd._granmd, pybind11): the same function
the in-situ observer and `granmd analyze` call, giving the same tables as a run's
analysis/frame_<step>.h5 for the same arrays in the same order.

Subpackages: granmd.figures (figures and report from a reduction, no physics computed there),
granmd.plot / granmd.report / granmd.reproduce (what `granmd plot` and `granmd reproduce` run).
Importing granmd needs neither numpy nor the extension; analyze_frame and Simulation do.
"""
from __future__ import annotations

__all__ = ["analyze_frame", "FrameResult", "Simulation", "PhysicsError", "units"]


def _core():
    """The compiled extension, with a message saying how to build it when it is missing."""
    try:
        from . import _granmd
    except ImportError as e:
        raise ImportError(
            "granmd: the compiled part (granmd._granmd) is missing or does not load "
            f"({e}); build it with `make test` or `cmake --build build --target granmd_python`, "
            "or install granmd with `cmake --install build`") from e
    return _granmd


class FrameResult:
    """One frame's analysis: the tables of a frame file, by name, and the lattice fields.

    tables: {"frame", "psi/correlation", "psi/structure_factor", "u/correlation", ...,
    "velocity/histogram", "velocity/stats", "vortices", "clusters"}, each
    {"definition", "columns": {name: array}, "scalars": {name: value}, "units": {...},
    "definitions": {...}} (docs/file-formats.md, "Frame files").
    fields (with fields=True): M x M arrays indexed [y, x]: count, psi, ux, uy, vx, vy.
    """

    def __init__(self, raw):
        self.tables = raw["tables"]
        self.lattice = raw["lattice"]
        self.cell_side = raw["cell_side"]
        self.fields = raw.get("fields")

    def table(self, name):
        """{name: value or array} of one table: its scalars and its columns together."""
        try:
            t = self.tables[name]
        except KeyError:
            raise KeyError(f"no table {name!r}; tables: {', '.join(self.tables)}") from None
        return {**t["scalars"], **t["columns"]}

    def length(self, field, which="0.25"):
        """L of field ("psi" or "u") at C/C(0) = 0.25, 0.5 or its first zero ("zero"), in the
        positions' length unit (NaN if C/C(0) does not cross the level)."""
        return self.table(f"{field}/correlation")[f"L_{which}"]

    def correlation(self, field):
        """(r, C/C(0)) of field."""
        t = self.table(f"{field}/correlation")
        return t["r"], t["C"]

    def structure_factor(self, field):
        """(k, S(k)) of field."""
        t = self.table(f"{field}/structure_factor")
        return t["k"], t["S"]

    def __repr__(self):
        return f"FrameResult(M={self.lattice}, tables={list(self.tables)})"


def _box_length(box):
    """The side L of a square 2D box given as L, (Lx, Ly), or a GSD/freud box [Lx, Ly, Lz, xy, xz, yz]."""
    import numpy as np

    b = np.atleast_1d(np.asarray(box, dtype=float))
    if b.size == 1:
        L = float(b[0])
    elif b.size in (2, 3, 6):
        if b.size == 6 and np.any(b[3:] != 0):
            raise ValueError(f"box {b.tolist()}: tilted boxes are not supported (tilt factors must be 0)")
        if b[0] != b[1]:
            raise ValueError(f"box {b.tolist()}: the analysis needs a square box (Lx = Ly)")
        L = float(b[0])
    else:
        raise ValueError(f"box: expected L, (Lx, Ly) or [Lx, Ly, Lz, xy, xz, yz], got {b.size} numbers")
    if not np.isfinite(L) or L <= 0:
        raise ValueError(f"box: the side must be finite and > 0, got {L}")
    return L


def _columns(a, name, n=None):
    """x and y of an (N, 2) or (N, 3) array (a 3rd column must be constant: a 2D system)."""
    import numpy as np

    a = np.asarray(a, dtype=float)
    if a.ndim != 2 or a.shape[1] not in (2, 3):
        raise ValueError(f"{name}: expected an array of shape (N, 2) or (N, 3), got {a.shape}")
    if n is not None and a.shape[0] != n:
        raise ValueError(f"{name}: {a.shape[0]} rows, but positions have {n}")
    if a.shape[1] == 3 and a.shape[0] and np.ptp(a[:, 2]) != 0:
        raise ValueError(f"{name}: the third column varies: a 3D system (the analysis is 2D)")
    return np.ascontiguousarray(a[:, 0]), np.ascontiguousarray(a[:, 1])


def analyze_frame(positions, velocities, box, *, origin=None, time=0.0, lattice=None,
                  cell_side=None, cluster_cut=None, clusters=True, fields=False):
    """The paper's analysis of one frame (granmd's FrameAnalysis), as `granmd analyze` does it.

    positions, velocities: (N, 2) or (N, 3) arrays (z ignored if constant). box: L, (Lx, Ly) or a
    GSD/freud box (square, no tilt). origin: the box's lower corner, default 0 (granmd, LAMMPS
    with xlo = 0) or -L/2 when any position is negative (HOOMD, freud); positions are wrapped into
    [0, L) from there. lattice: M (boxes per side; default: round(L / cell_side)); cell_side,
    cluster_cut default to granmd's (7.125 and 1.1 R1). Returns a FrameResult.
    Raises ValueError for bad input (the message names the array or parameter).
    """
    import numpy as np

    core = _core()
    L = _box_length(box)
    x, y = _columns(positions, "positions")
    vx, vy = _columns(velocities, "velocities", x.size)
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
        raise ValueError("positions: not all finite")
    if origin is None:
        origin = -L / 2 if x.size and min(x.min(), y.min()) < 0 else 0.0
    x = np.mod(x - origin, L)
    y = np.mod(y - origin, L)
    # np.mod can return L itself for tiny negative inputs (rounding): fold those to 0
    x[x >= L] = 0.0
    y[y >= L] = 0.0
    kw = {}
    if lattice is not None:
        kw["lattice"] = int(lattice)
    if cell_side is not None:
        kw["cell_side"] = float(cell_side)
    if cluster_cut is not None:
        kw["cluster_cut"] = float(cluster_cut)
    raw = core.analyze_frame(x, y, vx, vy, L, time=float(time), clusters=bool(clusters),
                             fields=bool(fields), **kw)
    return FrameResult(raw)


def Simulation(config, *, set=(), toml=None):  # noqa: A002 (the CLI's --set)
    """A granmd simulation started as `granmd run` starts one (same bits for the same config).

    config: a TOML file (docs/config.md); or toml="..." text instead. set: overrides like
    --set, e.g. ["system.n_particles=2000", "friction.mu=0.2"]. The returned object has
    advance(steps), positions and velocities ((N, 2) arrays in id order), time, step, dt,
    box_length, dissipated_energy, thermo() (thermo.csv's columns) and config_toml.
    The elastic stage runs first (t < 0, no friction), as in a run.
    """
    core = _core()
    if toml is not None:
        return core.Simulation.from_toml(toml, list(set))
    return core.Simulation(str(config), list(set))


def __getattr__(name):
    if name == "PhysicsError":
        return _core().PhysicsError
    if name == "units":
        return _core().units
    if name == "__version__":
        return _core().__version__
    raise AttributeError(f"module 'granmd' has no attribute {name!r}")
