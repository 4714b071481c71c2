"""granmd from Python: the paper's per-frame analysis on anyone's frames, and the engine.

    import granmd
    # one class per measurement (freud / HOOMD style); compute() returns the object
    L = granmd.Lengths(lattice=11).compute((box, points), velocities=v)
    L.psi_L_quarter, L.r, L.psi_correlation, L.u_L_quarter
    S = granmd.StructureFactor().compute(gsd_frame)           # a gsd.hoomd.Frame
    f = granmd.VelocityDistribution().compute(universe)        # an MDAnalysis Universe / AtomGroup
    f.T, f.kurtosis, f.c, f.f_c
    granmd.Vortices().compute((freud_box, points), velocities=v).plus
    granmd.Clusters(cut=1.1).compute(sim).largest
    granmd.analyze_frame(positions, velocities, box)           # every table of a frame file

    sim = granmd.Simulation("configs/demo.toml", set=["system.n_particles=2000"],
                            writers=[granmd.TrajectoryWriter("traj.h5", times=[0, 10])])
    sim.run(t=10); sim.advance(1000); sim.positions, sim.velocities, sim.thermo(); sim.close()

Systems (granmd.systems): a (box, points) pair (box: L, (Lx, Ly[, Lz]), a GSD box or a
freud-like box: any object with Lx, Ly, Lz and is2D, duck typed), a gsd.hoomd.Frame, an
MDAnalysis Universe or AtomGroup at its current frame, a granmd.Simulation. 2D (disks in a
square) or 3D (spheres in a cube, sim.dimension = 3).

Units are the project's (docs/analysis.md, "Units"): lengths in R1 (the hard-core diameter,
docs/laws.md), velocities in R1/tau, energies in eps, times in tau = R1 sqrt(m/eps). Arrays
from other codes are taken in their own length unit; the defaults (coarse-graining side 7.125,
cluster cut 1.1) are in R1, so pass cell_side and cut in your unit if R1 is not 1 there.

The numbers are the C++ analysis's (the extension granmd._granmd, pybind11): the same function
the in-situ observer and `granmd analyze` call, giving the same tables as a run's
analysis/frame_<step>.h5 bit for bit for the same arrays in the same order (docs/python.md).

Subpackages: granmd.figures (figures and report from a reduction, no physics computed there),
granmd.plot / granmd.report_only / granmd.reproduce (what `granmd plot` and `granmd reproduce` run).
Importing granmd needs neither numpy nor the extension; the analysis and Simulation do.
"""
from __future__ import annotations

__all__ = ["Lengths", "StructureFactor", "VelocityDistribution", "Vortices", "Clusters",
           "analyze_frame", "FrameResult", "Simulation", "TrajectoryWriter", "PhysicsError", "units"]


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


from .analyses import (  # noqa: E402
    Clusters,
    FrameResult,
    Lengths,
    StructureFactor,
    VelocityDistribution,
    Vortices,
    analyze_frame,
)
from .simulation import Simulation, TrajectoryWriter  # noqa: E402


def __getattr__(name):
    if name == "PhysicsError":
        return _core().PhysicsError
    if name == "units":
        return _core().units
    if name == "__version__":
        return _core().__version__
    raise AttributeError(f"module 'granmd' has no attribute {name!r}")
