"""granmd from Python: the paper's per-frame analysis on anyone's arrays, and the engine.

    import granmd
    r = granmd.analyze_frame(positions, velocities, box)        # numpy arrays: a square, or a cube (3D)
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
    import os
    # As the granmd program does (apps/granmd.cpp): OpenMP threads wait passively unless the user
    # chose otherwise; libgomp reads this once, when the extension loads it.
    os.environ.setdefault("OMP_WAIT_POLICY", "passive")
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
    fields (with fields=True): M x M arrays indexed [y, x]: count, psi, ux, uy, vx, vy; in 3D
    M x M x M arrays indexed [z, y, x], with uz and vz too. dimension: 2 or 3 (a 3D frame's
    "vortices" table holds no number: vortices are not measured in 3D).
    """

    def __init__(self, raw):
        self.tables = raw["tables"]
        self.lattice = raw["lattice"]
        self.cell_side = raw["cell_side"]
        self.dimension = raw.get("dimension", 2)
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
        return f"FrameResult(dimension={self.dimension}, M={self.lattice}, tables={list(self.tables)})"


def _box_length(box, three=False):
    """The side L of the box given as L, (Lx, Ly[, Lz]) or a GSD/freud box [Lx, Ly, Lz, xy, xz,
    yz]: a square in 2D; with three=True (a 3D frame) a cube, Lx = Ly = Lz (L alone: the cube L^3)."""
    import numpy as np

    b = np.atleast_1d(np.asarray(box, dtype=float))
    if b.size == 1:
        L = float(b[0])
    elif b.size in (2, 3, 6):
        if b.size == 6 and np.any(b[3:] != 0):
            raise ValueError(f"box {b.tolist()}: tilted boxes are not supported (tilt factors must be 0)")
        if b[0] != b[1]:
            raise ValueError(f"box {b.tolist()}: the analysis needs a square box (Lx = Ly)")
        if three and (b.size == 2 or b[2] != b[0]):
            raise ValueError(f"box {b.tolist()}: the positions are 3D (their z varies); the 3D analysis "
                             "needs a cube box, L or (L, L, L) or [L, L, L, 0, 0, 0]")
        L = float(b[0])
    else:
        raise ValueError(f"box: expected L, (Lx, Ly), (Lx, Ly, Lz) or [Lx, Ly, Lz, xy, xz, yz], got {b.size} numbers")
    if not np.isfinite(L) or L <= 0:
        raise ValueError(f"box: the side must be finite and > 0, got {L}")
    return L


def _columns(a, name, n=None, three=None):
    """The columns of an (N, 2) or (N, 3) array: (x, y) for a 2D system, (x, y, z) for a 3D one.
    A third column that is constant is a 2D system stored in 3D (HOOMD, LAMMPS `dimension 2`);
    one that varies makes the system 3D. three (for velocities): the positions' answer."""
    import numpy as np

    a = np.asarray(a, dtype=float)
    if a.ndim != 2 or a.shape[1] not in (2, 3):
        raise ValueError(f"{name}: expected an array of shape (N, 2) or (N, 3), got {a.shape}")
    if n is not None and a.shape[0] != n:
        raise ValueError(f"{name}: {a.shape[0]} rows, but positions have {n}")
    if three is None:
        three = a.shape[1] == 3 and a.shape[0] > 0 and np.ptp(a[:, 2]) != 0
    if three:
        if a.shape[1] != 3:
            raise ValueError(f"{name}: the positions are 3D (their z varies), so (N, 3) velocities are needed, got {a.shape}")
        return tuple(np.ascontiguousarray(a[:, d]) for d in range(3))
    if a.shape[1] == 3 and a.shape[0] and np.ptp(a[:, 2]) != 0:
        raise ValueError(f"{name}: the third column varies but the positions are 2D (their z is constant)")
    return np.ascontiguousarray(a[:, 0]), np.ascontiguousarray(a[:, 1])


def analyze_frame(positions, velocities, box, *, origin=None, time=0.0, lattice=None,
                  cell_side=None, cluster_cut=None, clusters=True, fields=False):
    """The paper's analysis of one frame (granmd's FrameAnalysis), as `granmd analyze` does it.

    positions, velocities: (N, 2) or (N, 3) arrays. A constant third column is a 2D system stored
    in 3D (ignored); a varying one is a 3D system, analysed on the M^3 lattice (C and S over
    spherical shells, no vortices), which needs (N, 3) velocities and a cube box. box: L, (Lx, Ly),
    (Lx, Ly, Lz) or a GSD/freud box (square or cube, no tilt). origin: the box's lower corner,
    default 0 (granmd, LAMMPS with xlo = 0) or -L/2 when any position is negative (HOOMD, freud);
    positions are wrapped into [0, L) from there. lattice: M (boxes per side; default:
    round(L / cell_side)); cell_side, cluster_cut default to granmd's (7.125 and 1.1 R1).
    Returns a FrameResult (its `dimension` is 2 or 3).
    Raises ValueError for bad input (the message names the array or parameter).
    """
    import numpy as np

    core = _core()
    pos = _columns(positions, "positions")
    three = len(pos) == 3
    L = _box_length(box, three)
    vel = _columns(velocities, "velocities", pos[0].size, three)
    if not all(np.all(np.isfinite(c)) for c in pos):
        raise ValueError("positions: not all finite")
    if origin is None:
        origin = -L / 2 if pos[0].size and min(c.min() for c in pos) < 0 else 0.0
    wrapped = []
    for c in pos:
        c = np.mod(c - origin, L)
        c[c >= L] = 0.0  # np.mod can return L itself for tiny negative inputs (rounding)
        wrapped.append(c)
    kw = {}
    if lattice is not None:
        kw["lattice"] = int(lattice)
    if cell_side is not None:
        kw["cell_side"] = float(cell_side)
    if cluster_cut is not None:
        kw["cluster_cut"] = float(cluster_cut)
    analyse = core.analyze_frame3 if three else core.analyze_frame
    raw = analyse(*wrapped, *vel, L, time=float(time), clusters=bool(clusters), fields=bool(fields), **kw)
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
