"""The engine from Python: granmd.Simulation, started as `granmd run` starts a run, and
granmd.TrajectoryWriter, the run's own trajectory writers (H5MD, GSD, extended XYZ).

    sim = granmd.Simulation("configs/demo.toml", set=["system.n_particles=2000"],
                            writers=[granmd.TrajectoryWriter("traj.gsd", times=[0, 10, 20])])
    sim.run(t=20)              # to t = 20 tau (the elastic stage first, from t = -relax_time)
    sim.advance(1000)          # or by steps
    sim.velocities = 0.5 * sim.velocities
    sim.close()                # publishes traj.gsd (written as traj.gsd.partial until then)

The stepping is the C++ engine's (the same bits as `granmd run` for the same configuration);
it runs without the GIL and stops at a whole step on Ctrl-C (KeyboardInterrupt). What the run
machinery has that this class does not: thermo.csv, checkpoints and restarts, the in-situ
analysis and the run directory (use `granmd run`, or thermo() and the analysis classes).
"""
from __future__ import annotations

import math
import numbers
import os

__all__ = ["Simulation", "TrajectoryWriter"]

INT64_MAX = 2**63 - 1


def _core():
    from . import _core as core
    return core()


def _steps(steps, name="steps"):
    """steps as an int >= 0 (ints only: 2.5 steps is a ValueError, not 2)."""
    if isinstance(steps, bool) or not isinstance(steps, numbers.Integral):
        raise ValueError(f"{name} = {steps!r}: expected an integer >= 0")
    steps = int(steps)
    if steps < 0:
        raise ValueError(f"{name} = {steps}: expected >= 0")
    return steps


def TrajectoryWriter(path, *, every=None, times=None, format=None, overwrite=False):  # noqa: A002
    """A trajectory file written while a Simulation steps, by granmd run's own writers.

    path: .h5 or .h5md (H5MD 1.1, as trajectory.h5), .gsd (GSD, HOOMD schema), .xyz (extended
    XYZ); or format="h5md" | "gsd" | "xyz". every: a frame at every multiple of that many steps;
    or times: a frame at each of these times (tau, >= 0; the nearest step, as
    output.trajectory_times). Frames are those of the friction stage (t >= 0), in id order,
    positions in R1, velocities in R1/tau. The file is "<path>.partial" until the simulation (or
    writer.close()) closes it; FileExistsError if path exists (overwrite=True replaces it on
    close), FileNotFoundError if its directory does not.
    """
    if (every is None) == (times is None):
        raise ValueError("TrajectoryWriter: give either every= (steps) or times= (tau)")
    if every is not None:
        every = _steps(every, "every")
        if every == 0:
            raise ValueError("every = 0: expected steps > 0")
    return _core().TrajectoryWriter(os.fspath(path), every=every or 0,
                                    times=[float(t) for t in (times or [])],
                                    format=format or "", overwrite=bool(overwrite))


class Simulation:
    """A granmd simulation, started as `granmd run` starts one (same bits for the same config).

    config: a TOML file (docs/config.md), or toml="..." text instead (config=None). set:
    overrides like --set, e.g. ["system.n_particles=2000", "friction.mu=0.2"]. writers:
    TrajectoryWriter objects to attach (or attach() later). The state starts at
    t = -initial.relax_time (the elastic stage, no friction), friction on from t = 0.

    Raises FileNotFoundError for a missing config file or initial.file, ValueError naming the
    key for a bad value (and granmd.PhysicsError if the state breaks while stepping).
    Use as a context manager, or call close(), to publish the writers' files.

    Units: positions in R1 (the hard-core diameter, docs/laws.md), velocities in R1/tau, times
    in tau = R1 sqrt(m/eps), energies in eps (docs/analysis.md, "Units").
    """

    def __init__(self, config=None, *, set=(), toml=None, writers=()):  # noqa: A002 (the CLI's --set)
        core = _core()
        overrides = [str(s) for s in set]
        if toml is not None:
            self._sim = core.Simulation.from_toml(toml, overrides)
        else:
            if config is None:
                raise ValueError("Simulation: give a config file or toml= text")
            self._sim = core.Simulation(os.fspath(config), overrides)
        for w in writers:
            self.attach(w)

    # ---- stepping -------------------------------------------------------------------------
    def advance(self, steps):
        """Advances by `steps` (int >= 0) steps of dt; friction switches on at step 0 exactly.
        Ctrl-C stops it at a whole step (KeyboardInterrupt; the state stays consistent).
        OverflowError if step + steps exceeds int64. Returns self."""
        steps = _steps(steps)
        if steps > INT64_MAX or self.step + steps > INT64_MAX:  # (Python ints: no overflow here)
            raise OverflowError(f"steps = {steps}: step {self.step} + steps exceeds the largest step "
                                f"{INT64_MAX} (int64)")
        self._sim.advance(steps)
        return self

    def run(self, t=None, *, duration=None):
        """Runs to time t (tau, the nearest step; as run.duration, t = 0 is the end of the
        elastic stage) or for `duration` (tau) from now. Returns self."""
        if (t is None) == (duration is None):
            raise ValueError("run: give t= (the end time) or duration=, not both")
        name, value = ("t", t) if t is not None else ("duration", duration)
        if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value):
            raise ValueError(f"{name} = {value!r}: expected a finite time (tau)")
        if duration is not None:
            if duration < 0:
                raise ValueError(f"duration = {duration}: expected >= 0")
            t = self.time + float(duration)
        self._sim.run_until(float(t))
        return self

    # ---- writers --------------------------------------------------------------------------
    def attach(self, writer):
        """Attaches a TrajectoryWriter (opens its file; writes the current frame if it is due)."""
        self._sim.attach(writer)
        return writer

    @property
    def writers(self):
        """The attached TrajectoryWriters (a tuple)."""
        return tuple(self._sim.writers)

    def close(self):
        """Publishes every attached writer's file (renames <path>.partial to path)."""
        self._sim.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    # ---- state ----------------------------------------------------------------------------
    @property
    def positions(self):
        """(N, d) float64 positions in [0, L) (R1), id order; a copy. Set with an (N, d) array
        (any unwrapped values within 1e6 box lengths): wrapped into the box, the box lengths
        kept as images, lists and forces rebuilt; ValueError for a bad shape, NaN/inf, far
        values or overlapping cores (the state is then unchanged)."""
        return self._sim.positions

    @positions.setter
    def positions(self, value):
        self._sim.positions = self._rows(value, "positions")

    @property
    def velocities(self):
        """(N, d) float64 velocities (R1/tau), id order; a copy. Settable: finite values with
        |v| dt below L (ValueError otherwise)."""
        return self._sim.velocities

    @velocities.setter
    def velocities(self, value):
        self._sim.velocities = self._rows(value, "velocities")

    def _rows(self, value, name):
        import numpy as np

        a = np.array(value, dtype=float, copy=True)  # copied: the caller's array stays theirs
        if a.shape != (self.n_particles, self.dimension):
            raise ValueError(f"{name}: expected shape ({self.n_particles}, {self.dimension}), got {a.shape}")
        return a

    images = property(lambda self: self._sim.images,
                      doc="(N, d) int32 box crossings since the initial state (or as set).")
    unwrapped_positions = property(lambda self: self._sim.unwrapped_positions,
                                   doc="(N, d) positions + images * L (R1): for displacements and the MSD.")
    time = property(lambda self: self._sim.time, doc="t = step * dt (tau); negative in the elastic stage.")
    step = property(lambda self: int(self._sim.step), doc="Steps since t = 0 (int; negative before).")
    dt = property(lambda self: self._sim.dt, doc="The time step (tau).")
    box_length = property(lambda self: self._sim.box_length, doc="The box side L (R1).")
    dimension = property(lambda self: self._sim.dimension, doc="2 (disks in a square) or 3 (spheres in a cube).")
    n_particles = property(lambda self: self._sim.n_particles, doc="N (int).")
    dissipated_energy = property(lambda self: self._sim.dissipated_energy,
                                 doc="W: energy removed by friction since the start, total (eps).")
    config_toml = property(lambda self: self._sim.config_toml,
                           doc="The resolved configuration (TOML text; N and box as the state has them).")

    def thermo(self):
        """thermo.csv's columns for the current state, {name: float} (docs/file-formats.md)."""
        return self._sim.thermo()

    def __repr__(self):
        return (f"granmd.Simulation(N={self.n_particles}, d={self.dimension}, L={self.box_length}, "
                f"step={self.step}, t={self.time})")
