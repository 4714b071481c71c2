"""The paper's per-frame analysis as one class per measurement, in the style of freud and HOOMD:

    lengths = granmd.Lengths(lattice=11).compute((box, points), velocities=v)
    lengths.psi_L_quarter, lengths.r, lengths.psi_correlation

Each class is built with its parameters (checked at once: ValueError naming the parameter),
`compute(system)` returns the object itself, and its results are numpy arrays and floats,
documented with their units. `system` is anything systems.frame_of takes: a (box, points) pair,
a gsd.hoomd.Frame, an MDAnalysis Universe or AtomGroup, a freud-like box with points, or a
granmd.Simulation.

Every number is computed by the C++ FrameAnalysis (granmd._granmd.analyze_frame[3]), the
function `granmd analyze` and a run's in-situ observer call; the properties read its result from
the frame file's tables (frame_tables), so they equal a run's analysis/frame_<step>.h5 bit for bit
for the same arrays in the same order. Nothing is computed here.

Units: lengths in the positions' unit (R1 for granmd's own data), wavenumbers in its inverse,
velocities in the velocities' unit, temperatures in (velocity unit)^2 (eps for granmd, m = 1),
times as given (tau). The default cell side (7.125) and cluster cut (1.1) are in R1: pass your
own when R1 is not 1 in your unit.
"""
from __future__ import annotations

import math
import numbers

__all__ = ["Lengths", "StructureFactor", "VelocityDistribution", "Vortices", "Clusters",
           "FrameResult", "analyze_frame"]

CELL_SIDE = 7.125   # R1: the paper's coarse-graining side (config analysis.cell_side)
CLUSTER_CUT = 1.1   # R1: the friendship distance (config analysis.cluster_cut)


def _core():
    from . import _core as core
    return core()


def check_lattice(lattice):
    """M as an int: None or 0 -> 0 (round(L / cell_side)); an integer >= 2; else ValueError."""
    if lattice is None:
        return 0
    if isinstance(lattice, bool) or not isinstance(lattice, numbers.Real):
        raise ValueError(f"lattice = {lattice!r}: expected an integer M >= 2 (boxes per side) or None")
    if isinstance(lattice, numbers.Integral) or (math.isfinite(lattice) and float(lattice).is_integer()):
        m = int(lattice)
        if m == 0 or m >= 2:
            return m
    raise ValueError(f"lattice = {lattice!r}: expected an integer M >= 2 (boxes per side), or None "
                     "for round(L / cell_side)")


def check_length(value, name):
    """A finite length > 0 as a float; else ValueError naming it."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not (math.isfinite(value) and value > 0):
        raise ValueError(f"{name} = {value!r}: expected a finite length > 0")
    return float(value)


def _frame(system, velocities, time, origin):
    from .systems import frame_of
    return frame_of(system, velocities=velocities, time=time, origin=origin)


def _analyse(frame, *, lattice=0, cell_side=CELL_SIDE, cluster_cut=CLUSTER_CUT, clusters=False,
             fields=False):
    """The C++ FrameAnalysis of a systems.Frame; zero velocities stand in for absent ones (the
    velocity results are then not reported by the classes)."""
    import numpy as np

    core = _core()
    if clusters and not cluster_cut < frame.box_length / 2:
        raise ValueError(f"cluster_cut = {cluster_cut}: must be < L/2 = {frame.box_length / 2} "
                         "(minimum image)")
    vel = frame.velocities
    if vel is None:
        vel = tuple(np.zeros_like(frame.positions[0]) for _ in range(frame.dimension))
    analyse = core.analyze_frame3 if frame.dimension == 3 else core.analyze_frame
    return analyse(*frame.positions, *vel, frame.box_length, time=frame.time, lattice=lattice,
                   cell_side=cell_side, cluster_cut=cluster_cut, clusters=clusters, fields=fields)


def _smallest_lattice(frame, who):
    """M = 2 for the measurements the lattice does not enter (velocities, clusters): FrameAnalysis
    coarse-grains every frame, and 2 boxes per side cost least. A box side must stay >= 1 R1
    (analysis/lattice.cpp), so L < 2 cannot be analysed: lengths must be in R1 or a unit like it."""
    if frame.box_length < 2:
        raise ValueError(f"{who}: box side L = {frame.box_length} < 2: granmd's frame analysis needs "
                         "boxes of side >= 1 (R1) on a lattice of >= 2 per side; give lengths in R1")
    return 2


def _value(table, name, doc, needs_velocities=False):
    """A read-only property: `name` (a column or scalar) of frame-file table `table`."""
    def get(self):
        self._check(needs_velocities)
        t = self._raw["tables"][table]
        return t["columns"][name] if name in t["columns"] else t["scalars"][name]
    get.frame_entry = (table, name)  # where it lives: tests/python/test_api_analysis.py checks
    return property(get, doc=doc)  # each scalar against the descriptors (_granmd.observables)


class _FrameMeasurement:
    """What every analysis class shares: compute(), the frame's scalars, the raw tables."""

    _tables = ()             # the frame-file tables this class reports
    _needs_velocities = False

    def __init__(self, *, lattice=None, cell_side=CELL_SIDE):
        self._lattice = check_lattice(lattice)
        self._cell_side = check_length(cell_side, "cell_side")
        self._raw = None
        self._has_velocities = False

    def compute(self, system, *, velocities=None, time=None, origin=None):
        """Analyses one frame of `system` ((box, points), gsd.hoomd.Frame, MDAnalysis Universe
        or AtomGroup, freud-like box with points, granmd.Simulation); velocities: (N, d) array
        overriding the system's; time: the frame's time (default: the system's, else 0);
        origin: the box's lower corner (default: see granmd.systems). Returns self."""
        frame = _frame(system, velocities, time, origin)
        if self._needs_velocities and frame.velocities is None:
            raise ValueError(f"{type(self).__name__}: the system has no velocities; pass velocities=")
        self._raw = self._run(frame)
        self._has_velocities = frame.velocities is not None
        return self

    def _run(self, frame):
        return _analyse(frame, lattice=self._lattice, cell_side=self._cell_side)

    def _check(self, needs_velocities=False):
        if self._raw is None:
            raise AttributeError(f"{type(self).__name__}: call compute(system) first")
        if needs_velocities and not self._has_velocities:
            raise AttributeError(f"{type(self).__name__}: the u field needs velocities; the system "
                                 "had none (pass velocities= to compute)")

    @property
    def tables(self):
        """This measurement's frame-file tables: {name: {"columns", "scalars", "units",
        "definitions", "definition"}}, as analysis/frame_<step>.h5 holds them (with the "frame"
        table, box, lattice and counts, for the lattice measurements)."""
        self._check()
        return {k: v for k, v in self._raw["tables"].items() if k in self._tables}

    box_length = _value("frame", "L", "Box side L (length unit).")
    time = _value("frame", "time", "The frame's time (tau for granmd's data).")
    n_particles = _value("frame", "N", "Particles N (float, as the frame file stores it).")

    @property
    def dimension(self):
        """2 or 3."""
        self._check()
        return self._raw["dimension"]

    def __repr__(self):
        state = "not computed" if self._raw is None else f"M={self._raw['lattice']}, d={self._raw['dimension']}"
        return f"granmd.{type(self).__name__}({state})"


class _LatticeMeasurement(_FrameMeasurement):
    @property
    def lattice(self):
        """M: boxes per side of the coarse-graining lattice (int)."""
        self._check()
        return self._raw["lattice"]

    cell_side = _value("frame", "cell_side", "Box side of the lattice a = L/M (length unit).")
    mean_count = _value("frame", "mean_count", "Mean particles per box N/M^d (psi = +1 above it).")
    empty_boxes = _value("frame", "empty_boxes", "Boxes without particles (u = 0 there).")


class Lengths(_LatticeMeasurement):
    """Domain lengths of the coarse-grained density psi (+-1: above/below the mean count per box)
    and the velocity direction field u (the unit mean velocity per box), from their correlation
    C(r)/C(0) over circular (2D) or spherical (3D) shells of the M^d lattice: L at C/C(0) = 0.25,
    0.5 and at its first zero (docs/analysis.md).

    Parameters: lattice (M >= 2 boxes per side, or None for round(L / cell_side)), cell_side (a
    length > 0, default 7.125 R1). The u results need velocities (from the system or
    velocities=); psi's do not.
    """

    _tables = ("frame", "psi/correlation", "u/correlation")

    r = _value("psi/correlation", "r", "Shell radii r = n a (length unit), n = 0 .. (M-1)//2.")
    psi_correlation = _value("psi/correlation", "C", "C_psi(r)/C_psi(0) (dimensionless).")
    u_correlation = _value("u/correlation", "C", "C_u(r)/C_u(0) (dimensionless).", True)
    psi_L_quarter = _value("psi/correlation", "L_0.25", "L_psi at C/C(0) = 0.25 (length unit; NaN if not crossed).")
    psi_L_half = _value("psi/correlation", "L_0.5", "L_psi at C/C(0) = 0.5 (length unit; NaN if not crossed).")
    psi_L_zero = _value("psi/correlation", "L_zero", "L_psi at the first zero of C (length unit; NaN if none).")
    u_L_quarter = _value("u/correlation", "L_0.25", "L_u at C/C(0) = 0.25 (length unit; NaN if not crossed).", True)
    u_L_half = _value("u/correlation", "L_0.5", "L_u at C/C(0) = 0.5 (length unit; NaN if not crossed).", True)
    u_L_zero = _value("u/correlation", "L_zero", "L_u at the first zero of C (length unit; NaN if none).", True)

    def length(self, field="psi", level="0.25"):
        """L of field "psi" or "u" at level "0.25", "0.5" or "zero" (length unit)."""
        if field not in ("psi", "u") or level not in ("0.25", "0.5", "zero"):
            raise ValueError(f"length({field!r}, {level!r}): field is 'psi' or 'u', level '0.25', '0.5' or 'zero'")
        self._check(field == "u")
        return self._raw["tables"][f"{field}/correlation"]["scalars"][f"L_{level}"]


class StructureFactor(_LatticeMeasurement):
    """Structure factors S(k) of psi and u on the M^d lattice, averaged over shells of |k|, and
    the Porod fit S ~ k^-p over the window k L_0.25 >= 3, k <= k_max/2 (docs/analysis.md).

    Parameters: lattice, cell_side as for Lengths. The u results need velocities.
    """

    _tables = ("frame", "psi/structure_factor", "u/structure_factor")

    k = _value("psi/structure_factor", "k", "Shell wavenumbers k = n 2 pi / L (inverse length unit), n >= 1.")
    psi_S = _value("psi/structure_factor", "S", "S_psi(k) (dimensionless; normalised as the frame file).")
    u_S = _value("u/structure_factor", "S", "S_u(k) (dimensionless; normalised as the frame file).", True)
    psi_porod_p = _value("psi/structure_factor", "porod_p", "Porod exponent p of S_psi ~ k^-p (NaN if the fit fails).")
    psi_porod_p_stderr = _value("psi/structure_factor", "porod_p_stderr", "Standard error of psi_porod_p.")
    u_porod_p = _value("u/structure_factor", "porod_p", "Porod exponent p of S_u ~ k^-p (NaN if the fit fails).", True)
    u_porod_p_stderr = _value("u/structure_factor", "porod_p_stderr", "Standard error of u_porod_p.", True)


class VelocityDistribution(_FrameMeasurement):
    """The distribution of velocity components, pooled over x and y (and z in 3D): the granular
    temperature T = <v^2>/d, kurtosis <v_i^4>/<v_i^2>^2 (3 for a Gaussian), tail weight,
    chi^2 against Maxwell-Boltzmann, and the histograms f(c) in c = v_i / sqrt(T) and f(v).

    No parameters (the histogram's are granmd's). Needs velocities (from the system or
    velocities=): ValueError otherwise.
    """

    _tables = ("velocity/stats", "velocity/histogram")
    _needs_velocities = True

    def __init__(self):
        super().__init__()

    def _run(self, frame):
        # The lattice does not enter the velocity statistics (the tables are the same for any M).
        return _analyse(frame, lattice=_smallest_lattice(frame, "VelocityDistribution"))

    T = _value("velocity/stats", "T", "Granular temperature <v^2>/d ((velocity unit)^2; eps for granmd, m = 1).")
    kurtosis = _value("velocity/stats", "kurtosis", "<v_i^4>/<v_i^2>^2, components pooled (3 Gaussian).")
    kurtosis_x = _value("velocity/stats", "kurtosis_x", "<vx^4>/<vx^2>^2.")
    kurtosis_y = _value("velocity/stats", "kurtosis_y", "<vy^4>/<vy^2>^2.")
    tail_weight = _value("velocity/stats", "tail_weight", "P(|v_i| > 3 sqrt(T)) (0.0027 for a Gaussian).")
    chi2 = _value("velocity/stats", "chi2", "Pearson chi^2 against Maxwell-Boltzmann over bins with expected count >= 10.")
    chi2_bins = _value("velocity/stats", "chi2_bins", "Bins in chi2.")
    outside_fraction = _value("velocity/stats", "outside_fraction", "Fraction of components outside the histogram range.")
    samples = _value("velocity/stats", "samples", "Pooled components d N.")
    c = _value("velocity/histogram", "c", "Bin centres in c = v_i / sqrt(T) (dimensionless).")
    f_c = _value("velocity/histogram", "f_c", "Density f(c) (normalised to 1 over c).")
    f_MB_c = _value("velocity/histogram", "f_MB_c", "The Gaussian exp(-c^2/2)/sqrt(2 pi) at c.")
    v = _value("velocity/histogram", "v", "Bin centres in v_i (velocity unit).")
    f_v = _value("velocity/histogram", "f_v", "Density f(v_i) (inverse velocity unit).")
    f_MB_v = _value("velocity/histogram", "f_MB_v", "Maxwell-Boltzmann at temperature T at v (inverse velocity unit).")

    @property
    def kurtosis_z(self):
        """<vz^4>/<vz^2>^2 (3D only; NaN in 2D)."""
        self._check()
        return self._raw["tables"]["velocity/stats"]["scalars"].get("kurtosis_z", math.nan)


class Vortices(_LatticeMeasurement):
    """Vortices of the velocity direction field u in 2D: the winding number of the angle of u
    around each plaquette of four lattice boxes (+1, -1, |w| >= 2), skipping plaquettes that touch
    an empty box. Not measured in 3D (no planar angle): compute raises ValueError there.

    Parameters: lattice, cell_side as for Lengths. Needs velocities.
    """

    _tables = ("frame", "vortices")
    _needs_velocities = True

    def _run(self, frame):
        if frame.dimension == 3:
            raise ValueError("Vortices: not measured in 3D: vortices are winding-number defects of a "
                             "planar (2D) direction field")
        return super()._run(frame)

    plus = _value("vortices", "plus", "Plaquettes with winding +1.")
    minus = _value("vortices", "minus", "Plaquettes with winding -1.")
    other = _value("vortices", "other", "Plaquettes with |winding| >= 2.")
    skipped = _value("vortices", "skipped", "Plaquettes touching an empty box.")
    plaquettes = _value("vortices", "plaquettes", "M^2.")
    density_plus = _value("vortices", "density_plus", "plus / L^2 (inverse area unit).")
    density_minus = _value("vortices", "density_minus", "minus / L^2 (inverse area unit).")
    valid_area = _value("vortices", "valid_area", "Area of the plaquettes not skipped (area unit).")


class Clusters(_FrameMeasurement):
    """Friends-of-friends clusters: particles closer than `cut` (minimum image) are friends;
    the size distribution and its moments.

    Parameters: cut (a length > 0 and < L/2, default 1.1 R1, granmd's analysis.cluster_cut).
    """

    _tables = ("clusters",)

    def __init__(self, cut=CLUSTER_CUT):
        super().__init__()
        self._cut = check_length(cut, "cut")

    def _run(self, frame):
        if not self._cut < frame.box_length / 2:
            raise ValueError(f"cut = {self._cut}: must be < L/2 = {frame.box_length / 2} (minimum image)")
        return _analyse(frame, lattice=_smallest_lattice(frame, "Clusters"), cluster_cut=self._cut,
                        clusters=True)

    sizes = _value("clusters", "size", "Cluster sizes present (particles), ascending.")
    counts = _value("clusters", "count", "Number of clusters of each size in sizes.")
    cut = _value("clusters", "cut", "The friendship distance (length unit).")
    n_clusters = _value("clusters", "clusters", "Number of clusters (singletons included).")
    largest = _value("clusters", "largest", "Largest cluster (particles).")
    mean_size = _value("clusters", "mean_size", "N / clusters (particles).")
    weight_mean_size = _value("clusters", "weight_mean_size", "sum s^2 n_s / N (particles).")


class FrameResult:
    """Every table of one frame (analyze_frame's result): the tables of a frame file, by name, and
    the lattice fields.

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


def analyze_frame(positions, velocities, box, *, origin=None, time=0.0, lattice=None,
                  cell_side=None, cluster_cut=None, clusters=True, fields=False):
    """Every table of one frame (granmd's FrameAnalysis), as `granmd analyze` writes it.

    positions, velocities: (N, 2) or (N, 3) arrays. A constant third column is a 2D system stored
    in 3D (ignored); a varying one is a 3D system, analysed on the M^3 lattice (C and S over
    spherical shells, no vortices), which needs (N, 3) velocities and a cube box. box: L, (Lx, Ly),
    (Lx, Ly, Lz), a GSD box (square or cube, no tilt) or a freud-like box. origin: the box's lower
    corner, default 0 (granmd, LAMMPS with xlo = 0) or -L/2 when any position is negative (HOOMD,
    freud); positions are wrapped into [0, L) from there. lattice: M (boxes per side, >= 2;
    default round(L / cell_side)); cell_side, cluster_cut default to granmd's (7.125 and 1.1 R1).
    Returns a FrameResult (its `dimension` is 2 or 3). The classes (Lengths, ...) are the same
    numbers by measurement. Raises ValueError for bad input (the message names the array or
    parameter).
    """
    frame = _frame((box, positions), velocities, time, origin)
    if frame.velocities is None:
        raise ValueError("velocities: required")
    cell = CELL_SIDE if cell_side is None else check_length(cell_side, "cell_side")
    cut = CLUSTER_CUT if cluster_cut is None else check_length(cluster_cut, "cluster_cut")
    return FrameResult(_analyse(frame, lattice=check_lattice(lattice), cell_side=cell, cluster_cut=cut,
                                clusters=bool(clusters), fields=bool(fields)))
